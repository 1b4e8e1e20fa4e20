//! Shared by the interop tests: where the FMUs are, importing them with the `fmi` crate,
//! and value references looked up by name in the model description the crate parsed.
#![allow(dead_code)] // each test binary uses a different part

pub mod co_simulation_master;

use std::error::Error;
use std::path::PathBuf;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::schema::Fmi2ModelDescription;

pub type TestResult<T = ()> = Result<T, Box<dyn Error>>;

/// Robot name of the FMUs under test (model identifiers `<ROBOT>_controller`, `<ROBOT>_plant`).
pub const ROBOT: &str = "arm7";
/// Degrees of freedom of the robot under test.
pub const DOF: usize = 7;

/// The two FMUs built by `tests/fmu_builds.sh`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    Controller,
    Plant,
}

impl Role {
    /// `<ROBOT>_<role>`: the archive stem and the model identifier.
    pub fn model_identifier(self) -> String {
        match self {
            Role::Controller => format!("{ROBOT}_controller"),
            Role::Plant => format!("{ROBOT}_plant"),
        }
    }
}

/// `$FMU_DIR`, else `<repo>/build/fmus/arm7`.
pub fn fmu_dir() -> PathBuf {
    match std::env::var_os("FMU_DIR") {
        Some(dir) => PathBuf::from(dir),
        None => PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../build/fmus")
            .join(ROBOT),
    }
}

/// Path of the FMU archive; a missing FMU is an error telling how to build it.
pub fn fmu_path(role: Role) -> TestResult<PathBuf> {
    let path = fmu_dir().join(format!("{}.fmu", role.model_identifier()));
    if path.is_file() {
        Ok(path)
    } else {
        Err(format!(
            "{} not found: build the FMUs first with `bash tests/fmu_builds.sh {ROBOT}` \
             (or point FMU_DIR at the directory holding them)",
            path.display()
        )
        .into())
    }
}

/// Unzips the FMU and parses its modelDescription.xml, all done by the `fmi` crate.
pub fn import(role: Role) -> TestResult<Fmi2Import> {
    let path = fmu_path(role)?;
    fmi::import::from_path::<Fmi2Import>(&path)
        .map_err(|e| format!("the fmi crate rejected {}: {e}", path.display()).into())
}

/// Value reference of the variable called `name`.
pub fn value_reference(description: &Fmi2ModelDescription, name: &str) -> TestResult<u32> {
    Ok(description.model_variable_by_name(name)?.value_reference)
}

/// Value references of `name[1]`, …, `name[len]` (structured naming, 1-based).
pub fn array_value_references(
    description: &Fmi2ModelDescription,
    name: &str,
    len: usize,
) -> TestResult<Vec<u32>> {
    (1..=len)
        .map(|i| value_reference(description, &format!("{name}[{i}]")))
        .collect()
}
