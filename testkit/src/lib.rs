//! Test support shared by the workspace's crates (a dev-dependency only):
//! the counting allocator and the seeded generator of test inputs,
//! [`SplitMix64`].
//!
//! [`CountingAllocator`] counts the allocations of the current thread while
//! [`allocations`] runs a closure, so that the no-allocation tests of the
//! chain, the tape, the MPC and the C library measure one rule one way.
//! A test binary installs it once:
//!
//! ```
//! #[global_allocator]
//! static ALLOCATOR: testkit::CountingAllocator = testkit::CountingAllocator;
//!
//! let (count, v) = testkit::allocations(|| vec![1u8; 8]);
//! assert_eq!((count, v.len()), (1, 8));
//! assert_eq!(testkit::allocations(|| 1 + 1).0, 0);
//! ```
#![warn(missing_docs)]

mod rng;

pub use rng::SplitMix64;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// The system allocator, counting the allocations, zeroed allocations and
/// reallocations made on the current thread while [`allocations`] runs
/// there (other test threads are not counted; frees are not counted).
pub struct CountingAllocator;

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

fn note() {
    // `try_with`: the thread-locals may be gone while a thread exits.
    if COUNTING.try_with(Cell::get).unwrap_or(false) {
        let _ = COUNT.try_with(|c| c.set(c.get() + 1));
    }
}

// SAFETY: forwards every call to `System`; the counters are const-initialised
// thread-local `Cell`s, which never allocate.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note();
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note();
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

/// The allocations `f` makes on this thread, and its result. Counts only
/// where [`CountingAllocator`] is the binary's global allocator (else 0).
pub fn allocations<T>(f: impl FnOnce() -> T) -> (usize, T) {
    COUNT.with(|c| c.set(0));
    COUNTING.with(|c| c.set(true));
    let out = f();
    COUNTING.with(|c| c.set(false));
    (COUNT.with(Cell::get), out)
}
