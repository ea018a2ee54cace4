//! The measured state of the motion system, stored inline (no allocation).

use crate::error::Error;

/// Largest number of DoF a [`State`] or [`crate::Command`] holds.
pub const MAX_DOF: usize = 16;

/// Positions `q` and velocities `qd` of every DoF (m, rad; m/s, rad/s), in
/// the chain's DoF order, stored in fixed arrays so a state can be built in
/// a real-time loop without allocating.
///
/// # Example
///
/// ```
/// use mpc::State;
/// let s = State::new(&[0.1, 0.0], &[0.0, -0.2]).unwrap();
/// assert_eq!(s.dof(), 2);
/// assert_eq!(s.q(), &[0.1, 0.0]);
/// assert!(State::new(&[f64::NAN], &[0.0]).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    q: [f64; MAX_DOF],
    qd: [f64; MAX_DOF],
    dof: usize,
}

impl State {
    /// A state from positions and velocities of equal length (at most
    /// [`MAX_DOF`]), all finite.
    pub fn new(q: &[f64], qd: &[f64]) -> Result<Self, Error> {
        if q.len() > MAX_DOF {
            return Err(Error::TooManyDof {
                dof: q.len(),
                max: MAX_DOF,
            });
        }
        if qd.len() != q.len() {
            return Err(Error::DimensionMismatch {
                what: "qd",
                expected: q.len(),
                got: qd.len(),
            });
        }
        for (what, v) in [("q", q), ("qd", qd)] {
            if let Some(index) = v.iter().position(|x| !x.is_finite()) {
                return Err(Error::NonFiniteState {
                    what,
                    index,
                    value: v[index],
                });
            }
        }
        let mut s = State {
            q: [0.0; MAX_DOF],
            qd: [0.0; MAX_DOF],
            dof: q.len(),
        };
        s.q[..q.len()].copy_from_slice(q);
        s.qd[..q.len()].copy_from_slice(qd);
        Ok(s)
    }

    /// The neutral state (all zero) of `dof` DoF.
    pub fn neutral(dof: usize) -> Result<Self, Error> {
        let zeros = [0.0; MAX_DOF];
        if dof > MAX_DOF {
            return Err(Error::TooManyDof { dof, max: MAX_DOF });
        }
        State::new(&zeros[..dof], &zeros[..dof])
    }

    /// Number of DoF.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// Positions.
    pub fn q(&self) -> &[f64] {
        &self.q[..self.dof]
    }

    /// Velocities.
    pub fn qd(&self) -> &[f64] {
        &self.qd[..self.dof]
    }

    /// The state after `dt` under the accelerations `qdd` held constant
    /// (a command's, one per DoF): the exact double integrator,
    /// [`crate::integrate`] per DoF. The one next-state rule of every loop
    /// and door (the closed loop, the pipelined MPC's hand-over and
    /// substitute, the live loop, the C library's `q_next`). Fails if
    /// `qdd` has another length than the state or the result is not
    /// finite.
    ///
    /// # Example
    ///
    /// ```
    /// use mpc::State;
    /// let s = State::new(&[0.0, 1.0], &[1.0, 0.0]).unwrap();
    /// let next = s.advanced(&[2.0, 0.0], 0.5).unwrap();
    /// assert_eq!((next.q(), next.qd()), (&[0.75, 1.0][..], &[2.0, 0.0][..]));
    /// assert!(s.advanced(&[1.0], 0.5).is_err());
    /// ```
    pub fn advanced(&self, qdd: &[f64], dt: f64) -> Result<State, Error> {
        let n = self.dof;
        if qdd.len() != n {
            return Err(Error::DimensionMismatch {
                what: "qdd",
                expected: n,
                got: qdd.len(),
            });
        }
        let (mut q, mut qd) = ([0.0; MAX_DOF], [0.0; MAX_DOF]);
        for i in 0..n {
            (q[i], qd[i]) = crate::integrator::step(self.q[i], self.qd[i], qdd[i], dt);
        }
        State::new(&q[..n], &qd[..n])
    }
}
