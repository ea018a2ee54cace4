//! A small seeded generator for benchmark inputs (splitmix64, as the CasADi
//! peer harness uses), so runs are repeatable and comparable.

/// splitmix64: a seeded stream of uniform numbers in `[0, 1)`.
///
/// # Example
/// ```
/// let mut a = cuegen::rng::SplitMix64::new(7);
/// let mut b = cuegen::rng::SplitMix64::new(7);
/// assert_eq!(a.unit(), b.unit());
/// assert!((0.0..1.0).contains(&a.unit()));
/// ```
#[derive(Clone, Debug)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A stream from `seed`.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next number, uniform in `[0, 1)` (53 random bits).
    pub fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}
