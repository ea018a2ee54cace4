//! TOML configuration files of motion systems.
//!
//! ```toml
//! name = "rail-hexapod"
//! gravity = 9.81                    # m/s², optional (default 9.81)
//! crp_offset = [-0.185, 0.40, 1.4]  # m, from MRP to CRP in the body frame
//! dof_order = ["rail", "x_h", "y_h", "z_h", "phi", "theta", "psi"]  # optional
//!
//! [[stages]]
//! kind = "prismatic"     # xy-drive | yaw-drive | hexapod | prismatic | revolute | offset
//! name = "rail"
//! axis = [1, 0, 0]
//!
//! [[stages]]
//! kind = "hexapod"
//!
//! # Translations in m, m/s, m/s²; rotations in deg, deg/s, deg/s².
//! # A number b means [-b, b]; [min, max] is accepted too.
//! [limits]
//! rail = { position = 2.0, velocity = 1.5, acceleration = 4.0 }
//! x_h = { position = 0.28, velocity = 0.5, acceleration = 5.0 }
//! # … one entry per DoF
//! ```
//!
//! A chain with one hexapod stage may give the geometry of its legs
//! (docs/CONVENTIONS.md, "Hexapod legs"; leg `i` joins `base_joints[i]` to
//! `platform_joints[i]`), for the generated leg lengths and Jacobians:
//!
//! ```toml
//! [hexapod_geometry]
//! base_joints = [[0.74, -0.10, 0.0], …]      # 6 points, m, base frame (origin at the base centre)
//! platform_joints = [[0.39, -0.39, 0.0], …]  # 6 points, m, platform (MRP) frame
//! neutral_height = 0.60                      # m, MRP above the base origin at q = 0
//! leg_length = { min = 0.595, max = 0.915 }  # m, every leg strictly inside at q = 0
//! leg_velocity = 0.30                        # m/s
//! leg_acceleration = 5.5                     # m/s²
//! ```
//!
//! With a geometry, `hexapod_limits = "legs"` (at the top level; default
//! `"box"`) drops the hexapod's position boxes as limits, so the legs alone
//! bound its poses; the `[limits]` positions stay the scales of the cost.
//!
//! Stages: `xy-drive` (DoFs `x_d`, `y_d`), `yaw-drive` (`psi_d`), `hexapod`
//! (`x_h`, `y_h`, `z_h`, `phi`, `theta`, `psi`), `prismatic` and `revolute`
//! (`name`, `axis`), `offset` (`translation` in m, `rotation` as z-y'-x''
//! Euler angles `[psi, theta, phi]` in deg). Any stage takes `names = [...]`
//! to rename its DoFs.
//!
//! An `[mpc]` table holds the cueing controller's settings for this
//! simulator and a `[washout]` table the parameters of the classical
//! washout baseline; the chain ignores both, and `cuegen-mpc` and
//! `cuegen-washout` read them (`mpc::SettingsBuilder::from_config`,
//! `washout::WashoutSettingsBuilder::from_config`), locating their errors with
//! [`ConfigError::at`] and [`ConfigError::from_toml`].

use std::collections::BTreeMap;
use std::ops::Range as Span;
use std::path::Path;

use serde::Deserialize;
use toml::Spanned;

use crate::chain::{ChainDef, DofLimits, Range};
use crate::error::{ChainError, ConfigError, Error};
use crate::legs::HexapodGeometry;
use crate::stage::{DofKind, Stage};
use cuegen_runtime::HexapodLimits;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawConfig {
    name: Spanned<String>,
    gravity: Option<Spanned<f64>>,
    crp_offset: Option<Spanned<[f64; 3]>>,
    dof_order: Option<Spanned<Vec<String>>>,
    stages: Spanned<Vec<Spanned<RawStage>>>,
    limits: Spanned<BTreeMap<String, Spanned<RawLimits>>>,
    /// Parameters of the classical washout filter: accepted here (as a
    /// table), read and checked by the `cuegen-washout` crate (`WashoutSettings`).
    #[serde(rename = "washout")]
    _washout: Option<toml::Table>,
    /// The controller's table: not the chain's, read by `cuegen-mpc`.
    #[serde(rename = "mpc")]
    _mpc: Option<toml::Table>,
    hexapod_geometry: Option<Spanned<RawGeometry>>,
    hexapod_limits: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGeometry {
    base_joints: Spanned<Vec<Spanned<[f64; 3]>>>,
    platform_joints: Spanned<Vec<Spanned<[f64; 3]>>>,
    neutral_height: Spanned<f64>,
    leg_length: Spanned<RawLegLength>,
    leg_velocity: Spanned<f64>,
    leg_acceleration: Spanned<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLegLength {
    min: Spanned<f64>,
    max: Spanned<f64>,
}

impl RawGeometry {
    /// The geometry, or an error at a joint list that does not have six
    /// points.
    fn geometry(&self, src: &Source<'_>) -> Result<HexapodGeometry, ConfigError> {
        let six = |name: &str, joints: &Spanned<Vec<Spanned<[f64; 3]>>>| {
            let points: Vec<[f64; 3]> = joints.get_ref().iter().map(|p| *p.get_ref()).collect();
            <[[f64; 3]; 6]>::try_from(points).map_err(|points| {
                src.error(
                    joints.span(),
                    &format!("hexapod_geometry.{name}"),
                    format!(
                        "{} points given: a hexapod has six legs, so six joints [x, y, z] (m)",
                        points.len()
                    ),
                )
            })
        };
        Ok(HexapodGeometry {
            base_joints: six("base_joints", &self.base_joints)?,
            platform_joints: six("platform_joints", &self.platform_joints)?,
            neutral_height: *self.neutral_height.get_ref(),
            leg_length: Range {
                min: *self.leg_length.get_ref().min.get_ref(),
                max: *self.leg_length.get_ref().max.get_ref(),
            },
            leg_velocity: *self.leg_velocity.get_ref(),
            leg_acceleration: *self.leg_acceleration.get_ref(),
        })
    }

    /// The span of the field at the dotted path `field` below
    /// `hexapod_geometry.` (`base_joints[2]`, `leg_length.min`).
    fn span(&self, field: &str) -> Option<Span<usize>> {
        let point = |joints: &Spanned<Vec<Spanned<[f64; 3]>>>, index: &str| {
            let i: usize = index.strip_suffix(']')?.parse().ok()?;
            joints.get_ref().get(i).map(Spanned::span)
        };
        let l = self.leg_length.get_ref();
        match field {
            "neutral_height" => Some(self.neutral_height.span()),
            "leg_length" => Some(self.leg_length.span()),
            "leg_length.min" => Some(l.min.span()),
            "leg_length.max" => Some(l.max.span()),
            "leg_velocity" => Some(self.leg_velocity.span()),
            "leg_acceleration" => Some(self.leg_acceleration.span()),
            _ => match field.split_once('[')? {
                ("base_joints", i) => point(&self.base_joints, i),
                ("platform_joints", i) => point(&self.platform_joints, i),
                _ => None,
            },
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStage {
    kind: Spanned<String>,
    name: Option<Spanned<String>>,
    axis: Option<Spanned<[f64; 3]>>,
    translation: Option<Spanned<[f64; 3]>>,
    rotation: Option<Spanned<[f64; 3]>>,
    names: Option<Spanned<Vec<String>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLimits {
    position: Spanned<Bound>,
    velocity: Spanned<Bound>,
    acceleration: Spanned<Bound>,
}

#[derive(Deserialize, Clone, Copy)]
#[serde(
    untagged,
    expecting = "a number b (the range [-b, b]) or a range [min, max]"
)]
enum Bound {
    Symmetric(f64),
    Range([f64; 2]),
}

impl Bound {
    fn range(self, scale: f64) -> Range {
        match self {
            Bound::Symmetric(b) => Range::symmetric(b * scale),
            Bound::Range([lo, hi]) => Range {
                min: lo * scale,
                max: hi * scale,
            },
        }
    }
}

const STAGE_KINDS: &str = "xy-drive, yaw-drive, hexapod, prismatic, revolute, offset";

/// Locates byte offsets of a file for error messages.
struct Source<'a> {
    file: &'a Path,
    text: &'a str,
}

impl Source<'_> {
    fn error(&self, span: Span<usize>, field: &str, message: impl Into<String>) -> ConfigError {
        ConfigError::at(self.file, self.text, span.start, field, message)
    }
}

/// Parses a configuration file.
///
/// Every error names the file, line, column and field and says what is
/// wrong.
pub fn load_config(path: &Path) -> Result<ChainDef, Error> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.to_owned(),
        source,
    })?;
    Ok(parse_config(&text, path)?)
}

/// Parses configuration text; `file` is used in error messages only.
///
/// # Example
/// ```
/// use std::path::Path;
/// let text = r#"
/// name = "yaw-table"
/// [[stages]]
/// kind = "yaw-drive"
/// [limits]
/// psi_d = { position = 180, velocity = 60, acceleration = 120 }
/// "#;
/// let chain = kinematics_gen::parse_config(text, Path::new("yaw.toml")).unwrap();
/// assert_eq!(chain.dofs()[0].name, "psi_d");
/// let bad = text.replace("position = 180", "position = [10, -10]");
/// let err = kinematics_gen::parse_config(&bad, Path::new("yaw.toml")).unwrap_err();
/// assert_eq!(err.line, 6);
/// assert!(err.to_string().starts_with("yaw.toml:6:"), "{err}");
/// ```
pub fn parse_config(text: &str, file: &Path) -> Result<ChainDef, ConfigError> {
    let src = Source { file, text };
    let raw: RawConfig =
        toml::from_str(text).map_err(|e| ConfigError::from_toml(file, text, &e))?;
    let mut builder = ChainDef::builder(raw.name.get_ref());
    let mut stage_kinds = Vec::new();
    for (k, st) in raw.stages.get_ref().iter().enumerate() {
        let field = |f: &str| format!("stages[{k}].{f}");
        let st = st.get_ref();
        let need_axis = || {
            st.axis.as_ref().map(|a| *a.get_ref()).ok_or_else(|| {
                src.error(
                    st.kind.span(),
                    &field("axis"),
                    "missing field `axis` (a unit vector [x, y, z])",
                )
            })
        };
        let need_name = || {
            st.name
                .as_ref()
                .map(|n| n.get_ref().clone())
                .ok_or_else(|| {
                    src.error(
                        st.kind.span(),
                        &field("name"),
                        "missing field `name` (the DoF name)",
                    )
                })
        };
        let stage = match st.kind.get_ref().as_str() {
            "xy-drive" => Stage::XyDrive,
            "yaw-drive" => Stage::YawDrive,
            "hexapod" => Stage::Hexapod,
            "prismatic" => Stage::Prismatic {
                name: need_name()?,
                axis: need_axis()?,
            },
            "revolute" => Stage::Revolute {
                name: need_name()?,
                axis: need_axis()?,
            },
            "offset" => Stage::Offset {
                translation: st.translation.as_ref().map_or([0.0; 3], |t| *t.get_ref()),
                rotation: st
                    .rotation
                    .as_ref()
                    .map_or([0.0; 3], |r| r.get_ref().map(f64::to_radians)),
            },
            other => {
                return Err(src.error(
                    st.kind.span(),
                    &field("kind"),
                    format!("unknown stage `{other}`: expected one of {STAGE_KINDS}"),
                ))
            }
        };
        for (what, present) in [
            ("name", st.name.as_ref().map(Spanned::span)),
            ("axis", st.axis.as_ref().map(Spanned::span)),
        ] {
            if let (
                Some(span),
                Stage::XyDrive | Stage::YawDrive | Stage::Hexapod | Stage::Offset { .. },
            ) = (present, &stage)
            {
                return Err(src.error(
                    span,
                    &field(what),
                    format!(
                        "stage `{}` takes no `{what}` (only prismatic and revolute do)",
                        stage.kind_name()
                    ),
                ));
            }
        }
        stage_kinds.push(stage.dofs());
        builder = match &st.names {
            Some(names) => {
                let names: Vec<&str> = names.get_ref().iter().map(String::as_str).collect();
                builder.stage_named(stage, &names)
            }
            None => builder.stage(stage),
        };
    }
    // The DoF names of each stage, as the chain will name them.
    let stage_names: Vec<Vec<(String, DofKind)>> = raw
        .stages
        .get_ref()
        .iter()
        .zip(&stage_kinds)
        .map(|(st, dofs)| {
            let names = st.get_ref().names.as_ref().map(|n| n.get_ref());
            dofs.iter()
                .enumerate()
                .map(|(i, (name, kind))| {
                    let name = names.and_then(|n| n.get(i)).unwrap_or(name);
                    (name.clone(), *kind)
                })
                .collect()
        })
        .collect();
    let kinds: BTreeMap<&str, DofKind> = stage_names
        .iter()
        .flatten()
        .map(|(name, kind)| (name.as_str(), *kind))
        .collect();
    for (name, lim) in raw.limits.get_ref() {
        // Limits of a DoF the chain lacks are reported by `build`, after the
        // errors of the stages themselves (rename counts, invalid names).
        let scale = match kinds.get(name.as_str()) {
            Some(DofKind::Rotational) => std::f64::consts::PI / 180.0,
            _ => 1.0,
        };
        let l = lim.get_ref();
        builder = builder.limits(
            name,
            DofLimits {
                position: l.position.get_ref().range(scale),
                velocity: l.velocity.get_ref().range(scale),
                acceleration: l.acceleration.get_ref().range(scale),
            },
        );
    }
    if let Some(g) = &raw.gravity {
        builder = builder.gravity(*g.get_ref());
    }
    if let Some(r) = &raw.crp_offset {
        builder = builder.crp_offset(*r.get_ref());
    }
    if let Some(order) = &raw.dof_order {
        let names: Vec<&str> = order.get_ref().iter().map(String::as_str).collect();
        builder = builder.dof_order(&names);
    }
    if let Some(geometry) = &raw.hexapod_geometry {
        builder = builder.hexapod_geometry(geometry.get_ref().geometry(&src)?);
    }
    if let Some(mode) = &raw.hexapod_limits {
        builder = builder.hexapod_limits(match mode.get_ref().as_str() {
            "box" => HexapodLimits::Box,
            "legs" => HexapodLimits::Legs,
            other => {
                return Err(src.error(
                    mode.span(),
                    "hexapod_limits",
                    format!("unknown hexapod limits `{other}`: expected \"box\" or \"legs\""),
                ))
            }
        });
    }
    builder
        .build()
        .map_err(|e| locate(&src, &raw, &stage_names, e))
}

/// Attaches the position of the offending field to a chain error;
/// `stage_names` holds the DoF names of each stage.
fn locate(
    src: &Source<'_>,
    raw: &RawConfig,
    stage_names: &[Vec<(String, DofKind)>],
    err: ChainError,
) -> ConfigError {
    let stages = raw.stages.get_ref();
    // The `occurrence`-th stage (counting from 0) that names DoF `name`.
    let stage_site = |name: &str, occurrence: usize| -> Option<(Span<usize>, String)> {
        let k = stage_names
            .iter()
            .enumerate()
            .flat_map(|(k, names)| names.iter().filter(|(n, _)| n == name).map(move |_| k))
            .nth(occurrence)?;
        let st = stages[k].get_ref();
        let (span, what) = match (&st.names, &st.name) {
            (Some(n), _) => (n.span(), "names"),
            (None, Some(n)) => (n.span(), "name"),
            (None, None) => (st.kind.span(), "kind"),
        };
        Some((span, format!("stages[{k}].{what}")))
    };
    let dof_order = || {
        raw.dof_order
            .as_ref()
            .map(|o| (o.span(), "dof_order".to_owned()))
    };
    let limit_span = |dof: &str, what: &str| -> Option<(Span<usize>, String)> {
        let lim = raw.limits.get_ref().get(dof)?;
        let l = lim.get_ref();
        let span = match what {
            "position" => l.position.span(),
            "velocity" => l.velocity.span(),
            "acceleration" => l.acceleration.span(),
            _ => lim.span(),
        };
        Some((span, format!("limits.{dof}.{what}")))
    };
    let geometry = |field: &str| -> Option<(Span<usize>, String)> {
        let g = raw.hexapod_geometry.as_ref()?;
        let span = match field.strip_prefix("hexapod_geometry.") {
            Some(rest) => g.get_ref().span(rest)?,
            None => g.span(),
        };
        Some((span, field.to_owned()))
    };
    let (span, field) = match &err {
        ChainError::NonFinite { field } | ChainError::NotPositive { field, .. }
            if field.starts_with("hexapod_geometry.") =>
        {
            geometry(field)
        }
        ChainError::EmptyLegRange { .. } | ChainError::NeutralLegLength { .. } => {
            geometry("hexapod_geometry.leg_length")
        }
        ChainError::LegLimitsWithoutGeometry => raw
            .hexapod_limits
            .as_ref()
            .map(|m| (m.span(), "hexapod_limits".to_owned())),
        ChainError::SingularGeometry { .. }
        | ChainError::GeometryWithoutHexapod
        | ChainError::GeometryHexapods { .. } => geometry("hexapod_geometry"),
        ChainError::EmptyRange { dof, what, .. } | ChainError::NeutralOutside { dof, what } => {
            limit_span(dof, what)
        }
        ChainError::PitchSingularity { dof, .. } => limit_span(dof, "position"),
        ChainError::NonFinite { field } if field.starts_with("crp_offset") => {
            raw.crp_offset.as_ref().map(|r| (r.span(), field.clone()))
        }
        ChainError::NonFinite { field } if field == "offset" => {
            stages.iter().enumerate().find_map(|(k, st)| {
                let st = st.get_ref();
                [("translation", &st.translation), ("rotation", &st.rotation)]
                    .into_iter()
                    .find_map(|(what, v)| {
                        let v = v.as_ref()?;
                        v.get_ref()
                            .iter()
                            .any(|x| !x.is_finite())
                            .then(|| (v.span(), format!("stages[{k}].{what}")))
                    })
            })
        }
        ChainError::NonFinite { field } => {
            field.split_once('.').and_then(|(d, w)| limit_span(d, w))
        }
        ChainError::Gravity { .. } => raw
            .gravity
            .as_ref()
            .map(|g| (g.span(), "gravity".to_owned())),
        ChainError::MissingLimits { name } => Some((raw.limits.span(), format!("limits.{name}"))),
        ChainError::UnknownDof { name } => match raw.limits.get_ref().get(name) {
            Some(lim) => Some((lim.span(), format!("limits.{name}"))),
            None => dof_order(),
        },
        ChainError::MissingFromOrder { .. } => dof_order(),
        ChainError::DuplicateDof { name } => stage_site(name, 1).or_else(dof_order),
        ChainError::InvalidDofName { name } => stage_site(name, 0),
        ChainError::RenameCount { .. } => {
            stages
                .iter()
                .zip(stage_names)
                .enumerate()
                .find_map(|(k, (st, dofs))| {
                    let names = st.get_ref().names.as_ref()?;
                    (names.get_ref().len() != dofs.len())
                        .then(|| (names.span(), format!("stages[{k}].names")))
                })
        }
        ChainError::AxisNotUnit { dof, .. } => stages.iter().enumerate().find_map(|(k, st)| {
            let st = st.get_ref();
            let axis = st.axis.as_ref()?;
            (st.name.as_ref()?.get_ref() == dof).then(|| (axis.span(), format!("stages[{k}].axis")))
        }),
        _ => None,
    }
    .unwrap_or_else(|| (raw.stages.span(), "stages".to_owned()));
    let message = match &err {
        ChainError::UnknownDof { name } if raw.limits.get_ref().contains_key(name) => {
            let known: Vec<&str> = stage_names
                .iter()
                .flatten()
                .map(|(n, _)| n.as_str())
                .collect();
            format!("{err}: the chain's DoFs are {}", known.join(", "))
        }
        _ => err.to_string(),
    };
    src.error(span, &field, message)
}
