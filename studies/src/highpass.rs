//! Zero-phase Butterworth high-pass filtering of a sampled signal: the
//! "content above 3 Hz" of the smoothness metrics.
//!
//! The convention is scipy's, `sosfiltfilt(butter(4, f_c, 'highpass',
//! fs=1/dt, output='sos'), x)`, written out here step by step as scipy
//! computes it (design by the bilinear transform with the cutoff
//! prewarped, so the single-pass gain is exactly −3 dB at `f_c`; two
//! second-order sections; steady-state initial conditions), and checked
//! against scipy on the committed fixture `studies/tests/data/sosfiltfilt.txt`:
//!
//! - *Order.* 4 is the order of the designed filter. Run forward and then
//!   backward, the phase cancels and the magnitude is squared: the overall
//!   response is `|H(f)|² = 1 / (1 + (tan(π f_c dt) / tan(π f dt))⁸)`
//!   (effective order 8, −6 dB at `f_c`).
//! - *Edges.* The signal is extended at both ends by an odd reflection
//!   about its end samples (`2 x₀ − x_k`) of `3 · (2 · sections + 1) = 15`
//!   samples (scipy's default `padlen`), each pass starts from the filter's
//!   steady state for the first sample it sees (`sosfilt_zi` scaled by that
//!   sample), and the extension is cut off again. A constant or a ramp
//!   therefore gives (near) zero output, also at the ends.
//! - *Sampling rate.* The prewarped design is valid for any cutoff below
//!   Nyquist; near it the band above `f_c` is narrow but the response is
//!   still the one above (at `dt = 0.05 s`, `f_c = 3 Hz` is 0.3 of
//!   Nyquist). With `f_c ≥ 1 / (2 dt)` nothing above `f_c` is sampled and
//!   the filter is undefined: [`highpass`] returns `None`, as it does for
//!   signals of at most 15 samples, too short for the extension.

use nalgebra::Complex;
use std::f64::consts::PI;

/// Design order of the Butterworth filter (before the forward-backward
/// pass doubles it).
const ORDER: usize = 4;
/// Second-order sections of the design.
const SECTIONS: usize = ORDER / 2;
/// Samples of odd extension at each end: `3 · (2 · sections + 1)`.
const PAD: usize = 3 * (2 * SECTIONS + 1);

/// A second-order section `(b₀ + b₁ z⁻¹ + b₂ z⁻²) / (1 + a₁ z⁻¹ + a₂ z⁻²)`
/// in transposed direct form II (scipy's `sosfilt`), with its state.
#[derive(Clone, Copy, Debug)]
struct Section {
    b: [f64; 3],
    /// `[a₁, a₂]` (`a₀ = 1`).
    a: [f64; 2],
    z: [f64; 2],
}

impl Section {
    /// One sample through the section.
    fn apply(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.z[0];
        self.z[0] = self.b[1] * x - self.a[0] * y + self.z[1];
        self.z[1] = self.b[2] * x - self.a[1] * y;
        y
    }

    /// The state of the section's step response at steady state (scipy's
    /// `lfilter_zi`, in its closed form).
    fn steady_state(&self) -> [f64; 2] {
        let [b0, b1, b2] = self.b;
        let [a1, a2] = self.a;
        let z0 = ((b1 - a1 * b0) + (b2 - a2 * b0)) / ((1.0 + a1) + a2);
        [z0, (1.0 + a1) * z0 - (b1 - a1 * b0)]
    }

    /// The section's gain at DC, `Σb / Σa`.
    fn dc_gain(&self) -> f64 {
        (self.b[0] + self.b[1] + self.b[2]) / ((1.0 + self.a[0]) + self.a[1])
    }
}

/// scipy's `butter(4, cutoff_hz, 'highpass', fs=fs, output='sos')`: the
/// analog prototype's poles `−exp(iπm/8)`, `m = −3, −1, 1, 3`, moved to a
/// high-pass at the prewarped cutoff, mapped by the bilinear transform, and
/// paired into sections by `zpk2sos`'s "nearest" rule (the poles nearest
/// the unit circle in the last section; the gain in the first). The four
/// zeros land on `z = 1`, so every section's numerator is `[1, −2, 1]`.
/// Each operation is in scipy's order, so that the coefficients agree to
/// rounding.
fn butterworth_highpass(cutoff_hz: f64, fs: f64) -> [Section; SECTIONS] {
    let one = Complex::new(1.0, 0.0);
    let m_max = ORDER as isize;
    let prototype: Vec<Complex<f64>> = (1 - m_max..m_max)
        .step_by(2)
        .map(|m| -Complex::new(0.0, PI * m as f64 / (2.0 * ORDER as f64)).exp())
        .collect();
    // iirfilter: normalise to Nyquist, then prewarp for fs = 2.
    let wn = 2.0 * cutoff_hz / fs;
    let warped = 2.0 * 2.0 * (PI * wn / 2.0).tan();
    // lp2hp_zpk: p → w/p, the zeros to the origin, k = Re(1 / Π(−p)).
    let analog: Vec<Complex<f64>> = prototype
        .iter()
        .map(|p| Complex::new(warped, 0.0) / p)
        .collect();
    let minus_p = prototype
        .iter()
        .fold(one, |acc, p| acc * (Complex::new(-1.0, 0.0) * p));
    let k_analog = (one / minus_p).re;
    // bilinear_zpk with fs = 2: z = (4 + s) / (4 − s); the zeros at s = 0
    // go to z = 1 and contribute 4⁴ to the gain.
    let fs2 = Complex::new(2.0 * 2.0, 0.0);
    let digital: Vec<Complex<f64>> = analog.iter().map(|p| (fs2 + p) / (fs2 - p)).collect();
    let zeros_gain = (0..ORDER).fold(one, |acc, _| acc * fs2);
    let poles_gain = analog.iter().fold(one, |acc, p| acc * (fs2 - p));
    let k = k_analog * (zeros_gain / poles_gain).re;
    // zpk2sos: one pole of each conjugate pair, the "worst" (nearest the
    // unit circle) taken first and placed last.
    let mut upper: Vec<Complex<f64>> = digital.into_iter().filter(|p| p.im > 0.0).collect();
    debug_assert_eq!(upper.len(), SECTIONS);
    let mut sections = [Section {
        b: [1.0, -2.0, 1.0],
        a: [0.0; 2],
        z: [0.0; 2],
    }; SECTIONS];
    for section in sections.iter_mut().rev() {
        let worst = (0..upper.len())
            .min_by(|&i, &j| {
                let distance = |p: Complex<f64>| (1.0 - p.norm()).abs();
                distance(upper[i]).total_cmp(&distance(upper[j]))
            })
            .expect("a pole is left for every section");
        let p = upper.remove(worst);
        // poly([p, p̄]) = [1, −2 Re p, Re p² + Im p²].
        section.a = [-p.re + -p.re, p.re * p.re + p.im * p.im];
    }
    for b in &mut sections[0].b {
        *b *= k;
    }
    sections
}

/// `x` (sampled every `dt` s) zero-phase high-pass filtered at `cutoff_hz`;
/// `None` when the cutoff is not below Nyquist or `x` has at most 15
/// samples.
pub(crate) fn highpass(x: &[f64], dt: f64, cutoff_hz: f64) -> Option<Vec<f64>> {
    let fs = 1.0 / dt;
    if !(cutoff_hz > 0.0 && cutoff_hz < fs / 2.0) || x.len() <= PAD {
        return None;
    }
    let design = butterworth_highpass(cutoff_hz, fs);
    // sosfilt_zi: each section's steady state, scaled by the DC gain of the
    // sections before it.
    let mut steady = [[0.0; 2]; SECTIONS];
    let mut scale = 1.0;
    for (zi, section) in steady.iter_mut().zip(&design) {
        let [z0, z1] = section.steady_state();
        *zi = [scale * z0, scale * z1];
        scale *= section.dc_gain();
    }
    // One pass of the cascade from the steady state of its first input.
    let pass = |input: &mut dyn Iterator<Item = f64>, out: &mut Vec<f64>| {
        let mut input = input.peekable();
        let first = *input.peek().expect("the padded signal is not empty");
        let mut cascade = design;
        for (section, zi) in cascade.iter_mut().zip(&steady) {
            section.z = [zi[0] * first, zi[1] * first];
        }
        out.clear();
        out.extend(input.map(|v| cascade.iter_mut().fold(v, |v, s| s.apply(v))));
    };
    // Odd extension: 2 x₀ − x[PAD..0] before, 2 x_last − x[last−1..last−PAD]
    // after.
    let (first, last) = (x[0], x[x.len() - 1]);
    let before = (1..=PAD).rev().map(|k| 2.0 * first - x[k]);
    let after = (1..=PAD).map(|k| 2.0 * last - x[x.len() - 1 - k]);
    let mut forward = Vec::with_capacity(x.len() + 2 * PAD);
    pass(
        &mut before.chain(x.iter().copied()).chain(after),
        &mut forward,
    );
    let mut backward = Vec::with_capacity(forward.len());
    pass(&mut forward.iter().rev().copied(), &mut backward);
    let mut y: Vec<f64> = backward[PAD..PAD + x.len()].to_vec();
    y.reverse();
    Some(y)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// RMS of `x[from..x.len() - from]`.
    fn rms_inside(x: &[f64], from: usize) -> f64 {
        let inner = &x[from..x.len() - from];
        (inner.iter().map(|v| v * v).sum::<f64>() / inner.len() as f64).sqrt()
    }

    /// `|H(f)|²` of the forward-backward 4th-order Butterworth high-pass
    /// designed by the prewarped bilinear transform.
    fn analytic_gain(f: f64, dt: f64, fc: f64) -> f64 {
        let r = (PI * fc * dt).tan() / (PI * f * dt).tan();
        1.0 / (1.0 + r.powi(2 * ORDER as i32))
    }

    /// Steady-state gain at several frequencies, in the interior of a 40 s
    /// sine (the ends are the transients of the extension), equals the
    /// analytic `|H(f)|²`, at 100, 50 and 20 Hz sampling; at 20 Hz the
    /// sampled 10 Hz cosine is `(−1)^k`, whose gain is exactly 1.
    #[test]
    fn magnitude_response_matches_the_analytic_butterworth() {
        for dt in [0.01f64, 0.02, 0.05] {
            let n = (40.0 / dt).round() as usize;
            let nyquist = 0.5 / dt;
            for f in [0.5, 1.0, 2.0, 2.5, 3.0, 3.5, 4.0, 6.0, 8.0, 10.0] {
                assert!(f <= nyquist);
                let x: Vec<f64> = (0..n)
                    .map(|k| (2.0 * PI * f * k as f64 * dt).cos())
                    .collect();
                let y = highpass(&x, dt, 3.0).unwrap();
                let skip = (5.0 / dt).round() as usize;
                let gain = rms_inside(&y, skip) / rms_inside(&x, skip);
                let want = analytic_gain(f, dt, 3.0);
                assert!(
                    (gain - want).abs() < 2e-3 * want.max(1e-3),
                    "dt {dt}, {f} Hz: gain {gain}, analytic {want}"
                );
            }
        }
    }

    /// The acceptance checks of issue #11: a 0.5 Hz sine is removed to
    /// < 1e-3 of its RMS and a 10 Hz sine kept within 1 % (8 Hz at 20 Hz
    /// sampling, where 10 Hz is Nyquist), RMS over the whole 20 s signal,
    /// edge transients included.
    #[test]
    fn removes_half_a_hertz_and_keeps_ten() {
        for dt in [0.01f64, 0.02, 0.05] {
            let n = (20.0 / dt).round() as usize;
            let gain = |f: f64| {
                let x: Vec<f64> = (0..n)
                    .map(|k| (2.0 * PI * f * k as f64 * dt).sin())
                    .collect();
                rms_inside(&highpass(&x, dt, 3.0).unwrap(), 0) / rms_inside(&x, 0)
            };
            let removed = gain(0.5);
            assert!(removed < 1e-3, "dt {dt}: 0.5 Hz kept {removed}");
            let kept = gain(if dt == 0.05 { 8.0 } else { 10.0 });
            assert!((kept - 1.0).abs() < 0.01, "dt {dt}: 10 Hz kept {kept}");
        }
    }

    /// A constant (gravity on `f_z`) gives zero, ends included. A ramp (a
    /// steady build-up) gives zero 3 s away from the ends; at the ends the
    /// step-response initial conditions leave a transient, 0.35 % of the
    /// slope per second at 100 Hz as in scipy (the scipy test below covers
    /// a ramp too).
    #[test]
    fn constant_and_ramp() {
        let c = highpass(&[9.81; 200], 0.01, 3.0).unwrap();
        assert!(c.iter().all(|v| v.abs() < 1e-12), "{c:?}");
        let x: Vec<f64> = (0..800).map(|k| 9.81 + 0.01 * k as f64).collect();
        let y = highpass(&x, 0.01, 3.0).unwrap();
        assert!(y[300..500].iter().all(|v| v.abs() < 1e-9));
        assert!((y[0] - 3.4937e-3).abs() < 1e-6, "{}", y[0]);
    }

    /// Against scipy 1.17.1, `sosfiltfilt(butter(4, 3.0, 'highpass',
    /// fs=50, output='sos'), x)` on a 40-sample signal (gravity, 1 Hz and
    /// 7 Hz sines, a ramp and an impulse): the design, the padding and the
    /// initial conditions all agree.
    #[test]
    fn matches_scipy_sosfiltfilt() {
        let dt = 0.02;
        let x: Vec<f64> = (0..40)
            .map(|k| {
                let t = k as f64 * dt;
                9.81 + (2.0 * PI * t).sin()
                    + 0.3 * (2.0 * PI * 7.0 * t).sin()
                    + 0.01 * k as f64
                    + if k == 20 { 0.5 } else { 0.0 }
            })
            .collect();
        let scipy = [
            5.770_454_350_555_398e-3,
            2.349_751_255_555_729e-1,
            2.968_491_084_652_932e-1,
            1.457_743_995_090_185e-1,
            -1.091_948_407_117_692e-1,
            -2.832_654_516_678_578e-1,
            -2.498_844_408_805_694e-1,
            -3.261_315_584_429_3e-2,
            2.117_385_317_520_036e-1,
            3.065_154_738_851_433e-1,
            1.829_644_759_542_095e-1,
            -7.025_935_112_146_525e-2,
            -2.716_699_540_700_765e-1,
            -2.787_268_844_158_713e-1,
            -9.120_503_179_620_008e-2,
            1.488_327_616_408_736e-1,
            2.604_474_141_556_029e-1,
            1.556_068_188_536_863e-1,
            -9.627_888_267_233_026e-2,
            -3.179_531_942_525_209e-1,
            1.478_227_733_391_213e-1,
            -1.752_395_471_540_313e-1,
            8.612_150_669_945_018e-2,
            2.466_054_835_278_448e-1,
            1.964_002_834_646_342e-1,
            -1.978_871_768_309_884e-2,
            -2.359_807_616_340_994e-1,
            -2.862_443_310_160_901e-1,
            -1.260_310_138_451_01e-1,
            1.345_635_728_881_981e-1,
            3.098_263_144_484_839e-1,
            2.725_274_306_689_058e-1,
            4.594_179_100_458_856e-2,
            -2.128_565_372_957_456e-1,
            -3.262_459_054_399_359e-1,
            -2.236_912_010_010_938e-1,
            8.790_808_234_318_215e-3,
            1.931_463_948_599_693e-1,
            1.908_739_640_311_659e-1,
            6.077_795_355_854_565e-3,
        ];
        let y = highpass(&x, dt, 3.0).unwrap();
        for (k, (a, b)) in y.iter().zip(scipy).enumerate() {
            assert!((a - b).abs() < 1e-10, "sample {k}: {a} vs scipy {b}");
        }
    }

    /// Undefined cases: cutoff at or above Nyquist, too few samples.
    #[test]
    fn rejects_unsampled_band_and_short_signals() {
        let x = vec![0.0; 100];
        assert!(highpass(&x, 1.0 / 6.0, 3.0).is_none());
        assert!(highpass(&x, 0.2, 3.0).is_none());
        assert!(highpass(&x, 0.15, 3.0).is_some());
        assert!(highpass(&x[..15], 0.01, 3.0).is_none());
        assert!(highpass(&x[..16], 0.01, 3.0).is_some());
    }

    /// One case of the scipy fixture.
    struct Case {
        dt: f64,
        cutoff_hz: f64,
        sos: Vec<[f64; 6]>,
        x: Vec<f64>,
        y: Vec<f64>,
    }

    /// The cases of `studies/tests/data/sosfiltfilt.txt` (its generator,
    /// `sosfiltfilt.py` beside it, describes the format).
    fn scipy_fixture() -> Vec<Case> {
        let text = include_str!("../tests/data/sosfiltfilt.txt");
        let mut cases: Vec<Case> = Vec::new();
        for line in text.lines().filter(|l| !l.starts_with('#')) {
            let mut words = line.split_whitespace();
            let head = words.next().expect("no empty lines");
            let number = |w: &str| w.parse::<f64>().expect("a float");
            match head {
                "case" => {
                    let v: Vec<f64> = words.map(number).collect();
                    cases.push(Case {
                        dt: v[0],
                        cutoff_hz: v[1],
                        sos: Vec::new(),
                        x: Vec::with_capacity(v[2] as usize),
                        y: Vec::with_capacity(v[2] as usize),
                    });
                }
                "sos" => {
                    let v: Vec<f64> = words.map(number).collect();
                    let case = cases.last_mut().expect("a case first");
                    case.sos.push(v.try_into().expect("six coefficients"));
                }
                x => {
                    let case = cases.last_mut().expect("a case first");
                    case.x.push(number(x));
                    case.y.push(number(words.next().expect("x and y")));
                }
            }
        }
        cases
    }

    /// Against scipy 1.17.1 on the committed fixture (the three rates of
    /// the metric at 3 Hz, the shortest signal the extension allows, a
    /// 7.5 Hz cutoff): every section coefficient agrees to 1e-12 of the
    /// largest in its section, every output sample to 1e-12 of the largest
    /// output of its case.
    #[test]
    fn matches_the_scipy_fixture() {
        let cases = scipy_fixture();
        assert_eq!(cases.len(), 5);
        for case in &cases {
            let name = format!(
                "dt {} cutoff {} Hz, {} samples",
                case.dt,
                case.cutoff_hz,
                case.x.len()
            );
            let design = butterworth_highpass(case.cutoff_hz, 1.0 / case.dt);
            assert_eq!(design.len(), case.sos.len(), "{name}");
            for (section, want) in design.iter().zip(&case.sos) {
                let got = [
                    section.b[0],
                    section.b[1],
                    section.b[2],
                    1.0,
                    section.a[0],
                    section.a[1],
                ];
                let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                for (g, w) in got.iter().zip(want) {
                    assert!(
                        (g - w).abs() <= 1e-12 * scale,
                        "{name}: sections {got:?} vs scipy {want:?}"
                    );
                }
            }
            let y = highpass(&case.x, case.dt, case.cutoff_hz).unwrap();
            assert_eq!(y.len(), case.y.len(), "{name}");
            let scale = case.y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for (k, (a, b)) in y.iter().zip(&case.y).enumerate() {
                assert!(
                    (a - b).abs() <= 1e-12 * scale,
                    "{name}: sample {k}: {a} vs scipy {b}"
                );
            }
        }
    }
}
