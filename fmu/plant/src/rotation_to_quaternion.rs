//! Unit quaternion (w, x, y, z) of a rotation matrix, Shepperd's method.

/// q of R (column-major `r[col][row]`) by Shepperd's method (largest of 4w², 4x², 4y², 4z²
/// first, for accuracy), with w ≥ 0.
pub fn rotation_to_quaternion(r: &[[f64; 3]; 3]) -> [f64; 4] {
    let m = |row: usize, col: usize| r[col][row];
    let trace = m(0, 0) + m(1, 1) + m(2, 2);
    let q = if trace >= m(0, 0).max(m(1, 1)).max(m(2, 2)) {
        let s = 2.0 * (1.0 + trace).sqrt();
        [
            0.25 * s,
            (m(2, 1) - m(1, 2)) / s,
            (m(0, 2) - m(2, 0)) / s,
            (m(1, 0) - m(0, 1)) / s,
        ]
    } else if m(0, 0) >= m(1, 1) && m(0, 0) >= m(2, 2) {
        let s = 2.0 * (1.0 + m(0, 0) - m(1, 1) - m(2, 2)).sqrt();
        [
            (m(2, 1) - m(1, 2)) / s,
            0.25 * s,
            (m(0, 1) + m(1, 0)) / s,
            (m(0, 2) + m(2, 0)) / s,
        ]
    } else if m(1, 1) >= m(2, 2) {
        let s = 2.0 * (1.0 - m(0, 0) + m(1, 1) - m(2, 2)).sqrt();
        [
            (m(0, 2) - m(2, 0)) / s,
            (m(0, 1) + m(1, 0)) / s,
            0.25 * s,
            (m(1, 2) + m(2, 1)) / s,
        ]
    } else {
        let s = 2.0 * (1.0 - m(0, 0) - m(1, 1) + m(2, 2)).sqrt();
        [
            (m(1, 0) - m(0, 1)) / s,
            (m(0, 2) + m(2, 0)) / s,
            (m(1, 2) + m(2, 1)) / s,
            0.25 * s,
        ]
    };
    let norm = q.iter().map(|x| x * x).sum::<f64>().sqrt();
    let sign = if q[0] < 0.0 { -1.0 } else { 1.0 };
    q.map(|x| sign * x / norm)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// R of the unit quaternion (w, x, y, z), column-major (standard formula).
    fn quaternion_to_rotation(q: [f64; 4]) -> [[f64; 3]; 3] {
        let [w, x, y, z] = q;
        [
            [
                1.0 - 2.0 * (y * y + z * z),
                2.0 * (x * y + w * z),
                2.0 * (x * z - w * y),
            ],
            [
                2.0 * (x * y - w * z),
                1.0 - 2.0 * (x * x + z * z),
                2.0 * (y * z + w * x),
            ],
            [
                2.0 * (x * z + w * y),
                2.0 * (y * z - w * x),
                1.0 - 2.0 * (x * x + y * y),
            ],
        ]
    }

    #[test]
    fn inverts_quaternion_to_rotation_in_every_branch() {
        for q in [
            [1.0, 0.0, 0.0, 0.0],
            [0.1, 0.9, 0.3, -0.2],
            [0.05, -0.2, 0.95, 0.1],
            [0.0, 0.1, -0.3, 0.95],
            [0.7, 0.1, 0.5, -0.4],
        ] {
            let n = q.iter().map(|x: &f64| x * x).sum::<f64>().sqrt();
            let unit = q.map(|x| x / n);
            let back = rotation_to_quaternion(&quaternion_to_rotation(unit));
            for (a, b) in back.iter().zip(unit) {
                assert!((a - b).abs() < 1e-14, "{back:?} vs {unit:?}");
            }
        }
    }
}
