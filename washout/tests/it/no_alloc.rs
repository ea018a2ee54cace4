//! A washout step allocates nothing after set-up.

use crate::common::{layout, Hexapod, G, REST};
use mpc::{MotionCueing, State};
use testkit::allocations;
use washout::{Washout, WashoutSettings};

/// Counts the allocations of this test binary's threads (the shared
/// test support of every no-allocation test).
#[global_allocator]
static ALLOCATOR: testkit::CountingAllocator = testkit::CountingAllocator;

/// After its first step, a step of the washout (default settings, the
/// test hexapod) on a 40-row window allocates nothing.
#[test]
fn step_allocates_nothing() {
    let window: Vec<[f64; 6]> = (0..40)
        .map(|k| [1.0, 2.0 * (0.1 * k as f64).sin(), G, 0.0, 0.0, 0.2])
        .collect();
    let mut washout = Washout::new(&Hexapod::crp(), &layout(), WashoutSettings::default()).unwrap();
    let state = State::neutral(6).unwrap();
    washout.step(&state, &[REST]);
    assert_eq!(allocations(|| washout.step(&state, &window)).0, 0);
}
