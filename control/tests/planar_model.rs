//! Checks of the analytic planar test model itself (so the acceptance tests rest on
//! a verified plant): J, J̇q̇ and g by finite differences, M and c by energy conservation.
#![allow(clippy::needless_range_loop)] // index loops mirror the formulas

mod common;

use common::energy::kinetic_energy;
use common::planar_chain::{four_link, potential_energy, PlanarChain};
use common::rk4_plant::{rk4_step, State};
use robot_model::{Pose, RobotModel};

const Q: [f64; 4] = [0.3, -0.7, 1.1, 0.4];
const DQ: [f64; 4] = [0.5, -0.2, 0.8, -1.0];

fn tip(model: &PlanarChain<4>, q: &[f64; 4]) -> [f64; 3] {
    let mut pose = Pose::default();
    model.forward_kinematics(q, &mut pose);
    pose.position
}

#[test]
fn jacobian_matches_finite_differences_of_forward_kinematics() {
    let model = four_link();
    let mut jacobian = [[0.0; 6]; 4];
    model.jacobian(&Q, &mut jacobian);
    let h = 1e-6;
    for j in 0..4 {
        let mut plus = Q;
        let mut minus = Q;
        plus[j] += h;
        minus[j] -= h;
        let (p, m) = (tip(&model, &plus), tip(&model, &minus));
        for row in 0..3 {
            let fd = (p[row] - m[row]) / (2.0 * h);
            assert!((fd - jacobian[j][row]).abs() < 1e-8, "J[{row}][{j}]");
        }
    }
}

#[test]
fn jacobian_dot_qdot_and_gravity_match_finite_differences() {
    let model = four_link();
    let h = 1e-6;
    let mut jdqd = [0.0; 6];
    model.jacobian_dot_qdot(&Q, &DQ, &mut jdqd);
    let velocity = |q: &[f64; 4]| {
        let mut jacobian = [[0.0; 6]; 4];
        model.jacobian(q, &mut jacobian);
        let mut v = [0.0; 2];
        for j in 0..4 {
            v[0] += jacobian[j][0] * DQ[j];
            v[1] += jacobian[j][1] * DQ[j];
        }
        v
    };
    let plus: [f64; 4] = std::array::from_fn(|i| Q[i] + h * DQ[i]);
    let minus: [f64; 4] = std::array::from_fn(|i| Q[i] - h * DQ[i]);
    for row in 0..2 {
        let fd = (velocity(&plus)[row] - velocity(&minus)[row]) / (2.0 * h);
        assert!((fd - jdqd[row]).abs() < 1e-7);
    }
    let mut jacobian_dot = [[0.0; 6]; 4];
    model.jacobian_derivative(&Q, &DQ, &mut jacobian_dot);
    for row in 0..2 {
        let from_matrix: f64 = (0..4).map(|j| jacobian_dot[j][row] * DQ[j]).sum();
        assert!((from_matrix - jdqd[row]).abs() < 1e-12);
    }
    let mut gravity = [0.0; 4];
    model.gravity(&Q, &mut gravity);
    for j in 0..4 {
        let mut plus = Q;
        let mut minus = Q;
        plus[j] += h;
        minus[j] -= h;
        let fd = (potential_energy(&model, &plus) - potential_energy(&model, &minus)) / (2.0 * h);
        assert!((fd - gravity[j]).abs() < 1e-7, "g[{j}]");
    }
}

#[test]
fn free_motion_conserves_energy() {
    let model = four_link();
    let energy = |s: &State<4>| {
        let kinetic = kinetic_energy(&model, &s.q, &s.dq);
        kinetic + potential_energy(&model, &s.q)
    };
    let mut state = State { q: Q, dq: DQ };
    let initial = energy(&state);
    for step in 0..2000 {
        state = rk4_step(&model, step as f64 * 1e-3, 1e-3, &state, |_, _| [0.0; 4]);
    }
    // A wrong c(q, q̇) injects or removes energy at O(1); RK4 drift at h = 1 ms is ~1e-8.
    assert!((energy(&state) - initial).abs() < 1e-6 * initial.abs().max(1.0));
}
