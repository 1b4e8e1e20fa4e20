//! Straight-line code for a set of outputs: one binding per shared node, single-use
//! nodes inlined into their user while the line stays short, outputs assigned last.
//!
//! The program (which nodes are bound, in which order, which are inlined where) is
//! language-neutral and identical for every back-end; only the spelling of literals,
//! `sin`/`cos` calls and statements depends on the [`Dialect`]. So the Rust module and
//! the C99 source evaluate the same operations in the same order.

use std::collections::{BTreeMap, BTreeSet};

use symbolic::{Expr, ExprMap, Graph, Node, OpCount};

use super::chunking::value_names;
use super::float_literal::{c_float_literal, float_literal};

/// Longest inlined expression text; longer ones are bound to a `let`. Keeps every
/// emitted line well under rustfmt's 100 columns, so rustfmt leaves it alone.
const INLINE_LIMIT: usize = 64;

/// The C99 source's static sine-cosine routine (the same operations as
/// `robot_model::sin_cos`; `_sin`/`_cos` suffixed for one of the pair).
pub(crate) const SIN_COS_C: &str = "codegen_sin_cos";

/// The language a body is spelled in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Dialect {
    /// Rust: `let x = …;`, `robot_model::sin_cos(a).0`, `let (s, c) = robot_model::sin_cos(a);`.
    Rust,
    /// C99: `const double x = …;`, `sin(a)`, literals `NAN`/`INFINITY` of `<math.h>`.
    C,
}

/// One statement of a straight-line body, before it is spelled in a [`Dialect`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Statement {
    /// A new immutable value `name = value`.
    Let { name: String, value: String },
    /// The sine and cosine of one (atomic) argument.
    SinCos {
        sine: String,
        cosine: String,
        arg: String,
    },
    /// The sines and cosines of up to [`SIN_COS_GROUP`] arguments (inputs, or values of
    /// the inputs alone whose `let`s precede the group) from one
    /// `robot_model::sin_cos_n` call (Rust only, made by [`group_sin_cos`]): pair `k` is
    /// (sin, cos) of `args[k]`, bit for bit what [`Statement::SinCos`] gives.
    SinCosGroup {
        /// Distinguishes the groups of one body (`sin_q{group}`, `cos_q{group}`).
        group: usize,
        /// (sine, cosine) names, one pair per argument.
        pairs: Vec<(String, String)>,
        /// Per pair, the derivation step it was computed in when that is not the step of
        /// the statements around the group (written as a comment above the pair).
        labels: Vec<Option<String>>,
        /// The arguments joined by ", " (the text the statement reads).
        args: String,
    },
    /// An output assignment `target = value`.
    Write { target: String, value: String },
    /// A value defined in an earlier part, read back from the scratch array.
    Load { name: String, slot: usize },
    /// A value needed by a later part, saved in the scratch array.
    Store { name: String, slot: usize },
    /// A comment naming the derivation step (body and term) the next statements compute.
    Comment { text: String },
}

impl Statement {
    /// The names this statement defines.
    pub(crate) fn defined_names(&self) -> Vec<&str> {
        match self {
            Statement::Let { name, .. } | Statement::Load { name, .. } => vec![name],
            Statement::SinCos { sine, cosine, .. } => vec![sine, cosine],
            Statement::SinCosGroup { pairs, .. } => pairs
                .iter()
                .flat_map(|(sine, cosine)| [sine.as_str(), cosine.as_str()])
                .collect(),
            Statement::Write { .. } | Statement::Store { .. } | Statement::Comment { .. } => {
                Vec::new()
            }
        }
    }

    /// The expression text this statement reads.
    pub(crate) fn read_text(&self) -> &str {
        match self {
            Statement::Let { value, .. } | Statement::Write { value, .. } => value,
            Statement::SinCos { arg, .. } => arg,
            Statement::SinCosGroup { args, .. } => args,
            Statement::Load { .. } | Statement::Comment { .. } => "",
            Statement::Store { name, .. } => name,
        }
    }

    /// The statement in `dialect`, without indentation.
    pub(crate) fn render(&self, dialect: Dialect) -> String {
        match (self, dialect) {
            (Statement::Let { name, value }, Dialect::Rust) => format!("let {name} = {value};"),
            (Statement::Let { name, value }, Dialect::C) => {
                format!("const double {name} = {value};")
            }
            (Statement::SinCos { sine, cosine, arg }, Dialect::Rust) => {
                format!("let ({sine}, {cosine}) = robot_model::sin_cos({arg});")
            }
            (Statement::SinCos { sine, cosine, arg }, Dialect::C) => {
                format!("double {sine}, {cosine}; {SIN_COS_C}({arg}, &{sine}, &{cosine});")
            }
            (
                Statement::SinCosGroup {
                    group,
                    pairs,
                    labels,
                    args,
                },
                Dialect::Rust,
            ) => {
                let mut text =
                    format!("let (sin_q{group}, cos_q{group}) = robot_model::sin_cos_n([{args}]);");
                for (k, (sine, cosine)) in pairs.iter().enumerate() {
                    if let Some(Some(label)) = labels.get(k) {
                        text.push_str(&format!("\n    // {label}"));
                    }
                    text.push_str(&format!(
                        "\n    let ({sine}, {cosine}) = (sin_q{group}[{k}], cos_q{group}[{k}]);"
                    ));
                }
                text
            }
            (Statement::SinCosGroup { pairs, args, .. }, Dialect::C) => pairs
                .iter()
                .zip(args.split(", "))
                .map(|((sine, cosine), arg)| {
                    format!("double {sine}, {cosine}; {SIN_COS_C}({arg}, &{sine}, &{cosine});")
                })
                .collect::<Vec<_>>()
                .join("\n    "),
            (Statement::Write { target, value }, _) => format!("{target} = {value};"),
            (Statement::Load { name, slot }, Dialect::Rust) => format!("let {name} = w[{slot}];"),
            (Statement::Load { name, slot }, Dialect::C) => {
                format!("const double {name} = w[{slot}];")
            }
            (Statement::Store { name, slot }, _) => format!("w[{slot}] = {name};"),
            (Statement::Comment { text }, Dialect::Rust) => format!("// {text}"),
            (Statement::Comment { text }, Dialect::C) => format!("/* {text} */"),
        }
    }
}

/// Width of the group's call line without its arguments:
/// `    let (sin_qG, cos_qG) = robot_model::sin_cos_n([…]);` with a two-digit G.
const SIN_COS_GROUP_LINE: usize = 4 + "let (sin_q00, cos_q00) = robot_model::sin_cos_n([]);".len();

/// The members (statement indices, with their argument texts) cut into groups whose
/// call line fits rustfmt's 100 columns; a full group has an even size (the two lanes of
/// `robot_model::sin_cos_n`), a lone last member is left out (it gains nothing).
fn sin_cos_groups(members: &[(usize, &str)]) -> Vec<Vec<usize>> {
    let mut groups: Vec<Vec<usize>> = Vec::new();
    let mut rest = members;
    while rest.len() >= 2 {
        let mut width = SIN_COS_GROUP_LINE;
        let mut size = 0;
        for (k, (_, arg)) in rest.iter().enumerate() {
            let added = arg.len() + if k > 0 { 2 } else { 0 };
            if width + added > super::rustfmt_layout::MAX_WIDTH {
                break;
            }
            width += added;
            size += 1;
        }
        if size < rest.len() && size % 2 == 1 && size > 1 {
            size -= 1;
        }
        if size < 2 {
            break;
        }
        groups.push(rest[..size].iter().map(|(index, _)| *index).collect());
        rest = &rest[size..];
    }
    groups
}

/// Replaces the [`Statement::SinCos`] of the body's inputs (arguments no statement
/// defines, such as `q[3]`) and of values of the inputs alone that only their sin/cos
/// reads (such as `q[3] + θ`, whose `let` moves to just before the group) by
/// [`Statement::SinCosGroup`]s, in their order, each where its first member was:
/// `robot_model::sin_cos_n` computes two joints at a time with the same operations, so
/// every value is unchanged. For the Rust back-end only; the C source keeps one call per
/// joint.
pub(crate) fn group_sin_cos(body: &mut StraightLineBody) {
    let defined: BTreeSet<String> = body
        .lets
        .iter()
        .flat_map(|s| s.defined_names().into_iter().map(str::to_owned))
        .collect();
    // An argument computed from inputs alone and read by its sin_cos only, such as a
    // joint's q + θ: its `let` moves to just before the group, which then takes it.
    let mut reads: BTreeMap<&str, usize> = BTreeMap::new();
    for statement in body.lets.iter().chain(&body.writes) {
        for name in value_names(statement.read_text()) {
            *reads.entry(name).or_insert(0) += 1;
        }
    }
    let from_inputs: BTreeMap<&str, usize> = body
        .lets
        .iter()
        .enumerate()
        .filter_map(|(index, statement)| match statement {
            Statement::Let { name, value }
                if value_names(value).next().is_none() && reads.get(name.as_str()) == Some(&1) =>
            {
                Some((name.as_str(), index))
            }
            _ => None,
        })
        .collect();
    // Member statement index → index of the `let` of its argument, when it moves.
    let mut argument_lets: BTreeMap<usize, usize> = BTreeMap::new();
    let candidates: Vec<(usize, &str)> = body
        .lets
        .iter()
        .enumerate()
        .filter_map(|(index, statement)| match statement {
            Statement::SinCos { arg, .. } if !defined.contains(arg) => Some((index, arg.as_str())),
            Statement::SinCos { arg, .. } => {
                argument_lets.insert(index, *from_inputs.get(arg.as_str())?);
                Some((index, arg.as_str()))
            }
            _ => None,
        })
        .collect();
    let chunks = sin_cos_groups(&candidates);
    if chunks.is_empty() {
        return;
    }
    let members: Vec<usize> = chunks.iter().flatten().copied().collect();
    let moved_lets: BTreeSet<usize> = members
        .iter()
        .filter_map(|member| argument_lets.get(member).copied())
        .collect();
    // Per group (at its first member): the moved `let`s, then the group statement.
    let mut groups: BTreeMap<usize, Vec<Statement>> = BTreeMap::new();
    for (group, chunk) in chunks.iter().enumerate() {
        let mut statements = Vec::with_capacity(chunk.len() + 1);
        let mut pairs = Vec::with_capacity(chunk.len());
        let mut labels = Vec::with_capacity(chunk.len());
        let mut args = Vec::with_capacity(chunk.len());
        for (k, &index) in chunk.iter().enumerate() {
            if let Statement::SinCos { sine, cosine, arg } = &body.lets[index] {
                pairs.push((sine.clone(), cosine.clone()));
                args.push(arg.clone());
            }
            // The statement in front of the pair's own (or its argument's) statement.
            let first = argument_lets.get(&index).copied().unwrap_or(index);
            if let Some(&let_index) = argument_lets.get(&index) {
                statements.push(body.lets[let_index].clone());
            }
            // The first pair stays under the comment in front of the group.
            let label = match first.checked_sub(1).map(|i| &body.lets[i]) {
                Some(Statement::Comment { text }) if k > 0 => Some(text.clone()),
                _ => None,
            };
            labels.push(label);
        }
        statements.push(Statement::SinCosGroup {
            group,
            pairs,
            labels,
            args: args.join(", "),
        });
        groups.insert(chunk[0], statements);
    }
    let members: BTreeSet<usize> = members.into_iter().collect();
    let lets = std::mem::take(&mut body.lets);
    let moved: Vec<Statement> = lets
        .into_iter()
        .enumerate()
        .flat_map(|(index, statement)| match groups.remove(&index) {
            Some(group) => group,
            None if members.contains(&index) || moved_lets.contains(&index) => Vec::new(),
            None => vec![statement],
        })
        .collect();
    // A comment whose statements all moved into a group now heads nothing: drop it.
    let mut kept: Vec<Statement> = Vec::with_capacity(moved.len());
    for statement in moved {
        if matches!(statement, Statement::Comment { .. })
            && matches!(kept.last(), Some(Statement::Comment { .. }))
        {
            kept.pop();
        }
        kept.push(statement);
    }
    if matches!(kept.last(), Some(Statement::Comment { .. })) {
        kept.pop();
    }
    body.lets = kept;
}

/// `label` as the text of a one-line comment in Rust and C (no line breaks, no `*/`).
fn comment_safe(label: &str) -> String {
    label.replace(['\n', '\r'], " ").replace("*/", "* /")
}

/// Binding strength of an expression's outermost operator (Rust precedence).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Precedence {
    /// `a + b`, `a - b`.
    Additive,
    /// `a * b`, `a / b`.
    Multiplicative,
    /// `-a` (also negative literals).
    Unary,
    /// Names, literals, indexing and method calls.
    Atom,
}

/// How a scheduled node is written where it is used.
#[derive(Clone, Debug)]
struct Rendered {
    code: String,
    precedence: Precedence,
    /// Whether `code` is a name, a literal or a variable (never re-bound).
    atomic: bool,
}

impl Rendered {
    fn atom(code: String) -> Self {
        Rendered {
            code,
            precedence: Precedence::Atom,
            atomic: true,
        }
    }

    /// The code as an operand needing at least `min` precedence.
    fn operand(&self, min: Precedence) -> String {
        if self.precedence >= min {
            self.code.clone()
        } else {
            format!("({})", self.code)
        }
    }
}

/// The body of one generated function.
#[derive(Clone, Debug, Default)]
pub(crate) struct StraightLineBody {
    /// Bindings ([`Statement::Let`], [`Statement::SinCos`]) in order.
    pub lets: Vec<Statement>,
    /// Output assignments ([`Statement::Write`]), after all `lets`.
    pub writes: Vec<Statement>,
    /// Operations executed by the statements.
    pub op_count: OpCount,
    /// Names of the variables read, sorted.
    pub variables: BTreeSet<String>,
}

/// Emits statements computing `outputs` (pairs of assignment target and expression),
/// spelling expressions in `dialect`.
///
/// Nodes are visited in topological (id) order; a node read more than once, or whose
/// inlined text would exceed [`INLINE_LIMIT`], gets `let xK = …;`. A `sin` and `cos`
/// of the same argument become one [`Statement::SinCos`]. Every expression handle must
/// belong to `graph` (checked by the caller).
pub(crate) fn straight_line_body(
    graph: &Graph,
    outputs: &[(String, Expr)],
    dialect: Dialect,
) -> StraightLineBody {
    let roots: Vec<Expr> = outputs.iter().map(|(_, e)| *e).collect();
    let schedule = graph.schedule(&roots);
    let mut emitter = Emitter {
        graph,
        dialect,
        rendered: ExprMap::default(),
        statements: Vec::new(),
        next_name: 0,
        variables: BTreeSet::new(),
        section: None,
        written_section: None,
    };
    emitter.rendered.reserve(schedule.order().len());
    for &expr in schedule.order() {
        if emitter.rendered.contains_key(&expr) {
            continue; // the cosine half of an already emitted sin_cos
        }
        emitter.section = graph.section_of(expr);
        let rendered = emitter.render(expr, &schedule);
        let rendered = if rendered.atomic {
            rendered
        } else if schedule.use_count(expr) > 1 || rendered.code.len() > INLINE_LIMIT {
            emitter.bind(rendered)
        } else {
            rendered
        };
        emitter.rendered.insert(expr, rendered);
    }
    let writes = outputs
        .iter()
        .map(|(target, expr)| Statement::Write {
            target: target.clone(),
            value: emitter.rendered_of(*expr).code.clone(),
        })
        .collect();
    StraightLineBody {
        lets: emitter.statements,
        writes,
        op_count: schedule.op_count(),
        variables: emitter.variables,
    }
}

struct Emitter<'g> {
    graph: &'g Graph,
    dialect: Dialect,
    rendered: ExprMap<Rendered>,
    statements: Vec<Statement>,
    next_name: usize,
    variables: BTreeSet<String>,
    /// The derivation step of the node being emitted.
    section: Option<&'g str>,
    /// The step named by the last comment written.
    written_section: Option<&'g str>,
}

impl<'g> Emitter<'g> {
    fn fresh_name(&mut self) -> String {
        let name = format!("x{}", self.next_name);
        self.next_name += 1;
        name
    }

    /// A [`Statement::Comment`] when the statement about to be written belongs to another
    /// derivation step than the previous one.
    fn note_section(&mut self) {
        if self.section.is_some() && self.section != self.written_section {
            self.written_section = self.section;
            if let Some(label) = self.section {
                self.statements.push(Statement::Comment {
                    text: comment_safe(label),
                });
            }
        }
    }

    /// Emits `let xK = code;` and returns the name as the new rendering.
    fn bind(&mut self, rendered: Rendered) -> Rendered {
        self.note_section();
        let name = self.fresh_name();
        self.statements.push(Statement::Let {
            name: name.clone(),
            value: rendered.code,
        });
        Rendered::atom(name)
    }

    /// Rendering of an already visited node (operands precede their users).
    fn rendered_of(&self, expr: Expr) -> &Rendered {
        // Topological order guarantees presence; fall back to a visible marker rather
        // than panicking if the graph invariant were ever broken.
        static MISSING: Rendered = Rendered {
            code: String::new(),
            precedence: Precedence::Atom,
            atomic: true,
        };
        self.rendered.get(&expr).unwrap_or(&MISSING)
    }

    /// Makes sure operand `expr` is a name or leaf (binding it if it is inlined).
    fn make_atomic(&mut self, expr: Expr) {
        let current = self.rendered_of(expr).clone();
        if !current.atomic {
            let bound = self.bind(current);
            self.rendered.insert(expr, bound);
        }
    }

    /// Text of `a op b`, binding the longer inlined operand while the text is too long.
    fn binary(&mut self, a: Expr, b: Expr, op: &str, precedence: Precedence) -> Rendered {
        loop {
            let left = self.rendered_of(a).operand(precedence);
            // Same-precedence right operands keep their parentheses: a − (b − c).
            let right_min = match precedence {
                Precedence::Additive => Precedence::Multiplicative,
                Precedence::Multiplicative => Precedence::Unary,
                other => other,
            };
            let rendered_right = self.rendered_of(b);
            let right = rendered_right.operand(right_min);
            // a + (−c)·x is written a − c·x (and a − (−c)·x as a + c·x): negating a
            // product or quotient is exact, so the value is bit-identical.
            let negated_product = precedence == Precedence::Additive
                && rendered_right.precedence == Precedence::Multiplicative
                && right.starts_with('-');
            let code = if negated_product {
                let flipped = if op == "+" { "-" } else { "+" };
                format!("{left} {flipped} {}", &right[1..])
            } else {
                format!("{left} {op} {right}")
            };
            if code.len() <= INLINE_LIMIT {
                return Rendered {
                    code,
                    precedence,
                    atomic: false,
                };
            }
            let (ra, rb) = (self.rendered_of(a), self.rendered_of(b));
            let longer = match (ra.atomic, rb.atomic) {
                (true, true) => {
                    return Rendered {
                        code,
                        precedence,
                        atomic: false,
                    }
                }
                (false, true) => a,
                (true, false) => b,
                (false, false) if ra.code.len() >= rb.code.len() => a,
                (false, false) => b,
            };
            self.make_atomic(longer);
        }
    }

    fn render(&mut self, expr: Expr, schedule: &symbolic::Schedule) -> Rendered {
        match self.graph.node(expr) {
            Node::Constant(bits) => {
                let value = f64::from_bits(bits);
                let code = match self.dialect {
                    Dialect::Rust => float_literal(value),
                    Dialect::C => c_float_literal(value),
                };
                let precedence = if code.starts_with('-') {
                    Precedence::Unary
                } else {
                    Precedence::Atom
                };
                Rendered {
                    code,
                    precedence,
                    atomic: true,
                }
            }
            Node::Variable(_) => {
                let name = self
                    .graph
                    .variable_name(expr)
                    .unwrap_or_default()
                    .to_owned();
                self.variables.insert(name.clone());
                Rendered::atom(name)
            }
            Node::Add(a, b) => self.binary(a, b, "+", Precedence::Additive),
            Node::Sub(a, b) => self.binary(a, b, "-", Precedence::Additive),
            Node::Mul(a, b) => self.binary(a, b, "*", Precedence::Multiplicative),
            Node::Div(a, b) => self.binary(a, b, "/", Precedence::Multiplicative),
            Node::Neg(a) => {
                let mut inner = self.rendered_of(a).operand(Precedence::Unary);
                if self.dialect == Dialect::C && inner.starts_with('-') {
                    inner = format!("({inner})"); // `--x` is C's decrement
                }
                Rendered {
                    code: format!("-{inner}"),
                    precedence: Precedence::Unary,
                    atomic: false,
                }
            }
            Node::Sin(a) | Node::Cos(a) => self.render_trig(expr, a, schedule),
        }
    }

    /// `arg.sin()` / `arg.cos()`, or one `sin_cos()` when both are scheduled.
    fn render_trig(&mut self, expr: Expr, arg: Expr, schedule: &symbolic::Schedule) -> Rendered {
        self.make_atomic(arg);
        let arg_code = match self.dialect {
            Dialect::Rust => self.rendered_of(arg).operand(Precedence::Atom),
            Dialect::C => self.rendered_of(arg).code.clone(),
        };
        let sine = self
            .graph
            .find(Node::Sin(arg))
            .filter(|s| schedule.contains(*s));
        let cosine = self
            .graph
            .find(Node::Cos(arg))
            .filter(|c| schedule.contains(*c));
        match (sine, cosine) {
            (Some(sine), Some(cosine)) => {
                self.note_section();
                let (sine_name, cosine_name) = (self.fresh_name(), self.fresh_name());
                self.statements.push(Statement::SinCos {
                    sine: sine_name.clone(),
                    cosine: cosine_name.clone(),
                    arg: self.rendered_of(arg).code.clone(),
                });
                self.rendered.insert(sine, Rendered::atom(sine_name));
                self.rendered.insert(cosine, Rendered::atom(cosine_name));
                self.rendered_of(expr).clone()
            }
            _ => {
                let function = if matches!(self.graph.node(expr), Node::Sin(_)) {
                    "sin"
                } else {
                    "cos"
                };
                // The lone sine or cosine comes from the same routine as the pairs, so
                // every function of a model gives bit-identical trigonometry.
                let code = match self.dialect {
                    Dialect::Rust => {
                        let half = if function == "sin" { 0 } else { 1 };
                        format!(
                            "robot_model::sin_cos({}).{half}",
                            self.rendered_of(arg).code
                        )
                    }
                    Dialect::C => format!("{SIN_COS_C}_{function}({arg_code})"),
                };
                Rendered {
                    code,
                    precedence: Precedence::Atom,
                    atomic: false,
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use symbolic::with_graph;

    fn spelled(graph: &Graph, outputs: &[(String, Expr)], dialect: Dialect) -> Vec<String> {
        let body = straight_line_body(graph, outputs, dialect);
        body.lets
            .iter()
            .chain(&body.writes)
            .map(|s| s.render(dialect))
            .collect()
    }

    #[test]
    fn one_program_spelled_in_rust_and_c() {
        let mut graph = Graph::new();
        let q0 = graph.variable("q[0]");
        let q1 = graph.variable("q[1]");
        let outputs = with_graph(&mut graph, || {
            let shared = q0 * q1;
            vec![
                ("out[0]".to_owned(), q0.sin() * q0.cos() + shared),
                ("out[1]".to_owned(), q1.sin() - shared * Expr::constant(0.1)),
                ("out[2]".to_owned(), -(q0 - q1) * Expr::constant(-2.5)),
            ]
        });
        let rust = spelled(&graph, &outputs, Dialect::Rust);
        let c = spelled(&graph, &outputs, Dialect::C);
        assert_eq!(rust.len(), c.len(), "{rust:?}\n{c:?}");
        assert!(
            rust.iter()
                .any(|s| s.contains("robot_model::sin_cos(q[0]);")),
            "{rust:?}"
        );
        assert!(
            c.iter().any(|s| s.contains("codegen_sin_cos(q[0], &")),
            "{c:?}"
        );
        assert!(
            rust.iter()
                .any(|s| s.contains("robot_model::sin_cos(q[1]).0")),
            "{rust:?}"
        );
        assert!(
            c.iter().any(|s| s.contains("codegen_sin_cos_sin(q[1])")),
            "{c:?}"
        );
        assert!(c.iter().all(|s| !s.contains("--")), "{c:?}");
        // The same statements (kinds, names, operand order), differing only in spelling.
        let rust_body = straight_line_body(&graph, &outputs, Dialect::Rust);
        let c_body = straight_line_body(&graph, &outputs, Dialect::C);
        let bare = |text: &str| {
            text.replace("robot_model::sin_cos(", "trig(")
                .replace(").0", ")")
                .replace(").1", ")")
                .replace("codegen_sin_cos_sin(", "trig(")
                .replace("codegen_sin_cos_cos(", "trig(")
                .replace(['(', ')', ' '], "")
        };
        let pairs = rust_body
            .lets
            .iter()
            .chain(&rust_body.writes)
            .zip(c_body.lets.iter().chain(&c_body.writes));
        for (r, c) in pairs {
            assert_eq!(r.defined_names(), c.defined_names());
            assert_eq!(bare(r.read_text()), bare(c.read_text()), "{r:?} vs {c:?}");
            assert_eq!(
                std::mem::discriminant(r),
                std::mem::discriminant(c),
                "{r:?} vs {c:?}"
            );
        }
    }

    #[test]
    fn input_sines_and_cosines_are_grouped_and_derived_ones_are_not() {
        let mut graph = Graph::new();
        let q: Vec<Expr> = (0..9).map(|i| graph.variable(&format!("q[{i}]"))).collect();
        let outputs = with_graph(&mut graph, || {
            let mut outputs: Vec<(String, Expr)> = q
                .iter()
                .enumerate()
                .map(|(i, &qi)| (format!("out[{i}]"), qi.sin() * qi.cos()))
                .collect();
            // An argument of inputs alone read only by its sin/cos (a joint's q + θ)
            // joins a group; one built on a shared value keeps its own call.
            let shifted = q[2] + 0.25;
            outputs.push(("out[9]".to_owned(), shifted.sin() + shifted.cos()));
            let shared = q[0] * q[1];
            let derived = shared * q[3];
            outputs.push(("out[10]".to_owned(), derived.sin() + derived.cos()));
            outputs.push(("out[11]".to_owned(), shared));
            outputs
        });
        let mut body = straight_line_body(&graph, &outputs, Dialect::Rust);
        let before: Vec<String> = body.lets.iter().map(|s| s.render(Dialect::Rust)).collect();
        group_sin_cos(&mut body);
        let groups: Vec<&Statement> = body
            .lets
            .iter()
            .filter(|s| matches!(s, Statement::SinCosGroup { .. }))
            .collect();
        // Nine input arguments: groups within 100 columns, even-sized but the last.
        let sizes: Vec<usize> = groups
            .iter()
            .map(|s| match s {
                Statement::SinCosGroup { pairs, .. } => pairs.len(),
                _ => 0,
            })
            .collect();
        assert_eq!(sizes.iter().sum::<usize>(), 10, "{sizes:?}");
        assert!(
            sizes[..sizes.len() - 1].iter().all(|n| n % 2 == 0),
            "{sizes:?}"
        );
        for group in &groups {
            let text = group.render(Dialect::Rust);
            assert!(text.lines().all(|line| line.len() + 4 <= 100), "{text}");
        }
        // The derived argument keeps its own call; every name is still defined once.
        let after: Vec<String> = body.lets.iter().map(|s| s.render(Dialect::Rust)).collect();
        assert_eq!(
            after
                .iter()
                .filter(|t| t.contains("robot_model::sin_cos("))
                .count(),
            1,
            "{after:?}"
        );
        let names = |statements: &[Statement]| {
            let mut names: Vec<String> = statements
                .iter()
                .flat_map(|s| s.defined_names().into_iter().map(str::to_owned))
                .collect();
            names.sort();
            names
        };
        let original = straight_line_body(&graph, &outputs, Dialect::Rust);
        assert_eq!(names(&body.lets), names(&original.lets), "{before:?}");
        // Each pair reads its own lane: pair k of a group is argument k.
        let first = groups[0].render(Dialect::Rust);
        assert!(first.contains("sin_cos_n([q[0], q[1]"), "{first}");
        assert!(first.contains("= (sin_q0[1], cos_q0[1]);"), "{first}");
        // The shifted argument's `let` moved to just before the group that reads it.
        let shifted = after
            .iter()
            .position(|t| t.starts_with("let x") && t.contains("q[2]") && t.contains("0.25"))
            .expect("the shifted argument keeps its let");
        let name = after[shifted]
            .strip_prefix("let ")
            .and_then(|t| t.split(' ').next())
            .unwrap_or_default();
        let group = &after[shifted + 1..]
            .iter()
            .find(|t| !t.starts_with("let x"))
            .expect("a group follows");
        assert!(
            group.contains("robot_model::sin_cos_n([")
                && [",", "]"]
                    .iter()
                    .any(|end| group.contains(&format!(" {name}{end}"))),
            "{after:?}"
        );
    }
}
