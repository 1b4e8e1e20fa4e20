//! Unit-quaternion helpers in the (w, x, y, z) convention of the FMU interface.
//!
//! The logarithm/exponential pair below is the map between unit quaternions and
//! rotation vectors φ = θ·k (axis k, angle θ): q = (cos θ/2, sin θ/2 · k).

use nalgebra::{Matrix3, Quaternion, Rotation3, UnitQuaternion, Vector3};

use crate::error::ControlError;

/// Norms below this are treated as "no orientation" (zero quaternion input).
pub const MIN_QUATERNION_NORM: f64 = 1e-9;

/// Normalise a (w, x, y, z) quaternion, q/‖q‖; errors on NaN/Inf or a zero norm.
#[inline(always)]
pub fn normalized_from_wxyz(
    wxyz: &[f64; 4],
    name: &'static str,
) -> Result<UnitQuaternion<f64>, ControlError> {
    if wxyz.iter().any(|c| !c.is_finite()) {
        return Err(ControlError::NonFiniteInput(name));
    }
    let q = Quaternion::new(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
    let norm = q.norm();
    if norm < MIN_QUATERNION_NORM {
        return Err(ControlError::ZeroQuaternion(name));
    }
    Ok(UnitQuaternion::new_unchecked(q / norm))
}

/// (w, x, y, z) components of a unit quaternion, with the sign chosen so that w ≥ 0.
pub fn to_wxyz_positive_w(q: &UnitQuaternion<f64>) -> [f64; 4] {
    let s = if q.w < 0.0 { -1.0 } else { 1.0 };
    [s * q.w, s * q.i, s * q.j, s * q.k]
}

/// Unit quaternion of a column-major rotation matrix `rotation[col][row]`.
#[inline(always)]
pub fn from_column_major_rotation(rotation: &[[f64; 3]; 3]) -> UnitQuaternion<f64> {
    let m = Matrix3::from_fn(|row, col| rotation[col][row]);
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m))
}

/// (w, x, y, z), w ≥ 0, of a column-major rotation matrix `rotation[col][row]` (the FMUs'
/// `quat` outputs): nalgebra's `UnitQuaternion::from_rotation_matrix`, the one conversion.
pub fn wxyz_of_column_major_rotation(rotation: &[[f64; 3]; 3]) -> [f64; 4] {
    to_wxyz_positive_w(&from_column_major_rotation(rotation))
}

/// Rotation vector φ = θk of a unit quaternion in the hemisphere w ≥ 0, θ = 2·atan2(‖v‖, w) ∈ [0, π].
///
/// The double cover q ≡ −q is resolved by flipping to w ≥ 0 first, so the result is
/// the shortest rotation; atan2 keeps it accurate near 0 and continuous up to π.
#[inline(always)]
pub fn rotation_vector(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    let (w, v) = if q.w < 0.0 {
        (-q.w, -q.imag())
    } else {
        (q.w, q.imag())
    };
    let s = v.norm();
    if s < 1e-12 {
        // θ/sin(θ/2) → 2 as θ → 0.
        return v * 2.0;
    }
    v * (2.0 * s.atan2(w) / s)
}

/// Unit quaternion of a rotation vector φ: exp(φ) = (cos(‖φ‖/2), sin(‖φ‖/2) φ/‖φ‖).
pub fn from_rotation_vector(phi: &Vector3<f64>) -> UnitQuaternion<f64> {
    let theta = phi.norm();
    let half = 0.5 * theta;
    // sin(θ/2)/θ, with its limit 1/2 at θ = 0.
    let scale = if theta < 1e-12 {
        0.5
    } else {
        half.sin() / theta
    };
    UnitQuaternion::new_unchecked(Quaternion::new(
        half.cos(),
        phi.x * scale,
        phi.y * scale,
        phi.z * scale,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_vector_inverts_exponential_up_to_pi() {
        for &angle in &[0.0, 1e-9, 0.3, 2.0, 3.1, std::f64::consts::PI - 1e-9] {
            let phi = Vector3::new(0.3, -0.5, 0.8).normalize() * angle;
            let back = rotation_vector(&from_rotation_vector(&phi));
            assert!(
                (back - phi).norm() < 1e-9,
                "angle {angle}: {back:?} vs {phi:?}"
            );
        }
    }

    #[test]
    fn double_cover_gives_same_rotation_vector() {
        let q = from_rotation_vector(&Vector3::new(0.1, 0.2, -0.4));
        let minus_q = UnitQuaternion::new_unchecked(-q.into_inner());
        assert!((rotation_vector(&q) - rotation_vector(&minus_q)).norm() < 1e-15);
    }

    #[test]
    fn rotation_matrix_conversion_inverts_in_every_branch() {
        // One quaternion per branch of the conversion (largest of w, x, y, z), and w = 0.
        for wxyz in [
            [1.0, 0.0, 0.0, 0.0],
            [0.1, 0.9, 0.3, -0.2],
            [0.05, -0.2, 0.95, 0.1],
            [0.0, 0.1, -0.3, 0.95],
            [0.7, 0.1, 0.5, -0.4],
        ] {
            let unit = normalized_from_wxyz(&wxyz, "q").expect("non-zero");
            let matrix = unit.to_rotation_matrix().into_inner();
            let columns: [[f64; 3]; 3] =
                std::array::from_fn(|col| std::array::from_fn(|row| matrix[(row, col)]));
            let back = wxyz_of_column_major_rotation(&columns);
            let expected = to_wxyz_positive_w(&unit);
            for (a, b) in back.iter().zip(expected) {
                assert!((a - b).abs() < 1e-14, "{back:?} vs {expected:?}");
            }
            assert!(back[0] >= 0.0);
        }
    }

    #[test]
    fn zero_and_nan_quaternions_are_rejected() {
        assert_eq!(
            normalized_from_wxyz(&[0.0; 4], "quat_d"),
            Err(ControlError::ZeroQuaternion("quat_d"))
        );
        assert_eq!(
            normalized_from_wxyz(&[f64::NAN, 0.0, 0.0, 1.0], "quat_d"),
            Err(ControlError::NonFiniteInput("quat_d"))
        );
        let q = normalized_from_wxyz(&[2.0, 0.0, 0.0, 0.0], "quat_d");
        assert_eq!(q.map(|q| q.w), Ok(1.0));
    }
}
