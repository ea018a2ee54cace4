//! The role of every DoF, from the chain's [`Layout`].

use cuegen_runtime::Layout;
use mpc::Error;

/// The role of a DoF in the washout.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Role {
    /// Rails along the xy-drive's axis 0 (x) or 1 (y).
    Rail(usize),
    /// The yaw-drive.
    YawDrive,
    /// Hexapod translation along its base axis 0, 1, 2.
    Translation(usize),
    /// Hexapod roll (0), pitch (1) or yaw (2).
    Rotation(usize),
    /// Held at neutral.
    Neutral,
}

/// The role of every one of `dof` DoFs in `layout`; an error if the
/// layout gives none or names a DoF the chain does not have, or one twice.
pub(crate) fn roles(layout: &Layout, dof: usize) -> Result<Vec<Role>, Error> {
    let unsupported = |reason: &'static str| Error::UnsupportedChain { reason };
    if (layout.rails, layout.yaw_drive, layout.hexapod) == (None, None, None) {
        return Err(unsupported(
            "it drives an xy-drive, a yaw-drive or a hexapod, and the chain has none",
        ));
    }
    let mut roles = vec![Role::Neutral; dof];
    let rails = layout
        .rails
        .into_iter()
        .flatten()
        .zip([0, 1].map(Role::Rail));
    let yaw = layout.yaw_drive.into_iter().map(|i| (i, Role::YawDrive));
    let hexapod = layout.hexapod.into_iter().flatten().zip([
        Role::Translation(0),
        Role::Translation(1),
        Role::Translation(2),
        Role::Rotation(0),
        Role::Rotation(1),
        Role::Rotation(2),
    ]);
    for (i, role) in rails.chain(yaw).chain(hexapod) {
        match roles.get_mut(i) {
            Some(r) if *r == Role::Neutral => *r = role,
            _ => {
                return Err(unsupported(
                    "its layout names a DoF the chain does not have, or one DoF twice",
                ))
            }
        }
    }
    Ok(roles)
}
