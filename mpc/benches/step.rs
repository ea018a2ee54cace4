//! Time of one `Mpc::step` (RTI, dt = 0.05 s) for N ∈ {20, 40, 80} on the
//! default growing grid and N = 40 on the uniform one, in closed loop on the
//! urban scenario (cycled), for the hand-written test hexapod (dense
//! finite-difference Jacobian, 37 output evaluations per stage) and for the
//! generated hexapod and Sapphire Space (analytic sparse Jacobians), the
//! workload of `cuegen bench`'s MPC table. Run: `cargo bench -p cuegen-mpc
//! --bench step`.

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use mpc::{Blocking, Chain, Mpc, Settings, State};
use studies::Scenario;

const DT: f64 = 0.05;

fn bench_chain<C: Chain>(c: &mut Criterion, name: &str, chain: impl Fn() -> C) {
    let refs = Scenario::Urban.reference(DT).unwrap().samples().to_vec();
    let mut group = c.benchmark_group(format!("step/{name}"));
    for (horizon, blocking) in [
        (20, Blocking::default()),
        (40, Blocking::default()),
        (80, Blocking::default()),
        (40, Blocking::Uniform),
    ] {
        let label = format!("{horizon}/{blocking:?}");
        let settings = Settings::builder()
            .horizon(horizon)
            .dt(DT)
            .blocking(blocking)
            .build()
            .unwrap();
        let mut mpc = Mpc::new(chain(), settings).unwrap();
        let n = mpc.chain().dof();
        let mut state = State::neutral(n).unwrap();
        let mut k = 0;
        group.bench_function(BenchmarkId::from_parameter(label), |b| {
            b.iter(|| {
                let cmd = mpc.step(&state, &refs[k % refs.len()..]);
                state = common::advance(&state, cmd.qdd(), DT);
                k += 1;
            })
        });
    }
    group.finish();
}

fn steps(c: &mut Criterion) {
    bench_chain(c, "test_hexapod", common::Hexapod::crp);
    bench_chain(c, "generated_hexapod", || &presets::hexapod::exact::CHAIN);
    bench_chain(c, "generated_sapphire_space", || {
        &presets::sapphire_space::exact::CHAIN
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30);
    targets = steps
}
criterion_main!(benches);
