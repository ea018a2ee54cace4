//! Cueing and timing metrics of a closed-loop run.

use std::time::Duration;

use crate::integrator;
use crate::simulate::Simulation;

/// Metrics of a [`Simulation`]. Channels are `[f_x, f_y, f_z, ω_x, ω_y, ω_z]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Metrics {
    /// Root-mean-square error of achieved minus reference outputs.
    pub rmse: [f64; 6],
    /// Pearson correlation of achieved and reference outputs (NaN when
    /// either is constant).
    pub correlation: [f64; 6],
    /// Per DoF, the largest `|q| / limit` over the run, including the
    /// extremes between samples (`limit` = `q_max` for `q ≥ 0`, else
    /// `−q_min`); `≤ 1` means inside the workspace.
    pub workspace_use: Vec<f64>,
    /// Number of (step, DoF, quantity) triples outside a limit: position on
    /// the continuous step trajectory, velocity at the step's end,
    /// commanded acceleration.
    pub limit_violations: usize,
    /// Steps whose status is a fallback.
    pub fallbacks: usize,
    /// Mean interior-point iterations per step.
    pub solver_iterations_mean: f64,
    /// Median step time.
    pub step_time_p50: Duration,
    /// 99th-percentile step time (nearest rank).
    pub step_time_p99: Duration,
    /// Longest step time.
    pub step_time_max: Duration,
}

impl Metrics {
    pub(crate) fn new(sim: &Simulation) -> Self {
        let records = sim.records();
        let limits = sim.limits();
        let dt = sim.dt();
        let steps = records.len().max(1) as f64;
        let mut rmse = [0.0; 6];
        let mut correlation = [0.0; 6];
        for c in 0..6 {
            let (a, r): (Vec<f64>, Vec<f64>) = records.iter().map(|s| (s.y[c], s.y_ref[c])).unzip();
            rmse[c] = (a.iter().zip(&r).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / steps).sqrt();
            correlation[c] = pearson(&a, &r);
        }
        let mut workspace_use = vec![0.0f64; limits.q_max.len()];
        let mut limit_violations = 0;
        for s in records {
            for (i, used) in workspace_use.iter_mut().enumerate() {
                let (lo, hi) = integrator::position_range(s.q[i], s.qd[i], s.qdd[i], dt);
                let (_, qd1) = integrator::step(s.q[i], s.qd[i], s.qdd[i], dt);
                *used = used.max(hi / limits.q_max[i]).max(lo / limits.q_min[i]);
                limit_violations += usize::from(lo < limits.q_min[i] || hi > limits.q_max[i])
                    + usize::from(qd1 < limits.qd_min[i] || qd1 > limits.qd_max[i])
                    + usize::from(
                        !(s.qdd[i] >= limits.qdd_min[i] && s.qdd[i] <= limits.qdd_max[i]),
                    );
            }
        }
        let mut times: Vec<Duration> = records.iter().map(|s| s.step_time).collect();
        times.sort_unstable();
        let rank = |p: f64| {
            times
                .get(((p * times.len() as f64).ceil() as usize).saturating_sub(1))
                .copied()
                .unwrap_or_default()
        };
        Metrics {
            rmse,
            correlation,
            workspace_use,
            limit_violations,
            fallbacks: records.iter().filter(|s| s.status.is_fallback()).count(),
            solver_iterations_mean: records
                .iter()
                .map(|s| f64::from(s.solver_iterations))
                .sum::<f64>()
                / steps,
            step_time_p50: rank(0.5),
            step_time_p99: rank(0.99),
            step_time_max: times.last().copied().unwrap_or_default(),
        }
    }
}

fn pearson(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    if saa == 0.0 || sbb == 0.0 {
        f64::NAN
    } else {
        sab / (saa * sbb).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Pearson correlation of exactly linear data is ±1; constants give NaN.
    #[test]
    fn pearson_cases() {
        let a = [1.0, 2.0, 4.0, 7.0];
        let b: Vec<f64> = a.iter().map(|x| 3.0 - 2.0 * x).collect();
        assert!((pearson(&a, &a) - 1.0).abs() < 1e-15);
        assert!((pearson(&a, &b) + 1.0).abs() < 1e-15);
        assert!(pearson(&a, &[1.0; 4]).is_nan());
    }
}
