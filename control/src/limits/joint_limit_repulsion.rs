//! Repulsive torque near joint position limits.
//!
//! Inside the margin d_m of a limit, a one-sided spring pushes the joint back:
//! τᵢ = k (d_m − (qᵢ − q_min,i)) if qᵢ − q_min,i < d_m, τᵢ = −k (d_m − (q_max,i − qᵢ)) if
//! q_max,i − qᵢ < d_m, and 0 elsewhere — continuous in q, zero away from the limits.

use robot_model::JointLimit;

/// Add the repulsive joint-limit torque (gain k = `gain`, margin d_m) to `tau`.
#[inline(always)]
pub fn joint_limit_repulsion<const N: usize>(
    q: &[f64; N],
    limits: &[JointLimit; N],
    gain: f64,
    margin: f64,
    tau: &mut [f64; N],
) {
    if gain == 0.0 || margin <= 0.0 {
        return;
    }
    for ((value, &position), limit) in tau.iter_mut().zip(q).zip(limits) {
        let to_lower = position - limit.lower;
        let to_upper = limit.upper - position;
        if to_lower < margin {
            *value += gain * (margin - to_lower);
        }
        if to_upper < margin {
            *value -= gain * (margin - to_upper);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pushes_away_only_inside_margin() {
        let limit = JointLimit {
            lower: -1.0,
            upper: 1.0,
            effort: 10.0,
            velocity: 1.0,
        };
        let mut tau = [0.0; 3];
        joint_limit_repulsion(&[-0.95, 0.0, 0.98], &[limit; 3], 100.0, 0.1, &mut tau);
        assert!((tau[0] - 5.0).abs() < 1e-12);
        assert_eq!(tau[1], 0.0);
        assert!((tau[2] + 8.0).abs() < 1e-12);
        let continuous = JointLimit {
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            ..limit
        };
        let mut none = [0.0];
        joint_limit_repulsion(&[1e6], &[continuous], 100.0, 0.1, &mut none);
        assert_eq!(none, [0.0]);
    }
}
