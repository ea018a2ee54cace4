//! The terminal stoppability condition of the QP, per DoF and side
//! `qd_M² ≤ 2a·h` with `h = q_hi + s_q ξ_M − q_M` the distance to the
//! (relaxed) bound (and the mirror toward `q_lo`), stated exactly as one
//! 3-dimensional second-order cone: `qd² ≤ 2a·h` is
//! `‖(2 qd, h − 2a)‖ ≤ h + 2a`, because `(h + 2a)² − (h − 2a)² = 8a·h`.

use clarabel::solver::SupportedConeT;

use crate::safety::QpBounds;
use qp::Triplets;

/// The terminal variables of one DoF: columns of `q_M`, `qd_M`, `ξ_M`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct TerminalDof {
    pub q: usize,
    pub qd: usize,
    pub xi: usize,
    /// Position half-range, the scale of `ξ`.
    pub sq: f64,
    pub bounds: QpBounds,
}

/// Appends the rows of every DoF's two conditions to `a`/`b` (in
/// Clarabel's form `A z + s = b`, three rows per side) and returns their
/// cones, in the same order.
pub(crate) fn push_terminal_cones(
    a: &mut Triplets,
    b: &mut Vec<f64>,
    dofs: &[TerminalDof],
) -> Vec<SupportedConeT<f64>> {
    let mut cones = Vec::with_capacity(2 * dofs.len());
    for d in dofs {
        let sides = [
            (1.0, d.bounds.q.1, d.bounds.brake_up),
            (-1.0, -d.bounds.q.0, d.bounds.brake_down),
        ];
        // `s = (h + 2a, 2 qd, h − 2a)` with `h = edge − sign·q + s_q ξ`.
        for (sign, edge, accel) in sides {
            a.push(b.len(), d.q, sign);
            a.push(b.len(), d.xi, -d.sq);
            b.push(edge + 2.0 * accel);
            a.push(b.len(), d.qd, -2.0);
            b.push(0.0);
            a.push(b.len(), d.q, sign);
            a.push(b.len(), d.xi, -d.sq);
            b.push(edge - 2.0 * accel);
            cones.push(SupportedConeT::SecondOrderConeT(3));
        }
    }
    cones
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// The rows `push_terminal_cones` builds put `(q, qd, ξ)` in both
        /// cones exactly when both braking conditions `qd² ≤ 2a·h` hold,
        /// evaluated independently (a 1e-9 relative band at the boundary
        /// is left out, where rounding decides).
        #[test]
        fn cones_state_the_braking_conditions(
            (q_lo, q_hi) in (-1.5..-0.01f64, 0.01..1.5f64),
            (brake_up, brake_down) in (0.2..20.0f64, 0.2..20.0f64),
            sq in 0.01..2.0f64,
            (q, qd, xi) in (-3.0..3.0f64, -8.0..8.0f64, 0.0..1.0f64),
        ) {
            let bounds = QpBounds {
                q: (q_lo, q_hi),
                qd: (-1.0, 1.0),
                qdd: (-5.0, 5.0),
                brake_up,
                brake_down,
            };
            let dof = TerminalDof { q: 0, qd: 1, xi: 2, sq, bounds };
            let (mut a, mut rhs) = (Triplets::default(), Vec::new());
            let cones = push_terminal_cones(&mut a, &mut rhs, &[dof]);
            prop_assert_eq!(cones.len(), 2);
            let (a, _) = a.build(rhs.len(), 3);
            let mut s = rhs.clone();
            for (c, zc) in [q, qd, xi].into_iter().enumerate() {
                for e in a.colptr[c]..a.colptr[c + 1] {
                    s[a.rowval[e]] -= a.nzval[e] * zc;
                }
            }
            let in_cone = |s: &[f64]| s[0] >= (s[1] * s[1] + s[2] * s[2]).sqrt();
            let up = 2.0 * brake_up * (q_hi + sq * xi - q) - qd * qd;
            let down = 2.0 * brake_down * (q - q_lo + sq * xi) - qd * qd;
            let band = 1e-9 * (1.0 + qd * qd + q.abs() * 40.0);
            prop_assume!(up.abs() > band && down.abs() > band);
            prop_assert_eq!(in_cone(&s[0..3]), up > 0.0);
            prop_assert_eq!(in_cone(&s[3..6]), down > 0.0);
        }
    }
}
