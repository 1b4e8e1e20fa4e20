//! Tree topology of a URDF: unique names, existing parent/child links, one parent joint
//! per link, no cycles, exactly one root.

use std::collections::HashMap;

use crate::error::UrdfError;
use crate::model::{Joint, Link, Urdf};

/// Validates the link/joint graph and indexes it as a tree.
pub(crate) fn build_topology(
    name: String,
    links: Vec<Link>,
    joints: Vec<Joint>,
) -> Result<Urdf, UrdfError> {
    let mut link_index: HashMap<String, usize> = HashMap::with_capacity(links.len());
    for (i, link) in links.iter().enumerate() {
        if let Some(&first) = link_index.get(&link.name) {
            return Err(UrdfError::DuplicateLink {
                name: link.name.clone(),
                line: link.line,
                first_line: links[first].line,
            });
        }
        link_index.insert(link.name.clone(), i);
    }
    let mut joint_lines: HashMap<&str, usize> = HashMap::with_capacity(joints.len());
    for joint in &joints {
        if let Some(&first_line) = joint_lines.get(joint.name.as_str()) {
            return Err(UrdfError::DuplicateJoint {
                name: joint.name.clone(),
                line: joint.line,
                first_line,
            });
        }
        joint_lines.insert(&joint.name, joint.line);
    }
    let mut parent_joint: Vec<Option<usize>> = vec![None; links.len()];
    let mut child_joints: Vec<Vec<usize>> = vec![Vec::new(); links.len()];
    let mut joint_links = Vec::with_capacity(joints.len());
    let mut warnings = Vec::new();
    for (j, joint) in joints.iter().enumerate() {
        let lookup = |link: &str, role: &'static str| {
            link_index
                .get(link)
                .copied()
                .ok_or_else(|| UrdfError::UnknownLink {
                    joint: joint.name.clone(),
                    role,
                    link: link.to_owned(),
                    line: joint.line,
                })
        };
        let parent = lookup(&joint.parent, "parent")?;
        let child = lookup(&joint.child, "child")?;
        if let Some(first) = parent_joint[child] {
            return Err(UrdfError::MultipleParents {
                link: joint.child.clone(),
                first_joint: joints[first].name.clone(),
                second_joint: joint.name.clone(),
                line: joint.line,
            });
        }
        if let Some(mimic) = &joint.mimic {
            if !joint_lines.contains_key(mimic.joint.as_str()) {
                // Mimic joints are independent coordinates: the target is never used, so
                // a dangling one (alex_psyonic_hands.urdf) is a warning.
                warnings.push(UrdfError::UnknownMimicJoint {
                    joint: joint.name.clone(),
                    mimicked: mimic.joint.clone(),
                    line: joint.line,
                });
            }
        }
        parent_joint[child] = Some(j);
        child_joints[parent].push(j);
        joint_links.push((parent, child));
    }
    find_cycle(&links, &joints, &parent_joint, &joint_links)?;
    let roots: Vec<usize> = (0..links.len())
        .filter(|&l| parent_joint[l].is_none())
        .collect();
    let root = match roots.as_slice() {
        [root] => *root,
        _ => {
            return Err(UrdfError::MultipleRoots {
                roots: roots.iter().map(|&l| links[l].name.clone()).collect(),
                line: roots.get(1).map_or(0, |&l| links[l].line),
            })
        }
    };
    Ok(Urdf {
        name,
        links,
        joints,
        root,
        link_index,
        parent_joint,
        joint_links,
        child_joints,
        warnings,
    })
}

/// Follows parent joints from every link; revisiting a link on the current walk is a cycle.
fn find_cycle(
    links: &[Link],
    joints: &[Joint],
    parent_joint: &[Option<usize>],
    joint_links: &[(usize, usize)],
) -> Result<(), UrdfError> {
    #[derive(Clone, Copy, PartialEq)]
    enum State {
        Unvisited,
        OnWalk,
        Done,
    }
    let mut state = vec![State::Unvisited; links.len()];
    for start in 0..links.len() {
        let mut walk: Vec<usize> = Vec::new();
        let mut link = start;
        loop {
            match state[link] {
                State::Done => break,
                State::OnWalk => {
                    let position = walk.iter().position(|&l| l == link).unwrap_or(0);
                    let cycle_joints: Vec<&str> = walk[position..]
                        .iter()
                        .filter_map(|&l| parent_joint[l].map(|j| joints[j].name.as_str()))
                        .collect();
                    return Err(UrdfError::Cycle {
                        link: links[link].name.clone(),
                        joints: cycle_joints.join(", "),
                        line: parent_joint[link].map_or(links[link].line, |j| joints[j].line),
                    });
                }
                State::Unvisited => {
                    state[link] = State::OnWalk;
                    walk.push(link);
                    match parent_joint[link] {
                        Some(j) => link = joint_links[j].0,
                        None => break,
                    }
                }
            }
        }
        for l in walk {
            state[l] = State::Done;
        }
    }
    Ok(())
}
