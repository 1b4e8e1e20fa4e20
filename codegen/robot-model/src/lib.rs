//! The interface every generated robot model implements.
//!
//! Generated code (crate `codegen`) writes one module per robot that implements
//! [`RobotModel`]; the task-space controller and the plant FMU are generic over it.
//! The crate has no dependencies so that generated crates build in seconds.
//!
//! # Conventions (shared with the C ABI of generated crates)
//! - Joint coordinates `q`, velocities `dq` are in the order of the chain, base → tip.
//! - All matrices are stored **column-major** as arrays of columns: `m[col][row]`.
//!   This is the memory layout of nalgebra's `SMatrix` (and of Eigen, Fortran), so a
//!   controller can view them as matrices without copying, and a C caller sees a flat
//!   column-major `double` array.
//! - The Jacobian is the geometric Jacobian of the tip frame origin, expressed in the
//!   base frame, **linear rows first** (rows 0..3 = v, rows 3..6 = ω).
//! - `jacobian_dot_qdot` is J̇q̇: the classical acceleration of the tip (linear d²p/dt²,
//!   angular ω̇) at q̈ = 0, in the base frame.
//! - `coriolis` is c(q, q̇) = C(q, q̇) q̇, and `gravity` is g(q), so that the equation of
//!   motion reads M(q) q̈ + c(q, q̇) + g(q) = τ.

mod sincos;
pub use sincos::{sin_cos, sin_cos_n, REDUCTION_LIMIT};

/// Position and velocity/effort limits of one joint, as read from the URDF `<limit>`.
///
/// Continuous joints have infinite position limits; a missing limit is infinite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimit {
    /// Lower position limit [rad or m].
    pub lower: f64,
    /// Upper position limit [rad or m].
    pub upper: f64,
    /// Maximum absolute effort [N·m or N].
    pub effort: f64,
    /// Maximum absolute velocity [rad/s or m/s].
    pub velocity: f64,
}

/// Kind of a movable joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointType {
    /// Rotation about an axis (URDF `revolute` or `continuous`).
    Revolute,
    /// Translation along an axis (URDF `prismatic`).
    Prismatic,
}

/// SI units of one joint's quantities, spelled as FMI unit names (`N.m`, `rad/s2`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct JointUnits {
    /// Position q: `rad` or `m`.
    pub position: &'static str,
    /// Velocity q̇: `rad/s` or `m/s`.
    pub velocity: &'static str,
    /// Acceleration q̈: `rad/s2` or `m/s2`.
    pub acceleration: &'static str,
    /// Effort τ: `N.m` or `N`.
    pub effort: &'static str,
    /// Effort rate τ̇: `N.m/s` for a revolute joint; none declared for a prismatic one.
    pub effort_rate: Option<&'static str>,
    /// Viscous damping τ / q̇: `N.m.s/rad` or `N.s/m`.
    pub damping: &'static str,
}

impl JointType {
    /// The units of this joint's position, velocity, acceleration, effort and damping.
    pub const fn units(self) -> JointUnits {
        match self {
            JointType::Revolute => JointUnits {
                position: "rad",
                velocity: "rad/s",
                acceleration: "rad/s2",
                effort: "N.m",
                effort_rate: Some("N.m/s"),
                damping: "N.m.s/rad",
            },
            JointType::Prismatic => JointUnits {
                position: "m",
                velocity: "m/s",
                acceleration: "m/s2",
                effort: "N",
                effort_rate: None,
                damping: "N.s/m",
            },
        }
    }
}

/// Pose of the tip frame in the base frame: p and R (column-major, `rotation[col][row]`).
///
/// `repr(C)`: 12 consecutive doubles, position then rotation (part of the C layout of
/// [`TreeTerms`]).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct Pose {
    /// Position of the tip frame origin in the base frame [m].
    pub position: [f64; 3],
    /// Rotation matrix from tip to base frame, column-major.
    pub rotation: [[f64; 3]; 3],
}

impl Default for Pose {
    fn default() -> Self {
        Pose {
            position: [0.0; 3],
            rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        }
    }
}

/// Every model term at one state (q, q̇): what the fused function computes at once.
///
/// Layout (also the C ABI layout of `*_terms`, as consecutive `double`s, in this order):
/// position (3), rotation (9, column-major), jacobian (6·N, column-major),
/// jacobian_dot_qdot (6), mass_matrix (N·N, column-major), coriolis (N), gravity (N).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct Terms<const N: usize> {
    /// Tip position p(q) in the base frame [m].
    pub position: [f64; 3],
    /// Tip rotation R(q), column-major.
    pub rotation: [[f64; 3]; 3],
    /// Geometric Jacobian J(q), 6×N column-major, linear rows first.
    pub jacobian: [[f64; 6]; N],
    /// J̇(q, q̇) q̇: tip classical acceleration at q̈ = 0.
    pub jacobian_dot_qdot: [f64; 6],
    /// Joint-space mass matrix M(q), N×N column-major (symmetric).
    pub mass_matrix: [[f64; N]; N],
    /// Coriolis and centrifugal torques c(q, q̇) = C(q, q̇) q̇.
    pub coriolis: [f64; N],
    /// Gravity torques g(q).
    pub gravity: [f64; N],
}

impl<const N: usize> Default for Terms<N> {
    fn default() -> Self {
        Terms {
            position: [0.0; 3],
            rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            jacobian: [[0.0; 6]; N],
            jacobian_dot_qdot: [0.0; 6],
            mass_matrix: [[0.0; N]; N],
            coriolis: [0.0; N],
            gravity: [0.0; N],
        }
    }
}

/// Kinematics and dynamics of one serial robot with `N` joints.
///
/// Every method writes into caller-provided storage and never allocates.
pub trait RobotModel<const N: usize> {
    /// Robot name (from the URDF).
    const NAME: &'static str;
    /// Joint names, base → tip.
    const JOINT_NAMES: [&'static str; N];
    /// Joint types, base → tip.
    const JOINT_TYPES: [JointType; N];
    /// Joint limits, base → tip.
    const JOINT_LIMITS: [JointLimit; N];
    /// Gravity vector used for `gravity`, in the base frame [m/s²].
    const GRAVITY: [f64; 3];

    /// Forward kinematics of the tip: (p, R)(q).
    fn forward_kinematics(&self, q: &[f64; N], pose: &mut Pose);
    /// Geometric Jacobian J(q) (6×N, base frame, linear rows first), column-major.
    fn jacobian(&self, q: &[f64; N], jacobian: &mut [[f64; 6]; N]);
    /// Time derivative of the Jacobian, J̇(q, q̇) = Σᵢ ∂J/∂qᵢ q̇ᵢ, column-major.
    fn jacobian_derivative(&self, q: &[f64; N], dq: &[f64; N], jacobian_dot: &mut [[f64; 6]; N]);
    /// J̇(q, q̇) q̇, the tip classical acceleration at q̈ = 0.
    fn jacobian_dot_qdot(&self, q: &[f64; N], dq: &[f64; N], out: &mut [f64; 6]);
    /// Joint-space mass matrix M(q), column-major.
    fn mass_matrix(&self, q: &[f64; N], mass_matrix: &mut [[f64; N]; N]);
    /// Coriolis and centrifugal torques c(q, q̇) = C(q, q̇) q̇.
    fn coriolis(&self, q: &[f64; N], dq: &[f64; N], coriolis: &mut [f64; N]);
    /// Gravity torques g(q) = ∂U/∂q.
    fn gravity(&self, q: &[f64; N], gravity: &mut [f64; N]);
    /// Every term at once, sharing all common work (the fastest way to get several).
    fn terms(&self, q: &[f64; N], dq: &[f64; N], terms: &mut Terms<N>);

    /// Inverse dynamics τ = M(q) q̈ + c(q, q̇) + g(q). Generated models override this
    /// with their recursive Newton–Euler code; the default composes the terms.
    fn inverse_dynamics(&self, q: &[f64; N], dq: &[f64; N], ddq: &[f64; N], tau: &mut [f64; N]) {
        let mut mass = [[0.0; N]; N];
        let mut coriolis = [0.0; N];
        self.mass_matrix(q, &mut mass);
        self.coriolis(q, dq, &mut coriolis);
        self.gravity(q, tau);
        for (row, value) in tau.iter_mut().enumerate() {
            *value += coriolis[row];
            for (col, column) in mass.iter().enumerate() {
                *value += column[row] * ddq[col];
            }
        }
    }

    /// Forward dynamics q̈ = M(q)⁻¹(τ − c(q, q̇) − g(q)). Generated models override this
    /// with their sparse tree factorisation; the default solves with a dense Cholesky
    /// factorisation (NaN if M is not positive definite).
    // Index loops read as the textbook Cholesky recurrences.
    #[allow(clippy::needless_range_loop)]
    fn forward_dynamics(&self, q: &[f64; N], dq: &[f64; N], tau: &[f64; N], ddq: &mut [f64; N]) {
        let mut mass = [[0.0; N]; N];
        let mut bias = [0.0; N];
        self.inverse_dynamics(q, dq, &[0.0; N], &mut bias);
        self.mass_matrix(q, &mut mass);
        // M = L Lᵀ in place (lower triangle, mass[col][row]).
        for j in 0..N {
            let mut diagonal = mass[j][j];
            for k in 0..j {
                diagonal -= mass[k][j] * mass[k][j];
            }
            let pivot = diagonal.sqrt();
            mass[j][j] = pivot;
            for i in j + 1..N {
                let mut value = mass[j][i];
                for k in 0..j {
                    value -= mass[k][i] * mass[k][j];
                }
                mass[j][i] = value / pivot;
            }
        }
        for i in 0..N {
            let mut value = tau[i] - bias[i];
            for k in 0..i {
                value -= mass[k][i] * ddq[k];
            }
            ddq[i] = value / mass[i][i];
        }
        for i in (0..N).rev() {
            let mut value = ddq[i];
            for k in i + 1..N {
                value -= mass[i][k] * ddq[k];
            }
            ddq[i] = value / mass[i][i];
        }
    }
}

/// Every model term of a tree with `N` joints and `F` task frames at one state (q, q̇).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct TreeTerms<const N: usize, const F: usize> {
    /// Pose of every task frame in the base frame.
    pub poses: [Pose; F],
    /// Geometric Jacobian of every frame, 6×N column-major, linear rows first.
    pub jacobians: [[[f64; 6]; N]; F],
    /// J̇q̇ of every frame: its classical acceleration at q̈ = 0.
    pub jacobian_dot_qdot: [[f64; 6]; F],
    /// Joint-space mass matrix M(q), N×N column-major (symmetric; zero between branches).
    pub mass_matrix: [[f64; N]; N],
    /// Coriolis and centrifugal torques c(q, q̇) = C(q, q̇) q̇.
    pub coriolis: [f64; N],
    /// Gravity torques g(q).
    pub gravity: [f64; N],
}

impl<const N: usize, const F: usize> Default for TreeTerms<N, F> {
    fn default() -> Self {
        TreeTerms {
            poses: [Pose::default(); F],
            jacobians: [[[0.0; 6]; N]; F],
            jacobian_dot_qdot: [[0.0; 6]; F],
            mass_matrix: [[0.0; N]; N],
            coriolis: [0.0; N],
            gravity: [0.0; N],
        }
    }
}

/// A kinematic tree with `N` joints and `F` task frames: the multi-frame companion of
/// [`RobotModel`], whose single-frame methods refer to the primary frame (frame 0).
pub trait TreeModel<const N: usize, const F: usize>: RobotModel<N> {
    /// Task frame names (their URDF links); frame 0 is the primary frame.
    const FRAME_NAMES: [&'static str; F];
    /// Parent joint of every joint (`None`: mounted on the base); depth-first order.
    const JOINT_PARENTS: [Option<usize>; N];

    /// Pose of every task frame.
    fn frames_forward_kinematics(&self, q: &[f64; N], poses: &mut [Pose; F]);
    /// Jacobian of every task frame (columns of joints off its branch are zero).
    fn frames_jacobian(&self, q: &[f64; N], jacobians: &mut [[[f64; 6]; N]; F]);
    /// J̇ of every task frame.
    fn frames_jacobian_derivative(
        &self,
        q: &[f64; N],
        dq: &[f64; N],
        jacobian_dots: &mut [[[f64; 6]; N]; F],
    );
    /// J̇q̇ of every task frame.
    fn frames_jacobian_dot_qdot(&self, q: &[f64; N], dq: &[f64; N], out: &mut [[f64; 6]; F]);
    /// Every frame's pose, J, J̇q̇ and M, c, g at once, sharing all common work.
    fn tree_terms(&self, q: &[f64; N], dq: &[f64; N], terms: &mut TreeTerms<N, F>);
}
