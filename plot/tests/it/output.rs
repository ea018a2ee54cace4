//! `Figure::save` writes an SVG and a PNG of the requested size that show
//! the title, axis labels, legend and data.

use crate::common;

use common::{count_near, decode, time, BLUE, GREEN, VERMILLION};
use plot::{Figure, LineStyle, Series};

fn out_dir(test: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("cuegen-plot-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Three stacked panels f_x, f_y, f_z of two conditions with thresholds.
fn stacked() -> Figure {
    let t = time(400, 8.0);
    let mut fig = Figure::new("Specific force at the CRP");
    fig.share_x();
    for (k, axis) in ["f_x", "f_y", "f_z"].into_iter().enumerate() {
        let phase = k as f64;
        let a: Vec<f64> = t.iter().map(|t| 0.2 * (t + phase).sin()).collect();
        let b: Vec<f64> = t.iter().map(|t| 0.1 * (2.0 * t + phase).cos()).collect();
        fig.panel()
            .x_label("t", "s")
            .y_label(axis, "m/s²")
            .series(Series::new("reference", t.clone(), a).style(LineStyle::Dashed))
            .series(Series::new("RTI & MPC <fast>", t.clone(), b))
            .threshold(0.05, "perception threshold");
    }
    fig
}

#[test]
fn save_writes_svg_and_png_of_requested_size() {
    let dir = out_dir("save");
    stacked().save(&dir, "fig").unwrap();
    let (w, h, _) = decode(&std::fs::read(dir.join("fig.png")).unwrap());
    assert_eq!((w, h), (1200, 900));
    let svg = std::fs::read_to_string(dir.join("fig.svg")).unwrap();
    assert!(
        svg.starts_with(r#"<svg width="1200" height="900" "#),
        "{}",
        &svg[..80]
    );

    let mut fig = stacked();
    fig.size(640, 480);
    let (w, h, _) = decode(&fig.png().unwrap());
    assert_eq!((w, h), (640, 480));
    assert!(fig.svg().unwrap().contains(r#"viewBox="0 0 640 480""#));
    assert!(fig
        .svg()
        .unwrap()
        .starts_with(r#"<svg width="640" height="480" "#));
}

#[test]
fn png_is_not_blank_and_shows_series_colours() {
    let (w, h, pixels) = decode(&stacked().png().unwrap());
    let total = (w * h) as usize;
    let white = count_near(&pixels, [255, 255, 255], 0);
    // Mostly white paper, but curves, text and grid ink at least 2 % of it.
    assert!(
        white < total * 98 / 100 && white > total / 2,
        "{white} of {total}"
    );
    let mut distinct: Vec<[u8; 3]> = pixels.clone();
    distinct.sort_unstable();
    distinct.dedup();
    assert!(distinct.len() > 100, "{} colours", distinct.len());
    // The series default to palette entries 0 and 1 (blue, vermillion);
    // each is drawn 2 px wide over ~1000 px of axis in three panels, so it
    // has well over 1000 pixels within anti-aliasing rounding (±12) of its
    // colour. Green (entry 2) is not used.
    for color in [BLUE, VERMILLION] {
        let n = count_near(&pixels, color, 12);
        assert!(n > 1000, "{color:?}: {n}");
    }
    assert_eq!(count_near(&pixels, GREEN, 12), 0);
}

#[test]
fn png_shows_the_text_in_the_embedded_font() {
    // The same figure with a blank title and a real one: the title band
    // (the top 40 px, above the axes) gains dark pixels over the title's
    // width.
    let dark_columns = |title: &str| {
        let mut fig = Figure::new(title);
        fig.panel()
            .series(Series::new("", vec![0.0, 1.0], vec![0.0, 1.0]));
        let (w, _, pixels) = decode(&fig.png().unwrap());
        let band = &pixels[..(40 * w) as usize];
        let mut columns: Vec<u32> = (0..band.len())
            .filter(|&i| band[i].iter().all(|&c| c < 100))
            .map(|i| i as u32 % w)
            .collect();
        columns.sort_unstable();
        columns.dedup();
        columns
    };
    assert!(dark_columns(" ").is_empty());
    let columns = dark_columns("Specific force at the CRP");
    // 25 glyphs of ~24 px text, centred on 600: ink over some 300 px.
    let (first, last) = (columns[0], *columns.last().unwrap());
    assert!(columns.len() > 150, "{} dark columns", columns.len());
    assert!(
        first > 350 && last < 850 && last - first > 250,
        "{first}..{last}"
    );
    assert!(
        (f64::from(first + last) / 2.0 - 600.0).abs() < 10.0,
        "{first}..{last}"
    );
}

#[test]
fn svg_has_title_labels_and_escaped_legend() {
    let svg = stacked().svg().unwrap();
    for text in [
        "Specific force at the CRP",
        "f_x [m/s²]",
        "f_y [m/s²]",
        "f_z [m/s²]",
        "reference",
        "RTI &amp; MPC &lt;fast&gt;",
        "perception threshold",
    ] {
        assert!(svg.contains(text), "missing {text:?}");
    }
    // Shared x axis: the x label only under the bottom panel.
    assert_eq!(svg.matches("t [s]").count(), 1);
    // Tick labels use a true minus sign.
    assert!(svg.contains("\u{2212}0.2"));
}

#[test]
fn legend_is_shared_only_when_all_panels_agree() {
    // The three panels of `stacked` have identical entries: one legend.
    let svg = stacked().svg().unwrap();
    assert_eq!(svg.matches("perception threshold").count(), 1);

    let mut fig = stacked();
    fig.panel()
        .x_label("t", "s")
        .y_label("ω_z", "rad/s")
        .series(Series::new("yaw rate", vec![0.0, 1.0], vec![0.0, 1.0]));
    let svg = fig.svg().unwrap();
    // Now one legend column per panel: three list the threshold.
    assert_eq!(svg.matches("perception threshold").count(), 3);
    assert_eq!(svg.matches("yaw rate").count(), 1);
}
