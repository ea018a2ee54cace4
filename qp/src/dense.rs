//! Small dense kernels on column-major storage, for stage sizes of about
//! 6 to 42: Cholesky, triangular solves and the products of the Riccati
//! recursion. Written for these sizes and allocation-free.

/// Lower Cholesky factor of the leading `n × n` block of `a` (leading
/// dimension `ld`) in place, with `shift` added to the diagonal; the
/// strict upper triangle is left as it was. `false` if a pivot is not
/// positive and finite.
pub fn cholesky(a: &mut [f64], n: usize, ld: usize, shift: f64) -> bool {
    for j in 0..n {
        let mut d = a[j * ld + j] + shift;
        for k in 0..j {
            let l = a[k * ld + j];
            d -= l * l;
        }
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        let d = d.sqrt();
        a[j * ld + j] = d;
        let inv = 1.0 / d;
        for i in j + 1..n {
            let mut s = a[j * ld + i];
            for k in 0..j {
                s -= a[k * ld + i] * a[k * ld + j];
            }
            a[j * ld + i] = s * inv;
        }
    }
    true
}

/// `x ← L⁻¹ x` for the lower factor `l` (`n × n`, leading dimension `ld`).
pub fn solve_lower(l: &[f64], n: usize, ld: usize, x: &mut [f64]) {
    for j in 0..n {
        let xj = x[j] / l[j * ld + j];
        x[j] = xj;
        for i in j + 1..n {
            x[i] -= l[j * ld + i] * xj;
        }
    }
}

/// `x ← L⁻ᵀ x` for the lower factor `l`.
pub fn solve_lower_transposed(l: &[f64], n: usize, ld: usize, x: &mut [f64]) {
    for j in (0..n).rev() {
        let mut s = x[j];
        for i in j + 1..n {
            s -= l[j * ld + i] * x[i];
        }
        x[j] = s / l[j * ld + j];
    }
}

/// `y ← y + s·x` (dense, equal lengths).
#[inline]
pub fn axpy(s: f64, x: &[f64], y: &mut [f64]) {
    for (y, &x) in y.iter_mut().zip(x) {
        *y += s * x;
    }
}

/// `xᵀy` (dense, equal lengths), in four partial sums so that it
/// vectorises.
#[inline]
pub fn dot(x: &[f64], y: &[f64]) -> f64 {
    let mut acc = [0.0; 4];
    let (xc, yc) = (x.chunks_exact(4), y.chunks_exact(4));
    let (xr, yr) = (xc.remainder(), yc.remainder());
    for (a, b) in xc.zip(yc) {
        for i in 0..4 {
            acc[i] += a[i] * b[i];
        }
    }
    let tail: f64 = xr.iter().zip(yr).map(|(a, b)| a * b).sum();
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// `M ← L⁻¹ M` for the lower factor `l` (`n × n`, column-major) and `M`
/// stored by rows (`n` rows of length `cols`): forward substitution on
/// whole rows, so the inner loops run along contiguous memory.
pub fn solve_lower_rows(l: &[f64], n: usize, m: &mut [f64], cols: usize) {
    for a in 0..n {
        let (done, rest) = m.split_at_mut(a * cols);
        let row = &mut rest[..cols];
        for b in 0..a {
            axpy(-l[b * n + a], &done[b * cols..(b + 1) * cols], row);
        }
        let inv = 1.0 / l[a * n + a];
        row.iter_mut().for_each(|v| *v *= inv);
    }
}

/// `P ← A − MᵀM` (`cols × cols`, column `j` of `P` at `j·cols`, of `A`
/// at `j·lda`; `A`'s upper triangle read) for `M` by rows of length
/// `cols`; each entry is written to both triangles as it is final, so
/// that `P` is whole.
///
/// By blocks of [`GRAM_ROWS`] × [`GRAM_COLS`] entries of `P`, each summed
/// over `M`'s rows in registers and subtracted once, so that every
/// element of `M` loaded serves several products (`benches/kernels.rs`
/// times it against faer's triangular `matmul`).
pub fn subtract_gram_upper(m: &[f64], cols: usize, a: &[f64], lda: usize, p: &mut [f64]) {
    let mut j = 0;
    while j + GRAM_COLS <= cols {
        gram_block::<GRAM_COLS>(m, cols, j, (a, lda), p);
        j += GRAM_COLS;
    }
    for jj in j..cols {
        gram_block::<1>(m, cols, jj, (a, lda), p);
    }
}

/// Rows and columns of a block of [`subtract_gram_upper`].
const GRAM_ROWS: usize = 4;
const GRAM_COLS: usize = 4;

/// Columns `j..j + W` of `P ← P − MᵀM`, rows `0..=j + W − 1` (each
/// column to its diagonal).
fn gram_block<const W: usize>(
    m: &[f64],
    cols: usize,
    j: usize,
    (a, lda): (&[f64], usize),
    p: &mut [f64],
) {
    let top = j + W;
    let mut i = 0;
    while i < top {
        let mut acc = [[0.0; GRAM_ROWS]; W];
        let height = GRAM_ROWS.min(cols - i);
        if height == GRAM_ROWS {
            for row in m.chunks_exact(cols) {
                let x: &[f64; GRAM_ROWS] = row[i..i + GRAM_ROWS].try_into().expect("a block");
                let y: &[f64; W] = row[j..j + W].try_into().expect("a block");
                for c in 0..W {
                    for q in 0..GRAM_ROWS {
                        acc[c][q] += x[q] * y[c];
                    }
                }
            }
        } else {
            for row in m.chunks_exact(cols) {
                for c in 0..W {
                    for q in 0..height {
                        acc[c][q] += row[i + q] * row[j + c];
                    }
                }
            }
        }
        for (c, acc) in acc.iter().enumerate() {
            let jc = j + c;
            for q in 0..height.min((jc + 1).saturating_sub(i)) {
                let v = a[jc * lda + i + q] - acc[q];
                p[jc * cols + i + q] = v;
                // The mirror entry, written as the upper one is final.
                p[(i + q) * cols + jc] = v;
            }
        }
        i += GRAM_ROWS;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The factor reproduces a random symmetric positive definite matrix
    /// and the two triangular solves invert it.
    #[test]
    fn cholesky_and_solves_invert_spd() {
        let n = 7;
        let mut b = vec![0.0; n * n];
        for (i, v) in b.iter_mut().enumerate() {
            *v = ((i * 37 % 11) as f64 - 5.0) / 3.0;
        }
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                a[j * n + i] = (0..n).map(|k| b[k * n + i] * b[k * n + j]).sum::<f64>()
                    + if i == j { 1.0 } else { 0.0 };
            }
        }
        let mut l = a.clone();
        assert!(cholesky(&mut l, n, n, 0.0));
        for i in 0..n {
            for j in 0..=i {
                let llt: f64 = (0..=j).map(|k| l[k * n + i] * l[k * n + j]).sum();
                assert!((llt - a[j * n + i]).abs() < 1e-12);
            }
        }
        let rhs: Vec<f64> = (0..n).map(|i| i as f64 - 2.5).collect();
        let mut x = rhs.clone();
        solve_lower(&l, n, n, &mut x);
        solve_lower_transposed(&l, n, n, &mut x);
        for i in 0..n {
            let ax: f64 = (0..n).map(|j| a[j * n + i] * x[j]).sum();
            assert!((ax - rhs[i]).abs() < 1e-11);
        }
        let mut indefinite = a.clone();
        indefinite[0] = -1.0;
        assert!(!cholesky(&mut indefinite, n, n, 0.0));
    }

    /// The blocked `P − MᵀM` equals the plain triple loop at the stage
    /// sizes (and odd ones that leave partial blocks), both triangles.
    #[test]
    fn gram_matches_plain_products() {
        for (rows, cols) in [(1, 1), (3, 5), (6, 18), (9, 27), (9, 42), (4, 7)] {
            let m: Vec<f64> = (0..rows * cols)
                .map(|i| ((i * 29 % 13) as f64 - 6.0) / 5.0)
                .collect();
            let p0: Vec<f64> = (0..cols * cols)
                .map(|i| {
                    let (r, c) = (i % cols, i / cols);
                    ((r.min(c) * 7 + r.max(c) * 3) % 17) as f64 / 4.0
                })
                .collect();
            let mut p = vec![f64::NAN; cols * cols];
            subtract_gram_upper(&m, cols, &p0, cols, &mut p);
            for c in 0..cols {
                for r in 0..cols {
                    let g: f64 = (0..rows).map(|a| m[a * cols + r] * m[a * cols + c]).sum();
                    let want = p0[c * cols + r] - g;
                    let got = p[c * cols + r];
                    assert!(
                        (got - want).abs() < 1e-12,
                        "{rows}x{cols} ({r}, {c}): {got} {want}"
                    );
                }
            }
        }
    }
}
