//! Physical validity of a link inertia: m ≥ 0, principal moments λ₁ ≤ λ₂ ≤ λ₃ with
//! λ₁ ≥ 0 (positive semi-definite, required: M stays positive definite) and
//! λ₁ + λ₂ ≥ λ₃ (triangle inequality, realisability by a mass distribution: a warning).

use nalgebra::Matrix3;

use crate::error::UrdfError;
use crate::model::Inertial;

/// Relative tolerance (of the largest principal moment) for both checks: real URDFs
/// print inertias rounded to a few digits.
pub const INERTIA_RELATIVE_TOLERANCE: f64 = 1e-5;

/// Absolute tolerance floor [kg·m²]: tensors that are zero up to round-off (e.g. moments
/// of ±1e-35) are accepted as the point masses they describe.
pub const INERTIA_ABSOLUTE_TOLERANCE: f64 = 1e-12;

/// Principal moments of a symmetric inertia tensor, ascending (eigenvalues of I).
pub fn principal_moments(inertia: &[[f64; 3]; 3]) -> [f64; 3] {
    let matrix = Matrix3::from_fn(|r, c| inertia[r][c]);
    let eigen = matrix.symmetric_eigenvalues();
    let mut moments = [eigen[0], eigen[1], eigen[2]];
    moments.sort_by(f64::total_cmp);
    moments
}

/// Negative principal moments down to this value [kg·m²] are a warning, not an error
/// (below the relative rounding tolerance, which covers tensors printed to few digits).
pub const INERTIA_NEGATIVE_WARNING: f64 = -1e-9;

/// Checks m ≥ 0 for one link's inertial.
pub(crate) fn validate_mass(link: &str, line: usize, inertial: &Inertial) -> Result<(), UrdfError> {
    if inertial.mass < 0.0 {
        return Err(UrdfError::NegativeMass {
            link: link.to_owned(),
            mass: inertial.mass,
            line,
        });
    }
    Ok(())
}

/// Checks a link's inertia that enters the model. λ₁ ≥ −ε and λ₁ + λ₂ ≥ λ₃ − ε,
/// ε = max(ε_rel·|λ|max, ε_abs), pass silently (printed rounding). Warnings
/// (`Ok(Some(warning))`): a negative λ₁ down to [`INERTIA_NEGATIVE_WARNING`], and a
/// triangle-inequality violation of any size by moments that are all ≥ −ε. Such a body
/// is not realisable by a mass distribution, but its rotational inertia is still
/// positive (semi-)definite, so the kinetic energy ½ vᵀ I v stays ≥ 0 and M stays
/// symmetric positive definite: the model is well posed. Errors: anything non-finite and
/// a λ₁ below the warning level (it makes M indefinite).
pub(crate) fn validate_inertial(
    link: &str,
    line: usize,
    inertial: &Inertial,
) -> Result<Option<UrdfError>, UrdfError> {
    validate_mass(link, line, inertial)?;
    let moments = principal_moments(&inertial.inertia);
    let scale = moments.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let tolerance = (INERTIA_RELATIVE_TOLERANCE * scale).max(INERTIA_ABSOLUTE_TOLERANCE);
    let not_positive = || UrdfError::InertiaNotPositiveDefinite {
        link: link.to_owned(),
        moments,
        line,
    };
    if !moments.iter().all(|m| m.is_finite()) {
        return Err(not_positive());
    }
    if moments[0] < -tolerance {
        // A sliver of negative inertia is a warning, anything larger an error.
        if moments[0] >= INERTIA_NEGATIVE_WARNING {
            return Ok(Some(not_positive()));
        }
        return Err(not_positive());
    }
    let excess = moments[2] - moments[0] - moments[1];
    if excess > tolerance {
        return Ok(Some(UrdfError::InertiaTriangleInequality {
            link: link.to_owned(),
            moments,
            relative_excess: excess / moments[2],
            line,
        }));
    }
    Ok(None)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn principal_moments_of_a_rotated_tensor() {
        // diag(1, 2, 3) rotated by 30° about z: the moments are unchanged.
        let (s, c) = 30f64.to_radians().sin_cos();
        let ixx = c * c * 1.0 + s * s * 2.0;
        let iyy = s * s * 1.0 + c * c * 2.0;
        let ixy = c * s * (1.0 - 2.0);
        let moments = principal_moments(&[[ixx, ixy, 0.0], [ixy, iyy, 0.0], [0.0, 0.0, 3.0]]);
        for (m, expected) in moments.iter().zip([1.0, 2.0, 3.0]) {
            assert!((m - expected).abs() < 1e-14, "{moments:?}");
        }
    }

    #[test]
    fn rounding_within_tolerance_is_accepted() {
        // λ₁ + λ₂ = λ₃ (1 − 5e-6): a flat plate printed with rounding.
        let inertial = Inertial {
            origin: Default::default(),
            mass: 1.0,
            inertia: [[0.5, 0.0, 0.0], [0.0, 0.5, 0.0], [0.0, 0.0, 1.000005]],
        };
        assert!(matches!(validate_inertial("plate", 1, &inertial), Ok(None)));
        let broken = Inertial {
            inertia: [[0.5, 0.0, 0.0], [0.0, 0.5, 0.0], [0.0, 0.0, 1.001]],
            ..inertial
        };
        // Any larger violation is a warning carrying the relative excess (λ₃ − λ₁ − λ₂)/λ₃.
        match validate_inertial("plate", 1, &broken) {
            Ok(Some(UrdfError::InertiaTriangleInequality {
                relative_excess, ..
            })) => assert!((relative_excess - 0.001 / 1.001).abs() < 1e-12),
            other => panic!("{other:?}"),
        }
        let rod = Inertial {
            inertia: [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 3e-6]],
            ..inertial
        };
        assert!(matches!(
            validate_inertial("foot", 1, &rod),
            Ok(Some(UrdfError::InertiaTriangleInequality { .. }))
        ));
        // Round-off around a zero tensor is a point mass, not an error.
        let noise = Inertial {
            inertia: [[1e-35, 2e-35, 0.0], [2e-35, 1e-35, 0.0], [0.0, 0.0, 0.0]],
            ..inertial
        };
        assert!(matches!(validate_inertial("point", 1, &noise), Ok(None)));
        // A sliver of negative inertia is a warning, a large one an error.
        let sliver = Inertial {
            inertia: [[1e-6, 0.0, 0.0], [0.0, 1e-6, 0.0], [0.0, 0.0, -5e-10]],
            ..inertial
        };
        assert!(matches!(
            validate_inertial("antenna", 1, &sliver),
            Ok(Some(UrdfError::InertiaNotPositiveDefinite { .. }))
        ));
        let negative = Inertial {
            inertia: [[1e-3, 0.0, 0.0], [0.0, 1e-3, 0.0], [0.0, 0.0, -1e-6]],
            ..inertial
        };
        assert!(validate_inertial("antenna", 1, &negative).is_err());
    }
}
