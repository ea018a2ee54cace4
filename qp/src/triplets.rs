//! Building a Clarabel CSC matrix from triplets while keeping explicit
//! zeros and remembering where every triplet landed, so values can later be
//! written in place (`DefaultSolver::update_A` with the full value vector).

use clarabel::algebra::CscMatrix;

/// Triplets of an `m × n` matrix; repeated coordinates are summed.
#[derive(Debug, Default)]
pub struct Triplets {
    rows: Vec<usize>,
    cols: Vec<usize>,
    vals: Vec<f64>,
}

impl Triplets {
    /// Adds `value` at `(row, col)`; returns the triplet's id.
    pub fn push(&mut self, row: usize, col: usize, value: f64) -> usize {
        self.rows.push(row);
        self.cols.push(col);
        self.vals.push(value);
        self.vals.len() - 1
    }

    /// The matrix (entries sorted by column, then row; zeros kept) and the
    /// position in its value vector of every triplet id.
    pub fn build(&self, m: usize, n: usize) -> (CscMatrix<f64>, Vec<usize>) {
        let mut order: Vec<usize> = (0..self.vals.len()).collect();
        order.sort_unstable_by_key(|&t| (self.cols[t], self.rows[t]));
        let mut colptr = vec![0; n + 1];
        let mut rowval = Vec::with_capacity(order.len());
        let mut nzval: Vec<f64> = Vec::with_capacity(order.len());
        let mut position = vec![0; order.len()];
        let mut last = None;
        for &t in &order {
            let rc = (self.rows[t], self.cols[t]);
            debug_assert!(rc.0 < m && rc.1 < n, "triplet {rc:?} outside {m} x {n}");
            if last == Some(rc) {
                *nzval.last_mut().expect("a previous entry exists") += self.vals[t];
            } else {
                rowval.push(rc.0);
                nzval.push(self.vals[t]);
                colptr[rc.1 + 1] += 1;
                last = Some(rc);
            }
            position[t] = nzval.len() - 1;
        }
        for c in 0..n {
            colptr[c + 1] += colptr[c];
        }
        (CscMatrix::new(m, n, colptr, rowval, nzval), position)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Explicit zeros survive, repeats are summed and positions point at
    /// the stored values.
    #[test]
    fn keeps_zeros_and_positions() {
        let mut t = Triplets::default();
        let a = t.push(1, 0, 0.0);
        let b = t.push(0, 1, 2.0);
        let c = t.push(0, 0, 3.0);
        let d = t.push(0, 1, 1.5);
        let (m, pos) = t.build(2, 2);
        assert_eq!(m.colptr, vec![0, 2, 3]);
        assert_eq!(m.rowval, vec![0, 1, 0]);
        assert_eq!(m.nzval, vec![3.0, 0.0, 3.5]);
        assert_eq!((pos[a], pos[b], pos[c], pos[d]), (1, 2, 0, 2));
        m.check_format().unwrap();
    }
}
