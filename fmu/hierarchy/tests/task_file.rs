//! The task file's validation (build/task_file.rs, run by build.rs): every error names
//! the task, the level and the element at fault.

#[path = "../build/task_file.rs"]
#[allow(dead_code)]
mod task_file;

fn joints() -> Vec<String> {
    ["head_pan", "left_s0", "left_s1"]
        .iter()
        .map(|s| s.to_string())
        .collect()
}

fn error_of(text: &str) -> String {
    let file = match task_file::parse(text) {
        Ok(file) => file,
        Err(e) => return e,
    };
    let frames = match task_file::frames(&file) {
        Ok(frames) => frames,
        Err(e) => return e,
    };
    match task_file::resolve(&file, &frames, &joints()) {
        Ok(_) => "accepted".to_owned(),
        Err(e) => e,
    }
}

#[test]
fn a_valid_file_resolves_frames_axes_joints_and_default_damping() {
    let text = r#"{ "levels": [
        [ { "name": "left", "task": "pose", "link": "left_gripper", "kp": 400 },
          { "name": "left_z", "task": "position", "link": "left_gripper", "axes": ["z"], "kp": [100, 100, 100], "weight": 2 } ],
        [ { "name": "head", "task": "posture", "joints": ["head_pan"], "kp": 25, "kd": 10 } ],
        [ { "name": "limits", "task": "joint_limits", "joints": "all", "margin": 0.1, "kp": 50 } ] ] }"#;
    let file = task_file::parse(text).expect("valid JSON");
    let frames = task_file::frames(&file).expect("frames");
    assert_eq!(frames.len(), 1, "two tasks on one link share a frame");
    let levels = task_file::resolve(&file, &frames, &joints()).expect("valid");
    assert_eq!(levels.len(), 3);
    assert_eq!(
        levels[0][1].space,
        task_file::ResolvedSpace::Frame("Position", 0, [false, false, true, false, false, false])
    );
    assert_eq!(levels[0][0].kd[0], 40.0, "kd defaults to 2√kp");
    assert_eq!(
        levels[1][0].space,
        task_file::ResolvedSpace::Posture(vec![0])
    );
    assert_eq!(
        levels[2][0].space,
        task_file::ResolvedSpace::JointLimits(vec![0, 1, 2], 0.1)
    );
    let source = task_file::rust_source(&file, &levels, &frames);
    assert!(
        source.contains("TaskSpace::Position { frame: 0, mask: [false, false, true] }"),
        "{source}"
    );
}

#[test]
fn errors_name_the_task_the_level_and_the_element() {
    for (text, expected) in [
        (r#"{ "levels": [] }"#, "no level"),
        (r#"{ "levels": [[]] }"#, "level 1 has no task"),
        (
            r#"{ "levels": [[{ "name": "a", "task": "pose", "kp": 1 }]] }"#,
            "task `a` (level 1): a frame task needs `link`",
        ),
        (
            r#"{ "levels": [[{ "name": "a", "task": "pose", "link": "l", "kp": 1, "axes": ["q"] }]] }"#,
            "axis `q`",
        ),
        (
            r#"{ "levels": [[{ "name": "a", "task": "position", "link": "l", "kp": 1, "axes": ["rx"] }]] }"#,
            "axis `rx`",
        ),
        (
            r#"{ "levels": [[{ "name": "a", "task": "pose", "link": "l", "kp": [1, 2] }]] }"#,
            "`kp` has 2 values, the task has 6 axes",
        ),
        (
            r#"{ "levels": [[{ "name": "a", "task": "pose", "link": "l", "kp": -1 }]] }"#,
            "`kp` must be finite and non-negative",
        ),
        (
            r#"{ "levels": [[{ "name": "a", "task": "posture", "joints": ["elbow"], "kp": 1 }]] }"#,
            "joint `elbow` is not a movable joint",
        ),
        (
            r#"{ "levels": [[{ "name": "a", "task": "posture", "joints": "some", "kp": 1 }]] }"#,
            "give a list of joint names or \"all\"",
        ),
        (
            r#"{ "levels": [[{ "name": "a", "task": "joint_limits", "joints": "all", "kp": 1 }]] }"#,
            "joint_limits needs `margin`",
        ),
        (
            r#"{ "levels": [[{ "name": "a", "task": "swim", "kp": 1 }]] }"#,
            "unknown task `swim`",
        ),
        (
            r#"{ "levels": [[{ "name": "a b", "task": "posture", "joints": "all", "kp": 1 }]] }"#,
            "task `a b` (level 1): names use letters",
        ),
        (
            r#"{ "levels": [[{ "name": "a", "task": "posture", "joints": "all", "kp": 1 }], [{ "name": "a", "task": "posture", "joints": "all", "kp": 1 }]] }"#,
            "task `a` (level 2): the name is used twice",
        ),
        (
            r#"{ "levels": [[{ "name": "a", "task": "posture", "joints": "all", "kp": 1, "weight": 0 }]] }"#,
            "`weight` must be positive",
        ),
        (
            r#"{ "levels": [[{ "name": "a", "task": "posture", "joints": "all", "kp": 1, "colour": 3 }]] }"#,
            "unknown field `colour`",
        ),
        (
            r#"{ "levels": [[{ "name": "a", "task": "posture" "joints": "all" }]] }"#,
            "line 1 column",
        ),
    ] {
        let error = error_of(text);
        assert!(
            error.contains(expected),
            "{text}\n  gave: {error}\n  expected: {expected}"
        );
    }
}
