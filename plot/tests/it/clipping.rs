//! Every series is clipped to its panel: data beyond fixed limits, huge
//! values and line widths at the border leave no ink outside the plot area.

use crate::common;

use common::{decode, plot_area, time};
use plot::{Figure, Series};

/// Pixels of `with` that differ from `without` outside the rectangle
/// `area` grown by one pixel (for anti-aliasing of the clip edge), and
/// inside it.
fn differences(with: &Figure, without: &Figure, panel: usize) -> (usize, usize) {
    let area = plot_area(&with.svg().unwrap(), panel);
    assert_eq!(area, plot_area(&without.svg().unwrap(), panel));
    let (w, _, a) = decode(&with.png().unwrap());
    let (_, _, b) = decode(&without.png().unwrap());
    let (mut outside, mut inside) = (0, 0);
    for (i, (pa, pb)) in a.iter().zip(&b).enumerate() {
        if pa == pb {
            continue;
        }
        let (x, y) = ((i as u32 % w) as f64 + 0.5, (i as u32 / w) as f64 + 0.5);
        let (left, top, right, bottom) = area;
        if left - 1.0 <= x && x <= right + 1.0 && top - 1.0 <= y && y <= bottom + 1.0 {
            inside += 1;
        } else {
            outside += 1;
        }
    }
    (outside, inside)
}

/// Two stacked panels of 100 Hz data with fixed y limits, the first with
/// `extra` drawn over a reference line.
fn stacked(extra: Option<Series>) -> Figure {
    let t = time(6000, 60.0);
    let mut fig = Figure::new("clipping");
    fig.size(1400, 1000).grid(2, 1);
    for k in 0..2 {
        let reference: Vec<f64> = t.iter().map(|t| 0.05 * (t + k as f64).sin()).collect();
        let panel = fig
            .panel()
            .title("ω_x")
            .x_label("t", "s")
            .y_label("ω_x", "rad/s")
            .series(Series::new("reference", t.clone(), reference))
            .y_range(-0.06, 0.06);
        if let (0, Some(extra)) = (k, &extra) {
            panel.series(extra.clone());
        }
    }
    fig
}

#[test]
fn series_beyond_fixed_limits_stay_in_their_panel() {
    // Unnamed (so no legend sample), 20 times the y range, with NaNs, a
    // huge spike and dense 100 Hz oscillation crossing the border.
    let t = time(6000, 60.0);
    let mut y: Vec<f64> = t.iter().map(|t| 1.2 * (7.0 * t).sin()).collect();
    y[100] = f64::NAN;
    y[2000] = 1e300;
    y[2001] = -f64::MAX;
    y[3000] = f64::INFINITY;
    let escaping = Series::new("", t, y).color(1);
    let (outside, inside) = differences(&stacked(Some(escaping)), &stacked(None), 0);
    assert_eq!(outside, 0, "pixels changed outside the panel");
    assert!(inside > 10_000, "{inside} pixels drawn inside");
}

#[test]
fn lines_and_markers_at_the_border_are_cut_at_the_frame() {
    // Limits at the extremes of the data: the points lie on the frame,
    // where thick lines and markers would reach out of it.
    let figure = |with: bool| {
        let mut fig = Figure::new("border");
        fig.size(600, 400);
        let panel = fig
            .panel()
            .series(Series::new("", vec![0.0, 1.0], vec![0.0, 0.5]))
            .x_range(0.0, 1.0)
            .y_range(0.0, 1.0);
        if with {
            let x = vec![0.0, 0.5, 1.0];
            panel.series(Series::new("", x, vec![1.0, 0.0, 1.0]).markers().color(1));
        }
        fig
    };
    let (outside, inside) = differences(&figure(true), &figure(false), 0);
    assert_eq!(outside, 0, "pixels changed outside the panel");
    assert!(inside > 500, "{inside} pixels drawn inside");
}
