//! Small generic 3-vectors, 3×3 matrices, rigid transforms and spatial (6-D) motion,
//! force and inertia helpers, generic over [`Scalar`].
//!
//! Everything is written so that, with symbolic scalars, constant zeros and ones fold
//! away: constants from the chain enter through [`Scalar::constant`], and no operation
//! adds structure (e.g. no `1 − c` where a joint axis is a coordinate axis).
//!
//! Spatial vectors follow Featherstone's convention (angular part first), expressed in
//! a body frame at its origin.

use crate::Scalar;
use std::ops::{Add, Neg, Sub};

/// A 3-vector.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vec3<S>(pub [S; 3]);

impl<S: Scalar> Vec3<S> {
    /// The zero vector.
    pub fn zero() -> Self {
        Vec3([S::zero(); 3])
    }

    /// A vector of constants.
    pub fn constant(v: [f64; 3]) -> Self {
        Vec3(v.map(S::constant))
    }

    /// Dot product aᵀb.
    pub fn dot(self, other: Self) -> S {
        let [a0, a1, a2] = self.0;
        let [b0, b1, b2] = other.0;
        a0 * b0 + a1 * b1 + a2 * b2
    }

    /// Cross product a × b.
    pub fn cross(self, other: Self) -> Self {
        let [a0, a1, a2] = self.0;
        let [b0, b1, b2] = other.0;
        Vec3([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])
    }

    /// Scalar multiple s·a.
    pub fn scale(self, s: S) -> Self {
        Vec3(self.0.map(|a| a * s))
    }
}

impl<S: Scalar> Add for Vec3<S> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Vec3([self.0[0] + o.0[0], self.0[1] + o.0[1], self.0[2] + o.0[2]])
    }
}

impl<S: Scalar> Sub for Vec3<S> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Vec3([self.0[0] - o.0[0], self.0[1] - o.0[1], self.0[2] - o.0[2]])
    }
}

impl<S: Scalar> Neg for Vec3<S> {
    type Output = Self;
    fn neg(self) -> Self {
        Vec3(self.0.map(|a| -a))
    }
}

/// A 3×3 matrix, row-major: `0[row][col]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mat3<S>(pub [[S; 3]; 3]);

impl<S: Scalar> Mat3<S> {
    /// The identity matrix.
    pub fn identity() -> Self {
        let (o, z) = (S::one(), S::zero());
        Mat3([[o, z, z], [z, o, z], [z, z, o]])
    }

    /// A matrix of constants (row-major input).
    pub fn constant(m: [[f64; 3]; 3]) -> Self {
        Mat3(m.map(|row| row.map(S::constant)))
    }

    /// Row `i` as a vector.
    pub fn row(&self, i: usize) -> Vec3<S> {
        Vec3(self.0[i])
    }

    /// Column `j` as a vector.
    pub fn column(&self, j: usize) -> Vec3<S> {
        Vec3([self.0[0][j], self.0[1][j], self.0[2][j]])
    }

    /// Transpose Aᵀ.
    pub fn transpose(&self) -> Self {
        let m = &self.0;
        Mat3([
            [m[0][0], m[1][0], m[2][0]],
            [m[0][1], m[1][1], m[2][1]],
            [m[0][2], m[1][2], m[2][2]],
        ])
    }

    /// Matrix–vector product A v.
    pub fn mul_vec(&self, v: Vec3<S>) -> Vec3<S> {
        Vec3([self.row(0).dot(v), self.row(1).dot(v), self.row(2).dot(v)])
    }

    /// Transposed matrix–vector product Aᵀ v.
    pub fn transpose_mul_vec(&self, v: Vec3<S>) -> Vec3<S> {
        Vec3([
            self.column(0).dot(v),
            self.column(1).dot(v),
            self.column(2).dot(v),
        ])
    }

    /// Matrix product A B.
    pub fn mul_mat(&self, other: &Self) -> Self {
        let c = [other.column(0), other.column(1), other.column(2)];
        Mat3([0, 1, 2].map(|i| {
            let r = self.row(i);
            [r.dot(c[0]), r.dot(c[1]), r.dot(c[2])]
        }))
    }
}

/// The velocity-product operator U = \[ω̇\]× + \[ω\]×\[ω\]× of a body turning with (ω, ω̇)
/// (Khalil and Kleinfinger 1987): U x = ω̇ × x + ω × (ω × x) for a point fixed at x.
///
/// Its nine entries share six products ωᵢωⱼ, and a body computes U once for every use:
/// the acceleration of each child's origin (U r), its own Newton–Euler force (U h) and a
/// task frame's acceleration, where the two cross products would cost nine products each.
pub fn velocity_product_operator<S: Scalar>(omega: Vec3<S>, omega_dot: Vec3<S>) -> Mat3<S> {
    let [wx, wy, wz] = omega.0;
    let [ax, ay, az] = omega_dot.0;
    let (xx, yy, zz) = (wx * wx, wy * wy, wz * wz);
    let (xy, xz, yz) = (wx * wy, wx * wz, wy * wz);
    Mat3([
        [-(yy + zz), xy - az, xz + ay],
        [xy + az, -(xx + zz), yz - ax],
        [xz - ay, yz + ax, -(xx + yy)],
    ])
}

/// A symmetric 3×3 matrix stored by its six distinct entries
/// `[xx, yy, zz, xy, xz, yz]`, so symmetric results are computed once per entry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SymMat3<S>(pub [S; 6]);

impl<S: Scalar> SymMat3<S> {
    /// Entry (i, j).
    pub fn get(&self, i: usize, j: usize) -> S {
        let e = &self.0;
        match (i.min(j), i.max(j)) {
            (0, 0) => e[0],
            (1, 1) => e[1],
            (2, 2) => e[2],
            (0, 1) => e[3],
            (0, 2) => e[4],
            _ => e[5],
        }
    }

    /// Builds a symmetric matrix from a function of (i, j), evaluated for i ≤ j only.
    pub fn from_upper(f: impl Fn(usize, usize) -> S) -> Self {
        SymMat3([f(0, 0), f(1, 1), f(2, 2), f(0, 1), f(0, 2), f(1, 2)])
    }

    /// Matrix–vector product A v.
    pub fn mul_vec(&self, v: Vec3<S>) -> Vec3<S> {
        let [x, y, z] = v.0;
        Vec3([0, 1, 2].map(|i| self.get(i, 0) * x + self.get(i, 1) * y + self.get(i, 2) * z))
    }

    /// Congruence R A Rᵀ with a rotation R (the tensor expressed in the rotated frame).
    pub fn rotate(&self, r: &Mat3<S>) -> Self {
        // B = R A (full), then (R A Rᵀ)_ij = row_i(B) · row_j(R) for i ≤ j.
        let a_columns = [0, 1, 2].map(|j| self.mul_vec(Vec3([r.0[j][0], r.0[j][1], r.0[j][2]])));
        // a_columns[j] = A · row_j(R)ᵀ = column j of A Rᵀ; (R A Rᵀ)_ij = row_i(R) · that.
        Self::from_upper(|i, j| r.row(i).dot(a_columns[j]))
    }
}

impl<S: Scalar> SymMat3<S> {
    /// Congruence R A Rᵀ for R the rotation by θ about ±e_k (`positive` for +e_k), with
    /// (i, j) = (k+1, k+2) mod 3, C = cos 2θ, S = sin 2θ, σ = (A_ii + A_jj)/2,
    /// δ = (A_ii − A_jj)/2: A'_ii = σ + Cδ − S A_ij, A'_jj = 2σ − A'_ii,
    /// A'_ij = Sδ + C A_ij, A'_ik = c A_ik − s A_jk, A'_jk = s A_ik + c A_jk, A'_kk = A_kk.
    pub fn rotate_about_coordinate_axis(&self, k: usize, positive: bool, sin: S, cos: S) -> Self {
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        let sin = if positive { sin } else { -sin };
        let double_cos = cos * cos - sin * sin;
        let double_sin = S::constant(2.0) * (cos * sin);
        let half = S::constant(0.5);
        let (a_ii, a_jj, a_ij) = (self.get(i, i), self.get(j, j), self.get(i, j));
        let (a_ik, a_jk) = (self.get(i, k), self.get(j, k));
        let trace = a_ii + a_jj;
        let delta = half * (a_ii - a_jj);
        let new_ii = half * trace + double_cos * delta - double_sin * a_ij;
        let new_jj = trace - new_ii;
        let new_ij = double_sin * delta + double_cos * a_ij;
        let new_ik = cos * a_ik - sin * a_jk;
        let new_jk = sin * a_ik + cos * a_jk;
        let value = |a: usize, b: usize| -> S {
            match (a, b) {
                _ if a == i && b == i => new_ii,
                _ if a == j && b == j => new_jj,
                _ if (a, b) == (i, j) || (a, b) == (j, i) => new_ij,
                _ if (a, b) == (i, k) || (a, b) == (k, i) => new_ik,
                _ if (a, b) == (j, k) || (a, b) == (k, j) => new_jk,
                _ => self.get(k, k),
            }
        };
        Self::from_upper(value)
    }
}

impl<S: Scalar> Add for SymMat3<S> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        let (a, b) = (self.0, o.0);
        SymMat3([0, 1, 2, 3, 4, 5].map(|k| a[k] + b[k]))
    }
}

/// A rigid transform from a child frame to a parent frame:
/// x_parent = rotation · x_child + translation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform<S> {
    /// Rotation from child to parent coordinates.
    pub rotation: Mat3<S>,
    /// Child origin in parent coordinates.
    pub translation: Vec3<S>,
}

impl<S: Scalar> Transform<S> {
    /// The identity transform.
    pub fn identity() -> Self {
        Transform {
            rotation: Mat3::identity(),
            translation: Vec3::zero(),
        }
    }

    /// The constant transform of the chain's (row-major) f64 data.
    pub fn constant(t: &urdf_model::Transform) -> Self {
        Transform {
            rotation: Mat3::constant(t.rotation),
            translation: Vec3::constant(t.translation),
        }
    }

    /// Composition T_ac = T_ab · T_bc (p_a = R_ab (R_bc x + p_bc) + p_ab).
    pub fn compose(&self, child: &Self) -> Self {
        Transform {
            rotation: self.rotation.mul_mat(&child.rotation),
            translation: self.rotation.mul_vec(child.translation) + self.translation,
        }
    }

    /// Maps a point: R x + p.
    pub fn apply_point(&self, x: Vec3<S>) -> Vec3<S> {
        self.rotation.mul_vec(x) + self.translation
    }

    /// Spatial motion parent → child (Featherstone's X): ω_c = Rᵀω, v_c = Rᵀ(v + ω × p).
    pub fn motion_to_child(&self, m: Motion<S>) -> Motion<S> {
        Motion {
            angular: self.rotation.transpose_mul_vec(m.angular),
            linear: self
                .rotation
                .transpose_mul_vec(m.linear + m.angular.cross(self.translation)),
        }
    }

    /// Spatial force child → parent (Xᵀ): f_p = R f, n_p = R n + p × f_p.
    pub fn force_to_parent(&self, f: Force<S>) -> Force<S> {
        let force = self.rotation.mul_vec(f.force);
        Force {
            moment: self.rotation.mul_vec(f.moment) + self.translation.cross(force),
            force,
        }
    }
}

/// A spatial motion vector (twist or spatial acceleration) in a body frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion<S> {
    /// Angular part ω.
    pub angular: Vec3<S>,
    /// Linear part v (of the point at the frame origin).
    pub linear: Vec3<S>,
}

impl<S: Scalar> Motion<S> {
    /// The zero motion.
    pub fn zero() -> Self {
        Motion {
            angular: Vec3::zero(),
            linear: Vec3::zero(),
        }
    }

    /// Motion cross product v ×ₘ m = [ω × ω₂; ω × v₂ + v × ω₂] (Featherstone eq. 2.31).
    pub fn cross_motion(self, m: Self) -> Self {
        Motion {
            angular: self.angular.cross(m.angular),
            linear: self.angular.cross(m.linear) + self.linear.cross(m.angular),
        }
    }

    /// Force cross product v ×* f = [ω × n + v × f; ω × f] (Featherstone eq. 2.32).
    pub fn cross_force(self, f: Force<S>) -> Force<S> {
        Force {
            moment: self.angular.cross(f.moment) + self.linear.cross(f.force),
            force: self.angular.cross(f.force),
        }
    }

    /// Scalar multiple.
    pub fn scale(self, s: S) -> Self {
        Motion {
            angular: self.angular.scale(s),
            linear: self.linear.scale(s),
        }
    }
}

impl<S: Scalar> Add for Motion<S> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Motion {
            angular: self.angular + o.angular,
            linear: self.linear + o.linear,
        }
    }
}

/// A spatial force vector (wrench) in a body frame, moment about the frame origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Force<S> {
    /// Moment n about the frame origin.
    pub moment: Vec3<S>,
    /// Force f.
    pub force: Vec3<S>,
}

impl<S: Scalar> Force<S> {
    /// Inner product with a motion vector, mᵀf (power).
    pub fn dot_motion(self, m: Motion<S>) -> S {
        self.moment.dot(m.angular) + self.force.dot(m.linear)
    }
}

impl<S: Scalar> Add for Force<S> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Force {
            moment: self.moment + o.moment,
            force: self.force + o.force,
        }
    }
}

/// A spatial rigid-body inertia about a frame origin: mass m, first moment h = m c and
/// rotational inertia Ī about the origin (not the centre of mass).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialInertia<S> {
    /// Mass m.
    pub mass: S,
    /// First moment of mass h = m c.
    pub first_moment: Vec3<S>,
    /// Rotational inertia about the frame origin, Ī = I_c + m \[c\]×ᵀ\[c\]×.
    pub rotational: SymMat3<S>,
}

impl<S: Scalar> SpatialInertia<S> {
    /// Constants from the chain's body data (parallel-axis theorem Ī = I_c + m((cᵀc)1 − c cᵀ)).
    pub fn constant(body: &urdf_model::RigidInertia) -> Self {
        let m = body.mass;
        let c = body.com;
        let cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
        let about_origin = |i: usize, j: usize| {
            let delta = if i == j { cc } else { 0.0 };
            S::constant(body.inertia[i][j] + m * (delta - c[i] * c[j]))
        };
        SpatialInertia {
            mass: S::constant(m),
            first_moment: Vec3::constant([m * c[0], m * c[1], m * c[2]]),
            rotational: SymMat3::from_upper(about_origin),
        }
    }

    /// Constants of numeric values (m, h, Ī).
    pub fn from_values(values: &SpatialInertia<f64>) -> Self {
        SpatialInertia {
            mass: S::constant(values.mass),
            first_moment: Vec3(values.first_moment.0.map(S::constant)),
            rotational: SymMat3(values.rotational.0.map(S::constant)),
        }
    }

    /// Spatial momentum I v = [Ī ω + h × v; m v − h × ω] (Featherstone eq. 2.63).
    pub fn mul_motion(&self, v: Motion<S>) -> Force<S> {
        Force {
            moment: self.rotational.mul_vec(v.angular) + self.first_moment.cross(v.linear),
            force: v.linear.scale(self.mass) - self.first_moment.cross(v.angular),
        }
    }

    /// The same inertia expressed in the parent frame of `x` (Xᵀ I X): m' = m,
    /// h' = R h + m p, Ī' = R Ī Rᵀ + m((pᵀp)1 − p pᵀ) + 2(pᵀRh)1 − Rh pᵀ − p (Rh)ᵀ.
    pub fn to_parent(&self, x: &Transform<S>) -> Self {
        self.rotated_to_parent(x, self.rotational.rotate(&x.rotation))
    }

    /// [`SpatialInertia::to_parent`] given R Ī Rᵀ (when a cheaper formula computed it).
    pub fn rotated_to_parent(&self, x: &Transform<S>, rotated: SymMat3<S>) -> Self {
        let p = x.translation;
        let rh = x.rotation.mul_vec(self.first_moment);
        let m = self.mass;
        let pp = p.dot(p);
        let prh = p.dot(rh);
        // The mass-only part m((pᵀp)1 − p pᵀ) is kept apart so that, for a constant
        // offset, it folds into one constant per entry (and with the body's own inertia
        // when composites are summed).
        let point_mass = SymMat3::from_upper(|i, j| {
            let diagonal = if i == j { m * pp } else { S::zero() };
            diagonal - m * p.0[i] * p.0[j]
        });
        let moment_shift = SymMat3::from_upper(|i, j| {
            let diagonal = if i == j { prh + prh } else { S::zero() };
            diagonal - (rh.0[i] * p.0[j] + p.0[i] * rh.0[j])
        });
        SpatialInertia {
            mass: m,
            first_moment: rh + p.scale(m),
            rotational: point_mass + (rotated + moment_shift),
        }
    }
}

impl<S: Scalar> Add for SpatialInertia<S> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        SpatialInertia {
            mass: self.mass + o.mass,
            first_moment: self.first_moment + o.first_moment,
            rotational: self.rotational + o.rotational,
        }
    }
}
