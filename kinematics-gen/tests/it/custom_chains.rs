//! Chains defined only in TOML, run through the tape interpreter, against
//! independent computations with the hand-written reference: rotation
//! matrices with hand-differentiated time derivatives composed by the
//! product rule (no body-frame recursion, no symbolic engine).
//!
//! Tolerance `EXACT = 1e-12` absolute: the outputs are O(10) (g plus
//! accelerations of a few m/s²), both sides do O(100) flops, so round-off is
//! ~1e-14; the margin is 100.

use crate::reference;

use std::path::Path;

use kinematics_gen::{parse_config, ChainDef, TapeChain, Variant};
use nalgebra::Vector3;
use reference::{
    assert_close, mrp, rigid_body, rot, rotation, Axis, ChainKind, Outputs, PointTrajectory, Rng,
    RotationTrajectory,
};

const EXACT: f64 = 1e-12;
const STATES: u64 = 200;

fn chain(toml: &str) -> ChainDef {
    parse_config(toml, Path::new("custom.toml")).unwrap()
}

/// A random state within the chain's position, velocity and acceleration
/// limits.
fn state(chain: &ChainDef, rng: &mut Rng) -> [Vec<f64>; 3] {
    let l = chain.dofs().iter().map(|d| d.limits);
    let within = |rng: &mut Rng, get: fn(&kinematics_gen::DofLimits) -> kinematics_gen::Range| {
        let (lo, hi): (Vec<f64>, Vec<f64>) = l.clone().map(|l| (get(&l).min, get(&l).max)).unzip();
        rng.within(&lo, &hi)
    };
    [
        within(rng, |l| l.position),
        within(rng, |l| l.velocity),
        within(rng, |l| l.acceleration),
    ]
}

/// Asserts the tape's outputs equal the reference's; returns the largest
/// error.
fn assert_outputs(what: &str, got: &kinematics_gen::Outputs, want: &Outputs) -> f64 {
    let pairs = [
        ("f_crp", got.f_crp, want.f_crp),
        ("f_mrp", got.f_mrp, want.f_mrp),
        ("omega", got.omega, want.omega),
        ("omega_dot", got.omega_dot, want.omega_dot),
    ];
    let mut worst: f64 = 0.0;
    for (name, g, w) in pairs {
        let g = Vector3::from(g);
        assert_close(&format!("{what} {name}"), &g, &w, EXACT);
        worst = worst.max((g - w).amax());
    }
    worst
}

const LIMITS: &str = r#"
[limits]
x_h = { position = 0.3, velocity = 0.6, acceleration = 5.0 }
y_h = { position = 0.3, velocity = 0.6, acceleration = 5.0 }
z_h = { position = 0.3, velocity = 0.6, acceleration = 5.0 }
phi = { position = 25.0, velocity = 40.0, acceleration = 300.0 }
theta = { position = 25.0, velocity = 40.0, acceleration = 300.0 }
psi = { position = 25.0, velocity = 40.0, acceleration = 300.0 }
"#;

/// A hexapod on a horizontal rail along `u = [0.6, 0.8, 0]` (not a
/// coordinate axis): `p = s u + p_h`, `R_IB = R_hex`, so
/// `p̈ = s̈ u + p̈_h` and the rotation is the hexapod's alone.
#[test]
fn hexapod_on_a_rail() {
    let chain = chain(&format!(
        r#"name = "rail-hexapod"
crp_offset = [-0.185, 0.40, 1.4]
[[stages]]
kind = "prismatic"
name = "rail"
axis = [0.6, 0.8, 0.0]
[[stages]]
kind = "hexapod"
{LIMITS}rail = {{ position = 3.0, velocity = 2.0, acceleration = 4.0 }}
"#
    ));
    let mut tape = TapeChain::new(&chain, Variant::Exact).unwrap();
    let r = Vector3::from(chain.crp_offset());
    let u = Vector3::new(0.6, 0.8, 0.0);
    let mut rng = Rng::new(1);
    let mut worst: f64 = 0.0;
    for _ in 0..STATES {
        let [q, qd, qdd] = state(&chain, &mut rng);
        let rail = PointTrajectory {
            p: u * q[0],
            v: u * qd[0],
            a: u * qdd[0],
        };
        let h = |x: &[f64]| x[1..].to_vec();
        let (hq, hqd, hqdd) = (h(&q), h(&qd), h(&qdd));
        let rt = rotation(ChainKind::Hexapod, &hq, &hqd, &hqdd);
        let path = rail.plus(&mrp(ChainKind::Hexapod, &hq, &hqd, &hqdd));
        let want = rigid_body(&rt, &path, r, chain.gravity());
        worst = worst.max(assert_outputs("rail", &tape.eval(&q, &qd, &qdd), &want));
    }
    println!("rail: max |tape - reference| = {worst:e}");
}

/// A yaw table (a revolute joint about z) on top of a hexapod, listed first
/// in `q`, with its own gravity: the Sapphire Space without its xy-drive,
/// `R_IB = R_hex Rz(table)`.
#[test]
fn yaw_table_on_a_hexapod() {
    let chain = chain(&format!(
        r#"name = "yaw-table"
gravity = 9.80665
crp_offset = [0.3, -0.2, 1.1]
dof_order = ["table", "x_h", "y_h", "z_h", "phi", "theta", "psi"]
[[stages]]
kind = "hexapod"
[[stages]]
kind = "revolute"
name = "table"
axis = [0, 0, 1]
{LIMITS}table = {{ position = 170.0, velocity = 60.0, acceleration = 120.0 }}
"#
    ));
    let mut tape = TapeChain::new(&chain, Variant::Exact).unwrap();
    let r = Vector3::from(chain.crp_offset());
    let mut rng = Rng::new(2);
    let mut worst: f64 = 0.0;
    for _ in 0..STATES {
        let [q, qd, qdd] = state(&chain, &mut rng);
        // The yaw-above order: [x_d, y_d, psi_d, x_h, …, psi], x_d = y_d = 0.
        let nine = |x: &[f64]| [&[0.0, 0.0, x[0]][..], &x[1..]].concat();
        let want = reference::exact(
            ChainKind::YawAbove,
            &nine(&q),
            &nine(&qd),
            &nine(&qdd),
            r,
            9.80665,
        );
        worst = worst.max(assert_outputs(
            "yaw table",
            &tape.eval(&q, &qd, &qdd),
            &want,
        ));
    }
    println!("yaw table: max |tape - reference| = {worst:e}");
}

/// A hexapod, a fixed offset (translation `t0`, z-y'-x'' rotation
/// `R0 = Rz(30°) Ry(−10°) Rx(5°)`), a revolute joint about the generic unit
/// axis `u = [0.48, 0.6, 0.64]` (the generator's Rodrigues path), and a
/// prismatic joint along `w = [0, 0.6, 0.8]` in the turned frame:
/// `R_IB = R_hex R0 Rot(u, a)`, `p = p_h + R_hex t0 + R_IB w s`, each
/// product differentiated by the product rule.
const SWING: &str = r#"name = "swing"
crp_offset = [-0.185, 0.40, 1.4]
[[stages]]
kind = "hexapod"
[[stages]]
kind = "offset"
translation = [0.1, -0.2, 0.5]
rotation = [30.0, -10.0, 5.0]
[[stages]]
kind = "revolute"
name = "swing"
axis = [0.48, 0.6, 0.64]
[[stages]]
kind = "prismatic"
name = "slide"
axis = [0.0, 0.6, 0.8]
"#;

fn swing_chain() -> ChainDef {
    chain(&format!(
        "{SWING}{LIMITS}swing = {{ position = 60.0, velocity = 50.0, acceleration = 200.0 }}
slide = {{ position = 0.5, velocity = 0.8, acceleration = 6.0 }}\n"
    ))
}

/// The swing chain's attitude (with derivatives), its MRP path, and the
/// slide's own motion `w s(t)` in the cabin frame.
fn swing_reference(
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> (RotationTrajectory, PointTrajectory, PointTrajectory) {
    let deg = std::f64::consts::PI / 180.0;
    let r0 = rot(Axis::Z, 30.0 * deg) * rot(Axis::Y, -10.0 * deg) * rot(Axis::X, 5.0 * deg);
    let (hq, hqd, hqdd) = (&q[..6], &qd[..6], &qdd[..6]);
    let hex = rotation(ChainKind::Hexapod, hq, hqd, hqdd);
    let u = Vector3::new(0.48, 0.6, 0.64);
    let w = Vector3::new(0.0, 0.6, 0.8);
    let turned = hex
        .then(RotationTrajectory::fixed(r0))
        .then(RotationTrajectory::about(u, q[6], qd[6], qdd[6]));
    let slide = PointTrajectory {
        p: w * q[7],
        v: w * qd[7],
        a: w * qdd[7],
    };
    let offset = hex.apply(&PointTrajectory::fixed(Vector3::new(0.1, -0.2, 0.5)));
    let path = mrp(ChainKind::Hexapod, hq, hqd, hqdd)
        .plus(&offset)
        .plus(&turned.apply(&slide));
    (turned, path, slide)
}

#[test]
fn revolute_about_a_generic_axis_with_a_slide_on_top() {
    let chain = swing_chain();
    let mut tape = TapeChain::new(&chain, Variant::Exact).unwrap();
    let r = Vector3::from(chain.crp_offset());
    let mut rng = Rng::new(3);
    let mut worst: f64 = 0.0;
    for _ in 0..STATES {
        let [q, qd, qdd] = state(&chain, &mut rng);
        let (rt, path, _) = swing_reference(&q, &qd, &qdd);
        let want = rigid_body(&rt, &path, r, chain.gravity());
        worst = worst.max(assert_outputs("swing", &tape.eval(&q, &qd, &qdd), &want));
    }
    println!("swing: max |tape - reference| = {worst:e}");
}

/// The paper variant drops the rotating-frame terms of commanded
/// translations only: on the swing chain, exact − paper is the transport
/// acceleration of the slide in the cabin frame,
/// `ω̇ × t + ω × (ω × t) + 2 ω × ṫ` with `t = w s` (the fixed offset keeps its
/// terms; the hexapod translations sit on the ground, where `ω = 0`).
#[test]
fn paper_variant_drops_the_transport_terms_of_commanded_slides() {
    let chain = swing_chain();
    let mut exact = TapeChain::new(&chain, Variant::Exact).unwrap();
    let mut paper = TapeChain::new(&chain, Variant::Paper).unwrap();
    let r = Vector3::from(chain.crp_offset());
    let mut rng = Rng::new(4);
    for _ in 0..STATES {
        let [q, qd, qdd] = state(&chain, &mut rng);
        let (rt, path, slide) = swing_reference(&q, &qd, &qdd);
        let want = rigid_body(&rt, &path, r, chain.gravity());
        let (w, wd) = (want.omega, want.omega_dot);
        let transport = wd.cross(&slide.p) + w.cross(&w.cross(&slide.p)) + 2.0 * w.cross(&slide.v);
        let (e, p) = (exact.eval(&q, &qd, &qdd), paper.eval(&q, &qd, &qdd));
        let diff = |a: [f64; 3], b: [f64; 3]| Vector3::from(a) - Vector3::from(b);
        assert_close("f_mrp gap", &diff(e.f_mrp, p.f_mrp), &transport, EXACT);
        assert_close("f_crp gap", &diff(e.f_crp, p.f_crp), &transport, EXACT);
        assert_eq!((e.omega, e.omega_dot), (p.omega, p.omega_dot));
        assert!(
            transport.amax() > 1e-3,
            "the slide's transport terms are generic"
        );
    }
}

/// Negative coordinate axes (the generator's signed coordinate path),
/// renamed hexapod DoFs and a DoF order that reverses the stage order: a
/// hexapod named `hx … yaw`, a revolute joint about `−y`, a prismatic joint
/// along `−z`; `R_IB = R_hex Rot(−e_y, a)`, `p = p_h + R_IB (−e_z) s`.
#[test]
fn negative_axes_renamed_and_reordered_dofs() {
    let chain = chain(
        r#"name = "reversed"
crp_offset = [0.2, 0.1, -0.5]
dof_order = ["drop", "nod", "yaw", "pitch", "roll", "hz", "hy", "hx"]
[[stages]]
kind = "hexapod"
names = ["hx", "hy", "hz", "roll", "pitch", "yaw"]
[[stages]]
kind = "revolute"
name = "nod"
axis = [0, -1, 0]
[[stages]]
kind = "prismatic"
name = "drop"
axis = [0, 0, -1]
[limits]
hx = { position = 0.3, velocity = 0.6, acceleration = 5.0 }
hy = { position = 0.3, velocity = 0.6, acceleration = 5.0 }
hz = { position = 0.3, velocity = 0.6, acceleration = 5.0 }
roll = { position = 25.0, velocity = 40.0, acceleration = 300.0 }
pitch = { position = 25.0, velocity = 40.0, acceleration = 300.0 }
yaw = { position = 25.0, velocity = 40.0, acceleration = 300.0 }
nod = { position = 45.0, velocity = 50.0, acceleration = 200.0 }
drop = { position = 0.4, velocity = 0.5, acceleration = 4.0 }
"#,
    );
    let mut tape = TapeChain::new(&chain, Variant::Exact).unwrap();
    let r = Vector3::from(chain.crp_offset());
    let mut rng = Rng::new(5);
    let mut worst: f64 = 0.0;
    for _ in 0..STATES {
        let [q, qd, qdd] = state(&chain, &mut rng);
        // q = [drop, nod, yaw, pitch, roll, hz, hy, hx]; the hexapod's own
        // order is [hx, hy, hz, roll, pitch, yaw].
        let hex = |x: &[f64]| vec![x[7], x[6], x[5], x[4], x[3], x[2]];
        let (hq, hqd, hqdd) = (hex(&q), hex(&qd), hex(&qdd));
        let down = -Vector3::z();
        let rt = rotation(ChainKind::Hexapod, &hq, &hqd, &hqdd).then(RotationTrajectory::about(
            -Vector3::y(),
            q[1],
            qd[1],
            qdd[1],
        ));
        let slide = PointTrajectory {
            p: down * q[0],
            v: down * qd[0],
            a: down * qdd[0],
        };
        let path = mrp(ChainKind::Hexapod, &hq, &hqd, &hqdd).plus(&rt.apply(&slide));
        let want = rigid_body(&rt, &path, r, chain.gravity());
        worst = worst.max(assert_outputs("reversed", &tape.eval(&q, &qd, &qdd), &want));
    }
    println!("reversed: max |tape - reference| = {worst:e}");
}

/// Config units: rotational limits are degrees (deg, deg/s, deg/s²) and
/// become radians; translational limits stay in m, m/s, m/s²; a number `b`
/// is `[−b, b]`, a pair is `[min, max]`.
#[test]
fn config_rotations_are_in_degrees() {
    let chain = chain(
        r#"name = "units"
[[stages]]
kind = "prismatic"
name = "rail"
axis = [1, 0, 0]
[[stages]]
kind = "revolute"
name = "turn"
axis = [0, 0, 1]
[limits]
rail = { position = [-1.5, 2.0], velocity = 1.5, acceleration = 4.0 }
turn = { position = [-90.0, 180.0], velocity = 45.0, acceleration = 360.0 }
"#,
    );
    let [rail, turn] = [0, 1].map(|i| chain.dofs()[i].limits);
    assert_eq!((rail.position.min, rail.position.max), (-1.5, 2.0));
    assert_eq!((rail.velocity.min, rail.velocity.max), (-1.5, 1.5));
    assert_eq!(rail.acceleration.max, 4.0);
    let pi = std::f64::consts::PI;
    assert_eq!((turn.position.min, turn.position.max), (-pi / 2.0, pi));
    assert_eq!(turn.velocity.max, pi / 4.0);
    assert_eq!(turn.acceleration.max, 2.0 * pi);
}
