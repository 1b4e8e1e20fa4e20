//! One malformed URDF per failure mode (tests/malformed/*.urdf): each must give the
//! specific error variant, a message naming the offending element and, where the
//! reader knows it, the line of that element.

use std::path::PathBuf;

use urdf_model::{parse_urdf, ChainOptions, FrameOption, LockedJoint, UrdfError};

fn read(name: &str) -> String {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/malformed")
        .join(format!("{name}.urdf"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// 1-based line of the `nth` (0-based) occurrence of `marker` in `text`.
fn line_of(text: &str, marker: &str, nth: usize) -> usize {
    let offset = text
        .match_indices(marker)
        .nth(nth)
        .unwrap_or_else(|| panic!("marker {marker:?} #{nth} not in file"))
        .0;
    text[..offset].matches('\n').count() + 1
}

fn parse_error(name: &str) -> (String, UrdfError) {
    let text = read(name);
    match parse_urdf(&text) {
        Ok(_) => panic!("{name}.urdf parsed but must fail"),
        Err(e) => (text, e),
    }
}

fn assert_names(error: &UrdfError, names: &[&str]) {
    let message = error.to_string();
    for name in names {
        assert!(
            message.contains(name),
            "message {message:?} does not name {name:?}"
        );
    }
}

/// Parse-time failures: (test, file, pattern, names in the message, line marker).
macro_rules! parse_failure {
    ($test:ident, $file:literal, $pattern:pat, [$($name:literal),*], $marker:expr) => {
        #[test]
        fn $test() {
            let (text, error) = parse_error($file);
            assert!(matches!(error, $pattern), "{}: unexpected error {error:?}", $file);
            assert_names(&error, &[$($name),*]);
            let marker: Option<(&str, usize)> = $marker;
            if let Some((marker, nth)) = marker {
                let expected = format!("line {}:", line_of(&text, marker, nth));
                assert!(
                    error.to_string().starts_with(&expected),
                    "{error} does not start with {expected}"
                );
            }
        }
    };
}

/// Model-selection failures of URDFs that parse: inertias are validated only where they
/// enter the model, and warnings (a dangling mimic target) are errors under `strict`.
macro_rules! model_failure {
    ($test:ident, $file:literal, $pattern:pat, [$($name:literal),*], $marker:expr) => {
        #[test]
        fn $test() {
            let text = read($file);
            let urdf = parse_urdf(&text).unwrap_or_else(|e| panic!("{} must parse: {e}", $file));
            let strict = ChainOptions { strict: true, ..ChainOptions::default() };
            let error = match urdf.tree(&strict) {
                Ok(_) => panic!("{}: model selection must fail", $file),
                Err(e) => e,
            };
            assert!(matches!(error, $pattern), "{}: unexpected error {error:?}", $file);
            assert_names(&error, &[$($name),*]);
            let marker: Option<(&str, usize)> = $marker;
            if let Some((marker, nth)) = marker {
                let expected = format!("line {}:", line_of(&text, marker, nth));
                assert!(
                    error.to_string().starts_with(&expected),
                    "{error} does not start with {expected}"
                );
            }
        }
    };
}

parse_failure!(
    floating_joint,
    "floating_joint",
    UrdfError::UnsupportedJointType { .. },
    ["j_float", "floating"],
    Some(("<joint", 0))
);
parse_failure!(
    planar_joint,
    "planar_joint",
    UrdfError::UnsupportedJointType { .. },
    ["j_planar", "planar"],
    Some(("<joint", 0))
);
parse_failure!(
    unknown_joint_type,
    "unknown_joint_type",
    UrdfError::UnknownJointType { .. },
    ["j_hinge", "hinge"],
    Some(("<joint", 0))
);
parse_failure!(
    missing_joint_type,
    "missing_joint_type",
    UrdfError::MissingAttribute { .. },
    ["j_untyped", "type"],
    Some(("<joint", 0))
);
parse_failure!(
    cycle,
    "cycle",
    UrdfError::Cycle { .. },
    ["link_b", "j2", "j3"],
    Some(("<joint name=\"j3\"", 0))
);
parse_failure!(
    self_loop,
    "self_loop",
    UrdfError::Cycle { .. },
    ["link_b", "j_loop"],
    Some(("<joint name=\"j_loop\"", 0))
);
parse_failure!(
    two_roots,
    "two_roots",
    UrdfError::MultipleRoots { .. },
    ["base_link", "orphan"],
    Some(("<link name=\"orphan\"", 0))
);
parse_failure!(
    duplicate_link,
    "duplicate_link",
    UrdfError::DuplicateLink { .. },
    ["link_a"],
    Some(("<link name=\"link_a\"", 1))
);
parse_failure!(
    duplicate_joint,
    "duplicate_joint",
    UrdfError::DuplicateJoint { .. },
    ["j1"],
    Some(("<joint name=\"j1\"", 1))
);
parse_failure!(
    unknown_parent,
    "unknown_parent",
    UrdfError::UnknownLink { role: "parent", .. },
    ["j1", "ghost_link"],
    Some(("<joint", 0))
);
parse_failure!(
    unknown_child,
    "unknown_child",
    UrdfError::UnknownLink { role: "child", .. },
    ["j1", "ghost_link"],
    Some(("<joint", 0))
);
parse_failure!(
    two_parents,
    "two_parents",
    UrdfError::MultipleParents { .. },
    ["link_b", "j1", "j2"],
    Some(("<joint name=\"j2\"", 0))
);
parse_failure!(
    negative_mass,
    "negative_mass",
    UrdfError::NegativeMass { .. },
    ["heavy_link", "-2.5"],
    Some(("<link name=\"heavy_link\"", 0))
);
model_failure!(
    not_positive_definite,
    "not_positive_definite",
    UrdfError::InertiaNotPositiveDefinite { .. },
    ["neg_link"],
    Some(("<link name=\"neg_link\"", 0))
);
model_failure!(
    triangle_inequality,
    "triangle_inequality",
    UrdfError::InertiaTriangleInequality { .. },
    ["thin_link"],
    Some(("<link name=\"thin_link\"", 0))
);
parse_failure!(
    non_numeric,
    "non_numeric",
    UrdfError::InvalidNumber { .. },
    ["j_text", "xyz", "zero"],
    Some(("<origin xyz=\"0 zero", 0))
);
parse_failure!(
    wrong_count_xyz,
    "wrong_count_xyz",
    UrdfError::WrongNumberCount {
        expected: 3,
        found: 2,
        ..
    },
    ["j_short", "xyz"],
    Some(("<origin xyz=\"1 2\"", 0))
);
parse_failure!(
    wrong_count_rpy,
    "wrong_count_rpy",
    UrdfError::WrongNumberCount {
        expected: 3,
        found: 4,
        ..
    },
    ["j_long", "rpy"],
    Some(("rpy=\"0 0 0 0\"", 0))
);
parse_failure!(
    nan_value,
    "nan_value",
    UrdfError::NonFinite { .. },
    ["nan_link", "NaN"],
    Some(("NaN", 0))
);
parse_failure!(
    inf_value,
    "inf_value",
    UrdfError::NonFinite { .. },
    ["j_inf", "inf"],
    Some(("0 0 inf", 0))
);
parse_failure!(
    zero_axis,
    "zero_axis",
    UrdfError::ZeroAxis { .. },
    ["j_zero"],
    Some(("<axis", 0))
);
parse_failure!(
    missing_link_name,
    "missing_link_name",
    UrdfError::MissingAttribute { .. },
    ["link", "name"],
    Some(("<link>", 0))
);
parse_failure!(
    missing_mass_value,
    "missing_mass_value",
    UrdfError::MissingAttribute { .. },
    ["massless_link", "value"],
    Some(("<mass/>", 0))
);
parse_failure!(
    missing_inertia,
    "missing_inertia",
    UrdfError::MissingElement { .. },
    ["no_inertia_link", "inertia"],
    Some(("<inertial>", 0))
);
parse_failure!(
    missing_parent,
    "missing_parent",
    UrdfError::MissingElement { .. },
    ["j_orphan", "parent"],
    Some(("<joint", 0))
);
parse_failure!(
    missing_inertia_attribute,
    "missing_inertia_attribute",
    UrdfError::MissingAttribute { .. },
    ["partial_link", "izz"],
    Some(("<inertia ", 0))
);
parse_failure!(
    limit_reversed,
    "limit_reversed",
    UrdfError::InvalidLimit { .. },
    ["j_rev", "lower"],
    Some(("<limit", 0))
);
parse_failure!(
    negative_effort,
    "negative_effort",
    UrdfError::InvalidLimit { .. },
    ["j_eff", "effort"],
    Some(("<limit", 0))
);
model_failure!(
    unknown_mimic_target,
    "unknown_mimic_target",
    UrdfError::UnknownMimicJoint { .. },
    ["j_mimic", "nonexistent_joint"],
    Some(("<joint", 0))
);
parse_failure!(
    not_a_robot,
    "not_a_robot",
    UrdfError::NotARobot { .. },
    ["world"],
    Some(("<world", 0))
);
parse_failure!(
    mismatched_tag,
    "mismatched_tag",
    UrdfError::Xml { .. },
    ["inertial"],
    Some(("</link>", 0))
);
parse_failure!(
    bad_attribute_syntax,
    "bad_attribute_syntax",
    UrdfError::Xml { .. },
    ["link"],
    Some(("mass=1", 0))
);
parse_failure!(
    no_links,
    "no_links",
    UrdfError::NoLinks { .. },
    ["bad"],
    None
);
parse_failure!(
    truncated,
    "truncated",
    UrdfError::Xml { .. },
    ["inside <joint name=\"j1\"> (line 11)"],
    None
);

fn chain_error(name: &str, options: &ChainOptions) -> UrdfError {
    let text = read(name);
    let urdf = parse_urdf(&text).unwrap_or_else(|e| panic!("{name}.urdf must parse: {e}"));
    match urdf.chain(options) {
        Ok(_) => panic!("{name}.urdf: chain selection must fail"),
        Err(e) => e,
    }
}

#[test]
fn mimic_on_chain() {
    let text = read("mimic_on_chain");
    let error = chain_error("mimic_on_chain", &ChainOptions::default());
    assert!(matches!(error, UrdfError::MimicOnChain { .. }), "{error:?}");
    assert_names(&error, &["j_follower", "j1"]);
    let expected = format!("line {}:", line_of(&text, "<joint name=\"j_follower\"", 0));
    assert!(error.to_string().starts_with(&expected), "{error}");
}

#[test]
fn mimic_off_chain_is_accepted() {
    let text = read("mimic_on_chain");
    let urdf = parse_urdf(&text).expect("parses");
    let options = ChainOptions {
        tip: Some("link_a".into()),
        ..ChainOptions::default()
    };
    let (chain, report) = urdf
        .chain(&options)
        .expect("mimic joint beyond the tip is locked");
    assert_eq!(chain.dof(), 1);
    assert_eq!(report.bodies[0].links, ["link_a", "link_b"]);
    let mimic = urdf
        .joint("j_follower")
        .and_then(|j| j.mimic.clone())
        .expect("mimic kept");
    assert_eq!(
        (mimic.joint.as_str(), mimic.multiplier, mimic.offset),
        ("j1", 2.0, 0.1)
    );
}

#[test]
fn ambiguous_tip_lists_leaves() {
    let error = chain_error("ambiguous_tip", &ChainOptions::default());
    assert!(matches!(error, UrdfError::AmbiguousTip { .. }), "{error:?}");
    assert_names(&error, &["base_link", "left_link", "right_link"]);
}

#[test]
fn unknown_base() {
    let options = ChainOptions {
        base: Some("nowhere".into()),
        ..ChainOptions::default()
    };
    let error = chain_error("ambiguous_tip", &options);
    assert!(matches!(error, UrdfError::UnknownBase { .. }), "{error:?}");
    assert_names(&error, &["nowhere"]);
}

#[test]
fn unknown_tip() {
    let options = ChainOptions {
        tip: Some("nowhere".into()),
        ..ChainOptions::default()
    };
    let error = chain_error("ambiguous_tip", &options);
    assert!(matches!(error, UrdfError::UnknownTip { .. }), "{error:?}");
    assert_names(&error, &["nowhere"]);
}

#[test]
fn tip_not_below_base() {
    let options = ChainOptions {
        base: Some("left_link".into()),
        tip: Some("right_link".into()),
        ..ChainOptions::default()
    };
    let error = chain_error("ambiguous_tip", &options);
    assert!(
        matches!(error, UrdfError::TipNotBelowBase { .. }),
        "{error:?}"
    );
    assert_names(&error, &["left_link", "right_link"]);
}

#[test]
fn invalid_snap_tolerance() {
    let options = ChainOptions {
        tip: Some("left_link".into()),
        snap_tolerance: f64::NAN,
        ..ChainOptions::default()
    };
    let error = chain_error("ambiguous_tip", &options);
    assert!(
        matches!(
            error,
            UrdfError::InvalidOption {
                option: "snap_tolerance",
                ..
            }
        ),
        "{error:?}"
    );
}

#[test]
fn overflowing_numbers_are_an_error() {
    // Each offset is a finite f64; folding the two fixed joints overflows.
    let text = r#"<robot name="huge">
  <link name="base_link"/><link name="a"/><link name="b"/><link name="c"/>
  <joint name="j1" type="revolute"><parent link="base_link"/><child link="a"/>
    <axis xyz="0 0 1"/></joint>
  <joint name="f1" type="fixed"><parent link="a"/><child link="b"/>
    <origin xyz="0 0 1.7e308"/></joint>
  <joint name="f2" type="fixed"><parent link="b"/><child link="c"/>
    <origin xyz="0 0 1.7e308"/></joint>
</robot>"#;
    let urdf = parse_urdf(text).expect("finite numbers parse");
    match urdf.chain(&ChainOptions::default()) {
        Err(UrdfError::NonFiniteChain { joint }) => assert_eq!(joint, "tip"),
        other => panic!("expected an overflow error, got {other:?}"),
    }
}

/// A tree: base → (j_left → left_link → j_left2 → left_tip, fixed) and
/// (j_right → right_link), a fixed sensor on the base, a mimic joint on the right.
const TREE: &str = r#"<robot name="tree">
  <link name="base_link"/>
  <link name="sensor"><inertial><mass value="0.1"/>
    <inertia ixx="1" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <link name="left_link"><inertial><mass value="1"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="left_tip"/>
  <link name="right_link"><inertial><mass value="1"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="right_finger"><inertial><mass value="0.1"/>
    <inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="j_sensor" type="fixed"><parent link="base_link"/><child link="sensor"/></joint>
  <joint name="j_left" type="revolute"><parent link="base_link"/><child link="left_link"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j_left_tip" type="fixed"><parent link="left_link"/><child link="left_tip"/>
    <origin xyz="0 0 0.3"/></joint>
  <joint name="j_right" type="revolute"><parent link="base_link"/><child link="right_link"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j_finger" type="prismatic"><parent link="right_link"/><child link="right_finger"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="0.1" effort="1" velocity="1"/>
    <mimic joint="j_right" multiplier="0.5"/></joint>
</robot>"#;

fn tree_error(text: &str, options: &ChainOptions) -> UrdfError {
    let urdf = parse_urdf(text).unwrap_or_else(|e| panic!("must parse: {e}"));
    match urdf.tree(options) {
        Ok(_) => panic!("model selection must fail for {options:?}"),
        Err(e) => e,
    }
}

fn frame(link: &str) -> FrameOption {
    FrameOption {
        link: link.into(),
        tool: None,
    }
}

fn lock(name: &str, value: f64) -> LockedJoint {
    LockedJoint {
        name: name.into(),
        value,
    }
}

#[test]
fn whole_tree_is_accepted_with_a_mimic_warning() {
    // The sensor's inertia breaks the triangle inequality but is lumped into the fixed
    // base: it enters no model and is not validated.
    let urdf = parse_urdf(TREE).expect("parses");
    let options = ChainOptions {
        frames: vec![frame("left_tip"), frame("right_finger")],
        ..ChainOptions::default()
    };
    let (tree, report) = urdf.tree(&options).expect("whole tree");
    let names: Vec<&str> = tree.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["j_left", "j_right", "j_finger"]);
    let parents: Vec<Option<usize>> = tree.joints.iter().map(|j| j.parent).collect();
    assert_eq!(parents, [None, None, Some(1)]);
    assert_eq!(tree.frames[0].body, Some(0));
    assert_eq!(tree.frames[0].offset.translation, [0.0, 0.0, 0.3]);
    assert_eq!(tree.frames[1].body, Some(2));
    assert_eq!(report.warnings.len(), 1, "{:?}", report.warnings);
    assert!(
        report.warnings[0].contains("j_finger"),
        "{:?}",
        report.warnings
    );
    // Under strict the warning is the error, with the joint's line.
    let strict = ChainOptions {
        strict: true,
        ..options.clone()
    };
    let error = tree_error(TREE, &strict);
    assert!(matches!(error, UrdfError::MimicJoint { .. }), "{error:?}");
    let expected = format!("line {}:", line_of(TREE, "<joint name=\"j_finger\"", 0));
    assert!(error.to_string().starts_with(&expected), "{error}");
}

#[test]
fn locked_joint_moves_the_frames_and_leaves_the_coordinates() {
    let urdf = parse_urdf(TREE).expect("parses");
    let options = ChainOptions {
        frames: vec![frame("right_finger")],
        locked: vec![lock("j_right", 0.0), lock("j_finger", 0.05)],
        ..ChainOptions::default()
    };
    let (tree, _) = urdf.tree(&options).expect("locked tree");
    assert_eq!(tree.dof(), 1);
    assert_eq!(tree.frames[0].body, None);
    assert!((tree.frames[0].offset.translation[0] - 0.05).abs() < 1e-15);
}

#[test]
fn unknown_frame() {
    let error = tree_error(
        TREE,
        &ChainOptions {
            frames: vec![frame("no_such_link")],
            ..ChainOptions::default()
        },
    );
    assert!(matches!(error, UrdfError::UnknownFrame { .. }), "{error:?}");
    assert_names(&error, &["no_such_link"]);
}

#[test]
fn duplicate_frame() {
    let error = tree_error(
        TREE,
        &ChainOptions {
            frames: vec![frame("left_tip"), frame("left_tip")],
            ..ChainOptions::default()
        },
    );
    assert!(
        matches!(error, UrdfError::DuplicateFrame { .. }),
        "{error:?}"
    );
    assert_names(&error, &["left_tip"]);
}

#[test]
fn frame_not_below_base() {
    let error = tree_error(
        TREE,
        &ChainOptions {
            base: Some("right_link".into()),
            frames: vec![frame("left_tip")],
            ..ChainOptions::default()
        },
    );
    assert!(
        matches!(error, UrdfError::FrameNotBelowBase { .. }),
        "{error:?}"
    );
    assert_names(&error, &["left_tip", "right_link"]);
    let expected = format!("line {}:", line_of(TREE, "<link name=\"left_tip\"", 0));
    assert!(error.to_string().starts_with(&expected), "{error}");
}

#[test]
fn unknown_locked_joint() {
    let error = tree_error(
        TREE,
        &ChainOptions {
            locked: vec![lock("j_nowhere", 0.0)],
            ..ChainOptions::default()
        },
    );
    assert!(
        matches!(error, UrdfError::UnknownLockedJoint { .. }),
        "{error:?}"
    );
    assert_names(&error, &["j_nowhere"]);
}

#[test]
fn locked_fixed_joint() {
    let error = tree_error(
        TREE,
        &ChainOptions {
            locked: vec![lock("j_sensor", 0.0)],
            ..ChainOptions::default()
        },
    );
    assert!(
        matches!(error, UrdfError::LockedFixedJoint { .. }),
        "{error:?}"
    );
    let expected = format!("line {}:", line_of(TREE, "<joint name=\"j_sensor\"", 0));
    assert!(error.to_string().starts_with(&expected), "{error}");
    assert_names(&error, &["j_sensor"]);
}

#[test]
fn joint_locked_twice() {
    let error = tree_error(
        TREE,
        &ChainOptions {
            locked: vec![lock("j_left", 0.0), lock("j_left", 0.5)],
            ..ChainOptions::default()
        },
    );
    assert!(
        matches!(error, UrdfError::DuplicateLock { .. }),
        "{error:?}"
    );
    let expected = format!("line {}:", line_of(TREE, "<joint name=\"j_left\"", 0));
    assert!(error.to_string().starts_with(&expected), "{error}");
}

#[test]
fn non_finite_lock_value() {
    let error = tree_error(
        TREE,
        &ChainOptions {
            locked: vec![lock("j_left", f64::NAN)],
            ..ChainOptions::default()
        },
    );
    assert!(
        matches!(error, UrdfError::NonFiniteLock { .. }),
        "{error:?}"
    );
    assert_names(&error, &["j_left", "NaN"]);
}

#[test]
fn tool_offset_without_a_tip() {
    let error = tree_error(
        TREE,
        &ChainOptions {
            tool: Some(urdf_model::Transform::IDENTITY),
            frames: vec![frame("left_tip")],
            ..ChainOptions::default()
        },
    );
    assert!(matches!(error, UrdfError::ToolWithoutTip), "{error:?}");
    assert_names(&error, &["--tip"]);
}

#[test]
fn missing_robot_name_is_a_warning_and_strict_error() {
    let text = TREE.replace("<robot name=\"tree\">", "<robot>");
    let urdf = parse_urdf(&text).expect("a missing name is a warning");
    assert_eq!(urdf.name(), "robot");
    let (_, report) = urdf
        .tree(&ChainOptions::default())
        .expect("accepted with warnings");
    assert!(
        report.warnings.iter().any(|w| w.contains("'name'")),
        "{:?}",
        report.warnings
    );
    let error = tree_error(
        &text,
        &ChainOptions {
            strict: true,
            ..ChainOptions::default()
        },
    );
    assert!(
        matches!(error, UrdfError::MissingAttribute { .. }),
        "{error:?}"
    );
    assert!(error.to_string().starts_with("line 1:"), "{error}");
}

#[test]
fn inertia_of_a_moving_body_is_validated() {
    // The same broken sensor inertia, now on a moving link: a warning naming link, line and
    // the relative excess (the body is not realisable, but M stays positive definite), an
    // error under --strict (the mimic joint removed: it would be the first warning).
    let text = TREE
        .replace(
            "<joint name=\"j_sensor\" type=\"fixed\"><parent link=\"base_link\"/>",
            "<joint name=\"j_sensor\" type=\"fixed\"><parent link=\"left_link\"/>",
        )
        .replace("<mimic joint=\"j_right\" multiplier=\"0.5\"/>", "");
    let expected = format!("line {}:", line_of(&text, "<link name=\"sensor\"", 0));
    let urdf = parse_urdf(&text).expect("parses");
    let (_, report) = urdf.tree(&ChainOptions::default()).expect("a warning only");
    let warning = report
        .warnings
        .iter()
        .find(|w| w.contains("triangle inequality"))
        .unwrap_or_else(|| panic!("{:?}", report.warnings));
    assert!(warning.starts_with(&expected), "{warning}");
    assert!(
        warning.contains("'sensor'") && warning.contains("·λ₃"),
        "{warning}"
    );
    let strict = ChainOptions {
        strict: true,
        ..ChainOptions::default()
    };
    let error = tree_error(&text, &strict);
    assert!(
        matches!(error, UrdfError::InertiaTriangleInequality { .. }),
        "{error:?}"
    );
    assert!(error.to_string().starts_with(&expected), "{error}");
}

#[test]
fn a_joint_moving_only_massless_links_is_a_warning() {
    // M has a zero row and column for such a joint: said once, naming joint and line;
    // an error under --strict.
    let text = TREE
        .replace(
            "<link name=\"right_finger\"><inertial><mass value=\"0.1\"/>\n    <inertia ixx=\"1e-4\" ixy=\"0\" ixz=\"0\" iyy=\"1e-4\" iyz=\"0\" izz=\"1e-4\"/></inertial></link>",
            "<link name=\"right_finger\"/>",
        )
        .replace("<mimic joint=\"j_right\" multiplier=\"0.5\"/>", "");
    let expected = format!("line {}:", line_of(&text, "<joint name=\"j_finger\"", 0));
    let urdf = parse_urdf(&text).expect("parses");
    let (_, report) = urdf.tree(&ChainOptions::default()).expect("a warning only");
    assert_eq!(report.warnings.len(), 1, "{:?}", report.warnings);
    assert!(
        report.warnings[0].starts_with(&expected),
        "{:?}",
        report.warnings
    );
    assert!(
        report.warnings[0].contains("'j_finger'") && report.warnings[0].contains("M is singular")
    );
    let strict = ChainOptions {
        strict: true,
        ..ChainOptions::default()
    };
    let error = tree_error(&text, &strict);
    assert!(
        matches!(error, UrdfError::MasslessSubtree { .. }),
        "{error:?}"
    );
}
