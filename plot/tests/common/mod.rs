//! Helpers shared by the integration tests: PNG decoding and pixel counts.

#![allow(dead_code)] // each test file uses a subset

use std::io::Cursor;

/// Width, height and 8-bit RGB pixels of a PNG.
pub fn decode(bytes: &[u8]) -> (u32, u32, Vec<[u8; 3]>) {
    let decoder = png::Decoder::new(Cursor::new(bytes));
    let mut reader = decoder.read_info().expect("PNG header");
    let mut buf = vec![0; reader.output_buffer_size().expect("buffer size")];
    let info = reader.next_frame(&mut buf).expect("PNG data");
    assert_eq!(info.color_type, png::ColorType::Rgb);
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    let pixels = buf[..info.buffer_size()]
        .chunks_exact(3)
        .map(|p| [p[0], p[1], p[2]])
        .collect();
    (info.width, info.height, pixels)
}

/// Pixels within `tolerance` of `color` in every channel.
pub fn count_near(pixels: &[[u8; 3]], color: [u8; 3], tolerance: u8) -> usize {
    pixels
        .iter()
        .filter(|p| (0..3).all(|c| p[c].abs_diff(color[c]) <= tolerance))
        .count()
}

/// The first colours of the palette (Okabe & Ito): blue, vermillion, bluish green.
pub const BLUE: [u8; 3] = [0x00, 0x72, 0xB2];
pub const VERMILLION: [u8; 3] = [0xD5, 0x5E, 0x00];
pub const GREEN: [u8; 3] = [0x00, 0x9E, 0x73];

/// `n + 1` sample times over `[0, t_end]`.
pub fn time(n: usize, t_end: f64) -> Vec<f64> {
    (0..=n).map(|k| t_end * k as f64 / n as f64).collect()
}
