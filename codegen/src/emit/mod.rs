//! Emitters: a symbolic [`Graph`] plus [`ModelExprs`] → the text of a self-contained
//! Rust module implementing [`robot_model::RobotModel`] (see the "Generated module"
//! section of `docs/architecture.md`), a ready-to-build crate around it with a C ABI,
//! a static and a shared library, C and C++ headers, a CMake package and a pkg-config
//! file ([`emit_crate`]), and the same model as plain C99 source ([`emit_c`]).
//!
//! Every back-end works from one table of functions (`functions.rs`) and one
//! language-neutral straight-line program per function (`straight_line.rs`), so the
//! Rust and the C99 code evaluate the same operations in the same order.
//!
//! ```no_run
//! # use codegen::emit::{emit_module, emit_crate, ModuleMeta};
//! # fn demo(graph: &symbolic::Graph, exprs: &codegen::ModelExprs<symbolic::Expr>,
//! #         meta: &ModuleMeta) -> Result<(), codegen::emit::EmitError> {
//! let module = emit_module(graph, exprs, meta)?;
//! std::fs::write("arm7.rs", &module.code).ok();
//! emit_crate(std::path::Path::new("arm7-model"), &module, meta)?;
//! # Ok(()) }
//! ```

mod c_headers;
mod c_source;
mod chunking;
mod crate_files;
mod error;
mod float_literal;
mod functions;
mod module_text;
mod python_files;
mod rustfmt_layout;
mod straight_line;

use robot_model::{JointLimit, JointType};
use symbolic::OpCount;

pub use c_source::{emit_c, emit_c_with, write_c_files, CSource};
pub use crate_files::{emit_crate, write_target_cpu_config};
pub use error::EmitError;
pub use module_text::{emit_module, emit_module_with};
pub use python_files::emit_python_project;

/// Everything about the robot the module states besides the expressions.
#[derive(Clone, Debug, PartialEq)]
pub struct ModuleMeta {
    /// Module name, a Rust identifier (also names the crate: `<module_name>-model`).
    pub module_name: String,
    /// Robot name (the `NAME` constant).
    pub robot_name: String,
    /// Joint names, base → tip (their count is the DOF).
    pub joint_names: Vec<String>,
    /// Parent joint index of each joint (`None`: on the base); depth-first order.
    pub joint_parents: Vec<Option<usize>>,
    /// Task frame names (their links); the first is the primary frame.
    pub frame_names: Vec<String>,
    /// Joint types, base → tip.
    pub joint_types: Vec<JointType>,
    /// Joint limits, base → tip.
    pub joint_limits: Vec<JointLimit>,
    /// Gravity vector in the base frame [m/s²].
    pub gravity: [f64; 3],
    /// Lines for the header comment (URDF SHA-256, options, snapping report, …),
    /// written as `// line`.
    pub header_lines: Vec<String>,
}

/// Operation count of one emitted function.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FunctionOpCount {
    /// Function name (`forward_kinematics`, …, `terms`).
    pub function: String,
    /// What one call executes.
    pub ops: OpCount,
}

/// One field of an output buffer: a `rows`×`cols` block, column-major, starting
/// `offset` doubles into the buffer.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OutputField {
    /// Field name (`position`, `jacobian`, …).
    pub name: String,
    /// Rows (the length of one column).
    pub rows: usize,
    /// Columns (1 for a vector).
    pub cols: usize,
    /// Whether the Rust value is an array of columns (`[[f64; R]; C]`).
    pub matrix: bool,
    /// Offset in doubles from the start of the buffer.
    pub offset: usize,
    /// The Rust place holding it in the generated function (`out.jacobian`).
    pub rust_path: String,
}

/// One output pointer of a C function (`double *name`), made of consecutive fields.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OutputBuffer {
    /// Parameter name in C (`j`, `terms`, …).
    pub name: String,
    /// Its fields, in memory order.
    pub fields: Vec<OutputField>,
}

impl OutputBuffer {
    /// Length in doubles.
    pub fn len(&self) -> usize {
        self.fields.iter().map(|f| f.rows * f.cols).sum()
    }

    /// Whether the buffer holds nothing.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// The interface of one generated function, the same in every language: Rust
/// `name(q, dq, out)`, C `<module>_<name>(q, dq, buffers…)`, C++ `<module>::<name>`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FunctionInterface {
    /// Function name without prefix (`mass_matrix`).
    pub name: String,
    /// One-line description.
    pub doc: String,
    /// Joint-space inputs, DOF doubles each (`q`, `dq`).
    pub inputs: Vec<String>,
    /// The Rust function's output parameter (`out: &mut [[f64; DOF]; DOF]`).
    pub rust_output_param: String,
    /// A Rust expression of a zeroed output value (`[[0.0; DOF]; DOF]`).
    pub rust_output_init: String,
    /// The C function's output pointers.
    pub buffers: Vec<OutputBuffer>,
}

/// The emitted module text and its operation counts.
#[derive(Clone, Debug, PartialEq)]
pub struct EmittedModule {
    /// The module's Rust source (rustfmt-clean).
    pub code: String,
    /// Operations per function, in emission order.
    pub op_counts: Vec<FunctionOpCount>,
    /// The generated functions' interfaces, in emission order (for the C ABI and the
    /// C/C++ headers).
    pub functions: Vec<FunctionInterface>,
}

/// Layout choices of the emitted code (never its results).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EmitOptions {
    /// Function bodies with more `let`s are split into `#[inline(never)]` parts of at
    /// most this many, passing shared values through a stack scratch array: LLVM's
    /// time on one huge basic block grows faster than linearly. 0 never splits.
    /// Default 500: for the 30-DOF test arm the release build of the emitted crate
    /// drops from 28–42 s (unsplit) to 8–11 s, and `terms` runs as fast (5.2 µs vs
    /// 5.6 µs; 250 costs 7.5 µs).
    pub max_lets_per_function: usize,
}

impl Default for EmitOptions {
    fn default() -> Self {
        EmitOptions {
            max_lets_per_function: 500,
        }
    }
}
