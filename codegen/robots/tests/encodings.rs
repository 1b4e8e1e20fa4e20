//! Every generated function returns the same bits in its two encodings: the public
//! `NAME`, which runs the AVX2 encoding on a CPU that has AVX2 (CI's does), and
//! `NAME_baseline`, the SSE2 encoding every x86-64 CPU runs. Checked for all fifteen
//! functions of every generated model (the example-robot-data ones too when
//! `EXAMPLE_ROBOT_DATA_DIR` was set at build time), on random states, split or not. On a
//! CPU without AVX2 both names run the baseline and the check holds trivially.

mod support;

use support::Rng;

/// Compares two results bit for bit through their debug text: Rust prints every f64 as
/// the shortest text that reads back to the same value (−0.0 included), so equal texts
/// are equal bits for every non-NaN value, and a NaN fails the check.
fn assert_same_bits<T: std::fmt::Debug>(robot: &str, function: &str, dispatched: &T, baseline: &T) {
    let (a, b) = (format!("{dispatched:?}"), format!("{baseline:?}"));
    assert!(!a.contains("NaN"), "{robot}::{function}: NaN");
    assert_eq!(a, b, "{robot}::{function}: the two encodings differ");
}

/// Calls `module::f` and `module::f_baseline` on the same arguments into fresh outputs.
macro_rules! same_bits {
    ($robot:ident, $f:ident, $baseline:ident, $out:expr, $($arg:expr),+) => {{
        let (mut a, mut b) = ($out, $out);
        robots::$robot::$f($($arg),+, &mut a);
        robots::$robot::$baseline($($arg),+, &mut b);
        assert_same_bits(stringify!($robot), stringify!($f), &a, &b);
    }};
}

macro_rules! encodings_agree {
    ($robot:ident) => {{
        use robots::$robot::{DOF, FRAMES};
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        for _ in 0..20 {
            let q: [f64; DOF] = rng.vector(3.0);
            let dq: [f64; DOF] = rng.vector(2.0);
            let ddq: [f64; DOF] = rng.vector(5.0);
            let tau: [f64; DOF] = rng.vector(20.0);
            let pose = robot_model::Pose::default();
            same_bits!(
                $robot,
                forward_kinematics,
                forward_kinematics_baseline,
                pose,
                &q
            );
            same_bits!($robot, jacobian, jacobian_baseline, [[0.0; 6]; DOF], &q);
            same_bits!(
                $robot,
                jacobian_derivative,
                jacobian_derivative_baseline,
                [[0.0; 6]; DOF],
                &q,
                &dq
            );
            same_bits!(
                $robot,
                jacobian_dot_qdot,
                jacobian_dot_qdot_baseline,
                [0.0; 6],
                &q,
                &dq
            );
            same_bits!(
                $robot,
                mass_matrix,
                mass_matrix_baseline,
                [[0.0; DOF]; DOF],
                &q
            );
            same_bits!($robot, coriolis, coriolis_baseline, [0.0; DOF], &q, &dq);
            same_bits!($robot, gravity, gravity_baseline, [0.0; DOF], &q);
            let terms = robot_model::Terms::<DOF>::default();
            same_bits!($robot, terms, terms_baseline, terms, &q, &dq);
            same_bits!(
                $robot,
                inverse_dynamics,
                inverse_dynamics_baseline,
                [0.0; DOF],
                &q,
                &dq,
                &ddq
            );
            same_bits!(
                $robot,
                forward_dynamics,
                forward_dynamics_baseline,
                [0.0; DOF],
                &q,
                &dq,
                &tau
            );
            let poses = [pose; FRAMES];
            same_bits!(
                $robot,
                frames_forward_kinematics,
                frames_forward_kinematics_baseline,
                poses,
                &q
            );
            let jacobians = [[[0.0; 6]; DOF]; FRAMES];
            same_bits!(
                $robot,
                frames_jacobian,
                frames_jacobian_baseline,
                jacobians,
                &q
            );
            same_bits!(
                $robot,
                frames_jacobian_derivative,
                frames_jacobian_derivative_baseline,
                jacobians,
                &q,
                &dq
            );
            same_bits!(
                $robot,
                frames_jacobian_dot_qdot,
                frames_jacobian_dot_qdot_baseline,
                [[0.0; 6]; FRAMES],
                &q,
                &dq
            );
            let tree = robot_model::TreeTerms::<DOF, FRAMES>::default();
            same_bits!($robot, tree_terms, tree_terms_baseline, tree, &q, &dq);
        }
    }};
}

#[test]
fn the_own_models_compute_the_same_bits_in_both_encodings() {
    encodings_agree!(two_link);
    encodings_agree!(planar_4dof);
    encodings_agree!(arm7);
    encodings_agree!(spatial_tree);
}

#[cfg(example_robot_data)]
#[test]
fn the_example_robot_data_models_compute_the_same_bits_in_both_encodings() {
    encodings_agree!(panda);
    encodings_agree!(ur5);
    encodings_agree!(icub);
    encodings_agree!(baxter);
}
