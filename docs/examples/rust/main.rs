//! A Rust program using the generated `arm7-model` crate through `robot_model::RobotModel`.
//! Cargo.toml: `arm7-model = { path = "…/arm7" }` and `robot-model = { path = "…/codegen/robot-model" }`.
use robot_model::{RobotModel, Terms};

fn main() {
    let q = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7];
    let dq = [0.0; arm7_model::DOF];
    let mut terms = Terms::<{ arm7_model::DOF }>::default();
    arm7_model::Model.terms(&q, &dq, &mut terms);
    for torque in terms.gravity {
        println!("{torque:?}");
    }
}
