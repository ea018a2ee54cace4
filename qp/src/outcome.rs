//! What a solve ended with.

/// Outcomes of a solve that count as a failed QP.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum QpFailure {
    /// Primal or dual infeasible. In a QP whose only hard rows admit a
    /// solution this indicates a numerical failure.
    Infeasible,
    /// Iteration limit reached.
    MaxIterations,
    /// Numerical error or insufficient progress.
    Numerical,
}

/// Result of one QP solve (closed: a new failure is a [`QpFailure`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Solved to full accuracy.
    Solved,
    /// Solved to the solver's reduced accuracy.
    Reduced,
    /// Stopped by the deadline.
    Deadline,
    /// Failed.
    Failed(QpFailure),
}
