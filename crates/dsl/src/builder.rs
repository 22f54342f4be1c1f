//! Turns pest's pairs for one item into the typed tree (`ast`), with absolute byte spans.
//! The items are built here, their expressions in [`expr`].

use pest::iterators::Pair;

use super::ast::*;
use super::diagnostic::{Diagnostic, Severity, code};
use super::grammar::Rule;
use super::source::FileId;

pub(crate) mod expr;

/// The item could not be built; its diagnostic was recorded.
#[derive(Debug)]
pub struct Abort;

type BResult<T> = Result<T, Abort>;

/// Builds items from the pairs of one chunk of a file.
pub struct Builder<'t> {
    pub file: FileId,
    /// Byte offset of the chunk in the file.
    pub offset: usize,
    pub diags: Vec<Diagnostic>,
    /// The whole file's text and its comments' spans (sorted), to trim spans.
    text: &'t str,
    comments: &'t [Span],
}

impl<'t> Builder<'t> {
    pub fn new(file: FileId, offset: usize, text: &'t str, comments: &'t [Span]) -> Builder<'t> {
        Builder {
            file,
            offset,
            diags: Vec::new(),
            text,
            comments,
        }
    }

    /// A pair's span in the file. pest lets a rule's span run over the blanks and comments after
    /// its last element (the implicit skip before an optional part that is absent); they are
    /// trimmed here, so that spans end at the last token and comments stay outside.
    fn span(&self, p: &Pair<'_, Rule>) -> Span {
        let s = p.as_span();
        let start = s.start() + self.offset;
        let mut end = s.end() + self.offset;
        let bytes = self.text.as_bytes();
        loop {
            while end > start && bytes.get(end - 1).is_some_and(|b| b.is_ascii_whitespace()) {
                end -= 1;
            }
            let i = self.comments.partition_point(|c| c.end < end);
            match self.comments.get(i) {
                Some(c) if c.end == end && c.start >= start => end = c.start,
                _ => break,
            }
        }
        Span::new(start, end)
    }

    fn error(&mut self, c: &'static str, span: Span, message: impl Into<String>, label: &str) {
        self.diags.push(Diagnostic::at(
            Severity::Error,
            c,
            self.file,
            span,
            message,
            label,
        ));
    }

    fn ident(&self, p: &Pair<'_, Rule>) -> Ident {
        Ident {
            name: p.as_str().to_string(),
            span: self.span(p),
        }
    }

    fn string(&self, p: &Pair<'_, Rule>) -> StrLit {
        let inner = p.clone().into_inner().next().map_or("", |i| i.as_str());
        StrLit {
            value: unescape(inner),
            span: self.span(p),
        }
    }

    /// `#3` -> 3, reporting numbers that do not fit.
    fn node_number(&mut self, p: &Pair<'_, Rule>) -> (u32, Span) {
        let span = self.span(p);
        let digits = p.as_str().trim_start_matches('#');
        match digits.parse::<u32>() {
            Ok(n) => (n, span),
            Err(_) => {
                self.error(
                    code::LITERAL_RANGE,
                    span,
                    format!("taxonomy number `{}` is too large", p.as_str()),
                    "out of range",
                );
                (0, span)
            }
        }
    }

    // -----------------------------------------------------------------------------------------
    // Items

    /// Builds the single item of an `item_chunk` pair.
    pub fn item(&mut self, chunk: Pair<'_, Rule>) -> BResult<Item> {
        let span = self.span(&chunk);
        for p in chunk.into_inner() {
            return Ok(match p.as_rule() {
                Rule::taxonomy => Item::Taxonomy(self.taxonomy(p)?),
                Rule::rule => Item::Rule(self.rule(p)?),
                Rule::entity => Item::Entity(self.entity(p)?),
                Rule::slots => Item::Slots(self.slots(p)?),
                Rule::friction => Item::Friction(self.friction(p)?),
                Rule::case => Item::Case(self.case(p)?),
                _ => continue,
            });
        }
        Ok(Item::Error(span))
    }

    fn taxonomy(&mut self, p: Pair<'_, Rule>) -> BResult<TaxonomyDecl> {
        let span = self.span(&p);
        let mut name = None;
        let mut doc = None;
        let mut nodes = Vec::new();
        for q in p.into_inner() {
            match q.as_rule() {
                Rule::name => name = Some(self.ident(&q)),
                Rule::string => doc = Some(self.string(&q)),
                Rule::top_node => nodes.push(self.node(q)?),
                _ => {}
            }
        }
        Ok(TaxonomyDecl {
            name: name.unwrap_or_else(|| dummy_ident(span)),
            doc,
            nodes,
            span,
        })
    }

    fn node(&mut self, p: Pair<'_, Rule>) -> BResult<NodeDecl> {
        let span = self.span(&p);
        let mut keyword = NodeKeyword::Node;
        let mut name = None;
        let mut under = None;
        let mut number = None;
        let mut label = None;
        let mut props = Vec::new();
        let mut children = Vec::new();
        for q in p.into_inner() {
            match q.as_rule() {
                Rule::node_kw
                    if q.clone()
                        .into_inner()
                        .any(|k| k.as_rule() == Rule::kw_grasp) =>
                {
                    keyword = NodeKeyword::Grasp;
                }
                Rule::word => name = Some(self.ident(&q)),
                Rule::under => {
                    if let Some(r) = q.into_inner().find(|r| r.as_rule() == Rule::node_ref) {
                        under = Some(self.node_ref(r));
                    }
                }
                Rule::node_number => number = Some(self.node_number(&q)),
                Rule::string => label = Some(self.string(&q)),
                Rule::node_body => {
                    for c in q.into_inner() {
                        match c.as_rule() {
                            Rule::node => children.push(self.node(c)?),
                            Rule::property => props.push(self.property(c)?),
                            _ => {}
                        }
                    }
                }
                _ => {}
            }
        }
        Ok(NodeDecl {
            keyword,
            name: name.unwrap_or_else(|| dummy_ident(span)),
            under,
            number,
            label,
            props,
            children,
            span,
        })
    }

    fn property(&mut self, p: Pair<'_, Rule>) -> BResult<Property> {
        let span = self.span(&p);
        let mut key = None;
        let mut label = None;
        let mut colon = false;
        let mut value = None;
        for q in p.into_inner() {
            match q.as_rule() {
                Rule::prop_key | Rule::key_word => key = Some(self.ident(&q)),
                Rule::prop_label => {
                    label = q.into_inner().next().map(|n| self.ident(&n));
                }
                Rule::colon => colon = true,
                Rule::expr => value = Some(self.expr(q)?),
                _ => {}
            }
        }
        Ok(Property {
            key: key.unwrap_or_else(|| dummy_ident(span)),
            label,
            value: value.unwrap_or_else(|| dummy_expr(span)),
            colon,
            span,
        })
    }

    fn rule(&mut self, p: Pair<'_, Rule>) -> BResult<RuleDecl> {
        let span = self.span(&p);
        let mut name = None;
        let mut rationale = None;
        let mut salience = None;
        let mut conditions = Vec::new();
        let mut actions = Vec::new();
        for q in p.into_inner() {
            match q.as_rule() {
                Rule::name => name = Some(self.ident(&q)),
                Rule::string => rationale = Some(self.string(&q)),
                Rule::salience => {
                    if let Some(n) = q.into_inner().find(|n| n.as_rule() == Rule::signed_int) {
                        let s = self.span(&n);
                        match n.as_str().parse::<i64>() {
                            Ok(v) => salience = Some((v, s)),
                            Err(_) => {
                                self.error(
                                    code::LITERAL_RANGE,
                                    s,
                                    format!("salience `{}` is too large", n.as_str()),
                                    "out of range",
                                );
                                salience = Some((0, s));
                            }
                        }
                    }
                }
                Rule::condition => {
                    if let Some(c) = q.into_inner().next() {
                        conditions.push(self.condition(c)?);
                    }
                }
                Rule::action => {
                    if let Some(a) = q.into_inner().next() {
                        actions.push(self.action(a)?);
                    }
                }
                _ => {}
            }
        }
        Ok(RuleDecl {
            name: name.unwrap_or_else(|| dummy_ident(span)),
            rationale,
            salience,
            conditions,
            actions,
            span,
        })
    }

    fn condition(&mut self, p: Pair<'_, Rule>) -> BResult<Condition> {
        let span = self.span(&p);
        match p.as_rule() {
            Rule::exists_cond => {
                let mut negated = false;
                let mut kind = None;
                let mut binding = None;
                let mut filter = None;
                for q in p.into_inner() {
                    match q.as_rule() {
                        Rule::kw_not => negated = true,
                        Rule::exists_head => {
                            for r in q.into_inner() {
                                match r.as_rule() {
                                    Rule::word => kind = Some(self.ident(&r)),
                                    Rule::exists_binding => binding = Some(self.ident(&r)),
                                    _ => {}
                                }
                            }
                        }
                        Rule::expr => filter = Some(self.expr(q)?),
                        _ => {}
                    }
                }
                Ok(Condition::Exists(ExistsCond {
                    negated,
                    kind: kind.unwrap_or_else(|| dummy_ident(span)),
                    binding,
                    filter,
                    span,
                }))
            }
            Rule::bind => {
                let mut name = None;
                let mut value = None;
                for q in p.into_inner() {
                    match q.as_rule() {
                        Rule::name => name = Some(self.ident(&q)),
                        Rule::expr => value = Some(self.expr(q)?),
                        _ => {}
                    }
                }
                Ok(Condition::Bind {
                    name: name.unwrap_or_else(|| dummy_ident(span)),
                    value: value.unwrap_or_else(|| dummy_expr(span)),
                    span,
                })
            }
            _ => Ok(Condition::Test(self.expr(p)?)),
        }
    }

    fn action(&mut self, p: Pair<'_, Rule>) -> BResult<Action> {
        let span = self.span(&p);
        let which = p.as_rule();
        let mut path = None;
        let mut value = None;
        let mut text = None;
        for q in p.into_inner() {
            match q.as_rule() {
                Rule::path => path = Some(self.path(&q)),
                Rule::node_ref => path = Some(self.node_ref(q)),
                Rule::expr => value = Some(self.expr(q)?),
                Rule::string => text = Some(self.string(&q)),
                _ => {}
            }
        }
        let path = path.unwrap_or_else(|| dummy_path(span));
        let value = value.unwrap_or_else(|| dummy_expr(span));
        Ok(match which {
            Rule::derive => Action::Derive {
                target: path,
                value,
                span,
            },
            Rule::suggest => Action::Suggest {
                node: path,
                cf: value,
                span,
            },
            Rule::rule_out => Action::RuleOut { node: path, span },
            Rule::set => Action::Set {
                target: path,
                value,
                span,
            },
            _ => Action::Note {
                text: text.unwrap_or(StrLit {
                    value: String::new(),
                    span,
                }),
                span,
            },
        })
    }

    pub(crate) fn entity(&mut self, p: Pair<'_, Rule>) -> BResult<EntityDecl> {
        let span = self.span(&p);
        let mut kind = EntityKind::Object;
        let mut name = None;
        let mut doc = None;
        let mut body = None;
        for q in p.into_inner() {
            match q.as_rule() {
                Rule::entity_kw => {
                    if let Some(k) = q.into_inner().next() {
                        kind = match k.as_rule() {
                            Rule::kw_task => EntityKind::Task,
                            Rule::kw_hand => EntityKind::Hand,
                            Rule::kw_scene => EntityKind::Scene,
                            Rule::kw_material => EntityKind::Material,
                            _ => EntityKind::Object,
                        };
                    }
                }
                Rule::name => name = Some(self.ident(&q)),
                Rule::string => doc = Some(self.string(&q)),
                Rule::entity_body => {
                    let mut props = Vec::new();
                    for r in q.into_inner() {
                        if r.as_rule() == Rule::property {
                            props.push(self.property(r)?);
                        }
                    }
                    body = Some(props);
                }
                _ => {}
            }
        }
        Ok(EntityDecl {
            kind,
            name: name.unwrap_or_else(|| dummy_ident(span)),
            doc,
            body,
            span,
        })
    }

    fn slots(&mut self, p: Pair<'_, Rule>) -> BResult<SlotsDecl> {
        let span = self.span(&p);
        let mut kind = None;
        let mut doc = None;
        let mut slots = Vec::new();
        for q in p.into_inner() {
            match q.as_rule() {
                Rule::word => kind = Some(self.ident(&q)),
                Rule::string => doc = Some(self.string(&q)),
                Rule::slot => {
                    let sspan = self.span(&q);
                    let mut name = None;
                    let mut ty = None;
                    let mut sdoc = None;
                    for r in q.into_inner() {
                        match r.as_rule() {
                            Rule::prop_key => name = Some(self.ident(&r)),
                            Rule::expr => ty = Some(self.expr(r)?),
                            Rule::string => sdoc = Some(self.string(&r)),
                            _ => {}
                        }
                    }
                    slots.push(SlotDecl {
                        name: name.unwrap_or_else(|| dummy_ident(sspan)),
                        ty: ty.unwrap_or_else(|| dummy_expr(sspan)),
                        doc: sdoc,
                        span: sspan,
                    });
                }
                _ => {}
            }
        }
        Ok(SlotsDecl {
            kind: kind.unwrap_or_else(|| dummy_ident(span)),
            doc,
            slots,
            span,
        })
    }

    fn friction(&mut self, p: Pair<'_, Rule>) -> BResult<FrictionDecl> {
        let span = self.span(&p);
        let mut name = None;
        let mut doc = None;
        let mut pairs = Vec::new();
        for q in p.into_inner() {
            match q.as_rule() {
                Rule::name => name = Some(self.ident(&q)),
                Rule::string => doc = Some(self.string(&q)),
                Rule::friction_pair => {
                    let pspan = self.span(&q);
                    let mut words = Vec::new();
                    let mut mu = None;
                    for r in q.into_inner() {
                        match r.as_rule() {
                            Rule::prop_key | Rule::word => words.push(self.ident(&r)),
                            Rule::expr => mu = Some(self.expr(r)?),
                            _ => {}
                        }
                    }
                    let mut words = words.into_iter();
                    pairs.push(FrictionPair {
                        a: words.next().unwrap_or_else(|| dummy_ident(pspan)),
                        b: words.next().unwrap_or_else(|| dummy_ident(pspan)),
                        mu: mu.unwrap_or_else(|| dummy_expr(pspan)),
                        span: pspan,
                    });
                }
                _ => {}
            }
        }
        Ok(FrictionDecl {
            name: name.unwrap_or_else(|| dummy_ident(span)),
            doc,
            pairs,
            span,
        })
    }

    fn case(&mut self, p: Pair<'_, Rule>) -> BResult<CaseDecl> {
        let span = self.span(&p);
        let mut name = None;
        let mut entities = Vec::new();
        let mut expects = Vec::new();
        for q in p.into_inner() {
            match q.as_rule() {
                Rule::string => name = Some(self.string(&q)),
                Rule::entity => entities.push(self.entity(q)?),
                Rule::expect => expects.push(self.expect(q)?),
                _ => {}
            }
        }
        Ok(CaseDecl {
            name: name.unwrap_or(StrLit {
                value: String::new(),
                span,
            }),
            entities,
            expects,
            span,
        })
    }

    fn expect(&mut self, p: Pair<'_, Rule>) -> BResult<Expect> {
        let span = self.span(&p);
        let Some(q) = p.into_inner().find(|q| q.as_rule() != Rule::kw_expect) else {
            return Ok(Expect {
                kind: ExpectKind::Status(dummy_ident(span)),
                span,
            });
        };
        let which = q.as_rule();
        let mut negated = false;
        let mut node = None;
        let mut k = None;
        let mut name = None;
        let mut text = None;
        let mut value = None;
        for r in q.into_inner() {
            match r.as_rule() {
                Rule::kw_not => negated = true,
                Rule::node_ref => node = Some(self.node_ref(r)),
                Rule::integer => {
                    let s = self.span(&r);
                    match r.as_str().parse::<u32>() {
                        Ok(n) => k = Some((n, s)),
                        Err(_) => {
                            self.error(
                                code::LITERAL_RANGE,
                                s,
                                format!("`{}` is too large", r.as_str()),
                                "out of range",
                            );
                            k = Some((0, s));
                        }
                    }
                }
                Rule::name => name = Some(self.ident(&r)),
                Rule::string => text = Some(self.string(&r)),
                Rule::expr => value = Some(self.expr(r)?),
                _ => {}
            }
        }
        let node = node.unwrap_or_else(|| dummy_path(span));
        let text = text.unwrap_or(StrLit {
            value: String::new(),
            span,
        });
        let kind = match which {
            Rule::expect_grasp => ExpectKind::Grasp(node),
            Rule::expect_top => ExpectKind::TopK {
                k: k.unwrap_or((0, span)),
                node,
            },
            Rule::expect_fired => ExpectKind::Fired {
                rule: name.unwrap_or_else(|| dummy_ident(span)),
                negated,
            },
            Rule::expect_excluded => ExpectKind::Excluded { node, negated },
            Rule::expect_belief => ExpectKind::Belief {
                node,
                range: value.unwrap_or_else(|| dummy_expr(span)),
            },
            Rule::expect_mentions => ExpectKind::Mentions { text },
            Rule::expect_why_not => ExpectKind::WhyNotMentions { node, text },
            Rule::expect_fact => ExpectKind::Fact(value.unwrap_or_else(|| dummy_expr(span))),
            _ => ExpectKind::Status(name.unwrap_or_else(|| dummy_ident(span))),
        };
        Ok(Expect { kind, span })
    }

    // -----------------------------------------------------------------------------------------
    // Names

    fn path(&self, p: &Pair<'_, Rule>) -> Path {
        let span = self.span(p);
        let segments = p
            .clone()
            .into_inner()
            .filter(|s| matches!(s.as_rule(), Rule::path_head | Rule::word))
            .map(|s| self.ident(&s))
            .collect();
        Path { segments, span }
    }

    /// `cutkosky.precision`, or `cutkosky#3` as the path `[cutkosky, #3]`.
    fn node_ref(&mut self, p: Pair<'_, Rule>) -> Path {
        match p.into_inner().next() {
            Some(q) if q.as_rule() == Rule::node_num_ref => self.node_num_ref(q),
            Some(q) => self.path(&q),
            None => dummy_path(Span::DUMMY),
        }
    }

    fn node_num_ref(&mut self, p: Pair<'_, Rule>) -> Path {
        let span = self.span(&p);
        let mut segments = Vec::new();
        for q in p.into_inner() {
            match q.as_rule() {
                Rule::name => segments.push(self.ident(&q)),
                Rule::node_number => {
                    let (n, s) = self.node_number(&q);
                    segments.push(Ident {
                        name: format!("#{n}"),
                        span: s,
                    });
                }
                _ => {}
            }
        }
        Path { segments, span }
    }
}

pub(super) fn dummy_ident(span: Span) -> Ident {
    Ident {
        name: String::new(),
        span,
    }
}

fn dummy_path(span: Span) -> Path {
    Path {
        segments: Vec::new(),
        span,
    }
}

pub(super) fn dummy_expr(span: Span) -> Expr {
    Expr {
        kind: ExprKind::Bool(false),
        span,
    }
}

/// Resolves the escapes of a string literal's inside (`\"`, `\\`, `\n`, `\t`).
pub fn unescape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut chars = s.chars();
    while let Some(c) = chars.next() {
        if c == '\\' {
            match chars.next() {
                Some('n') => out.push('\n'),
                Some('t') => out.push('\t'),
                Some(other) => out.push(other),
                None => {}
            }
        } else {
            out.push(c);
        }
    }
    out
}
