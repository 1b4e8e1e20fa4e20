//! Writes a PyO3 + maturin project around an emitted module: a Python extension
//! module `<module_name>_model` (abi3, CPython ≥ 3.9) whose functions return NumPy
//! arrays, with type stubs. See `docs/python.md`.
//!
//! Files: `pyproject.toml` (maturin backend), `Cargo.toml` (pyo3 + numpy, libc on Linux, path
//! dependency on `robot-model`), `src/model.rs` (the module), `src/lib.rs` (the
//! bindings), `<module>_model.pyi` (stubs, packaged by maturin with `py.typed`).
//!
//! The bindings are generated from one table, [`BINDINGS`]: each row names a generated
//! function, its inputs, the value it fills and the arrays read out of that value. Every
//! row gets a single-state function and a `<name>_batch` function over a leading batch
//! axis; both call the same kernel, so a batch row equals the single call bit for bit.
//! A function the generator gains is exposed by adding its row.

use std::fmt::Write as _;
use std::path::Path;

mod lanes;

use super::crate_files::{toml_string, write_file, ROBOT_MODEL_PATH};
use super::{EmitError, EmittedModule, ModuleMeta};

/// One dimension of an output array.
#[derive(Clone, Copy, Debug)]
enum Dim {
    /// A fixed size.
    Fixed(usize),
    /// The number of joints N.
    Dof,
    /// The number of task frames F (a leading axis: one block per frame).
    Frames,
}

impl Dim {
    /// The Rust expression of the size (`DOF` or a literal).
    fn rust(self) -> String {
        match self {
            Dim::Fixed(n) => n.to_string(),
            Dim::Dof => "DOF".to_owned(),
            Dim::Frames => "model::FRAMES".to_owned(),
        }
    }

    /// The size for a robot of `dof` joints.
    fn size(self, dof: usize, frames: usize) -> usize {
        match self {
            Dim::Fixed(n) => n,
            Dim::Dof => dof,
            Dim::Frames => frames,
        }
    }
}

/// One NumPy array a binding returns.
#[derive(Debug)]
struct Output {
    /// Dictionary key (or tuple position's name in the stubs).
    key: &'static str,
    /// Rust expression, on the kernel's `value`, of the term as a column-major `&[f64]`.
    source: &'static str,
    /// Shape: `[n]` for a vector, `[rows, cols]` for a matrix (source column-major).
    shape: &'static [Dim],
    /// What it is, for the docstring.
    doc: &'static str,
}

impl Output {
    /// The array `key`, read as `source` on the kernel's `value`, of `shape`.
    const fn new(
        key: &'static str,
        source: &'static str,
        shape: &'static [Dim],
        doc: &'static str,
    ) -> Output {
        Output {
            key,
            source,
            shape,
            doc,
        }
    }
}

/// How a binding returns its outputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Returns {
    /// The one output array.
    Array,
    /// A tuple of the outputs, in order.
    Tuple,
    /// A dict keyed by [`Output::key`].
    Dict,
}

/// One generated function exposed to Python.
#[derive(Debug)]
struct Binding {
    /// Python name (the batch variant is `<name>_batch`).
    name: &'static str,
    /// Docstring's first line.
    doc: &'static str,
    /// Whether it takes q̇ besides q.
    needs_dq: bool,
    /// A third joint-space input after q and q̇ (`ddq` for inverse dynamics, `tau` for
    /// forward dynamics), called `x` in the kernel's call.
    third: Option<&'static str>,
    /// Rust type of the value the generated function fills.
    value_type: &'static str,
    /// Rust expression of that value before the call.
    value_init: &'static str,
    /// The call filling `value` from `q` (and `dq`), both `&[f64; DOF]`.
    call: &'static str,
    /// The arrays read out of `value`.
    outputs: &'static [Output],
    /// How they are returned.
    returns: Returns,
    /// Whether the batch runs the lane kernel (`lanes::<name>`, [`lanes::LANES`] states
    /// per call) when the module's function could be rewritten over lanes.
    lanes: bool,
}

/// The arrays the bindings return, one row each: key, source on the kernel's `value`,
/// shape, docstring text.
#[rustfmt::skip] // a table: one row per array
mod arrays {
    use super::Dim::{Dof, Fixed, Frames};
    use super::Output;

    pub(super) const POSITION: Output = Output::new("pos", "&value.position", &[Fixed(3)], "tip position p(q) in the base frame [m]");
    pub(super) const ROTATION: Output = Output::new("rot", "value.rotation.as_flattened()", &[Fixed(3), Fixed(3)], "tip rotation R(q), tip to base");
    pub(super) const JACOBIAN: Output = Output::new("J", "value.jacobian.as_flattened()", &[Fixed(6), Dof], "geometric Jacobian J(q) of the tip origin, base frame, linear rows first");
    pub(super) const JACOBIAN_DOT_QDOT: Output = Output::new("jdqd", "&value.jacobian_dot_qdot", &[Fixed(6)], "J̇(q, q̇) q̇, the tip's classical acceleration at q̈ = 0 (linear, angular)");
    pub(super) const MASS_MATRIX: Output = Output::new("M", "value.mass_matrix.as_flattened()", &[Dof, Dof], "joint-space mass matrix M(q)");
    pub(super) const CORIOLIS: Output = Output::new("c", "&value.coriolis", &[Dof], "Coriolis and centrifugal torques c(q, q̇) = C(q, q̇) q̇");
    pub(super) const GRAVITY: Output = Output::new("g", "&value.gravity", &[Dof], "gravity torques g(q)");

    pub(super) const FRAME_POSITIONS: Output = Output::new("pos", "value.positions.as_flattened()", &[Frames, Fixed(3)], "position of every task frame (FRAME_NAMES order) in the base frame [m]");
    pub(super) const FRAME_ROTATIONS: Output = Output::new("rot", "value.rotations.as_flattened().as_flattened()", &[Frames, Fixed(3), Fixed(3)], "rotation of every task frame, frame to base");
    pub(super) const FRAME_JACOBIANS: Output = Output::new("J", "value.jacobians.as_flattened().as_flattened()", &[Frames, Fixed(6), Dof], "geometric Jacobian of every task frame (zero columns off its branch)");
    pub(super) const FRAME_JACOBIAN_DOT_QDOT: Output = Output::new("jdqd", "value.jacobian_dot_qdot.as_flattened()", &[Frames, Fixed(6)], "J̇q̇ of every task frame, its classical acceleration at q̈ = 0");
    pub(super) const TORQUES: Output = Output::new("tau", "&value.joints", &[Dof], "joint torques τ = M(q) q̈ + c(q, q̇) + g(q)");
    pub(super) const ACCELERATIONS: Output = Output::new("ddq", "&value.joints", &[Dof], "joint accelerations q̈ = M(q)⁻¹ (τ − c(q, q̇) − g(q))");
}

use arrays::{
    ACCELERATIONS, CORIOLIS, FRAME_JACOBIANS, FRAME_JACOBIAN_DOT_QDOT, FRAME_POSITIONS,
    FRAME_ROTATIONS, GRAVITY, JACOBIAN, JACOBIAN_DOT_QDOT, MASS_MATRIX, POSITION, ROTATION,
    TORQUES,
};

/// Every generated function the Python module exposes.
const BINDINGS: &[Binding] = &[
    Binding {
        name: "terms",
        doc: "Every term at (q, q̇) in one fused call: a dict of separate arrays.",
        needs_dq: true,
        third: None,
        value_type: "robot_model::Terms<DOF>",
        value_init: "robot_model::Terms::<DOF>::default()",
        call: "model::terms(q, dq, &mut value)",
        outputs: &[
            MASS_MATRIX,
            CORIOLIS,
            GRAVITY,
            JACOBIAN,
            JACOBIAN_DOT_QDOT,
            POSITION,
            ROTATION,
        ],
        returns: Returns::Dict,
        lanes: true,
    },
    Binding {
        name: "forward_kinematics",
        doc: "Tip pose at q: (position, rotation).",
        needs_dq: false,
        third: None,
        value_type: "robot_model::Pose",
        value_init: "robot_model::Pose::default()",
        call: "model::forward_kinematics(q, &mut value)",
        outputs: &[POSITION, ROTATION],
        returns: Returns::Tuple,
        lanes: false,
    },
    Binding {
        name: "jacobian",
        doc: "Geometric Jacobian J(q) (6 × N, base frame, linear rows first).",
        needs_dq: false,
        third: None,
        value_type: "Jacobian",
        value_init: "Jacobian { jacobian: [[0.0; 6]; DOF] }",
        call: "model::jacobian(q, &mut value.jacobian)",
        outputs: &[JACOBIAN],
        returns: Returns::Array,
        lanes: false,
    },
    Binding {
        name: "jacobian_derivative",
        doc: "Time derivative J̇(q, q̇) of the Jacobian (6 × N).",
        needs_dq: true,
        third: None,
        value_type: "Jacobian",
        value_init: "Jacobian { jacobian: [[0.0; 6]; DOF] }",
        call: "model::jacobian_derivative(q, dq, &mut value.jacobian)",
        outputs: &[Output {
            key: "Jd",
            doc: "J̇(q, q̇)",
            ..JACOBIAN
        }],
        returns: Returns::Array,
        lanes: false,
    },
    Binding {
        name: "jacobian_dot_qdot",
        doc: "J̇(q, q̇) q̇: the tip's classical acceleration at q̈ = 0 (6).",
        needs_dq: true,
        third: None,
        value_type: "Twist",
        value_init: "Twist { jacobian_dot_qdot: [0.0; 6] }",
        call: "model::jacobian_dot_qdot(q, dq, &mut value.jacobian_dot_qdot)",
        outputs: &[JACOBIAN_DOT_QDOT],
        returns: Returns::Array,
        lanes: false,
    },
    Binding {
        name: "mass_matrix",
        doc: "Joint-space mass matrix M(q) (N × N).",
        needs_dq: false,
        third: None,
        value_type: "Torques",
        value_init: "Torques::default()",
        call: "model::mass_matrix(q, &mut value.mass_matrix)",
        outputs: &[MASS_MATRIX],
        returns: Returns::Array,
        lanes: false,
    },
    Binding {
        name: "coriolis",
        doc: "Coriolis and centrifugal torques c(q, q̇) = C(q, q̇) q̇ (N).",
        needs_dq: true,
        third: None,
        value_type: "Torques",
        value_init: "Torques::default()",
        call: "model::coriolis(q, dq, &mut value.coriolis)",
        outputs: &[CORIOLIS],
        returns: Returns::Array,
        lanes: false,
    },
    Binding {
        name: "gravity",
        doc: "Gravity torques g(q) (N).",
        needs_dq: false,
        third: None,
        value_type: "Torques",
        value_init: "Torques::default()",
        call: "model::gravity(q, &mut value.gravity)",
        outputs: &[GRAVITY],
        returns: Returns::Array,
        lanes: false,
    },
    Binding {
        name: "inverse_dynamics",
        doc: "Inverse dynamics τ = M(q) q̈ + c(q, q̇) + g(q) (recursive Newton–Euler) (N).",
        needs_dq: true,
        third: Some("ddq"),
        value_type: "Joints",
        value_init: "Joints { joints: [0.0; DOF] }",
        call: "model::inverse_dynamics(q, dq, x, &mut value.joints)",
        outputs: &[TORQUES],
        returns: Returns::Array,
        lanes: false,
    },
    Binding {
        name: "forward_dynamics",
        doc: "Forward dynamics q̈ = M(q)⁻¹ (τ − c(q, q̇) − g(q)) (sparse factorisation along the tree) (N).",
        needs_dq: true,
        third: Some("tau"),
        value_type: "Joints",
        value_init: "Joints { joints: [0.0; DOF] }",
        call: "model::forward_dynamics(q, dq, x, &mut value.joints)",
        outputs: &[ACCELERATIONS],
        returns: Returns::Array,
        lanes: false,
    },
    Binding {
        name: "frames_terms",
        doc: "Every task frame's pose, J and J̇q̇, and M, c, g, in one fused call: a dict of separate arrays.",
        needs_dq: true,
        third: None,
        value_type: "FrameTerms",
        value_init: "FrameTerms::default()",
        call: "value.fill_from(q, dq)",
        outputs: &[
            MASS_MATRIX,
            CORIOLIS,
            GRAVITY,
            FRAME_JACOBIANS,
            FRAME_JACOBIAN_DOT_QDOT,
            FRAME_POSITIONS,
            FRAME_ROTATIONS,
        ],
        returns: Returns::Dict,
        lanes: false,
    },
    Binding {
        name: "frames_forward_kinematics",
        doc: "Pose of every task frame at q: (positions (F, 3), rotations (F, 3, 3)).",
        needs_dq: false,
        third: None,
        value_type: "FrameTerms",
        value_init: "FrameTerms::default()",
        call: "value.fill_poses_from(q)",
        outputs: &[FRAME_POSITIONS, FRAME_ROTATIONS],
        returns: Returns::Tuple,
        lanes: false,
    },
    Binding {
        name: "frames_jacobian",
        doc: "Geometric Jacobian of every task frame (F × 6 × N).",
        needs_dq: false,
        third: None,
        value_type: "FrameTerms",
        value_init: "FrameTerms::default()",
        call: "model::frames_jacobian(q, &mut value.jacobians)",
        outputs: &[FRAME_JACOBIANS],
        returns: Returns::Array,
        lanes: false,
    },
];

/// The fixed part of `src/lib.rs`: input checks, array helpers, value holders.
const LIB_PRELUDE: &str = r#"use numpy::{
    PyArray, PyArrayDescrMethods, PyArrayDyn, PyArrayMethods, PyUntypedArray,
    PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

#[allow(clippy::all, dead_code)]
mod model;

use model::DOF;

/// Holder of a Jacobian-shaped result, so every kernel fills a `value`.
struct Jacobian {
    jacobian: [[f64; 6]; DOF],
}

/// Holder of a 6-vector result.
struct Twist {
    jacobian_dot_qdot: [f64; 6],
}

/// Holder of the joint-space results (one of them is filled per call).
struct Torques {
    mass_matrix: [[f64; DOF]; DOF],
    coriolis: [f64; DOF],
    gravity: [f64; DOF],
}

impl Default for Torques {
    fn default() -> Self {
        Torques {
            mass_matrix: [[0.0; DOF]; DOF],
            coriolis: [0.0; DOF],
            gravity: [0.0; DOF],
        }
    }
}

/// Holder of a joint-space vector result (inverse or forward dynamics).
struct Joints {
    joints: [f64; DOF],
}

/// Every task frame's terms, each kind contiguous frame after frame.
struct FrameTerms {
    positions: [[f64; 3]; model::FRAMES],
    rotations: [[[f64; 3]; 3]; model::FRAMES],
    jacobians: [[[f64; 6]; DOF]; model::FRAMES],
    jacobian_dot_qdot: [[f64; 6]; model::FRAMES],
    mass_matrix: [[f64; DOF]; DOF],
    coriolis: [f64; DOF],
    gravity: [f64; DOF],
}

impl Default for FrameTerms {
    fn default() -> Self {
        FrameTerms {
            positions: [[0.0; 3]; model::FRAMES],
            rotations: [[[0.0; 3]; 3]; model::FRAMES],
            jacobians: [[[0.0; 6]; DOF]; model::FRAMES],
            jacobian_dot_qdot: [[0.0; 6]; model::FRAMES],
            mass_matrix: [[0.0; DOF]; DOF],
            coriolis: [0.0; DOF],
            gravity: [0.0; DOF],
        }
    }
}

impl FrameTerms {
    /// Everything, from the fused `model::tree_terms`.
    fn fill_from(&mut self, q: &[f64; DOF], dq: &[f64; DOF]) {
        let mut terms = robot_model::TreeTerms::<DOF, { model::FRAMES }>::default();
        model::tree_terms(q, dq, &mut terms);
        self.set_poses(&terms.poses);
        self.jacobians = terms.jacobians;
        self.jacobian_dot_qdot = terms.jacobian_dot_qdot;
        self.mass_matrix = terms.mass_matrix;
        self.coriolis = terms.coriolis;
        self.gravity = terms.gravity;
    }

    /// The poses, from `model::frames_forward_kinematics`.
    fn fill_poses_from(&mut self, q: &[f64; DOF]) {
        let mut poses = [robot_model::Pose::default(); model::FRAMES];
        model::frames_forward_kinematics(q, &mut poses);
        self.set_poses(&poses);
    }

    fn set_poses(&mut self, poses: &[robot_model::Pose; model::FRAMES]) {
        for (f, pose) in poses.iter().enumerate() {
            self.positions[f] = pose.position;
            self.rotations[f] = pose.rotation;
        }
    }
}

fn value_error(message: String) -> PyErr {
    PyValueError::new_err(message)
}

/// `(a, b, …)`, as NumPy prints a shape.
fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => {
            let parts: Vec<String> = shape.iter().map(ToString::to_string).collect();
            format!("({})", parts.join(", "))
        }
    }
}

/// `value` as a float64 NumPy array of `ndim` dimensions, else a ValueError naming `name`.
fn float64_array<'a, 'py>(
    name: &str,
    value: &'a Bound<'py, PyAny>,
    ndim: usize,
) -> PyResult<&'a Bound<'py, PyArrayDyn<f64>>> {
    let untyped = value.cast::<PyUntypedArray>().map_err(|_| {
        let kind = value
            .get_type()
            .name()
            .map(|n| n.to_string())
            .unwrap_or_else(|_| "?".to_owned());
        value_error(format!("{name} must be a float64 NumPy array, got {kind}"))
    })?;
    let dtype = untyped.dtype();
    if !dtype.is_equiv_to(&numpy::dtype::<f64>(value.py())) {
        return Err(value_error(format!(
            "{name} has dtype {dtype}, expected float64"
        )));
    }
    if untyped.ndim() != ndim {
        return Err(value_error(format!(
            "{name} has shape {}, expected {} dimension(s)",
            shape_text(untyped.shape()),
            ndim
        )));
    }
    value
        .cast::<PyArrayDyn<f64>>()
        .map_err(|e| value_error(format!("{name}: {e}")))
}

/// `value` if it is a 1-d array of N native float64 values (any strides), all finite,
/// read straight through its data pointer; `None` for anything else, which [`state`]
/// then checks (and explains) the slow way. Skipping rust-numpy's dtype objects and
/// borrow checks saves ~70 ns per argument (docs/benchmarks.md, "Python module").
#[inline]
fn state_fast(value: &Bound<'_, PyAny>) -> Option<[f64; DOF]> {
    let array = value.cast::<PyUntypedArray>().ok()?;
    if array.ndim() != 1 || array.shape()[0] != DOF {
        return None;
    }
    // SAFETY: a live NumPy array (checked by the cast above), the GIL held: its fields
    // are readable and its descriptor pointer is set.
    let (descr, data) = unsafe {
        let fields = numpy::npyffi::_PyArray_GET_ITEM_DATA(array.as_array_ptr());
        ((*fields).descr, (*fields).data as *const u8)
    };
    // Native float64 is one builtin descriptor; an equivalent one that is a different
    // object (with metadata, say) takes the slow path, which accepts it too.
    if descr != numpy::dtype::<f64>(value.py()).as_dtype_ptr() {
        return None;
    }
    let stride = array.strides()[0];
    let mut out = [0.0; DOF];
    for (i, slot) in out.iter_mut().enumerate() {
        // SAFETY: element i of a 1-d array of DOF float64 values lies at data + i·stride
        // bytes (NumPy's layout, for any stride, negative too); read unaligned in case
        // the array is not aligned. The GIL is held and this module never holds a Rust
        // borrow of a caller's array, so nothing writes the data while it is copied.
        *slot = unsafe { (data.offset(i as isize * stride) as *const f64).read_unaligned() };
    }
    out.iter().all(|x| x.is_finite()).then_some(out)
}

/// One joint-space vector (`q` or `dq`): a float64 array or a sequence of N finite floats.
fn state(name: &str, value: &Bound<'_, PyAny>) -> PyResult<[f64; DOF]> {
    if let Some(out) = state_fast(value) {
        return Ok(out);
    }
    let mut out = [0.0; DOF];
    if value.cast::<PyUntypedArray>().is_ok() {
        let array = float64_array(name, value, 1)?;
        if array.shape() != [DOF] {
            return Err(value_error(format!(
                "{name} has shape {}, expected ({DOF},)",
                shape_text(array.shape())
            )));
        }
        // SAFETY: the GIL is held and this module never holds a Rust borrow of a caller's
        // array, so nothing writes the data while it is copied.
        match unsafe { array.as_slice() } {
            Ok(data) => out.copy_from_slice(data),
            Err(_) => {
                // Not contiguous (a strided view): copy through a checked borrow.
                let view = array.readonly();
                for (slot, x) in out.iter_mut().zip(view.as_array().iter()) {
                    *slot = *x;
                }
            }
        }
    } else {
        let values: Vec<f64> = value.extract().map_err(|_| {
            value_error(format!(
                "{name} must be a float64 NumPy array or a sequence of {DOF} floats"
            ))
        })?;
        if values.len() != DOF {
            return Err(value_error(format!(
                "{name} has {} values, expected {DOF}",
                values.len()
            )));
        }
        out.copy_from_slice(&values);
    }
    if let Some(i) = out.iter().position(|x| !x.is_finite()) {
        return Err(value_error(format!(
            "{name}[{i}] is {}: every value must be finite",
            out[i]
        )));
    }
    Ok(out)
}

/// A batch of joint-space vectors (`Q` or `DQ`): a float64 array of shape (B, N), finite.
fn states(name: &str, value: &Bound<'_, PyAny>) -> PyResult<Vec<[f64; DOF]>> {
    let array = float64_array(name, value, 2)?;
    if array.shape()[1] != DOF {
        return Err(value_error(format!(
            "{name} has shape {}, expected (B, {DOF})",
            shape_text(array.shape())
        )));
    }
    let rows = array.shape()[0];
    let mut out: Vec<[f64; DOF]> = Vec::new();
    out.try_reserve_exact(rows).map_err(|_| {
        pyo3::exceptions::PyMemoryError::new_err(format!(
            "{name} has {rows} rows: cannot allocate their copy"
        ))
    })?;
    out.resize(rows, [0.0; DOF]);
    // SAFETY: the GIL is held and this module never holds a Rust borrow of a caller's
    // array, so nothing writes the data while it is copied.
    match unsafe { array.as_slice() } {
        Ok(data) if array.is_c_contiguous() => {
            for (row, chunk) in out.iter_mut().zip(data.chunks_exact(DOF)) {
                row.copy_from_slice(chunk);
            }
        }
        _ => {
            // Strided or Fortran-ordered: copy through a checked view.
            let view = array.readonly();
            for (row, values) in out.iter_mut().zip(view.as_array().outer_iter()) {
                for (slot, x) in row.iter_mut().zip(values.iter()) {
                    *slot = *x;
                }
            }
        }
    }
    if !out.iter().flatten().all(|x| x.is_finite()) {
        for (b, row) in out.iter().enumerate() {
            if let Some(i) = row.iter().position(|x| !x.is_finite()) {
                return Err(value_error(format!(
                    "{name}[{b}, {i}] is {}: every value must be finite",
                    row[i]
                )));
            }
        }
    }
    Ok(out)
}

/// The name of `value`'s type, for messages.
fn type_name(value: &Bound<'_, PyAny>) -> String {
    value
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".to_owned())
}

/// `out[key]` of a batch call's `out` dict, else a ValueError.
fn out_item<'py>(out: &Bound<'py, PyAny>, key: &str) -> PyResult<Bound<'py, PyAny>> {
    let dict = out.cast::<PyDict>().map_err(|_| {
        value_error(format!(
            "out must be a dict of arrays (as the function returns), got {}",
            type_name(out)
        ))
    })?;
    dict.get_item(key)?
        .ok_or_else(|| value_error(format!("out has no key '{key}'")))
}

/// `out[index]` of a batch call's `out` tuple of `len` arrays, else a ValueError.
fn out_index<'py>(out: &Bound<'py, PyAny>, index: usize, len: usize) -> PyResult<Bound<'py, PyAny>> {
    let tuple = out.cast::<PyTuple>().map_err(|_| {
        value_error(format!("out must be a tuple of {len} arrays, got {}", type_name(out)))
    })?;
    if tuple.len() != len {
        return Err(value_error(format!(
            "out has {} items, expected a tuple of {len} arrays",
            tuple.len()
        )));
    }
    tuple.get_item(index)
}

/// `item` as a C-contiguous float64 array of exactly `shape` to write a batch result
/// into, else a ValueError naming `name`.
fn out_array<'py>(
    item: Bound<'py, PyAny>,
    name: &str,
    shape: &[usize],
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let array = float64_array(name, &item, shape.len())?.clone();
    if array.shape() != shape {
        return Err(value_error(format!(
            "{name} has shape {}, expected {}",
            shape_text(array.shape()),
            shape_text(shape)
        )));
    }
    if !array.is_c_contiguous() {
        return Err(value_error(format!("{name} must be C-contiguous")));
    }
    Ok(array)
}

/// Asks Linux (5.14 or later) to map every page of `data`, a new batch output about to be
/// written entirely, in one call (`MADV_POPULATE_WRITE`) instead of one page fault per
/// page as the batch loop reaches it: those faults cost more than the terms of a
/// fresh 10,000-state batch (docs/benchmarks.md, "Python module"). Outputs under 1 MiB
/// (already mapped heap memory, usually) are left alone; on an error (EINVAL before
/// 5.14) the pages fault in as before. Contents are unchanged.
#[cfg(target_os = "linux")]
fn prefault(data: &mut [f64]) {
    const MIN_BYTES: usize = 1 << 20;
    let bytes = std::mem::size_of_val(data);
    if bytes < MIN_BYTES {
        return;
    }
    // SAFETY: sysconf only reads a system constant.
    let page = match usize::try_from(unsafe { libc::sysconf(libc::_SC_PAGESIZE) }) {
        Ok(page) if page > 0 => page,
        _ => return,
    };
    let begin = data.as_mut_ptr() as usize;
    let start = begin.next_multiple_of(page);
    let end = (begin + bytes) / page * page;
    if end > start {
        // SAFETY: [start, end) lies inside `data`, which this module owns exclusively until
        // the call returns; MADV_POPULATE_WRITE only maps the pages, it never changes their
        // contents, and its result is ignored on purpose (advice only).
        let _ = unsafe {
            libc::madvise(start as *mut libc::c_void, end - start, libc::MADV_POPULATE_WRITE)
        };
    }
}

/// Elsewhere the pages fault in as the batch writes them.
#[cfg(not(target_os = "linux"))]
fn prefault(_data: &mut [f64]) {}

/// Most bytes of released batch outputs [`BATCH_CACHE`] keeps for the next batches.
const BATCH_CACHE_LIMIT: usize = 64 << 20;

/// The memory of batch outputs NumPy has released, for the next batch outputs of the same
/// sizes: reused, it is already mapped, so a fresh batch costs no page faults (without
/// it glibc returns the memory of each dropped 10,000-state result to the kernel, and the
/// next batch faults all of it in again: docs/benchmarks.md, "Python module"). At most
/// [`BATCH_CACHE_LIMIT`] bytes; `clear_batch_cache()` empties it.
static BATCH_CACHE: std::sync::Mutex<Vec<Vec<f64>>> = std::sync::Mutex::new(Vec::new());

/// The cached buffers, or `None` if a thread panicked while holding them (the cache is
/// then skipped: a fresh buffer is always correct).
fn batch_cache() -> Option<std::sync::MutexGuard<'static, Vec<Vec<f64>>>> {
    BATCH_CACHE.lock().ok()
}

/// Bytes held by `buffers`.
fn bytes_of(buffers: &[Vec<f64>]) -> usize {
    buffers.iter().map(|b| std::mem::size_of_val(b.as_slice())).sum()
}

/// The memory of one batch output array (its NumPy base object): given back to
/// [`BATCH_CACHE`] when NumPy frees the array and every view of it.
#[pyclass(frozen)]
struct BatchBuffer {
    data: Vec<f64>,
}

impl Drop for BatchBuffer {
    fn drop(&mut self) {
        let data = std::mem::take(&mut self.data);
        let bytes = std::mem::size_of_val(data.as_slice());
        if bytes == 0 || bytes > BATCH_CACHE_LIMIT {
            return;
        }
        let Some(mut cache) = batch_cache() else {
            return;
        };
        // Oldest first out until the new buffer fits.
        let mut cached = bytes_of(&cache);
        while cached + bytes > BATCH_CACHE_LIMIT && !cache.is_empty() {
            let oldest = cache.remove(0);
            cached -= std::mem::size_of_val(oldest.as_slice());
        }
        cache.push(data);
    }
}

/// A C-contiguous float64 array of `shape` for a fresh batch output: a released buffer of
/// exactly that size from [`BATCH_CACHE`] if there is one, else a new zeroed buffer
/// (mapped in one call on Linux, [`prefault`]). Every element is overwritten by the batch.
fn batch_array<'py>(py: Python<'py>, shape: &[usize]) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let len: usize = shape.iter().product();
    let reused = batch_cache().and_then(|mut cache| {
        let position = cache.iter().rposition(|b| b.len() == len)?;
        Some(cache.swap_remove(position))
    });
    let mut data = match reused {
        Some(data) => data,
        None => {
            let mut data = zeroed_buffer(len)?;
            prefault(&mut data);
            data
        }
    };
    let pointer = data.as_mut_ptr();
    // Moving the Vec into the buffer object leaves its heap memory where it is.
    let buffer = Bound::new(py, BatchBuffer { data })?;
    // SAFETY: `pointer` addresses the `len` initialised f64 owned by `buffer`, which never
    // touches them again until NumPy drops it; the array takes `buffer` as its base, so
    // the memory lives as long as the array and every view of it.
    let view = unsafe { numpy::ndarray::ArrayViewMutD::from_shape_ptr(numpy::ndarray::IxDyn(shape), pointer) };
    // SAFETY: as above; NumPy gets a writeable array over that memory with `buffer` as base.
    Ok(unsafe { PyArrayDyn::borrow_from_array(&view, buffer.into_any()) })
}

/// `len` zeros as new memory (calloc-like: the pages are mapped as they are first written),
/// or MemoryError if the allocator refuses, as NumPy itself would raise.
fn zeroed_buffer(len: usize) -> PyResult<Vec<f64>> {
    let refused = || {
        pyo3::exceptions::PyMemoryError::new_err(format!(
            "cannot allocate {len} float64 values for a batch output"
        ))
    };
    if len == 0 {
        return Ok(Vec::new());
    }
    let layout = std::alloc::Layout::array::<f64>(len).map_err(|_| refused())?;
    // SAFETY: the layout has a non-zero size (len > 0).
    let pointer = unsafe { std::alloc::alloc_zeroed(layout) }.cast::<f64>();
    if pointer.is_null() {
        return Err(refused());
    }
    // SAFETY: `pointer` was just allocated by the global allocator with the layout of
    // `len` f64 (capacity `len`), and zeroed memory is `len` valid f64 values 0.0.
    Ok(unsafe { Vec::from_raw_parts(pointer, len, len) })
}

/// Bytes of released batch outputs the module keeps for the next batches (at most 64 MiB).
#[pyfunction]
fn batch_cache_bytes() -> usize {
    batch_cache().map_or(0, |cache| bytes_of(&cache))
}

/// Gives the kept memory of released batch outputs back to the allocator.
#[pyfunction]
fn clear_batch_cache() {
    let buffers = batch_cache().map(|mut cache| std::mem::take(&mut *cache));
    drop(buffers);
}

/// Fewest rows a thread of a batch is given: below that, starting a thread costs more
/// than the rows it would take over.
const ROWS_PER_THREAD: usize = 256;
/// Most threads a batch is split over.
const MAX_THREADS: i64 = 1024;

/// The rows of a batch of `rows` states as contiguous parts, one per thread: `threads`
/// of them (0: one per CPU core, `std::thread::available_parallelism`), fewer when a part
/// would have under ROWS_PER_THREAD rows; each part but the last a multiple of `align`
/// rows (the lane kernel's chunk). ValueError for a negative or too large `threads`.
fn batch_parts(threads: i64, rows: usize, align: usize) -> PyResult<Vec<std::ops::Range<usize>>> {
    if !(0..=MAX_THREADS).contains(&threads) {
        return Err(value_error(format!(
            "threads must be between 0 (one per CPU core) and {MAX_THREADS}, got {threads}"
        )));
    }
    let wanted = match usize::try_from(threads) {
        Ok(0) | Err(_) => std::thread::available_parallelism().map_or(1, |n| n.get()),
        Ok(n) => n,
    };
    let count = wanted.min(rows / ROWS_PER_THREAD).max(1);
    let per_part = rows.div_ceil(count).next_multiple_of(align.max(1)).max(1);
    // An empty batch is one empty part.
    Ok((0..rows.max(1))
        .step_by(per_part)
        .map(|start| start..(start + per_part).min(rows))
        .collect())
}

/// A new dict of `keys` in that order (values None, replaced by the caller), copied from
/// a template built once in `template`: copying a dict of the final size clones its key
/// table, ~30 ns cheaper than growing a new dict to seven keys (docs/benchmarks.md).
fn dict_with_keys<'py>(
    py: Python<'py>,
    template: &pyo3::sync::PyOnceLock<Py<PyDict>>,
    keys: &[&str],
) -> PyResult<Bound<'py, PyDict>> {
    let template = template.get_or_try_init(py, || -> PyResult<Py<PyDict>> {
        let dict = PyDict::new(py);
        for key in keys {
            dict.set_item(pyo3::types::PyString::intern(py, key), py.None())?;
        }
        Ok(dict.unbind())
    })?;
    template.bind(py).copy()
}

/// Copies `blocks` consecutive column-major `rows` × `cols` matrices (`cols` = 1: vectors)
/// to `out`, each row-major. Always inlined, like [`pooled_array_of`], so that every call
/// site's sizes are constants: with run-time sizes the indexed double loop and its bounds
/// checks were a quarter of a single call's instructions (docs/benchmarks.md).
#[inline(always)]
fn store(source: &[f64], blocks: usize, rows: usize, cols: usize, out: &mut [f64]) {
    let size = rows * cols;
    for block in 0..blocks {
        let source = &source[block * size..(block + 1) * size];
        let out = &mut out[block * size..(block + 1) * size];
        for row in 0..rows {
            for col in 0..cols {
                out[row * cols + col] = source[col * rows + row];
            }
        }
    }
}

/// The data of an array created by this module, for filling it.
///
/// # Safety
/// `array` must have been created by this module and not yet been handed to Python, so
/// that the returned slice is the only access to its data while it is alive.
// The exclusive slice from a shared handle is this function's unsafe contract (as for
// rust-numpy's own `as_slice_mut`), which clippy cannot see.
#[allow(clippy::mut_from_ref)]
unsafe fn data_of<'a, D: numpy::ndarray::Dimension>(
    array: &'a Bound<'_, PyArray<f64, D>>,
) -> PyResult<&'a mut [f64]> {
    // SAFETY: forwarded to the caller: no other reference to the data exists.
    unsafe { array.as_slice_mut() }
        .map_err(|e| PyRuntimeError::new_err(format!("new array not contiguous: {e}")))
}

/// The arrays that earlier single calls returned for one output, kept so that a call can
/// refill one that nothing else references any more instead of creating a new array:
/// creating and freeing NumPy arrays was most of a single call's time (docs/python.md).
/// A Python list of [`POOL_DEPTH`] slots (None or an array made by [`array_of`]).
type ArrayPool = pyo3::sync::PyOnceLock<Py<pyo3::types::PyList>>;

/// Arrays kept per output: two, so that `r = terms(q, dq)` in a loop finds the result
/// before the previous one free (that one is still bound to `r` during the call).
const POOL_DEPTH: usize = 2;

/// An array of `shape` filled from `source` as [`array_of`] does: one of `pool`'s arrays
/// if nothing but the pool references it and it is still what this module made (shape,
/// float64, C-contiguous, writeable, owning its data), else a new one, kept in the pool.
/// Always inlined: the layout becomes a constant of each call site for [`store`].
#[inline(always)]
fn pooled_array_of<'py, D: numpy::ndarray::Dimension>(
    py: Python<'py>,
    pool: &ArrayPool,
    shape: D,
    source: &[f64],
    layout: (usize, usize, usize),
) -> PyResult<Bound<'py, PyArray<f64, D>>> {
    let list = pool
        .get_or_try_init(py, || {
            pyo3::types::PyList::new(py, (0..POOL_DEPTH).map(|_| py.None())).map(Bound::unbind)
        })?
        .bind(py);
    let mut empty = None;
    for slot in 0..POOL_DEPTH {
        let entry = list.get_item(slot)?;
        if entry.is_none() {
            empty.get_or_insert(slot);
            continue;
        }
        // Two references: the pool's and `entry`. Any other (a result dict, a variable,
        // a view's base) means Python still holds the array.
        // SAFETY: `entry` is a live object (the GIL is held).
        if unsafe { pyo3::ffi::Py_REFCNT(entry.as_ptr()) } != 2 {
            continue;
        }
        // SAFETY: only this function puts objects into the pool, each an array made by
        // `array_of` (an ndarray's Python type cannot be reassigned); what Python could
        // have changed since (shape, dtype, strides, flags) is checked before its data is
        // touched.
        let array = unsafe { entry.cast_unchecked::<PyArray<f64, D>>() };
        if still_as_made(array, shape.slice()) {
            // SAFETY: nothing but the pool references the array, the GIL is held, and it
            // is C-contiguous float64 of `shape` (checked just above).
            store(source, layout.0, layout.1, layout.2, unsafe { data_of(array) }?);
            return Ok(array.clone());
        }
        empty.get_or_insert(slot);
    }
    let array = array_of(py, shape, source, layout)?;
    if let Some(slot) = empty {
        list.set_item(slot, &array)?;
    }
    Ok(array)
}

/// Whether `array` still has `shape`, float64 elements, C-contiguous writeable aligned
/// data of its own and no base: what [`array_of`] made.
fn still_as_made<D: numpy::ndarray::Dimension>(array: &Bound<'_, PyArray<f64, D>>, shape: &[usize]) -> bool {
    const FLAGS: std::ffi::c_int = numpy::npyffi::NPY_ARRAY_C_CONTIGUOUS
        | numpy::npyffi::NPY_ARRAY_WRITEABLE
        | numpy::npyffi::NPY_ARRAY_ALIGNED
        | numpy::npyffi::NPY_ARRAY_OWNDATA;
    // SAFETY: `array` is a live ndarray (its type was checked when it was made); its
    // header fields are read, not its data.
    let raw = unsafe { &*array.as_array_ptr() };
    raw.fields.flags & FLAGS == FLAGS
        && raw.fields.base.is_null()
        && std::ptr::eq(raw.fields.descr, float64_descr(array.py()))
        && array.shape() == shape
}

/// NumPy's float64 descriptor, which every array of [`array_of`] points to (while its
/// `dtype` is not reassigned).
fn float64_descr(py: Python<'_>) -> *mut numpy::npyffi::PyArray_Descr {
    static DESCR: pyo3::sync::PyOnceLock<Py<numpy::PyArrayDescr>> = pyo3::sync::PyOnceLock::new();
    DESCR
        .get_or_init(py, || numpy::dtype::<f64>(py).unbind())
        .as_ptr()
        .cast()
}

/// A new C-ordered float64 array of `shape`, filled from `source` (`blocks` column-major
/// `rows` × `cols` matrices).
fn array_of<'py, D: numpy::ndarray::Dimension>(
    py: Python<'py>,
    shape: D,
    source: &[f64],
    (blocks, rows, cols): (usize, usize, usize),
) -> PyResult<Bound<'py, PyArray<f64, D>>> {
    debug_assert_eq!(blocks * rows * cols, source.len());
    debug_assert_eq!(shape.size(), source.len());
    // SAFETY: uninitialised until `store` below writes every one of its elements
    // (blocks·rows·cols = source.len() = the array's size); not handed out before.
    let array = unsafe { PyArray::<f64, D>::new(py, shape, false) };
    // SAFETY: the array was just created here and is not shared yet.
    store(source, blocks, rows, cols, unsafe { data_of(&array) }?);
    Ok(array)
}
"#;

/// The Python name of the extension module of `meta`.
fn python_module_name(meta: &ModuleMeta) -> String {
    format!("{}_model", meta.module_name)
}

fn shape_rust(shape: &[Dim]) -> String {
    let dims: Vec<String> = shape.iter().map(|d| d.rust()).collect();
    format!("[{}]", dims.join(", "))
}

/// The shape as Python prints it, for `sizes` = (joints, frames).
fn shape_python(shape: &[Dim], sizes: (usize, usize), batch: bool) -> String {
    let mut dims: Vec<String> = shape
        .iter()
        .map(|d| d.size(sizes.0, sizes.1).to_string())
        .collect();
    if batch {
        dims.insert(0, "B".to_owned());
    }
    match dims.as_slice() {
        [one] => format!("({one},)"),
        _ => format!("({})", dims.join(", ")),
    }
}

/// `a * b * …` of Rust expressions, without the factors that are `1` (`1` if all are).
fn product_text(factors: &[&str]) -> String {
    let kept: Vec<&str> = factors.iter().copied().filter(|f| *f != "1").collect();
    if kept.is_empty() {
        "1".to_owned()
    } else {
        kept.join(" * ")
    }
}

/// (blocks, rows, cols) of an output: a leading `Frames` axis makes one block per
/// frame, each a column-major `rows` × `cols` matrix (`cols` = 1: a vector).
fn blocks_rows_cols(shape: &[Dim]) -> (String, String, String) {
    let (count, rest) = match shape {
        [Dim::Frames, rest @ ..] => (Dim::Frames.rust(), rest),
        _ => ("1".to_owned(), shape),
    };
    let (rows, cols) = match rest {
        [n] => (n.rust(), "1".to_owned()),
        [r, c] => (r.rust(), c.rust()),
        _ => ("0".to_owned(), "0".to_owned()),
    };
    (count, rows, cols)
}

/// The docstring of one binding (single or batch) for `dof` joints.
/// `sizes` = (joints, frames).
fn docstring(binding: &Binding, sizes: (usize, usize), batch: bool) -> String {
    let dof = sizes.0;
    let (q, dq) = if batch { ("Q", "DQ") } else { ("q", "dq") };
    let mut text = String::new();
    if batch {
        let _ = writeln!(
            text,
            "{} Batch over the leading axis of {q}{}, without the GIL.",
            binding.doc,
            binding_inputs(binding)
                .iter()
                .skip(1)
                .map(|(_, upper)| format!(" and {upper}"))
                .collect::<String>()
        );
    } else {
        let _ = writeln!(text, "{}", binding.doc);
    }
    text.push('\n');
    let _ = writeln!(
        text,
        "{q}: float64 array of shape {}{}.",
        if batch {
            format!("(B, {dof})")
        } else {
            format!("({dof},)")
        },
        if batch {
            ""
        } else {
            " (or a sequence of floats)"
        }
    );
    if binding.needs_dq {
        let _ = writeln!(text, "{dq}: joint velocities, same shape as {q}.");
    }
    if let Some(third) = binding.third {
        let name = if batch {
            third.to_uppercase()
        } else {
            third.to_owned()
        };
        let what = if third == "tau" {
            "joint torques"
        } else {
            "joint accelerations"
        };
        let _ = writeln!(text, "{name}: {what}, same shape as {q}.");
    }
    let _ = writeln!(
        text,
        "Returns {}:",
        match binding.returns {
            Returns::Array => "a float64 array",
            Returns::Tuple => "a tuple of float64 arrays",
            Returns::Dict => "a dict of float64 arrays",
        }
    );
    for output in binding.outputs {
        let _ = writeln!(
            text,
            "  {} {}: {}",
            output.key,
            shape_python(output.shape, sizes, batch),
            output.doc
        );
    }
    if batch {
        text.push_str(
            "out: optional, a result of an earlier call with the same B: its arrays are\n\
             filled in place and returned (no new memory; do not touch them from another\n\
             thread during the call).\n\
             threads: rows are split over this many threads (default 1: the calling\n\
             thread only; 0: one per CPU core), at least 256 rows each; every row's\n\
             result is the same whatever the number.\n",
        );
    }
    text.push_str("Raises ValueError on a wrong shape or dtype or a non-finite value.");
    text
}

/// `text` as Rust `///` lines indented by `indent`.
fn rust_doc(text: &str) -> String {
    text.lines()
        .map(|line| {
            if line.is_empty() {
                "///\n".to_owned()
            } else {
                format!("/// {line}\n")
            }
        })
        .collect()
}

/// The return value of a binding, built from `arrays` (Rust expressions of the arrays).
fn return_expression(binding: &Binding, arrays: &[String]) -> String {
    match binding.returns {
        Returns::Array => format!("Ok({}.into_any())", arrays[0]),
        Returns::Tuple => format!(
            "Ok(PyTuple::new(py, [{}])?.into_any())",
            arrays
                .iter()
                .map(|a| format!("{a}.into_any()"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        Returns::Dict => {
            let keys: Vec<String> = binding
                .outputs
                .iter()
                .map(|o| format!("{:?}", o.key))
                .collect();
            let mut text = format!(
                "{{\n        \
                     static KEYS: pyo3::sync::PyOnceLock<Py<PyDict>> = pyo3::sync::PyOnceLock::new();\n        \
                     let out = dict_with_keys(py, &KEYS, &[{}])?;\n",
                keys.join(", ")
            );
            for (output, array) in binding.outputs.iter().zip(arrays) {
                let _ = writeln!(
                    text,
                    "        out.set_item(pyo3::intern!(py, {:?}), {array})?;",
                    output.key
                );
            }
            text.push_str("        Ok(out.into_any())\n    }");
            text
        }
    }
}

/// The Python inputs of a binding: (name, batch name), q first.
fn binding_inputs(binding: &Binding) -> Vec<(&'static str, String)> {
    let mut inputs = vec![("q", "Q".to_owned())];
    if binding.needs_dq {
        inputs.push(("dq", "DQ".to_owned()));
    }
    if let Some(third) = binding.third {
        inputs.push((third, third.to_uppercase()));
    }
    inputs
}

/// The kernel and the single and batch `#[pyfunction]`s of one binding.
/// With `lanes`, the project has `src/lanes.rs` and bindings marked `lanes` use it.
fn binding_rs(binding: &Binding, sizes: (usize, usize), lanes: bool) -> String {
    let name = binding.name;
    let mut text = String::new();
    // The kernel: the one place the generated function is called (through the lane
    // kernel, one state in every lane, where the batch uses that).
    if binding.lanes && lanes {
        let _ = writeln!(
            text,
            "/// Kernel of `{name}`: `lanes::{name}_one`, the operations of one lane of the batch's\n\
             /// kernel, so that a batch row equals the single call bit for bit.\n\
             #[inline(never)]\n\
             fn {name}_kernel(q: &[f64; DOF], dq: &[f64; DOF], _x: &[f64; DOF]) -> {ty} {{\n    \
                 lanes::{name}_one(q, dq)\n\
             }}\n",
            ty = binding.value_type,
        );
    } else {
        let _ = writeln!(
            text,
            "/// Kernel of `{name}` and `{name}_batch`: `{call}`.\n\
         #[inline(never)]\n\
         fn {name}_kernel(q: &[f64; DOF], {dq}: &[f64; DOF], {x}: &[f64; DOF]) -> {ty} {{\n    \
             let mut value = {init};\n    \
             {call};\n    \
             value\n\
         }}\n",
            call = binding.call,
            ty = binding.value_type,
            init = binding.value_init,
            dq = if binding.needs_dq { "dq" } else { "_dq" },
            x = if binding.third.is_some() { "x" } else { "_x" },
        );
    }
    let inputs = binding_inputs(binding);
    let params: Vec<String> = inputs
        .iter()
        .map(|(name, _)| format!("{name}: &Bound<'py, PyAny>"))
        .collect();
    let params = params.join(", ");
    let mut reads = String::from("let q = state(\"q\", q)?;");
    for (variable, given) in [("dq", binding.needs_dq), ("x", binding.third.is_some())] {
        let source = if variable == "dq" {
            "dq"
        } else {
            binding.third.unwrap_or("x")
        };
        if given {
            let _ = write!(
                reads,
                "\n    let {variable} = state(\"{source}\", {source})?;"
            );
        } else {
            let _ = write!(reads, "\n    let {variable} = [0.0; DOF];");
        }
    }
    // Single state: each output from its own pool of arrays.
    let mut pools = String::new();
    let arrays: Vec<String> = binding
        .outputs
        .iter()
        .enumerate()
        .map(|(k, o)| {
            let (blocks, rows, cols) = blocks_rows_cols(o.shape);
            let _ = write!(
                pools,
                "static POOL_{k}: ArrayPool = ArrayPool::new();\n    "
            );
            format!(
                "pooled_array_of(py, &POOL_{k}, numpy::ndarray::Dim({}), {}, ({blocks}, {rows}, {cols}))?",
                shape_rust(o.shape),
                o.source
            )
        })
        .collect();
    let _ = writeln!(
        text,
        "{doc}#[pyfunction]\n\
         fn {name}<'py>(py: Python<'py>, {params}) -> PyResult<Bound<'py, PyAny>> {{\n    \
             {pools}{reads}\n    \
             let value = {name}_kernel(&q, &dq, &x);\n    \
             {ret}\n\
         }}\n",
        doc = rust_doc(&docstring(binding, sizes, false)),
        ret = return_expression(binding, &arrays),
    );
    // Batch.
    let batch_params = params;
    let mut batch_reads = String::from("let q = states(\"Q\", q)?;");
    for (variable, given) in [("dq", binding.needs_dq), ("x", binding.third.is_some())] {
        let source = if variable == "dq" {
            "dq"
        } else {
            binding.third.unwrap_or("x")
        };
        let upper = source.to_uppercase();
        if given {
            let _ = write!(
                batch_reads,
                "\n    let {variable} = states(\"{upper}\", {source})?;\n    \
                 if {variable}.len() != q.len() {{\n        \
                     return Err(value_error(format!(\n            \
                         \"{upper} has {{}} rows but Q has {{}}: expected the same shape\",\n            \
                         {variable}.len(),\n            \
                         q.len()\n        \
                     )));\n    \
                 }}"
            );
        } else {
            let _ = write!(
                batch_reads,
                "\n    let {variable} = vec![[0.0; DOF]; q.len()];"
            );
            if variable == "x" && binding.lanes {
                batch_reads.push_str("\n    let _ = &x;");
            }
        }
    }
    let mut allocations = String::new();
    let mut stores = String::new();
    let mut lane_stores = String::new();
    let mut drops = String::new();
    let mut rests = String::new();
    let mut splits = String::new();
    let mut arrays = Vec::new();
    for (k, output) in binding.outputs.iter().enumerate() {
        let dims: Vec<String> = output.shape.iter().map(|d| d.rust()).collect();
        let (blocks, rows, cols) = blocks_rows_cols(output.shape);
        let _ = writeln!(
            allocations,
            "    let array_{k} = match out {{\n        \
                 None => batch_array(py, &[q.len(), {dims}])?,\n        \
                 Some(out) => out_array({item}, {label:?}, &[q.len(), {dims}])?,\n    \
             }};\n    \
             let mut guard_{k} = array_{k}\n        \
                 .try_readwrite()\n        \
                 .map_err(|e| value_error(format!(\"{label}: {{e}}\")))?;\n    \
             let data_{k} = guard_{k}\n        \
                 .as_slice_mut()\n        \
                 .map_err(|e| value_error(format!(\"{label}: {{e}}\")))?;\n    \
             let size_{k} = {size};",
            size = product_text(&[&blocks, &rows, &cols]),
            dims = dims.join(", "),
            item = match binding.returns {
                Returns::Array => "out.clone()".to_owned(),
                Returns::Tuple => format!("out_index(out, {k}, {})?", binding.outputs.len()),
                Returns::Dict => format!("out_item(out, {:?})?", output.key),
            },
            label = match binding.returns {
                Returns::Array => "out".to_owned(),
                Returns::Tuple => format!("out[{k}]"),
                Returns::Dict => format!("out['{}']", output.key),
            },
        );
        let _ = write!(drops, "drop(guard_{k});\n    ");
        let _ = writeln!(
            rests,
            "            let mut rest_{k}: &mut [f64] = &mut data_{k}[..];"
        );
        let _ = writeln!(
            splits,
            "                let (data_{k}, tail) =\n                    \
             std::mem::take(&mut rest_{k}).split_at_mut(rows.len() * size_{k});\n                \
             rest_{k} = tail;"
        );
        let _ = writeln!(
            stores,
            "            let range = b * size_{k}..(b + 1) * size_{k};\n            \
             store({src}, {blocks}, {rows}, {cols}, &mut data_{k}[range]);",
            src = output.source,
        );
        let _ = writeln!(
            lane_stores,
            "                let range = b * size_{k}..(b + 1) * size_{k};\n                \
             lanes::store_lane({src}, k, {rows}, {cols}, &mut data_{k}[range]);",
            src = output.source,
        );
        arrays.push(format!("array_{k}"));
    }
    let batch_loop = if binding.lanes && lanes {
        // LANES states per kernel call; a short last chunk repeats its last state in the
        // unused lanes, whose results are dropped.
        format!(
            "        for (chunk, (qs, dqs)) in q\n            \
                 .chunks(lanes::LANES)\n            \
                 .zip(dq.chunks(lanes::LANES))\n            \
                 .enumerate()\n        {{\n            \
                 let n = qs.len();\n            \
                 let qs: [[f64; DOF]; lanes::LANES] = std::array::from_fn(|k| qs[k.min(n - 1)]);\n            \
                 let dqs: [[f64; DOF]; lanes::LANES] = std::array::from_fn(|k| dqs[k.min(n - 1)]);\n            \
                 let value = lanes::{name}(&qs, &dqs);\n            \
                 for k in 0..n {{\n                \
                     let b = chunk * lanes::LANES + k;\n\
             {lane_stores}            \
                 }}\n        \
             }}\n"
        )
    } else {
        format!(
            "        for (b, ((q, dq), x)) in q.iter().zip(dq.iter()).zip(x.iter()).enumerate() {{\n            \
                 let value = {name}_kernel(q, dq, x);\n\
             {stores}        \
             }}\n"
        )
    };
    let _ = writeln!(
        text,
        "{doc}#[pyfunction]\n\
         #[pyo3(name = \"{name}_batch\", signature = ({signature}, out = None, threads = 1))]\n\
         fn {name}_batch<'py>(\n    \
             py: Python<'py>,\n    \
             {batch_params},\n    \
             out: Option<&Bound<'py, PyAny>>,\n    \
             threads: i64,\n\
         ) -> PyResult<Bound<'py, PyAny>> {{\n    \
             {batch_reads}\n    \
             let parts = batch_parts(threads, q.len(), {align})?;\n\
         {allocations}    \
             py.detach(|| {{\n        \
                 std::thread::scope(|scope| {{\n\
         {rests}            \
                     for (index, rows) in parts.iter().enumerate() {{\n\
         {splits}                \
                         let (q, dq, x) = (&q[rows.clone()], &dq[rows.clone()], &x[rows.clone()]);\n                \
                         let mut run = move || {{\n                    \
                             let _ = x;\n\
         {batch_loop}                \
                         }};\n                \
                         if index + 1 == parts.len() {{\n                    \
                             run();\n                \
                         }} else {{\n                    \
                             scope.spawn(run);\n                \
                         }}\n            \
                     }}\n        \
                 }});\n    \
             }});\n    \
             {drops}{ret}\n\
         }}\n",
        align = if binding.lanes && lanes { "lanes::LANES" } else { "1" },
        doc = rust_doc(&docstring(binding, sizes, true)),
        ret = return_expression(binding, &arrays),
        signature = inputs
            .iter()
            .map(|(name, _)| *name)
            .collect::<Vec<_>>()
            .join(", "),
    );
    text
}

fn lib_rs(meta: &ModuleMeta, lanes: bool) -> String {
    let sizes = (meta.joint_names.len(), meta.frame_names.len());
    let module = python_module_name(meta);
    let mut text = format!(
        "//! Python module `{module}`: the generated kinematics and dynamics of robot {robot:?}\n\
         //! as NumPy functions (generated by codegen {version}: do not edit, regenerate instead).\n\
         //!\n\
         //! Every function checks its input (shape, dtype float64, finite) and raises\n\
         //! ValueError naming the argument and the problem; `*_batch` functions run\n\
         //! without the GIL and equal a loop of single calls bit for bit.\n\n",
        robot = meta.robot_name,
        version = env!("CARGO_PKG_VERSION"),
    );
    text.push_str(LIB_PRELUDE);
    if lanes {
        text.push_str("\n#[allow(dead_code)]\nmod lanes;\n");
    }
    text.push('\n');
    for binding in BINDINGS {
        text.push_str(&binding_rs(binding, sizes, lanes));
    }
    let _ = writeln!(
        text,
        "/// Module `{module}`: functions, and the robot's constants (DOF, NAME,\n\
         /// JOINT_NAMES, GRAVITY, joint limits).\n\
         #[pymodule]\n\
         fn {module}(m: &Bound<'_, PyModule>) -> PyResult<()> {{"
    );
    for binding in BINDINGS {
        let _ = writeln!(
            text,
            "    m.add_function(wrap_pyfunction!({0}, m)?)?;\n    \
             m.add_function(wrap_pyfunction!({0}_batch, m)?)?;",
            binding.name
        );
    }
    text.push_str(
        "    m.add_function(wrap_pyfunction!(batch_cache_bytes, m)?)?;\n    \
         m.add_function(wrap_pyfunction!(clear_batch_cache, m)?)?;\n    \
         m.add(\"DOF\", DOF)?;\n    \
         m.add(\"FRAMES\", model::FRAMES)?;\n    \
         m.add(\"FRAME_NAMES\", PyTuple::new(m.py(), model::FRAME_NAMES)?)?;\n    \
         m.add(\n        \
             \"JOINT_PARENTS\",\n        \
             PyTuple::new(m.py(), model::JOINT_PARENTS.map(|p| p.map_or(-1, |i| i as i64)))?,\n    \
         )?;\n    \
         m.add(\"NAME\", model::NAME)?;\n    \
         m.add(\"JOINT_NAMES\", PyTuple::new(m.py(), model::JOINT_NAMES)?)?;\n    \
         m.add(\"GRAVITY\", PyTuple::new(m.py(), model::GRAVITY)?)?;\n    \
         let limits = model::JOINT_LIMITS;\n    \
         m.add(\"LOWER_LIMITS\", PyTuple::new(m.py(), limits.map(|l| l.lower))?)?;\n    \
         m.add(\"UPPER_LIMITS\", PyTuple::new(m.py(), limits.map(|l| l.upper))?)?;\n    \
         m.add(\"VELOCITY_LIMITS\", PyTuple::new(m.py(), limits.map(|l| l.velocity))?)?;\n    \
         m.add(\"EFFORT_LIMITS\", PyTuple::new(m.py(), limits.map(|l| l.effort))?)?;\n    \
         Ok(())\n}\n",
    );
    text
}

/// Python type of a binding's return value in the stubs.
fn stub_return(binding: &Binding) -> String {
    match binding.returns {
        Returns::Array => "Array".to_owned(),
        Returns::Tuple => format!("Tuple[{}]", vec!["Array"; binding.outputs.len()].join(", ")),
        Returns::Dict => "Dict[str, Array]".to_owned(),
    }
}

fn stub_docstring(text: &str) -> String {
    let body: String = text
        .lines()
        .map(|line| {
            if line.is_empty() {
                "\n".to_owned()
            } else {
                format!("    {line}\n")
            }
        })
        .collect();
    format!("    \"\"\"{}    \"\"\"\n", body.trim_start())
}

fn pyi(meta: &ModuleMeta) -> String {
    let dof = meta.joint_names.len();
    let sizes = (dof, meta.frame_names.len());
    let mut text = format!(
        "# Generated by codegen {version}: do not edit, regenerate instead.\n\
         \"\"\"Kinematics and dynamics of robot {robot:?} ({dof} joints), generated from its URDF.\"\"\"\n\
         \n\
         from typing import Dict, Optional, Sequence, Tuple, Union\n\
         \n\
         import numpy as np\n\
         import numpy.typing as npt\n\
         \n\
         Array = npt.NDArray[np.float64]\n\
         State = Union[Array, Sequence[float]]\n\
         \n\
         DOF: int\n\
         FRAMES: int\n\
         FRAME_NAMES: Tuple[str, ...]\n\
         JOINT_PARENTS: Tuple[int, ...]\n\
         NAME: str\n\
         JOINT_NAMES: Tuple[str, ...]\n\
         GRAVITY: Tuple[float, float, float]\n\
         LOWER_LIMITS: Tuple[float, ...]\n\
         UPPER_LIMITS: Tuple[float, ...]\n\
         VELOCITY_LIMITS: Tuple[float, ...]\n\
         EFFORT_LIMITS: Tuple[float, ...]\n\
         \n\
         def batch_cache_bytes() -> int:\n    \
             \"\"\"Bytes of released batch outputs the module keeps for the next batches (at most 64 MiB).\"\"\"\n    \
             ...\n\
         \n\
         def clear_batch_cache() -> None:\n    \
             \"\"\"Gives the kept memory of released batch outputs back to the allocator.\"\"\"\n    \
             ...\n",
        version = env!("CARGO_PKG_VERSION"),
        robot = meta.robot_name,
    );
    for binding in BINDINGS {
        let inputs = binding_inputs(binding);
        let single: Vec<String> = inputs.iter().map(|(n, _)| format!("{n}: State")).collect();
        let batch: Vec<String> = inputs.iter().map(|(_, n)| format!("{n}: Array")).collect();
        let (single, batch) = (single.join(", "), batch.join(", "));
        let ret = stub_return(binding);
        let batch = format!("{batch}, out: Optional[{ret}] = None, threads: int = 1");
        let _ = write!(
            text,
            "\ndef {name}({single}) -> {ret}:\n{doc}    ...\n\
             \ndef {name}_batch({batch}) -> {ret}:\n{batch_doc}    ...\n",
            name = binding.name,
            doc = stub_docstring(&docstring(binding, sizes, false)),
            batch_doc = stub_docstring(&docstring(binding, sizes, true)),
        );
    }
    text
}

fn cargo_toml(meta: &ModuleMeta) -> String {
    format!(
        "# Generated by codegen {version}: do not edit, regenerate instead.\n\
         [package]\n\
         name = {name}\n\
         version = \"0.1.0\"\n\
         edition = \"2021\"\n\
         publish = false\n\
         description = {description}\n\
         \n\
         [lib]\n\
         name = {lib}\n\
         crate-type = [\"cdylib\"]\n\
         \n\
         [dependencies]\n\
         robot-model = {{ path = {path} }}\n\
         # abi3-py39: one wheel for every CPython >= 3.9.\n\
         pyo3 = {{ version = \"0.30\", features = [\"extension-module\", \"abi3-py39\"] }}\n\
         numpy = \"0.30\"\n\
         \n\
         # madvise(MADV_POPULATE_WRITE) for fresh batch outputs (already a dependency of numpy).\n\
         [target.'cfg(target_os = \"linux\")'.dependencies]\n\
         libc = \"0.2\"\n\
         \n\
         # A standalone crate, not part of any enclosing workspace.\n\
         [workspace]\n\
         \n\
         [profile.release]\n\
         opt-level = 3\n\
         codegen-units = 1\n",
        version = env!("CARGO_PKG_VERSION"),
        name = toml_string(&format!("{}-model-python", meta.module_name)),
        lib = toml_string(&python_module_name(meta)),
        description = toml_string(&format!(
            "Python module of the generated kinematics and dynamics of robot {}",
            meta.robot_name
        )),
        path = toml_string(ROBOT_MODEL_PATH),
    )
}

fn pyproject_toml(meta: &ModuleMeta) -> String {
    format!(
        "# Generated by codegen {version}: do not edit, regenerate instead.\n\
         # pip install <this directory>   (builds with maturin; needs cargo)\n\
         [build-system]\n\
         requires = [\"maturin>=1.16,<2\"]\n\
         build-backend = \"maturin\"\n\
         \n\
         [project]\n\
         name = {name}\n\
         version = \"0.1.0\"\n\
         description = {description}\n\
         requires-python = \">=3.9\"\n\
         dependencies = [\"numpy>=1.21\"]\n\
         classifiers = [\n    \
             \"Programming Language :: Rust\",\n    \
             \"Programming Language :: Python :: Implementation :: CPython\",\n\
         ]\n\
         \n\
         [tool.maturin]\n\
         module-name = {module}\n",
        version = env!("CARGO_PKG_VERSION"),
        name = toml_string(&format!("{}-model", meta.module_name.replace('_', "-"))),
        module = toml_string(&python_module_name(meta)),
        description = toml_string(&format!(
            "Generated kinematics and dynamics of robot {} (NumPy)",
            meta.robot_name
        )),
    )
}

/// Writes the PyO3 + maturin project of the Python module `<module_name>_model` into
/// `dir` (created if missing): `pyproject.toml`, `Cargo.toml`, `src/lib.rs`,
/// `src/model.rs` and the stubs `<module_name>_model.pyi`. `pip install dir` builds
/// and installs it.
pub fn emit_python_project(
    dir: &Path,
    module: &EmittedModule,
    meta: &ModuleMeta,
) -> Result<(), EmitError> {
    if !super::functions::is_identifier(&meta.module_name) {
        return Err(EmitError::InvalidModuleName(meta.module_name.clone()));
    }
    if meta.joint_names.is_empty() {
        return Err(EmitError::NoJoints);
    }
    let src = dir.join("src");
    std::fs::create_dir_all(&src).map_err(|source| EmitError::Io {
        path: src.display().to_string(),
        source,
    })?;
    write_file(&dir.join("pyproject.toml"), &pyproject_toml(meta))?;
    write_file(&dir.join("Cargo.toml"), &cargo_toml(meta))?;
    let lanes = lanes::lanes_rs(&module.code, env!("CARGO_PKG_VERSION"));
    if let Some(text) = &lanes {
        write_file(&src.join("lanes.rs"), text)?;
    } else if src.join("lanes.rs").exists() {
        let path = src.join("lanes.rs");
        std::fs::remove_file(&path).map_err(|source| EmitError::Io {
            path: path.display().to_string(),
            source,
        })?;
    }
    write_file(&src.join("lib.rs"), &lib_rs(meta, lanes.is_some()))?;
    write_file(&src.join("model.rs"), &module.code)?;
    write_file(
        &dir.join(format!("{}.pyi", python_module_name(meta))),
        &pyi(meta),
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_binding_output_has_a_unique_key_and_a_known_shape() {
        for binding in BINDINGS {
            let mut keys: Vec<&str> = binding.outputs.iter().map(|o| o.key).collect();
            keys.sort_unstable();
            keys.dedup();
            assert_eq!(keys.len(), binding.outputs.len(), "{}", binding.name);
            // A vector or a matrix, optionally with a leading frame axis (only there).
            for output in binding.outputs {
                let block = match output.shape {
                    [Dim::Frames, rest @ ..] => rest,
                    shape => shape,
                };
                assert!(matches!(block.len(), 1 | 2), "{}", output.key);
                assert!(!block.iter().any(|d| matches!(d, Dim::Frames)));
            }
            assert!(binding.returns != Returns::Array || binding.outputs.len() == 1);
        }
    }

    #[test]
    fn docstring_names_batch_shapes() {
        let text = docstring(&BINDINGS[0], (7, 1), true);
        assert!(text.contains("Q: float64 array of shape (B, 7)"), "{text}");
        assert!(text.contains("M (B, 7, 7)"), "{text}");
    }
}
