//! Generates the models of `models/*.urdf` with `codegen` at build time, and — when
//! `EXAMPLE_ROBOT_DATA_DIR` names the robots folder of PyPI `example-robot-data` (the
//! test set-up exports it) — models of real third-party robots too, behind
//! `cfg(example_robot_data)`.

use std::path::{Path, PathBuf};

/// One model to generate: module name, URDF path, base and tip links, task frames (a
/// whole tree when there is no tip).
struct Robot {
    module: &'static str,
    urdf: PathBuf,
    base: Option<&'static str>,
    tip: Option<&'static str>,
    frames: &'static [&'static str],
    /// Movable joints held at 0 (they become fixed joints).
    locked: &'static [&'static str],
}

fn main() {
    println!("cargo::rustc-check-cfg=cfg(example_robot_data)");
    println!("cargo:rerun-if-env-changed=EXAMPLE_ROBOT_DATA_DIR");
    let manifest = PathBuf::from(env("CARGO_MANIFEST_DIR"));
    let models = manifest.join("../../models");
    let out = PathBuf::from(env("OUT_DIR"));
    let own = [
        ("two_link", "two_link.urdf"),
        ("planar_4dof", "planar_4dof.urdf"),
        ("arm7", "arm7.urdf"),
    ];
    // A deterministic spatial tree (trunk of 2, three branches of 4, a prismatic joint
    // and oblique axes), with its three leaf frames: the tree identity tests' model.
    let tree_urdf = out.join("spatial_tree.urdf");
    std::fs::write(&tree_urdf, urdf_model::spatial_tree_urdf(2, 3, 4))
        .unwrap_or_else(|e| panic!("cannot write {}: {e}", tree_urdf.display()));
    let text = urdf_model::spatial_tree_urdf(2, 3, 4);
    let options = codegen::Options {
        name: Some("spatial_tree".to_owned()),
        frames: ["tip_1", "tip_2", "tip_3"]
            .iter()
            .map(|&link| urdf_model::FrameOption {
                link: link.to_owned(),
                tool: None,
            })
            .collect(),
        ..codegen::Options::default()
    };
    let generated =
        codegen::generate_module(&text, &options).unwrap_or_else(|e| panic!("spatial tree: {e}"));
    std::fs::write(out.join("spatial_tree.rs"), generated.code)
        .unwrap_or_else(|e| panic!("cannot write spatial_tree.rs: {e}"));
    for (module, file) in own {
        let robot = Robot {
            module,
            urdf: models.join(file),
            base: None,
            tip: None,
            frames: &[],
            locked: &[],
        };
        generate(&robot, &out);
    }
    if let Ok(dir) = std::env::var("EXAMPLE_ROBOT_DATA_DIR") {
        let dir = PathBuf::from(dir);
        let external = [
            Robot {
                module: "panda",
                urdf: dir.join("panda_description/urdf/panda.urdf"),
                base: Some("panda_link0"),
                tip: Some("panda_link8"),
                frames: &[],
                locked: &[],
            },
            Robot {
                module: "ur5",
                urdf: dir.join("ur_description/urdf/ur5_robot.urdf"),
                base: None,
                tip: Some("tool0"),
                frames: &[],
                locked: &[],
            },
            // The whole tree of iCub (29 DOF) with 5 task frames: the tree benchmark.
            Robot {
                module: "icub",
                urdf: dir.join("icub_description/robots/icub_reduced.urdf"),
                base: None,
                tip: None,
                frames: &[
                    "l_hand_dh_frame",
                    "r_hand_dh_frame",
                    "l_sole",
                    "r_sole",
                    "imu_frame",
                ],
                locked: &[],
            },
            // Baxter's whole tree with both grippers and the four finger joints locked
            // (15 DOF: head pan and two 7-DOF arms): the task-hierarchy benchmark's tree.
            Robot {
                module: "baxter",
                urdf: dir.join("baxter_description/urdf/baxter.urdf"),
                base: None,
                tip: None,
                frames: &["left_gripper", "right_gripper"],
                locked: &[
                    "l_gripper_l_finger_joint",
                    "l_gripper_r_finger_joint",
                    "r_gripper_l_finger_joint",
                    "r_gripper_r_finger_joint",
                ],
            },
        ];
        for robot in &external {
            generate(robot, &out);
        }
        println!("cargo:rustc-cfg=example_robot_data");
    }
}

fn env(name: &str) -> String {
    std::env::var(name).unwrap_or_else(|_| panic!("cargo sets {name}"))
}

fn generate(robot: &Robot, out: &Path) {
    println!("cargo:rerun-if-changed={}", robot.urdf.display());
    let text = std::fs::read_to_string(&robot.urdf)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", robot.urdf.display()));
    let options = codegen::Options {
        name: Some(robot.module.to_owned()),
        base: robot.base.map(str::to_owned),
        tip: robot.tip.map(str::to_owned),
        frames: robot
            .frames
            .iter()
            .map(|&link| urdf_model::FrameOption {
                link: link.to_owned(),
                tool: None,
            })
            .collect(),
        locked: robot
            .locked
            .iter()
            .map(|&name| urdf_model::LockedJoint {
                name: name.to_owned(),
                value: 0.0,
            })
            .collect(),
        ..codegen::Options::default()
    };
    let generated = codegen::generate_module(&text, &options)
        .unwrap_or_else(|e| panic!("{}: {e}", robot.urdf.display()));
    let path = out.join(format!("{}.rs", robot.module));
    std::fs::write(&path, generated.code)
        .unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
}
