//! Trajectories on the QP's time grid: states `x_0..x_M` at the nodes,
//! inputs `u_0..u_{M−1}` held over the stages.

use crate::grid::TimeGrid;
use crate::integrator;
use crate::state::{State, MAX_DOF};

/// Flat storage of a horizon trajectory, allocated once.
#[derive(Clone, Debug)]
pub(crate) struct Trajectory {
    dof: usize,
    stages: usize,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
}

impl Trajectory {
    /// All-zero trajectory.
    pub fn new(dof: usize, stages: usize) -> Self {
        Trajectory {
            dof,
            stages,
            q: vec![0.0; (stages + 1) * dof],
            qd: vec![0.0; (stages + 1) * dof],
            qdd: vec![0.0; stages * dof],
        }
    }

    pub fn q(&self, k: usize) -> &[f64] {
        &self.q[k * self.dof..(k + 1) * self.dof]
    }

    pub fn qd(&self, k: usize) -> &[f64] {
        &self.qd[k * self.dof..(k + 1) * self.dof]
    }

    pub fn qdd(&self, k: usize) -> &[f64] {
        &self.qdd[k * self.dof..(k + 1) * self.dof]
    }

    pub fn qdd_mut(&mut self, k: usize) -> &mut [f64] {
        &mut self.qdd[k * self.dof..(k + 1) * self.dof]
    }

    /// Moves the inputs one step of `dt` forward in time: node `k` takes
    /// the input the plan held one step after it (the last is repeated).
    pub fn shift(&mut self, grid: &TimeGrid) {
        let n = self.dof;
        for k in 0..self.stages {
            let from = grid.shift_source(k);
            self.qdd.copy_within(from * n..(from + 1) * n, k * n);
        }
    }

    /// Recomputes the states from `x0` by exact integration of the inputs
    /// over the stages of `grid`.
    pub fn rollout(&mut self, x0: &State, grid: &TimeGrid) {
        let n = self.dof;
        self.q[..n].copy_from_slice(x0.q());
        self.qd[..n].copy_from_slice(x0.qd());
        for k in 0..self.stages {
            let h = grid.duration(k);
            for i in 0..n {
                let j = k * n + i;
                let (q1, qd1) = integrator::step(self.q[j], self.qd[j], self.qdd[j], h);
                self.q[j + n] = q1;
                self.qd[j + n] = qd1;
            }
        }
    }

    /// Copies another trajectory of the same shape.
    pub fn copy_from(&mut self, other: &Trajectory) {
        self.q.copy_from_slice(&other.q);
        self.qd.copy_from_slice(&other.qd);
        self.qdd.copy_from_slice(&other.qdd);
    }

    /// Sets the inputs to `from + alpha·(to − from)` (states untouched).
    pub fn blend(&mut self, from: &Trajectory, to: &Trajectory, alpha: f64) {
        for ((u, a), b) in self.qdd.iter_mut().zip(&from.qdd).zip(&to.qdd) {
            *u = a + alpha * (b - a);
        }
    }

    /// Largest `|qdd − other.qdd| / scale_i` over the horizon.
    pub fn max_input_change(&self, other: &Trajectory, scale: &[f64]) -> f64 {
        self.qdd
            .iter()
            .zip(&other.qdd)
            .enumerate()
            .map(|(j, (a, b))| (a - b).abs() / scale[j % self.dof])
            .fold(0.0, f64::max)
    }
}

/// Read-only view of the MPC's current plan on its time grid (see
/// [`crate::Blocking`]): states `x_0..=x_M` at the nodes (with `x_0` the
/// state of the last step) and inputs `u_0..u_{M−1}` held over the
/// stages. `u_0` is always the command the last step returned (after a
/// fallback the rest is the shifted previous plan), so the first step of
/// the plan is exactly what the motion system does until the next step.
///
/// # Example
///
/// ```
/// # use mpc::{Chain, Limits};
/// # struct Point(Limits);
/// # impl Chain for Point {
/// #     fn dof(&self) -> usize { 1 }
/// #     fn dof_names(&self) -> &[&str] { &["x"] }
/// #     fn limits(&self) -> &Limits { &self.0 }
/// #     fn jacobian_rows(&self) -> &[usize] { &[0] }
/// #     fn jacobian_cols(&self) -> &[usize] { &[2] }
/// #     fn eval(&self, _: &[f64], _: &[f64], a: &[f64], y: &mut [f64; 6]) { *y = [a[0], 0.0, 9.81, 0.0, 0.0, 0.0]; }
/// #     fn eval_with_jacobian(&self, q: &[f64], v: &[f64], a: &[f64], y: &mut [f64; 6], j: &mut [f64]) { self.eval(q, v, a, y); j[0] = 1.0; }
/// # }
/// # let limits = Limits { q_min: vec![-0.5], q_max: vec![0.5], qd_min: vec![-1.0], qd_max: vec![1.0], qdd_min: vec![-5.0], qdd_max: vec![5.0] };
/// use mpc::{Mpc, Settings, State};
/// let mut mpc = Mpc::new(Point(limits), Settings::builder().horizon(10).build().unwrap()).unwrap();
/// mpc.step(&State::neutral(1).unwrap(), &[[1.0, 0.0, 9.81, 0.0, 0.0, 0.0]]);
/// let plan = mpc.plan();
/// assert_eq!(plan.stages(), 5); // blocks 1, 1, 2, 2, 4
/// assert_eq!(plan.step_of(5), 10);
/// assert!(plan.q(5)[0] > 0.0); // it accelerated forward
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Plan<'a> {
    traj: &'a Trajectory,
    grid: &'a TimeGrid,
}

impl<'a> Plan<'a> {
    pub(crate) fn new(traj: &'a Trajectory, grid: &'a TimeGrid) -> Self {
        Plan { traj, grid }
    }

    /// Number of stages `M` (nodes `0..=M`).
    pub fn stages(&self) -> usize {
        self.traj.stages
    }

    /// Time of node `k ∈ 0..=M` in steps of `dt` from now.
    pub fn step_of(&self, k: usize) -> usize {
        self.grid.step_of(k)
    }

    /// Positions at node `k ∈ 0..=M`.
    pub fn q(&self, k: usize) -> &'a [f64] {
        self.traj.q(k)
    }

    /// Velocities at node `k ∈ 0..=M`.
    pub fn qd(&self, k: usize) -> &'a [f64] {
        self.traj.qd(k)
    }

    /// Inputs held over stage `k ∈ 0..M`.
    pub fn qdd(&self, k: usize) -> &'a [f64] {
        self.traj.qdd(k)
    }

    /// The plan at `t` seconds after its start (node 0), `0 ≤ t ≤ N·dt`:
    /// exact, since the plan is piecewise-constant acceleration. Within
    /// the first step `[0, dt]` this is the motion the last command
    /// applies, for a servo loop running faster than the MPC; later times
    /// are the prediction. `None` for `t` outside the horizon or NaN.
    /// Allocates nothing.
    ///
    /// ```
    /// # use mpc::{Chain, Limits};
    /// # struct Point(Limits);
    /// # impl Chain for Point {
    /// #     fn dof(&self) -> usize { 1 }
    /// #     fn dof_names(&self) -> &[&str] { &["x"] }
    /// #     fn limits(&self) -> &Limits { &self.0 }
    /// #     fn jacobian_rows(&self) -> &[usize] { &[0] }
    /// #     fn jacobian_cols(&self) -> &[usize] { &[2] }
    /// #     fn eval(&self, _: &[f64], _: &[f64], a: &[f64], y: &mut [f64; 6]) { *y = [a[0], 0.0, 9.81, 0.0, 0.0, 0.0]; }
    /// #     fn eval_with_jacobian(&self, q: &[f64], v: &[f64], a: &[f64], y: &mut [f64; 6], j: &mut [f64]) { self.eval(q, v, a, y); j[0] = 1.0; }
    /// # }
    /// # let limits = Limits { q_min: vec![-0.5], q_max: vec![0.5], qd_min: vec![-1.0], qd_max: vec![1.0], qdd_min: vec![-5.0], qdd_max: vec![5.0] };
    /// use mpc::{Mpc, Settings, State};
    /// let mut mpc = Mpc::new(Point(limits), Settings::default()).unwrap();
    /// let cmd = mpc.step(&State::neutral(1).unwrap(), &[[1.0, 0.0, 9.81, 0.0, 0.0, 0.0]]);
    /// let half = mpc.plan().sample(0.025).unwrap(); // half-way through the 50 ms step
    /// assert_eq!(half.qdd(), cmd.qdd());
    /// assert_eq!(half.qd()[0], cmd.qdd()[0] * 0.025);
    /// ```
    pub fn sample(&self, t: f64) -> Option<Sample> {
        let m = self.stages();
        let dt = self.grid.duration(0) / self.grid.steps(0) as f64;
        let end = self.grid.step_of(m) as f64 * dt;
        if !(0.0..=end).contains(&t) {
            return None;
        }
        let k = (0..m)
            .find(|&k| t < self.grid.step_of(k + 1) as f64 * dt)
            .unwrap_or(m - 1);
        let tau = t - self.grid.step_of(k) as f64 * dt;
        let mut sample = Sample {
            q: [0.0; MAX_DOF],
            qd: [0.0; MAX_DOF],
            qdd: [0.0; MAX_DOF],
            dof: self.traj.dof,
        };
        for i in 0..self.traj.dof {
            let u = self.traj.qdd(k)[i];
            (sample.q[i], sample.qd[i]) =
                integrator::step(self.traj.q(k)[i], self.traj.qd(k)[i], u, tau);
            sample.qdd[i] = u;
        }
        Some(sample)
    }
}

/// Positions, velocities and accelerations of every DoF at one time of a
/// [`Plan`] ([`Plan::sample`]), stored inline.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    q: [f64; MAX_DOF],
    qd: [f64; MAX_DOF],
    qdd: [f64; MAX_DOF],
    dof: usize,
}

impl Sample {
    /// Positions (m, rad).
    pub fn q(&self) -> &[f64] {
        &self.q[..self.dof]
    }
    /// Velocities (m/s, rad/s).
    pub fn qd(&self) -> &[f64] {
        &self.qd[..self.dof]
    }
    /// Accelerations (m/s², rad/s²).
    pub fn qdd(&self) -> &[f64] {
        &self.qdd[..self.dof]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On blocks [1, 2, 3] (steps 0 | 1 2 | 3 4 5), a shift by one step
    /// gives node 0 (step 1) stage 1's input, node 1 (step 2) stage 1's,
    /// node 2 (step 4) stage 2's; and a rollout integrates each input over
    /// its stage's length exactly.
    #[test]
    fn shift_and_rollout_follow_the_grid() {
        let grid = TimeGrid::new(&[1, 2, 3], 0.1);
        let mut traj = Trajectory::new(2, 3);
        for k in 0..3 {
            traj.qdd_mut(k)
                .copy_from_slice(&[k as f64 + 1.0, -(k as f64) - 1.0]);
        }
        traj.shift(&grid);
        assert_eq!(traj.qdd(0), [2.0, -2.0]);
        assert_eq!(traj.qdd(1), [2.0, -2.0]);
        assert_eq!(traj.qdd(2), [3.0, -3.0]);
        traj.rollout(&State::new(&[0.0, 1.0], &[0.5, 0.0]).unwrap(), &grid);
        // q(t) = q0 + v0 t + u t²/2 piecewise, checked at t = 0.1, 0.3, 0.6.
        let (mut q, mut v) = (0.0, 0.5);
        for (k, h) in [(0, 0.1), (1, 0.2), (2, 0.3)] {
            let u = traj.qdd(k)[0];
            q += v * h + 0.5 * u * h * h;
            v += u * h;
            assert!((traj.q(k + 1)[0] - q).abs() < 1e-15);
            assert!((traj.qd(k + 1)[0] - v).abs() < 1e-15);
        }
    }
}
