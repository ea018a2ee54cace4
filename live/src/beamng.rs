//! BeamNG's MotionSim packet (`BNG1`) and its conversion to specific force
//! and body rates in cuegen's body frame.
//!
//! The packet (88 bytes): the magic `BNG1`, then 21 little-endian `f32`:
//! world position (3), world velocity (3), world acceleration without
//! gravity (3), the vehicle's up vector in the world frame (3), roll,
//! pitch, yaw (rad), their rates (rad/s) and their accelerations (rad/s²).
//!
//! Conventions taken (docs/PROTOCOL.md, "BeamNG"): the world frame is z
//! up; roll, pitch and yaw are the intrinsic z-y'-x'' Euler angles of the
//! vehicle, `R_IB = Rz(yaw) Ry(pitch) Rx(roll)`, counter-clockwise
//! positive, with the vehicle's x axis forward and y to the left (cuegen's
//! body frame, docs/CONVENTIONS.md), and the rates are the angles' time
//! derivatives. Then
//!
//! ```text
//! f = R_IBᵀ (a + [0, 0, g]),   ω = [φ̇ − ψ̇ sin θ,  θ̇ cos φ + ψ̇ sin φ cos θ,  −θ̇ sin φ + ψ̇ cos φ cos θ],
//! ```
//!
//! plus, for a head `r` away from the vehicle's reference point (body
//! frame), `ω̇ × r + ω × (ω × r)`. BeamNG's field list does not state the
//! angle convention, so every packet is checked against it: the up vector
//! the angles give, `R_IB [0, 0, 1]`, must be within 5° of the packet's up
//! vector, or the packet is rejected ([`PacketError::Inconsistent`]): a
//! sender with another convention is refused, never cued wrongly.

use cuegen_runtime::{body_rates, euler_rates};

use crate::attitude::{body_rate_derivative, cross, dot, rotation};
use crate::error::PacketError;
use crate::packet::{check_finite, Sample};

/// Size of a `BNG1` packet.
pub const BEAMNG_LEN: usize = 4 + 21 * 4;

/// Largest angle between the packet's up vector and the up vector of its
/// Euler angles, rad (5°).
const UP_TOLERANCE: f64 = 0.087_266_462_599_716_48;

/// The fields of a `BNG1` packet, in SI units, as `f64`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BeamNgMotion {
    /// World position, m.
    pub position: [f64; 3],
    /// World velocity, m/s.
    pub velocity: [f64; 3],
    /// World acceleration without gravity, m/s².
    pub acceleration: [f64; 3],
    /// The vehicle's up vector, world frame.
    pub up: [f64; 3],
    /// Roll, pitch, yaw, rad.
    pub angles: [f64; 3],
    /// Their rates, rad/s.
    pub rates: [f64; 3],
    /// Their accelerations, rad/s².
    pub angular_accelerations: [f64; 3],
}

impl BeamNgMotion {
    /// Decodes a `BNG1` packet; rejects a wrong size or magic and NaN or
    /// infinite values.
    pub fn decode(bytes: &[u8]) -> Result<Self, PacketError> {
        if bytes.len() != BEAMNG_LEN {
            return Err(PacketError::Size {
                expected: BEAMNG_LEN,
                got: bytes.len(),
            });
        }
        if &bytes[..4] != b"BNG1" {
            return Err(PacketError::Magic);
        }
        let v: [f64; 21] = std::array::from_fn(|i| {
            let at = 4 + 4 * i;
            f64::from(f32::from_le_bytes(
                bytes[at..at + 4].try_into().expect("4 bytes"),
            ))
        });
        check_finite("beamng", &v)?;
        let three = |i: usize| [v[i], v[i + 1], v[i + 2]];
        Ok(BeamNgMotion {
            position: three(0),
            velocity: three(3),
            acceleration: three(6),
            up: three(9),
            angles: three(12),
            rates: three(15),
            angular_accelerations: three(18),
        })
    }

    /// Encodes as a `BNG1` packet (values rounded to `f32`).
    pub fn encode(&self) -> [u8; BEAMNG_LEN] {
        let mut out = [0u8; BEAMNG_LEN];
        out[..4].copy_from_slice(b"BNG1");
        let fields = [
            self.position,
            self.velocity,
            self.acceleration,
            self.up,
            self.angles,
            self.rates,
            self.angular_accelerations,
        ];
        for (i, v) in fields.iter().flatten().enumerate() {
            out[4 + 4 * i..8 + 4 * i].copy_from_slice(&(*v as f32).to_le_bytes());
        }
        out
    }

    /// Specific force and body rates at `head` (body frame, m, from the
    /// vehicle's reference point), with gravity `g` (see the module doc),
    /// as a sample at `time`.
    ///
    /// ```
    /// use live::BeamNgMotion;
    /// let rest = BeamNgMotion { up: [0.0, 0.0, 1.0], ..Default::default() };
    /// let s = rest.to_sample(0.0, 9.81, [0.0; 3]).unwrap();
    /// assert_eq!(s.y, [0.0, 0.0, 9.81, 0.0, 0.0, 0.0]);
    /// ```
    pub fn to_sample(&self, time: f64, g: f64, head: [f64; 3]) -> Result<Sample, PacketError> {
        let [phi, theta, psi] = self.angles;
        let r = rotation(phi, theta, psi);
        let up = [r[0][2], r[1][2], r[2][2]];
        let norm = dot(&self.up, &self.up).sqrt();
        let cos = dot(&up, &self.up) / norm;
        if !(norm > 0.0 && cos >= UP_TOLERANCE.cos()) {
            return Err(PacketError::Inconsistent);
        }
        let a = [
            self.acceleration[0],
            self.acceleration[1],
            self.acceleration[2] + g,
        ];
        // R_IBᵀ a: body components of the world vector.
        let mut f: [f64; 3] = std::array::from_fn(|i| (0..3).map(|k| r[k][i] * a[k]).sum());
        let omega = body_rates(phi, theta, self.rates);
        if head != [0.0; 3] {
            let omega_dot =
                body_rate_derivative(phi, theta, self.rates, self.angular_accelerations);
            let centripetal = cross(&omega, &cross(&omega, &head));
            let tangential = cross(&omega_dot, &head);
            for c in 0..3 {
                f[c] += tangential[c] + centripetal[c];
            }
        }
        Ok(Sample {
            sequence: None,
            time,
            y: [f[0], f[1], f[2], omega[0], omega[1], omega[2]],
        })
    }
}

/// Makes `BNG1` packets of a drive given as samples at the vehicle's
/// reference point (for `cuegen replay --format beamng`): the Euler angles
/// are integrated from the body rates, the world acceleration is
/// `R_IB f − [0, 0, g]`, velocity and position are integrated from it; so
/// [`BeamNgMotion::to_sample`] gives the samples back (to `f32` rounding).
#[derive(Clone, Debug)]
pub struct BeamNgEncoder {
    g: f64,
    dt: f64,
    angles: [f64; 3],
    rates: [f64; 3],
    position: [f64; 3],
    velocity: [f64; 3],
}

impl BeamNgEncoder {
    /// An encoder for samples every `dt` s, starting level at rest.
    pub fn new(g: f64, dt: f64) -> Self {
        BeamNgEncoder {
            g,
            dt,
            angles: [0.0; 3],
            rates: [0.0; 3],
            position: [0.0; 3],
            velocity: [0.0; 3],
        }
    }

    /// The packet of the next sample `y` (then advances one step).
    pub fn next(&mut self, y: &[f64; 6]) -> BeamNgMotion {
        let [phi, theta, psi] = self.angles;
        let r = rotation(phi, theta, psi);
        let f = [y[0], y[1], y[2]];
        let mut a: [f64; 3] = std::array::from_fn(|i| dot(&r[i], &f));
        a[2] -= self.g;
        let rates = euler_rates(phi, theta, [y[3], y[4], y[5]]);
        let motion = BeamNgMotion {
            position: self.position,
            velocity: self.velocity,
            acceleration: a,
            up: [r[0][2], r[1][2], r[2][2]],
            angles: self.angles,
            rates,
            angular_accelerations: std::array::from_fn(|i| (rates[i] - self.rates[i]) / self.dt),
        };
        for i in 0..3 {
            self.position[i] += self.velocity[i] * self.dt + 0.5 * a[i] * self.dt * self.dt;
            self.velocity[i] += a[i] * self.dt;
            self.angles[i] += rates[i] * self.dt;
        }
        self.rates = rates;
        motion
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: f64 = 9.81;

    fn level(yaw: f64) -> BeamNgMotion {
        BeamNgMotion {
            up: [0.0, 0.0, 1.0],
            angles: [0.0, 0.0, yaw],
            ..Default::default()
        }
    }

    fn close(a: &[f64], b: &[f64], tol: f64) {
        for (x, y) in a.iter().zip(b) {
            assert!((x - y).abs() < tol, "{a:?} vs {b:?}");
        }
    }

    /// At rest, level, any heading: f = [0, 0, g], ω = 0.
    #[test]
    fn at_rest() {
        for yaw in [0.0, 1.0, -2.5] {
            let s = level(yaw).to_sample(0.0, G, [0.0; 3]).unwrap();
            close(&s.y, &[0.0, 0.0, G, 0.0, 0.0, 0.0], 1e-12);
        }
    }

    /// Braking at 8 m/s² while heading 30° left of world x: the world
    /// acceleration points backwards along the heading; f_x = −8.
    #[test]
    fn braking() {
        let yaw = 30f64.to_radians();
        let m = BeamNgMotion {
            acceleration: [-8.0 * yaw.cos(), -8.0 * yaw.sin(), 0.0],
            ..level(yaw)
        };
        let s = m.to_sample(0.0, G, [0.0; 3]).unwrap();
        close(&s.y, &[-8.0, 0.0, G, 0.0, 0.0, 0.0], 1e-12);
    }

    /// Steady left turn at 20 m/s with yaw rate 0.3 rad/s, heading 120°:
    /// the centripetal acceleration v·r points to the vehicle's left, so
    /// f_y = +6 m/s², ω_z = 0.3; a head 1 m ahead of the reference point
    /// adds the centripetal ω_z²·1 m backwards.
    #[test]
    fn steady_cornering() {
        let (v, r, yaw) = (20.0, 0.3, 120f64.to_radians());
        let left = [-yaw.sin(), yaw.cos(), 0.0];
        let m = BeamNgMotion {
            velocity: [v * yaw.cos(), v * yaw.sin(), 0.0],
            acceleration: left.map(|c| v * r * c),
            rates: [0.0, 0.0, r],
            ..level(yaw)
        };
        let s = m.to_sample(0.0, G, [0.0; 3]).unwrap();
        close(&s.y, &[0.0, 6.0, G, 0.0, 0.0, 0.3], 1e-12);
        let head = m.to_sample(0.0, G, [1.0, 0.0, 0.0]).unwrap();
        close(&head.y, &[-r * r, 6.0, G, 0.0, 0.0, 0.3], 1e-12);
    }

    /// Pitched nose-down by 0.1 rad at rest (θ > 0 tips the x axis down,
    /// R_IB = Ry(θ)): the body sees f = [−g sin θ, 0, g cos θ].
    #[test]
    fn pitched_at_rest() {
        let theta: f64 = 0.1;
        let m = BeamNgMotion {
            up: [theta.sin(), 0.0, theta.cos()],
            angles: [0.0, theta, 0.0],
            ..Default::default()
        };
        let s = m.to_sample(0.0, G, [0.0; 3]).unwrap();
        close(
            &s.y,
            &[-G * theta.sin(), 0.0, G * theta.cos(), 0.0, 0.0, 0.0],
            1e-12,
        );
    }

    /// An up vector that the angles do not give (a sender with another
    /// convention, here pitch of the opposite sign) is refused.
    #[test]
    fn inconsistent_up_vector_is_refused() {
        let theta: f64 = 0.3;
        let m = BeamNgMotion {
            up: [-theta.sin(), 0.0, theta.cos()],
            angles: [0.0, theta, 0.0],
            ..Default::default()
        };
        assert_eq!(
            m.to_sample(0.0, G, [0.0; 3]),
            Err(PacketError::Inconsistent)
        );
    }

    /// Encoder and conversion are inverse to f32 rounding over a drive with
    /// rates about all axes; the packet layout round-trips.
    #[test]
    fn encoder_round_trip() {
        let dt = 0.01;
        let mut enc = BeamNgEncoder::new(G, dt);
        for k in 0..500 {
            let t = k as f64 * dt;
            let y = crate::test_drive::cues(t, G);
            let packet = enc.next(&y);
            let decoded = BeamNgMotion::decode(&packet.encode()).unwrap();
            let s = decoded.to_sample(t, G, [0.0; 3]).unwrap();
            close(&s.y, &y, 2e-5);
        }
        assert!(matches!(
            BeamNgMotion::decode(&[0u8; 87]),
            Err(PacketError::Size { .. })
        ));
    }
}
