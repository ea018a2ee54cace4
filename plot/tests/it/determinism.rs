//! The same figure gives byte-identical SVG and PNG output.

use crate::common;

use common::time;
use plot::{Figure, Series};

fn figure() -> Figure {
    let t = time(300, 3.0);
    let mut fig = Figure::new("Determinism");
    fig.grid(1, 2);
    for k in 0..2 {
        let y: Vec<f64> = t.iter().map(|t| (t * (k + 1) as f64).sin()).collect();
        fig.panel()
            .x_label("t", "s")
            .y_label("q", "m")
            .series(Series::new(format!("DoF {k}"), t.clone(), y))
            .hline(0.5, "limit");
    }
    fig
}

#[test]
fn svg_is_deterministic() {
    let a = figure().svg().unwrap();
    let b = figure().svg().unwrap();
    assert!(a == b, "two renders of the same figure differ");
}

#[test]
fn saved_files_are_byte_identical() {
    let base = std::env::temp_dir().join(format!("cuegen-plot-det-{}", std::process::id()));
    let fig = figure();
    fig.save(&base.join("a"), "f").unwrap();
    fig.save(&base.join("b"), "f").unwrap();
    for name in ["f.svg", "f.png"] {
        let a = std::fs::read(base.join("a").join(name)).unwrap();
        let b = std::fs::read(base.join("b").join(name)).unwrap();
        assert!(a == b, "{name} differs between two saves");
    }
}
