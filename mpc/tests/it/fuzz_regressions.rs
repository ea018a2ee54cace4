//! Inputs found by the `reference_csv` fuzz target (fuzz/, docs/FUZZING.md)
//! that once panicked or named a wrong line.

use studies::{read_reference, ReferenceInputError};

const HEADER: &str = "t,f_x,f_y,f_z,omega_x,omega_y,omega_z";

fn read(text: &str) -> Result<studies::Reference, ReferenceInputError> {
    read_reference(text.as_bytes(), "fuzz.csv", 0.01)
}

/// Times -1e308 and 1e308: their difference overflows to infinity, whose
/// sample count overflowed `usize` (a panic in debug builds, a wrap to 0
/// and an endless resampling loop in release builds). It is too long.
#[test]
fn infinite_time_span_is_too_long() {
    let text = format!("{HEADER}\n-1e308,0,0,9.81,0,0,0\n1e308,0,0,9.81,0,0,0\n");
    let err = read(&text).unwrap_err();
    assert!(
        matches!(err, ReferenceInputError::TooLong { line: 3, .. }),
        "{err}"
    );
}

/// A finite span whose sample count exceeds `usize` is too long as well.
#[test]
fn huge_finite_time_span_is_too_long() {
    let text = format!("{HEADER}\n0,0,0,9.81,0,0,0\n1e300,0,0,9.81,0,0,0\n");
    let err = read(&text).unwrap_err();
    assert!(
        matches!(err, ReferenceInputError::TooLong { line: 3, .. }),
        "{err}"
    );
}

/// A quoted field left open runs to the end of the input and keeps the
/// final newline; the record's line was counted back from that newline as
/// if it ended the record, one too few: line 0 for the header.
#[test]
fn unterminated_quote_in_header_names_line_1() {
    let text = format!("{HEADER},\"speed\n");
    let err = read(&text).unwrap_err();
    assert!(
        matches!(err, ReferenceInputError::UnknownColumns { line: 1, .. }),
        "{err}"
    );
    assert!(err.to_string().starts_with("fuzz.csv:1: "), "{err}");
}

/// The same in a data row after blank lines: the row starts on line 5.
#[test]
fn unterminated_quote_in_row_names_its_first_line() {
    let text = format!("{HEADER}\n0,0,0,9.81,0,0,0\n\n\n0.1,\"0,0\n9.81\n");
    let err = read(&text).unwrap_err();
    assert!(
        matches!(
            err,
            ReferenceInputError::FieldCount {
                line: 5,
                expected: 7,
                found: 2,
                ..
            }
        ),
        "{err}"
    );
}

/// A closed quoted field holding a newline, at the end of the input with
/// its terminator: the line of the next record is unaffected, and the row
/// itself is named by its first line.
#[test]
fn closed_quote_with_newline_names_its_first_line() {
    let text = format!("{HEADER}\n0,0,0,9.81,0,0,0\n\n0.1,0,0,\"9.81\nx\",0,0,0\n");
    let err = read(&text).unwrap_err();
    assert!(
        matches!(
            err,
            ReferenceInputError::NotANumber {
                line: 4,
                column: "f_z",
                ..
            }
        ),
        "{err}"
    );
}
