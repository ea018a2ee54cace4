//! Reference CSV input and output: every kind of bad file is refused with
//! its line and column, good files resample exactly, and the writer's
//! output reads back bit for bit.

use studies::{
    read_reference, read_reference_csv, write_reference_csv, Reference, ReferenceInputError,
    Scenario,
};

const G: f64 = 9.81;

fn data(name: &str) -> String {
    format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// Reads fixture `name` at dt = 0.1 s, expecting an error; checks that the
/// message starts with `path:line:` and mentions `expect` (e.g. the column).
fn refused(name: &str, line: &str, expect: &str) -> ReferenceInputError {
    let path = data(name);
    let err = read_reference_csv(&path, 0.1).expect_err(name);
    let message = err.to_string();
    assert!(
        message.starts_with(&format!("{path}:{line}: ")),
        "{name}: {message}"
    );
    assert!(message.contains(expect), "{name}: {message}");
    err
}

#[test]
fn empty_file() {
    let err = refused("empty.csv", "1", "empty file");
    assert!(matches!(err, ReferenceInputError::EmptyFile { .. }));
}

#[test]
fn missing_header() {
    let err = refused("no_header.csv", "1", "missing header");
    assert!(matches!(
        err,
        ReferenceInputError::MissingHeader { line: 1, .. }
    ));
}

#[test]
fn missing_column() {
    let err = refused("missing_column.csv", "1", "missing column(s) `omega_z`");
    assert!(
        matches!(err, ReferenceInputError::MissingColumns { line: 1, ref columns, .. } if columns == &["omega_z"])
    );
}

#[test]
fn extra_column() {
    let err = refused("extra_column.csv", "1", "unknown column(s) `speed`");
    assert!(
        matches!(err, ReferenceInputError::UnknownColumns { line: 1, ref columns, .. } if columns == &["speed"])
    );
}

#[test]
fn duplicate_column() {
    let err = refused("duplicate_column.csv", "1", "column `f_x` appears twice");
    assert!(matches!(
        err,
        ReferenceInputError::DuplicateColumn {
            line: 1,
            first: 2,
            second: 6,
            ..
        }
    ));
}

#[test]
fn header_only() {
    let err = refused("header_only.csv", "2", "no data");
    assert!(matches!(err, ReferenceInputError::NoData { line: 2, .. }));
}

#[test]
fn single_sample() {
    let err = refused("one_row.csv", "2", "only one data row");
    assert!(matches!(
        err,
        ReferenceInputError::TooFewSamples { line: 2, .. }
    ));
}

#[test]
fn not_a_number() {
    let err = refused(
        "not_a_number.csv",
        "4",
        "column `f_y`: `abc` is not a number",
    );
    assert!(matches!(
        err,
        ReferenceInputError::NotANumber {
            line: 4,
            column: "f_y",
            ..
        }
    ));
}

#[test]
fn empty_field() {
    let err = refused(
        "empty_field.csv",
        "3",
        "column `omega_x`: `` is not a number",
    );
    assert!(matches!(
        err,
        ReferenceInputError::NotANumber {
            line: 3,
            column: "omega_x",
            ..
        }
    ));
}

#[test]
fn nan() {
    let err = refused("nan.csv", "5", "column `f_z`: `NaN` is not finite");
    assert!(matches!(
        err,
        ReferenceInputError::NotFinite {
            line: 5,
            column: "f_z",
            ..
        }
    ));
}

#[test]
fn overflow_to_infinity() {
    let err = refused(
        "infinite.csv",
        "3",
        "column `omega_y`: `1e999` is not finite",
    );
    assert!(matches!(
        err,
        ReferenceInputError::NotFinite {
            line: 3,
            column: "omega_y",
            ..
        }
    ));
}

#[test]
fn duplicate_time() {
    let err = refused(
        "duplicate_time.csv",
        "4",
        "column `t`: time 0.1 s repeats line 3",
    );
    assert!(matches!(
        err,
        ReferenceInputError::DuplicateTime {
            line: 4,
            previous_line: 3,
            ..
        }
    ));
}

#[test]
fn decreasing_time() {
    let err = refused(
        "decreasing_time.csv",
        "5",
        "column `t`: time 0.15 s is before 0.2 s",
    );
    assert!(matches!(
        err,
        ReferenceInputError::TimeDecreasing {
            line: 5,
            previous_line: 4,
            ..
        }
    ));
}

#[test]
fn short_row() {
    let err = refused("field_count.csv", "3", "6 fields, the header has 7");
    assert!(matches!(
        err,
        ReferenceInputError::FieldCount {
            line: 3,
            expected: 7,
            found: 6,
            ..
        }
    ));
}

#[test]
fn gravity_left_out() {
    let err = refused(
        "no_gravity.csv",
        "2-4",
        "column `f_z`: f_z looks like acceleration without gravity (mean 0.033 m/s²); \
         specific force must include gravity (+9.81 at rest)",
    );
    assert!(matches!(
        err,
        ReferenceInputError::GravityMissing {
            first_line: 2,
            last_line: 4,
            ..
        }
    ));
}

#[test]
fn gravity_sign_flipped() {
    let err = refused(
        "flipped_gravity.csv",
        "2-4",
        "column `f_z`: the sign of f_z looks flipped",
    );
    assert!(matches!(err, ReferenceInputError::GravityFlipped { .. }));
}

/// Blank lines are skipped but still counted, so the line is the editor's.
#[test]
fn blank_lines_keep_line_numbers() {
    let err = refused(
        "blank_lines.csv",
        "6",
        "column `omega_x`: `x` is not a number",
    );
    assert!(matches!(
        err,
        ReferenceInputError::NotANumber { line: 6, .. }
    ));
}

#[test]
fn too_long_after_resampling() {
    let err = refused(
        "too_long.csv",
        "3",
        "column `t`: time 1000000000 s gives more than",
    );
    assert!(matches!(err, ReferenceInputError::TooLong { line: 3, .. }));
}

#[test]
fn not_utf8() {
    let err = refused("not_utf8.csv", "3", "malformed CSV");
    assert!(matches!(
        err,
        ReferenceInputError::Malformed { line: 3, .. }
    ));
}

#[test]
fn missing_file() {
    let path = data("does_not_exist.csv");
    let err = read_reference_csv(&path, 0.1).unwrap_err();
    assert!(matches!(err, ReferenceInputError::Io { .. }));
    assert!(err.to_string().starts_with(&format!("{path}: ")));
}

#[test]
fn bad_step() {
    let err = read_reference_csv(data("reordered.csv"), 0.0).unwrap_err();
    assert!(matches!(err, ReferenceInputError::Reference { .. }));
    assert!(err.to_string().contains("dt = 0 s is outside"), "{err}");
}

/// Columns in any order, whitespace around names and values, blank lines.
#[test]
fn columns_in_any_order() {
    let reference = read_reference_csv(data("reordered.csv"), 0.05).unwrap();
    assert_eq!(reference.len(), 3);
    assert_eq!(reference.t0(), 0.0);
    for row in reference.samples() {
        assert_eq!(row, &[-1.0, 0.25, G, 0.125, 0.0, 0.5]);
    }
}

/// A signal linear in time is reproduced exactly by linear interpolation,
/// from irregular input times onto the output grid: to rounding, a few
/// ulps of the values (1e-12 relative).
#[test]
fn resampling_is_exact_for_linear_signals() {
    let slope = [0.5, -0.25, 0.1, 0.02, -0.03, 0.04];
    let offset = [1.0, -2.0, G, 0.1, 0.2, -0.3];
    let value = |t: f64, i: usize| offset[i] + slope[i] * t;
    let mut csv = String::from("t,f_x,f_y,f_z,omega_x,omega_y,omega_z\n");
    let times: Vec<f64> = (0..200)
        .map(|i| 3.0 + 0.037 * i as f64 + 0.01 * (i as f64).sin())
        .collect();
    for &t in &times {
        let row: Vec<String> = (0..6).map(|i| value(t, i).to_string()).collect();
        csv += &format!("{t},{}\n", row.join(","));
    }
    let dt = 0.01;
    let reference = read_reference(csv.as_bytes(), "linear", dt).unwrap();
    let span = times[times.len() - 1] - times[0];
    assert_eq!(reference.len(), (span / dt).floor() as usize + 1);
    assert_eq!(reference.t0(), times[0]);
    for (k, row) in reference.samples().iter().enumerate() {
        let t = reference.time(k);
        for i in 0..6 {
            let expected = value(t, i);
            assert!(
                (row[i] - expected).abs() <= 1e-12 * (offset[i].abs() + slope[i].abs() * t),
                "sample {k}, channel {i}: {} vs {expected}",
                row[i]
            );
        }
    }
}

/// Writer then reader at the same step gives the reference back exactly:
/// shortest round-trip number formatting, and output times that fall on
/// the input times.
#[test]
fn write_then_read_round_trips() {
    let scenario = Scenario::LaneChange.reference(0.01).unwrap();
    let shifted = Reference::new(
        0.005,
        12.345,
        (0..301)
            .map(|k| {
                let t = k as f64 * 0.005;
                [
                    t.sin(),
                    (3.0 * t).cos() / 7.0,
                    G + t / 3.0,
                    1e-7 * t,
                    -t,
                    0.1,
                ]
            })
            .collect(),
    )
    .unwrap();
    for reference in [scenario, shifted] {
        let mut buf = Vec::new();
        write_reference_csv(&reference, &mut buf).unwrap();
        let text = String::from_utf8(buf).unwrap();
        assert!(text.starts_with("t,f_x,f_y,f_z,omega_x,omega_y,omega_z\n"));
        assert_eq!(text.lines().count(), reference.len() + 1);
        let back = read_reference(text.as_bytes(), "memory", reference.dt()).unwrap();
        assert_eq!(back, reference);
    }
}
