//! Shared by the tests that load the example FMU.

use std::path::PathBuf;

/// The GUID of `examples/first_order_lag.rs` (its `GUID`).
pub const EXAMPLE_GUID: &str = "{5f1c0a3e-9b7d-4e21-8c64-f1a2b3c4d5e6}";

/// Cargo builds examples for `cargo test -p fmu` but not for `--test NAME` alone: refuse to
/// test a binary older than the example's source.
pub fn assert_example_is_fresh(binary: &std::path::Path) {
    let source = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples/first_order_lag.rs");
    let modified = |p: &std::path::Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    if let (Some(built), Some(edited)) = (modified(binary), modified(&source)) {
        assert!(built >= edited, "{} is older than its source: run `cargo test -p fmu` (which builds examples) or `cargo build -p fmu --example first_order_lag`", binary.display());
    }
}
