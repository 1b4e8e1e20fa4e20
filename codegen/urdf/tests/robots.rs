//! The project's models and the third-party robots from `example-robot-data` parse and
//! give the expected chains (the latter found via `EXAMPLE_ROBOT_DATA_DIR`, the
//! package's `robots/` directory). Without it the third-party tests fail, unless
//! `ALLOW_MISSING_EXAMPLE_ROBOT_DATA=1` opts out explicitly (docs/validation.md).

use std::path::{Path, PathBuf};

use urdf_model::{parse_urdf, ChainOptions, Urdf, UrdfError};

fn models_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models")
}

fn load(path: &Path) -> Urdf {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    parse_urdf(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn options(base: Option<&str>, tip: Option<&str>) -> ChainOptions {
    ChainOptions {
        base: base.map(str::to_owned),
        tip: tip.map(str::to_owned),
        ..ChainOptions::default()
    }
}

/// Total mass of the links strictly below `base`, summed from the parsed URDF directly.
fn mass_below(urdf: &Urdf, base: &str) -> f64 {
    let mut below = vec![base.to_owned()];
    let mut total = 0.0;
    while let Some(link) = below.pop() {
        for joint in urdf.joints().iter().filter(|j| j.parent == link) {
            total += urdf
                .link(&joint.child)
                .and_then(|l| l.inertial)
                .map_or(0.0, |i| i.mass);
            below.push(joint.child.clone());
        }
    }
    total
}

fn check_chain(urdf: &Urdf, base: Option<&str>, tip: Option<&str>, dof: usize, joints: &[&str]) {
    let (chain, report) = urdf
        .chain(&options(base, tip))
        .unwrap_or_else(|e| panic!("{}: {e}", urdf.name()));
    assert_eq!(chain.dof(), dof, "{}", urdf.name());
    let names: Vec<&str> = chain.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, joints);
    let chain_mass: f64 = chain.joints.iter().map(|j| j.body.mass).sum();
    // Every link strictly below the base moves with some body, unless rigidly fixed to the base.
    let ignored_below_base: f64 = report
        .ignored_links
        .iter()
        .filter(|l| **l != chain.base_link)
        .filter_map(|l| urdf.link(l).and_then(|l| l.inertial).map(|i| i.mass))
        .sum();
    let expected = mass_below(urdf, &chain.base_link) - ignored_below_base;
    assert!(
        (chain_mass - expected).abs() <= 1e-12 * expected.max(1.0),
        "{}: chain mass {chain_mass} vs {expected}",
        urdf.name()
    );
    for (joint, body) in chain.joints.iter().zip(&report.bodies) {
        assert_eq!(joint.body.mass, body.mass);
        assert!(body.links.contains(&joint.child_link));
        let axis_is_coordinate = joint.axis.iter().filter(|v| **v == 0.0).count() == 2;
        assert!(axis_is_coordinate, "{}: axis {:?}", joint.name, joint.axis);
    }
}

#[test]
fn two_link_model() {
    let urdf = load(&models_dir().join("two_link.urdf"));
    check_chain(&urdf, None, None, 2, &["joint1", "joint2"]);
    let (chain, _) = urdf.chain(&ChainOptions::default()).expect("chain");
    assert_eq!(
        (chain.base_link.as_str(), chain.tip_link()),
        ("base_link", "tip")
    );
    assert!(chain.joints.iter().all(|j| j.axis == [0.0, 0.0, 1.0]));
}

#[test]
fn planar_4dof_model() {
    let urdf = load(&models_dir().join("planar_4dof.urdf"));
    check_chain(
        &urdf,
        None,
        None,
        4,
        &["joint1", "joint2", "joint3", "joint4"],
    );
}

#[test]
fn arm7_model_uses_defaults_and_lumps_the_hand() {
    let urdf = load(&models_dir().join("arm7.urdf"));
    let joints = [
        "joint1", "joint2", "joint3", "joint4", "joint5", "joint6", "joint7",
    ];
    check_chain(&urdf, None, None, 7, &joints);
    let (chain, report) = urdf.chain(&ChainOptions::default()).expect("chain");
    assert_eq!(
        (chain.base_link.as_str(), chain.tip_link()),
        ("base_link", "tcp")
    );
    assert_eq!(report.bodies[6].links, ["link7", "flange", "hand", "tcp"]);
    let link7 = urdf
        .link("link7")
        .and_then(|l| l.inertial)
        .expect("link7 inertial");
    let hand = urdf
        .link("hand")
        .and_then(|l| l.inertial)
        .expect("hand inertial");
    assert!((chain.joints[6].body.mass - (link7.mass + hand.mass)).abs() < 1e-12);
    // Limits are finite and consistent, as a controller needs them.
    for joint in &chain.joints {
        assert!(joint.limit.lower < joint.limit.upper && joint.limit.lower.is_finite());
        assert!(joint.limit.effort > 0.0 && joint.limit.velocity > 0.0);
    }
    // The ±π/2 origins are exact permutation matrices.
    let r = chain.joints[1].parent_to_joint.rotation;
    assert_eq!(r, [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]]);
}

/// Opt-out of the third-party robots: `ALLOW_MISSING_EXAMPLE_ROBOT_DATA=1`.
const OPT_OUT: &str = "ALLOW_MISSING_EXAMPLE_ROBOT_DATA";

/// example-robot-data's `robots/` directory; `None` only when explicitly opted out.
/// Panics (fails the test) when the data is missing and not opted out.
fn robot_data_dir() -> Option<PathBuf> {
    let opted_out = std::env::var(OPT_OUT).is_ok_and(|v| v == "1");
    match std::env::var_os("EXAMPLE_ROBOT_DATA_DIR").map(PathBuf::from) {
        Some(dir) if dir.is_dir() => Some(dir),
        _ if opted_out => {
            println!("{OPT_OUT}=1: the example-robot-data robots are not checked");
            None
        }
        Some(dir) => panic!(
            "EXAMPLE_ROBOT_DATA_DIR={} is not a directory (set {OPT_OUT}=1 to opt out)",
            dir.display()
        ),
        None => panic!(
            "EXAMPLE_ROBOT_DATA_DIR is unset: point it at example-robot-data's robots/ \
             (`.venv/bin/python tests/repo_paths.py` prints it), or set {OPT_OUT}=1 to opt out"
        ),
    }
}

#[test]
fn panda_parses_with_fingers_lumped() {
    let Some(dir) = robot_data_dir() else { return };
    let urdf = load(&dir.join("panda_description/urdf/panda.urdf"));
    let joints: Vec<String> = (1..=7).map(|i| format!("panda_joint{i}")).collect();
    let joints: Vec<&str> = joints.iter().map(String::as_str).collect();
    for tip in ["panda_link8", "panda_hand_tcp"] {
        check_chain(&urdf, Some("panda_link0"), Some(tip), 7, &joints);
        let (_, report) = urdf
            .chain(&options(Some("panda_link0"), Some(tip)))
            .expect("chain");
        for finger in ["panda_leftfinger", "panda_rightfinger", "panda_hand"] {
            assert!(
                report.bodies[6].links.iter().any(|l| l == finger),
                "{finger}"
            );
        }
    }
}

#[test]
fn ur_robots_parse() {
    let Some(dir) = robot_data_dir() else { return };
    let joints = [
        "shoulder_pan_joint",
        "shoulder_lift_joint",
        "elbow_joint",
        "wrist_1_joint",
        "wrist_2_joint",
        "wrist_3_joint",
    ];
    for file in ["ur5_robot.urdf", "ur10_robot.urdf"] {
        let urdf = load(&dir.join("ur_description/urdf").join(file));
        check_chain(&urdf, None, Some("tool0"), 6, &joints);
        let (chain, report) = urdf.chain(&options(None, Some("tool0"))).expect("chain");
        // rpy = 1.57079632679 (π/2 rounded, 4.9e-12 off) is taken as written by default,
        // as Pinocchio does; an explicit 1e-9 tolerance snaps it to a permutation matrix.
        assert!(report.snapped.max_change <= urdf_model::DEFAULT_SNAP_TOLERANCE);
        let permutation = [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]];
        let rotation = chain.joints[1].parent_to_joint.rotation;
        assert_ne!(rotation, permutation);
        for (row, exact) in rotation.iter().zip(&permutation) {
            for (value, exact) in row.iter().zip(exact) {
                assert!((value - exact).abs() < 1e-11, "{rotation:?}");
            }
        }
        let loose = ChainOptions {
            snap_tolerance: 1e-9,
            ..options(None, Some("tool0"))
        };
        let (chain, report) = urdf.chain(&loose).expect("chain");
        assert!(report.snapped.count > 0 && report.snapped.max_change < 1e-9);
        assert_eq!(chain.joints[1].parent_to_joint.rotation, permutation);
        match urdf.chain(&ChainOptions::default()) {
            Err(UrdfError::AmbiguousTip { leaves, .. }) => {
                assert!(leaves.iter().any(|l| l == "tool0"), "{leaves:?}")
            }
            other => panic!("{file}: expected an ambiguous tip, got {other:?}"),
        }
    }
}

#[test]
fn kinova_parses() {
    let Some(dir) = robot_data_dir() else { return };
    let urdf = load(&dir.join("kinova_description/robots/kinova.urdf"));
    let joints: Vec<String> = (1..=6).map(|i| format!("j2s6s200_joint_{i}")).collect();
    let joints: Vec<&str> = joints.iter().map(String::as_str).collect();
    check_chain(&urdf, None, Some("j2s6s200_end_effector"), 6, &joints);
    let (chain, _) = urdf
        .chain(&options(None, Some("j2s6s200_end_effector")))
        .expect("chain");
    // Continuous joints get infinite position limits.
    assert_eq!(chain.joints[0].limit.lower, f64::NEG_INFINITY);
    assert!(chain.joints[1].limit.lower.is_finite());
}

/// The example-robot-data URDFs whose whole tree is refused, with the reason (the list
/// docs/codegen.md gives). Everything else must be accepted.
const REFUSED: [(&str, &str); 2] = [
    ("romeo_laas_small.urdf", "LHipPitch_link"),
    ("ur3.urdf", "has no links"),
];

/// Formerly refused whole trees, now accepted with a triangle-inequality warning naming
/// the link (not realisable, but M stays positive definite: docs/codegen.md).
const WARNED: [(&str, &str); 6] = [
    ("alex_psyonic_hands.urdf", "LeftPsyonicAbilityBaseLink"),
    ("allegro_left_hand.urdf", "link_11.0"),
    ("allegro_right_hand.urdf", "link_3.0"),
    ("hyq_no_sensors.urdf", "lf_foot"),
    ("pr2.urdf", "sensor_mount_link"),
    ("romeo_small.urdf", "RShoulderYawLink"),
];

fn urdf_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            urdf_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "urdf") {
            out.push(path);
        }
    }
}

#[test]
fn whole_trees_of_example_robot_data_are_accepted() {
    let Some(dir) = robot_data_dir() else { return };
    let mut files = Vec::new();
    urdf_files(&dir, &mut files);
    files.sort();
    assert_eq!(files.len(), 69, "example-robot-data ships 69 URDFs");
    let mut accepted = 0;
    for path in &files {
        let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{e}"));
        let file = path.file_name().and_then(|f| f.to_str()).unwrap_or("");
        let result = parse_urdf(&text).and_then(|urdf| urdf.tree(&ChainOptions::default()));
        match (result, REFUSED.iter().find(|(name, _)| *name == file)) {
            (Ok((_, report)), None) => {
                accepted += 1;
                if file == "romeo.urdf" {
                    // Massless, inertia-free hands and fingers: M is singular, said once per
                    // top-most joint (each hand and its 4 finger chains).
                    let massless: Vec<&String> = report
                        .warnings
                        .iter()
                        .filter(|w| w.contains("M is singular"))
                        .collect();
                    assert_eq!(massless.len(), 8, "{massless:?}");
                    assert!(massless[0].contains("'LHand'") && massless[4].contains("'RHand'"));
                }
                if let Some((_, link)) = WARNED.iter().find(|(name, _)| *name == file) {
                    assert!(
                        report
                            .warnings
                            .iter()
                            .any(|w| w.contains(&format!("'{link}'"))
                                && w.contains("triangle inequality")),
                        "{file}: {:?}",
                        report.warnings
                    );
                }
            }
            (Err(error), Some((_, reason))) => {
                assert!(error.to_string().contains(reason), "{file}: {error}")
            }
            (Ok(_), Some(_)) => panic!("{file} is accepted now: update REFUSED and the docs"),
            (Err(error), None) => panic!("{file} is refused: {error}"),
        }
    }
    assert_eq!(accepted, 67);
}
