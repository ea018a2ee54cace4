//! Tick labels: the same number of digits on the whole axis, scientific
//! notation for very large or small values, and a true minus sign (U+2212),
//! as in typeset figures.

use plotters::coord::ranged1d::{BoldPoints, Ranged};
use plotters::coord::types::RangedCoordf64;

/// Most decimals (of the value or of the mantissa) a label gets.
const MAX_DECIMALS: usize = 9;
/// Fixed notation up to this many decimals and below this magnitude.
const MAX_FIXED_DECIMALS: usize = 4;
const MAX_FIXED_MAGNITUDE: f64 = 1e5;

/// How the ticks of one axis are written.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Notation {
    /// `12.50`: this many decimals.
    Fixed(usize),
    /// `1.25e5`: this many decimals in the mantissa.
    Scientific(usize),
}

impl Notation {
    fn format(self, v: f64) -> String {
        match self {
            Self::Fixed(d) => format!("{v:.d$}"),
            Self::Scientific(d) => format!("{v:.d$e}"),
        }
    }
}

/// Formats the ticks plotters puts on `[lo, hi]` when asked for at most
/// `count` labels.
#[derive(Debug, Clone)]
pub(crate) struct TickFormat {
    notation: Notation,
    ticks: Vec<f64>,
}

impl TickFormat {
    /// The shortest notation that writes every tick plotters will label on
    /// `[lo, hi]` to within 1e-9 of the range.
    pub(crate) fn new(lo: f64, hi: f64, count: usize) -> Self {
        let ticks = RangedCoordf64::from(lo..hi).key_points(BoldPoints(count));
        let tolerance = 1e-9 * (hi - lo);
        let exact = |notation: Notation| {
            ticks.iter().all(|&v| {
                let written: f64 = notation.format(v).parse().unwrap_or(f64::NAN);
                (written - v).abs() <= tolerance
            })
        };
        let fewest = |make: fn(usize) -> Notation| {
            (0..=MAX_DECIMALS)
                .map(make)
                .find(|&n| exact(n))
                .unwrap_or(make(MAX_DECIMALS))
        };
        let magnitude = ticks.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let notation = match fewest(Notation::Fixed) {
            Notation::Fixed(d) if d <= MAX_FIXED_DECIMALS && magnitude < MAX_FIXED_MAGNITUDE => {
                Notation::Fixed(d)
            }
            _ => fewest(Notation::Scientific),
        };
        Self { notation, ticks }
    }

    /// The labels of all ticks.
    pub(crate) fn labels(&self) -> impl Iterator<Item = String> + '_ {
        self.ticks.iter().map(|&v| self.label(v))
    }

    /// The label of tick value `v`.
    pub(crate) fn label(&self, v: f64) -> String {
        // A tick that rounds to zero is written without sign (or exponent).
        if self.notation.format(v).parse() == Ok(0.0) {
            return match self.notation {
                Notation::Fixed(_) => self.notation.format(0.0),
                Notation::Scientific(_) => "0".to_owned(),
            };
        }
        self.notation.format(v).replace('-', "\u{2212}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn whole_ticks_have_no_decimals() {
        let f = TickFormat::new(0.0, 40.0, 10);
        assert_eq!(f.notation, Notation::Fixed(0));
        assert_eq!(f.label(5.0), "5");
        assert_eq!(f.label(-10.0), "\u{2212}10");
    }

    #[test]
    fn fractional_ticks_share_decimals() {
        // Ticks on [-0.055, 0.055] are multiples of 0.02 or 0.025 (plotters'
        // choice); both need at least 2 decimals, and zero then gets them too.
        let f = TickFormat::new(-0.055, 0.055, 6);
        let Notation::Fixed(d) = f.notation else {
            panic!("{:?}", f.notation)
        };
        assert!(d >= 2);
        assert_eq!(f.label(0.0), format!("{:.*}", d, 0.0));
        assert_eq!(f.label(-1e-17), f.label(0.0));
    }

    #[test]
    fn huge_and_tiny_ranges_use_scientific_notation() {
        let f = TickFormat::new(0.0, 3e6, 4);
        // Ticks 0, 1e6, 2e6, 3e6.
        assert_eq!(f.notation, Notation::Scientific(0));
        assert_eq!(f.labels().collect::<Vec<_>>(), ["0", "1e6", "2e6", "3e6"]);
        let f = TickFormat::new(-2e-6, 0.0, 3);
        assert_eq!(f.label(-1e-6), "\u{2212}1e\u{2212}6");
    }
}
