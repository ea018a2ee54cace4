//! The simulations of Kolff et al., Section III: sinusoidal forcing of all
//! nine DoFs (Fig. 4), the MRP–CRP specific-force difference of conditions
//! C1–C5 (Fig. 5), its maximum norm against yaw-drive amplitude (Fig. 6),
//! and the same forcing through the `paper` and `small-angle` variants.

use kinematics_gen::{Outputs, Preset, Variant};
use mpc::Chain;
use rayon::prelude::*;

use crate::forcing::Sinusoids;

/// Frequency of every forcing sinusoid: a 90° corner in 3 s, rad/s.
pub const FREQUENCY: f64 = 0.5;
/// Simulated duration, s.
pub const DURATION: f64 = 40.0;
/// Amplitude of the hexapod rotations, rad (10°).
pub const ROTATION_AMPLITUDE: f64 = 10.0 * std::f64::consts::PI / 180.0;
/// Norm of the per-axis threshold [`mpc::perception::SPECIFIC_FORCE`]
/// over three axes, m/s² (`0.05·√3`, as the paper rounds it).
pub const THRESHOLD_NORM: f64 = 0.087;

/// Where the yaw-drive sits; its name (`Display`) is `none`, `below` or
/// `above`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, strum::Display, strum::IntoStaticStr)]
#[strum(serialize_all = "kebab-case")]
pub enum YawDrive {
    /// No yaw-drive (its amplitude is zero).
    None,
    /// Below the hexapod (Ruby Space chain).
    Below,
    /// On top of the hexapod (Sapphire Space chain).
    Above,
}

impl YawDrive {
    /// `none`, `below` or `above`.
    pub fn name(self) -> &'static str {
        self.into()
    }

    /// The preset whose chain has this yaw-drive placement.
    pub fn preset(self) -> Preset {
        match self {
            YawDrive::None | YawDrive::Below => Preset::RubySpace,
            YawDrive::Above => Preset::SapphireSpace,
        }
    }
}

/// One of the paper's five conditions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Condition {
    /// `C1` … `C5`.
    pub name: &'static str,
    /// Yaw-drive placement.
    pub yaw_drive: YawDrive,
    /// Yaw-drive amplitude, deg.
    pub yaw_amplitude_deg: f64,
    /// The paper's value of max ‖Δf‖, m/s², with C3 and C5 assigned as the
    /// derivation shows (the Results text swaps them; docs/ERRATA.md).
    pub paper_value: f64,
    /// The value printed next to this condition in the paper's Results.
    pub paper_value_as_printed: f64,
    /// Translational amplitudes `[x_h, y_h, z_h, x_d, y_d]`, m (Table I of
    /// the simulator the condition stands for; they do not affect Δf).
    pub translation_amplitudes: [f64; 5],
}

const RUBY: [f64; 5] = [0.28, 0.28, 0.28, 0.75, 0.75];
const SAPPHIRE: [f64; 5] = [1.4, 1.4, 1.4, 7.85, 7.85];

/// The five conditions of Section III-A.
pub const CONDITIONS: [Condition; 5] = [
    Condition {
        name: "C1",
        yaw_drive: YawDrive::None,
        yaw_amplitude_deg: 0.0,
        paper_value: 0.09,
        paper_value_as_printed: 0.09,
        translation_amplitudes: RUBY,
    },
    Condition {
        name: "C2",
        yaw_drive: YawDrive::Below,
        yaw_amplitude_deg: 20.0,
        paper_value: 0.11,
        paper_value_as_printed: 0.11,
        translation_amplitudes: RUBY,
    },
    Condition {
        name: "C3",
        yaw_drive: YawDrive::Below,
        yaw_amplitude_deg: 180.0,
        paper_value: 1.53,
        paper_value_as_printed: 1.05,
        translation_amplitudes: SAPPHIRE,
    },
    Condition {
        name: "C4",
        yaw_drive: YawDrive::Above,
        yaw_amplitude_deg: 20.0,
        paper_value: 0.12,
        paper_value_as_printed: 0.12,
        translation_amplitudes: RUBY,
    },
    Condition {
        name: "C5",
        yaw_drive: YawDrive::Above,
        yaw_amplitude_deg: 180.0,
        paper_value: 1.05,
        paper_value_as_printed: 1.53,
        translation_amplitudes: SAPPHIRE,
    },
];

/// The paper's forcing with yaw-drive amplitude `yaw_deg` and translational
/// amplitudes `[x_h, y_h, z_h, x_d, y_d]`: sinusoids on the nine DoFs in
/// chain order `[x_d, y_d, psi_d, x_h, y_h, z_h, phi, theta, psi]` with the
/// phases of Section III-A, `2π·k/9` for `k = 1..9` in the order
/// `[x_h, y_h, z_h, phi, theta, psi, x_d, y_d, psi_d]`.
pub fn forcing(yaw_deg: f64, translations: [f64; 5]) -> Sinusoids {
    let [xh, yh, zh, xd, yd] = translations;
    let a = ROTATION_AMPLITUDE;
    let k = |k: f64| 2.0 * std::f64::consts::PI * k / 9.0;
    Sinusoids::new(
        FREQUENCY,
        vec![xd, yd, yaw_deg.to_radians(), xh, yh, zh, a, a, a],
        vec![
            k(7.0),
            k(8.0),
            k(9.0),
            k(1.0),
            k(2.0),
            k(3.0),
            k(4.0),
            k(5.0),
            k(6.0),
        ],
    )
}

impl Condition {
    /// The forcing of this condition.
    pub fn forcing(&self) -> Sinusoids {
        forcing(self.yaw_amplitude_deg, self.translation_amplitudes)
    }
}

/// Sample times `0, dt, …, DURATION`.
pub fn times(dt: f64) -> Vec<f64> {
    let n = (DURATION / dt).round() as usize;
    (0..=n).map(|k| k as f64 * dt).collect()
}

/// Evaluates a generated chain along a forcing at `times`.
pub fn simulate(chain: &dyn Chain, forcing: &Sinusoids, times: &[f64]) -> Vec<Outputs> {
    let [mut q, mut qd, mut qdd] = forcing.state(0.0);
    times
        .iter()
        .map(|&t| {
            forcing.state_into(t, &mut q, &mut qd, &mut qdd);
            chain
                .outputs(&q, &qd, &qdd)
                .expect("generated chains offer all outputs")
        })
        .collect()
}

/// `f_crp − f_mrp` of every sample.
pub fn delta_f(outputs: &[Outputs]) -> Vec<[f64; 3]> {
    outputs
        .iter()
        .map(|o| [0, 1, 2].map(|i| o.f_crp[i] - o.f_mrp[i]))
        .collect()
}

/// Euclidean norm of a 3-vector (eq. 21).
pub fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// Statistics of Δf over one run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeltaStats {
    /// `max_t ‖Δf(t)‖`, m/s².
    pub max_norm: f64,
    /// `max_t |Δf_i(t)|` per axis.
    pub max_abs: [f64; 3],
    /// `min_t Δf_i(t)` per axis.
    pub min: [f64; 3],
    /// `max_t Δf_i(t)` per axis.
    pub max: [f64; 3],
}

/// Statistics of a Δf series.
pub fn stats(delta: &[[f64; 3]]) -> DeltaStats {
    let mut s = DeltaStats {
        max_norm: 0.0,
        max_abs: [0.0; 3],
        min: [f64::INFINITY; 3],
        max: [f64::NEG_INFINITY; 3],
    };
    for d in delta {
        s.max_norm = s.max_norm.max(norm(*d));
        for (i, &v) in d.iter().enumerate() {
            s.max_abs[i] = s.max_abs[i].max(v.abs());
            s.min[i] = s.min[i].min(v);
            s.max[i] = s.max[i].max(v);
        }
    }
    s
}

/// One condition simulated.
#[derive(Clone, Debug)]
pub struct ConditionRun {
    /// The condition.
    pub condition: Condition,
    /// Δf per sample.
    pub delta: Vec<[f64; 3]>,
    /// Statistics of `delta`.
    pub stats: DeltaStats,
}

/// Simulates the five conditions on the exact generated chains.
pub fn run_conditions(times: &[f64]) -> Vec<ConditionRun> {
    CONDITIONS
        .par_iter()
        .map(|c| {
            let chain = presets::chain(c.yaw_drive.preset().name(), Variant::Exact.name())
                .expect("a generated preset");
            let delta = delta_f(&simulate(chain, &c.forcing(), times));
            ConditionRun {
                condition: *c,
                stats: stats(&delta),
                delta,
            }
        })
        .collect()
}

/// Fig. 6: `max_t ‖Δf‖` for yaw-drive amplitudes `amplitudes_deg`, for the
/// yaw-drive below and above; `progress` is called once per amplitude.
pub fn sweep(
    amplitudes_deg: &[f64],
    times: &[f64],
    progress: impl Fn() + Sync,
) -> (Vec<f64>, Vec<f64>) {
    let below = presets::chain(Preset::RubySpace.name(), Variant::Exact.name())
        .expect("a generated preset");
    let above = presets::chain(Preset::SapphireSpace.name(), Variant::Exact.name())
        .expect("a generated preset");
    let results: Vec<(f64, f64)> = amplitudes_deg
        .par_iter()
        .map(|&a| {
            let forcing = forcing(a, RUBY);
            let max = |c: &dyn Chain| stats(&delta_f(&simulate(c, &forcing, times))).max_norm;
            let r = (max(below), max(above));
            progress();
            r
        })
        .collect();
    results.into_iter().unzip()
}

/// How far a simplified variant departs from `exact` over one condition.
#[derive(Clone, Debug, PartialEq)]
pub struct VariantComparison {
    /// Condition name.
    pub condition: &'static str,
    /// The simplified variant.
    pub variant: Variant,
    /// `max_t ‖f_mrp − f_mrp,exact‖`, m/s².
    pub max_f_mrp: f64,
    /// `max_t ‖f_crp − f_crp,exact‖`, m/s².
    pub max_f_crp: f64,
    /// `max_t ‖ω − ω_exact‖`, rad/s.
    pub max_omega: f64,
    /// `‖f_mrp − f_mrp,exact‖` per sample.
    pub f_mrp_error: Vec<f64>,
    /// `‖ω − ω_exact‖` per sample.
    pub omega_error: Vec<f64>,
}

/// Compares the `paper` and `small-angle` variants with `exact` over every
/// condition's forcing.
pub fn compare_variants(times: &[f64]) -> Vec<VariantComparison> {
    let jobs: Vec<(Condition, Variant)> = CONDITIONS
        .iter()
        .flat_map(|c| [(*c, Variant::Paper), (*c, Variant::SmallAngle)])
        .collect();
    jobs.par_iter()
        .map(|&(c, variant)| {
            let forcing = c.forcing();
            let preset = c.yaw_drive.preset();
            let exact = simulate(
                presets::chain(preset.name(), Variant::Exact.name()).expect("a generated preset"),
                &forcing,
                times,
            );
            let other = simulate(
                presets::chain(preset.name(), variant.name()).expect("a generated preset"),
                &forcing,
                times,
            );
            let diff = |f: fn(&Outputs) -> [f64; 3]| -> Vec<f64> {
                exact
                    .iter()
                    .zip(&other)
                    .map(|(e, o)| {
                        let (e, o) = (f(e), f(o));
                        norm([o[0] - e[0], o[1] - e[1], o[2] - e[2]])
                    })
                    .collect()
            };
            let f_mrp_error = diff(|o| o.f_mrp);
            let f_crp_error = diff(|o| o.f_crp);
            let omega_error = diff(|o| o.omega);
            let max = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
            VariantComparison {
                condition: c.name,
                variant,
                max_f_mrp: max(&f_mrp_error),
                max_f_crp: max(&f_crp_error),
                max_omega: max(&omega_error),
                f_mrp_error,
                omega_error,
            }
        })
        .collect()
}
