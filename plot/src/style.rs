//! Colours, the embedded font and pixel sizes scaled to the figure.

use plotters::style::{RGBColor, TextStyle};

/// Font family of all text. Plotters writes it verbatim as the SVG
/// `font-family` (a CSS fallback list); bitmaps always use the embedded
/// DejaVu Sans (see `text.rs`).
const FONT_FAMILY: &str = "DejaVu Sans, sans-serif";

/// Okabe & Ito (2008), "Color Universal Design": distinguishable with the
/// common colour-vision deficiencies. Ordered so the first entries contrast
/// most on white; black (thresholds use it) and yellow (weak on white) last.
const PALETTE: [RGBColor; 8] = [
    RGBColor(0x00, 0x72, 0xB2), // blue
    RGBColor(0xD5, 0x5E, 0x00), // vermillion
    RGBColor(0x00, 0x9E, 0x73), // bluish green
    RGBColor(0xCC, 0x79, 0xA7), // reddish purple
    RGBColor(0xE6, 0x9F, 0x00), // orange
    RGBColor(0x56, 0xB4, 0xE9), // sky blue
    RGBColor(0x00, 0x00, 0x00), // black
    RGBColor(0xF0, 0xE4, 0x42), // yellow
];

/// Colour of horizontal (threshold) lines, as in the paper's figures.
pub(crate) const LINE_COLOR: RGBColor = RGBColor(0, 0, 0);
/// Colour of the grid.
pub(crate) const GRID_COLOR: RGBColor = RGBColor(0xDD, 0xDD, 0xDD);
/// Colour of tick labels and axis descriptions.
pub(crate) const TEXT_COLOR: RGBColor = RGBColor(0x22, 0x22, 0x22);

/// Palette entry `index`, wrapping around.
pub(crate) fn palette(index: usize) -> RGBColor {
    PALETTE[index % PALETTE.len()]
}

/// Pixel sizes of text, lines and spacing, scaled from a 1200x900 design.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Metrics {
    scale: f64,
}

impl Metrics {
    /// Sizes for a `width` x `height` figure drawn on a canvas `density`
    /// times finer. With `r` the smaller of `width / 1200` and `height / 900`,
    /// sizes grow as `r` for larger figures but shrink only as `√r` for
    /// smaller ones, so that text stays readable.
    pub(crate) fn new(width: u32, height: u32, density: u32) -> Self {
        let r = (f64::from(width) / 1200.0).min(f64::from(height) / 900.0);
        let text = if r >= 1.0 { r } else { r.sqrt() };
        Self {
            scale: f64::from(density) * text,
        }
    }

    /// `design` pixels at 1200x900, scaled and rounded, at least 1.
    pub(crate) fn px(&self, design: f64) -> u32 {
        ((design * self.scale).round() as u32).max(1)
    }

    /// Text of `design` pixel size in the embedded font.
    pub(crate) fn font(&self, design: f64) -> TextStyle<'static> {
        TextStyle::from((FONT_FAMILY, f64::from(self.px(design)))).color(&TEXT_COLOR)
    }

    /// Stroke width of data and threshold lines.
    pub(crate) fn line_width(&self) -> u32 {
        self.px(2.0)
    }

    /// Radius of point markers.
    pub(crate) fn marker_radius(&self) -> u32 {
        self.px(4.0)
    }

    /// Dash and gap lengths of dashed lines.
    pub(crate) fn dash(&self) -> (u32, u32) {
        (self.px(10.0), self.px(6.0))
    }
}
