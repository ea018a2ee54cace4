//! The Riccati recursion's dense kernels at the stage sizes of the
//! presets (`nu` inputs, `nx = 3 nu` states: the hexapod 6/18, Sapphire
//! Space 9/27), hand-written (`qp`'s loops) against faer 0.21: the gain
//! `M = L⁻¹ H_ux`, the cost-to-go `P = H_xx − MᵀM` and the Cholesky
//! factor of `H_uu`. `cargo bench -p cuegen-qp --features faer-kernels
//! --bench kernels`.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::{cholesky_in_place, cholesky_in_place_scratch};
use faer::linalg::matmul::triangular::{self, BlockStructure};
use faer::linalg::triangular_solve::solve_lower_triangular_in_place;
use faer::{Accum, MatMut, MatRef, Par};
use qp::dense;

/// A symmetric positive definite `n × n` matrix (column-major).
fn spd(n: usize) -> Vec<f64> {
    let b: Vec<f64> = (0..n * n)
        .map(|i| ((i * 37 % 11) as f64 - 5.0) / 3.0)
        .collect();
    let mut a = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            a[j * n + i] = (0..n).map(|k| b[k * n + i] * b[k * n + j]).sum::<f64>()
                + if i == j { n as f64 } else { 0.0 };
        }
    }
    a
}

fn kernels(c: &mut Criterion) {
    for nu in [6usize, 9] {
        let (nx, nz) = (3 * nu, 4 * nu);
        let h = spd(nz);
        let mut l = vec![0.0; nu * nu];
        for j in 0..nu {
            l[j * nu..(j + 1) * nu].copy_from_slice(&h[j * nz..j * nz + nu]);
        }
        assert!(dense::cholesky(&mut l, nu, nu, 0.0));
        let mut group = c.benchmark_group(format!("nu{nu}"));
        // Gain by rows (the hand-written layout) and by faer's triangular
        // solve on the column-major `H_ux` block.
        let mut rows = vec![0.0; nu * nx];
        group.bench_function(BenchmarkId::new("gain", "hand"), |b| {
            b.iter(|| {
                for (a, row) in rows.chunks_exact_mut(nx).enumerate() {
                    for (j, r) in row.iter_mut().enumerate() {
                        *r = h[(nu + j) * nz + a];
                    }
                }
                dense::solve_lower_rows(&l, nu, &mut rows, nx);
                black_box(&rows);
            })
        });
        let mut cols = vec![0.0; nu * nx];
        group.bench_function(BenchmarkId::new("gain", "faer"), |b| {
            b.iter(|| {
                for j in 0..nx {
                    cols[j * nu..(j + 1) * nu]
                        .copy_from_slice(&h[(nu + j) * nz..(nu + j) * nz + nu]);
                }
                let lref = MatRef::from_column_major_slice(&l, nu, nu);
                let rhs = MatMut::from_column_major_slice_mut(&mut cols, nu, nx);
                solve_lower_triangular_in_place(lref, rhs, Par::Seq);
                black_box(&cols);
            })
        });
        // The cost-to-go update.
        let mut p = vec![0.0; nx * nx];
        group.bench_function(BenchmarkId::new("cost_to_go", "hand"), |b| {
            b.iter(|| {
                dense::subtract_gram_upper(&rows, nx, &h[nu * nz + nu..], nz, &mut p);
                black_box(&p);
            })
        });
        // faer's triangular product on the upper triangle, mirrored as
        // the loops do.
        group.bench_function(BenchmarkId::new("cost_to_go", "faer"), |b| {
            b.iter(|| {
                for (j, col) in p.chunks_exact_mut(nx).enumerate() {
                    col.copy_from_slice(&h[(nu + j) * nz + nu..(nu + j + 1) * nz]);
                }
                let m = MatRef::from_column_major_slice(&cols, nu, nx);
                let dst = MatMut::from_column_major_slice_mut(&mut p, nx, nx);
                triangular::matmul(
                    dst,
                    BlockStructure::TriangularUpper,
                    Accum::Add,
                    m.transpose(),
                    BlockStructure::Rectangular,
                    m,
                    BlockStructure::Rectangular,
                    -1.0,
                    Par::Seq,
                );
                for j in 0..nx {
                    for i in j + 1..nx {
                        p[j * nx + i] = p[i * nx + j];
                    }
                }
                black_box(&p);
            })
        });
        // Cholesky of `H_uu`.
        let huu: Vec<f64> = (0..nu)
            .flat_map(|j| h[j * nz..j * nz + nu].to_vec())
            .collect();
        let mut work = huu.clone();
        group.bench_function(BenchmarkId::new("cholesky", "hand"), |b| {
            b.iter(|| {
                work.copy_from_slice(&huu);
                black_box(dense::cholesky(&mut work, nu, nu, 0.0));
            })
        });
        let mut buffer = MemBuffer::new(cholesky_in_place_scratch::<f64>(
            nu,
            Par::Seq,
            Default::default(),
        ));
        group.bench_function(BenchmarkId::new("cholesky", "faer"), |b| {
            b.iter(|| {
                work.copy_from_slice(&huu);
                let a = MatMut::from_column_major_slice_mut(&mut work, nu, nu);
                let stack = MemStack::new(&mut buffer);
                black_box(
                    cholesky_in_place(a, Default::default(), Par::Seq, stack, Default::default())
                        .is_ok(),
                );
            })
        });
        group.finish();
    }
}

criterion_group!(benches, kernels);
criterion_main!(benches);
