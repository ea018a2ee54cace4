//! The workspace's one seeded generator for test and benchmark inputs
//! (SplitMix64, Steele et al. 2014, as the CasADi peer harness uses), so
//! that fixtures and timings are repeatable and do not depend on a
//! random-number crate's stream. It lives here, in the test support
//! without dependencies, so that every crate's tests and benchmarks (the
//! code generator's too) share it without it being any crate's API.

/// SplitMix64: a seeded stream of 64-bit numbers.
///
/// # Example
/// ```
/// let mut a = testkit::SplitMix64::new(7);
/// let mut b = testkit::SplitMix64::new(7);
/// assert_eq!(a.unit(), b.unit());
/// assert!((0.0..1.0).contains(&a.unit()));
/// assert!(a.below(3) < 3);
/// ```
#[derive(Clone, Debug)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A stream from `seed`.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)` (53 random bits).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// Uniform in `[0, n)` (`n > 0`; the modulo bias is irrelevant for
    /// test inputs).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
}
