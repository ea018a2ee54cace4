//! The washout's linear filters: second-order sections designed from
//! their analog transfer functions by the bilinear transform.

/// A second-order IIR section, transposed direct form II.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Biquad {
    b: [f64; 3],
    a: [f64; 2],
    z: [f64; 2],
}

impl Biquad {
    /// Bilinear transform of `(n2 s² + n1 s + n0) / (d2 s² + d1 s + d0)`.
    pub(crate) fn analog(n: [f64; 3], d: [f64; 3], dt: f64) -> Self {
        let k = 2.0 / dt;
        let k2 = k * k;
        let a0 = d[0] * k2 + d[1] * k + d[2];
        Biquad {
            b: [
                (n[0] * k2 + n[1] * k + n[2]) / a0,
                (2.0 * n[2] - 2.0 * n[0] * k2) / a0,
                (n[0] * k2 - n[1] * k + n[2]) / a0,
            ],
            a: [
                (2.0 * d[2] - 2.0 * d[0] * k2) / a0,
                (d[0] * k2 - d[1] * k + d[2]) / a0,
            ],
            z: [0.0; 2],
        }
    }
    /// `s² / (s² + 2ζw s + w²)`.
    pub(crate) fn high_pass2(w: f64, zeta: f64, dt: f64) -> Self {
        Biquad::analog([1.0, 0.0, 0.0], [1.0, 2.0 * zeta * w, w * w], dt)
    }
    /// `s / (s + w)`.
    pub(crate) fn high_pass1(w: f64, dt: f64) -> Self {
        Biquad::analog([0.0, 1.0, 0.0], [0.0, 1.0, w], dt)
    }
    /// `w² / (s² + 2w s + w²)` (the tilt's low-pass is [`Tilt`]'s own).
    #[cfg(test)]
    pub(crate) fn low_pass2(w: f64, dt: f64) -> Self {
        Biquad::analog([0.0, 0.0, w * w], [1.0, 2.0 * w, w * w], dt)
    }
    /// `(2w s + w²) / (s² + 2w s + w²)`: `1 −` the high-pass of the same
    /// `w`, the low side of a complementary split.
    pub(crate) fn complementary_low_pass(w: f64, dt: f64) -> Self {
        Biquad::analog([0.0, 2.0 * w, w * w], [1.0, 2.0 * w, w * w], dt)
    }
    pub(crate) fn apply(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.z[0];
        self.z[0] = self.b[1] * x - self.a[0] * y + self.z[1];
        self.z[1] = self.b[2] * x - self.a[1] * y;
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bilinear high-pass removes a constant (zero DC gain), the
    /// low-pass passes it (unit DC gain), and the complementary pair sums
    /// to the input at every sample.
    #[test]
    fn filter_dc_gains_and_complementary_split() {
        let dt = 0.05;
        let (mut hp2, mut hp1, mut lp) = (
            Biquad::high_pass2(2.5, 1.0, dt),
            Biquad::high_pass1(0.5, dt),
            Biquad::low_pass2(2.0, dt),
        );
        let (mut a, mut b, mut c) = (0.0, 0.0, 0.0);
        for _ in 0..2000 {
            a = hp2.apply(1.0);
            b = hp1.apply(1.0);
            c = lp.apply(1.0);
        }
        // 100 s is > 40 time constants of the slowest pole (2 s): residue < 1e-12.
        assert!(
            a.abs() < 1e-12 && b.abs() < 1e-12 && (c - 1.0).abs() < 1e-12,
            "{a} {b} {c}"
        );
        let (mut low, mut high) = (
            Biquad::complementary_low_pass(1.3, dt),
            Biquad::high_pass2(1.3, 1.0, dt),
        );
        for k in 0..400 {
            let x = (0.37 * k as f64).sin() + if k > 100 { 1.0 } else { 0.0 };
            let sum = low.apply(x) + high.apply(x);
            assert!((sum - x).abs() < 1e-12, "{k}: {sum} vs {x}");
        }
    }
}
