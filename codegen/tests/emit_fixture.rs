//! The hand-built planar 2R model the emitter tests use (shared via `#[path]`), and a
//! check that the fixture itself is right: its Jacobian is ∂p/∂q by finite differences.

#![allow(dead_code)]

use codegen::emit::ModuleMeta;
use codegen::ModelExprs;
use robot_model::{JointLimit, JointType};
use symbolic::{with_graph, Expr, Graph};

/// A planar 2R arm (link lengths 0.5, 0.3) with textbook dynamics, built symbolically.
pub fn planar_two_link() -> (Graph, ModelExprs<Expr>) {
    let mut graph = Graph::new();
    let q = [graph.variable("q[0]"), graph.variable("q[1]")];
    let dq = [graph.variable("dq[0]"), graph.variable("dq[1]")];
    let ddq = [graph.variable("ddq[0]"), graph.variable("ddq[1]")];
    let tau = [graph.variable("tau[0]"), graph.variable("tau[1]")];
    let exprs = with_graph(&mut graph, || {
        let (l1, l2) = (0.5, 0.3);
        let (c1, s1) = (q[0].cos(), q[0].sin());
        let q12 = q[0] + q[1];
        let (c12, s12) = (q12.cos(), q12.sin());
        let zero = Expr::constant(0.0);
        let one = Expr::constant(1.0);
        let position = [l1 * c1 + l2 * c12, l1 * s1 + l2 * s12, zero];
        let rotation = [[c12, s12, zero], [-s12, c12, zero], [zero, zero, one]];
        let jacobian: Vec<[Expr; 6]> = q
            .iter()
            .map(|&qi| {
                let mut column = [zero; 6];
                for row in 0..3 {
                    column[row] = position[row].derivative(qi);
                }
                column[5] = one;
                column
            })
            .collect();
        let seeds = [(q[0], dq[0]), (q[1], dq[1])];
        let jacobian_derivative: Vec<[Expr; 6]> = jacobian
            .iter()
            .map(|column| {
                let mut derived = [zero; 6];
                symbolic::with_current_graph(|g| {
                    let d = g.directional_derivative(column, &seeds);
                    derived.copy_from_slice(&d);
                });
                derived
            })
            .collect();
        let mut jacobian_dot_qdot = [zero; 6];
        for row in 0..6 {
            jacobian_dot_qdot[row] =
                jacobian_derivative[0][row] * dq[0] + jacobian_derivative[1][row] * dq[1];
        }
        let a = 2.0 * l1 * l2;
        let (c2, s2) = (q[1].cos(), q[1].sin());
        let m01 = 0.09 + 0.5 * a * c2;
        let mass_matrix = vec![vec![1.25 + a * c2, m01], vec![m01, Expr::constant(0.09)]];
        let coriolis = vec![
            -(0.5 * a) * s2 * (2.0 * dq[0] * dq[1] + dq[1] * dq[1]),
            0.5 * a * s2 * dq[0] * dq[0],
        ];
        let gravity = vec![9.81 * (1.5 * c1 + 0.3 * c12), 9.81 * 0.3 * c12];
        // τ = M q̈ + c + g; q̈ = M⁻¹(τ − c − g) by Cramer's rule.
        let bias = [coriolis[0] + gravity[0], coriolis[1] + gravity[1]];
        let inverse_dynamics = (0..2)
            .map(|r| mass_matrix[0][r] * ddq[0] + mass_matrix[1][r] * ddq[1] + bias[r])
            .collect();
        let (r0, r1) = (tau[0] - bias[0], tau[1] - bias[1]);
        let (m00, m01, m11) = (mass_matrix[0][0], mass_matrix[1][0], mass_matrix[1][1]);
        let det = m00 * m11 - m01 * m01;
        let forward_dynamics = vec![(m11 * r0 - m01 * r1) / det, (m00 * r1 - m01 * r0) / det];
        let frames = vec![codegen::FrameExprs {
            position,
            rotation,
            jacobian: jacobian.clone(),
            jacobian_derivative: jacobian_derivative.clone(),
            jacobian_dot_qdot,
        }];
        ModelExprs {
            frames,
            inverse_dynamics,
            forward_dynamics,
            position,
            rotation,
            jacobian,
            jacobian_derivative,
            jacobian_dot_qdot,
            mass_matrix,
            coriolis,
            gravity,
        }
    });
    (graph, exprs)
}

pub fn planar_meta() -> ModuleMeta {
    let limit = JointLimit {
        lower: -2.5,
        upper: 2.5,
        effort: 1e-5,
        velocity: f64::INFINITY,
    };
    ModuleMeta {
        module_name: "planar2".into(),
        robot_name: "planar \"two\" link".into(),
        joint_names: vec!["shoulder".into(), "elbow".into()],
        joint_parents: vec![None, Some(0)],
        frame_names: vec!["tip".into()],
        joint_types: vec![JointType::Revolute, JointType::Revolute],
        joint_limits: vec![limit, limit],
        gravity: [0.0, 0.0, -9.81],
        header_lines: vec!["URDF SHA-256: 00ff".into(), "options: defaults\n".into()],
    }
}

#[test]
fn fixture_jacobian_matches_finite_differences_of_the_position() {
    let (mut graph, exprs) = planar_two_link();
    let q = [graph.variable("q[0]"), graph.variable("q[1]")];
    let at = |q0: f64, q1: f64| vec![(q[0], q0), (q[1], q1)];
    let (q0, q1, h) = (0.4, -1.1, 1e-6);
    for (col, column) in exprs.jacobian.iter().enumerate() {
        let j = graph.eval(column, &at(q0, q1)).unwrap();
        let (plus, minus) = if col == 0 {
            (at(q0 + h, q1), at(q0 - h, q1))
        } else {
            (at(q0, q1 + h), at(q0, q1 - h))
        };
        let p_plus = graph.eval(&exprs.position, &plus).unwrap();
        let p_minus = graph.eval(&exprs.position, &minus).unwrap();
        for row in 0..3 {
            let fd = (p_plus[row] - p_minus[row]) / (2.0 * h);
            assert!(
                (j[row] - fd).abs() < 1e-8,
                "J[{col}][{row}] {} vs {fd}",
                j[row]
            );
        }
    }
}
