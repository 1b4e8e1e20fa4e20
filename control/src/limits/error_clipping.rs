//! Task-error clipping: e ← e · min(1, e_max/‖e‖), which keeps the direction of e.

use nalgebra::Vector3;

/// Scale `error` down to norm `max_norm` if it is longer; returns true when clipped.
#[inline(always)]
pub fn clip_norm(error: &mut Vector3<f64>, max_norm: f64) -> bool {
    let norm = error.norm();
    if norm > max_norm {
        *error *= max_norm / norm;
        true
    } else {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_direction_and_short_errors() {
        let mut long = Vector3::new(3.0, 4.0, 0.0);
        assert!(clip_norm(&mut long, 1.0));
        assert!((long - Vector3::new(0.6, 0.8, 0.0)).norm() < 1e-15);
        let mut short = Vector3::new(0.1, 0.0, 0.0);
        assert!(!clip_norm(&mut short, 1.0));
        assert_eq!(short, Vector3::new(0.1, 0.0, 0.0));
    }
}
