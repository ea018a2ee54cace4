//! Random expression trees (depth-limited, every operation, guarded to
//! stay finite): the tree evaluated directly in f64, the graph's reference
//! evaluator and the tape agree to the trees' rounding-error bound; the
//! tape's Jacobian matches central differences to their error bound, and
//! forward, reverse and dual-number derivatives agree to theirs.

use crate::common;

use codegen::{Expr, Function, Graph, JacobianMode, Tape};
use common::ast::{Ast, Op, LEAF_CONSTANTS};
use common::bounded::bounded_partial;
use common::fd::{check_jacobian, Checked};
use common::scalar::dual_partial;
use proptest::prelude::*;

fn tree(nvars: usize) -> impl Strategy<Value = Ast> {
    let leaf = (0..nvars + LEAF_CONSTANTS.len()).prop_map(move |k| Ast::leaf(k, nvars));
    leaf.prop_recursive(5, 48, 2, |inner| {
        (0..Op::ALL.len(), inner.clone(), inner)
            .prop_map(|(op, a, b)| Ast::apply(Op::ALL[op], a, b))
    })
}

/// 1–3 variables, 1–3 output trees and a point in `[-2, 2]ⁿ`.
fn system() -> impl Strategy<Value = (Vec<Ast>, Vec<f64>)> {
    (1..=3usize).prop_flat_map(|n| {
        (
            prop::collection::vec(tree(n), 1..=3),
            prop::collection::vec(-2.0..2.0f64, n),
        )
    })
}

/// The graph of `trees` over variables `x`, with the values and Jacobian as
/// a tape, and the Jacobian's (row, col) entries.
fn compile<'g>(
    g: &'g Graph,
    x: &[Expr<'g>],
    trees: &[Ast],
    mode: JacobianMode,
) -> (Vec<Expr<'g>>, Tape, Vec<(usize, usize)>) {
    let y: Vec<Expr<'g>> = trees.iter().map(|t| t.eval(x)).collect();
    let jac = g.jacobian(&y, x, mode);
    let tape = Function::new(g, "f")
        .input("x", x)
        .output("y", &y)
        .output("jac", jac.values())
        .to_tape()
        .unwrap();
    let p = jac.pattern();
    (
        y,
        tape,
        p.row_idx().iter().copied().zip(p.col_idx()).collect(),
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn graph_and_tape_match_direct_evaluation((trees, x) in system()) {
        let g = Graph::new();
        let vars = g.vars("x", x.len());
        let (y, mut tape, entries) = compile(&g, &vars, &trees, JacobianMode::Auto);
        let mut out = vec![0.0; trees.len() + entries.len()];
        tape.eval(&x, &mut out).unwrap();
        for (i, tree) in trees.iter().enumerate() {
            let (direct, bound) = tree.bound(&x);
            // A pure relative tolerance is meaningless where terms cancel
            // (x·2 − 2·x is 0 however large x is). Both evaluations are
            // within ε·E of the exact value to first order, E the running
            // error bound that sums every intermediate magnitude (see
            // `Ast::bound`); the factor 4 covers second-order terms. Without
            // cancellation E is a few |y| per operation, i.e. a relative
            // tolerance of a few 1e-15 for these trees.
            let tol = 4.0 * f64::EPSILON * bound;
            let graph = y[i].eval(&x);
            prop_assert!((graph - direct).abs() <= tol, "graph {graph:e}, direct {direct:e}, tol {tol:e}, y{i} = {tree:?}");
            prop_assert!((out[i] - direct).abs() <= tol, "tape {:e}, direct {direct:e}, tol {tol:e}, y{i} = {tree:?}", out[i]);
        }
    }

    #[test]
    fn tape_jacobian_matches_central_differences((trees, x) in system()) {
        let g = Graph::new();
        let vars = g.vars("x", x.len());
        let (m, n) = (trees.len(), x.len());
        let (_, mut tape, entries) = compile(&g, &vars, &trees, JacobianMode::Auto);
        let mut out = vec![0.0; m + entries.len()];
        tape.eval(&x, &mut out).unwrap();
        let mut dense = vec![0.0; m * n];
        for (v, &(r, c)) in out[m..].iter().zip(&entries) {
            dense[r * n + c] = *v;
        }
        let mut scratch = out.clone();
        let values = |p: &[f64]| {
            tape.eval(p, &mut scratch).unwrap();
            scratch[..m].to_vec()
        };
        match check_jacobian(&trees, &x, &dense, values) {
            Ok(Checked::Yes) => {}
            Ok(Checked::Kink) => prop_assume!(false, "abs changes sign near the point"),
            Err(e) => prop_assert!(false, "{e}; trees {trees:?}"),
        }
    }

    #[test]
    fn forward_reverse_and_dual_numbers_agree((trees, x) in system()) {
        let g = Graph::new();
        let vars = g.vars("x", x.len());
        let (_, mut fwd, fwd_entries) = compile(&g, &vars, &trees, JacobianMode::Forward);
        let (_, mut rev, rev_entries) = compile(&g, &vars, &trees, JacobianMode::Reverse);
        prop_assert_eq!(&fwd_entries, &rev_entries);
        let (mut a, mut b) = (vec![0.0; fwd.n_outputs()], vec![0.0; rev.n_outputs()]);
        fwd.eval(&x, &mut a).unwrap();
        rev.eval(&x, &mut b).unwrap();
        let m = trees.len();
        let eval = |v: &[_]| trees.iter().map(|t| t.eval(v)).collect();
        let bounded = |v: &[_]| trees.iter().map(|t| t.eval(v)).collect();
        for (k, (&(i, j), (p, q))) in fwd_entries.iter().zip(a[m..].iter().zip(&b[m..])).enumerate() {
            let dual = dual_partial(eval, &x, j)[i].1;
            // Forward, reverse and dual numbers are chain-rule evaluations
            // of the same derivative, each within ε·ed of the exact value to
            // first order (`Bounded`); the factor 4 covers the difference of
            // two and second-order terms.
            let tol = 4.0 * f64::EPSILON * bounded_partial(bounded, &x, j)[i].ed;
            prop_assert!((p - q).abs() <= tol, "entry {k}: forward {p:e}, reverse {q:e}, tol {tol:e}");
            prop_assert!((p - dual).abs() <= tol, "entry {k}: forward {p:e}, dual {dual:e}, tol {tol:e}");
        }
    }
}
