//! The one way from a preset name or a configuration file to a chain:
//! generated code for presets, the tape interpreter for files, the
//! controller settings of the file's `[mpc]` table and the washout
//! parameters of its `[washout]` table.

use std::path::{Path, PathBuf};

use kinematics_gen::{ChainDef, Preset, RuntimeChain, Variant};
use mpc::{Chain, Legs, Limits, Outputs, SettingsBuilder};
use studies::Scenario;
use washout::{Layout, WashoutSettingsBuilder};

use crate::error::Error;

/// How a [`LoadedChain`] is evaluated.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, strum::Display, strum::IntoStaticStr, strum::EnumString,
)]
#[strum(serialize_all = "kebab-case")]
pub enum Backend {
    /// A preset's code, generated at build time.
    Generated,
    /// The tape interpreter, on a chain defined at run time.
    Tape,
}

/// A chain named by the user: a preset or a configuration file, read once,
/// with what the commands need of it.
///
/// # Example
///
/// ```
/// use cuegen::chain_source::{Backend, ResolvedChain};
/// use kinematics_gen::{Preset, Variant};
/// use mpc::Chain;
/// let chain = ResolvedChain::preset(Preset::Hexapod);
/// assert_eq!((chain.name(), chain.backend()), ("hexapod", Backend::Generated));
/// assert_eq!(chain.chain(Variant::Exact).unwrap().dof(), 6);
/// ```
#[derive(Clone, Debug)]
pub struct ResolvedChain {
    definition: ChainDef,
    preset: Option<Preset>,
    settings: SettingsBuilder,
    washout: WashoutSettingsBuilder,
    oracle: Option<WashoutSettingsBuilder>,
}

impl ResolvedChain {
    /// A preset: its generated code, the controller settings of its
    /// configuration (it has no `[mpc]` table, so the defaults) and its
    /// global washout tuning (its `[washout]` table).
    pub fn preset(preset: Preset) -> Self {
        let file = PathBuf::from(format!("kinematics-gen/configs/{preset}.toml"));
        ResolvedChain {
            definition: preset.chain(),
            preset: Some(preset),
            settings: SettingsBuilder::from_config(preset.toml(), &file)
                .unwrap_or_else(|e| panic!("built-in preset is invalid: {e}")),
            washout: WashoutSettingsBuilder::from_config(preset.toml(), &file)
                .unwrap_or_else(|e| panic!("built-in preset is invalid: {e}")),
            oracle: None,
        }
    }

    /// A configuration file: its chain (through the tape interpreter), its
    /// `[mpc]` and `[washout]` tables. Fails with the file, line and field
    /// of any error.
    pub fn config(path: &Path) -> Result<Self, Error> {
        let (text, mut chain) = Self::read_chain(path)?;
        chain.settings = SettingsBuilder::from_config(&text, path)?;
        chain.washout = WashoutSettingsBuilder::from_config(&text, path)?;
        Ok(chain)
    }

    /// A configuration file's chain alone, for the commands that use no
    /// controller (`generate`, `eval`, `legs`): its `[mpc]` and
    /// `[washout]` tables are not read, so an error in them does not stop
    /// such a command, and the settings are the defaults.
    pub fn config_chain(path: &Path) -> Result<Self, Error> {
        Ok(Self::read_chain(path)?.1)
    }

    /// The file's text and its chain with default settings.
    fn read_chain(path: &Path) -> Result<(String, Self), Error> {
        let text = std::fs::read_to_string(path).map_err(|source| kinematics_gen::Error::Io {
            path: path.to_owned(),
            source,
        })?;
        let definition =
            kinematics_gen::parse_config(&text, path).map_err(kinematics_gen::Error::Config)?;
        let chain = ResolvedChain {
            definition,
            preset: None,
            settings: SettingsBuilder::default(),
            washout: WashoutSettingsBuilder::default(),
            oracle: None,
        };
        Ok((text, chain))
    }

    /// The chain's name (the preset's or the file's `name`).
    pub fn name(&self) -> &str {
        self.definition.name()
    }

    /// The chain definition.
    pub fn definition(&self) -> &ChainDef {
        &self.definition
    }

    /// The preset, if the chain is one.
    pub fn as_preset(&self) -> Option<Preset> {
        self.preset
    }

    /// The washout's DoF roles, CRP offset and gravity, from the
    /// definition's stages ([`ChainDef::layout`]); a chain whose stages
    /// the washout cannot drive is an [`mpc::Error::UnsupportedChain`].
    pub fn layout(&self) -> Result<Layout, Error> {
        self.definition
            .layout()
            .map_err(|e| Error::Controller(mpc::Error::UnsupportedChain { reason: e.reason }))
    }

    /// The washout parameters of the configuration (the defaults where it
    /// has no `[washout]` table; the step is the controller's).
    pub fn washout(&self) -> &WashoutSettingsBuilder {
        &self.washout
    }

    /// The chain with the washout parameters of the `[washout]` table in
    /// the file `path` instead (a per-scenario oracle tuning written by
    /// `cuegen tune-washout --scenario`). Fails with the file, line and
    /// field of any error.
    pub fn with_washout_file(mut self, path: &Path) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|source| kinematics_gen::Error::Io {
            path: path.to_owned(),
            source,
        })?;
        self.washout = WashoutSettingsBuilder::from_config(&text, path)?;
        Ok(self)
    }

    /// The per-scenario oracle washout tuning chosen by
    /// [`ResolvedChain::with_oracle`], if any.
    pub fn oracle(&self) -> Option<&WashoutSettingsBuilder> {
        self.oracle.as_ref()
    }

    /// The chain with the committed oracle tuning of its preset on
    /// `scenario` (`cuegen tune-washout --scenario`, in
    /// `data/washout-oracle/`) for [`crate::controller::CueMode::WashoutOracle`];
    /// unchanged for a configuration file, which has none.
    ///
    /// # Example
    ///
    /// ```
    /// use cuegen::chain_source::ResolvedChain;
    /// use kinematics_gen::Preset;
    /// use studies::Scenario;
    /// let chain = ResolvedChain::preset(Preset::RubySpace).with_oracle(Scenario::Corner);
    /// assert!(chain.oracle().is_some());
    /// ```
    pub fn with_oracle(mut self, scenario: Scenario) -> Self {
        if let Some(preset) = self.preset {
            let text = oracle_table(preset, scenario);
            let file = PathBuf::from(format!("data/washout-oracle/{preset}-{scenario}.toml"));
            self.oracle = Some(
                WashoutSettingsBuilder::from_config(text, &file)
                    .unwrap_or_else(|e| panic!("committed oracle tuning is invalid: {e}")),
            );
        }
        self
    }

    /// How [`ResolvedChain::chain`] evaluates it.
    pub fn backend(&self) -> Backend {
        match self.preset {
            Some(_) => Backend::Generated,
            None => Backend::Tape,
        }
    }

    /// The controller settings of the configuration (the defaults where
    /// it has no `[mpc]` table), for the command line to override.
    pub fn settings(&self) -> &SettingsBuilder {
        &self.settings
    }

    /// The chain in `variant` on its [`ResolvedChain::backend`].
    pub fn chain(&self, variant: Variant) -> Result<LoadedChain, Error> {
        match self.preset {
            Some(p) => Ok(LoadedChain::Generated(
                presets::chain(p.name(), variant.name()).expect("a generated preset"),
            )),
            None => self.tape(variant),
        }
    }

    /// The chain in `variant` through the tape interpreter, whatever its
    /// backend (to compare the two).
    pub fn tape(&self, variant: Variant) -> Result<LoadedChain, Error> {
        Ok(LoadedChain::Tape(Box::new(RuntimeChain::new(
            &self.definition,
            variant,
        )?)))
    }
}

/// The committed oracle tuning of `preset` on `scenario`, a `[washout]`
/// table.
fn oracle_table(preset: Preset, scenario: Scenario) -> &'static str {
    macro_rules! tables {
        ($($p:ident $s:ident $file:literal,)*) => {
            match (preset, scenario) {
                $((Preset::$p, Scenario::$s) => {
                    include_str!(concat!("../data/washout-oracle/", $file, ".toml"))
                })*
            }
        };
    }
    tables! {
        Hexapod Corner "hexapod-corner",
        Hexapod LaneChange "hexapod-lane-change",
        Hexapod Braking "hexapod-braking",
        Hexapod Slalom "hexapod-slalom",
        Hexapod Urban "hexapod-urban",
        RubySpace Corner "ruby-space-corner",
        RubySpace LaneChange "ruby-space-lane-change",
        RubySpace Braking "ruby-space-braking",
        RubySpace Slalom "ruby-space-slalom",
        RubySpace Urban "ruby-space-urban",
        SapphireSpace Corner "sapphire-space-corner",
        SapphireSpace LaneChange "sapphire-space-lane-change",
        SapphireSpace Braking "sapphire-space-braking",
        SapphireSpace Slalom "sapphire-space-slalom",
        SapphireSpace Urban "sapphire-space-urban",
        MoogClass Corner "moog-class-corner",
        MoogClass LaneChange "moog-class-lane-change",
        MoogClass Braking "moog-class-braking",
        MoogClass Slalom "moog-class-slalom",
        MoogClass Urban "moog-class-urban",
    }
}

/// A chain ready to evaluate, owned: `Send` and `'static`, so a pipelined
/// MPC can take it to its worker thread; clone it for another thread.
#[derive(Clone)]
pub enum LoadedChain {
    /// A preset's generated code.
    Generated(&'static (dyn Chain + Sync)),
    /// The tape interpreter.
    Tape(Box<RuntimeChain>),
}

impl LoadedChain {
    fn inner(&self) -> &dyn Chain {
        match self {
            LoadedChain::Generated(c) => *c,
            LoadedChain::Tape(c) => c.as_ref(),
        }
    }

    /// How it is evaluated.
    pub fn backend(&self) -> Backend {
        match self {
            LoadedChain::Generated(_) => Backend::Generated,
            LoadedChain::Tape(_) => Backend::Tape,
        }
    }

    /// The outputs `y` at rest (neutral, no motion): gravity on `f_z` for
    /// an upright chain, the reference of "no cue".
    pub fn rest(&self) -> [f64; 6] {
        let zero = vec![0.0; self.dof()];
        let mut y = [0.0; 6];
        self.eval(&zero, &zero, &zero, &mut y);
        y
    }
}

impl Chain for LoadedChain {
    fn dof(&self) -> usize {
        self.inner().dof()
    }
    fn dof_names(&self) -> &[&str] {
        self.inner().dof_names()
    }
    fn limits(&self) -> &Limits {
        self.inner().limits()
    }
    fn jacobian_rows(&self) -> &[usize] {
        self.inner().jacobian_rows()
    }
    fn jacobian_cols(&self) -> &[usize] {
        self.inner().jacobian_cols()
    }
    fn eval(&self, q: &[f64], qd: &[f64], qdd: &[f64], y: &mut [f64; 6]) {
        self.inner().eval(q, qd, qdd, y)
    }
    fn eval_with_jacobian(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        y: &mut [f64; 6],
        jac: &mut [f64],
    ) {
        self.inner().eval_with_jacobian(q, qd, qdd, y, jac)
    }
    fn outputs(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Option<Outputs> {
        self.inner().outputs(q, qd, qdd)
    }
    fn mrp(&self) -> Option<&dyn Chain> {
        self.inner().mrp()
    }
    fn legs(&self) -> Option<&dyn Legs> {
        self.inner().legs()
    }
}
