//! Robustness: bad inputs give an error status and finite outputs (never NaN torques),
//! non-unit quaternions are normalised, and the control step never allocates.

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use common::planar_chain::four_link;
use control::{ControlError, Controller, Inputs, Law, Outputs, Params, ReferenceKind};

/// Counts the allocations of each thread (tests run in parallel threads).
struct CountingAllocator;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn allocations_on_this_thread() -> usize {
    ALLOCATIONS.with(|count| count.get())
}

// SAFETY: forwards every request unchanged to the system allocator, which upholds the
// GlobalAlloc contract; counting touches only a thread-local Cell.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|count| count.set(count.get() + 1));
        // SAFETY: the caller's GlobalAlloc::alloc contract (non-zero size) is passed on.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this layout (via `alloc` above).
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn good_input() -> Inputs<4> {
    Inputs {
        q: [0.5, 0.9, 0.7, 0.6],
        dq: [0.1, -0.2, 0.3, 0.0],
        p_d: [0.3, 0.6, 0.0],
        quat_d: [0.9, 0.0, 0.0, 0.3],
        ..Inputs::default()
    }
}

fn pose_params(law: Law) -> Params<4> {
    Params {
        law,
        axis_mask: [true, true, false, false, false, true],
        ..Params::default()
    }
}

#[test]
fn non_finite_and_zero_quaternion_inputs_are_errors_with_finite_outputs() {
    let mut controller = Controller::new(
        four_link(),
        pose_params(Law::OperationalSpaceInverseDynamics),
    )
    .expect("valid");
    let mut out = Outputs::default();
    controller
        .step(0.0, 1e-3, &good_input(), &mut out)
        .expect("good step");
    let held = out.tau;
    let cases: [(Inputs<4>, ControlError); 4] = [
        (
            Inputs {
                q: [f64::NAN, 0.9, 0.7, 0.6],
                ..good_input()
            },
            ControlError::NonFiniteInput("q"),
        ),
        (
            Inputs {
                dq: [0.0, f64::INFINITY, 0.0, 0.0],
                ..good_input()
            },
            ControlError::NonFiniteInput("dq"),
        ),
        (
            Inputs {
                quat_d: [0.0; 4],
                ..good_input()
            },
            ControlError::ZeroQuaternion("quat_d"),
        ),
        (
            Inputs {
                a_d: [0.0, 0.0, f64::NAN, 0.0, 0.0, 0.0],
                ..good_input()
            },
            ControlError::NonFiniteInput("a_d"),
        ),
    ];
    for (input, expected) in cases {
        let result = controller.step(1e-3, 1e-3, &input, &mut out);
        assert_eq!(result, Err(expected));
        assert_eq!(out.status, expected.status_code());
        assert_ne!(out.status, 0);
        assert_eq!(out.tau, held, "torque must be held on error");
    }
    assert_eq!(
        controller.step(1e-3, 0.0, &good_input(), &mut out),
        Err(ControlError::InvalidTimeStep(0.0))
    );
    controller
        .step(2e-3, 1e-3, &good_input(), &mut out)
        .expect("recovers");
    assert_eq!(out.status, 0);
}

#[test]
fn non_unit_quaternion_is_normalised() {
    let params = pose_params(Law::OperationalSpaceInverseDynamics);
    let mut unit = Controller::new(four_link(), params).expect("valid");
    let mut scaled = Controller::new(four_link(), params).expect("valid");
    let input = good_input();
    let norm = (0.9f64 * 0.9 + 0.3 * 0.3).sqrt();
    let unit_input = Inputs {
        quat_d: [0.9 / norm, 0.0, 0.0, 0.3 / norm],
        ..input
    };
    let (mut a, mut b) = (Outputs::default(), Outputs::default());
    unit.step(0.0, 1e-3, &unit_input, &mut a).expect("step");
    scaled.step(0.0, 1e-3, &input, &mut b).expect("step");
    for i in 0..4 {
        assert!((a.tau[i] - b.tau[i]).abs() <= 1e-12 * a.tau[i].abs().max(1.0));
    }
}

#[test]
fn control_step_does_not_allocate_for_any_law_or_reference() {
    let laws = [
        Law::JointPdGravity,
        Law::JointComputedTorque,
        Law::CartesianPdGravity,
        Law::CartesianPdJointDamping,
        Law::OperationalSpaceInverseDynamics,
        Law::ResolvedAcceleration,
    ];
    let references = [
        ReferenceKind::External,
        ReferenceKind::MinimumJerk,
        ReferenceKind::Circle,
        ReferenceKind::FigureEight,
    ];
    let mut controllers = Vec::new();
    for law in laws {
        for reference in references {
            let params = Params {
                reference,
                tau_rate_max: [500.0; 4],
                joint_limit_gain: 10.0,
                ..pose_params(law)
            };
            controllers.push(Controller::new(four_link(), params).expect("valid"));
        }
    }
    let mut out = Outputs::default();
    let input = good_input();
    let bad = Inputs {
        q: [f64::NAN; 4],
        ..input
    };
    // Self-check: the counter does see allocations on this thread.
    let probe = allocations_on_this_thread();
    let boxed = std::hint::black_box(Box::new(1u8));
    assert!(allocations_on_this_thread() > probe);
    drop(boxed);
    let before = allocations_on_this_thread();
    let mut failures = 0;
    for controller in controllers.iter_mut() {
        for k in 0..5 {
            if controller
                .step(k as f64 * 1e-3, 1e-3, &input, &mut out)
                .is_err()
            {
                failures += 1;
            }
            if controller
                .step(k as f64 * 1e-3, 1e-3, &bad, &mut out)
                .is_ok()
            {
                failures += 1;
            }
        }
    }
    let after = allocations_on_this_thread();
    assert_eq!(failures, 0);
    assert_eq!(after - before, 0, "the control step allocated");
}

#[test]
fn restored_state_continues_bit_for_bit() {
    let params = Params {
        reference: ReferenceKind::MinimumJerk,
        ref_p: [0.4, 0.5, 0.0],
        tau_rate_max: [200.0; 4],
        ..pose_params(Law::OperationalSpaceInverseDynamics)
    };
    let mut original = Controller::new(four_link(), params).expect("valid");
    let mut out = Outputs::default();
    let mut input = good_input();
    for k in 0..20 {
        input.q[0] += 1e-3 * k as f64;
        original
            .step(k as f64 * 1e-3, 1e-3, &input, &mut out)
            .expect("step");
    }
    // Snapshot, serialize (CBOR through serde), read back and restore into a fresh controller.
    let mut bytes = Vec::new();
    ciborium::into_writer(&original.state(), &mut bytes).expect("encode");
    let state: control::ControllerState<4> = ciborium::from_reader(&bytes[..]).expect("decode");
    assert_eq!(state, original.state());
    let mut restored = Controller::new(four_link(), params).expect("valid");
    restored.restore(&state);
    let (mut a, mut b) = (Outputs::default(), Outputs::default());
    for k in 20..40 {
        input.q[1] -= 2e-3;
        original
            .step(k as f64 * 1e-3, 1e-3, &input, &mut a)
            .expect("step");
        restored
            .step(k as f64 * 1e-3, 1e-3, &input, &mut b)
            .expect("step");
        assert_eq!(a, b, "step {k}");
    }
    // A fresh controller without the state does differ (the test can fail).
    let mut fresh = Controller::new(four_link(), params).expect("valid");
    fresh.step(0.04, 1e-3, &input, &mut b).expect("step");
    assert_ne!(a.p_ref, b.p_ref);
    // A saved state of the wrong length or with a non-finite value is refused, naming it.
    let record = control::ControllerStateRecord::from(original.state());
    let decode = |record: &control::ControllerStateRecord| {
        let mut bytes = Vec::new();
        ciborium::into_writer(record, &mut bytes).expect("encode");
        ciborium::from_reader::<control::ControllerState<4>, _>(&bytes[..])
            .map_err(|error| error.to_string())
    };
    assert!(decode(&record).is_ok());
    let mut short = record.clone();
    short
        .previous_tau
        .as_mut()
        .expect("a torque after steps")
        .pop();
    let error = decode(&short).expect_err("a short torque");
    assert!(
        error.contains("`previous_tau` has 3 values, expected 4"),
        "{error}"
    );
    let mut nan = record.clone();
    nan.posture.as_mut().expect("a posture after steps")[2] = f64::NAN;
    let error = decode(&nan).expect_err("a NaN posture");
    assert!(error.contains("`posture` is not finite"), "{error}");
    let mut infinite_motion = record;
    infinite_motion.motion.as_mut().expect("a motion").time = f64::INFINITY;
    let error = decode(&infinite_motion).expect_err("an infinite start time");
    assert!(error.contains("`motion.time` is not finite"), "{error}");
}
