//! Which encoding of the control step runs: the AVX2 one where the CPU has it.
//!
//! The generated model code comes in two encodings (docs/codegen.md §4, "Two encodings of
//! every function"); the control steps follow it. [`crate::Controller::step`] and
//! [`crate::MultiTaskController::step`] compile their whole step twice from one
//! `#[inline(always)]` body: for baseline x86-64 (SSE2) and with AVX2 enabled (VEX's
//! three-operand forms need no register copies). Only AVX2 is enabled, not FMA, and Rust
//! never contracts `a * b + c`, so both encodings do the same IEEE operations in the same
//! order and give the same bits (the `encodings` tests of both controllers compare them).

/// True when the running CPU has AVX2 (std caches the CPUID answer: one load and a test).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) fn has_avx2() -> bool {
    std::arch::is_x86_feature_detected!("avx2")
}
