//! The typed syntax tree of the grasp language. Every node carries the byte span it came from.
//!
//! One tree for every file kind (taxonomy, rules, facts, problems, cases): a file is a list of
//! items, and which items a file holds decides what it is. Spans are byte offsets into the file's
//! text; a `FileId` names the file in a `SourceMap` (see `dsl::source`).
//!
//! Equality: `PartialEq` compares spans too. To compare meaning (the formatter's round trip), use
//! [`SourceFile::strip_spans`] on both sides first.

use serde::Serialize;
use units::{Quantity, ResolvedUnit, UnitError, resolve_unit};

/// Byte range `[start, end)` in one file.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct Span {
    /// First byte.
    pub start: usize,
    /// One past the last byte.
    pub end: usize,
}

impl Span {
    /// The empty span at offset 0, for nodes built without a source (tests, defaults).
    pub const DUMMY: Span = Span { start: 0, end: 0 };
    /// The bytes `start .. end`.
    pub fn new(start: usize, end: usize) -> Span {
        Span { start, end }
    }
    /// The smallest span covering both.
    pub fn to(self, other: Span) -> Span {
        Span::new(self.start.min(other.start), self.end.max(other.end))
    }
    /// Its length in bytes.
    pub fn len(&self) -> usize {
        self.end.saturating_sub(self.start)
    }
    /// True for an empty span.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// A name as written, with its span.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Ident {
    /// The name as written.
    pub name: String,
    /// Where it is written.
    pub span: Span,
}

/// A dotted name: `object.mass`, `cutkosky.precision`, `planner.weight.com_distance`, `low`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Path {
    /// The names between the dots, in order.
    pub segments: Vec<Ident>,
    /// The whole dotted name.
    pub span: Span,
}

impl Path {
    /// `a.b.c`
    pub fn dotted(&self) -> String {
        self.segments
            .iter()
            .map(|s| s.name.as_str())
            .collect::<Vec<_>>()
            .join(".")
    }
}

/// A string literal; `value` has escapes resolved.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StrLit {
    /// The text with escapes resolved.
    pub value: String,
    /// The literal, quotes included.
    pub span: Span,
}

/// A comment, kept so the formatter loses none. `text` includes the delimiters (`// ...`, `/* */`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Comment {
    /// The comment's text, delimiters included.
    pub text: String,
    /// Where it is written.
    pub span: Span,
    /// True for a block comment `/* ... */`.
    pub block: bool,
}

/// One parsed file.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SourceFile {
    /// The top-level declarations, in source order.
    pub items: Vec<Item>,
    /// Every comment in the file, in source order.
    pub comments: Vec<Comment>,
    /// The whole file.
    pub span: Span,
}

/// A top-level declaration.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum Item {
    /// `taxonomy cutkosky "..." { ... }`
    Taxonomy(TaxonomyDecl),
    /// `rule name "rationale" when ... then ... end`
    Rule(RuleDecl),
    /// `object`, `task`, `hand`, `scene`, `material` blocks, or a bare reference `hand human`.
    Entity(EntityDecl),
    /// `slots object "..." { mass: mass "..." ... }`: the schema of an entity kind.
    Slots(SlotsDecl),
    /// `friction graspit "..." { metal, metal: 0.2 ... }`
    Friction(FrictionDecl),
    /// `case "..." { ... }`
    Case(CaseDecl),
    /// A block the parser could not read; its diagnostic was reported. Kept so that later
    /// passes can skip it and still check the rest of the file.
    Error(Span),
}

impl Item {
    /// Where the item is written.
    pub fn span(&self) -> Span {
        match self {
            Item::Taxonomy(t) => t.span,
            Item::Rule(r) => r.span,
            Item::Entity(e) => e.span,
            Item::Slots(s) => s.span,
            Item::Friction(f) => f.span,
            Item::Case(c) => c.span,
            Item::Error(s) => *s,
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Taxonomy

/// `taxonomy cutkosky "Cutkosky (1989) ..." { node grasp { ... } }`
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TaxonomyDecl {
    /// The taxonomy's name: `cutkosky`, `feix`.
    pub name: Ident,
    /// The description string after the name.
    pub doc: Option<StrLit>,
    /// Usually one root node.
    pub nodes: Vec<NodeDecl>,
    /// The whole block.
    pub span: Span,
}

/// How a taxonomy node was declared.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum NodeKeyword {
    /// `node`: an internal (or unnumbered) node.
    Node,
    /// `grasp`: a leaf that is a grasp type, usually numbered.
    Grasp,
}

/// `node power "Power" { side: power  node prehensile { ... } }` or
/// `grasp large_diameter #1 "Large Diameter" { thumb: abducted }`
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NodeDecl {
    /// `node` or `grasp`.
    pub keyword: NodeKeyword,
    /// The identifier, unique within the taxonomy.
    pub name: Ident,
    /// `node x under cutkosky.power { ... }` at a taxonomy's top level attaches the node to a
    /// parent declared elsewhere (possibly in another file); this is how files extend a taxonomy,
    /// and why the checker must look for cycles.
    pub under: Option<Path>,
    /// `#1`
    pub number: Option<(u32, Span)>,
    /// Display label, e.g. "Large Diameter".
    pub label: Option<StrLit>,
    /// Attributes (`side: power`, `description: "..."`), in source order.
    pub props: Vec<Property>,
    /// Nodes declared inside the braces.
    pub children: Vec<NodeDecl>,
    /// The whole declaration.
    pub span: Span,
}

// ---------------------------------------------------------------------------------------------
// Rules

/// ```text
/// rule precision_for_dexterous_work "rationale ..." salience 10
/// when
///   task.dexterity > 75%
/// then
///   suggest cutkosky.precision cf 0.8
/// end
/// ```
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RuleDecl {
    /// The rule's name, unique in the knowledge base.
    pub name: Ident,
    /// The rationale, naming its source. Required by the checker (a warning when absent).
    pub rationale: Option<StrLit>,
    /// `salience 10`: the rule's priority among the rules ready to fire.
    pub salience: Option<(i64, Span)>,
    /// The `when` part, all of which must hold.
    pub conditions: Vec<Condition>,
    /// The `then` part, run in order.
    pub actions: Vec<Action>,
    /// From `rule` to `end`.
    pub span: Span,
}

/// One line of a rule's `when` part.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum Condition {
    /// A boolean expression: `task.dexterity > 75%`, `object.fragile`, `count(pairs) > 0`.
    Test(Expr),
    /// `pairs = face_pairs(object, max_width: hand.max_opening)`: binds a name for later
    /// conditions and actions. Fails (the rule does not match) if the value is unknown.
    Bind {
        /// The name bound.
        name: Ident,
        /// Its value.
        value: Expr,
        /// The whole binding.
        span: Span,
    },
    /// `exists obstacle o where o.height > object.height`, or `not exists obstacle`.
    Exists(ExistsCond),
}

impl Condition {
    /// Where the condition is written.
    pub fn span(&self) -> Span {
        match self {
            Condition::Test(e) => e.span,
            Condition::Bind { span, .. } => *span,
            Condition::Exists(x) => x.span,
        }
    }
}

/// `[not] exists KIND [NAME] [where FILTER]`: whether some entity of a kind matches.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ExistsCond {
    /// `not exists ...`
    pub negated: bool,
    /// The entity kind: `obstacle`, `material`, ...
    pub kind: Ident,
    /// The name the entity is bound to inside `filter` (defaults to the kind's name).
    pub binding: Option<Ident>,
    /// What the entity must satisfy (`where ...`); none means any entity of the kind.
    pub filter: Option<Expr>,
    /// The whole condition.
    pub span: Span,
}

/// One line of a rule's `then` part.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum Action {
    /// `derive object.jaw_graspable = true`
    Derive {
        /// The fact set: `ENTITY.SLOT`.
        target: Path,
        /// Its value.
        value: Expr,
        /// The whole action.
        span: Span,
    },
    /// `suggest cutkosky.precision cf 0.8` (cf in [-1, 1]; negative is evidence against).
    Suggest {
        /// The grasp or branch: `cutkosky.precision`.
        node: Path,
        /// The certainty factor.
        cf: Expr,
        /// The whole action.
        span: Span,
    },
    /// `rule_out cutkosky.precision`
    RuleOut {
        /// The grasp or branch excluded.
        node: Path,
        /// The whole action.
        span: Span,
    },
    /// `set planner.safety_factor = 2`
    Set {
        /// The planner parameter: `planner.NAME`.
        target: Path,
        /// Its value.
        value: Expr,
        /// The whole action.
        span: Span,
    },
    /// `note "the part is heavy: {object.mass}"` (`{path}` is replaced by the value).
    Note {
        /// The text, with `{path}` placeholders.
        text: StrLit,
        /// The whole action.
        span: Span,
    },
}

impl Action {
    /// Where the action is written.
    pub fn span(&self) -> Span {
        match self {
            Action::Derive { span, .. }
            | Action::Suggest { span, .. }
            | Action::RuleOut { span, .. }
            | Action::Set { span, .. }
            | Action::Note { span, .. } => *span,
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Entities, slots, friction

/// The keyword of an entity block.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub enum EntityKind {
    /// `object`: the part to grasp.
    Object,
    /// `task`: what the grasp is for.
    Task,
    /// `hand`: the gripper or the human hand.
    Hand,
    /// `scene`: the support and the obstacles.
    Scene,
    /// `material`: a material's properties.
    Material,
}

impl EntityKind {
    /// The keyword as written: `object`, `task`, ...
    pub fn keyword(self) -> &'static str {
        match self {
            EntityKind::Object => "object",
            EntityKind::Task => "task",
            EntityKind::Hand => "hand",
            EntityKind::Scene => "scene",
            EntityKind::Material => "material",
        }
    }
}

/// `object mug "a ceramic mug" { mesh "mug.obj"  scale 1 mm  mass 350 g  material ceramic }`,
/// `hand robotiq_2f85 { ... }`, or a reference with no body: `hand human`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EntityDecl {
    /// Which kind of entity.
    pub kind: EntityKind,
    /// Its name.
    pub name: Ident,
    /// The description string after the name.
    pub doc: Option<StrLit>,
    /// `None` for a bare reference (`hand human`): the entity comes from a library.
    pub body: Option<Vec<Property>>,
    /// The whole block.
    pub span: Span,
}

/// One property in a block:
/// - `key: expr`                         (`dexterity: 40%`)
/// - `key expr`                          (`mass 350 g`, `material ceramic`; keyword keys only)
/// - `key label: expr`                   (`obstacle wall: box(size: [...], at: [...])`)
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Property {
    /// The slot or keyword: `mass`, `dexterity`.
    pub key: Ident,
    /// The name in `key label: expr` (`obstacle wall: ...`).
    pub label: Option<Ident>,
    /// The value.
    pub value: Expr,
    /// Whether a `:` was written (the formatter keeps the author's choice for keyword keys).
    pub colon: bool,
    /// The whole property.
    pub span: Span,
}

/// `slots object "Facts about the object" { mass: mass "total mass"  fragile: bool }`
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SlotsDecl {
    /// The entity kind whose slots these are: `object`, `task`, ...
    pub kind: Ident,
    /// The description string.
    pub doc: Option<StrLit>,
    /// The slots, in source order.
    pub slots: Vec<SlotDecl>,
    /// The whole block.
    pub span: Span,
}

/// `mass: mass "total mass"`; the type is an expression the checker reads: a dimension name
/// (`length`, `force`, ...), `bool`, `symbol`, `string`, `node`, `list(T)`, `range(T)`,
/// `one_of(low, medium, high)`, `any`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SlotDecl {
    /// The slot's name.
    pub name: Ident,
    /// Its type, as an expression.
    pub ty: Expr,
    /// What the slot means, shown in explanations.
    pub doc: Option<StrLit>,
    /// The whole declaration.
    pub span: Span,
}

/// `friction graspit "GraspIt! table" { metal, metal: 0.2  rubber, glass: 1.0 }`
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FrictionDecl {
    /// The table's name.
    pub name: Ident,
    /// The description string (its source).
    pub doc: Option<StrLit>,
    /// The pairs, in source order.
    pub pairs: Vec<FrictionPair>,
    /// The whole block.
    pub span: Span,
}

/// `metal, rubber: 1.0`: the friction coefficient of two materials (either order).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FrictionPair {
    /// The first material.
    pub a: Ident,
    /// The second material.
    pub b: Ident,
    /// The static friction coefficient.
    pub mu: Expr,
    /// The whole pair.
    pub span: Span,
}

// ---------------------------------------------------------------------------------------------
// Regression cases

/// ```text
/// case "hammer for pounding" {
///   object hammer { shape cylinder(diameter: 32 mm, length: 250 mm)  mass 450 g }
///   task pound { force: high  dexterity: 10% }
///   hand human
///   expect grasp cutkosky.medium_wrap
/// }
/// ```
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CaseDecl {
    /// The case's title.
    pub name: StrLit,
    /// The problem: entity blocks and references, as in a `.grasp` file.
    pub entities: Vec<EntityDecl>,
    /// What the run must show.
    pub expects: Vec<Expect>,
    /// The whole block.
    pub span: Span,
}

/// One `expect` line of a case.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Expect {
    /// What is expected.
    pub kind: ExpectKind,
    /// The whole line.
    pub span: Span,
}

/// What an `expect` line checks.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum ExpectKind {
    /// `expect grasp cutkosky.medium_wrap`: the chosen grasp.
    Grasp(Path),
    /// `expect top 3 contains cutkosky.large_diameter`
    TopK {
        /// How many of the ranked grasps to look at, and where it is written.
        k: (u32, Span),
        /// The grasp that must be among them.
        node: Path,
    },
    /// `expect fired long_prismatic_is_wrapped` / `expect not fired r`
    Fired {
        /// The rule.
        rule: Ident,
        /// `expect not fired`: the rule must not fire.
        negated: bool,
    },
    /// `expect belief cutkosky.medium_wrap in 0.5 .. 0.9`
    Belief {
        /// The grasp.
        node: Path,
        /// The range its belief must fall in.
        range: Expr,
    },
    /// `expect excluded cutkosky.precision` / `expect not excluded ...`
    Excluded {
        /// The grasp.
        node: Path,
        /// `expect not excluded`: the grasp must stay possible.
        negated: bool,
    },
    /// `expect explanation mentions "object.length"`: the explanation of the choice.
    Mentions {
        /// The text the explanation must contain.
        text: StrLit,
    },
    /// `expect why_not cutkosky.precision mentions "heavy_part"`
    WhyNotMentions {
        /// The grasp not chosen.
        node: Path,
        /// The text its why-not must contain.
        text: StrLit,
    },
    /// `expect fact object.shape_class == cylinder`: a fact after inference.
    Fact(Expr),
    /// `expect status no_grasp`: for problems that go through the planner.
    Status(Ident),
}

// ---------------------------------------------------------------------------------------------
// Expressions

/// An expression with its span.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Expr {
    /// What it is.
    pub kind: ExprKind,
    /// The whole expression.
    pub span: Span,
}

impl Expr {
    /// Binding power of the expression's top, loosest lowest as in the grammar: a binary
    /// operator's [`BinaryOp::precedence`], 3 for `not`, 5 for a range `..`, 8 for unary `-`,
    /// 9 for an atom (literal, path, call, list, member). Printers parenthesize an operand
    /// whose precedence is below its context's.
    pub fn precedence(&self) -> u8 {
        match &self.kind {
            ExprKind::Binary { op, .. } => op.precedence(),
            ExprKind::Range { .. } => 5,
            ExprKind::Unary {
                op: UnaryOp::Not, ..
            } => 3,
            ExprKind::Unary {
                op: UnaryOp::Neg, ..
            } => 8,
            _ => 9,
        }
    }
}

/// One term of a unit: `m`, `s^2`; `exponent` is negative after `/`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct UnitTerm {
    /// The unit symbol: `m`, `kg`, `%`.
    pub symbol: String,
    /// Its power, negative after `/`: `s^2` in `m/s^2` is -2.
    pub exponent: i8,
    /// Where the term is written.
    pub span: Span,
}

/// A unit as written: `mm`, `N*m`, `m/s^2`, `%`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct UnitExpr {
    /// The factors, in source order.
    pub terms: Vec<UnitTerm>,
    /// The whole unit.
    pub span: Span,
}

impl UnitExpr {
    /// The unit as the formatter prints it: `N*m`, `m/s^2`, `kg/m^3`, `s^-1`. It parses back
    /// to the same terms.
    pub fn canonical(&self) -> String {
        let mut out = String::new();
        for (i, t) in self.terms.iter().enumerate() {
            // After the first term a negative exponent is written with `/`; `-128` has no
            // positive counterpart in `i8`, so it keeps its sign.
            let divide = i > 0 && t.exponent < 0 && t.exponent != i8::MIN;
            if i > 0 {
                out.push(if divide { '/' } else { '*' });
            }
            out.push_str(&t.symbol);
            let e = if divide {
                i16::from(t.exponent).abs()
            } else {
                i16::from(t.exponent)
            };
            if e != 1 {
                out.push('^');
                out.push_str(&e.to_string());
            }
        }
        out
    }

    /// The unit's dimension and factor to SI, from the unit table: `N*m` is a torque with
    /// factor 1, `g` a mass with factor 1e-3. An unknown symbol or a `%` in a compound names
    /// the offending term by its index in [`UnitExpr::terms`].
    pub fn resolve(&self) -> Result<ResolvedUnit, UnitError> {
        let terms: Vec<(&str, i8)> = self
            .terms
            .iter()
            .map(|t| (t.symbol.as_str(), t.exponent))
            .collect();
        resolve_unit(&terms)
    }
}

/// The quantity, in SI, that a number literal denotes: `350 g` is 0.35 kg, `5 mm` is 0.005 m,
/// and a number with no unit is dimensionless. The one place a written unit becomes a value:
/// the checker, the compiler, constant evaluation and taxonomy attributes all read literals
/// through it, so they cannot disagree on a factor.
pub fn literal_quantity(value: f64, unit: Option<&UnitExpr>) -> Result<Quantity, UnitError> {
    match unit {
        None => Ok(Quantity::scalar(value)),
        Some(u) => {
            let r = u.resolve()?;
            Ok(Quantity::new(value * r.factor, r.dim))
        }
    }
}

/// A prefix operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum UnaryOp {
    /// `-x`
    Neg,
    /// `not x`
    Not,
}

/// An infix operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum BinaryOp {
    /// `or`
    Or,
    /// `and`
    And,
    /// `==`
    Eq,
    /// `!=`
    Ne,
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
    /// `x in [a, b]`, `x in 0 mm .. 85 mm`, `node in hand.realises`
    In,
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
}

impl BinaryOp {
    /// The operator as written: `or`, `==`, `+`.
    pub fn symbol(self) -> &'static str {
        match self {
            BinaryOp::Or => "or",
            BinaryOp::And => "and",
            BinaryOp::Eq => "==",
            BinaryOp::Ne => "!=",
            BinaryOp::Lt => "<",
            BinaryOp::Le => "<=",
            BinaryOp::Gt => ">",
            BinaryOp::Ge => ">=",
            BinaryOp::In => "in",
            BinaryOp::Add => "+",
            BinaryOp::Sub => "-",
            BinaryOp::Mul => "*",
            BinaryOp::Div => "/",
        }
    }

    /// Binding power, loosest first: or < and < comparison/in < range < + - < * /.
    /// (`not` binds tighter than `and`, looser than comparisons; unary `-` tightest.)
    pub fn precedence(self) -> u8 {
        match self {
            BinaryOp::Or => 1,
            BinaryOp::And => 2,
            BinaryOp::Eq
            | BinaryOp::Ne
            | BinaryOp::Lt
            | BinaryOp::Le
            | BinaryOp::Gt
            | BinaryOp::Ge
            | BinaryOp::In => 4,
            BinaryOp::Add | BinaryOp::Sub => 6,
            BinaryOp::Mul | BinaryOp::Div => 7,
        }
    }
}

/// A call argument, positional or named: `face_pairs(object, max_width: 85 mm)`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Arg {
    /// The parameter's name when written `name: value`.
    pub name: Option<Ident>,
    /// The argument.
    pub value: Expr,
    /// The whole argument.
    pub span: Span,
}

/// The forms an expression takes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum ExprKind {
    /// `350 g`, `0.5`, `75%`. `value` is as written (350, not 0.35); resolve with the unit table.
    Number {
        /// The number as written.
        value: f64,
        /// Its unit, if any.
        unit: Option<UnitExpr>,
    },
    /// A string literal, escapes resolved.
    Str(String),
    /// `true` or `false`.
    Bool(bool),
    /// A name or dotted name: `object.mass`, `cutkosky.precision`, `low`, `pairs`.
    Path(Path),
    /// `[a, b, c]`
    List(Vec<Expr>),
    /// `lo .. hi` (inclusive at both ends)
    Range {
        /// The lower end.
        lo: Box<Expr>,
        /// The upper end.
        hi: Box<Expr>,
    },
    /// `-x`, `not x`
    Unary {
        /// The operator.
        op: UnaryOp,
        /// Its operand.
        expr: Box<Expr>,
    },
    /// `a + b`, `x < y`, `p and q`
    Binary {
        /// The operator.
        op: BinaryOp,
        /// The left operand.
        lhs: Box<Expr>,
        /// The right operand.
        rhs: Box<Expr>,
    },
    /// `atan(hand.friction)`, `face_pairs(object, max_width: hand.max_opening)`
    Call {
        /// The function's name.
        func: Ident,
        /// The arguments, in order.
        args: Vec<Arg>,
    },
    /// Member access on something that is not a plain path: `best(pairs).width`.
    Member {
        /// The value whose field is read.
        base: Box<Expr>,
        /// The field.
        field: Ident,
    },
    /// `known(task.lift)`: whether a fact is known; never itself unknown. Written like a call
    /// with one argument; the checker requires the argument to name a fact (`ENTITY.SLOT`).
    Known(Box<Expr>),
    /// `hand.palm[0]`, `f(x)[1]`, `[[1, 2]][0][1]`: the element of a list at a 0-based index
    /// (a dimensionless whole number). Out of range, negative or fractional, it is unknown.
    Index {
        /// The list.
        base: Box<Expr>,
        /// The 0-based index.
        index: Box<Expr>,
    },
}

// ---------------------------------------------------------------------------------------------
// Span stripping, for comparing meaning

/// Resets every span in a tree to `Span::DUMMY` and drops comments, so that two trees can be
/// compared for meaning (the formatter's "tree of output == tree of input" property).
pub trait StripSpans {
    /// Resets this node's spans, and those of everything under it.
    fn strip_spans(&mut self);
}

impl StripSpans for Span {
    fn strip_spans(&mut self) {
        *self = Span::DUMMY;
    }
}

impl<T: StripSpans> StripSpans for Vec<T> {
    fn strip_spans(&mut self) {
        for x in self {
            x.strip_spans();
        }
    }
}

impl<T: StripSpans> StripSpans for Option<T> {
    fn strip_spans(&mut self) {
        if let Some(x) = self {
            x.strip_spans();
        }
    }
}

impl<T: StripSpans> StripSpans for Box<T> {
    fn strip_spans(&mut self) {
        (**self).strip_spans();
    }
}

impl<A: StripSpans, B: StripSpans> StripSpans for (A, B) {
    fn strip_spans(&mut self) {
        self.0.strip_spans();
        self.1.strip_spans();
    }
}

impl StripSpans for u32 {
    fn strip_spans(&mut self) {}
}

impl StripSpans for i64 {
    fn strip_spans(&mut self) {}
}

macro_rules! strip_struct {
    ($t:ty { $($f:ident),* }) => {
        impl StripSpans for $t {
            fn strip_spans(&mut self) {
                $( self.$f.strip_spans(); )*
            }
        }
    };
}

strip_struct!(Ident { span });
strip_struct!(Path { segments, span });
strip_struct!(StrLit { span });
strip_struct!(TaxonomyDecl {
    name,
    doc,
    nodes,
    span
});
strip_struct!(NodeDecl {
    name,
    under,
    number,
    label,
    props,
    children,
    span
});
strip_struct!(RuleDecl {
    name,
    rationale,
    salience,
    conditions,
    actions,
    span
});
strip_struct!(ExistsCond {
    kind,
    binding,
    filter,
    span
});
strip_struct!(EntityDecl {
    name,
    doc,
    body,
    span
});
strip_struct!(Property {
    key,
    label,
    value,
    span
});
strip_struct!(SlotsDecl {
    kind,
    doc,
    slots,
    span
});
strip_struct!(SlotDecl {
    name,
    ty,
    doc,
    span
});
strip_struct!(FrictionDecl {
    name,
    doc,
    pairs,
    span
});
strip_struct!(FrictionPair { a, b, mu, span });
strip_struct!(CaseDecl {
    name,
    entities,
    expects,
    span
});
strip_struct!(Expect { kind, span });
strip_struct!(Expr { kind, span });
strip_struct!(UnitTerm { span });
strip_struct!(UnitExpr { terms, span });
strip_struct!(Arg { name, value, span });

impl StripSpans for SourceFile {
    fn strip_spans(&mut self) {
        self.items.strip_spans();
        self.comments.clear();
        self.span.strip_spans();
    }
}

impl StripSpans for Item {
    fn strip_spans(&mut self) {
        match self {
            Item::Taxonomy(x) => x.strip_spans(),
            Item::Rule(x) => x.strip_spans(),
            Item::Entity(x) => x.strip_spans(),
            Item::Slots(x) => x.strip_spans(),
            Item::Friction(x) => x.strip_spans(),
            Item::Case(x) => x.strip_spans(),
            Item::Error(s) => s.strip_spans(),
        }
    }
}

impl StripSpans for Condition {
    fn strip_spans(&mut self) {
        match self {
            Condition::Test(e) => e.strip_spans(),
            Condition::Bind { name, value, span } => {
                name.strip_spans();
                value.strip_spans();
                span.strip_spans();
            }
            Condition::Exists(x) => x.strip_spans(),
        }
    }
}

impl StripSpans for Action {
    fn strip_spans(&mut self) {
        match self {
            Action::Derive {
                target,
                value,
                span,
            }
            | Action::Set {
                target,
                value,
                span,
            } => {
                target.strip_spans();
                value.strip_spans();
                span.strip_spans();
            }
            Action::Suggest { node, cf, span } => {
                node.strip_spans();
                cf.strip_spans();
                span.strip_spans();
            }
            Action::RuleOut { node, span } => {
                node.strip_spans();
                span.strip_spans();
            }
            Action::Note { text, span } => {
                text.strip_spans();
                span.strip_spans();
            }
        }
    }
}

impl StripSpans for ExpectKind {
    fn strip_spans(&mut self) {
        match self {
            ExpectKind::Grasp(p) => p.strip_spans(),
            ExpectKind::TopK { k, node } => {
                k.strip_spans();
                node.strip_spans();
            }
            ExpectKind::Fired { rule, .. } => rule.strip_spans(),
            ExpectKind::Belief { node, range } => {
                node.strip_spans();
                range.strip_spans();
            }
            ExpectKind::Excluded { node, .. } => node.strip_spans(),
            ExpectKind::Mentions { text } => text.strip_spans(),
            ExpectKind::WhyNotMentions { node, text } => {
                node.strip_spans();
                text.strip_spans();
            }
            ExpectKind::Fact(e) => e.strip_spans(),
            ExpectKind::Status(i) => i.strip_spans(),
        }
    }
}

impl StripSpans for ExprKind {
    fn strip_spans(&mut self) {
        match self {
            ExprKind::Number { unit, .. } => unit.strip_spans(),
            ExprKind::Str(_) | ExprKind::Bool(_) => {}
            ExprKind::Path(p) => p.strip_spans(),
            ExprKind::List(xs) => xs.strip_spans(),
            ExprKind::Range { lo, hi } => {
                lo.strip_spans();
                hi.strip_spans();
            }
            ExprKind::Unary { expr, .. } => expr.strip_spans(),
            ExprKind::Binary { lhs, rhs, .. } => {
                lhs.strip_spans();
                rhs.strip_spans();
            }
            ExprKind::Call { func, args } => {
                func.strip_spans();
                args.strip_spans();
            }
            ExprKind::Member { base, field } => {
                base.strip_spans();
                field.strip_spans();
            }
            ExprKind::Known(arg) => arg.strip_spans(),
            ExprKind::Index { base, index } => {
                base.strip_spans();
                index.strip_spans();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use units::Dim;

    fn unit(terms: &[(&str, i8)]) -> UnitExpr {
        UnitExpr {
            terms: terms
                .iter()
                .map(|(symbol, exponent)| UnitTerm {
                    symbol: (*symbol).to_string(),
                    exponent: *exponent,
                    span: Span::DUMMY,
                })
                .collect(),
            span: Span::DUMMY,
        }
    }

    #[test]
    fn literal_quantity_converts_to_si() {
        // Exactly what `value * factor` gives: 350 * 1e-3 rounds to 0.35000000000000003.
        assert_eq!(
            literal_quantity(350.0, Some(&unit(&[("g", 1)]))),
            Ok(Quantity::new(350.0 * 1e-3, Dim::MASS))
        );
        let torque = literal_quantity(2.0, Some(&unit(&[("N", 1), ("mm", 1)]))).unwrap();
        assert_eq!(torque.dim, Dim::TORQUE);
        assert!((torque.value - 2e-3).abs() < 1e-15);
        let accel = literal_quantity(3.0, Some(&unit(&[("m", 1), ("s", -2)]))).unwrap();
        assert_eq!(accel.dim, Dim::ACCELERATION);
        assert_eq!(accel.value, 3.0);
        assert_eq!(literal_quantity(7.0, None), Ok(Quantity::scalar(7.0)));
        assert_eq!(
            literal_quantity(50.0, Some(&unit(&[("%", 1)]))),
            Ok(Quantity::scalar(0.5))
        );
    }

    #[test]
    fn literal_quantity_names_the_bad_term() {
        assert_eq!(
            literal_quantity(1.0, Some(&unit(&[("N", 1), ("furlong", 1)]))),
            Err(UnitError::Unknown {
                index: 1,
                symbol: "furlong".to_string()
            })
        );
        assert_eq!(
            literal_quantity(1.0, Some(&unit(&[("%", 1), ("m", 1)]))),
            Err(UnitError::PercentCompound { index: 0 })
        );
    }
}
