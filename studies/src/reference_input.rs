//! References from and to CSV files.
//!
//! Format: a header line naming the seven columns `t`, `f_x`, `f_y`, `f_z`,
//! `omega_x`, `omega_y`, `omega_z` (exact, case-sensitive names, in any
//! order; whitespace around names and values is ignored), then one row per
//! sample. SI units: `t` in s, specific force in m/s² with gravity included
//! (`f_z ≈ +9.81` at rest), rates in rad/s, body frame x forward, y left,
//! z up. Times must increase strictly; any spacing is accepted, the reader
//! resamples to the step asked for by linear interpolation, starting at the
//! first time. Blank lines are skipped, `\r\n` line ends accepted; error
//! lines count every line, as an editor does.

use std::collections::VecDeque;
use std::fmt::Display;
use std::fs::File;
use std::io::{self, BufWriter, Read, Write};
use std::path::Path;

use csv::{ErrorKind, Position, ReaderBuilder, StringRecord, Terminator};
use thiserror::Error;

use crate::reference::{check_dt, sample_count, Reference, ReferenceError};
use mpc::GRAVITY;

/// Column names of the CSV format, time first, in the order the writer uses.
const COLUMNS: [&str; 7] = ["t", "f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z"];

/// Most samples a resampled reference may have (10⁷: 2.8 h at 1 kHz).
const MAX_SAMPLES: usize = 10_000_000;

/// Why a reference CSV could not be read. Every message starts with
/// `file:line:` (lines 1-based, as an editor counts them).
#[derive(Debug, Error)]
pub enum ReferenceInputError {
    /// The file could not be opened or read.
    #[error("{file}: {source}")]
    Io {
        /// File name as given.
        file: String,
        /// The I/O error.
        source: io::Error,
    },
    /// The file is not valid CSV text (e.g. not UTF-8).
    #[error("{file}:{line}: malformed CSV: {message}")]
    Malformed {
        /// File name as given.
        file: String,
        /// Line of the record.
        line: u64,
        /// What the CSV parser reported.
        message: String,
    },
    /// The file holds no line at all.
    #[error("{file}:1: empty file; expected the header `{}`", COLUMNS.join(","))]
    EmptyFile {
        /// File name as given.
        file: String,
    },
    /// The first line holds numbers, not column names.
    #[error("{file}:{line}: missing header: the first line is data (`{first}`); expected the header `{}`", COLUMNS.join(","))]
    MissingHeader {
        /// File name as given.
        file: String,
        /// Line of the first record.
        line: u64,
        /// The first line's fields, joined by commas.
        first: String,
    },
    /// A column name appears twice in the header.
    #[error("{file}:{line}: column `{column}` appears twice in the header (fields {first} and {second})")]
    DuplicateColumn {
        /// File name as given.
        file: String,
        /// Line of the header.
        line: u64,
        /// The repeated name.
        column: String,
        /// 1-based field index of its first occurrence.
        first: usize,
        /// 1-based field index of its second occurrence.
        second: usize,
    },
    /// The header names columns that are not part of the format.
    #[error("{file}:{line}: unknown column(s) {}; expected exactly {}", quoted(columns), quoted(&COLUMNS))]
    UnknownColumns {
        /// File name as given.
        file: String,
        /// Line of the header.
        line: u64,
        /// The unknown names, in header order.
        columns: Vec<String>,
    },
    /// The header lacks columns of the format.
    #[error("{file}:{line}: missing column(s) {}; expected exactly {}", quoted(columns), quoted(&COLUMNS))]
    MissingColumns {
        /// File name as given.
        file: String,
        /// Line of the header.
        line: u64,
        /// The missing names, in format order.
        columns: Vec<&'static str>,
    },
    /// The file ends after the header.
    #[error("{file}:{line}: no data after the header; need at least 2 samples")]
    NoData {
        /// File name as given.
        file: String,
        /// Line after the header.
        line: u64,
    },
    /// The file has a single data row; resampling needs two.
    #[error("{file}:{line}: only one data row; need at least 2 samples")]
    TooFewSamples {
        /// File name as given.
        file: String,
        /// Line of the only data row.
        line: u64,
    },
    /// A row has a different number of fields than the header.
    #[error("{file}:{line}: {found} fields, the header has {expected}")]
    FieldCount {
        /// File name as given.
        file: String,
        /// Line of the row.
        line: u64,
        /// Fields in the header.
        expected: usize,
        /// Fields in the row.
        found: usize,
    },
    /// A field is not a number.
    #[error("{file}:{line}: column `{column}`: `{value}` is not a number")]
    NotANumber {
        /// File name as given.
        file: String,
        /// Line of the row.
        line: u64,
        /// Column name.
        column: &'static str,
        /// The field as written.
        value: String,
    },
    /// A field is NaN or infinite.
    #[error("{file}:{line}: column `{column}`: `{value}` is not finite")]
    NotFinite {
        /// File name as given.
        file: String,
        /// Line of the row.
        line: u64,
        /// Column name.
        column: &'static str,
        /// The field as written.
        value: String,
    },
    /// A time equals the previous row's.
    #[error("{file}:{line}: column `t`: time {time} s repeats line {previous_line}; times must increase strictly")]
    DuplicateTime {
        /// File name as given.
        file: String,
        /// Line of the row.
        line: u64,
        /// The repeated time, s.
        time: f64,
        /// Line of the previous row.
        previous_line: u64,
    },
    /// A time is before the previous row's.
    #[error("{file}:{line}: column `t`: time {time} s is before {previous} s on line {previous_line}; times must increase strictly")]
    TimeDecreasing {
        /// File name as given.
        file: String,
        /// Line of the row.
        line: u64,
        /// The time of the row, s.
        time: f64,
        /// Time of the previous row, s.
        previous: f64,
        /// Line of the previous row.
        previous_line: u64,
    },
    /// The resampled reference would exceed `MAX_SAMPLES` (10⁷) samples.
    #[error("{file}:{line}: column `t`: time {time} s gives more than {MAX_SAMPLES} samples at dt = {dt} s")]
    TooLong {
        /// File name as given.
        file: String,
        /// Line of the row.
        line: u64,
        /// The time of the row, s.
        time: f64,
        /// The resampling step, s.
        dt: f64,
    },
    /// The mean of `f_z` is near 0: acceleration without gravity.
    #[error("{file}:{first_line}-{last_line}: column `f_z`: f_z looks like acceleration without gravity (mean {mean:.3} m/s²); specific force must include gravity (+9.81 at rest)")]
    GravityMissing {
        /// File name as given.
        file: String,
        /// First data line.
        first_line: u64,
        /// Last data line.
        last_line: u64,
        /// Mean of `f_z` over the rows, m/s².
        mean: f64,
    },
    /// The mean of `f_z` is near −9.81: z points down.
    #[error("{file}:{first_line}-{last_line}: column `f_z`: the sign of f_z looks flipped (mean {mean:.3} m/s²); z points up, so specific force is +9.81 at rest")]
    GravityFlipped {
        /// File name as given.
        file: String,
        /// First data line.
        first_line: u64,
        /// Last data line.
        last_line: u64,
        /// Mean of `f_z` over the rows, m/s².
        mean: f64,
    },
    /// The resampling step is out of range.
    #[error("{file}: {source}")]
    Reference {
        /// File name as given.
        file: String,
        /// The reason.
        source: ReferenceError,
    },
}

/// `` `a`, `b` `` for error messages.
fn quoted<T: Display>(names: &[T]) -> String {
    names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Reads a reference CSV file (see the module docs for the format) and
/// resamples it to step `dt` from its first time.
///
/// # Example
///
/// ```
/// let dir = std::env::temp_dir().join(format!("mpc-doc-{}", std::process::id()));
/// std::fs::create_dir_all(&dir)?;
/// let file = dir.join("brake.csv");
/// std::fs::write(&file, "t,f_x,f_y,f_z,omega_x,omega_y,omega_z\n\
///                        0,0,0,9.81,0,0,0\n\
///                        1,-4,0,9.81,0,0,0\n")?;
/// let reference = studies::read_reference_csv(&file, 0.25)?;
/// assert_eq!(reference.len(), 5);
/// assert_eq!(reference.samples()[2][0], -2.0);
/// # std::fs::remove_dir_all(&dir)?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn read_reference_csv(
    path: impl AsRef<Path>,
    dt: f64,
) -> Result<Reference, ReferenceInputError> {
    let path = path.as_ref();
    let file = path.display().to_string();
    match File::open(path) {
        Ok(reader) => read_reference(reader, &file, dt),
        Err(source) => Err(ReferenceInputError::Io { file, source }),
    }
}

/// Reads reference CSV text from `reader`, streaming, and resamples it to
/// step `dt`; `file` names the source in error messages (e.g. `-` for
/// standard input).
///
/// # Example
///
/// ```
/// let text = "t,f_x,f_y,f_z,omega_x,omega_y,omega_z\n0,0,0,0,0,0,0\n1,0,0,0,0,0,0\n";
/// let err = studies::read_reference(text.as_bytes(), "log.csv", 0.01).unwrap_err();
/// assert!(err.to_string().starts_with(
///     "log.csv:2-3: column `f_z`: f_z looks like acceleration without gravity"
/// ));
/// ```
pub fn read_reference(
    reader: impl Read,
    file: &str,
    dt: f64,
) -> Result<Reference, ReferenceInputError> {
    let file = file.to_owned();
    if let Err(source) = check_dt(dt) {
        return Err(ReferenceInputError::Reference { file, source });
    }
    let mut csv = csv_reader(reader);
    let mut record = StringRecord::new();
    let Some(header_line) = read_record(&mut csv, &mut record, &file)? else {
        return Err(ReferenceInputError::EmptyFile { file });
    };
    let order = column_order(&record, &file, header_line)?;

    let mut resampler: Option<Resampler> = None;
    let mut rows = 0_u64;
    let mut f_z_sum = 0.0;
    let (mut first_line, mut last_line) = (0, header_line);
    while let Some(line) = read_record(&mut csv, &mut record, &file)? {
        if record.len() != order.len() {
            return Err(ReferenceInputError::FieldCount {
                file,
                line,
                expected: order.len(),
                found: record.len(),
            });
        }
        let mut values = [0.0; 7];
        for (field, &column) in record.iter().zip(&order) {
            values[column] = parse(field.trim(), COLUMNS[column], &file, line)?;
        }
        let (t, sample) = (values[0], std::array::from_fn(|i| values[i + 1]));
        match &mut resampler {
            None => {
                first_line = line;
                resampler = Some(Resampler::new(dt, t, sample));
            }
            Some(r) => {
                if t <= r.time {
                    return Err(time_error(file, line, t, r.time, last_line));
                }
                // A span of 1e7·dt or more is too long; checking that first
                // keeps huge (or, for t0 = -1e308 and t = 1e308, infinite)
                // spans out of `sample_count`, whose `+ 1` would overflow.
                let span = t - r.t0;
                let ratio = span / dt;
                if ratio.is_nan()
                    || ratio >= MAX_SAMPLES as f64
                    || sample_count(span, dt) > MAX_SAMPLES
                {
                    return Err(ReferenceInputError::TooLong {
                        file,
                        line,
                        time: t,
                        dt,
                    });
                }
                r.push(t, sample);
            }
        }
        rows += 1;
        f_z_sum += values[3];
        last_line = line;
    }
    let Some(resampler) = resampler.filter(|_| rows >= 2) else {
        return Err(if rows == 0 {
            ReferenceInputError::NoData {
                file,
                line: header_line + 1,
            }
        } else {
            ReferenceInputError::TooFewSamples {
                file,
                line: last_line,
            }
        });
    };
    let mean = f_z_sum / rows as f64;
    if mean.abs() < 2.0 {
        return Err(ReferenceInputError::GravityMissing {
            file,
            first_line,
            last_line,
            mean,
        });
    }
    if (mean + GRAVITY).abs() < 2.0 {
        return Err(ReferenceInputError::GravityFlipped {
            file,
            first_line,
            last_line,
            mean,
        });
    }
    resampler
        .finish()
        .map_err(|source| ReferenceInputError::Reference { file, source })
}

/// Writes `reference` as CSV: the header `t,f_x,f_y,f_z,omega_x,omega_y,omega_z`
/// and one row per sample (no padding), numbers in Rust's shortest
/// round-trip form, so [`read_reference`] at the same `dt` gives the
/// reference back exactly.
///
/// # Example
///
/// ```
/// let reference = studies::Scenario::Braking.reference(0.01)?;
/// let mut csv = Vec::new();
/// studies::write_reference_csv(&reference, &mut csv)?;
/// assert_eq!(studies::read_reference(&csv[..], "braking.csv", 0.01)?, reference);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn write_reference_csv(reference: &Reference, writer: impl Write) -> io::Result<()> {
    let mut out = BufWriter::new(writer);
    writeln!(out, "{}", COLUMNS.join(","))?;
    for (k, s) in reference.samples().iter().enumerate() {
        writeln!(
            out,
            "{},{},{},{},{},{},{}",
            reference.time(k),
            s[0],
            s[1],
            s[2],
            s[3],
            s[4],
            s[5]
        )?;
    }
    out.flush()
}

/// A reader that remembers where the runs of consecutive newlines it has
/// passed on start and how long they are, so that a record's first line
/// can be told apart from the blank lines the CSV parser skips before it
/// (its own record positions count those). Runs the parser has passed are
/// dropped, so this holds about one read-ahead buffer's worth.
struct Tail<R> {
    inner: R,
    bytes: u64,
    /// `(offset, length)` of each run of `\n` bytes, in input order.
    newline_runs: VecDeque<(u64, u64)>,
}

impl<R> Tail<R> {
    fn new(inner: R) -> Self {
        Self {
            inner,
            bytes: 0,
            newline_runs: VecDeque::new(),
        }
    }
}

impl<R: Read> Read for Tail<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.inner.read(buf)?;
        for (i, &b) in buf[..n].iter().enumerate() {
            if b != b'\n' {
                continue;
            }
            let at = self.bytes + i as u64;
            match self.newline_runs.back_mut() {
                Some((start, len)) if *start + *len == at => *len += 1,
                _ => self.newline_runs.push_back((at, 1)),
            }
        }
        self.bytes += n as u64;
        Ok(n)
    }
}

/// The CSV parser as this format needs it: no header handling (done here,
/// to report its line), any field count (checked here), and only `\n` ends
/// a record, so that a CRLF line end leaves a `\r` that trimming removes
/// and the parser's line count stays in step with its records.
fn csv_reader<R: Read>(reader: R) -> csv::Reader<Tail<R>> {
    ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .terminator(Terminator::Any(b'\n'))
        .from_reader(Tail::new(reader))
}

/// Reads the next non-blank record and returns its (first) line, 1-based;
/// `None` at the end of the input.
fn read_record<R: Read>(
    csv: &mut csv::Reader<Tail<R>>,
    record: &mut StringRecord,
    file: &str,
) -> Result<Option<u64>, ReferenceInputError> {
    loop {
        let before = csv.position().clone();
        let result = csv.read_record(record);
        let line = first_line(csv, &before);
        match result {
            Ok(false) => return Ok(None),
            Ok(true) if record.len() == 1 && record[0].trim().is_empty() => continue,
            Ok(true) => return Ok(Some(line)),
            Err(err) => {
                let file = file.to_owned();
                let message = err.to_string();
                return Err(match err.into_kind() {
                    ErrorKind::Io(source) => ReferenceInputError::Io { file, source },
                    _ => ReferenceInputError::Malformed {
                        file,
                        line,
                        message,
                    },
                });
            }
        }
    }
}

/// First line of the record just read from position `before`: the
/// parser's line there (one plus the newlines before it) plus the blank
/// lines it skipped, which are the newline run starting right at `before`.
/// Counting from the start, rather than back from the end, needs no guess
/// whether a final newline ended the record or sat inside a quoted field
/// that the input cut off.
fn first_line<R: Read>(csv: &mut csv::Reader<Tail<R>>, before: &Position) -> u64 {
    let end = csv.position().byte();
    let runs = &mut csv.get_mut().newline_runs;
    let skipped = runs
        .iter()
        .find(|&&(start, len)| start + len > before.byte())
        .filter(|&&(start, _)| start <= before.byte())
        .map_or(0, |&(start, len)| start + len - before.byte());
    while runs.front().is_some_and(|&(start, len)| start + len <= end) {
        runs.pop_front();
    }
    before.line() + skipped
}

/// For each header field, the index into [`COLUMNS`] it names.
fn column_order(
    header: &StringRecord,
    file: &str,
    line: u64,
) -> Result<Vec<usize>, ReferenceInputError> {
    let file = file.to_owned();
    let names: Vec<&str> = header.iter().map(str::trim).collect();
    if names.iter().all(|f| f.parse::<f64>().is_ok()) {
        return Err(ReferenceInputError::MissingHeader {
            file,
            line,
            first: names.join(","),
        });
    }
    for (second, name) in names.iter().enumerate() {
        if let Some(first) = names[..second].iter().position(|n| n == name) {
            return Err(ReferenceInputError::DuplicateColumn {
                file,
                line,
                column: (*name).to_owned(),
                first: first + 1,
                second: second + 1,
            });
        }
    }
    let unknown: Vec<String> = names
        .iter()
        .filter(|n| !COLUMNS.contains(n))
        .map(|n| (*n).to_owned())
        .collect();
    if !unknown.is_empty() {
        return Err(ReferenceInputError::UnknownColumns {
            file,
            line,
            columns: unknown,
        });
    }
    let missing: Vec<&'static str> = COLUMNS.into_iter().filter(|c| !names.contains(c)).collect();
    if !missing.is_empty() {
        return Err(ReferenceInputError::MissingColumns {
            file,
            line,
            columns: missing,
        });
    }
    // Every name is known and none repeats, so each has its index.
    Ok(names
        .iter()
        .filter_map(|n| COLUMNS.iter().position(|c| c == n))
        .collect())
}

/// Parses one finite number.
fn parse(
    field: &str,
    column: &'static str,
    file: &str,
    line: u64,
) -> Result<f64, ReferenceInputError> {
    match field.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(ReferenceInputError::NotFinite {
            file: file.to_owned(),
            line,
            column,
            value: field.to_owned(),
        }),
        Err(_) => Err(ReferenceInputError::NotANumber {
            file: file.to_owned(),
            line,
            column,
            value: field.to_owned(),
        }),
    }
}

fn time_error(
    file: String,
    line: u64,
    time: f64,
    previous: f64,
    previous_line: u64,
) -> ReferenceInputError {
    if time == previous {
        ReferenceInputError::DuplicateTime {
            file,
            line,
            time,
            previous_line,
        }
    } else {
        ReferenceInputError::TimeDecreasing {
            file,
            line,
            time,
            previous,
            previous_line,
        }
    }
}

/// Streaming linear resampler onto `t0 + k·dt`.
struct Resampler {
    dt: f64,
    t0: f64,
    /// Time and values of the latest input sample.
    time: f64,
    last: [f64; 6],
    out: Vec<[f64; 6]>,
}

impl Resampler {
    fn new(dt: f64, t0: f64, first: [f64; 6]) -> Self {
        Self {
            dt,
            t0,
            time: t0,
            last: first,
            out: vec![first],
        }
    }

    /// Adds the input sample `(t, y)`, `t` after the previous one, and
    /// emits every output time up to `t`.
    fn push(&mut self, t: f64, y: [f64; 6]) {
        let (t_prev, y_prev) = (self.time, self.last);
        loop {
            let tau = self.t0 + self.out.len() as f64 * self.dt;
            if tau > t {
                break;
            }
            let u = (tau - t_prev) / (t - t_prev);
            self.out
                .push(std::array::from_fn(|i| (1.0 - u) * y_prev[i] + u * y[i]));
        }
        self.time = t;
        self.last = y;
    }

    /// Emits an output time that misses the last input time by rounding
    /// only, then builds the reference.
    fn finish(mut self) -> Result<Reference, ReferenceError> {
        let n = sample_count(self.time - self.t0, self.dt);
        self.out.resize(n, self.last);
        Reference::new(self.dt, self.t0, self.out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Lines of the records of `text` as the reader reports them.
    fn lines(text: &str) -> Vec<u64> {
        let mut csv = csv_reader(text.as_bytes());
        let mut record = StringRecord::new();
        let mut out = Vec::new();
        while let Some(line) = read_record(&mut csv, &mut record, "x").unwrap() {
            out.push(line);
        }
        out
    }

    /// Line numbers as an editor shows them, whatever the line ends, blank
    /// lines, a missing final newline or quoted fields spanning lines.
    #[test]
    fn record_lines_count_like_an_editor() {
        assert_eq!(lines("a\nb\nc\n"), [1, 2, 3]);
        assert_eq!(lines("a\nb\nc"), [1, 2, 3]);
        assert_eq!(lines("a\n\nb\n\n\nc"), [1, 3, 6]);
        assert_eq!(lines("a\n\nb\n\n\nc\n\n"), [1, 3, 6]);
        assert_eq!(lines("a\r\n\r\nb\r\nc\r\n"), [1, 3, 4]);
        assert_eq!(lines("a\r\n\r\nb\r\nc"), [1, 3, 4]);
        assert_eq!(lines("a,\"x\ny\"\nb\n"), [1, 3]);
        assert_eq!(lines("\n\na"), [3]);
        assert_eq!(lines("a\r\n \r\nb"), [1, 3]);
    }
}
