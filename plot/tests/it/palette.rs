//! Series get distinct (colour, dash) pairs from the palette, by position or
//! by [`Series::color`], and their legend samples match them.

use crate::common;

use common::{attribute, elements, time};
use plot::{Figure, LineStyle, Series};

/// The stroke colour and dash array of a line.
type Stroke = (String, String);

/// The strokes of every series path and every legend sample, in order.
fn strokes(fig: &Figure) -> (Vec<Stroke>, Vec<Stroke>) {
    let svg = fig.svg().unwrap();
    let pair = |e: &&str| {
        let get = |name| attribute(e, name).unwrap_or("").to_owned();
        (get("stroke"), get("stroke-dasharray"))
    };
    let paths = elements(&svg, "path").iter().map(pair).collect();
    // Without horizontal lines, the legend samples are the only lines with
    // a stroke of their own (grid and ticks take their group's).
    let samples = elements(&svg, "line")
        .iter()
        .filter(|e| attribute(e, "stroke").is_some())
        .map(pair)
        .collect();
    (paths, samples)
}

#[test]
fn twelve_series_have_distinct_colour_and_dash() {
    let t = time(100, 1.0);
    let mut fig = Figure::new("twelve");
    let panel = fig.panel();
    for k in 0..12 {
        let y = t.iter().map(|t| (t + k as f64).sin()).collect();
        panel.series(Series::new(format!("s{k}"), t.clone(), y));
    }
    let (paths, samples) = strokes(&fig);
    assert_eq!(paths.len(), 12);
    for i in 0..12 {
        for j in i + 1..12 {
            assert_ne!(paths[i], paths[j], "series {i} and {j}");
        }
    }
    // Seven solid colours, then the same colours dashed.
    assert!(paths[..7].iter().all(|(_, dash)| dash.is_empty()));
    assert_eq!(paths[7].0, paths[0].0);
    assert!(!paths[7].1.is_empty());
    assert_eq!(samples, paths);
}

#[test]
fn color_selects_by_index_and_style_overrides_the_dash() {
    let t = time(10, 1.0);
    let y = vec![0.0; t.len()];
    let mut fig = Figure::new("index");
    fig.panel()
        .series(Series::new("a", t.clone(), y.clone()).color(8))
        .series(Series::new("b", t.clone(), y.clone()).color(1))
        .series(Series::new("c", t, y).color(8).style(LineStyle::Solid));
    let (paths, _) = strokes(&fig);
    // Entry 8: the colour of entry 1, dashed.
    assert_eq!(paths[0].0, paths[1].0);
    assert!(!paths[0].1.is_empty() && paths[1].1.is_empty());
    assert_eq!(paths[2], paths[1]);
}
