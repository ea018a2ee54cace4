//! A drive for the formats' encoder round trips.

/// At time `t`: specific force and rates about all axes (`g` on `f_z`
/// at rest), smooth and different on every axis.
pub(crate) fn cues(t: f64, g: f64) -> [f64; 6] {
    [
        2.0 * t.sin(),
        -1.5 * (0.7 * t).cos(),
        g + 0.2 * t.sin(),
        0.05 * (1.3 * t).sin(),
        0.04 * (0.9 * t).cos(),
        0.3 * (0.5 * t).sin(),
    ]
}
