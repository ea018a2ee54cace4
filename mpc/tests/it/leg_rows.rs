//! The legs in the QP: in closed loop on every scenario, on moog-class and
//! Sapphire Space, with the DoF boxes kept (`box`) and dropped (`legs`), no
//! leg leaves its stroke or exceeds its speed at any sample or between
//! samples, checked on the hand-written inverse kinematics of the geometry
//! (not the generated leg functions the MPC uses), and the plans rarely need
//! the safety fallback; the same for random and extreme references.

use kinematics_gen::{HexapodGeometry, HexapodLimits, Preset, RuntimeChain, Variant};
use mpc::{integrate, Chain, Mpc, Settings, State};
use proptest::prelude::*;
use studies::{simulate, Scenario, Simulation};

/// Points per step of the independent check.
const SUBSTEPS: usize = 20;

/// The hexapod's DoFs `x_h … psi` in `chain`'s order.
fn hexapod_dofs(chain: &dyn Chain) -> [usize; 6] {
    ["x_h", "y_h", "z_h", "phi", "theta", "psi"].map(|name| {
        chain
            .dof_names()
            .iter()
            .position(|n| *n == name)
            .expect("a hexapod DoF")
    })
}

/// Shortest and longest leg over the run, at `SUBSTEPS` points of every
/// step (exact integration of the recorded commands), by the geometry's own
/// inverse kinematics.
fn leg_extremes(geometry: &HexapodGeometry, chain: &dyn Chain, sim: &Simulation) -> (f64, f64) {
    let dofs = hexapod_dofs(chain);
    let (mut shortest, mut longest) = (f64::INFINITY, f64::NEG_INFINITY);
    for r in sim.records() {
        for j in 0..=SUBSTEPS {
            let tau = sim.dt() * j as f64 / SUBSTEPS as f64;
            let pose = dofs.map(|i| integrate(r.q[i], r.qd[i], r.qdd[i], tau).0);
            for l in geometry.leg_lengths(&pose) {
                shortest = shortest.min(l);
                longest = longest.max(l);
            }
        }
    }
    (shortest, longest)
}

/// The preset's chain in `mode`: the generated one for `box`, the tape of
/// the same configuration with `hexapod_limits = "legs"` otherwise.
fn chain(preset: Preset, mode: HexapodLimits) -> Box<dyn Chain> {
    match mode {
        HexapodLimits::Box => Box::new(
            presets::chain(preset.name(), Variant::Exact.name()).expect("a generated preset"),
        ),
        HexapodLimits::Legs => {
            let def = preset.chain().with_hexapod_limits(mode).unwrap();
            Box::new(RuntimeChain::new(&def, Variant::Exact).unwrap())
        }
    }
}

/// Runs the MPC with leg rows and checks the legs independently; returns
/// the fallbacks.
fn run_and_check(preset: Preset, mode: HexapodLimits, reference: &[[f64; 6]], what: &str) -> usize {
    let chain = chain(preset, mode);
    let geometry = preset.chain().hexapod_geometry().unwrap().clone();
    let settings = Settings::builder().build().unwrap();
    let mut mpc = Mpc::new(&*chain, settings).unwrap();
    let neutral = State::neutral(chain.dof()).unwrap();
    let sim = simulate(&*chain, &mut mpc, reference, &neutral);
    let m = sim.metrics();
    let (shortest, longest) = leg_extremes(&geometry, &*chain, &sim);
    let stroke = geometry.leg_length;
    let use_ = m.max_leg_use.unwrap();
    let dofs = hexapod_dofs(&*chain);
    println!(
        "{} {mode:?} {what}: legs {shortest:.4}..{longest:.4} m (stroke {}..{}), max use {:.3}, hexapod box use {:.3}, {} fallbacks, f RMSE {:.3} {:.3} {:.3}",
        preset.name(),
        stroke.min,
        stroke.max,
        use_.iter().fold(0.0f64, |a, &b| a.max(b)),
        dofs.iter().map(|&i| m.workspace_use[i]).fold(0.0f64, f64::max),
        m.fallbacks,
        m.rmse[0],
        m.rmse[1],
        m.rmse[2],
    );
    assert!(
        shortest >= stroke.min && longest <= stroke.max,
        "{what}: {shortest} .. {longest}"
    );
    assert_eq!(m.limit_violations, 0, "{what}");
    assert!(use_.iter().all(|&u| u <= 1.0), "{what}: {use_:?}");
    // The recorded lengths are the independent ones at the samples.
    for (r, l) in sim.records().iter().zip(sim.legs().unwrap()) {
        let exact = geometry.leg_lengths(&dofs.map(|i| r.q[i]));
        for (a, b) in l.length.iter().zip(exact) {
            assert!((a - b).abs() < 1e-12, "{what}: {a} vs {b}");
        }
    }
    m.fallbacks
}

/// Every scenario, both presets (a test each, so that they run side by
/// side), both limits modes. Fallbacks over all five scenarios (1,960
/// steps at 20 Hz), bounded at the measured counts: none on moog-class
/// (51–56 per run without leg rows), one (box) and two (legs) on Sapphire
/// Space, where braking from the urban drive's and the braking manoeuvre's
/// far poses meets a leg the plan had kept inside.
fn legs_stay_inside_on_every_scenario(preset: Preset) {
    for mode in [HexapodLimits::Box, HexapodLimits::Legs] {
        let mut fallbacks = 0;
        for scenario in Scenario::ALL {
            let reference = scenario.reference(0.05).unwrap();
            fallbacks += run_and_check(preset, mode, reference.samples(), scenario.name());
        }
        println!(
            "{} {mode:?}: {fallbacks} fallbacks on all scenarios",
            preset.name()
        );
        let bound = match (preset, mode) {
            (Preset::SapphireSpace, HexapodLimits::Box) => 1,
            (Preset::SapphireSpace, HexapodLimits::Legs) => 2,
            _ => 0,
        };
        assert!(
            fallbacks <= bound,
            "{} {mode:?}: {fallbacks}",
            preset.name()
        );
    }
}

#[test]
fn legs_stay_inside_on_every_scenario_moog_class() {
    legs_stay_inside_on_every_scenario(Preset::MoogClass);
}

#[test]
fn legs_stay_inside_on_every_scenario_sapphire_space() {
    legs_stay_inside_on_every_scenario(Preset::SapphireSpace);
}

const G: f64 = 9.81;

/// Random and extreme references: steps, sines, square waves and spikes
/// of up to ±15 m/s² and ±2 rad/s on every channel.
fn reference() -> impl Strategy<Value = Vec<[f64; 6]>> {
    prop::collection::vec(
        (0..6usize, -1.0..1.0f64, 0.2..6.0f64, 0..4u8, any::<bool>()),
        1..5,
    )
    .prop_map(|segments| {
        (0..100)
            .map(|k| {
                let t = k as f64 * 0.05;
                let mut row = [0.0, 0.0, G, 0.0, 0.0, 0.0];
                for &(c, a, f, shape, extreme) in &segments {
                    let scale = if c < 3 { 15.0 } else { 2.0 };
                    let amp = scale * if extreme { a.signum() } else { a };
                    row[c] += match shape {
                        0 => amp,
                        1 => amp * (f * t).sin(),
                        2 => amp * (f * t).sin().signum(),
                        _ if k % 7 == 3 => amp,
                        _ => 0.0,
                    };
                }
                row
            })
            .collect()
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, ..ProptestConfig::default() })]

    #[test]
    fn legs_stay_inside_for_any_reference(
        refs in reference(),
        legs_mode in any::<bool>(),
    ) {
        let mode = if legs_mode { HexapodLimits::Legs } else { HexapodLimits::Box };
        run_and_check(Preset::MoogClass, mode, &refs, "random");
    }
}

/// `hexapod_limits = "legs"` reaches the generated module (its
/// `HEXAPOD_LIMITS` and `Legs::hexapod_limits`) and the tape chain, and an
/// MPC without leg rows refuses such a chain (its hexapod has no position
/// limits left in the QP).
#[test]
fn legs_mode_reaches_generated_and_tape_chains() {
    let def = Preset::MoogClass
        .chain()
        .with_hexapod_limits(HexapodLimits::Legs)
        .unwrap();
    let src = kinematics_gen::generate_source(&def, Variant::Exact).unwrap();
    assert!(src.contains(
        "pub const HEXAPOD_LIMITS: ::cuegen_runtime::HexapodLimits = ::cuegen_runtime::HexapodLimits::Legs;"
    ));
    let boxed =
        kinematics_gen::generate_source(&Preset::MoogClass.chain(), Variant::Exact).unwrap();
    assert!(boxed.contains("::cuegen_runtime::HexapodLimits::Box;"));
    let generated = presets::chain(Preset::MoogClass.name(), Variant::Exact.name())
        .expect("a generated preset");
    assert_eq!(
        generated.legs().unwrap().hexapod_limits(),
        HexapodLimits::Box
    );
    let tape = RuntimeChain::new(&def, Variant::Exact).unwrap();
    assert_eq!(tape.legs().unwrap().hexapod_limits(), HexapodLimits::Legs);
    let off = Settings::builder().leg_rows(false).build().unwrap();
    assert!(matches!(
        Mpc::new(&tape, off.clone()),
        Err(mpc::Error::InvalidSetting {
            field: "leg_rows",
            ..
        })
    ));
    assert!(Mpc::new(generated, off).is_ok());
}
