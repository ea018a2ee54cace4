//! Graph building, Jacobians, emission, tape compilation and evaluation on
//! a chain of 24 rotations about fixed pseudo-random axes, with its time
//! derivative: outputs `R(q)` and `Ṙ(q, q̇)` (18), inputs `q, q̇` (48); about
//! 5,000 nodes before the Jacobian.
//!
//! A Jacobian needs a graph that does not yet hold it (hash-consing would
//! make a second one nearly free), so the Jacobian benchmarks build the
//! chain too; `build` measures that part alone.

use codegen::{Expr, Function, Graph, JacobianMode};
use criterion::{black_box, criterion_group, criterion_main, Criterion};

const LINKS: usize = 24;

type Mat<'g> = [[Expr<'g>; 3]; 3];

fn matmul<'g>(a: &Mat<'g>, b: &Mat<'g>) -> Mat<'g> {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j])
    })
}

fn add<'g>(a: &Mat<'g>, b: &Mat<'g>) -> Mat<'g> {
    std::array::from_fn(|i| std::array::from_fn(|j| a[i][j] + b[i][j]))
}

/// Unit axes from a fixed seed.
fn axes() -> Vec<[f64; 3]> {
    let mut rng = testkit::SplitMix64::new(40);
    (0..LINKS)
        .map(|_| {
            let v = [
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
            ];
            let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            v.map(|c| c / n)
        })
        .collect()
}

/// The chain in `g`: `(outputs, inputs)`.
fn chain<'g>(g: &'g Graph, axes: &[[f64; 3]]) -> (Vec<Expr<'g>>, Vec<Expr<'g>>) {
    let q = g.vars("q", LINKS);
    let qd = g.vars("qd", LINKS);
    let (zero, one) = (g.constant(0.0), g.constant(1.0));
    let identity =
        std::array::from_fn(|i| std::array::from_fn(|j| if i == j { one } else { zero }));
    let (mut r, mut rd): (Mat<'g>, Mat<'g>) = (identity, [[zero; 3]; 3]);
    for (k, a) in axes.iter().enumerate() {
        // Rodrigues: R = I + sin q K + (1 - cos q) K², Ṙ = (cos q K + sin q K²) q̇.
        let kk = [[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]];
        let k2: [[f64; 3]; 3] = std::array::from_fn(|i| {
            std::array::from_fn(|j| (0..3).map(|m| kk[i][m] * kk[m][j]).sum())
        });
        let (s, c) = (q[k].sin(), q[k].cos());
        let link: Mat<'g> = std::array::from_fn(|i| {
            std::array::from_fn(|j| identity[i][j] + s * kk[i][j] + (1.0 - c) * k2[i][j])
        });
        let link_d: Mat<'g> =
            std::array::from_fn(|i| std::array::from_fn(|j| (c * kk[i][j] + s * k2[i][j]) * qd[k]));
        rd = add(&matmul(&rd, &link), &matmul(&r, &link_d));
        r = matmul(&r, &link);
    }
    let outputs = r.iter().chain(&rd).flatten().copied().collect();
    (outputs, q.into_iter().chain(qd).collect())
}

fn bench(c: &mut Criterion) {
    let axes = axes();
    let g = Graph::new();
    let (y, x) = chain(&g, &axes);
    let chain_nodes = g.node_count();
    let jac = g.jacobian(&y, &x, JacobianMode::Auto);
    let f = Function::new(&g, "chain")
        .input("x", &x)
        .output("y", &y)
        .output("jac", jac.values());
    let src = f.to_rust().unwrap();
    let mut tape = f.to_tape().unwrap();
    eprintln!(
        "chain: {chain_nodes} nodes; with Jacobian ({:?}, {} nonzeros): {} nodes, cost {}; tape {} instructions; {} lines of Rust",
        jac.mode(),
        jac.pattern().nnz(),
        g.node_count(),
        f.cost(),
        tape.len(),
        src.lines().count()
    );

    c.bench_function("build", |b| {
        b.iter(|| {
            let g = Graph::new();
            black_box(chain(&g, &axes).0.len());
            g.node_count()
        })
    });
    let mut group = c.benchmark_group("build+jacobian");
    group.sample_size(10);
    for mode in [
        JacobianMode::Auto,
        JacobianMode::Forward,
        JacobianMode::Reverse,
    ] {
        group.bench_function(format!("{mode:?}"), |b| {
            b.iter(|| {
                let g = Graph::new();
                let (y, x) = chain(&g, &axes);
                g.jacobian(&y, &x, mode).pattern().nnz()
            })
        });
    }
    group.finish();
    let mut group = c.benchmark_group("emit");
    group.sample_size(10);
    group.bench_function("formatted Rust", |b| b.iter(|| f.to_rust().unwrap().len()));
    group.finish();
    c.bench_function("compile tape", |b| b.iter(|| f.to_tape().unwrap().len()));
    let input: Vec<f64> = (0..x.len()).map(|i| 0.1 + 0.01 * i as f64).collect();
    let mut out = vec![0.0; tape.n_outputs()];
    c.bench_function("tape eval", |b| {
        b.iter(|| {
            tape.eval(black_box(&input), &mut out).unwrap();
            out[0]
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
