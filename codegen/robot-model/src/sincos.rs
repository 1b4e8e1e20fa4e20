//! sin x and cos x from one argument reduction: the generated code calls this once per
//! joint instead of `f64::sin_cos` (two libm calls, each reducing the argument).
//!
//! Method (the classical fdlibm scheme, written here for the joint range):
//! 1. x = n·π/2 + y with n the nearest integer to x·2/π and y ∈ [−π/4, π/4] as a
//!    double-double y_hi + y_lo, by Cody–Waite subtraction of π/2 in three 33-bit parts
//!    and a tail (each n·Pₖ is exact for |n| < 2²⁰; the second subtraction's rounding
//!    error is recovered exactly): about 150 bits of π/2, so y keeps its relative
//!    precision next to a multiple of π/2 (tested down to |y| ≈ 6e-17 at x = fl(kπ/2)).
//! 2. sin y and cos y by fdlibm's minimax polynomials (degree 13 and 14, error
//!    < 2⁻⁵⁸ on [−π/4, π/4]), with the first-order correction from y_lo.
//! 3. The quadrant n mod 4 swaps and negates the pair.
//!
//! Accuracy: within 1 ulp of the platform libm for |x| ≤ [`REDUCTION_LIMIT`]
//! (`tests/sincos.rs` checks 10⁶ random points and the edges). Outside that range, and for
//! NaN and ±∞, it returns `f64::sin_cos(x)` (so NaN and ±∞ give NaN, as libm).
//! sin(−0) = −0, and |x| < 2⁻²⁷ gives (x, 1) exactly, as libm.

/// Largest |x| reduced here (2¹⁹·π/2 ≈ 8.2e5 rad); beyond it `f64::sin_cos` is called.
pub const REDUCTION_LIMIT: f64 = 823_549.664_582_642_7;

/// 2/π.
const TWO_OVER_PI: f64 = std::f64::consts::FRAC_2_PI;
/// 1.5·2⁵²: adding and subtracting it rounds to the nearest integer (|v| < 2⁵¹).
const ROUNDING_SHIFT: f64 = 6_755_399_441_055_744.0;
/// π/2 = P1 + P2 + P3 + tail: the first 33 bits, the next 33, the next 33 (fdlibm's
/// `pio2_1`, `pio2_2`, `pio2_3`) and the rest (`pio2_3t`).
const PIO2_1: f64 = 1.5707963267341256;
const PIO2_2: f64 = 6.077100506303966e-11;
const PIO2_3: f64 = 2.0222662487111665e-21;
const PIO2_3_TAIL: f64 = 8.4784276603689e-32;

/// Minimax coefficients of sin y = y + S1 y³ + … + S6 y¹³ on [−π/4, π/4] (fdlibm).
const S1: f64 = -0.16666666666666632;
const S2: f64 = 0.00833333333332249;
const S3: f64 = -0.0001984126982985795;
const S4: f64 = 2.7557313707070068e-06;
const S5: f64 = -2.5050760253406863e-08;
const S6: f64 = 1.58969099521155e-10;
/// Minimax coefficients of cos y = 1 − y²/2 + C1 y⁴ + … + C6 y¹⁴ on [−π/4, π/4] (fdlibm).
const C1: f64 = 0.0416666666666666;
const C2: f64 = -0.001388888888887411;
const C3: f64 = 2.480158728947673e-05;
const C4: f64 = -2.7557314351390663e-07;
const C5: f64 = 2.087572321298175e-09;
const C6: f64 = -1.1359647557788195e-11;

/// (sin x, cos x) with one argument reduction (see the module documentation).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    let magnitude = x.abs();
    // NaN fails the comparison too and goes to libm.
    if magnitude.is_nan() || magnitude > REDUCTION_LIMIT {
        return x.sin_cos();
    }
    let shifted = magnitude * TWO_OVER_PI + ROUNDING_SHIFT;
    // The low bits of the shifted sum's mantissa are n itself.
    let quadrant = shifted.to_bits() & 3;
    let n = shifted - ROUNDING_SHIFT;
    let (hi, lo) = reduce(magnitude, n);
    let (sine, cosine) = (kernel_sin(hi, lo), kernel_cos(hi, lo));
    // Quadrant n mod 4: (s, c), (c, −s), (−s, −c), (−c, s), selected with bit masks
    // rather than a branch (random joint angles would mispredict one).
    let (s, c) = (sine.to_bits(), cosine.to_bits());
    let swap = 0u64.wrapping_sub(quadrant & 1);
    let first = (s & !swap) | (c & swap);
    let second = (c & !swap) | (s & swap);
    let sign_bit = 1u64 << 63;
    let first_sign = (quadrant & 2) << 62;
    let second_sign = ((quadrant + 1) & 2) << 62;
    // sin is odd, cos even: x's sign applies to the sine only.
    let x_sign = x.to_bits() & sign_bit;
    (
        f64::from_bits(first ^ first_sign ^ x_sign),
        f64::from_bits(second ^ second_sign),
    )
}

/// y = x − n·π/2 as hi + lo, for 0 ≤ x ≤ [`REDUCTION_LIMIT`] and n = round(x·2/π).
#[inline(always)]
fn reduce(x: f64, n: f64) -> (f64, f64) {
    // n·P1 and n·P2 are exact (33-bit parts, |n| < 2²⁰), and x − n·P1 is exact (Sterbenz:
    // n·P1 is within a factor 2 of x, or n = 0).
    let r = x - n * PIO2_1;
    let p2 = n * PIO2_2;
    // (s, e): r − n·P2 as a rounded difference and its exact error (Knuth's two-sum).
    let s = r - p2;
    let back = s - r;
    let e = (r - (s - back)) - (p2 + back);
    // The remaining parts are far below ulp(s): one rounding each is enough.
    let lo = (e - n * PIO2_3) - n * PIO2_3_TAIL;
    let hi = s + lo;
    (hi, lo - (hi - s))
}

/// sin(hi + lo) for |hi| ≤ π/4, |lo| ≤ ulp(hi)/2.
#[inline(always)]
fn kernel_sin(x: f64, y: f64) -> f64 {
    let z = x * x;
    let v = z * x;
    let r = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

/// cos(hi + lo) for |hi| ≤ π/4, |lo| ≤ ulp(hi)/2.
#[inline(always)]
fn kernel_cos(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}
