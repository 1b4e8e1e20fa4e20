//! Forward kinematics: the base-frame pose of every body frame and of every task frame.

use super::chain_model::Configuration;
use super::spatial::Transform;
use crate::Scalar;

/// Base-frame poses of the tree at one configuration.
#[derive(Clone, Debug)]
pub struct Kinematics<S> {
    /// ^0T_i for every body i (its joint frame), depth-first.
    pub bodies: Vec<Transform<S>>,
    /// ^0T_f for every task frame f.
    pub frames: Vec<Transform<S>>,
}

impl<S: Scalar> Kinematics<S> {
    /// Pose of `body` (the base, identity, for `None`).
    pub fn body(&self, body: Option<usize>) -> Transform<S> {
        match body.and_then(|b| self.bodies.get(b)) {
            Some(t) => *t,
            None => Transform::identity(),
        }
    }
}

/// ^0T_i = ^0T_λ(i) · ^λ(i)T_i(q_i) with λ(i) the parent, and ^0T_f = ^0T_b(f) · ^bT_f.
pub fn forward_kinematics<S: Scalar>(config: &Configuration<'_, S>) -> Kinematics<S> {
    let mut bodies: Vec<Transform<S>> = Vec::with_capacity(config.dof());
    for (joint, local) in config.joints() {
        S::section(|| format!("body {}: base-frame pose", joint.body_name));
        let pose = match joint.parent.and_then(|p| bodies.get(p)) {
            Some(parent) => parent.compose(local),
            None => *local,
        };
        bodies.push(pose);
    }
    let frames = config
        .model()
        .frames
        .iter()
        .inspect(|_| S::section(|| "task frames: base-frame pose".to_owned()))
        .map(|frame| match frame.body.and_then(|b| bodies.get(b)) {
            Some(body) => body.compose(&frame.offset),
            None => frame.offset,
        })
        .collect();
    Kinematics { bodies, frames }
}
