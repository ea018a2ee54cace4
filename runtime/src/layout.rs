//! What a chain's DoFs are, mechanically: the description an algorithm
//! that drives stages by their role (the classical washout) takes next
//! to the [`crate::Chain`], which only says what the DoFs do at the head.

/// The mechanical layout of a motion system: which DoFs are an xy-drive's
/// rails, a yaw-drive and a hexapod's six, how those stages are stacked,
/// where the driver's head is and, for its legs, the hexapod's joints.
/// Every DoF without a role is held at neutral by the washout.
///
/// `kinematics_gen::ChainDef::layout` reads it from a chain definition's
/// stages; a chain built in code writes it by hand.
///
/// # Example
///
/// A hexapod alone, its DoFs in the order `x, y, z, φ, θ, ψ`, the head
/// 1.2 m above the MRP:
///
/// ```
/// use cuegen_runtime::Layout;
/// let layout = Layout {
///     hexapod: Some([0, 1, 2, 3, 4, 5]),
///     crp_offset: [0.0, 0.0, 1.2],
///     ..Layout::default()
/// };
/// assert_eq!(layout.gravity, 9.81);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Layout {
    /// DoF indices of an xy-drive's x and y: translations along the
    /// inertial axes, or the yaw-drive's when
    /// [`Layout::rails_on_yaw_drive`].
    pub rails: Option<[usize; 2]>,
    /// DoF index of a yaw-drive: a rotation about the vertical axis.
    pub yaw_drive: Option<usize>,
    /// DoF indices of a hexapod's `x, y, z, φ, θ, ψ` (translations in its
    /// base frame, Euler angles z-y'-x'', docs/CONVENTIONS.md).
    pub hexapod: Option<[usize; 6]>,
    /// The yaw-drive sits above the hexapod and turns the cabin on the
    /// platform (Sapphire Space); else below it, turning the hexapod (Ruby
    /// Space).
    pub yaw_drive_above_hexapod: bool,
    /// The xy-drive rides on the yaw-drive (its axes turn with it).
    pub rails_on_yaw_drive: bool,
    /// The hexapod's joints, for its legs in closed form.
    pub hexapod_joints: Option<HexapodJoints>,
    /// Offset `r` of the CRP (the driver's head) from the MRP, body frame, m.
    pub crp_offset: [f64; 3],
    /// Gravity, m/s².
    pub gravity: f64,
}

impl Default for Layout {
    /// No DoF with a role, the head at the MRP, `g = 9.81` m/s².
    fn default() -> Self {
        Layout {
            rails: None,
            yaw_drive: None,
            hexapod: None,
            yaw_drive_above_hexapod: false,
            rails_on_yaw_drive: false,
            hexapod_joints: None,
            crp_offset: [0.0; 3],
            gravity: 9.81,
        }
    }
}

/// A hexapod's joints (docs/CONVENTIONS.md "Hexapod legs"): leg `i` runs
/// from `base[i]` to `platform[i]`, whose length at the pose
/// `[x, y, z, φ, θ, ψ]` is `|[x, y, z + neutral_height] + R platform[i] − base[i]|`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HexapodJoints {
    /// Base joints `b_i`, m, base frame.
    pub base: [[f64; 3]; 6],
    /// Platform joints `p_i`, m, platform (MRP) frame.
    pub platform: [[f64; 3]; 6],
    /// Height of the platform origin (MRP) above the base origin at the
    /// neutral pose, m.
    pub neutral_height: f64,
}
