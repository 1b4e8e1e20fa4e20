//! The regrouped inertias (`codegen::algorithm::base_parameters`) give the same joint
//! torques as the URDF's own bodies: inverse dynamics, M and ABA's forward dynamics with
//! either set agree on random chains and trees (revolute and prismatic joints, coordinate and
//! general axes), and the regrouped set has the structural zeros it promises.

mod algorithm_support;

use algorithm_support::*;
use codegen::algorithm::base_parameters::base_parameters;
use codegen::algorithm::joint_transform::coordinate_axis;
use codegen::algorithm::spatial::SpatialInertia;
use codegen::algorithm::{
    articulated_body_forward_dynamics, inverse_dynamics, mass_matrix, ChainModel, Configuration,
};
use urdf_model::{reduce_body_frames, Chain, ChainJointKind};

/// Random chains and random trees, alternately.
fn random_models(seed: u64) -> Vec<Chain> {
    let mut rng = Rng::new(seed);
    (0..30)
        .map(|c| {
            let dof = 1 + (c % 8);
            if c % 2 == 1 {
                random_tree(&mut rng, dof)
            } else {
                random_chain(&mut rng, dof)
            }
        })
        .collect()
}

/// The chain's model with the URDF bodies' own inertias (after the same body-frame
/// reduction), instead of the regrouped ones.
fn model_with_urdf_inertias(chain: &Chain) -> ChainModel<f64> {
    let mut model = ChainModel::<f64>::new(chain);
    let reduced = reduce_body_frames(chain);
    for (joint, original) in model.joints.iter_mut().zip(&reduced.chain.joints) {
        joint.inertia = SpatialInertia::constant(&original.body);
    }
    model
}

#[test]
fn regrouped_inertias_give_the_urdf_bodies_joint_torques() {
    let mut rng = Rng::new(7);
    let mut worst: f64 = 0.0;
    for chain in random_models(11) {
        let regrouped = ChainModel::<f64>::new(&chain);
        let urdf = model_with_urdf_inertias(&chain);
        let dof = chain.dof();
        for _ in 0..6 {
            let q = rng.vec(dof, -3.0, 3.0);
            let dq = rng.vec(dof, -2.0, 2.0);
            let ddq = rng.vec(dof, -5.0, 5.0);
            let tau = rng.vec(dof, -20.0, 20.0);
            let gravity = [rng.range(-10.0, 10.0), rng.range(-10.0, 10.0), -9.81];
            let a = Configuration::new(&regrouped, &q).unwrap();
            let b = Configuration::new(&urdf, &q).unwrap();
            let id = |c: &Configuration<'_, f64>| inverse_dynamics(c, &dq, &ddq, gravity).unwrap();
            worst = worst.max(relative_difference(&id(&a), &id(&b)));
            let m_a: Vec<f64> = mass_matrix(&a).concat();
            let m_b: Vec<f64> = mass_matrix(&b).concat();
            worst = worst.max(relative_difference(&m_a, &m_b));
            let fd = |c: &Configuration<'_, f64>| {
                articulated_body_forward_dynamics(c, &dq, &tau, gravity)
            };
            worst = worst.max(relative_difference(&fd(&a).unwrap(), &fd(&b).unwrap()));
        }
    }
    // Regrouping only re-associates sums of constants: rounding, not approximation.
    assert!(
        worst < 1e-12,
        "regrouped vs URDF inertias differ by {worst:e}"
    );
}

#[test]
fn regrouped_inertias_have_their_structural_zeros() {
    for chain in random_models(12) {
        let reduced = reduce_body_frames(&chain).chain;
        for (joint, inertia) in reduced.joints.iter().zip(base_parameters(&reduced)) {
            let what = format!("{} ({:?}, axis {:?})", joint.name, joint.kind, joint.axis);
            match joint.kind {
                ChainJointKind::Revolute => {
                    // Every body's mass moves to its parent, and in the end to the base.
                    assert_eq!(inertia.mass, 0.0, "{what}: mass");
                    if let Some((k, _)) = coordinate_axis(joint.axis) {
                        assert_eq!(inertia.first_moment.0[k], 0.0, "{what}: h along the axis");
                        let j = (k + 2) % 3;
                        assert_eq!(inertia.rotational.get(j, j), 0.0, "{what}: Ī_jj");
                    }
                }
                ChainJointKind::Prismatic => {
                    assert_eq!(inertia.rotational.0, [0.0; 6], "{what}: Ī");
                }
            }
        }
    }
}
