//! Resolving `--preset`/`--config` into a chain to evaluate: generated code
//! for presets, the tape interpreter for configuration files.

use kinematics_gen::{Chain as ChainDef, Outputs, Preset, TapeChain, Variant};
use mpc::{Chain, GeneratedChain};

use crate::cli::ChainSource;
use crate::error::CliError;

/// The chain definition named by the arguments.
pub fn chain_definition(src: &ChainSource) -> Result<ChainDef, CliError> {
    match (&src.preset, &src.config) {
        (Some(p), _) => Ok(p.chain()),
        (None, Some(path)) => Ok(kinematics_gen::load_config(path)?),
        (None, None) => Err(CliError::Input(
            "give --preset NAME or --config FILE".into(),
        )),
    }
}

/// A chain ready to evaluate.
pub enum LoadedChain {
    /// A preset's generated code.
    Generated(Box<GeneratedChain>),
    /// A configuration file through the tape interpreter.
    Tape(Box<TapeChain>),
}

impl LoadedChain {
    /// Loads the chain of `src` in `variant`.
    pub fn load(src: &ChainSource, variant: Variant) -> Result<Self, CliError> {
        match (&src.preset, &src.config) {
            (Some(p), _) => Ok(Self::preset(*p, variant)),
            _ => {
                let def = chain_definition(src)?;
                Ok(LoadedChain::Tape(Box::new(TapeChain::new(&def, variant)?)))
            }
        }
    }

    /// The generated code of a preset.
    pub fn preset(preset: Preset, variant: Variant) -> Self {
        LoadedChain::Generated(Box::new(GeneratedChain::new(preset, variant)))
    }

    /// Chain name.
    pub fn name(&self) -> String {
        match self {
            LoadedChain::Generated(c) => c.preset().name().to_owned(),
            LoadedChain::Tape(c) => c.chain().name().to_owned(),
        }
    }

    /// `generated` or `tape`.
    pub fn backend(&self) -> &'static str {
        match self {
            LoadedChain::Generated(_) => "generated",
            LoadedChain::Tape(_) => "tape",
        }
    }

    /// DoF names in `q` order.
    pub fn dof_names(&self) -> Vec<String> {
        match self {
            LoadedChain::Generated(c) => c.dof_names().iter().map(|s| (*s).to_owned()).collect(),
            LoadedChain::Tape(c) => c.chain().dofs().iter().map(|d| d.name.clone()).collect(),
        }
    }

    /// All outputs at a state whose slices have one entry per DoF.
    pub fn outputs(&mut self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Outputs {
        match self {
            LoadedChain::Generated(c) => {
                c.outputs(q, qd, qdd).expect("state has one entry per DoF")
            }
            LoadedChain::Tape(c) => c.eval(q, qd, qdd),
        }
    }

    /// `(rows, cols)` of the Jacobian nonzeros.
    pub fn pattern(&self) -> (Vec<usize>, Vec<usize>) {
        match self {
            LoadedChain::Generated(c) => (c.jacobian_rows().to_vec(), c.jacobian_cols().to_vec()),
            LoadedChain::Tape(c) => (c.pattern().row_idx().to_vec(), c.pattern().col_idx()),
        }
    }

    /// `y = [f_crp, omega]` and the Jacobian nonzeros.
    pub fn eval_with_jacobian(
        &mut self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        y: &mut [f64; 6],
        jac: &mut [f64],
    ) {
        match self {
            LoadedChain::Generated(c) => c.eval_with_jacobian(q, qd, qdd, y, jac),
            LoadedChain::Tape(c) => {
                c.eval_with_jacobian(q, qd, qdd, y, jac);
            }
        }
    }

    /// `y = [f_crp, omega]` only.
    pub fn eval_y(&mut self, q: &[f64], qd: &[f64], qdd: &[f64], y: &mut [f64; 6]) {
        match self {
            LoadedChain::Generated(c) => c.eval(q, qd, qdd, y),
            LoadedChain::Tape(c) => {
                let o = c.eval(q, qd, qdd);
                y[..3].copy_from_slice(&o.f_crp);
                y[3..].copy_from_slice(&o.omega);
            }
        }
    }
}
