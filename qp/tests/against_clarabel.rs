//! The Riccati solver against Clarabel on the same stage QPs, and against
//! the KKT conditions evaluated here from the description alone.

#![allow(clippy::needless_range_loop)]

mod common;

use common::{random_qp, Rng};
use qp::{ClarabelSettings, ClarabelStageSolver, Outcome, RiccatiSolver, Settings, StageQp};

const CLARABEL: ClarabelSettings = ClarabelSettings {
    max_iterations: 200,
    tolerance: 1e-10,
    iterative_refinement: true,
    deadlines: false,
};

/// The largest KKT residual of the Riccati solution, computed from the
/// description: stationarity in every `z_k` (with the dynamics
/// multipliers; relative to the largest term of the cost's gradient, at
/// least 1) and `ζ` (relative to its penalty, at least 1), primal
/// feasibility of the dynamics, rows, quadratic rows and slacks
/// (absolute), complementarity `Σ λ·|g|` (relative to the objective, at
/// least 1), and the signs of the multipliers.
fn kkt_residual(qp: &StageQp, s: &RiccatiSolver) -> f64 {
    let (nx, nu, nz, m) = (qp.nx(), qp.nu(), qp.nz(), qp.horizon());
    let mut worst: f64 = 0.0;
    let mut stationarity: f64 = 0.0;
    let mut scale: f64 = 1.0;
    let mut complementarity = 0.0;
    let mut grad = vec![0.0; nz];
    for k in 0..=m {
        let z = s.z(k);
        let zeta = s.slacks(k);
        let (h, g) = qp.cost(k);
        for i in 0..nz {
            let hz: f64 = (0..nz).map(|j| h[j * nz + i] * z[j]).sum();
            grad[i] = g[i] + hz;
            scale = scale.max(g[i].abs()).max(hz.abs());
        }
        let mut zeta_grad: Vec<f64> = (0..zeta.len()).map(|_| 0.0).collect();
        let (rows, quads, slacks) = qp.counts(k);
        let probe = qp.probe(k);
        for r in 0..rows {
            let (idx, val, lo, hi, slack) = probe.row(r);
            let az: f64 = idx.iter().zip(val).map(|(&i, &v)| v * z[i]).sum();
            let relax = slack.map_or(0.0, |(j, c)| c * zeta[j]);
            let (lu, ll) = s.row_multipliers(k, r);
            for (&i, &v) in idx.iter().zip(val) {
                grad[i] += (lu - ll) * v;
            }
            if let Some((j, c)) = slack {
                zeta_grad[j] -= (lu + ll) * c;
            }
            let (gu, gl) = (az - relax - hi, lo - az - relax);
            worst = worst.max(gu.max(0.0)).max(gl.max(0.0));
            complementarity += (lu * gu).abs() + (ll * gl).abs();
            assert!(lu >= 0.0 && ll >= 0.0);
        }
        for qi in 0..quads {
            let (vi, vv, v0, di, dv, e, slack) = probe.quad(qi);
            let w: f64 = vi.iter().zip(vv).map(|(&i, &v)| v * z[i]).sum::<f64>() + v0;
            let dz: f64 = di.iter().zip(dv).map(|(&i, &v)| v * z[i]).sum();
            let relax = slack.map_or(0.0, |(j, c)| c * zeta[j]);
            let l = s.quad_multiplier(k, qi);
            for (&i, &v) in vi.iter().zip(vv) {
                grad[i] += l * 2.0 * w * v;
            }
            for (&i, &v) in di.iter().zip(dv) {
                grad[i] -= l * v;
            }
            if let Some((j, c)) = slack {
                zeta_grad[j] -= l * c;
            }
            let gq = w * w - e - dz - relax;
            worst = worst.max(gq.max(0.0));
            complementarity += (l * gq).abs();
        }
        for j in 0..slacks {
            let l = s.slack_multiplier(k, j);
            zeta_grad[j] += probe.penalty(j) - l;
            worst = worst.max((-zeta[j]).max(0.0));
            complementarity += (l * zeta[j]).abs();
            worst = worst.max((zeta_grad[j] / probe.penalty(j).max(1.0)).abs());
        }
        if k > 0 {
            for i in 0..nx {
                grad[nu + i] -= s.dynamics_multiplier(k)[i];
            }
        }
        if k < m {
            let (idx, val, offset) = probe.dynamics();
            let next = s.z(k + 1);
            let mut x = offset.to_vec();
            for (&(r, c), &v) in idx.iter().zip(val) {
                x[r] += v * z[c];
                grad[c] += v * s.dynamics_multiplier(k + 1)[r];
            }
            for i in 0..nx {
                worst = worst.max((x[i] - next[nu + i]).abs());
            }
        }
        let vars = match k {
            0 => 0..nu,
            k if k == m => nu..nz,
            _ => 0..nz,
        };
        for i in vars {
            stationarity = stationarity.max(grad[i].abs());
        }
    }
    let objective = s.objective().abs().max(1.0);
    worst
        .max(stationarity / scale)
        .max(complementarity / objective)
}

/// On random cueing-shaped QPs (1 to 4 DoF, 2 to 10 stages, with and
/// without leg rows, starts outside the state bounds) the Riccati solver
/// at tolerance 1e-8 solves, its KKT residuals are below 1e-7, and it agrees with Clarabel:
/// objective to 1e-6 relative, inputs to 1e-4 of their range.
#[test]
fn matches_clarabel_on_random_stage_qps() {
    let mut rng = Rng(7);
    let mut iterations = Vec::new();
    for case in 0..60 {
        let n = rng.int(1, 4);
        let m = rng.int(2, 10);
        let legs = case % 2 == 0;
        let qp = random_qp(&mut rng, n, m, legs);
        let settings = Settings {
            tolerance: 1e-8,
            ..Settings::default()
        };
        let mut riccati = RiccatiSolver::new(&qp, settings);
        let outcome = riccati.solve(&qp, None);
        // Reduced: stopped at the dual residual's rounding floor; the KKT
        // check below decides.
        assert!(
            matches!(outcome, Outcome::Solved | Outcome::Reduced),
            "case {case}: n {n}, m {m}: {outcome:?}"
        );
        iterations.push(riccati.iterations());
        let kkt = kkt_residual(&qp, &riccati);
        assert!(kkt < 1e-7, "case {case}: KKT residual {kkt:e}");
        let mut clarabel = ClarabelStageSolver::new(&qp, &CLARABEL).unwrap();
        let (c_outcome, _) = clarabel.solve(&qp, None);
        assert_eq!(c_outcome, Outcome::Solved, "case {case}: Clarabel");
        let (a, b) = (riccati.objective(), clarabel.objective());
        assert!(
            (a - b).abs() <= 1e-6 * a.abs().max(b.abs()).max(1.0),
            "case {case}: objective {a} vs {b}"
        );
        let mut z = vec![0.0; qp.nz()];
        for k in 0..m {
            clarabel.z(&qp, k, &mut z);
            for i in 0..n {
                let range = 2.0 * (2.0 + i as f64);
                let d = (riccati.input(k)[i] - z[i]).abs();
                assert!(d <= 1e-4 * range, "case {case}: stage {k} input {i}: {d:e}");
            }
        }
    }
    iterations.sort_unstable();
    println!(
        "iterations: median {}, max {}",
        iterations[iterations.len() / 2],
        iterations.last().unwrap()
    );
}

/// Solves `qps` in turn with one solver (each from the zero start) and
/// returns every solution's `z` as bits, and the iterations.
fn solve_sequence(qps: &[StageQp], settings: Settings) -> (Vec<u64>, Vec<u32>) {
    let mut solver = RiccatiSolver::new(&qps[0], settings);
    let (mut bits, mut iterations) = (Vec::new(), Vec::new());
    for qp in qps {
        for k in 0..qp.horizon() {
            solver.input_mut(k).fill(0.0);
        }
        solver.solve(qp, None);
        for k in 0..=qp.horizon() {
            bits.extend(solver.z(k).iter().map(|v| v.to_bits()));
        }
        iterations.push(solver.iterations());
    }
    (bits, iterations)
}

/// The same data give bit-identical results: the same sequence of QPs
/// through two solvers (warm-started from each one's last solution), and,
/// cold, one QP whatever the solver solved before.
#[test]
fn deterministic() {
    let mut rng = Rng(11);
    let qp = random_qp(&mut rng, 3, 6, true);
    let other = random_qp(&mut rng, 3, 6, true);
    let sequence = [other.clone(), qp.clone(), other.clone()];
    assert_eq!(
        solve_sequence(&sequence, Settings::default()),
        solve_sequence(&sequence, Settings::default())
    );
    let cold = Settings {
        warm_start: false,
        ..Settings::default()
    };
    let (alone, _) = solve_sequence(std::slice::from_ref(&qp), cold);
    let (after_other, _) = solve_sequence(&[other, qp], cold);
    assert_eq!(alone, after_other[after_other.len() - alone.len()..]);
}

/// A warm start from another QP's solution (the worst case of a changed
/// active set) solves to the KKT residuals of the cold start and agrees
/// with it as the cold start agrees with Clarabel (objective 1e-6
/// relative, inputs 1e-4 of their range), on random QPs.
#[test]
fn warm_start_reaches_the_cold_solution() {
    let mut rng = Rng(23);
    let settings = |warm_start| Settings {
        tolerance: 1e-8,
        warm_start,
        ..Settings::default()
    };
    let mut retried = 0;
    for case in 0..20 {
        let (n, m, legs) = (rng.int(1, 4), rng.int(2, 8), case % 2 == 0);
        let qp = random_qp(&mut rng, n, m, legs);
        let previous = random_qp(&mut rng, n, m, legs);
        let mut cold = RiccatiSolver::new(&qp, settings(false));
        assert!(matches!(
            cold.solve(&qp, None),
            Outcome::Solved | Outcome::Reduced
        ));
        let mut warm = RiccatiSolver::new(&qp, settings(true));
        warm.solve(&previous, None);
        for k in 0..m {
            warm.input_mut(k).fill(0.0);
        }
        let outcome = warm.solve(&qp, None);
        assert!(
            matches!(outcome, Outcome::Solved | Outcome::Reduced),
            "case {case}: {outcome:?}"
        );
        retried += u32::from(warm.retried_cold());
        let kkt = kkt_residual(&qp, &warm);
        assert!(kkt < 1e-7, "case {case}: KKT residual {kkt:e}");
        let (a, b) = (warm.objective(), cold.objective());
        assert!(
            (a - b).abs() <= 1e-6 * a.abs().max(b.abs()).max(1.0),
            "case {case}: objective {a} vs {b}"
        );
        for k in 0..m {
            for i in 0..n {
                let range = 2.0 * (2.0 + i as f64);
                let d = (warm.input(k)[i] - cold.input(k)[i]).abs();
                assert!(d <= 1e-4 * range, "case {case}: stage {k} input {i}: {d:e}");
            }
        }
    }
    println!("warm starts retried cold: {retried} of 20");
    assert!(retried <= 2, "{retried} of 20 warm starts failed");
}
