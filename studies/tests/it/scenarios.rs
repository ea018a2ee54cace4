//! Built-in scenarios: physical sanity of each drive, and the head motion
//! checked against an independent route (finite differences of the head's
//! position and attitude along the simulated trajectory).

use studies::{Pose, Scenario, Trajectory};

const G: f64 = 9.81;

type Mat = [[f64; 3]; 3];

/// `R_IB = Rz(ψ) Ry(θ) Rx(φ)`, written out from the three elementary
/// rotations (independently of the library).
fn attitude(p: &Pose) -> Mat {
    let (sf, cf) = p.roll.sin_cos();
    let (st, ct) = p.pitch.sin_cos();
    let (sp, cp) = p.yaw.sin_cos();
    let rz = [[cp, -sp, 0.0], [sp, cp, 0.0], [0.0, 0.0, 1.0]];
    let ry = [[ct, 0.0, st], [0.0, 1.0, 0.0], [-st, 0.0, ct]];
    let rx = [[1.0, 0.0, 0.0], [0.0, cf, -sf], [0.0, sf, cf]];
    mul(&mul(&rz, &ry), &rx)
}

fn mul(a: &Mat, b: &Mat) -> Mat {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
}

/// `Rᵀ v`.
fn transpose_mul(r: &Mat, v: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|j| (0..3).map(|i| r[i][j] * v[i]).sum())
}

/// Position of a point at body offset `offset` from the CG.
fn point(p: &Pose, offset: [f64; 3]) -> [f64; 3] {
    let r = attitude(p);
    std::array::from_fn(|i| p.position[i] + (0..3).map(|j| r[i][j] * offset[j]).sum::<f64>())
}

/// Specific force at body offset `offset` at every interior sample:
/// `R_IBᵀ (p̈ + [0, 0, g])` with `p̈` the second central difference of the
/// point's position.
fn specific_force_fd(traj: &Trajectory, offset: [f64; 3]) -> Vec<[f64; 3]> {
    let h = traj.reference().dt();
    let p: Vec<[f64; 3]> = traj.poses().iter().map(|q| point(q, offset)).collect();
    (1..p.len() - 1)
        .map(|k| {
            let acc: [f64; 3] =
                std::array::from_fn(|i| (p[k + 1][i] - 2.0 * p[k][i] + p[k - 1][i]) / (h * h));
            transpose_mul(&attitude(&traj.poses()[k]), [acc[0], acc[1], acc[2] + G])
        })
        .collect()
}

/// Body rates at every interior sample from `S(ω) = R_IBᵀ Ṙ_IB`, with `Ṙ`
/// by central differences and `ω` read off the skew part.
fn body_rates_fd(traj: &Trajectory) -> Vec<[f64; 3]> {
    let h = traj.reference().dt();
    let r: Vec<Mat> = traj.poses().iter().map(attitude).collect();
    (1..r.len() - 1)
        .map(|k| {
            let rd: Mat = std::array::from_fn(|i| {
                std::array::from_fn(|j| (r[k + 1][i][j] - r[k - 1][i][j]) / (2.0 * h))
            });
            let mut s = [[0.0; 3]; 3];
            for (i, row) in s.iter_mut().enumerate() {
                for (j, v) in row.iter_mut().enumerate() {
                    *v = (0..3).map(|m| r[k][m][i] * rd[m][j]).sum();
                }
            }
            [
                0.5 * (s[2][1] - s[1][2]),
                0.5 * (s[0][2] - s[2][0]),
                0.5 * (s[1][0] - s[0][1]),
            ]
        })
        .collect()
}

fn max_abs_diff<const N: usize>(a: &[[f64; N]], b: impl Fn(usize) -> [f64; N]) -> f64 {
    a.iter()
        .enumerate()
        .flat_map(|(k, row)| {
            let other = b(k);
            (0..N).map(move |i| (row[i] - other[i]).abs())
        })
        .fold(0.0, f64::max)
}

/// Largest magnitude of the finite difference with weights `w` over five
/// consecutive samples, over all samples and components.
fn largest_difference(samples: &[Vec<f64>], w: [f64; 5]) -> f64 {
    samples
        .windows(5)
        .flat_map(|s| (0..s[0].len()).map(move |i| (0..5).map(|j| w[j] * s[j][i]).sum::<f64>()))
        .fold(0.0, |m, d| m.max(d.abs()))
}

/// Time step of the finite-difference checks, s.
const H: f64 = 0.002;
/// Bound on the head's snap `|p''''|`, m/s⁴, asserted below from fourth
/// differences (the largest, 180 m/s⁴, is the jerk rate `6 · 0.8 g / 0.5²`
/// at the braking ramps).
const SNAP_BOUND: f64 = 250.0;
/// Bound on `|d³R_IB/dt³|`, 1/s³, asserted below from third differences.
const ROTATION_JERK_BOUND: f64 = 10.0;

/// Lever-arm terms against an independent route: the second central
/// difference of the head position, rotated into the body frame, plus
/// gravity, must equal the reported specific force to the difference's
/// truncation error `H²/12 · |p''''| ≤ 8.3e-5 m/s²` (rounding,
/// `4 ε |p| / H² < 1e-7`, is negligible); the body rates read from
/// `R_IBᵀ Ṙ_IB` by central differences must match to
/// `H²/6 · |R'''| ≤ 6.7e-6 rad/s`. The same route at the CG differs from
/// the head by up to 0.6 m/s², so the check sees the lever-arm terms
/// thousands of times over.
#[test]
fn head_motion_matches_finite_differences() {
    let f_tol = H * H / 12.0 * SNAP_BOUND;
    let omega_tol = H * H / 6.0 * ROTATION_JERK_BOUND;
    let mut largest_lever = 0.0_f64;
    for &scenario in Scenario::ALL {
        let traj = scenario.simulate(H).unwrap();
        let rows = traj.reference().samples();
        let offset = traj.head_offset();

        // The bounds behind the tolerances, from differences at step 2H.
        let h2 = 2.0 * H;
        let p: Vec<Vec<f64>> = traj
            .poses()
            .iter()
            .step_by(2)
            .map(|q| point(q, offset).to_vec())
            .collect();
        let r: Vec<Vec<f64>> = traj
            .poses()
            .iter()
            .step_by(2)
            .map(|q| attitude(q).concat())
            .collect();
        let snap = largest_difference(&p, [1.0, -4.0, 6.0, -4.0, 1.0]) / h2.powi(4);
        assert!(snap < SNAP_BOUND, "{scenario}: snap {snap}");
        let jerk = largest_difference(&r, [-1.0, 2.0, 0.0, -2.0, 1.0]) / (2.0 * h2.powi(3));
        assert!(jerk < ROTATION_JERK_BOUND, "{scenario}: R''' {jerk}");

        let f = specific_force_fd(&traj, offset);
        let f_err = max_abs_diff(&f, |k| [rows[k + 1][0], rows[k + 1][1], rows[k + 1][2]]);
        assert!(f_err < f_tol, "{scenario}: specific force off by {f_err}");
        let omega = body_rates_fd(&traj);
        let omega_err = max_abs_diff(&omega, |k| [rows[k + 1][3], rows[k + 1][4], rows[k + 1][5]]);
        assert!(
            omega_err < omega_tol,
            "{scenario}: rates off by {omega_err}"
        );

        let f_cg = specific_force_fd(&traj, [0.0; 3]);
        largest_lever = largest_lever.max(max_abs_diff(&f, |k| f_cg[k]));
    }
    assert!(
        largest_lever > 1000.0 * f_tol,
        "lever-arm terms only {largest_lever}"
    );
}

/// Trapezoid integral of channel `i` over the whole reference.
fn integral(rows: &[[f64; 6]], i: usize, dt: f64) -> f64 {
    rows.windows(2)
        .map(|w| 0.5 * dt * (w[0][i] + w[1][i]))
        .sum()
}

/// Every scenario: the documented length, finite values, a still phase of
/// at least 0.9 s at the start (`f = [0, 0, g]`, `ω = 0` exactly: constant
/// speed straight ahead), the same output on every run, and the same
/// motion whatever the sample step (internal steps are 1 ms for both steps
/// below, so samples at common times agree to rounding).
#[test]
fn every_scenario_is_finite_still_at_first_and_deterministic() {
    for &scenario in Scenario::ALL {
        let reference = scenario.reference(0.01).unwrap();
        let expected_len = (scenario.duration() / 0.01).round() as usize + 1;
        assert_eq!(reference.len(), expected_len, "{scenario}");
        assert_eq!(reference.t0(), 0.0);
        assert!((reference.duration() - scenario.duration()).abs() < 1e-9);
        assert!(reference.samples().iter().flatten().all(|v| v.is_finite()));
        for row in &reference.samples()[..90] {
            assert_eq!(row, &[0.0, 0.0, G, 0.0, 0.0, 0.0], "{scenario}");
        }
        assert_eq!(scenario.reference(0.01).unwrap(), reference, "{scenario}");

        let fine = scenario.reference(0.002).unwrap();
        for (k, row) in reference.samples().iter().enumerate() {
            let other = fine.samples()[5 * k];
            for i in 0..6 {
                assert!((row[i] - other[i]).abs() < 1e-9, "{scenario} sample {k}");
            }
        }
    }
}

/// On a flat road `f_z` leaves `g` only through body tilt (`k_φ a_y² ≤
/// 0.007 · 6.2² = 0.27 m/s²`) and the head's lever arm about the roll and
/// pitch axes, so it stays within 5 % of g, and its mean within 1 %.
#[test]
fn flat_road_keeps_f_z_near_g() {
    for &scenario in Scenario::ALL {
        let reference = scenario.reference(0.01).unwrap();
        let rows = reference.samples();
        let worst = rows.iter().map(|r| (r[2] - G).abs()).fold(0.0, f64::max);
        assert!(worst < 0.05 * G, "{scenario}: f_z off g by {worst}");
        let mean = integral(rows, 2, reference.dt()) / reference.duration();
        assert!((mean - G).abs() < 0.01 * G, "{scenario}: mean f_z {mean}");
    }
}

fn degrees(rad: f64) -> f64 {
    rad.to_degrees()
}

/// The paper's corner: the integrated yaw rate is 90° ± 1° (the driver
/// settles the heading to within a fraction of a degree; `ω_z` differs
/// from `ψ̇` by `cos φ cos θ ≥ 0.999`), and 99 % of it accrues inside the
/// nominal turn `1 s ≤ t ≤ 4 s`, over more than 2 s of it (the path's
/// smooth curvature ramps leave the first and last 0.2 s nearly straight).
#[test]
fn corner_turns_ninety_degrees_in_three_seconds() {
    let traj = Scenario::Corner.simulate(0.01).unwrap();
    let rows = traj.reference().samples();
    let yaw = degrees(integral(rows, 5, 0.01));
    assert!((yaw - 90.0).abs() < 1.0, "{yaw}");
    assert!((degrees(traj.poses().last().unwrap().yaw) - 90.0).abs() < 1.0);

    let mut cumulative = 0.0;
    let mut start = None;
    let mut end = None;
    for (k, w) in rows.windows(2).enumerate() {
        cumulative += degrees(0.5 * 0.01 * (w[0][5] + w[1][5]));
        let t = (k + 1) as f64 * 0.01;
        if start.is_none() && cumulative > 0.005 * yaw {
            start = Some(t);
        }
        if end.is_none() && cumulative > 0.995 * yaw {
            end = Some(t);
        }
    }
    let (start, end) = (start.unwrap(), end.unwrap());
    assert!(
        start >= 1.0 && end <= 4.0 && end - start > 2.0,
        "{start}..{end}"
    );
}

/// ISO 3888-1 at 80 km/h: no cone is hit. The car's footprint (width
/// w = 1.85 m, from 2.1 m ahead of the CG to 2.7 m behind it: a 4.8 m
/// saloon) keeps all four corners inside the lanes of sections 1, 3 and
/// 5–6 whenever a corner is level with them; the plateau reaches the 3.5 m
/// lane offset to 2 cm, and the car ends back in its lane within 2 cm.
#[test]
fn lane_change_passes_the_iso_gates() {
    let traj = Scenario::LaneChange.simulate(0.01).unwrap();
    let w = 1.85;
    let gate = 1.5 * 80.0 / 3.6;
    // (section start, end, lane centre, lane width), x from the first gate.
    let sections = [
        (0.0, 15.0, 0.0, 1.1 * w + 0.25),
        (45.0, 70.0, 3.5, 1.2 * w + 0.25),
        (95.0, 125.0, 0.0, 1.3 * w + 0.25),
    ];
    let mut plateau = f64::MIN;
    for pose in traj.poses() {
        let (sin, cos) = pose.yaw.sin_cos();
        for (ahead, left) in [
            (2.1, 0.5 * w),
            (2.1, -0.5 * w),
            (-2.7, 0.5 * w),
            (-2.7, -0.5 * w),
        ] {
            let x = pose.position[0] + cos * ahead - sin * left - gate;
            let y = pose.position[1] + sin * ahead + cos * left;
            for (start, end, centre, width) in sections {
                if (start..=end).contains(&x) {
                    assert!(
                        (y - centre).abs() <= 0.5 * width,
                        "corner at x = {x}: y = {y}, lane {centre} ± {}",
                        0.5 * width
                    );
                }
            }
        }
        if (45.0..=70.0).contains(&(pose.position[0] - gate)) {
            plateau = plateau.max(pose.position[1]);
        }
    }
    assert!((plateau - 3.5).abs() < 0.02, "{plateau}");
    assert!(traj.poses().last().unwrap().position[1].abs() < 0.02);
}

/// Braking from 100 km/h at 0.8 g: the CG deceleration (central
/// differences of the speed, error `h²/6 · |a''| ≤ 3e-5 m/s²` at 1 ms)
/// peaks at 0.8 g; the car stops after `v₀ · 1 s + v₀²/(2 · 0.8 g) +
/// v₀ · 0.25 s` (the deceleration is symmetric in time, so the mean speed
/// while braking is `v₀/2` over `v₀/(0.8 g) + 0.5 s`); and the head's
/// `f_x` is −0.8 g plus what the body pitch adds, bounded by
/// `g sin θ_max + r_z |θ̈|_max + |r_x| θ̇²_max` from the pose track.
#[test]
fn braking_peaks_at_eight_tenths_g() {
    let dt = 1e-3;
    let traj = Scenario::Braking.simulate(dt).unwrap();
    let poses = traj.poses();
    let decel = poses
        .windows(3)
        .map(|p| (p[2].speed - p[0].speed) / (2.0 * dt))
        .fold(f64::MAX, f64::min);
    assert!((decel + 0.8 * G).abs() < 1e-4, "{decel}");

    let v0 = 100.0 / 3.6;
    let stop = v0 + v0 * v0 / (2.0 * 0.8 * G) + 0.25 * v0;
    let last = poses.last().unwrap();
    assert_eq!(last.speed, 0.0);
    assert!(
        (last.position[0] - stop).abs() < 1e-6,
        "{} vs {stop}",
        last.position[0]
    );
    assert!(poses
        .iter()
        .all(|p| p.position[1] == 0.0 && p.yaw == 0.0 && p.roll == 0.0));

    let pitch_max = poses.iter().map(|p| p.pitch.abs()).fold(0.0, f64::max);
    let (mut rate_max, mut accel_max) = (0.0_f64, 0.0_f64);
    for p in poses.windows(3) {
        rate_max = rate_max.max(((p[2].pitch - p[0].pitch) / (2.0 * dt)).abs());
        let accel = (p[2].pitch - 2.0 * p[1].pitch + p[0].pitch) / (dt * dt);
        accel_max = accel_max.max(accel.abs());
    }
    let [r_x, _, r_z] = traj.head_offset();
    let body = G * pitch_max.sin() + r_z * accel_max + r_x.abs() * rate_max * rate_max;
    let f_x_min = traj
        .reference()
        .samples()
        .iter()
        .map(|r| r[0])
        .fold(f64::MAX, f64::min);
    assert!(
        f_x_min < -0.8 * G && f_x_min > -0.8 * G - body,
        "{f_x_min}, body {body}"
    );
    assert!(body < 0.05 * 0.8 * G, "pitch adds {body}");
}

/// 18 m slalom at 50 km/h: the CG's lateral extremes alternate sides,
/// come one cone spacing apart (18 m of path, 17.86 m along x for the
/// weave's 10° heading swing: `1 − Θ²/4`), and in the full-amplitude
/// part pass the cones' line by 1.0 m (the path's 0.997 m, `1 − Θ²/9`,
/// less a driver's tracking error of a few per cent).
#[test]
fn slalom_weaves_between_the_cones() {
    let traj = Scenario::Slalom.simulate(0.01).unwrap();
    let p = traj.poses();
    let extremes: Vec<[f64; 2]> = p
        .windows(3)
        .filter(|w| {
            (w[1].position[1] - w[0].position[1]) * (w[2].position[1] - w[1].position[1]) < 0.0
                && w[1].position[1].abs() > 0.5
        })
        .map(|w| [w[1].position[0], w[1].position[1]])
        .collect();
    assert_eq!(extremes.len(), 9, "{extremes:?}");
    // The first extreme comes at the end of the amplitude ramp.
    for pair in extremes[1..].windows(2) {
        assert!(pair[0][1] * pair[1][1] < 0.0, "{pair:?}");
        assert!((pair[1][0] - pair[0][0] - 17.86).abs() < 0.2, "{pair:?}");
    }
    let centre = 0.5 * (extremes[3][1] + extremes[4][1]);
    for e in &extremes[2..7] {
        let amplitude = (e[1] - centre).abs();
        assert!((amplitude - 1.0).abs() < 0.05, "{e:?}");
    }
}

/// The urban drive: one minute with a stop of at least 4 s (speed exactly
/// 0 and the head at rest), a 3.5 m lane change, a right and a left turn
/// of 90° each (the yaw settles to −90° between them and 0° after), a top
/// speed of 50 km/h, and accelerations of everyday driving (< 0.4 g).
#[test]
fn urban_mixes_stops_turns_and_a_lane_change() {
    let dt = 0.01;
    let traj = Scenario::Urban.simulate(dt).unwrap();
    let p = traj.poses();
    let rows = traj.reference().samples();
    assert_eq!(traj.reference().duration(), 60.0);
    let at = |t: f64| p[(t / dt).round() as usize];

    let stopped: Vec<usize> = (0..p.len())
        .filter(|&k| p[k].speed == 0.0 && k as f64 * dt > 30.0)
        .collect();
    assert!(stopped.len() as f64 * dt >= 4.0);
    for &k in stopped.iter().skip(200) {
        for (value, rest) in rows[k].iter().zip([0.0, 0.0, G, 0.0, 0.0, 0.0]) {
            assert!((value - rest).abs() < 1e-3, "t = {}", k as f64 * dt);
        }
    }
    assert!((at(16.0).position[1] - at(9.0).position[1] - 3.5).abs() < 0.02);
    assert!((degrees(at(30.0).yaw) + 90.0).abs() < 1.0);
    assert!(degrees(at(60.0).yaw).abs() < 1.0);
    let top = p.iter().map(|q| q.speed).fold(0.0, f64::max);
    assert!((top - 50.0 / 3.6).abs() < 1e-9);
    let horizontal = rows.iter().map(|r| r[0].hypot(r[1])).fold(0.0, f64::max);
    assert!(horizontal < 0.4 * G, "{horizontal}");
}

/// Names parse and print as documented; unknown names are refused.
#[test]
fn scenario_names() {
    let names: Vec<String> = Scenario::ALL.iter().map(|s| s.to_string()).collect();
    assert_eq!(
        names,
        ["corner", "lane-change", "braking", "slalom", "urban"]
    );
    for &s in Scenario::ALL {
        assert_eq!(s.name().parse::<Scenario>(), Ok(s));
    }
    assert!("Corner".parse::<Scenario>().is_err());
}

/// Sample steps outside the accepted range are refused, not silently used.
#[test]
fn bad_steps_are_refused() {
    for dt in [0.0, -0.01, f64::NAN, 1e-5, 2.0] {
        assert!(Scenario::Corner.reference(dt).is_err(), "{dt}");
    }
}
