//! What a closed loop shows of each step, and who watches: the
//! [`Observer`]s of [`crate::simulate_with`].

use std::time::{Duration, Instant};

use mpc::{Command, LegLimits, State};

/// Points per step (after its start) at which the closed loop evaluates
/// the legs, for their extremes between samples.
pub(crate) const LEG_SUBSTEPS: usize = 16;

/// The legs over one step of a closed loop, with a hexapod geometry: the
/// lengths at its start, and the shortest and longest length and the
/// largest speed of every leg at 16 points of the step (exact integration
/// of the command). Leg `i` is [`crate::LEG_NAMES`]`[i]`; m and m/s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegStep {
    /// Lengths at the start of the step.
    pub length: [f64; 6],
    /// Shortest length over the step.
    pub shortest: [f64; 6],
    /// Longest length over the step.
    pub longest: [f64; 6],
    /// Largest `|l̇|` over the step (infinite where the legs are NaN).
    pub fastest: [f64; 6],
}

impl LegStep {
    /// Per leg, the largest `|l − l_mid| / half stroke` over the step (1 at
    /// an end of the stroke) under `limits`.
    pub fn stroke_use(&self, limits: &LegLimits) -> [f64; 6] {
        let mid = 0.5 * (limits.length_max + limits.length_min);
        let half = 0.5 * (limits.length_max - limits.length_min);
        std::array::from_fn(|leg| {
            ((self.longest[leg] - mid) / half).max((mid - self.shortest[leg]) / half)
        })
    }
}

/// One step of a closed loop as an [`Observer`] sees it: step `k` (time
/// `k·dt`), the measured state at its start, the applied command and the
/// plant's outputs under it. Borrowed from the loop, so observing
/// allocates nothing.
#[derive(Clone, Copy, Debug)]
pub struct Step<'a> {
    /// Step index.
    pub k: usize,
    /// Step length, s.
    pub dt: f64,
    /// State at the start of the step.
    pub state: &'a State,
    /// The command the controller returned, held for the step.
    pub command: &'a Command,
    /// Achieved outputs `[f_crp, ω]` of the plant at the start of the step.
    pub y: [f64; 6],
    /// Reference sample of the step.
    pub y_ref: [f64; 6],
    /// When the controller's step began (monotonic clock).
    pub start: Instant,
    /// Wall-clock time of the controller's step.
    pub step_time: Duration,
    /// The plant's legs over the step, if it has a hexapod geometry.
    pub legs: Option<LegStep>,
}

/// Watches a closed loop: [`Observer::observe`] is called after every step
/// with the step and the controller `C` (so an observer can read a
/// controller's own timings, e.g. [`mpc::Mpc::last_step_times`]). The
/// observer decides what to keep: [`crate::Recorder`] keeps every step,
/// [`crate::Tally`] only counts, a closure `FnMut(&Step)` sees each step,
/// a pair `(A, B)` is both observers in turn and `None` is none.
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
/// use studies::{simulate_with, Step};
/// let chain = Point(limits);
/// let mut mpc = Mpc::new(&chain, Settings::builder().horizon(20).build().unwrap()).unwrap();
/// let reference = vec![[1.0, 0.0, 9.81, 0.0, 0.0, 0.0]; 40];
/// let mut peak = 0.0f64;
/// let mut watch = |s: &Step| peak = peak.max(s.state.q()[0].abs());
/// simulate_with(&chain, &mut mpc, &reference[..], &State::neutral(1).unwrap(), &mut watch);
/// assert!(peak > 0.0 && peak <= 0.5);
/// ```
pub trait Observer<C: ?Sized> {
    /// Called after step `step.k`, before the next one starts.
    fn observe(&mut self, step: &Step<'_>, controller: &C);
}

impl<C: ?Sized, F: FnMut(&Step<'_>)> Observer<C> for F {
    fn observe(&mut self, step: &Step<'_>, _: &C) {
        self(step)
    }
}

impl<C: ?Sized, A: Observer<C>, B: Observer<C>> Observer<C> for (A, B) {
    fn observe(&mut self, step: &Step<'_>, controller: &C) {
        self.0.observe(step, controller);
        self.1.observe(step, controller);
    }
}

impl<C: ?Sized, O: Observer<C>> Observer<C> for Option<O> {
    fn observe(&mut self, step: &Step<'_>, controller: &C) {
        if let Some(o) = self {
            o.observe(step, controller);
        }
    }
}

/// Paces a closed loop at its step `dt` in wall-clock time: after each
/// step it sleeps until the next tick on the monotonic clock, so that the
/// step time measured is the latency a real-time loop sees (a pipelined
/// controller then solves while the loop waits). Ticks are `dt` apart from
/// the start of the first step; a step that ends after its tick moves the
/// schedule to now instead of running the next ones back to back.
#[derive(Clone, Copy, Debug, Default)]
pub struct Pacer {
    tick: Option<Instant>,
}

impl Pacer {
    /// A pacer whose schedule starts at the first step it sees.
    pub fn new() -> Self {
        Pacer::default()
    }
}

impl<C: ?Sized> Observer<C> for Pacer {
    fn observe(&mut self, step: &Step<'_>, _: &C) {
        let next = self.tick.unwrap_or(step.start) + Duration::from_secs_f64(step.dt);
        let now = Instant::now();
        if now < next {
            std::thread::sleep(next - now);
            self.tick = Some(next);
        } else {
            self.tick = Some(now);
        }
    }
}
