//! A serial chain seen as a tree with one task frame (its tip): lets the multi-task
//! controller, written for [`robot_model::TreeModel`], drive any [`RobotModel`].

use robot_model::{JointLimit, JointType, Pose, RobotModel, Terms, TreeModel, TreeTerms};

/// The chain `R` as a `TreeModel<N, 1>` whose only frame is the chain's tip.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SingleFrameTree<R>(pub R);

/// Parents of a serial chain: joint i hangs on joint i − 1.
const fn chain_parents<const N: usize>() -> [Option<usize>; N] {
    let mut parents = [None; N];
    let mut i = 1;
    while i < N {
        parents[i] = Some(i - 1);
        i += 1;
    }
    parents
}

impl<R: RobotModel<N>, const N: usize> RobotModel<N> for SingleFrameTree<R> {
    const NAME: &'static str = R::NAME;
    const JOINT_NAMES: [&'static str; N] = R::JOINT_NAMES;
    const JOINT_TYPES: [JointType; N] = R::JOINT_TYPES;
    const JOINT_LIMITS: [JointLimit; N] = R::JOINT_LIMITS;
    const GRAVITY: [f64; 3] = R::GRAVITY;

    fn forward_kinematics(&self, q: &[f64; N], pose: &mut Pose) {
        self.0.forward_kinematics(q, pose)
    }
    fn jacobian(&self, q: &[f64; N], jacobian: &mut [[f64; 6]; N]) {
        self.0.jacobian(q, jacobian)
    }
    fn jacobian_derivative(&self, q: &[f64; N], dq: &[f64; N], jacobian_dot: &mut [[f64; 6]; N]) {
        self.0.jacobian_derivative(q, dq, jacobian_dot)
    }
    fn jacobian_dot_qdot(&self, q: &[f64; N], dq: &[f64; N], out: &mut [f64; 6]) {
        self.0.jacobian_dot_qdot(q, dq, out)
    }
    fn mass_matrix(&self, q: &[f64; N], mass_matrix: &mut [[f64; N]; N]) {
        self.0.mass_matrix(q, mass_matrix)
    }
    fn coriolis(&self, q: &[f64; N], dq: &[f64; N], coriolis: &mut [f64; N]) {
        self.0.coriolis(q, dq, coriolis)
    }
    fn gravity(&self, q: &[f64; N], gravity: &mut [f64; N]) {
        self.0.gravity(q, gravity)
    }
    fn terms(&self, q: &[f64; N], dq: &[f64; N], terms: &mut Terms<N>) {
        self.0.terms(q, dq, terms)
    }
    fn inverse_dynamics(&self, q: &[f64; N], dq: &[f64; N], ddq: &[f64; N], tau: &mut [f64; N]) {
        self.0.inverse_dynamics(q, dq, ddq, tau)
    }
    fn forward_dynamics(&self, q: &[f64; N], dq: &[f64; N], tau: &[f64; N], ddq: &mut [f64; N]) {
        self.0.forward_dynamics(q, dq, tau, ddq)
    }
}

impl<R: RobotModel<N>, const N: usize> TreeModel<N, 1> for SingleFrameTree<R> {
    const FRAME_NAMES: [&'static str; 1] = ["tip"];
    const JOINT_PARENTS: [Option<usize>; N] = chain_parents::<N>();

    fn frames_forward_kinematics(&self, q: &[f64; N], poses: &mut [Pose; 1]) {
        self.0.forward_kinematics(q, &mut poses[0])
    }
    fn frames_jacobian(&self, q: &[f64; N], jacobians: &mut [[[f64; 6]; N]; 1]) {
        self.0.jacobian(q, &mut jacobians[0])
    }
    fn frames_jacobian_derivative(
        &self,
        q: &[f64; N],
        dq: &[f64; N],
        jacobian_dots: &mut [[[f64; 6]; N]; 1],
    ) {
        self.0.jacobian_derivative(q, dq, &mut jacobian_dots[0])
    }
    fn frames_jacobian_dot_qdot(&self, q: &[f64; N], dq: &[f64; N], out: &mut [[f64; 6]; 1]) {
        self.0.jacobian_dot_qdot(q, dq, &mut out[0])
    }
    fn tree_terms(&self, q: &[f64; N], dq: &[f64; N], terms: &mut TreeTerms<N, 1>) {
        let mut chain = Terms::<N>::default();
        self.0.terms(q, dq, &mut chain);
        terms.poses[0] = Pose {
            position: chain.position,
            rotation: chain.rotation,
        };
        terms.jacobians[0] = chain.jacobian;
        terms.jacobian_dot_qdot[0] = chain.jacobian_dot_qdot;
        terms.mass_matrix = chain.mass_matrix;
        terms.coriolis = chain.coriolis;
        terms.gravity = chain.gravity;
    }
}
