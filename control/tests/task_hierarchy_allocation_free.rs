//! The multi-task control step allocates nothing: every heap allocation made on the test's
//! thread is counted (a test binary has one global allocator; the test harness's own
//! threads may allocate meanwhile and are not counted), and 1000 steps of a five-level
//! hierarchy on the spatial tree — regular, damped (a conflicting level) and failing
//! (NaN input) — make none.

mod hierarchy_common;

use control::{MultiTaskController, MultiTaskParams};
use hierarchy_common::{orientation, pose, position, posture, spec};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

struct CountingAllocator;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Whether allocations on this thread are counted (const-initialised: no allocation).
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

fn count() {
    if COUNTING.try_with(Cell::get).unwrap_or(false) {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
    }
}

// SAFETY: forwards every request unchanged to the system allocator; the counter is an
// atomic and allocates nothing.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: the caller's GlobalAlloc::alloc contract is passed on unchanged.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: the caller's GlobalAlloc::realloc contract is passed on unchanged.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn the_step_allocates_nothing_also_when_damped_or_failing() {
    let hierarchy = spec(vec![
        vec![("tip_1", pose(0, [true; 6]))],
        vec![
            ("tip_2", position(1, [true; 3])),
            ("tip_3_orientation", orientation(2, [true; 3])),
        ],
        vec![("tip_3", pose(2, [true; 6]))],
        vec![("trunk", posture(&[0, 1]))],
        vec![("posture", posture(&(0..14).collect::<Vec<_>>()))],
    ]);
    let mut controller = MultiTaskController::new(
        robots::spatial_tree::Model,
        hierarchy,
        MultiTaskParams {
            tau_max: [50.0; 14],
            tau_rate_max: [1e4; 14],
            ..MultiTaskParams::unlimited(5)
        },
    )
    .expect("valid hierarchy");
    let mut out = controller.new_outputs();
    let mut q: [f64; 14] = std::array::from_fn(|i| 0.2 * (i as f64).sin());
    let dq = [0.1; 14];
    controller.references_mut()[0].position = [0.3, 0.1, 0.4];
    // Warm up (first steps may touch lazily initialised state of the standard library).
    controller.step(1e-3, &q, &dq, &mut out).expect("step");
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    COUNTING.with(|counting| counting.set(true));
    let mut damped = 0;
    for k in 0..1000 {
        q[k % 14] += 1e-3;
        let nan = k % 100 == 7;
        let input = if nan { [f64::NAN; 14] } else { q };
        let result = controller.step(1e-3, &input, &dq, &mut out);
        assert_eq!(result.is_err(), nan);
        damped += usize::from(out.levels[2].damping_squared > 0.0);
    }
    COUNTING.with(|counting| counting.set(false));
    let allocations = ALLOCATIONS.load(Ordering::Relaxed) - before;
    assert_eq!(allocations, 0, "{allocations} allocations in 1000 steps");
    assert!(damped > 0, "the conflicting level 3 must have been damped");
}
