//! `live::ForzaMotion::decode` and its conversion on arbitrary bytes.
//!
//! Invariants: it never panics; it accepts exactly the listed sizes whose
//! fields read are finite, and refuses the rest as a wrong size or a
//! non-finite field; an accepted packet round-trips through
//! `ForzaMotion::encode`, and converts to a finite sample (time
//! `TimestampMS / 1000`), with the head at the reference point and 1 m
//! away.
#![no_main]

use libfuzzer_sys::fuzz_target;
use live::{ForzaMotion, PacketError, FORZA_LENS};

fuzz_target!(|data: &[u8]| {
    match ForzaMotion::decode(data) {
        Ok(m) => {
            assert!(FORZA_LENS.contains(&data.len()), "{} bytes", data.len());
            assert_eq!(ForzaMotion::decode(&m.encode()), Ok(m));
            for head in [[0.0; 3], [0.5, -0.3, 1.0]] {
                let s = m.to_sample(9.81, head);
                assert!(s.y.iter().all(|v| v.is_finite()), "{m:?} gave {s:?}");
                assert_eq!(s.time, f64::from(m.timestamp_ms) * 1e-3);
            }
        }
        Err(PacketError::Sizes { got, .. }) => {
            assert_eq!(got, data.len());
            assert!(!FORZA_LENS.contains(&got));
        }
        Err(PacketError::NonFinite { .. }) => assert!(FORZA_LENS.contains(&data.len())),
        Err(e) => panic!("unexpected error {e:?}"),
    }
});
