//! What `serve` takes from the network each tick: a bounded drain of the
//! socket, the source policy, decoding (and verifying), the order of the
//! accepted sender's stream, and the reference that results.

use std::net::{SocketAddr, UdpSocket};
use std::time::{Duration, Instant};

use crate::auth::Key;
use crate::beamng::BeamNgMotion;
use crate::error::PacketError;
use crate::format::Format;
use crate::forza::ForzaMotion;
use crate::packet::Sample;
use crate::serve::ServeReport;
use crate::source::SourcePolicy;
use crate::stream::{Order, Stream, Verdict};

/// The longest sleep while waiting for a tick with no packet waiting: a
/// flood of up to about 200,000 packets a second fills less than the
/// kernel's default receive buffer (about 270 small datagrams) meanwhile.
pub(crate) const POLL: Duration = Duration::from_millis(1);

/// How the packets are read and judged.
#[derive(Clone, Debug)]
pub(crate) struct InboxSettings {
    /// The packet format.
    pub format: Format,
    /// Gravity, m/s².
    pub g: f64,
    /// The head from the vehicle's reference point (BeamNG, Forza), m.
    pub head: [f64; 3],
    /// The key, if packets must be authenticated.
    pub key: Option<Key>,
    /// Whose packets are used.
    pub sources: SourcePolicy,
    /// How long the accepted sender may be silent before it loses the
    /// latch (and its next packet may restart its stream).
    pub silence: Duration,
    /// At most this many packets per drain.
    pub max_packets: usize,
    /// At most this long per drain.
    pub max_time: Duration,
}

/// A decoded packet.
enum Packet {
    /// Vehicle motion.
    Motion(Sample, Order),
    /// A packet that says the vehicle is not driving (Forza's
    /// `IsRaceOn = 0`): the sender is there, but there is nothing to cue.
    Idle,
}

/// The accepted sender.
struct Sender {
    addr: SocketAddr,
    /// Its last valid packet (keeps the latch).
    heard: Instant,
    /// Its last motion packet, if any (a silence before the next one may
    /// restart its stream).
    moved: Option<Instant>,
    stream: Stream,
}

/// The newest accepted sample and the bookkeeping of what arrived.
pub(crate) struct Inbox {
    settings: InboxSettings,
    sender: Option<Sender>,
    newest: Option<(Sample, Instant)>,
    buffer: [u8; 2048],
}

impl Inbox {
    /// An inbox that has received nothing.
    pub(crate) fn new(settings: InboxSettings) -> Self {
        Inbox {
            settings,
            sender: None,
            newest: None,
            buffer: [0; 2048],
        }
    }

    /// Reads packets as they arrive until `due` (sleeping at most
    /// [`POLL`] at a time while none is waiting), then drains the socket
    /// within the budgets ([`Inbox::drain`]).
    pub(crate) fn receive_until(
        &mut self,
        socket: &UdpSocket,
        due: Instant,
        report: &mut ServeReport,
    ) {
        loop {
            let now = Instant::now();
            if now >= due {
                break;
            }
            match socket.recv_from(&mut self.buffer) {
                Ok((len, from)) => self.take(len, from, now, report),
                Err(_) => std::thread::sleep((due - now).min(POLL)),
            }
        }
        self.drain(socket, report);
    }

    /// Takes the packets waiting on `socket`, without blocking, up to the
    /// packet and time budgets; if packets are left waiting, the tick is
    /// counted as an overflow.
    pub(crate) fn drain(&mut self, socket: &UdpSocket, report: &mut ServeReport) {
        let start = Instant::now();
        let mut taken = 0;
        loop {
            if taken >= self.settings.max_packets || start.elapsed() >= self.settings.max_time {
                if socket.peek_from(&mut self.buffer).is_ok() {
                    report.overflow += 1;
                }
                break;
            }
            let Ok((len, from)) = socket.recv_from(&mut self.buffer) else {
                break;
            };
            taken += 1;
            self.take(len, from, Instant::now(), report);
        }
        report.drain_max = report.drain_max.max(start.elapsed());
    }

    /// Judges the packet of `len` bytes in the buffer, from `from`, at
    /// `now`.
    fn take(&mut self, len: usize, from: SocketAddr, now: Instant, report: &mut ServeReport) {
        report.received += 1;
        let latches = self.settings.sources.latches();
        let silence = self.settings.silence;
        let taken_by_other = self
            .sender
            .as_ref()
            .is_some_and(|s| latches && s.addr != from && now - s.heard <= silence);
        if !self.settings.sources.admits(from.ip()) || taken_by_other {
            report.foreign += 1;
            return;
        }
        let packet = match self.decode(len) {
            Ok(p) => p,
            Err(PacketError::Unauthenticated) => {
                report.unauthenticated += 1;
                return;
            }
            Err(_) => {
                report.malformed += 1;
                return;
            }
        };
        let same = |s: &Sender| !latches || s.addr == from;
        if !self.sender.as_ref().is_some_and(same) {
            report.senders += 1;
            self.sender = Some(Sender {
                addr: from,
                heard: now,
                moved: None,
                stream: Stream::new(self.settings.key.is_none()),
            });
        }
        let Some(sender) = self.sender.as_mut() else {
            return;
        };
        sender.heard = now;
        let Packet::Motion(sample, order) = packet else {
            report.idle += 1;
            return;
        };
        let after_silence = sender.moved.is_some_and(|t| now - t > silence);
        sender.moved = Some(now);
        match sender.stream.judge(order, after_silence) {
            Verdict::Duplicate => report.duplicates += 1,
            Verdict::Late => report.late += 1,
            verdict => {
                match verdict {
                    Verdict::Next { dropped } => report.dropped += dropped,
                    _ => report.restarts += 1,
                }
                self.newest = Some((sample, now));
                report.used += 1;
            }
        }
    }

    fn decode(&self, len: usize) -> Result<Packet, PacketError> {
        let bytes = &self.buffer[..len];
        let s = &self.settings;
        let counted = |sample: Sample| {
            let order = Order::Counter(sample.sequence.unwrap_or(0));
            Packet::Motion(sample, order)
        };
        Ok(match (s.format, &s.key) {
            (Format::Cuegen, None) => counted(Sample::decode(bytes)?),
            (Format::Cuegen, Some(key)) => counted(Sample::decode_authenticated(bytes, key)?),
            (Format::BeamNg, _) => Packet::Motion(
                BeamNgMotion::decode(bytes)?.to_sample(0.0, s.g, s.head)?,
                Order::Unordered,
            ),
            (Format::Forza, _) => {
                let m = ForzaMotion::decode(bytes)?;
                if m.is_race_on {
                    Packet::Motion(m.to_sample(s.g, s.head), Order::Millis(m.timestamp_ms))
                } else {
                    Packet::Idle
                }
            }
        })
    }

    /// The reference of this tick: the newest sample, fading to `neutral`
    /// with time constant `fade` once the sender has been silent longer
    /// than the silence timeout (neutral before the first sample).
    pub(crate) fn reference(&self, neutral: &[f64; 6], fade: f64) -> [f64; 6] {
        let Some((sample, arrived)) = self.newest else {
            return *neutral;
        };
        let quiet = arrived
            .elapsed()
            .saturating_sub(self.settings.silence)
            .as_secs_f64();
        if quiet == 0.0 {
            return sample.y;
        }
        let keep = (-quiet / fade).exp();
        std::array::from_fn(|c| neutral[c] + keep * (sample.y[c] - neutral[c]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn new_inbox(max_packets: usize, max_time: Duration) -> Inbox {
        Inbox::new(InboxSettings {
            format: Format::Cuegen,
            g: 9.81,
            head: [0.0; 3],
            key: None,
            sources: SourcePolicy::FirstSender,
            silence: Duration::from_millis(500),
            max_packets,
            max_time,
        })
    }

    /// A socket with `n` `CUE1` packets waiting, numbered from 0.
    fn waiting(n: u32) -> UdpSocket {
        let socket = UdpSocket::bind("127.0.0.1:0").unwrap();
        let to = socket.local_addr().unwrap();
        let sender = UdpSocket::bind("127.0.0.1:0").unwrap();
        for k in 0..n {
            let s = Sample {
                sequence: Some(k),
                time: 0.0,
                y: [f64::from(k), 0.0, 9.81, 0.0, 0.0, 0.0],
            };
            sender.send_to(&s.encode(), to).unwrap();
        }
        // Loopback queues a datagram on the receiver before send_to
        // returns; the sleep is slack only.
        std::thread::sleep(Duration::from_millis(20));
        socket.set_nonblocking(true).unwrap();
        socket
    }

    /// A drain reads at most its packet budget and counts a tick with
    /// packets left waiting as an overflow; the next drains read on, and
    /// the newest packet read is the reference.
    #[test]
    fn drain_stops_at_the_packet_budget() {
        let socket = waiting(20);
        let mut inbox = new_inbox(8, Duration::from_secs(1));
        let mut report = ServeReport::default();
        inbox.drain(&socket, &mut report);
        assert_eq!((report.received, report.used, report.overflow), (8, 8, 1));
        assert_eq!(inbox.reference(&[0.0; 6], 1.0)[0], 7.0);
        inbox.drain(&socket, &mut report);
        inbox.drain(&socket, &mut report);
        assert_eq!((report.received, report.overflow), (20, 2));
        assert_eq!(inbox.reference(&[0.0; 6], 1.0)[0], 19.0);
    }

    /// A drain whose time budget is spent reads nothing more and counts
    /// the overflow.
    #[test]
    fn drain_stops_at_the_time_budget() {
        let socket = waiting(5);
        let mut inbox = new_inbox(1024, Duration::ZERO);
        let mut report = ServeReport::default();
        inbox.drain(&socket, &mut report);
        assert_eq!((report.received, report.overflow), (0, 1));
        let mut inbox = new_inbox(1024, Duration::from_secs(1));
        inbox.drain(&socket, &mut report);
        assert_eq!((report.received, report.overflow), (5, 1));
    }

    /// Reading while waiting returns at the due time, having read what
    /// came.
    #[test]
    fn receive_until_returns_at_the_due_time() {
        let socket = waiting(3);
        let mut inbox = new_inbox(1024, Duration::from_millis(1));
        let mut report = ServeReport::default();
        let due = Instant::now() + Duration::from_millis(30);
        inbox.receive_until(&socket, due, &mut report);
        let after = Instant::now();
        assert!(after >= due && after < due + Duration::from_millis(20));
        assert_eq!(report.received, 3);
    }
}
