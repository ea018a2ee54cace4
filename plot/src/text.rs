//! Text measured and rasterised with the embedded DejaVu Sans.
//!
//! Plotters' own font back ends either need system fonts (`ttf`) or place
//! glyphs without their side bearings (its `ab_glyph` feature in 0.3.7: "10"
//! prints as "1 0"). [`Typeset`] wraps a backend and takes over text: it
//! measures every string with the embedded font (so layout is the same for
//! SVG and PNG) and, for bitmaps, rasterises it with ab_glyph; vector
//! backends keep their own `<text>` output. Sizes follow plotters' SVG convention: a text style of
//! size `s` has an em of `s / 1.24` pixels.

use std::sync::OnceLock;

use ab_glyph::{point, Font, FontRef, GlyphId, PxScale, ScaleFont};
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};

use crate::PlotError;

/// Plotters' ratio of a text style's size to its em (see plotters-svg).
const SIZE_PER_EM: f64 = 1.24;

/// The embedded font, parsed once.
pub(crate) fn font() -> Result<&'static FontRef<'static>, PlotError> {
    static FONT: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    FONT.get_or_init(|| FontRef::try_from_slice(dejavu::sans::regular()).ok())
        .as_ref()
        .ok_or(PlotError::Font)
}

/// Horizontal metrics of one line of text at one size.
struct Line {
    scale: PxScale,
    /// Pen position of each glyph relative to the start of the line.
    glyphs: Vec<(GlyphId, f32)>,
    width: f32,
}

impl Line {
    fn new(font: &FontRef<'static>, size: f64, text: &str) -> Self {
        let em = (size / SIZE_PER_EM) as f32;
        let units = font.units_per_em().unwrap_or(2048.0);
        let scale = PxScale::from(em * font.height_unscaled() / units);
        let scaled = font.as_scaled(scale);
        let mut glyphs = Vec::with_capacity(text.len());
        let mut pen = 0.0;
        let mut prev = None;
        for c in text.chars() {
            let id = font.glyph_id(c);
            if let Some(p) = prev {
                pen += scaled.kern(p, id);
            }
            glyphs.push((id, pen));
            pen += scaled.h_advance(id);
            prev = Some(id);
        }
        Self {
            scale,
            glyphs,
            width: pen,
        }
    }

    /// Baseline below the anchor point, matching plotters-svg's `dy`
    /// (`0.76em` top, `0.5ex` centre, `-0.5ex` bottom).
    fn baseline(&self, font: &FontRef<'static>, v: VPos) -> f32 {
        let scaled = font.as_scaled(self.scale);
        let em = self.scale.y * font.units_per_em().unwrap_or(2048.0) / font.height_unscaled();
        let ex = font.outline(font.glyph_id('x')).map_or(0.5 * em, |o| {
            // x sits on the baseline: its outline height is the x-height
            // (ab_glyph's unscaled bounds are y-down, hence `abs`).
            (o.bounds.max.y - o.bounds.min.y).abs() * scaled.scale_factor().vertical
        });
        match v {
            VPos::Top => 0.76 * em,
            VPos::Center => 0.5 * ex,
            VPos::Bottom => -0.5 * ex,
        }
    }
}

/// A backend whose text is measured (and, if `rasterize`, drawn) with the
/// embedded font; every other call goes straight to `inner`.
pub(crate) struct Typeset<B> {
    inner: B,
    font: &'static FontRef<'static>,
    rasterize: bool,
}

impl<B> Typeset<B> {
    /// Wrap `inner`; `rasterize` draws text as pixels (for bitmaps).
    pub(crate) fn new(inner: B, font: &'static FontRef<'static>, rasterize: bool) -> Self {
        Self {
            inner,
            font,
            rasterize,
        }
    }
}

type Drawn<B> = Result<(), DrawingErrorKind<<B as DrawingBackend>::ErrorType>>;

impl<B: DrawingBackend> DrawingBackend for Typeset<B> {
    type ErrorType = B::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }

    fn ensure_prepared(&mut self) -> Drawn<B> {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> Drawn<B> {
        self.inner.present()
    }

    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> Drawn<B> {
        self.inner.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Drawn<B> {
        self.inner.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Drawn<B> {
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Drawn<B> {
        self.inner.draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Drawn<B> {
        self.inner.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Drawn<B> {
        self.inner.fill_polygon(vert, style)
    }

    fn blit_bitmap(&mut self, pos: BackendCoord, size: (u32, u32), src: &[u8]) -> Drawn<B> {
        self.inner.blit_bitmap(pos, size, src)
    }

    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
        let line = Line::new(self.font, style.size(), text);
        Ok((line.width.ceil() as u32, line.scale.y.ceil() as u32))
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Drawn<B> {
        if !self.rasterize {
            return self.inner.draw_text(text, style, pos);
        }
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let font = self.font;
        let line = Line::new(font, style.size(), text);
        let anchor = style.anchor();
        let x0 = match anchor.h_pos {
            HPos::Left => 0.0,
            HPos::Center => -0.5 * line.width,
            HPos::Right => -line.width,
        };
        let baseline = line.baseline(font, anchor.v_pos);
        let turn = style.transform();
        for &(id, pen) in &line.glyphs {
            let glyph = id.with_scale_and_position(line.scale, point(x0 + pen, baseline));
            let Some(outline) = font.outline_glyph(glyph) else {
                continue; // blank glyph (space)
            };
            let origin = outline.px_bounds().min;
            let mut pixels = Vec::new();
            outline.draw(|x, y, coverage| {
                if coverage > 0.0 {
                    pixels.push((
                        origin.x as i32 + x as i32,
                        origin.y as i32 + y as i32,
                        coverage,
                    ));
                }
            });
            for (x, y, coverage) in pixels {
                let (dx, dy) = turn.transform(x, y);
                let ink = BackendColor {
                    alpha: color.alpha * f64::from(coverage.min(1.0)),
                    rgb: color.rgb,
                };
                self.inner.draw_pixel((pos.0 + dx, pos.1 + dy), ink)?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::prelude::{BitMapBackend, IntoDrawingArea, TextStyle};
    use plotters::style::text_anchor::Pos;
    use plotters_backend::FontTransform;

    const SIDE: u32 = 200;
    /// Text size giving an em of 24 px (plotters' size / 1.24).
    const SIZE: f64 = 24.0 * SIZE_PER_EM;

    /// Columns and rows that hold ink after drawing `text` at (100, `y`).
    fn ink_at(y: i32, text: &str, h: HPos, v: VPos, turn: FontTransform) -> (Vec<i32>, Vec<i32>) {
        let mut buf = vec![255u8; (3 * SIDE * SIDE) as usize];
        {
            let bitmap = BitMapBackend::with_buffer(&mut buf, (SIDE, SIDE));
            let root = Typeset::new(bitmap, font().unwrap(), true).into_drawing_area();
            let style = TextStyle::from(("any", SIZE))
                .pos(Pos::new(h, v))
                .transform(turn);
            root.draw_text(text, &style, (100, y)).unwrap();
        }
        let dark = |x: u32, y: u32| buf[(3 * (y * SIDE + x)) as usize] < 128;
        let cols = (0..SIDE).filter(|&x| (0..SIDE).any(|y| dark(x, y)));
        let rows = (0..SIDE).filter(|&y| (0..SIDE).any(|x| dark(x, y)));
        (
            cols.map(|x| x as i32).collect(),
            rows.map(|y| y as i32).collect(),
        )
    }

    /// Columns and rows that hold ink after drawing `text` at (100, 100).
    fn ink(text: &str, h: HPos, v: VPos, turn: FontTransform) -> (Vec<i32>, Vec<i32>) {
        ink_at(100, text, h, v, turn)
    }

    fn mid(v: &[i32]) -> f64 {
        0.5 * f64::from(v[0] + v[v.len() - 1])
    }

    #[test]
    fn anchors_place_ink_where_asked() {
        // Left: ink starts at the anchor plus the side bearing of "1"
        // (DejaVu: 225/2048 em = 2.6 px at 24 px), well under 4 px.
        let (cols, _) = ink("10", HPos::Left, VPos::Top, FontTransform::None);
        assert!((100..104).contains(&cols[0]), "{cols:?}");
        // Right: ink ends the right side bearing of "0" (136/2048 em = 1.6 px)
        // left of the anchor; allow up to 3 px.
        let (cols, _) = ink("10", HPos::Right, VPos::Top, FontTransform::None);
        assert!((97..=100).contains(cols.last().unwrap()), "{cols:?}");
        // Centre: ink centred on the anchor within 1.5 px.
        let (cols, _) = ink("10", HPos::Center, VPos::Top, FontTransform::None);
        assert!((mid(&cols) - 100.0).abs() <= 1.5, "{cols:?}");
    }

    #[test]
    fn vertical_anchor_follows_svg_convention() {
        // Baseline 0.5 ex (DejaVu ex = 1120/2048 em = 13.1 px) below the
        // anchor, at y = 106.6; "0" reaches 1520/2048 em = 17.8 px above and
        // 29/2048 em = 0.3 px below it, so ink spans y = 88.7..106.9; allow
        // 1 px for anti-aliasing.
        let (_, rows) = ink("10", HPos::Left, VPos::Center, FontTransform::None);
        let (top, bottom) = (rows[0], *rows.last().unwrap());
        assert!(
            (88..=90).contains(&top) && (106..=107).contains(&bottom),
            "{rows:?}"
        );
    }

    #[test]
    fn digits_have_even_spacing() {
        // "1" and "0" are laid out by advance (1303/2048 em = 15.3 px), not
        // by ink box: the gap between their inks is (1303 + 135 - 1114)/2048
        // em = 3.8 px.
        let (cols, _) = ink("10", HPos::Left, VPos::Top, FontTransform::None);
        let widest_gap = cols.windows(2).map(|w| w[1] - w[0] - 1).max().unwrap();
        assert!((2..=5).contains(&widest_gap), "{cols:?}");
    }

    #[test]
    fn rotated_text_runs_upwards() {
        // A y-axis label: rotated 270°, so its length lies along y, above
        // the anchor for a left-anchored string.
        let label = "Δf_x [m/s²]";
        let (cols, rows) = ink_at(190, label, HPos::Left, VPos::Top, FontTransform::Rotate270);
        assert!(rows.len() > 3 * cols.len(), "{cols:?} {rows:?}");
        // Ink ends the side bearing of "Δ" (16/2048 em = 0.2 px) plus up to
        // 1 px of rounding above the anchor, and starts the layout width above
        // it, less the side bearing of "]" (176/2048 em = 2.1 px), within 4 px.
        let length = Line::new(font().unwrap(), SIZE, label).width;
        let (top, bottom) = (rows[0], *rows.last().unwrap());
        assert!((188..=190).contains(&bottom), "{rows:?}");
        assert!(
            (f64::from(top) - (190.0 - f64::from(length))).abs() <= 4.0,
            "{rows:?} length {length}"
        );
    }

    #[test]
    fn layout_width_is_the_sum_of_advances() {
        // "00": two advances of 1303/2048 em at 24 px = 30.5 px, no kerning.
        let font = font().unwrap();
        let line = Line::new(font, SIZE, "00");
        assert!((line.width - 2.0 * 1303.0 / 2048.0 * 24.0).abs() < 1e-3);
    }
}
