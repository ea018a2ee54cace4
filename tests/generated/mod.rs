//! The preset modules that `mpc`'s build script generates
//! (`presets::<preset>::<variant>`), gathered as values so that tests
//! can loop over every preset and variant, and their mapping to the
//! hand-written reference (`crate::reference`).

// Each test binary that includes this support module uses a different subset.
#![allow(dead_code)]

use kinematics_gen::{Preset, Variant};
use nalgebra::DMatrix;

use crate::reference::{ChainKind, Model, Rng};

/// A sparsity pattern as generated (`JAC_*` or `MRP_JAC_*`).
pub struct Pattern {
    /// `{P}_NROWS`.
    pub nrows: usize,
    /// `{P}_NCOLS`.
    pub ncols: usize,
    /// `{P}_NNZ`.
    pub nnz: usize,
    /// `{P}_COL_PTR`.
    pub col_ptr: &'static [usize],
    /// `{P}_ROW_IDX`: the row of each value.
    pub row_idx: &'static [usize],
    /// `{P}_COLS`.
    pub cols: &'static [usize],
}

impl Pattern {
    /// The dense matrix of the nonzero `values` (in pattern order).
    pub fn scatter(&self, values: &[f64]) -> DMatrix<f64> {
        assert_eq!(values.len(), self.nnz);
        let mut m = DMatrix::zeros(self.nrows, self.ncols);
        for (k, &v) in values.iter().enumerate() {
            m[(self.row_idx[k], self.cols[k])] = v;
        }
        m
    }

    /// Whether `(row, col)` is a structural nonzero.
    pub fn contains(&self, row: usize, col: usize) -> bool {
        (0..self.nnz).any(|k| self.row_idx[k] == row && self.cols[k] == col)
    }
}

/// `(q, qd, qdd) -> [f64; N]` of a generated module.
pub type Eval<const N: usize> = fn(&[f64], &[f64], &[f64]) -> [f64; N];
/// `(q, qd, qdd) -> (y, jac)` of a generated module.
pub type EvalJac = fn(&[f64], &[f64], &[f64]) -> ([f64; 6], Vec<f64>);
/// `q -> (p, r_ib row-major)`.
pub type Pose = fn(&[f64]) -> ([f64; 3], [f64; 9]);

/// One generated module, its constants and functions behind slices.
pub struct Module {
    /// The preset.
    pub preset: Preset,
    /// The variant.
    pub variant: Variant,
    /// `NAME`.
    pub name: &'static str,
    /// `VARIANT`.
    pub variant_name: &'static str,
    /// `DOF_NAMES`.
    pub dof_names: &'static [&'static str],
    /// `ROTATIONAL`.
    pub rotational: &'static [bool],
    /// `[Q_MIN, Q_MAX, QD_MIN, QD_MAX, QDD_MIN, QDD_MAX]`.
    pub limits: [&'static [f64]; 6],
    /// `CRP_OFFSET`.
    pub crp_offset: [f64; 3],
    /// `GRAVITY`.
    pub gravity: f64,
    /// `JAC_*`.
    pub jac: Pattern,
    /// `MRP_JAC_*`.
    pub mrp_jac: Pattern,
    /// `eval` as `[f_crp, f_mrp, omega, omega_dot]`.
    pub eval: Eval<12>,
    /// `eval_y`.
    pub eval_y: Eval<6>,
    /// `eval_with_jacobian`.
    pub eval_with_jacobian: EvalJac,
    /// `eval_mrp_with_jacobian`.
    pub eval_mrp_with_jacobian: EvalJac,
    /// `pose` as `(p, r_ib row-major)`.
    pub pose: Pose,
}

macro_rules! pattern {
    ($m:ident, $nrows:ident, $ncols:ident, $nnz:ident, $cp:ident, $ri:ident, $cols:ident) => {
        Pattern {
            nrows: $m::$nrows,
            ncols: $m::$ncols,
            nnz: $m::$nnz,
            col_ptr: &$m::$cp,
            row_idx: &$m::$ri,
            cols: &$m::$cols,
        }
    };
}

/// A slice of known length as an array.
fn arr<const N: usize>(x: &[f64]) -> [f64; N] {
    x.try_into().unwrap()
}

macro_rules! module {
    ($preset:expr, $variant:expr, $m:path) => {{
        use $m as m;
        Module {
            preset: $preset,
            variant: $variant,
            name: m::NAME,
            variant_name: m::VARIANT,
            dof_names: &m::DOF_NAMES,
            rotational: &m::ROTATIONAL,
            limits: [
                &m::Q_MIN,
                &m::Q_MAX,
                &m::QD_MIN,
                &m::QD_MAX,
                &m::QDD_MIN,
                &m::QDD_MAX,
            ],
            crp_offset: m::CRP_OFFSET,
            gravity: m::GRAVITY,
            jac: pattern!(
                m,
                JAC_NROWS,
                JAC_NCOLS,
                JAC_NNZ,
                JAC_COL_PTR,
                JAC_ROW_IDX,
                JAC_COLS
            ),
            mrp_jac: pattern!(
                m,
                MRP_JAC_NROWS,
                MRP_JAC_NCOLS,
                MRP_JAC_NNZ,
                MRP_JAC_COL_PTR,
                MRP_JAC_ROW_IDX,
                MRP_JAC_COLS
            ),
            eval: |q, qd, qdd| {
                let o = m::eval(&arr(q), &arr(qd), &arr(qdd));
                let mut out = [0.0; 12];
                out[..3].copy_from_slice(&o.f_crp);
                out[3..6].copy_from_slice(&o.f_mrp);
                out[6..9].copy_from_slice(&o.omega);
                out[9..].copy_from_slice(&o.omega_dot);
                out
            },
            eval_y: |q, qd, qdd| {
                let mut y = [0.0; 6];
                m::eval_y(&arr(q), &arr(qd), &arr(qdd), &mut y);
                y
            },
            eval_with_jacobian: |q, qd, qdd| {
                let (mut y, mut jac) = ([0.0; 6], [0.0; m::JAC_NNZ]);
                m::eval_with_jacobian(&arr(q), &arr(qd), &arr(qdd), &mut y, &mut jac);
                (y, jac.to_vec())
            },
            eval_mrp_with_jacobian: |q, qd, qdd| {
                let (mut y, mut jac) = ([0.0; 6], [0.0; m::MRP_JAC_NNZ]);
                m::eval_mrp_with_jacobian(&arr(q), &arr(qd), &arr(qdd), &mut y, &mut jac);
                (y, jac.to_vec())
            },
            pose: |q| {
                let (mut p, mut r) = ([0.0; 3], [0.0; 9]);
                m::pose(&arr(q), &mut p, &mut r);
                (p, r)
            },
        }
    }};
}

/// The generated module of `preset` in `variant`.
pub fn module(preset: Preset, variant: Variant) -> Module {
    use presets::*;
    use Preset::*;
    use Variant::*;
    match (preset, variant) {
        (Hexapod, Exact) => module!(Hexapod, Exact, hexapod::exact),
        (Hexapod, Paper) => module!(Hexapod, Paper, hexapod::paper),
        (Hexapod, SmallAngle) => module!(Hexapod, SmallAngle, hexapod::small_angle),
        (RubySpace, Exact) => module!(RubySpace, Exact, ruby_space::exact),
        (RubySpace, Paper) => module!(RubySpace, Paper, ruby_space::paper),
        (RubySpace, SmallAngle) => module!(RubySpace, SmallAngle, ruby_space::small_angle),
        (SapphireSpace, Exact) => module!(SapphireSpace, Exact, sapphire_space::exact),
        (SapphireSpace, Paper) => module!(SapphireSpace, Paper, sapphire_space::paper),
        (SapphireSpace, SmallAngle) => {
            module!(SapphireSpace, SmallAngle, sapphire_space::small_angle)
        }
        (MoogClass, Exact) => module!(MoogClass, Exact, moog_class::exact),
        (MoogClass, Paper) => module!(MoogClass, Paper, moog_class::paper),
        (MoogClass, SmallAngle) => module!(MoogClass, SmallAngle, moog_class::small_angle),
    }
}

/// Every preset in every variant.
pub fn all() -> Vec<Module> {
    Preset::ALL
        .iter()
        .copied()
        .flat_map(|p| Variant::ALL.iter().copied().map(move |v| module(p, v)))
        .collect()
}

/// The reference chain of a preset (same DoF order, checked by
/// `generated_chains::constants_match_the_chain_and_the_reference_order`;
/// the moog-class preset is a hexapod with the same CRP offset).
pub fn kind(preset: Preset) -> ChainKind {
    match preset {
        Preset::Hexapod | Preset::MoogClass => ChainKind::Hexapod,
        Preset::RubySpace => ChainKind::YawBelow,
        Preset::SapphireSpace => ChainKind::YawAbove,
    }
}

/// The reference model of a variant.
pub fn model(variant: Variant) -> Model {
    match variant {
        Variant::Exact => Model::Exact,
        Variant::Paper => Model::Paper,
        Variant::SmallAngle => Model::SmallAngle,
    }
}

impl Module {
    /// Number of DoF.
    pub fn dof(&self) -> usize {
        self.dof_names.len()
    }

    /// A state uniform within the position, velocity and acceleration limits.
    pub fn state(&self, rng: &mut Rng) -> [Vec<f64>; 3] {
        let [q0, q1, v0, v1, a0, a1] = self.limits;
        [rng.within(q0, q1), rng.within(v0, v1), rng.within(a0, a1)]
    }

    /// Whether the chain has the xy-drive and yaw-drive below its hexapod.
    pub fn has_drive(&self) -> bool {
        self.dof_names.contains(&"x_d")
    }

    /// `preset/variant`, for messages.
    pub fn label(&self) -> String {
        format!("{}/{}", self.preset, self.variant)
    }
}
