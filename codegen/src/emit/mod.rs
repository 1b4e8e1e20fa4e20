//! Rust emitter: symbolic graph + ModelExprs → module text, crate, C ABI (to be written).
