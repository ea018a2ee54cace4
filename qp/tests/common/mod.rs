//! Random stage QPs shaped like the cueing MPC's: per DoF a double
//! integrator with the last input in the state (`x = (q, q̇, u_prev)`),
//! tracking of random linear outputs, jerk, hard input boxes, soft state
//! bounds sharing one slack per DoF and node, "leg" rows over several
//! DoFs sharing one slack per node, and terminal braking conditions as
//! quadratic rows.

use qp::{Builder, StageQp};

/// A tiny deterministic generator (SplitMix64).
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in `[lo, hi)`.
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
    pub fn int(&mut self, lo: usize, hi: usize) -> usize {
        lo + ((hi - lo + 1) as f64 * self.next()) as usize % (hi - lo + 1)
    }
}

/// A random cueing-shaped QP with `n` DoF over `m` stages.
pub fn random_qp(rng: &mut Rng, n: usize, m: usize, legs: bool) -> StageQp {
    let (nx, nu) = (3 * n, n);
    let (u, q, qd, up) = (|i| i, |i| nu + i, |i| nu + n + i, |i| nu + 2 * n + i);
    let mut b = Builder::new(m, nx, nu);
    let mut dyn_entries = Vec::new();
    for k in 0..m {
        let mut e = Vec::new();
        for i in 0..n {
            for (r, c) in [
                (i, q(i)),
                (i, qd(i)),
                (i, u(i)),
                (n + i, qd(i)),
                (n + i, u(i)),
                (2 * n + i, u(i)),
            ] {
                e.push(b.dynamics_entry(k, r, c));
            }
        }
        dyn_entries.push(e);
    }
    let mut input_rows = Vec::new();
    let mut state_rows = Vec::new();
    let mut leg_rows = Vec::new();
    let mut quads = Vec::new();
    for k in 0..=m {
        if k < m {
            input_rows.push((0..n).map(|i| b.row(k, &[u(i)], None)).collect::<Vec<_>>());
        }
        if k == 0 {
            state_rows.push(Vec::new());
            leg_rows.push(Vec::new());
            continue;
        }
        let mut rows = Vec::new();
        let mut xis = Vec::new();
        for i in 0..n {
            let xi = b.slack(k, 1e3);
            xis.push(xi);
            rows.push(b.row(k, &[q(i)], Some((xi, 0.5))));
            rows.push(b.row(k, &[qd(i)], Some((xi, 0.7))));
        }
        state_rows.push(rows);
        if legs {
            let eta = b.slack(k, 1e3);
            let cols: Vec<usize> = (0..n).map(q).collect();
            let vcols: Vec<usize> = (0..n).map(q).chain((0..n).map(qd)).collect();
            let ucols: Vec<usize> = (0..n).map(up).collect();
            leg_rows.push(vec![
                b.row(k, &cols, Some((eta, 0.4))),
                b.row(k, &vcols, Some((eta, 0.6))),
                b.row(k, &ucols, Some((eta, 0.9))),
            ]);
        } else {
            leg_rows.push(Vec::new());
        }
        if k == m {
            for (i, &xi) in xis.iter().enumerate() {
                quads.push(b.quad(k, &[qd(i)], &[q(i)], Some((xi, 0.5))));
                quads.push(b.quad(k, &[qd(i)], &[q(i)], Some((xi, 0.5))));
            }
        }
    }
    let mut p = b.build();
    for k in 0..m {
        let h = rng.range(0.01, 0.08);
        let (f, _) = p.dynamics_mut(k);
        for i in 0..n {
            let vals = [1.0, h, 0.5 * h * h, 1.0, h, 1.0];
            for (j, v) in vals.iter().enumerate() {
                f[dyn_entries[k][6 * i + j]] = *v;
            }
        }
        for (i, &r) in input_rows[k].iter().enumerate() {
            let (a, lo, hi) = p.row_mut(r);
            a[0] = 1.0;
            let s = 2.0 + i as f64;
            (*lo, *hi) = (-s, s);
        }
        // Tracking of three random outputs of (q, q̇, u) with random
        // references, effort and jerk.
        for _ in 0..3 {
            let mut a = Vec::new();
            for i in 0..n {
                a.push((u(i), rng.range(-1.0, 1.0)));
                if k > 0 {
                    a.push((q(i), rng.range(-5.0, 5.0)));
                    a.push((qd(i), rng.range(-1.0, 1.0)));
                }
            }
            let c = rng.range(-3.0, 3.0);
            p.add_square(k, &a, c, h * rng.range(0.5, 2.0));
        }
        for i in 0..n {
            p.add_square(k, &[(u(i), 1.0)], 0.0, h * 0.01);
            p.add_square(k, &[(u(i), 1.0), (up(i), -1.0)], 0.0, 0.001 / h);
        }
    }
    for k in 1..=m {
        for i in 0..n {
            p.add_square(k, &[(q(i), 1.0)], 0.0, 0.05);
            p.add_square(k, &[(qd(i), 1.0)], 0.0, 0.02);
        }
        for (j, &r) in state_rows[k].iter().enumerate() {
            let (a, lo, hi) = p.row_mut(r);
            a[0] = 1.0;
            let s = if j % 2 == 0 { 0.4 } else { 0.6 };
            (*lo, *hi) = (-s, s);
        }
        for (j, &r) in leg_rows[k].iter().enumerate() {
            let (a, lo, hi) = p.row_mut(r);
            for v in a.iter_mut() {
                *v = rng.range(-1.0, 1.0);
            }
            let c = rng.range(-0.1, 0.1);
            let s = 0.3 + 0.2 * j as f64;
            (*lo, *hi) = (c - s, c + s);
        }
    }
    // Terminal braking: (q̇/√(2a))² ≤ hi − q (and the mirror) per DoF.
    for (j, &id) in quads.iter().enumerate() {
        let a: f64 = 3.0;
        let quad = p.quad_mut(id);
        quad.v[0] = 1.0 / (2.0 * a).sqrt();
        let upper = j % 2 == 0;
        quad.d[0] = if upper { -1.0 } else { 1.0 };
        *quad.e = 0.4;
    }
    let x0 = p.x0_mut();
    for i in 0..n {
        x0[i] = rng.range(-0.5, 0.5);
        x0[n + i] = rng.range(-0.8, 0.8);
        x0[2 * n + i] = rng.range(-1.0, 1.0);
    }
    p
}
