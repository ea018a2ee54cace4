//! The chain hot path allocates nothing: generated code (through
//! their `cuegen_runtime::Chain` implementations) and tape chains, after
//! set-up.
use kinematics_gen::{Preset, TapeChain, Variant};

#[global_allocator]
static ALLOCATOR: testkit::CountingAllocator = testkit::CountingAllocator;

/// Allocations made by `f` on this thread.
fn allocations_during(f: impl FnOnce()) -> usize {
    testkit::allocations(f).0
}

#[test]
fn chain_evaluation_allocates_nothing() {
    let seen = allocations_during(|| {
        std::hint::black_box(vec![1u8; 64]);
    });
    assert!(seen >= 1, "the counter sees allocations");
    for &preset in Preset::ALL {
        for &variant in Variant::ALL {
            let generated =
                presets::chain(preset.name(), variant.name()).expect("a generated preset");
            let mut tape = TapeChain::new(&preset.chain(), variant).unwrap();
            let n = generated.dof();
            let (q, qd, qdd) = (vec![0.1; n], vec![0.2; n], vec![0.3; n]);
            let mut y = [0.0; 6];
            let mut jac = vec![0.0; generated.jacobian_rows().len()];
            let mut mrp_jac = vec![0.0; generated.mrp().unwrap().jacobian_rows().len()];
            let mut tape_jac = vec![0.0; tape.pattern().nnz()];
            let count = allocations_during(|| {
                for _ in 0..100 {
                    generated.eval(&q, &qd, &qdd, &mut y);
                    generated.eval_with_jacobian(&q, &qd, &qdd, &mut y, &mut jac);
                    generated.mrp().unwrap().eval_with_jacobian(
                        &q,
                        &qd,
                        &qdd,
                        &mut y,
                        &mut mrp_jac,
                    );
                    std::hint::black_box(generated.outputs(&q, &qd, &qdd));
                    tape.eval_with_jacobian(&q, &qd, &qdd, &mut y, &mut tape_jac);
                    std::hint::black_box(tape.eval(&q, &qd, &qdd));
                }
            });
            assert_eq!(count, 0, "{preset} {variant}: {count} allocations");
            assert!(y.iter().all(|v| v.is_finite()));
        }
    }
}
