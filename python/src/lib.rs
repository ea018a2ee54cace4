//! The `cuegen` Python module: chains, the MPC and closed-loop runs with
//! numpy arrays, on the safe layer of `cuegen-capi` (the same checks and
//! messages as the C library) and the `cuegen` library (the same runs and
//! summaries as the command line).

use std::borrow::Cow;
use std::path::{Path, PathBuf};

use cuegen::chain_source::ResolvedChain;
use cuegen::controller::CueMode;
use cuegen::cue::{ReferenceSource, RunSettings};
use cuegen::summary::{CueSummary, RunInfo};
use cuegen_capi::{settings_over, Command, Error, FallbackCode, OpenChain, OpenMpc, StatusCode};
use kinematics_gen::Preset;
use mpc::{Chain as _, SettingsBuilder};
use numpy::ndarray::Array2;
use numpy::{AllowTypeChange, IntoPyArray, PyArray1, PyArray2, PyArrayLike1, PyArrayLike2};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyList, PyTuple};

type Vector<'py> = PyArrayLike1<'py, f64, AllowTypeChange>;
type Matrix<'py> = PyArrayLike2<'py, f64, AllowTypeChange>;
/// `(y, J)` of `Chain.eval`.
type Evaluation<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<f64>>);

/// `ValueError` for the caller's input, `RuntimeError` for a failure
/// inside the library; the message is the C library's and the CLI's.
fn py_err(e: Error) -> PyErr {
    if e.is_input() {
        PyValueError::new_err(e.to_string())
    } else {
        PyRuntimeError::new_err(e.to_string())
    }
}

fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// The entries of a 1-d array, borrowed where it is contiguous.
fn entries<'a>(a: &'a Vector<'_>) -> Cow<'a, [f64]> {
    match a.as_slice() {
        Ok(s) => Cow::Borrowed(s),
        Err(_) => Cow::Owned(a.as_array().to_vec()),
    }
}

/// Keyword arguments as the `[mpc]` table of a configuration file (keys
/// and units as there), so they are checked and reported alike, over
/// `base` (the chain's own settings) key by key, as the CLI's flags; `base`
/// without any.
fn settings_of(
    kwargs: Option<&Bound<'_, PyDict>>,
    file: &str,
    base: &SettingsBuilder,
) -> PyResult<SettingsBuilder> {
    let Some(kwargs) = kwargs.filter(|k| !k.is_empty()) else {
        return Ok(base.clone());
    };
    // One `key = value` line per argument under `[mpc]`, tables inline
    // (`weights = { input = 0.1 }`), so that line numbers count arguments.
    let mut text = String::from("[mpc]\n");
    for (key, value) in kwargs.iter() {
        let key: String = key.extract()?;
        let value = toml_value(&value, &key)?;
        text.push_str(&format!("{key} = {value}\n"));
    }
    settings_over(base, &text, Path::new(file)).map_err(py_err)
}

/// A Python value as TOML: bool, int, float, str, a list or tuple of
/// them, or a dict (`weights={"input": 0.1}`).
fn toml_value(v: &Bound<'_, PyAny>, key: &str) -> PyResult<toml::Value> {
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if let Ok(i) = v.extract::<i64>() {
        return Ok(toml::Value::Integer(i));
    }
    if let Ok(x) = v.extract::<f64>() {
        return Ok(toml::Value::Float(x));
    }
    if let Ok(s) = v.extract::<String>() {
        return Ok(toml::Value::String(s));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut table = toml::Table::new();
        for (k, item) in d.iter() {
            let k: String = k.extract()?;
            let path = if key.is_empty() {
                k.clone()
            } else {
                format!("{key}.{k}")
            };
            table.insert(k, toml_value(&item, &path)?);
        }
        return Ok(toml::Value::Table(table));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let items: Vec<Bound<'_, PyAny>> = v.try_iter()?.collect::<PyResult<_>>()?;
        return items
            .iter()
            .map(|item| toml_value(item, key))
            .collect::<PyResult<_>>()
            .map(toml::Value::Array);
    }
    Err(PyValueError::new_err(format!(
        "keyword `{key}`: {} is not a bool, number, string, list or dict",
        v.get_type().name()?
    )))
}

/// A kinematic chain: a preset's generated code or a configuration
/// file's chain through the tape interpreter (exact variant). Outputs
/// `y = [f_x, f_y, f_z, omega_x, omega_y, omega_z]`: specific force at
/// the driver's head (m/s², gravity included) and body rates (rad/s),
/// body frame x forward, y left, z up.
#[pyclass(name = "Chain", module = "cuegen", unsendable)]
struct PyChain {
    inner: OpenChain,
}

#[pymethods]
impl PyChain {
    /// A built-in preset: `hexapod`, `ruby-space`, `sapphire-space`,
    /// `moog-class`. Raises ValueError for another name.
    #[staticmethod]
    fn preset(name: &str) -> PyResult<Self> {
        let preset: Preset = name.parse().map_err(value_error)?;
        OpenChain::preset(preset)
            .map(|inner| PyChain { inner })
            .map_err(py_err)
    }

    /// A TOML configuration file (its `[mpc]` table becomes the default
    /// settings of `Mpc(chain)`). Raises ValueError with file, line and
    /// field for an invalid file.
    #[staticmethod]
    fn from_config(path: PathBuf) -> PyResult<Self> {
        OpenChain::config(&path)
            .map(|inner| PyChain { inner })
            .map_err(py_err)
    }

    /// The chain's name.
    #[getter]
    fn name(&self) -> &str {
        self.inner.name()
    }

    /// Number of degrees of freedom.
    #[getter]
    fn dof(&self) -> usize {
        self.inner.dof()
    }

    /// DoF names in chain order (`x_h`, `phi`, `psi_d`, …).
    #[getter]
    fn dof_names(&self) -> Vec<String> {
        self.inner
            .dof_names()
            .iter()
            .map(|n| (*n).to_owned())
            .collect()
    }

    /// Outputs `y` (6,) and the dense Jacobian `∂y/∂[q, qd, qdd]`
    /// (6, 3·dof) at positions `q`, velocities `qd` and accelerations
    /// `qdd` (dof entries each, finite). Raises ValueError otherwise.
    fn eval<'py>(
        &self,
        py: Python<'py>,
        q: Vector<'py>,
        qd: Vector<'py>,
        qdd: Vector<'py>,
    ) -> PyResult<Evaluation<'py>> {
        let cols = 3 * self.inner.dof();
        let mut y = [0.0; 6];
        let mut jac = vec![0.0; 6 * cols];
        self.inner
            .eval(
                &entries(&q),
                &entries(&qd),
                &entries(&qdd),
                &mut y,
                Some(&mut jac),
            )
            .map_err(py_err)?;
        let jac = Array2::from_shape_vec((6, cols), jac).expect("6 x 3·dof entries");
        Ok((PyArray1::from_slice(py, &y), jac.into_pyarray(py)))
    }

    fn __repr__(&self) -> String {
        format!("Chain({:?}, dof={})", self.inner.name(), self.inner.dof())
    }
}

/// The command of one MPC step: accelerations `qdd` to apply for `dt`,
/// the state `q_next`, `qd_next` they lead to, `status` (`solved`,
/// `reduced-accuracy`, `fallback`) and `fallback` (why, or None).
#[pyclass(name = "Command", module = "cuegen", frozen)]
struct PyCommand {
    command: Command,
    dof: usize,
}

#[pymethods]
impl PyCommand {
    /// Commanded accelerations (dof,), within the limits.
    #[getter]
    fn qdd<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.command.qdd[..self.dof])
    }

    /// Positions after `dt` under `qdd` (dof,).
    #[getter]
    fn q_next<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.command.q_next[..self.dof])
    }

    /// Velocities after `dt` under `qdd` (dof,).
    #[getter]
    fn qd_next<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.command.qd_next[..self.dof])
    }

    /// `solved`, `reduced-accuracy` or `fallback`.
    #[getter]
    fn status(&self) -> &'static str {
        match self.command.status {
            s if s == StatusCode::Solved as i32 => StatusCode::Solved.name(),
            s if s == StatusCode::ReducedAccuracy as i32 => StatusCode::ReducedAccuracy.name(),
            _ => StatusCode::Fallback.name(),
        }
    }

    /// Why the step fell back (`non-finite-reference`, `solver-failed`,
    /// …), or None.
    #[getter]
    fn fallback(&self) -> Option<&'static str> {
        FallbackCode::from_number(self.command.fallback).and_then(FallbackCode::name)
    }

    fn __repr__(&self) -> String {
        format!(
            "Command(status={:?}, qdd={:?})",
            self.status(),
            &self.command.qdd[..self.dof]
        )
    }
}

/// Model-predictive motion cueing on a chain. Keyword arguments are the
/// fields of a configuration file's `[mpc]` table, in its units
/// (`dt=0.05, horizon=40, blocking="growing", false_rotation_limit=3.0`
/// in °/s, `weights={"specific_force": [20, 20, 10]}`, …); without any,
/// the chain's own settings (its configuration's table, the defaults for
/// a preset). `mode` is `rti` (default), `sqp`, `lti` or `mrp`.
#[pyclass(name = "Mpc", module = "cuegen", unsendable)]
struct PyMpc {
    inner: OpenMpc,
    /// The reference window, reused from step to step.
    window: Vec<[f64; 6]>,
}

#[pymethods]
impl PyMpc {
    #[new]
    #[pyo3(signature = (chain, *, mode = "rti", **settings))]
    fn new(chain: &PyChain, mode: &str, settings: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let cue_mode: CueMode = mode.parse().map_err(value_error)?;
        let mode = cue_mode.mpc_mode().ok_or_else(|| {
            PyValueError::new_err(format!(
                "mode `{mode}` is not an MPC mode: expected rti, sqp, lti or mrp"
            ))
        })?;
        let base = chain.inner.resolved().settings();
        let settings = settings_of(settings, "Mpc(**settings)", base)?;
        let inner = OpenMpc::new(&chain.inner, Some(settings), mode).map_err(py_err)?;
        Ok(PyMpc {
            window: Vec::with_capacity(inner.horizon()),
            inner,
        })
    }

    /// Horizon in steps: the rows of a full reference window.
    #[getter]
    fn horizon(&self) -> usize {
        self.inner.horizon()
    }

    /// Controller step, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.inner.dt()
    }

    /// One control step from the measured `q`, `qd` (dof,) on `reference`
    /// (rows, 6): rows `[f_x, f_y, f_z, omega_x, omega_y, omega_z]` at
    /// `dt`, row 0 now (past the horizon ignored, fewer rows hold the
    /// last). Raises ValueError for wrong shapes or non-finite values.
    fn step(
        &mut self,
        q: Vector<'_>,
        qd: Vector<'_>,
        reference: Matrix<'_>,
    ) -> PyResult<PyCommand> {
        let r = reference.as_array();
        if r.ncols() != 6 {
            return Err(PyValueError::new_err(format!(
                "`reference` has shape ({}, {}), expected (horizon, 6) = ({}, 6)",
                r.nrows(),
                r.ncols(),
                self.inner.horizon()
            )));
        }
        self.window.clear();
        self.window.extend(
            r.rows()
                .into_iter()
                .map(|row| std::array::from_fn(|c| row[c])),
        );
        let mut command = Command::default();
        self.inner
            .step(&entries(&q), &entries(&qd), &self.window, &mut command)
            .map_err(py_err)?;
        Ok(PyCommand {
            command,
            dof: self.inner.dof(),
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "Mpc(dof={}, dt={}, horizon={})",
            self.inner.dof(),
            self.inner.dt(),
            self.inner.horizon()
        )
    }
}

/// Runs motion cueing in closed loop, as `cuegen cue`: the chain
/// (`preset=` or `config=`), the vehicle motion (`scenario=` or the CSV
/// file `input=`), the mode (`rti`, `sqp`, `lti`, `mrp`, `washout`,
/// `washout-oracle`) and `[mpc]` settings as keyword arguments (as for
/// `Mpc`: each over the chain's own, as the CLI's flags). Returns a dict:
/// `t` (steps,), `q`, `qd`, `qdd` (steps, dof), `f`, `f_reference`,
/// `omega`, `omega_reference` (steps, 3), `dof_names` and `summary`, the
/// object `cuegen cue --json` prints.
#[pyfunction]
#[pyo3(signature = (preset = None, scenario = None, mode = "rti", *, config = None, input = None, **settings))]
fn cue<'py>(
    py: Python<'py>,
    preset: Option<&str>,
    scenario: Option<&str>,
    mode: &str,
    config: Option<PathBuf>,
    input: Option<PathBuf>,
    settings: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut chain = match (preset, &config) {
        (Some(p), None) => ResolvedChain::preset(p.parse().map_err(value_error)?),
        (None, Some(path)) => ResolvedChain::config(path).map_err(|e| py_err(e.into()))?,
        _ => {
            return Err(PyValueError::new_err(
                "give exactly one of preset= and config=",
            ))
        }
    };
    let source = match (scenario, input) {
        (Some(s), None) => ReferenceSource::Scenario(s.parse().map_err(value_error)?),
        (None, Some(path)) => ReferenceSource::Csv(path),
        _ => {
            return Err(PyValueError::new_err(
                "give exactly one of scenario= and input=",
            ))
        }
    };
    let mode: CueMode = mode.parse().map_err(value_error)?;
    // The washout-oracle mode's tuning is the scenario's, as on the CLI.
    if let ReferenceSource::Scenario(s) = &source {
        chain = chain.with_oracle(*s);
    }
    let builder = settings_of(settings, "cue(**settings)", chain.settings())?;
    let study = |e: cuegen::Error| py_err(e.into());
    let s = builder.build().map_err(|e| py_err(e.into()))?;
    let measure = cuegen::cue::metrics_settings(&s).map_err(|e| py_err(e.into()))?;
    let reference = source.load(s.dt()).map_err(study)?;
    let run = RunSettings::new(mode, s);
    let s = &run.settings;
    let sim = cuegen::cue::run(&chain, &reference, &run, &mut || {}).map_err(study)?;
    let plant = chain.chain(kinematics_gen::Variant::Exact).map_err(study)?;
    let names = plant.dof_names();
    let m = sim.metrics_with(&measure);
    let scenario = source.name();
    let info = RunInfo::new(&run, chain.name(), &scenario, names, 1.0 / s.dt());
    let summary = serde_json::to_string(&CueSummary::new(&info, &sim, &m))
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    let records = sim.records();
    let rows = |n: usize, f: &dyn Fn(&studies::Record) -> &[f64]| {
        let flat: Vec<f64> = records.iter().flat_map(|r| f(r).iter().copied()).collect();
        Array2::from_shape_vec((records.len(), n), flat)
            .expect("every record has n entries")
            .into_pyarray(py)
    };
    let n = names.len();
    let out = PyDict::new(py);
    let t: Vec<f64> = (0..records.len()).map(|k| k as f64 * sim.dt()).collect();
    out.set_item("t", PyArray1::from_vec(py, t))?;
    out.set_item("q", rows(n, &|r| &r.q))?;
    out.set_item("qd", rows(n, &|r| &r.qd))?;
    out.set_item("qdd", rows(n, &|r| &r.qdd))?;
    out.set_item("f", rows(3, &|r| &r.y[..3]))?;
    out.set_item("f_reference", rows(3, &|r| &r.y_ref[..3]))?;
    out.set_item("omega", rows(3, &|r| &r.y[3..]))?;
    out.set_item("omega_reference", rows(3, &|r| &r.y_ref[3..]))?;
    out.set_item("dof_names", names.to_vec())?;
    let json = py.import("json")?;
    out.set_item("summary", json.call_method1("loads", (summary,))?)?;
    Ok(out)
}

/// Kinematic chains of driving-simulator motion systems and MPC motion
/// cueing: `Chain`, `Mpc`, `cue`.
#[pymodule]
#[pyo3(name = "cuegen")]
fn python_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyChain>()?;
    m.add_class::<PyMpc>()?;
    m.add_class::<PyCommand>()?;
    m.add_function(wrap_pyfunction!(cue, m)?)?;
    m.add("MAX_DOF", cuegen_capi::CUEGEN_MAX_DOF)?;
    Ok(())
}
