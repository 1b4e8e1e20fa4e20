//! The numeric mismatch path (body_parameters.rs, crba.rs, rnea.rs) follows the tree: on a
//! branched model (the spatial test tree, 14 DOF, 3 branches) with every body's mass and
//! rotational inertia scaled, its M and b = c + g equal the generator's own f64 CRBA and
//! RNEA (codegen::algorithm, whose emitted code agrees with Pinocchio's full model on
//! trees to ≤ 1e-13: tests/test_pinocchio_tree_agreement.py) run on the same scaled tree.

use codegen::algorithm::{inverse_dynamics, mass_matrix, ChainModel, Configuration};
use fmu_plant::body_parameters::{scaled_bodies, ChainBody};
use fmu_plant::forward_dynamics::Payload;
use fmu_plant::joint_transform::joint_transforms;
use fmu_plant::{crba, rnea};
use urdf_model::{parse_urdf, ChainOptions, FrameOption};

const N: usize = 14;

#[test]
fn scaled_tree_mass_matrix_and_bias_equal_the_generator_algorithms() {
    let urdf = parse_urdf(&urdf_model::spatial_tree_urdf(2, 3, 4)).expect("parses");
    let options = ChainOptions {
        frames: vec![FrameOption {
            link: "tip_2".into(),
            tool: None,
        }],
        ..ChainOptions::default()
    };
    let (mut tree, _) = urdf.tree(&options).expect("tree");
    assert_eq!(tree.dof(), N);
    assert!(
        tree.joints.iter().filter(|j| j.parent.is_none()).count() >= 1
            && (1..N).any(|k| tree.joints[k].parent != Some(k - 1)),
        "a branched tree"
    );
    let bodies: [ChainBody; N] = std::array::from_fn(|k| {
        let joint = &tree.joints[k];
        ChainBody {
            parent: joint.parent,
            rotation: joint.parent_to_joint.rotation,
            translation: joint.parent_to_joint.translation,
            axis: joint.axis,
            prismatic: joint.kind == urdf_model::ChainJointKind::Prismatic,
            mass: joint.body.mass,
            com: joint.body.com,
            inertia: joint.body.inertia,
        }
    });
    let mass_scale: [f64; N] = std::array::from_fn(|k| 0.6 + 0.07 * k as f64);
    let inertia_scale: [f64; N] = std::array::from_fn(|k| 1.5 - 0.05 * k as f64);
    let tip = (
        None,
        [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        [0.0; 3],
    );
    let inertias = scaled_bodies(
        &bodies,
        &tip,
        &mass_scale,
        &inertia_scale,
        &Payload::default(),
    );
    // The same scaling applied to the tree the generator's algorithms run on.
    for (k, joint) in tree.joints.iter_mut().enumerate() {
        joint.body.mass *= mass_scale[k];
        joint.body.inertia = joint
            .body
            .inertia
            .map(|row| row.map(|x| x * inertia_scale[k]));
    }
    let model = ChainModel::<f64>::new(&tree);
    let gravity = [0.3, -0.2, -9.81];
    let mut worst = 0.0_f64;
    let mut changed = 0.0_f64;
    for s in 0..20 {
        let q: [f64; N] = std::array::from_fn(|i| ((s * 7 + i * 3) as f64 * 0.77).sin() * 2.0);
        let dq: [f64; N] = std::array::from_fn(|i| ((s * 5 + i) as f64 * 1.3).cos() * 1.5);
        let transforms = joint_transforms(&bodies, &q);
        let m = crba::mass_matrix(&bodies, &inertias, &transforms);
        let b = rnea::bias_forces(&bodies, &inertias, &transforms, gravity, &dq);
        let config = Configuration::new(&model, &q).expect("lengths");
        let m_ref = mass_matrix(&config);
        let b_ref = inverse_dynamics(&config, &dq, &[0.0; N], gravity).expect("lengths");
        let scale = m_ref.iter().flatten().fold(1.0_f64, |a, v| a.max(v.abs()));
        for i in 0..N {
            for j in 0..N {
                worst = worst.max((m[(i, j)] - m_ref[j][i]).abs() / scale);
            }
            worst = worst
                .max((b[i] - b_ref[i]).abs() / b_ref.iter().fold(1.0_f64, |a, v| a.max(v.abs())));
        }
        // The scaling matters: the unscaled bodies give a different M.
        let nominal = scaled_bodies(&bodies, &tip, &[1.0; N], &[1.0; N], &Payload::default());
        let m_nominal = crba::mass_matrix(&bodies, &nominal, &transforms);
        changed = changed.max((m - m_nominal).abs().max() / scale);
    }
    println!("scaled tree: numeric CRBA/RNEA vs generator algorithms {worst:.2e}; scaling moves M by {changed:.2e}");
    assert!(changed > 1e-2);
    // docs/fmu.md: 3.7e-16.
    assert!(worst < 3.7e-15, "{worst:e}");
}
