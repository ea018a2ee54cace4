//! `cuegen replay`: stream a drive as vehicle-motion packets, the test
//! client of `cuegen serve`.

use cuegen::replay::{self, ReplaySettings};
use serde::Serialize;

use crate::cli::ReplayArgs;
use crate::cli_error::CliError;
use crate::output;

/// The `--json` output (a contract: fields are only ever added).
#[derive(Serialize)]
struct ReplayJson {
    source: String,
    to: String,
    format: String,
    dt: f64,
    speed: f64,
    sent: u64,
    send_errors: u64,
    /// Whether the packets were tagged (`--key`).
    authenticated: bool,
}

/// Streams the drive and reports what was sent.
pub fn run(args: &ReplayArgs) -> Result<String, CliError> {
    CliError::positive("speed", args.speed, "")?;
    CliError::positive("dt", args.dt, " s")?;
    let settings = ReplaySettings {
        to: args.to,
        format: args.format,
        speed: args.speed,
        dt: args.dt,
        key: output::load_key(args.key.as_deref(), args.format)?,
    };
    let stop = output::stop_on_signals()?;
    let source = args.reference.source();
    let report = replay::replay(&source, &settings, &stop)?;
    let summary = ReplayJson {
        source: source.name(),
        to: args.to.to_string(),
        format: args.format.to_string(),
        dt: args.dt,
        speed: args.speed,
        sent: report.sent,
        send_errors: report.send_errors,
        authenticated: args.key.is_some(),
    };
    if args.json {
        output::json(&summary)
    } else {
        Ok(format!(
            "replayed {} to {} ({}, dt {} s, speed {}): {} packets sent, {} send errors\n",
            summary.source,
            summary.to,
            summary.format,
            summary.dt,
            summary.speed,
            summary.sent,
            summary.send_errors
        ))
    }
}
