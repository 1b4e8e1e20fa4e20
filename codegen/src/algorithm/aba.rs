//! Forward dynamics q̈ = FD(q, q̇, τ) by the articulated-body algorithm (Featherstone,
//! RBDA Table 7.1), in local body frames: O(n) passes over the tree, no mass matrix.
//!
//! The alternative to [`super::forward_dynamics`] (CRBA + the tree-sparse LᵀDL of M);
//! docs/codegen.md compares the two by operation count and accuracy.

use super::chain_model::Configuration;
use super::crba::motion_subspace;
use super::joint_transform::{axis_rotation, coordinate_axis, joint_sin_cos};
use super::spatial::{Force, Mat3, Motion, SpatialInertia, SymMat3, Transform, Vec3};
use super::{check_length, AlgorithmError};
use crate::Scalar;
use urdf_model::ChainJointKind;

/// A symmetric spatial inertia [A B; Bᵀ C] in a body frame (A, C symmetric 3×3), angular
/// part first: the articulated inertia of a subtree, which is no longer a rigid body's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArticulatedInertia<S> {
    /// Angular–angular block A.
    pub angular: SymMat3<S>,
    /// Angular–linear block B (moment per unit linear velocity).
    pub coupling: Mat3<S>,
    /// Linear–linear block C.
    pub linear: SymMat3<S>,
}

impl<S: Scalar> ArticulatedInertia<S> {
    /// A rigid body's inertia about the frame origin: A = Ī, B = \[h\]×, C = m·1
    /// (so that I v = [Ī ω + h × v; m v − h × ω], Featherstone eq. 2.63).
    pub fn rigid(inertia: &SpatialInertia<S>) -> Self {
        let [hx, hy, hz] = inertia.first_moment.0;
        let z = S::zero();
        let m = inertia.mass;
        ArticulatedInertia {
            angular: inertia.rotational,
            coupling: Mat3([[z, -hz, hy], [hz, z, -hx], [-hy, hx, z]]),
            linear: SymMat3([m, m, m, z, z, z]),
        }
    }

    /// I v = [A ω + B v; Bᵀ ω + C v].
    pub fn mul_motion(&self, v: Motion<S>) -> Force<S> {
        Force {
            moment: self.angular.mul_vec(v.angular) + self.coupling.mul_vec(v.linear),
            force: self.coupling.transpose_mul_vec(v.angular) + self.linear.mul_vec(v.linear),
        }
    }

    /// The rank-one update I − U Uᵀ / D (U = I S, D = SᵀU): the inertia a parent feels
    /// through a joint that moves freely along S.
    pub fn minus_outer(&self, u: Force<S>, inverse_d: S) -> Self {
        let (n, f) = (u.moment, u.force);
        let (ns, fs) = (n.scale(inverse_d), f.scale(inverse_d));
        ArticulatedInertia {
            angular: SymMat3::from_upper(|i, j| self.angular.get(i, j) - ns.0[i] * n.0[j]),
            coupling: Mat3(std::array::from_fn(|i| {
                std::array::from_fn(|j| self.coupling.0[i][j] - ns.0[i] * f.0[j])
            })),
            linear: SymMat3::from_upper(|i, j| self.linear.get(i, j) - fs.0[i] * f.0[j]),
        }
    }

    /// The same inertia in the parent frame of `x` = (R, p), Xᵀ I X: first rotated,
    /// A' = R A Rᵀ, B' = R B Rᵀ, C' = R C Rᵀ, then shifted by P = \[p\]×:
    /// A_p = A' − B'P − (B'P)ᵀ − P C' P, B_p = B' + P C', C_p = C'.
    pub fn to_parent(&self, x: &Transform<S>) -> Self {
        let r = &x.rotation;
        self.rotated(r, self.angular.rotate(r), self.linear.rotate(r))
            .shifted(x.translation)
    }

    /// The rotated inertia given R A Rᵀ and R C Rᵀ (when a cheaper formula computed them).
    fn rotated(&self, r: &Mat3<S>, angular: SymMat3<S>, linear: SymMat3<S>) -> Self {
        ArticulatedInertia {
            angular,
            coupling: r.mul_mat(&self.coupling).mul_mat(&r.transpose()),
            linear,
        }
    }

    /// The inertia seen from a frame whose origin is at −p (the shift part of to_parent).
    fn shifted(&self, p: Vec3<S>) -> Self {
        let [px, py, pz] = p.0;
        let z = S::zero();
        let skew = Mat3([[z, -pz, py], [pz, z, -px], [-py, px, z]]);
        let linear = &self.linear;
        let linear_full = Mat3(std::array::from_fn(|i| {
            std::array::from_fn(|j| linear.get(i, j))
        }));
        let shifted_linear = skew.mul_mat(&linear_full);
        let coupling_skew = self.coupling.mul_mat(&skew);
        let skew_linear_skew = shifted_linear.mul_mat(&skew);
        ArticulatedInertia {
            angular: SymMat3::from_upper(|i, j| {
                self.angular.get(i, j)
                    - coupling_skew.0[i][j]
                    - coupling_skew.0[j][i]
                    - skew_linear_skew.0[i][j]
            }),
            coupling: Mat3(std::array::from_fn(|i| {
                std::array::from_fn(|j| self.coupling.0[i][j] + shifted_linear.0[i][j])
            })),
            linear: *linear,
        }
    }

    /// Sets to exact zero the row and column of S = ±e_k (k < 3 angular, else linear):
    /// after [`ArticulatedInertia::minus_outer`], (I − U Uᵀ/D) S = U − U = 0 exactly.
    fn with_zero_direction(mut self, k: usize) -> Self {
        let z = S::zero();
        let without = |m: &SymMat3<S>, k: usize| {
            SymMat3::from_upper(|a, b| if a == k || b == k { z } else { m.get(a, b) })
        };
        if k < 3 {
            self.angular = without(&self.angular, k);
            self.coupling.0[k] = [z; 3];
        } else {
            for row in &mut self.coupling.0 {
                row[k - 3] = z;
            }
            self.linear = without(&self.linear, k - 3);
        }
        self
    }
}

impl<S: Scalar> std::ops::Add for ArticulatedInertia<S> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        ArticulatedInertia {
            angular: self.angular + o.angular,
            coupling: Mat3(std::array::from_fn(|i| {
                std::array::from_fn(|j| self.coupling.0[i][j] + o.coupling.0[i][j])
            })),
            linear: self.linear + o.linear,
        }
    }
}

/// q̈ = FD(q, q̇, τ) by ABA, gravity as a base accelerating at −g:
/// pass 1 (base → leaves): v_i = X_i v_λ(i) + S_i q̇_i, c_i = v_i ×ₘ S_i q̇_i,
/// I^A_i = I_i, p^A_i = v_i ×* I_i v_i;
/// pass 2 (leaves → base): U_i = I^A_i S_i, D_i = S_iᵀU_i, u_i = τ_i − S_iᵀp^A_i,
/// I^a = I^A_i − U_i U_iᵀ/D_i, p^a = p^A_i + I^a c_i + U_i u_i/D_i,
/// I^A_λ += X_iᵀ I^a X_i, p^A_λ += X_iᵀ p^a;
/// pass 3 (base → leaves): a'_i = X_i a_λ(i) + c_i, q̈_i = (u_i − U_iᵀa'_i)/D_i,
/// a_i = a'_i + S_i q̈_i.
pub fn articulated_body_forward_dynamics<S: Scalar>(
    config: &Configuration<'_, S>,
    dq: &[S],
    tau: &[S],
    gravity: [f64; 3],
) -> Result<Vec<S>, AlgorithmError> {
    let n = config.dof();
    check_length("dq", dq, n)?;
    check_length("tau", tau, n)?;
    let joints: Vec<_> = config.joints().collect();
    let subspaces: Vec<Motion<S>> = joints.iter().map(|(j, _)| motion_subspace(j)).collect();

    // Pass 1: velocities, velocity-product accelerations, rigid inertias and bias forces.
    let mut velocities: Vec<Motion<S>> = Vec::with_capacity(n);
    let mut products = Vec::with_capacity(n);
    let mut inertias = Vec::with_capacity(n);
    let mut biases = Vec::with_capacity(n);
    for (i, &(joint, transform)) in joints.iter().enumerate() {
        let joint_velocity = subspaces[i].scale(dq[i]);
        let (velocity, product) = match joint.parent {
            Some(p) => {
                let carried = transform.motion_to_child(velocities[p]);
                (
                    carried + joint_velocity,
                    carried.cross_motion(joint_velocity),
                )
            }
            None => (joint_velocity, Motion::zero()),
        };
        let inertia = ArticulatedInertia::rigid(&joint.inertia);
        biases.push(velocity.cross_force(joint.inertia.mul_motion(velocity)));
        inertias.push(inertia);
        velocities.push(velocity);
        products.push(product);
    }

    // Pass 2: articulated inertias and bias forces, leaves first.
    let zero_force = Force {
        moment: Vec3::zero(),
        force: Vec3::zero(),
    };
    let mut projected = vec![zero_force; n];
    let mut inverse_d = vec![S::zero(); n];
    let mut reduced_torque = vec![S::zero(); n];
    for i in (0..n).rev() {
        let (joint, transform) = joints[i];
        let u = inertias[i].mul_motion(subspaces[i]);
        let inverse = S::one() / u.dot_motion(subspaces[i]);
        let torque = tau[i] - biases[i].dot_motion(subspaces[i]);
        projected[i] = u;
        inverse_d[i] = inverse;
        reduced_torque[i] = torque;
        let Some(p) = joint.parent else { continue };
        let mut articulated = inertias[i].minus_outer(u, inverse);
        if let Some((k, _)) = coordinate_axis(joint.axis_value) {
            let k = if joint.kind == ChainJointKind::Prismatic {
                k + 3
            } else {
                k
            };
            articulated = articulated.with_zero_direction(k);
        }
        let bias = biases[i]
            + articulated.mul_motion(products[i])
            + Force {
                moment: u.moment.scale(torque * inverse),
                force: u.force.scale(torque * inverse),
            };
        let (inertia_in_parent, bias_in_parent) =
            to_parent(joint, transform, config.q()[i], articulated, bias);
        inertias[p] = inertias[p] + inertia_in_parent;
        biases[p] = biases[p] + bias_in_parent;
    }

    // Pass 3: accelerations, base first (the base accelerates at −g).
    let base = Motion {
        angular: Vec3::zero(),
        linear: Vec3::constant(gravity.map(|g| -g)),
    };
    let mut accelerations: Vec<Motion<S>> = Vec::with_capacity(n);
    let mut ddq = Vec::with_capacity(n);
    for (i, &(joint, transform)) in joints.iter().enumerate() {
        let parent = joint.parent.map_or(base, |p| accelerations[p]);
        let carried = transform.motion_to_child(parent) + products[i];
        let value = (reduced_torque[i] - projected[i].dot_motion(carried)) * inverse_d[i];
        accelerations.push(carried + subspaces[i].scale(value));
        ddq.push(value);
    }
    Ok(ddq)
}

/// A body's articulated inertia and bias force in its parent's frame. For a revolute
/// joint in two steps, across the joint rotation (planar for ±x/±y/±z) and then the
/// fixed transform, which keeps constants apart from q-dependent terms; otherwise
/// through the joint's full transform.
fn to_parent<S: Scalar>(
    joint: &super::chain_model::JointModel<S>,
    transform: &Transform<S>,
    q: S,
    inertia: ArticulatedInertia<S>,
    bias: Force<S>,
) -> (ArticulatedInertia<S>, Force<S>) {
    match joint.kind {
        ChainJointKind::Revolute => {
            let (sin, cos) = joint_sin_cos(joint, q);
            let motion = Transform {
                rotation: axis_rotation(joint.axis_value, sin, cos),
                translation: Vec3::zero(),
            };
            // Across the joint rotation: the planar congruence for ±x/±y/±z, no shift.
            let rotated = match coordinate_axis(joint.axis_value) {
                Some((k, positive)) => inertia.rotated(
                    &motion.rotation,
                    inertia
                        .angular
                        .rotate_about_coordinate_axis(k, positive, sin, cos),
                    inertia
                        .linear
                        .rotate_about_coordinate_axis(k, positive, sin, cos),
                ),
                None => inertia.to_parent(&motion),
            };
            let fixed = &joint.parent_to_joint;
            (
                rotated.to_parent(fixed),
                fixed.force_to_parent(motion.force_to_parent(bias)),
            )
        }
        ChainJointKind::Prismatic => (
            inertia.to_parent(transform),
            transform.force_to_parent(bias),
        ),
    }
}
