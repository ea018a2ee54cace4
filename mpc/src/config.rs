//! The `[mpc]` table of a configuration file: the controller's settings
//! next to the chain they are tuned for.

use std::collections::BTreeMap;
use std::ops::Range as Span;
use std::path::Path;

use cuegen_runtime::ConfigError;
use serde::Deserialize;
use toml::Spanned;

use crate::error::Error;
use crate::grid::Blocking;
use crate::settings::{CueObjective, SettingsBuilder, Solver};
use crate::weight_name::{UnknownWeight, Weight};
use strum::VariantNames;

#[derive(Deserialize)]
struct RawFile {
    mpc: Option<Spanned<RawMpc>>,
}

/// The keys are the names of [`crate::Settings`]' fields.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMpc {
    horizon: Option<Spanned<usize>>,
    dt: Option<Spanned<f64>>,
    blocking: Option<Spanned<String>>,
    /// Keyed by [`Weight`] names.
    weights: Option<Spanned<BTreeMap<String, Spanned<RawWeight>>>>,
    false_rotation_limit: Option<Spanned<f64>>,
    false_rotation_penalty: Option<Spanned<f64>>,
    sqp_max_iterations: Option<Spanned<u32>>,
    sqp_tolerance: Option<Spanned<f64>>,
    solver_max_iterations: Option<Spanned<u32>>,
    solver_tolerance: Option<Spanned<f64>>,
    iterative_refinement: Option<Spanned<bool>>,
    objective: Option<Spanned<String>>,
    solver: Option<Spanned<String>>,
}

/// A weight: one number, or three per body axis.
#[derive(Deserialize)]
#[serde(untagged, expecting = "a number or three numbers [x, y, z]")]
enum RawWeight {
    One(f64),
    Axes([f64; 3]),
}

/// Where each given key of the table is, by its [`Error::InvalidSetting`]
/// field name (`weights.input`).
#[derive(Default)]
struct Spans(BTreeMap<String, Span<usize>>);

impl Spans {
    /// The value of `v`, noting its span under `key`.
    fn take<T>(&mut self, key: &'static str, v: Option<Spanned<T>>) -> Option<T> {
        v.map(|v| {
            self.0.insert(key.to_owned(), v.span());
            v.into_inner()
        })
    }
}

impl SettingsBuilder {
    /// The defaults with the `[mpc]` table of the configuration `text`
    /// (read from `file`) applied, validated; the defaults if the file has
    /// no such table. The keys are the names of the [`crate::Settings`]
    /// and [`Weights`](crate::Weights) fields, in the units of their builder methods,
    /// except `false_rotation_limit` in °/s (as the chain's limits are in
    /// degrees). Every error names the file, line, column and field.
    ///
    /// ```toml
    /// [mpc]
    /// horizon = 200
    /// dt = 0.01
    /// blocking = "growing"          # uniform | growing | growing:R | "1,1,2,4"
    /// false_rotation_limit = 3.0    # °/s
    /// solver_tolerance = 1e-7
    /// objective = "physical"        # physical | perceived
    /// solver = "clarabel"           # clarabel | riccati
    ///
    /// [mpc.weights]
    /// specific_force = [20, 20, 10]
    /// input_rate = 0.2
    /// ```
    ///
    /// # Example
    ///
    /// ```
    /// use std::path::Path;
    /// use mpc::SettingsBuilder;
    /// let text = "name = \"x\"\n[mpc]\nhorizon = 60\n[mpc.weights]\ninput = 0.05\n";
    /// let s = SettingsBuilder::from_config(text, Path::new("sim.toml")).unwrap().build().unwrap();
    /// assert_eq!((s.horizon(), s.weights().input), (60, 0.05));
    /// let bad = text.replace("0.05", "0");
    /// let e = SettingsBuilder::from_config(&bad, Path::new("sim.toml")).unwrap_err();
    /// assert!(e.to_string().starts_with("sim.toml:5:9: mpc.weights.input:"), "{e}");
    /// ```
    pub fn from_config(text: &str, file: &Path) -> Result<SettingsBuilder, ConfigError> {
        SettingsBuilder::default().with_config(text, file)
    }

    /// These settings with the keys of the `[mpc]` table of `text` (read
    /// from `file`) over them, key by key (a `[mpc.weights]` key sets that
    /// weight alone), as the command line's flags go over a configuration's
    /// table; validated, errors located as in
    /// [`SettingsBuilder::from_config`]. Without such a table, these
    /// settings.
    ///
    /// # Example
    ///
    /// ```
    /// use std::path::Path;
    /// use mpc::SettingsBuilder;
    /// let file = "[mpc]\nhorizon = 60\n[mpc.weights]\ninput = 0.05\n";
    /// let base = SettingsBuilder::from_config(file, Path::new("sim.toml")).unwrap();
    /// let over = "[mpc]\ndt = 0.02\n[mpc.weights]\nposition = 2\n";
    /// let s = base.with_config(over, Path::new("args")).unwrap().build().unwrap();
    /// assert_eq!((s.horizon(), s.dt()), (60, 0.02));
    /// assert_eq!((s.weights().input, s.weights().position), (0.05, 2.0));
    /// ```
    pub fn with_config(self, text: &str, file: &Path) -> Result<SettingsBuilder, ConfigError> {
        let raw: RawFile =
            toml::from_str(text).map_err(|e| ConfigError::from_toml(file, text, &e))?;
        let Some(table) = raw.mpc else {
            return Ok(self);
        };
        let table_span = table.span();
        let m = table.into_inner();
        let mut spans = Spans::default();
        let mut b = self;
        if let Some(n) = spans.take("horizon", m.horizon) {
            b = b.horizon(n);
        }
        if let Some(dt) = spans.take("dt", m.dt) {
            b = b.dt(dt);
        }
        if let Some(blocking) = m.blocking {
            let parsed: Blocking = blocking.get_ref().parse().map_err(|e: String| {
                ConfigError::at(file, text, blocking.span().start, "mpc.blocking", e)
            })?;
            spans.take("blocking", Some(blocking));
            b = b.blocking(parsed);
        }
        if let Some(table) = m.weights {
            let mut w = b.current_weights().clone();
            for (name, value) in table.into_inner() {
                let span = value.span();
                let at = |message: String| {
                    ConfigError::at(
                        file,
                        text,
                        span.start,
                        &format!("mpc.weights.{name}"),
                        message,
                    )
                };
                let weight: Weight = name.parse().map_err(|e: UnknownWeight| at(e.to_string()))?;
                let values = match value.into_inner() {
                    RawWeight::One(v) => vec![v],
                    RawWeight::Axes(v) => v.to_vec(),
                };
                w.set(weight, &values).map_err(|e| at(e.to_string()))?;
                spans.0.insert(format!("weights.{weight}"), span);
            }
            b = b.weights(w);
        }
        if let Some(deg) = spans.take("false_rotation_limit", m.false_rotation_limit) {
            b = b.false_rotation_limit(Some(deg.to_radians()));
        }
        if let Some(rho) = spans.take("false_rotation_penalty", m.false_rotation_penalty) {
            b = b.false_rotation_penalty(rho);
        }
        if let Some(n) = spans.take("sqp_max_iterations", m.sqp_max_iterations) {
            b = b.sqp_max_iterations(n);
        }
        if let Some(tol) = spans.take("sqp_tolerance", m.sqp_tolerance) {
            b = b.sqp_tolerance(tol);
        }
        if let Some(n) = spans.take("solver_max_iterations", m.solver_max_iterations) {
            b = b.solver_max_iterations(n);
        }
        if let Some(tol) = spans.take("solver_tolerance", m.solver_tolerance) {
            b = b.solver_tolerance(tol);
        }
        if let Some(on) = spans.take("iterative_refinement", m.iterative_refinement) {
            b = b.iterative_refinement(on);
        }
        if let Some(objective) = m.objective {
            let parsed: CueObjective = objective.get_ref().parse().map_err(|_| {
                let message = format!(
                    "unknown objective `{}`, expected one of: {}",
                    objective.get_ref(),
                    CueObjective::VARIANTS.join(", ")
                );
                ConfigError::at(file, text, objective.span().start, "mpc.objective", message)
            })?;
            spans.take("objective", Some(objective));
            b = b.objective(parsed);
        }
        if let Some(solver) = m.solver {
            let parsed: Solver = solver.get_ref().parse().map_err(|_| {
                let message = format!(
                    "unknown solver `{}`, expected one of: {}",
                    solver.get_ref(),
                    Solver::VARIANTS.join(", ")
                );
                ConfigError::at(file, text, solver.span().start, "mpc.solver", message)
            })?;
            spans.take("solver", Some(solver));
            b = b.solver(parsed);
        }
        match b.check() {
            Ok(_) => Ok(b),
            Err(e) => {
                let field = match &e {
                    Error::InvalidSetting { field, .. } => *field,
                    _ => "",
                };
                // `weights.body_rate[1]` is at the key `weights.body_rate`.
                let key = field.split('[').next().unwrap_or(field);
                let span = spans.0.get(key).cloned().unwrap_or(table_span);
                let path = if field.is_empty() {
                    "mpc".to_owned()
                } else {
                    format!("mpc.{field}")
                };
                Err(ConfigError::at(
                    file,
                    text,
                    span.start,
                    &path,
                    e.to_string(),
                ))
            }
        }
    }
}
