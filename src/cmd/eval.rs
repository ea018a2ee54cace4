//! `cuegen eval`: a chain's outputs and dense Jacobian at one state.

use std::fmt::Write;

use mpc::{Chain, LegOutputs};
use serde::Serialize;

use crate::cli::EvalArgs;
use crate::cli_error::{CliError, ListProblem};
use crate::output;

/// The `--json` output (a contract: fields are only ever added).
#[derive(Serialize)]
struct EvalJson {
    chain: String,
    variant: String,
    dof_names: Vec<String>,
    f_crp: [f64; 3],
    f_mrp: [f64; 3],
    omega: [f64; 3],
    omega_dot: [f64; 3],
    jacobian: Vec<Vec<f64>>,
    jacobian_columns: Vec<String>,
    backend: String,
    /// With a hexapod geometry: the six leg lengths, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    leg_lengths: Option<[f64; 6]>,
    /// With a hexapod geometry: leg velocities `J q̇`, m/s.
    #[serde(skip_serializing_if = "Option::is_none")]
    leg_velocities: Option<[f64; 6]>,
    /// With a hexapod geometry: leg accelerations `J q̈ + J̇ q̇`, m/s².
    #[serde(skip_serializing_if = "Option::is_none")]
    leg_accelerations: Option<[f64; 6]>,
    /// With a hexapod geometry: `∂l/∂(q, q̇, q̈)`, 6 rows × the columns of
    /// `jacobian` (the legs depend on `q` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    leg_jacobian: Option<Vec<Vec<f64>>>,
}

/// The legs of `chain` at a state: outputs and the dense Jacobian (6 ×
/// 3n), if it has a hexapod geometry.
fn legs(
    chain: &dyn Chain,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Option<(LegOutputs, Vec<Vec<f64>>)> {
    let legs = chain.legs()?;
    let (rows, cols) = (legs.leg_jacobian_rows(), legs.leg_jacobian_cols());
    let (mut out, mut values) = (LegOutputs::default(), vec![0.0; rows.len()]);
    legs.eval_legs(q, qd, qdd, &mut out, &mut values);
    let mut dense = vec![vec![0.0; 3 * q.len()]; 6];
    for ((&r, &c), &v) in rows.iter().zip(cols).zip(&values) {
        dense[r][c] = v;
    }
    Some((out, dense))
}

/// Parses a comma-separated list of one finite number per DoF (`names`)
/// given to `--{flag}`; all zero if the flag is absent.
fn parse_values(
    flag: &'static str,
    text: Option<&str>,
    names: &[String],
) -> Result<Vec<f64>, CliError> {
    let Some(text) = text else {
        return Ok(vec![0.0; names.len()]);
    };
    let problem = |problem| CliError::FlagList { flag, problem };
    let values: Vec<f64> = text
        .split(',')
        .enumerate()
        .map(|(i, s)| {
            let v: f64 = s.trim().parse().map_err(|_| {
                problem(ListProblem::NotANumber {
                    index: i + 1,
                    text: s.trim().to_owned(),
                })
            })?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(problem(ListProblem::NonFinite {
                    index: i + 1,
                    dof: names.get(i).map_or("?", |s| s).to_owned(),
                }))
            }
        })
        .collect::<Result<_, _>>()?;
    if values.len() != names.len() {
        return Err(problem(ListProblem::Count {
            given: values.len(),
            names: names.to_vec(),
        }));
    }
    Ok(values)
}

/// Column names of the Jacobian: `q` names, then `_dot`, then `_ddot`.
fn jacobian_columns(names: &[String]) -> Vec<String> {
    let mut cols = names.to_vec();
    cols.extend(names.iter().map(|n| format!("{n}_dot")));
    cols.extend(names.iter().map(|n| format!("{n}_ddot")));
    cols
}

/// Evaluates and prints.
pub fn run(args: &EvalArgs) -> Result<String, CliError> {
    let mut out = String::new();
    let resolved = args.chain.resolve_chain()?;
    let chain = resolved.chain(args.variant)?;
    let names: Vec<String> = chain.dof_names().iter().map(|n| (*n).to_owned()).collect();
    let q = parse_values("q", args.q.as_deref(), &names)?;
    let qd = parse_values("qd", args.qd.as_deref(), &names)?;
    let qdd = parse_values("qdd", args.qdd.as_deref(), &names)?;
    let o = chain
        .outputs(&q, &qd, &qdd)
        .expect("generated and tape chains offer all outputs");
    let (rows, cols) = (chain.jacobian_rows(), chain.jacobian_cols());
    let mut y = [0.0; 6];
    let mut values = vec![0.0; rows.len()];
    chain.eval_with_jacobian(&q, &qd, &qdd, &mut y, &mut values);
    let mut dense = vec![vec![0.0; 3 * names.len()]; 6];
    for ((&r, &c), &v) in rows.iter().zip(cols).zip(&values) {
        dense[r][c] = v;
    }
    let columns = jacobian_columns(&names);
    let backend = chain.backend().to_string();
    let legs = legs(&chain, &q, &qd, &qdd);
    if args.json {
        return output::json(&EvalJson {
            chain: resolved.name().to_owned(),
            variant: args.variant.name().to_owned(),
            dof_names: names,
            f_crp: o.f_crp,
            f_mrp: o.f_mrp,
            omega: o.omega,
            omega_dot: o.omega_dot,
            jacobian: dense,
            jacobian_columns: columns,
            backend,
            leg_lengths: legs.as_ref().map(|(l, _)| l.length),
            leg_velocities: legs.as_ref().map(|(l, _)| l.velocity),
            leg_accelerations: legs.as_ref().map(|(l, _)| l.acceleration),
            leg_jacobian: legs.map(|(_, j)| j),
        });
    }
    let _ = writeln!(
        out,
        "chain {} ({} variant, {} DoFs, {backend} backend)",
        resolved.name(),
        args.variant,
        names.len(),
    );
    let _ = writeln!(out, "{:>12} {:>12} {:>12} {:>12}", "dof", "q", "qd", "qdd");
    for (i, n) in names.iter().enumerate() {
        let _ = writeln!(
            out,
            "{n:>12} {:>12.6} {:>12.6} {:>12.6}",
            q[i], qd[i], qdd[i]
        );
    }
    let v3 = |v: [f64; 3]| format!("[{:>12.6} {:>12.6} {:>12.6}]", v[0], v[1], v[2]);
    out.push('\n');
    let _ = writeln!(
        out,
        "f_crp     {}  m/s²   specific force at the CRP, body frame",
        v3(o.f_crp)
    );
    let _ = writeln!(
        out,
        "f_mrp     {}  m/s²   specific force at the MRP, body frame",
        v3(o.f_mrp)
    );
    let _ = writeln!(out, "omega     {}  rad/s  body rates", v3(o.omega));
    let _ = writeln!(
        out,
        "omega_dot {}  rad/s² angular acceleration",
        v3(o.omega_dot)
    );
    out.push('\n');
    let _ = writeln!(
        out,
        "Jacobian of y = [f_crp; omega] (one line per column, {} nonzeros):",
        rows.len()
    );
    let _ = writeln!(
        out,
        "{:>14} {:>11} {:>11} {:>11} {:>11} {:>11} {:>11}",
        "", "f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z"
    );
    for (c, name) in columns.iter().enumerate() {
        let cells: Vec<String> = (0..6).map(|r| format!("{:>11.5}", dense[r][c])).collect();
        let _ = writeln!(out, "{name:>14} {}", cells.join(" "));
    }
    if let Some((l, jac)) = legs {
        let _ = writeln!(out, "\nLegs (m, m/s, m/s²) and ∂l/∂q:");
        let _ = writeln!(
            out,
            "{:>8} {:>10} {:>10} {:>10}   {}",
            "leg",
            "length",
            "velocity",
            "accel.",
            names.join(" ")
        );
        for (i, row) in jac.iter().enumerate() {
            let cells: Vec<String> = row[..names.len()]
                .iter()
                .map(|v| format!("{v:>8.4}"))
                .collect();
            let _ = writeln!(
                out,
                "{:>8} {:>10.6} {:>10.6} {:>10.6}   {}",
                format!("leg_{}", i + 1),
                l.length[i],
                l.velocity[i],
                l.acceleration[i],
                cells.join(" ")
            );
        }
    }
    Ok(out)
}
