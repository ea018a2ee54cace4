//! `studies::read_reference` on arbitrary bytes.
//!
//! The first byte picks the resampling step from a list of valid ones; the
//! rest is the file. Invariants: it never panics; every error names the
//! file and a line (`fuzz.csv:<line>:` or `fuzz.csv:<first>-<last>:`),
//! and that line exists in the file (for "no data after the header": the
//! line after the header); an accepted reference has the step
//! asked for, a finite start time and finite samples.
#![no_main]

use libfuzzer_sys::fuzz_target;
use studies::{read_reference, Reference, ReferenceInputError};

/// Valid resampling steps, s (the reader's range is `[1e-4, 1]`).
const STEPS: [f64; 5] = [0.01, 0.05, 0.001, Reference::MIN_DT, Reference::MAX_DT];

fuzz_target!(|data: &[u8]| {
    let Some((&pick, file)) = data.split_first() else {
        return;
    };
    let dt = STEPS[usize::from(pick) % STEPS.len()];
    match read_reference(file, "fuzz.csv", dt) {
        Ok(reference) => {
            assert_eq!(reference.dt(), dt);
            assert!(reference.t0().is_finite());
            assert!(!reference.is_empty());
            for (k, s) in reference.samples().iter().enumerate() {
                assert!(s.iter().all(|v| v.is_finite()), "sample {k}: {s:?}");
            }
        }
        Err(err) => {
            let message = err.to_string();
            let rest = message
                .strip_prefix("fuzz.csv:")
                .unwrap_or_else(|| panic!("error without the file name: {message}"));
            let mut lines = file.iter().filter(|&&b| b == b'\n').count() + 1;
            if matches!(err, ReferenceInputError::NoData { .. }) {
                // "No data after the header" names the line after it, which
                // a header without a final newline does not have.
                lines += 1;
            }
            let location = rest.split(':').next().unwrap_or_default();
            for line in location.split('-') {
                let line: usize = line
                    .parse()
                    .unwrap_or_else(|_| panic!("error without a line: {message}"));
                assert!(
                    (1..=lines).contains(&line),
                    "line {line} of {lines}: {message}"
                );
            }
        }
    }
});
