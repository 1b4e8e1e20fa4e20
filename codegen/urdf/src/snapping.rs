//! Constant snapping: numbers within a tolerance of 0 or ±1 become exact, and angles
//! within the tolerance of a multiple of π/4 become that multiple, so that e.g.
//! rpy = 1.57079632679 yields an exact permutation matrix.

use std::f64::consts::{FRAC_1_SQRT_2, FRAC_PI_4};

use crate::chain::Transform;

/// Snaps constants and records how many changed and by how much at most.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Snapper {
    tolerance: f64,
    /// Number of constants changed.
    pub count: usize,
    /// Largest absolute change.
    pub max_change: f64,
}

impl Snapper {
    /// A snapper with `tolerance` (0 disables snapping).
    pub fn new(tolerance: f64) -> Self {
        Snapper {
            tolerance,
            count: 0,
            max_change: 0.0,
        }
    }

    fn record(&mut self, from: f64, to: f64) -> f64 {
        if from != to {
            self.count += 1;
            self.max_change = self.max_change.max((from - to).abs());
        }
        to
    }

    /// x → round-to {−1, 0, 1} when |x − target| ≤ tol.
    pub fn unit_value(&mut self, x: f64) -> f64 {
        if self.tolerance <= 0.0 {
            return x;
        }
        for target in [0.0, 1.0, -1.0] {
            if (x - target).abs() <= self.tolerance {
                return self.record(x, target);
            }
        }
        x
    }

    /// (cos a, sin a), exact when a is within tol of k·π/4 (the angle snaps to k·π/4).
    pub fn cos_sin(&mut self, angle: f64) -> (f64, f64) {
        if self.tolerance > 0.0 {
            let k = (angle / FRAC_PI_4).round();
            let snapped = k * FRAC_PI_4;
            if (angle - snapped).abs() <= self.tolerance {
                self.record(angle, snapped);
                let octant = (k.rem_euclid(8.0)) as u8;
                let h = FRAC_1_SQRT_2;
                let (cos, sin) = match octant {
                    0 => (1.0, 0.0),
                    1 => (h, h),
                    2 => (0.0, 1.0),
                    3 => (-h, h),
                    4 => (-1.0, 0.0),
                    5 => (-h, -h),
                    6 => (0.0, -1.0),
                    _ => (h, -h),
                };
                self.record(angle.cos(), cos);
                self.record(angle.sin(), sin);
                return (cos, sin);
            }
        }
        (angle.cos(), angle.sin())
    }

    /// Snaps every rotation entry and translation component of `t` to 0/±1.
    pub fn transform(&mut self, t: &mut Transform) {
        for value in t.rotation.iter_mut().flatten() {
            *value = self.unit_value(*value);
        }
        for value in t.translation.iter_mut() {
            *value = self.unit_value(*value);
        }
    }
}
