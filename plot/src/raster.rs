//! Anti-aliasing by supersampling: plotters' bitmap backend draws lines
//! without anti-aliasing, so figures are drawn at a multiple of their size and
//! averaged down.

/// How many times larger (per side) PNGs are drawn before averaging down.
pub(crate) const SUPERSAMPLE: u32 = 2;

/// Average each `factor` x `factor` block of an 8-bit RGB image of
/// `width` x `height` pixels (both multiples of `factor`) into one pixel.
pub(crate) fn downsample(rgb: &[u8], width: u32, height: u32, factor: u32) -> Vec<u8> {
    debug_assert!(width % factor == 0 && height % factor == 0);
    debug_assert_eq!(rgb.len(), 3 * width as usize * height as usize);
    let (f, w) = (factor as usize, width as usize);
    let (out_w, out_h) = (w / f, height as usize / f);
    let area = (f * f) as u32;
    let mut out = Vec::with_capacity(3 * out_w * out_h);
    for y in 0..out_h {
        for x in 0..out_w {
            for channel in 0..3 {
                let mut sum = 0u32;
                for dy in 0..f {
                    let row = (y * f + dy) * w;
                    for dx in 0..f {
                        sum += u32::from(rgb[3 * (row + x * f + dx) + channel]);
                    }
                }
                // Round half up; at most 255 * area / area = 255.
                out.push(((sum + area / 2) / area) as u8);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_are_averaged_per_channel() {
        // 2x2 image of four colours, averaged into one pixel by hand:
        // red (10+30+50+70)/4 = 40, green (0+0+255+255)/4 = 127.5 -> 128,
        // blue (1+2+3+4)/4 = 2.5 -> 3.
        let rgb = [10, 0, 1, 30, 0, 2, 50, 255, 3, 70, 255, 4];
        assert_eq!(downsample(&rgb, 2, 2, 2), vec![40, 128, 3]);
    }

    #[test]
    fn uniform_image_stays_uniform_and_shrinks() {
        let rgb = vec![200u8; 3 * 6 * 4];
        let out = downsample(&rgb, 6, 4, 2);
        assert_eq!(out.len(), 3 * 3 * 2);
        assert!(out.iter().all(|&v| v == 200));
    }
}
