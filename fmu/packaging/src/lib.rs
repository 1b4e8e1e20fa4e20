//! The FMU packaging tools, kept out of the FMI runtime (crate `fmu`) so that no FMU
//! links them: [`fmu_archive`] writes a reproducible `.fmu` zip, [`guid`] the content GUID
//! the FMU crates' build scripts compute, and the `build-fmus` binary builds and packages
//! the controller and plant FMUs of a URDF.

pub mod fmu_archive;
pub mod guid;
