//! Closed-form model of a planar n-R arm moving in the base x–y plane, joint axes +z.
//!
//! Link k has length l_k, a point mass m_k at its far end and a rotational inertia I_k
//! about z. With θ_k = Σ_{j≤k} q_j, ω_k = Σ_{j≤k} q̇_j and p_i = Σ_{k≤i} l_k (cos θ_k, sin θ_k):
//! J_i[:, j] = Σ_{k=j..i} l_k (−sin θ_k, cos θ_k) for j ≤ i, J̇_i q̇ = −Σ_{k≤i} l_k ω_k² (cos θ_k, sin θ_k),
//! M = Σ m_i J_iᵀJ_i + Σ I_i a_i a_iᵀ (a_i = [1…1 (i+1 times), 0…]),
//! c = Σ m_i J_iᵀ J̇_i q̇ (point masses, d'Alembert), g = −Σ m_i J_iᵀ g₀.
//! It is an independent check of the generated models (no shared code).

#![allow(clippy::needless_range_loop)] // index loops mirror the Σ formulas

use robot_model::{JointLimit, JointType, Pose, RobotModel, Terms};

/// Gravity of the planar test arm: in the plane of motion.
pub const PLANAR_GRAVITY: [f64; 3] = [0.0, -9.81, 0.0];

/// Planar n-R arm with point masses at the link ends.
#[derive(Clone, Copy, Debug)]
pub struct PlanarChain<const N: usize> {
    /// Link lengths l_k [m].
    pub lengths: [f64; N],
    /// Point masses m_k at the link ends [kg].
    pub masses: [f64; N],
    /// Rotational inertias I_k about z [kg m²].
    pub inertias: [f64; N],
}

/// Unit-length 2R arm with 1 kg end masses.
pub fn two_link() -> PlanarChain<2> {
    PlanarChain {
        lengths: [1.0, 0.8],
        masses: [1.5, 1.0],
        inertias: [0.1, 0.05],
    }
}

/// Redundant planar 4R arm.
pub fn four_link() -> PlanarChain<4> {
    PlanarChain {
        lengths: [0.5, 0.4, 0.3, 0.2],
        masses: [2.0, 1.5, 1.0, 0.5],
        inertias: [0.05, 0.04, 0.03, 0.02],
    }
}

impl<const N: usize> PlanarChain<N> {
    fn angles(q: &[f64; N]) -> [f64; N] {
        let mut theta = [0.0; N];
        let mut sum = 0.0;
        for k in 0..N {
            sum += q[k];
            theta[k] = sum;
        }
        theta
    }

    /// Position of the point mass at the end of link i.
    fn point(&self, theta: &[f64; N], i: usize) -> [f64; 2] {
        let mut p = [0.0; 2];
        for k in 0..=i {
            p[0] += self.lengths[k] * theta[k].cos();
            p[1] += self.lengths[k] * theta[k].sin();
        }
        p
    }

    /// Linear 2×N Jacobian of the point at the end of link i, column-major.
    fn point_jacobian(&self, theta: &[f64; N], i: usize) -> [[f64; 2]; N] {
        let mut jac = [[0.0; 2]; N];
        for (j, column) in jac.iter_mut().enumerate().take(i + 1) {
            for k in j..=i {
                column[0] -= self.lengths[k] * theta[k].sin();
                column[1] += self.lengths[k] * theta[k].cos();
            }
        }
        jac
    }

    /// J̇_i (2×N) of the point at the end of link i.
    fn point_jacobian_derivative(
        &self,
        theta: &[f64; N],
        omega: &[f64; N],
        i: usize,
    ) -> [[f64; 2]; N] {
        let mut jac = [[0.0; 2]; N];
        for (j, column) in jac.iter_mut().enumerate().take(i + 1) {
            for k in j..=i {
                column[0] -= self.lengths[k] * omega[k] * theta[k].cos();
                column[1] -= self.lengths[k] * omega[k] * theta[k].sin();
            }
        }
        jac
    }

    /// J̇_i q̇ = −Σ_{k≤i} l_k ω_k² (cos θ_k, sin θ_k).
    fn point_acceleration_bias(&self, theta: &[f64; N], omega: &[f64; N], i: usize) -> [f64; 2] {
        let mut a = [0.0; 2];
        for k in 0..=i {
            a[0] -= self.lengths[k] * omega[k] * omega[k] * theta[k].cos();
            a[1] -= self.lengths[k] * omega[k] * omega[k] * theta[k].sin();
        }
        a
    }
}

impl<const N: usize> RobotModel<N> for PlanarChain<N> {
    const NAME: &'static str = "planar_chain";
    const JOINT_NAMES: [&'static str; N] = ["joint"; N];
    const JOINT_TYPES: [JointType; N] = [JointType::Revolute; N];
    const JOINT_LIMITS: [JointLimit; N] = [JointLimit {
        lower: -3.0,
        upper: 3.0,
        effort: 1000.0,
        velocity: 10.0,
    }; N];
    const GRAVITY: [f64; 3] = PLANAR_GRAVITY;

    fn forward_kinematics(&self, q: &[f64; N], pose: &mut Pose) {
        let theta = Self::angles(q);
        let p = self.point(&theta, N - 1);
        let (s, c) = theta[N - 1].sin_cos();
        pose.position = [p[0], p[1], 0.0];
        pose.rotation = [[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]];
    }

    fn jacobian(&self, q: &[f64; N], jacobian: &mut [[f64; 6]; N]) {
        let theta = Self::angles(q);
        let linear = self.point_jacobian(&theta, N - 1);
        for (column, lin) in jacobian.iter_mut().zip(&linear) {
            *column = [lin[0], lin[1], 0.0, 0.0, 0.0, 1.0];
        }
    }

    fn jacobian_derivative(&self, q: &[f64; N], dq: &[f64; N], jacobian_dot: &mut [[f64; 6]; N]) {
        let theta = Self::angles(q);
        let omega = Self::angles(dq);
        let linear = self.point_jacobian_derivative(&theta, &omega, N - 1);
        for (column, lin) in jacobian_dot.iter_mut().zip(&linear) {
            *column = [lin[0], lin[1], 0.0, 0.0, 0.0, 0.0];
        }
    }

    fn jacobian_dot_qdot(&self, q: &[f64; N], dq: &[f64; N], out: &mut [f64; 6]) {
        let theta = Self::angles(q);
        let omega = Self::angles(dq);
        let a = self.point_acceleration_bias(&theta, &omega, N - 1);
        *out = [a[0], a[1], 0.0, 0.0, 0.0, 0.0];
    }

    fn mass_matrix(&self, q: &[f64; N], mass_matrix: &mut [[f64; N]; N]) {
        let theta = Self::angles(q);
        *mass_matrix = [[0.0; N]; N];
        for i in 0..N {
            let jac = self.point_jacobian(&theta, i);
            for col in 0..N {
                for row in 0..N {
                    let translational = jac[row][0] * jac[col][0] + jac[row][1] * jac[col][1];
                    let rotational = if row <= i && col <= i { 1.0 } else { 0.0 };
                    mass_matrix[col][row] +=
                        self.masses[i] * translational + self.inertias[i] * rotational;
                }
            }
        }
    }

    fn coriolis(&self, q: &[f64; N], dq: &[f64; N], coriolis: &mut [f64; N]) {
        let theta = Self::angles(q);
        let omega = Self::angles(dq);
        *coriolis = [0.0; N];
        for i in 0..N {
            let jac = self.point_jacobian(&theta, i);
            let a = self.point_acceleration_bias(&theta, &omega, i);
            for (value, column) in coriolis.iter_mut().zip(&jac) {
                *value += self.masses[i] * (column[0] * a[0] + column[1] * a[1]);
            }
        }
    }

    fn gravity(&self, q: &[f64; N], gravity: &mut [f64; N]) {
        let theta = Self::angles(q);
        *gravity = [0.0; N];
        for i in 0..N {
            let jac = self.point_jacobian(&theta, i);
            for (value, column) in gravity.iter_mut().zip(&jac) {
                *value -= self.masses[i]
                    * (column[0] * PLANAR_GRAVITY[0] + column[1] * PLANAR_GRAVITY[1]);
            }
        }
    }

    fn terms(&self, q: &[f64; N], dq: &[f64; N], terms: &mut Terms<N>) {
        let mut pose = Pose::default();
        self.forward_kinematics(q, &mut pose);
        terms.position = pose.position;
        terms.rotation = pose.rotation;
        self.jacobian(q, &mut terms.jacobian);
        self.jacobian_dot_qdot(q, dq, &mut terms.jacobian_dot_qdot);
        self.mass_matrix(q, &mut terms.mass_matrix);
        self.coriolis(q, dq, &mut terms.coriolis);
        self.gravity(q, &mut terms.gravity);
    }
}

/// Potential energy U(q) = −Σ m_i g₀·p_i (for checking g = ∂U/∂q).
pub fn potential_energy<const N: usize>(model: &PlanarChain<N>, q: &[f64; N]) -> f64 {
    let theta = PlanarChain::<N>::angles(q);
    (0..N)
        .map(|i| {
            let p = model.point(&theta, i);
            -model.masses[i] * (PLANAR_GRAVITY[0] * p[0] + PLANAR_GRAVITY[1] * p[1])
        })
        .sum()
}
