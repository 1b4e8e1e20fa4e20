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

/// (sin xᵢ, cos xᵢ) of every element, bit for bit [`sin_cos`] of each: two elements at a time
/// in the two lanes of an SSE2 register on x86-64 (the same IEEE operations in the same
/// order, so the same results), the last odd element and any lane outside the reduction
/// range (or NaN) by [`sin_cos`] itself.
pub fn sin_cos_n<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    let mut sines = [0.0; N];
    let mut cosines = [0.0; N];
    let mut i = 0;
    while i + 1 < N {
        let ((s0, c0), (s1, c1)) = sin_cos_pair(x[i], x[i + 1]);
        (sines[i], cosines[i], sines[i + 1], cosines[i + 1]) = (s0, c0, s1, c1);
        i += 2;
    }
    if i < N {
        (sines[i], cosines[i]) = sin_cos(x[i]);
    }
    (sines, cosines)
}

/// [`sin_cos`] of two arguments at once (portable fallback: one after the other).
#[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
#[inline]
fn sin_cos_pair(a: f64, b: f64) -> ((f64, f64), (f64, f64)) {
    (sin_cos(a), sin_cos(b))
}

/// [`sin_cos`] of two arguments at once, in the lanes of SSE2 registers (every x86-64 CPU
/// has SSE2; the operations are those of [`sin_cos`], so each lane is bit for bit its
/// result).
#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
#[inline]
fn sin_cos_pair(a: f64, b: f64) -> ((f64, f64), (f64, f64)) {
    // SAFETY: the function only needs SSE2, which this build enables statically (the cfg
    // above; every x86-64 CPU has it).
    unsafe { sin_cos_pair_sse2(a, b) }
}

/// The body of [`sin_cos_pair`] on x86-64.
#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
#[target_feature(enable = "sse2")]
fn sin_cos_pair_sse2(a: f64, b: f64) -> ((f64, f64), (f64, f64)) {
    use core::arch::x86_64::{
        __m128d, _mm_add_epi64, _mm_add_pd, _mm_and_pd, _mm_and_si128, _mm_andnot_si128,
        _mm_castpd_si128, _mm_castsi128_pd, _mm_cmple_pd, _mm_cvtsd_f64, _mm_movemask_pd,
        _mm_mul_pd, _mm_or_si128, _mm_set1_epi64x, _mm_set1_pd, _mm_set_pd, _mm_setzero_si128,
        _mm_slli_epi64, _mm_sub_epi64, _mm_sub_pd, _mm_unpackhi_pd, _mm_xor_si128,
    };
    let splat = |v: f64| _mm_set1_pd(v);
    let add = |p: __m128d, q: __m128d| _mm_add_pd(p, q);
    let sub = |p: __m128d, q: __m128d| _mm_sub_pd(p, q);
    let mul = |p: __m128d, q: __m128d| _mm_mul_pd(p, q);
    let x = _mm_set_pd(b, a);
    let magnitude = _mm_and_pd(x, _mm_castsi128_pd(_mm_set1_epi64x(i64::MAX)));
    // Both lanes in range (a NaN lane compares false): otherwise take the scalar path,
    // which sends that lane to libm.
    if _mm_movemask_pd(_mm_cmple_pd(magnitude, splat(REDUCTION_LIMIT))) != 0b11 {
        return (sin_cos(a), sin_cos(b));
    }
    let shifted = add(mul(magnitude, splat(TWO_OVER_PI)), splat(ROUNDING_SHIFT));
    let quadrant = _mm_and_si128(_mm_castpd_si128(shifted), _mm_set1_epi64x(3));
    let n = sub(shifted, splat(ROUNDING_SHIFT));
    // reduce(): the same steps as the scalar function.
    let r = sub(magnitude, mul(n, splat(PIO2_1)));
    let p2 = mul(n, splat(PIO2_2));
    let s = sub(r, p2);
    let back = sub(s, r);
    let e = sub(sub(r, sub(s, back)), add(p2, back));
    let lo = sub(sub(e, mul(n, splat(PIO2_3))), mul(n, splat(PIO2_3_TAIL)));
    let hi = add(s, lo);
    let lo = sub(lo, sub(hi, s));
    // kernel_sin(hi, lo).
    let z = mul(hi, hi);
    let v = mul(z, hi);
    let r = add(
        splat(S2),
        mul(
            z,
            add(
                splat(S3),
                mul(z, add(splat(S4), mul(z, add(splat(S5), mul(z, splat(S6)))))),
            ),
        ),
    );
    let sine = sub(
        hi,
        sub(
            sub(mul(z, sub(mul(splat(0.5), lo), mul(v, r))), lo),
            mul(v, splat(S1)),
        ),
    );
    // kernel_cos(hi, lo).
    let w = mul(z, z);
    let r = add(
        mul(z, add(splat(C1), mul(z, add(splat(C2), mul(z, splat(C3)))))),
        mul(
            mul(w, w),
            add(splat(C4), mul(z, add(splat(C5), mul(z, splat(C6))))),
        ),
    );
    let hz = mul(splat(0.5), z);
    let w = sub(splat(1.0), hz);
    let cosine = add(
        w,
        add(sub(sub(splat(1.0), w), hz), sub(mul(z, r), mul(hi, lo))),
    );
    // The quadrant's swap and signs, as in the scalar function.
    let (s, c) = (_mm_castpd_si128(sine), _mm_castpd_si128(cosine));
    let one = _mm_set1_epi64x(1);
    let two = _mm_set1_epi64x(2);
    let swap = _mm_sub_epi64(_mm_setzero_si128(), _mm_and_si128(quadrant, one));
    let first = _mm_or_si128(_mm_andnot_si128(swap, s), _mm_and_si128(c, swap));
    let second = _mm_or_si128(_mm_andnot_si128(swap, c), _mm_and_si128(s, swap));
    let first_sign = _mm_slli_epi64::<62>(_mm_and_si128(quadrant, two));
    let second_sign = _mm_slli_epi64::<62>(_mm_and_si128(_mm_add_epi64(quadrant, one), two));
    let x_sign = _mm_and_si128(_mm_castpd_si128(x), _mm_set1_epi64x(i64::MIN));
    let sines = _mm_castsi128_pd(_mm_xor_si128(_mm_xor_si128(first, first_sign), x_sign));
    let cosines = _mm_castsi128_pd(_mm_xor_si128(second, second_sign));
    (
        (_mm_cvtsd_f64(sines), _mm_cvtsd_f64(cosines)),
        (
            _mm_cvtsd_f64(_mm_unpackhi_pd(sines, sines)),
            _mm_cvtsd_f64(_mm_unpackhi_pd(cosines, cosines)),
        ),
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
