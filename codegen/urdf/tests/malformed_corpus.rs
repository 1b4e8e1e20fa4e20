//! One malformed URDF per failure mode (tests/malformed/*.urdf): each must give the
//! specific error variant, a message naming the offending element and, where the
//! reader knows it, the line of that element.

use std::path::PathBuf;

use urdf_model::{parse_urdf, ChainOptions, UrdfError};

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
    None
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
parse_failure!(
    not_positive_definite,
    "not_positive_definite",
    UrdfError::InertiaNotPositiveDefinite { .. },
    ["neg_link"],
    Some(("<link name=\"neg_link\"", 0))
);
parse_failure!(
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
parse_failure!(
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
