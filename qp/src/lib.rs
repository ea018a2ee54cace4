//! Stage-structured convex QPs of optimal control and two solvers for
//! them: a Riccati interior-point method that factorises stage by stage,
//! and Clarabel through an adapter, the reference it is checked against.
//!
//! A [`StageQp`] is described once ([`Builder`]: rows, quadratic rows,
//! slacks and dynamics patterns per stage) and its values are written in
//! place before every solve; both solvers take the same description, so
//! they cannot drift apart.
//!
//! # Example
//!
//! A double integrator `x = (q, q̇)` driven to `q = 1` in 20 steps of
//! 0.1 s, with `|u| ≤ 2`:
//!
//! ```
//! use qp::{Builder, Outcome, RiccatiSolver, Settings};
//!
//! let (m, h) = (20, 0.1);
//! let mut b = Builder::new(m, 2, 1);
//! let mut entries = Vec::new();
//! let mut rows = Vec::new();
//! for k in 0..m {
//!     // z = (u, q, q̇): q' = q + h q̇ + h²/2 u, q̇' = q̇ + h u.
//!     let e = [(0, 1), (0, 2), (0, 0), (1, 2), (1, 0)].map(|(r, c)| b.dynamics_entry(k, r, c));
//!     entries.push(e);
//!     rows.push(b.row(k, &[0], None));
//! }
//! let mut qp = b.build();
//! for k in 0..m {
//!     let (f, _) = qp.dynamics_mut(k);
//!     for (e, v) in entries[k].iter().zip([1.0, h, 0.5 * h * h, 1.0, h]) {
//!         f[*e] = v;
//!     }
//!     let (a, lo, hi) = qp.row_mut(rows[k]);
//!     a[0] = 1.0;
//!     (*lo, *hi) = (-2.0, 2.0);
//!     qp.add_square(k, &[(0, 1.0)], 0.0, 1e-3); // effort
//!     qp.add_square(k + 1, &[(1, 1.0)], -1.0, 1.0); // (q − 1)²
//! }
//! let mut solver = RiccatiSolver::new(&qp, Settings::default());
//! assert_eq!(solver.solve(&qp, None), Outcome::Solved);
//! assert!((solver.z(m)[1] - 1.0).abs() < 0.05);
//! assert!(solver.input(0)[0] <= 2.0 + 1e-6);
//! ```
//!
//! # Kernels: faer against the solver's own loops
//!
//! The stage kernels are small dense loops (`dense.rs` and the recursion
//! in `riccati.rs`), measured against faer 0.21 (the design's dense
//! linear algebra) at the presets' stage sizes with `cargo bench -p
//! cuegen-qp --features faer-kernels --bench kernels` (shared 2-core AMD
//! EPYC VM, load about 9, so read the ratios): for `nu = 9, nx = 27`
//! (Sapphire Space) the gain `M = L⁻¹ H_ux` took 0.69 µs with faer's
//! triangular solve and 0.96 µs by rows, `P = H_xx − MᵀM` 2.0 µs with
//! faer's `matmul` and 3.4 µs by column updates, the Cholesky factor of
//! `H_uu` 2.1 µs with faer and 0.27 µs by the loops. In the solver, on
//! the same machine, the urban drive at 100 Hz (1500 steps of Sapphire
//! Space) took 0.93× the time with the loops than with faer for the gain
//! and `P` (median of five alternating pairs), and 0.90× that of the
//! first, column-wise loops: the recursion is about 15 % of a step, and
//! faer's per-call dispatch costs more there than its kernels save. So
//! the loops stay and faer is used only by the comparison bench.
#![warn(missing_docs)]

mod clarabel_qp;
mod clarabel_stage;
mod dense;
mod outcome;
mod riccati;
mod stage_qp;
mod triplets;

pub use clarabel_qp::{ClarabelQp, ClarabelSettings, QpData};
pub use clarabel_stage::ClarabelStageSolver;
pub use outcome::{Outcome, QpFailure};
pub use riccati::{RiccatiSolver, Settings};
pub use stage_qp::{Builder, QuadId, QuadMut, RowId, SlackId, SlackRef, StageQp, StageView};
pub use triplets::Triplets;
