//! Spatial-algebra helpers against direct matrix arithmetic: the planar congruence
//! equals R A Rᵀ for every signed coordinate axis, the generic congruence and the
//! inertia transform equal their definitions, force/motion transforms are dual, and the
//! velocity-product operator equals its two cross products.

mod algorithm_support;

use algorithm_support::*;
use codegen::algorithm::joint_transform::axis_rotation;
use codegen::algorithm::spatial::{
    velocity_product_operator, Mat3, Motion, SpatialInertia, SymMat3, Transform, Vec3,
};

fn random_symmetric(rng: &mut Rng) -> SymMat3<f64> {
    SymMat3(std::array::from_fn(|_| rng.range(-1.0, 1.0)))
}

fn dense(a: &SymMat3<f64>) -> M3 {
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| a.get(i, j)))
}

fn assert_sym_close(what: &str, a: &SymMat3<f64>, b: &M3) {
    let flat_b: Vec<f64> = b.iter().flatten().copied().collect();
    let flat_a: Vec<f64> = dense(a).iter().flatten().copied().collect();
    assert_close(what, &flat_a, &flat_b, 1e-14);
}

#[test]
fn planar_congruence_equals_the_matrix_product_for_every_coordinate_axis() {
    let mut rng = Rng::new(41);
    for _ in 0..200 {
        let a = random_symmetric(&mut rng);
        let angle = rng.range(-3.2, 3.2);
        for k in 0..3 {
            for positive in [true, false] {
                let mut axis = [0.0; 3];
                axis[k] = if positive { 1.0 } else { -1.0 };
                let r = rodrigues(axis, angle);
                let expected = mat_mul(&r, &mat_mul(&dense(&a), &transpose(&r)));
                let planar = a.rotate_about_coordinate_axis(k, positive, angle.sin(), angle.cos());
                assert_sym_close("planar", &planar, &expected);
                let generic = a.rotate(&axis_rotation(axis, angle.sin(), angle.cos()));
                assert_sym_close("generic", &generic, &expected);
            }
        }
    }
}

#[test]
fn axis_rotation_equals_rodrigues_for_general_and_coordinate_axes() {
    let mut rng = Rng::new(42);
    for i in 0..200 {
        let axis = if i % 2 == 0 {
            rng.unit_vector()
        } else {
            let mut a = [0.0; 3];
            a[i % 3] = if i % 4 == 1 { 1.0 } else { -1.0 };
            a
        };
        let angle = rng.range(-3.2, 3.2);
        let r: Mat3<f64> = axis_rotation(axis, angle.sin(), angle.cos());
        let flat_r: Vec<f64> = r.0.iter().flatten().copied().collect();
        let expected: Vec<f64> = rodrigues(axis, angle).iter().flatten().copied().collect();
        assert_close("rotation", &flat_r, &expected, 1e-15);
    }
}

#[test]
fn inertia_transform_preserves_power_and_matches_the_parallel_axis_theorem() {
    // For X mapping parent motion to child: (X v)ᵀ I (X v) = vᵀ (Xᵀ I X) v, i.e. the
    // kinetic energy of a body does not depend on the frame it is expressed in.
    let mut rng = Rng::new(43);
    for _ in 0..200 {
        let chain = random_chain(&mut rng, 1);
        let joint = &chain.joints[0];
        let inertia = SpatialInertia::<f64>::constant(&joint.body);
        let x = Transform::<f64>::constant(&joint.parent_to_joint);
        let v = Motion {
            angular: Vec3([
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
            ]),
            linear: Vec3([
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
            ]),
        };
        let child_motion = x.motion_to_child(v);
        let energy_child = inertia.mul_motion(child_motion).dot_motion(child_motion);
        let parent = inertia.to_parent(&x);
        let energy_parent = parent.mul_motion(v).dot_motion(v);
        assert_close("energy", &[energy_parent], &[energy_child], 1e-13);
        // Duality: the power of a child force on the child motion is frame-independent.
        let f = inertia.mul_motion(child_motion);
        let power_parent = x.force_to_parent(f).dot_motion(v);
        assert_close(
            "power",
            &[power_parent],
            &[f.dot_motion(child_motion)],
            1e-13,
        );
        // The mass and first moment follow h' = R h + m p.
        let rh = mat_vec(&joint.parent_to_joint.rotation, inertia.first_moment.0);
        let p = joint.parent_to_joint.translation;
        let m = joint.body.mass;
        let expected: Vec<f64> = (0..3).map(|k| rh[k] + m * p[k]).collect();
        assert_close("first moment", &parent.first_moment.0, &expected, 1e-14);
    }
}

#[test]
fn velocity_product_operator_equals_the_two_cross_products() {
    let mut rng = Rng::new(43);
    let random_vector = |rng: &mut Rng| Vec3(std::array::from_fn(|_| rng.range(-3.0, 3.0)));
    for _ in 0..200 {
        let (omega, omega_dot, x) = (
            random_vector(&mut rng),
            random_vector(&mut rng),
            random_vector(&mut rng),
        );
        let expected = omega_dot.cross(x) + omega.cross(omega.cross(x));
        let operator = velocity_product_operator(omega, omega_dot).mul_vec(x);
        assert_close("U x", &operator.0, &expected.0, 1e-14);
    }
}
