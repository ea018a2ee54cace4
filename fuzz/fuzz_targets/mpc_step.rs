//! `mpc::Mpc::step` on the generated hexapod chain (exact variant, default
//! settings) with arbitrary reference windows: NaN, infinities, huge and
//! tiny values, empty and over-long windows. Settings are the defaults
//! but for the mode and the horizon.
//!
//! The input is a byte stream: one byte picks the mode (RTI, SQP, LTI,
//! MRP) and the horizon (the default `N = 40`, or `N = 8`, five times
//! faster per step, so that the fuzzer explores more), then each step reads a window length (0 to `N + 2` rows), a count
//! of rows given (0 to 8) and those rows of six values each; the rest of
//! the window repeats the last given row (or rest, `[0, 0, g, 0, 0, 0]`). The
//! state starts at neutral and follows the commands by `mpc::integrate`,
//! the exact integration of the double integrator that `studies::simulate`
//! uses as the plant.
//!
//! Invariants: `step` never panics; every command is finite and within the
//! acceleration limits; the state stays within the position limits (also
//! between samples) and the velocity limits; an empty window, or one with
//! a non-finite value in its first `N` rows, falls back naming the reason
//! and the first bad row.
#![no_main]

use std::cell::RefCell;

use libfuzzer_sys::fuzz_target;
use mpc::{Chain, FallbackReason, MAX_DOF, Mode, Mpc, Settings, State, Status};

/// Steps per input: enough for the state to reach the limits under full
/// acceleration (hexapod ranges ≤ 0.5 m at ≥ 3 m/s² take ≤ 0.6 s = 12 steps
/// of 0.05 s) and for a plan to be shifted and reused.
const MAX_STEPS: usize = 24;

/// Rows read per window; the rest of the window repeats the last one.
const MAX_GIVEN_ROWS: usize = 8;

/// The MPC on the generated exact hexapod.
type Controller = Mpc<&'static presets::hexapod::exact::CrpChain>;

const MODES: [Mode; 4] = [Mode::Rti, Mode::Sqp, Mode::Lti, Mode::Mrp];

/// Horizons: the default and a short one.
const HORIZONS: [usize; 2] = [40, 8];

/// Values that break arithmetic: non-finite, extreme and signed zeros.
const SPECIAL: [f64; 16] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.0,
    -0.0,
    1e308,
    -1e308,
    f64::MAX,
    f64::MIN_POSITIVE,
    5e-324,
    1e6,
    -1e6,
    1e3,
    -1e3,
    9.81,
    -9.81,
];

/// Neutral reference row: at rest, specific force `+g` along z.
const REST: [f64; 6] = [0.0, 0.0, 9.81, 0.0, 0.0, 0.0];

thread_local! {
    /// One controller per mode and horizon, built once (building the QP
    /// is costly) and reset before every input so that runs are
    /// reproducible.
    static CONTROLLERS: RefCell<Vec<Option<Controller>>> =
        RefCell::new((0..MODES.len() * HORIZONS.len()).map(|_| None).collect());
}

struct Bytes<'a>(&'a [u8]);

impl Bytes<'_> {
    fn byte(&mut self) -> Option<u8> {
        let (&b, rest) = self.0.split_first()?;
        self.0 = rest;
        Some(b)
    }

    /// A tag byte: a special value, eight raw bytes, or a small value in
    /// steps of 1/8 (about ±14) added to the channel's rest value.
    fn value(&mut self, rest: f64) -> Option<f64> {
        let tag = self.byte()?;
        Some(match tag {
            0..=15 => SPECIAL[usize::from(tag)],
            16..=31 => {
                let raw: [u8; 8] = self.0.get(..8)?.try_into().ok()?;
                self.0 = &self.0[8..];
                f64::from_le_bytes(raw)
            }
            _ => rest + (f64::from(tag) - 144.0) / 8.0,
        })
    }

    fn row(&mut self) -> Option<[f64; 6]> {
        let mut row = [0.0; 6];
        for (v, &r) in row.iter_mut().zip(&REST) {
            *v = self.value(r)?;
        }
        Some(row)
    }
}

fuzz_target!(|data: &[u8]| {
    let mut input = Bytes(data);
    let Some(pick) = input.byte() else {
        return;
    };
    let k = usize::from(pick) % (MODES.len() * HORIZONS.len());
    let (mode, horizon) = (MODES[k % MODES.len()], HORIZONS[k / MODES.len()]);
    CONTROLLERS.with(|cell| {
        let mut controllers = cell.borrow_mut();
        let mpc = controllers[k].get_or_insert_with(|| {
            let chain = &presets::hexapod::exact::CHAIN;
            let settings = Settings::builder()
                .mode(mode)
                .horizon(horizon)
                .build()
                .unwrap();
            Mpc::new(chain, settings).unwrap()
        });
        mpc.reset();
        run(mpc, &mut input);
    });
});

fn run(mpc: &mut Controller, input: &mut Bytes<'_>) {
    let horizon = mpc.settings().horizon();
    let dt = mpc.settings().dt();
    let limits = mpc.chain().limits().clone();
    let n = mpc.chain().dof();
    let mut state = State::neutral(n).unwrap();
    let mut window = Vec::with_capacity(horizon + 2);
    for step in 0..MAX_STEPS {
        let Some(len) = input.byte() else {
            return;
        };
        let len = usize::from(len) % (horizon + 3);
        let given = usize::from(input.byte().unwrap_or(0)) % (MAX_GIVEN_ROWS + 1);
        window.clear();
        let mut last = REST;
        for k in 0..len {
            if k < given {
                match input.row() {
                    Some(row) => last = row,
                    None => return,
                }
            }
            window.push(last);
        }
        let cmd = mpc.step(&state, &window);
        let used = &window[..len.min(horizon)];
        let bad_row = used.iter().position(|r| r.iter().any(|v| !v.is_finite()));
        let expected_reason = match (len, bad_row) {
            (0, _) => Some(FallbackReason::EmptyReference),
            (_, Some(sample)) => Some(FallbackReason::NonFiniteReference { sample }),
            _ => None,
        };
        if let Some(reason) = expected_reason {
            assert!(
                matches!(cmd.status(), Status::Fallback { reason: r, .. } if r == reason),
                "step {step}: expected {reason:?}, got {:?}",
                cmd.status()
            );
        }
        let qdd = cmd.qdd();
        assert_eq!(qdd.len(), n);
        let (mut q, mut qd) = ([0.0; MAX_DOF], [0.0; MAX_DOF]);
        for i in 0..n {
            let u = qdd[i];
            assert!(
                u.is_finite() && u >= limits.qdd_min[i] && u <= limits.qdd_max[i],
                "step {step}: qdd[{i}] = {u} outside [{}, {}] ({:?})",
                limits.qdd_min[i],
                limits.qdd_max[i],
                cmd.status()
            );
            let (q0, v0) = (state.q()[i], state.qd()[i]);
            (q[i], qd[i]) = mpc::integrate(q0, v0, u, dt);
            // The continuous position on the step (computed here, not with
            // `mpc::position_range`, to check it independently): the
            // endpoints and, if the velocity changes sign inside the step,
            // the turning point.
            let (mut lo, mut hi) = (q0.min(q[i]), q0.max(q[i]));
            if u != 0.0 && (0.0..dt).contains(&(-v0 / u)) {
                let turn = q0 - 0.5 * v0 * v0 / u;
                (lo, hi) = (lo.min(turn), hi.max(turn));
            }
            assert!(
                lo >= limits.q_min[i] && hi <= limits.q_max[i],
                "step {step}: q[{i}] spans [{lo}, {hi}] outside [{}, {}] ({:?})",
                limits.q_min[i],
                limits.q_max[i],
                cmd.status()
            );
            assert!(
                qd[i] >= limits.qd_min[i] && qd[i] <= limits.qd_max[i],
                "step {step}: qd[{i}] = {} outside [{}, {}] ({:?})",
                qd[i],
                limits.qd_min[i],
                limits.qd_max[i],
                cmd.status()
            );
        }
        state = State::new(&q[..n], &qd[..n]).unwrap();
    }
}
