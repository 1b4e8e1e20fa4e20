//! Tests only: see `tests/`. The `fmi` crate (rust-fmi) imports the FMUs built by
//! `tests/fmu_builds.sh` from `FMU_DIR` (default `<repo>/build/fmus/arm7`).
