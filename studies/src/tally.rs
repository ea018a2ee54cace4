//! Counting a closed loop in bounded memory: the [`Observer`] of long
//! runs.

use std::time::Duration;

use crate::metrics::{leg_violations, missed, solver_failed, violations};
use crate::observer::{Observer, Step};
use crate::simulate::boxed_dofs;
use crate::stats::percentile;
use mpc::{Chain, LegLimits, Limits};

/// Counts what [`crate::Metrics`] counts (fallbacks, solver failures,
/// deadline misses, limit violations) and keeps the step times, since it
/// was made or last [`Tally::reset`]: the observer of long runs, which
/// reset it per period so that memory stays bounded (the step-time buffer
/// keeps its capacity).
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
/// use studies::{simulate_with, Repeated, Tally};
/// let chain = Point(limits);
/// let settings = Settings::builder().horizon(20).build().unwrap();
/// let mut mpc = Mpc::new(&chain, settings.clone()).unwrap();
/// let cycle = [[1.0, 0.0, 9.81, 0.0, 0.0, 0.0], [-1.0, 0.0, 9.81, 0.0, 0.0, 0.0]];
/// let drive = Repeated::new(&cycle, 20, 100);
/// let mut tally = Tally::new(&chain, settings.dt(), None, 100);
/// simulate_with(&chain, &mut mpc, &drive, &State::neutral(1).unwrap(), &mut tally);
/// assert_eq!((tally.steps(), tally.limit_violations()), (100, 0));
/// assert!(tally.step_time(0.99) <= tally.step_time(1.0));
/// ```
#[derive(Clone, Debug)]
pub struct Tally {
    limits: Limits,
    boxed: Vec<bool>,
    leg_limits: Option<LegLimits>,
    deadline: Duration,
    times: Vec<Duration>,
    sorted: bool,
    fallbacks: usize,
    solver_failures: usize,
    deadline_misses: usize,
    limit_violations: usize,
}

impl Tally {
    /// A tally of a run on `plant` at step `dt`, counting a step as a
    /// deadline miss past `deadline` (`None`: the step `dt`), with room for
    /// `capacity` step times before it allocates.
    pub fn new(plant: &dyn Chain, dt: f64, deadline: Option<Duration>, capacity: usize) -> Self {
        Tally {
            limits: plant.limits().clone(),
            boxed: boxed_dofs(plant),
            leg_limits: plant.legs().map(|l| *l.leg_limits()),
            deadline: mpc::step_deadline(deadline, dt),
            times: Vec::with_capacity(capacity),
            sorted: true,
            fallbacks: 0,
            solver_failures: 0,
            deadline_misses: 0,
            limit_violations: 0,
        }
    }

    /// Steps counted.
    pub fn steps(&self) -> usize {
        self.times.len()
    }
    /// Steps that fell back.
    pub fn fallbacks(&self) -> usize {
        self.fallbacks
    }
    /// Steps whose QP Clarabel did not solve.
    pub fn solver_failures(&self) -> usize {
        self.solver_failures
    }
    /// Steps that missed the deadline (by wall time or by their fallback).
    pub fn deadline_misses(&self) -> usize {
        self.deadline_misses
    }
    /// Limit violations, as [`crate::Metrics::limit_violations`] counts them.
    pub fn limit_violations(&self) -> usize {
        self.limit_violations
    }
    /// The `p`-quantile of the step times (nearest rank,
    /// [`crate::percentile`]; `p = 1` is the longest), zero before any step.
    pub fn step_time(&mut self, p: f64) -> Duration {
        if !self.sorted {
            self.times.sort_unstable();
            self.sorted = true;
        }
        percentile(&self.times, p).unwrap_or_default()
    }
    /// Forgets every step (keeping the step-time buffer's capacity).
    pub fn reset(&mut self) {
        self.times.clear();
        self.sorted = true;
        self.fallbacks = 0;
        self.solver_failures = 0;
        self.deadline_misses = 0;
        self.limit_violations = 0;
    }
}

impl<C: ?Sized> Observer<C> for Tally {
    fn observe(&mut self, step: &Step<'_>, _: &C) {
        let status = step.command.status();
        self.times.push(step.step_time);
        self.sorted = false;
        self.fallbacks += usize::from(status.is_fallback());
        self.solver_failures += usize::from(solver_failed(status));
        self.deadline_misses += usize::from(missed(step.step_time, status, self.deadline));
        if let (Some(limits), Some(legs)) = (&self.leg_limits, &step.legs) {
            self.limit_violations += leg_violations(limits, legs);
        }
        self.limit_violations += violations(
            &self.limits,
            &self.boxed,
            step.state.q(),
            step.state.qd(),
            step.command.qdd(),
            step.dt,
        );
    }
}
