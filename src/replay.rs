//! Streaming a drive (a built-in scenario or a CSV file) as vehicle-motion
//! packets at its sample times ([`live::replay`]): the test client of
//! `cuegen serve`, also useful against a real rig.

use std::net::SocketAddr;
use std::sync::atomic::AtomicBool;

use live::{Format, ReplayReport};

use crate::cue::ReferenceSource;
use crate::error::Error;

/// Where and how a drive is streamed.
#[derive(Clone, Debug)]
pub struct ReplaySettings {
    /// The address packets go to.
    pub to: SocketAddr,
    /// The packet format.
    pub format: Format,
    /// Time scale: 2 streams twice as fast as recorded.
    pub speed: f64,
    /// The step the drive is sampled at, s.
    pub dt: f64,
    /// The key to tag `CUE1` packets with (`None`: untagged).
    pub key: Option<live::Key>,
}

/// Streams `source` sampled at `settings.dt` until its end or until `stop`
/// is set.
pub fn replay(
    source: &ReferenceSource,
    settings: &ReplaySettings,
    stop: &AtomicBool,
) -> Result<ReplayReport, Error> {
    let reference = source.load(settings.dt)?;
    let to = live::ReplaySettings::new(settings.to, settings.format)
        .with_speed(settings.speed)
        .with_key(settings.key.clone());
    Ok(live::replay(reference.samples(), settings.dt, &to, stop)?)
}
