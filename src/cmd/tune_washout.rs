//! `cuegen tune-washout`: tunes the washout baseline's parameters and
//! prints them as a `[washout]` table for a config.

use cuegen::cue::ReferenceSource;
use cuegen::tune_washout::{table, tune};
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
    let budget = TuningSettings::builder()
        .evaluations(args.evaluations)
        .rail_use(args.min_rail_use)
        .build()?;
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
    let text = table(&chain, &drives, args.dt, &budget, &t);
    match &args.output {
        Some(path) => {
            write_file(path, &text)?;
            Ok(format!("wrote {}\n", path.display()))
        }
        None => Ok(text),
    }
}
