//! A motion system: stages from ground to cabin, DoF limits, CRP offset and
//! gravity, validated on construction.

use std::collections::{HashMap, HashSet};

use crate::error::ChainError;
use crate::legs::HexapodGeometry;
use crate::stage::{DofKind, Stage, Step};
use cuegen_runtime::{HexapodLimits, Limits};

/// A closed interval `[min, max]` in SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
}

impl Range {
    /// `[-bound, bound]`.
    pub fn symmetric(bound: f64) -> Self {
        Self {
            min: -bound,
            max: bound,
        }
    }
}

/// Position, velocity and acceleration limits of one DoF, in SI units
/// (m, m/s, m/s² or rad, rad/s, rad/s²).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DofLimits {
    /// Position range.
    pub position: Range,
    /// Velocity range.
    pub velocity: Range,
    /// Acceleration range.
    pub acceleration: Range,
}

impl DofLimits {
    /// Symmetric limits `±position`, `±velocity`, `±acceleration`.
    pub fn symmetric(position: f64, velocity: f64, acceleration: f64) -> Self {
        Self {
            position: Range::symmetric(position),
            velocity: Range::symmetric(velocity),
            acceleration: Range::symmetric(acceleration),
        }
    }
}

/// One degree of freedom of a chain.
#[derive(Clone, Debug, PartialEq)]
pub struct Dof {
    /// Name (e.g. `x_h`, `psi_d`).
    pub name: String,
    /// Translational or rotational.
    pub kind: DofKind,
    /// Workspace limits.
    pub limits: DofLimits,
}

/// A validated kinematic chain of a motion system.
///
/// Frames: x forward, y left, z up; angles counter-clockwise positive. The
/// MRP is the origin of the frame of the last stage; the CRP sits at the
/// constant offset `crp_offset` from it, in that (body) frame.
///
/// # Example
/// ```
/// use kinematics_gen::{ChainDef, DofLimits, Stage};
/// let chain = ChainDef::builder("rail-hexapod")
///     .stage(Stage::Prismatic { name: "rail".into(), axis: [1.0, 0.0, 0.0] })
///     .stage(Stage::Hexapod)
///     .limits_all(DofLimits::symmetric(0.3, 0.5, 5.0))
///     .crp_offset([0.0, 0.0, 1.0])
///     .build()
///     .unwrap();
/// assert_eq!(chain.dofs().len(), 7);
/// assert_eq!(chain.dofs()[0].name, "rail");
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct ChainDef {
    name: String,
    stages: Vec<Stage>,
    dofs: Vec<Dof>,
    /// `stage_index[i]`: position in stage order of public DoF `i`.
    stage_index: Vec<usize>,
    crp_offset: [f64; 3],
    gravity: f64,
    hexapod_geometry: Option<HexapodGeometry>,
    hexapod_limits: HexapodLimits,
}

/// Pitch magnitude a hexapod limit must stay below: the z-y'-x'' Euler
/// angles are singular at ±90°.
pub const MAX_PITCH: f64 = std::f64::consts::FRAC_PI_2;

impl ChainDef {
    /// A builder for a chain named `name`.
    pub fn builder(name: &str) -> ChainBuilder {
        ChainBuilder {
            name: name.to_owned(),
            stages: Vec::new(),
            renames: Vec::new(),
            limits: HashMap::new(),
            default_limits: None,
            dof_order: None,
            crp_offset: [0.0; 3],
            gravity: 9.81,
            hexapod_geometry: None,
            hexapod_limits: HexapodLimits::Box,
        }
    }

    /// Chain name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Stages from ground to cabin.
    pub fn stages(&self) -> &[Stage] {
        &self.stages
    }

    /// DoFs in the order of `q`.
    pub fn dofs(&self) -> &[Dof] {
        &self.dofs
    }

    /// The stage that moves DoF `dof` (in `q` order).
    ///
    /// # Panics
    /// If `dof` is not below the number of DoFs.
    pub fn stage_of(&self, dof: usize) -> &Stage {
        &self.stages[self.stage_position(dof).0]
    }

    /// Where DoF `dof` (in `q` order) sits: the index of its stage in
    /// [`ChainDef::stages`] and its index among that stage's DoFs (the order of
    /// [`Stage::dofs`], e.g. 3 for a hexapod's `phi`, however it is named).
    ///
    /// # Panics
    /// If `dof` is not below the number of DoFs.
    ///
    /// # Example
    /// ```
    /// use kinematics_gen::Preset;
    /// let ruby = Preset::RubySpace.chain();
    /// assert_eq!(ruby.stage_position(2), (1, 0)); // psi_d: the yaw-drive's only DoF
    /// assert_eq!(ruby.stage_position(6), (2, 3)); // phi: the hexapod's fourth
    /// ```
    pub fn stage_position(&self, dof: usize) -> (usize, usize) {
        let mut remaining = self.stage_index[dof];
        for (k, stage) in self.stages.iter().enumerate() {
            let n = stage.dofs().len();
            if remaining < n {
                return (k, remaining);
            }
            remaining -= n;
        }
        unreachable!("every DoF belongs to a stage")
    }

    /// Offset from MRP to CRP in the body frame, m.
    pub fn crp_offset(&self) -> [f64; 3] {
        self.crp_offset
    }

    /// Gravitational acceleration, m/s² (positive; gravity points along −z).
    pub fn gravity(&self) -> f64 {
        self.gravity
    }

    /// The DoFs' limits as the controller takes them ([`Limits`], in DoF
    /// order): what the generated module's `Q_MIN`, … hold, the tape
    /// chain's and the washout's limits.
    ///
    /// # Example
    /// ```
    /// use kinematics_gen::{ChainDef, DofLimits, Stage};
    /// let chain = ChainDef::builder("rail")
    ///     .stage(Stage::Prismatic { name: "x".into(), axis: [1.0, 0.0, 0.0] })
    ///     .limits_all(DofLimits::symmetric(0.3, 0.5, 5.0))
    ///     .build()
    ///     .unwrap();
    /// let limits = chain.limits();
    /// assert_eq!((limits.q_min, limits.qdd_max), (vec![-0.3], vec![5.0]));
    /// ```
    pub fn limits(&self) -> Limits {
        let get = |f: fn(&DofLimits) -> f64| self.dofs.iter().map(|d| f(&d.limits)).collect();
        Limits {
            q_min: get(|l| l.position.min),
            q_max: get(|l| l.position.max),
            qd_min: get(|l| l.velocity.min),
            qd_max: get(|l| l.velocity.max),
            qdd_min: get(|l| l.acceleration.min),
            qdd_max: get(|l| l.acceleration.max),
        }
    }

    /// The leg geometry of the chain's hexapod stage, if given.
    pub fn hexapod_geometry(&self) -> Option<&HexapodGeometry> {
        self.hexapod_geometry.as_ref()
    }

    /// What bounds the hexapod's positions: its DoF boxes (and the legs),
    /// or the legs alone ([`HexapodLimits::Legs`], which needs a geometry).
    pub fn hexapod_limits(&self) -> HexapodLimits {
        self.hexapod_limits
    }

    /// The same chain with another CRP offset (e.g. zero, to cue at the MRP).
    pub fn with_crp_offset(&self, crp_offset: [f64; 3]) -> Self {
        Self {
            crp_offset,
            ..self.clone()
        }
    }

    /// The same chain with other hexapod limits (as `hexapod_limits` in a
    /// configuration), or [`ChainError::LegLimitsWithoutGeometry`].
    ///
    /// # Example
    /// ```
    /// use kinematics_gen::{HexapodLimits, Preset};
    /// let legs = Preset::MoogClass.chain().with_hexapod_limits(HexapodLimits::Legs).unwrap();
    /// assert_eq!(legs.hexapod_limits(), HexapodLimits::Legs);
    /// assert!(Preset::Hexapod.chain().with_hexapod_limits(HexapodLimits::Legs).is_err());
    /// ```
    pub fn with_hexapod_limits(&self, hexapod_limits: HexapodLimits) -> Result<Self, ChainError> {
        if hexapod_limits == HexapodLimits::Legs && self.hexapod_geometry.is_none() {
            return Err(ChainError::LegLimitsWithoutGeometry);
        }
        Ok(Self {
            hexapod_limits,
            ..self.clone()
        })
    }

    /// The elementary steps from ground to cabin, with DoF indices in `q`
    /// order.
    pub(crate) fn steps(&self) -> Vec<Step> {
        self.stage_steps().concat()
    }

    /// The elementary steps of each stage, from ground to cabin, with DoF
    /// indices in `q` order.
    pub(crate) fn stage_steps(&self) -> Vec<Vec<Step>> {
        let mut public = vec![0; self.dofs.len()];
        for (i, &s) in self.stage_index.iter().enumerate() {
            public[s] = i;
        }
        let mut first = 0;
        let mut all = Vec::new();
        for stage in &self.stages {
            let mut steps = Vec::new();
            for step in stage.steps(first) {
                steps.push(match step {
                    Step::Slide { axis, dof } => Step::Slide {
                        axis,
                        dof: public[dof],
                    },
                    Step::Turn {
                        axis,
                        dof,
                        hexapod_tilt,
                    } => Step::Turn {
                        axis,
                        dof: public[dof],
                        hexapod_tilt,
                    },
                    other => other,
                });
            }
            all.push(steps);
            first += stage.dofs().len();
        }
        all
    }
}

/// Builder of a [`ChainDef`]; `build` validates everything.
#[derive(Clone, Debug)]
pub struct ChainBuilder {
    name: String,
    stages: Vec<Stage>,
    renames: Vec<Option<Vec<String>>>,
    limits: HashMap<String, DofLimits>,
    default_limits: Option<DofLimits>,
    dof_order: Option<Vec<String>>,
    crp_offset: [f64; 3],
    gravity: f64,
    hexapod_geometry: Option<HexapodGeometry>,
    hexapod_limits: HexapodLimits,
}

impl ChainBuilder {
    /// Appends a stage above the previous ones.
    pub fn stage(mut self, stage: Stage) -> Self {
        self.stages.push(stage);
        self.renames.push(None);
        self
    }

    /// Appends a stage whose DoFs get the names `names` instead of the
    /// defaults (e.g. for two hexapods in one chain).
    pub fn stage_named(mut self, stage: Stage, names: &[&str]) -> Self {
        self.stages.push(stage);
        self.renames
            .push(Some(names.iter().map(|n| (*n).to_owned()).collect()));
        self
    }

    /// Sets the limits of the DoF named `dof`.
    pub fn limits(mut self, dof: &str, limits: DofLimits) -> Self {
        self.limits.insert(dof.to_owned(), limits);
        self
    }

    /// Sets the limits of every DoF that has none of its own.
    pub fn limits_all(mut self, limits: DofLimits) -> Self {
        self.default_limits = Some(limits);
        self
    }

    /// Orders `q` by these DoF names (default: stage order).
    pub fn dof_order(mut self, names: &[&str]) -> Self {
        self.dof_order = Some(names.iter().map(|n| (*n).to_owned()).collect());
        self
    }

    /// Offset from MRP to CRP in the body frame, m (default zero).
    pub fn crp_offset(mut self, offset: [f64; 3]) -> Self {
        self.crp_offset = offset;
        self
    }

    /// Gravitational acceleration, m/s² (default 9.81).
    pub fn gravity(mut self, g: f64) -> Self {
        self.gravity = g;
        self
    }

    /// The leg geometry of the chain's hexapod stage (the chain must have
    /// exactly one), for the generated leg lengths and Jacobians.
    pub fn hexapod_geometry(mut self, geometry: HexapodGeometry) -> Self {
        self.hexapod_geometry = Some(geometry);
        self
    }

    /// What bounds the hexapod's positions (default [`HexapodLimits::Box`]);
    /// [`HexapodLimits::Legs`] needs a [`ChainBuilder::hexapod_geometry`].
    /// The DoF limits stay as given either way: in `Legs` the hexapod's
    /// position boxes are the scales of the cost, not limits.
    pub fn hexapod_limits(mut self, limits: HexapodLimits) -> Self {
        self.hexapod_limits = limits;
        self
    }

    /// Validates and builds the chain.
    pub fn build(self) -> Result<ChainDef, ChainError> {
        if self.stages.is_empty() {
            return Err(ChainError::NoStages);
        }
        let mut stage_dofs: Vec<(String, DofKind, bool)> = Vec::new();
        for (stage, rename) in self.stages.iter().zip(&self.renames) {
            let dofs = stage.dofs();
            if let Some(names) = rename {
                if names.len() != dofs.len() {
                    return Err(ChainError::RenameCount {
                        stage: stage.kind_name(),
                        expected: dofs.len(),
                        got: names.len(),
                    });
                }
            }
            for (k, (name, kind)) in dofs.into_iter().enumerate() {
                let name = rename.as_ref().map_or(name, |r| r[k].clone());
                let is_pitch = *stage == Stage::Hexapod && k == 4;
                stage_dofs.push((name, kind, is_pitch));
            }
        }
        let mut seen = HashSet::new();
        for (name, _, _) in &stage_dofs {
            if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                return Err(ChainError::InvalidDofName { name: name.clone() });
            }
            if !seen.insert(name.as_str()) {
                return Err(ChainError::DuplicateDof { name: name.clone() });
            }
        }
        for name in self.limits.keys() {
            if !seen.contains(name.as_str()) {
                return Err(ChainError::UnknownDof { name: name.clone() });
            }
        }
        let stage_index: Vec<usize> = match &self.dof_order {
            None => (0..stage_dofs.len()).collect(),
            Some(order) => {
                let mut idx = Vec::new();
                for name in order {
                    match stage_dofs.iter().position(|(n, _, _)| n == name) {
                        Some(i) if !idx.contains(&i) => idx.push(i),
                        Some(_) => return Err(ChainError::DuplicateDof { name: name.clone() }),
                        None => return Err(ChainError::UnknownDof { name: name.clone() }),
                    }
                }
                if let Some((missing, _, _)) = stage_dofs
                    .iter()
                    .enumerate()
                    .find(|(i, _)| !idx.contains(i))
                    .map(|(_, d)| d)
                {
                    return Err(ChainError::MissingFromOrder {
                        name: missing.clone(),
                    });
                }
                idx
            }
        };
        let mut dofs = Vec::new();
        for &s in &stage_index {
            let (name, kind, is_pitch) = &stage_dofs[s];
            let limits = self
                .limits
                .get(name)
                .copied()
                .or(self.default_limits)
                .ok_or_else(|| ChainError::MissingLimits { name: name.clone() })?;
            validate_limits(name, &limits, *is_pitch)?;
            dofs.push(Dof {
                name: name.clone(),
                kind: *kind,
                limits,
            });
        }
        if let Some(k) = self.crp_offset.iter().position(|v| !v.is_finite()) {
            return Err(ChainError::NonFinite {
                field: format!("crp_offset[{k}]"),
            });
        }
        if !(self.gravity.is_finite() && self.gravity >= 0.0) {
            return Err(ChainError::Gravity {
                value: self.gravity,
            });
        }
        for stage in &self.stages {
            validate_stage(stage)?;
        }
        if let Some(geometry) = &self.hexapod_geometry {
            match self.stages.iter().filter(|s| **s == Stage::Hexapod).count() {
                0 => return Err(ChainError::GeometryWithoutHexapod),
                1 => geometry.validate()?,
                count => return Err(ChainError::GeometryHexapods { count }),
            }
        } else if self.hexapod_limits == HexapodLimits::Legs {
            return Err(ChainError::LegLimitsWithoutGeometry);
        }
        Ok(ChainDef {
            name: self.name,
            stages: self.stages,
            dofs,
            stage_index,
            crp_offset: self.crp_offset,
            gravity: self.gravity,
            hexapod_geometry: self.hexapod_geometry,
            hexapod_limits: self.hexapod_limits,
        })
    }
}

fn validate_limits(name: &str, limits: &DofLimits, is_pitch: bool) -> Result<(), ChainError> {
    for (what, r) in [
        ("position", limits.position),
        ("velocity", limits.velocity),
        ("acceleration", limits.acceleration),
    ] {
        if !(r.min.is_finite() && r.max.is_finite()) {
            return Err(ChainError::NonFinite {
                field: format!("{name}.{what}"),
            });
        }
        if r.min >= r.max {
            return Err(ChainError::EmptyRange {
                dof: name.to_owned(),
                what,
                min: r.min,
                max: r.max,
            });
        }
        if !(r.min <= 0.0 && r.max >= 0.0) {
            return Err(ChainError::NeutralOutside {
                dof: name.to_owned(),
                what,
            });
        }
    }
    if is_pitch && limits.position.min.abs().max(limits.position.max.abs()) >= MAX_PITCH {
        return Err(ChainError::PitchSingularity {
            dof: name.to_owned(),
            limit_deg: limits
                .position
                .min
                .abs()
                .max(limits.position.max.abs())
                .to_degrees(),
        });
    }
    Ok(())
}

fn validate_stage(stage: &Stage) -> Result<(), ChainError> {
    let unit = |axis: &[f64; 3]| {
        let n = axis.iter().map(|a| a * a).sum::<f64>().sqrt();
        axis.iter().all(|a| a.is_finite()) && (n - 1.0).abs() < 1e-12
    };
    match stage {
        Stage::Prismatic { name, axis } | Stage::Revolute { name, axis } if !unit(axis) => {
            Err(ChainError::AxisNotUnit {
                dof: name.clone(),
                axis: *axis,
            })
        }
        Stage::Offset {
            translation,
            rotation,
        } if translation.iter().chain(rotation).any(|v| !v.is_finite()) => {
            Err(ChainError::NonFinite {
                field: "offset".to_owned(),
            })
        }
        _ => Ok(()),
    }
}
