//! The whole pipeline: URDF text + options → generated Rust module.

use thiserror::Error;

/// Options of one code generation run.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// Base link (default: the URDF root link).
    pub base: Option<String>,
    /// Tip link (default: the single leaf below the base, when unambiguous).
    pub tip: Option<String>,
    /// Tool frame offset on the tip: translation [m].
    pub tool_xyz: [f64; 3],
    /// Tool frame offset on the tip: roll, pitch, yaw [rad].
    pub tool_rpy: [f64; 3],
    /// Gravity vector in the base frame [m/s²].
    pub gravity: [f64; 3],
    /// URDF constants within this distance of 0, ±1 or exact angles are snapped (0 disables).
    pub snap_tolerance: f64,
    /// Module name (default: derived from the robot name).
    pub name: Option<String>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            base: None,
            tip: None,
            tool_xyz: [0.0; 3],
            tool_rpy: [0.0; 3],
            gravity: [0.0, 0.0, -9.81],
            snap_tolerance: 1e-9,
            name: None,
        }
    }
}

/// A generated module and what was learnt generating it.
#[derive(Clone, Debug)]
pub struct Generated {
    /// The module's Rust source.
    pub code: String,
    /// The module name (a Rust identifier).
    pub module_name: String,
    /// Degrees of freedom.
    pub dof: usize,
    /// SHA-256 of the URDF text, hex.
    pub urdf_sha256: String,
    /// Human-readable report: chain, lumping, snapping, operation counts.
    pub report: String,
}

/// Why generation failed.
#[derive(Debug, Error)]
pub enum GenerateError {
    /// Not implemented yet (placeholder during bring-up).
    #[error("code generation is not available yet")]
    Unavailable,
}

/// Generates the Rust module for `urdf_text` with `options`.
pub fn generate_module(urdf_text: &str, options: &Options) -> Result<Generated, GenerateError> {
    let _ = (urdf_text, options);
    Err(GenerateError::Unavailable)
}
