//! Clarabel holding a QP in its own form: set up once from the data (`P`
//! upper triangle, `q`, `A`, `b` and cones, `A z + s = b`, `s ∈ K`), then
//! updated in place (values only; the patterns are fixed) and solved
//! within a deadline.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Instant;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

use crate::outcome::{Outcome, QpFailure};

/// Settings of Clarabel for a QP solved again and again.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClarabelSettings {
    /// Iteration limit.
    pub max_iterations: u32,
    /// Gap (absolute and relative) and feasibility tolerance.
    pub tolerance: f64,
    /// Clarabel's iterative refinement of each KKT solve.
    pub iterative_refinement: bool,
    /// Whether solves may be given a deadline (installs the callback).
    pub deadlines: bool,
}

/// The QP in Clarabel's form.
#[derive(Clone, Copy)]
pub struct QpData<'a> {
    /// Upper triangle of `P`.
    pub p: &'a CscMatrix<f64>,
    /// Linear cost.
    pub q: &'a [f64],
    /// Constraint matrix.
    pub a: &'a CscMatrix<f64>,
    /// Constraint right-hand side.
    pub b: &'a [f64],
    /// Cones of the rows of `A`, in order.
    pub cones: &'a [SupportedConeT<f64>],
}

/// Clarabel with the MPC's settings: presolve off and zeros kept (so the
/// updates keep the symbolic factorisation), QDLDL, the deadline through
/// the termination callback.
pub struct ClarabelQp {
    solver: DefaultSolver<f64>,
    deadline: Option<Deadline>,
}

/// Wall-clock deadline shared with Clarabel's termination callback.
struct Deadline {
    epoch: Instant,
    at_nanos: Arc<AtomicU64>,
}

impl ClarabelQp {
    /// Sets Clarabel up on `qp`; Clarabel's message if it refuses.
    pub fn new(settings: &ClarabelSettings, qp: &QpData) -> Result<Self, String> {
        let clarabel_settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .presolve_enable(false)
            .input_sparse_dropzeros(false)
            .max_iter(settings.max_iterations)
            .tol_gap_abs(settings.tolerance)
            .tol_gap_rel(settings.tolerance)
            .tol_feas(settings.tolerance)
            .direct_solve_method("qdldl".to_string())
            .iterative_refinement_enable(settings.iterative_refinement)
            .build()
            .map_err(|e| format!("Clarabel: {e}"))?;
        let mut solver = DefaultSolver::new(qp.p, qp.q, qp.a, qp.b, qp.cones, clarabel_settings)
            .map_err(|e| format!("Clarabel: {e}"))?;
        let deadline = settings.deadlines.then(|| {
            let epoch = Instant::now();
            let at_nanos = Arc::new(AtomicU64::new(u64::MAX));
            let shared = Arc::clone(&at_nanos);
            solver.set_termination_callback(move |_| {
                epoch.elapsed().as_nanos() as u64 > shared.load(Ordering::Relaxed)
            });
            Deadline { epoch, at_nanos }
        });
        Ok(ClarabelQp { solver, deadline })
    }

    /// Replaces `A`'s values (same pattern), `b` and `q`; `false` if
    /// Clarabel refused them. (`Vec`s: Clarabel's `update_*` take sized
    /// data.)
    #[allow(clippy::ptr_arg)]
    pub fn update(&mut self, a_nz: &Vec<f64>, b: &Vec<f64>, q: &Vec<f64>) -> bool {
        // Cannot fail with presolve off and zeros kept; reported, not hidden.
        self.solver
            .update_A(a_nz)
            .and_then(|()| self.solver.update_b(b))
            .and_then(|()| self.solver.update_q(q))
            .is_ok()
    }

    /// Replaces `P`'s values (upper triangle, same pattern); `false` if
    /// Clarabel refused them.
    #[allow(clippy::ptr_arg)]
    pub fn update_p(&mut self, p_nz: &Vec<f64>) -> bool {
        self.solver.update_P(p_nz).is_ok()
    }

    /// Solves, stopping at `deadline`; the outcome and Clarabel's
    /// iterations.
    pub fn solve(&mut self, deadline: Option<Instant>) -> (Outcome, u32) {
        if let (Some(d), Some(at)) = (&self.deadline, deadline) {
            let nanos = at.saturating_duration_since(d.epoch).as_nanos();
            d.at_nanos
                .store(nanos.min(u64::MAX as u128) as u64, Ordering::Relaxed);
        }
        self.solver.solve();
        let outcome = match self.solver.solution.status {
            SolverStatus::Solved => Outcome::Solved,
            SolverStatus::AlmostSolved => Outcome::Reduced,
            SolverStatus::CallbackTerminated | SolverStatus::MaxTime => Outcome::Deadline,
            SolverStatus::MaxIterations => Outcome::Failed(QpFailure::MaxIterations),
            SolverStatus::PrimalInfeasible
            | SolverStatus::DualInfeasible
            | SolverStatus::AlmostPrimalInfeasible
            | SolverStatus::AlmostDualInfeasible => Outcome::Failed(QpFailure::Infeasible),
            _ => Outcome::Failed(QpFailure::Numerical),
        };
        (outcome, self.solver.solution.iterations)
    }

    /// The last solution's primal variables.
    pub fn x(&self) -> &[f64] {
        &self.solver.solution.x
    }

    /// The last solution's objective `½zᵀPz + qᵀz`.
    pub fn objective_value(&self) -> f64 {
        self.solver.solution.obj_val
    }
}
