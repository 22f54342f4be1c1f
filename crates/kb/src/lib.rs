//! The knowledge base: taxonomies, rules, schemas and fact libraries (hands, materials,
//! friction) loaded from files or from the copy embedded in the binary, and checked together.
//!
//! [`KnowledgeBase::build`] turns parsed files into the knowledge base: taxonomies (petgraph),
//! compiled rules (in file order, then source order: the engine's declaration order), slot
//! schemas, hands, materials and the friction table. Problems found here are diagnostics
//! ([`dsl::diagnostic::code::BUILD`]) located in their files, like the checker's.

#![warn(missing_docs)]

pub mod embedded;
pub mod library;
mod load;

use std::collections::BTreeMap;
use std::sync::Arc;

use dsl::ast::{EntityKind, Item, SourceFile, Span};
use dsl::diagnostic::{Diagnostic, Label, Severity, code};
use dsl::source::FileId;
use engine::text::expr_text;
use engine::{CompileEnv, LineIndex, Program, Registry, RuleSource, SlotDisplay, constant};
use taxonomy::{Taxonomies, TaxonomyBlock};

pub use library::{FrictionEntry, FrictionTable, KindSchema, LibraryEntity, LibraryFact, SlotInfo};
pub use load::{
    KB_ERROR, KB_EXTENSIONS, KB_FOLDERS, KB_WARNING, KbError, differs_from_embedded,
    embedded_sources, sources_in_dir,
};

/// One file of the knowledge base, parsed.
#[derive(Clone, Debug)]
pub struct KbFile {
    /// The file in the knowledge base's source map ([`KnowledgeBase::diagnostics`]).
    pub id: FileId,
    /// Relative path as loaded (`rules/shape.rules`).
    pub path: String,
    /// The file's text.
    pub text: String,
    /// The file's syntax tree.
    pub ast: SourceFile,
}

/// The loaded knowledge base.
#[derive(Clone, Debug)]
pub struct KnowledgeBase {
    files: Vec<KbFile>,
    taxonomies: Arc<Taxonomies>,
    program: Program,
    hands: BTreeMap<String, LibraryEntity>,
    materials: BTreeMap<String, LibraryEntity>,
    friction: FrictionTable,
    schema: BTreeMap<String, KindSchema>,
    /// How the schema's slots print, read from their types once.
    display: Arc<SlotDisplay>,
    /// Warnings of the checker and the build, pointing into `sources`.
    diagnostics: Vec<dsl::diagnostic::Diagnostic>,
    sources: dsl::source::SourceMap,
}

impl KnowledgeBase {
    /// Builds a knowledge base from parsed files that checked clean, in the order given. Errors
    /// stop the build; warnings (a repeated friction pair) are kept in the diagnostics.
    fn build(files: Vec<KbFile>, registry: &Registry) -> Result<KnowledgeBase, Vec<Diagnostic>> {
        let lines: Vec<LineIndex> = files
            .iter()
            .map(|f| LineIndex::new(&f.path, &f.text))
            .collect();
        let mut issues: Vec<Diagnostic> = Vec::new();
        let issue = |file: FileId, span: Span, message: String, warning: bool| {
            let (severity, code) = if warning {
                (Severity::Warning, code::BUILD_WARNING)
            } else {
                (Severity::Error, code::BUILD)
            };
            Diagnostic::new(severity, code, message).with_label(Label::primary(
                file,
                span,
                String::new(),
            ))
        };

        // Taxonomies first: rules and libraries name their nodes.
        let mut blocks = Vec::new();
        for f in &files {
            for item in &f.ast.items {
                if let Item::Taxonomy(t) = item {
                    blocks.push(TaxonomyBlock {
                        file: &f.path,
                        decl: t,
                    });
                }
            }
        }
        let taxonomies = match Taxonomies::build(&blocks) {
            Ok(t) => Arc::new(t),
            Err(errs) => {
                for e in errs {
                    let at = e.location().and_then(|(name, span)| {
                        files.iter().find(|f| f.path == name).map(|f| (f.id, span))
                    });
                    issues.push(match at {
                        Some((file, span)) => issue(file, span, e.to_string(), false),
                        None => Diagnostic::error(code::BUILD, e.to_string()),
                    });
                }
                Arc::new(Taxonomies::default())
            }
        };

        // Rules, in file order then source order.
        let mut srcs = Vec::new();
        for (f, li) in files.iter().zip(lines.iter()) {
            for item in &f.ast.items {
                if let Item::Rule(r) = item {
                    srcs.push(RuleSource {
                        file: f.id,
                        lines: li,
                        decl: r,
                    });
                }
            }
        }
        let env = CompileEnv::new(taxonomies.clone(), registry);
        let program = match Program::compile(&srcs, &env) {
            Ok(p) => Some(p),
            Err(errs) => {
                issues.extend(errs);
                None
            }
        };

        let mut hands = BTreeMap::new();
        let mut materials = BTreeMap::new();
        let mut friction = FrictionTable::default();
        let mut schema: BTreeMap<String, KindSchema> = BTreeMap::new();
        for (f, li) in files.iter().zip(lines.iter()) {
            for item in &f.ast.items {
                match item {
                    Item::Entity(e)
                        if matches!(e.kind, EntityKind::Hand | EntityKind::Material) =>
                    {
                        let Some(body) = &e.body else {
                            continue;
                        };
                        let mut facts = Vec::new();
                        for p in body {
                            match constant(&p.value, &taxonomies) {
                                Ok(v) => facts.push(LibraryFact {
                                    slot: p.key.name.clone(),
                                    value: v,
                                    location: li.locate(p.span.start),
                                }),
                                Err(err) => issues.push(issue(
                                    f.id,
                                    err.span,
                                    format!("`{}`: {}", p.key.name, err.message),
                                    false,
                                )),
                            }
                        }
                        let ent = LibraryEntity {
                            kind: e.kind.keyword().to_string(),
                            name: e.name.name.clone(),
                            doc: e.doc.as_ref().map(|d| d.value.clone()),
                            facts,
                            location: li.locate(e.span.start),
                        };
                        let map = if e.kind == EntityKind::Hand {
                            &mut hands
                        } else {
                            &mut materials
                        };
                        if let Some(first) = map.get(&e.name.name) {
                            let first: &LibraryEntity = first;
                            issues.push(issue(
                                f.id,
                                e.name.span,
                                format!(
                                    "{} `{}` is declared twice (first at {})",
                                    ent.kind, ent.name, first.location
                                ),
                                false,
                            ));
                        } else {
                            map.insert(e.name.name.clone(), ent);
                        }
                    }
                    Item::Friction(t) => {
                        for pair in &t.pairs {
                            let mu = match constant(&pair.mu, &taxonomies) {
                                Ok(v) => v
                                    .as_quantity()
                                    .filter(|q| q.dim.is_dimensionless())
                                    .map(|q| q.value),
                                Err(_) => None,
                            };
                            let Some(mu) = mu.filter(|m| m.is_finite() && *m >= 0.0) else {
                                issues.push(issue(
                                    f.id,
                                    pair.mu.span,
                                    "a friction coefficient is a plain number >= 0".into(),
                                    false,
                                ));
                                continue;
                            };
                            let entry = FrictionEntry {
                                a: pair.a.name.clone(),
                                b: pair.b.name.clone(),
                                mu,
                                table: t.name.name.clone(),
                                location: li.locate(pair.span.start),
                            };
                            if let Err(first) = friction.insert(entry) {
                                issues.push(issue(
                                    f.id,
                                    pair.span,
                                    format!(
                                        "friction pair {}, {} is already in table `{}` at {} (mu {}); keeping that one",
                                        pair.a.name, pair.b.name, first.table, first.location, first.mu
                                    ),
                                    true,
                                ));
                            }
                        }
                    }
                    Item::Slots(s) => {
                        let entry =
                            schema
                                .entry(s.kind.name.clone())
                                .or_insert_with(|| KindSchema {
                                    kind: s.kind.name.clone(),
                                    doc: None,
                                    slots: Vec::new(),
                                });
                        if entry.doc.is_none() {
                            entry.doc = s.doc.as_ref().map(|d| d.value.clone());
                        }
                        for slot in &s.slots {
                            if entry.slot(&slot.name.name).is_none() {
                                entry.slots.push(SlotInfo {
                                    name: slot.name.name.clone(),
                                    ty: expr_text(&slot.ty),
                                    doc: slot.doc.as_ref().map(|d| d.value.clone()),
                                    location: li.locate(slot.span.start),
                                });
                            }
                        }
                    }
                    _ => {}
                }
            }
        }

        let (errors, warnings): (Vec<Diagnostic>, Vec<Diagnostic>) =
            issues.into_iter().partition(Diagnostic::is_error);
        let display = Arc::new(SlotDisplay::from_types(schema.values().flat_map(|k| {
            k.slots
                .iter()
                .map(|s| (k.kind.as_str(), s.name.as_str(), s.ty.as_str()))
        })));
        match program {
            Some(program) if errors.is_empty() => Ok(KnowledgeBase {
                files,
                taxonomies,
                program,
                hands,
                materials,
                friction,
                schema,
                display,
                diagnostics: warnings,
                sources: dsl::source::SourceMap::new(),
            }),
            _ => Err(errors),
        }
    }

    /// The files, in load order.
    pub fn files(&self) -> &[KbFile] {
        &self.files
    }

    /// The taxonomies, built from the `taxonomy` blocks.
    pub fn taxonomies(&self) -> &Arc<Taxonomies> {
        &self.taxonomies
    }

    /// The compiled rules.
    pub fn program(&self) -> &Program {
        &self.program
    }

    /// How facts print, from the schema's slot types: `percent` slots as percentages.
    pub fn slot_display(&self) -> &Arc<SlotDisplay> {
        &self.display
    }

    /// A hand of the library.
    pub fn hand(&self, name: &str) -> Option<&LibraryEntity> {
        self.hands.get(name)
    }

    /// Every hand, by name.
    pub fn hands(&self) -> &BTreeMap<String, LibraryEntity> {
        &self.hands
    }

    /// A material of the library.
    pub fn material(&self, name: &str) -> Option<&LibraryEntity> {
        self.materials.get(name)
    }

    /// Every material, by name.
    pub fn materials(&self) -> &BTreeMap<String, LibraryEntity> {
        &self.materials
    }

    /// The friction table.
    pub fn friction(&self) -> &FrictionTable {
        &self.friction
    }

    /// The declared slots of an entity kind.
    pub fn schema(&self, kind: &str) -> Option<&KindSchema> {
        self.schema.get(kind)
    }
}
