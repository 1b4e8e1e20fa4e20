//! Rust emitter: a symbolic [`Graph`] plus [`ModelExprs`] → the text of a
//! self-contained module implementing [`robot_model::RobotModel`] (see the
//! "Generated module" section of `docs/architecture.md`), and a ready-to-build crate
//! around it with a C ABI ([`emit_crate`]), or a PyO3 + maturin project of a Python
//! module around it ([`emit_python_project`]).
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

mod chunking;
mod crate_files;
mod error;
mod float_literal;
mod module_text;
mod python_files;
mod rustfmt_layout;
mod straight_line;

use robot_model::{JointLimit, JointType};
use symbolic::OpCount;

pub use crate_files::emit_crate;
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
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FunctionOpCount {
    /// Function name (`forward_kinematics`, …, `terms`).
    pub function: &'static str,
    /// What one call executes.
    pub ops: OpCount,
}

/// The emitted module text and its operation counts.
#[derive(Clone, Debug, PartialEq)]
pub struct EmittedModule {
    /// The module's Rust source (rustfmt-clean).
    pub code: String,
    /// Operations per function, in emission order.
    pub op_counts: Vec<FunctionOpCount>,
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
