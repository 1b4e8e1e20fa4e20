//! The process's global allocator for the leak and soak tests: the system allocator,
//! counting the live heap bytes (allocations minus deallocations) in [`LIVE_BYTES`].
//! Included with `#[path]` by the tests that install it, since a test binary has one
//! global allocator.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicIsize, Ordering};

pub struct CountingAllocator;

/// Live heap bytes of the process (allocations minus deallocations).
pub static LIVE_BYTES: AtomicIsize = AtomicIsize::new(0);

/// The live heap bytes now.
pub fn live_bytes() -> isize {
    LIVE_BYTES.load(Ordering::Relaxed)
}

// SAFETY: forwards every request unchanged to the system allocator; the counter is an
// atomic and allocates nothing.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        LIVE_BYTES.fetch_add(layout.size() as isize, Ordering::Relaxed);
        // SAFETY: the caller's GlobalAlloc::alloc contract is passed on unchanged.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        LIVE_BYTES.fetch_sub(layout.size() as isize, Ordering::Relaxed);
        // SAFETY: `ptr` came from `System` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        LIVE_BYTES.fetch_add(
            new_size as isize - layout.size() as isize,
            Ordering::Relaxed,
        );
        // SAFETY: the caller's GlobalAlloc::realloc contract is passed on unchanged.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}
