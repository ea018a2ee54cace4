//! What the leg rows cost and gain, for docs/RESULTS.md:
//!
//! 1. the box-only MPC (no leg rows, and its safety check blind to the
//!    legs) re-run through the leg functions: the fraction of samples with
//!    a leg past its stroke (at the samples and at 16 points per step) and
//!    the largest overshoot, per scenario;
//! 2. the cueing (f RMSE) with leg rows, DoF boxes kept and dropped;
//! 3. step times with and without leg rows at 20 Hz (dt 0.05 s, N 40) and
//!    100 Hz (dt 0.01 s, N 200) on the slalom.
//!
//! `cargo run --release -p cuegen-mpc --example leg_rows`

use kinematics_gen::{HexapodLimits, Preset, RuntimeChain, Variant};
use mpc::{integrate, Chain, LegOutputs, Limits, Mpc, Outputs, Settings, State};
use studies::{simulate, Scenario};

/// A chain without its legs: the MPC neither plans nor checks them.
struct Blind<'a>(&'a dyn Chain);

impl Chain for Blind<'_> {
    fn dof(&self) -> usize {
        self.0.dof()
    }
    fn dof_names(&self) -> &[&str] {
        self.0.dof_names()
    }
    fn limits(&self) -> &Limits {
        self.0.limits()
    }
    fn jacobian_rows(&self) -> &[usize] {
        self.0.jacobian_rows()
    }
    fn jacobian_cols(&self) -> &[usize] {
        self.0.jacobian_cols()
    }
    fn eval(&self, q: &[f64], qd: &[f64], qdd: &[f64], y: &mut [f64; 6]) {
        self.0.eval(q, qd, qdd, y)
    }
    fn eval_with_jacobian(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        y: &mut [f64; 6],
        jac: &mut [f64],
    ) {
        self.0.eval_with_jacobian(q, qd, qdd, y, jac)
    }
    fn outputs(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Option<Outputs> {
        self.0.outputs(q, qd, qdd)
    }
}

const PRESETS: [Preset; 2] = [Preset::MoogClass, Preset::SapphireSpace];

fn main() {
    println!("## Box-only MPC through the legs (dt 0.05 s, N 40)\n");
    println!("| preset | scenario | samples past stroke | incl. between samples | max overshoot (m) | stroke (m) |");
    println!("|---|---|---|---|---|---|");
    for preset in PRESETS {
        let chain =
            presets::chain(preset.name(), Variant::Exact.name()).expect("a generated preset");
        let legs = chain.legs().unwrap();
        let l = *legs.leg_limits();
        let mut jac = vec![0.0; legs.leg_jacobian_rows().len()];
        let mut out = LegOutputs::default();
        for scenario in Scenario::ALL {
            let blind = Blind(chain);
            let settings = Settings::builder().leg_rows(false).build().unwrap();
            let mut mpc = Mpc::new(&blind, settings).unwrap();
            let reference = scenario.reference(0.05).unwrap();
            let n = chain.dof();
            let sim = simulate(
                &blind,
                &mut mpc,
                reference.samples(),
                &State::neutral(n).unwrap(),
            );
            let (mut at, mut between, mut over) = (0, 0, 0.0f64);
            for r in sim.records() {
                let mut past = [false; 2];
                for j in 0..=16 {
                    let tau = 0.05 * j as f64 / 16.0;
                    let (q, qd): (Vec<f64>, Vec<f64>) = (0..n)
                        .map(|i| integrate(r.q[i], r.qd[i], r.qdd[i], tau))
                        .unzip();
                    legs.eval_legs(&q, &qd, &r.qdd, &mut out, &mut jac);
                    let excess = out
                        .length
                        .iter()
                        .map(|&x| (x - l.length_max).max(l.length_min - x))
                        .fold(f64::NEG_INFINITY, f64::max);
                    over = over.max(excess);
                    if excess > 0.0 {
                        past[usize::from(j > 0)] = true;
                    }
                }
                at += usize::from(past[0]);
                between += usize::from(past[0] || past[1]);
            }
            let steps = sim.records().len() as f64;
            println!(
                "| {} | {} | {:.0} % | {:.0} % | {:.3} | {:.3} |",
                preset.name(),
                scenario.name(),
                100.0 * at as f64 / steps,
                100.0 * between as f64 / steps,
                over.max(0.0),
                l.length_max - l.length_min
            );
        }
    }

    println!("\n## Cueing with leg rows (dt 0.05 s, N 40): f RMSE (m/s²) x / y / z, fallbacks\n");
    println!("| preset | scenario | box limits | legs limits |");
    println!("|---|---|---|---|");
    for preset in PRESETS {
        let boxed =
            presets::chain(preset.name(), Variant::Exact.name()).expect("a generated preset");
        let def = preset
            .chain()
            .with_hexapod_limits(HexapodLimits::Legs)
            .unwrap();
        let legs = RuntimeChain::new(&def, Variant::Exact).unwrap();
        for scenario in Scenario::ALL {
            let reference = scenario.reference(0.05).unwrap();
            let cells: Vec<String> = [boxed, &legs as &dyn Chain]
                .into_iter()
                .map(|chain| {
                    let mut mpc = Mpc::new(chain, Settings::default()).unwrap();
                    let neutral = State::neutral(chain.dof()).unwrap();
                    let m = simulate(chain, &mut mpc, reference.samples(), &neutral).metrics();
                    format!(
                        "{:.3} / {:.3} / {:.3}, {}",
                        m.rmse[0], m.rmse[1], m.rmse[2], m.fallbacks
                    )
                })
                .collect();
            println!(
                "| {} | {} | {} | {} |",
                preset.name(),
                scenario.name(),
                cells[0],
                cells[1]
            );
        }
    }

    println!("\n## Step time on the slalom (generated chains, box limits)\n");
    println!("| preset | dt (s) | N | leg rows | p50 (ms) | p99 (ms) | max (ms) | fallbacks |");
    println!("|---|---|---|---|---|---|---|---|");
    for preset in PRESETS {
        let chain =
            presets::chain(preset.name(), Variant::Exact.name()).expect("a generated preset");
        for (dt, horizon) in [(0.05, 40), (0.01, 200)] {
            let reference = Scenario::Slalom.reference(dt).unwrap();
            for rows in [false, true] {
                let settings = Settings::builder()
                    .dt(dt)
                    .horizon(horizon)
                    .leg_rows(rows)
                    .build()
                    .unwrap();
                let mut mpc = Mpc::new(chain, settings).unwrap();
                let neutral = State::neutral(chain.dof()).unwrap();
                let m = simulate(chain, &mut mpc, reference.samples(), &neutral).metrics();
                let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
                println!(
                    "| {} | {dt} | {horizon} | {} | {:.2} | {:.2} | {:.2} | {} |",
                    preset.name(),
                    if rows { "on" } else { "off" },
                    ms(m.step_time_p50),
                    ms(m.step_time_p99),
                    ms(m.step_time_max),
                    m.fallbacks
                );
            }
        }
    }
}
