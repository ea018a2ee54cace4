//! Bad configuration files: each error names the line, column and field of
//! the offending text and says what is wrong.
//!
//! Every case edits one line of a valid file (`BASE`, a hexapod on a rail)
//! and checks the located error against the edited text itself, so a wrong
//! line or column shows up as a mismatch with the edit.

use std::path::Path;

use kinematics_gen::{parse_config, ConfigError, HexapodLimits};

const BASE: &str = r#"name = "rail-hexapod"
crp_offset = [-0.185, 0.40, 1.4]

[[stages]]
kind = "prismatic"
name = "rail"
axis = [1, 0, 0]

[[stages]]
kind = "hexapod"

# Translations in m, m/s, m/s²; rotations in deg, deg/s, deg/s².
[limits]
rail = { position = 2.0, velocity = 1.5, acceleration = 4.0 }
x_h = { position = 0.28, velocity = 0.5, acceleration = 5.0 }
y_h = { position = 0.28, velocity = 0.5, acceleration = 5.0 }
z_h = { position = 0.28, velocity = 0.5, acceleration = 5.0 }
phi = { position = 20.0, velocity = 30.0, acceleration = 300.0 }
theta = { position = 20.0, velocity = 30.0, acceleration = 300.0 }
psi = { position = 20.0, velocity = 30.0, acceleration = 300.0 }
"#;

/// `BASE` with the first occurrence of `from` replaced by `to`.
fn edit(from: &str, to: &str) -> String {
    assert!(BASE.contains(from), "`{from}` is not in BASE");
    BASE.replacen(from, to, 1)
}

fn error_of(text: &str) -> ConfigError {
    match parse_config(text, Path::new("bad.toml")) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e,
    }
}

/// Asserts that the error points at the first occurrence of `at` on the
/// line that contains `line_with`, names `field`, and has `message`.
fn assert_error(text: &str, line_with: &str, at: &str, field: &str, message: &str) {
    let e = error_of(text);
    let (index, line) = text
        .lines()
        .enumerate()
        .find(|(_, l)| l.contains(line_with))
        .unwrap_or_else(|| panic!("no line with `{line_with}`"));
    let column = line.find(at).expect("`at` is on the line") + 1;
    assert_eq!(
        (e.line, e.column, e.field.as_str()),
        (index + 1, column, field),
        "{e}"
    );
    assert_eq!(e.message, message, "{e}");
    assert!(e
        .to_string()
        .starts_with(&format!("bad.toml:{}:{column}: {field}: ", index + 1)));
}

#[test]
fn base_is_valid() {
    let chain = parse_config(BASE, Path::new("base.toml")).unwrap();
    assert_eq!(chain.dofs().len(), 7);
}

#[test]
fn unknown_stage() {
    let text = edit(r#"kind = "hexapod""#, r#"kind = "hexapd""#);
    assert_error(
        &text,
        "hexapd",
        "\"hexapd\"",
        "stages[1].kind",
        "unknown stage `hexapd`: expected one of xy-drive, yaw-drive, hexapod, prismatic, revolute, offset",
    );
}

#[test]
fn dof_without_limits() {
    let text = edit(
        "rail = { position = 2.0, velocity = 1.5, acceleration = 4.0 }\n",
        "",
    );
    assert_error(
        &text,
        "[limits]",
        "[limits]",
        "limits.rail",
        "DoF `rail` has no limits (position, velocity and acceleration are required)",
    );
}

#[test]
fn limit_without_acceleration() {
    let text = edit(", acceleration = 4.0 }", " }");
    assert_error(
        &text,
        "rail = {",
        "{",
        "limits.rail.acceleration",
        "missing field `acceleration`",
    );
}

#[test]
fn empty_range() {
    let text = edit("rail = { position = 2.0", "rail = { position = [1.0, -1.0]");
    assert_error(
        &text,
        "rail = {",
        "[1.0",
        "limits.rail.position",
        "DoF `rail`: position range is empty: min 1 >= max -1",
    );
    let text = edit("velocity = 1.5", "velocity = [0.5, 0.5]");
    assert_error(
        &text,
        "rail = {",
        "[0.5",
        "limits.rail.velocity",
        "DoF `rail`: velocity range is empty: min 0.5 >= max 0.5",
    );
}

#[test]
fn range_without_neutral() {
    let text = edit("rail = { position = 2.0", "rail = { position = [0.5, 2.0]");
    assert_error(
        &text,
        "rail = {",
        "[0.5",
        "limits.rail.position",
        "DoF `rail`: position range must contain 0 (the neutral state)",
    );
}

/// `nan` and `inf` are valid TOML floats, so the chain rejects them.
#[test]
fn non_finite_numbers() {
    let text = edit("velocity = 1.5", "velocity = nan");
    assert_error(
        &text,
        "rail = {",
        "nan",
        "limits.rail.velocity",
        "rail.velocity: numbers must be finite",
    );
    let text = edit("acceleration = 4.0", "acceleration = -inf");
    assert_error(
        &text,
        "rail = {",
        "-inf",
        "limits.rail.acceleration",
        "rail.acceleration: numbers must be finite",
    );
    let text = edit("[-0.185, 0.40, 1.4]", "[-0.185, inf, 1.4]");
    assert_error(
        &text,
        "crp_offset",
        "[",
        "crp_offset[1]",
        "crp_offset[1]: numbers must be finite",
    );
    let text = edit(
        "[[stages]]\nkind = \"hexapod\"",
        "[[stages]]\nkind = \"offset\"\ntranslation = [0.0, nan, 0.0]\n\n[[stages]]\nkind = \"hexapod\"",
    );
    assert_error(
        &text,
        "translation",
        "[",
        "stages[1].translation",
        "offset: numbers must be finite",
    );
}

#[test]
fn pitch_limit_reaching_90_degrees() {
    let text = edit("theta = { position = 20.0", "theta = { position = 90.0");
    assert_error(
        &text,
        "theta = {",
        "90.0",
        "limits.theta.position",
        "DoF `theta`: pitch limit 90° reaches the z-y'-x'' Euler singularity at ±90°",
    );
    let text = edit(
        "theta = { position = 20.0",
        "theta = { position = [-10.0, 95.0]",
    );
    assert_error(
        &text,
        "theta = {",
        "[",
        "limits.theta.position",
        "DoF `theta`: pitch limit 95° reaches the z-y'-x'' Euler singularity at ±90°",
    );
    // Just below the singularity is accepted.
    parse_config(
        &edit("theta = { position = 20.0", "theta = { position = 89.9"),
        Path::new("ok.toml"),
    )
    .unwrap();
}

#[test]
fn unknown_fields() {
    let text = edit("crp_offset", "crp_ofset");
    assert_error(
        &text,
        "crp_ofset",
        "crp_ofset",
        "crp_ofset",
        "unknown field `crp_ofset`, expected one of `name`, `gravity`, `crp_offset`, `dof_order`, `stages`, `limits`, `washout`, `mpc`, `hexapod_geometry`, `hexapod_limits`",
    );
    let text = edit("axis = [1, 0, 0]", "axis = [1, 0, 0]\nspeed = 3.0");
    assert_error(
        &text,
        "speed",
        "speed",
        "stages[0].speed",
        "unknown field `speed`, expected one of `kind`, `name`, `axis`, `translation`, `rotation`, `names`",
    );
    let text = edit("velocity = 1.5,", "velocity = 1.5, jerk = 30.0,");
    assert_error(
        &text,
        "jerk",
        "jerk",
        "limits.rail.jerk",
        "unknown field `jerk`, expected one of `position`, `velocity`, `acceleration`",
    );
}

#[test]
fn wrong_types() {
    let text = edit("velocity = 1.5", r#"velocity = "fast""#);
    assert_error(
        &text,
        "fast",
        "\"fast\"",
        "limits.rail.velocity",
        "a number b (the range [-b, b]) or a range [min, max]",
    );
    let text = edit("axis = [1, 0, 0]", r#"axis = "x""#);
    assert_error(
        &text,
        "axis",
        "\"x\"",
        "stages[0].axis",
        "invalid type: string \"x\", expected an array of length 3",
    );
}

#[test]
fn missing_top_level_field() {
    let text = edit("name = \"rail-hexapod\"\n", "");
    assert_error(
        &text,
        "crp_offset",
        "crp_offset",
        "name",
        "missing field `name`",
    );
}

#[test]
fn limits_of_an_unknown_dof() {
    let text = edit("rail = {", "rial = {");
    assert_error(
        &text,
        "rial",
        "{",
        "limits.rial",
        "unknown DoF `rial`: the chain's DoFs are rail, x_h, y_h, z_h, phi, theta, psi",
    );
}

#[test]
fn duplicate_dof_names() {
    let text = edit(
        "[[stages]]\nkind = \"hexapod\"",
        "[[stages]]\nkind = \"prismatic\"\nname = \"rail\"\naxis = [0, 1, 0]\n\n[[stages]]\nkind = \"hexapod\"",
    );
    // The second stage that uses the name is the one to change.
    let e = error_of(&text);
    let second = text
        .lines()
        .enumerate()
        .filter(|(_, l)| *l == r#"name = "rail""#)
        .nth(1)
        .map(|(i, _)| i + 1);
    assert_eq!(
        (Some(e.line), e.column, e.field.as_str()),
        (second, 8, "stages[1].name")
    );
    assert_eq!(e.message, "DoF name `rail` is used twice");
    let order = r#"dof_order = ["rail", "rail", "x_h", "y_h", "z_h", "phi", "theta", "psi"]"#;
    let text = edit("crp_offset", &format!("{order}\ncrp_offset"));
    assert_error(
        &text,
        "dof_order",
        "[",
        "dof_order",
        "DoF name `rail` is used twice",
    );
}

#[test]
fn dof_order_missing_a_dof() {
    let order = r#"dof_order = ["x_h", "y_h", "z_h", "phi", "theta", "psi"]"#;
    let text = edit("crp_offset", &format!("{order}\ncrp_offset"));
    assert_error(
        &text,
        "dof_order",
        "[",
        "dof_order",
        "DoF `rail` is missing from the DoF order",
    );
    let order = r#"dof_order = ["rial", "x_h", "y_h", "z_h", "phi", "theta", "psi"]"#;
    let text = edit("crp_offset", &format!("{order}\ncrp_offset"));
    assert_error(&text, "dof_order", "[", "dof_order", "unknown DoF `rial`");
}

#[test]
fn axis_not_unit() {
    let text = edit("axis = [1, 0, 0]", "axis = [1, 1, 0]");
    assert_error(
        &text,
        "axis",
        "[",
        "stages[0].axis",
        "DoF `rail`: axis [1.0, 1.0, 0.0] must be a finite unit vector",
    );
}

#[test]
fn prismatic_without_name_or_axis() {
    let text = edit("name = \"rail\"\n", "");
    assert_error(
        &text,
        "prismatic",
        "\"prismatic\"",
        "stages[0].name",
        "missing field `name` (the DoF name)",
    );
    let text = edit("axis = [1, 0, 0]\n", "");
    assert_error(
        &text,
        "prismatic",
        "\"prismatic\"",
        "stages[0].axis",
        "missing field `axis` (a unit vector [x, y, z])",
    );
}

#[test]
fn built_in_stage_with_axis() {
    let text = edit("kind = \"hexapod\"", "kind = \"hexapod\"\naxis = [0, 0, 1]");
    assert_error(
        &text,
        "axis = [0, 0, 1]",
        "[",
        "stages[1].axis",
        "stage `hexapod` takes no `axis` (only prismatic and revolute do)",
    );
}

#[test]
fn negative_gravity() {
    let text = edit("crp_offset", "gravity = -9.81\ncrp_offset");
    assert_error(
        &text,
        "gravity",
        "-9.81",
        "gravity",
        "gravity must be finite and non-negative, got -9.81",
    );
}

#[test]
fn invalid_dof_name() {
    let text = edit("name = \"rail\"", "name = \"rail car\"");
    assert_error(
        &text,
        "rail car",
        "\"rail car\"",
        "stages[0].name",
        "DoF name `rail car` must be non-empty ASCII letters, digits or `_`",
    );
}

#[test]
fn rename_with_wrong_count() {
    let text = edit(
        "kind = \"hexapod\"",
        "kind = \"hexapod\"\nnames = [\"a\", \"b\"]",
    );
    assert_error(
        &text,
        "names",
        "[",
        "stages[1].names",
        "stage `hexapod` has 6 DoFs but 2 names were given",
    );
}

/// A valid `[hexapod_geometry]` for `BASE` (the moog-class geometry to
/// 0.1 mm: every leg 0.7553 m long at neutral).
const GEOMETRY: &str = r#"
[hexapod_geometry]
base_joints = [
    [0.4566, -0.5950, 0.0],
    [0.4566, 0.5950, 0.0],
    [0.2870, 0.6929, 0.0],
    [-0.7436, 0.0979, 0.0],
    [-0.7436, -0.0979, 0.0],
    [0.2870, -0.6929, 0.0],
]
platform_joints = [
    [0.5313, -0.1424, 0.0],
    [0.5313, 0.1424, 0.0],
    [-0.1424, 0.5313, 0.0],
    [-0.3889, 0.3889, 0.0],
    [-0.3889, -0.3889, 0.0],
    [-0.1424, -0.5313, 0.0],
]
neutral_height = 0.60
leg_length = { min = 0.595, max = 0.915 }
leg_velocity = 0.30
leg_acceleration = 5.5
"#;

/// `BASE` with `GEOMETRY`, the first occurrence of `from` in `GEOMETRY`
/// replaced by `to`.
fn edit_geometry(from: &str, to: &str) -> String {
    assert!(GEOMETRY.contains(from), "`{from}` is not in GEOMETRY");
    format!("{BASE}{}", GEOMETRY.replacen(from, to, 1))
}

#[test]
fn geometry_is_valid() {
    let chain = parse_config(&edit_geometry("", ""), Path::new("ok.toml")).unwrap();
    let g = chain.hexapod_geometry().expect("the geometry is kept");
    assert_eq!(g.base_joints[3], [-0.7436, 0.0979, 0.0]);
    assert_eq!((g.leg_length.min, g.leg_length.max), (0.595, 0.915));
    assert_eq!(
        (g.neutral_height, g.leg_velocity, g.leg_acceleration),
        (0.6, 0.3, 5.5)
    );
    assert!(parse_config(BASE, Path::new("base.toml"))
        .unwrap()
        .hexapod_geometry()
        .is_none());
}

#[test]
fn geometry_needs_six_points_each() {
    let text = edit_geometry("    [0.2870, -0.6929, 0.0],\n", "");
    assert_error(
        &text,
        "base_joints",
        "[",
        "hexapod_geometry.base_joints",
        "5 points given: a hexapod has six legs, so six joints [x, y, z] (m)",
    );
    let text = edit_geometry(
        "    [-0.1424, -0.5313, 0.0],\n",
        "    [-0.1424, -0.5313, 0.0],\n    [0.0, 0.0, 0.0],\n",
    );
    assert_error(
        &text,
        "platform_joints",
        "[",
        "hexapod_geometry.platform_joints",
        "7 points given: a hexapod has six legs, so six joints [x, y, z] (m)",
    );
    let text = edit_geometry("[0.2870, 0.6929, 0.0]", "[0.2870, 0.6929]");
    let e = error_of(&text);
    assert_eq!(e.message, "invalid length 2, expected an array of length 3");
    assert_eq!(
        e.line,
        text.lines()
            .position(|l| l.contains("[0.2870, 0.6929]"))
            .unwrap()
            + 1
    );
}

#[test]
fn geometry_numbers_must_be_finite() {
    let text = edit_geometry("[-0.1424, 0.5313, 0.0]", "[-0.1424, nan, 0.0]");
    assert_error(
        &text,
        "nan",
        "[",
        "hexapod_geometry.platform_joints[2]",
        "hexapod_geometry.platform_joints[2]: numbers must be finite",
    );
    let text = edit_geometry("leg_velocity = 0.30", "leg_velocity = inf");
    assert_error(
        &text,
        "leg_velocity",
        "inf",
        "hexapod_geometry.leg_velocity",
        "hexapod_geometry.leg_velocity: numbers must be finite",
    );
}

#[test]
fn geometry_quantities_must_be_positive() {
    let text = edit_geometry("neutral_height = 0.60", "neutral_height = -0.60");
    assert_error(
        &text,
        "neutral_height",
        "-0.60",
        "hexapod_geometry.neutral_height",
        "hexapod_geometry.neutral_height must be positive, got -0.6",
    );
    let text = edit_geometry("leg_acceleration = 5.5", "leg_acceleration = 0");
    assert_error(
        &text,
        "leg_acceleration",
        "0",
        "hexapod_geometry.leg_acceleration",
        "hexapod_geometry.leg_acceleration must be positive, got 0",
    );
    let text = edit_geometry("min = 0.595", "min = -0.595");
    assert_error(
        &text,
        "leg_length",
        "-0.595",
        "hexapod_geometry.leg_length.min",
        "hexapod_geometry.leg_length.min must be positive, got -0.595",
    );
}

#[test]
fn leg_range_must_hold_the_neutral_legs() {
    let text = edit_geometry("max = 0.915", "max = 0.5");
    assert_error(
        &text,
        "leg_length",
        "{",
        "hexapod_geometry.leg_length",
        "leg length range is empty: min 0.595 m >= max 0.5 m",
    );
    let text = edit_geometry("min = 0.595", "min = 0.76");
    let e = error_of(&text);
    assert_error(
        &text,
        "leg_length",
        "{",
        "hexapod_geometry.leg_length",
        &e.message,
    );
    assert!(
        e.message.starts_with("leg 0 is 0.755")
            && e.message
                .ends_with(" m long at q = 0, not inside the leg length range (0.76, 0.915) m"),
        "{e}"
    );
}

/// Every platform joint at the platform centre: the six legs meet in one
/// point, so nothing holds the platform's rotations.
#[test]
fn singular_geometry() {
    let mut text = format!("{BASE}{GEOMETRY}");
    for p in [
        "0.5313, -0.1424",
        "0.5313, 0.1424",
        "-0.1424, 0.5313",
        "-0.3889, 0.3889",
        "-0.3889, -0.3889",
        "-0.1424, -0.5313",
    ] {
        text = text.replacen(p, "0.0, 0.0", 1);
    }
    let text = text.replace("max = 0.915", "max = 1.0");
    let e = error_of(&text);
    assert_error(
        &text,
        "[hexapod_geometry]",
        "[",
        "hexapod_geometry",
        &e.message,
    );
    assert!(
        e.message
            .starts_with("the six legs are (nearly) linearly dependent at q = 0"),
        "{e}"
    );
}

#[test]
fn geometry_without_a_hexapod() {
    let text = format!(
        "name = \"rail\"\n[[stages]]\nkind = \"prismatic\"\nname = \"rail\"\naxis = [1, 0, 0]\n\
         [limits]\nrail = {{ position = 2.0, velocity = 1.5, acceleration = 4.0 }}\n{GEOMETRY}"
    );
    assert_error(
        &text,
        "[hexapod_geometry]",
        "[",
        "hexapod_geometry",
        "a hexapod geometry is given but the chain has no hexapod stage",
    );
}

#[test]
fn unknown_geometry_field() {
    let text = edit_geometry("leg_velocity", "leg_speed");
    assert_error(
        &text,
        "leg_speed",
        "leg_speed",
        "hexapod_geometry.leg_speed",
        "unknown field `leg_speed`, expected one of `base_joints`, `platform_joints`, `neutral_height`, `leg_length`, `leg_velocity`, `leg_acceleration`",
    );
}

/// `hexapod_limits` is `"box"` by default, `"legs"` needs a geometry, and
/// anything else is named with its line and field.
#[test]
fn hexapod_limits_modes() {
    let with = |mode: &str| {
        let text = edit_geometry("", "");
        text.replacen(
            "crp_offset = [-0.185, 0.40, 1.4]\n",
            &format!("crp_offset = [-0.185, 0.40, 1.4]\nhexapod_limits = {mode}\n"),
            1,
        )
    };
    let parse = |text: &str| parse_config(text, Path::new("ok.toml")).unwrap();
    assert_eq!(
        parse(&edit_geometry("", "")).hexapod_limits(),
        HexapodLimits::Box
    );
    assert_eq!(parse(&with("\"box\"")).hexapod_limits(), HexapodLimits::Box);
    assert_eq!(
        parse(&with("\"legs\"")).hexapod_limits(),
        HexapodLimits::Legs
    );
    assert_error(
        &with("\"tight\""),
        "hexapod_limits",
        "\"tight\"",
        "hexapod_limits",
        "unknown hexapod limits `tight`: expected \"box\" or \"legs\"",
    );
    let no_geometry = edit(
        "crp_offset = [-0.185, 0.40, 1.4]\n",
        "crp_offset = [-0.185, 0.40, 1.4]\nhexapod_limits = \"legs\"\n",
    );
    assert_error(
        &no_geometry,
        "hexapod_limits",
        "\"legs\"",
        "hexapod_limits",
        "hexapod limits `legs` drop the hexapod's position boxes, which needs legs: give a [hexapod_geometry]",
    );
}
