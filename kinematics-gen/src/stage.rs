//! Stages of a motion system and the elementary joint steps they expand to.

/// A unit axis in the frame of the stage it belongs to.
pub type Axis = [f64; 3];

/// The x axis.
pub const X: Axis = [1.0, 0.0, 0.0];
/// The y axis.
pub const Y: Axis = [0.0, 1.0, 0.0];
/// The z axis.
pub const Z: Axis = [0.0, 0.0, 1.0];

/// Whether a DoF moves along or about its axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DofKind {
    /// A translation, in m.
    Translational,
    /// A rotation, in rad.
    Rotational,
}

/// One stage of a motion system, from ground (first) to cabin (last).
///
/// Each stage moves the frame of the stages above it. Built-in stages name
/// their DoFs as in the paper; generic joints take the name given.
#[derive(Clone, Debug, PartialEq)]
pub enum Stage {
    /// A linear xy-drive: translations `x_d` along x, then `y_d` along y.
    XyDrive,
    /// A yaw-drive: rotation `psi_d` about z.
    YawDrive,
    /// A hexapod: translations `x_h`, `y_h`, `z_h` along the axes of its base,
    /// then intrinsic z-y'-x'' Euler angles `psi`, `theta`, `phi`
    /// (`R = Rz(psi) Ry(theta) Rx(phi)`).
    Hexapod,
    /// A prismatic joint along a unit axis.
    Prismatic {
        /// DoF name.
        name: String,
        /// Unit axis in the frame below the joint.
        axis: Axis,
    },
    /// A revolute joint about a unit axis.
    Revolute {
        /// DoF name.
        name: String,
        /// Unit axis in the frame below the joint.
        axis: Axis,
    },
    /// A fixed offset: a translation, then a rotation given as intrinsic
    /// z-y'-x'' Euler angles (rad).
    Offset {
        /// Translation in the frame below, m.
        translation: [f64; 3],
        /// Euler angles `[psi, theta, phi]`, rad.
        rotation: [f64; 3],
    },
}

/// An elementary motion of a frame relative to its parent; DoFs are indices
/// into the chain's stage-order DoF list.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Step {
    /// Translation along `axis` by DoF `dof`.
    Slide { axis: Axis, dof: usize },
    /// Rotation about `axis` by DoF `dof`; `hexapod_tilt` marks a hexapod's
    /// roll and pitch, the angles the small-angle variant linearises.
    Turn {
        axis: Axis,
        dof: usize,
        hexapod_tilt: bool,
    },
    /// Fixed translation.
    Shift([f64; 3]),
    /// Fixed rotation about `axis` by `angle` rad.
    Tilt { axis: Axis, angle: f64 },
}

impl Stage {
    /// Default DoF names and kinds of the stage.
    pub fn dofs(&self) -> Vec<(String, DofKind)> {
        use DofKind::{Rotational as R, Translational as T};
        let named = |names: &[(&str, DofKind)]| {
            names
                .iter()
                .map(|&(n, k)| (n.to_owned(), k))
                .collect::<Vec<_>>()
        };
        match self {
            Stage::XyDrive => named(&[("x_d", T), ("y_d", T)]),
            Stage::YawDrive => named(&[("psi_d", R)]),
            Stage::Hexapod => named(&[
                ("x_h", T),
                ("y_h", T),
                ("z_h", T),
                ("phi", R),
                ("theta", R),
                ("psi", R),
            ]),
            Stage::Prismatic { name, .. } => vec![(name.clone(), T)],
            Stage::Revolute { name, .. } => vec![(name.clone(), R)],
            Stage::Offset { .. } => Vec::new(),
        }
    }

    /// Kind name as written in configuration files.
    pub fn kind_name(&self) -> &'static str {
        match self {
            Stage::XyDrive => "xy-drive",
            Stage::YawDrive => "yaw-drive",
            Stage::Hexapod => "hexapod",
            Stage::Prismatic { .. } => "prismatic",
            Stage::Revolute { .. } => "revolute",
            Stage::Offset { .. } => "offset",
        }
    }

    /// The elementary steps, with this stage's DoFs numbered from `first`.
    pub(crate) fn steps(&self, first: usize) -> Vec<Step> {
        let slide = |axis, k| Step::Slide {
            axis,
            dof: first + k,
        };
        let turn = |axis, k, hexapod_tilt| Step::Turn {
            axis,
            dof: first + k,
            hexapod_tilt,
        };
        match self {
            Stage::XyDrive => vec![slide(X, 0), slide(Y, 1)],
            Stage::YawDrive => vec![turn(Z, 0, false)],
            Stage::Hexapod => vec![
                slide(X, 0),
                slide(Y, 1),
                slide(Z, 2),
                turn(Z, 5, false),
                turn(Y, 4, true),
                turn(X, 3, true),
            ],
            Stage::Prismatic { axis, .. } => vec![slide(*axis, 0)],
            Stage::Revolute { axis, .. } => vec![turn(*axis, 0, false)],
            Stage::Offset {
                translation,
                rotation: [psi, theta, phi],
            } => {
                let mut steps = vec![Step::Shift(*translation)];
                for (axis, angle) in [(Z, *psi), (Y, *theta), (X, *phi)] {
                    if angle != 0.0 {
                        steps.push(Step::Tilt { axis, angle });
                    }
                }
                steps
            }
        }
    }
}
