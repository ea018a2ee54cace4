//! `cuegen eval`: a chain's outputs and dense Jacobian at one state.

use std::fmt::Write;

use serde::Serialize;

use crate::chain_arg::LoadedChain;
use crate::cli::EvalArgs;
use crate::error::CliError;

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
}

/// Parses a comma-separated list of `n` finite numbers given to `--{flag}`.
pub fn parse_values(
    flag: &str,
    text: Option<&str>,
    names: &[String],
) -> Result<Vec<f64>, CliError> {
    let n = names.len();
    let Some(text) = text else {
        return Ok(vec![0.0; n]);
    };
    let values: Vec<f64> = text
        .split(',')
        .enumerate()
        .map(|(i, s)| {
            let v: f64 = s.trim().parse().map_err(|_| {
                CliError::Input(format!(
                    "--{flag}: value {} (`{}`) is not a number",
                    i + 1,
                    s.trim()
                ))
            })?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(CliError::Input(format!(
                    "--{flag}: value {} ({}) must be finite",
                    i + 1,
                    names.get(i).map_or("?", |s| s)
                )))
            }
        })
        .collect::<Result<_, _>>()?;
    if values.len() != n {
        return Err(CliError::Input(format!(
            "--{flag}: {} values given, the chain has {n} DoFs: {}",
            values.len(),
            names.join(",")
        )));
    }
    Ok(values)
}

/// Column names of the Jacobian: `q` names, then `_dot`, then `_ddot`.
pub fn jacobian_columns(names: &[String]) -> Vec<String> {
    let mut cols = names.to_vec();
    cols.extend(names.iter().map(|n| format!("{n}_dot")));
    cols.extend(names.iter().map(|n| format!("{n}_ddot")));
    cols
}

/// Evaluates and prints.
pub fn run(args: &EvalArgs) -> Result<String, CliError> {
    let mut out = String::new();
    let mut chain = LoadedChain::load(&args.chain, args.variant)?;
    let names = chain.dof_names();
    let q = parse_values("q", args.q.as_deref(), &names)?;
    let qd = parse_values("qd", args.qd.as_deref(), &names)?;
    let qdd = parse_values("qdd", args.qdd.as_deref(), &names)?;
    let o = chain.outputs(&q, &qd, &qdd);
    let (rows, cols) = chain.pattern();
    let mut y = [0.0; 6];
    let mut values = vec![0.0; rows.len()];
    chain.eval_with_jacobian(&q, &qd, &qdd, &mut y, &mut values);
    let mut dense = vec![vec![0.0; 3 * names.len()]; 6];
    for ((&r, &c), &v) in rows.iter().zip(&cols).zip(&values) {
        dense[r][c] = v;
    }
    let columns = jacobian_columns(&names);
    if args.json {
        let json = EvalJson {
            chain: chain.name(),
            variant: args.variant.name().to_owned(),
            dof_names: names,
            f_crp: o.f_crp,
            f_mrp: o.f_mrp,
            omega: o.omega,
            omega_dot: o.omega_dot,
            jacobian: dense,
            jacobian_columns: columns,
            backend: chain.backend().to_owned(),
        };
        let text = serde_json::to_string(&json).map_err(|e| CliError::Runtime(e.to_string()))?;
        return Ok(text + "\n");
    }
    let _ = writeln!(
        out,
        "chain {} ({} variant, {} DoFs, {} backend)",
        chain.name(),
        args.variant,
        names.len(),
        chain.backend()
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
    Ok(out)
}
