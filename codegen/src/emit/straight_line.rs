//! Straight-line code for a set of outputs: one `let` per shared node, single-use
//! nodes inlined into their user while the line stays short, outputs assigned last.

use std::collections::BTreeSet;

use symbolic::{Expr, ExprMap, Graph, Node, OpCount};

use super::float_literal::float_literal;

/// Longest inlined expression text; longer ones are bound to a `let`. Keeps every
/// emitted line well under rustfmt's 100 columns, so rustfmt leaves it alone.
const INLINE_LIMIT: usize = 64;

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
    /// `let` statements in order, without indentation.
    pub lets: Vec<String>,
    /// Output assignments (`target = value;`), after all `lets`.
    pub writes: Vec<String>,
    /// Operations executed by the statements.
    pub op_count: OpCount,
    /// Names of the variables read, sorted.
    pub variables: BTreeSet<String>,
}

/// Emits statements computing `outputs` (pairs of assignment target and expression).
///
/// Nodes are visited in topological (id) order; a node read more than once, or whose
/// inlined text would exceed [`INLINE_LIMIT`], gets `let xK = …;`. A `sin` and `cos`
/// of the same argument become one `let (xS, xC) = arg.sin_cos();`. Every expression
/// handle must belong to `graph` (checked by the caller).
pub(crate) fn straight_line_body(graph: &Graph, outputs: &[(String, Expr)]) -> StraightLineBody {
    let roots: Vec<Expr> = outputs.iter().map(|(_, e)| *e).collect();
    let schedule = graph.schedule(&roots);
    let mut emitter = Emitter {
        graph,
        rendered: ExprMap::default(),
        statements: Vec::new(),
        next_name: 0,
        variables: BTreeSet::new(),
    };
    emitter.rendered.reserve(schedule.order().len());
    for &expr in schedule.order() {
        if emitter.rendered.contains_key(&expr) {
            continue; // the cosine half of an already emitted sin_cos
        }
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
        .map(|(target, expr)| format!("{target} = {};", emitter.rendered_of(*expr).code))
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
    rendered: ExprMap<Rendered>,
    statements: Vec<String>,
    next_name: usize,
    variables: BTreeSet<String>,
}

impl Emitter<'_> {
    fn fresh_name(&mut self) -> String {
        let name = format!("x{}", self.next_name);
        self.next_name += 1;
        name
    }

    /// Emits `let xK = code;` and returns the name as the new rendering.
    fn bind(&mut self, rendered: Rendered) -> Rendered {
        let name = self.fresh_name();
        self.statements
            .push(format!("let {name} = {};", rendered.code));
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
                let code = float_literal(f64::from_bits(bits));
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
                let inner = self.rendered_of(a).operand(Precedence::Unary);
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
        let arg_code = self.rendered_of(arg).operand(Precedence::Atom);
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
                let (sine_name, cosine_name) = (self.fresh_name(), self.fresh_name());
                self.statements.push(format!(
                    "let ({sine_name}, {cosine_name}) = {arg_code}.sin_cos();"
                ));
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
                Rendered {
                    code: format!("{arg_code}.{function}()"),
                    precedence: Precedence::Atom,
                    atomic: false,
                }
            }
        }
    }
}
