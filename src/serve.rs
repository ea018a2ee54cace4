//! Live motion cueing over UDP: the controller of a run, fed the vehicle
//! motion that a simulation streams, ticking on its own clock
//! ([`live::serve`]), parked at the end.

use std::net::SocketAddr;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use kinematics_gen::Variant;
use live::{Format, ServeReport, ServeSettings, Tick};

use crate::chain_source::ResolvedChain;
use crate::cue::{self, RunSettings};
use crate::error::Error;

/// Where a live run listens and sends, and how it runs.
#[derive(Clone, Debug)]
pub struct LiveSettings {
    /// The address vehicle-motion packets arrive on.
    pub listen: SocketAddr,
    /// The address setpoints go to.
    pub send: SocketAddr,
    /// The format of the vehicle-motion packets.
    pub format: Format,
    /// Stop (and park) after this long; `None`: until stopped.
    pub duration: Option<Duration>,
    /// Whose packets are used.
    pub sources: live::SourcePolicy,
    /// The key packets must be tagged with (`None`: untagged).
    pub key: Option<live::Key>,
    /// How long the sender may be silent before the reference fades and
    /// the sender loses the latch.
    pub silence: Duration,
    /// Setpoints per second (a whole multiple of the controller's rate);
    /// `None`: one per tick.
    pub output_rate: Option<f64>,
    /// The controller, with the predictor of the reference ahead of the
    /// present sample (`RunSettings::preview`, usually hold).
    pub run: RunSettings,
}

/// `run` as a live loop runs it: a live loop must keep time, so its
/// deadline is [`mpc::realtime_deadline`] (unless the settings give one,
/// 80 % of the tick).
pub fn live_run(run: &RunSettings) -> Result<RunSettings, Error> {
    let s = &run.settings;
    let deadline = mpc::realtime_deadline(s.deadline(), s.dt());
    Ok(RunSettings {
        settings: s.clone().with_deadline(Some(deadline))?,
        ..run.clone()
    })
}

/// Runs `live.run` ([`live_run`]) on the exact variant of `chain` against
/// the packets arriving on `live.listen` until the duration is over or
/// `stop` is set, then parks the platform; `observer` sees every tick.
pub fn serve(
    chain: &ResolvedChain,
    live: &LiveSettings,
    stop: &AtomicBool,
    observer: &mut dyn FnMut(&Tick<'_>),
) -> Result<ServeReport, Error> {
    let plant = chain.chain(Variant::Exact)?;
    let run = live_run(&live.run)?;
    let mut controller = cue::controller(chain, &run)?;
    let settings = ServeSettings::new(live.listen, live.send)
        .with_format(live.format)
        .with_duration(live.duration)
        .with_output_rate(live.output_rate)
        .with_sources(live.sources.clone())
        .with_key(live.key.clone())
        .with_silence(live.silence)
        .with_deadline(run.settings.deadline());
    Ok(live::serve(
        &settings,
        &plant,
        chain.definition().gravity(),
        &mut controller,
        stop,
        observer,
    )?)
}

#[cfg(test)]
mod tests {
    use mpc::SettingsBuilder;

    use super::*;
    use crate::controller::CueMode;

    fn deadline_ms(settings: SettingsBuilder) -> f64 {
        let run = live_run(&RunSettings::new(CueMode::Rti, settings.build().unwrap())).unwrap();
        run.settings.deadline().unwrap().as_secs_f64() * 1e3
    }

    /// The live loop's deadline is 80 % of the tick unless the settings
    /// give one.
    #[test]
    fn live_deadline_defaults_to_most_of_the_tick() {
        let b = SettingsBuilder::default;
        assert!((deadline_ms(b()) - 40.0).abs() < 1e-9);
        assert!((deadline_ms(b().dt(0.01)) - 8.0).abs() < 1e-9);
        let given = b().deadline(Some(Duration::from_millis(25)));
        assert!((deadline_ms(given) - 25.0).abs() < 1e-9);
    }
}
