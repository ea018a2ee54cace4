//! Criterion benches of the chain hot path: `eval_y` and
//! `eval_with_jacobian` of the generated presets (called through
//! their `cuegen_runtime::Chain` implementation, i.e. through a trait
//! object, as from another
//! translation unit) and of the tape interpreter, and `eval_legs` (leg
//! lengths, velocities, accelerations and `∂l/∂q`) of every preset with a
//! hexapod geometry, generated and on the tape.
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use kinematics_gen::{Preset, TapeChain, Variant};
use mpc::LegOutputs;

/// 64 seeded states (q in [-0.5, 0.5], qd in [-1, 1], qdd in [-2, 2], like
/// the CasADi peer harness), cycled so that no call repeats its input.
fn states(n: usize) -> Vec<[Vec<f64>; 3]> {
    let mut rng = testkit::SplitMix64::new(0x1234);
    let mut unit = move || rng.unit();
    (0..64)
        .map(|_| {
            let q = (0..n).map(|_| unit() - 0.5).collect();
            let qd = (0..n).map(|_| 2.0 * unit() - 1.0).collect();
            let qdd = (0..n).map(|_| 4.0 * unit() - 2.0).collect();
            [q, qd, qdd]
        })
        .collect()
}

fn bench_eval(c: &mut Criterion) {
    let mut group = c.benchmark_group("eval_with_jacobian");
    for &preset in Preset::ALL {
        for &variant in Variant::ALL {
            let chain = presets::chain(preset.name(), variant.name()).expect("a generated preset");
            let xs = states(chain.dof());
            let mut y = [0.0; 6];
            let mut jac = vec![0.0; chain.jacobian_rows().len()];
            let id = BenchmarkId::new(format!("generated/{preset}"), variant);
            let mut k = 0;
            group.bench_function(id, |b| {
                b.iter(|| {
                    let [q, qd, qdd] = &xs[k % 64];
                    k += 1;
                    chain.eval_with_jacobian(q, qd, qdd, &mut y, &mut jac);
                    jac[0] + y[0]
                })
            });
        }
        let mut tape = TapeChain::new(&preset.chain(), Variant::Exact).expect("preset compiles");
        let xs = states(tape.chain().dofs().len());
        let mut y = [0.0; 6];
        let mut jac = vec![0.0; tape.pattern().nnz()];
        let mut k = 0;
        group.bench_function(BenchmarkId::new(format!("tape/{preset}"), "exact"), |b| {
            b.iter(|| {
                let [q, qd, qdd] = &xs[k % 64];
                k += 1;
                tape.eval_with_jacobian(q, qd, qdd, &mut y, &mut jac);
                jac[0] + y[0]
            })
        });
    }
    group.finish();
    let mut group = c.benchmark_group("eval_y");
    for &preset in Preset::ALL {
        let chain =
            presets::chain(preset.name(), Variant::Exact.name()).expect("a generated preset");
        let xs = states(chain.dof());
        let mut y = [0.0; 6];
        let mut k = 0;
        group.bench_function(BenchmarkId::new("generated", preset), |b| {
            b.iter(|| {
                let [q, qd, qdd] = &xs[k % 64];
                k += 1;
                chain.eval(q, qd, qdd, &mut y);
                y[0]
            })
        });
    }
    group.finish();
}

/// `eval_legs` of the exact variant of every preset with a geometry: the
/// generated code (through `cuegen_runtime::Legs`) and the tape.
fn bench_legs(c: &mut Criterion) {
    let mut group = c.benchmark_group("eval_legs");
    for &preset in Preset::ALL {
        let chain =
            presets::chain(preset.name(), Variant::Exact.name()).expect("a generated preset");
        let Some(legs) = chain.legs() else { continue };
        let xs = states(chain.dof());
        let mut out = LegOutputs::default();
        let mut jac = vec![0.0; legs.leg_jacobian_rows().len()];
        let mut k = 0;
        group.bench_function(BenchmarkId::new("generated", preset), |b| {
            b.iter(|| {
                let [q, qd, qdd] = &xs[k % 64];
                k += 1;
                legs.eval_legs(q, qd, qdd, &mut out, &mut jac);
                jac[0] + out.acceleration[0]
            })
        });
        let mut tape = TapeChain::new(&preset.chain(), Variant::Exact).expect("preset compiles");
        let [q, qd, qdd] = &xs[0];
        assert!(
            tape.eval_legs(q, qd, qdd, &mut out, &mut jac),
            "{preset}: tape legs"
        );
        let mut k = 0;
        group.bench_function(BenchmarkId::new("tape", preset), |b| {
            b.iter(|| {
                let [q, qd, qdd] = &xs[k % 64];
                k += 1;
                tape.eval_legs(q, qd, qdd, &mut out, &mut jac);
                jac[0] + out.acceleration[0]
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_eval, bench_legs);
criterion_main!(benches);
