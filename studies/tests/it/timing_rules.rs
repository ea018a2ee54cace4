//! The loop's timing rules are one rule each: every part that takes a
//! step `dt` (the MPC's settings, the washout's, parking, a reference's
//! samples) accepts the same range, [`mpc::DT_RANGE`].

use mpc::{Park, Settings};
use studies::Reference;
use washout::WashoutSettings;

/// The four parts agree on every step, inside, at and outside the
/// range's ends.
#[test]
fn every_part_accepts_the_same_steps() {
    let chain = presets::chain("hexapod", "exact").expect("a generated preset");
    let rest = [0.0, 0.0, 9.81, 0.0, 0.0, 0.0];
    for dt in [
        5e-5,
        9.99e-5,
        1e-4,
        1e-3,
        0.01,
        0.05,
        0.2,
        1.000001,
        2.0,
        0.0,
        -0.01,
        f64::NAN,
        f64::INFINITY,
    ] {
        let expected = mpc::DT_RANGE.contains(&dt);
        assert_eq!(mpc::check_dt(dt).is_ok(), expected, "check_dt({dt})");
        let settings = Settings::builder().dt(dt).build().is_ok();
        let washout = WashoutSettings::builder().dt(dt).build().is_ok();
        let park = Park::new(chain, dt, 0.5).is_ok();
        let reference = Reference::new(dt, 0.0, vec![rest]).is_ok();
        assert_eq!(
            [settings, washout, park, reference],
            [expected; 4],
            "dt = {dt}: settings, washout, park, reference"
        );
    }
    // The range's upper end (parking this chain at 1 s fails for another
    // reason: its braking margin leaves no position range).
    assert!(Settings::builder().dt(1.0).build().is_ok());
    assert!(WashoutSettings::builder().dt(1.0).build().is_ok());
    assert!(Reference::new(1.0, 0.0, vec![rest]).is_ok());
}

/// A step's deadline is the settings' one, else the tick for measuring
/// (the metrics and the tally count against the same) and 80 % of the
/// tick for a loop that must keep time.
#[test]
fn deadline_defaults() {
    use std::time::Duration;
    let ms = Duration::from_millis;
    assert_eq!(mpc::step_deadline(None, 0.05), ms(50));
    assert_eq!(mpc::step_deadline(Some(ms(7)), 0.05), ms(7));
    assert_eq!(mpc::realtime_deadline(None, 0.05), ms(40));
    assert_eq!(mpc::realtime_deadline(None, 0.01), ms(8));
    assert_eq!(mpc::realtime_deadline(Some(ms(7)), 0.01), ms(7));
}
