//! Exact zero-order-hold discretisation of the per-DoF double integrator
//! `x = [q, qd]`, `u = qdd`, held constant over a step of length `dt`.

/// One exact step: `q' = q + dt·qd + dt²/2·u`, `qd' = qd + dt·u`.
///
/// # Example
/// ```
/// assert_eq!(mpc::integrate(0.0, 1.0, 2.0, 0.5), (0.75, 2.0));
/// ```
#[inline]
pub fn step(q: f64, qd: f64, u: f64, dt: f64) -> (f64, f64) {
    (q + dt * qd + 0.5 * dt * dt * u, qd + dt * u)
}

/// Smallest and largest position reached on `t ∈ [0, dt]` by the
/// continuous trajectory `q + qd·t + u·t²/2` (the plant between samples).
#[inline]
pub fn position_range(q: f64, qd: f64, u: f64, dt: f64) -> (f64, f64) {
    let (q1, _) = step(q, qd, u, dt);
    let (mut lo, mut hi) = (q.min(q1), q.max(q1));
    // An interior extremum exists where the velocity changes sign.
    if u != 0.0 {
        let t = -qd / u;
        if t > 0.0 && t < dt {
            let extremum = q - 0.5 * qd * qd / u;
            lo = lo.min(extremum);
            hi = hi.max(extremum);
        }
    }
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The step equals the closed-form solution of `q̈ = u` and the range
    /// matches dense sampling of that solution (rounding-level tolerance).
    #[test]
    fn step_and_range_match_closed_form() {
        let dt = 0.05;
        for &(q, qd, u) in &[
            (0.1, 0.3, -8.0),
            (-0.2, -0.1, 4.0),
            (0.0, 0.0, 1.0),
            (0.3, 0.2, 0.0),
        ] {
            let (q1, qd1) = step(q, qd, u, dt);
            assert!((q1 - (q + qd * dt + u * dt * dt / 2.0)).abs() < 1e-15);
            assert!((qd1 - (qd + u * dt)).abs() < 1e-15);
            let (lo, hi) = position_range(q, qd, u, dt);
            let (mut slo, mut shi) = (f64::INFINITY, f64::NEG_INFINITY);
            for j in 0..=10_000 {
                let t = dt * j as f64 / 10_000.0;
                let p = q + qd * t + u * t * t / 2.0;
                slo = slo.min(p);
                shi = shi.max(p);
            }
            // Sampling at dt/1e4 misses the extremum by at most |u|·(dt/2e4)²/2.
            let tol = u.abs() * (dt / 2e4).powi(2) + 1e-15;
            assert!(lo <= slo + 1e-15 && slo - lo <= tol, "{lo} {slo}");
            assert!(hi >= shi - 1e-15 && hi - shi <= tol, "{hi} {shi}");
        }
    }
}
