//! Streaming a drive as packets at its own sample times: the test client
//! of `serve`, also useful against a real rig.

use std::net::{SocketAddr, UdpSocket};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use crate::auth::Key;
use crate::beamng::BeamNgEncoder;
use crate::error::LiveError;
use crate::format::Format;
use crate::forza::ForzaEncoder;
use crate::packet::Sample;
use crate::serve::sleep_until;

/// Where and how [`replay`] sends; build with [`ReplaySettings::new`] and
/// the `with_*` setters, each with a documented default.
#[derive(Clone, Debug, PartialEq)]
pub struct ReplaySettings {
    to: SocketAddr,
    format: Format,
    speed: f64,
    g: f64,
    key: Option<Key>,
}

impl ReplaySettings {
    /// Sending `format` packets to `to`.
    pub fn new(to: SocketAddr, format: Format) -> Self {
        ReplaySettings {
            to,
            format,
            speed: 1.0,
            g: mpc::GRAVITY,
            key: None,
        }
    }
    /// Time scale: 2 streams twice as fast as recorded. Default 1.
    pub fn with_speed(mut self, speed: f64) -> Self {
        self.speed = speed;
        self
    }
    /// The gravity the BeamNG and Forza encodings remove, m/s². Default
    /// [`mpc::GRAVITY`].
    pub fn with_gravity(mut self, g: f64) -> Self {
        self.g = g;
        self
    }
    /// Tag every `CUE1` packet with `key` (only with [`Format::Cuegen`]).
    /// Default none.
    pub fn with_key(mut self, key: Option<Key>) -> Self {
        self.key = key;
        self
    }
}

/// What a replay sent.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ReplayReport {
    /// Packets sent.
    pub sent: u64,
    /// Packets the socket refused (nobody listening).
    pub send_errors: u64,
}

/// Sends `samples` (rows `[f, ω]` at the head, every `dt` s) as
/// `settings` say, sample `k` at `k·dt/speed` after the start (`CUE1`
/// sequence number `k`, Forza `TimestampMS` `k·dt` in ms), until the end
/// or until `stop` is set.
pub fn replay(
    samples: &[[f64; 6]],
    dt: f64,
    settings: &ReplaySettings,
    stop: &AtomicBool,
) -> Result<ReplayReport, LiveError> {
    if settings.key.is_some() && settings.format != Format::Cuegen {
        return Err(LiveError::KeyFormat {
            format: settings.format,
        });
    }
    let to = settings.to;
    let local = if to.is_ipv4() {
        SocketAddr::from(([0, 0, 0, 0], 0))
    } else {
        SocketAddr::from(([0u16; 8], 0))
    };
    let socket = UdpSocket::bind(local).map_err(|source| LiveError::Socket {
        what: "sending to",
        addr: to,
        source,
    })?;
    let mut beamng = BeamNgEncoder::new(settings.g, dt);
    let mut forza = ForzaEncoder::new(settings.g, dt);
    let mut report = ReplayReport::default();
    let start = Instant::now();
    for (k, y) in samples.iter().enumerate() {
        if stop.load(Ordering::Relaxed) {
            break;
        }
        sleep_until(start + Duration::from_secs_f64(k as f64 * dt / settings.speed));
        let sample = Sample {
            sequence: Some(k as u32),
            time: k as f64 * dt,
            y: *y,
        };
        let sent = match (settings.format, &settings.key) {
            (Format::Cuegen, None) => socket.send_to(&sample.encode(), to),
            (Format::Cuegen, Some(key)) => socket.send_to(&sample.encode_authenticated(key), to),
            (Format::BeamNg, _) => socket.send_to(&beamng.next(y).encode(), to),
            (Format::Forza, _) => socket.send_to(&forza.next(y).encode(), to),
        };
        match sent {
            Ok(_) => report.sent += 1,
            Err(_) => report.send_errors += 1,
        }
    }
    Ok(report)
}
