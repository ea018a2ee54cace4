//! Drawing a validated [`Figure`] on any plotters backend.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::clip::Rect;
use crate::legend::{self, Legend};
use crate::style::{palette, Metrics, GRID_COLOR, LINE_COLOR};
use crate::ticks::TickFormat;
use crate::{Figure, LineStyle, Panel};

/// Design sizes (pixels at 1200x900).
const TITLE: f64 = 30.0;
const PANEL_TITLE: f64 = 20.0;
const AXIS_LABEL: f64 = 21.0;
const TICK: f64 = 18.0;
const TICK_MARK: f64 = 5.0;
/// Space between tick labels and the axis label, and around titles.
const GAP: f64 = 8.0;
/// Fewest label heights between y tick labels.
const Y_TICK_SPACING: f64 = 1.6;
/// Fewest em between neighbouring x tick labels.
const X_TICK_GAP_EM: f64 = 1.5;
/// Most labelled ticks per axis.
const MAX_TICKS: usize = 12;

type AreaResult<T, DB> = Result<T, DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// Limits and tick labels of one panel's axes.
struct Axes {
    x: (f64, f64),
    y: (f64, f64),
    /// Most tick labels per axis, as passed to plotters (which picks steps
    /// of 1, 2 or 5 × 10ⁿ giving at most that many).
    counts: (usize, usize),
    x_ticks: TickFormat,
    y_ticks: TickFormat,
    show_x_label: bool,
}

/// Widths shared by all panels, so that their axes line up.
struct Frame<'a> {
    m: &'a Metrics,
    legend_width: u32,
    /// Width of the label area left of the y axis.
    y_label_area: u32,
}

/// Draw `fig` (already validated) on `root`, a canvas `density` times finer
/// than the figure's size, and present it.
pub(crate) fn draw<DB: DrawingBackend>(
    fig: &Figure,
    root: &DrawingArea<DB, Shift>,
    density: u32,
) -> AreaResult<(), DB> {
    let (width, height) = root.dim_in_pixel();
    let m = Metrics::new(width / density, height / density, density);
    root.fill(&WHITE)?;

    let title_font = m.font(TITLE).color(&BLACK);
    let (_, title_h) = root.estimate_text_size(fig.title_text(), &title_font)?;
    let (title_area, mut body) = root.split_vertically(title_h + 2 * m.px(12.0));
    title_area.draw(&Text::new(
        fig.title_text(),
        ((width / 2) as i32, (title_area.dim_in_pixel().1 / 2) as i32),
        title_font.pos(Pos::new(HPos::Center, VPos::Center)),
    ))?;

    let legend = Legend::of(&body, fig.panels(), &m)?;
    if let Legend::Shared(entries) = &legend {
        let used = legend::draw_rows(&body, entries, &m)?;
        body = body.split_vertically(used).1;
    }

    let (rows, cols) = fig.grid_shape();
    let (body_w, body_h) = body.dim_in_pixel();
    let cell = (body_w / cols as u32, body_h / rows as u32);
    let mut axes = Vec::with_capacity(fig.panels().len());
    for k in 0..fig.panels().len() {
        axes.push(plan_axes(&body, fig, k, cell, legend.beside_width(), &m)?);
    }
    let frame = Frame {
        m: &m,
        legend_width: legend.beside_width(),
        y_label_area: y_label_area(&body, fig.panels(), &axes, &m)?,
    };
    let cells = body.split_evenly((rows, cols));
    for ((panel, axes), cell) in fig.panels().iter().zip(&axes).zip(cells) {
        draw_panel(panel, axes, &cell, &frame)?;
    }
    root.present()
}

/// Limits and tick labels of panel `k` in a cell of `cell` pixels: as many
/// ticks as fit without crowding.
fn plan_axes<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    fig: &Figure,
    k: usize,
    cell: (u32, u32),
    legend_width: u32,
    m: &Metrics,
) -> AreaResult<Axes, DB> {
    let panel = &fig.panels()[k];
    let (_, cols) = fig.grid_shape();
    let shared = fig.shared_x_extent(k % cols);
    let x = panel.x_limits(shared);
    let y = panel.y_limits();

    let tick_font = m.font(TICK);
    let (em, tick_h) = area.estimate_text_size("M", &tick_font)?;
    // The axes take about 6 label heights left of and 4 below the plot.
    let plot_w = cell.0.saturating_sub(legend_width + 6 * tick_h);
    let plot_h = cell.1.saturating_sub(4 * tick_h);
    let y_count =
        ((f64::from(plot_h) / (Y_TICK_SPACING * f64::from(tick_h))) as usize).clamp(2, MAX_TICKS);
    // Fewer x ticks until their labels fit side by side with gaps.
    let mut x_count = MAX_TICKS;
    let x_ticks = loop {
        let ticks = TickFormat::new(x.0, x.1, x_count);
        let mut widest = 0;
        for label in ticks.labels() {
            widest = widest.max(area.estimate_text_size(&label, &tick_font)?.0);
        }
        let gap = (X_TICK_GAP_EM * f64::from(em)) as u32;
        let needed = ticks.labels().count() as u32 * (widest + gap);
        if needed <= plot_w || x_count == 2 {
            break ticks;
        }
        x_count -= 1;
    };
    let bottom_of_column = k + cols >= fig.panels().len();
    Ok(Axes {
        x,
        y,
        counts: (x_count, y_count),
        x_ticks,
        y_ticks: TickFormat::new(y.0, y.1, y_count),
        show_x_label: shared.is_none() || bottom_of_column,
    })
}

/// Room for the widest y tick label of any panel and the rotated y label.
fn y_label_area<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panels: &[Panel],
    axes: &[Axes],
    m: &Metrics,
) -> AreaResult<u32, DB> {
    let tick_font = m.font(TICK);
    let mut widest = 0;
    for a in axes {
        for label in a.y_ticks.labels() {
            widest = widest.max(area.estimate_text_size(&label, &tick_font)?.0);
        }
    }
    let mut desc = 0;
    for p in panels.iter().filter(|p| !p.y_axis_label().is_empty()) {
        let (_, h) = area.estimate_text_size(p.y_axis_label(), &m.font(AXIS_LABEL))?;
        desc = desc.max(h + m.px(GAP));
    }
    Ok(2 * m.px(TICK_MARK) + widest + desc)
}

fn draw_panel<DB: DrawingBackend>(
    panel: &Panel,
    axes: &Axes,
    cell: &DrawingArea<DB, Shift>,
    frame: &Frame<'_>,
) -> AreaResult<(), DB> {
    let m = frame.m;
    let (cell_w, _) = cell.dim_in_pixel();
    let (chart_area, legend_area) =
        cell.split_horizontally(cell_w.saturating_sub(frame.legend_width));

    let tick_font = m.font(TICK);
    let label_font = m.font(AXIS_LABEL);
    let title_font = m.font(PANEL_TITLE).color(&BLACK);
    let (_, tick_h) = cell.estimate_text_size("0", &tick_font)?;
    let x_desc = axes.show_x_label && !panel.x_axis_label().is_empty();
    let desc_h = if x_desc {
        cell.estimate_text_size(panel.x_axis_label(), &label_font)?
            .1
            + m.px(GAP)
    } else {
        m.px(GAP) / 2
    };
    let title_h = match panel.panel_title() {
        Some(title) => cell.estimate_text_size(title, &title_font)?.1 + m.px(GAP),
        None => 0,
    };
    let (x0, x1) = axes.x;
    let (y0, y1) = axes.y;
    let mut chart = ChartBuilder::on(&chart_area)
        .margin_top(m.px(10.0) + title_h)
        .margin_bottom(m.px(6.0))
        .margin_left(m.px(6.0))
        .margin_right(m.px(18.0))
        .x_label_area_size(2 * m.px(TICK_MARK) + tick_h + desc_h)
        .y_label_area_size(frame.y_label_area)
        .build_cartesian_2d(x0..x1, y0..y1)?;

    let x_formatter = |v: &f64| axes.x_ticks.label(*v);
    let y_formatter = |v: &f64| axes.y_ticks.label(*v);
    let mut mesh = chart.configure_mesh();
    mesh.max_light_lines(0)
        .bold_line_style(GRID_COLOR.stroke_width(m.px(1.0)))
        .axis_style(BLACK.stroke_width(m.px(1.0)))
        .set_all_tick_mark_size(m.px(TICK_MARK))
        .label_style(tick_font)
        .axis_desc_style(label_font)
        .x_labels(axes.counts.0)
        .y_labels(axes.counts.1)
        .x_label_formatter(&x_formatter)
        .y_label_formatter(&y_formatter)
        .y_desc(panel.y_axis_label());
    if x_desc {
        mesh.x_desc(panel.x_axis_label());
    }
    mesh.draw()?;

    let (plot_x, plot_y) = chart.plotting_area().get_pixel_range();
    if let Some(title) = panel.panel_title() {
        let (cell_x, cell_y) = cell.get_pixel_range();
        let centre = (plot_x.start + plot_x.end) / 2 - cell_x.start;
        let bottom = plot_y.start - cell_y.start - m.px(GAP) as i32;
        let font = title_font.pos(Pos::new(HPos::Center, VPos::Bottom));
        cell.draw(&Text::new(title, (centre, bottom), font))?;
    }

    let bounds = Rect {
        x: axes.x,
        y: axes.y,
    };
    let (dash, gap) = m.dash();
    let line_style = LINE_COLOR.stroke_width(m.line_width());
    for line in panel.lines().iter().filter(|l| y0 <= l.y && l.y <= y1) {
        let ends = [(x0, line.y), (x1, line.y)];
        chart.draw_series(DashedLineSeries::new(ends, dash, gap, line_style))?;
    }
    for (k, series) in panel.all_series().iter().enumerate() {
        let color = palette(series.color_index().unwrap_or(k));
        let stroke = color.stroke_width(m.line_width());
        for run in series.finite_runs() {
            for piece in bounds.clip_run(&run) {
                let points = piece.iter().copied();
                match series.line_style() {
                    LineStyle::Solid => chart.draw_series(LineSeries::new(points, stroke))?,
                    LineStyle::Dashed => {
                        chart.draw_series(DashedLineSeries::new(points, dash, gap, stroke))?
                    }
                };
            }
            // A lone finite point would draw no line: mark it.
            if series.has_markers() || run.len() == 1 {
                let r = m.marker_radius();
                let inside = run.iter().filter(|p| bounds.contains(**p));
                chart.draw_series(inside.map(|&p| Circle::new(p, r, color.filled())))?;
            }
        }
    }

    if frame.legend_width > 0 {
        let legend_top = legend_area.get_pixel_range().1.start;
        let top = (plot_y.start - legend_top).max(0) as u32;
        legend::draw_column(&legend_area, panel, top, m)?;
    }
    Ok(())
}
