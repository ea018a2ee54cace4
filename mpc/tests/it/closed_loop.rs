//! Closed-loop behaviour on synthetic references (12 s at the default
//! dt = 0.05 s, N = 40): tilt coordination, limits, tracking bounds, and the
//! comparison with the washout baseline and the MRP-only mode.
//!
//! RMSE bounds are the values measured on this machine (printed by each
//! test) plus about 12 %, so floating-point differences between platforms
//! pass, while a regression that matters (losing tilt coordination puts
//! the f_x RMSE of the step near 0.7) fails.

use crate::common;

use common::{lateral_sine, longitudinal_step, reference, Hexapod, G};
use mpc::{Mode, Mpc, Settings, State};
use studies::{simulate, Simulation};
use washout::{Washout, WashoutSettings};

const DT: f64 = 0.05;
const STEPS: usize = 240;

fn run_mpc(mode: Mode, refs: &[[f64; 6]]) -> Simulation {
    let chain = Hexapod::crp();
    let mut mpc = Mpc::new(&chain, Settings::builder().mode(mode).build().unwrap()).unwrap();
    simulate(&chain, &mut mpc, refs, &State::neutral(6).unwrap())
}

fn run_washout(refs: &[[f64; 6]]) -> Simulation {
    let chain = Hexapod::crp();
    let mut washout = Washout::new(&chain, &common::layout(), WashoutSettings::default()).unwrap();
    simulate(&chain, &mut washout, refs, &State::neutral(6).unwrap())
}

/// Largest false roll/pitch rate `|ω − ω_ref|` of a run.
fn max_false_tilt_rate(sim: &Simulation) -> f64 {
    sim.records()
        .iter()
        .flat_map(|r| [3, 4].map(|a| (r.y[a] - r.y_ref[a]).abs()))
        .fold(0.0, f64::max)
}

fn force_rmse(sim: &Simulation) -> f64 {
    let m = sim.metrics();
    (m.rmse[0].powi(2) + m.rmse[1].powi(2) + m.rmse[2].powi(2)).sqrt()
}

fn assert_safe(sim: &Simulation, what: &str) {
    let m = sim.metrics();
    assert_eq!(m.limit_violations, 0, "{what}");
    assert_eq!(m.fallbacks, 0, "{what}");
    assert!(
        m.workspace_use.iter().all(|&u| u <= 1.0),
        "{what}: {:?}",
        m.workspace_use
    );
}

/// A sustained 1 m/s² longitudinal step is rendered by pitching nose-up
/// (θ < 0, toward −asin(1/g)), with the false pitch rate at most the
/// 3°/s threshold (1 % allowance for the linearisation of ω), and RTI
/// tracks f_x better than the washout filter and with a smaller peak
/// error at the head than MRP-only planning.
#[test]
fn longitudinal_step_tilts_back() {
    let refs = reference(STEPS, DT, longitudinal_step(1.0, 0.5));
    let rti = run_mpc(Mode::Rti, &refs);
    assert_safe(&rti, "rti");
    let theta_end = rti.final_state().q()[4];
    let theta_star = -(1.0 / G).asin();
    println!("theta_end {theta_end:.5} (tilt coordination {theta_star:.5})");
    // 0.003 rad of pitch is 0.03 m/s² of f_x: the remaining tracking error.
    assert!((theta_end - theta_star).abs() < 3e-3, "{theta_end}");
    let rate = max_false_tilt_rate(&rti);
    println!("max false tilt rate {rate:.6}");
    assert!(rate <= 3f64.to_radians() * 1.01, "{rate}");

    // Measured 0.114 (lti 0.117); 0.100 before the jerk and error-rate
    // terms, which trade the sharpest step response for cues without
    // chatter at 100 Hz (docs/RESULTS.md).
    let m = rti.metrics();
    println!("rti rmse {:?}", m.rmse);
    assert!(m.rmse[0] < 0.125, "{:?}", m.rmse);
    let lti = run_mpc(Mode::Lti, &refs);
    assert_safe(&lti, "lti");
    println!("lti rmse {:?}", lti.metrics().rmse);
    assert!(lti.metrics().rmse[0] < 0.128);

    let washout = run_washout(&refs);
    let mrp = run_mpc(Mode::Mrp, &refs);
    assert_safe(&mrp, "mrp");
    assert_eq!(washout.metrics().limit_violations, 0);
    println!(
        "f rmse: rti {:.4} washout {:.4} mrp {:.4}",
        force_rmse(&rti),
        force_rmse(&washout),
        force_rmse(&mrp)
    );
    assert!(force_rmse(&rti) < force_rmse(&washout));
    // MRP-only planning ignores ω̇ × r of the head 1.4 m above the MRP:
    // pitching into the tilt kicks f_x at the head the wrong way, and the
    // MRP plan does not see it (peak error 0.81 against 0.34 m/s²; RMSE of
    // the specific force 0.128 against 0.123).
    let peak = |s: &Simulation| {
        s.records()
            .iter()
            .map(|r| (r.y[0] - r.y_ref[0]).abs())
            .fold(0.0, f64::max)
    };
    println!(
        "peak f_x error: rti {:.4} mrp {:.4}",
        peak(&rti),
        peak(&mrp)
    );
    assert!(peak(&rti) < 0.6 * peak(&mrp));
    assert!(force_rmse(&rti) < force_rmse(&mrp));
}

/// A 2 m/s² lateral sine at 0.5 rad/s: roll follows the lateral force
/// (correlation > 0.85, measured 0.91), the limits hold, and RTI beats
/// the washout filter on specific-force RMSE.
#[test]
fn lateral_sine_rolls_with_force() {
    let refs = reference(STEPS, DT, lateral_sine(2.0, 0.5));
    let rti = run_mpc(Mode::Rti, &refs);
    assert_safe(&rti, "rti");
    let (phi, f_ref): (Vec<f64>, Vec<f64>) =
        rti.records().iter().map(|r| (r.q[3], r.y_ref[1])).unzip();
    let corr = pearson(&phi, &f_ref);
    println!("corr(phi, f_y,ref) {corr:.4}");
    assert!(corr > 0.85, "{corr}");
    let m = rti.metrics();
    println!("rti rmse {:?}", m.rmse);
    assert!(m.rmse[1] < 0.72, "{:?}", m.rmse);
    assert!(max_false_tilt_rate(&rti) <= 3f64.to_radians() * 1.01);
    let washout = run_washout(&refs);
    println!(
        "f rmse: rti {:.4} washout {:.4}",
        force_rmse(&rti),
        force_rmse(&washout)
    );
    assert!(force_rmse(&rti) < force_rmse(&washout));
}

fn pearson(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
    cov / (va * vb).sqrt()
}
