//! The generated leg functions of every preset with a hexapod geometry
//! (`Chain::legs` of `presets`, every variant) against the
//! hand-written inverse kinematics with dual numbers
//! (`reference::legs`), the tape interpreter bit for bit, and known cases
//! of the geometry: equal legs in pure heave on a symmetric hexapod, the
//! single-DoF reach ending exactly at a leg limit.
//!
//! Tolerances (absolute), measured maxima printed:
//! - `VALUE = 1e-12` for lengths (O(1) m), velocities (O(1) m/s) and
//!   accelerations (O(10) m/s²): both sides do O(100) flops on O(10)
//!   values, round-off ≲ 100 · 2.2e-16 · 10 ≈ 2e-13.
//! - `DUAL = 1e-12` for `∂l/∂q` against dual numbers, entries O(1), the
//!   same argument; entries outside the pattern must vanish to `ABSENT`
//!   (the legs depend on the hexapod's own six DoFs only, identically).

use crate::reference;

use kinematics_gen::{HexapodGeometry, LegBound, Preset, TapeChain, Variant};
use mpc::{Chain, LegOutputs};
use reference::legs::LegGeometry;
use reference::Rng;

const VALUE: f64 = 1e-12;
const DUAL: f64 = 1e-12;
const ABSENT: f64 = 1e-15;
const STATES: usize = 64;

/// The presets that carry a geometry, with it.
fn with_geometry() -> Vec<(Preset, HexapodGeometry)> {
    Preset::ALL
        .iter()
        .filter_map(|&p| p.chain().hexapod_geometry().map(|g| (p, g.clone())))
        .collect()
}

/// The indices of the hexapod's DoFs `[x_h, y_h, z_h, phi, theta, psi]`.
fn hexapod_dofs(chain: &dyn Chain) -> [usize; 6] {
    ["x_h", "y_h", "z_h", "phi", "theta", "psi"].map(|n| {
        chain
            .dof_names()
            .iter()
            .position(|d| *d == n)
            .expect("a hexapod DoF")
    })
}

fn reference(g: &HexapodGeometry) -> LegGeometry {
    LegGeometry {
        base: g.base_joints,
        platform: g.platform_joints,
        neutral_height: g.neutral_height,
    }
}

/// A state uniform within the chain's limits.
fn state(chain: &dyn Chain, rng: &mut Rng) -> [Vec<f64>; 3] {
    let l = chain.limits();
    [
        rng.within(&l.q_min, &l.q_max),
        rng.within(&l.qd_min, &l.qd_max),
        rng.within(&l.qdd_min, &l.qdd_max),
    ]
}

#[test]
fn every_preset_with_a_geometry_has_generated_legs() {
    let presets: Vec<Preset> = with_geometry().into_iter().map(|(p, _)| p).collect();
    assert_eq!(
        presets,
        [Preset::RubySpace, Preset::SapphireSpace, Preset::MoogClass]
    );
    for p in Preset::ALL {
        for &v in Variant::ALL {
            let has = presets::chain(p.name(), v.name())
                .expect("a generated preset")
                .legs()
                .is_some();
            assert_eq!(has, presets.contains(p), "{p}/{v}");
        }
    }
}

/// Lengths, velocities, accelerations and the Jacobian of the generated
/// legs against the reference, and the tape interpreter against the
/// generated code bit for bit.
#[test]
fn generated_legs_match_the_reference_and_the_tape() {
    let mut worst = [0.0_f64; 4];
    for (preset, geometry) in with_geometry() {
        let r = reference(&geometry);
        for &variant in Variant::ALL {
            let chain = presets::chain(preset.name(), variant.name()).expect("a generated preset");
            let legs = chain.legs().expect("legs");
            let mut tape = TapeChain::new(&preset.chain(), variant).unwrap();
            let hexapod = hexapod_dofs(chain);
            let (rows, cols) = (legs.leg_jacobian_rows(), legs.leg_jacobian_cols());
            assert_eq!(tape.leg_pattern().unwrap().row_idx(), rows);
            let mut rng = Rng::new(0x1e65);
            for _ in 0..STATES {
                let [q, qd, qdd] = state(chain, &mut rng);
                let (mut out, mut jac) = (LegOutputs::default(), vec![0.0; rows.len()]);
                legs.eval_legs(&q, &qd, &qdd, &mut out, &mut jac);
                let (mut t_out, mut t_jac) = (LegOutputs::default(), vec![0.0; rows.len()]);
                assert!(tape.eval_legs(&q, &qd, &qdd, &mut t_out, &mut t_jac));
                assert_eq!(out, t_out, "{preset}/{variant}: tape");
                assert_eq!(jac, t_jac, "{preset}/{variant}: tape Jacobian");
                let mut lengths = [0.0; 6];
                legs.leg_lengths(&q, &mut lengths);
                assert_eq!(lengths, out.length, "leg_lengths = eval_legs");

                let want = [
                    r.at(&q, hexapod),
                    r.velocities(&q, &qd, hexapod),
                    r.accelerations(&q, &qd, &qdd, hexapod),
                ];
                let got = [out.length, out.velocity, out.acceleration];
                for (k, (w, g)) in want.iter().zip(&got).enumerate() {
                    for i in 0..6 {
                        let e = (w[i] - g[i]).abs();
                        worst[k] = worst[k].max(e);
                        assert!(
                            e < VALUE,
                            "{preset}/{variant} leg {i} ({k}): {} vs {}",
                            g[i],
                            w[i]
                        );
                    }
                }
                let dual = r.jacobian(&q, hexapod);
                let mut dense = nalgebra::DMatrix::zeros(6, chain.dof());
                for (k, &v) in jac.iter().enumerate() {
                    dense[(rows[k], cols[k])] = v;
                }
                for i in 0..6 {
                    for j in 0..chain.dof() {
                        let e = (dense[(i, j)] - dual[(i, j)]).abs();
                        let listed = (0..rows.len()).any(|k| rows[k] == i && cols[k] == j);
                        if listed {
                            worst[3] = worst[3].max(e);
                            assert!(e < DUAL, "{preset}/{variant} ∂l{i}/∂q{j}");
                        } else {
                            assert!(dual[(i, j)].abs() < ABSENT, "{preset}: missing ({i}, {j})");
                        }
                    }
                }
                for &j in cols {
                    assert!(hexapod.contains(&j), "{preset}: a leg depends on DoF {j}");
                }
            }
        }
    }
    println!(
        "max |error|: lengths {:.1e}, velocities {:.1e}, accelerations {:.1e}, Jacobian {:.1e}",
        worst[0], worst[1], worst[2], worst[3]
    );
}

/// Pure heave on a geometry with three-fold symmetry gives six equal legs,
/// of length `|[0, 0, h + z] + p_i − b_i|` (joints in the planes z = 0).
#[test]
fn pure_heave_gives_equal_legs() {
    for (preset, geometry) in with_geometry() {
        let chain =
            presets::chain(preset.name(), Variant::Exact.name()).expect("a generated preset");
        let legs = chain.legs().unwrap();
        let hexapod = hexapod_dofs(chain);
        for z in [-0.1, 0.0, 0.05, 0.12] {
            let mut q = vec![0.0; chain.dof()];
            q[hexapod[2]] = z;
            let mut l = [0.0; 6];
            legs.leg_lengths(&q, &mut l);
            let (b, p) = (geometry.base_joints[0], geometry.platform_joints[0]);
            let h = geometry.neutral_height + z;
            let want = ((p[0] - b[0]).powi(2) + (p[1] - b[1]).powi(2) + h * h).sqrt();
            for (i, li) in l.iter().enumerate() {
                assert!(
                    (li - want).abs() < 1e-14,
                    "{preset} z {z} leg {i}: {li} vs {want}"
                );
            }
        }
    }
}

/// The single-DoF reach found by bisection ends where one leg is at its
/// limit (to 1e-12 m) with every leg inside, and one step further is
/// outside; moog-class's box limits are that reach rounded inwards.
#[test]
fn single_dof_reach_ends_at_a_leg_limit() {
    for (preset, geometry) in with_geometry() {
        let reach = geometry.single_dof_reach();
        for (k, dof) in reach.iter().enumerate() {
            for (sign, r) in [(-1.0, dof.negative), (1.0, dof.positive)] {
                let stop = r.stop.expect("every DoF of a hexapod hits a leg limit");
                let mut pose = [0.0; 6];
                pose[k] = sign * r.extent;
                let l = geometry.leg_lengths(&pose);
                let limit = match stop.bound {
                    LegBound::Min => geometry.leg_length.min,
                    LegBound::Max => geometry.leg_length.max,
                };
                assert!(
                    (l[stop.leg] - limit).abs() < 1e-12,
                    "{preset} DoF {k} {sign}: leg {} at {} vs {limit}",
                    stop.leg,
                    l[stop.leg]
                );
                for li in l {
                    assert!(
                        li >= geometry.leg_length.min - 1e-12
                            && li <= geometry.leg_length.max + 1e-12
                    );
                }
                pose[k] = sign * r.extent * (1.0 + 1e-6);
                let out = geometry.leg_lengths(&pose);
                assert!(
                    out.iter()
                        .any(|&li| li < geometry.leg_length.min || li > geometry.leg_length.max),
                    "{preset} DoF {k} {sign}: still inside past the reach"
                );
            }
        }
        if preset == Preset::MoogClass {
            let chain =
                presets::chain(preset.name(), Variant::Exact.name()).expect("a generated preset");
            let hexapod = hexapod_dofs(chain);
            let l = chain.limits();
            for (k, dof) in reach.iter().enumerate() {
                let (lo, hi) = (l.q_min[hexapod[k]], l.q_max[hexapod[k]]);
                let tol = if k < 3 { 1e-4 } else { 0.01_f64.to_radians() };
                assert!(
                    lo >= -dof.negative.extent && lo < -dof.negative.extent + tol,
                    "DoF {k} min"
                );
                assert!(
                    hi <= dof.positive.extent && hi > dof.positive.extent - tol,
                    "DoF {k} max"
                );
            }
        }
    }
}
