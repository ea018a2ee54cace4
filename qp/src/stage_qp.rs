//! The stage-structured QP: its fixed structure (built once) and its values
//! (written in place before every solve).
//!
//! Stages `k = 0..=M`. Stage `k < M` owns `z_k = (u_k, x_k)` (`nu` inputs
//! first, then `nx` states); the last stage owns `x_M` only (its input
//! part does not exist: nothing may refer to it). `x_0` is data
//! ([`StageQp::x0_mut`]): terms on it are constants. The problem is
//!
//! ```text
//! min  Σ_k ½ z_kᵀ H_k z_k + g_kᵀ z_k + Σ_j p_j ζ_j
//! s.t. x_{k+1} = F_k z_k + b_k                        (dynamics, k < M)
//!      lo_r − c_r ζ_{j(r)} ≤ a_rᵀ z_k ≤ hi_r + c_r ζ_{j(r)}   (rows)
//!      (v_qᵀ z_k + v0_q)² ≤ e_q + d_qᵀ z_k + c_q ζ_{j(q)}     (quadratic rows)
//!      ζ_j ≥ 0                                        (slacks)
//! ```
//!
//! Every row and quadratic row lives in one stage, and so does the slack
//! it may use (shared by any number of rows of that stage, with its own
//! coefficient `c ≥ 0` in each): only the dynamics couple two stages,
//! which is what lets the Riccati solver factorise stage by stage. A row
//! without a slack is hard. An infinite `lo` or `hi` drops that side.
//!
//! The patterns (which entries of `a`, `v`, `d` and `F` exist) are fixed
//! by the [`Builder`]; their values, the bounds, `H`, `g`, `b`, the
//! penalties and `x_0` are written in place through the ids it returns.

/// A row of one stage: `lo − c ζ ≤ aᵀ z ≤ hi + c ζ`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct RowId {
    stage: u32,
    index: u32,
}

/// A quadratic row of one stage: `(vᵀ z + v0)² ≤ e + dᵀ z + c ζ`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct QuadId {
    stage: u32,
    index: u32,
}

/// A slack `ζ ≥ 0` of one stage with its penalty per unit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SlackId {
    stage: u32,
    index: u32,
}

/// A sparse vector's pattern in one stage's buffer.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Span {
    pub start: usize,
    pub len: usize,
}

impl Span {
    pub fn range(self) -> std::ops::Range<usize> {
        self.start..self.start + self.len
    }
}

/// A row's structure and bounds.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Row {
    pub a: Span,
    pub lo: f64,
    pub hi: f64,
    /// Local slack index and its coefficient.
    pub slack: Option<(usize, f64)>,
}

/// A quadratic row's structure and constants.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Quad {
    pub v: Span,
    pub v0: f64,
    pub d: Span,
    pub e: f64,
    pub slack: Option<(usize, f64)>,
}

/// One stage's structure and values.
#[derive(Clone, Debug)]
pub(crate) struct Stage {
    /// `H`, column-major `nz × nz`, both triangles.
    pub hessian: Vec<f64>,
    pub gradient: Vec<f64>,
    pub rows: Vec<Row>,
    pub quads: Vec<Quad>,
    /// Penalty of every slack.
    pub penalties: Vec<f64>,
    /// Pattern indices (into `z`) and values of the rows' and quadratic
    /// rows' sparse vectors.
    pub index: Vec<usize>,
    pub value: Vec<f64>,
    /// Dynamics `x_{k+1} = F z + b` (`k < M`): `F` as `(row, col)` pairs
    /// and values.
    pub dyn_index: Vec<(usize, usize)>,
    pub dyn_value: Vec<f64>,
    pub offset: Vec<f64>,
}

/// The structure of a [`StageQp`]: declare the stages' rows, quadratic
/// rows, slacks and dynamics patterns, then [`Builder::build`].
#[derive(Clone, Debug)]
pub struct Builder {
    qp: StageQp,
}

impl Builder {
    /// `stages` intervals (`M ≥ 1`), `nx` states and `nu` inputs per stage.
    ///
    /// # Panics
    /// If `stages`, `nx` or `nu` is zero.
    pub fn new(stages: usize, nx: usize, nu: usize) -> Self {
        assert!(stages > 0 && nx > 0 && nu > 0, "empty stage QP");
        let nz = nx + nu;
        let stage = Stage {
            hessian: vec![0.0; nz * nz],
            gradient: vec![0.0; nz],
            rows: Vec::new(),
            quads: Vec::new(),
            penalties: Vec::new(),
            index: Vec::new(),
            value: Vec::new(),
            dyn_index: Vec::new(),
            dyn_value: Vec::new(),
            offset: vec![0.0; nx],
        };
        Builder {
            qp: StageQp {
                nx,
                nu,
                stages: vec![stage; stages + 1],
                x0: vec![0.0; nx],
            },
        }
    }

    fn span(&mut self, stage: usize, pattern: &[usize]) -> Span {
        let (nu, nz) = (self.qp.nu, self.qp.nz());
        let last = stage == self.qp.horizon();
        let s = &mut self.qp.stages[stage];
        for &i in pattern {
            assert!(i < nz, "index {i} outside the stage's {nz} variables");
            assert!(!last || i >= nu, "the last stage has no input {i}");
        }
        let span = Span {
            start: s.index.len(),
            len: pattern.len(),
        };
        s.index.extend_from_slice(pattern);
        s.value.resize(s.index.len(), 0.0);
        span
    }

    /// A slack of `stage` with cost `penalty ≥ 0` per unit.
    pub fn slack(&mut self, stage: usize, penalty: f64) -> SlackId {
        let s = &mut self.qp.stages[stage];
        s.penalties.push(penalty);
        SlackId {
            stage: stage as u32,
            index: (s.penalties.len() - 1) as u32,
        }
    }

    /// A row of `stage` on the variables `pattern` (local indices into
    /// `z`), relaxed by `slack` with coefficient `c ≥ 0` (hard without);
    /// values and bounds start at zero and `±∞`.
    ///
    /// # Panics
    /// If the slack belongs to another stage or an index is out of range.
    pub fn row(&mut self, stage: usize, pattern: &[usize], slack: Option<(SlackId, f64)>) -> RowId {
        let a = self.span(stage, pattern);
        let slack = self.local_slack(stage, slack);
        let s = &mut self.qp.stages[stage];
        s.rows.push(Row {
            a,
            lo: f64::NEG_INFINITY,
            hi: f64::INFINITY,
            slack,
        });
        RowId {
            stage: stage as u32,
            index: (s.rows.len() - 1) as u32,
        }
    }

    /// A quadratic row of `stage` with patterns `v` and `d`, relaxed by
    /// `slack`; values start at zero.
    pub fn quad(
        &mut self,
        stage: usize,
        v: &[usize],
        d: &[usize],
        slack: Option<(SlackId, f64)>,
    ) -> QuadId {
        let v = self.span(stage, v);
        let d = self.span(stage, d);
        let slack = self.local_slack(stage, slack);
        let s = &mut self.qp.stages[stage];
        s.quads.push(Quad {
            v,
            v0: 0.0,
            d,
            e: 0.0,
            slack,
        });
        QuadId {
            stage: stage as u32,
            index: (s.quads.len() - 1) as u32,
        }
    }

    fn local_slack(&self, stage: usize, slack: Option<(SlackId, f64)>) -> Option<(usize, f64)> {
        slack.map(|(id, c)| {
            assert_eq!(id.stage as usize, stage, "a slack of another stage");
            (id.index as usize, c)
        })
    }

    /// Adds the entry `(row, col)` (state `row` of `x_{k+1}`, variable
    /// `col` of `z_k`) to the pattern of `F_k`; returns its position for
    /// [`StageQp::dynamics_mut`].
    pub fn dynamics_entry(&mut self, stage: usize, row: usize, col: usize) -> usize {
        assert!(stage < self.qp.horizon(), "the last stage has no dynamics");
        assert!(row < self.qp.nx && col < self.qp.nz());
        let s = &mut self.qp.stages[stage];
        s.dyn_index.push((row, col));
        s.dyn_value.push(0.0);
        s.dyn_index.len() - 1
    }

    /// The QP, all values zero.
    pub fn build(self) -> StageQp {
        self.qp
    }
}

/// A stage-structured QP (see the module docs): fixed structure, values
/// written in place.
#[derive(Clone, Debug)]
pub struct StageQp {
    pub(crate) nx: usize,
    pub(crate) nu: usize,
    pub(crate) stages: Vec<Stage>,
    pub(crate) x0: Vec<f64>,
}

impl StageQp {
    /// States per stage.
    pub fn nx(&self) -> usize {
        self.nx
    }

    /// Inputs per stage.
    pub fn nu(&self) -> usize {
        self.nu
    }

    /// Variables `z = (u, x)` of a stage.
    pub fn nz(&self) -> usize {
        self.nx + self.nu
    }

    /// The number of intervals `M`.
    pub fn horizon(&self) -> usize {
        self.stages.len() - 1
    }

    /// The initial state `x_0`.
    pub fn x0_mut(&mut self) -> &mut [f64] {
        &mut self.x0
    }

    /// The initial state `x_0`.
    pub fn x0(&self) -> &[f64] {
        &self.x0
    }

    /// `H_k` (column-major `nz × nz`; both triangles must be written, and
    /// equal) and `g_k`.
    pub fn cost_mut(&mut self, stage: usize) -> (&mut [f64], &mut [f64]) {
        let s = &mut self.stages[stage];
        (&mut s.hessian, &mut s.gradient)
    }

    /// `H_k` and `g_k`.
    pub fn cost(&self, stage: usize) -> (&[f64], &[f64]) {
        let s = &self.stages[stage];
        (&s.hessian, &s.gradient)
    }

    /// Adds `w (aᵀ z + c)²` to stage `stage`'s cost (`a` sparse, as
    /// `(index, value)` pairs; repeated indices add up).
    pub fn add_square(&mut self, stage: usize, a: &[(usize, f64)], c: f64, w: f64) {
        let nz = self.nz();
        let s = &mut self.stages[stage];
        for &(i, ai) in a {
            s.gradient[i] += 2.0 * w * c * ai;
            let (col, wa) = (&mut s.hessian[i * nz..(i + 1) * nz], 2.0 * w * ai);
            for &(j, aj) in a {
                col[j] += wa * aj;
            }
        }
    }

    /// Sets both costs of every stage to zero.
    pub fn clear_costs(&mut self) {
        for s in &mut self.stages {
            s.hessian.fill(0.0);
            s.gradient.fill(0.0);
        }
    }

    /// Values of `F_k` (in the order of [`Builder::dynamics_entry`]) and
    /// the offset `b_k`.
    pub fn dynamics_mut(&mut self, stage: usize) -> (&mut [f64], &mut [f64]) {
        let s = &mut self.stages[stage];
        (&mut s.dyn_value, &mut s.offset)
    }

    /// A row's values (in its pattern's order) and bounds `(lo, hi)`.
    pub fn row_mut(&mut self, id: RowId) -> (&mut [f64], &mut f64, &mut f64) {
        let s = &mut self.stages[id.stage as usize];
        let row = &mut s.rows[id.index as usize];
        (&mut s.value[row.a.range()], &mut row.lo, &mut row.hi)
    }

    /// A row's slack (its local index and coefficient), if it has one.
    pub fn row_slack(&self, id: RowId) -> SlackRef {
        self.stages[id.stage as usize].rows[id.index as usize].slack
    }

    /// A quadratic row's `v`, `d` values and constants `(v0, e)`.
    pub fn quad_mut(&mut self, id: QuadId) -> QuadMut<'_> {
        let s = &mut self.stages[id.stage as usize];
        let q = &mut s.quads[id.index as usize];
        let (v, d) = (q.v, q.d);
        debug_assert!(v.start + v.len <= d.start);
        let (head, tail) = s.value.split_at_mut(d.start);
        QuadMut {
            v: &mut head[v.range()],
            d: &mut tail[..d.len],
            v0: &mut q.v0,
            e: &mut q.e,
        }
    }

    /// A slack's penalty per unit.
    pub fn penalty_mut(&mut self, id: SlackId) -> &mut f64 {
        &mut self.stages[id.stage as usize].penalties[id.index as usize]
    }

    /// Rows, quadratic rows and slacks of a stage.
    pub fn counts(&self, stage: usize) -> (usize, usize, usize) {
        let s = &self.stages[stage];
        (s.rows.len(), s.quads.len(), s.penalties.len())
    }

    /// Read access to stage `stage`'s rows, quadratic rows, slacks and
    /// dynamics.
    pub fn probe(&self, stage: usize) -> StageView<'_> {
        StageView {
            stage: &self.stages[stage],
        }
    }

    /// The objective `Σ ½ zᵀHz + gᵀz + pᵀζ` at a point (`z` per stage,
    /// `x_0`'s part of stage 0 as in `z[0]`; slacks per stage).
    pub fn objective(&self, z: &[Vec<f64>], slacks: &[Vec<f64>]) -> f64 {
        let nz = self.nz();
        let mut f = 0.0;
        for (k, s) in self.stages.iter().enumerate() {
            for i in 0..nz {
                let hz: f64 = (0..nz).map(|j| s.hessian[j * nz + i] * z[k][j]).sum();
                f += (0.5 * hz + s.gradient[i]) * z[k][i];
            }
            f += s
                .penalties
                .iter()
                .zip(&slacks[k])
                .map(|(p, z)| p * z)
                .sum::<f64>();
        }
        f
    }
}

/// Mutable access to one quadratic row.
pub struct QuadMut<'a> {
    /// `v` in its pattern's order.
    pub v: &'a mut [f64],
    /// `d` in its pattern's order.
    pub d: &'a mut [f64],
    /// The constant inside the square.
    pub v0: &'a mut f64,
    /// The constant bound.
    pub e: &'a mut f64,
}

/// Read access to one stage of a [`StageQp`].
pub struct StageView<'a> {
    stage: &'a Stage,
}

/// A slack reference: local slack index and coefficient.
pub type SlackRef = Option<(usize, f64)>;

impl<'a> StageView<'a> {
    /// Row `r`: pattern, values, `lo`, `hi` and its slack.
    pub fn row(&self, r: usize) -> (&'a [usize], &'a [f64], f64, f64, SlackRef) {
        let s = self.stage;
        let row = &s.rows[r];
        (
            &s.index[row.a.range()],
            &s.value[row.a.range()],
            row.lo,
            row.hi,
            row.slack,
        )
    }

    /// Quadratic row `q`: `v` pattern and values, `v0`, `d` pattern and
    /// values, `e` and its slack.
    #[allow(clippy::type_complexity)]
    pub fn quad(
        &self,
        q: usize,
    ) -> (
        &'a [usize],
        &'a [f64],
        f64,
        &'a [usize],
        &'a [f64],
        f64,
        SlackRef,
    ) {
        let s = self.stage;
        let quad = &s.quads[q];
        (
            &s.index[quad.v.range()],
            &s.value[quad.v.range()],
            quad.v0,
            &s.index[quad.d.range()],
            &s.value[quad.d.range()],
            quad.e,
            quad.slack,
        )
    }

    /// Penalty of slack `j`.
    pub fn penalty(&self, j: usize) -> f64 {
        self.stage.penalties[j]
    }

    /// The dynamics: `F`'s `(row, col)` pattern and values, and `b`.
    pub fn dynamics(&self) -> (&'a [(usize, usize)], &'a [f64], &'a [f64]) {
        let s = self.stage;
        (&s.dyn_index, &s.dyn_value, &s.offset)
    }
}
