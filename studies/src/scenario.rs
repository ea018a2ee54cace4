//! Built-in driving manoeuvres: speed profiles, paths and the catalogue.

use std::f64::consts::{FRAC_PI_2, PI};

use strum::{Display, EnumString, IntoStaticStr, VariantArray, VariantNames};
use thiserror::Error;

use crate::reference::{Reference, ReferenceError};
use crate::vehicle::{simulate, Course, Trajectory};
use mpc::GRAVITY;

/// A built-in drive whose motion at the driver's head is a cueing reference.
///
/// Every scenario drives the same simulated car on a flat road and starts
/// with a still phase of at least 0.9 s (straight, constant speed, so the
/// head feels `f = [0, 0, 9.81]`, `ω = 0`). Times below are from the start.
///
/// The car (a mid-size saloon): mass 1500 kg, yaw inertia 2500 kg m², CG
/// 1.2 m behind the front and 1.6 m ahead of the rear axle, linear tyres
/// with cornering stiffness 100 kN/rad (front axle) and 120 kN/rad (rear
/// axle), so an understeer gradient of 1.8°/g; roll 4°/g at 1.5 Hz and pitch
/// 1.5°/g at 1.2 Hz, both damped with ratio 0.5. The driver's head is at
/// `[-0.3, 0.37, 0.6]` m from the CG (behind, left seat, above). Speed
/// follows the profile exactly; a preview driver steers along the path.
/// Accelerations change with smooth (cubic) jerk-limited ramps.
///
/// | name | drive |
/// |---|---|
/// | `corner` | the paper's 90° corner in 3 s: 25 km/h throughout; 1 s straight, a left turn of π/2 over 3 s (20.8 m of path, curvature rising and falling over 30 % of the turn at each end), 3 s straight; 7 s; peak lateral acceleration 0.55 g |
/// | `lane-change` | ISO 3888-1 double lane change at 80 km/h (below); 9 s |
/// | `braking` | 1 s at 100 km/h, then braking at 0.8 g (0.5 s ramps in and out of the deceleration) to a standstill at 5.04 s, reached with the brake force already ramped out; still until 7 s |
/// | `slalom` | 50 km/h, cones every 18 m passed 1.0 m to alternate sides (10 half-waves of a sinusoidal weave, amplitude ramped in and out over the first and last); 1 s straight before; 15 s. At 60 km/h the same course needs 0.86 g, beyond linear tyres: 50 km/h gives 0.6 g |
/// | `urban` | 60 s: 2 s standstill, pull away to 50 km/h, lane change left (3.5 m over 60 m from 10 s), brake to 20 km/h, right turn (22–26.5 s), 40 km/h, stop at a light (from 34.8 s to 39 s), pull away to 20 km/h, left turn (42.5–47 s), 50 km/h, slow to 30 km/h; horizontal specific force up to 0.37 g |
///
/// Lane change geometry (after ISO 3888-1, vehicle width `w` = 1.85 m): the
/// first gate starts 33.3 m (1.5 s) after the start; sections of 15, 30,
/// 25, 25, 15 and 15 m; lane widths `1.1 w + 0.25` (section 1),
/// `1.2 w + 0.25` (section 3) and `1.3 w + 0.25` (sections 5, 6); the lane
/// centre of section 3 is 3.5 m to the left of that of sections 1, 5 and 6.
/// The driver's path moves 3.5 m left over 50 m of path starting 5 m into
/// section 1, and back over 50 m starting 58.5 m after the first gate
/// (peak lateral acceleration 0.53 g); the whole car (4.8 m × 1.85 m)
/// stays inside the lanes. The standard's figure gives the 3.5 m offset;
/// we take it between lane centres.
///
/// # Example
///
/// ```
/// use studies::Scenario;
///
/// let scenario: Scenario = "lane-change".parse()?;
/// let reference = scenario.reference(0.01)?;
/// assert_eq!(reference.len(), 901);
/// assert_eq!(reference.samples()[0], [0.0, 0.0, 9.81, 0.0, 0.0, 0.0]);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(
    Clone,
    Copy,
    Debug,
    PartialEq,
    Eq,
    Hash,
    Display,
    EnumString,
    IntoStaticStr,
    VariantArray,
    VariantNames,
)]
#[strum(
    serialize_all = "kebab-case",
    parse_err_ty = ParseScenarioError,
    parse_err_fn = ParseScenarioError::new
)]
pub enum Scenario {
    /// 90° corner in 3 s at 25 km/h.
    Corner,
    /// ISO 3888-1 double lane change at 80 km/h.
    LaneChange,
    /// Straight-line braking at 0.8 g from 100 km/h to a standstill.
    Braking,
    /// 18 m slalom at 50 km/h.
    Slalom,
    /// One minute of town driving.
    Urban,
}

/// A scenario name that [`Scenario`]'s `FromStr` does not know.
#[derive(Clone, Debug, Error, PartialEq, Eq)]
#[error("unknown scenario `{name}`; expected one of {names}", names = <Scenario as VariantNames>::VARIANTS.join(", "))]
pub struct ParseScenarioError {
    /// The name given.
    pub name: String,
}

impl ParseScenarioError {
    fn new(name: &str) -> Self {
        ParseScenarioError {
            name: name.to_owned(),
        }
    }
}

impl Scenario {
    /// Every scenario, in declaration order.
    pub const ALL: &'static [Scenario] = <Scenario as VariantArray>::VARIANTS;

    /// The name used by `FromStr` and `Display`, e.g. `lane-change`.
    pub fn name(self) -> &'static str {
        self.into()
    }

    /// Length of the drive, s (the reference spans `[0, duration]`).
    pub fn duration(self) -> f64 {
        match self {
            Scenario::Corner | Scenario::Braking => 7.0,
            Scenario::LaneChange => 9.0,
            Scenario::Slalom => 15.0,
            Scenario::Urban => 60.0,
        }
    }

    /// The motion at the driver's head sampled every `dt` seconds from
    /// `t0 = 0`, `floor(duration / dt) + 1` samples.
    ///
    /// Fails if `dt` is outside `[Reference::MIN_DT, Reference::MAX_DT]`.
    pub fn reference(self, dt: f64) -> Result<Reference, ReferenceError> {
        self.simulate(dt).map(Trajectory::into_reference)
    }

    /// The whole simulated drive: the reference and the car's pose at every
    /// sample, e.g. to plot the path.
    ///
    /// Fails if `dt` is outside `[Reference::MIN_DT, Reference::MAX_DT]`.
    pub fn simulate(self, dt: f64) -> Result<Trajectory, ReferenceError> {
        simulate(&self.manoeuvre(), self.duration(), dt)
    }

    fn manoeuvre(self) -> Manoeuvre {
        match self {
            Scenario::Corner => corner(),
            Scenario::LaneChange => lane_change(),
            Scenario::Braking => braking(),
            Scenario::Slalom => slalom(),
            Scenario::Urban => urban(),
        }
    }
}

/// km/h to m/s.
fn kmh(v: f64) -> f64 {
    v / 3.6
}

fn corner() -> Manoeuvre {
    let v = kmh(25.0);
    let speed = SpeedProfile::starting_at(v);
    let path = Path::default().turn(speed.distance(1.0), 3.0 * v, FRAC_PI_2);
    Manoeuvre { speed, path }
}

fn lane_change() -> Manoeuvre {
    let speed = SpeedProfile::starting_at(kmh(80.0));
    let gate = speed.distance(1.5);
    let path = Path::default()
        .shift(gate + 5.0, 50.0, 3.5)
        .shift(gate + 58.5, 50.0, -3.5);
    Manoeuvre { speed, path }
}

fn braking() -> Manoeuvre {
    let speed = SpeedProfile::starting_at(kmh(100.0))
        .hold_until(1.0)
        .change_to(0.0, 0.8 * GRAVITY, 0.5);
    Manoeuvre {
        speed,
        path: Path::default(),
    }
}

fn slalom() -> Manoeuvre {
    let speed = SpeedProfile::starting_at(kmh(50.0));
    let path = Path::default().weave(speed.distance(1.0), 18.0, 1.0, 10);
    Manoeuvre { speed, path }
}

fn urban() -> Manoeuvre {
    let speed = SpeedProfile::starting_at(0.0)
        .hold_until(2.0)
        .change_to(kmh(50.0), 2.5, 0.6)
        .hold_until(18.0)
        .change_to(kmh(20.0), 3.0, 0.5)
        .hold_until(26.5)
        .change_to(kmh(40.0), 2.0, 0.5)
        .hold_until(31.0)
        .change_to(0.0, 3.5, 0.6)
        .hold_until(39.0)
        .change_to(kmh(20.0), 2.5, 0.6)
        .hold_until(47.0)
        .change_to(kmh(50.0), 2.0, 0.6)
        .hold_until(55.0)
        .change_to(kmh(30.0), 2.0, 0.5);
    let at = |t| speed.distance(t);
    let path = Path::default()
        .shift(at(10.0), 60.0, 3.5)
        .turn(at(22.0), at(26.5) - at(22.0), -FRAC_PI_2)
        .turn(at(42.5), at(47.0) - at(42.5), FRAC_PI_2);
    Manoeuvre { speed, path }
}

/// A speed profile in time and a path in arclength.
struct Manoeuvre {
    speed: SpeedProfile,
    path: Path,
}

impl Course for Manoeuvre {
    fn speed(&self, t: f64) -> (f64, f64) {
        let (v, a, _) = self.speed.at(t);
        // Rounding can leave −1e-16 at the end of a stop.
        (v.max(0.0), a)
    }

    fn curvature(&self, s: f64) -> f64 {
        self.path.curvature(s)
    }
}

/// Cubic smoothstep `3x² − 2x³` on `[0, 1]`.
fn smoothstep(x: f64) -> f64 {
    x * x * (3.0 - 2.0 * x)
}

/// Derivative of [`smoothstep`].
fn smoothstep_rate(x: f64) -> f64 {
    6.0 * x * (1.0 - x)
}

/// `∫₀ˣ smoothstep`.
fn smoothstep_integral(x: f64) -> f64 {
    x * x * x * (1.0 - 0.5 * x)
}

/// `∫₀ˣ ∫₀^ξ smoothstep`.
fn smoothstep_integral2(x: f64) -> f64 {
    x.powi(4) * (0.25 - 0.1 * x)
}

/// Forward speed as a function of time: holds and jerk-limited speed
/// changes, each with a known closed-form speed and distance.
struct SpeedProfile {
    phases: Vec<Phase>,
}

/// One phase of a [`SpeedProfile`]: starts at `start` with speed `speed`
/// and distance `distance`, ends at speed `end_speed` (exactly: the
/// closed form reaches it only to rounding).
#[derive(Clone, Copy)]
struct Phase {
    start: f64,
    speed: f64,
    distance: f64,
    end_speed: f64,
    kind: PhaseKind,
}

#[derive(Clone, Copy)]
enum PhaseKind {
    /// Constant speed for `duration` seconds (the last phase: forever).
    Hold { duration: f64 },
    /// Acceleration ramps from 0 to `peak` over `ramp` seconds (smoothstep),
    /// stays at `peak` for `plateau` seconds and ramps back to 0.
    Change { peak: f64, ramp: f64, plateau: f64 },
}

impl Phase {
    fn duration(&self) -> f64 {
        match self.kind {
            PhaseKind::Hold { duration } => duration,
            PhaseKind::Change { ramp, plateau, .. } => 2.0 * ramp + plateau,
        }
    }

    /// `(speed, acceleration, distance)` at `u` seconds into the phase.
    fn at(&self, u: f64) -> (f64, f64, f64) {
        let (v0, s0) = (self.speed, self.distance);
        match self.kind {
            PhaseKind::Hold { .. } => (v0, 0.0, s0 + v0 * u),
            PhaseKind::Change {
                peak,
                ramp,
                plateau,
            } => {
                let v1 = v0 + 0.5 * peak * ramp;
                let s1 = s0 + v0 * ramp + peak * ramp * ramp * smoothstep_integral2(1.0);
                let v2 = v1 + peak * plateau;
                let s2 = s1 + v1 * plateau + 0.5 * peak * plateau * plateau;
                if u < ramp {
                    let x = u / ramp;
                    (
                        v0 + peak * ramp * smoothstep_integral(x),
                        peak * smoothstep(x),
                        s0 + v0 * u + peak * ramp * ramp * smoothstep_integral2(x),
                    )
                } else if u < ramp + plateau {
                    let w = u - ramp;
                    (v1 + peak * w, peak, s1 + v1 * w + 0.5 * peak * w * w)
                } else {
                    // Mirror image of the first ramp: a(x) = peak·S(1 − x).
                    let w = (u - ramp - plateau).min(ramp);
                    let x = w / ramp;
                    let y = 1.0 - x;
                    let dv = smoothstep_integral(1.0) - smoothstep_integral(y);
                    let ds = 0.5 * x - (smoothstep_integral2(1.0) - smoothstep_integral2(y));
                    (
                        v2 + peak * ramp * dv,
                        peak * smoothstep(y),
                        s2 + v2 * w + peak * ramp * ramp * ds,
                    )
                }
            }
        }
    }
}

impl SpeedProfile {
    /// Constant speed `v` from `t = 0` (until a change is appended).
    fn starting_at(v: f64) -> Self {
        Self {
            phases: vec![Phase {
                start: 0.0,
                speed: v,
                distance: 0.0,
                end_speed: v,
                kind: PhaseKind::Hold { duration: 0.0 },
            }],
        }
    }

    /// End time, speed and distance of the last phase.
    fn end(&self) -> (f64, f64, f64) {
        let last = self.phases[self.phases.len() - 1];
        let duration = last.duration();
        (last.start + duration, last.end_speed, last.at(duration).2)
    }

    /// Keeps the current speed until time `t`.
    fn hold_until(mut self, t: f64) -> Self {
        let (start, speed, distance) = self.end();
        debug_assert!(t >= start, "hold until {t} s starts after it, at {start} s");
        self.phases.push(Phase {
            start,
            speed,
            distance,
            end_speed: speed,
            kind: PhaseKind::Hold {
                duration: t - start,
            },
        });
        self
    }

    /// Changes speed to `v` with acceleration magnitude up to `accel`,
    /// ramped in and out over `ramp` seconds each (lower peak if the change
    /// is too small to reach `accel`).
    fn change_to(mut self, v: f64, accel: f64, ramp: f64) -> Self {
        let (start, speed, distance) = self.end();
        let dv = v - speed;
        let plateau = (dv.abs() / accel - ramp).max(0.0);
        self.phases.push(Phase {
            start,
            speed,
            distance,
            end_speed: v,
            kind: PhaseKind::Change {
                peak: dv / (ramp + plateau),
                ramp,
                plateau,
            },
        });
        self
    }

    /// `(speed, acceleration, distance)` at time `t ≥ 0`; after the last
    /// phase the final speed holds.
    fn at(&self, t: f64) -> (f64, f64, f64) {
        let i = self.phases.partition_point(|p| p.start <= t).max(1) - 1;
        let phase = &self.phases[i];
        if i + 1 == self.phases.len() && t >= phase.start + phase.duration() {
            let (end, v, s) = self.end();
            return (v, 0.0, s + v * (t - end));
        }
        phase.at(t - phase.start)
    }

    /// Distance driven by time `t`, m.
    fn distance(&self, t: f64) -> f64 {
        self.at(t).2
    }
}

/// A path as curvature against arclength: straight except on its segments.
#[derive(Default)]
struct Path {
    /// Non-overlapping, in order of `start`.
    segments: Vec<Segment>,
}

struct Segment {
    start: f64,
    length: f64,
    shape: Shape,
}

enum Shape {
    /// Heading change `angle` with curvature `angle/length · plateau(u)`.
    Turn { angle: f64 },
    /// Heading `amplitude · 64 u³ (1 − u)³`: a sideways move with zero
    /// curvature and curvature rate at both ends.
    Shift { amplitude: f64 },
    /// Heading `amplitude · w(s) · sin(π s / half_wave)`, `w` ramping from 0
    /// to 1 over the first half-wave and back over the last.
    Weave { amplitude: f64, half_wave: f64 },
}

/// Fraction of a turn over which its curvature ramps up (and down).
const TURN_RAMP: f64 = 0.3;

impl Path {
    fn push(mut self, start: f64, length: f64, shape: Shape) -> Self {
        debug_assert!(self
            .segments
            .last()
            .is_none_or(|s| s.start + s.length <= start));
        self.segments.push(Segment {
            start,
            length,
            shape,
        });
        self
    }

    /// A turn by `angle` (rad, positive left) over `length` metres.
    fn turn(self, start: f64, length: f64, angle: f64) -> Self {
        self.push(start, length, Shape::Turn { angle })
    }

    /// A sideways move by `offset` metres (positive left) over `length`
    /// metres of path, ending parallel to where it started.
    fn shift(self, start: f64, length: f64, offset: f64) -> Self {
        let amplitude = shift_amplitude(length, offset);
        self.push(start, length, Shape::Shift { amplitude })
    }

    /// `half_waves` half-waves of a weave of lateral amplitude ≈
    /// `amplitude` metres, extremes `half_wave` metres apart.
    fn weave(self, start: f64, half_wave: f64, amplitude: f64, half_waves: usize) -> Self {
        self.push(
            start,
            half_wave * half_waves as f64,
            Shape::Weave {
                // Small-angle: lateral ∫ sin θ ≈ amplitude · half_wave / π.
                amplitude: PI * amplitude / half_wave,
                half_wave,
            },
        )
    }

    fn curvature(&self, s: f64) -> f64 {
        let i = self.segments.partition_point(|seg| seg.start <= s);
        let Some(seg) = i.checked_sub(1).map(|i| &self.segments[i]) else {
            return 0.0;
        };
        let local = s - seg.start;
        if local >= seg.length {
            return 0.0;
        }
        let u = local / seg.length;
        match seg.shape {
            Shape::Turn { angle } => {
                let ramp = if u < TURN_RAMP {
                    smoothstep(u / TURN_RAMP)
                } else if u > 1.0 - TURN_RAMP {
                    smoothstep((1.0 - u) / TURN_RAMP)
                } else {
                    1.0
                };
                angle / seg.length * ramp / (1.0 - TURN_RAMP)
            }
            Shape::Shift { amplitude } => amplitude * shift_heading_rate(u) / seg.length,
            Shape::Weave {
                amplitude,
                half_wave,
            } => {
                let (env, env_rate) = if local < half_wave {
                    let x = local / half_wave;
                    (smoothstep(x), smoothstep_rate(x) / half_wave)
                } else if local > seg.length - half_wave {
                    let x = (seg.length - local) / half_wave;
                    (smoothstep(x), -smoothstep_rate(x) / half_wave)
                } else {
                    (1.0, 0.0)
                };
                let (sin, cos) = (PI * local / half_wave).sin_cos();
                amplitude * (env_rate * sin + env * PI / half_wave * cos)
            }
        }
    }
}

/// Heading profile of a shift, `64 u³ (1 − u)³` (peak 1 at `u = ½`).
fn shift_heading(u: f64) -> f64 {
    64.0 * (u * (1.0 - u)).powi(3)
}

/// Derivative of [`shift_heading`].
fn shift_heading_rate(u: f64) -> f64 {
    192.0 * (u * (1.0 - u)).powi(2) * (1.0 - 2.0 * u)
}

/// Peak heading (rad) of a shift by `offset` over `length`: solves
/// `length ∫₀¹ sin(A h(u)) du = offset` by Newton's method, with the
/// integrals by Simpson's rule on 1000 intervals (error below 1e-10 m).
fn shift_amplitude(length: f64, offset: f64) -> f64 {
    const INTERVALS: usize = 1000;
    let simpson = |f: &dyn Fn(f64) -> f64| {
        let h = 1.0 / INTERVALS as f64;
        let inner: f64 = (1..INTERVALS)
            .map(|i| f(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 })
            .sum();
        (f(0.0) + inner + f(1.0)) * h / 3.0
    };
    // ∫₀¹ h = 16/35 gives the small-angle start.
    let mut amplitude = offset / length * 35.0 / 16.0;
    for _ in 0..50 {
        let lateral = length * simpson(&|u| (amplitude * shift_heading(u)).sin()) - offset;
        let slope = length * simpson(&|u| shift_heading(u) * (amplitude * shift_heading(u)).cos());
        let step = lateral / slope;
        amplitude -= step;
        if step.abs() <= 1e-15 * amplitude.abs().max(1e-3) {
            break;
        }
    }
    amplitude
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Speed and distance of every phase must be continuous and consistent:
    /// the distance increment over a short step equals the trapezoid of the
    /// speed, the speed increment the trapezoid of the acceleration, to the
    /// trapezoid error `h³/12 · max|f''|`: `|v''| = |a'| ≤ 1.5 peak/ramp
    /// = 9 m/s³` and `|a''| ≤ 6 peak/ramp² = 72 m/s⁴` in the urban profile,
    /// so 7.5e-10 and 6e-9 at `h` = 1 ms.
    #[test]
    fn speed_profile_integrates_consistently() {
        let profile = urban().speed;
        let h = 1e-3;
        let mut prev = profile.at(0.0);
        for k in 1..=65_000 {
            let now = profile.at(k as f64 * h);
            assert!(
                (now.2 - prev.2 - 0.5 * h * (now.0 + prev.0)).abs() < 1e-9,
                "s at {k}"
            );
            assert!(
                (now.0 - prev.0 - 0.5 * h * (now.1 + prev.1)).abs() < 7e-9,
                "v at {k}"
            );
            assert!(now.0 >= 0.0);
            prev = now;
        }
        assert!((prev.0 - kmh(30.0)).abs() < 1e-12);
    }

    /// A shift's heading integrates to its offset: the lateral position from
    /// the curvature by a fine independent quadrature of `sin θ(s)` with
    /// `θ = ∫ κ` (trapezoid on 1e5 steps, error ~1e-8 m).
    #[test]
    fn shift_and_turn_geometry() {
        let path = Path::default().shift(0.0, 40.0, 3.5).turn(50.0, 20.0, 1.0);
        let n = 100_000;
        let h = 70.0 / n as f64;
        let (mut theta, mut y) = (0.0_f64, 0.0_f64);
        let mut theta_at_shift_end = f64::NAN;
        for i in 0..n {
            let s = i as f64 * h;
            let k0 = path.curvature(s);
            let k1 = path.curvature(s + h);
            let theta_next = theta + 0.5 * h * (k0 + k1);
            if s < 40.0 {
                y += 0.5 * h * (theta.sin() + theta_next.sin());
            }
            theta = theta_next;
            if (s + h - 40.0).abs() < 0.5 * h {
                theta_at_shift_end = theta;
            }
        }
        assert!((y - 3.5).abs() < 1e-6, "{y}");
        assert!(theta_at_shift_end.abs() < 1e-9);
        assert!((theta - 1.0).abs() < 1e-6, "{theta}");
    }

    #[test]
    fn names_round_trip() {
        for &s in Scenario::ALL {
            assert_eq!(s.to_string().parse::<Scenario>(), Ok(s));
        }
        let err = "corners".parse::<Scenario>().unwrap_err();
        assert!(err.to_string().contains("`corners`"));
    }
}
