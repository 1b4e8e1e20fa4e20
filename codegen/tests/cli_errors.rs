//! The `codegen` CLI on malformed or contradictory inputs: one clear message naming the
//! element (and its line where the URDF has one), exit code 2, nothing written.

use std::path::{Path, PathBuf};
use std::process::Command;

const TREE: &str = r#"<robot name="tree">
  <link name="base_link"/>
  <link name="left_link"><inertial><mass value="1"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="right_link"><inertial><mass value="1"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="finger"/>
  <joint name="j_left" type="revolute"><parent link="base_link"/><child link="left_link"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j_right" type="revolute"><parent link="base_link"/><child link="right_link"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j_finger" type="prismatic"><parent link="right_link"/><child link="finger"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="0.1" effort="1" velocity="1"/>
    <mimic joint="j_right"/></joint>
  <joint name="j_fixed" type="fixed"><parent link="left_link"/><child link="extra"/></joint>
  <link name="extra"/>
</robot>"#;

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("cli_errors")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

fn malformed(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("urdf/tests/malformed")
        .join(format!("{name}.urdf"))
}

/// Runs `codegen generate URDF ARGS --module OUT` and `--crate DIR`; both must exit 2,
/// write nothing and print one `codegen: error:` line containing every `names` entry.
fn refused(case: &str, urdf: &Path, args: &[&str], names: &[&str]) {
    let dir = scratch(case);
    let module = dir.join("model.rs");
    let crate_dir = dir.join("crate");
    for output_args in [
        vec!["--module".to_owned(), module.display().to_string()],
        vec!["--crate".to_owned(), crate_dir.display().to_string()],
    ] {
        let output = Command::new(env!("CARGO_BIN_EXE_codegen"))
            .arg("generate")
            .arg(urdf)
            .args(args)
            .args(&output_args)
            .output()
            .expect("codegen runs");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{case}: {stderr}");
        let errors: Vec<&str> = stderr.lines().filter(|l| l.contains("error")).collect();
        assert_eq!(errors.len(), 1, "{case}: one message, got {stderr}");
        for name in names {
            assert!(errors[0].contains(name), "{case}: {name:?} not in {stderr}");
        }
        assert!(
            !module.exists() && !crate_dir.exists(),
            "{case}: nothing written"
        );
    }
}

fn tree_urdf(case: &str) -> PathBuf {
    let path = scratch(&format!("{case}_urdf")).join("tree.urdf");
    std::fs::write(&path, TREE).expect("write URDF");
    path
}

fn line_of(marker: &str) -> String {
    let offset = TREE.find(marker).expect("marker");
    format!("line {}", TREE[..offset].matches('\n').count() + 1)
}

#[test]
fn unknown_frame() {
    refused(
        "unknown_frame",
        &tree_urdf("a"),
        &["--frame", "nowhere"],
        &["nowhere", "task frame"],
    );
}

#[test]
fn duplicate_frame() {
    let args = ["--frame", "finger", "--frame", "finger"];
    refused(
        "duplicate_frame",
        &tree_urdf("b"),
        &args,
        &["finger", "twice"],
    );
}

#[test]
fn frame_not_below_base() {
    let args = ["--base", "right_link", "--frame", "left_link"];
    let line = line_of("<link name=\"left_link\"");
    refused(
        "frame_not_below_base",
        &tree_urdf("c"),
        &args,
        &["left_link", "right_link", &line],
    );
}

#[test]
fn unknown_locked_joint() {
    let args = ["--frame", "finger", "--lock", "j_nowhere=0.3"];
    refused(
        "unknown_locked_joint",
        &tree_urdf("d"),
        &args,
        &["j_nowhere"],
    );
}

#[test]
fn locked_fixed_joint() {
    let args = ["--frame", "finger", "--lock", "j_fixed"];
    let line = line_of("<joint name=\"j_fixed\"");
    refused(
        "locked_fixed_joint",
        &tree_urdf("e"),
        &args,
        &["j_fixed", &line],
    );
}

#[test]
fn joint_locked_twice() {
    let args = [
        "--frame", "finger", "--lock", "j_left", "--lock", "j_left=1",
    ];
    let line = line_of("<joint name=\"j_left\"");
    refused(
        "joint_locked_twice",
        &tree_urdf("f"),
        &args,
        &["j_left", "twice", &line],
    );
}

#[test]
fn no_task_frame_on_a_tree() {
    refused(
        "no_task_frame",
        &tree_urdf("g"),
        &[],
        &["--frame", "extra", "finger"],
    );
}

#[test]
fn strict_refuses_a_mimic_joint() {
    let args = ["--frame", "finger", "--strict"];
    let line = line_of("<joint name=\"j_finger\"");
    refused(
        "strict_mimic",
        &tree_urdf("h"),
        &args,
        &["j_finger", "mimics", &line],
    );
}

#[test]
fn malformed_frame_and_lock_arguments() {
    refused(
        "frame_syntax",
        &tree_urdf("i"),
        &["--frame", "finger@1,2"],
        &["finger@1,2"],
    );
    refused(
        "lock_syntax",
        &tree_urdf("j"),
        &["--lock", "j_left=abc"],
        &["j_left=abc"],
    );
}

#[test]
fn kinematic_loop_and_two_roots() {
    refused(
        "cycle",
        &malformed("cycle"),
        &[],
        &["line 33", "cycle", "link_b", "j3", "j2"],
    );
    refused(
        "two_roots",
        &malformed("two_roots"),
        &[],
        &["line 11", "root", "base_link", "orphan"],
    );
}

#[test]
fn strict_refuses_a_triangle_inequality_violation() {
    // Without --strict a warning (generated, M stays SPD); with it, an error naming the
    // link, its line and the relative excess.
    refused(
        "strict_triangle",
        &malformed("triangle_inequality"),
        &["--strict"],
        &["line 4", "thin_link", "triangle inequality", "6.000e-1"],
    );
}

#[test]
fn strict_refuses_a_joint_moving_only_massless_links() {
    // j_finger moves the link `finger`, which has no inertial: M is singular.
    let text = TREE.replace("<mimic joint=\"j_right\"/>", "");
    let path = scratch("massless_urdf").join("tree.urdf");
    std::fs::write(&path, text).expect("write URDF");
    refused(
        "strict_massless",
        &path,
        &["--frame", "finger", "--strict"],
        &[
            &line_of("<joint name=\"j_finger\""),
            "j_finger",
            "M is singular",
        ],
    );
}

#[test]
fn unknown_base_and_tip_not_below_base() {
    refused(
        "unknown_base",
        &tree_urdf("unknown_base"),
        &["--base", "nowhere", "--frame", "finger"],
        &["base link 'nowhere'", "does not exist"],
    );
    refused(
        "tip_not_below_base",
        &tree_urdf("tip_not_below_base"),
        &["--base", "left_link", "--tip", "finger"],
        &["tip link 'finger'", "left_link"],
    );
}

#[test]
fn tool_offset_without_a_tip_and_a_tip_repeated_as_frame() {
    refused(
        "tool_without_tip",
        &tree_urdf("tool_without_tip"),
        &["--frame", "finger", "--tool-xyz", "0,0,1"],
        &["tool offset", "--tip"],
    );
    refused(
        "tip_twice",
        &tree_urdf("tip_twice"),
        &["--tip", "finger", "--frame", "finger"],
        &["task frame 'finger'", "twice"],
    );
}

#[test]
fn whole_tree_with_frames_and_a_lock_is_generated() {
    let dir = scratch("accepted");
    let module = dir.join("model.rs");
    let output = Command::new(env!("CARGO_BIN_EXE_codegen"))
        .arg("generate")
        .arg(tree_urdf("k"))
        .args([
            "--frame",
            "finger@0,0,0.1",
            "--frame",
            "extra",
            "--lock",
            "j_left=0.2",
        ])
        .args(["--module", &module.display().to_string()])
        .output()
        .expect("codegen runs");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    assert!(
        stderr.contains("warning") && stderr.contains("j_finger"),
        "{stderr}"
    );
    let code = std::fs::read_to_string(&module).expect("module written");
    assert!(code.contains("pub const FRAMES: usize = 2;"), "two frames");
    assert!(code.contains("pub const DOF: usize = 2;"), "j_left locked");
    assert!(code.contains("pub fn forward_dynamics("));
    assert!(code.contains("pub fn inverse_dynamics("));
    assert!(code.contains("impl robot_model::TreeModel<DOF, FRAMES> for Model"));
}
