//! The emitted Rust of the committed fixture, compiled into this test, runs
//! the same instruction list as the tape (so the two agree bit for bit) and
//! matches direct evaluation of the independent trees: values within their
//! rounding-error bound, Jacobians within the central-difference tolerance.

use crate::common;

include!("../fixtures/generated.rs");

use codegen::Graph;
use common::cases::{cases, Case as Def};
use common::fd::{check_jacobian, Checked};
use testkit::SplitMix64 as Rng;

const POINTS: usize = 64;

/// Random points in `[-2, 2]ⁿ` (one empty point when `n = 0`).
fn points(n: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = Rng::new(seed);
    let count = if n == 0 { 1 } else { POINTS };
    (0..count)
        .map(|_| (0..n).map(|_| rng.uniform(-2.0, 2.0)).collect())
        .collect()
}

/// Both NaN, or the same bits.
fn same_bits(a: f64, b: f64) -> bool {
    // NaN payloads may differ where the compiler folded an operation on a
    // NaN literal; every other value must match exactly.
    (a.is_nan() && b.is_nan()) || a.to_bits() == b.to_bits()
}

fn outputs_len(def: &Def, fixture: &Case) -> usize {
    def.trees().len() + fixture.nnz
}

#[test]
fn fixture_lists_every_case_in_order() {
    let names: Vec<String> = cases().into_iter().map(|c| c.name).collect();
    let fixture: Vec<&str> = CASES.iter().map(|c| c.name).collect();
    assert_eq!(names, fixture);
}

#[test]
fn pattern_constants_match_the_jacobian() {
    for (def, fixture) in cases().iter().zip(&CASES) {
        let g = Graph::new();
        let (_, pattern) = def.build(&g);
        assert_eq!(fixture.nrows, pattern.nrows(), "{}", def.name);
        assert_eq!(fixture.ncols, pattern.ncols(), "{}", def.name);
        assert_eq!(fixture.nnz, pattern.nnz(), "{}", def.name);
        assert_eq!(fixture.col_ptr, pattern.col_ptr(), "{}", def.name);
        assert_eq!(fixture.row_idx, pattern.row_idx(), "{}", def.name);
        assert_eq!(fixture.cols, pattern.col_idx(), "{}", def.name);
    }
}

#[test]
fn emitted_code_equals_tape_bit_for_bit() {
    for (k, (def, fixture)) in cases().iter().zip(&CASES).enumerate() {
        let g = Graph::new();
        let (function, _) = def.build(&g);
        let mut tape = function.to_tape().unwrap();
        let len = outputs_len(def, fixture);
        let (mut emitted, mut taped) = (vec![0.0; len], vec![0.0; len]);
        for x in points(def.n_inputs(), k as u64) {
            (fixture.eval)(&x, &mut emitted);
            tape.eval(&x, &mut taped).unwrap();
            for (i, (e, t)) in emitted.iter().zip(&taped).enumerate() {
                assert!(
                    same_bits(*e, *t),
                    "{} output {i} at {x:?}: emitted {e:e}, tape {t:e}",
                    def.name
                );
            }
        }
    }
}

#[test]
fn emitted_values_match_direct_evaluation() {
    for (k, (def, fixture)) in cases().iter().zip(&CASES).enumerate() {
        let trees = def.trees();
        let mut out = vec![0.0; outputs_len(def, fixture)];
        for x in points(def.n_inputs(), 100 + k as u64) {
            (fixture.eval)(&x, &mut out);
            for (i, tree) in trees.iter().enumerate() {
                let (direct, bound) = tree.bound(&x);
                // Both evaluations are within ε·E of the exact value (first
                // order); the factor 4 leaves room for second-order terms.
                let tol = 4.0 * f64::EPSILON * bound;
                let ok = same_bits(out[i], direct) || (out[i] - direct).abs() <= tol;
                assert!(
                    ok,
                    "{} y{i} at {x:?}: emitted {:e}, direct {direct:e}, tolerance {tol:e}",
                    def.name, out[i]
                );
            }
        }
    }
}

#[test]
fn emitted_jacobian_matches_central_differences() {
    for (k, (def, fixture)) in cases().iter().zip(&CASES).enumerate() {
        let trees = def.trees();
        let (m, n) = (trees.len(), def.n_inputs());
        let mut out = vec![0.0; outputs_len(def, fixture)];
        let mut eval = |x: &[f64]| {
            let mut o = vec![0.0; m + fixture.nnz];
            (fixture.eval)(x, &mut o);
            o.truncate(m);
            o
        };
        let mut checked = 0;
        let xs = points(n, 200 + k as u64);
        for x in &xs {
            (fixture.eval)(x, &mut out);
            let mut dense = vec![0.0; m * n];
            for (v, (&r, &c)) in out[m..]
                .iter()
                .zip(fixture.row_idx.iter().zip(fixture.cols))
            {
                dense[r * n + c] = *v;
            }
            match check_jacobian(&trees, x, &dense, &mut eval) {
                Ok(Checked::Yes) => checked += 1,
                Ok(Checked::Kink) => {}
                Err(e) => panic!("{}: {e}", def.name),
            }
        }
        assert!(
            2 * checked >= xs.len(),
            "{}: only {checked} of {} points away from kinks",
            def.name,
            xs.len()
        );
    }
}

#[test]
fn function_without_inputs_or_outputs_compiles_and_runs() {
    nothing();
}
