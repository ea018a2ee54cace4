//! A short closed loop for instruction-count profiling of `Mpc::step`
//! (`valgrind --tool=callgrind`): the urban scenario at 100 Hz (dt 0.01 s,
//! N 200, the default grid) on a generated preset, for the first `STEPS`
//! steps. Prints the steps, fallbacks, QP solves and solver iterations, so
//! an instruction count can be divided per step and per iteration, and the
//! median, 99th percentile and largest of the iterations per step.
//!
//! `cargo run --release -p cuegen-mpc --example step_profile -- PRESET STEPS [legs=on|off] [blocking=B] [tol=T] [scenario=S] [solver=clarabel|riccati] [objective=physical|perceived] [mode=rti|sqp|lti|mrp]`
//!
//! for example `valgrind --tool=callgrind --toggle-collect='*Mpc*step*'
//! target/release/examples/step_profile sapphire-space 100`.

use kinematics_gen::{Preset, Variant};
use mpc::{Blocking, Mode, Mpc, Settings, State};
use studies::{percentile, simulate_with, Recorder, Scenario, Step};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let preset: Preset = args
        .get(1)
        .map_or("sapphire-space", String::as_str)
        .parse()
        .expect("a preset name");
    let steps: usize = args.get(2).map_or(100, |s| s.parse().expect("steps"));
    let dt: f64 = std::env::var("DT").map_or(0.01, |s| s.parse().expect("DT"));
    let mut settings = Settings::builder()
        .dt(dt)
        .horizon((2.0 / dt).round() as usize);
    let mut scenario = Scenario::Urban;
    for option in args.iter().skip(3) {
        let (key, value) = option.split_once('=').expect("options are KEY=VALUE");
        settings = match key {
            "legs" => settings.leg_rows(value == "on"),
            "blocking" => settings.blocking(value.parse::<Blocking>().expect("a blocking")),
            "tol" => settings.solver_tolerance(value.parse().expect("a tolerance")),
            "solver" => settings.solver(value.parse().expect("clarabel or riccati")),
            "mode" => settings.mode(match value {
                "rti" => Mode::Rti,
                "sqp" => Mode::Sqp,
                "lti" => Mode::Lti,
                "mrp" => Mode::Mrp,
                _ => panic!("mode is rti, sqp, lti or mrp"),
            }),
            "objective" => settings.objective(value.parse().expect("physical or perceived")),
            "scenario" => {
                scenario = value.parse().expect("a scenario");
                settings
            }
            _ => panic!("unknown option {key}"),
        };
    }
    let settings = settings.build().unwrap();
    let dt = settings.dt();
    let chain = presets::chain(preset.name(), Variant::Exact.name()).expect("a generated preset");
    let mut mpc = Mpc::new(chain, settings).unwrap();
    let reference = scenario.reference(dt).unwrap();
    let samples = &reference.samples()[..steps.min(reference.samples().len())];
    let mut per_step = Vec::with_capacity(samples.len());
    let count = |s: &Step| per_step.push(s.command.solver_iterations());
    let mut observers = (Recorder::new(chain, dt, samples.len()), count);
    let last = simulate_with(
        chain,
        &mut mpc,
        samples,
        &State::neutral(chain.dof()).unwrap(),
        &mut observers,
    );
    let sim = observers.0.finish(last);
    let m = sim.metrics();
    let stats = mpc.stats();
    let f = (m.rmse[..3].iter().map(|e| e * e).sum::<f64>() / 3.0).sqrt();
    per_step.sort_unstable();
    let at = |p| percentile(&per_step, p).unwrap_or(0);
    println!(
        "{preset} {scenario} steps {} fallbacks {} qp_solves {} iterations {} violations {} f_rmse {f:.4} f_hf {:.4} omega_hf {:.5} step_iterations p50/p99/max {}/{}/{}",
        stats.steps,
        stats.fallbacks,
        stats.qp_solves,
        stats.solver_iterations,
        m.limit_violations,
        m.smoothness.f_hf,
        m.smoothness.omega_hf,
        at(0.5),
        at(0.99),
        at(1.0),
    );
}
