//! Forza's "Data Out" packets (Forza Motorsport 7 and 2023, Forza Horizon
//! 4 and 5) and their conversion to specific force and body rates in
//! cuegen's body frame (docs/PROTOCOL.md, "Forza Data Out").
//!
//! Every format begins with the 232-byte Sled structure; Dash (311 bytes),
//! Forza Horizon's (324) and Forza Motorsport 2023's (331) add fields after
//! it, which are skipped. Little-endian; the fields read:
//!
//! | offset | type | field |
//! |---|---|---|
//! | 0 | s32 | `IsRaceOn` (1 racing, 0 in menus or paused) |
//! | 4 | u32 | `TimestampMS` (wraps to 0 eventually) |
//! | 20 | 3 × f32 | `AccelerationX/Y/Z`, m/s² |
//! | 32 | 3 × f32 | `VelocityX/Y/Z`, m/s |
//! | 44 | 3 × f32 | `AngularVelocityX/Y/Z`, rad/s |
//! | 56 | 3 × f32 | `Yaw`, `Pitch`, `Roll`, rad |
//!
//! Vectors are in the car's frame, X right, Y up, Z forward (a left-handed
//! frame); the angular velocity's X is pitch, Y yaw, Z roll. Conventions
//! taken, since the documentation gives no signs: rotations follow the
//! left-hand rule of that frame (positive yaw turns right, positive pitch
//! lowers the nose, positive roll raises the right side), the angles are
//! yaw, then pitch, then roll, and the acceleration excludes gravity. Then,
//! in cuegen's frame (x forward, y left, z up; z-y'-x'' Euler angles
//! `φ = −Roll`, `θ = Pitch`, `ψ = −Yaw`):
//!
//! ```text
//! a = [A_Z, −A_X, A_Y],   ω = [−Ω_Z, Ω_X, −Ω_Y],   f = a + g [−sin θ, sin φ cos θ, cos φ cos θ]
//! ```
//!
//! plus `ω × (ω × r)` for a head `r` from the car's reference point (the
//! packet has no angular acceleration, so `ω̇ × r` is left out).

use cuegen_runtime::euler_rates;

use crate::attitude::{cross, dot, gravity_in_body, rotation};
use crate::error::PacketError;
use crate::packet::{check_finite, Sample};

/// Size of a Sled packet.
pub const FORZA_SLED_LEN: usize = 232;
/// The sizes of Forza's packets: Sled, Dash, Forza Horizon 4/5, Forza
/// Motorsport 2023.
pub const FORZA_LENS: [usize; 4] = [FORZA_SLED_LEN, 311, 324, 331];

/// The fields of a Forza Data Out packet that cueing needs, in the car's
/// frame as sent (X right, Y up, Z forward), as `f64`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ForzaMotion {
    /// `IsRaceOn ≠ 0`: driving (not in menus or paused).
    pub is_race_on: bool,
    /// `TimestampMS`, ms.
    pub timestamp_ms: u32,
    /// `AccelerationX/Y/Z`, m/s², without gravity.
    pub acceleration: [f64; 3],
    /// `VelocityX/Y/Z`, m/s.
    pub velocity: [f64; 3],
    /// `AngularVelocityX/Y/Z` (pitch, yaw, roll rates), rad/s.
    pub angular_velocity: [f64; 3],
    /// `Yaw`, rad.
    pub yaw: f64,
    /// `Pitch`, rad.
    pub pitch: f64,
    /// `Roll`, rad.
    pub roll: f64,
}

impl ForzaMotion {
    /// Decodes a Forza packet of any of [`FORZA_LENS`]; rejects another
    /// size and NaN or infinite values in the fields read.
    pub fn decode(bytes: &[u8]) -> Result<Self, PacketError> {
        if !FORZA_LENS.contains(&bytes.len()) {
            return Err(PacketError::Sizes {
                expected: &FORZA_LENS,
                got: bytes.len(),
            });
        }
        let word = |at: usize| -> [u8; 4] { bytes[at..at + 4].try_into().expect("4 bytes") };
        let f = |at: usize| f64::from(f32::from_le_bytes(word(at)));
        let three = |at: usize| [f(at), f(at + 4), f(at + 8)];
        let m = ForzaMotion {
            is_race_on: i32::from_le_bytes(word(0)) != 0,
            timestamp_ms: u32::from_le_bytes(word(4)),
            acceleration: three(20),
            velocity: three(32),
            angular_velocity: three(44),
            yaw: f(56),
            pitch: f(60),
            roll: f(64),
        };
        check_finite("forza acceleration", &m.acceleration)?;
        check_finite("forza velocity", &m.velocity)?;
        check_finite("forza angular velocity", &m.angular_velocity)?;
        check_finite("forza yaw, pitch, roll", &[m.yaw, m.pitch, m.roll])?;
        Ok(m)
    }

    /// Encodes as a Sled packet (values rounded to `f32`, the fields not
    /// modelled zero).
    pub fn encode(&self) -> [u8; FORZA_SLED_LEN] {
        let mut out = [0u8; FORZA_SLED_LEN];
        out[..4].copy_from_slice(&i32::from(self.is_race_on).to_le_bytes());
        out[4..8].copy_from_slice(&self.timestamp_ms.to_le_bytes());
        let fields = [
            self.acceleration,
            self.velocity,
            self.angular_velocity,
            [self.yaw, self.pitch, self.roll],
        ];
        for (i, v) in fields.iter().flatten().enumerate() {
            out[20 + 4 * i..24 + 4 * i].copy_from_slice(&(*v as f32).to_le_bytes());
        }
        out
    }

    /// Specific force and body rates at `head` (cuegen's body frame, m,
    /// from the car's reference point), with gravity `g` (see the module
    /// doc), as a sample at `TimestampMS`.
    ///
    /// ```
    /// use live::ForzaMotion;
    /// // Braking at 8 m/s², level: the acceleration points backwards (−Z).
    /// let braking = ForzaMotion { is_race_on: true, acceleration: [0.0, 0.0, -8.0], ..Default::default() };
    /// assert_eq!(braking.to_sample(9.81, [0.0; 3]).y, [-8.0, 0.0, 9.81, 0.0, 0.0, 0.0]);
    /// ```
    pub fn to_sample(&self, g: f64, head: [f64; 3]) -> Sample {
        let [phi, theta, _] = self.head_angles();
        let a = to_head_frame(self.acceleration);
        let gravity = gravity_in_body(phi, theta, g);
        let omega = rates_to_head_frame(self.angular_velocity);
        let centripetal = cross(&omega, &cross(&omega, &head));
        let f: [f64; 3] = std::array::from_fn(|c| a[c] + gravity[c] + centripetal[c]);
        Sample {
            sequence: None,
            time: f64::from(self.timestamp_ms) * 1e-3,
            y: [f[0], f[1], f[2], omega[0], omega[1], omega[2]],
        }
    }

    /// cuegen's Euler angles `[φ, θ, ψ]` of the car.
    fn head_angles(&self) -> [f64; 3] {
        [-self.roll, self.pitch, -self.yaw]
    }
}

/// A vector of Forza's car frame (X right, Y up, Z forward) in cuegen's
/// (x forward, y left, z up).
fn to_head_frame(v: [f64; 3]) -> [f64; 3] {
    [v[2], -v[0], v[1]]
}

/// The inverse of [`to_head_frame`].
fn from_head_frame(v: [f64; 3]) -> [f64; 3] {
    [-v[1], v[2], v[0]]
}

/// Forza's angular velocity (left-hand rule in its left-handed frame) as
/// cuegen's body rates: the mirror flips the sign of every rotation.
fn rates_to_head_frame(w: [f64; 3]) -> [f64; 3] {
    [-w[2], w[0], -w[1]]
}

/// The inverse of [`rates_to_head_frame`].
fn rates_from_head_frame(omega: [f64; 3]) -> [f64; 3] {
    [omega[1], -omega[2], -omega[0]]
}

/// Makes Forza packets of a drive given as samples at the car's reference
/// point (for `cuegen replay --format forza`): the attitude is integrated
/// from the body rates, the acceleration is `f` less gravity, the velocity
/// is integrated in the world and sent in the car's frame, `TimestampMS`
/// counts the sample times; so [`ForzaMotion::to_sample`] gives the samples
/// back (to `f32` rounding).
#[derive(Clone, Debug)]
pub struct ForzaEncoder {
    g: f64,
    dt: f64,
    step: u64,
    angles: [f64; 3],
    velocity: [f64; 3],
}

impl ForzaEncoder {
    /// An encoder for samples every `dt` s, starting level at rest at
    /// time 0.
    pub fn new(g: f64, dt: f64) -> Self {
        ForzaEncoder {
            g,
            dt,
            step: 0,
            angles: [0.0; 3],
            velocity: [0.0; 3],
        }
    }

    /// The packet of the next sample `y` (then advances one step).
    pub fn next(&mut self, y: &[f64; 6]) -> ForzaMotion {
        let [phi, theta, psi] = self.angles;
        let r = rotation(phi, theta, psi);
        let gravity = gravity_in_body(phi, theta, self.g);
        let a_body: [f64; 3] = std::array::from_fn(|c| y[c] - gravity[c]);
        let v_body: [f64; 3] =
            std::array::from_fn(|i| (0..3).map(|k| r[k][i] * self.velocity[k]).sum());
        let omega = [y[3], y[4], y[5]];
        let motion = ForzaMotion {
            is_race_on: true,
            timestamp_ms: (self.step as f64 * self.dt * 1e3).round() as u32,
            acceleration: from_head_frame(a_body),
            velocity: from_head_frame(v_body),
            angular_velocity: rates_from_head_frame(omega),
            yaw: -psi,
            pitch: theta,
            roll: -phi,
        };
        let rates = euler_rates(phi, theta, omega);
        for i in 0..3 {
            self.velocity[i] += dot(&r[i], &a_body) * self.dt;
            self.angles[i] += rates[i] * self.dt;
        }
        self.step += 1;
        motion
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: f64 = 9.81;

    fn close(a: &[f64], b: &[f64], tol: f64) {
        for (x, y) in a.iter().zip(b) {
            assert!((x - y).abs() < tol, "{a:?} vs {b:?}");
        }
    }

    /// `m` as a packet of each of Forza's sizes, the fields after the Sled
    /// part filled with bytes that are no finite `f32` (so reading them
    /// would be refused).
    fn every_size(m: &ForzaMotion) -> Vec<Vec<u8>> {
        FORZA_LENS
            .iter()
            .map(|&len| {
                let mut p = m.encode().to_vec();
                p.resize(len, 0xff);
                p
            })
            .collect()
    }

    /// Decodes `m` from every size and converts it.
    fn samples(m: &ForzaMotion) -> Vec<Sample> {
        every_size(m)
            .iter()
            .map(|p| {
                let d = ForzaMotion::decode(p).unwrap();
                assert_eq!(d.is_race_on, m.is_race_on);
                d.to_sample(G, [0.0; 3])
            })
            .collect()
    }

    fn racing() -> ForzaMotion {
        ForzaMotion {
            is_race_on: true,
            timestamp_ms: 123_456,
            ..Default::default()
        }
    }

    /// Field offsets of the Sled structure: a hand-built packet decodes to
    /// its fields.
    #[test]
    fn sled_layout() {
        let mut p = vec![0u8; FORZA_SLED_LEN];
        p[..4].copy_from_slice(&1i32.to_le_bytes());
        p[4..8].copy_from_slice(&987u32.to_le_bytes());
        // EngineMaxRpm, EngineIdleRpm, CurrentEngineRpm: not read.
        for (at, v) in [8, 12, 16].into_iter().zip([8000f32, 800.0, 4000.0]) {
            p[at..at + 4].copy_from_slice(&v.to_le_bytes());
        }
        for i in 0..12 {
            let at = 20 + 4 * i;
            p[at..at + 4].copy_from_slice(&(i as f32 + 1.0).to_le_bytes());
        }
        let m = ForzaMotion::decode(&p).unwrap();
        assert!(m.is_race_on);
        assert_eq!(m.timestamp_ms, 987);
        assert_eq!(m.acceleration, [1.0, 2.0, 3.0]);
        assert_eq!(m.velocity, [4.0, 5.0, 6.0]);
        assert_eq!(m.angular_velocity, [7.0, 8.0, 9.0]);
        assert_eq!((m.yaw, m.pitch, m.roll), (10.0, 11.0, 12.0));
        p[..4].copy_from_slice(&0i32.to_le_bytes());
        assert!(!ForzaMotion::decode(&p).unwrap().is_race_on);
    }

    /// Sizes other than Forza's are refused, and so is a NaN in a field
    /// read; every listed size decodes to the same fields.
    #[test]
    fn sizes_and_non_finite() {
        let m = ForzaMotion {
            acceleration: [1.0, -2.0, 3.0],
            ..racing()
        };
        for p in every_size(&m) {
            assert_eq!(ForzaMotion::decode(&p), Ok(m), "{} bytes", p.len());
        }
        for len in [0, 64, 231, 233, 310, 323, 332, 1024] {
            let mut p = m.encode().to_vec();
            p.resize(len, 0);
            assert_eq!(
                ForzaMotion::decode(&p),
                Err(PacketError::Sizes {
                    expected: &FORZA_LENS,
                    got: len
                })
            );
        }
        let mut nan = m.encode();
        nan[60..64].copy_from_slice(&f32::NAN.to_le_bytes());
        assert!(matches!(
            ForzaMotion::decode(&nan),
            Err(PacketError::NonFinite { .. })
        ));
    }

    /// Accelerating forward at 3 m/s², level, at any heading: Z is forward.
    #[test]
    fn accelerating_forward() {
        for yaw in [0.0, 1.0, -2.5] {
            let m = ForzaMotion {
                acceleration: [0.0, 0.0, 3.0],
                yaw,
                ..racing()
            };
            for s in samples(&m) {
                close(&s.y, &[3.0, 0.0, G, 0.0, 0.0, 0.0], 1e-6);
                assert_eq!(s.time, 123.456);
            }
        }
    }

    /// Braking at 8 m/s²: the acceleration points backwards, f_x = −8.
    #[test]
    fn braking() {
        let m = ForzaMotion {
            acceleration: [0.0, 0.0, -8.0],
            velocity: [0.0, 0.0, 20.0],
            ..racing()
        };
        for s in samples(&m) {
            close(&s.y, &[-8.0, 0.0, G, 0.0, 0.0, 0.0], 1e-6);
        }
    }

    /// A steady left turn at 20 m/s with yaw rate 0.3 rad/s: the
    /// centripetal acceleration points to the car's left (−X), a left turn
    /// is a negative yaw rate (left-hand rule about Y up); so f_y = +6,
    /// ω_z = +0.3, as BeamNG's steady turn. A head 1 m ahead adds the
    /// centripetal ω_z²·1 m backwards.
    #[test]
    fn steady_left_turn() {
        let m = ForzaMotion {
            acceleration: [-6.0, 0.0, 0.0],
            velocity: [0.0, 0.0, 20.0],
            angular_velocity: [0.0, -0.3, 0.0],
            yaw: -2.0,
            ..racing()
        };
        for s in samples(&m) {
            close(&s.y, &[0.0, 6.0, G, 0.0, 0.0, 0.3], 1e-6);
        }
        let head = m.to_sample(G, [1.0, 0.0, 0.0]);
        close(&head.y, &[-0.09, 6.0, G, 0.0, 0.0, 0.3], 1e-6);
    }

    /// Pitched nose-down by 0.1 rad at rest (positive pitch lowers the
    /// nose): f = [−g sin θ, 0, g cos θ], as BeamNG's and cuegen's θ = 0.1.
    #[test]
    fn pitched_at_rest() {
        let theta: f64 = 0.1;
        let m = ForzaMotion {
            pitch: theta,
            ..racing()
        };
        for s in samples(&m) {
            close(
                &s.y,
                &[-G * theta.sin(), 0.0, G * theta.cos(), 0.0, 0.0, 0.0],
                1e-6,
            );
        }
    }

    /// Rolled by 0.1 rad at rest, right side up (positive roll): gravity
    /// pulls the driver to the right, so the specific force points left of
    /// the seat's up: f_y = −g sin 0.1 (cuegen's φ = −0.1).
    #[test]
    fn rolled_at_rest() {
        let roll: f64 = 0.1;
        let m = ForzaMotion { roll, ..racing() };
        for s in samples(&m) {
            close(
                &s.y,
                &[0.0, -G * roll.sin(), G * roll.cos(), 0.0, 0.0, 0.0],
                1e-6,
            );
        }
        // Rolling right side up at 0.2 rad/s: cuegen's roll rate −0.2.
        let rolling = ForzaMotion {
            angular_velocity: [0.0, 0.0, 0.2],
            ..racing()
        };
        close(
            &rolling.to_sample(G, [0.0; 3]).y[3..],
            &[-0.2, 0.0, 0.0],
            1e-6,
        );
        // Pitching the nose down at 0.2 rad/s: cuegen's ω_y = +0.2.
        let pitching = ForzaMotion {
            angular_velocity: [0.2, 0.0, 0.0],
            ..racing()
        };
        close(
            &pitching.to_sample(G, [0.0; 3]).y[3..],
            &[0.0, 0.2, 0.0],
            1e-6,
        );
    }

    /// Encoder and conversion are inverse to f32 rounding over a drive
    /// with rates about all axes, through the packet bytes; the timestamp
    /// counts the sample times.
    #[test]
    fn encoder_round_trip() {
        let dt = 0.01;
        let mut enc = ForzaEncoder::new(G, dt);
        for k in 0..500 {
            let t = k as f64 * dt;
            let y = crate::test_drive::cues(t, G);
            let packet = enc.next(&y);
            assert_eq!(packet.timestamp_ms, (k * 10) as u32);
            let decoded = ForzaMotion::decode(&packet.encode()).unwrap();
            close(&decoded.to_sample(G, [0.0; 3]).y, &y, 2e-5);
        }
    }
}
