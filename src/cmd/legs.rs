//! `cuegen legs`: the single-DoF reach of a hexapod's legs next to the
//! chain's box limits, and plots of workspace slices.

use std::fmt::Write;

use cuegen::legs::{leg_workspace, LegWorkspace, Slice, SLICE_HEIGHTS};
use kinematics_gen::{LegBound, Reach};
use plot::{Figure, Series};
use serde::Serialize;

use crate::cli::LegsArgs;
use crate::cli_error::CliError;
use crate::output;

/// Hexapod DoFs in the order of the reach, with the factor from SI to the
/// unit shown (m; rotations in degrees).
const DOFS: [(&str, f64, &str); 6] = [
    ("x_h", 1.0, "m"),
    ("y_h", 1.0, "m"),
    ("z_h", 1.0, "m"),
    ("phi", 180.0 / std::f64::consts::PI, "deg"),
    ("theta", 180.0 / std::f64::consts::PI, "deg"),
    ("psi", 180.0 / std::f64::consts::PI, "deg"),
];

/// One DoF of the `--json` output (a contract: fields are only ever added).
#[derive(Serialize)]
struct DofJson {
    dof: &'static str,
    unit: &'static str,
    reach_min: f64,
    reach_max: f64,
    stop_min: Option<String>,
    stop_max: Option<String>,
    box_min: f64,
    box_max: f64,
    velocity: f64,
    acceleration: f64,
}

/// The `--json` output.
#[derive(Serialize)]
struct LegsJson {
    chain: String,
    neutral_leg_length: f64,
    stroke: f64,
    dofs: Vec<DofJson>,
}

/// `leg_3 max`: the leg that stops a reach and at which end.
fn stop(r: &Reach) -> Option<String> {
    r.stop.map(|s| {
        let end = match s.bound {
            LegBound::Min => "min",
            LegBound::Max => "max",
        };
        format!("leg_{} {end}", s.leg + 1)
    })
}

fn summarize(name: &str, w: &LegWorkspace) -> LegsJson {
    let g = &w.geometry;
    LegsJson {
        chain: name.to_owned(),
        neutral_leg_length: g.leg_lengths(&[0.0; 6])[0],
        stroke: g.leg_length.max - g.leg_length.min,
        dofs: DOFS
            .iter()
            .zip(&w.reach)
            .zip(&w.boxes)
            .map(|((&(dof, k, unit), r), b)| DofJson {
                dof,
                unit,
                reach_min: -k * r.negative.extent,
                reach_max: k * r.positive.extent,
                stop_min: stop(&r.negative),
                stop_max: stop(&r.positive),
                box_min: k * b[0],
                box_max: k * b[1],
                velocity: k * r.velocity,
                acceleration: k * r.acceleration,
            })
            .collect(),
    }
}

/// A closed boundary as a series, scaled by `k`.
fn outline(name: String, s: &Slice, k: f64, color: usize) -> Series {
    let mut pts = s.boundary.clone();
    pts.extend(s.boundary.first().copied());
    Series::new(
        name,
        pts.iter().map(|p| k * p[0]).collect(),
        pts.iter().map(|p| k * p[1]).collect(),
    )
    .color(color)
}

/// The box of two DoFs as a closed rectangle.
fn rectangle(b: [[f64; 2]; 2], k: f64, color: usize) -> Series {
    let (x, y) = (b[0].map(|v| k * v), b[1].map(|v| k * v));
    Series::new(
        "box limits",
        vec![x[0], x[1], x[1], x[0], x[0]],
        vec![y[0], y[0], y[1], y[1], y[0]],
    )
    .color(color)
    .style(plot::LineStyle::Dashed)
}

fn plot(name: &str, w: &LegWorkspace, args: &LegsArgs) -> Result<(), CliError> {
    let mut fig = Figure::new(format!("{name}: leg workspace through neutral"));
    fig.grid(1, 2).size(1600, 720);
    let xy = fig.panel();
    xy.title("x–y at three heights")
        .x_label("x_h", "m")
        .y_label("y_h", "m");
    for (i, (s, f)) in w.xy.iter().zip(SLICE_HEIGHTS).enumerate() {
        xy.series(outline(
            format!("z_h = {:+.3} m ({f:+} of reach)", s.through[2]),
            s,
            1.0,
            i,
        ));
    }
    xy.series(rectangle([w.boxes[0], w.boxes[1]], 1.0, 3));
    let deg = DOFS[3].1;
    let rp = fig.panel();
    rp.title("roll–pitch at neutral")
        .x_label("φ", "deg")
        .y_label("θ", "deg");
    rp.series(outline("legs".to_owned(), &w.roll_pitch, deg, 0));
    rp.series(rectangle([w.boxes[3], w.boxes[4]], deg, 3));
    std::fs::create_dir_all(&args.out).map_err(|source| CliError::Write {
        path: args.out.clone(),
        source,
    })?;
    Ok(fig.save(&args.out, &format!("{name}_legs"))?)
}

/// Computes, prints and plots the leg workspace.
pub fn run(args: &LegsArgs) -> Result<String, CliError> {
    let chain = args.chain.resolve_chain()?;
    let w = leg_workspace(&chain)?;
    let summary = summarize(chain.name(), &w);
    plot(chain.name(), &w, args)?;
    if args.json {
        return output::json(&summary);
    }
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{}: legs {:.4} m at neutral, stroke {:.4} m; single-DoF reach (others at neutral) and the chain's box limits",
        summary.chain, summary.neutral_leg_length, summary.stroke
    );
    let _ = writeln!(
        s,
        "{:>6} {:>4} {:>10} {:>10} {:>12} {:>12} {:>10} {:>10} {:>10} {:>11}",
        "dof",
        "unit",
        "reach min",
        "reach max",
        "stop min",
        "stop max",
        "box min",
        "box max",
        "velocity",
        "accel."
    );
    for d in &summary.dofs {
        let _ = writeln!(
            s,
            "{:>6} {:>4} {:>10.4} {:>10.4} {:>12} {:>12} {:>10.4} {:>10.4} {:>10.3} {:>11.2}",
            d.dof,
            d.unit,
            d.reach_min,
            d.reach_max,
            d.stop_min.as_deref().unwrap_or("-"),
            d.stop_max.as_deref().unwrap_or("-"),
            d.box_min,
            d.box_max,
            d.velocity,
            d.acceleration
        );
    }
    let _ = writeln!(
        s,
        "velocity and acceleration: the DoF's rate at neutral when the fastest leg is at its limit (per s, per s²)\nplots: {}",
        args.out.join(format!("{}_legs.{{svg,png}}", chain.name())).display()
    );
    Ok(s)
}
