//! Legends, always outside the axes so they never cover data: one shared row
//! under the title when every panel has the same entries, else a column
//! beside each panel.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::style::{palette, Metrics, LINE_COLOR};
use crate::{LineStyle, Panel};

/// Design sizes (pixels at 1200x900).
const FONT: f64 = 18.0;
const SAMPLE: f64 = 36.0;
const GAP: f64 = 10.0;
/// Space between entries of a legend row.
const ENTRY_GAP: f64 = 28.0;
/// Height of one legend line, in font sizes.
const LINE: f64 = 1.5;

type AreaResult<T, DB> = Result<T, DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// One legend entry: a line sample and its text.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Entry<'a> {
    label: &'a str,
    color: RGBColor,
    style: LineStyle,
    markers: bool,
}

/// The legend entries of a panel: its named series, then its labelled lines.
fn entries(panel: &Panel) -> Vec<Entry<'_>> {
    let series = panel.all_series().iter().enumerate();
    let series = series
        .filter(|(_, s)| !s.name().is_empty())
        .map(|(k, s)| Entry {
            label: s.name(),
            color: palette(s.color_index().unwrap_or(k)),
            style: s.line_style(),
            markers: s.has_markers(),
        });
    let lines = panel.lines().iter().filter_map(|l| {
        l.label.as_deref().map(|label| Entry {
            label,
            color: LINE_COLOR,
            style: LineStyle::Dashed,
            markers: false,
        })
    });
    series.chain(lines).collect()
}

/// Where the legends of a figure go.
pub(crate) enum Legend<'a> {
    /// No panel has a legend entry.
    None,
    /// Every panel (of several) has these entries: one row for the figure.
    Shared(Vec<Entry<'a>>),
    /// A column of this width beside every panel (the same for all, so
    /// that stacked axes line up), listing that panel's entries.
    Beside(u32),
}

impl<'a> Legend<'a> {
    /// Choose the legend placement of `panels`.
    pub(crate) fn of<DB: DrawingBackend>(
        area: &DrawingArea<DB, Shift>,
        panels: &'a [Panel],
        m: &Metrics,
    ) -> AreaResult<Self, DB> {
        let all: Vec<Vec<Entry<'a>>> = panels.iter().map(entries).collect();
        if all.iter().all(Vec::is_empty) {
            return Ok(Self::None);
        }
        if all.len() > 1 && all.windows(2).all(|w| w[0] == w[1]) {
            return Ok(Self::Shared(all[0].clone()));
        }
        let font = m.font(FONT);
        let mut widest = 0;
        for entry in all.iter().flatten() {
            widest = widest.max(area.estimate_text_size(entry.label, &font)?.0);
        }
        Ok(Self::Beside(widest + m.px(SAMPLE) + 3 * m.px(GAP)))
    }

    /// Width of the column beside each panel (0 unless [`Legend::Beside`]).
    pub(crate) fn beside_width(&self) -> u32 {
        match self {
            Self::Beside(width) => *width,
            _ => 0,
        }
    }
}

/// Draw a shared legend as centred rows at the top of `area`, wrapping
/// where a row would be wider than `area`; returns the height used.
pub(crate) fn draw_rows<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry<'_>],
    m: &Metrics,
) -> AreaResult<u32, DB> {
    let font = m.font(FONT);
    let (avail, _) = area.dim_in_pixel();
    let mut widths = Vec::with_capacity(entries.len());
    for entry in entries {
        let (w, _) = area.estimate_text_size(entry.label, &font)?;
        widths.push(m.px(SAMPLE) + m.px(GAP) + w);
    }
    // Greedy line breaking: (first entry, last entry + 1, line width).
    let gap = m.px(ENTRY_GAP);
    let mut lines: Vec<(usize, usize, u32)> = Vec::new();
    for (k, &w) in widths.iter().enumerate() {
        match lines.last_mut() {
            Some((_, end, width)) if *width + gap + w <= avail => {
                *end = k + 1;
                *width += gap + w;
            }
            _ => lines.push((k, k + 1, w)),
        }
    }
    let row = m.px(LINE * FONT);
    for (line, &(first, end, width)) in lines.iter().enumerate() {
        let mut x = (avail.saturating_sub(width) / 2) as i32;
        let y = (row / 2 + line as u32 * row) as i32;
        for k in first..end {
            draw_entry(area, &entries[k], (x, y), m)?;
            x += (widths[k] + gap) as i32;
        }
    }
    Ok(lines.len() as u32 * row)
}

/// Draw the legend column of `panel` in `area`, starting `top` pixels down.
pub(crate) fn draw_column<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    top: u32,
    m: &Metrics,
) -> AreaResult<(), DB> {
    let row = m.px(LINE * FONT);
    for (k, entry) in entries(panel).iter().enumerate() {
        let y = top + row / 2 + k as u32 * row;
        draw_entry(area, entry, (m.px(GAP) as i32, y as i32), m)?;
    }
    Ok(())
}

/// Draw one entry with its sample starting at `x` and centred on `y`.
fn draw_entry<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entry: &Entry<'_>,
    (x, y): (i32, i32),
    m: &Metrics,
) -> AreaResult<(), DB> {
    let x1 = x + m.px(SAMPLE) as i32;
    let stroke = entry.color.stroke_width(m.line_width());
    let sample = [(x, y), (x1, y)];
    match entry.style {
        LineStyle::Solid => area.draw(&PathElement::new(sample, stroke))?,
        LineStyle::Dashed => {
            let (dash, gap) = m.dash();
            area.draw(&DashedPathElement::new(sample, dash, gap, stroke))?
        }
    }
    if entry.markers {
        let r = m.marker_radius();
        area.draw(&Circle::new(((x + x1) / 2, y), r, entry.color.filled()))?;
    }
    let font = m.font(FONT).pos(Pos::new(HPos::Left, VPos::Center));
    area.draw(&Text::new(entry.label, (x1 + m.px(GAP) as i32, y), font))
}
