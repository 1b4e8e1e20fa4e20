//! f64 → Rust literal text that round-trips exactly.

/// The shortest Rust expression denoting exactly `value` (`{:?}` is the shortest
/// round-tripping decimal and always a valid float literal, e.g. `1.0`, `1e-5`, `-0.5`).
pub(crate) fn float_literal(value: f64) -> String {
    if value.is_nan() {
        "f64::NAN".to_owned()
    } else if value == f64::INFINITY {
        "f64::INFINITY".to_owned()
    } else if value == f64::NEG_INFINITY {
        "f64::NEG_INFINITY".to_owned()
    } else {
        format!("{value:?}")
    }
}

/// The C99 expression denoting exactly `value`: the same shortest round-tripping
/// decimal (a valid C `double` literal: `1.0`, `1e-5`, `-0.5`; C compilers convert
/// decimal literals correctly rounded, so it denotes `value` exactly), or `NAN` /
/// `INFINITY` of `<math.h>`.
pub(crate) fn c_float_literal(value: f64) -> String {
    if value.is_nan() {
        "NAN".to_owned()
    } else if value == f64::INFINITY {
        "INFINITY".to_owned()
    } else if value == f64::NEG_INFINITY {
        "-INFINITY".to_owned()
    } else {
        format!("{value:?}")
    }
}

#[cfg(test)]
mod tests {
    use super::{c_float_literal, float_literal};

    #[test]
    fn literals_round_trip_and_look_like_floats() {
        for value in [
            0.0,
            1.0,
            -1.0,
            0.1,
            1e-5,
            -2.5e-300,
            1e300,
            123456789.125,
            1.0 / 3.0,
        ] {
            let text = float_literal(value);
            assert_eq!(text.parse::<f64>().ok(), Some(value), "{text}");
            assert!(
                text.contains('.') || text.contains('e'),
                "{text} must not be an integer"
            );
        }
        assert_eq!(float_literal(f64::NEG_INFINITY), "f64::NEG_INFINITY");
        assert_eq!(c_float_literal(f64::NEG_INFINITY), "-INFINITY");
        assert_eq!(c_float_literal(-2.5e-300), float_literal(-2.5e-300));
    }
}
