//! `Tape::eval` allocates nothing: counted by a global allocator that
//! tallies the allocations of the current thread (so tests running in
//! other threads do not interfere).

use codegen::{Function, Graph, JacobianMode};

#[global_allocator]
static ALLOCATOR: testkit::CountingAllocator = testkit::CountingAllocator;

#[test]
fn eval_does_not_allocate() {
    let g = Graph::new();
    let q = g.vars("q", 3);
    // Every kind of instruction: sin_cos, powers, division, the other unary
    // operations, subtraction and literals.
    let y = [
        q[0].sin() * q[1].cos() + q[0].cos(),
        (q[1] * q[1] + 1.0).sqrt() / q[2].powi(-3),
        q[2].tan().exp() - (q[0] * q[0] + 0.5).ln() * q[1].abs(),
        q[0].powi(5) * 2.5,
    ];
    let jac = g.jacobian(&y, &q, JacobianMode::Auto);
    let mut tape = Function::new(&g, "f")
        .input("q", &q)
        .output("y", &y)
        .output("jac", jac.values())
        .to_tape()
        .unwrap();
    let input = [0.4, -1.3, 0.8];
    let mut output = vec![0.0; tape.n_outputs()];
    let mut short = [0.0; 1];

    let (count, ()) = testkit::allocations(|| {
        for k in 0..100 {
            let x = [input[0] + 0.01 * f64::from(k), input[1], input[2]];
            tape.eval(&x, &mut output).unwrap();
            assert!(tape.eval(&x, &mut short).is_err());
        }
    });
    assert_eq!(count, 0);
    assert!(output.iter().all(|v| v.is_finite()));
    // The counter works.
    assert_eq!(testkit::allocations(|| vec![1.0]).0, 1);
}
