//! Figures for motion-cueing studies: time series of several conditions,
//! threshold lines, parameter sweeps and MPC results, written as SVG and PNG.
//!
//! A [`Figure`] is a titled grid of [`Panel`]s; a panel has axis labels with
//! units, [`Series`] of (x, y) points in a colour-blind-safe palette, dashed
//! horizontal lines (perception thresholds, workspace limits) and a legend
//! outside the axes. See [`Figure`] for an example.
//!
//! # Fonts
//!
//! All text is measured and, in PNGs, rasterised with DejaVu Sans embedded
//! from the `dejavu` crate, so nothing needs to be installed and every
//! machine draws the same pixels. SVGs name `DejaVu Sans, sans-serif` and
//! leave the glyphs to the viewer. DejaVu Sans is under the Bitstream Vera
//! licence (free to use and redistribute; the notice, in the `dejavu`
//! crate's `assets/dejavu-fonts-ttf-2.37/LICENSE`, must accompany binaries
//! that embed it).
#![warn(missing_docs)]

mod clip;
mod error;
mod figure;
mod legend;
mod panel;
mod range;
mod raster;
mod render;
mod series;
mod style;
mod text;
mod ticks;

pub use error::PlotError;
pub use figure::Figure;
pub use panel::Panel;
pub use series::{LineStyle, Series};
