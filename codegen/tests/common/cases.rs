//! The functions of the committed fixture `tests/fixtures/generated.rs`:
//! hand-picked ones that exercise particular lowering and emission paths,
//! and pseudo-random trees from a fixed seed. Each is emitted with its
//! Jacobian (mode `Auto`) and the Jacobian's sparsity-pattern constants.

use codegen::{format_file, Function, Graph, JacobianMode, SparsityPattern};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

use super::ast::Ast;
use super::scalar::Scalar;
use testkit::SplitMix64 as Rng;

/// One function of the fixture: `outputs[0]` holds the values, `outputs[1]`
/// the Jacobian's structural nonzeros (CSC order).
pub struct Case {
    /// Function and module name.
    pub name: String,
    /// Input arrays: name and length.
    pub inputs: Vec<(&'static str, usize)>,
    /// Names of the value and Jacobian outputs.
    pub outputs: [&'static str; 2],
    kind: Kind,
}

enum Kind {
    Polar,
    Rotation,
    Powers,
    Elementary,
    Sparse,
    Clash,
    Constants,
    Random(Vec<Ast>),
}

/// The literals of the `constants` case: negative, non-finite, subnormal,
/// extreme and inexact values, and `-0.0`.
pub const LITERALS: [f64; 10] = [
    1.5,
    -2.0,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    5e-324,
    f64::MAX,
    -f64::MIN_POSITIVE,
    0.1,
    -0.0,
];

impl Case {
    /// Total number of inputs (all arrays).
    pub fn n_inputs(&self) -> usize {
        self.inputs.iter().map(|(_, n)| n).sum()
    }

    /// The values at `x` (all input arrays concatenated); `konst` makes a
    /// constant (needed where there are no inputs to take a kind from).
    pub fn eval<T: Scalar>(&self, x: &[T], konst: &dyn Fn(f64) -> T) -> Vec<T> {
        match &self.kind {
            Kind::Polar => vec![x[0].cos() * x[1], x[0].sin() * x[1]],
            Kind::Rotation => {
                let (zero, one) = (konst(0.0), konst(1.0));
                let rz = |a: T| {
                    [
                        [a.cos(), -a.sin(), zero],
                        [a.sin(), a.cos(), zero],
                        [zero, zero, one],
                    ]
                };
                let ry = |a: T| {
                    [
                        [a.cos(), zero, a.sin()],
                        [zero, one, zero],
                        [-a.sin(), zero, a.cos()],
                    ]
                };
                let rx = |a: T| {
                    [
                        [one, zero, zero],
                        [zero, a.cos(), -a.sin()],
                        [zero, a.sin(), a.cos()],
                    ]
                };
                let r = matmul(matmul(rz(x[0]), ry(x[1])), rx(x[2]));
                r.iter().flatten().copied().collect()
            }
            Kind::Powers => {
                let v = x[0];
                vec![
                    v.powi(2),
                    v.powi(3),
                    v.powi(-1),
                    v.powi(-3),
                    v.powi(7),
                    v.powi(2) * v.powi(3),
                    v.powi(2).powi(3),
                    v * v * v,
                ]
            }
            Kind::Elementary => {
                let (a, b) = (x[0], x[1]);
                vec![
                    a.tan(),
                    (b * b + 1.0).sqrt(),
                    a.exp() * (b * b + 0.5).ln(),
                    (a - b).abs(),
                    a / (b * b + 1.0),
                    -(a * b),
                    a * -2.5 + 3.0,
                    konst(1.5) - a,
                ]
            }
            Kind::Sparse => vec![
                (x[0] + x[1]) - x[0],
                x[2] * x[2],
                x[0].sin(),
                konst(2.0),
                x[1] * 0.0,
            ],
            Kind::Clash => vec![x[0] * x[2], x[1].sin() * x[1].cos(), x[2].powi(2)],
            Kind::Constants => LITERALS.iter().map(|&v| konst(v)).collect(),
            Kind::Random(trees) => trees.iter().map(|t| t.eval(x)).collect(),
        }
    }

    /// The same values as trees, for error bounds and dual evaluation.
    pub fn trees(&self) -> Vec<Ast> {
        let x: Vec<Ast> = (0..self.n_inputs()).map(Ast::var).collect();
        self.eval(&x, &Ast::constant)
    }

    /// The function in `graph`, and its Jacobian's sparsity pattern.
    pub fn build<'g>(&self, graph: &'g Graph) -> (Function<'g>, SparsityPattern) {
        let arrays: Vec<_> = self
            .inputs
            .iter()
            .map(|&(name, len)| (name, graph.vars(name, len)))
            .collect();
        let x: Vec<_> = arrays.iter().flat_map(|(_, v)| v.clone()).collect();
        let y = self.eval(&x, &|v| graph.constant(v));
        let jac = graph.jacobian(&y, &x, JacobianMode::Auto);
        let function = arrays
            .iter()
            .fold(Function::new(graph, &self.name), |f, (name, v)| {
                f.input(name, v)
            })
            .output(self.outputs[0], &y)
            .output(self.outputs[1], jac.values());
        (function, jac.pattern().clone())
    }
}

fn matmul<T: Scalar>(a: [[T; 3]; 3], b: [[T; 3]; 3]) -> [[T; 3]; 3] {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j])
    })
}

/// Number of pseudo-random cases.
pub const N_RANDOM: usize = 20;

/// Every case of the fixture, in order.
pub fn cases() -> Vec<Case> {
    let case = |name: &str, inputs, kind| Case {
        name: name.to_owned(),
        inputs,
        outputs: ["y", "jac"],
        kind,
    };
    let mut cases = vec![
        case("polar", vec![("q", 2)], Kind::Polar),
        case("rotation", vec![("q", 3)], Kind::Rotation),
        case("powers", vec![("x", 1)], Kind::Powers),
        case("elementary", vec![("x", 2)], Kind::Elementary),
        case("sparse", vec![("x", 3)], Kind::Sparse),
        case("constants", vec![], Kind::Constants),
        // Inputs and outputs named like the emitter's temporaries `t0, t1, …`
        // (and `tt0`), and a raw identifier.
        Case {
            outputs: ["t1", "tt0"],
            ..case("clash", vec![("t0", 2), ("r#in", 1)], Kind::Clash)
        },
    ];
    let mut rng = Rng::new(0x5eed_c0de);
    for k in 0..N_RANDOM {
        let nvars = 1 + rng.below(4);
        let nout = 1 + rng.below(3);
        let trees = (0..nout).map(|_| Ast::random(&mut rng, 4, nvars)).collect();
        cases.push(case(
            &format!("random_{k:02}"),
            vec![("x", nvars)],
            Kind::Random(trees),
        ));
    }
    cases
}

/// `fn eval_flat(input: &[f64], output: &mut [f64])`: the function with its
/// inputs and its two outputs concatenated, like [`codegen::Tape::eval`].
fn adapter(function: &Function<'_>) -> TokenStream {
    let name = format_ident!("{}", function.name());
    let mut start = 0;
    let args: Vec<TokenStream> = function
        .inputs()
        .map(|(_, len)| {
            let (a, b) = (
                Literal::usize_unsuffixed(start),
                Literal::usize_unsuffixed(start + len),
            );
            start += len;
            quote!(input[#a..#b].try_into().unwrap())
        })
        .collect();
    let first = Literal::usize_unsuffixed(function.outputs().next().map_or(0, |(_, len)| len));
    let input = if args.is_empty() {
        format_ident!("_input")
    } else {
        format_ident!("input")
    };
    quote! {
        /// The function on concatenated inputs and outputs.
        pub fn eval_flat(#input: &[f64], output: &mut [f64]) {
            let (values, jacobian) = output.split_at_mut(#first);
            #name(#(#args,)* values.try_into().unwrap(), jacobian.try_into().unwrap());
        }
    }
}

/// The fixture's source text.
pub fn generate() -> String {
    let mut items = TokenStream::new();
    let mut table = Vec::new();
    for case in cases() {
        let graph = Graph::new();
        let (function, pattern) = case.build(&graph);
        let module = format_ident!("{}", case.name);
        let item = function.to_tokens().expect("fixture functions are valid");
        let consts = pattern.to_tokens("JAC");
        let adapter = adapter(&function);
        items.extend(quote! {
            pub mod #module {
                #item
                #consts
                #adapter
            }
        });
        let name = &case.name;
        table.push(quote! {
            Case {
                name: #name,
                eval: #module::eval_flat,
                nrows: #module::JAC_NROWS,
                ncols: #module::JAC_NCOLS,
                nnz: #module::JAC_NNZ,
                col_ptr: &#module::JAC_COL_PTR,
                row_idx: &#module::JAC_ROW_IDX,
                cols: &#module::JAC_COLS,
            }
        });
    }
    let nothing = Function::new(&Graph::new(), "nothing")
        .to_tokens()
        .expect("a function without inputs or outputs is valid");
    let n = Literal::usize_unsuffixed(table.len());
    items.extend(quote! {
        #nothing
        /// A function of the fixture and its Jacobian's sparsity pattern.
        pub struct Case {
            /// Function name.
            pub name: &'static str,
            /// The function on concatenated inputs and outputs.
            pub eval: fn(&[f64], &mut [f64]),
            /// `JAC_NROWS`.
            pub nrows: usize,
            /// `JAC_NCOLS`.
            pub ncols: usize,
            /// `JAC_NNZ`.
            pub nnz: usize,
            /// `JAC_COL_PTR`.
            pub col_ptr: &'static [usize],
            /// `JAC_ROW_IDX`.
            pub row_idx: &'static [usize],
            /// `JAC_COLS`.
            pub cols: &'static [usize],
        }
        /// Every case, in the order of `common::cases::cases()`.
        /// Regenerate with `UPDATE_FIXTURES=1 cargo test -p cuegen-codegen --test it fixtures`.
        pub const CASES: [Case; #n] = [#(#table),*];
    });
    format_file(items).expect("the fixture parses")
}
