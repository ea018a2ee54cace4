//! Every way a function definition can be wrong is an `Error` that names
//! the function, array and element involved; wrong slice lengths given to a
//! tape are a `LengthMismatch`, never a panic.

use codegen::{format_file, Error, Function, Graph, LengthMismatch};

fn message(f: &Function<'_>) -> String {
    let rust = f.to_rust().expect_err("invalid definition");
    let tape = f.to_tape().expect_err("invalid definition");
    assert_eq!(rust, tape, "emitter and tape validate alike");
    rust.to_string()
}

#[test]
fn invalid_identifiers() {
    let g = Graph::new();
    let x = g.vars("x", 1);
    let f = Function::new(&g, "1f").input("x", &x);
    assert_eq!(
        message(&f),
        "function `1f`: `1f` is not a valid Rust identifier"
    );
    let f = Function::new(&g, "f").input("fn", &x);
    assert_eq!(
        message(&f),
        "function `f`: `fn` is not a valid Rust identifier"
    );
    let f = Function::new(&g, "f").input("x", &x).output("a-b", &x);
    assert_eq!(
        message(&f),
        "function `f`: `a-b` is not a valid Rust identifier"
    );
    // Regression: the tokenizer accepts these as `y`, and the emitter then
    // panicked on them.
    for name in [" y", "y ", "y // note", "/* c */y"] {
        let f = Function::new(&g, "f").input("x", &x).output(name, &x);
        let err = f.to_rust().expect_err(name);
        assert!(
            matches!(&err, Error::InvalidName { name: n, .. } if n == name),
            "{err:?}"
        );
    }
}

#[test]
fn duplicate_names() {
    let g = Graph::new();
    let x = g.vars("x", 1);
    let f = Function::new(&g, "f").input("x", &x).output("x", &x);
    assert_eq!(message(&f), "function `f`: the name `x` is used twice");
    // Regression: `r#x` is the identifier `x`.
    let f = Function::new(&g, "f").input("x", &x).output("r#x", &x);
    assert_eq!(message(&f), "function `f`: the name `r#x` is used twice");
    // Raw identifiers are fine otherwise.
    let f = Function::new(&g, "f").input("r#in", &x).output("y", &x);
    assert!(f
        .to_rust()
        .unwrap()
        .contains("pub fn f(r#in: &[f64; 1], y: &mut [f64; 1])"));
}

#[test]
fn input_that_is_not_a_variable() {
    let g = Graph::new();
    let x = g.vars("x", 2);
    let f = Function::new(&g, "f").input("x", &[x[0], x[1] + 1.0]);
    assert_eq!(
        message(&f),
        "function `f`, input `x[1]`: `(x[1] + 1.0)` is not a variable"
    );
}

#[test]
fn variable_bound_twice() {
    let g = Graph::new();
    let x = g.vars("x", 2);
    let f = Function::new(&g, "f").input("a", &x).input("b", &[x[1]]);
    assert_eq!(
        message(&f),
        "function `f`, input `b[0]`: variable `x[1]` is already an input"
    );
}

#[test]
fn unbound_variable_names_the_output_element() {
    let g = Graph::new();
    let x = g.var("x");
    let z = g.var("z");
    let f = Function::new(&g, "f")
        .input("x", &[x])
        .output("y", &[x.sin()])
        .output("w", &[x, x * z.cos()]);
    assert_eq!(
        message(&f),
        "function `f`, output `w[1]`: depends on `z`, which is not an input"
    );
}

#[test]
fn syntax_errors_of_handed_tokens() {
    let err = format_file(quote::quote!(fn)).unwrap_err();
    assert!(matches!(err, Error::Syntax(_)));
    assert!(
        err.to_string()
            .starts_with("generated code does not parse: "),
        "{err}"
    );
}

#[test]
fn tape_length_mismatch_is_an_error() {
    let g = Graph::new();
    let x = g.vars("x", 2);
    let mut tape = Function::new(&g, "f")
        .input("x", &x)
        .output("y", &[x[0] * x[1], x[0].sin(), x[1]])
        .to_tape()
        .unwrap();
    assert_eq!((tape.n_inputs(), tape.n_outputs()), (2, 3));
    let mut out = [7.0; 4];
    let err = tape.eval(&[1.0], &mut out[..3]).unwrap_err();
    let expected = LengthMismatch {
        expected_input: 2,
        expected_output: 3,
        input: 1,
        output: 3,
    };
    assert_eq!(err, expected);
    assert_eq!(
        err.to_string(),
        "tape expects 2 inputs and 3 outputs, got 1 and 3"
    );
    assert_eq!(tape.eval(&[1.0, 2.0], &mut out).unwrap_err().output, 4);
    assert_eq!(tape.eval(&[], &mut []).unwrap_err().input, 0);
    assert_eq!(out, [7.0; 4], "nothing written on error");
    tape.eval(&[1.0, 2.0], &mut out[..3]).unwrap();
    assert_eq!(out[..3], [2.0, 1.0f64.sin(), 2.0]);
}
