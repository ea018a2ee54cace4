//! One set of axes: labels with units, series, horizontal lines, limits.

use crate::range;
use crate::{PlotError, Series};

/// A horizontal dashed line, e.g. a perception threshold.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct HLine {
    pub(crate) y: f64,
    /// Legend text; `None` for no legend entry.
    pub(crate) label: Option<String>,
}

/// One set of axes in a [`Figure`](crate::Figure).
///
/// Axis labels are a quantity and a unit, written `quantity [unit]`
/// (`f_x [m/s²]`); an empty unit writes the quantity alone. Without explicit
/// limits the x axis spans the finite data exactly and the y axis spans the
/// finite data and horizontal lines plus 5 % on each side.
///
/// # Example
/// ```
/// use plot::{Figure, Series};
/// let mut fig = Figure::new("Specific force difference");
/// fig.panel()
///     .x_label("t", "s")
///     .y_label("Δf_y", "m/s²")
///     .series(Series::new("C1", vec![0.0, 1.0, 2.0], vec![0.0, 0.04, -0.02]))
///     .threshold(0.05, "perception threshold")
///     .y_range(-0.1, 0.1);
/// ```
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Panel {
    title: Option<String>,
    x_label: String,
    y_label: String,
    series: Vec<Series>,
    lines: Vec<HLine>,
    x_range: Option<(f64, f64)>,
    y_range: Option<(f64, f64)>,
}

fn axis_label(quantity: &str, unit: &str) -> String {
    if unit.is_empty() {
        quantity.to_owned()
    } else {
        format!("{quantity} [{unit}]")
    }
}

impl Panel {
    /// Title drawn above this panel.
    pub fn title(&mut self, title: impl Into<String>) -> &mut Self {
        self.title = Some(title.into());
        self
    }

    /// Label of the x axis: `quantity [unit]`.
    pub fn x_label(&mut self, quantity: &str, unit: &str) -> &mut Self {
        self.x_label = axis_label(quantity, unit);
        self
    }

    /// Label of the y axis: `quantity [unit]`.
    pub fn y_label(&mut self, quantity: &str, unit: &str) -> &mut Self {
        self.y_label = axis_label(quantity, unit);
        self
    }

    /// Add a series; it is drawn over the ones added before.
    pub fn series(&mut self, series: Series) -> &mut Self {
        self.series.push(series);
        self
    }

    /// A black dashed horizontal line at `y`, with a legend entry unless
    /// `label` is empty.
    pub fn hline(&mut self, y: f64, label: &str) -> &mut Self {
        self.lines.push(HLine {
            y,
            label: (!label.is_empty()).then(|| label.to_owned()),
        });
        self
    }

    /// Black dashed lines at `+magnitude` and `-magnitude` with one legend
    /// entry, as for the ±0.05 m/s² specific-force perception threshold.
    pub fn threshold(&mut self, magnitude: f64, label: &str) -> &mut Self {
        self.hline(magnitude, label).hline(-magnitude, "")
    }

    /// Fix the x axis to `[lo, hi]` (within ±1e300); data outside is clipped.
    pub fn x_range(&mut self, lo: f64, hi: f64) -> &mut Self {
        self.x_range = Some((lo, hi));
        self
    }

    /// Fix the y axis to `[lo, hi]` (within ±1e300); data outside is clipped.
    pub fn y_range(&mut self, lo: f64, hi: f64) -> &mut Self {
        self.y_range = Some((lo, hi));
        self
    }

    pub(crate) fn panel_title(&self) -> Option<&str> {
        self.title.as_deref()
    }

    pub(crate) fn x_axis_label(&self) -> &str {
        &self.x_label
    }

    pub(crate) fn y_axis_label(&self) -> &str {
        &self.y_label
    }

    pub(crate) fn all_series(&self) -> &[Series] {
        &self.series
    }

    pub(crate) fn lines(&self) -> &[HLine] {
        &self.lines
    }

    /// Check lengths, finiteness of lines and limits, and non-empty limits.
    pub(crate) fn validate(&self, panel: usize) -> Result<(), PlotError> {
        for s in &self.series {
            if s.x().len() != s.y().len() {
                return Err(PlotError::LengthMismatch {
                    panel,
                    series: s.name().to_owned(),
                    x_len: s.x().len(),
                    y_len: s.y().len(),
                });
            }
        }
        let within = |what, value: f64, bound: f64| {
            if value.abs() <= bound {
                Ok(())
            } else {
                Err(PlotError::NonFinite { panel, what, value })
            }
        };
        for line in &self.lines {
            within("horizontal line", line.y, f64::MAX)?;
        }
        for (axis, what, limits) in [
            ("x", "x range", self.x_range),
            ("y", "y range", self.y_range),
        ] {
            if let Some((lo, hi)) = limits {
                within(what, lo, range::MAX_MAGNITUDE)?;
                within(what, hi, range::MAX_MAGNITUDE)?;
                if lo >= hi {
                    return Err(PlotError::EmptyRange {
                        panel,
                        axis,
                        lo,
                        hi,
                    });
                }
            }
        }
        Ok(())
    }

    /// Extent of the finite x values of all series.
    pub(crate) fn x_extent(&self) -> Option<(f64, f64)> {
        range::extent(self.series.iter().flat_map(|s| s.x().iter().copied()))
    }

    /// The x limits: explicit, else `shared` (the figure's common extent)
    /// or this panel's data; padded only when points are marked, so that
    /// end markers are not cut in half.
    pub(crate) fn x_limits(&self, shared: Option<(f64, f64)>) -> (f64, f64) {
        let pad = if self.series.iter().any(Series::has_markers) {
            0.03
        } else {
            0.0
        };
        self.x_range
            .unwrap_or_else(|| range::limits(shared.or_else(|| self.x_extent()), pad))
    }

    /// The y limits: explicit, else finite data and lines plus 5 %.
    pub(crate) fn y_limits(&self) -> (f64, f64) {
        self.y_range.unwrap_or_else(|| {
            let data = range::extent(
                self.series
                    .iter()
                    .flat_map(|s| s.finite_runs().into_iter().flatten().map(|(_, y)| y)),
            );
            let lines = range::extent(self.lines.iter().map(|l| l.y));
            range::limits(range::union(data, lines), 0.05)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn y_limits_cover_data_and_thresholds() {
        let mut p = Panel::default();
        p.series(Series::new("a", vec![0.0, 1.0], vec![0.0, 0.01]))
            .threshold(0.05, "thr");
        // Extent [-0.05, 0.05], padded by 5 % of its width 0.1.
        let (lo, hi) = p.y_limits();
        assert!((lo + 0.055).abs() < 1e-15 && (hi - 0.055).abs() < 1e-15);
    }

    #[test]
    fn y_limits_ignore_points_with_non_finite_x() {
        let mut p = Panel::default();
        p.series(Series::new("a", vec![0.0, f64::NAN], vec![1.0, 100.0]));
        // Only y = 1 is drawn: 1 ± 1/10, within rounding of 0.9 and 1.1.
        let (lo, hi) = p.y_limits();
        assert!((lo - 0.9).abs() < 1e-15 && (hi - 1.1).abs() < 1e-15);
    }

    #[test]
    fn validate_reports_mismatch_and_bad_limits() {
        let mut p = Panel::default();
        p.series(Series::new("a", vec![0.0; 3], vec![0.0; 2]));
        assert!(matches!(
            p.validate(4),
            Err(PlotError::LengthMismatch {
                panel: 4,
                x_len: 3,
                y_len: 2,
                ..
            })
        ));
        let mut p = Panel::default();
        p.y_range(1.0, 1.0);
        assert!(matches!(
            p.validate(0),
            Err(PlotError::EmptyRange { axis: "y", .. })
        ));
        let mut p = Panel::default();
        p.hline(f64::NAN, "");
        assert!(matches!(
            p.validate(0),
            Err(PlotError::NonFinite {
                what: "horizontal line",
                ..
            })
        ));
    }
}
