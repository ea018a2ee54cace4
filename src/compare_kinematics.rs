//! How far the simplified kinematic variants (`paper`, `small-angle`) depart
//! from `exact` over amplitude sweeps of the rotational DoFs.
//!
//! Forcing: the paper's sinusoids (ω̃ = 0.5 rad/s, 40 s, phases `2π·k/n`)
//! on every DoF, translations at their full position limit. Two sweeps per
//! chain: the hexapod rotations (roll, pitch, yaw together) from 0 to the
//! smallest of their limits with every other rotation at 10°, and the other
//! rotational DoFs (yaw-drives, revolute joints) from 0 to their limit (at
//! most 180°) with the hexapod rotations at 10°.

use std::sync::Mutex;

use kinematics_gen::{ChainDef, DofKind, Stage, Variant};
use mpc::perception::{ROTATION_RATE, SPECIFIC_FORCE};
use mpc::Chain as _;
use rayon::prelude::*;

use crate::chain_source::{LoadedChain, ResolvedChain};
use crate::error::Error;
use crate::forcing::Sinusoids;
use crate::paper::{norm, times, FREQUENCY, ROTATION_AMPLITUDE, THRESHOLD_NORM};

/// The rotational perception threshold's norm over three axes, rad/s
/// (`3 °/s · √3`).
pub const THRESHOLD_RATE_NORM: f64 = ROTATION_RATE * 1.732_050_807_568_877_2;

/// Sample step of the sweeps, s.
const DT: f64 = 0.01;

/// What a sweep varies; its name (`Display`) is `hexapod-rotations` or
/// `yaw-drive`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, strum::Display, strum::IntoStaticStr)]
pub enum SweepKind {
    /// The hexapod's roll, pitch and yaw.
    #[strum(serialize = "hexapod-rotations")]
    HexapodRotations,
    /// Yaw-drives and other revolute joints.
    #[strum(serialize = "yaw-drive")]
    OtherRotations,
}

impl SweepKind {
    /// `hexapod-rotations` or `yaw-drive`.
    pub fn name(self) -> &'static str {
        self.into()
    }
}

/// Errors of one variant over a sweep, one entry per amplitude.
#[derive(Clone, Debug, PartialEq)]
pub struct VariantErrors {
    /// `paper` or `small-angle`.
    pub variant: Variant,
    /// `max_t ‖f_C − f_C,exact‖`, m/s².
    pub f_crp_norm: Vec<f64>,
    /// `max_t max_i |f_C,i − f_C,exact,i|`, m/s².
    pub f_crp_axis: Vec<f64>,
    /// `max_t ‖ω − ω_exact‖`, rad/s.
    pub omega_norm: Vec<f64>,
}

/// First amplitude at which `values` exceeds `threshold`.
pub fn first_exceeding(amplitudes: &[f64], values: &[f64], threshold: f64) -> Option<f64> {
    amplitudes
        .iter()
        .zip(values)
        .find(|(_, &v)| v > threshold)
        .map(|(&a, _)| a)
}

impl VariantErrors {
    /// Amplitude (deg) where the f_C norm error first exceeds 0.087 m/s².
    pub fn exceeds_f_norm(&self, amplitudes: &[f64]) -> Option<f64> {
        first_exceeding(amplitudes, &self.f_crp_norm, THRESHOLD_NORM)
    }
    /// Amplitude (deg) where an f_C axis error first exceeds 0.05 m/s².
    pub fn exceeds_f_axis(&self, amplitudes: &[f64]) -> Option<f64> {
        first_exceeding(amplitudes, &self.f_crp_axis, SPECIFIC_FORCE)
    }
    /// Amplitude (deg) where the ω norm error first exceeds 3·√3 °/s.
    pub fn exceeds_omega(&self, amplitudes: &[f64]) -> Option<f64> {
        first_exceeding(amplitudes, &self.omega_norm, THRESHOLD_RATE_NORM)
    }
}

/// One sweep of one chain.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// Chain name.
    pub chain: String,
    /// What is swept.
    pub kind: SweepKind,
    /// Swept amplitudes, deg.
    pub amplitude_deg: Vec<f64>,
    /// Per simplified variant.
    pub variants: Vec<VariantErrors>,
}

/// Forcing with the DoFs in `swept` at amplitude `amp` (rad), other
/// rotations at 10° and translations at their full position limit.
fn forcing(chain: &ChainDef, swept: &[usize], amp: f64) -> Sinusoids {
    let n = chain.dofs().len();
    let amplitude = chain
        .dofs()
        .iter()
        .enumerate()
        .map(|(i, d)| match d.kind {
            _ if swept.contains(&i) => amp,
            DofKind::Rotational => ROTATION_AMPLITUDE,
            DofKind::Translational => d.limits.position.max.min(-d.limits.position.min),
        })
        .collect();
    let phase = (1..=n)
        .map(|k| 2.0 * std::f64::consts::PI * k as f64 / n as f64)
        .collect();
    Sinusoids::new(FREQUENCY, amplitude, phase)
}

/// Max over time of the errors of `variant` against `exact`.
fn errors(exact: &LoadedChain, other: &LoadedChain, forcing: &Sinusoids, t: &[f64]) -> [f64; 3] {
    let [mut q, mut qd, mut qdd] = forcing.state(0.0);
    let mut e = [0.0f64; 3];
    for &t in t {
        forcing.state_into(t, &mut q, &mut qd, &mut qdd);
        let all = |c: &LoadedChain| {
            c.outputs(&q, &qd, &qdd)
                .expect("generated and tape chains offer all outputs")
        };
        let (a, b) = (all(exact), all(other));
        let df = [0, 1, 2].map(|i| b.f_crp[i] - a.f_crp[i]);
        let dw = [0, 1, 2].map(|i| b.omega[i] - a.omega[i]);
        e[0] = e[0].max(norm(df));
        e[1] = e[1].max(df.iter().fold(0.0, |m, v| m.max(v.abs())));
        e[2] = e[2].max(norm(dw));
    }
    e
}

/// The sweeps of one chain (a sweep is skipped when the chain has no such
/// DoF).
pub fn sweeps(model: &ResolvedChain) -> Result<Vec<Sweep>, Error> {
    let chain = model.definition();
    let t = times(DT);
    let rotational = |i: usize| chain.dofs()[i].kind == DofKind::Rotational;
    let hexapod: Vec<usize> = (0..chain.dofs().len())
        .filter(|&i| rotational(i) && *chain.stage_of(i) == Stage::Hexapod)
        .collect();
    let others: Vec<usize> = (0..chain.dofs().len())
        .filter(|&i| rotational(i) && !hexapod.contains(&i))
        .collect();
    let mut out = Vec::new();
    for (kind, swept) in [
        (SweepKind::HexapodRotations, hexapod),
        (SweepKind::OtherRotations, others),
    ] {
        if swept.is_empty() {
            continue;
        }
        let limit = swept
            .iter()
            .map(|&i| {
                let p = chain.dofs()[i].limits.position;
                p.max.min(-p.min)
            })
            .fold(f64::INFINITY, f64::min)
            .to_degrees()
            .min(180.0);
        let amplitude_deg: Vec<f64> = (0..=limit.floor() as usize).map(|a| a as f64).collect();
        let mut variants = Vec::new();
        for variant in [Variant::Paper, Variant::SmallAngle] {
            // A tape chain is not `Sync`: each thread takes a copy.
            let pair = Mutex::new((model.chain(Variant::Exact)?, model.chain(variant)?));
            let rows: Vec<[f64; 3]> = amplitude_deg
                .par_iter()
                .map_init(
                    || pair.lock().expect("cloning does not panic").clone(),
                    |(exact, other), &a| {
                        errors(exact, other, &forcing(chain, &swept, a.to_radians()), &t)
                    },
                )
                .collect();
            variants.push(VariantErrors {
                variant,
                f_crp_norm: rows.iter().map(|r| r[0]).collect(),
                f_crp_axis: rows.iter().map(|r| r[1]).collect(),
                omega_norm: rows.iter().map(|r| r[2]).collect(),
            });
        }
        out.push(Sweep {
            chain: chain.name().to_owned(),
            kind,
            amplitude_deg,
            variants,
        });
    }
    Ok(out)
}
