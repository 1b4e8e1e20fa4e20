//! The model's hot path (evaluation on input change, fmi2DoStep) allocates nothing:
//! counted with a global allocator around calls of the `FmuModel` hooks.

use fmu::FmuModel;
use fmu_controller::controller_model::controller_variables;
use fmu_controller::ControllerModel;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct CountingAllocator;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator, only counting calls.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: the caller's GlobalAlloc::alloc contract is passed on unchanged.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System` with this layout (via `alloc`/`realloc` here).
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: the caller's GlobalAlloc::realloc contract is passed on unchanged.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

#[test]
fn evaluation_and_step_do_not_allocate() {
    let v = controller_variables();
    let mut values = ControllerModel::variables().start_values();
    let home = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    values.reals_mut(v.q).copy_from_slice(&home);
    values.reals_mut(v.p_d).copy_from_slice(&[0.35, 0.05, 0.45]);
    values
        .reals_mut(v.quat_d)
        .copy_from_slice(&[0.0, 1.0, 0.0, 0.0]);
    let mut model = ControllerModel::new();
    model.initialize(&mut values).expect("initialize");
    model.do_step(&mut values, 0.0, 1e-3).expect("first step");
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    for k in 1..200 {
        values.reals_mut(v.dq)[2] = 1e-3 * k as f64;
        model.calculate_outputs(&mut values).expect("evaluate");
        model
            .do_step(&mut values, k as f64 * 1e-3, 1e-3)
            .expect("step");
    }
    let allocations = ALLOCATIONS.load(Ordering::Relaxed) - before;
    assert_eq!(
        allocations, 0,
        "{allocations} allocations in 199 evaluations + steps"
    );
    assert!(values.reals(v.tau).iter().any(|t| *t != 0.0));
}
