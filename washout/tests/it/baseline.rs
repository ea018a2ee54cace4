//! The classical washout baseline: DoF roles from the stages, the
//! complementary splits, the committed global tunings (no fallback, no
//! violation, inside 95 % of every range on every preset and built-in
//! scenario), the `[washout]` table and the tuning itself.

use std::path::Path;

use crate::common::REST;
use crate::{global_washout, tape_washout};

/// The closed loop of `preset`'s exact chain under its global washout
/// tuning at step `dt`, from neutral along `reference`.
fn global_run(preset: Preset, reference: &studies::Reference, dt: f64) -> studies::Simulation {
    let plant = presets::chain(preset.name(), Variant::Exact.name()).expect("a generated preset");
    let layout = preset.chain().layout().unwrap();
    let mut w = Washout::new(plant, &layout, global_washout(preset, dt)).unwrap();
    simulate(
        plant,
        &mut w,
        reference.samples(),
        &State::neutral(plant.dof()).unwrap(),
    )
}
use kinematics_gen::{parse_config, Preset, Stage, Variant};
use mpc::perception::SPECIFIC_FORCE;
use mpc::{MotionCueing, State};
use studies::{simulate, tune_washout, Scenario, TuningSettings};
use washout::{Washout, WashoutSettings, WashoutSettingsBuilder};

/// With the committed global tuning, the washout never falls back and
/// never leaves a limit on any preset and built-in scenario, and its peak
/// use of every range is at most 95 % (the tuning's constraint), at the
/// step it was tuned for.
#[test]
fn global_tuning_stays_inside_the_workspace() {
    let dt = 0.05;
    for &preset in Preset::ALL {
        for &scenario in Scenario::ALL {
            let sim = global_run(preset, &scenario.reference(dt).unwrap(), dt);
            let m = sim.metrics();
            let peak = m.workspace_use.iter().fold(0.0f64, |a, &b| a.max(b));
            println!(
                "{preset} {scenario}: rmse {:?}, peak position use {peak:.3}",
                m.rmse
            );
            assert_eq!(m.fallbacks, 0, "{preset} {scenario}");
            assert_eq!(m.limit_violations, 0, "{preset} {scenario}");
            assert!(peak <= 0.95 + 1e-9, "{preset} {scenario}: {peak}");
        }
    }
}

/// Roles come from the stages: the Sapphire Space with renamed DoFs in
/// another order gives the same commands, permuted.
#[test]
fn roles_come_from_the_stages_not_the_names() {
    let text = Preset::SapphireSpace.toml();
    let renamed = text
        .replace(
            "dof_order = [\"x_d\", \"y_d\", \"psi_d\", \"x_h\", \"y_h\", \"z_h\", \"phi\", \"theta\", \"psi\"]",
            "dof_order = [\"roll\", \"pitch\", \"yaw\", \"surge\", \"sway\", \"heave\", \"turntable\", \"rail_y\", \"rail_x\"]",
        )
        .replacen("kind = \"xy-drive\"", "kind = \"xy-drive\"\nnames = [\"rail_x\", \"rail_y\"]", 1)
        .replacen("kind = \"hexapod\"", "kind = \"hexapod\"\nnames = [\"surge\", \"sway\", \"heave\", \"roll\", \"pitch\", \"yaw\"]", 1)
        .replacen("kind = \"yaw-drive\"", "kind = \"yaw-drive\"\nnames = [\"turntable\"]", 1);
    let mut renamed = renamed;
    for (old, new) in [
        ("x_d =", "rail_x ="),
        ("y_d =", "rail_y ="),
        ("psi_d =", "turntable ="),
        ("x_h =", "surge ="),
        ("y_h =", "sway ="),
        ("z_h =", "heave ="),
        ("phi =", "roll ="),
        ("theta =", "pitch ="),
        ("psi =", "yaw ="),
    ] {
        renamed = renamed.replace(&format!("\n{old}"), &format!("\n{new}"));
    }
    let other = parse_config(&renamed, Path::new("renamed.toml")).unwrap();
    let names: Vec<&str> = other.dofs().iter().map(|d| d.name.as_str()).collect();
    assert_eq!(names[0], "roll");
    // Position of each preset DoF in the renamed chain.
    let perm = [8, 7, 6, 3, 4, 5, 0, 1, 2];
    let def = Preset::SapphireSpace.chain();
    let s = WashoutSettings::default();
    let (mut a, mut b) = (tape_washout(&def, s.clone()), tape_washout(&other, s));
    let mut state = State::neutral(9).unwrap();
    for k in 0..60 {
        let t = k as f64 * 0.05;
        let r = [
            1.5 * (0.7 * t).sin(),
            2.0 * (0.5 * t).sin(),
            9.81,
            0.02,
            -0.03,
            0.3 * (0.4 * t).sin(),
        ];
        let ca = a.step(&state, &[r]);
        let mut qb = [0.0; 9];
        let mut vb = [0.0; 9];
        for (i, &j) in perm.iter().enumerate() {
            qb[j] = state.q()[i];
            vb[j] = state.qd()[i];
        }
        let cb = b.step(&State::new(&qb, &vb).unwrap(), &[r]);
        for (i, &j) in perm.iter().enumerate() {
            assert_eq!(ca.qdd()[i], cb.qdd()[j], "step {k} dof {i}");
        }
        let (mut q, mut v) = ([0.0; 9], [0.0; 9]);
        for i in 0..9 {
            (q[i], v[i]) = mpc::integrate(state.q()[i], state.qd()[i], ca.qdd()[i], 0.05);
        }
        state = State::new(&q, &v).unwrap();
    }
}

/// A `[washout]` table in a config: kinematics-gen accepts it, mpc reads
/// it; a bad value is reported at its line and field.
#[test]
fn washout_table_in_a_config() {
    let text = format!(
        "{}\n[washout]\ntilt_gain = 0.5\nyaw_frequency = 0.2\n",
        Preset::Hexapod.toml().split("[washout]").next().unwrap()
    );
    assert!(parse_config(&text, Path::new("h.toml")).is_ok());
    let b = WashoutSettingsBuilder::from_config(&text, Path::new("h.toml")).unwrap();
    let s = b.build().unwrap();
    assert_eq!((s.tilt_gain(), s.yaw_frequency()), (0.5, 0.2));
    let bad = text.replace("tilt_gain = 0.5", "tilt_gain = -0.5");
    let line = bad
        .lines()
        .position(|l| l.starts_with("tilt_gain"))
        .unwrap()
        + 1;
    let err = WashoutSettingsBuilder::from_config(&bad, Path::new("h.toml")).unwrap_err();
    assert_eq!((err.line, err.field.as_str()), (line, "washout.tilt_gain"));
    assert!(
        err.to_string().starts_with(&format!("h.toml:{line}:")),
        "{err}"
    );
    let unknown = text.replace("tilt_gain", "tilt_gian");
    let err = WashoutSettingsBuilder::from_config(&unknown, Path::new("h.toml")).unwrap_err();
    assert_eq!(err.line, line, "{err}");
    assert!(err.message.contains("tilt_gian"), "{err}");
    let not_a_table = format!(
        "{}\nwashout = 3\n",
        Preset::Hexapod.toml().split("[washout]").next().unwrap()
    );
    assert!(parse_config(&not_a_table, Path::new("h.toml")).is_err());
    // The table round-trips.
    let back = WashoutSettingsBuilder::from_config(&s.to_toml(), Path::new("t.toml"))
        .unwrap()
        .build()
        .unwrap();
    assert_eq!(back.translational_gain(), s.translational_gain());
    assert!((back.tilt_rate_limit() - s.tilt_rate_limit()).abs() < 1e-15);
}

/// The tuning improves its own objective and returns a parameter set that
/// meets its constraints, on a reduced budget (the committed tunings use
/// 3000 evaluations): the corner on the Ruby Space from the defaults.
#[test]
fn tuning_improves_its_objective_within_its_constraints() {
    let def = Preset::RubySpace.chain();
    let plant = presets::chain(Preset::RubySpace.name(), Variant::Exact.name())
        .expect("a generated preset");
    let corner = Scenario::Corner.reference(0.05).unwrap();
    let budget = TuningSettings::builder().evaluations(150).build().unwrap();
    let t = tune_washout(
        plant,
        &def.layout().unwrap(),
        &[corner.samples()],
        &WashoutSettings::default(),
        &budget,
        &mut |_, _| {},
    )
    .unwrap();
    println!(
        "J {} -> {}, peak use {}, {} evaluations",
        t.initial_cost, t.cost, t.peak_use, t.evaluations
    );
    assert!(t.cost < t.initial_cost);
    assert!(t.feasible && t.peak_use <= 0.95 && t.fallbacks == 0 && t.limit_violations == 0);
    assert!(t.evaluations <= 150 + 2 * 16);
    // The result is what it claims: rerun it.
    let mut w = Washout::new(plant, &def.layout().unwrap(), t.settings.clone()).unwrap();
    let sim = simulate(plant, &mut w, corner.samples(), &State::neutral(9).unwrap());
    assert!((studies::tracking_cost(&sim, budget.objective()) - t.cost).abs() < 1e-9 * t.cost);
    assert_eq!(sim.metrics().fallbacks, 0);
}

/// The rails' use is required only on the drives named, and a check
/// drive constrains the search without entering `J`: Ruby Space's corner
/// (in `J`, rails' use at least 0.5 required) and lane change (in `J`, not
/// required), checked on a held 2 m/s² lateral force. The result meets
/// every constraint, `J` is the time-weighted mean over the two drives
/// only, and the held drive runs without a fallback.
#[test]
fn check_drives_and_rail_use_drives_constrain_the_search() {
    let dt = 0.05;
    let def = Preset::RubySpace.chain();
    let plant = presets::chain(Preset::RubySpace.name(), Variant::Exact.name())
        .expect("a generated preset");
    let corner = Scenario::Corner.reference(dt).unwrap();
    let lane = Scenario::LaneChange.reference(dt).unwrap();
    let held: Vec<[f64; 6]> = (0..=600)
        .map(|k| {
            let s = (k as f64 * dt / 0.5).min(1.0);
            [0.0, 2.0 * s, 9.81, 0.0, 0.0, 0.0]
        })
        .collect();
    let budget = TuningSettings::builder()
        .evaluations(60)
        .rail_use(0.5)
        .rail_use_drives(vec![0])
        .check(held.clone())
        .build()
        .unwrap();
    assert_eq!(budget.rail_use_drives(), Some(&[0][..]));
    assert_eq!(budget.checks().len(), 1);
    let start = global_washout(Preset::RubySpace, dt);
    let t = tune_washout(
        plant,
        &def.layout().unwrap(),
        &[corner.samples(), lane.samples()],
        &start,
        &budget,
        &mut |_, _| {},
    )
    .unwrap();
    assert!(t.feasible, "{t:?}");
    let run = |reference: &[[f64; 6]]| {
        let mut w = Washout::new(plant, &def.layout().unwrap(), t.settings.clone()).unwrap();
        simulate(plant, &mut w, reference, &State::neutral(9).unwrap())
    };
    let (c, l, h) = (run(corner.samples()), run(lane.samples()), run(&held));
    let rails = |sim: &studies::Simulation| {
        sim.metrics().workspace_use[..2]
            .iter()
            .fold(0.0f64, |a, &b| a.max(b))
    };
    // The rails' use reported is the corner's (the only drive required).
    assert!(
        rails(&c) >= 0.5 && (t.rail_use.unwrap() - rails(&c)).abs() < 0.02,
        "{t:?}"
    );
    assert_eq!(h.metrics().fallbacks, 0);
    let (nc, nl) = (c.records().len() as f64, l.records().len() as f64);
    let j = (studies::tracking_cost(&c, budget.objective()) * nc
        + studies::tracking_cost(&l, budget.objective()) * nl)
        / (nc + nl);
    assert!((j - t.cost).abs() < 1e-9 * t.cost, "{j} vs {}", t.cost);
    // An index past the drives is an error (for the f_x ratio the checks
    // count: index 2 is the held drive).
    let drives = [corner.samples(), lane.samples()];
    let bad = TuningSettings::builder()
        .evaluations(5)
        .rail_use_drives(vec![2])
        .build()
        .unwrap();
    assert!(tune_washout(
        plant,
        &def.layout().unwrap(),
        &drives,
        &start,
        &bad,
        &mut |_, _| {}
    )
    .is_err());
    let ratio = |k| {
        let b = TuningSettings::builder()
            .evaluations(5)
            .check(held.clone())
            .max_fx_ratio(k, 2.0)
            .build()
            .unwrap();
        tune_washout(
            plant,
            &def.layout().unwrap(),
            &drives,
            &start,
            &b,
            &mut |_, _| {},
        )
    };
    assert!(ratio(2).is_ok() && ratio(3).is_err());
    assert!(TuningSettings::builder()
        .max_fx_ratio(0, 0.0)
        .build()
        .is_err());
}

/// At rest the washout commands nothing on any preset.
#[test]
fn rest_gives_no_motion() {
    for &preset in Preset::ALL {
        let def = preset.chain();
        let mut w = tape_washout(&def, global_washout(preset, 0.01));
        let state = State::neutral(def.dofs().len()).unwrap();
        for _ in 0..10 {
            assert!(w.step(&state, &[REST]).qdd().iter().all(|&u| u == 0.0));
        }
    }
}

/// Cabin pitch and roll of a record, rad: `−asin` and `asin` of the x
/// and y entries of the bottom row of `R_IB` (the hexapod's for a
/// yaw-drive below it; turned by the drive's angle for one above it, the
/// Sapphire Space, whose cabin tilts by a mix of the hexapod's roll and
/// pitch when the drive has turned).
fn cabin_tilt(rec: &studies::Record, def: &kinematics_gen::ChainDef) -> (f64, f64) {
    let at = |n: &str| def.dofs().iter().position(|d| d.name == n);
    let stage = |k: Stage| def.stages().iter().position(|s| *s == k);
    let above = stage(Stage::YawDrive) > stage(Stage::Hexapod);
    let (phi, theta, drive) = (at("phi").unwrap(), at("theta").unwrap(), at("psi_d"));
    let sf = rec.q[phi].sin();
    let (st, ct) = rec.q[theta].sin_cos();
    let row = [-st, ct * sf];
    let (s, c) = match drive {
        Some(i) if above => rec.q[i].sin_cos(),
        _ => (0.0, 1.0),
    };
    let (x, y) = (row[0] * c + row[1] * s, -row[0] * s + row[1] * c);
    (-x.asin(), y.asin())
}

/// Peak cabin pitch and roll over a run, rad ([`cabin_tilt`]).
fn peak_tilt(sim: &studies::Simulation, def: &kinematics_gen::ChainDef) -> (f64, f64) {
    sim.records().iter().fold((0.0f64, 0.0f64), |(p, r), rec| {
        let (pitch, roll) = cabin_tilt(rec, def);
        (p.max(pitch.abs()), r.max(roll.abs()))
    })
}

/// The shipped tuning's sustained cue at 20 Hz (issue 21), on every preset:
/// in braking (the built-in 0.8 g stop and a 0.36 g stop from 100 km/h,
/// `data/drives/long-braking.csv`) the cabin's pitch reaches 5° and the f_x RMSE is
/// at most 0.93 of doing nothing (the RMS of the reference's f_x); in the
/// corner its roll reaches 3°; no fallback, no violation (the lane change
/// too); with an xy-drive the rails use at least 30 % of their range in
/// the corner and the lane change (issue 21's targets; measured figures
/// in docs/RESULTS.md "Issue 21: the rails").
#[test]
fn shipped_tuning_renders_sustained_cues() {
    let dt = 0.05;
    let csv = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../data/drives/long-braking.csv"
    );
    let long = studies::read_reference_csv(csv, dt).unwrap();
    let mut missed = Vec::new();
    for &preset in Preset::ALL {
        let def = preset.chain();
        let drives = [
            ("braking", Scenario::Braking.reference(dt).unwrap()),
            ("long braking", long.clone()),
            ("corner", Scenario::Corner.reference(dt).unwrap()),
            ("lane change", Scenario::LaneChange.reference(dt).unwrap()),
        ];
        for (name, reference) in &drives {
            let sim = global_run(preset, reference, dt);
            let m = sim.metrics();
            assert_eq!((m.fallbacks, m.limit_violations), (0, 0), "{preset} {name}");
            let rails = def
                .dofs()
                .iter()
                .position(|d| d.name == "x_d")
                .map(|x| m.workspace_use[x].max(m.workspace_use[x + 1]));
            let do_nothing = (reference.samples().iter().map(|r| r[0] * r[0]).sum::<f64>()
                / reference.samples().len() as f64)
                .sqrt();
            let (pitch, roll) = peak_tilt(&sim, &def);
            println!(
                "{preset} {name}: pitch {:.2}°, roll {:.2}°, f_x RMSE {:.3} ({:.3} of do-nothing {:.3}), rails {rails:?}",
                pitch.to_degrees(),
                roll.to_degrees(),
                m.rmse[0],
                m.rmse[0] / do_nothing,
                do_nothing
            );
            let mut check = |ok: bool, what: String| {
                if !ok {
                    missed.push(format!("{preset} {name}: {what}"));
                }
            };
            match *name {
                "braking" | "long braking" => {
                    check(
                        pitch >= 5f64.to_radians(),
                        format!("pitch {:.2}°", pitch.to_degrees()),
                    );
                    // Measured (braking / long braking), tables re-tuned
                    // after the tilt filter lost its wind-up: hexapod 0.886 /
                    // 0.630, Ruby Space 0.925 / 0.790, Sapphire Space
                    // 0.840 / 0.687, moog-class 0.919 / 0.788 (before:
                    // 0.890 / 0.657, 0.925 / 0.777, 0.888 / 0.753, 0.924 /
                    // 0.786).
                    let ratio = m.rmse[0] / do_nothing;
                    check(ratio <= 0.93, format!("f_x RMSE {ratio:.3} of do-nothing"));
                }
                "corner" => check(
                    roll >= 3f64.to_radians(),
                    format!("roll {:.2}°", roll.to_degrees()),
                ),
                _ => {}
            }
            if let (Some(rails), "corner" | "lane change") = (rails, *name) {
                // Measured (corner / lane change): Ruby Space 0.950 /
                // 0.608, Sapphire Space 0.560 / 0.300 (the search's
                // constraint, binding; before 0.894 / 0.542, 0.565 / 0.300).
                check(rails >= 0.30, format!("rails {rails:.3} of their range"));
            }
        }
    }
    assert!(missed.is_empty(), "targets missed: {missed:#?}");
}

/// After the built-in braking comes to rest (held at rest 15 s more), the
/// shipped tuning tilts back, on every preset at 20 Hz. From the first
/// sample after which the reference stays within 0.3 m/s² and 0.01 rad/s
/// of rest:
/// - the cabin's pitch grows by at most what the tilt filter needs to stop
///   from the tilt-rate limit `v` (`tilt_turns_back_when_its_target_falls`:
///   `v²/(2 a)` at the acceleration limit, plus the low-pass's own coast
///   from the pitch at that sample, plus a step);
/// - the head's angular rate stays at or below the tilt-rate limit (3 °/s,
///   the perception threshold);
/// - `|f_x|` at the head never exceeds the larger of its value at that
///   sample and the tilted share of gravity at the growth bound,
///   `g sin(θ₀ + growth bound)`, by more than the specific-force
///   perception threshold (0.05 m/s²): no false cue builds up at rest;
/// - after 15 s the pitch is below 0.1° and `|f_x|` below that threshold
///   (what is left is the translations' slow return: Sapphire Space's
///   rails, 0.034 m/s², measured; pitch at most 0.04°).
///
/// Measured with the re-tuned tables: growth at rest 0.00 / 0.64 / 0.46 /
/// 0.47° (hexapod / Ruby / Sapphire / moog-class; bounds 0.21 / 3.17 /
/// 2.02 / 1.22°), max |ω| 0.052 / 0.032 / 0.052 / 0.032 rad/s, max |f_x|
/// 1.67 / 1.82 / 1.62 / 1.82 m/s² (bounds 1.72 / 2.18 / 2.18 / 1.89).
///
/// Before the fix (a low-pass in front of a separate rate limiter, which
/// wound up), Ruby Space's pitch kept rising at the rate limit at rest
/// (9.7° to 15.2° from 5 to 7 s, f_x to −2.7 m/s², 0.059 rad/s at the
/// head), and the Sapphire Space (0.060 rad/s) and moog-class (0.069
/// rad/s) likewise.
#[test]
fn braking_stop_tilts_back() {
    let dt = 0.05;
    let g = 9.81;
    let mut reference = Scenario::Braking.reference(dt).unwrap().samples().to_vec();
    reference.extend(std::iter::repeat_n(REST, (15.0 / dt) as usize));
    let rest = reference
        .iter()
        .rposition(|r| {
            (r[0].abs() > 0.3 || r[1].abs() > 0.3 || (r[2] - REST[2]).abs() > 0.3)
                || r[3..].iter().any(|w| w.abs() > 0.01)
        })
        .unwrap()
        + 1;
    let mut missed = Vec::new();
    for &preset in Preset::ALL {
        let def = preset.chain();
        let plant =
            presets::chain(preset.name(), Variant::Exact.name()).expect("a generated preset");
        let s = global_washout(preset, dt);
        let mut w = Washout::new(plant, &def.layout().unwrap(), s.clone()).unwrap();
        let sim = simulate(
            plant,
            &mut w,
            &reference,
            &State::neutral(plant.dof()).unwrap(),
        );
        let m = sim.metrics();
        assert_eq!((m.fallbacks, m.limit_violations), (0, 0), "{preset}");
        let records = &sim.records()[rest..];
        let a0 = cabin_tilt(&records[0], &def).0;
        let (v, wn, accel) = (
            s.tilt_rate_limit(),
            s.tilt_frequency(),
            s.tilt_acceleration_limit(),
        );
        let t_star = v / (wn * (v + wn * a0));
        let coast = (-wn * t_star).exp() * (a0 + (v + wn * a0) * t_star) - a0;
        let stopping = v * v / (2.0 * accel) + coast + v * dt;
        let pitch: Vec<f64> = records.iter().map(|r| cabin_tilt(r, &def).0).collect();
        let growth = pitch
            .iter()
            .map(|p| p - a0)
            .fold(f64::NEG_INFINITY, f64::max);
        let rate = records
            .iter()
            .map(|r| r.y[3..].iter().map(|w| w * w).sum::<f64>().sqrt())
            .fold(0.0, f64::max);
        let f_x = records.iter().map(|r| r.y[0].abs()).fold(0.0, f64::max);
        let share = g * (a0 + stopping).sin();
        let f_x_bound = records[0].y[0].abs().max(share) + SPECIFIC_FORCE;
        let last = records.last().unwrap();
        let (end_tilt, end_f_x) = (*pitch.last().unwrap(), last.y[0]);
        println!(
            "{preset}: at rest ({:.2} s) pitch {:.2}°, f_x {:.3}; then growth {:.3}° (bound {:.3}°), \
             max |ω| {rate:.4} rad/s, max |f_x| {f_x:.3} (bound {f_x_bound:.3}); \
             end pitch {:.4}°, f_x {end_f_x:.4}",
            rest as f64 * dt,
            a0.to_degrees(),
            records[0].y[0],
            growth.to_degrees(),
            stopping.to_degrees(),
            end_tilt.to_degrees(),
        );
        let mut check = |ok: bool, what: String| {
            if !ok {
                missed.push(format!("{preset}: {what}"));
            }
        };
        check(
            growth <= stopping,
            format!(
                "pitch grew {:.3}° at rest (bound {:.3}°)",
                growth.to_degrees(),
                stopping.to_degrees()
            ),
        );
        check(
            rate <= v * (1.0 + 1e-3),
            format!("|ω| {rate:.4} rad/s at rest"),
        );
        check(
            f_x <= f_x_bound,
            format!("|f_x| {f_x:.3} at rest (bound {f_x_bound:.3})"),
        );
        check(
            end_tilt.abs() < 0.1f64.to_radians() && end_f_x.abs() < SPECIFIC_FORCE,
            format!(
                "pitch {:.3}°, f_x {end_f_x:.3} after 15 s at rest",
                end_tilt.to_degrees()
            ),
        );
    }
    assert!(missed.is_empty(), "{missed:#?}");
}
