//! Generates the plant's robot model and FMU configuration (see `fmu-build-support`).

fn main() {
    fmu_build_support::run(&fmu_build_support::FmuBuild {
        kind: "plant",
        chain_bodies: true,
        hashed_sources: &["src", "../src", "../../control/src"],
    });
}
