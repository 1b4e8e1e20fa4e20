//! `build-fmus`: generates, builds (release) and packages the FMUs of one URDF.
//!
//! For each FMU crate `fmu/<kind>` (package `fmu-<kind>`, library `fmu_<kind>`, binary
//! `<kind>-model-description`): `cargo build --release` with FMU_URDF/FMU_BASE/FMU_TIP/
//! FMU_TOOL_XYZ/FMU_TOOL_RPY/FMU_NAME set and a per-robot target dir (target/fmu-<name>),
//! then the XML and documentation from that binary, then a reproducible zip
//! `<out>/<modelIdentifier>.fmu`.
//!
//! By default the FMU binaries are linked against glibc 2.17 (the manylinux2014 floor,
//! so they load on RHEL/CentOS 7, Ubuntu 14.04 and every later Linux) with
//! `cargo zigbuild --target <arch>-unknown-linux-gnu.2.17`: cargo-zigbuild and its zig
//! toolchain come from PyPI (`cargo-zigbuild`, `ziglang`), which `tests/setup_venv.sh`
//! installs into `.venv`. `--glibc X.Y` picks another floor, `--native` links against
//! the build machine's glibc with plain `cargo build`.
//!
//! The code is compiled for the portable x86-64 baseline by default. `--target-cpu
//! x86-64-v3` (opt-in) compiles it for AVX2 + FMA CPUs (`-C target-cpu=x86-64-v3`), in its
//! own target directory (target/fmu-<name>-x86-64-v3) and by default into
//! build/fmus/<name>-x86-64-v3; such binaries do not load on older CPUs, and the build
//! machine must have those features itself (the description binary runs here).

use clap::Parser;
use fmu_packaging::fmu_archive::{write_fmu_archive, ArchiveError};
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
    /// Build only these FMU kinds (repeatable; default: controller and plant, and the
    /// multi-task controller `hierarchy` when --tasks is given).
    #[arg(long = "only", value_parser = ["controller", "plant", "hierarchy"])]
    only: Vec<String>,
    /// Task file (JSON) of the multi-task controller FMU `NAME_hierarchy` (crate
    /// fmu/hierarchy): its levels, tasks, frames and gains (docs/fmu.md).
    #[arg(long)]
    tasks: Option<PathBuf>,
    /// Oldest glibc the FMU binaries must load on (linked with cargo-zigbuild).
    #[arg(long, default_value = "2.17", value_parser = parse_glibc, conflicts_with = "native")]
    glibc: String,
    /// Link against this machine's glibc with plain `cargo build` (no cargo-zigbuild).
    #[arg(long)]
    native: bool,
    /// Compile for this CPU level instead of the portable x86-64 baseline (opt-in):
    /// x86-64-v2, x86-64-v3 (AVX2, FMA) or x86-64-v4 (AVX-512).
    #[arg(long, value_parser = parse_target_cpu)]
    target_cpu: Option<String>,
}

/// The CPU levels `--target-cpu` accepts, with the features the build machine needs to
/// run the binaries it builds (the description binary runs during packaging).
const TARGET_CPUS: [(&str, &[&str]); 3] = [
    ("x86-64-v2", &["sse4.2", "popcnt"]),
    ("x86-64-v3", &["avx2", "fma", "bmi2"]),
    ("x86-64-v4", &["avx512f", "avx512bw", "avx512vl"]),
];

/// One of [`TARGET_CPUS`] (an x86-64 microarchitecture level).
fn parse_target_cpu(text: &str) -> Result<String, String> {
    if TARGET_CPUS.iter().any(|(name, _)| *name == text) {
        Ok(text.to_owned())
    } else {
        let names: Vec<&str> = TARGET_CPUS.iter().map(|(name, _)| *name).collect();
        Err(format!("`{text}`: expected one of {}", names.join(", ")))
    }
}

/// `-C target-cpu=CPU` appended to the caller's RUSTFLAGS (cargo-zigbuild and cargo pass
/// RUSTFLAGS to the target's crates; with `--target` build scripts keep the host's flags).
fn rustflags_with_target_cpu(existing: Option<&str>, cpu: &str) -> String {
    let flag = format!("-C target-cpu={cpu}");
    match existing.map(str::trim) {
        Some(flags) if !flags.is_empty() => format!("{flags} {flag}"),
        _ => flag,
    }
}

/// The features of `cpu` this machine lacks (none: it can run what it builds).
fn missing_host_features(cpu: &str) -> Vec<&'static str> {
    let Some((_, features)) = TARGET_CPUS.iter().find(|(name, _)| *name == cpu) else {
        return Vec::new();
    };
    let cpuinfo = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let flags: Vec<&str> = cpuinfo
        .lines()
        .find(|line| line.starts_with("flags"))
        .and_then(|line| line.split_once(':'))
        .map(|(_, flags)| flags.split_whitespace().collect())
        .unwrap_or_default();
    features
        .iter()
        .copied()
        .filter(|feature| !flags.contains(&feature.replace('.', "_").as_str()))
        .collect()
}

/// `X.Y` with numeric X and Y (a glibc version as cargo-zigbuild's target suffix).
fn parse_glibc(text: &str) -> Result<String, String> {
    let mut parts = text.split('.');
    match (parts.next(), parts.next(), parts.next()) {
        (Some(major), Some(minor), None)
            if [major, minor]
                .iter()
                .all(|p| !p.is_empty() && p.chars().all(|c| c.is_ascii_digit())) =>
        {
            Ok(text.to_owned())
        }
        _ => Err(format!(
            "`{text}`: expected a glibc version MAJOR.MINOR, e.g. 2.17"
        )),
    }
}

/// How the FMU crates are compiled and linked.
#[derive(Debug)]
enum Toolchain {
    /// `cargo build`: binaries need the build machine's glibc.
    Native,
    /// `cargo zigbuild --target TRIPLE.GLIBC`, with `path` (a PATH value) leading to
    /// `cargo-zigbuild` and the Python that has `ziglang`.
    Zig {
        triple: String,
        glibc: String,
        path: std::ffi::OsString,
    },
}

impl Toolchain {
    /// The zig toolchain for `glibc` (cargo-zigbuild on PATH, else in `<root>/.venv/bin`,
    /// which is then put first on PATH so that its `python3 -m ziglang` is found).
    fn zig(glibc: &str, root: &Path) -> Result<Toolchain, PackagerError> {
        let path = std::env::var_os("PATH").unwrap_or_default();
        let on_path = |paths: &std::ffi::OsStr| {
            std::env::split_paths(paths).any(|dir| dir.join("cargo-zigbuild").is_file())
        };
        let venv_bin = root.join(".venv").join("bin");
        let path = if venv_bin.join("cargo-zigbuild").is_file() {
            let dirs = std::iter::once(venv_bin).chain(std::env::split_paths(&path));
            std::env::join_paths(dirs).map_err(|e| PackagerError::Toolchain(e.to_string()))?
        } else if on_path(&path) {
            path
        } else {
            return Err(PackagerError::Toolchain(
                "cargo-zigbuild not found on PATH nor in .venv/bin: run `bash tests/setup_venv.sh` \
                 (or `pip install cargo-zigbuild ziglang`), or pass --native to link against \
                 this machine's glibc"
                    .to_owned(),
            ));
        };
        Ok(Toolchain::Zig {
            triple: format!("{}-unknown-linux-gnu", std::env::consts::ARCH),
            glibc: glibc.to_owned(),
            path,
        })
    }

    /// The directory cargo writes release artifacts to, under `target_dir`.
    fn release_dir(&self, target_dir: &Path) -> PathBuf {
        match self {
            Toolchain::Native => target_dir.join("release"),
            Toolchain::Zig { triple, .. } => target_dir.join(triple).join("release"),
        }
    }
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
    #[error("{0}")]
    Toolchain(String),
}

/// The FMU kinds, in packaging order (`hierarchy` only with a task file).
const FMU_KINDS: [&str; 3] = ["controller", "plant", "hierarchy"];

/// The workspace root: this crate lives in `fmu/packaging`.
fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .nth(2)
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
    toolchain: &Toolchain,
    out: &Path,
) -> Result<PathBuf, PackagerError> {
    let root = workspace_root();
    let description_bin = format!("{kind}-model-description");
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned());
    let mut build = Command::new(&cargo);
    build.current_dir(&root);
    if let Some(cpu) = &args.target_cpu {
        let existing = std::env::var("RUSTFLAGS").ok();
        build.env(
            "RUSTFLAGS",
            rustflags_with_target_cpu(existing.as_deref(), cpu),
        );
    }
    match toolchain {
        Toolchain::Native => {
            build.arg("build");
        }
        Toolchain::Zig {
            triple,
            glibc,
            path,
        } => {
            build
                .args(["zigbuild", "--target", &format!("{triple}.{glibc}")])
                .env("PATH", path);
        }
    }
    build.args([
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
    match &args.tasks {
        Some(tasks) => build.env("FMU_TASKS", absolute(tasks)?),
        None => build.env_remove("FMU_TASKS"),
    };
    eprintln!(
        "build-fmus: building fmu-{kind} for {} in {}",
        urdf.display(),
        target_dir.display()
    );
    build.stderr(std::process::Stdio::inherit());
    run(&mut build)?;
    let release = toolchain.release_dir(target_dir);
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

/// `path` made absolute against the current directory and checked to exist.
fn absolute(path: &Path) -> Result<PathBuf, PackagerError> {
    let joined = if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir()
            .map_err(|e| PackagerError::Io(".".into(), e))?
            .join(path)
    };
    joined
        .canonicalize()
        .map_err(|e| PackagerError::Io(joined.clone(), e))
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
    if let Some(cpu) = &args.target_cpu {
        let missing = missing_host_features(cpu);
        if !missing.is_empty() {
            return Err(PackagerError::Toolchain(format!(
                "--target-cpu {cpu}: this machine lacks {} and could not run the \
                 description binary it builds",
                missing.join(", ")
            )));
        }
    }
    // A CPU level gets its own target and output directories: the portable build's
    // artifacts are neither overwritten nor rebuilt by switching back and forth.
    let variant = match &args.target_cpu {
        Some(cpu) => format!("{name}-{cpu}"),
        None => name.clone(),
    };
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| root.join("build/fmus").join(&variant));
    std::fs::create_dir_all(&out).map_err(|e| PackagerError::Io(out.clone(), e))?;
    let target_dir = root.join("target").join(format!("fmu-{variant}"));
    let toolchain = if args.native {
        Toolchain::Native
    } else {
        Toolchain::zig(&args.glibc, &root)?
    };
    if args.only.iter().any(|o| o == "hierarchy") && args.tasks.is_none() {
        return Err(PackagerError::Toolchain(
            "--only hierarchy needs --tasks FILE (the multi-task controller's task file)"
                .to_owned(),
        ));
    }
    for kind in FMU_KINDS
        .into_iter()
        .filter(|k| *k != "hierarchy" || args.tasks.is_some())
        .filter(|k| args.only.is_empty() || args.only.iter().any(|o| o == k))
    {
        let path = package(kind, args, &urdf, &name, &target_dir, &toolchain, &out)?;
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn target_cpu_is_one_of_the_x86_64_levels() {
        assert_eq!(parse_target_cpu("x86-64-v3"), Ok("x86-64-v3".to_owned()));
        let error = parse_target_cpu("haswell").expect_err("not a level");
        assert!(error.contains("x86-64-v3"), "{error}");
        assert!(parse_target_cpu("").is_err());
    }

    #[test]
    fn target_cpu_flag_is_appended_to_the_callers_rustflags() {
        assert_eq!(
            rustflags_with_target_cpu(None, "x86-64-v3"),
            "-C target-cpu=x86-64-v3"
        );
        assert_eq!(
            rustflags_with_target_cpu(Some("  "), "x86-64-v3"),
            "-C target-cpu=x86-64-v3"
        );
        assert_eq!(
            rustflags_with_target_cpu(Some("-C debuginfo=1"), "x86-64-v3"),
            "-C debuginfo=1 -C target-cpu=x86-64-v3"
        );
    }

    #[test]
    fn portable_build_is_the_default() {
        let args = Args::parse_from(["build-fmus"]);
        assert_eq!(args.target_cpu, None);
        let args = Args::parse_from(["build-fmus", "--target-cpu", "x86-64-v3"]);
        assert_eq!(args.target_cpu.as_deref(), Some("x86-64-v3"));
        assert!(Args::try_parse_from(["build-fmus", "--target-cpu", "znver4"]).is_err());
    }
}
