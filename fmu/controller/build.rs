//! Generates the controller's robot model and FMU configuration (see
//! `fmu-build-support`); the control library's sources enter the GUID too.

fn main() {
    fmu_build_support::run(&fmu_build_support::FmuBuild {
        kind: "controller",
        chain_bodies: false,
        hashed_sources: &["src", "../src", "../../control/src"],
    });
}
