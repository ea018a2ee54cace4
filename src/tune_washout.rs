//! Tuning the washout baseline of a chain as studies do
//! ([`studies::tune_washout`]): on every built-in scenario (the global tuning a
//! configuration ships in its `[washout]` table) or on one drive (a
//! per-scenario oracle tuning).

use kinematics_gen::Variant;
use studies::{Reference, Tuning, TuningSettings};
use washout::WashoutSettingsBuilder;

use crate::chain_source::ResolvedChain;
use crate::cue::ReferenceSource;
use crate::error::Error;

/// Tunes the washout of `chain` at step `dt` on `drives`, from the chain's
/// own `[washout]` table (or the defaults with `from_defaults`), with
/// `budget` closed-loop evaluations; `progress(k, best)` after each.
pub fn tune(
    chain: &ResolvedChain,
    drives: &[ReferenceSource],
    dt: f64,
    from_defaults: bool,
    budget: &TuningSettings,
    progress: &mut dyn FnMut(usize, f64),
) -> Result<Tuning, Error> {
    let start = if from_defaults {
        WashoutSettingsBuilder::default()
    } else {
        chain.washout().clone()
    }
    .dt(dt)
    .build()?;
    let references: Vec<Reference> = drives
        .iter()
        .map(|s| s.load(dt))
        .collect::<Result<_, _>>()?;
    let samples: Vec<&[[f64; 6]]> = references.iter().map(Reference::samples).collect();
    let plant = chain.chain(Variant::Exact)?;
    Ok(studies::tune_washout(
        &plant,
        &chain.layout()?,
        &samples,
        &start,
        budget,
        progress,
    )?)
}

/// A held specific force as a drive at step `dt`: from rest (`f_z` =
/// `gravity`, no rotation), `f_x, f_y` ramped in linearly over 0.5 s,
/// then held until `seconds`.
///
/// # Example
/// ```
/// let r = cuegen::tune_washout::held(-3.0, 0.0, 10.0, 0.05, 9.81);
/// assert_eq!((r.len(), r[5][0], r[200][0]), (201, -1.5, -3.0));
/// ```
pub fn held(f_x: f64, f_y: f64, seconds: f64, dt: f64, gravity: f64) -> Vec<[f64; 6]> {
    let ramp = 0.5;
    (0..=(seconds / dt).round() as usize)
        .map(|k| {
            let s = (k as f64 * dt / ramp).min(1.0);
            [f_x * s, f_y * s, gravity, 0.0, 0.0, 0.0]
        })
        .collect()
}

/// The `[washout]` table of `tuning`, headed by comments that say how it
/// was made (chain, drives, step, the check drives named `checks` and the
/// constraints of `budget`) and what it achieved.
pub fn table(
    chain: &ResolvedChain,
    drives: &[ReferenceSource],
    checks: &[String],
    dt: f64,
    budget: &TuningSettings,
    tuning: &Tuning,
) -> String {
    let names: Vec<String> = drives.iter().map(ReferenceSource::name).collect();
    let t = tuning;
    let on = match budget.rail_use_drives() {
        Some(d) => format!(
            " on {}",
            d.iter()
                .map(|&k| names[k].as_str())
                .collect::<Vec<_>>()
                .join(", ")
        ),
        None => " on every drive".to_owned(),
    };
    let mut checked = if checks.is_empty() {
        String::new()
    } else {
        format!(
            "# Checked (constraints, not in J) on {}.\n",
            checks.join(", ")
        )
    };
    let all: Vec<&String> = names.iter().chain(checks).collect();
    for &(k, ratio) in budget.max_fx_ratio() {
        checked += &format!(
            "# Required: f_x RMSE at most {ratio} of the reference's f_x RMS on {}.\n",
            all[k]
        );
    }
    format!(
        "# Washout of `{}` tuned by `cuegen tune-washout` on {} at dt = {dt} s:\n{checked}\
         # tracking objective J = {:.6} (start {:.6}), {} evaluations; peak use {:.4} of every range, \
         {} fallbacks, {} limit violations{}{}.\n{}",
        chain.name(),
        names.join(", "),
        t.cost,
        t.initial_cost,
        t.evaluations,
        t.peak_use,
        t.fallbacks,
        t.limit_violations,
        match (t.rail_use, budget.rail_use()) {
            (Some(u), r) if r > 0.0 => {
                format!("; rails' peak use at least {u:.4}{on} (required {r})")
            }
            (Some(u), _) => format!("; rails' peak use at least {u:.4}{on}"),
            _ => String::new(),
        },
        if t.feasible { "" } else { " (CONSTRAINTS NOT MET)" },
        t.settings.to_toml()
    )
}
