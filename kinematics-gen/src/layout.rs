//! A chain definition's [`Layout`]: the roles of its DoFs, read from its
//! stages (not from DoF names or presets), for the classical washout.

use cuegen_runtime::{HexapodJoints, Layout};

use crate::chain::ChainDef;
use crate::stage::Stage;

/// A chain whose stages the washout cannot drive: [`ChainDef::layout`]'s
/// error.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("the washout filter cannot drive this chain: {reason}")]
pub struct UnsupportedLayout {
    /// Why.
    pub reason: &'static str,
}

impl ChainDef {
    /// The roles of the DoFs by their stages: the xy-drive's two DoFs are
    /// the rails, the yaw-drive's DoF the yaw-drive, the hexapod's six the
    /// hexapod's translations, roll, pitch and yaw, however they are named
    /// or ordered; other joints have no role. With the CRP offset, gravity
    /// and the hexapod geometry's joints. At most one stage of each of
    /// those kinds; an xy-drive sits below the hexapod (its axes would
    /// tilt otherwise); fixed offsets do not rotate.
    ///
    /// # Example
    /// ```
    /// use kinematics_gen::Preset;
    /// let ruby = Preset::RubySpace.chain().layout().unwrap();
    /// assert_eq!(ruby.yaw_drive, Some(2)); // psi_d
    /// assert_eq!(ruby.hexapod, Some([3, 4, 5, 6, 7, 8]));
    /// assert!(!ruby.yaw_drive_above_hexapod);
    /// ```
    pub fn layout(&self) -> Result<Layout, UnsupportedLayout> {
        let unsupported = |reason: &'static str| UnsupportedLayout { reason };
        let mut order = Vec::new();
        for stage in self.stages() {
            match stage {
                Stage::XyDrive | Stage::YawDrive | Stage::Hexapod => {
                    if order.contains(&stage) {
                        return Err(unsupported(
                            "the washout drives at most one xy-drive, yaw-drive and hexapod",
                        ));
                    }
                    order.push(stage);
                }
                Stage::Offset { rotation, .. } if rotation.iter().any(|a| *a != 0.0) => {
                    return Err(unsupported(
                        "a rotating offset stage turns the axes the washout maps to",
                    ));
                }
                _ => {}
            }
        }
        let position = |s: &Stage| order.iter().position(|o| *o == s);
        let (xy, yaw, hex) = (
            position(&Stage::XyDrive),
            position(&Stage::YawDrive),
            position(&Stage::Hexapod),
        );
        if let (Some(xy), Some(hex)) = (xy, hex) {
            if xy > hex {
                return Err(unsupported(
                    "an xy-drive above a hexapod would tilt with it",
                ));
            }
        }
        let (mut rails, mut hexapod) = ([usize::MAX; 2], [usize::MAX; 6]);
        let mut yaw_drive = None;
        for i in 0..self.dofs().len() {
            let (stage, j) = self.stage_position(i);
            match self.stages()[stage] {
                Stage::XyDrive => rails[j] = i,
                Stage::YawDrive => yaw_drive = Some(i),
                Stage::Hexapod => hexapod[j] = i,
                _ => {}
            }
        }
        Ok(Layout {
            rails: xy.map(|_| rails),
            yaw_drive,
            hexapod: hex.map(|_| hexapod),
            yaw_drive_above_hexapod: matches!((yaw, hex), (Some(y), Some(h)) if y > h),
            rails_on_yaw_drive: matches!((yaw, xy), (Some(y), Some(x)) if y < x),
            hexapod_joints: self.hexapod_geometry().map(|g| HexapodJoints {
                base: g.base_joints,
                platform: g.platform_joints,
                neutral_height: g.neutral_height,
            }),
            crp_offset: self.crp_offset(),
            gravity: self.gravity(),
        })
    }
}
