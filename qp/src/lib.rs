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
//! The stage kernels are small dense loops (`dense.rs`), measured against
//! faer 0.21 (the design's dense linear algebra, with `std` for its
//! run-time SIMD dispatch) at the presets' stage sizes with `cargo bench
//! -p cuegen-qp --features faer-kernels --bench kernels` (shared 2-core
//! AMD EPYC VM, load 1.7). Medians, loops against faer:
//!
//! | kernel | `nu = 6, nx = 18` (hexapod) | `nu = 9, nx = 27` (Sapphire Space) |
//! |---|---|---|
//! | gain `M = L⁻¹ H_ux` | 0.20 / 0.24 µs | 0.64 / 0.45 µs |
//! | `P = H_xx − MᵀM` | 0.66 / 0.86 µs | 2.23 / 1.19 µs |
//! | Cholesky of `H_uu` | 0.11 / 0.99 µs | 0.25 / 1.62 µs |
//!
//! So the loops are faster at six inputs and for every Cholesky, and
//! faer's triangular solve and `matmul` are faster at nine inputs, by
//! about 1.2 µs a stage. That is about 5 % of a Sapphire Space step at
//! 100 Hz (13 stages, 6.6 iterations). The one comparison inside the
//! solver so far used faer without `std`, its scalar fallback, and
//! favoured the loops (0.93× the time); it has to be redone with `std`
//! before faer replaces the loops at nine inputs.
//!
//! Since these figures the recursion computes `FᵀPF` and `P` on the
//! upper triangle only and mirrors `P` (`dense::subtract_gram_upper`;
//! the bench's faer row is faer's triangular `matmul` on the same
//! triangle): −7 % instructions per step on Sapphire Space at 100 Hz,
//! −16 % with the perceived objective (`nx = 42`). Building the whole
//! solver for this CPU's AVX2 and FMA (`-C target-cpu=native`) did not
//! make a step faster (its user time 1.10× the baseline's, median of five
//! alternating pairs): the kernels are short and bound by latency and
//! memory, not by the width of the vector unit.
//!
//! Later, `P − MᵀM` moved to 4 × 4 register blocks summed over `M`'s rows
//! (`dense::subtract_gram_upper`, checked against plain products in its
//! unit test): its share of a Sapphire Space step's instructions fell from
//! 7.6 % to 5.4 % (callgrind, 300 steps at 20 Hz); the table above is of
//! the earlier loops.
#![warn(missing_docs)]

mod clarabel_qp;
mod clarabel_stage;
#[cfg(not(feature = "faer-kernels"))]
mod dense;
/// The solver's dense kernels, open to the comparison bench.
#[cfg(feature = "faer-kernels")]
#[doc(hidden)]
pub mod dense;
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
