//! Sinusoidal forcing of every DoF of a chain (the paper's eqs. 18–20).

/// `q_i(t) = A_i sin(ω t + φ_i)` on every DoF, with analytic velocities and
/// accelerations.
#[derive(Clone, Debug, PartialEq)]
pub struct Sinusoids {
    frequency: f64,
    amplitude: Vec<f64>,
    phase: Vec<f64>,
}

impl Sinusoids {
    /// Sinusoids of one `frequency` (rad/s) with per-DoF amplitudes and
    /// phases (rad, same length).
    pub fn new(frequency: f64, amplitude: Vec<f64>, phase: Vec<f64>) -> Self {
        assert_eq!(amplitude.len(), phase.len(), "one phase per amplitude");
        Self {
            frequency,
            amplitude,
            phase,
        }
    }

    /// Number of DoFs.
    pub fn dof(&self) -> usize {
        self.amplitude.len()
    }

    /// Amplitude of DoF `i`.
    pub fn amplitude(&self, i: usize) -> f64 {
        self.amplitude[i]
    }

    /// Writes positions, velocities and accelerations at time `t`.
    pub fn state_into(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let w = self.frequency;
        for i in 0..self.dof() {
            let (sin, cos) = (w * t + self.phase[i]).sin_cos();
            let a = self.amplitude[i];
            q[i] = a * sin;
            qd[i] = w * a * cos;
            qdd[i] = -w * w * a * sin;
        }
    }

    /// Positions, velocities and accelerations at time `t`.
    pub fn state(&self, t: f64) -> [Vec<f64>; 3] {
        let n = self.dof();
        let mut s = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
        let [q, qd, qdd] = &mut s;
        self.state_into(t, q, qd, qdd);
        s
    }
}
