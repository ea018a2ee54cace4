//! Settings defaults and validation, and the set-up errors of `Mpc::new`,
//! each carrying its data.

use crate::common;

use common::Hexapod;
use mpc::{Chain, Error, Limits, Mode, Mpc, Settings, Weights};
use std::time::Duration;

/// The documented defaults.
#[test]
fn defaults() {
    let s = Settings::default();
    assert_eq!((s.horizon(), s.dt(), s.mode()), (40, 0.05, Mode::Rti));
    assert_eq!(s.false_rotation_limit(), Some(3f64.to_radians()));
    assert_eq!(
        (s.sqp_max_iterations(), s.solver_max_iterations()),
        (20, 100)
    );
    assert_eq!(
        (s.solver_tolerance(), s.iterative_refinement(), s.deadline()),
        (1e-7, false, None)
    );
    assert_eq!(s.weights(), &Weights::default());
    assert_eq!(Settings::builder().build().unwrap(), s);
}

fn field_of(r: Result<Settings, Error>) -> &'static str {
    match r {
        Err(Error::InvalidSetting { field, .. }) => field,
        other => panic!("expected InvalidSetting, got {other:?}"),
    }
}

/// Out-of-range values are rejected and named.
#[test]
fn builder_rejects_bad_values() {
    let b = Settings::builder;
    assert_eq!(field_of(b().horizon(0).build()), "horizon");
    assert_eq!(field_of(b().dt(0.0).build()), "dt");
    assert_eq!(field_of(b().dt(f64::NAN).build()), "dt");
    assert_eq!(
        field_of(b().false_rotation_limit(Some(-1.0)).build()),
        "false_rotation_limit"
    );
    assert_eq!(
        field_of(b().false_rotation_penalty(0.0).build()),
        "false_rotation_penalty"
    );
    assert_eq!(
        field_of(b().sqp_max_iterations(0).build()),
        "sqp_max_iterations"
    );
    assert_eq!(
        field_of(b().solver_tolerance(0.1).build()),
        "solver_tolerance"
    );
    assert_eq!(
        field_of(b().deadline(Some(Duration::ZERO)).build()),
        "deadline"
    );
    let weights = Weights {
        position: -1.0,
        ..Weights::default()
    };
    assert_eq!(field_of(b().weights(weights).build()), "weights.position");
    let weights = Weights {
        input: 0.0,
        ..Weights::default()
    };
    assert_eq!(field_of(b().weights(weights).build()), "weights.input");
    let weights = Weights {
        body_rate: [1.0, f64::INFINITY, 1.0],
        ..Weights::default()
    };
    assert_eq!(
        field_of(b().weights(weights).build()),
        "weights.body_rate[1]"
    );
    assert!(b().false_rotation_limit(None).build().is_ok());
}

/// A hexapod with edited DoF names, limits or Jacobian pattern.
struct Edited {
    inner: Hexapod,
    names: [&'static str; 6],
    limits: Limits,
    rows: Vec<usize>,
}

impl Chain for Edited {
    fn dof(&self) -> usize {
        6
    }
    fn dof_names(&self) -> &[&str] {
        &self.names
    }
    fn limits(&self) -> &Limits {
        &self.limits
    }
    fn jacobian_rows(&self) -> &[usize] {
        &self.rows
    }
    fn jacobian_cols(&self) -> &[usize] {
        self.inner.jacobian_cols()
    }
    fn eval(&self, q: &[f64], qd: &[f64], qdd: &[f64], y: &mut [f64; 6]) {
        self.inner.eval(q, qd, qdd, y)
    }
    fn eval_with_jacobian(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        y: &mut [f64; 6],
        jac: &mut [f64],
    ) {
        self.inner.eval_with_jacobian(q, qd, qdd, y, jac)
    }
}

fn edited(f: impl FnOnce(&mut Edited)) -> Edited {
    let inner = Hexapod::crp();
    let mut e = Edited {
        names: ["x_h", "y_h", "z_h", "phi", "theta", "psi"],
        limits: inner.limits().clone(),
        rows: inner.jacobian_rows().to_vec(),
        inner,
    };
    f(&mut e);
    e
}

/// `Mpc::new` rejects bad limits, patterns, a missing MRP chain and a step
/// so long that the braking margin eats the workspace.
#[test]
fn mpc_set_up_errors() {
    let s = Settings::default();
    let err = Mpc::new(edited(|e| e.limits.qdd_min[4] = 0.0), s.clone())
        .err()
        .unwrap();
    assert!(
        matches!(err, Error::InvalidLimit { dof: 4, ref name, field: "qdd_min", .. } if name == "theta")
    );
    let err = Mpc::new(edited(|e| e.limits.q_max.truncate(5)), s.clone())
        .err()
        .unwrap();
    assert_eq!(
        err,
        Error::DimensionMismatch {
            what: "q_max",
            expected: 6,
            got: 5
        }
    );
    let err = Mpc::new(edited(|e| e.rows[17] = 6), s.clone())
        .err()
        .unwrap();
    assert_eq!(
        err,
        Error::InvalidJacobianPattern {
            index: 17,
            row: 6,
            col: 17,
            cols: 18
        }
    );
    // Entry 18 (row 1, col 0) moved onto entry 0 (row 0, col 0).
    let err = Mpc::new(edited(|e| e.rows[18] = 0), s.clone())
        .err()
        .unwrap();
    assert!(matches!(
        err,
        Error::InvalidJacobianPattern {
            index: 18,
            row: 0,
            col: 0,
            ..
        }
    ));
    let mrp = Settings::builder().mode(Mode::Mrp).build().unwrap();
    assert_eq!(
        Mpc::new(Hexapod::at([0.0; 3]), mrp.clone()).err(),
        Some(Error::MrpUnavailable)
    );
    assert!(Mpc::new(Hexapod::crp(), mrp).is_ok());
    // 5 m/s² · (1 s)² / 4 = 1.25 m > 0.28 m.
    let long = Settings::builder().dt(1.0).build().unwrap();
    assert!(matches!(
        Mpc::new(Hexapod::crp(), long).err(),
        Some(Error::InvalidSetting { field: "dt", .. })
    ));
}

/// A validated `Settings` travels after parsing: changing its mode or
/// deadline checks only that rule, a weight given alone over a builder
/// keeps the others, and a builder made from the settings builds them
/// again unchanged.
#[test]
fn validated_settings_change_one_rule_at_a_time() {
    use mpc::{CueObjective, Weight};
    let perceived = Settings::builder()
        .objective(CueObjective::Perceived)
        .build()
        .unwrap();
    assert_eq!(perceived.to_builder().build().unwrap(), perceived);
    assert_eq!(
        perceived.clone().with_mode(Mode::Mrp).unwrap().mode(),
        Mode::Mrp
    );
    assert_eq!(
        field_of(perceived.clone().with_mode(Mode::Sqp)),
        "objective"
    );
    assert_eq!(
        field_of(perceived.clone().with_deadline(Some(Duration::ZERO))),
        "deadline"
    );
    let ms = Some(Duration::from_millis(8));
    assert_eq!(perceived.with_deadline(ms).unwrap().deadline(), ms);

    let base = Settings::builder()
        .weight(Weight::SpecificForce, &[1.0, 2.0, 3.0])
        .unwrap();
    let s = base.weight(Weight::Input, &[0.2]).unwrap().build().unwrap();
    assert_eq!(
        (s.weights().specific_force, s.weights().input),
        ([1.0, 2.0, 3.0], 0.2)
    );
    assert!(Settings::builder()
        .weight(Weight::Input, &[1.0, 2.0])
        .is_err());
}
