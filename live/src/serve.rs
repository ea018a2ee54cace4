//! The live loop: vehicle motion in over UDP, the cueing controller at its
//! own rate on a monotonic clock, a setpoint out every tick, and back to
//! neutral at the end.

use std::net::{SocketAddr, UdpSocket};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use mpc::{Chain, Command, MotionCueing, Park, State, MAX_DOF};

use crate::auth::Key;
use crate::error::LiveError;
use crate::format::Format;
use crate::inbox::{Inbox, InboxSettings};
use crate::packet::{Setpoint, COMMAND_HEADER_LEN, STATUS_PARKING};
use crate::source::SourcePolicy;

/// How [`serve`] runs; build with [`ServeSettings::new`] and the `with_*`
/// setters, each with a documented default.
#[derive(Clone, Debug, PartialEq)]
pub struct ServeSettings {
    listen: SocketAddr,
    send: SocketAddr,
    format: Format,
    duration: Option<Duration>,
    silence: Duration,
    fade: f64,
    deadline: Option<Duration>,
    head: [f64; 3],
    park_fraction: f64,
    park_timeout: Duration,
    output_rate: Option<f64>,
    sources: SourcePolicy,
    key: Option<Key>,
    drain_packets: usize,
    drain_time: Option<Duration>,
}

impl ServeSettings {
    /// Listening for vehicle motion on `listen`, sending setpoints to
    /// `send`.
    pub fn new(listen: SocketAddr, send: SocketAddr) -> Self {
        ServeSettings {
            listen,
            send,
            format: Format::Cuegen,
            duration: None,
            silence: Duration::from_millis(500),
            fade: 1.0,
            deadline: None,
            head: [0.0; 3],
            park_fraction: 0.25,
            park_timeout: Duration::from_secs(30),
            output_rate: None,
            sources: SourcePolicy::FirstSender,
            key: None,
            drain_packets: 1024,
            drain_time: None,
        }
    }
    /// Input format. Default [`Format::Cuegen`].
    pub fn with_format(mut self, format: Format) -> Self {
        self.format = format;
        self
    }
    /// Stop after this long (then park). Default: until stopped.
    pub fn with_duration(mut self, duration: Option<Duration>) -> Self {
        self.duration = duration;
        self
    }
    /// How long the sender may be silent before the reference fades to
    /// neutral, the sender loses the latch to the next valid sender, and
    /// its next packet may restart its stream. Default 0.5 s.
    pub fn with_silence(mut self, silence: Duration) -> Self {
        self.silence = silence;
        self
    }
    /// Time constant of that fade, s (`> 0`). Default 1 s.
    pub fn with_fade(mut self, seconds: f64) -> Self {
        self.fade = seconds;
        self
    }
    /// A step longer than this is a deadline miss. Default: the tick.
    pub fn with_deadline(mut self, deadline: Option<Duration>) -> Self {
        self.deadline = deadline;
        self
    }
    /// Where the driver's head is from the reference point of BeamNG's or
    /// Forza's vehicle, body frame, m. Default `[0, 0, 0]`.
    pub fn with_head(mut self, head: [f64; 3]) -> Self {
        self.head = head;
        self
    }
    /// Fraction of the velocity and acceleration limits for the return to
    /// neutral, `(0, 1]`. Default 0.25.
    pub fn with_park_fraction(mut self, fraction: f64) -> Self {
        self.park_fraction = fraction;
        self
    }
    /// Whose packets are used. Default [`SourcePolicy::FirstSender`].
    pub fn with_sources(mut self, sources: SourcePolicy) -> Self {
        self.sources = sources;
        self
    }
    /// The key `CUE1` packets must be tagged with (docs/PROTOCOL.md,
    /// "Authenticated CUE1"); only with [`Format::Cuegen`]. Default none:
    /// untagged packets.
    pub fn with_key(mut self, key: Option<Key>) -> Self {
        self.key = key;
        self
    }
    /// The most packets one tick reads (`≥ 1`), and the most time it
    /// spends reading them (`None`: 10 % of the tick); packets left waiting
    /// are read at the next tick, or dropped by the kernel when its buffer
    /// is full, and the tick counts as an overflow. Default 1024 packets,
    /// 10 % of the tick.
    pub fn with_drain_budget(mut self, packets: usize, time: Option<Duration>) -> Self {
        self.drain_packets = packets;
        self.drain_time = time;
        self
    }
    /// Setpoints per second, a whole multiple of the controller's rate:
    /// each tick's command is sent `rate · dt` times, sampled exactly along
    /// its constant acceleration (a 20 Hz controller feeding a 100 Hz
    /// motion computer). Default: one setpoint per tick.
    pub fn with_output_rate(mut self, rate: Option<f64>) -> Self {
        self.output_rate = rate;
        self
    }
}

/// Setpoints per controller tick at `rate` (Hz) for a step of `dt` s: a
/// whole number `≥ 1`, or the error that says why not.
fn setpoints_per_tick(rate: Option<f64>, dt: f64) -> Result<u32, LiveError> {
    let Some(rate) = rate else { return Ok(1) };
    mpc::samples_per_tick(rate, dt).ok_or(LiveError::OutputRate { rate, dt })
}

/// What a live run did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ServeReport {
    /// Packets received (all, valid or not).
    pub received: u64,
    /// Samples used as the newest reference.
    pub used: u64,
    /// Sequence numbers skipped: packets lost on the way.
    pub dropped: u64,
    /// Packets with a sequence number already seen.
    pub duplicates: u64,
    /// Packets older than one already used (reordered, late).
    pub late: u64,
    /// Packets of the wrong size or magic, with NaN or infinite values, or
    /// inconsistent (from a sender that may send).
    pub malformed: u64,
    /// Packets from a sender that may not send: outside `--allow`, or
    /// another sender while the latched one is live. Never decoded.
    pub foreign: u64,
    /// With a key: packets without a valid tag (untagged, forged, altered,
    /// truncated). Never used.
    pub unauthenticated: u64,
    /// Times the accepted sender started its stream again (its sequence
    /// went back by more than the window, or back after a silence); the
    /// packet is used.
    pub restarts: u64,
    /// Senders that took the latch (a new one after each release).
    pub senders: u64,
    /// Packets saying the vehicle is not driving (Forza's `IsRaceOn = 0`):
    /// not used, the reference fades as in a silence.
    pub idle: u64,
    /// Ticks whose drain stopped at its budget with packets still waiting.
    pub overflow: u64,
    /// The longest drain of one tick (the bounded read at the tick, after
    /// the reading while waiting for it).
    pub drain_max: Duration,
    /// The latest a cueing step started after its tick was due.
    pub start_late_max: Duration,
    /// Ticks of the cueing controller.
    pub ticks: u64,
    /// Ticks whose step took longer than the deadline.
    pub deadline_misses: u64,
    /// Ticks whose command was a fallback.
    pub fallbacks: u64,
    /// Ticks of the return to neutral.
    pub parking_ticks: u64,
    /// Whether the platform reached neutral at the end.
    pub parked: bool,
    /// Setpoints that could not be sent (the receiver is not listening).
    pub send_errors: u64,
    /// Setpoints sent (every tick's, parking included).
    pub setpoints: u64,
    /// Step time of each tick (the cueing ticks, not the parking).
    pub step_times: Vec<Duration>,
}

/// One cueing tick, for an observer.
#[derive(Clone, Copy, Debug)]
pub struct Tick<'a> {
    /// Tick number from 0.
    pub index: u64,
    /// The reference sample the controller got.
    pub reference: &'a [f64; 6],
    /// The setpoint sent.
    pub setpoint: &'a Setpoint,
}

/// Runs `controller` live on `chain` (gravity `g`) until the duration is
/// over or `stop` is set, then parks the platform (see the module doc and
/// docs/PROTOCOL.md); `observer` sees every cueing tick. The controller
/// gets one row each tick, the newest sample (or the fade to neutral when
/// the sender is silent): wrap it in [`mpc::Previewed`] for a predictor.
/// The loop never waits on the network beyond a tick's due time: between
/// ticks it reads packets as they arrive (so that a flood it can keep up
/// with does not fill the kernel's buffer and crowd out the sender's
/// packets), and at the tick it drains what is left within the drain
/// budget. After the sockets are open it allocates nothing but the
/// step-time record.
pub fn serve(
    settings: &ServeSettings,
    chain: &dyn Chain,
    g: f64,
    controller: &mut dyn MotionCueing,
    stop: &AtomicBool,
    observer: &mut dyn FnMut(&Tick<'_>),
) -> Result<ServeReport, LiveError> {
    if settings.key.is_some() && settings.format != Format::Cuegen {
        return Err(LiveError::KeyFormat {
            format: settings.format,
        });
    }
    let socket = |what, addr: SocketAddr| move |source| LiveError::Socket { what, addr, source };
    let input =
        UdpSocket::bind(settings.listen).map_err(socket("listening on", settings.listen))?;
    input
        .set_nonblocking(true)
        .map_err(socket("listening on", settings.listen))?;
    let local = if settings.send.is_ipv4() {
        SocketAddr::from(([0, 0, 0, 0], 0))
    } else {
        SocketAddr::from(([0u16; 8], 0))
    };
    let output = UdpSocket::bind(local).map_err(socket("sending to", settings.send))?;
    output
        .set_nonblocking(true)
        .map_err(socket("sending to", settings.send))?;

    let dt = controller.dt();
    let n = chain.dof();
    let mut out = Emitter {
        socket: output,
        to: settings.send,
        legs: chain.legs(),
        per_tick: setpoints_per_tick(settings.output_rate, dt)?,
        start: Instant::now(),
        buffer: [0u8; COMMAND_HEADER_LEN + 24 * MAX_DOF + 48],
    };
    let neutral = [0.0, 0.0, g, 0.0, 0.0, 0.0];
    let deadline = mpc::step_deadline(settings.deadline, dt);
    let expected_ticks = settings
        .duration
        .map_or(360_000, |d| (d.as_secs_f64() / dt) as usize + 1);
    let mut report = ServeReport {
        step_times: Vec::with_capacity(expected_ticks),
        ..ServeReport::default()
    };
    let mut inbox = Inbox::new(InboxSettings {
        format: settings.format,
        g,
        head: settings.head,
        key: settings.key.clone(),
        sources: settings.sources.clone(),
        silence: settings.silence,
        max_packets: settings.drain_packets.max(1),
        max_time: settings
            .drain_time
            .unwrap_or(Duration::from_secs_f64(0.1 * dt)),
    });
    let mut state = State::neutral(n)?;
    let start = out.start;
    let mut tick = 0u64;
    loop {
        let due = start + Duration::from_secs_f64(tick as f64 * dt);
        let over = settings.duration.is_some_and(|d| due - start >= d);
        if over || stop.load(Ordering::Relaxed) {
            break;
        }
        inbox.receive_until(&input, due, &mut report);
        let reference = inbox.reference(&neutral, settings.fade);
        let begin = Instant::now();
        report.start_late_max = report
            .start_late_max
            .max(begin.saturating_duration_since(due));
        let command = controller.step(&state, &[reference]);
        let took = begin.elapsed();
        if report.step_times.len() < report.step_times.capacity() {
            report.step_times.push(took);
        }
        report.deadline_misses += u64::from(took > deadline);
        report.fallbacks += u64::from(command.status().is_fallback());
        let setpoint = out.send_tick(tick, dt, &state, &command, None, &mut report);
        observer(&Tick {
            index: tick,
            reference: &reference,
            setpoint: &setpoint,
        });
        state = advance(&state, &command, dt);
        report.ticks += 1;
        tick += 1;
    }

    let mut park = Park::new(chain, dt, settings.park_fraction)?;
    let park_ticks = (settings.park_timeout.as_secs_f64() / dt) as u64;
    while !park.is_parked(&state) && report.parking_ticks < park_ticks {
        let due = start + Duration::from_secs_f64(tick as f64 * dt);
        sleep_until(due);
        let command = park.step(&state, &[]);
        out.send_tick(
            tick,
            dt,
            &state,
            &command,
            Some(STATUS_PARKING),
            &mut report,
        );
        state = advance(&state, &command, dt);
        report.parking_ticks += 1;
        tick += 1;
    }
    report.parked = park.is_parked(&state);
    Ok(report)
}

/// The setpoints going out: `per_tick` per controller tick, numbered from
/// 0, with the leg lengths when the chain has legs.
struct Emitter<'a> {
    socket: UdpSocket,
    to: SocketAddr,
    legs: Option<&'a dyn mpc::Legs>,
    per_tick: u32,
    start: Instant,
    buffer: [u8; COMMAND_HEADER_LEN + 24 * MAX_DOF + 48],
}

impl Emitter<'_> {
    /// Sends the setpoints of tick `tick` (command `command` from `state`,
    /// held over `dt`): the first at once, the others at their times along
    /// the constant acceleration; returns the first.
    fn send_tick(
        &mut self,
        tick: u64,
        dt: f64,
        state: &State,
        command: &Command,
        status: Option<u16>,
        report: &mut ServeReport,
    ) -> Setpoint {
        let step = dt / f64::from(self.per_tick);
        let mut first = None;
        for j in 0..self.per_tick {
            let offset = f64::from(j) * step;
            let time = tick as f64 * dt + offset;
            if j > 0 {
                sleep_until(self.start + Duration::from_secs_f64(time));
            }
            let at = advance(state, command, offset);
            let sequence = tick * u64::from(self.per_tick) + u64::from(j);
            let mut setpoint = Setpoint::new(sequence as u32, time, &at, command);
            if let Some(status) = status {
                setpoint.status = status;
            }
            if let Some(legs) = self.legs {
                let mut length = [0.0; 6];
                legs.leg_lengths(at.q(), &mut length);
                setpoint.legs = Some(length);
            }
            let len = setpoint.encode(&mut self.buffer);
            if self.socket.send_to(&self.buffer[..len], self.to).is_err() {
                report.send_errors += 1;
            }
            report.setpoints += 1;
            first.get_or_insert(setpoint);
        }
        first.expect("at least one setpoint per tick")
    }
}

fn advance(state: &State, command: &Command, dt: f64) -> State {
    state.advanced(command.qdd(), dt).unwrap_or(*state)
}

/// Sleeps until `due` (returns at once if it has passed).
pub(crate) fn sleep_until(due: Instant) {
    let now = Instant::now();
    if due > now {
        std::thread::sleep(due - now);
    }
}
