//! A [`StageQp`] solved by Clarabel: the stage description written in
//! Clarabel's form, the reference the Riccati solver is checked against.
//!
//! Variables, stage by stage: `u_k` (`k < M`), `x_k` (`k ≥ 1`), then the
//! stage's slacks; `x_0` is data, moved into the right-hand sides and the
//! linear cost. `P` holds every stage's Hessian block (upper triangle,
//! zeros kept); the dynamics are the zero cone; each row gives two
//! nonnegative rows and each slack one; each quadratic row
//! `w² ≤ h` (`w = vᵀz + v0`, `h = e + dᵀz + cζ`) is the second-order cone
//! `‖(2w, h − 1)‖ ≤ h + 1`, as `(h + 1)² − (h − 1)² = 4h`.

use std::time::Instant;

use clarabel::algebra::CscMatrix;
use clarabel::solver::SupportedConeT;

use crate::clarabel_qp::{ClarabelQp, ClarabelSettings, QpData};
use crate::outcome::Outcome;
use crate::stage_qp::StageQp;
use crate::triplets::Triplets;

/// Where a stage-local variable is in Clarabel's vector.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Place {
    Var(usize),
    /// A component of `x_0`.
    Data(usize),
    /// The last stage's (absent) input.
    None,
}

/// Where every stage's variables are in Clarabel's vector.
struct Layout {
    /// First variable of every stage's block and of its slacks.
    first: Vec<usize>,
    zeta: Vec<usize>,
    vars: usize,
}

impl Layout {
    fn place(&self, qp: &StageQp, k: usize, i: usize) -> Place {
        let nu = qp.nu;
        if i < nu {
            if k < qp.horizon() {
                Place::Var(self.first[k] + i)
            } else {
                Place::None
            }
        } else if k == 0 {
            Place::Data(i - nu)
        } else {
            let u = if k < qp.horizon() { nu } else { 0 };
            Place::Var(self.first[k] + u + i - nu)
        }
    }

    /// Writes Clarabel's data for the current values of `qp` into `e`
    /// (its buffers reused: no allocation once they have grown).
    fn emit(&self, qp: &StageQp, e: &mut Emitted) {
        let nz = qp.nz();
        e.p.clear();
        e.a.clear();
        e.q.clear();
        e.q.resize(self.vars, 0.0);
        e.b.clear();
        e.cones.clear();
        e.constant = 0.0;
        let x0 = &qp.x0;
        // Cost.
        for (k, s) in qp.stages.iter().enumerate() {
            for i in 0..nz {
                let pi = self.place(qp, k, i);
                for j in 0..nz {
                    let h = s.hessian[j * nz + i];
                    match (pi, self.place(qp, k, j)) {
                        (Place::Var(a), Place::Var(b)) if a <= b => e.p.push((a, b, h)),
                        (Place::Var(a), Place::Data(d)) => e.q[a] += h * x0[d],
                        (Place::Data(c), Place::Data(d)) => e.constant += 0.5 * h * x0[c] * x0[d],
                        _ => {}
                    }
                }
                match pi {
                    Place::Var(a) => e.q[a] += s.gradient[i],
                    Place::Data(d) => e.constant += s.gradient[i] * x0[d],
                    Place::None => {}
                }
            }
            for (j, &p) in s.penalties.iter().enumerate() {
                e.q[self.zeta[k] + j] += p;
            }
        }
        // `A z + s = b`; `push` writes `coef·z_k[i]` into row `row`.
        let push = |e: &mut Emitted, row: usize, k: usize, i: usize, coef: f64| match self
            .place(qp, k, i)
        {
            Place::Var(v) => e.a.push((row, v, coef)),
            Place::Data(d) => e.b[row] -= coef * x0[d],
            Place::None => {}
        };
        // Dynamics: `x_{k+1} − F z_k = b_k`.
        for k in 0..qp.horizon() {
            let s = &qp.stages[k];
            let row0 = e.b.len();
            e.b.extend_from_slice(&s.offset);
            for r in 0..qp.nx {
                push(e, row0 + r, k + 1, qp.nu + r, 1.0);
            }
            for (&(r, c), &v) in s.dyn_index.iter().zip(&s.dyn_value) {
                push(e, row0 + r, k, c, -v);
            }
        }
        let zero_rows = e.b.len();
        e.cones.push(SupportedConeT::ZeroConeT(zero_rows));
        // Rows and slacks.
        for (k, s) in qp.stages.iter().enumerate() {
            for row in &s.rows {
                for (sign, bound) in [(1.0, row.hi), (-1.0, -row.lo)] {
                    let r = e.b.len();
                    e.b.push(bound);
                    for (&i, &v) in s.index[row.a.range()].iter().zip(&s.value[row.a.range()]) {
                        push(e, r, k, i, sign * v);
                    }
                    if let Some((j, c)) = row.slack {
                        e.a.push((r, self.zeta[k] + j, -c));
                    }
                }
            }
            for j in 0..s.penalties.len() {
                let r = e.b.len();
                e.b.push(0.0);
                e.a.push((r, self.zeta[k] + j, -1.0));
            }
        }
        e.cones
            .push(SupportedConeT::NonnegativeConeT(e.b.len() - zero_rows));
        // Quadratic rows as cones.
        for (k, s) in qp.stages.iter().enumerate() {
            for q in &s.quads {
                let r = e.b.len();
                e.b.extend_from_slice(&[q.e + 1.0, 2.0 * q.v0, q.e - 1.0]);
                for (&i, &v) in s.index[q.d.range()].iter().zip(&s.value[q.d.range()]) {
                    push(e, r, k, i, -v);
                    push(e, r + 2, k, i, -v);
                }
                for (&i, &v) in s.index[q.v.range()].iter().zip(&s.value[q.v.range()]) {
                    push(e, r + 1, k, i, -2.0 * v);
                }
                if let Some((j, c)) = q.slack {
                    e.a.push((r, self.zeta[k] + j, -c));
                    e.a.push((r + 2, self.zeta[k] + j, -c));
                }
                e.cones.push(SupportedConeT::SecondOrderConeT(3));
            }
        }
    }
}

/// Clarabel on a [`StageQp`] of one structure.
pub struct ClarabelStageSolver {
    solver: ClarabelQp,
    layout: Layout,
    p_pos: Vec<usize>,
    a_pos: Vec<usize>,
    p_nz: Vec<f64>,
    a_nz: Vec<f64>,
    /// The last emitted data.
    emitted: Emitted,
}

/// The values of Clarabel's data, written in one fixed order: the
/// positions of the triplets are recorded at set-up and reused.
#[derive(Default)]
struct Emitted {
    p: Vec<(usize, usize, f64)>,
    a: Vec<(usize, usize, f64)>,
    q: Vec<f64>,
    b: Vec<f64>,
    cones: Vec<SupportedConeT<f64>>,
    constant: f64,
}

impl ClarabelStageSolver {
    /// Sets Clarabel up on `qp` (its current values); Clarabel's message
    /// if it refuses.
    pub fn new(qp: &StageQp, settings: &ClarabelSettings) -> Result<Self, String> {
        let (nx, nu) = (qp.nx, qp.nu);
        let mut first = Vec::new();
        let mut zeta = Vec::new();
        let mut vars = 0;
        for k in 0..=qp.horizon() {
            first.push(vars);
            vars += if k < qp.horizon() { nu } else { 0 } + if k > 0 { nx } else { 0 };
            zeta.push(vars);
            vars += qp.stages[k].penalties.len();
        }
        let layout = Layout { first, zeta, vars };
        let mut e = Emitted::default();
        layout.emit(qp, &mut e);
        let (mut p, mut a) = (Triplets::default(), Triplets::default());
        for &(r, c, v) in &e.p {
            p.push(r, c, v);
        }
        for &(r, c, v) in &e.a {
            a.push(r, c, v);
        }
        let (p_matrix, p_pos): (CscMatrix<f64>, _) = p.build(vars, vars);
        let (a_matrix, a_pos) = a.build(e.b.len(), vars);
        let data = QpData {
            p: &p_matrix,
            q: &e.q,
            a: &a_matrix,
            b: &e.b,
            cones: &e.cones,
        };
        Ok(ClarabelStageSolver {
            solver: ClarabelQp::new(settings, &data)?,
            layout,
            p_nz: p_matrix.nzval,
            a_nz: a_matrix.nzval,
            p_pos,
            a_pos,
            emitted: e,
        })
    }

    /// Solves `qp` (same structure as at set-up, current values).
    pub fn solve(&mut self, qp: &StageQp, deadline: Option<Instant>) -> (Outcome, u32) {
        self.layout.emit(qp, &mut self.emitted);
        let e = &self.emitted;
        self.p_nz.fill(0.0);
        for (t, &(_, _, v)) in e.p.iter().enumerate() {
            self.p_nz[self.p_pos[t]] += v;
        }
        self.a_nz.fill(0.0);
        for (t, &(_, _, v)) in e.a.iter().enumerate() {
            self.a_nz[self.a_pos[t]] += v;
        }
        if !self.solver.update_p(&self.p_nz) || !self.solver.update(&self.a_nz, &e.b, &e.q) {
            return (Outcome::Failed(crate::QpFailure::Numerical), 0);
        }
        self.solver.solve(deadline)
    }

    /// The solution's `z_k` (with `x_0` in stage 0 and zeros for the last
    /// stage's input).
    pub fn z(&self, qp: &StageQp, k: usize, out: &mut [f64]) {
        let x = self.solver.x();
        for (i, o) in out.iter_mut().enumerate().take(qp.nz()) {
            *o = match self.layout.place(qp, k, i) {
                Place::Var(v) => x[v],
                Place::Data(d) => qp.x0[d],
                Place::None => 0.0,
            };
        }
    }

    /// The solution's slacks of stage `k`.
    pub fn slacks(&self, qp: &StageQp, k: usize) -> &[f64] {
        let n = qp.stages[k].penalties.len();
        &self.solver.x()[self.layout.zeta[k]..self.layout.zeta[k] + n]
    }

    /// The objective of the solution, with the constant terms of `x_0`
    /// (comparable with [`crate::RiccatiSolver::objective`]).
    pub fn objective(&self) -> f64 {
        self.solver.objective_value() + self.emitted.constant
    }
}
