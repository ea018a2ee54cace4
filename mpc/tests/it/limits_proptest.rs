//! Property: for random and extreme references (specific force up to
//! 50 m/s², body rates up to 5 rad/s, NaN and infinite bursts), no mode and
//! not the washout baseline ever leaves the limits, and every window with a
//! non-finite row within the horizon falls back naming that row.

use crate::common;

use common::{Hexapod, REST};
use mpc::{FallbackReason, Mode, Mpc, Settings, State, Status};
use proptest::prelude::*;
use studies::{simulate, Simulation};
use washout::{Washout, WashoutSettings};

const DT: f64 = 0.05;
const HORIZON: usize = 20;
const STEPS: usize = 80;

/// One component of a reference channel.
#[derive(Clone, Debug)]
struct Segment {
    channel: usize,
    amplitude: f64,
    frequency: f64,
    shape: u8,
    start: f64,
}

fn segment() -> impl Strategy<Value = Segment> {
    (
        0..6usize,
        -1.0..1.0f64,
        0.1..8.0f64,
        0..4u8,
        0.0..4.0f64,
        any::<bool>(),
    )
        .prop_map(|(channel, a, frequency, shape, start, extreme)| {
            // Forces up to ±50 m/s², rates up to ±5 rad/s; half the cases at
            // the extreme itself.
            let scale = if channel < 3 { 50.0 } else { 5.0 };
            let amplitude = if extreme {
                scale * a.signum()
            } else {
                scale * a
            };
            Segment {
                channel,
                amplitude,
                frequency,
                shape,
                start,
            }
        })
}

fn build(segments: &[Segment], burst: (usize, usize, usize, bool)) -> Vec<[f64; 6]> {
    let mut refs = vec![REST; STEPS];
    for (k, row) in refs.iter_mut().enumerate() {
        let t = k as f64 * DT;
        for s in segments {
            let phase = s.frequency * (t - s.start);
            row[s.channel] += match s.shape {
                0 if t >= s.start => s.amplitude,
                1 => s.amplitude * phase.sin(),
                2 => s.amplitude * phase.sin().signum(),
                3 if (k * 7919 + s.channel) % 5 == 0 => s.amplitude,
                _ => 0.0,
            };
        }
    }
    let (start, len, channel, infinite) = burst;
    for row in refs.iter_mut().skip(start).take(len) {
        row[channel] = if infinite { f64::INFINITY } else { f64::NAN };
    }
    refs
}

/// No limit is ever violated, and at each step whose window's first
/// `HORIZON` rows hold a non-finite value, the status names the first one.
fn check(sim: &Simulation, refs: &[[f64; 6]], horizon: usize) {
    let m = sim.metrics();
    assert_eq!(m.limit_violations, 0, "workspace use {:?}", m.workspace_use);
    for (k, record) in sim.records().iter().enumerate() {
        let bad = refs[k..(k + horizon).min(refs.len())]
            .iter()
            .position(|r| r.iter().any(|x| !x.is_finite()));
        if let Some(sample) = bad {
            assert!(
                matches!(
                    record.status,
                    Status::Fallback { reason: FallbackReason::NonFiniteReference { sample: s }, .. } if s == sample
                ),
                "step {k}: {:?}",
                record.status
            );
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    #[test]
    fn never_leaves_limits(
        segments in prop::collection::vec(segment(), 1..6),
        burst in (0..STEPS, 0..12usize, 0..6usize, any::<bool>()),
        mode in prop::sample::select(vec![Mode::Rti, Mode::Lti, Mode::Mrp]),
    ) {
        let refs = build(&segments, burst);
        let chain = Hexapod::crp();
        let settings = Settings::builder().horizon(HORIZON).mode(mode).build().unwrap();
        let mut mpc = Mpc::new(&chain, settings).unwrap();
        let neutral = State::neutral(6).unwrap();
        check(&simulate(&chain, &mut mpc, &refs, &neutral), &refs, HORIZON);
        let mut washout = Washout::new(&chain, &common::layout(), WashoutSettings::default()).unwrap();
        check(&simulate(&chain, &mut washout, &refs, &neutral), &refs, 1);
    }
}
