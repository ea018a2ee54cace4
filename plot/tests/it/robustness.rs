//! Bad input fails early with an error that names what is wrong; odd but
//! valid data (NaN, empty, a single point, data outside fixed limits) is drawn
//! without panicking.

use crate::common;

use common::{count_near, decode, time, BLUE, VERMILLION};
use plot::{Figure, PlotError, Series};

fn one_panel(series: Series) -> Figure {
    let mut fig = Figure::new("robustness");
    fig.panel()
        .x_label("t", "s")
        .y_label("f_x", "m/s²")
        .series(series);
    fig
}

#[test]
fn nan_infinite_and_empty_series_render() {
    let t = time(100, 1.0);
    let mut y: Vec<f64> = t.iter().map(|t| t * t).collect();
    y[10] = f64::NAN;
    y[50] = f64::INFINITY;
    let mut fig = one_panel(Series::new("gappy", t.clone(), y));
    fig.panel()
        .series(Series::new("empty", vec![], vec![]))
        .series(Series::new("all NaN", vec![f64::NAN; 3], vec![1.0; 3]));
    let svg = fig.svg().unwrap();
    assert!(svg.contains("empty") && svg.contains("all NaN"));
    let (w, h, _) = decode(&fig.png().unwrap());
    assert_eq!((w, h), (1200, 900));
}

#[test]
fn a_single_point_is_marked() {
    // One finite point draws no line, so it gets a marker (radius 4 px):
    // at least the 2x2 px around its centre are solid blue.
    let fig = one_panel(Series::new("", vec![0.5, f64::NAN], vec![0.5, 1.0]));
    let (_, _, pixels) = decode(&fig.png().unwrap());
    assert!(count_near(&pixels, BLUE, 12) >= 4);
}

#[test]
fn data_outside_fixed_limits_is_clipped_not_drawn_on_the_border() {
    // An unnamed (no legend sample) vermillion line entirely above the
    // y range must leave no vermillion pixel at all.
    let t = time(50, 1.0);
    let mut fig = Figure::new("clipped");
    fig.panel()
        .series(Series::new("", t.clone(), vec![0.5; t.len()]))
        .series(Series::new("", t.clone(), vec![5.0; t.len()]))
        .y_range(0.0, 1.0);
    let (_, _, pixels) = decode(&fig.png().unwrap());
    assert!(count_near(&pixels, BLUE, 12) > 500);
    assert_eq!(count_near(&pixels, VERMILLION, 60), 0);
}

#[test]
fn length_mismatch_names_panel_and_series() {
    let mut fig = Figure::new("bad");
    fig.panel();
    fig.panel()
        .series(Series::new("f_y MPC", vec![0.0, 1.0, 2.0], vec![0.0, 1.0]));
    let err = fig.svg().unwrap_err();
    assert!(matches!(
        err,
        PlotError::LengthMismatch {
            panel: 1,
            x_len: 3,
            y_len: 2,
            ..
        }
    ));
    assert_eq!(
        err.to_string(),
        "panel 1, series \"f_y MPC\": 3 x values but 2 y values"
    );
    assert!(fig.png().is_err());
}

#[test]
fn invalid_figures_are_rejected() {
    assert!(matches!(
        Figure::new("empty").png(),
        Err(PlotError::NoPanels { .. })
    ));

    let mut fig = one_panel(Series::new("a", vec![0.0], vec![0.0]));
    fig.size(0, 900);
    assert!(matches!(
        fig.svg(),
        Err(PlotError::BadSize { width: 0, .. })
    ));
    fig.size(5000, 900);
    assert!(matches!(
        fig.png(),
        Err(PlotError::BadSize { width: 5000, .. })
    ));

    let mut fig = Figure::new("grid");
    fig.grid(1, 1);
    fig.panel();
    fig.panel();
    assert!(matches!(
        fig.svg(),
        Err(PlotError::BadGrid { panels: 2, .. })
    ));
    fig.grid(usize::MAX, 2);
    assert!(matches!(fig.svg(), Err(PlotError::BadGrid { .. })));
    fig.grid(2, 0);
    assert!(matches!(fig.svg(), Err(PlotError::BadGrid { .. })));

    let mut fig = Figure::new("limits");
    fig.panel().y_range(1.0, -1.0);
    assert!(matches!(
        fig.svg(),
        Err(PlotError::EmptyRange { axis: "y", .. })
    ));
    let mut fig = Figure::new("limits");
    fig.panel().x_range(0.0, f64::INFINITY);
    assert!(matches!(
        fig.svg(),
        Err(PlotError::NonFinite {
            what: "x range",
            ..
        })
    ));
    let mut fig = Figure::new("line");
    fig.panel().threshold(f64::NAN, "threshold");
    assert!(matches!(
        fig.svg(),
        Err(PlotError::NonFinite {
            what: "horizontal line",
            ..
        })
    ));
}

#[test]
fn write_error_names_the_path() {
    // A directory path that is an existing file cannot be created.
    let file = std::env::temp_dir().join(format!("cuegen-plot-file-{}", std::process::id()));
    std::fs::write(&file, b"not a directory").unwrap();
    let fig = one_panel(Series::new("a", vec![0.0, 1.0], vec![0.0, 1.0]));
    let err = fig.save(&file, "fig").unwrap_err();
    match &err {
        PlotError::Write { path, .. } => assert_eq!(path, &file),
        other => panic!("expected Write, got {other:?}"),
    }
    assert!(err.to_string().contains(&file.display().to_string()));
}

#[test]
fn extreme_values_do_not_panic() {
    let cases: [(Vec<f64>, Vec<f64>); 5] = [
        (vec![0.0, 1.0], vec![-1e308, 1e308]),
        (vec![-f64::MAX, f64::MAX], vec![0.0, 1.0]),
        (vec![0.0, 1e-300], vec![1e-300, 2e-300]),
        (vec![1.0, 1.0, 1.0], vec![0.0, 1.0, 2.0]),
        (vec![0.0, 1.0], vec![7.0, 7.0]),
    ];
    for (x, y) in cases {
        let fig = one_panel(Series::new("s", x.clone(), y.clone()));
        let svg = fig.svg();
        let png = fig.png();
        assert!(svg.is_ok() && png.is_ok(), "x {x:?} y {y:?}: {svg:?}");
    }
}

#[test]
fn constant_series_is_drawn_across_the_middle() {
    // A constant y = 7 gets limits 7 ± 0.7: a horizontal line across the
    // panel, over 800 px of blue in a 1200 px wide figure.
    let t = time(100, 1.0);
    let fig = one_panel(Series::new("constant", t.clone(), vec![7.0; t.len()]));
    let (_, _, pixels) = decode(&fig.png().unwrap());
    assert!(count_near(&pixels, BLUE, 12) > 800);
}

#[test]
fn empty_panels_and_series_render() {
    let mut fig = Figure::new("empty");
    fig.grid(1, 2);
    fig.panel();
    fig.panel().series(Series::new("nothing", vec![], vec![]));
    let (w, h, _) = decode(&fig.png().unwrap());
    assert_eq!((w, h), (1200, 900));
}

#[test]
fn tiny_and_huge_figures_render() {
    for (w, h) in [(1, 1), (60, 40), (4096, 64)] {
        let mut fig = one_panel(Series::new("s", vec![0.0, 1.0], vec![0.0, 1.0]));
        fig.size(w, h);
        let (pw, ph, _) = decode(&fig.png().unwrap());
        assert_eq!((pw, ph), (w, h));
    }
}
