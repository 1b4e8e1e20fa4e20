//! The table of generated functions, shared by every back-end (Rust module, C ABI,
//! C and C++ headers, C99 source): each function's name, doc line, inputs, output
//! buffers and the expression written to each output slot.
//!
//! A new term is added here once, as one more [`FunctionPlan`]; every back-end then
//! emits it (Rust function + `RobotModel` method, `<robot>_<name>` C symbol, C++
//! wrapper, C99 definition).

use symbolic::{Expr, Graph};

use super::straight_line::{group_sin_cos, straight_line_body, Dialect, StraightLineBody};
use super::{EmitError, FunctionInterface, ModuleMeta, OutputBuffer, OutputField};
use crate::ModelExprs;

/// One output slot: element (`row`, `col`) of field `field` of buffer `buffer`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Slot {
    pub buffer: usize,
    pub field: usize,
    pub row: usize,
    pub col: usize,
}

/// Which trait of `robot_model` a generated function implements a method of.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Implements {
    /// `robot_model::RobotModel<DOF>` (the primary frame and the joint-space terms).
    RobotModel,
    /// `robot_model::TreeModel<DOF, FRAMES>` (every task frame).
    TreeModel,
}

/// One generated function: its interface and what each output slot computes.
pub(crate) struct FunctionPlan {
    pub interface: FunctionInterface,
    pub implements: Implements,
    pub outputs: Vec<(Slot, Expr)>,
}

impl FunctionPlan {
    pub fn name(&self) -> &str {
        &self.interface.name
    }

    /// The outputs with their assignment targets spelled for `dialect`: Rust writes
    /// `out.jacobian[col][row]`, C writes `terms[offset + col * rows + row]`.
    pub fn targets(&self, dialect: Dialect) -> Vec<(String, Expr)> {
        self.outputs
            .iter()
            .map(|(slot, expr)| {
                let buffer = &self.interface.buffers[slot.buffer];
                let field = &buffer.fields[slot.field];
                let target = match dialect {
                    Dialect::Rust if field.matrix => {
                        format!("{}[{}][{}]", field.rust_path, slot.col, slot.row)
                    }
                    Dialect::Rust => format!("{}[{}]", field.rust_path, slot.row),
                    Dialect::C => format!(
                        "{}[{}]",
                        buffer.name,
                        field.offset + slot.col * field.rows + slot.row
                    ),
                };
                (target, *expr)
            })
            .collect()
    }
}

/// Builds plans from a list of (field name, rows, cols, matrix, rust path, columns).
struct PlanBuilder {
    interface: FunctionInterface,
    implements: Implements,
    outputs: Vec<(Slot, Expr)>,
    /// The buffer fields are added to.
    current: usize,
}

impl PlanBuilder {
    fn new(
        name: &str,
        doc: &str,
        inputs: &[&str],
        rust_output_param: &str,
        rust_output_init: &str,
    ) -> Self {
        PlanBuilder {
            interface: FunctionInterface {
                name: name.to_owned(),
                doc: doc.to_owned(),
                inputs: inputs.iter().map(|&i| i.to_owned()).collect(),
                rust_output_param: rust_output_param.to_owned(),
                rust_output_init: rust_output_init.to_owned(),
                buffers: Vec::new(),
            },
            implements: Implements::RobotModel,
            outputs: Vec::new(),
            current: 0,
        }
    }

    /// Marks the function as a `TreeModel` method.
    fn tree_model(mut self) -> Self {
        self.implements = Implements::TreeModel;
        self
    }

    /// Adds fields to C output buffer `name` from here on (created on first use).
    fn buffer(mut self, name: &str) -> Self {
        let buffers = &mut self.interface.buffers;
        self.current = match buffers.iter().position(|b| b.name == name) {
            Some(index) => index,
            None => {
                buffers.push(OutputBuffer {
                    name: name.to_owned(),
                    fields: Vec::new(),
                });
                buffers.len() - 1
            }
        };
        self
    }

    /// Adds a field to the current buffer: `columns[col][row]`, `matrix` if the Rust
    /// value is an array of columns.
    fn field<C: AsRef<[Expr]>>(
        mut self,
        name: &str,
        rust_path: &str,
        matrix: bool,
        columns: &[C],
    ) -> Self {
        let buffer_index = self.current;
        let Some(buffer) = self.interface.buffers.get_mut(buffer_index) else {
            return self;
        };
        let rows = columns.first().map_or(0, |c| c.as_ref().len());
        let offset = buffer.len();
        let field_index = buffer.fields.len();
        buffer.fields.push(OutputField {
            name: name.to_owned(),
            rows,
            cols: columns.len(),
            matrix,
            offset,
            rust_path: rust_path.to_owned(),
        });
        for (col, column) in columns.iter().enumerate() {
            for (row, &expr) in column.as_ref().iter().enumerate() {
                let slot = Slot {
                    buffer: buffer_index,
                    field: field_index,
                    row,
                    col,
                };
                self.outputs.push((slot, expr));
            }
        }
        self
    }

    fn vector(self, name: &str, rust_path: &str, entries: &[Expr]) -> Self {
        self.field(name, rust_path, false, &[entries])
    }

    fn build(self) -> FunctionPlan {
        FunctionPlan {
            interface: self.interface,
            implements: self.implements,
            outputs: self.outputs,
        }
    }
}

const Q: &[&str] = &["q"];
const Q_DQ: &[&str] = &["q", "dq"];
const Q_DQ_DDQ: &[&str] = &["q", "dq", "ddq"];
const Q_DQ_TAU: &[&str] = &["q", "dq", "tau"];

/// The generated functions, in emission order.
pub(crate) fn plans(exprs: &ModelExprs<Expr>) -> Vec<FunctionPlan> {
    let frames = &exprs.frames;
    // Per-frame functions: one field per frame, frame after frame in each buffer.
    let mut frames_fk = PlanBuilder::new(
        "frames_forward_kinematics",
        "Pose of every task frame (`FRAME_NAMES` order).",
        Q,
        "poses: &mut [robot_model::Pose; FRAMES]",
        "[robot_model::Pose::default(); model::FRAMES]",
    )
    .tree_model();
    for (f, frame) in frames.iter().enumerate() {
        frames_fk = frames_fk
            .buffer("positions")
            .vector(
                &format!("position_{f}"),
                &format!("poses[{f}].position"),
                &frame.position,
            )
            .buffer("rotations")
            .field(
                &format!("rotation_{f}"),
                &format!("poses[{f}].rotation"),
                true,
                &frame.rotation,
            );
    }
    let mut frames_jacobian = PlanBuilder::new(
        "frames_jacobian",
        "Geometric Jacobian of every task frame, `out[frame][col][row]`.",
        Q,
        "out: &mut [[[f64; 6]; DOF]; FRAMES]",
        "[[[0.0; 6]; DOF]; model::FRAMES]",
    )
    .tree_model()
    .buffer("j");
    let mut frames_jacobian_derivative = PlanBuilder::new(
        "frames_jacobian_derivative",
        "J̇(q, q̇) of every task frame, `out[frame][col][row]`.",
        Q_DQ,
        "out: &mut [[[f64; 6]; DOF]; FRAMES]",
        "[[[0.0; 6]; DOF]; model::FRAMES]",
    )
    .tree_model()
    .buffer("jd");
    let mut frames_jdqd = PlanBuilder::new(
        "frames_jacobian_dot_qdot",
        "J̇q̇ of every task frame: its classical acceleration at q̈ = 0.",
        Q_DQ,
        "out: &mut [[f64; 6]; FRAMES]",
        "[[0.0; 6]; model::FRAMES]",
    )
    .tree_model()
    .buffer("out");
    let mut tree_terms = PlanBuilder::new(
        "tree_terms",
        "Every frame's pose, J, J̇q̇ and M, c, g at once, sharing all common work.",
        Q_DQ,
        "out: &mut robot_model::TreeTerms<DOF, FRAMES>",
        "robot_model::TreeTerms::<DOF, { model::FRAMES }>::default()",
    )
    .tree_model()
    .buffer("tree_terms");
    for (f, frame) in frames.iter().enumerate() {
        frames_jacobian = frames_jacobian.field(
            &format!("jacobian_{f}"),
            &format!("out[{f}]"),
            true,
            &frame.jacobian,
        );
        frames_jacobian_derivative = frames_jacobian_derivative.field(
            &format!("jacobian_derivative_{f}"),
            &format!("out[{f}]"),
            true,
            &frame.jacobian_derivative,
        );
        frames_jdqd = frames_jdqd.vector(
            &format!("jacobian_dot_qdot_{f}"),
            &format!("out[{f}]"),
            &frame.jacobian_dot_qdot,
        );
        // The memory order of robot_model::TreeTerms (repr(C)), so that the C function
        // writes into the caller's buffer directly: every pose, then every J, every J̇q̇.
        tree_terms = tree_terms
            .vector(
                &format!("position_{f}"),
                &format!("out.poses[{f}].position"),
                &frame.position,
            )
            .field(
                &format!("rotation_{f}"),
                &format!("out.poses[{f}].rotation"),
                true,
                &frame.rotation,
            );
    }
    for (f, frame) in frames.iter().enumerate() {
        tree_terms = tree_terms.field(
            &format!("jacobian_{f}"),
            &format!("out.jacobians[{f}]"),
            true,
            &frame.jacobian,
        );
    }
    for (f, frame) in frames.iter().enumerate() {
        tree_terms = tree_terms.vector(
            &format!("jacobian_dot_qdot_{f}"),
            &format!("out.jacobian_dot_qdot[{f}]"),
            &frame.jacobian_dot_qdot,
        );
    }
    let tree_terms = tree_terms
        .field("mass_matrix", "out.mass_matrix", true, &exprs.mass_matrix)
        .vector("coriolis", "out.coriolis", &exprs.coriolis)
        .vector("gravity", "out.gravity", &exprs.gravity);
    vec![
        PlanBuilder::new(
            "forward_kinematics",
            "Forward kinematics of the tip: position p(q), rotation R(q) (column-major).",
            Q,
            "pose: &mut robot_model::Pose",
            "robot_model::Pose::default()",
        )
        .buffer("position")
        .vector("position", "pose.position", &exprs.position)
        .buffer("rotation")
        .field("rotation", "pose.rotation", true, &exprs.rotation)
        .build(),
        PlanBuilder::new(
            "jacobian",
            "Geometric Jacobian J(q), `out[col][row]`, linear rows first, base frame.",
            Q,
            "out: &mut [[f64; 6]; DOF]",
            "[[0.0; 6]; DOF]",
        )
        .buffer("j")
        .field("jacobian", "out", true, &exprs.jacobian)
        .build(),
        PlanBuilder::new(
            "jacobian_derivative",
            "Jacobian time derivative J̇(q, q̇) = Σᵢ ∂J/∂qᵢ q̇ᵢ, `out[col][row]`.",
            Q_DQ,
            "out: &mut [[f64; 6]; DOF]",
            "[[0.0; 6]; DOF]",
        )
        .buffer("jd")
        .field(
            "jacobian_derivative",
            "out",
            true,
            &exprs.jacobian_derivative,
        )
        .build(),
        PlanBuilder::new(
            "jacobian_dot_qdot",
            "J̇(q, q̇) q̇: the tip's classical acceleration at q̈ = 0 (linear, angular).",
            Q_DQ,
            "out: &mut [f64; 6]",
            "[0.0; 6]",
        )
        .buffer("out")
        .vector("jacobian_dot_qdot", "out", &exprs.jacobian_dot_qdot)
        .build(),
        PlanBuilder::new(
            "mass_matrix",
            "Joint-space mass matrix M(q), `out[col][row]`.",
            Q,
            "out: &mut [[f64; DOF]; DOF]",
            "[[0.0; DOF]; DOF]",
        )
        .buffer("m")
        .field("mass_matrix", "out", true, &exprs.mass_matrix)
        .build(),
        PlanBuilder::new(
            "coriolis",
            "Coriolis and centrifugal torques c(q, q̇) = C(q, q̇) q̇.",
            Q_DQ,
            "out: &mut [f64; DOF]",
            "[0.0; DOF]",
        )
        .buffer("c")
        .vector("coriolis", "out", &exprs.coriolis)
        .build(),
        PlanBuilder::new(
            "gravity",
            "Gravity torques g(q) for `GRAVITY`.",
            Q,
            "out: &mut [f64; DOF]",
            "[0.0; DOF]",
        )
        .buffer("g")
        .vector("gravity", "out", &exprs.gravity)
        .build(),
        PlanBuilder::new(
            "terms",
            "Every term of `robot_model::Terms` at once, sharing all common work.",
            Q_DQ,
            "out: &mut robot_model::Terms<DOF>",
            "robot_model::Terms::<DOF>::default()",
        )
        .buffer("terms")
        .vector("position", "out.position", &exprs.position)
        .field("rotation", "out.rotation", true, &exprs.rotation)
        .field("jacobian", "out.jacobian", true, &exprs.jacobian)
        .vector(
            "jacobian_dot_qdot",
            "out.jacobian_dot_qdot",
            &exprs.jacobian_dot_qdot,
        )
        .field("mass_matrix", "out.mass_matrix", true, &exprs.mass_matrix)
        .vector("coriolis", "out.coriolis", &exprs.coriolis)
        .vector("gravity", "out.gravity", &exprs.gravity)
        .build(),
        PlanBuilder::new(
            "inverse_dynamics",
            "Inverse dynamics τ = M(q) q̈ + c(q, q̇) + g(q) (recursive Newton–Euler).",
            Q_DQ_DDQ,
            "out: &mut [f64; DOF]",
            "[0.0; DOF]",
        )
        .buffer("tau")
        .vector("inverse_dynamics", "out", &exprs.inverse_dynamics)
        .build(),
        PlanBuilder::new(
            "forward_dynamics",
            "Forward dynamics q̈ = M(q)⁻¹(τ − c − g) (sparse LᵀDL of M along the tree).",
            Q_DQ_TAU,
            "out: &mut [f64; DOF]",
            "[0.0; DOF]",
        )
        .buffer("ddq")
        .vector("forward_dynamics", "out", &exprs.forward_dynamics)
        .build(),
        frames_fk.build(),
        frames_jacobian.build(),
        frames_jacobian_derivative.build(),
        frames_jdqd.build(),
        tree_terms.build(),
    ]
}

fn check_len(what: &'static str, expected: usize, found: usize) -> Result<(), EmitError> {
    if expected == found {
        Ok(())
    } else {
        Err(EmitError::DimensionMismatch {
            what,
            expected,
            found,
        })
    }
}

/// Rust keywords (strict and reserved, edition 2021), unusable as module names.
const KEYWORDS: [&str; 51] = [
    "abstract", "as", "async", "await", "become", "box", "break", "const", "continue", "crate",
    "do", "dyn", "else", "enum", "extern", "false", "final", "fn", "for", "if", "impl", "in",
    "let", "loop", "macro", "match", "mod", "move", "mut", "override", "priv", "pub", "ref",
    "return", "self", "Self", "static", "struct", "super", "trait", "true", "try", "type",
    "typeof", "unsafe", "unsized", "use", "virtual", "where", "while", "yield",
];

/// C and C++ keywords that are not Rust keywords: the module name prefixes C symbols
/// and names the C++ namespace, so it must not be one of these either.
const C_KEYWORDS: [&str; 40] = [
    "auto",
    "bool",
    "case",
    "catch",
    "char",
    "class",
    "default",
    "delete",
    "double",
    "explicit",
    "export",
    "float",
    "friend",
    "goto",
    "inline",
    "int",
    "long",
    "mutable",
    "namespace",
    "new",
    "noexcept",
    "operator",
    "private",
    "protected",
    "public",
    "register",
    "restrict",
    "short",
    "signed",
    "sizeof",
    "switch",
    "template",
    "this",
    "throw",
    "typedef",
    "typename",
    "union",
    "unsigned",
    "void",
    "volatile",
];

/// Whether `name` is a plain identifier ([A-Za-z_][A-Za-z0-9_]*, not `_`, no Rust, C or
/// C++ keyword), usable as Rust module, C prefix and C++ namespace.
pub(crate) fn is_identifier(name: &str) -> bool {
    if KEYWORDS.contains(&name) || C_KEYWORDS.contains(&name) {
        return false;
    }
    let mut chars = name.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && name != "_"
}

/// Checks that every size matches the DOF (the joint-name count); returns the DOF.
pub(crate) fn validate(exprs: &ModelExprs<Expr>, meta: &ModuleMeta) -> Result<usize, EmitError> {
    if !is_identifier(&meta.module_name) {
        return Err(EmitError::InvalidModuleName(meta.module_name.clone()));
    }
    let dof = meta.joint_names.len();
    if dof == 0 {
        return Err(EmitError::NoJoints);
    }
    check_len("joint_types", dof, meta.joint_types.len())?;
    check_len("joint_limits", dof, meta.joint_limits.len())?;
    check_len("jacobian columns", dof, exprs.jacobian.len())?;
    check_len(
        "jacobian_derivative columns",
        dof,
        exprs.jacobian_derivative.len(),
    )?;
    check_len("mass_matrix columns", dof, exprs.mass_matrix.len())?;
    for column in &exprs.mass_matrix {
        check_len("mass_matrix column", dof, column.len())?;
    }
    check_len("coriolis", dof, exprs.coriolis.len())?;
    check_len("gravity", dof, exprs.gravity.len())?;
    check_len("inverse_dynamics", dof, exprs.inverse_dynamics.len())?;
    check_len("forward_dynamics", dof, exprs.forward_dynamics.len())?;
    check_len("joint_parents", dof, meta.joint_parents.len())?;
    check_len("frames", meta.frame_names.len(), exprs.frames.len())?;
    if exprs.frames.is_empty() {
        return Err(EmitError::NoFrames);
    }
    for frame in &exprs.frames {
        check_len("frame jacobian columns", dof, frame.jacobian.len())?;
        check_len(
            "frame jacobian_derivative columns",
            dof,
            frame.jacobian_derivative.len(),
        )?;
    }
    Ok(dof)
}

/// Whether `name` is `{prefix}[i]` with i < dof.
fn is_indexed_input(name: &str, prefix: &str, dof: usize) -> bool {
    name.strip_prefix(prefix)
        .and_then(|rest| rest.strip_prefix('['))
        .and_then(|rest| rest.strip_suffix(']'))
        .and_then(|index| index.parse::<usize>().ok())
        .is_some_and(|index| index < dof)
}

/// The straight-line body of `plan` in `dialect`, after checking that every
/// expression belongs to `graph` and reads only the plan's inputs; also returns, per
/// input, whether the body reads it.
pub(crate) fn checked_body(
    graph: &Graph,
    plan: &FunctionPlan,
    dof: usize,
    dialect: Dialect,
) -> Result<(StraightLineBody, Vec<bool>), EmitError> {
    if let Some((_, foreign)) = plan.outputs.iter().find(|(_, e)| e.id() >= graph.len()) {
        return Err(EmitError::ForeignExpr {
            function: plan.name().to_owned(),
            id: foreign.id(),
        });
    }
    let mut body = straight_line_body(graph, &plan.targets(dialect), dialect);
    if dialect == Dialect::Rust {
        group_sin_cos(&mut body);
    }
    let inputs = &plan.interface.inputs;
    let mut used = vec![false; inputs.len()];
    for variable in &body.variables {
        match inputs
            .iter()
            .position(|input| is_indexed_input(variable, input, dof))
        {
            Some(index) => used[index] = true,
            None => {
                return Err(EmitError::UnexpectedVariable {
                    function: plan.name().to_owned(),
                    variable: variable.clone(),
                })
            }
        }
    }
    Ok((body, used))
}
