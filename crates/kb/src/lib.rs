//! The knowledge base: taxonomies, rules, schemas and fact libraries (hands, materials,
//! friction) loaded from files or from the copy embedded in the binary, and checked together.
//!
//! [`KnowledgeBase::build`] turns parsed files into the knowledge base: taxonomies (petgraph),
//! compiled rules (in file order, then source order: the engine's declaration order), slot
//! schemas, hands, materials and the friction table. Problems found here are [`Issue`]s located
//! at a file and span.

pub mod embedded;
pub mod library;
mod load;

use std::collections::BTreeMap;
use std::sync::Arc;

use dsl::ast::{EntityKind, Item, SourceFile, Span};
use engine::text::expr_text;
use engine::{
    CompileEnv, LineIndex, Location, Program, Registry, RuleSource, SlotDisplay, constant,
};
use taxonomy::{Taxonomies, TaxonomyBlock};

pub use library::{FrictionEntry, FrictionTable, KindSchema, LibraryEntity, LibraryFact, SlotInfo};
pub use load::{
    KB_ERROR, KB_EXTENSIONS, KB_FOLDERS, KB_WARNING, KbError, differs_from_embedded,
    embedded_sources, sources_in_dir,
};

/// One file of the knowledge base, parsed.
#[derive(Clone, Debug)]
pub struct KbFile {
    /// Relative path as loaded (`rules/shape.rules`).
    pub path: String,
    pub text: String,
    pub ast: SourceFile,
}

/// A problem in the knowledge base found while building it, located in its file.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{location}: {message}")]
pub struct Issue {
    pub file: String,
    pub span: Span,
    pub location: Location,
    pub message: String,
    /// Warnings do not stop loading.
    pub warning: bool,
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
    warnings: Vec<Issue>,
    /// Warnings of the checker and the build, pointing into `sources`.
    diagnostics: Vec<dsl::diagnostic::Diagnostic>,
    sources: dsl::source::SourceMap,
}

impl KnowledgeBase {
    /// Builds a knowledge base from parsed files, in the order given. Errors stop the build;
    /// warnings (a repeated friction pair) are kept in [`KnowledgeBase::warnings`].
    pub fn build(files: Vec<KbFile>, registry: &Registry) -> Result<KnowledgeBase, Vec<Issue>> {
        let lines: Vec<LineIndex> = files
            .iter()
            .map(|f| LineIndex::new(&f.path, &f.text))
            .collect();
        let mut issues: Vec<Issue> = Vec::new();
        let issue = |lines: &LineIndex, span: Span, message: String, warning: bool| Issue {
            file: lines.file().to_string(),
            span,
            location: lines.locate(span.start),
            message,
            warning,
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
                    let (file, span) = e
                        .location()
                        .map(|(f, s)| (f.to_string(), s))
                        .unwrap_or_default();
                    let li = lines.iter().find(|l| **l.file() == *file);
                    issues.push(match li {
                        Some(li) => issue(li, span, e.to_string(), false),
                        None => Issue {
                            file,
                            span,
                            location: Location {
                                file: "".into(),
                                line: 0,
                                col: 0,
                            },
                            message: e.to_string(),
                            warning: false,
                        },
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
                    srcs.push(RuleSource { lines: li, decl: r });
                }
            }
        }
        let env = CompileEnv::new(taxonomies.clone(), registry);
        let program = match Program::compile(&srcs, &env) {
            Ok(p) => Some(p),
            Err(errs) => {
                issues.extend(errs.into_iter().map(|e| Issue {
                    file: e.file,
                    span: e.span,
                    location: e.location,
                    message: e.message,
                    warning: false,
                }));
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
                                    li,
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
                                li,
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
                                    li,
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
                                    li,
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

        let (errors, warnings): (Vec<Issue>, Vec<Issue>) =
            issues.into_iter().partition(|i| !i.warning);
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
                warnings,
                diagnostics: Vec::new(),
                sources: dsl::source::SourceMap::new(),
            }),
            _ => Err(errors),
        }
    }

    /// The files, in load order.
    pub fn files(&self) -> &[KbFile] {
        &self.files
    }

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

    pub fn material(&self, name: &str) -> Option<&LibraryEntity> {
        self.materials.get(name)
    }

    pub fn materials(&self) -> &BTreeMap<String, LibraryEntity> {
        &self.materials
    }

    pub fn friction(&self) -> &FrictionTable {
        &self.friction
    }

    /// The declared slots of an entity kind.
    pub fn schema(&self, kind: &str) -> Option<&KindSchema> {
        self.schema.get(kind)
    }

    /// Non-fatal findings of the build.
    pub fn warnings(&self) -> &[Issue] {
        &self.warnings
    }
}
