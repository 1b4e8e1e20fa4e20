//! The node store: hash-consed nodes addressed by [`Expr`] handles.

use rustc_hash::FxHashMap;

/// A fast hash map keyed by [`Expr`] (ids hash trivially; not DoS-resistant, and
/// its iteration order is arbitrary: never let it decide output order).
pub type ExprMap<V> = FxHashMap<Expr, V>;

/// A handle to a node of a [`Graph`]: cheap to copy, compare and hash.
///
/// Handles are indices; a handle is only meaningful for the graph that created it.
/// Ids grow in creation order, and a node's children always have smaller ids.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Expr(pub(crate) u32);

impl Expr {
    /// The node id (its index in the graph, a topological rank).
    pub fn id(self) -> usize {
        self.0 as usize
    }
}

/// One operation of the expression graph.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// A numeric constant, stored as its IEEE-754 bit pattern (−0 is stored as +0).
    Constant(u64),
    /// The variable with this index into [`Graph::variable_names`].
    Variable(u32),
    /// a + b (operands in canonical order).
    Add(Expr, Expr),
    /// a − b.
    Sub(Expr, Expr),
    /// a · b (operands in canonical order).
    Mul(Expr, Expr),
    /// a / b.
    Div(Expr, Expr),
    /// −a.
    Neg(Expr),
    /// sin a.
    Sin(Expr),
    /// cos a.
    Cos(Expr),
}

impl Node {
    /// The operands of this node (none for leaves).
    pub fn operands(&self) -> impl Iterator<Item = Expr> {
        let (first, second) = match *self {
            Node::Constant(_) | Node::Variable(_) => (None, None),
            Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) | Node::Div(a, b) => {
                (Some(a), Some(b))
            }
            Node::Neg(a) | Node::Sin(a) | Node::Cos(a) => (Some(a), None),
        };
        first.into_iter().chain(second)
    }

    /// Whether this node is a constant or a variable.
    pub fn is_leaf(&self) -> bool {
        matches!(self, Node::Constant(_) | Node::Variable(_))
    }
}

/// Owns the nodes of an expression graph and the hash-consing table.
#[derive(Clone, Debug, Default)]
pub struct Graph {
    nodes: Vec<Node>,
    interned: FxHashMap<Node, Expr>,
    variable_names: Vec<String>,
    variables_by_name: FxHashMap<String, Expr>,
    /// Labels of the derivation steps (see [`Graph::begin_section`]); index 0 is "none".
    section_labels: Vec<String>,
    /// The section each node was created in, parallel to `nodes`.
    node_sections: Vec<u32>,
    current_section: u32,
}

impl Graph {
    /// An empty graph.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the graph has no nodes.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The node behind a handle. Panics if `expr` belongs to a larger graph (programmer error).
    pub fn node(&self, expr: Expr) -> Node {
        self.nodes[expr.id()]
    }

    /// The names of all variables, indexed by [`Node::Variable`].
    pub fn variable_names(&self) -> &[String] {
        &self.variable_names
    }

    /// The name of `expr` if it is a variable.
    pub fn variable_name(&self, expr: Expr) -> Option<&str> {
        match self.node(expr) {
            Node::Variable(index) => self.variable_names.get(index as usize).map(String::as_str),
            _ => None,
        }
    }

    /// The value of `expr` if it is a constant.
    pub fn constant_value(&self, expr: Expr) -> Option<f64> {
        match self.node(expr) {
            Node::Constant(bits) => Some(f64::from_bits(bits)),
            _ => None,
        }
    }

    /// Whether `expr` is the constant `value`.
    pub(crate) fn is_constant(&self, expr: Expr, value: f64) -> bool {
        self.constant_value(expr) == Some(value)
    }

    /// The variable called `name`: the same handle every time for the same name.
    pub fn variable(&mut self, name: &str) -> Expr {
        if let Some(&existing) = self.variables_by_name.get(name) {
            return existing;
        }
        let index = u32::try_from(self.variable_names.len()).unwrap_or(u32::MAX);
        self.variable_names.push(name.to_owned());
        let expr = self.intern(Node::Variable(index));
        self.variables_by_name.insert(name.to_owned(), expr);
        expr
    }

    /// The constant `value` (−0 is normalised to +0, every NaN to one NaN).
    pub fn constant(&mut self, value: f64) -> Expr {
        let normalised = if value == 0.0 {
            0.0
        } else if value.is_nan() {
            f64::NAN
        } else {
            value
        };
        self.intern(Node::Constant(normalised.to_bits()))
    }

    /// Labels the nodes built from now on as part of the derivation step `label` (e.g.
    /// `body panda_link3: joint transform`), until the next call; the emitter writes the
    /// label as a comment where that step's code begins. Nodes that already exist keep
    /// the label of the step that first built them.
    pub fn begin_section(&mut self, label: &str) {
        if self.section_labels.is_empty() {
            self.section_labels.push(String::new());
        }
        let index = match self.section_labels.iter().rposition(|l| l == label) {
            Some(index) if index + 1 == self.section_labels.len() => index,
            _ => {
                self.section_labels.push(label.to_owned());
                self.section_labels.len() - 1
            }
        };
        self.current_section = u32::try_from(index).unwrap_or(0);
    }

    /// The label of the derivation step that built `expr` (`None` if it was built
    /// outside any section or does not belong to this graph).
    pub fn section_of(&self, expr: Expr) -> Option<&str> {
        let index = *self.node_sections.get(expr.id())? as usize;
        self.section_labels
            .get(index)
            .filter(|_| index != 0)
            .map(String::as_str)
    }

    /// The handle of `node` if it has been built.
    pub fn find(&self, node: Node) -> Option<Expr> {
        self.interned.get(&node).copied()
    }

    /// Returns the existing handle of `node`, or stores it (hash-consing).
    pub(crate) fn intern(&mut self, node: Node) -> Expr {
        if let Some(&existing) = self.interned.get(&node) {
            return existing;
        }
        // More than 2³² nodes is far beyond any robot; saturating keeps this panic-free,
        // and `node()` would then flag the misuse.
        let expr = Expr(u32::try_from(self.nodes.len()).unwrap_or(u32::MAX));
        self.nodes.push(node);
        self.node_sections.push(self.current_section);
        self.interned.insert(node, expr);
        expr
    }

    /// All nodes reachable from `roots`, in ascending id (= topological) order.
    pub fn reachable(&self, roots: &[Expr]) -> Vec<Expr> {
        let mut visited = vec![false; self.nodes.len()];
        let mut stack: Vec<Expr> = Vec::with_capacity(64);
        let mut found = Vec::new();
        for &root in roots {
            if !visited[root.id()] {
                visited[root.id()] = true;
                stack.push(root);
            }
            while let Some(expr) = stack.pop() {
                found.push(expr);
                for child in self.node(expr).operands() {
                    if !visited[child.id()] {
                        visited[child.id()] = true;
                        stack.push(child);
                    }
                }
            }
        }
        found.sort_unstable();
        found
    }
}
