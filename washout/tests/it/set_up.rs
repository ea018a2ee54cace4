//! Setting up the washout: DoF roles from the stages or stated in code,
//! chains it cannot drive and settings that do not validate, each error
//! carrying its data.

use crate::common::{Hexapod, CRP};
use crate::tape_washout;
use kinematics_gen::{DofLimits, Stage, UnsupportedLayout};
use mpc::Error;
use washout::{Layout, Washout, WashoutSettings};

/// The washout takes its DoF roles from the stages (a renamed hexapod
/// works) or from a layout stated in code, rejects chains and layouts it
/// cannot drive and settings that do not validate.
#[test]
fn washout_set_up_errors() {
    let renamed = kinematics_gen::ChainDef::builder("renamed")
        .stage_named(
            Stage::Hexapod,
            &["surge", "sway", "heave", "roll", "pitch", "yaw"],
        )
        .limits_all(DofLimits::symmetric(0.3, 0.5, 5.0))
        .build()
        .unwrap();
    assert_eq!(renamed.layout().unwrap().hexapod, Some([0, 1, 2, 3, 4, 5]));
    tape_washout(&renamed, WashoutSettings::default());
    let two = kinematics_gen::ChainDef::builder("two")
        .stage(Stage::Hexapod)
        .stage_named(Stage::Hexapod, &["a", "b", "c", "d", "e", "f"])
        .limits_all(DofLimits::symmetric(0.3, 0.5, 5.0))
        .build()
        .unwrap();
    assert!(matches!(two.layout(), Err(UnsupportedLayout { .. })));
    // A layout stated in code: a DoF the chain does not have, one DoF in
    // two roles, or no role at all.
    let chain = Hexapod::crp();
    let hexapod = |dofs| Layout {
        hexapod: Some(dofs),
        crp_offset: CRP,
        ..Layout::default()
    };
    assert!(Washout::new(
        &chain,
        &hexapod([0, 1, 2, 3, 4, 5]),
        WashoutSettings::default()
    )
    .is_ok());
    for layout in [
        hexapod([0, 1, 2, 3, 4, 6]),
        Layout {
            yaw_drive: Some(5),
            ..hexapod([0, 1, 2, 3, 4, 5])
        },
        Layout::default(),
    ] {
        assert!(matches!(
            Washout::new(&chain, &layout, WashoutSettings::default()).err(),
            Some(Error::UnsupportedChain { .. })
        ));
    }
    let err = WashoutSettings::builder()
        .hp_break(0.0)
        .build()
        .err()
        .unwrap();
    assert!(matches!(
        err,
        Error::InvalidSetting {
            field: "hp_break",
            ..
        }
    ));
}
