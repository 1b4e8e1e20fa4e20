//! The body-frame reduction (`reduce_body_frames`): at random configurations every task
//! frame's world pose and every body's world inertia are those of the chain as given,
//! and on URDFs with rounded right angles the constant rotations gain exact zeros. The
//! third-party robots come from `EXAMPLE_ROBOT_DATA_DIR` (see tests/robots.rs).

use std::path::PathBuf;

use nalgebra::{Matrix3, Vector3};
use urdf_model::{
    parse_urdf, reduce_body_frames, rotation_about, spatial_tree_urdf, Chain, ChainJointKind,
    ChainOptions, FrameOption, ReducedFrames,
};

/// A world pose (R, p).
type Pose = (Matrix3<f64>, Vector3<f64>);

fn rotation(t: &urdf_model::Transform) -> Matrix3<f64> {
    Matrix3::from_fn(|r, c| t.rotation[r][c])
}

fn compose((r_a, p_a): &Pose, t: &urdf_model::Transform) -> Pose {
    (r_a * rotation(t), r_a * Vector3::from(t.translation) + p_a)
}

/// World pose of every body frame at q, with each revolute joint turning by q + θ.
fn body_poses(chain: &Chain, offsets: &[Option<[f64; 2]>], q: &[f64]) -> Vec<Pose> {
    let mut poses: Vec<Pose> = Vec::with_capacity(chain.joints.len());
    for (k, joint) in chain.joints.iter().enumerate() {
        let parent = joint
            .parent
            .map_or((Matrix3::identity(), Vector3::zeros()), |p| poses[p]);
        let (r, p) = compose(&parent, &joint.parent_to_joint);
        let axis = Vector3::from(joint.axis);
        poses.push(match joint.kind {
            ChainJointKind::Revolute => {
                let [c0, s0] = offsets[k].unwrap_or([1.0, 0.0]);
                let (s, c) = q[k].sin_cos();
                (
                    r * rotation_about(&joint.axis, c * c0 - s * s0, s * c0 + c * s0),
                    p,
                )
            }
            ChainJointKind::Prismatic => (r, p + r * axis * q[k]),
        });
    }
    poses
}

/// World poses of the task frames, then every body's mass, world centre of mass and
/// world rotational inertia about it.
fn world_quantities(chain: &Chain, offsets: &[Option<[f64; 2]>], q: &[f64]) -> Vec<f64> {
    let bodies = body_poses(chain, offsets, q);
    let mut values = Vec::new();
    for frame in &chain.frames {
        let owner = frame
            .body
            .map_or((Matrix3::identity(), Vector3::zeros()), |b| bodies[b]);
        let (r, p) = compose(&owner, &frame.offset);
        values.extend(r.iter().chain(p.iter()));
    }
    for (joint, (r, p)) in chain.joints.iter().zip(&bodies) {
        let inertia = Matrix3::from_fn(|i, j| joint.body.inertia[i][j]);
        let com = r * Vector3::from(joint.body.com) + p;
        values.push(joint.body.mass);
        values.extend(com.iter());
        values.extend((r * inertia * r.transpose()).iter());
    }
    values
}

/// Rotation entries other than 0 and ±1 over every joint's constant rotation.
fn general_rotation_entries(chain: &Chain) -> usize {
    chain
        .joints
        .iter()
        .flat_map(|j| j.parent_to_joint.rotation.into_iter().flatten())
        .filter(|v| !matches!(*v, 0.0 | 1.0 | -1.0))
        .count()
}

/// Small deterministic generator (xorshift), so the test needs no RNG crate.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self, low: f64, high: f64) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        low + (high - low) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// Largest difference of the world quantities between the chain as given and reduced,
/// over 50 random configurations.
fn largest_world_difference(chain: &Chain, reduced: &ReducedFrames) -> f64 {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let none = vec![None; chain.joints.len()];
    let mut worst: f64 = 0.0;
    for _ in 0..50 {
        let q: Vec<f64> = (0..chain.joints.len())
            .map(|_| rng.uniform(-3.0, 3.0))
            .collect();
        let given = world_quantities(chain, &none, &q);
        let after = world_quantities(&reduced.chain, &reduced.angle_offsets, &q);
        assert_eq!(given.len(), after.len());
        for (a, b) in given.iter().zip(&after) {
            worst = worst.max((a - b).abs() / a.abs().max(1.0));
        }
    }
    worst
}

/// Reduces `chain`, asserts that its world quantities did not move (1e-13), and returns
/// the reduction with the general rotation entries before and after.
fn reduce_and_check(chain: &Chain, label: &str) -> (ReducedFrames, usize, usize) {
    let reduced = reduce_body_frames(chain);
    let difference = largest_world_difference(chain, &reduced);
    assert!(
        difference <= 1e-13,
        "{label}: world quantities moved by {difference:e}"
    );
    let (before, after) = (
        general_rotation_entries(chain),
        general_rotation_entries(&reduced.chain),
    );
    (reduced, before, after)
}

fn chain_of(text: &str, frames: &[&str]) -> Chain {
    let urdf = parse_urdf(text).unwrap_or_else(|e| panic!("{e}"));
    let options = ChainOptions {
        frames: frames
            .iter()
            .map(|f| FrameOption {
                link: (*f).to_owned(),
                tool: None,
            })
            .collect(),
        ..ChainOptions::default()
    };
    urdf.tree(&options).unwrap_or_else(|e| panic!("{e}")).0
}

fn robot_text(path: &str) -> Option<String> {
    let dir = match std::env::var_os("EXAMPLE_ROBOT_DATA_DIR") {
        Some(dir) => PathBuf::from(dir),
        None if std::env::var("ALLOW_MISSING_EXAMPLE_ROBOT_DATA").is_ok_and(|v| v == "1") => {
            return None
        }
        None => panic!("EXAMPLE_ROBOT_DATA_DIR is unset (or ALLOW_MISSING_EXAMPLE_ROBOT_DATA=1)"),
    };
    Some(std::fs::read_to_string(dir.join(path)).unwrap_or_else(|e| panic!("{path}: {e}")))
}

fn robot(path: &str, frames: &[&str]) -> Option<Chain> {
    robot_text(path).map(|text| chain_of(&text, frames))
}

/// A branched tree written the way CAD exporters write it: right angles rounded to five
/// digits, a general (non-coordinate) axis, a prismatic joint and a tool frame on a
/// branch.
const ROUNDED_TREE: &str = r#"<robot name="rounded">
  <link name="base"/>
  <link name="trunk"><inertial><mass value="2"/><origin xyz="0.01 0.02 0.1" rpy="0.1 0 0"/>
    <inertia ixx="0.05" ixy="0.001" ixz="0.002" iyy="0.04" iyz="0.003" izz="0.03"/></inertial></link>
  <link name="left"><inertial><mass value="1"/><origin xyz="0.1 0 0.01"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.015"/></inertial></link>
  <link name="left_tip"><inertial><mass value="0.5"/><origin xyz="0 0.05 0"/>
    <inertia ixx="0.002" ixy="0.0001" ixz="0" iyy="0.003" iyz="0" izz="0.001"/></inertial></link>
  <link name="right"><inertial><mass value="1"/><origin xyz="0 0.1 0"/>
    <inertia ixx="0.01" ixy="0.001" ixz="0" iyy="0.02" iyz="0" izz="0.015"/></inertial></link>
  <link name="slider"><inertial><mass value="0.3"/><origin xyz="0 0 0.02"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
  <link name="tool"/>
  <joint name="j_trunk" type="revolute"><parent link="base"/><child link="trunk"/>
    <origin xyz="0 0 0.3" rpy="1.5708 0 3.14159"/><axis xyz="0 -1 0"/>
    <limit lower="-2" upper="2" effort="10" velocity="1"/></joint>
  <joint name="j_left" type="revolute"><parent link="trunk"/><child link="left"/>
    <origin xyz="0.015 0.2 1.2e-7" rpy="-1.5708 0 -1.5708"/><axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" effort="10" velocity="1"/></joint>
  <joint name="j_left_tip" type="revolute"><parent link="left"/><child link="left_tip"/>
    <origin xyz="0.3 0 0" rpy="0 1.5708 0"/><axis xyz="0 0.6 0.8"/>
    <limit lower="-2" upper="2" effort="10" velocity="1"/></joint>
  <joint name="j_right" type="revolute"><parent link="trunk"/><child link="right"/>
    <origin xyz="-0.015 0.2 0" rpy="1.309 0 1.5708"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="10" velocity="1"/></joint>
  <joint name="j_slider" type="prismatic"><parent link="right"/><child link="slider"/>
    <origin xyz="0 0.25 0" rpy="3.14159 0 1.5708"/><axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.1" effort="10" velocity="1"/></joint>
  <joint name="tool_joint" type="fixed"><parent link="slider"/><child link="tool"/>
    <origin xyz="0.01 0 0.05" rpy="0 -1.5708 0"/></joint>
</robot>"#;

#[test]
fn the_reduction_keeps_world_poses_and_inertias_and_gives_rotations_exact_zeros() {
    let chain = chain_of(ROUNDED_TREE, &["left_tip", "tool"]);
    let (reduced, before, after) = reduce_and_check(&chain, "rounded tree");
    // Measured 40 → 26: the branch point keeps one child's rotation dense.
    assert!(
        after * 4 <= before * 3,
        "general rotation entries {before} → {after}"
    );
    assert!(reduced.turned_frames > 0);
    assert!(reduced.angle_offsets.iter().flatten().count() > 0);
    // The prismatic joint has no angle offset.
    assert_eq!(reduced.angle_offsets[4], None);
    // The deterministic spatial test tree (0.6/0.8 rotations, rotated inertias).
    let chain = chain_of(&spatial_tree_urdf(2, 3, 3), &["tip_1", "tip_2", "tip_3"]);
    reduce_and_check(&chain, "spatial tree");
}

#[test]
fn arms_with_nothing_to_gain_are_returned_unchanged() {
    // The Panda arm's constant rotations are exact permutations; UR5's are permutations
    // times turns of 4.9e-12 about the joints' own axes (`1.57079632679`), which cost what
    // an offset would. No turn, slide or offset lowers the cost of either.
    let arms = [
        ("panda_description/urdf/panda.urdf", "panda_link8"),
        ("ur_description/urdf/ur5_robot.urdf", "tool0"),
    ];
    for (path, tip) in arms {
        let Some(text) = robot_text(path) else {
            return;
        };
        let urdf = parse_urdf(&text).unwrap_or_else(|e| panic!("{e}"));
        let options = ChainOptions {
            tip: Some(tip.to_owned()),
            ..ChainOptions::default()
        };
        let chain = urdf.tree(&options).unwrap_or_else(|e| panic!("{e}")).0;
        let reduced = reduce_body_frames(&chain);
        assert_eq!(reduced.chain, chain, "{path}");
        assert!(reduced.angle_offsets.iter().all(Option::is_none), "{path}");
        assert_eq!(
            (reduced.turned_frames, reduced.slid_frames),
            (0, 0),
            "{path}"
        );
    }
}

#[test]
fn real_robots_keep_their_kinematics_and_inertias() {
    let robots: [(&str, &[&str]); 6] = [
        (
            "icub_description/robots/icub_reduced.urdf",
            &[
                "l_hand_dh_frame",
                "r_hand_dh_frame",
                "l_sole",
                "r_sole",
                "imu_frame",
            ],
        ),
        (
            "baxter_description/urdf/baxter.urdf",
            &["left_gripper", "right_gripper"],
        ),
        (
            "tiago_description/robots/tiago.urdf",
            &["arm_tool_link", "head_2_link"],
        ),
        ("ur_description/urdf/ur5_robot.urdf", &["tool0"]),
        ("panda_description/urdf/panda.urdf", &["panda_link8"]),
        (
            "talos_data/robots/talos_reduced.urdf",
            &["left_sole_link", "gripper_right_fingertip_1_link"],
        ),
    ];
    for (path, frames) in robots {
        let Some(chain) = robot(path, frames) else {
            return;
        };
        let (reduced, before, after) = reduce_and_check(&chain, path);
        assert!(
            after <= before,
            "{path}: general rotation entries {before} → {after}"
        );
        if path.starts_with("icub") {
            // iCub's rounded right angles: most of its dense rotations become permutations
            // up to the twist residues (~1e-11) of consecutive axes.
            assert!(
                after * 3 <= before,
                "{path}: general rotation entries {before} → {after}"
            );
            // Its forearms' 5.5e-8 m offsets along the wrist axes (a link length times a
            // rounded angle) are slid away.
            assert!(
                reduced.slid_frames >= 2,
                "{path}: {} slides",
                reduced.slid_frames
            );
        }
    }
}
