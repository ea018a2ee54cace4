//! Symbolic derivatives: every rule and compositions of them against dual
//! numbers (to rounding) and central differences (to the truncation and
//! rounding bound); forward and reverse Jacobians agree, `Auto` keeps the
//! cheaper one; the sparsity pattern holds exactly the entries that are not
//! identically zero, in consistent CSC form.

use crate::common;

use codegen::{Expr, Function, Graph, Jacobian, JacobianMode, SparsityPattern};
use common::ast::Ast;
use common::cases::cases;
use common::fd::{check_jacobian, Checked};
use common::scalar::{dual_partial, Scalar};

/// A formula of two variables, written once for every [`Scalar`].
#[derive(Clone, Copy, Debug)]
enum Formula {
    Add,
    Sub,
    Mul,
    Div,
    Neg,
    Sin,
    Cos,
    Tan,
    Sqrt,
    Powi(i32),
    Exp,
    Ln,
    Abs,
    /// `sin(x·y) · exp(x)`
    SinProdExp,
    /// `sqrt(x² + y²) / (1 + x²)`
    NormOverSquare,
    /// `ln(cos(x)² + 1) · tan(y / 3)`
    LnCosTan,
    /// `(sin(x) + 2)⁻³ · |y|`
    PowAbs,
    /// `exp(-x²) · cos(y)^4 - y / x`
    Gauss,
    /// `tan(sqrt(x² + 1) - y)³`
    Nested,
}

impl Formula {
    const ALL: [Formula; 25] = [
        Formula::Add,
        Formula::Sub,
        Formula::Mul,
        Formula::Div,
        Formula::Neg,
        Formula::Sin,
        Formula::Cos,
        Formula::Tan,
        Formula::Sqrt,
        Formula::Powi(-3),
        Formula::Powi(-2),
        Formula::Powi(-1),
        Formula::Powi(2),
        Formula::Powi(3),
        Formula::Powi(4),
        Formula::Powi(7),
        Formula::Exp,
        Formula::Ln,
        Formula::Abs,
        Formula::SinProdExp,
        Formula::NormOverSquare,
        Formula::LnCosTan,
        Formula::PowAbs,
        Formula::Gauss,
        Formula::Nested,
    ];

    fn eval<T: Scalar>(self, x: T, y: T) -> T {
        match self {
            Formula::Add => x + y,
            Formula::Sub => x - y,
            Formula::Mul => x * y,
            Formula::Div => x / y,
            Formula::Neg => -x,
            Formula::Sin => x.sin(),
            Formula::Cos => x.cos(),
            Formula::Tan => x.tan(),
            Formula::Sqrt => x.sqrt(),
            Formula::Powi(n) => x.powi(n),
            Formula::Exp => x.exp(),
            Formula::Ln => x.ln(),
            Formula::Abs => x.abs(),
            Formula::SinProdExp => (x * y).sin() * x.exp(),
            Formula::NormOverSquare => (x * x + y * y).sqrt() / (x * x + 1.0),
            Formula::LnCosTan => (x.cos().powi(2) + 1.0).ln() * (y * (1.0 / 3.0)).tan(),
            Formula::PowAbs => (x.sin() + 2.0).powi(-3) * y.abs(),
            Formula::Gauss => (-(x * x)).exp() * y.cos().powi(4) - y / x,
            Formula::Nested => ((x * x + 1.0).sqrt() - y).tan().powi(3),
        }
    }
}

/// Grid coordinates: both signs, away from 0 (the kink of `abs`, the pole
/// of `1/x`) and from the poles of `tan`.
const GRID: [f64; 6] = [-1.7, -0.9, -0.35, 0.45, 1.1, 1.4];

/// Grid points where the formula is finite (`sqrt` and `ln` of negative
/// numbers are left out).
fn domain(f: Formula) -> Vec<[f64; 2]> {
    let pts: Vec<[f64; 2]> = GRID
        .iter()
        .flat_map(|&x| GRID.iter().map(move |&y| [x, y]))
        .filter(|&[x, y]| f.eval(x, y).is_finite())
        .collect();
    assert!(pts.len() >= 18, "{f:?}: too few points in the domain");
    pts
}

#[test]
fn every_rule_matches_dual_numbers() {
    for f in Formula::ALL {
        let g = Graph::new();
        let (x, y) = (g.var("x"), g.var("y"));
        let e = f.eval(x, y);
        let d = [g.diff(e, x), g.diff(e, y)];
        for p in domain(f) {
            for (j, dj) in d.iter().enumerate() {
                let dual = dual_partial(|v| vec![f.eval(v[0], v[1])], &p, j)[0].1;
                let sym = dj.eval(&p);
                // Two orders of evaluation of the same chain rule over O(1)
                // terms: they differ by a few ulps of max(1, |d|).
                let tol = 1e-14 * dual.abs().max(1.0);
                assert!(
                    (sym - dual).abs() <= tol,
                    "{f:?} d/dx{j} at {p:?}: symbolic {sym:e}, dual {dual:e}"
                );
            }
        }
    }
}

#[test]
fn every_rule_matches_central_differences() {
    for f in Formula::ALL {
        let g = Graph::new();
        let (x, y) = (g.var("x"), g.var("y"));
        let e = f.eval(x, y);
        let d = [g.diff(e, x), g.diff(e, y)];
        let tree = [f.eval(Ast::var(0), Ast::var(1))];
        for p in domain(f) {
            let jac = [d[0].eval(&p), d[1].eval(&p)];
            let outcome = check_jacobian(&tree, &p, &jac, |q| vec![e.eval(q)]);
            assert_eq!(outcome, Ok(Checked::Yes), "{f:?}");
        }
    }
}

#[test]
fn derivative_of_abs_is_the_sign_and_its_derivative_is_zero() {
    let g = Graph::new();
    let x = g.var("x");
    let d = g.diff(x.abs(), x);
    assert_eq!(d, x.signum());
    assert_eq!([d.eval(&[-2.0]), d.eval(&[3.0])], [-1.0, 1.0]);
    assert!(g.diff(d, x).is_zero());
}

/// Test functions of several variables and outputs: `(outputs, inputs)`.
fn systems(g: &Graph) -> Vec<(Vec<Expr<'_>>, Vec<Expr<'_>>)> {
    let q = g.vars("q", 8);
    let one_output = vec![q.iter().fold(g.constant(1.0), |acc, &v| acc * v.sin()) + q[0].exp()];
    let r = g.vars("r", 1);
    let one_input = (1..9)
        .map(|k| (r[0] * f64::from(k)).sin() * r[0].powi(k))
        .collect();
    let s = g.vars("s", 3);
    let square = vec![
        s[0] * s[1] + s[2].cos(),
        (s[0] / (s[1] * s[1] + 1.0)).tan(),
        (s[2] * s[2] + 0.5).ln() * s[0].abs(),
    ];
    vec![(one_output, q), (one_input, r), (square, s)]
}

fn values(jac: &Jacobian<'_>, g: &Graph, inputs: &[Expr<'_>], x: &[f64]) -> Vec<f64> {
    let mut tape = Function::new(g, "jac")
        .input("x", inputs)
        .output("jac", jac.values())
        .to_tape()
        .unwrap();
    let mut out = vec![0.0; jac.values().len()];
    tape.eval(x, &mut out).unwrap();
    out
}

#[test]
fn forward_and_reverse_agree_and_auto_keeps_the_cheaper() {
    let g = Graph::new();
    let mut chosen = Vec::new();
    for (outputs, inputs) in systems(&g) {
        let fwd = g.jacobian(&outputs, &inputs, JacobianMode::Forward);
        let rev = g.jacobian(&outputs, &inputs, JacobianMode::Reverse);
        let auto = g.jacobian(&outputs, &inputs, JacobianMode::Auto);
        assert_eq!(
            (fwd.mode(), rev.mode()),
            (JacobianMode::Forward, JacobianMode::Reverse)
        );
        assert_eq!(fwd.pattern(), rev.pattern());

        let cost = |j: &Jacobian<'_>| g.cost(&[outputs.as_slice(), j.values()].concat());
        let cheaper = if cost(&rev) < cost(&fwd) { &rev } else { &fwd };
        assert_eq!(auto.mode(), cheaper.mode());
        assert_eq!(auto.values(), cheaper.values(), "the same nodes");
        assert_eq!(auto.pattern(), cheaper.pattern());
        chosen.push(auto.mode());

        let x: Vec<f64> = (0..inputs.len()).map(|i| 0.3 + 0.17 * i as f64).collect();
        for (f, r) in values(&fwd, &g, &inputs, &x)
            .iter()
            .zip(values(&rev, &g, &inputs, &x))
        {
            // Sums of the same products in another order.
            assert!(
                (f - r).abs() <= 1e-14 * f.abs().max(1.0),
                "forward {f:e}, reverse {r:e}"
            );
        }
    }
    // The systems are chosen so that each accumulation wins once.
    assert!(
        chosen.contains(&JacobianMode::Forward) && chosen.contains(&JacobianMode::Reverse),
        "{chosen:?}"
    );
}

#[test]
fn identically_zero_entries_are_not_in_the_pattern() {
    let g = Graph::new();
    let x = g.vars("x", 3);
    // ∂/∂x0 of (x0 + x1) - x0 cancels to 0 although x0 occurs in it.
    let y = [
        (x[0] + x[1]) - x[0],
        x[0] * x[1],
        x[2].sin(),
        g.constant(3.0),
        x[1] * 0.0,
    ];
    for mode in [
        JacobianMode::Forward,
        JacobianMode::Reverse,
        JacobianMode::Auto,
    ] {
        let jac = g.jacobian(&y, &x, mode);
        let entries: Vec<(usize, usize)> = jac
            .pattern()
            .row_idx()
            .iter()
            .copied()
            .zip(jac.pattern().col_idx())
            .collect();
        assert_eq!(entries, [(1, 0), (0, 1), (1, 1), (2, 2)], "{mode:?}");
        assert!(jac.get(0, 0).is_zero() && jac.get(3, 2).is_zero());
        assert_eq!(jac.get(1, 1), x[0]);
    }
}

fn assert_csc_consistent(p: &SparsityPattern, name: &str) {
    let (cp, ri, ci) = (p.col_ptr(), p.row_idx(), p.col_idx());
    assert_eq!(cp.len(), p.ncols() + 1, "{name}");
    assert_eq!((cp[0], cp[p.ncols()]), (0, p.nnz()), "{name}");
    assert_eq!((ri.len(), ci.len()), (p.nnz(), p.nnz()), "{name}");
    for c in 0..p.ncols() {
        let rows = &ri[cp[c]..cp[c + 1]];
        assert!(
            rows.windows(2).all(|w| w[0] < w[1]),
            "{name}: rows of column {c} ascend"
        );
        assert!(ci[cp[c]..cp[c + 1]].iter().all(|&k| k == c), "{name}");
    }
    let mut found = 0;
    for c in 0..p.ncols() + 1 {
        for r in 0..p.nrows() + 1 {
            match p.position(r, c) {
                Some(k) => {
                    assert_eq!((ri[k], ci[k]), (r, c), "{name}");
                    found += 1;
                }
                None => assert!(
                    !ri.iter().zip(&ci).any(|(&a, &b)| (a, b) == (r, c)),
                    "{name}: ({r}, {c}) missing"
                ),
            }
        }
    }
    assert_eq!(found, p.nnz(), "{name}");
}

#[test]
fn patterns_are_consistent_csc_and_forward_values_are_the_partial_derivatives() {
    for case in cases() {
        let g = Graph::new();
        let x = g.vars("x", case.n_inputs());
        let y = case.eval(&x, &|v| g.constant(v));
        let fwd = g.jacobian(&y, &x, JacobianMode::Forward);
        assert_csc_consistent(fwd.pattern(), &case.name);
        assert_csc_consistent(
            g.jacobian(&y, &x, JacobianMode::Reverse).pattern(),
            &case.name,
        );
        for (r, &yr) in y.iter().enumerate() {
            for (c, &xc) in x.iter().enumerate() {
                // The forward sweep is what `diff` computes: the same node,
                // and zero exactly where the pattern has no entry.
                assert_eq!(fwd.get(r, c), g.diff(yr, xc), "{} ({r}, {c})", case.name);
                assert_eq!(
                    fwd.pattern().position(r, c).is_none(),
                    fwd.get(r, c).is_zero()
                );
            }
        }
    }
}

#[test]
fn jacobian_without_structural_nonzeros_reads_as_zero() {
    // Regression: `get` used to panic when there was no value to take the
    // graph from.
    let g = Graph::new();
    let x = g.var("x");
    let jac = g.jacobian(
        &[g.constant(2.0), g.var("unrelated")],
        &[x],
        JacobianMode::Auto,
    );
    assert_eq!(jac.pattern().nnz(), 0);
    assert!(jac.get(0, 0).is_zero() && jac.get(1, 0).is_zero());
}
