//! The multi-task controller's state through serde (CBOR): a snapshot restored into a
//! fresh controller continues bit for bit, and a snapshot that does not fit the
//! controller (another hierarchy, non-finite or wrong-length values) is refused by name
//! with nothing changed.

mod hierarchy_common;

use control::{ControlError, MultiTaskController, MultiTaskParams, MultiTaskState};
use hierarchy_common::{pose, position, posture, spec};

const N: usize = robots::spatial_tree::DOF;

type Tree = MultiTaskController<robots::spatial_tree::Model, N, { robots::spatial_tree::FRAMES }>;

fn controller(levels: usize) -> Tree {
    let mut tasks = vec![
        vec![("tip_1", pose(0, [true; 6]))],
        vec![("tip_2", position(1, [true; 3]))],
        vec![("posture", posture(&(0..N).collect::<Vec<_>>()))],
    ];
    tasks.truncate(levels);
    let mut controller = MultiTaskController::new(
        robots::spatial_tree::Model,
        spec(tasks),
        MultiTaskParams {
            tau_rate_max: [1e3; N],
            ..MultiTaskParams::unlimited(levels)
        },
    )
    .expect("valid hierarchy");
    controller.references_mut()[0].position = [0.3, 0.1, 0.4];
    controller
}

fn encode<T: serde::Serialize>(value: &T) -> Vec<u8> {
    let mut bytes = Vec::new();
    ciborium::into_writer(value, &mut bytes).expect("encode");
    bytes
}

fn decode(bytes: &[u8]) -> Result<MultiTaskState<N>, String> {
    ciborium::from_reader(bytes).map_err(|error| error.to_string())
}

/// Steps 1 ms with a configuration moving along a fixed path.
fn run(controller: &mut Tree, steps: usize) -> Vec<[u64; N]> {
    let mut out = controller.new_outputs();
    (0..steps)
        .map(|k| {
            let q: [f64; N] = std::array::from_fn(|i| 0.2 * (i as f64 + 1e-2 * k as f64).sin());
            let _ = controller.step(1e-3, &q, &[0.1; N], &mut out);
            out.tau.map(f64::to_bits)
        })
        .collect()
}

#[test]
fn a_deserialized_state_continues_bit_for_bit() {
    let mut original = controller(3);
    run(&mut original, 40);
    let bytes = encode(&original.state());
    let state = decode(&bytes).expect("decode");
    assert_eq!(state, original.state());
    let mut restored = controller(3);
    restored
        .restore(&state)
        .expect("a state of the same hierarchy");
    let mut fresh = controller(3);
    let expected = run(&mut original, 30);
    assert_eq!(run(&mut restored, 30), expected);
    // Without the state the continuation differs (the test can fail).
    assert_ne!(run(&mut fresh, 30), expected);
    // state_into gives the same snapshot as state.
    let mut into = controller(1).state();
    original.state_into(&mut into);
    assert_eq!(into, original.state());
}

#[test]
fn states_that_do_not_fit_are_refused_by_name_and_change_nothing() {
    let mut two_levels = controller(2);
    run(&mut two_levels, 5);
    let mut three_levels = controller(3);
    run(&mut three_levels, 5);
    let before = three_levels.state();
    let error = three_levels
        .restore(&two_levels.state())
        .expect_err("another hierarchy's state");
    assert!(
        matches!(
            error,
            ControlError::StateLength {
                field: "sigma_direction",
                ..
            }
        ),
        "{error}"
    );
    assert_eq!(
        three_levels.state(),
        before,
        "a refused state changed the controller"
    );

    let record = control::MultiTaskStateRecord::from(before.clone());
    let mut short = record.clone();
    short
        .previous_tau
        .as_mut()
        .expect("a torque after steps")
        .truncate(N - 1);
    let error = decode(&encode(&short)).expect_err("a short torque");
    assert!(
        error.contains("`previous_tau` has 13 values, expected 14"),
        "{error}"
    );
    let mut nan = record.clone();
    nan.sigma_direction[3] = f64::NAN;
    let error = decode(&encode(&nan)).expect_err("a NaN direction");
    assert!(error.contains("`sigma_direction` is not finite"), "{error}");
    let mut flags = record;
    flags.sigma_warm.pop();
    let state = decode(&encode(&flags)).expect("the flags' count is checked by restore");
    let error = three_levels.restore(&state).expect_err("one flag short");
    assert!(
        error
            .to_string()
            .contains("`sigma_warm` has 2 values, expected 3"),
        "{error}"
    );
    assert_eq!(three_levels.state(), before);
}
