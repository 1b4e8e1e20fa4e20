//! Forward kinematics: the base-frame pose of every body frame and of the tip.

use super::chain_model::Configuration;
use super::spatial::Transform;
use crate::Scalar;

/// Base-frame poses of the chain at one configuration.
#[derive(Clone, Debug)]
pub struct Kinematics<S> {
    /// ^0T_i for every body i (its joint frame), base → tip.
    pub bodies: Vec<Transform<S>>,
    /// ^0T_tip.
    pub tip: Transform<S>,
}

impl<S: Scalar> Kinematics<S> {
    /// Pose of the body before joint i (the base for i = 0).
    pub fn parent_of(&self, i: usize) -> Transform<S> {
        match i.checked_sub(1).and_then(|p| self.bodies.get(p)) {
            Some(t) => *t,
            None => Transform::identity(),
        }
    }

    /// Pose of the last body (the base for a chain without joints).
    pub fn last_body(&self) -> Transform<S> {
        self.parent_of(self.bodies.len())
    }
}

/// ^0T_i = ^0T_{i−1} · ^{i−1}T_i(q_i), and ^0T_tip = ^0T_n · ^nT_tip.
pub fn forward_kinematics<S: Scalar>(config: &Configuration<'_, S>) -> Kinematics<S> {
    let mut bodies: Vec<Transform<S>> = Vec::with_capacity(config.dof());
    for (_, local) in config.joints() {
        let pose = match bodies.last() {
            Some(parent) => parent.compose(local),
            None => *local,
        };
        bodies.push(pose);
    }
    let tip = match bodies.last() {
        Some(last) => last.compose(&config.model().tip),
        None => config.model().tip,
    };
    Kinematics { bodies, tip }
}
