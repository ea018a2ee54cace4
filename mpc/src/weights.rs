//! The MPC's cost weights ([`Weights`], per second of the cost integral),
//! set by name ([`Weight`]) and validated.

use crate::check::check_non_negative as non_negative;
use crate::error::Error;
use crate::weight_name::Weight;

/// Cost weights, per second of the cost integral: one tuning means the
/// same at every `dt`.
///
/// The MPC minimises, over the horizon `[0, T]` with `T = N·dt`,
///
/// ```text
/// ∫ [ Σ_c w_f,c (f_c − f_ref,c)² + Σ_c w_ω,c (ω_c − ω_ref,c)²
///     + Σ_c w_ḟ,c (ḟ_c − ḟ_ref,c)² + Σ_c w_ω̇,c (ω̇_c − ω̇_ref,c)²
///     + w_qdd Σ_i (qdd_i / s_qdd,i)² + w_jerk Σ_i (d/dt qdd_i / s_qdd,i)²
///     + w_q Σ_i (q_i / s_q,i)² + w_qd Σ_i (qd_i / s_qd,i)² ] dt
/// + w_q,N Σ_i (q_i(T) / s_q,i)² + w_qd,N Σ_i (qd_i(T) / s_qd,i)²
/// + ρ ∫ Σ_{a∈{x,y,z}} max(0, |ω_a − ω_ref,a| − ω_false) dt
/// ```
///
/// where `s_q,i = (q_max,i − q_min,i)/2` (and likewise for `qd`, `qdd`)
/// normalises the DoF terms by the workspace, the rate terms charge
/// changes of the tracking error (corners the vehicle does not have, such
/// as a switch between the limits of tilt coordination; a sustained error
/// where the workspace runs out costs nothing extra) and the last line is the
/// false-rotation penalty of
/// [`Settings::false_rotation_limit`](crate::Settings::false_rotation_limit).
/// On the QP grid each stage's terms are weighted by its length; the jerk of the
/// piecewise-constant accelerations is their change over the time between
/// the middles of two stages, the first one against the last applied
/// command. Specific force in m/s², rates in rad/s, time in s.
///
/// The tracking, washout and effort defaults are the per-step weights tuned
/// at 20 Hz before they were made per second (times 20 per second). The
/// jerk and error-rate defaults were measured at 100 Hz on every preset and
/// built-in scenario (docs/RESULTS.md, "100 Hz"): they take the content
/// above 3 Hz of the urban drive from 0.031 to 0.005–0.007 m/s² and the
/// false rotation from up to 17 s to where the workspace forces it, at a
/// cost of tracking where the old tuning bought force with rotation.
#[derive(Clone, Debug, PartialEq)]
pub struct Weights {
    /// `w_f`: specific-force tracking per body axis x, y, z, in
    /// (m/s²)⁻² s⁻¹. Default `[20, 20, 10]`.
    pub specific_force: [f64; 3],
    /// `w_ω`: body-rate tracking per body axis, in (rad/s)⁻² s⁻¹. Default
    /// `[200, 200, 200]`.
    pub body_rate: [f64; 3],
    /// `w_ḟ`: rate of the specific-force tracking error per body axis, in
    /// (m/s³)⁻² s⁻¹. Default `[1, 1, 1]`.
    pub specific_force_rate: [f64; 3],
    /// `w_ω̇`: rate of the body-rate tracking error per body axis, in
    /// (rad/s²)⁻² s⁻¹. Default `[10, 10, 100]`: yaw needs the larger weight
    /// against chatter on a hexapod at 100 Hz; on roll and pitch it would
    /// slow tilt coordination so much that the CRP-aware plan tracked the
    /// Sapphire Space corner worse than planning at the MRP (measured in
    /// docs/RESULTS.md).
    pub angular_acceleration: [f64; 3],
    /// `w_q`: washout of positions toward neutral, per s. Default `0.4`.
    pub position: f64,
    /// `w_qd`: washout of velocities toward zero, per s. Default `1`.
    pub velocity: f64,
    /// `w_qdd`: input effort, per s. Default `0.02`.
    pub input: f64,
    /// `w_jerk`: jerk penalty in s (the normalised jerk is in s⁻¹); `0`
    /// removes the term. Default `0.2`.
    pub input_rate: f64,
    /// `w_q,N`: extra terminal position cost. Default `1`.
    pub terminal_position: f64,
    /// `w_qd,N`: extra terminal velocity cost. Default `1`.
    pub terminal_velocity: f64,
}

impl Default for Weights {
    fn default() -> Self {
        Weights {
            specific_force: [20.0, 20.0, 10.0],
            body_rate: [200.0; 3],
            specific_force_rate: [1.0; 3],
            angular_acceleration: [10.0, 10.0, 100.0],
            position: 0.4,
            velocity: 1.0,
            input: 0.02,
            input_rate: 0.2,
            terminal_position: 1.0,
            terminal_velocity: 1.0,
        }
    }
}

impl Weights {
    /// The tracking weights `[w_f, w_ω]` in the order of the outputs
    /// `[f_x, f_y, f_z, ω_x, ω_y, ω_z]`.
    pub fn tracking(&self) -> [f64; 6] {
        let (f, w) = (self.specific_force, self.body_rate);
        [f[0], f[1], f[2], w[0], w[1], w[2]]
    }

    /// The weights of the tracking error's rate `[w_ḟ, w_ω̇]` in the order
    /// of the outputs.
    ///
    /// # Example
    ///
    /// ```
    /// let mut w = mpc::Weights::default();
    /// w.specific_force_rate = [1.0, 2.0, 3.0];
    /// w.angular_acceleration = [4.0, 5.0, 6.0];
    /// assert_eq!(w.error_rate(), [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
    /// ```
    pub fn error_rate(&self) -> [f64; 6] {
        let (f, w) = (self.specific_force_rate, self.angular_acceleration);
        [f[0], f[1], f[2], w[0], w[1], w[2]]
    }
}

impl Weights {
    /// Sets `weight` to `values`: three (per body axis x, y, z) for the
    /// tracking weights, one for the others. The values are checked by
    /// [`SettingsBuilder::build`](crate::SettingsBuilder::build).
    pub fn set(&mut self, weight: Weight, values: &[f64]) -> Result<(), Error> {
        let axes = match weight {
            Weight::SpecificForce => Some(&mut self.specific_force),
            Weight::BodyRate => Some(&mut self.body_rate),
            Weight::SpecificForceRate => Some(&mut self.specific_force_rate),
            Weight::AngularAcceleration => Some(&mut self.angular_acceleration),
            _ => None,
        };
        let expected = if axes.is_some() { 3 } else { 1 };
        if values.len() != expected {
            return Err(Error::WeightValues {
                weight,
                expected,
                got: values.len(),
            });
        }
        let slot = match (axes, weight) {
            (Some(axes), _) => {
                axes.copy_from_slice(values);
                return Ok(());
            }
            (None, Weight::Position) => &mut self.position,
            (None, Weight::Velocity) => &mut self.velocity,
            (None, Weight::Input) => &mut self.input,
            (None, Weight::InputRate) => &mut self.input_rate,
            (None, Weight::TerminalPosition) => &mut self.terminal_position,
            (None, _) => &mut self.terminal_velocity,
        };
        *slot = values[0];
        Ok(())
    }

    /// Every weight finite and `>= 0`, the input weight `> 0`.
    pub(crate) fn validate(&self) -> Result<(), Error> {
        let named = [
            ("weights.specific_force[0]", self.specific_force[0]),
            ("weights.specific_force[1]", self.specific_force[1]),
            ("weights.specific_force[2]", self.specific_force[2]),
            ("weights.body_rate[0]", self.body_rate[0]),
            ("weights.body_rate[1]", self.body_rate[1]),
            ("weights.body_rate[2]", self.body_rate[2]),
            (
                "weights.specific_force_rate[0]",
                self.specific_force_rate[0],
            ),
            (
                "weights.specific_force_rate[1]",
                self.specific_force_rate[1],
            ),
            (
                "weights.specific_force_rate[2]",
                self.specific_force_rate[2],
            ),
            (
                "weights.angular_acceleration[0]",
                self.angular_acceleration[0],
            ),
            (
                "weights.angular_acceleration[1]",
                self.angular_acceleration[1],
            ),
            (
                "weights.angular_acceleration[2]",
                self.angular_acceleration[2],
            ),
            ("weights.position", self.position),
            ("weights.velocity", self.velocity),
            ("weights.input", self.input),
            ("weights.input_rate", self.input_rate),
            ("weights.terminal_position", self.terminal_position),
            ("weights.terminal_velocity", self.terminal_velocity),
        ];
        for (field, value) in named {
            non_negative(field, value)?;
        }
        if self.input <= 0.0 {
            return Err(Error::InvalidSetting {
                field: "weights.input",
                value: self.input,
                reason: "must be > 0 so the QP is strictly convex in the inputs",
            });
        }
        Ok(())
    }
}
