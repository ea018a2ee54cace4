//! Clipping polylines to the axes, so that data outside fixed limits is cut
//! off at the border instead of being drawn along it.

/// Largest coordinate magnitude clipping works with (see [`Rect::clip_run`]).
const FAR: f64 = 1e301;

/// An axis-aligned rectangle `[x0, x1] x [y0, y1]` in data coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Rect {
    pub(crate) x: (f64, f64),
    pub(crate) y: (f64, f64),
}

impl Rect {
    pub(crate) fn contains(&self, (x, y): (f64, f64)) -> bool {
        self.x.0 <= x && x <= self.x.1 && self.y.0 <= y && y <= self.y.1
    }

    /// The part of the segment `a`–`b` inside the rectangle (Liang–Barsky),
    /// or `None`. An end inside the rectangle is returned unchanged.
    fn clip_segment(&self, a: (f64, f64), b: (f64, f64)) -> Option<((f64, f64), (f64, f64))> {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
        // Each edge as p·t <= q.
        for (p, q) in [
            (-dx, a.0 - self.x.0),
            (dx, self.x.1 - a.0),
            (-dy, a.1 - self.y.0),
            (dy, self.y.1 - a.1),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return None; // parallel to and outside this edge
                }
            } else {
                let t = q / p;
                if p < 0.0 {
                    t0 = t0.max(t);
                } else {
                    t1 = t1.min(t);
                }
            }
        }
        if t0 > t1 {
            return None;
        }
        let at = |t: f64| {
            if t == 0.0 {
                a
            } else if t == 1.0 {
                b
            } else {
                (a.0 + t * dx, a.1 + t * dy)
            }
        };
        Some((at(t0), at(t1)))
    }

    /// The pieces of the polyline `run` (of finite points) inside the
    /// rectangle, each a polyline of at least one point (a lone point only if
    /// `run` is one).
    ///
    /// Points beyond ±[`FAR`] are first moved to it, so that differences of
    /// coordinates stay finite; the rectangle must lie well inside (axes stay
    /// within ±1.1e300), where the moved lines look the same.
    pub(crate) fn clip_run(&self, run: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
        if let [p] = run {
            return if self.contains(*p) {
                vec![vec![*p]]
            } else {
                Vec::new()
            };
        }
        let near = |(x, y): (f64, f64)| (x.clamp(-FAR, FAR), y.clamp(-FAR, FAR));
        let mut pieces: Vec<Vec<(f64, f64)>> = Vec::new();
        for pair in run.windows(2) {
            let Some((a, b)) = self.clip_segment(near(pair[0]), near(pair[1])) else {
                continue;
            };
            match pieces.last_mut() {
                Some(piece) if piece.last() == Some(&a) => piece.push(b),
                _ => pieces.push(vec![a, b]),
            }
        }
        pieces
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const UNIT: Rect = Rect {
        x: (0.0, 1.0),
        y: (0.0, 1.0),
    };

    #[test]
    fn inside_polyline_is_unchanged() {
        let run = [(0.1, 0.1), (0.5, 0.9), (0.9, 0.2)];
        assert_eq!(UNIT.clip_run(&run), vec![run.to_vec()]);
    }

    #[test]
    fn excursion_above_is_cut_at_the_border() {
        // Up through y = 1 at x = 0.25, back down at x = 0.75 (by hand).
        let run = [(0.0, 0.5), (0.5, 1.5), (1.0, 0.5)];
        assert_eq!(
            UNIT.clip_run(&run),
            vec![vec![(0.0, 0.5), (0.25, 1.0)], vec![(0.75, 1.0), (1.0, 0.5)]]
        );
    }

    #[test]
    fn segment_crossing_a_corner_region_and_outside_points() {
        // Entirely outside, and parallel outside an edge.
        assert!(UNIT.clip_run(&[(2.0, 2.0), (3.0, 0.5)]).is_empty());
        assert!(UNIT.clip_run(&[(-1.0, 2.0), (2.0, 2.0)]).is_empty());
        // Through the square from left to right outside: enters x=0 at y=0.5.
        assert_eq!(
            UNIT.clip_run(&[(-1.0, 0.0), (3.0, 2.0)]),
            vec![vec![(0.0, 0.5), (1.0, 1.0)]]
        );
        assert_eq!(UNIT.clip_run(&[(0.5, 0.5)]), vec![vec![(0.5, 0.5)]]);
        assert!(UNIT.clip_run(&[(1.5, 0.5)]).is_empty());
    }

    #[test]
    fn huge_coordinates_stay_finite() {
        // From y = -MAX to y = MAX across x in [0, 1]: the difference would
        // overflow; clamped, the line still crosses the square at x = 0.5.
        let pieces = UNIT.clip_run(&[(0.0, -f64::MAX), (1.0, f64::MAX)]);
        assert_eq!(pieces.len(), 1);
        for &(x, y) in &pieces[0] {
            assert!((x - 0.5).abs() < 1e-12 && (0.0..=1.0).contains(&y));
        }
    }
}
