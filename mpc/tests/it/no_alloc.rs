//! `step` allocates nothing of its own after set-up; the only allocation
//! is Clarabel's, one per QP solve, measured here on a bare Clarabel
//! problem.
//!
//! Where Clarabel 0.11.1 allocates: `DefaultInfo::reset` (info.rs:92) calls
//! `Timers::reset_timer("solve")`, which clears the children of the
//! "solve" timer; the first `timeit!` inside the "IP iteration" timer
//! (`SubTimersMap::start_subtimer`, timers.rs:82) then allocates a fresh
//! hash table (404 bytes) and the previous one is freed. No setting turns
//! the timers off, so every `solve()` makes exactly this one allocation,
//! whatever the problem size or iteration count (the very first solve of a
//! solver makes one more, growing the root timer map).

use crate::common;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, SupportedConeT};
use common::{advance, Hexapod, G};
use mpc::{CueObjective, Mode, Mpc, Settings, State, Status};
use testkit::allocations;

/// Counts the allocations of this test binary's threads (the shared
/// test support of every no-allocation test).
#[global_allocator]
static ALLOCATOR: testkit::CountingAllocator = testkit::CountingAllocator;

/// Allocations of the first and of a later `solve()` of a small QP with
/// the MPC's solver settings (presolve off, zeros kept, no printing).
fn clarabel_allocations_per_solve() -> (usize, usize) {
    // min x² + y² − x  s.t.  x + y ≤ 1, ‖(x, y)‖ ≤ 2.
    let p = CscMatrix::new(2, 2, vec![0, 1, 2], vec![0, 1], vec![2.0, 2.0]);
    let a = CscMatrix::new(
        3,
        2,
        vec![0, 2, 4],
        vec![0, 1, 0, 2],
        vec![1.0, -1.0, 1.0, -1.0],
    );
    let cones = [
        SupportedConeT::NonnegativeConeT(1),
        SupportedConeT::SecondOrderConeT(2),
    ];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .presolve_enable(false)
        .iterative_refinement_enable(false)
        .build()
        .unwrap();
    let mut solver =
        DefaultSolver::new(&p, &[-1.0, 0.0], &a, &[1.0, 2.0, 0.0], &cones, settings).unwrap();
    let first = allocations(|| solver.solve()).0;
    (first, allocations(|| solver.solve()).0)
}

/// In every mode, and with the perceived objective (its vestibular states
/// carried and written in place), each step allocates exactly Clarabel's
/// per-solve count times its QP solves; fallback steps without a solve
/// allocate nothing.
#[test]
fn step_allocates_only_inside_the_solver() {
    let (first, per_solve) = clarabel_allocations_per_solve();
    println!("Clarabel allocations: first solve {first}, later solves {per_solve}");
    assert!(
        per_solve <= 1,
        "Clarabel now allocates {per_solve} times per solve"
    );
    let window: Vec<[f64; 6]> = (0..40)
        .map(|k| [1.0, 2.0 * (0.1 * k as f64).sin(), G, 0.0, 0.0, 0.2])
        .collect();
    let cases = [
        (Mode::Rti, CueObjective::Physical),
        (Mode::Lti, CueObjective::Physical),
        (Mode::Mrp, CueObjective::Physical),
        (Mode::Sqp, CueObjective::Physical),
        (Mode::Rti, CueObjective::Perceived),
    ];
    for (mode, objective) in cases {
        let settings = Settings::builder()
            .mode(mode)
            .objective(objective)
            .solver(mpc::Solver::Clarabel)
            .build()
            .unwrap();
        let mut mpc = Mpc::new(Hexapod::crp(), settings).unwrap();
        let mut state = State::neutral(6).unwrap();
        for k in 0..8 {
            let (count, cmd) = allocations(|| mpc.step(&state, &window[k..]));
            assert!(!cmd.status().is_fallback(), "{mode:?}");
            let solves = cmd.qp_solves() as usize;
            assert!(solves > 0, "{mode:?} step {k}");
            // The first solve of a solver also grows its root timer map.
            let expected = match k {
                0 => first + per_solve * (solves - 1),
                _ => per_solve * solves,
            };
            assert_eq!(count, expected, "{mode:?} step {k}");
            state = advance(&state, cmd.qdd(), 0.05);
        }
        let mut bad = window.clone();
        bad[3][0] = f64::NAN;
        let (count, cmd) = allocations(|| mpc.step(&state, &bad));
        assert!(matches!(cmd.status(), Status::Fallback { .. }));
        assert_eq!(count, 0, "{mode:?} fallback");
    }
}

/// With a hexapod geometry (moog-class, leg rows in the QP: their values
/// are written in place each step), a step still allocates only Clarabel's
/// per-solve count, in RTI and SQP (which re-linearises the legs per QP).
#[test]
fn step_with_leg_rows_allocates_only_inside_clarabel() {
    let (first, per_solve) = clarabel_allocations_per_solve();
    let chain = presets::chain(
        kinematics_gen::Preset::MoogClass.name(),
        kinematics_gen::Variant::Exact.name(),
    )
    .expect("a generated preset");
    assert!(chain.legs().is_some());
    let window: Vec<[f64; 6]> = (0..60)
        .map(|k| [3.0, 3.0 * (0.2 * k as f64).sin(), G, 0.3, 0.0, 0.3])
        .collect();
    for mode in [Mode::Rti, Mode::Sqp] {
        let settings = Settings::builder()
            .mode(mode)
            .solver(mpc::Solver::Clarabel)
            .build()
            .unwrap();
        assert!(settings.leg_rows());
        let mut mpc = Mpc::new(chain, settings).unwrap();
        let mut state = State::neutral(6).unwrap();
        for k in 0..15 {
            let (count, cmd) = allocations(|| mpc.step(&state, &window[k..]));
            let solves = cmd.qp_solves() as usize;
            let expected = if k == 0 {
                first + per_solve * (solves - 1)
            } else {
                per_solve * solves
            };
            assert_eq!(count, expected, "{mode:?} step {k}");
            state = advance(&state, cmd.qdd(), 0.05);
        }
    }
}

/// With the Riccati solver a step allocates nothing at all, legs
/// included, in RTI and SQP and with the perceived objective (from the
/// first step: everything is set up in `Mpc::new`).
#[test]
fn riccati_step_with_leg_rows_allocates_nothing() {
    let chain = presets::chain(
        kinematics_gen::Preset::MoogClass.name(),
        kinematics_gen::Variant::Exact.name(),
    )
    .expect("a generated preset");
    let window: Vec<[f64; 6]> = (0..60)
        .map(|k| [3.0, 3.0 * (0.2 * k as f64).sin(), G, 0.3, 0.0, 0.3])
        .collect();
    for (mode, objective) in [
        (Mode::Rti, CueObjective::Physical),
        (Mode::Sqp, CueObjective::Physical),
        (Mode::Rti, CueObjective::Perceived),
    ] {
        let settings = Settings::builder()
            .mode(mode)
            .objective(objective)
            .solver(mpc::Solver::Riccati)
            .build()
            .unwrap();
        let mut mpc = Mpc::new(chain, settings).unwrap();
        let mut state = State::neutral(6).unwrap();
        for k in 0..15 {
            let (count, cmd) = allocations(|| mpc.step(&state, &window[k..]));
            assert_eq!(
                cmd.status(),
                Status::Solved,
                "{mode:?} {objective:?} step {k}"
            );
            assert_eq!(count, 0, "{mode:?} {objective:?} step {k}");
            state = advance(&state, cmd.qdd(), 0.05);
        }
    }
}

/// The caller's side of [`mpc::Pipelined::step`] (waiting for the worker,
/// checking its command, handing over the next job) allocates nothing; the
/// worker's steps are the MPC's, counted above.
#[test]
fn pipelined_step_allocates_nothing_on_the_caller() {
    let settings = Settings::builder().horizon(20).build().unwrap();
    let mut pipelined = mpc::Pipelined::new(Mpc::new(Hexapod::crp(), settings).unwrap()).unwrap();
    let window: Vec<[f64; 6]> = (0..60)
        .map(|k| [1.0, 2.0 * (0.1 * k as f64).sin(), G, 0.0, 0.0, 0.2])
        .collect();
    let mut state = State::neutral(6).unwrap();
    for k in 0..30 {
        let (count, cmd) = allocations(|| pipelined.step(&state, &window[k..]));
        assert!(!cmd.status().is_fallback(), "step {k}");
        if k > 0 {
            assert_eq!(count, 0, "step {k}");
        }
        state = advance(&state, cmd.qdd(), 0.05);
    }
}
