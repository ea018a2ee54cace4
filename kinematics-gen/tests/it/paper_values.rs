//! The paper's Section III experiment recomputed with the hand-written
//! reference: max_t ‖f_C − f_M‖ over 40 s of sinusoids on all nine DoF for
//! the conditions C1–C5, against the published values (Section III-B).
//!
//! Set-up (Section III-A): q_i(t) = A_i sin(ω̃ t + φ_i), ω̃ = 0.5 rad/s, phases
//! φ = 2π·[1..9]/9 for [x_h, y_h, z_h, φ_h, θ_h, ψ_h, x_d, y_d, ψ_d], hexapod
//! rotational amplitudes 10°, r = [−0.185, 0.40, 1.4] m, g = 9.81 m/s².
//!
//! Computed (exact chain, dt = 0.001 s, refined by golden section):
//!
//! | condition | chain | A_ψd | max ‖Δf‖ (m/s²) | paper |
//! |---|---|---|---|---|
//! | C1 | no yaw-drive | 0 | 0.0920 | 0.09 |
//! | C2 | yaw below | 20° | 0.1070 | 0.11 |
//! | C3 | yaw below | 180° | 1.5258 | 1.05 (printed for C3) |
//! | C4 | yaw above | 20° | 0.1177 | 0.12 |
//! | C5 | yaw above | 180° | 1.0536 | 1.53 (printed for C5) |
//!
//! C1, C2, C4 match to two decimals. The printed C3 and C5 values are
//! swapped: the yaw-drive-below chain gives 1.53, the yaw-drive-above chain
//! 1.05, which agrees with the paper's Discussion ("C5 … leads to smaller
//! differences than C3") and Conclusion ("larger when the yaw-drive is
//! below"), and with its "largest difference in f_y (−1.5 m/s²)", which we
//! find in C3. The unrounded frequency π·90°/(180·3) = π/6 rad/s does not
//! reproduce the paper (C1 would be 0.10); the paper used 0.5 rad/s.

use crate::reference;

use nalgebra::Vector3;
use reference::{exact, sinusoid_state, Axis, ChainKind, RotationTrajectory};
use std::f64::consts::PI;
use std::sync::OnceLock;

const G: f64 = 9.81;
const W_PAPER: f64 = 0.5;
const DURATION: f64 = 40.0;
const DEG: f64 = PI / 180.0;

/// A test condition of Section III-A.
#[derive(Clone, Copy, Debug)]
struct Condition {
    name: &'static str,
    kind: ChainKind,
    /// Yaw-drive amplitude A_ψd (rad).
    yaw_drive: f64,
    /// Translational amplitudes [x_h, y_h, z_h, x_d, y_d] (m).
    translations: [f64; 5],
    /// The value printed in Section III-B (m/s²).
    printed: f64,
}

/// Translational amplitudes from Table I. The table is garbled in the text
/// copy of the paper; the legible numbers are read as hexapod 0.28 m and
/// xy-drive 0.75 m for the Ruby Space (yaw-drive below), hexapod 1.4 m and
/// xy-drive 7.85 m for the Sapphire Space (yaw-drive above). The reading does
/// not matter: `translational_amplitudes_do_not_affect_delta_f`.
const RUBY: [f64; 5] = [0.28, 0.28, 0.28, 0.75, 0.75];
const SAPPHIRE: [f64; 5] = [1.4, 1.4, 1.4, 7.85, 7.85];

/// C1 ("an xy-drive and a hexapod") has no yaw-drive motion; with A_ψd = 0
/// both nine-DoF chains are the hexapod on an xy-drive (tested in
/// reference_known_cases), so the yaw-below chain is used.
const CONDITIONS: [Condition; 5] = [
    Condition {
        name: "C1",
        kind: ChainKind::YawBelow,
        yaw_drive: 0.0,
        translations: RUBY,
        printed: 0.09,
    },
    Condition {
        name: "C2",
        kind: ChainKind::YawBelow,
        yaw_drive: 20.0 * DEG,
        translations: RUBY,
        printed: 0.11,
    },
    Condition {
        name: "C3",
        kind: ChainKind::YawBelow,
        yaw_drive: 180.0 * DEG,
        translations: RUBY,
        printed: 1.05,
    },
    Condition {
        name: "C4",
        kind: ChainKind::YawAbove,
        yaw_drive: 20.0 * DEG,
        translations: SAPPHIRE,
        printed: 0.12,
    },
    Condition {
        name: "C5",
        kind: ChainKind::YawAbove,
        yaw_drive: 180.0 * DEG,
        translations: SAPPHIRE,
        printed: 1.53,
    },
];

fn r_paper() -> Vector3<f64> {
    Vector3::new(-0.185, 0.40, 1.4)
}

/// Δf = f_C − f_M at time t, translational amplitudes scaled by `scale`.
fn delta_f(c: &Condition, w: f64, scale: f64, t: f64) -> Vector3<f64> {
    let (q, qd, qdd) = state(c, w, scale, t);
    let out = exact(c.kind, &q, &qd, &qdd, r_paper(), G);
    out.f_crp - out.f_mrp
}

/// The nine-DoF state (chain order) of condition `c` at time t.
fn state(c: &Condition, w: f64, scale: f64, t: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let [xh, yh, zh, xd, yd] = c.translations.map(|a| a * scale);
    let rot = 10.0 * DEG;
    // Chain DoF order [x_d, y_d, ψ_d, x_h, y_h, z_h, φ, θ, ψ]; paper phase
    // index k (φ_k = 2πk/9) of each: x_h..ψ_h are 1..6, x_d, y_d, ψ_d 7..9.
    let amps = [xd, yd, c.yaw_drive, xh, yh, zh, rot, rot, rot];
    let phases = [7, 8, 9, 1, 2, 3, 4, 5, 6].map(|k| 2.0 * PI * f64::from(k) / 9.0);
    sinusoid_state(&amps, &[w; 9], &phases, t)
}

/// One scan of a condition over t = 0, dt, …, 40 s.
#[derive(Clone, Copy, Debug)]
struct Scan {
    /// max ‖Δf‖ on the grid and the time where it occurs.
    max: (f64, f64),
    /// Most negative Δf_y.
    min_fy: f64,
    /// Largest |Δf_x| and |Δf_z|.
    max_fxz: f64,
}

fn scan(delta: impl Fn(f64) -> Vector3<f64>, dt: f64) -> Scan {
    let n = (DURATION / dt).round() as usize;
    let mut s = Scan {
        max: (f64::NEG_INFINITY, 0.0),
        min_fy: f64::INFINITY,
        max_fxz: 0.0,
    };
    for k in 0..=n {
        let t = k as f64 * dt;
        let d = delta(t);
        if d.norm() > s.max.0 {
            s.max = (d.norm(), t);
        }
        s.min_fy = s.min_fy.min(d.y);
        s.max_fxz = s.max_fxz.max(d.x.abs()).max(d.z.abs());
    }
    s
}

/// Golden-section refinement of a grid maximum within ±dt of `t0`.
fn refined_max(delta: impl Fn(f64) -> Vector3<f64>, t0: f64, dt: f64) -> f64 {
    let f = |t: f64| delta(t).norm();
    let ratio = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = ((t0 - dt).max(0.0), (t0 + dt).min(DURATION));
    for _ in 0..60 {
        let (x1, x2) = (b - ratio * (b - a), a + ratio * (b - a));
        if f(x1) > f(x2) {
            b = x2;
        } else {
            a = x1;
        }
    }
    f(0.5 * (a + b))
}

fn round2(x: f64) -> f64 {
    (x * 100.0).round() / 100.0
}

/// Scans of all conditions at ω̃ = 0.5 rad/s: (dt = 0.01, dt = 0.001, refined
/// max), computed once and shared by the tests (they run in parallel).
fn scans() -> &'static [(Scan, Scan, f64); 5] {
    static SCANS: OnceLock<[(Scan, Scan, f64); 5]> = OnceLock::new();
    SCANS.get_or_init(|| {
        CONDITIONS.map(|c| {
            let delta = |t| delta_f(&c, W_PAPER, 1.0, t);
            let fine = scan(delta, 1e-3);
            let refined = refined_max(delta, fine.max.1, 1e-3);
            (scan(delta, 1e-2), fine, refined)
        })
    })
}

fn computed(i: usize) -> f64 {
    scans()[i].2
}

/// Δf = R_IBᵀ R̈_IB r contains no translation at all, so the paper's claim
/// that the xy-drive and hexapod translation sizes are irrelevant holds
/// exactly. Checked by scaling all translational amplitudes by 0 and 10:
/// f_C and f_M each contain R_IBᵀ p̈ (≲ 0.25·78 m/s² at ×10), which cancels
/// in the difference up to round-off ~1e-14; tolerance 1e-12.
#[test]
fn translational_amplitudes_do_not_affect_delta_f() {
    for c in &CONDITIONS {
        for k in 0..400 {
            let t = 0.1 * f64::from(k);
            let base = delta_f(c, W_PAPER, 1.0, t);
            for scale in [0.0, 10.0] {
                let err = (delta_f(c, W_PAPER, scale, t) - base).amax();
                assert!(err < 1e-12, "{} t={t} scale={scale}: {err:e}", c.name);
            }
        }
    }
}

/// The maximum is converged in the sample step: all nine sinusoids share
/// ω̃ = 0.5 rad/s, so Δf is periodic with period 4π ≈ 12.6 s and 40 s covers
/// more than three periods. At a smooth maximum a grid of step dt misses at
/// most ½·|n''|·(dt/2)²; with |n''| ≲ ω̃²·‖Δf‖·(harmonics ≲ 4)² ≲ 7 m/s⁴
/// that is ≲ 1e-4 for dt = 0.01 and ≲ 1e-6 for dt = 0.001, both far below
/// the 8e-4 distance of the closest value (C3, 1.5258) to a rounding
/// boundary of the two-decimal comparison.
#[test]
fn maximum_is_converged_in_the_sample_step() {
    for (c, (coarse, fine, refined)) in CONDITIONS.iter().zip(scans()) {
        let (coarse, fine) = (coarse.max.0, fine.max.0);
        assert!(*refined >= fine && fine >= coarse - 1e-12, "{}", c.name);
        assert!(refined - coarse < 1e-4, "{}: {coarse} vs {refined}", c.name);
        assert!(refined - fine < 1e-6, "{}: {fine} vs {refined}", c.name);
    }
}

/// C1 is the same for every chain without yaw-drive motion (the hexapod
/// alone, or either nine-DoF chain with A_ψd = 0): Δf depends on the
/// hexapod rotations only.
#[test]
fn c1_is_the_same_for_every_chain() {
    let c1 = CONDITIONS[0];
    let above = Condition {
        kind: ChainKind::YawAbove,
        ..c1
    };
    for k in 0..400 {
        let t = 0.1 * f64::from(k);
        let below = delta_f(&c1, W_PAPER, 1.0, t);
        let (q, qd, qdd) = sinusoid_state(
            &[0.28, 0.28, 0.28, 10.0 * DEG, 10.0 * DEG, 10.0 * DEG],
            &[W_PAPER; 6],
            &[1, 2, 3, 4, 5, 6].map(|k| 2.0 * PI * f64::from(k) / 9.0),
            t,
        );
        let hex = exact(ChainKind::Hexapod, &q, &qd, &qdd, r_paper(), G);
        assert!((delta_f(&above, W_PAPER, 1.0, t) - below).amax() < 1e-12);
        assert!((hex.f_crp - hex.f_mrp - below).amax() < 1e-12);
    }
}

/// C1, C2 and C4 reproduce the published values to two decimals.
#[test]
fn c1_c2_c4_match_the_paper() {
    for i in [0, 1, 3] {
        let (c, value) = (&CONDITIONS[i], computed(i));
        assert_eq!(round2(value), c.printed, "{}: {value}", c.name);
    }
}

/// The Results text prints C3 = 1.05 and C5 = 1.53 m/s²; the computation
/// gives the two values the other way round (C3, yaw-drive below: 1.53;
/// C5, yaw-drive above: 1.05). The Discussion and Conclusion, which say the
/// difference is larger with the yaw-drive below, are right.
#[test]
fn c3_and_c5_values_are_swapped_in_the_results_text() {
    let (c3, c5) = (computed(2), computed(4));
    assert_eq!(round2(c3), CONDITIONS[4].printed, "C3 = {c3}");
    assert_eq!(round2(c5), CONDITIONS[2].printed, "C5 = {c5}");
    assert!(c3 > c5, "yaw-drive below gives the larger difference");
}

/// "…reaches its largest difference in f_y (−1.5 m/s²)": the most negative
/// Δf_y over all conditions, found in C3, is −1.5 to one decimal; the
/// largest |Δf_x| and |Δf_z| stay below 1 m/s².
#[test]
fn largest_component_is_f_y_of_about_minus_1_5() {
    let fine = scans().map(|(_, fine, _)| fine);
    let (c, min_fy) = CONDITIONS
        .iter()
        .zip(&fine)
        .map(|(c, s)| (c.name, s.min_fy))
        .fold(("", f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
    assert_eq!(c, "C3");
    assert_eq!((min_fy * 10.0).round() / 10.0, -1.5, "{min_fy}");
    for s in &fine {
        assert!(s.max_fxz < 1.0, "{}", s.max_fxz);
    }
}

/// The printed frequency π·90°/(180·3) s⁻¹ is π/6 ≈ 0.524 rad/s, which the
/// paper rounds to 0.5 rad/s. Using π/6 does not reproduce the published
/// values (C1 becomes 0.10), so the simulation used 0.5 rad/s.
#[test]
fn unrounded_frequency_does_not_reproduce_the_paper() {
    let c1 = &CONDITIONS[0];
    let delta = |t| delta_f(c1, PI / 6.0, 1.0, t);
    let grid = scan(delta, 1e-3).max;
    let value = refined_max(delta, grid.1, 1e-3);
    assert!(value >= grid.0);
    assert_eq!(round2(value), 0.10, "{value}");
}

/// Δf = R_IBᵀ R̈_IB r for the attitude that the printed T_BI list of
/// Section II-D gives when its `ᵀ` is read literally (T_IB = the printed
/// product): Ruby Space Rx(φ) Ry(θ) Rz(ψ + ψ_d), Sapphire Space
/// Rz(ψ_d) Rx(φ) Ry(θ) Rz(ψ). This swaps the roles of the two yaw-drive
/// positions, so it is checked as a possible source of the swapped
/// C3/C5 values.
fn delta_f_printed_attitude(c: &Condition, t: f64) -> Vector3<f64> {
    let (q, qd, qdd) = state(c, W_PAPER, 1.0, t);
    let e = |axis, i: usize| RotationTrajectory::elementary(axis, q[i], qd[i], qdd[i]);
    let rt = match c.kind {
        ChainKind::YawBelow => {
            e(Axis::X, 6)
                .then(e(Axis::Y, 7))
                .then(RotationTrajectory::elementary(
                    Axis::Z,
                    q[8] + q[2],
                    qd[8] + qd[2],
                    qdd[8] + qdd[2],
                ))
        }
        _ => e(Axis::Z, 2)
            .then(e(Axis::X, 6))
            .then(e(Axis::Y, 7))
            .then(e(Axis::Z, 8)),
    };
    rt.r.transpose() * rt.r_ddot * r_paper()
}

/// The literal reading of the printed attitudes does not explain the paper:
/// it gives C1 0.08, C2 0.10, C3 1.05, C4 0.11, C5 1.50 — only C3 matches
/// its printed value, C1, C2, C4 (matched by the exact chain) and C5 do
/// not. The C3/C5 swap is therefore in the Results text, not in the chain.
#[test]
fn literal_printed_attitudes_do_not_reproduce_the_paper() {
    let values = CONDITIONS.map(|c| {
        let delta = |t| delta_f_printed_attitude(&c, t);
        let grid = scan(delta, 1e-3).max;
        round2(refined_max(delta, grid.1, 1e-3))
    });
    assert_eq!(values, [0.08, 0.10, 1.05, 0.11, 1.50]);
    let printed = CONDITIONS.map(|c| c.printed);
    let matching = (0..5).filter(|&i| values[i] == printed[i]).count();
    assert_eq!(matching, 1, "{values:?} vs {printed:?}");
}
