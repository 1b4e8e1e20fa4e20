//! `codegen`: generate optimized Rust for a robot from its URDF, or inspect the chain.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{ArgGroup, Args, Parser, Subcommand};
use codegen::{emit, generate, Options};
use urdf_model::{FrameOption, LockedJoint, Transform};

#[derive(Parser)]
#[command(
    name = "codegen",
    version,
    about = "Symbolic robot model derivation and Rust code generation from URDF"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

// Parsed once per run: the size of the largest variant does not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Subcommand)]
enum Command {
    /// Derive the model and write a Rust module (--module), a ready-to-build crate with C ABI,
    /// libraries, C/C++ headers, CMake and pkg-config files (--crate), C99 source (--c), and/or
    /// a Python module project (--python; `pip install DIR`).
    #[command(group(
        ArgGroup::new("output")
            .required(true)
            .multiple(true)
            .args(["module", "crate_dir", "c_dir", "python_dir"])
    ))]
    Generate {
        #[command(flatten)]
        chain: ChainArgs,
        /// Tool frame offset on the tip, translation "x,y,z" [m].
        #[arg(long, value_parser = parse_vec3, default_value = "0,0,0")]
        tool_xyz: [f64; 3],
        /// Tool frame offset on the tip, roll-pitch-yaw "r,p,y" [rad].
        #[arg(long, value_parser = parse_vec3, default_value = "0,0,0")]
        tool_rpy: [f64; 3],
        /// Gravity vector in the base frame "gx,gy,gz" [m/s²].
        #[arg(long, value_parser = parse_vec3, default_value = "0,0,-9.81")]
        gravity: [f64; 3],
        /// Snap URDF constants within this distance of 0, ±1 or exact angles (0 disables).
        #[arg(long, default_value_t = urdf_model::DEFAULT_SNAP_TOLERANCE)]
        snap_tolerance: f64,
        /// Module name (default: from the robot name).
        #[arg(long)]
        name: Option<String>,
        /// Write the module to this file.
        #[arg(long)]
        module: Option<PathBuf>,
        /// Write a crate (module, C ABI, <name>.h, <name>.hpp, CMake and pkg-config files)
        /// into this directory.
        #[arg(long = "crate")]
        crate_dir: Option<PathBuf>,
        /// Write the model as C99 source, <name>.h and <name>.c, into this directory.
        #[arg(long = "c")]
        c_dir: Option<PathBuf>,
        /// Write a PyO3 + maturin project of the Python module `<name>_model` (abi3,
        /// CPython >= 3.9, NumPy arrays) into this directory; `pip install DIR` builds it.
        #[arg(long = "python")]
        python_dir: Option<PathBuf>,
        /// Build the crate (--crate) for this CPU and newer only, e.g. `x86-64-v3` (AVX2,
        /// FMA) or `native`: writes DIR/.cargo/config.toml (default: portable x86-64).
        #[arg(long, requires = "crate_dir")]
        target_cpu: Option<String>,
        /// Print nothing but errors.
        #[arg(long, short)]
        quiet: bool,
    },
    /// Print the URDF tree, the chosen chain, DOF, lumped masses and operation counts.
    Inspect {
        #[command(flatten)]
        chain: ChainArgs,
        /// Only the tree and chain: skip the derivation (and the operation counts).
        #[arg(long)]
        no_counts: bool,
    },
    /// Print the URDF of the deterministic n-DOF spatial test arm.
    ChainUrdf {
        /// Degrees of freedom.
        #[arg(long)]
        dof: usize,
    },
    /// Print the URDF of the deterministic spatial test tree (frames `tip_1` … `tip_B`).
    TreeUrdf {
        /// Joints of the trunk.
        #[arg(long)]
        trunk: usize,
        /// Number of branches on the trunk.
        #[arg(long)]
        branches: usize,
        /// Joints per branch.
        #[arg(long)]
        per_branch: usize,
    },
}

#[derive(Args)]
struct ChainArgs {
    /// The robot's URDF file.
    urdf: PathBuf,
    /// Base link (default: the root link).
    #[arg(long)]
    base: Option<String>,
    /// Tip link: model only the serial chain base → tip (default: the whole tree).
    #[arg(long)]
    tip: Option<String>,
    /// A task frame on link LINK (repeatable; the first is the primary frame), with an
    /// optional tool offset: `LINK`, `LINK@x,y,z` or `LINK@x,y,z,roll,pitch,yaw`.
    #[arg(long = "frame", value_parser = parse_frame)]
    frames: Vec<FrameOption>,
    /// Hold joint NAME at VALUE (default 0) [rad or m]: `NAME` or `NAME=VALUE` (repeatable).
    #[arg(long = "lock", value_parser = parse_lock)]
    locked: Vec<LockedJoint>,
    /// Make every warning (small inertia violations, mimic joints, no robot name) an error.
    #[arg(long)]
    strict: bool,
}

/// `LINK`, `LINK@x,y,z` or `LINK@x,y,z,r,p,y`.
fn parse_frame(text: &str) -> Result<FrameOption, String> {
    let (link, offset) = match text.split_once('@') {
        Some((link, offset)) => (link, Some(offset)),
        None => (text, None),
    };
    if link.is_empty() {
        return Err(format!("`{text}`: empty link name"));
    }
    let tool = match offset {
        None => None,
        Some(offset) => {
            let values: Vec<f64> = offset
                .split(',')
                .map(|part| part.trim().parse::<f64>())
                .collect::<Result<_, _>>()
                .map_err(|e| format!("`{text}`: {e} (expected LINK@x,y,z[,r,p,y])"))?;
            if !values.iter().all(|v| v.is_finite()) {
                return Err(format!("`{text}`: offset values must be finite"));
            }
            match values.as_slice() {
                [x, y, z] => Some(Transform::from_xyz_rpy([*x, *y, *z], [0.0; 3])),
                [x, y, z, r, p, yaw] => Some(Transform::from_xyz_rpy([*x, *y, *z], [*r, *p, *yaw])),
                _ => {
                    return Err(format!(
                        "`{text}`: expected 3 or 6 comma-separated numbers after '@', got {}",
                        values.len()
                    ))
                }
            }
        }
    };
    Ok(FrameOption {
        link: link.to_owned(),
        tool,
    })
}

/// `NAME` or `NAME=VALUE`.
fn parse_lock(text: &str) -> Result<LockedJoint, String> {
    let (name, value) = match text.split_once('=') {
        Some((name, value)) => (
            name,
            value
                .trim()
                .parse::<f64>()
                .map_err(|e| format!("`{text}`: {e} (expected NAME=VALUE)"))?,
        ),
        None => (text, 0.0),
    };
    if name.is_empty() {
        return Err(format!("`{text}`: empty joint name"));
    }
    if !value.is_finite() {
        return Err(format!("`{text}`: the value must be finite"));
    }
    Ok(LockedJoint {
        name: name.to_owned(),
        value,
    })
}

fn parse_vec3(text: &str) -> Result<[f64; 3], String> {
    let values: Vec<f64> = text
        .split(',')
        .map(|part| part.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| format!("`{text}`: {e} (expected \"x,y,z\")"))?;
    match values.as_slice() {
        [x, y, z] if values.iter().all(|v| v.is_finite()) => Ok([*x, *y, *z]),
        [_, _, _] => Err(format!("`{text}`: values must be finite")),
        _ => Err(format!(
            "`{text}`: expected 3 comma-separated numbers, got {}",
            values.len()
        )),
    }
}

fn read_urdf(path: &Path) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
}

fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Command::Generate {
            chain,
            tool_xyz,
            tool_rpy,
            gravity,
            snap_tolerance,
            name,
            module,
            crate_dir,
            c_dir,
            python_dir,
            target_cpu,
            quiet,
        } => {
            let text = read_urdf(&chain.urdf)?;
            let options = Options {
                base: chain.base,
                tip: chain.tip,
                frames: chain.frames,
                locked: chain.locked,
                strict: chain.strict,
                tool_xyz,
                tool_rpy,
                gravity,
                snap_tolerance,
                name,
            };
            let mut progress = |stage: &str| {
                if !quiet {
                    eprintln!("codegen: {stage}");
                }
            };
            let generated = generate::generate_module_with_progress(&text, &options, &mut progress)
                .map_err(|e| format!("{}: {e}", chain.urdf.display()))?;
            if let Some(path) = module {
                std::fs::write(&path, &generated.code)
                    .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
                progress(&format!("wrote {}", path.display()));
            }
            if let Some(dir) = crate_dir {
                emit::emit_crate(&dir, &generated.module, &generated.meta)
                    .map_err(|e| e.to_string())?;
                emit::write_target_cpu_config(&dir, target_cpu.as_deref())
                    .map_err(|e| e.to_string())?;
                progress(&format!("wrote crate {}", dir.display()));
            }
            if let Some(dir) = c_dir {
                let source = emit::emit_c(&generated.graph, &generated.exprs, &generated.meta)
                    .map_err(|e| e.to_string())?;
                emit::write_c_files(&dir, &source).map_err(|e| e.to_string())?;
                progress(&format!(
                    "wrote {} and {} in {}",
                    source.header_name,
                    source.source_name,
                    dir.display()
                ));
            }
            if let Some(dir) = python_dir {
                emit::emit_python_project(&dir, &generated.module, &generated.meta)
                    .map_err(|e| e.to_string())?;
                progress(&format!("wrote Python project {}", dir.display()));
            }
            if !quiet {
                eprint!("{}", generated.report);
            }
            Ok(())
        }
        Command::Inspect { chain, no_counts } => {
            let text = read_urdf(&chain.urdf)?;
            let options = Options {
                base: chain.base,
                tip: chain.tip,
                frames: chain.frames,
                locked: chain.locked,
                strict: chain.strict,
                ..Options::default()
            };
            let (model, chain_report) = generate::inspect_chain(&text, &options)
                .map_err(|e| format!("{}: {e}", chain.urdf.display()))?;
            print!("{}", chain_report.tree);
            for warning in &chain_report.warnings {
                println!("warning: {warning}");
            }
            if !no_counts && !model.frames.is_empty() && model.dof() > 0 {
                let generated = generate::generate_module(&text, &options)
                    .map_err(|e| format!("{}: {e}", chain.urdf.display()))?;
                print!("{}", generated.report);
            }
            Ok(())
        }
        Command::ChainUrdf { dof } => {
            if dof == 0 {
                return Err("--dof must be at least 1".to_owned());
            }
            print!("{}", urdf_model::spatial_chain_urdf(dof));
            Ok(())
        }
        Command::TreeUrdf {
            trunk,
            branches,
            per_branch,
        } => {
            if trunk + branches * per_branch == 0 {
                return Err("the tree needs at least one joint".to_owned());
            }
            print!(
                "{}",
                urdf_model::spatial_tree_urdf(trunk, branches, per_branch)
            );
            Ok(())
        }
    }
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("codegen: error: {message}");
            // 2: the input (URDF or options) was refused; nothing was written.
            ExitCode::from(2)
        }
    }
}
