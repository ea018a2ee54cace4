//! The horizon/step trade-off of the crate docs: 20 s closed-loop runs of
//! the test hexapod on a 1 m/s² longitudinal step and a 2 m/s², 0.5 rad/s
//! lateral sine, for several (dt, N) on the uniform and the growing grid,
//! with the washout baseline. Prints a table. Run: `cargo bench -p cuegen-mpc --bench horizon`.

#[path = "../tests/common/mod.rs"]
mod common;

use common::{lateral_sine, longitudinal_step, reference, Hexapod};
use mpc::{Blocking, MotionCueing, Mpc, Settings, State};
use studies::{simulate, Metrics};
use washout::{Washout, WashoutSettings};

fn run(cueing: &mut dyn MotionCueing, dt: f64, f: &dyn Fn(f64) -> [f64; 6]) -> Metrics {
    let refs = reference((20.0 / dt).round() as usize, dt, f);
    simulate(&Hexapod::crp(), cueing, &refs, &State::neutral(6).unwrap()).metrics()
}

fn main() {
    let step = longitudinal_step(1.0, 0.5);
    let sine = lateral_sine(2.0, 0.5);
    println!("| dt (s) | N | grid (stages) | preview (s) | step f_x RMSE | sine f_y RMSE | step time p50 (ms) | iterations |");
    println!("|---|---|---|---|---|---|---|---|");
    let cases = [(0.05, 20), (0.05, 40), (0.05, 60), (0.1, 20), (0.02, 100)];
    for ((dt, n), blocking) in cases
        .into_iter()
        .flat_map(|c| [(c, Blocking::Uniform), (c, Blocking::default())])
    {
        let settings = Settings::builder()
            .dt(dt)
            .horizon(n)
            .blocking(blocking.clone())
            .build()
            .unwrap();
        let stages = settings.blocks().len();
        let new = || Mpc::new(Hexapod::crp(), settings.clone()).unwrap();
        let (a, b) = (run(&mut new(), dt, &step), run(&mut new(), dt, &sine));
        println!(
            "| {dt} | {n} | {blocking:?} ({stages}) | {:.0} | {:.3} | {:.2} | {:.2} | {:.1} |",
            dt * n as f64,
            a.rmse[0],
            b.rmse[1],
            b.step_time_p50.as_secs_f64() * 1e3,
            b.solver_iterations_mean
        );
    }
    let washout = || {
        Washout::new(
            &Hexapod::crp(),
            &common::layout(),
            WashoutSettings::default(),
        )
        .unwrap()
    };
    let (a, b) = (
        run(&mut washout(), 0.05, &step),
        run(&mut washout(), 0.05, &sine),
    );
    println!(
        "| washout | | | | {:.3} | {:.2} | | |",
        a.rmse[0], b.rmse[1]
    );
}
