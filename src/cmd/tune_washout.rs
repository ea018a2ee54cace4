//! `cuegen tune-washout`: tunes the washout baseline's parameters and
//! prints them as a `[washout]` table for a config.

use cuegen::cue::ReferenceSource;
use cuegen::tune_washout::{held, table, tune};
use studies::{Scenario, TuningSettings};

use crate::cli::TuneWashoutArgs;
use crate::cli_error::CliError;
use crate::output::{progress_bar, write_file};

/// Runs the tuning.
pub fn run(args: &TuneWashoutArgs) -> Result<String, CliError> {
    let chain = args.chain.resolve()?;
    let drives: Vec<ReferenceSource> = match (&args.scenario, &args.input) {
        (Some(s), _) => vec![ReferenceSource::Scenario(*s)],
        (None, Some(p)) => vec![ReferenceSource::Csv(p.clone())],
        (None, None) => Scenario::ALL
            .iter()
            .map(|&s| ReferenceSource::Scenario(s))
            .collect(),
    };
    let names: Vec<String> = drives.iter().map(ReferenceSource::name).collect();
    let mut budget = TuningSettings::builder()
        .evaluations(args.evaluations)
        .rail_use(args.min_rail_use);
    if !args.rail_use_on.is_empty() {
        let indices = args
            .rail_use_on
            .iter()
            .map(|name| {
                names
                    .iter()
                    .position(|n| n == name)
                    .ok_or_else(|| CliError::UnknownDrive {
                        flag: "rail-use-on",
                        name: name.clone(),
                        drives: names.clone(),
                    })
            })
            .collect::<Result<Vec<_>, _>>()?;
        budget = budget.rail_use_drives(indices);
    }
    let mut checks = Vec::new();
    for path in &args.check {
        let source = ReferenceSource::Csv(path.clone());
        budget = budget.check(source.load(args.dt)?.samples().to_vec());
        checks.push(source.name());
    }
    let gravity = chain.definition().gravity();
    for &[f_x, f_y, seconds] in &args.check_held {
        budget = budget.check(held(f_x, f_y, seconds, args.dt, gravity));
        checks.push(format!("held {f_x},{f_y},{seconds}"));
    }
    // Drives by name: the objective's, then the checks.
    let all: Vec<String> = names.iter().chain(&checks).cloned().collect();
    for (name, ratio) in &args.max_fx_ratio {
        let k = all
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| CliError::UnknownDrive {
                flag: "max-fx-ratio",
                name: name.clone(),
                drives: all.clone(),
            })?;
        budget = budget.max_fx_ratio(k, *ratio);
    }
    let budget = budget.build()?;
    let bar = progress_bar(args.evaluations, "tuning (evaluations)");
    let t = tune(
        &chain,
        &drives,
        args.dt,
        args.from_defaults,
        &budget,
        &mut |k, best| {
            bar.set_position(k as u64);
            bar.set_message(format!("tuning, best J {best:.4}"));
        },
    )?;
    bar.finish_and_clear();
    let text = table(&chain, &drives, &checks, args.dt, &budget, &t);
    match &args.output {
        Some(path) => {
            write_file(path, &text)?;
            Ok(format!("wrote {}\n", path.display()))
        }
        None => Ok(text),
    }
}
