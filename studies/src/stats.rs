//! Statistics of a sample: the one percentile definition of the project
//! (nearest rank), and the Pearson correlation.

/// The `p`-quantile (`0 ≤ p ≤ 1`; the 99th percentile is `p = 0.99`) of an
/// ascending sample by nearest rank: the smallest sample value such that at
/// least a fraction `p` of the samples are at or below it,
/// `sorted[max(⌈p·n⌉, 1) − 1]` (`⌈p·n⌉` allowing 1e-9 for the rounding of
/// `p·n`, so that `p = 0.07, n = 100` is rank 7). Always a sample value,
/// never an interpolation; `p = 0.5` of an even-sized sample is the lower
/// middle value. `None` for an empty sample.
///
/// # Panics
///
/// If `p` is outside `[0, 1]`; in debug builds also if `sorted` is not
/// ascending.
///
/// # Example
///
/// ```
/// let ms = [1, 2, 3, 4, 5, 6, 7, 8, 9, 100];
/// assert_eq!(studies::percentile(&ms, 0.5), Some(5));
/// assert_eq!(studies::percentile(&ms, 0.9), Some(9));
/// assert_eq!(studies::percentile(&ms, 0.99), Some(100));
/// assert_eq!(studies::percentile::<f64>(&[], 0.5), None);
/// ```
pub fn percentile<T: Copy + PartialOrd>(sorted: &[T], p: f64) -> Option<T> {
    assert!((0.0..=1.0).contains(&p), "percentile {p} is outside [0, 1]");
    debug_assert!(
        sorted.windows(2).all(|w| w[0] <= w[1]),
        "percentile of an unsorted sample"
    );
    let rank = (p * sorted.len() as f64 - 1e-9).ceil().max(1.0) as usize;
    sorted.get(rank - 1).copied()
}

/// Pearson correlation of `a` and `b` (NaN when either is constant).
pub(crate) fn pearson(a: &[f64], b: &[f64]) -> f64 {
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

    /// A hand-made sample of 20 values: every rank from its definition.
    #[test]
    fn nearest_rank_on_a_hand_made_sample() {
        let x: Vec<f64> = (1..=20).map(|k| f64::from(k) * 10.0).collect();
        // ⌈p·20⌉: 0 → 1, 0.01 → 1, 0.05 → 1, 0.051 → 2, 0.5 → 10,
        // 0.52 → 11, 0.95 → 19, 0.951 → 20, 0.99 → 20, 1 → 20.
        for (p, want) in [
            (0.0, 10.0),
            (0.01, 10.0),
            (0.05, 10.0),
            (0.051, 20.0),
            (0.5, 100.0),
            (0.52, 110.0),
            (0.95, 190.0),
            (0.951, 200.0),
            (0.99, 200.0),
            (1.0, 200.0),
        ] {
            assert_eq!(percentile(&x, p), Some(want), "p = {p}");
        }
        // 0.07 · 100 is 7.000000000000001 in floating point: still rank 7.
        let y: Vec<u32> = (1..=100).collect();
        assert_eq!(percentile(&y, 0.07), Some(7));
        assert_eq!(percentile(&y, 0.99), Some(99));
        assert_eq!(percentile(&[3.5], 0.99), Some(3.5));
    }

    #[test]
    #[should_panic(expected = "outside [0, 1]")]
    fn rejects_percent_scale() {
        percentile(&[1.0, 2.0], 99.0);
    }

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
