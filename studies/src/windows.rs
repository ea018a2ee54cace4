//! The reference as a closed loop reads it: how many steps, and at step
//! `k` the window of rows from sample `k` on (the controller's preview).

/// A reference a closed loop follows ([`crate::simulate_with`]): step `k`
/// tracks row 0 of [`ReferenceWindows::window`]`(k)` and previews the rest.
///
/// A slice of rows is one: `window(k)` is the slice from row `k`, shorter
/// towards the end (the MPC repeats the last row). [`Repeated`] runs a
/// drive on repeat with windows that wrap around.
pub trait ReferenceWindows {
    /// Number of steps.
    fn steps(&self) -> usize;
    /// The rows from the sample of step `k < steps()` on (at least one).
    fn window(&self, k: usize) -> &[[f64; 6]];
}

impl ReferenceWindows for [[f64; 6]] {
    fn steps(&self) -> usize {
        self.len()
    }
    fn window(&self, k: usize) -> &[[f64; 6]] {
        &self[k..]
    }
}

/// A drive on repeat for any number of steps, in constant memory: one
/// cycle of rows followed by the start of the next, so that every window
/// of `horizon` rows is contiguous across the repeat.
///
/// # Example
///
/// ```
/// use studies::{ReferenceWindows, Repeated};
/// let cycle = [[0.0, 0.0, 9.81, 0.0, 0.0, 0.0], [1.0, 0.0, 9.81, 0.0, 0.0, 0.0]];
/// let drive = Repeated::new(&cycle, 3, 1_000_000);
/// assert_eq!(drive.steps(), 1_000_000);
/// assert_eq!(drive.window(3), &[cycle[1], cycle[0], cycle[1]]);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Repeated {
    rows: Vec<[f64; 6]>,
    cycle: usize,
    horizon: usize,
    steps: usize,
}

impl Repeated {
    /// `steps` steps of `cycle` on repeat, with windows of `horizon` rows
    /// (at least 1).
    ///
    /// # Panics
    ///
    /// If `cycle` is empty.
    pub fn new(cycle: &[[f64; 6]], horizon: usize, steps: usize) -> Self {
        assert!(!cycle.is_empty(), "a drive to repeat has at least one row");
        let horizon = horizon.max(1);
        Repeated {
            rows: cycle
                .iter()
                .chain(cycle.iter().cycle().take(horizon))
                .copied()
                .collect(),
            cycle: cycle.len(),
            horizon,
            steps,
        }
    }
}

impl ReferenceWindows for Repeated {
    fn steps(&self) -> usize {
        self.steps
    }
    fn window(&self, k: usize) -> &[[f64; 6]] {
        let start = k % self.cycle;
        &self.rows[start..start + self.horizon]
    }
}
