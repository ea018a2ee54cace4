//! The paper's published results, reproduced on the generated chains.
use cuegen::paper::{run_conditions, sweep, times, CONDITIONS};

/// Max ‖Δf‖ of C1–C5 rounded to two decimals equals the published values
/// (C3 and C5 as the derivation assigns them; docs/ERRATA.md).
#[test]
fn five_conditions_match_the_paper() {
    let runs = run_conditions(&times(0.001));
    for run in &runs {
        let rounded = (run.stats.max_norm * 100.0).round() / 100.0;
        assert_eq!(
            rounded, run.condition.paper_value,
            "{}: computed {}",
            run.condition.name, run.stats.max_norm
        );
    }
    let c3 = runs[2].stats.max_norm;
    let c5 = runs[4].stats.max_norm;
    assert!(c3 > c5, "the yaw-drive below gives the larger difference");
    assert_eq!(CONDITIONS[2].paper_value_as_printed, 1.05);
}

/// Fig. 6: the maximum norm grows monotonically with the yaw-drive
/// amplitude above 20°, for the yaw-drive below and above.
#[test]
fn sweep_is_monotonic_above_20_degrees() {
    let amplitudes: Vec<f64> = (20..=180).step_by(4).map(f64::from).collect();
    let (below, above) = sweep(&amplitudes, &times(0.01), || {});
    for series in [&below, &above] {
        for w in series.windows(2) {
            assert!(w[1] > w[0], "not increasing: {w:?}");
        }
    }
}
