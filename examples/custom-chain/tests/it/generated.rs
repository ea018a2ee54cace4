//! The code generated in build.rs agrees bit for bit with the tape of the
//! same TOML file, directly and through `cuegen_runtime::Chain`, and the
//! centripetal term of the turning yaw table appears at the CRP.

use custom_chain_example::rail_hexapod::exact as rail;
use kinematics_gen::RuntimeChain;
use kinematics_gen::{TapeChain, Variant};
use mpc::Chain;

fn rail_hexapod() -> kinematics_gen::ChainDef {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/rail-hexapod.toml");
    kinematics_gen::load_config(std::path::Path::new(path)).unwrap()
}

const Q: [f64; 8] = [0.5, 0.1, -0.1, 0.05, 0.1, -0.2, 0.15, 0.3];
const QD: [f64; 8] = [0.3, 0.2, 0.1, -0.2, 0.3, 0.1, 0.2, 0.5];
const QDD: [f64; 8] = [1.0, -1.0, 0.5, 0.3, -0.4, 0.2, 0.1, -0.3];

#[test]
fn generated_matches_tape() {
    let mut tape = TapeChain::new(&rail_hexapod(), Variant::Exact).unwrap();
    assert_eq!(rail::eval(&Q, &QD, &QDD), tape.eval(&Q, &QD, &QDD));
    // Only the yaw table turning at constant rate w: the CRP sits at
    // r = [0, 0.35, 1.1] in the cabin frame, so the centripetal specific
    // force is -w² r_xy = [0, -0.35 w², 0] (gravity along z).
    let mut qd = [0.0; 8];
    qd[7] = 0.5;
    let o = rail::eval(&[0.0; 8], &qd, &[0.0; 8]);
    let expected = [0.0, -0.35 * 0.25, 9.81];
    for (got, want) in o.f_crp.iter().zip(expected) {
        assert!((got - want).abs() < 1e-15, "{:?}", o.f_crp);
    }
}

#[test]
fn generated_chain_matches_the_runtime_chain() {
    let tape = RuntimeChain::new(&rail_hexapod(), Variant::Exact).unwrap();
    for (generated, taped) in [
        (&rail::CHAIN as &dyn Chain, &tape as &dyn Chain),
        (rail::CHAIN.mrp().unwrap(), tape.mrp().unwrap()),
    ] {
        assert_eq!(generated.dof_names(), taped.dof_names());
        assert_eq!(generated.limits(), taped.limits());
        assert_eq!(generated.jacobian_rows(), taped.jacobian_rows());
        assert_eq!(generated.jacobian_cols(), taped.jacobian_cols());
        let nnz = generated.jacobian_rows().len();
        let (mut y, mut jac) = ([0.0; 6], vec![0.0; nnz]);
        let (mut y_tape, mut jac_tape) = ([0.0; 6], vec![0.0; nnz]);
        generated.eval_with_jacobian(&Q, &QD, &QDD, &mut y, &mut jac);
        taped.eval_with_jacobian(&Q, &QD, &QDD, &mut y_tape, &mut jac_tape);
        assert_eq!((y, jac), (y_tape, jac_tape));
        assert_eq!(
            generated.outputs(&Q, &QD, &QDD),
            taped.outputs(&Q, &QD, &QDD)
        );
    }
}

/// The DoF roles stated in code for the washout are those the
/// definition's stages give.
#[test]
fn stated_layout_is_the_definitions() {
    assert_eq!(
        custom_chain_example::layout(),
        rail_hexapod().layout().unwrap()
    );
}
