//! Acceptance: closed-form 2-link IK against forward kinematics (both elbows), and
//! Newton + DLS with step halving on random reachable and on unreachable targets.

mod common;

use common::closed_loop::tip_position;
use common::planar_chain::{four_link, two_link};
use control::ik::{
    newton_damped_least_squares, two_link_inverse_kinematics, Elbow, IkOptions, IkStatus, IkTarget,
};
use control::quaternion::from_column_major_rotation;
use nalgebra::{UnitQuaternion, Vector3};
use robot_model::{Pose, RobotModel};

/// Deterministic uniform numbers in [0, 1) (64-bit LCG, Knuth's constants).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn two_link_closed_form_reproduces_forward_kinematics_for_both_elbows() {
    let model = two_link();
    let (l1, l2) = (model.lengths[0], model.lengths[1]);
    let mut random = Lcg(7);
    for _ in 0..500 {
        // Targets uniformly in the reachable annulus |l1 − l2| < r < l1 + l2.
        let r = (l1 - l2).abs() + 1e-6 + random.next() * (2.0 * l2.min(l1) - 2e-6);
        let phi = (random.next() - 0.5) * 2.0 * std::f64::consts::PI;
        let (x, y) = (r * phi.cos(), r * phi.sin());
        for elbow in [Elbow::Up, Elbow::Down] {
            let q = two_link_inverse_kinematics(x, y, l1, l2, elbow).expect("reachable");
            let p = tip_position(&model, &q);
            assert!((p[0] - x).abs() < 1e-12 && (p[1] - y).abs() < 1e-12);
            match elbow {
                Elbow::Up => assert!(q[1] >= 0.0),
                Elbow::Down => assert!(q[1] <= 0.0),
            }
        }
    }
    assert!(two_link_inverse_kinematics(l1 + l2 + 1e-3, 0.0, l1, l2, Elbow::Up).is_err());
}

#[test]
fn two_link_closed_form_matches_the_generated_two_link_model() {
    // models/two_link.urdf: l1 = 1.0 m (joint2 origin), l2 = 0.8 m (tip origin).
    let model = robots::two_link::Model;
    let mut random = Lcg(11);
    for _ in 0..500 {
        let r = 0.2 + 1e-6 + random.next() * (1.6 - 2e-6);
        let phi = (random.next() - 0.5) * 2.0 * std::f64::consts::PI;
        let (x, y) = (r * phi.cos(), r * phi.sin());
        for elbow in [Elbow::Up, Elbow::Down] {
            let q = two_link_inverse_kinematics(x, y, 1.0, 0.8, elbow).expect("reachable");
            let p = tip_position(&model, &q);
            assert!(
                (p[0] - x).abs() < 1e-12 && (p[1] - y).abs() < 1e-12,
                "{elbow:?} at ({x}, {y})"
            );
        }
    }
}

/// Newton + DLS on `count` targets FK(q_random); returns (converged, mean iterations).
fn random_reachable<R: RobotModel<N>, const N: usize>(
    model: &R,
    count: usize,
    q_start: [f64; N],
    spread: f64,
    selection: [f64; 6],
) -> (usize, f64) {
    let mut random = Lcg(42);
    let mut converged = 0;
    let mut iterations = 0;
    for _ in 0..count {
        let q_goal: [f64; N] =
            std::array::from_fn(|i| q_start[i] + spread * (2.0 * random.next() - 1.0));
        let mut pose = Pose::default();
        model.forward_kinematics(&q_goal, &mut pose);
        let target = IkTarget {
            position: Vector3::from(pose.position),
            orientation: from_column_major_rotation(&pose.rotation),
            selection,
        };
        let outcome = newton_damped_least_squares(model, &q_start, &target, &IkOptions::default())
            .expect("finite inputs");
        if outcome.status == IkStatus::Converged {
            converged += 1;
            iterations += outcome.iterations;
            // The returned q really reaches the target.
            let p = tip_position(model, &outcome.q);
            let d: f64 = (0..3).map(|i| (p[i] - pose.position[i]).powi(2)).sum();
            assert!(d.sqrt() < 1e-8);
        }
    }
    (converged, iterations as f64 / converged.max(1) as f64)
}

#[test]
fn newton_dls_converges_on_random_reachable_targets_4r() {
    let (converged, mean_iterations) = random_reachable(
        &four_link(),
        1000,
        [0.3, 0.8, 0.6, 0.4],
        1.0,
        [1.0, 1.0, 0.0, 0.0, 0.0, 1.0],
    );
    println!(
        "4R Newton+DLS: {converged}/1000 converged, {mean_iterations:.1} iterations on average"
    );
    assert!(converged >= 990);
}

#[test]
fn unreachable_target_reports_not_converged() {
    let model = four_link();
    let target = IkTarget {
        position: Vector3::new(2.0, 0.5, 0.0),
        orientation: UnitQuaternion::identity(),
        selection: [1.0, 1.0, 0.0, 0.0, 0.0, 0.0],
    };
    let outcome = newton_damped_least_squares(
        &model,
        &[0.3, 0.8, 0.6, 0.4],
        &target,
        &IkOptions::default(),
    )
    .expect("finite inputs");
    assert_ne!(outcome.status, IkStatus::Converged);
    // Not garbage: finite, closer than the start, and no closer than geometry allows.
    assert!(outcome.q.iter().all(|v| v.is_finite()));
    let start = tip_position(&model, &[0.3, 0.8, 0.6, 0.4]);
    let initial_error = ((2.0 - start[0]).powi(2) + (0.5 - start[1]).powi(2)).sqrt();
    let reach: f64 = model.lengths.iter().sum::<f64>();
    let distance: f64 = Vector3::new(2.0, 0.5, 0.0).norm();
    assert!(outcome.position_error < 0.5 * initial_error);
    assert!(outcome.position_error >= distance - reach - 1e-12);
}

#[test]
fn newton_dls_converges_on_random_reachable_targets_arm7() {
    let home = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    let (converged, mean_iterations) =
        random_reachable(&robots::arm7::Model, 1000, home, 0.8, [1.0; 6]);
    println!("arm7 Newton+DLS (pose): {converged}/1000 converged, {mean_iterations:.1} iterations on average");
    assert!(converged >= 990);
}

#[test]
fn unreachable_target_reports_not_converged_arm7() {
    let home = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    let target = IkTarget {
        position: Vector3::new(1.5, 0.5, 0.8),
        orientation: UnitQuaternion::identity(),
        selection: [1.0; 6],
    };
    let outcome =
        newton_damped_least_squares(&robots::arm7::Model, &home, &target, &IkOptions::default())
            .expect("finite inputs");
    assert_ne!(outcome.status, IkStatus::Converged);
    assert!(outcome.q.iter().all(|v| v.is_finite()));
    assert!(outcome.position_error > 0.3);
}
