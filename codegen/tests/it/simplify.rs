//! Simplification on construction: hash-consing makes equal expressions one
//! node whatever the build order; constants fold; identities and
//! cancellations hold as node identity; constant factors combine (unless
//! that would overflow or underflow).

use codegen::{Expr, Graph};

#[test]
fn commutative_operations_are_one_node() {
    let g = Graph::new();
    let (x, y) = (g.var("x"), g.var("y"));
    assert_eq!(x + y, y + x);
    assert_eq!(x * y, y * x);
    assert_eq!((x + y) * x.sin(), x.sin() * (y + x));
}

#[test]
fn equal_expressions_add_no_nodes() {
    let g = Graph::new();
    let (x, y) = (g.var("x"), g.var("y"));
    let before = g.node_count();
    let e = (x * y).sin() + (x * y).cos();
    let after = g.node_count();
    assert_eq!(after - before, 4, "x·y, sin, cos and the sum");
    assert_eq!((y * x).cos() + (y * x).sin(), e);
    assert_eq!(g.node_count(), after);
}

#[test]
fn build_order_does_not_change_the_expression() {
    // In one graph: the same node. In two graphs built in different orders:
    // the same number of nodes and the same bits (commutative operands are
    // ordered by node id, so only the rendering may differ).
    fn build1(g: &Graph) -> Expr<'_> {
        let (a, b) = (g.var("a"), g.var("b"));
        (a + b) * (a * b).exp() - a.powi(2)
    }
    fn build2(g: &Graph) -> Expr<'_> {
        let (a, b) = (g.var("a"), g.var("b"));
        let p = b * a;
        let sq = a * a;
        p.exp() * (b + a) - sq
    }
    let g = Graph::new();
    let (a, b) = (g.var("a"), g.var("b"));
    let once = (a + b) * (a * b).exp() - a.powi(2);
    let count = g.node_count();
    assert_eq!((b * a).exp() * (b + a) - a * a, once);
    assert_eq!(g.node_count(), count);

    let (g1, g2) = (Graph::new(), Graph::new());
    let (e1, e2) = (build1(&g1), build2(&g2));
    assert_eq!(g1.node_count(), g2.node_count());
    for v in [[0.3, -1.1], [2.0, 0.5], [-0.7, 1.9]] {
        assert_eq!(e1.eval(&v).to_bits(), e2.eval(&v).to_bits());
    }
}

#[test]
fn constants_fold() {
    let g = Graph::new();
    let c = |v| g.constant(v);
    assert_eq!(c(2.0) + 3.0, c(5.0));
    assert_eq!(c(2.0) - 3.0, c(-1.0));
    assert_eq!(c(2.0) * 3.0, c(6.0));
    assert_eq!(c(1.0) / 3.0, c(1.0 / 3.0));
    assert_eq!(-c(2.0), c(-2.0));
    assert_eq!(c(1.5).powi(3), c(1.5f64.powi(3)));
    for v in [0.3, -1.2, 2.5] {
        assert_eq!(c(v).sin(), c(v.sin()));
        assert_eq!(c(v).cos(), c(v.cos()));
        assert_eq!(c(v).tan(), c(v.tan()));
        assert_eq!(c(v).exp(), c(v.exp()));
        assert_eq!(c(v).abs(), c(v.abs()));
        assert_eq!(c(v).signum(), c(v.signum()));
        assert_eq!(c(v.abs()).sqrt(), c(v.abs().sqrt()));
        assert_eq!(c(v.abs()).ln(), c(v.abs().ln()));
    }
    assert_eq!(c(-0.0), c(0.0), "-0 is normalised");
    assert_eq!((c(2.0) * 3.0).as_const(), Some(6.0));
}

#[test]
fn identities_of_zero_and_one() {
    let g = Graph::new();
    let x = g.var("x");
    let (zero, one) = (g.constant(0.0), g.constant(1.0));
    assert_eq!(x + 0.0, x);
    assert_eq!(0.0 + x, x);
    assert_eq!(x - 0.0, x);
    assert_eq!(0.0 - x, -x);
    assert_eq!(x * 1.0, x);
    assert_eq!(1.0 * x, x);
    assert_eq!(x * 0.0, zero);
    assert_eq!(0.0 * x, zero);
    assert_eq!(x / 1.0, x);
    assert_eq!(0.0 / x, zero);
    assert_eq!(x / x, one);
    assert_eq!(x.powi(0), one);
    assert_eq!(x.powi(1), x);
    assert_eq!(x * -1.0, -x);
    assert_eq!(x / -1.0, -x);
}

#[test]
fn cancellations() {
    let g = Graph::new();
    let (x, y) = (g.var("x"), g.var("y"));
    assert!((x - x).is_zero());
    assert!((x.sin() * y - y * x.sin()).is_zero());
    assert!((2.0 * x - x * 2.0).is_zero());
    assert_eq!(-(-x), x);
    assert_eq!(-(-(x * y)), x * y);
    assert_eq!(x.powi(3) * x.powi(-3), g.constant(1.0));
}

#[test]
fn products_become_powers() {
    let g = Graph::new();
    let (x, y) = (g.var("x"), g.var("y"));
    assert_eq!(x * x, x.powi(2));
    assert_eq!(x * x * x, x.powi(3));
    assert_eq!(x.powi(2) * x.powi(3), x.powi(5));
    assert_eq!(x.powi(2).powi(3), x.powi(6));
    assert_eq!(x.powi(-1) * x.powi(3), x.powi(2));
    assert_eq!((x * y) * (x * y), (x * y).powi(2));
    let before = g.node_count();
    let _ = x * x * x * x;
    assert_eq!(g.node_count(), before + 1, "only x⁴ is new");
}

#[test]
fn constant_factors_combine() {
    let g = Graph::new();
    let (x, y) = (g.var("x"), g.var("y"));
    assert_eq!(2.0 * (3.0 * x), 6.0 * x);
    assert_eq!((2.0 * x) * 3.0, 6.0 * x);
    assert_eq!((2.0 * x) * (3.0 * y), 6.0 * (x * y));
    assert_eq!(-(2.0 * x), -2.0 * x);
    assert_eq!((-x) * 2.0, -2.0 * x);
    assert_eq!(x + x, 2.0 * x);
    assert_eq!(2.0 * x + 3.0 * x, 5.0 * x);
    assert_eq!(x - 3.0 * x, -2.0 * x);
    assert_eq!((x + 1.0) + 2.0, x + 3.0);
    assert_eq!(2.0 + (x + 1.0), x + 3.0);
    // Division by a power of two is an exact multiplication.
    assert_eq!(x / 4.0, 0.25 * x);
    assert_eq!((3.0 * x) / 2.0, 1.5 * x);
}

#[test]
fn division_by_other_constants_is_kept() {
    // x · (1/3) is not x / 3 in floating point (it differs at x = 3).
    let g = Graph::new();
    let x = g.var("x");
    let d = x / 3.0;
    assert_ne!(d, x * (1.0 / 3.0));
    for v in [3.0, 0.1, 7.0, -5.5, 1e300] {
        assert_eq!(d.eval(&[v]).to_bits(), (v / 3.0).to_bits());
    }
}

#[test]
fn negations_move_outward() {
    let g = Graph::new();
    let (x, y) = (g.var("x"), g.var("y"));
    assert_eq!((-x) * y, -(x * y));
    assert_eq!(x * (-y), -(x * y));
    assert_eq!((-x) / y, -(x / y));
    assert_eq!(x / (-y), -(x / y));
    assert_eq!((-x) + (-y), -(x + y));
    assert_eq!((-x).powi(2), x.powi(2));
    assert_eq!((-x).powi(3), -x.powi(3));
}

#[test]
fn elementary_function_identities() {
    let g = Graph::new();
    let x = g.var("x");
    assert_eq!((-x).sin(), -x.sin());
    assert_eq!((-x).tan(), -x.tan());
    assert_eq!((-x).cos(), x.cos());
    assert_eq!((-x).abs(), x.abs());
    assert_eq!(x.abs().abs(), x.abs());
    assert_eq!(x.powi(2).abs(), x.powi(2));
    assert_eq!(x.powi(2).sqrt(), x.abs());
    assert_eq!(x.exp().ln(), x);
}

#[test]
fn combined_factors_do_not_overflow_or_underflow() {
    // Regression: 1e-200·(1e-200·x) was folded to 0·x = 0, and
    // 1e200·(1e200·x) to inf·x.
    let g = Graph::new();
    let x = g.var("x");
    let tiny = 1e-200 * (1e-200 * x);
    assert!(!tiny.is_zero());
    assert_eq!(tiny.eval(&[1e300]), 1e-200 * (1e-200 * 1e300));
    let huge = 1e200 * (1e200 * x);
    assert_eq!(huge.eval(&[1e-300]), 1e200 * (1e200 * 1e-300));
    let product = (1e200 * x) * (1e200 * x);
    assert_eq!(product.eval(&[1e-300]), (1e200 * 1e-300) * (1e200 * 1e-300));
    // Sums of coefficients and of constant terms must stay finite too.
    let twice = 1e308 * x + 1e308 * x;
    assert_eq!(twice.eval(&[0.25]), 1e308 * 0.25 + 1e308 * 0.25);
    let shifted = (x + 1e308) + 1e308;
    assert_eq!(shifted.eval(&[-1e308]), (-1e308 + 1e308) + 1e308);
}
