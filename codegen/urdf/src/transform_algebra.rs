//! Rigid-transform algebra on [`Transform`] (row-major plain data) via nalgebra.

use nalgebra::{Matrix3, Vector3};

use crate::chain::Transform;

/// R as an nalgebra matrix.
pub(crate) fn rotation_matrix(t: &Transform) -> Matrix3<f64> {
    Matrix3::from_fn(|r, c| t.rotation[r][c])
}

/// p as an nalgebra vector.
pub(crate) fn translation_vector(t: &Transform) -> Vector3<f64> {
    Vector3::from(t.translation)
}

/// Builds a transform from R and p.
pub(crate) fn from_parts(rotation: &Matrix3<f64>, translation: &Vector3<f64>) -> Transform {
    Transform {
        rotation: std::array::from_fn(|r| std::array::from_fn(|c| rotation[(r, c)])),
        translation: [translation[0], translation[1], translation[2]],
    }
}

/// Composition T_ac = T_ab · T_bc: (R_ab R_bc, R_ab p_bc + p_ab).
pub(crate) fn compose(ab: &Transform, bc: &Transform) -> Transform {
    let r_ab = rotation_matrix(ab);
    from_parts(
        &(r_ab * rotation_matrix(bc)),
        &(r_ab * translation_vector(bc) + translation_vector(ab)),
    )
}

/// A pure rotation (R, 0).
pub(crate) fn pure_rotation(rotation: &Matrix3<f64>) -> Transform {
    from_parts(rotation, &Vector3::zeros())
}
