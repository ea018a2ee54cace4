//! Lowering to a straight-line program: each shared subexpression once,
//! `sin` and `cos` of one argument as one `sin_cos`, integer powers as
//! multiplications shared per base, subtractions as one instruction; the
//! emitted code and the tape run the same instruction list.

use crate::common;

use codegen::{Expr, Function, Graph};
use common::cases::cases;

/// The tape length and the emitted source of `y(x)`.
fn lower<'g>(g: &'g Graph, x: &[Expr<'g>], y: &[Expr<'g>]) -> (usize, String) {
    let f = Function::new(g, "f").input("x", x).output("y", y);
    (f.to_tape().unwrap().len(), f.to_rust().unwrap())
}

#[test]
fn shared_subexpressions_are_computed_once() {
    let g = Graph::new();
    let x = g.vars("x", 2);
    let s = x[0] + x[1];
    let (len, src) = lower(&g, &x, &[s.exp(), s * 2.0, (x[1] + x[0]).exp() * s]);
    assert_eq!(src.matches("x[0] + x[1]").count(), 1, "{src}");
    assert_eq!(src.matches(".exp()").count(), 1, "{src}");
    assert_eq!(len, 4, "sum, exp, scaled sum, product");
}

#[test]
fn sine_and_cosine_of_one_argument_are_one_sin_cos() {
    let g = Graph::new();
    let x = g.vars("x", 2);
    let (len, src) = lower(
        &g,
        &x,
        &[x[0].sin() * x[0].cos(), x[0].sin() + x[0].cos(), x[1].sin()],
    );
    assert_eq!(src.matches("x[0].sin_cos()").count(), 1, "{src}");
    assert!(
        !src.contains("x[0].sin()") && !src.contains("x[0].cos()"),
        "{src}"
    );
    // Unpaired: `x[1].sin()` alone (its cosine exists in no output).
    assert!(src.contains("x[1].sin()"), "{src}");
    assert_eq!(len, 4);
}

#[test]
fn cosine_of_another_output_is_not_paired() {
    // The cosine is in the graph but not needed by this function.
    let g = Graph::new();
    let x = g.vars("x", 1);
    let _unused = x[0].cos();
    let (len, src) = lower(&g, &x, &[x[0].sin()]);
    assert!(
        src.contains("x[0].sin()") && !src.contains("sin_cos"),
        "{src}"
    );
    assert_eq!(len, 1);
}

#[test]
fn integer_powers_are_multiplications() {
    let g = Graph::new();
    let x = g.vars("x", 1);
    let v = x[0];
    // x⁷ = x⁶·x, x⁶ = x³·x³, x³ = x²·x, x² = x·x: four multiplications.
    let (len, src) = lower(&g, &x, &[v.powi(7)]);
    assert_eq!((len, src.matches(" * ").count()), (4, 4), "{src}");
    assert!(!src.contains("powi"), "{src}");
    // x⁸ by squaring: three.
    assert_eq!(lower(&g, &x, &[v.powi(8)]).0, 3);
    // x⁻³ = 1 / (x²·x).
    let (len, src) = lower(&g, &x, &[v.powi(-3)]);
    assert_eq!(len, 3);
    assert!(src.contains("1.0 / t1"), "{src}");
    // x², x³ and x⁻² share x².
    assert_eq!(lower(&g, &x, &[v.powi(2), v.powi(3), v.powi(-2)]).0, 3);
}

#[test]
fn subtractions_are_one_instruction() {
    let g = Graph::new();
    let x = g.vars("x", 2);
    let (len, src) = lower(&g, &x, &[x[0] - x[1], x[1] - 3.0]);
    assert_eq!(len, 2, "{src}");
    assert!(
        src.contains("x[0] - x[1]") && src.contains("x[1] - 3.0"),
        "{src}"
    );
}

#[test]
fn emitted_statements_are_the_tape_instructions() {
    for case in cases() {
        let g = Graph::new();
        let (f, _) = case.build(&g);
        let src = f.to_rust().unwrap();
        let lets = src
            .lines()
            .filter(|l| l.trim_start().starts_with("let "))
            .count();
        assert_eq!(lets, f.to_tape().unwrap().len(), "{}", case.name);
    }
}

#[test]
fn emitted_source_is_deterministic_for_a_fresh_graph() {
    let build = || {
        let g = Graph::new();
        let (f, _) = cases()[1].build(&g);
        f.to_rust().unwrap()
    };
    assert_eq!(build(), build());
}
