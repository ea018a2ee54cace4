//! The Riccati interior-point solver: primal-dual, Mehrotra's
//! predictor-corrector, one factorisation per iteration stage by stage.
//!
//! Every inequality `g_i(z, ζ) ≤ 0` (each finite side of a row, each
//! quadratic row, each `ζ ≥ 0`) gets a slack `t_i ≥ 0` and a multiplier
//! `λ_i ≥ 0`. With `Γ = λ/t`, the Newton step is the equality-constrained
//! QP of one stage chain: the Hessian `H + Σ λ ∇²g + Σ Γ ∇g ∇gᵀ`, the
//! dynamics as they are. The slacks `ζ` of a stage enter only its own
//! rows and have no quadratic cost, so each is eliminated exactly by a
//! rank-1 Schur complement before the recursion (a scalar pivot `Σ Γ c²`
//! and a coupling vector on `z`). The recursion is the classical Riccati
//! one (`H̃ = H̄ + FᵀPF`, Cholesky of `H̃_uu`, `P = H̃_xx − H̃_xu H̃_uu⁻¹
//! H̃_ux`) with `F` sparse; a failed Cholesky is retried with a growing
//! diagonal shift (the regularisation ladder). The dynamics multipliers
//! come out of the forward pass (`π_{k+1} = P Δx + p`), so the dual
//! residual is exact at every iterate. Termination: primal, dual and
//! complementarity residuals below the tolerance (see [`Settings`]).
//!
//! After [`RiccatiSolver::new`] nothing allocates; the same data give
//! bit-identical results.

// Index loops over stage vectors mirror the formulas in the docs.
#![allow(clippy::needless_range_loop)]

use std::time::Instant;

use crate::dense;
use crate::outcome::{Outcome, QpFailure};
use crate::stage_qp::{Quad, Span, Stage, StageQp};

/// Settings of the Riccati solver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Iteration limit.
    pub max_iterations: u32,
    /// Tolerance of the primal residual (absolute, rows in their units),
    /// the dual residual (relative to the cost's gradient scale, at
    /// least 1) and the complementarity gap (relative to the objective,
    /// at least 1).
    pub tolerance: f64,
    /// The tolerance of a reduced-accuracy solution: the best iterate
    /// that met it is returned at the iteration limit, when the iterates
    /// stall or settle, or when a later one cannot be factorised.
    pub reduced_tolerance: f64,
    /// Start from the last solution's multipliers (see
    /// [`RiccatiSolver::solve`]); a warm start that fails is retried
    /// cold.
    pub warm_start: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            max_iterations: 60,
            tolerance: 1e-7,
            reduced_tolerance: 1e-5,
            warm_start: true,
        }
    }
}

/// Where an inequality comes from.
#[derive(Clone, Copy, Debug)]
enum Kind {
    /// Upper side of row `r` (stage-local index).
    Upper(usize),
    /// Lower side of row `r`.
    Lower(usize),
    /// Quadratic row `q`.
    Quad(usize),
    /// A slack's `ζ_j ≥ 0`.
    Slack,
}

/// Fixed per-stage index data.
#[derive(Clone, Debug)]
struct StageIndex {
    /// First inequality of the stage.
    first: usize,
    /// The stage's inequalities, in this order: the upper and the lower
    /// side of every row (`2r`, `2r + 1`), every quadratic row, every
    /// slack's `ζ ≥ 0`.
    kinds: Vec<Kind>,
    /// The stage's rows and quadratic rows.
    rows: usize,
    quads: usize,
    /// First slack of the stage in the global `ζ`.
    zeta: usize,
    /// Rows and quads of every slack (CSR).
    slack_rows_ptr: Vec<usize>,
    slack_rows: Vec<usize>,
    slack_quads_ptr: Vec<usize>,
    slack_quads: Vec<usize>,
}

impl StageIndex {
    /// Position in `kinds` of row `r`'s upper and lower side.
    fn row_sides(&self, r: usize) -> [usize; 2] {
        [2 * r, 2 * r + 1]
    }

    /// Position in `kinds` of quadratic row `q`.
    fn quad_pos(&self, q: usize) -> usize {
        2 * self.rows + q
    }

    /// Position in `kinds` of slack `j`'s `ζ_j ≥ 0`.
    fn slack_pos(&self, j: usize) -> usize {
        2 * self.rows + self.quads + j
    }
}

/// A step shorter than this makes no progress; [`STALL_STEPS`] of them in
/// a row end the solve (reduced accuracy if it is reached, else failed).
const MIN_STEP: f64 = 1e-10;
const STALL_STEPS: u32 = 3;

/// Iterations without the largest scaled residual (primal, dual, gap
/// over the objective's scale) falling below 0.9 of its best, after which
/// a solve ends as stalled (reduced accuracy if reached, else failed, and
/// then retried cold). The terminal quadratic rows can hold the iterates
/// in a cycle: on Ruby Space's urban drive at 100 Hz five QPs repeated
/// one iterate every four iterations up to the iteration limit.
const NO_PROGRESS: u32 = 20;

/// Iterations without progress (as for [`NO_PROGRESS`]) after which a
/// solve that has reached the reduced tolerance ends as reduced: such QPs
/// were going to end reduced anyway, after the full [`NO_PROGRESS`]. On
/// every preset and drive at 100 Hz the same QPs end reduced, 0 steps
/// fall back and the f RMSE is equal to three digits, and the QPs that
/// end reduced end 12–15 iterations sooner (Sapphire Space urban 34–44 →
/// 21–29, braking 38 → 26; Ruby Space urban 40–41 → 25–26). Fewer than
/// [`NO_PROGRESS`] without the reduced tolerance (12, 8) made retries
/// cold fail too: fallbacks on Ruby Space (12) and on every preset (8).
const SETTLED_NO_PROGRESS: u32 = 5;

/// Whether the iterates still make progress: iterations since the
/// largest scaled residual last fell below 0.9 of its best.
#[derive(Clone, Copy, Debug)]
struct Progress {
    best: f64,
    since_best: u32,
}

impl Default for Progress {
    fn default() -> Self {
        Progress {
            best: f64::INFINITY,
            since_best: 0,
        }
    }
}

impl Progress {
    /// Records an iterate's largest scaled residual; `true` once
    /// [`NO_PROGRESS`] iterations have passed without an improvement.
    fn stalled_after(&mut self, merit: f64) -> bool {
        if merit < 0.9 * self.best {
            (self.best, self.since_best) = (merit, 0);
        } else {
            self.since_best += 1;
        }
        self.since_best >= NO_PROGRESS
    }

    /// Whether [`SETTLED_NO_PROGRESS`] iterations have passed without an
    /// improvement.
    fn settled(&self) -> bool {
        self.since_best >= SETTLED_NO_PROGRESS
    }
}

/// The best iterate of a solve that met the reduced tolerance (`z`, `ζ`,
/// `t`, `λ`, `π`), returned as a reduced solution when a later iterate
/// fails or settles: near the boundary the Newton steps can lose the dual
/// residual they had (a Ruby Space soak's QP went from `rd` 5e-9 to 6e-4
/// over 20 steps, then took a cold retry: 51 iterations).
#[derive(Clone, Debug)]
struct KeptIterate {
    parts: [Vec<f64>; 5],
    objective: f64,
    merit: f64,
    valid: bool,
}

impl KeptIterate {
    fn new(lens: [usize; 5]) -> Self {
        KeptIterate {
            parts: lens.map(|n| vec![0.0; n]),
            objective: 0.0,
            merit: f64::INFINITY,
            valid: false,
        }
    }

    fn clear(&mut self) {
        (self.merit, self.valid) = (f64::INFINITY, false);
    }

    /// Keeps the iterate if its merit is the best so far.
    fn offer(&mut self, merit: f64, objective: f64, parts: [&[f64]; 5]) {
        if merit < self.merit {
            for (kept, part) in self.parts.iter_mut().zip(parts) {
                kept.copy_from_slice(part);
            }
            (self.merit, self.objective, self.valid) = (merit, objective, true);
        }
    }

    fn restore(&self, parts: [&mut Vec<f64>; 5]) {
        for (part, kept) in parts.into_iter().zip(&self.parts) {
            part.copy_from_slice(kept);
        }
    }
}

/// Slack groups of up to this many rows are eliminated member by member
/// (no cancellation when a row is active); larger ones (the legs') by one
/// rank-1 update, which costs `O(columns²)` instead of `O(rows² · nnz²)`.
const PAIRWISE_MEMBERS: usize = 4;

/// The warm start (measured on the urban, braking, corner, lane-change
/// and slalom drives of every preset at 100 Hz: about half the
/// iterations of the cold start; larger complementarity targets or
/// smaller floors failed more QPs): the slacks' margin above their
/// smallest admissible value, the multipliers' floor and the
/// complementarity `t λ` that every pair starts at or above. The slacks'
/// margin is the largest one; each slack's own is set by its multiplier
/// (see [`RiccatiSolver::start`]).
const WARM_SLACK_MARGIN: f64 = 1e-2;
const WARM_MULTIPLIER_FLOOR: f64 = 1e-3;
const WARM_COMPLEMENTARITY: f64 = 3e-2;

/// Fraction of the way to the boundary that a step may go. (0.998 takes
/// 3.5 % fewer iterations at 100 Hz and 2 % fewer at 20 Hz over the five
/// drives of every preset, with the corrector's safeguard
/// [`SHORT_AFFINE_STEP`], but had 2 fallbacks on Ruby Space's urban drive
/// at 50 Hz, and before the safeguard one on the hexapod's lane change;
/// 0.999 a QP of 54 iterations on Ruby Space's urban drive at 20 Hz (and
/// before, a reduced-accuracy QP in the no-allocation test's drive); 0.99
/// took more iterations everywhere.)
const STEP_FRACTION: f64 = 0.995;

/// An affine step shorter than this gets Mehrotra's second-order term
/// scaled by its length squared (the term of the step that can be taken)
/// instead of the full term. The full term of a blocked affine step, many
/// times longer than the step taken, drove some QPs into cycles (terminal
/// rows and a box row at two nodes trading activity every four
/// iterations) or jammed pairs at `tλ ≪ μ`: over the five drives of every
/// preset at 100 Hz the longest QP of a run fell from 17–63 iterations to
/// 11–43 (QPs of 35 or more: 20 → 1, cold retries too), at 20 Hz from
/// 7–56 to 7–30, with the f RMSE equal to four digits. Thresholds 0.05 to
/// 0.35 measured alike; scaling every corrector (1.0) lengthened Ruby
/// Space's urban QPs (longest 32 → 40).
const SHORT_AFFINE_STEP: f64 = 0.1;

/// Diagonal shifts of the regularisation ladder, relative to the largest
/// diagonal entry of `H̃_uu` (and at least this absolutely).
const REGULARISATION: [f64; 5] = [0.0, 1e-12, 1e-10, 1e-8, 1e-6];

/// The Riccati interior-point solver of a [`StageQp`] of one structure.
#[derive(Clone, Debug)]
pub struct RiccatiSolver {
    settings: Settings,
    nx: usize,
    nu: usize,
    horizon: usize,
    index: Vec<StageIndex>,
    // Iterate.
    z: Vec<f64>,
    zeta: Vec<f64>,
    t: Vec<f64>,
    lambda: Vec<f64>,
    pi: Vec<f64>,
    // Residuals.
    rp: Vec<f64>,
    /// Dual residual of `z` without the dynamics multipliers, and of `ζ`.
    rd_z: Vec<f64>,
    rd_zeta: Vec<f64>,
    /// Dynamics residual `F z + b − x_{k+1}` per stage.
    rdyn: Vec<f64>,
    /// Quadratic rows' `vᵀz + v0` (flat per stage like the quads).
    quad_w: Vec<f64>,
    quad_first: Vec<usize>,
    // Newton system.
    gamma: Vec<f64>,
    /// `1/t` of the iterate, so that each slack is divided by once.
    inv_t: Vec<f64>,
    rc: Vec<f64>,
    /// `(λ rp − rc)/t`: the right-hand side's share of each inequality.
    rhs: Vec<f64>,
    hbar: Vec<f64>,
    /// Pivot `Σ Γ c²` of every slack.
    zeta_pivot: Vec<f64>,
    /// Gradient of the eliminated slacks.
    zeta_grad: Vec<f64>,
    chol: Vec<f64>,
    /// `M = L⁻¹ H̃_ux` per stage, by rows (`nu` rows of length `nx`).
    gain: Vec<f64>,
    cost_to_go: Vec<f64>,
    cost_grad: Vec<f64>,
    /// `P_{k+1} d_k` with the dynamics residual `d_k`, per stage `k < M`.
    cost_to_go_rdyn: Vec<f64>,
    lg: Vec<f64>,
    pf: Vec<f64>,
    gbar: Vec<f64>,
    // Step.
    dz: Vec<f64>,
    dzeta: Vec<f64>,
    dt: Vec<f64>,
    dlambda: Vec<f64>,
    pi_new: Vec<f64>,
    dt_aff: Vec<f64>,
    dlambda_aff: Vec<f64>,
    scratch: Vec<f64>,
    touched: Vec<usize>,
    mark: Vec<bool>,
    /// Scratch of the slack elimination: the members of one group and
    /// its quadratic rows' gradients.
    members: Vec<Member>,
    arena_index: Vec<usize>,
    arena_value: Vec<f64>,
    /// Every slack's coupling vector `Σ c (Γ_l − Γ_u) a` over its group:
    /// the sorted union of the members' patterns (fixed) at
    /// `coupling_span`, and the values, written by the factorisation for
    /// the Newton steps' gradients.
    coupling_index: Vec<usize>,
    coupling_span: Vec<Span>,
    coupling_value: Vec<f64>,
    iterations: u32,
    objective: f64,
    /// Multipliers of the last solution, and whether there is one.
    warm_lambda: Vec<f64>,
    warm_valid: bool,
    kept: KeptIterate,
    retried_cold: bool,
}

impl RiccatiSolver {
    /// Sets the solver up for the structure of `qp`; all its memory is
    /// allocated here.
    pub fn new(qp: &StageQp, settings: Settings) -> Self {
        let (nx, nu, nz, horizon) = (qp.nx, qp.nu, qp.nz(), qp.horizon());
        let mut index = Vec::with_capacity(horizon + 1);
        let (mut first, mut zeta, mut quads) = (0, 0, 0);
        let mut quad_first = Vec::new();
        for s in &qp.stages {
            let kinds: Vec<Kind> = (0..s.rows.len())
                .flat_map(|r| [Kind::Upper(r), Kind::Lower(r)])
                .chain((0..s.quads.len()).map(Kind::Quad))
                .chain((0..s.penalties.len()).map(|_| Kind::Slack))
                .collect();
            let nslack = s.penalties.len();
            let csr = |of: &dyn Fn(usize) -> Option<usize>, count: usize| {
                let mut ptr = vec![0; nslack + 1];
                for i in 0..count {
                    if let Some(j) = of(i) {
                        ptr[j + 1] += 1;
                    }
                }
                for j in 0..nslack {
                    ptr[j + 1] += ptr[j];
                }
                let mut fill = ptr.clone();
                let mut list = vec![0; ptr[nslack]];
                for i in 0..count {
                    if let Some(j) = of(i) {
                        list[fill[j]] = i;
                        fill[j] += 1;
                    }
                }
                (ptr, list)
            };
            let (slack_rows_ptr, slack_rows) =
                csr(&|r| s.rows[r].slack.map(|(j, _)| j), s.rows.len());
            let (slack_quads_ptr, slack_quads) =
                csr(&|q| s.quads[q].slack.map(|(j, _)| j), s.quads.len());
            quad_first.push(quads);
            quads += s.quads.len();
            let count = kinds.len();
            index.push(StageIndex {
                first,
                kinds,
                rows: s.rows.len(),
                quads: s.quads.len(),
                zeta,
                slack_rows_ptr,
                slack_rows,
                slack_quads_ptr,
                slack_quads,
            });
            first += count;
            zeta += nslack;
        }
        let m = first;
        let stages = horizon + 1;
        // Each slack's coupling pattern: the sorted union of its rows'
        // patterns and its quadratic rows' `v` and `d`.
        let (mut coupling_index, mut coupling_span) = (Vec::new(), Vec::with_capacity(zeta));
        for s in &qp.stages {
            for j in 0..s.penalties.len() {
                let of = |slack: Option<(usize, f64)>| slack.is_some_and(|(k, _)| k == j);
                let mut cols = Vec::new();
                for row in s.rows.iter().filter(|r| of(r.slack)) {
                    cols.extend_from_slice(&s.index[row.a.range()]);
                }
                for q in s.quads.iter().filter(|q| of(q.slack)) {
                    cols.extend_from_slice(&s.index[q.v.range()]);
                    cols.extend_from_slice(&s.index[q.d.range()]);
                }
                cols.sort_unstable();
                cols.dedup();
                let start = coupling_index.len();
                coupling_index.extend_from_slice(&cols);
                coupling_span.push(Span {
                    start,
                    len: cols.len(),
                });
            }
        }
        // Largest slack group: members and its quadratic rows' gradients'
        // entries (at most `nz` each).
        let (mut max_members, mut max_arena) = (0, 0);
        for s in &qp.stages {
            for j in 0..s.penalties.len() {
                let rows = s
                    .rows
                    .iter()
                    .filter(|r| r.slack.is_some_and(|(k, _)| k == j));
                let quads = s
                    .quads
                    .iter()
                    .filter(|q| q.slack.is_some_and(|(k, _)| k == j));
                let members = rows.count() + quads.clone().count();
                let arena = quads.count() * nz;
                max_members = max_members.max(members);
                max_arena = max_arena.max(arena);
            }
        }
        RiccatiSolver {
            settings,
            nx,
            nu,
            horizon,
            index,
            z: vec![0.0; stages * nz],
            zeta: vec![0.0; zeta],
            t: vec![1.0; m],
            lambda: vec![1.0; m],
            pi: vec![0.0; stages * nx],
            rp: vec![0.0; m],
            rd_z: vec![0.0; stages * nz],
            rd_zeta: vec![0.0; zeta],
            rdyn: vec![0.0; stages * nx],
            quad_w: vec![0.0; quads],
            quad_first,
            gamma: vec![0.0; m],
            inv_t: vec![0.0; m],
            rc: vec![0.0; m],
            rhs: vec![0.0; m],
            hbar: vec![0.0; stages * nz * nz],
            zeta_pivot: vec![0.0; zeta],
            zeta_grad: vec![0.0; zeta],
            chol: vec![0.0; stages * nu * nu],
            gain: vec![0.0; stages * nu * nx],
            cost_to_go: vec![0.0; stages * nx * nx],
            cost_grad: vec![0.0; stages * nx],
            cost_to_go_rdyn: vec![0.0; horizon * nx],
            lg: vec![0.0; stages * nu],
            pf: vec![0.0; nx * nz],
            gbar: vec![0.0; stages * nz],
            dz: vec![0.0; stages * nz],
            dzeta: vec![0.0; zeta],
            dt: vec![0.0; m],
            dlambda: vec![0.0; m],
            pi_new: vec![0.0; stages * nx],
            dt_aff: vec![0.0; m],
            dlambda_aff: vec![0.0; m],
            scratch: vec![0.0; nz],
            touched: Vec::with_capacity(nz),
            mark: vec![false; nz],
            members: Vec::with_capacity(max_members),
            arena_index: Vec::with_capacity(max_arena),
            arena_value: Vec::with_capacity(max_arena),
            coupling_value: vec![0.0; coupling_index.len()],
            coupling_index,
            coupling_span,
            iterations: 0,
            objective: 0.0,
            warm_lambda: vec![0.0; m],
            warm_valid: false,
            kept: KeptIterate::new([stages * nz, zeta, m, m, stages * nx]),
            retried_cold: false,
        }
    }

    /// The inputs `u_k` of the start (and, after a solve, of the
    /// solution), `nu` per stage `k < M`, in one slice of stride `nz`:
    /// write them before [`RiccatiSolver::solve`] to warm-start.
    pub fn input(&self, k: usize) -> &[f64] {
        let nz = self.nx + self.nu;
        &self.z[k * nz..k * nz + self.nu]
    }

    /// The start's inputs of stage `k`, to be written before a solve.
    pub fn input_mut(&mut self, k: usize) -> &mut [f64] {
        let nz = self.nx + self.nu;
        &mut self.z[k * nz..k * nz + self.nu]
    }

    /// `z_k` of the last solution (stage 0's state part is `x_0`).
    pub fn z(&self, k: usize) -> &[f64] {
        let nz = self.nx + self.nu;
        &self.z[k * nz..(k + 1) * nz]
    }

    /// The slacks of stage `k` at the last solution.
    pub fn slacks(&self, k: usize) -> &[f64] {
        let first = self.index[k].zeta;
        let end = self.index.get(k + 1).map_or(self.zeta.len(), |s| s.zeta);
        &self.zeta[first..end]
    }

    /// Multipliers of a row of stage `k` (upper side, lower side).
    pub fn row_multipliers(&self, k: usize, row: usize) -> (f64, f64) {
        let s = &self.index[k];
        let [up, lo] = s.row_sides(row);
        (self.lambda[s.first + up], self.lambda[s.first + lo])
    }

    /// Multiplier of quadratic row `q` of stage `k`.
    pub fn quad_multiplier(&self, k: usize, q: usize) -> f64 {
        let s = &self.index[k];
        self.lambda[s.first + s.quad_pos(q)]
    }

    /// Multiplier of `ζ_j ≥ 0` of stage `k`.
    pub fn slack_multiplier(&self, k: usize, j: usize) -> f64 {
        let s = &self.index[k];
        self.lambda[s.first + s.slack_pos(j)]
    }

    /// Multiplier of the dynamics that define `x_k`, `k ∈ 1..=M` (the
    /// Lagrangian holds `πᵀ(F z_{k−1} + b − x_k)`).
    pub fn dynamics_multiplier(&self, k: usize) -> &[f64] {
        &self.pi[k * self.nx..(k + 1) * self.nx]
    }

    /// Iterations of the last solve.
    pub fn iterations(&self) -> u32 {
        self.iterations
    }

    /// Whether the last solve's warm start failed and it was solved again
    /// from the cold start.
    pub fn retried_cold(&self) -> bool {
        self.retried_cold
    }

    /// Objective of the last iterate.
    pub fn objective(&self) -> f64 {
        self.objective
    }

    /// Solves `qp` (of the structure given to [`RiccatiSolver::new`])
    /// from the inputs in [`RiccatiSolver::input_mut`] (rolled out
    /// through the dynamics), stopping at `deadline`. The multipliers
    /// start from the last solution's when [`Settings::warm_start`] is on
    /// and the last solve succeeded, else afresh; a warm start that
    /// fails is retried cold (its iterations counted).
    pub fn solve(&mut self, qp: &StageQp, deadline: Option<Instant>) -> Outcome {
        let warm = self.settings.warm_start && self.warm_valid;
        let mut outcome = self.iterate(qp, deadline, warm);
        self.retried_cold = warm && matches!(outcome, Outcome::Failed(_));
        if self.retried_cold {
            // The warm start can mislead: the cold start is the reference.
            let spent = self.iterations;
            outcome = self.iterate(qp, deadline, false);
            self.iterations += spent;
        }
        self.warm_valid = matches!(outcome, Outcome::Solved | Outcome::Reduced);
        if self.warm_valid {
            self.warm_lambda.copy_from_slice(&self.lambda);
        }
        outcome
    }

    /// The interior-point iterations from a cold or a warm start.
    fn iterate(&mut self, qp: &StageQp, deadline: Option<Instant>, warm: bool) -> Outcome {
        self.iterations = 0;
        self.kept.clear();
        self.start(qp, warm);
        // Consecutive steps too short to make progress.
        let mut stall = 0;
        let mut progress = Progress::default();
        loop {
            let (res_p, res_d, gap, mu) = self.residuals(qp);
            let obj_scale = self.objective.abs().max(1.0);
            let merit = res_p.max(res_d).max(gap / obj_scale);
            let no_progress = progress.stalled_after(merit);
            let tol = self.settings.tolerance;
            let finite = res_p.is_finite() && res_d.is_finite() && gap.is_finite();
            if !finite {
                return self.kept_or(QpFailure::Numerical);
            }
            if res_p <= tol && res_d <= tol && gap <= tol * obj_scale {
                return Outcome::Solved;
            }
            // Complementarity far below the tolerance while the dual
            // residual sits at its rounding floor: more iterations only
            // drive `Γ` to overflow.
            if res_p <= tol
                && gap <= 1e-3 * tol * obj_scale
                && res_d <= self.settings.reduced_tolerance
            {
                return Outcome::Reduced;
            }
            let rt = self.settings.reduced_tolerance;
            if res_p <= rt && res_d <= rt && gap <= rt * obj_scale && self.iterations > 0 {
                self.kept.offer(
                    merit,
                    self.objective,
                    [&self.z, &self.zeta, &self.t, &self.lambda, &self.pi],
                );
            }
            if self.iterations >= self.settings.max_iterations
                || stall >= STALL_STEPS
                || no_progress
                || (progress.settled() && self.kept.valid)
            {
                return self.kept_or(if self.iterations >= self.settings.max_iterations {
                    QpFailure::MaxIterations
                } else {
                    QpFailure::Numerical
                });
            }
            if deadline.is_some_and(|d| Instant::now() >= d) {
                return Outcome::Deadline;
            }
            if !self.factorise(qp) {
                return self.kept_or(QpFailure::Numerical);
            }
            // Predictor.
            for i in 0..self.t.len() {
                self.rc[i] = self.lambda[i] * self.t[i];
            }
            self.newton(qp, false);
            let alpha_aff = self.step_length();
            let m = self.t.len().max(1) as f64;
            let mu_aff: f64 = (0..self.t.len())
                .map(|i| {
                    (self.t[i] + alpha_aff * self.dt[i])
                        * (self.lambda[i] + alpha_aff * self.dlambda[i])
                })
                .sum::<f64>()
                / m;
            let sigma = if mu > 0.0 {
                (mu_aff / mu).clamp(0.0, 1.0).powi(3)
            } else {
                0.0
            };
            // Corrector.
            std::mem::swap(&mut self.dt, &mut self.dt_aff);
            std::mem::swap(&mut self.dlambda, &mut self.dlambda_aff);
            // Mehrotra's second-order term, of the affine step that can be
            // taken where that step is short.
            let second_order = if alpha_aff < SHORT_AFFINE_STEP {
                alpha_aff * alpha_aff
            } else {
                1.0
            };
            for i in 0..self.t.len() {
                self.rc[i] = self.lambda[i] * self.t[i]
                    + second_order * self.dt_aff[i] * self.dlambda_aff[i]
                    - sigma * mu;
            }
            self.newton(qp, true);
            let alpha = self.step_length();
            stall = if alpha < MIN_STEP { stall + 1 } else { 0 };
            self.take_step(alpha);
            self.iterations += 1;
        }
    }

    /// The best iterate that met the reduced tolerance, as a reduced
    /// solution, if there is one; else the failure.
    fn kept_or(&mut self, failure: QpFailure) -> Outcome {
        if !self.kept.valid {
            return Outcome::Failed(failure);
        }
        self.objective = self.kept.objective;
        self.kept.restore([
            &mut self.z,
            &mut self.zeta,
            &mut self.t,
            &mut self.lambda,
            &mut self.pi,
        ]);
        Outcome::Reduced
    }

    /// The starting point: the start's inputs rolled out (in the MPC the
    /// shifted plan, near-feasible), each slack at the smallest value that
    /// admits its rows plus one, `t = −g` and `λ = g` shifted into the
    /// interior (by `1 − min` where a component is not above `1e-8`), and
    /// the multipliers of `ζ ≥ 0` from the slacks' stationarity. (A
    /// Clarabel-style start, one Newton step on `f + ½ Σ g²` first, was
    /// measured: 22.7 iterations per QP on Sapphire Space's urban drive at
    /// 100 Hz against 14.6 from the plan, as the step leaves the plan's
    /// near-feasible point.)
    ///
    /// Warm (`warm`, after a solved QP of the same structure): the slacks
    /// at the smallest admissible value plus `WARM_COMPLEMENTARITY/λ_ζ`
    /// (at most [`WARM_SLACK_MARGIN`]), the last solution's multipliers
    /// (at least [`WARM_MULTIPLIER_FLOOR`]) and `t = max(−g,
    /// WARM_COMPLEMENTARITY/λ)`. (A uniform slack margin of 1e-2 started
    /// every used slack's pair at about 1e-2 times its penalty and took
    /// 4–28 % more iterations on every preset and drive at 100 Hz.)
    fn start(&mut self, qp: &StageQp, warm: bool) {
        let (nu, nz) = (self.nu, self.nx + self.nu);
        self.z[nu..nz].copy_from_slice(&qp.x0);
        for k in 0..self.horizon {
            let s = &qp.stages[k];
            let (head, tail) = self.z.split_at_mut((k + 1) * nz);
            let next = &mut tail[nu..nz];
            next.copy_from_slice(&s.offset);
            for (&(r, c), &v) in s.dyn_index.iter().zip(&s.dyn_value) {
                next[r] += v * head[k * nz + c];
            }
        }
        let last = self.horizon * nz;
        self.z[last..last + nu].fill(0.0);
        self.zeta.fill(0.0);
        self.pi.fill(0.0);
        self.evaluate_inequalities(qp);
        for (k, s) in qp.stages.iter().enumerate() {
            let si = &self.index[k];
            for (i, kind) in si.kinds.iter().enumerate() {
                let slack = slack_of(s, *kind);
                if let Some((j, c)) = slack.filter(|&(_, c)| c > 0.0) {
                    let need = self.rp[si.first + i] / c;
                    let slot = &mut self.zeta[si.zeta + j];
                    *slot = slot.max(need);
                }
            }
        }
        if warm {
            // Each slack above its smallest admissible value by what puts
            // its `ζ ≥ 0` at the complementarity of the other pairs with
            // the last solution's multiplier (the penalty, about, when the
            // slack was in use), at most `WARM_SLACK_MARGIN`: a uniform
            // margin would start every slack's pair at `margin × penalty`.
            for (k, s) in qp.stages.iter().enumerate() {
                let si = &self.index[k];
                for j in 0..s.penalties.len() {
                    let l = self.warm_lambda[si.first + si.slack_pos(j)].max(WARM_MULTIPLIER_FLOOR);
                    self.zeta[si.zeta + j] += (WARM_COMPLEMENTARITY / l).min(WARM_SLACK_MARGIN);
                }
            }
        } else {
            for z in &mut self.zeta {
                *z += 1.0;
            }
        }
        self.evaluate_inequalities(qp);
        if warm {
            // The last solution's multipliers, each at least
            // `WARM_MULTIPLIER_FLOOR`, and every slack `t` at least
            // `WARM_COMPLEMENTARITY / λ` so that no pair starts far below
            // the central path.
            for i in 0..self.t.len() {
                self.lambda[i] = self.warm_lambda[i].max(WARM_MULTIPLIER_FLOOR);
                self.t[i] = (-self.rp[i]).max(WARM_COMPLEMENTARITY / self.lambda[i]);
            }
            return;
        }
        for i in 0..self.t.len() {
            self.t[i] = -self.rp[i];
            self.lambda[i] = self.rp[i];
        }
        shift_interior(&mut self.t);
        shift_interior(&mut self.lambda);
        // `ζ ≥ 0`'s multipliers from the slacks' stationarity
        // `p − Σ λ c − λ_0 = 0` (at least the rows' shifted level).
        let floor = self.lambda.iter().fold(f64::INFINITY, |m, &l| m.min(l));
        for (k, s) in qp.stages.iter().enumerate() {
            let si = &self.index[k];
            for (j, &p) in s.penalties.iter().enumerate() {
                let mut rest = p;
                for (i, kind) in si.kinds.iter().enumerate() {
                    let slack = slack_of(s, *kind);
                    if let Some((jj, c)) = slack {
                        if jj == j {
                            rest -= self.lambda[si.first + i] * c;
                        }
                    }
                }
                self.lambda[si.first + si.slack_pos(j)] = rest.max(floor);
            }
        }
    }

    /// `rp ← g(z, ζ)` (without `t`), and the quadratic rows' `w`.
    fn evaluate_inequalities(&mut self, qp: &StageQp) {
        let nz = self.nx + self.nu;
        for (k, s) in qp.stages.iter().enumerate() {
            let zk = &self.z[k * nz..(k + 1) * nz];
            let si = &self.index[k];
            let zeta = &self.zeta[si.zeta..si.zeta + s.penalties.len()];
            let rp = &mut self.rp[si.first..si.first + si.kinds.len()];
            for (row, pair) in s.rows.iter().zip(rp.chunks_exact_mut(2)) {
                let az = dot(&s.index[row.a.range()], &s.value[row.a.range()], zk);
                let relax = row.slack.map_or(0.0, |(j, c)| c * zeta[j]);
                pair[0] = az - relax - row.hi;
                pair[1] = row.lo - az - relax;
            }
            for (qi, q) in s.quads.iter().enumerate() {
                let w = dot(&s.index[q.v.range()], &s.value[q.v.range()], zk) + q.v0;
                self.quad_w[self.quad_first[k] + qi] = w;
                let dz = dot(&s.index[q.d.range()], &s.value[q.d.range()], zk);
                let relax = q.slack.map_or(0.0, |(j, c)| c * zeta[j]);
                self.rp[si.first + si.quad_pos(qi)] = w * w - q.e - dz - relax;
            }
            for (j, &zj) in zeta.iter().enumerate() {
                self.rp[si.first + si.slack_pos(j)] = -zj;
            }
        }
    }

    /// Residuals at the iterate: `(max |rp|, max |rd| relative, Σλt,
    /// μ)`; fills `rp`, `rd_z` (without `π`), `rd_zeta`, `rdyn` and the
    /// objective.
    fn residuals(&mut self, qp: &StageQp) -> (f64, f64, f64, f64) {
        let (nx, nu, nz) = (self.nx, self.nu, self.nx + self.nu);
        self.evaluate_inequalities(qp);
        let mut res_p: f64 = 0.0;
        for (r, t) in self.rp.iter_mut().zip(&self.t) {
            *r += t;
            res_p = res_p.max(r.abs());
        }
        let mut scale: f64 = 1.0;
        let mut objective = 0.0;
        for (k, s) in qp.stages.iter().enumerate() {
            let zk = &self.z[k * nz..(k + 1) * nz];
            let rd = &mut self.rd_z[k * nz..(k + 1) * nz];
            for (i, col) in s.hessian.chunks_exact(nz).enumerate() {
                // `H` is symmetric: row `i` is column `i`.
                let hz = dense::dot(col, zk);
                rd[i] = hz + s.gradient[i];
                objective += (0.5 * hz + s.gradient[i]) * zk[i];
                scale = scale.max(hz.abs()).max(s.gradient[i].abs());
            }
            let si = &self.index[k];
            let zeta = &mut self.rd_zeta[si.zeta..si.zeta + s.penalties.len()];
            for (j, &p) in s.penalties.iter().enumerate() {
                zeta[j] = p;
                objective += p * self.zeta[si.zeta + j];
            }
            let w = &self.quad_w[self.quad_first[k]..];
            let lambda = &self.lambda[si.first..si.first + si.kinds.len()];
            add_gradients(s, si, w, lambda, rd, zeta);
        }
        self.objective = objective;
        // Dynamics residuals and the full dual residual with `π`
        // (`Fᵀπ_{k+1}` on `z_k`, `−π_k` on `x_k`; `x_0` and `u_M` are no
        // variables).
        let mut res_d: f64 = 0.0;
        for k in 0..=self.horizon {
            let full = &mut self.dz[k * nz..(k + 1) * nz];
            full.copy_from_slice(&self.rd_z[k * nz..(k + 1) * nz]);
            if k > 0 {
                for (f, p) in full[nu..].iter_mut().zip(&self.pi[k * nx..(k + 1) * nx]) {
                    *f -= p;
                }
            }
            if k < self.horizon {
                let s = &qp.stages[k];
                let r = &mut self.rdyn[k * nx..(k + 1) * nx];
                for i in 0..nx {
                    r[i] = s.offset[i] - self.z[(k + 1) * nz + nu + i];
                }
                for (&(row, c), &v) in s.dyn_index.iter().zip(&s.dyn_value) {
                    r[row] += v * self.z[k * nz + c];
                    full[c] += v * self.pi[(k + 1) * nx + row];
                }
                for &ri in r.iter() {
                    res_p = res_p.max(ri.abs());
                }
            }
            let vars = match k {
                0 => &full[..nu],
                k if k == self.horizon => &full[nu..],
                _ => &full[..],
            };
            res_d = vars.iter().fold(res_d, |m, r| m.max(r.abs()));
        }
        let mut zeta_res: f64 = 0.0;
        for (k, s) in qp.stages.iter().enumerate() {
            let si = &self.index[k];
            for (j, &p) in s.penalties.iter().enumerate() {
                zeta_res = zeta_res.max(self.rd_zeta[si.zeta + j].abs() / p.max(1.0));
            }
        }
        let gap = dense::dot(&self.lambda, &self.t);
        let mu = gap / self.t.len().max(1) as f64;
        (res_p, (res_d / scale).max(zeta_res), gap, mu)
    }

    /// Builds `H̄` per stage (rows folded in with `Γ = λ/t`, quadratic
    /// rows' `λ∇²g`, slacks eliminated) and factorises the recursion.
    /// `false` if no regularisation makes a stage factorisable.
    fn factorise(&mut self, qp: &StageQp) -> bool {
        let (nx, nu, nz) = (self.nx, self.nu, self.nx + self.nu);
        for i in 0..self.t.len() {
            self.inv_t[i] = 1.0 / self.t[i];
            self.gamma[i] = self.lambda[i] * self.inv_t[i];
        }
        for (k, s) in qp.stages.iter().enumerate() {
            // `H̄` on its upper triangle (rows `≤` column), all that the
            // recursion reads (`H` is copied whole: one copy, not one per
            // column).
            let h = &mut self.hbar[k * nz * nz..(k + 1) * nz * nz];
            h.copy_from_slice(&s.hessian);
            let si = &self.index[k];
            for (r, row) in s.rows.iter().enumerate() {
                let g = side_sum(&self.gamma, si, r);
                if g != 0.0 && row.slack.is_none() {
                    let (idx, val) = (&s.index[row.a.range()], &s.value[row.a.range()]);
                    add_square_upper(h, nz, idx.len(), |p| (idx[p], val[p]), g);
                }
            }
            for (qi, q) in s.quads.iter().enumerate() {
                let p = si.first + si.quad_pos(qi);
                let (l, g) = (self.lambda[p], self.gamma[p]);
                let w = self.quad_w[self.quad_first[k] + qi];
                let (vi, vv) = (&s.index[q.v.range()], &s.value[q.v.range()]);
                add_square_upper(h, nz, vi.len(), |p| (vi[p], vv[p]), 2.0 * l);
                if q.slack.is_none() {
                    quad_gradient(
                        s,
                        q,
                        w,
                        &mut self.scratch,
                        &mut self.touched,
                        &mut self.mark,
                    );
                    self.touched.sort_unstable();
                    let (touched, v) = (&self.touched, &self.scratch);
                    add_square_upper(h, nz, touched.len(), |p| (touched[p], v[touched[p]]), g);
                    clear(&mut self.scratch, &mut self.touched, &mut self.mark);
                }
            }
            // Eliminate each slack (groups of up to `PAIRWISE_MEMBERS`
            // rows; larger ones by one rank-1 update): with the group's inequalities `i`
            // (gradient `a_i`, `Γ_i`, `∇_ζ g_i = −c_i`) and `ζ ≥ 0`'s `Γ_0`,
            // the pivot is `p = Γ_0 + Σ c_i² Γ_i` and the Schur complement
            // `Σ Γ_i a_i a_iᵀ − w wᵀ/p` with `w = −Σ c_i Γ_i a_i`. Its
            // diagonal terms are written without the cancellation of the
            // two large terms when a row is active: per row (both sides,
            // `a` and `−a`), `[(Γ_u + Γ_l) R + 4c² Γ_u Γ_l]/p` with `R` the
            // pivot without the row; the cross terms are
            // `−c_i c_j Γ_i Γ_j/p` per pair of different members.
            for j in 0..s.penalties.len() {
                self.members.clear();
                self.arena_index.clear();
                self.arena_value.clear();
                let g0 = self.gamma[si.first + si.slack_pos(j)];
                for &r in &si.slack_rows[si.slack_rows_ptr[j]..si.slack_rows_ptr[j + 1]] {
                    let row = &s.rows[r];
                    let c = row.slack.expect("listed under its slack").1;
                    let [up, lo] = si.row_sides(r);
                    let (gu, gl) = (side(&self.gamma, si, up), side(&self.gamma, si, lo));
                    self.members.push(Member {
                        pattern: Pattern::Row(row.a),
                        weight: (gu + gl) * c * c,
                        gamma: (gu, gl),
                        c,
                        coupling: c * (gl - gu),
                    });
                }
                for &qi in &si.slack_quads[si.slack_quads_ptr[j]..si.slack_quads_ptr[j + 1]] {
                    let q = &s.quads[qi];
                    let c = q.slack.expect("listed under its slack").1;
                    let g = self.gamma[si.first + si.quad_pos(qi)];
                    let w = self.quad_w[self.quad_first[k] + qi];
                    quad_gradient(
                        s,
                        q,
                        w,
                        &mut self.scratch,
                        &mut self.touched,
                        &mut self.mark,
                    );
                    let start = self.arena_index.len();
                    self.touched.sort_unstable();
                    for &i in &self.touched {
                        self.arena_index.push(i);
                        self.arena_value.push(self.scratch[i]);
                    }
                    clear(&mut self.scratch, &mut self.touched, &mut self.mark);
                    self.members.push(Member {
                        pattern: Pattern::Arena(Span {
                            start,
                            len: self.arena_index.len() - start,
                        }),
                        weight: g * c * c,
                        gamma: (g, 0.0),
                        c,
                        coupling: -g * c,
                    });
                }
                let pivot = g0 + self.members.iter().map(|m| m.weight).sum::<f64>();
                self.zeta_pivot[si.zeta + j] = pivot;
                // The coupling vector `−w = Σ c_i (Γ_l − Γ_u) a_i`, kept for
                // the Newton steps' gradients.
                let arena = (&self.arena_index[..], &self.arena_value[..]);
                for m in &self.members {
                    let (idx, val) = m.pattern.entries(s, arena);
                    for (&i, &v) in idx.iter().zip(val) {
                        self.scratch[i] += m.coupling * v;
                    }
                }
                let span = self.coupling_span[si.zeta + j].range();
                let ci = &self.coupling_index[span.clone()];
                let cv = &mut self.coupling_value[span];
                for (v, &i) in cv.iter_mut().zip(ci) {
                    *v = self.scratch[i];
                    self.scratch[i] = 0.0;
                }
                let cv = &*cv;
                if self.members.len() > PAIRWISE_MEMBERS {
                    // Large groups (the legs' 18 rows): `Σ Γ a aᵀ − w wᵀ/p`
                    // as one rank-1 update over the group's columns.
                    for m in &self.members {
                        let (gu, gl) = m.gamma;
                        let (idx, val) = m.pattern.entries(s, arena);
                        add_square_upper(h, nz, idx.len(), |p| (idx[p], val[p]), gu + gl);
                    }
                    add_square_upper(h, nz, ci.len(), |p| (ci[p], cv[p]), -1.0 / pivot);
                    continue;
                }
                for (a, ma) in self.members.iter().enumerate() {
                    let rest = g0
                        + self
                            .members
                            .iter()
                            .enumerate()
                            .filter(|&(b, _)| b != a)
                            .map(|(_, m)| m.weight)
                            .sum::<f64>();
                    let (gu, gl) = ma.gamma;
                    let own = ((gu + gl) * rest + 4.0 * ma.c * ma.c * gu * gl) / pivot;
                    let va = ma.pattern.entries(s, arena);
                    add_square_upper(h, nz, va.0.len(), |p| (va.0[p], va.1[p]), own);
                    for mb in &self.members[a + 1..] {
                        let vb = mb.pattern.entries(s, arena);
                        let cross = -ma.coupling * mb.coupling / pivot;
                        add_symmetric_upper(h, nz, va, vb, cross);
                    }
                }
            }
        }
        // Backward recursion.
        for k in (0..=self.horizon).rev() {
            let h = &mut self.hbar[k * nz * nz..(k + 1) * nz * nz];
            if k == self.horizon {
                let p = &mut self.cost_to_go[k * nx * nx..(k + 1) * nx * nx];
                for j in 0..nx {
                    for i in 0..=j {
                        p[j * nx + i] = h[(nu + j) * nz + nu + i];
                        p[i * nx + j] = p[j * nx + i];
                    }
                }
                continue;
            }
            let s = &qp.stages[k];
            let p_next = &self.cost_to_go[(k + 1) * nx * nx..(k + 2) * nx * nx];
            // `P_{k+1} d_k`, the same in both Newton steps. (The dynamics
            // hold exactly from the start on, but for rounding.)
            let pd = &mut self.cost_to_go_rdyn[k * nx..(k + 1) * nx];
            pd.fill(0.0);
            for (j, &dj) in self.rdyn[k * nx..(k + 1) * nx].iter().enumerate() {
                if dj != 0.0 {
                    dense::axpy(dj, &p_next[j * nx..(j + 1) * nx], pd);
                }
            }
            self.pf.fill(0.0);
            for (&(r, c), &v) in s.dyn_index.iter().zip(&s.dyn_value) {
                let (src, dst) = (
                    &p_next[r * nx..(r + 1) * nx],
                    &mut self.pf[c * nx..(c + 1) * nx],
                );
                for (d, &p) in dst.iter_mut().zip(src) {
                    *d += v * p;
                }
            }
            // `H̃ = H̄ + Fᵀ (P F)`: row `c` of `H̃` gains `v` times row `r` of
            // `PF`; `FᵀPF` is symmetric, so it goes into column `c`, and
            // only into its upper part (rows `≤ c`), which is all that the
            // recursion reads of `H̃`.
            for (&(r, c), &v) in s.dyn_index.iter().zip(&s.dyn_value) {
                let col = &mut h[c * nz..c * nz + c + 1];
                for (hc, pf) in col.iter_mut().zip(self.pf.chunks_exact(nx)) {
                    *hc += v * pf[r];
                }
            }
            let l = &mut self.chol[k * nu * nu..(k + 1) * nu * nu];
            let diag = (0..nu).fold(0.0_f64, |m, i| m.max(h[i * nz + i].abs()));
            let mut factored = false;
            for shift in REGULARISATION {
                // The lower triangle of `H̃_uu` from its upper one.
                for j in 0..nu {
                    for i in j..nu {
                        l[j * nu + i] = h[i * nz + j];
                    }
                }
                if dense::cholesky(l, nu, nu, shift * diag.max(1.0)) {
                    factored = true;
                    break;
                }
            }
            if !factored {
                return false;
            }
            if k == 0 {
                continue;
            }
            // `M = L⁻¹ H̃_ux` by rows (`nu` rows of length `nx`), then
            // `P = H̃_xx − MᵀM` by columns: every inner loop runs along a
            // contiguous row of `M` or column of `P` (faer's kernels were
            // measured against these: `benches/kernels.rs`).
            let gain = &mut self.gain[k * nu * nx..(k + 1) * nu * nx];
            for (a, row) in gain.chunks_exact_mut(nx).enumerate() {
                for (j, r) in row.iter_mut().enumerate() {
                    *r = h[(nu + j) * nz + a];
                }
            }
            dense::solve_lower_rows(l, nu, gain, nx);
            let p = &mut self.cost_to_go[k * nx * nx..(k + 1) * nx * nx];
            dense::subtract_gram_upper(gain, nx, &h[nu * nz + nu..], nz, p);
        }
        true
    }

    /// The Newton step for the complementarity targets `rc` with the
    /// current factorisation: fills `dz`, `dzeta`, `dt`, `dlambda`, and
    /// with `multipliers` (the step that is taken, not the predictor's)
    /// `pi_new`.
    fn newton(&mut self, qp: &StageQp, multipliers: bool) {
        let (nx, nu, nz) = (self.nx, self.nu, self.nx + self.nu);
        for i in 0..self.t.len() {
            self.rhs[i] = (self.lambda[i] * self.rp[i] - self.rc[i]) * self.inv_t[i];
        }
        // Gradient of every stage, slacks eliminated.
        for (k, s) in qp.stages.iter().enumerate() {
            let si = &self.index[k];
            let quad_w = &self.quad_w[self.quad_first[k]..];
            let g = &mut self.gbar[k * nz..(k + 1) * nz];
            g.copy_from_slice(&self.rd_z[k * nz..(k + 1) * nz]);
            let zg = &mut self.zeta_grad[si.zeta..si.zeta + s.penalties.len()];
            zg.copy_from_slice(&self.rd_zeta[si.zeta..si.zeta + s.penalties.len()]);
            let rhs = &self.rhs[si.first..si.first + si.kinds.len()];
            add_gradients(s, si, quad_w, rhs, g, zg);
            for j in 0..s.penalties.len() {
                let f = -zg[j] / self.zeta_pivot[si.zeta + j];
                let span = self.coupling_span[si.zeta + j].range();
                axpy_sparse(
                    &self.coupling_index[span.clone()],
                    &self.coupling_value[span],
                    f,
                    g,
                );
            }
        }
        // Backward vector pass.
        for k in (0..=self.horizon).rev() {
            if k == self.horizon {
                let p = &mut self.cost_grad[k * nx..(k + 1) * nx];
                p.copy_from_slice(&self.gbar[k * nz + nu..(k + 1) * nz]);
                continue;
            }
            let s = &qp.stages[k];
            // `s = P_{k+1} d_k + p_{k+1}`.
            let pd = &self.cost_to_go_rdyn[k * nx..(k + 1) * nx];
            for ((v, &p), &q) in self.scratch[..nx]
                .iter_mut()
                .zip(&self.cost_grad[(k + 1) * nx..(k + 2) * nx])
                .zip(pd)
            {
                *v = p + q;
            }
            let g = &mut self.gbar[k * nz..(k + 1) * nz];
            for (&(r, c), &v) in s.dyn_index.iter().zip(&s.dyn_value) {
                g[c] += v * self.scratch[r];
            }
            self.scratch[..nx].fill(0.0);
            let l = &self.chol[k * nu * nu..(k + 1) * nu * nu];
            let lg = &mut self.lg[k * nu..(k + 1) * nu];
            lg.copy_from_slice(&g[..nu]);
            dense::solve_lower(l, nu, nu, lg);
            if k > 0 {
                let gain = &self.gain[k * nu * nx..(k + 1) * nu * nx];
                let p = &mut self.cost_grad[k * nx..(k + 1) * nx];
                p.copy_from_slice(&g[nu..]);
                for (row, &a) in gain.chunks_exact(nx).zip(lg.iter()) {
                    dense::axpy(-a, row, p);
                }
            }
        }
        // Forward pass.
        self.dz.fill(0.0);
        for k in 0..=self.horizon {
            if k < self.horizon {
                let l = &self.chol[k * nu * nu..(k + 1) * nu * nu];
                let (head, tail) = self.dz.split_at_mut(k * nz + nu);
                let du = &mut head[k * nz..k * nz + nu];
                let dx = &tail[..nx];
                du.copy_from_slice(&self.lg[k * nu..(k + 1) * nu]);
                if k > 0 {
                    let gain = &self.gain[k * nu * nx..(k + 1) * nu * nx];
                    for (d, row) in du.iter_mut().zip(gain.chunks_exact(nx)) {
                        *d += dense::dot(row, dx);
                    }
                }
                dense::solve_lower_transposed(l, nu, nu, du);
                for v in du.iter_mut() {
                    *v = -*v;
                }
                let s = &qp.stages[k];
                let (head, tail) = self.dz.split_at_mut((k + 1) * nz);
                let next = &mut tail[nu..nz];
                next.copy_from_slice(&self.rdyn[k * nx..(k + 1) * nx]);
                for (&(r, c), &v) in s.dyn_index.iter().zip(&s.dyn_value) {
                    next[r] += v * head[k * nz + c];
                }
            }
            if multipliers && k > 0 {
                // `π = P Δx + p`, by columns of the symmetric `P`.
                let p = &self.cost_to_go[k * nx * nx..(k + 1) * nx * nx];
                let dx = &self.dz[k * nz + nu..(k + 1) * nz];
                let pi = &mut self.pi_new[k * nx..(k + 1) * nx];
                for (i, (out, col)) in pi.iter_mut().zip(p.chunks_exact(nx)).enumerate() {
                    *out = dense::dot(col, dx) + self.cost_grad[k * nx + i];
                }
            }
        }
        // `∇_z gᵀΔz` per inequality (a row's two sides from one product),
        // the slacks from them, then `∇gᵀ(Δz, Δζ)` into `Δt` for the pass
        // below.
        for (k, s) in qp.stages.iter().enumerate() {
            let si = &self.index[k];
            let dzk = &self.dz[k * nz..(k + 1) * nz];
            let grad = &mut self.dt[si.first..si.first + si.kinds.len()];
            for (r, (row, pair)) in s.rows.iter().zip(grad.chunks_exact_mut(2)).enumerate() {
                debug_assert_eq!(si.row_sides(r), [2 * r, 2 * r + 1]);
                let ad = dot(&s.index[row.a.range()], &s.value[row.a.range()], dzk);
                pair[0] = ad;
                pair[1] = -ad;
            }
            for (qi, q) in s.quads.iter().enumerate() {
                let w = self.quad_w[self.quad_first[k] + qi];
                grad[si.quad_pos(qi)] =
                    2.0 * w * dot(&s.index[q.v.range()], &s.value[q.v.range()], dzk)
                        - dot(&s.index[q.d.range()], &s.value[q.d.range()], dzk);
            }
            // `Δζ = −(∇ζ + wᵀΔz)/p`, `wᵀΔz` summed over the members'
            // products (not from the coupling vector: an active row's
            // `aᵀΔz` is small, its weight large).
            for j in 0..s.penalties.len() {
                let mut wdz = 0.0;
                for &r in &si.slack_rows[si.slack_rows_ptr[j]..si.slack_rows_ptr[j + 1]] {
                    let c = s.rows[r].slack.expect("listed under its slack").1;
                    let [up, lo] = si.row_sides(r);
                    wdz += c * (side(&self.gamma, si, lo) - side(&self.gamma, si, up)) * grad[up];
                }
                for &qi in &si.slack_quads[si.slack_quads_ptr[j]..si.slack_quads_ptr[j + 1]] {
                    let c = s.quads[qi].slack.expect("listed under its slack").1;
                    let pos = si.quad_pos(qi);
                    wdz -= side(&self.gamma, si, pos) * c * grad[pos];
                }
                self.dzeta[si.zeta + j] =
                    -(self.zeta_grad[si.zeta + j] + wdz) / self.zeta_pivot[si.zeta + j];
            }
            let dzeta = &self.dzeta[si.zeta..si.zeta + s.penalties.len()];
            for (row, pair) in s.rows.iter().zip(grad.chunks_exact_mut(2)) {
                if let Some((j, c)) = row.slack {
                    pair[0] -= c * dzeta[j];
                    pair[1] -= c * dzeta[j];
                }
            }
            for (qi, q) in s.quads.iter().enumerate() {
                if let Some((j, c)) = q.slack {
                    grad[si.quad_pos(qi)] -= c * dzeta[j];
                }
            }
            for (g, &d) in grad[si.slack_pos(0)..].iter_mut().zip(dzeta) {
                *g = -d;
            }
        }
        // `Δt = −rp − ∇gᵀ(Δz, Δζ)` and `Δλ = (−rc − λ Δt)/t`.
        for ((((dt, dl), &rp), &rc), (&l, &inv_t)) in self
            .dt
            .iter_mut()
            .zip(self.dlambda.iter_mut())
            .zip(&self.rp)
            .zip(&self.rc)
            .zip(self.lambda.iter().zip(&self.inv_t))
        {
            *dt = -rp - *dt;
            *dl = (-rc - l * *dt) * inv_t;
        }
    }

    /// The largest step in `(0, 1]` that keeps `t` and `λ` positive,
    /// times [`STEP_FRACTION`].
    fn step_length(&self) -> f64 {
        // A ratio is divided out only where it shortens the step.
        let mut alpha: f64 = 1.0;
        for i in 0..self.t.len() {
            if self.t[i] + alpha * self.dt[i] < 0.0 {
                alpha = -self.t[i] / self.dt[i];
            }
            if self.lambda[i] + alpha * self.dlambda[i] < 0.0 {
                alpha = -self.lambda[i] / self.dlambda[i];
            }
        }
        (STEP_FRACTION * alpha).min(1.0)
    }

    fn take_step(&mut self, alpha: f64) {
        for (z, d) in self.z.iter_mut().zip(&self.dz) {
            *z += alpha * d;
        }
        for (z, d) in self.zeta.iter_mut().zip(&self.dzeta) {
            *z += alpha * d;
        }
        for (t, d) in self.t.iter_mut().zip(&self.dt) {
            *t += alpha * d;
        }
        for (l, d) in self.lambda.iter_mut().zip(&self.dlambda) {
            *l += alpha * d;
        }
        for (p, n) in self.pi.iter_mut().zip(&self.pi_new) {
            *p += alpha * (n - *p);
        }
    }
}

/// One inequality (a row's two sides together) of a slack's group in the
/// elimination: where its gradient is, `c² Σ Γ`, `(Γ_u, Γ_l)` (a
/// quadratic row's `Γ` and 0), `c` and its coupling `c (Γ_l − Γ_u)`.
#[derive(Clone, Copy, Debug)]
struct Member {
    pattern: Pattern,
    weight: f64,
    gamma: (f64, f64),
    c: f64,
    coupling: f64,
}

/// Where a member's gradient is: a row's own pattern in its stage, or a
/// quadratic row's gradient (which depends on the iterate) in the arena.
#[derive(Clone, Copy, Debug)]
enum Pattern {
    Row(Span),
    Arena(Span),
}

impl Pattern {
    /// The gradient's indices and values.
    fn entries<'a>(
        self,
        s: &'a Stage,
        arena: (&'a [usize], &'a [f64]),
    ) -> (&'a [usize], &'a [f64]) {
        match self {
            Pattern::Row(span) => (&s.index[span.range()], &s.value[span.range()]),
            Pattern::Arena(span) => (&arena.0[span.range()], &arena.1[span.range()]),
        }
    }
}

/// `h ← h + s·a aᵀ` on the upper triangle of `h` (column-major,
/// `ld × ld`) for the sparse `a` with entries `entry(0..len)` (index,
/// value): each pair of entries once, into entry `(min, max)` (twice if
/// a pattern repeats an index). Strictly ascending indices (the usual
/// case: the rows' patterns, the sorted touched lists) take a loop
/// without the `(min, max)` of every pair.
fn add_square_upper(
    h: &mut [f64],
    ld: usize,
    len: usize,
    entry: impl Fn(usize) -> (usize, f64),
    s: f64,
) {
    if s == 0.0 {
        return;
    }
    if (1..len).all(|p| entry(p - 1).0 < entry(p).0) {
        for q in 0..len {
            let (j, aj) = entry(q);
            let column = &mut h[j * ld..j * ld + j + 1];
            let sa = s * aj;
            for p in 0..q {
                let (i, ai) = entry(p);
                column[i] += sa * ai;
            }
            column[j] += sa * aj;
        }
        return;
    }
    for p in 0..len {
        let (i, ai) = entry(p);
        let sa = s * ai;
        h[i * ld + i] += sa * ai;
        for q in p + 1..len {
            let (j, aj) = entry(q);
            let v = sa * aj;
            h[i.max(j) * ld + i.min(j)] += if i == j { 2.0 * v } else { v };
        }
    }
}

/// `h ← h + s·(a bᵀ + b aᵀ)` on the upper triangle of `h` for sparse `a`,
/// `b`: each product `a_i b_j` goes to entry `(min, max)` of `(i, j)`,
/// twice on the diagonal.
fn add_symmetric_upper(
    h: &mut [f64],
    ld: usize,
    (ai, av): (&[usize], &[f64]),
    (bi, bv): (&[usize], &[f64]),
    s: f64,
) {
    if s == 0.0 {
        return;
    }
    for (&j, &bj) in bi.iter().zip(bv) {
        let sb = s * bj;
        for (&i, &a) in ai.iter().zip(av) {
            let v = sb * a;
            match i.cmp(&j) {
                std::cmp::Ordering::Less => h[j * ld + i] += v,
                std::cmp::Ordering::Greater => h[i * ld + j] += v,
                std::cmp::Ordering::Equal => h[j * ld + j] += 2.0 * v,
            }
        }
    }
}

/// Shifts `v` by `1 − min v` unless every component is above `1e-8`.
fn shift_interior(v: &mut [f64]) {
    let min = v.iter().fold(f64::INFINITY, |m, &x| m.min(x));
    if min <= 1e-8 {
        for x in v.iter_mut() {
            *x += 1.0 - min;
        }
    }
}

/// `gz ← gz + Σ w_i ∇_z g_i` and `gzeta ← gzeta + Σ w_i ∇_ζ g_i` over a
/// stage's inequalities (`w` in their order; `quad_w` the stage's
/// quadratic rows' `vᵀz + v0`).
fn add_gradients(
    s: &Stage,
    si: &StageIndex,
    quad_w: &[f64],
    w: &[f64],
    gz: &mut [f64],
    gzeta: &mut [f64],
) {
    for (row, pair) in s.rows.iter().zip(w.chunks_exact(2)) {
        let (wu, wl) = (pair[0], pair[1]);
        let range = row.a.range();
        axpy_sparse(&s.index[range.clone()], &s.value[range], wu - wl, gz);
        if let Some((j, c)) = row.slack {
            gzeta[j] -= (wu + wl) * c;
        }
    }
    for (qi, q) in s.quads.iter().enumerate() {
        let wi = w[si.quad_pos(qi)];
        axpy_sparse(
            &s.index[q.v.range()],
            &s.value[q.v.range()],
            2.0 * quad_w[qi] * wi,
            gz,
        );
        axpy_sparse(&s.index[q.d.range()], &s.value[q.d.range()], -wi, gz);
        if let Some((j, c)) = q.slack {
            gzeta[j] -= wi * c;
        }
    }
    for (g, &wi) in gzeta.iter_mut().zip(&w[si.slack_pos(0)..]) {
        *g -= wi;
    }
}

/// The slack an inequality relaxes, with its coefficient.
fn slack_of(s: &Stage, kind: Kind) -> Option<(usize, f64)> {
    match kind {
        Kind::Upper(r) | Kind::Lower(r) => s.rows[r].slack,
        Kind::Quad(q) => s.quads[q].slack,
        Kind::Slack => None,
    }
}

/// `aᵀx` for sparse `a`.
fn dot(idx: &[usize], val: &[f64], x: &[f64]) -> f64 {
    idx.iter().zip(val).map(|(&i, &v)| v * x[i]).sum()
}

/// `y ← y + s·a` for sparse `a`.
fn axpy_sparse(idx: &[usize], val: &[f64], s: f64, y: &mut [f64]) {
    for (&i, &v) in idx.iter().zip(val) {
        y[i] += s * v;
    }
}

fn side(gamma: &[f64], si: &StageIndex, pos: usize) -> f64 {
    gamma[si.first + pos]
}

fn side_sum(gamma: &[f64], si: &StageIndex, r: usize) -> f64 {
    let [up, lo] = si.row_sides(r);
    side(gamma, si, up) + side(gamma, si, lo)
}

fn touch(i: usize, touched: &mut Vec<usize>, mark: &mut [bool]) {
    if !mark[i] {
        mark[i] = true;
        touched.push(i);
    }
}

fn clear(scratch: &mut [f64], touched: &mut Vec<usize>, mark: &mut [bool]) {
    for &i in touched.iter() {
        scratch[i] = 0.0;
        mark[i] = false;
    }
    touched.clear();
}

/// `scratch ← ∇_z g = 2w v − d` of a quadratic row (on the touched list).
fn quad_gradient(
    s: &Stage,
    q: &Quad,
    w: f64,
    scratch: &mut [f64],
    touched: &mut Vec<usize>,
    mark: &mut [bool],
) {
    add_quad_gradient(s, q, w, 1.0, scratch, touched, mark);
}

/// `scratch ← scratch + f·∇_z g` of a quadratic row.
fn add_quad_gradient(
    s: &Stage,
    q: &Quad,
    w: f64,
    f: f64,
    scratch: &mut [f64],
    touched: &mut Vec<usize>,
    mark: &mut [bool],
) {
    for (&i, &v) in s.index[q.v.range()].iter().zip(&s.value[q.v.range()]) {
        scratch[i] += f * 2.0 * w * v;
        touch(i, touched, mark);
    }
    for (&i, &v) in s.index[q.d.range()].iter().zip(&s.value[q.d.range()]) {
        scratch[i] -= f * v;
        touch(i, touched, mark);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stage_qp::Builder;

    /// Solves `a x = b` (dense, row-major `n × n`) by Gaussian elimination
    /// with partial pivoting.
    fn dense_solve(mut a: Vec<f64>, mut b: Vec<f64>) -> Vec<f64> {
        let n = b.len();
        for c in 0..n {
            let p = (c..n)
                .max_by(|&i, &j| a[i * n + c].abs().total_cmp(&a[j * n + c].abs()))
                .unwrap();
            for j in 0..n {
                a.swap(c * n + j, p * n + j);
            }
            b.swap(c, p);
            for r in c + 1..n {
                let f = a[r * n + c] / a[c * n + c];
                for j in c..n {
                    a[r * n + j] -= f * a[c * n + j];
                }
                b[r] -= f * b[c];
            }
        }
        for c in (0..n).rev() {
            let s: f64 = (c + 1..n).map(|j| a[c * n + j] * b[j]).sum();
            b[c] = (b[c] - s) / a[c * n + c];
        }
        b
    }

    /// A small QP with every kind of row: two stages of a 1-DoF double
    /// integrator with memory, soft bounds sharing a slack, a hard input
    /// box, a quadratic row with a slack, dense stage costs.
    fn small_qp() -> StageQp {
        let (n, m) = (2, 3);
        let (nx, nu) = (3 * n, n);
        let mut b = Builder::new(m, nx, nu);
        let mut e = Vec::new();
        for k in 0..m {
            for i in 0..n {
                for (r, c) in [
                    (i, nu + i),
                    (i, nu + n + i),
                    (i, i),
                    (n + i, nu + n + i),
                    (n + i, i),
                    (2 * n + i, i),
                ] {
                    e.push((k, b.dynamics_entry(k, r, c)));
                }
            }
        }
        let mut rows = Vec::new();
        let mut quads = Vec::new();
        for k in 0..=m {
            if k < m {
                rows.push(b.row(k, &[0], None));
                rows.push(b.row(k, &[1], None));
                // A pattern that repeats an index.
                rows.push(b.row(k, &[0, nu + 2, 0], None));
            }
            if k > 0 {
                // A group larger than `PAIRWISE_MEMBERS` (eliminated by
                // one rank-1 update), one member repeating an index.
                let eta = b.slack(k, 80.0);
                for r in 0..PAIRWISE_MEMBERS + 1 {
                    let pattern = [nu + r % nx, nu + (r + 2) % nx, nu + r % nx];
                    let c = 0.2 + 0.1 * r as f64;
                    rows.push(b.row(k, &pattern[..if r == 0 { 3 } else { 2 }], Some((eta, c))));
                }
                let xi = b.slack(k, 50.0);
                rows.push(b.row(k, &[nu, nu + 1, nu + n], Some((xi, 0.5))));
                rows.push(b.row(k, &[nu + n + 1, 1 + 2 * n], Some((xi, 0.3))));
                if k == m {
                    quads.push(b.quad(k, &[nu + n, nu + n + 1], &[nu, nu + 1], Some((xi, 0.4))));
                }
            }
        }
        let mut qp = b.build();
        for (idx, &(k, pos)) in e.iter().enumerate() {
            let h = 0.1 * (1 + k) as f64;
            let v = [1.0, h, 0.5 * h * h, 1.0, h, 1.0][idx % 6];
            qp.dynamics_mut(k).0[pos] = v;
        }
        for (i, &r) in rows.iter().enumerate() {
            let (a, lo, hi) = qp.row_mut(r);
            for (j, v) in a.iter_mut().enumerate() {
                *v = 1.0 + 0.3 * j as f64 - 0.2 * i as f64;
            }
            (*lo, *hi) = (-0.5 - 0.1 * i as f64, 0.4 + 0.05 * i as f64);
        }
        for &id in &quads {
            let q = qp.quad_mut(id);
            q.v.copy_from_slice(&[0.7, -0.2]);
            q.d.copy_from_slice(&[-1.0, 0.5]);
            *q.v0 = 0.1;
            *q.e = 0.3;
        }
        for k in 0..=m {
            let a: Vec<(usize, f64)> = (0..nu + nx)
                .filter(|&i| (k < m || i >= nu) && (k > 0 || i < nu))
                .map(|i| (i, 0.5 + ((i * 7 + k * 3) % 5) as f64 * 0.3))
                .collect();
            qp.add_square(k, &a, 0.8, 1.5);
            for &(i, _) in &a {
                qp.add_square(k, &[(i, 1.0)], 0.1 * i as f64, 0.2);
            }
        }
        qp.x0_mut()
            .copy_from_slice(&[0.3, -0.2, 0.5, 0.1, 0.2, -0.4]);
        qp
    }

    /// The structured Newton step (predictor and a corrector, at an
    /// interior iterate after a few iterations) equals the solution of the
    /// full KKT system of the same iterate, assembled densely here from
    /// the description: every variable (`u`, `x`, `ζ`), the rows folded in
    /// with `Γ`, the quadratic rows' curvature, and the dynamics with their
    /// multipliers.
    #[test]
    fn newton_step_matches_dense_kkt() {
        let qp = small_qp();
        let mut s = RiccatiSolver::new(
            &qp,
            Settings {
                max_iterations: 3,
                ..Settings::default()
            },
        );
        let _ = s.solve(&qp, None);
        let (nx, nu, nz, m) = (s.nx, s.nu, nx_nz(&s), s.horizon);
        let _ = s.residuals(&qp);
        assert!(s.factorise(&qp));
        for i in 0..s.t.len() {
            s.rc[i] = s.lambda[i] * s.t[i] - 0.3 * s.lambda[i] * s.t[i];
        }
        s.newton(&qp, true);
        // Dense: variables w = (z_k without x_0 and u_M, all ζ), then π.
        let mut var = vec![vec![usize::MAX; nz]; m + 1];
        let mut count = 0;
        for (k, row) in var.iter_mut().enumerate() {
            for (i, v) in row.iter_mut().enumerate() {
                if (k == 0 && i >= nu) || (k == m && i < nu) {
                    continue;
                }
                *v = count;
                count += 1;
            }
        }
        let zeta0 = count;
        let nv = count + s.zeta.len();
        let neq = m * nx;
        let dim = nv + neq;
        let mut kkt = vec![0.0; dim * dim];
        let mut rhs = vec![0.0; dim];
        let gamma: Vec<f64> = (0..s.t.len()).map(|i| s.lambda[i] / s.t[i]).collect();
        for k in 0..=m {
            let st = &qp.stages[k];
            let si = &s.index[k];
            for i in 0..nz {
                if var[k][i] == usize::MAX {
                    continue;
                }
                rhs[var[k][i]] -= s.rd_z[k * nz + i];
                for j in 0..nz {
                    if var[k][j] != usize::MAX {
                        kkt[var[k][i] * dim + var[k][j]] += st.hessian[j * nz + i];
                    }
                }
            }
            for j in 0..st.penalties.len() {
                rhs[zeta0 + si.zeta + j] -= s.rd_zeta[si.zeta + j];
            }
            // Every inequality as a dense gradient over w.
            for (p, kind) in si.kinds.iter().enumerate() {
                let mut grad = vec![0.0; nv];
                let mut curvature: Option<(Vec<f64>, f64)> = None;
                let put = |grad: &mut Vec<f64>, i: usize, v: f64| {
                    if var[k][i] != usize::MAX {
                        grad[var[k][i]] += v;
                    }
                };
                match *kind {
                    Kind::Upper(r) | Kind::Lower(r) => {
                        let row = &st.rows[r];
                        let sign = if matches!(kind, Kind::Upper(_)) {
                            1.0
                        } else {
                            -1.0
                        };
                        for (&i, &v) in st.index[row.a.range()].iter().zip(&st.value[row.a.range()])
                        {
                            put(&mut grad, i, sign * v);
                        }
                        if let Some((j, c)) = row.slack {
                            grad[zeta0 + si.zeta + j] -= c;
                        }
                    }
                    Kind::Quad(qi) => {
                        let q = &st.quads[qi];
                        let w = s.quad_w[s.quad_first[k] + qi];
                        let mut v = vec![0.0; nv];
                        for (&i, &val) in st.index[q.v.range()].iter().zip(&st.value[q.v.range()]) {
                            put(&mut grad, i, 2.0 * w * val);
                            put(&mut v, i, val);
                        }
                        for (&i, &val) in st.index[q.d.range()].iter().zip(&st.value[q.d.range()]) {
                            put(&mut grad, i, -val);
                        }
                        if let Some((j, c)) = q.slack {
                            grad[zeta0 + si.zeta + j] -= c;
                        }
                        curvature = Some((v, 2.0 * s.lambda[si.first + p]));
                    }
                    Kind::Slack => {
                        let j = p - si.slack_pos(0);
                        grad[zeta0 + si.zeta + j] -= 1.0
                    }
                }
                let at = si.first + p;
                let gm = (s.lambda[at] * s.rp[at] - s.rc[at]) / s.t[at];
                for a in 0..nv {
                    rhs[a] -= gm * grad[a];
                    for b in 0..nv {
                        kkt[a * dim + b] += gamma[at] * grad[a] * grad[b];
                    }
                }
                if let Some((v, l)) = curvature {
                    for a in 0..nv {
                        for b in 0..nv {
                            kkt[a * dim + b] += l * v[a] * v[b];
                        }
                    }
                }
            }
            // Dynamics `F z_k + b − x_{k+1} = 0`, multiplier π_{k+1}.
            if k < m {
                for (&(r, c), &v) in st.dyn_index.iter().zip(&st.dyn_value) {
                    if var[k][c] != usize::MAX {
                        let e = nv + k * nx + r;
                        kkt[e * dim + var[k][c]] += v;
                        kkt[var[k][c] * dim + e] += v;
                    }
                }
                for r in 0..nx {
                    let e = nv + k * nx + r;
                    let x = var[k + 1][nu + r];
                    kkt[e * dim + x] -= 1.0;
                    kkt[x * dim + e] -= 1.0;
                    rhs[e] = -s.rdyn[k * nx + r];
                }
            }
        }
        // The dense solve, with one step of iterative refinement (its own
        // backward error is far above the structured step's).
        let mut sol = dense_solve(kkt.clone(), rhs.clone());
        let residual: Vec<f64> = (0..dim)
            .map(|i| rhs[i] - (0..dim).map(|j| kkt[i * dim + j] * sol[j]).sum::<f64>())
            .collect();
        for (x, d) in sol.iter_mut().zip(dense_solve(kkt.clone(), residual)) {
            *x += d;
        }
        // The structured step in the dense layout, and its residual in the
        // dense system.
        let mut ours = vec![0.0; dim];
        for k in 0..=m {
            for i in 0..nz {
                if var[k][i] != usize::MAX {
                    ours[var[k][i]] = s.dz[k * nz + i];
                }
            }
            if k > 0 {
                ours[nv + (k - 1) * nx..nv + k * nx]
                    .copy_from_slice(&s.pi_new[k * nx..(k + 1) * nx]);
            }
        }
        ours[zeta0..nv].copy_from_slice(&s.dzeta);
        // Componentwise (Oettli-Prager) backward error.
        let backward = |x: &[f64]| {
            (0..dim).fold(0.0_f64, |w, i| {
                let row = &kkt[i * dim..(i + 1) * dim];
                let kx: f64 = row.iter().zip(x).map(|(a, b)| a * b).sum();
                let scale: f64 = row.iter().zip(x).map(|(a, b)| (a * b).abs()).sum::<f64>();
                w.max((kx - rhs[i]).abs() / (scale + rhs[i].abs()))
            })
        };
        let mut worst: f64 = 0.0;
        for k in 0..=m {
            for i in 0..nz {
                if var[k][i] != usize::MAX {
                    worst = worst.max((sol[var[k][i]] - s.dz[k * nz + i]).abs());
                }
            }
            if k > 0 {
                for r in 0..nx {
                    worst = worst.max((sol[nv + (k - 1) * nx + r] - s.pi_new[k * nx + r]).abs());
                }
            }
        }
        for j in 0..s.zeta.len() {
            worst = worst.max((sol[zeta0 + j] - s.dzeta[j]).abs());
        }
        // The multipliers reach 2.5e3 and `Γ` 1.8e5 at this iterate.
        assert!(worst < 1e-10, "structured vs dense KKT step: {worst:e}");
        let ours = backward(&ours);
        assert!(
            ours < 1e-14,
            "backward error of the structured step: {ours:e}"
        );
    }

    /// A QP without a feasible point (two hard rows `u ≥ 1` and `u ≤ −1`
    /// on every input) ends as failed within a few iterations, long
    /// before a large iteration limit.
    #[test]
    fn infeasible_qp_fails_within_a_few_iterations() {
        let (m, h) = (4, 0.1);
        let mut b = Builder::new(m, 2, 1);
        let mut entries = Vec::new();
        let mut rows = Vec::new();
        for k in 0..m {
            entries.push(
                [(0, 1), (0, 2), (0, 0), (1, 2), (1, 0)].map(|(r, c)| b.dynamics_entry(k, r, c)),
            );
            rows.push([b.row(k, &[0], None), b.row(k, &[0], None)]);
        }
        let mut qp = b.build();
        for k in 0..m {
            let (f, _) = qp.dynamics_mut(k);
            for (e, v) in entries[k].iter().zip([1.0, h, 0.5 * h * h, 1.0, h]) {
                f[*e] = v;
            }
            for (id, bounds) in rows[k].into_iter().zip([(1.0, 2.0), (-2.0, -1.0)]) {
                let (a, lo, hi) = qp.row_mut(id);
                a[0] = 1.0;
                (*lo, *hi) = bounds;
            }
            qp.add_square(k, &[(0, 1.0)], 0.0, 1.0);
        }
        let settings = Settings {
            max_iterations: 1000,
            ..Settings::default()
        };
        let mut s = RiccatiSolver::new(&qp, settings);
        let outcome = s.solve(&qp, None);
        assert!(matches!(outcome, Outcome::Failed(_)), "{outcome:?}");
        assert!(s.iterations() < 100, "{} iterations", s.iterations());
    }

    /// The traced limit cycle (a decreasing start, then the same four
    /// residuals over and over) stalls `NO_PROGRESS` iterations after its
    /// best and has settled `SETTLED_NO_PROGRESS` after it; residuals that
    /// halve every iteration do neither.
    #[test]
    fn a_cycle_stalls_and_convergence_does_not() {
        let mut cycle = Progress::default();
        let start = [1e1, 1e0, 1e-2, 1e-4, 1e-5, 1.7e-6];
        let period = [8.5e-7, 3.7e-6, 1.5e-6, 1.7e-6];
        let merits = start.into_iter().chain(period.into_iter().cycle());
        let stalled = merits
            .take(200)
            .position(|m| cycle.stalled_after(m))
            .expect("the cycle stalls");
        // The best is the first 8.5e-7, at position 6.
        assert_eq!(stalled, 6 + NO_PROGRESS as usize);
        let mut settling = Progress::default();
        let settled = start
            .into_iter()
            .chain(period.into_iter().cycle())
            .take(200)
            .position(|m| {
                settling.stalled_after(m);
                settling.settled()
            });
        assert_eq!(settled, Some(6 + SETTLED_NO_PROGRESS as usize));
        let mut converging = Progress::default();
        assert!(
            (0..200).all(|i| !converging.stalled_after(0.5_f64.powi(i)) && !converging.settled())
        );
    }

    /// `add_square_upper` adds the upper triangle of `s·a aᵀ` for
    /// ascending, unordered and repeating patterns alike.
    #[test]
    fn square_update_matches_dense_product() {
        let ld = 5;
        for pattern in [
            &[(0, 1.5), (2, -2.0), (4, 0.5)][..],
            &[(4, 0.5), (0, 1.5), (2, -2.0)],
            &[(1, 1.0), (3, 2.0), (1, -0.25)],
        ] {
            let mut dense_a = [0.0; 5];
            for &(i, v) in pattern {
                dense_a[i] += v;
            }
            let mut h = vec![0.0; ld * ld];
            add_square_upper(&mut h, ld, pattern.len(), |p| pattern[p], 0.7);
            for j in 0..ld {
                for i in 0..ld {
                    let expected = if i <= j {
                        0.7 * dense_a[i] * dense_a[j]
                    } else {
                        0.0
                    };
                    assert!(
                        (h[j * ld + i] - expected).abs() <= 1e-15,
                        "{pattern:?} ({i}, {j}): {} against {expected}",
                        h[j * ld + i]
                    );
                }
            }
        }
    }

    /// The small QP solves.
    #[test]
    fn small_qp_solves() {
        let qp = small_qp();
        let mut s = RiccatiSolver::new(&qp, Settings::default());
        assert_eq!(s.solve(&qp, None), Outcome::Solved);
    }

    /// With a tolerance no iterate can meet, the solve ends on its
    /// progress rules and returns the best iterate that met the reduced
    /// tolerance, restored whole: its residuals are within that
    /// tolerance, its merit is the best kept, and its objective is that
    /// of its `z` and `ζ`.
    #[test]
    fn unreachable_tolerance_returns_the_best_reduced_iterate() {
        let qp = small_qp();
        let settings = Settings {
            tolerance: 1e-300,
            max_iterations: 200,
            ..Settings::default()
        };
        let mut s = RiccatiSolver::new(&qp, settings);
        assert_eq!(s.solve(&qp, None), Outcome::Reduced);
        assert!(s.iterations() < settings.max_iterations);
        let best = s.kept.merit;
        let objective = s.objective();
        let (res_p, res_d, gap, _) = s.residuals(&qp);
        let obj_scale = s.objective.abs().max(1.0);
        let rt = settings.reduced_tolerance;
        assert!(res_p <= rt && res_d <= rt && gap <= rt * obj_scale);
        assert_eq!(res_p.max(res_d).max(gap / obj_scale), best);
        let m = qp.horizon() + 1;
        let z: Vec<Vec<f64>> = (0..m).map(|k| s.z(k).to_vec()).collect();
        let slacks: Vec<Vec<f64>> = (0..m).map(|k| s.slacks(k).to_vec()).collect();
        let f = qp.objective(&z, &slacks);
        assert!(
            (f - objective).abs() <= 1e-12 * f.abs().max(1.0),
            "{f} {objective}"
        );
    }

    fn nx_nz(s: &RiccatiSolver) -> usize {
        s.nx + s.nu
    }
}
