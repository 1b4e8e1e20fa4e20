//! The generated `terms` function rewritten to evaluate [`LANES`] states at once, one per
//! SIMD lane, for the Python module's batch calls (`src/lanes.rs` of the project).
//!
//! The generated module is straight-line code over `f64`: `let` bindings of `+ - * /`,
//! negation, literals and `q[i].sin_cos()`, then assignments to `out.<field>[..]`. The
//! same text over a `Lanes` type (a `[f64; LANES]` with element-wise operators) computes
//! LANES states at once. Every lane performs exactly the scalar operations in the same
//! order (IEEE `+ - * /` are correctly rounded whatever the vector width, and Rust never
//! contracts them into FMAs), and `sin_cos` is a polynomial made of such operations, so a
//! lane's result depends on its own state only and is the same in every lane, with or
//! without AVX2. The Python module's single `terms` call runs this kernel too, so a batch
//! row equals the single call bit for bit. Compiled with AVX2 enabled (chosen at run
//! time), four lanes are one `ymm` register; the single call's one-lane kernel is
//! compiled with AVX2 too (the same scalar operations, faster).
//!
//! The rewrite accepts only the statements listed above; on anything else (for example
//! a body split into parts with a scratch array) it returns `None` and the batch uses
//! the scalar kernel.

/// States per lane-kernel call.
pub(super) const LANES: usize = 4;

/// The first line of the generated `terms` function's body (which its baseline and AVX2
/// encodings share).
const TERMS_HEADER: &str =
    "fn terms_body(q: &[f64; DOF], dq: &[f64; DOF], out: &mut robot_model::Terms<DOF>) {";

/// Identifiers the rewritten statements may contain besides `x<digits>`.
const KNOWN_IDENTIFIERS: &[&str] = &[
    "let",
    "q",
    "dq",
    "out",
    "sin_cos",
    "position",
    "rotation",
    "jacobian",
    "jacobian_dot_qdot",
    "mass_matrix",
    "coriolis",
    "gravity",
];

/// Whether `text` consists only of tokens the `Lanes` rewrite supports.
fn tokens_supported(text: &str) -> bool {
    let bytes = text.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        if c.is_ascii_alphabetic() || c == b'_' {
            let start = i;
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                i += 1;
            }
            let word = &text[start..i];
            let numbered = word
                .strip_prefix('x')
                .is_some_and(|n| !n.is_empty() && n.bytes().all(|d| d.is_ascii_digit()));
            if !numbered && !KNOWN_IDENTIFIERS.contains(&word) {
                return false;
            }
            if word == "sin_cos" && (start == 0 || bytes[start - 1] != b'.') {
                return false;
            }
        } else if c.is_ascii_digit() {
            // A literal: digits, '.', an exponent with an optional sign.
            while i < bytes.len() {
                let d = bytes[i];
                let exponent_sign = (d == b'-' || d == b'+') && matches!(bytes[i - 1], b'e' | b'E');
                if d.is_ascii_digit() || matches!(d, b'.' | b'e' | b'E') || exponent_sign {
                    i += 1;
                } else {
                    break;
                }
            }
        } else if c == b'.' {
            // Only as `.sin_cos()` or in `out.<field>`.
            if !text[i..].starts_with(".sin_cos()") && !text[..i].ends_with("out") {
                return false;
            }
            i += 1;
        } else if matches!(
            c,
            b' ' | b'+' | b'-' | b'*' | b'/' | b'(' | b')' | b'[' | b']' | b',' | b'=' | b';'
        ) {
            i += 1;
        } else {
            return false;
        }
    }
    true
}

/// `let (s, c) = robot_model::sin_cos(q[i]);` (the generated one argument reduction per
/// joint) as `let (s, c) = q[i].sin_cos();`, the `Lanes` method; other text unchanged.
fn lanes_sin_cos_call(text: &str) -> std::borrow::Cow<'_, str> {
    const CALL: &str = "robot_model::sin_cos(";
    let Some(start) = text.find(CALL) else {
        return std::borrow::Cow::Borrowed(text);
    };
    let argument_start = start + CALL.len();
    let Some(length) = text[argument_start..].find(')') else {
        return std::borrow::Cow::Borrowed(text);
    };
    let argument = &text[argument_start..argument_start + length];
    std::borrow::Cow::Owned(format!(
        "{}{argument}.sin_cos(){}",
        &text[..start],
        &text[argument_start + length + 1..]
    ))
}

/// The argument lists of the body's `robot_model::sin_cos_n` groups
/// (`let (sin_qG, cos_qG) = robot_model::sin_cos_n([a, b, …]);` followed by
/// `let (s, c) = (sin_qG[k], cos_qG[k]);` per argument), so that each pair becomes
/// `let (s, c) = robot_model::sin_cos(arg);` again before the `Lanes` rewrite.
#[derive(Default)]
struct SinCosGroups {
    args: std::collections::BTreeMap<String, Vec<String>>,
}

impl SinCosGroups {
    /// `Some(None)`: a group call, recorded and dropped; `Some(Some(text))`: the statement
    /// to rewrite (a group member turned back into its `sin_cos` call); `None`: a group
    /// statement that does not parse.
    fn expand(&mut self, text: &str) -> Option<Option<String>> {
        const CALL: &str = ") = robot_model::sin_cos_n([";
        if let Some((names, rest)) = text.split_once(CALL) {
            let group = names.strip_prefix("let (sin_q")?.split_once(',')?.0;
            let args = rest.strip_suffix("]);")?;
            let args = args.split(", ").map(str::to_owned).collect();
            self.args.insert(group.to_owned(), args);
            return Some(None);
        }
        let Some((names, value)) = text.split_once(" = (sin_q") else {
            return Some(Some(text.to_owned()));
        };
        let (group, rest) = value.split_once('[')?;
        let index: usize = rest.split_once(']')?.0.parse().ok()?;
        let arg = self.args.get(group)?.get(index)?;
        Some(Some(format!("{names} = robot_model::sin_cos({arg});")))
    }
}

/// One statement of the body over `Lanes`, or `None` if it is not supported.
fn rewrite_statement(text: &str) -> Option<String> {
    let text = &*lanes_sin_cos_call(text);
    if !tokens_supported(text) {
        return None;
    }
    if text.starts_with("let ") {
        return Some(text.to_owned());
    }
    let rest = text.strip_prefix("out.")?;
    let (place, value) = rest.split_once(" = ")?;
    let value = value.strip_suffix(';')?;
    if place.contains('=') || place.contains(' ') {
        return None;
    }
    if mentions_a_variable(value) {
        Some(format!("out.{place} = {value};"))
    } else {
        Some(format!("out.{place} = V::from({value});"))
    }
}

/// Whether `value` reads a variable (`x<digits>`, `q[…]`, `dq[…]`): then it has the lane
/// type already; otherwise it is an `f64` constant to broadcast.
fn mentions_a_variable(value: &str) -> bool {
    let bytes = value.as_bytes();
    (0..bytes.len()).any(|i| {
        let starts_word = i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_');
        starts_word
            && (value[i..].starts_with("q[")
                || value[i..].starts_with("dq[")
                || (bytes[i] == b'x' && bytes.get(i + 1).is_some_and(u8::is_ascii_digit)))
    })
}

/// The body of the function starting with line `header` in `code`, rewritten over
/// `Lanes`; `None` if the function is missing or has an unsupported statement.
fn lanes_body(code: &str, header: &str) -> Option<String> {
    let mut lines = code.lines();
    lines.find(|line| *line == header)?;
    let mut body = String::new();
    let mut statement = String::new();
    let mut groups = SinCosGroups::default();
    for line in lines {
        let trimmed = line.trim();
        if line == "}" {
            return statement.is_empty().then_some(body);
        }
        if statement.is_empty() && (trimmed.is_empty() || trimmed.starts_with("//")) {
            body.push_str(line);
            body.push('\n');
            continue;
        }
        if !statement.is_empty() {
            statement.push(' ');
        }
        statement.push_str(trimmed);
        if trimmed.ends_with(';') {
            let statement = std::mem::take(&mut statement);
            let Some(statement) = groups.expand(&statement)? else {
                continue;
            };
            let rewritten = rewrite_statement(&statement)?;
            body.push_str("    ");
            body.push_str(&rewritten);
            body.push('\n');
        }
    }
    None
}

/// The fixed part of `src/lanes.rs`: the `Lanes` type, its operators and `LaneTerms`.
const LANES_PRELUDE: &str = r#"#![allow(clippy::all, unused_parens)]

use crate::model::DOF;

/// States per call of [`terms`].
pub const LANES: usize = __LANES__;

/// One `f64` per state (L states): every operator acts lane by lane.
#[derive(Clone, Copy)]
#[repr(transparent)]
pub struct Lanes<const L: usize>([f64; L]);

impl<const L: usize> From<f64> for Lanes<L> {
    #[inline(always)]
    fn from(value: f64) -> Self {
        Lanes([value; L])
    }
}

/// 4/π, and π/4 in three parts (Cody–Waite; y·PI_4_A is exact for the y used here).
const FOUR_OVER_PI: f64 = 1.273_239_544_735_162_7;
const PI_4_A: f64 = 7.853_981_256_484_985e-1;
const PI_4_B: f64 = 3.774_894_707_930_798e-8;
const PI_4_C: f64 = 2.695_151_429_079_06e-15;
/// Minimax polynomials of sin and cos on [−π/4, π/4] (Cephes `sin.c`).
const SIN_POLY: [f64; 6] = [
    1.589_623_015_765_465_7e-10,
    -2.505_074_776_285_780_7e-8,
    2.755_731_362_138_572_4e-6,
    -1.984_126_982_958_953_9e-4,
    8.333_333_333_322_118e-3,
    -1.666_666_666_666_663e-1,
];
const COS_POLY: [f64; 6] = [
    -1.135_853_652_138_768_2e-11,
    2.087_570_084_197_473e-9,
    -2.755_731_417_929_674e-7,
    2.480_158_728_885_170_4e-5,
    -1.388_888_888_887_305_6e-3,
    4.166_666_666_666_659e-2,
];
/// Beyond this |x| the lane takes the scalar `f64::sin_cos` instead.
const SIN_COS_LIMIT: f64 = 1.0e5;

#[inline(always)]
fn horner(z: f64, coefficients: &[f64; 6]) -> f64 {
    let mut value = coefficients[0];
    for c in &coefficients[1..] {
        value = value * z + c;
    }
    value
}

/// ⌊v⌋ for 0 ≤ v < 2⁵¹ by rounding through 2⁵² (IEEE operations only, so it vectorises
/// without SSE4.1's `roundpd`).
#[inline(always)]
fn floor_non_negative(v: f64) -> f64 {
    const TWO_52: f64 = 4_503_599_627_370_496.0;
    let nearest = (v + TWO_52) - TWO_52;
    if nearest > v {
        nearest - 1.0
    } else {
        nearest
    }
}

/// What the body of `terms` needs of its number type: `+ − × ÷` and negation among lane
/// values and with `f64` constants, broadcasting, and sin/cos. Implemented by [`Lanes`]
/// (any number of lanes, element by element) and, on x86-64, by [`avx4::Avx4`] (four
/// lanes in one AVX register). Both perform the same IEEE operations lane by lane.
pub trait Lane:
    Copy
    + From<f64>
    + std::ops::Add<Output = Self>
    + std::ops::Sub<Output = Self>
    + std::ops::Mul<Output = Self>
    + std::ops::Div<Output = Self>
    + std::ops::Neg<Output = Self>
    + std::ops::Add<f64, Output = Self>
    + std::ops::Sub<f64, Output = Self>
    + std::ops::Mul<f64, Output = Self>
    + std::ops::Div<f64, Output = Self>
{
    /// `(sin, cos)` of every lane (the lane polynomial of [`Lanes::sin_cos`]).
    fn sin_cos(self) -> (Self, Self);
}

impl<const L: usize> Lane for Lanes<L> {
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        Lanes::sin_cos(self)
    }
}

impl<const L: usize> Lanes<L> {
    /// `(sin, cos)` of every lane: Cody–Waite reduction to an octant and the Cephes
    /// polynomials for |x| ≤ 1e5 (else `f64::sin_cos`); the terms built on it are checked
    /// against Pinocchio by tests/test_python_module.py. The
    /// same IEEE operations in every lane, so every lane's result depends on its own
    /// input only, whatever the vector width.
    #[inline(always)]
    fn sin_cos(self) -> (Lanes<L>, Lanes<L>) {
        let mut sin = [0.0; L];
        let mut cos = [0.0; L];
        for k in 0..L {
            let x = self.0[k];
            let a = x.abs().min(SIN_COS_LIMIT); // lanes beyond the limit are redone below
            // x = (π/4)·2m + z, |z| ≤ π/4: m = ⌊(4a/π + 1)/2⌋; m mod 4 picks the octant pair.
            let m = floor_non_negative((a * FOUR_OVER_PI + 1.0) * 0.5);
            let quadrant = m - 4.0 * floor_non_negative(m * 0.25);
            let y = 2.0 * m;
            let z = ((a - y * PI_4_A) - y * PI_4_B) - y * PI_4_C;
            let zz = z * z;
            let sin_z = z + z * zz * horner(zz, &SIN_POLY);
            let cos_z = 1.0 - 0.5 * zz + zz * zz * horner(zz, &COS_POLY);
            let odd = quadrant == 1.0 || quadrant == 3.0;
            let (s, c) = if odd { (cos_z, sin_z) } else { (sin_z, cos_z) };
            let sin_sign = if (quadrant >= 2.0) != x.is_sign_negative() { -1.0 } else { 1.0 };
            let cos_sign = if quadrant == 1.0 || quadrant == 2.0 { -1.0 } else { 1.0 };
            sin[k] = s * sin_sign;
            cos[k] = c * cos_sign;
        }
        if self.0.iter().any(|x| x.abs() > SIN_COS_LIMIT) {
            for k in 0..L {
                if self.0[k].abs() > SIN_COS_LIMIT {
                    (sin[k], cos[k]) = self.0[k].sin_cos();
                }
            }
        }
        (Lanes(sin), Lanes(cos))
    }
}

macro_rules! lane_operator {
    ($trait:ident, $method:ident, $op:tt) => {
        impl<const L: usize> std::ops::$trait for Lanes<L> {
            type Output = Lanes<L>;
            #[inline(always)]
            fn $method(self, rhs: Lanes<L>) -> Lanes<L> {
                let mut out = [0.0; L];
                for k in 0..L {
                    out[k] = self.0[k] $op rhs.0[k];
                }
                Lanes(out)
            }
        }
        impl<const L: usize> std::ops::$trait<f64> for Lanes<L> {
            type Output = Lanes<L>;
            #[inline(always)]
            fn $method(self, rhs: f64) -> Lanes<L> {
                let mut out = [0.0; L];
                for k in 0..L {
                    out[k] = self.0[k] $op rhs;
                }
                Lanes(out)
            }
        }
        impl<const L: usize> std::ops::$trait<Lanes<L>> for f64 {
            type Output = Lanes<L>;
            #[inline(always)]
            fn $method(self, rhs: Lanes<L>) -> Lanes<L> {
                let mut out = [0.0; L];
                for k in 0..L {
                    out[k] = self $op rhs.0[k];
                }
                Lanes(out)
            }
        }
    };
}

lane_operator!(Add, add, +);
lane_operator!(Sub, sub, -);
lane_operator!(Mul, mul, *);
lane_operator!(Div, div, /);

impl<const L: usize> std::ops::Neg for Lanes<L> {
    type Output = Lanes<L>;
    #[inline(always)]
    fn neg(self) -> Lanes<L> {
        let mut out = [0.0; L];
        for k in 0..L {
            out[k] = -self.0[k];
        }
        Lanes(out)
    }
}

/// `robot_model::Terms` with a lane value `V` per element (the same field names, so the
/// bindings read both the same way).
pub struct TermsOf<V> {
    pub position: [V; 3],
    pub rotation: [[V; 3]; 3],
    pub jacobian: [[V; 6]; DOF],
    pub jacobian_dot_qdot: [V; 6],
    pub mass_matrix: [[V; DOF]; DOF],
    pub coriolis: [V; DOF],
    pub gravity: [V; DOF],
}

/// The terms of L states, one per lane, as arrays of numbers.
pub type LaneTerms<const L: usize> = TermsOf<Lanes<L>>;

impl<V: Copy> TermsOf<V> {
    /// Every element `value`.
    #[inline(always)]
    fn filled(value: V) -> Self {
        TermsOf {
            position: [value; 3],
            rotation: [[value; 3]; 3],
            jacobian: [[value; 6]; DOF],
            jacobian_dot_qdot: [value; 6],
            mass_matrix: [[value; DOF]; DOF],
            coriolis: [value; DOF],
            gravity: [value; DOF],
        }
    }
}

/// Copies lane `k` of a column-major `rows` × `cols` matrix (`cols` = 1: a vector) to
/// `out`, row-major.
#[inline]
pub fn store_lane<const L: usize>(
    source: &[Lanes<L>],
    k: usize,
    rows: usize,
    cols: usize,
    out: &mut [f64],
) {
    let out = &mut out[..rows * cols];
    let source = &source[..rows * cols];
    for row in 0..rows {
        for col in 0..cols {
            out[row * cols + col] = source[col * rows + row].0[k];
        }
    }
}

/// `terms` of L states, lane k from `q[k]`, `dq[k]`.
#[inline(always)]
fn terms_lanes<const L: usize>(q: &[[f64; DOF]; L], dq: &[[f64; DOF]; L]) -> LaneTerms<L> {
    let q: [Lanes<L>; DOF] = std::array::from_fn(|i| Lanes(std::array::from_fn(|k| q[k][i])));
    let dq: [Lanes<L>; DOF] = std::array::from_fn(|i| Lanes(std::array::from_fn(|k| dq[k][i])));
    let mut lanes = LaneTerms::filled(Lanes::from(0.0));
    terms_body(&q, &dq, &mut lanes);
    lanes
}

/// [`terms_lanes`] of LANES states in AVX registers: the body over [`avx4::Avx4`], one
/// instruction per operation for all four lanes (left to the compiler, the element-wise
/// [`Lanes`] operators were vectorised for part of the body only).
///
/// # Safety
/// The CPU must support AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn terms_lanes_avx2(
    q: &[[f64; DOF]; LANES],
    dq: &[[f64; DOF]; LANES],
) -> LaneTerms<LANES> {
    use avx4::Avx4;
    // SAFETY (each `Avx4::new` and `Avx4::splat`): this function runs only on CPUs with
    // AVX2 (its own contract), and every `Avx4` built here stays in this function.
    let q: [Avx4; DOF] = std::array::from_fn(|i| unsafe { Avx4::new(std::array::from_fn(|k| q[k][i])) });
    let dq: [Avx4; DOF] =
        std::array::from_fn(|i| unsafe { Avx4::new(std::array::from_fn(|k| dq[k][i])) });
    let mut registers = TermsOf::filled(unsafe { Avx4::splat(0.0) });
    terms_body(&q, &dq, &mut registers);
    let mut lanes = LaneTerms::filled(Lanes([0.0; LANES]));
    fn copy(source: &[Avx4], target: &mut [Lanes<LANES>]) {
        for (target, source) in target.iter_mut().zip(source) {
            target.0 = source.to_array();
        }
    }
    copy(&registers.position, &mut lanes.position);
    copy(registers.rotation.as_flattened(), lanes.rotation.as_flattened_mut());
    copy(registers.jacobian.as_flattened(), lanes.jacobian.as_flattened_mut());
    copy(&registers.jacobian_dot_qdot, &mut lanes.jacobian_dot_qdot);
    copy(registers.mass_matrix.as_flattened(), lanes.mass_matrix.as_flattened_mut());
    copy(&registers.coriolis, &mut lanes.coriolis);
    copy(&registers.gravity, &mut lanes.gravity);
    lanes
}

/// Four lanes in one AVX register, for [`terms_lanes_avx2`].
#[cfg(target_arch = "x86_64")]
mod avx4 {
    use super::{Lane, COS_POLY, FOUR_OVER_PI, PI_4_A, PI_4_B, PI_4_C, SIN_COS_LIMIT, SIN_POLY};
    use core::arch::x86_64::*;

    /// Four `f64` lanes in a `ymm` register; every operator is the AVX instruction of the
    /// scalar IEEE operation (no FMA), so each lane rounds as [`super::Lanes`] does.
    ///
    /// Invariant: an `Avx4` exists only while the CPU supports AVX2. Only the `unsafe`
    /// constructors below make one (called from `terms_lanes_avx2`, which runs after the
    /// run-time check); the operators derive new values from existing ones.
    #[derive(Clone, Copy)]
    pub struct Avx4(__m256d);

    impl Avx4 {
        /// The four lanes of `values`.
        ///
        /// # Safety
        /// The CPU must support AVX2.
        #[inline(always)]
        pub unsafe fn new(values: [f64; 4]) -> Self {
            // SAFETY: AVX is available (the caller's contract); `values` is 4 readable f64.
            Avx4(unsafe { _mm256_loadu_pd(values.as_ptr()) })
        }

        /// `value` in every lane.
        ///
        /// # Safety
        /// The CPU must support AVX2.
        #[inline(always)]
        pub unsafe fn splat(value: f64) -> Self {
            // SAFETY: AVX is available (the caller's contract).
            Avx4(unsafe { _mm256_set1_pd(value) })
        }

        /// The four lanes as numbers.
        #[inline(always)]
        pub fn to_array(self) -> [f64; 4] {
            let mut values = [0.0; 4];
            // SAFETY: an `Avx4` exists, so AVX is available (the type's invariant);
            // `values` has room for 4 f64.
            unsafe { _mm256_storeu_pd(values.as_mut_ptr(), self.0) };
            values
        }

        /// A register of `value` beside this one (AVX is available: `self` exists).
        #[inline(always)]
        fn broadcast(self, value: f64) -> __m256d {
            // SAFETY: an `Avx4` exists, so AVX is available (the type's invariant).
            unsafe { _mm256_set1_pd(value) }
        }
    }

    impl From<f64> for Avx4 {
        /// `value` in every lane. Only the body of `terms` calls this, on constants, and
        /// only within `terms_lanes_avx2` (see the type's invariant).
        #[inline(always)]
        fn from(value: f64) -> Self {
            // SAFETY: `From` is used by `terms_body` only, which `terms_lanes_avx2`
            // instantiates with `Avx4` after the AVX2 check.
            unsafe { Avx4::splat(value) }
        }
    }

    macro_rules! avx4_operator {
        ($trait:ident, $method:ident, $intrinsic:ident) => {
            impl std::ops::$trait for Avx4 {
                type Output = Avx4;
                #[inline(always)]
                fn $method(self, rhs: Avx4) -> Avx4 {
                    // SAFETY: an `Avx4` exists, so AVX is available (the type's invariant).
                    Avx4(unsafe { $intrinsic(self.0, rhs.0) })
                }
            }
            impl std::ops::$trait<f64> for Avx4 {
                type Output = Avx4;
                #[inline(always)]
                fn $method(self, rhs: f64) -> Avx4 {
                    let rhs = self.broadcast(rhs);
                    // SAFETY: an `Avx4` exists, so AVX is available (the type's invariant).
                    Avx4(unsafe { $intrinsic(self.0, rhs) })
                }
            }
            impl std::ops::$trait<Avx4> for f64 {
                type Output = Avx4;
                #[inline(always)]
                fn $method(self, rhs: Avx4) -> Avx4 {
                    let value = rhs.broadcast(self);
                    // SAFETY: an `Avx4` exists, so AVX is available (the type's invariant).
                    Avx4(unsafe { $intrinsic(value, rhs.0) })
                }
            }
        };
    }

    avx4_operator!(Add, add, _mm256_add_pd);
    avx4_operator!(Sub, sub, _mm256_sub_pd);
    avx4_operator!(Mul, mul, _mm256_mul_pd);
    avx4_operator!(Div, div, _mm256_div_pd);

    impl std::ops::Neg for Avx4 {
        type Output = Avx4;
        #[inline(always)]
        fn neg(self) -> Avx4 {
            // −x flips the sign bit, as the scalar negation does.
            let sign = self.broadcast(-0.0);
            // SAFETY: an `Avx4` exists, so AVX is available (the type's invariant).
            Avx4(unsafe { _mm256_xor_pd(self.0, sign) })
        }
    }

    impl Lane for Avx4 {
        /// [`super::Lanes::sin_cos`] four lanes at a time: the same IEEE operations, its
        /// branches as blends and its multiplications by ±1 as sign-bit flips (exact
        /// alike), so each lane's bits equal the scalar lane's.
        #[inline(always)]
        fn sin_cos(self) -> (Self, Self) {
            // SAFETY: an `Avx4` exists, so AVX2 is available (the type's invariant).
            unsafe {
                let b = |value: f64| _mm256_set1_pd(value);
                let x = self.0;
                let sign = b(-0.0);
                let magnitude = _mm256_andnot_pd(sign, x);
                let a = _mm256_min_pd(magnitude, b(SIN_COS_LIMIT));
                let m = floor_non_negative(_mm256_mul_pd(
                    _mm256_add_pd(_mm256_mul_pd(a, b(FOUR_OVER_PI)), b(1.0)),
                    b(0.5),
                ));
                let quadrant = _mm256_sub_pd(
                    m,
                    _mm256_mul_pd(b(4.0), floor_non_negative(_mm256_mul_pd(m, b(0.25)))),
                );
                let y = _mm256_mul_pd(b(2.0), m);
                let z = _mm256_sub_pd(
                    _mm256_sub_pd(
                        _mm256_sub_pd(a, _mm256_mul_pd(y, b(PI_4_A))),
                        _mm256_mul_pd(y, b(PI_4_B)),
                    ),
                    _mm256_mul_pd(y, b(PI_4_C)),
                );
                let zz = _mm256_mul_pd(z, z);
                let sin_z = _mm256_add_pd(z, _mm256_mul_pd(_mm256_mul_pd(z, zz), horner(zz, &SIN_POLY)));
                let cos_z = _mm256_add_pd(
                    _mm256_sub_pd(b(1.0), _mm256_mul_pd(b(0.5), zz)),
                    _mm256_mul_pd(_mm256_mul_pd(zz, zz), horner(zz, &COS_POLY)),
                );
                let quadrant_1 = _mm256_cmp_pd::<_CMP_EQ_OQ>(quadrant, b(1.0));
                let quadrant_2 = _mm256_cmp_pd::<_CMP_EQ_OQ>(quadrant, b(2.0));
                let quadrant_3 = _mm256_cmp_pd::<_CMP_EQ_OQ>(quadrant, b(3.0));
                let odd = _mm256_or_pd(quadrant_1, quadrant_3);
                let s = _mm256_blendv_pd(sin_z, cos_z, odd);
                let c = _mm256_blendv_pd(cos_z, sin_z, odd);
                // sin: negative when (quadrant ≥ 2) differs from x's sign bit.
                let upper_half = _mm256_cmp_pd::<_CMP_GE_OQ>(quadrant, b(2.0));
                let sin_flip = _mm256_xor_pd(_mm256_and_pd(x, sign), _mm256_and_pd(upper_half, sign));
                let cos_flip = _mm256_and_pd(_mm256_or_pd(quadrant_1, quadrant_2), sign);
                let mut sin = Avx4(_mm256_xor_pd(s, sin_flip));
                let mut cos = Avx4(_mm256_xor_pd(c, cos_flip));
                let large = _mm256_cmp_pd::<_CMP_GT_OQ>(magnitude, b(SIN_COS_LIMIT));
                if _mm256_movemask_pd(large) != 0 {
                    let arguments = self.to_array();
                    let (mut sines, mut cosines) = (sin.to_array(), cos.to_array());
                    for k in 0..4 {
                        if arguments[k].abs() > SIN_COS_LIMIT {
                            (sines[k], cosines[k]) = arguments[k].sin_cos();
                        }
                    }
                    (sin, cos) = (Avx4::new(sines), Avx4::new(cosines));
                }
                (sin, cos)
            }
        }
    }

    /// [`super::floor_non_negative`] of every lane (the comparison as a blend).
    ///
    /// # Safety
    /// The CPU must support AVX.
    #[inline(always)]
    unsafe fn floor_non_negative(v: __m256d) -> __m256d {
        // SAFETY: AVX is available (the caller's contract).
        unsafe {
            let two_52 = _mm256_set1_pd(4_503_599_627_370_496.0);
            let nearest = _mm256_sub_pd(_mm256_add_pd(v, two_52), two_52);
            let above = _mm256_cmp_pd::<_CMP_GT_OQ>(nearest, v);
            _mm256_blendv_pd(nearest, _mm256_sub_pd(nearest, _mm256_set1_pd(1.0)), above)
        }
    }

    /// [`super::horner`] of every lane.
    ///
    /// # Safety
    /// The CPU must support AVX.
    #[inline(always)]
    unsafe fn horner(z: __m256d, coefficients: &[f64; 6]) -> __m256d {
        // SAFETY: AVX is available (the caller's contract).
        unsafe {
            let mut value = _mm256_set1_pd(coefficients[0]);
            for c in &coefficients[1..] {
                value = _mm256_add_pd(_mm256_mul_pd(value, z), _mm256_set1_pd(*c));
            }
            value
        }
    }
}

/// The terms of `q[k]`, `dq[k]` in lane k, with AVX2 if the CPU has it: the operations
/// of `model::terms` (sin/cos by the lane polynomial); each lane depends on its state only.
pub fn terms(q: &[[f64; DOF]; LANES], dq: &[[f64; DOF]; LANES]) -> LaneTerms<LANES> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2 (checked just above).
        return unsafe { terms_lanes_avx2(q, dq) };
    }
    terms_lanes(q, dq)
}

/// The terms of one state: the same operations as every lane of [`terms`], so the
/// result equals any lane of a [`terms`] call on that state bit for bit; with AVX2 if
/// the CPU has it (scalar IEEE operations round the same in any encoding, and the wider
/// registers and VEX forms make the call about a fifth faster).
pub fn terms_one(q: &[f64; DOF], dq: &[f64; DOF]) -> robot_model::Terms<DOF> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2 (checked just above).
        return unsafe { terms_one_avx2(q, dq) };
    }
    terms_one_lane(q, dq)
}

/// [`terms_one_lane`] compiled with AVX2.
///
/// # Safety
/// The CPU must support AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn terms_one_avx2(q: &[f64; DOF], dq: &[f64; DOF]) -> robot_model::Terms<DOF> {
    terms_one_lane(q, dq)
}

/// The terms of one state in a single lane.
#[inline(always)]
fn terms_one_lane(q: &[f64; DOF], dq: &[f64; DOF]) -> robot_model::Terms<DOF> {
    let lanes = terms_lanes::<1>(&[*q], &[*dq]);
    let mut value = robot_model::Terms::<DOF>::default();
    let lane = |x: &Lanes<1>| x.0[0];
    value.position = lanes.position.map(|x| lane(&x));
    value.rotation = lanes.rotation.map(|c| c.map(|x| lane(&x)));
    value.jacobian = lanes.jacobian.map(|c| c.map(|x| lane(&x)));
    value.jacobian_dot_qdot = lanes.jacobian_dot_qdot.map(|x| lane(&x));
    value.mass_matrix = lanes.mass_matrix.map(|c| c.map(|x| lane(&x)));
    value.coriolis = lanes.coriolis.map(|x| lane(&x));
    value.gravity = lanes.gravity.map(|x| lane(&x));
    value
}
"#;

/// The text of `src/lanes.rs` for the emitted module `code`, or `None` if its `terms`
/// function has a statement the rewrite does not support.
pub(super) fn lanes_rs(code: &str, version: &str) -> Option<String> {
    let body = lanes_body(code, TERMS_HEADER)?;
    Some(format!(
        "//! `terms` over {LANES} states at once, one per lane (generated by codegen {version}:\n\
         //! do not edit, regenerate instead): the operations of `model::terms` in the same\n\
         //! order, lane by lane, with sin/cos by a polynomial; each lane depends on its state only.\n\n\
         {prelude}\n\
         /// The body of `model::terms` over a lane type ([`Lanes`] or [`avx4::Avx4`]).\n\
         #[inline(always)]\n\
         fn terms_body<V: Lane>(q: &[V; DOF], dq: &[V; DOF], out: &mut TermsOf<V>)\n\
         where\n    \
             f64: std::ops::Add<V, Output = V>\n        \
                 + std::ops::Sub<V, Output = V>\n        \
                 + std::ops::Mul<V, Output = V>\n        \
                 + std::ops::Div<V, Output = V>,\n\
         {{\n\
         {body}}}\n",
        prelude = LANES_PRELUDE.replace("__LANES__", &LANES.to_string()),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn supported_statements_are_rewritten() {
        assert_eq!(
            rewrite_statement("let (x0, x1) = q[0].sin_cos();").as_deref(),
            Some("let (x0, x1) = q[0].sin_cos();")
        );
        assert_eq!(
            rewrite_statement("let (x0, x1) = robot_model::sin_cos(q[3]);").as_deref(),
            Some("let (x0, x1) = q[3].sin_cos();")
        );
        assert_eq!(
            rewrite_statement("out.jacobian[1][2] = -(x0 * x68 + 1.5e-3 * x67);").as_deref(),
            Some("out.jacobian[1][2] = -(x0 * x68 + 1.5e-3 * x67);")
        );
        assert_eq!(
            rewrite_statement("out.position[0] = 0.0;").as_deref(),
            Some("out.position[0] = V::from(0.0);")
        );
        assert_eq!(
            rewrite_statement("out.mass_matrix[0][0] = 0.0373 + x264;").as_deref(),
            Some("out.mass_matrix[0][0] = 0.0373 + x264;")
        );
        assert_eq!(
            rewrite_statement("out.gravity[2] = -(dq[1] * 2.5e-3);").as_deref(),
            Some("out.gravity[2] = -(dq[1] * 2.5e-3);")
        );
    }

    #[test]
    fn unsupported_statements_are_refused() {
        for text in [
            "let x3 = x2.sqrt();",
            "let x3 = scratch[4];",
            "part_1(q, dq, &mut scratch);",
            "let x3 = f64::NAN;",
            "out.terms = x2;",
            "let x3 = x2.mul_add(x1, x0);",
        ] {
            assert!(rewrite_statement(text).is_none(), "{text}");
        }
    }

    #[test]
    fn multi_line_statements_and_comments_pass() {
        let code = format!(
            "{TERMS_HEADER}\n    // Body 1.\n    let (x0, x1) = q[0].sin_cos();\n    let x2 = x0\n        * x1;\n    out.gravity[0] = x2\n        - 1.0;\n}}\n"
        );
        let body = lanes_body(&code, TERMS_HEADER).expect("supported");
        assert!(body.contains("    // Body 1.\n"), "{body}");
        assert!(body.contains("let x2 = x0 * x1;"), "{body}");
        assert!(body.contains("out.gravity[0] = x2 - 1.0;"), "{body}");
        let split = format!("{TERMS_HEADER}\n    terms_part_0(q, dq, &mut scratch);\n}}\n");
        assert!(lanes_body(&split, TERMS_HEADER).is_none());
    }

    #[test]
    fn the_arm7_terms_are_rewritten_over_lanes() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/arm7.urdf");
        let text = std::fs::read_to_string(path).expect("models/arm7.urdf is readable");
        let generated = crate::generate::generate_module(&text, &crate::Options::default())
            .expect("arm7 generates");
        let lanes = lanes_rs(&generated.code, "test").expect("every statement is supported");
        let lets = generated
            .code
            .lines()
            .skip_while(|line| *line != TERMS_HEADER)
            .take_while(|line| *line != "}")
            .filter(|line| line.trim_start().starts_with("let "))
            .filter(|line| !line.contains("robot_model::sin_cos_n("))
            .count();
        assert!(lets > 100, "{lets}");
        // The joints' sines and cosines come in sin_cos_n groups in the module and one
        // `Lanes::sin_cos` per joint in the kernel.
        assert!(generated
            .code
            .contains("robot_model::sin_cos_n([q[0], q[1],"));
        let body = lanes
            .split("fn terms_body")
            .nth(1)
            .expect("the body is there");
        assert_eq!(body.matches("\n    let ").count(), lets);
        assert!(lanes.contains("out.mass_matrix[6][6] = "));
        for joint in 0..7 {
            assert!(
                body.contains(&format!(" = q[{joint}].sin_cos();")),
                "joint {joint}"
            );
        }
    }
}
