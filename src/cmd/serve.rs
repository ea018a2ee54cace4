//! `cuegen serve`: live motion cueing over UDP until the duration is over
//! or SIGINT/SIGTERM, then back to neutral and a summary.

use std::fmt::Write;
use std::time::Duration;

use cuegen::serve::{self, LiveSettings};
use live::{ServeReport, Tick};
use serde::Serialize;

use crate::cli::ServeArgs;
use crate::cli_error::CliError;
use crate::output::{self, micros, progress_bar};

/// The `--json` output (a contract: fields are only ever added).
#[derive(Serialize)]
struct ServeJson {
    chain: String,
    mode: &'static str,
    format: String,
    preview: String,
    dt: f64,
    received: u64,
    used: u64,
    dropped: u64,
    duplicates: u64,
    late: u64,
    malformed: u64,
    ticks: u64,
    deadline_misses: u64,
    fallbacks: u64,
    parking_ticks: u64,
    parked: bool,
    send_errors: u64,
    step_us_p50: f64,
    step_us_p99: f64,
    step_us_max: f64,
    /// Setpoints per second sent (`--output-rate`, else 1/dt).
    output_rate_hz: f64,
    /// Setpoints sent, parking included.
    setpoints: u64,
    /// Who may send: "first sender", the `--allow` networks, or "any".
    sources: String,
    /// Whether packets must carry a valid tag (`--key`).
    authenticated: bool,
    /// Packets from senders that may not send (outside `--allow`, or not
    /// the latched sender while it is live).
    foreign: u64,
    /// With `--key`: packets without a valid tag.
    unauthenticated: u64,
    /// Times the accepted sender started its stream again.
    restarts: u64,
    /// Senders that took the latch.
    senders: u64,
    /// Forza packets with `IsRaceOn = 0` (menus, pause).
    idle: u64,
    /// Ticks whose drain stopped at its budget with packets still waiting.
    overflow: u64,
    /// The longest drain of one tick, µs.
    drain_us_max: f64,
    /// The latest a cueing step started after its tick was due, µs.
    tick_late_us_max: f64,
}

/// Serves until stopped and reports.
pub fn run(args: &ServeArgs) -> Result<String, CliError> {
    let chain = args.chain.resolve()?;
    let mut run = args.controller.run(args.mode, chain.settings())?;
    run.preview = args.preview;
    let dt = run.settings.dt();
    let duration = args
        .duration
        .map(|s| CliError::positive("duration", s, " s").map(Duration::from_secs_f64))
        .transpose()?;
    CliError::positive("silence", args.silence, " s")?;
    let sources = live::SourcePolicy::from_allow(&args.allow)?;
    if sources == live::SourcePolicy::Any {
        eprintln!(
            "warning: --allow any: every host that reaches {} moves the cabin; \
             name the simulator's address with --allow ADDR instead",
            args.listen
        );
    }
    let key = output::load_key(args.key.as_deref(), args.format)?;
    let live = LiveSettings {
        listen: args.listen,
        send: args.send,
        format: args.format,
        sources,
        key,
        silence: Duration::from_secs_f64(args.silence),
        duration,
        output_rate: args.output_rate,
        run,
    };
    let stop = output::stop_on_signals()?;
    let bar = progress_bar(
        duration.map_or(0, |d| (d.as_secs_f64() / dt).round() as usize),
        format!("serving {} on {}", chain.name(), args.listen),
    );
    let report = serve::serve(&chain, &live, &stop, &mut |_: &Tick<'_>| bar.inc(1))?;
    bar.finish_and_clear();
    let summary = ServeJson::new(&chain, args, dt, &report);
    if args.json {
        output::json(&summary)
    } else {
        Ok(summary.table())
    }
}

impl ServeJson {
    fn new(
        chain: &cuegen::chain_source::ResolvedChain,
        args: &ServeArgs,
        dt: f64,
        r: &ServeReport,
    ) -> Self {
        let mut sorted = r.step_times.clone();
        sorted.sort_unstable();
        let p = |q| studies::percentile(&sorted, q).map_or(0.0, micros);
        ServeJson {
            chain: chain.name().to_owned(),
            mode: args.mode.name(),
            format: args.format.to_string(),
            preview: args.preview.to_string(),
            dt,
            received: r.received,
            used: r.used,
            dropped: r.dropped,
            duplicates: r.duplicates,
            late: r.late,
            malformed: r.malformed,
            ticks: r.ticks,
            deadline_misses: r.deadline_misses,
            fallbacks: r.fallbacks,
            parking_ticks: r.parking_ticks,
            parked: r.parked,
            send_errors: r.send_errors,
            step_us_p50: p(0.5),
            step_us_p99: p(0.99),
            step_us_max: sorted.last().copied().map_or(0.0, micros),
            output_rate_hz: args.output_rate.unwrap_or(1.0 / dt),
            setpoints: r.setpoints,
            sources: live::SourcePolicy::from_allow(&args.allow)
                .map_or_else(|e| e.to_string(), |p| p.to_string()),
            authenticated: args.key.is_some(),
            foreign: r.foreign,
            unauthenticated: r.unauthenticated,
            restarts: r.restarts,
            senders: r.senders,
            idle: r.idle,
            overflow: r.overflow,
            drain_us_max: micros(r.drain_max),
            tick_late_us_max: micros(r.start_late_max),
        }
    }

    fn table(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "served {} ({}, {} input, preview {}, dt {} s): {} ticks",
            self.chain, self.mode, self.format, self.preview, self.dt, self.ticks
        );
        let _ = writeln!(
            s,
            "packets: {} received, {} used, {} dropped, {} duplicates, {} late, {} malformed",
            self.received, self.used, self.dropped, self.duplicates, self.late, self.malformed
        );
        let _ = writeln!(
            s,
            "senders ({}{}): {} took the latch, {} foreign, {} unauthenticated, {} restarts, {} idle; \
             {} ticks with packets left waiting, longest drain {:.0} µs, steps at most {:.0} µs late",
            self.sources,
            if self.authenticated { ", tagged" } else { "" },
            self.senders,
            self.foreign,
            self.unauthenticated,
            self.restarts,
            self.idle,
            self.overflow,
            self.drain_us_max,
            self.tick_late_us_max
        );
        let _ = writeln!(
            s,
            "steps: p50 {:.0} µs, p99 {:.0} µs, max {:.0} µs; {} deadline misses, {} fallbacks",
            self.step_us_p50,
            self.step_us_p99,
            self.step_us_max,
            self.deadline_misses,
            self.fallbacks
        );
        let _ = writeln!(
            s,
            "{} after {} parking ticks; {} setpoints at {} Hz, {} send errors",
            if self.parked {
                "parked at neutral"
            } else {
                "NOT parked"
            },
            self.parking_ticks,
            self.setpoints,
            self.output_rate_hz,
            self.send_errors
        );
        s
    }
}
