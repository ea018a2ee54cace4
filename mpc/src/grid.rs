//! The time grid of the QP: the horizon's `N` steps of `dt` grouped into
//! stages (move blocking), each an exact double-integrator step of its
//! own length with one input held over it.

use crate::error::Error;

/// How the `N` steps of the horizon are grouped into QP stages.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Blocking {
    /// One stage per step: `N` stages of `dt`.
    Uniform,
    /// `r` stages of 1 step, then `r` of 2, `r` of 4 and so on, the last
    /// one cut to end at `N`: fine where the plan is applied, coarse in the
    /// far preview. With `r = 2` (the default) `N = 20, 40, 80` take 7, 9
    /// and 11 stages; with `r = 4`, 10, 14 and 18.
    Growing(usize),
    /// Stage lengths in steps, each `≥ 1`, summing to `N`.
    Custom(Vec<usize>),
}

impl Default for Blocking {
    fn default() -> Self {
        Blocking::Growing(2)
    }
}

impl Blocking {
    /// Stage lengths in steps for a horizon of `horizon` steps.
    pub fn blocks(&self, horizon: usize) -> Result<Vec<usize>, Error> {
        let blocks = match self {
            Blocking::Uniform => vec![1; horizon],
            Blocking::Growing(0) => {
                return Err(Error::InvalidSetting {
                    field: "blocking",
                    value: 0.0,
                    reason: "a growing grid repeats each length at least once",
                })
            }
            Blocking::Growing(repeat) => growing(horizon, *repeat),
            Blocking::Custom(blocks) => blocks.clone(),
        };
        if let Some(&zero) = blocks.iter().find(|&&b| b == 0) {
            return Err(Error::InvalidSetting {
                field: "blocking",
                value: zero as f64,
                reason: "every block must be at least one step",
            });
        }
        let sum: usize = blocks.iter().sum();
        if sum != horizon {
            return Err(Error::InvalidSetting {
                field: "blocking",
                value: sum as f64,
                reason: "the blocks must sum to the horizon N",
            });
        }
        Ok(blocks)
    }
}

/// Parses `uniform`, `growing` (`r = 2`), `growing:R` or comma-separated
/// block lengths (`1,1,2,4`); [`std::fmt::Display`] writes the same forms.
///
/// ```
/// use mpc::Blocking;
/// assert_eq!("growing".parse::<Blocking>(), Ok(Blocking::Growing(2)));
/// assert_eq!("growing:4".parse::<Blocking>(), Ok(Blocking::Growing(4)));
/// assert_eq!("1,2, 3".parse::<Blocking>(), Ok(Blocking::Custom(vec![1, 2, 3])));
/// assert!("1,x".parse::<Blocking>().is_err());
/// assert_eq!(Blocking::Growing(4).to_string(), "growing:4");
/// ```
impl std::str::FromStr for Blocking {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let invalid = || {
            format!(
                "invalid blocking {s:?}: expected uniform, growing, growing:R or block lengths like 1,1,2,4"
            )
        };
        match s {
            "uniform" => Ok(Blocking::Uniform),
            "growing" => Ok(Blocking::default()),
            _ if s.starts_with("growing:") => s["growing:".len()..]
                .parse()
                .map(Blocking::Growing)
                .map_err(|_| invalid()),
            _ => s
                .split(',')
                .map(|b| b.trim().parse::<usize>())
                .collect::<Result<Vec<_>, _>>()
                .map(Blocking::Custom)
                .map_err(|_| invalid()),
        }
    }
}

impl std::fmt::Display for Blocking {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Blocking::Uniform => f.write_str("uniform"),
            Blocking::Growing(repeat) => write!(f, "growing:{repeat}"),
            Blocking::Custom(blocks) => {
                for (j, b) in blocks.iter().enumerate() {
                    write!(f, "{}{b}", if j > 0 { "," } else { "" })?;
                }
                Ok(())
            }
        }
    }
}

fn growing(horizon: usize, repeat: usize) -> Vec<usize> {
    let mut blocks = Vec::new();
    let (mut size, mut left) = (1, horizon);
    while left > 0 {
        for _ in 0..repeat {
            let b = size.min(left);
            if b == 0 {
                break;
            }
            blocks.push(b);
            left -= b;
        }
        size *= 2;
    }
    blocks
}

/// Node times of the QP in steps, and the map that shifts a plan by one
/// step; built once.
#[derive(Clone, Debug)]
pub(crate) struct TimeGrid {
    dt: f64,
    /// `start[k]`: step of node `k`, `k ∈ 0..=M`; `start[M] = N`.
    start: Vec<usize>,
    /// `shift_source[k]`: the stage that holds step `start[k] + 1`
    /// (the last stage beyond the end).
    shift_source: Vec<usize>,
}

impl TimeGrid {
    /// The grid of `blocks` (validated lengths in steps) of step `dt`.
    pub fn new(blocks: &[usize], dt: f64) -> Self {
        let mut start = Vec::with_capacity(blocks.len() + 1);
        start.push(0);
        for b in blocks {
            start.push(start.last().unwrap() + b);
        }
        let m = blocks.len();
        let shift_source = (0..m)
            .map(|k| {
                let step = start[k] + 1;
                (k..m).find(|&j| start[j + 1] > step).unwrap_or(m - 1)
            })
            .collect();
        TimeGrid {
            dt,
            start,
            shift_source,
        }
    }

    /// Number of stages `M`.
    pub fn stages(&self) -> usize {
        self.start.len() - 1
    }

    /// Step index of node `k ∈ 0..=M`.
    pub fn step_of(&self, k: usize) -> usize {
        self.start[k]
    }

    /// Length of stage `k` in steps.
    pub fn steps(&self, k: usize) -> usize {
        self.start[k + 1] - self.start[k]
    }

    /// Length of stage `k` in s, the weight of its cost.
    pub fn duration(&self, k: usize) -> f64 {
        self.steps(k) as f64 * self.dt
    }

    /// Time between node `k − 1` and node `k` in s (for `k = 0`, the step
    /// `dt` back to the last applied command): the spacing of the rate of
    /// the outputs, which the QP has at the nodes.
    pub fn node_spacing(&self, k: usize) -> f64 {
        if k == 0 {
            self.dt
        } else {
            self.duration(k - 1)
        }
    }

    /// Time between the middles of stages `k − 1` and `k` in s (for
    /// `k = 0`, between the last applied step of `dt` and stage 0): the
    /// spacing of the jerk `(u_k − u_{k−1}) / spacing`.
    pub fn input_spacing(&self, k: usize) -> f64 {
        let before = if k == 0 {
            self.dt
        } else {
            self.duration(k - 1)
        };
        0.5 * (before + self.duration(k))
    }

    /// The stage whose input is applied at node `k` after a shift by one
    /// step; `≥ k`, so the shift can run in place in increasing `k`.
    pub fn shift_source(&self, k: usize) -> usize {
        self.shift_source[k]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn growing_blocks_cover_the_horizon() {
        assert_eq!(
            Blocking::Growing(4).blocks(40).unwrap(),
            [1, 1, 1, 1, 2, 2, 2, 2, 4, 4, 4, 4, 8, 4]
        );
        assert_eq!(
            Blocking::default().blocks(40).unwrap(),
            [1, 1, 2, 2, 4, 4, 8, 8, 10]
        );
        assert_eq!(Blocking::Growing(4).blocks(80).unwrap().len(), 18);
        assert_eq!(Blocking::Growing(2).blocks(3).unwrap(), [1, 1, 1]);
        for r in 1..6 {
            for n in 1..200 {
                let blocks = Blocking::Growing(r).blocks(n).unwrap();
                assert_eq!(blocks.iter().sum::<usize>(), n);
                assert!(blocks.windows(2).all(|w| w[1] <= 2 * w[0]));
            }
        }
        assert_eq!(Blocking::Growing(1).blocks(7).unwrap(), [1, 2, 4]);
        assert_eq!(Blocking::Uniform.blocks(5).unwrap(), [1; 5]);
    }

    #[test]
    fn bad_blocks_are_rejected() {
        assert!(Blocking::Custom(vec![1, 0, 3]).blocks(4).is_err());
        assert!(Blocking::Custom(vec![1, 2]).blocks(4).is_err());
        assert!(Blocking::Custom(vec![1, 3]).blocks(4).is_ok());
        assert!(Blocking::Growing(0).blocks(4).is_err());
        for b in [
            Blocking::Uniform,
            Blocking::Growing(3),
            Blocking::Custom(vec![1, 2, 5]),
        ] {
            assert_eq!(b.to_string().parse::<Blocking>(), Ok(b));
        }
    }

    /// The shift source of node `k` is the stage containing step
    /// `start[k] + 1`, checked against a direct search over steps.
    #[test]
    fn shift_source_holds_the_next_step() {
        let blocks = [1, 2, 3, 1, 4];
        let grid = TimeGrid::new(&blocks, 0.05);
        let mut owner = Vec::new();
        for (j, &b) in blocks.iter().enumerate() {
            owner.extend(std::iter::repeat_n(j, b));
        }
        for k in 0..grid.stages() {
            let step = grid.step_of(k) + 1;
            let expected = owner.get(step).copied().unwrap_or(blocks.len() - 1);
            assert_eq!(grid.shift_source(k), expected, "node {k}");
            assert!(grid.shift_source(k) >= k);
        }
        assert_eq!(grid.step_of(grid.stages()), 11);
        assert!((grid.duration(4) - 0.2).abs() < 1e-15);
    }
}
