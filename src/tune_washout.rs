//! Tuning the washout baseline of a chain as studies do
//! ([`studies::tune_washout`]): on every built-in scenario (the global tuning a
//! configuration ships in its `[washout]` table) or on one drive (a
//! per-scenario oracle tuning).

use kinematics_gen::Variant;
use mpc::WashoutSettingsBuilder;
use studies::{Reference, Tuning, TuningSettings};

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
        chain.definition(),
        &plant,
        &samples,
        &start,
        budget,
        progress,
    )?)
}

/// The `[washout]` table of `tuning`, headed by comments that say how it
/// was made (chain, drives, step, the rails' use required by `budget`) and
/// what it achieved.
pub fn table(
    chain: &ResolvedChain,
    drives: &[ReferenceSource],
    dt: f64,
    budget: &TuningSettings,
    tuning: &Tuning,
) -> String {
    let names: Vec<String> = drives.iter().map(ReferenceSource::name).collect();
    let t = tuning;
    format!(
        "# Washout of `{}` tuned by `cuegen tune-washout` on {} at dt = {dt} s:\n\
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
                format!("; rails' peak use at least {u:.4} on every drive (required {r})")
            }
            (Some(u), _) => format!("; rails' peak use at least {u:.4} on every drive"),
            _ => String::new(),
        },
        if t.feasible { "" } else { " (CONSTRAINTS NOT MET)" },
        t.settings.to_toml()
    )
}
