//! `build-fmus`: generates, builds (release) and packages the FMUs of one URDF.
//!
//! For each FMU crate `fmu/<kind>` (package `fmu-<kind>`, library `fmu_<kind>`, binary
//! `<kind>-model-description`): `cargo build --release` with FMU_URDF/FMU_BASE/FMU_TIP/
//! FMU_TOOL_XYZ/FMU_TOOL_RPY/FMU_NAME set and a per-robot target dir (target/fmu-<name>),
//! then the XML and documentation from that binary, then a reproducible zip
//! `<out>/<modelIdentifier>.fmu`.

use clap::Parser;
use fmu::fmu_archive::{write_fmu_archive, ArchiveError};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use thiserror::Error;

/// Command-line options.
#[derive(Debug, Parser)]
#[command(about = "Build the controller and plant FMUs of a URDF")]
struct Args {
    /// URDF file.
    #[arg(long, default_value = "models/arm7.urdf")]
    urdf: PathBuf,
    /// Base link.
    #[arg(long)]
    base: Option<String>,
    /// Tip link: model only the serial chain base → tip (default: the whole tree).
    #[arg(long)]
    tip: Option<String>,
    /// Task frame of a whole-tree model (the controller's task; the plant integrates the
    /// whole tree). Not needed with --tip or a single-leaf URDF.
    #[arg(long)]
    frame: Option<String>,
    /// Tool offset translation X,Y,Z [m].
    #[arg(long)]
    tool_xyz: Option<String>,
    /// Tool offset roll,pitch,yaw [rad].
    #[arg(long)]
    tool_rpy: Option<String>,
    /// Robot name (model identifiers NAME_controller, NAME_plant); default: the URDF file stem.
    #[arg(long)]
    name: Option<String>,
    /// Output directory (default build/fmus/NAME).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Build only these FMU kinds (repeatable; default: controller and plant).
    #[arg(long = "only", value_parser = ["controller", "plant"])]
    only: Vec<String>,
}

/// Why packaging failed.
#[derive(Debug, Error)]
enum PackagerError {
    #[error("{0}: {1}")]
    Io(PathBuf, std::io::Error),
    #[error("`{0}` failed with {1}")]
    Command(String, std::process::ExitStatus),
    #[error("`{0}` could not be started: {1}")]
    Spawn(String, std::io::Error),
    #[error("{0}")]
    Archive(#[from] ArchiveError),
    #[error("invalid name {0:?}: use letters, digits and underscores")]
    BadName(String),
}

/// The FMU kinds, in packaging order.
const FMU_KINDS: [&str; 2] = ["controller", "plant"];

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default()
}

fn run(command: &mut Command) -> Result<Vec<u8>, PackagerError> {
    let text = format!("{command:?}");
    let output = command
        .output()
        .map_err(|e| PackagerError::Spawn(text.clone(), e))?;
    if !output.status.success() {
        eprint!("{}", String::from_utf8_lossy(&output.stderr));
        return Err(PackagerError::Command(text, output.status));
    }
    Ok(output.stdout)
}

fn read(path: &Path) -> Result<Vec<u8>, PackagerError> {
    std::fs::read(path).map_err(|e| PackagerError::Io(path.to_path_buf(), e))
}

/// Builds and zips the FMU of `kind`.
fn package(
    kind: &str,
    args: &Args,
    urdf: &Path,
    name: &str,
    target_dir: &Path,
    out: &Path,
) -> Result<PathBuf, PackagerError> {
    let root = workspace_root();
    let description_bin = format!("{kind}-model-description");
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned());
    let mut build = Command::new(&cargo);
    build.current_dir(&root).args([
        "build",
        "--release",
        "-p",
        &format!("fmu-{kind}"),
        "--lib",
        "--bin",
        &description_bin,
    ]);
    build
        .env("CARGO_TARGET_DIR", target_dir)
        .env("FMU_URDF", urdf)
        .env("FMU_NAME", name);
    for (var, value) in [
        ("FMU_BASE", &args.base),
        ("FMU_TIP", &args.tip),
        ("FMU_FRAME", &args.frame),
        ("FMU_TOOL_XYZ", &args.tool_xyz),
        ("FMU_TOOL_RPY", &args.tool_rpy),
    ] {
        match value {
            Some(v) => build.env(var, v),
            None => build.env_remove(var),
        };
    }
    eprintln!(
        "build-fmus: building fmu-{kind} for {} in {}",
        urdf.display(),
        target_dir.display()
    );
    build.stderr(std::process::Stdio::inherit());
    run(&mut build)?;
    let release = target_dir.join("release");
    let describe = |what: &str| run(Command::new(release.join(&description_bin)).arg(what));
    let identifier = String::from_utf8_lossy(&describe("identifier")?)
        .trim()
        .to_owned();
    let entries = vec![
        ("modelDescription.xml".to_owned(), describe("xml")?),
        ("documentation/index.html".to_owned(), describe("html")?),
        (
            format!("binaries/linux64/{identifier}.so"),
            read(&release.join(format!("libfmu_{kind}.so")))?,
        ),
    ];
    let archive = write_fmu_archive(&entries)?;
    let path = out.join(format!("{identifier}.fmu"));
    std::fs::write(&path, archive).map_err(|e| PackagerError::Io(path.clone(), e))?;
    Ok(path)
}

fn main_result(args: &Args) -> Result<(), PackagerError> {
    let root = workspace_root();
    let urdf_arg = if args.urdf.is_absolute() {
        args.urdf.clone()
    } else {
        std::env::current_dir()
            .map_err(|e| PackagerError::Io(".".into(), e))?
            .join(&args.urdf)
    };
    let urdf = urdf_arg
        .canonicalize()
        .map_err(|e| PackagerError::Io(urdf_arg.clone(), e))?;
    let name = match &args.name {
        Some(n) => n.clone(),
        None => urdf
            .file_stem()
            .map(|s| s.to_string_lossy().replace(['-', '.', ' '], "_"))
            .unwrap_or_default(),
    };
    if name.is_empty()
        || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        || name.starts_with(|c: char| c.is_ascii_digit())
    {
        return Err(PackagerError::BadName(name));
    }
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| root.join("build/fmus").join(&name));
    std::fs::create_dir_all(&out).map_err(|e| PackagerError::Io(out.clone(), e))?;
    let target_dir = root.join("target").join(format!("fmu-{name}"));
    for kind in FMU_KINDS
        .into_iter()
        .filter(|k| args.only.is_empty() || args.only.iter().any(|o| o == k))
    {
        let path = package(kind, args, &urdf, &name, &target_dir, &out)?;
        println!("{}", path.display());
    }
    Ok(())
}

fn main() -> ExitCode {
    let args = Args::parse();
    match main_result(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("build-fmus: {e}");
            ExitCode::FAILURE
        }
    }
}
