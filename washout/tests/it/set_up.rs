//! Setting up the washout: DoF roles from the stages, chains it cannot
//! drive and settings that do not validate, each error carrying its data.

use mpc::Error;
use washout::{Washout, WashoutSettings};

/// The washout takes its DoF roles from the stages (a renamed hexapod
/// works), rejects chains it cannot drive and settings that do not validate.
#[test]
fn washout_set_up_errors() {
    use kinematics_gen::{DofLimits, Stage};
    let renamed = kinematics_gen::Chain::builder("renamed")
        .stage_named(
            Stage::Hexapod,
            &["surge", "sway", "heave", "roll", "pitch", "yaw"],
        )
        .limits_all(DofLimits::symmetric(0.3, 0.5, 5.0))
        .build()
        .unwrap();
    assert!(Washout::new(&renamed, WashoutSettings::default()).is_ok());
    let two = kinematics_gen::Chain::builder("two")
        .stage(Stage::Hexapod)
        .stage_named(Stage::Hexapod, &["a", "b", "c", "d", "e", "f"])
        .limits_all(DofLimits::symmetric(0.3, 0.5, 5.0))
        .build()
        .unwrap();
    assert!(matches!(
        Washout::new(&two, WashoutSettings::default()).err(),
        Some(Error::UnsupportedChain { .. })
    ));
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
