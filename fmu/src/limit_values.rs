//! "No limit" as an FMU value: FMI start, min and max values must be finite, so a limit the
//! controller libraries hold as `f64::INFINITY` is published as the largest finite double.
//! One definition for the controller and hierarchy FMUs.

/// The value standing for "no limit" (`f64::INFINITY` in the control libraries).
pub const NO_LIMIT: f64 = f64::MAX;

/// A limit as an FMU value: infinity becomes [`NO_LIMIT`].
pub fn limit_to_fmu(value: f64) -> f64 {
    if value == f64::INFINITY {
        NO_LIMIT
    } else {
        value
    }
}

/// An FMU value as a limit: [`NO_LIMIT`] (or more) becomes infinity.
pub fn limit_from_fmu(value: f64) -> f64 {
    if value >= NO_LIMIT {
        f64::INFINITY
    } else {
        value
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn infinity_and_no_limit_map_onto_each_other_and_finite_limits_stay() {
        assert_eq!(limit_to_fmu(f64::INFINITY), NO_LIMIT);
        assert_eq!(limit_from_fmu(NO_LIMIT), f64::INFINITY);
        for value in [0.0, 2.5, 1e300] {
            assert_eq!(limit_to_fmu(value), value);
            assert_eq!(limit_from_fmu(value), value);
        }
    }
}
