//! The cuegen v1 packets, byte by byte (docs/PROTOCOL.md): vehicle motion
//! in (`CUE1`) and setpoints out (`CUC1`). Little-endian throughout.

use mpc::{Command, FallbackAction, State, Status, MAX_DOF};

use crate::auth::{Key, TAG_LEN};
use crate::error::PacketError;

/// Size of a `CUE1` packet: magic, u32 sequence, f64 time, six f64.
pub const SAMPLE_LEN: usize = 4 + 4 + 8 + 6 * 8;
/// Size of an authenticated `CUE1` packet: the packet, then its 16-byte
/// tag.
pub const AUTH_SAMPLE_LEN: usize = SAMPLE_LEN + TAG_LEN;
/// Size of a `CUC1` header: magic, u32 sequence, f64 time, u16 status,
/// u16 fallback reason, u16 DoF count.
pub const COMMAND_HEADER_LEN: usize = 4 + 4 + 8 + 2 + 2 + 2;

/// One sample of vehicle motion at the driver's head: `y = [f_x, f_y, f_z,
/// ω_x, ω_y, ω_z]` in the body frame (SI; specific force including
/// gravity, `f_z ≈ +9.81` at rest), as in the CSV input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Sequence number (`None` for formats without one, such as BeamNG's).
    pub sequence: Option<u32>,
    /// Sender's time, s.
    pub time: f64,
    /// Specific force and body rates.
    pub y: [f64; 6],
}

impl Sample {
    /// Decodes a `CUE1` packet; rejects a wrong size or magic and NaN or
    /// infinite values.
    ///
    /// ```
    /// use live::Sample;
    /// let s = Sample { sequence: Some(7), time: 0.07, y: [0.0, 1.0, 9.81, 0.0, 0.0, 0.1] };
    /// assert_eq!(Sample::decode(&s.encode()), Ok(s));
    /// assert!(Sample::decode(&s.encode()[..10]).is_err());
    /// ```
    pub fn decode(bytes: &[u8]) -> Result<Sample, PacketError> {
        if bytes.len() != SAMPLE_LEN {
            return Err(PacketError::Size {
                expected: SAMPLE_LEN,
                got: bytes.len(),
            });
        }
        if &bytes[..4] != b"CUE1" {
            return Err(PacketError::Magic);
        }
        let time = f64_at(bytes, 8);
        let y = std::array::from_fn(|c| f64_at(bytes, 16 + 8 * c));
        check_finite("time", &[time])?;
        check_finite("y", &y)?;
        Ok(Sample {
            sequence: Some(u32::from_le_bytes(bytes[4..8].try_into().expect("4 bytes"))),
            time,
            y,
        })
    }

    /// Decodes an authenticated `CUE1` packet: the tag is verified first
    /// (in constant time), so anything but 80 bytes whose last 16 are the
    /// tag of the first 64 under `key` is [`PacketError::Unauthenticated`]
    /// and never parsed; then as [`Sample::decode`].
    ///
    /// ```
    /// use live::{Key, Sample};
    /// let key = Key::new([1; 32]);
    /// let s = Sample { sequence: Some(7), time: 0.07, y: [0.0, 1.0, 9.81, 0.0, 0.0, 0.1] };
    /// let packet = s.encode_authenticated(&key);
    /// assert_eq!(Sample::decode_authenticated(&packet, &key), Ok(s));
    /// assert!(Sample::decode_authenticated(&packet, &Key::new([2; 32])).is_err());
    /// assert!(Sample::decode_authenticated(&s.encode(), &key).is_err());
    /// ```
    pub fn decode_authenticated(bytes: &[u8], key: &Key) -> Result<Sample, PacketError> {
        if bytes.len() != AUTH_SAMPLE_LEN {
            return Err(PacketError::Unauthenticated);
        }
        let (packet, tag) = bytes.split_at(SAMPLE_LEN);
        if !key.verify(packet, tag) {
            return Err(PacketError::Unauthenticated);
        }
        Sample::decode(packet)
    }

    /// Encodes as an authenticated `CUE1` packet: [`Sample::encode`], then
    /// the tag of those 64 bytes under `key`.
    pub fn encode_authenticated(&self, key: &Key) -> [u8; AUTH_SAMPLE_LEN] {
        let packet = self.encode();
        let mut out = [0u8; AUTH_SAMPLE_LEN];
        out[..SAMPLE_LEN].copy_from_slice(&packet);
        out[SAMPLE_LEN..].copy_from_slice(&key.tag(&packet));
        out
    }

    /// Encodes as a `CUE1` packet (sequence 0 when there is none).
    pub fn encode(&self) -> [u8; SAMPLE_LEN] {
        let mut out = [0u8; SAMPLE_LEN];
        out[..4].copy_from_slice(b"CUE1");
        out[4..8].copy_from_slice(&self.sequence.unwrap_or(0).to_le_bytes());
        out[8..16].copy_from_slice(&self.time.to_le_bytes());
        for (c, v) in self.y.iter().enumerate() {
            out[16 + 8 * c..24 + 8 * c].copy_from_slice(&v.to_le_bytes());
        }
        out
    }
}

/// Status code of a command packet.
pub fn status_code(status: Status) -> u16 {
    match status {
        Status::Solved => 0,
        Status::ReducedAccuracy => 1,
        Status::Fallback { action, .. } => match action {
            FallbackAction::PreviousPlan => 2,
            FallbackAction::Brake => 3,
            _ => 4,
        },
        _ => 0xffff,
    }
}

/// Status code of a command while the platform returns to neutral.
pub const STATUS_PARKING: u16 = 5;

/// Fallback reason code of a command packet (0: none).
pub fn fallback_code(status: Status) -> u16 {
    match status {
        Status::Fallback { reason, .. } => reason.code(),
        _ => 0,
    }
}

/// A setpoint for the motion computer: the state at the start of the tick
/// and the acceleration held over it, with how it was obtained, and the
/// leg lengths when the chain has a hexapod geometry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setpoint {
    /// Tick number.
    pub sequence: u32,
    /// Time of the tick since the start of the run, s.
    pub time: f64,
    /// [`status_code`] (or [`STATUS_PARKING`]).
    pub status: u16,
    /// [`fallback_code`].
    pub fallback: u16,
    /// State at the start of the tick.
    pub state: State,
    /// Commanded accelerations, one per DoF.
    pub qdd: [f64; MAX_DOF],
    /// Leg lengths, m, if the chain has legs.
    pub legs: Option<[f64; 6]>,
}

impl Setpoint {
    /// The setpoint of `command` from `state` at tick `sequence`.
    pub fn new(sequence: u32, time: f64, state: &State, command: &Command) -> Self {
        let mut qdd = [0.0; MAX_DOF];
        qdd[..command.qdd().len()].copy_from_slice(command.qdd());
        Setpoint {
            sequence,
            time,
            status: status_code(command.status()),
            fallback: fallback_code(command.status()),
            state: *state,
            qdd,
            legs: None,
        }
    }

    /// Bytes of the `CUC1` packet: header, then `q, qd, qdd` of each DoF in
    /// turn, then six leg lengths if present. Writes into `out` and returns
    /// the length (`out` must hold `COMMAND_HEADER_LEN + 24·dof + 48`).
    pub fn encode(&self, out: &mut [u8]) -> usize {
        let n = self.state.dof();
        out[..4].copy_from_slice(b"CUC1");
        out[4..8].copy_from_slice(&self.sequence.to_le_bytes());
        out[8..16].copy_from_slice(&self.time.to_le_bytes());
        out[16..18].copy_from_slice(&self.status.to_le_bytes());
        out[18..20].copy_from_slice(&self.fallback.to_le_bytes());
        out[20..22].copy_from_slice(&(n as u16).to_le_bytes());
        let mut at = COMMAND_HEADER_LEN;
        for i in 0..n {
            for v in [self.state.q()[i], self.state.qd()[i], self.qdd[i]] {
                out[at..at + 8].copy_from_slice(&v.to_le_bytes());
                at += 8;
            }
        }
        for v in self.legs.iter().flatten() {
            out[at..at + 8].copy_from_slice(&v.to_le_bytes());
            at += 8;
        }
        at
    }

    /// Decodes a `CUC1` packet (the leg lengths are present when the packet
    /// is 48 bytes longer than the DoF need).
    ///
    /// ```
    /// use live::Setpoint;
    /// use mpc::State;
    /// let p = Setpoint { sequence: 3, time: 0.03, status: 0, fallback: 0,
    ///     state: State::new(&[0.1, -0.2], &[0.0, 0.5]).unwrap(),
    ///     qdd: { let mut a = [0.0; 16]; a[0] = 1.5; a }, legs: None };
    /// let mut buf = [0u8; 512];
    /// let len = p.encode(&mut buf);
    /// assert_eq!(Setpoint::decode(&buf[..len]), Ok(p));
    /// ```
    pub fn decode(bytes: &[u8]) -> Result<Setpoint, PacketError> {
        if bytes.len() < COMMAND_HEADER_LEN {
            return Err(PacketError::Size {
                expected: COMMAND_HEADER_LEN,
                got: bytes.len(),
            });
        }
        if &bytes[..4] != b"CUC1" {
            return Err(PacketError::Magic);
        }
        let u16_at = |at: usize| u16::from_le_bytes(bytes[at..at + 2].try_into().expect("2 bytes"));
        let n = usize::from(u16_at(20));
        let body = COMMAND_HEADER_LEN + 24 * n;
        let legs = match bytes.len() {
            len if n <= MAX_DOF && len == body => false,
            len if n <= MAX_DOF && len == body + 48 => true,
            got => {
                return Err(PacketError::Size {
                    expected: body,
                    got,
                })
            }
        };
        let (mut q, mut qd, mut qdd) = ([0.0; MAX_DOF], [0.0; MAX_DOF], [0.0; MAX_DOF]);
        for i in 0..n {
            let at = COMMAND_HEADER_LEN + 24 * i;
            (q[i], qd[i], qdd[i]) = (
                f64_at(bytes, at),
                f64_at(bytes, at + 8),
                f64_at(bytes, at + 16),
            );
        }
        Ok(Setpoint {
            sequence: u32::from_le_bytes(bytes[4..8].try_into().expect("4 bytes")),
            time: f64_at(bytes, 8),
            status: u16_at(16),
            fallback: u16_at(18),
            state: State::new(&q[..n], &qd[..n])
                .map_err(|_| PacketError::NonFinite { field: "state" })?,
            qdd,
            legs: legs.then(|| std::array::from_fn(|l| f64_at(bytes, body + 8 * l))),
        })
    }
}

fn f64_at(bytes: &[u8], at: usize) -> f64 {
    f64::from_le_bytes(bytes[at..at + 8].try_into().expect("8 bytes"))
}

pub(crate) fn check_finite(field: &'static str, values: &[f64]) -> Result<(), PacketError> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(PacketError::NonFinite { field })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Field offsets of the documented layout: a hand-built packet decodes
    /// to its fields; wrong magic, wrong size and NaN are rejected.
    #[test]
    fn cue1_layout() {
        let mut p = vec![];
        p.extend_from_slice(b"CUE1");
        p.extend_from_slice(&42u32.to_le_bytes());
        p.extend_from_slice(&1.5f64.to_le_bytes());
        for v in [0.1, 0.2, 9.8, 0.01, 0.02, 0.03f64] {
            p.extend_from_slice(&v.to_le_bytes());
        }
        let s = Sample::decode(&p).unwrap();
        assert_eq!(s.sequence, Some(42));
        assert_eq!(s.time, 1.5);
        assert_eq!(s.y, [0.1, 0.2, 9.8, 0.01, 0.02, 0.03]);
        let mut bad = p.clone();
        bad[0] = b'X';
        assert_eq!(Sample::decode(&bad), Err(PacketError::Magic));
        assert!(matches!(
            Sample::decode(&p[..63]),
            Err(PacketError::Size { .. })
        ));
        let mut nan = p.clone();
        nan[16..24].copy_from_slice(&f64::NAN.to_le_bytes());
        assert_eq!(
            Sample::decode(&nan),
            Err(PacketError::NonFinite { field: "y" })
        );
    }

    /// The test vector of docs/PROTOCOL.md ("Authenticated CUE1"), computed
    /// independently (Python's `hmac` module): key `00 01 … 1f`, sample 1
    /// at 0.01 s with `y = [0.5, −0.25, 9.81, 0.01, −0.02, 0.03]`.
    #[test]
    fn authenticated_test_vector() {
        let hex = |s: &str| -> Vec<u8> {
            (0..s.len())
                .step_by(2)
                .map(|i| u8::from_str_radix(&s[i..i + 2], 16).unwrap())
                .collect()
        };
        let key = Key::new(std::array::from_fn(|i| i as u8));
        let sample = Sample {
            sequence: Some(1),
            time: 0.01,
            y: [0.5, -0.25, 9.81, 0.01, -0.02, 0.03],
        };
        let packet = hex(concat!(
            "43554531010000007b14ae47e17a843f000000000000e03f000000000000d0bf",
            "1f85eb51b89e23407b14ae47e17a843f7b14ae47e17a94bfb81e85eb51b89e3f",
            "9d565927fe173927e457334e0d59579c"
        ));
        assert_eq!(sample.encode_authenticated(&key).to_vec(), packet);
        assert_eq!(Sample::decode_authenticated(&packet, &key), Ok(sample));
    }

    /// With a key: a flipped bit anywhere (packet or tag), a truncated tag,
    /// an untagged packet and a packet tagged under another key are all
    /// unauthenticated, never parsed; a valid tag on a malformed packet is
    /// malformed.
    #[test]
    fn forged_packets_are_unauthenticated() {
        let key = Key::new([9; 32]);
        let sample = Sample {
            sequence: Some(3),
            time: 0.3,
            y: [1.0, 0.0, 9.81, 0.0, 0.0, 0.0],
        };
        let good = sample.encode_authenticated(&key);
        for byte in 0..AUTH_SAMPLE_LEN {
            let mut forged = good;
            forged[byte] ^= 0x01;
            assert_eq!(
                Sample::decode_authenticated(&forged, &key),
                Err(PacketError::Unauthenticated),
                "bit flipped in byte {byte}"
            );
        }
        for len in [0, SAMPLE_LEN, SAMPLE_LEN + 8, AUTH_SAMPLE_LEN - 1] {
            assert_eq!(
                Sample::decode_authenticated(&good[..len], &key),
                Err(PacketError::Unauthenticated),
                "{len} bytes"
            );
        }
        let other = sample.encode_authenticated(&Key::new([8; 32]));
        assert_eq!(
            Sample::decode_authenticated(&other, &key),
            Err(PacketError::Unauthenticated)
        );
        let mut bad = sample.encode();
        bad[0] = b'X';
        let mut tagged = [0u8; AUTH_SAMPLE_LEN];
        tagged[..SAMPLE_LEN].copy_from_slice(&bad);
        tagged[SAMPLE_LEN..].copy_from_slice(&key.tag(&bad));
        assert_eq!(
            Sample::decode_authenticated(&tagged, &key),
            Err(PacketError::Magic)
        );
    }

    /// A command packet with leg lengths round-trips; a truncated one is
    /// rejected.
    #[test]
    fn cuc1_round_trip_with_legs() {
        let mut qdd = [0.0; MAX_DOF];
        qdd[..3].copy_from_slice(&[1.0, -2.0, 3.0]);
        let p = Setpoint {
            sequence: 9,
            time: 0.09,
            status: 3,
            fallback: 6,
            state: State::new(&[0.1, 0.2, 0.3], &[-0.1, -0.2, -0.3]).unwrap(),
            qdd,
            legs: Some([0.7; 6]),
        };
        let mut buf = [0u8; 512];
        let len = p.encode(&mut buf);
        assert_eq!(len, COMMAND_HEADER_LEN + 3 * 24 + 48);
        assert_eq!(Setpoint::decode(&buf[..len]), Ok(p));
        assert!(Setpoint::decode(&buf[..len - 1]).is_err());
    }
}
