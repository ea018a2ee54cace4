//! Central finite differences with a tolerance derived from the Taylor
//! remainder and the rounding error of the evaluations.

/// Step for coordinate value `x`: `ε^(1/3)·max(1, |x|)`, which balances the
/// truncation error (∝ h²) against the rounding error (∝ ε/h).
pub fn step(x: f64) -> f64 {
    f64::EPSILON.cbrt() * x.abs().max(1.0)
}

/// The points `x ± h·e_j` and the step actually taken between them
/// (`x_j ± h` is rounded, so the exact difference of the two points is used).
pub fn points(x: &[f64], j: usize, h: f64) -> (Vec<f64>, Vec<f64>, f64) {
    let (mut plus, mut minus) = (x.to_vec(), x.to_vec());
    plus[j] += h;
    minus[j] -= h;
    let width = plus[j] - minus[j];
    (plus, minus, width)
}

/// Tolerance of `(f(x + h) - f(x - h)) / width` as an estimate of `f'(x)`:
/// twice the sum of the Taylor remainder `h²/6 · max|f'''|` (with `f3` the
/// largest `|f'''|` seen on the interval) and the rounding error
/// `ε·(E₊ + E₋)/width` of the two evaluations (`E±` their error bounds in
/// units of ε). The factor two covers the variation of `f'''` between the
/// sampled points and the much smaller rounding of the derivative itself.
pub fn tolerance(h: f64, f3: f64, e_plus: f64, e_minus: f64, width: f64) -> f64 {
    2.0 * (h * h / 6.0 * f3 + f64::EPSILON * (e_plus + e_minus) / width)
}

use super::ast::Ast;
use super::scalar::third_partial;

/// Whether a finite-difference check was made at a point.
#[derive(Debug, PartialEq, Eq)]
pub enum Checked {
    /// Every entry was compared.
    Yes,
    /// Skipped: an `abs` argument is zero or changes sign on a difference
    /// interval, where the function is not differentiable.
    Kink,
}

/// Compares the row-major `m × n` Jacobian `jac` of the trees `outputs` at
/// `x` with central differences of `f` (an evaluation of the same outputs),
/// to the [`tolerance`] of each entry.
pub fn check_jacobian(
    outputs: &[Ast],
    x: &[f64],
    jac: &[f64],
    mut f: impl FnMut(&[f64]) -> Vec<f64>,
) -> Result<Checked, String> {
    let n = x.len();
    for j in 0..n {
        let h = step(x[j]);
        let (plus, minus, width) = points(x, j, h);
        if has_kink(outputs, &[&minus, x, &plus]) {
            return Ok(Checked::Kink);
        }
        let (fp, fm) = (f(&plus), f(&minus));
        let eval3 = |p: &[_]| outputs.iter().map(|a| a.eval(p)).collect();
        let f3: Vec<Vec<f64>> = [&minus, x, &plus]
            .iter()
            .map(|p| third_partial(eval3, p, j))
            .collect();
        for (i, out) in outputs.iter().enumerate() {
            let fd = (fp[i] - fm[i]) / width;
            let f3max = f3.iter().map(|v| v[i].abs()).fold(0.0, f64::max);
            let tol = tolerance(h, f3max, out.bound(&plus).1, out.bound(&minus).1, width);
            let d = jac[i * n + j];
            if (fd - d).abs() > tol || !fd.is_finite() {
                return Err(format!(
                    "d y{i} / d x{j} at {x:?}: jacobian {d:e}, central difference {fd:e}, tolerance {tol:e}"
                ));
            }
        }
    }
    Ok(Checked::Yes)
}

fn has_kink(outputs: &[Ast], at: &[&[f64]]) -> bool {
    let args: Vec<Vec<f64>> = at
        .iter()
        .map(|p| {
            let mut args = Vec::new();
            outputs.iter().for_each(|a| a.abs_arguments(p, &mut args));
            args
        })
        .collect();
    let sign_change = |w: &[Vec<f64>]| {
        w[0].iter()
            .zip(&w[1])
            .any(|(a, b)| (*a > 0.0) != (*b > 0.0))
    };
    args.iter().flatten().any(|&v| v == 0.0) || args.windows(2).any(sign_change)
}
