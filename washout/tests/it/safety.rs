//! Property: whatever its tuning and input, the washout never commands
//! motion outside the workspace (boxes and, with a hexapod geometry, the
//! legs) on any preset. References are steps, ramps, sines and noise up to
//! a vehicle's extremes on every channel; the tuning is the shipped one or
//! drawn over the whole search range of `tune_washout`. Every refused
//! command is a counted fallback.

use kinematics_gen::{Preset, Variant};
use mpc::State;
use proptest::prelude::*;
use studies::simulate;
use washout::{Washout, WashoutSettings};

use crate::common::REST;
use crate::global_washout;

const DT: f64 = 0.05;
const STEPS: usize = 200;

/// Per channel, the largest magnitude a vehicle reaches: 1.2 g
/// horizontally, ±5 m/s² vertically, 0.5 rad/s roll and pitch, 1.5 rad/s
/// yaw.
const EXTREME: [f64; 6] = [11.8, 11.8, 5.0, 0.5, 0.5, 1.5];

/// One component of a reference channel.
#[derive(Clone, Debug)]
struct Segment {
    channel: usize,
    /// Fraction of the channel's extreme, `[-1, 1]`.
    amplitude: f64,
    /// rad/s for a sine, 1/s for a ramp.
    rate: f64,
    shape: u8,
    start: f64,
    seed: u64,
}

fn segment() -> impl Strategy<Value = Segment> {
    (
        0..6usize,
        -1.0..1.0f64,
        0.1..8.0f64,
        0..4u8,
        0.0..8.0f64,
        any::<u64>(),
        any::<bool>(),
    )
        .prop_map(|(channel, a, rate, shape, start, seed, extreme)| Segment {
            channel,
            amplitude: if extreme { a.signum() } else { a },
            rate,
            shape,
            start,
            seed,
        })
}

/// Pseudo-random noise in `[-1, 1]` of sample `k` (a hash of seed and k).
fn noise(seed: u64, k: usize) -> f64 {
    let mut x = seed ^ (k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    x ^= x >> 33;
    x = x.wrapping_mul(0xFF51_AFD7_ED55_8CCD);
    x ^= x >> 33;
    (x >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

fn build(segments: &[Segment]) -> Vec<[f64; 6]> {
    let mut refs = vec![REST; STEPS];
    for (k, row) in refs.iter_mut().enumerate() {
        let t = k as f64 * DT;
        for s in segments {
            let a = s.amplitude * EXTREME[s.channel];
            row[s.channel] += match s.shape {
                0 if t >= s.start => a,
                1 => a * (s.rate * (t - s.start)).clamp(0.0, 1.0),
                2 => a * (s.rate * (t - s.start)).sin(),
                3 => a * noise(s.seed, k),
                _ => 0.0,
            };
        }
    }
    for row in &mut refs {
        for (c, x) in row.iter_mut().enumerate() {
            let centre = if c == 2 { 9.81 } else { 0.0 };
            *x = x.clamp(centre - EXTREME[c], centre + EXTREME[c]);
        }
    }
    refs
}

/// A parameter set over the search ranges of `tune_washout` (log-uniform
/// from the unit draws `u`).
fn drawn(u: &[f64; 20]) -> WashoutSettings {
    let log = |i: usize, lo: f64, hi: f64| lo * (hi / lo).powf(u[i]);
    WashoutSettings::builder()
        .dt(DT)
        .translational_gain([log(0, 0.01, 1.0), log(1, 0.01, 1.0), log(2, 0.01, 1.0)])
        .hp_frequency([log(3, 0.1, 20.0), log(4, 0.1, 20.0), log(5, 0.1, 20.0)])
        .hp_break(log(6, 0.005, 10.0))
        .rail_crossover(log(7, 0.05, 20.0))
        .tilt_gain(log(8, 0.01, 1.0))
        .tilt_frequency(log(9, 0.1, 20.0))
        .tilt_acceleration_limit(log(10, 1.0, 100.0).to_radians())
        .rotation_gain(log(11, 0.01, 1.0))
        .rate_frequency(log(12, 0.005, 10.0))
        .yaw_frequency(log(13, 0.005, 10.0))
        .yaw_crossover(log(14, 0.05, 20.0))
        .rail_gain([log(15, 0.01, 1.0), log(16, 0.01, 1.0)])
        .rail_frequency([log(17, 0.05, 20.0), log(18, 0.05, 20.0)])
        .rail_break(log(19, 0.005, 10.0))
        .build()
        .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn washout_never_leaves_the_workspace(
        preset in prop::sample::select(Preset::ALL.to_vec()),
        segments in prop::collection::vec(segment(), 1..8),
        shipped in any::<bool>(),
        u in prop::array::uniform20(0.0..1.0f64),
    ) {
        let refs = build(&segments);
        let settings = if shipped { global_washout(preset, DT) } else { drawn(&u) };
        let def = preset.chain();
        let plant = presets::chain(preset.name(), Variant::Exact.name()).expect("a generated preset");
        let mut washout = Washout::new(plant, &def.layout().unwrap(), settings).unwrap();
        let sim = simulate(plant, &mut washout, &refs, &State::neutral(plant.dof()).unwrap());
        let m = sim.metrics();
        prop_assert_eq!(m.limit_violations, 0, "{} use {:?} legs {:?}", preset, m.workspace_use, m.max_leg_use);
        prop_assert_eq!(washout.fallbacks(), m.fallbacks);
    }
}

/// The check is exercised: with the untuned defaults, a hard drive (a
/// 1.2 g stop after 1 s, with a 1.2 g lateral sine and a 1.5 rad/s yaw
/// sine) runs into the end stops on every preset, so commands are
/// refused, braked and counted, and still nothing leaves a limit.
#[test]
fn refused_commands_brake_inside_the_workspace() {
    let refs: Vec<[f64; 6]> = (0..STEPS)
        .map(|k| {
            let t = k as f64 * DT;
            let stop = if t >= 1.0 { -EXTREME[0] } else { 0.0 };
            [
                stop,
                EXTREME[1] * t.sin(),
                9.81,
                0.0,
                0.0,
                EXTREME[5] * (0.7 * t).sin(),
            ]
        })
        .collect();
    for &preset in Preset::ALL {
        let def = preset.chain();
        let plant =
            presets::chain(preset.name(), Variant::Exact.name()).expect("a generated preset");
        let settings = WashoutSettings::builder().dt(DT).build().unwrap();
        let mut washout = Washout::new(plant, &def.layout().unwrap(), settings).unwrap();
        let sim = simulate(
            plant,
            &mut washout,
            &refs,
            &State::neutral(plant.dof()).unwrap(),
        );
        let m = sim.metrics();
        println!("{preset}: {} fallbacks", m.fallbacks);
        assert!(m.fallbacks > 0, "{preset}");
        assert_eq!(washout.fallbacks(), m.fallbacks, "{preset}");
        assert_eq!(m.limit_violations, 0, "{preset}");
    }
}
