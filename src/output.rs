//! What every command's presentation shares: the JSON shape of a run's
//! quality fields, the progress bar, JSON, CSV and text files, the key
//! file of `serve` and `replay`.

use std::fs::File;
use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;
use studies::Reference;

use crate::cli_error::CliError;

/// Output channels `[f_x, f_y, f_z, omega_x, omega_y, omega_z]`, in the
/// order of `y`.
pub const CHANNELS: [&str; 6] = Reference::CHANNELS;

/// Units of [`CHANNELS`].
pub const UNITS: [&str; 6] = ["m/s²", "m/s²", "m/s²", "rad/s", "rad/s", "rad/s"];

pub use cuegen::summary::{micros, QualityJson, RATE_AXES};

/// RMS over three channels (`rmse[axes]`): one tracking figure for the
/// specific force or the rates.
pub fn rms3(rmse: &[f64]) -> f64 {
    (rmse.iter().map(|e| e * e).sum::<f64>() / 3.0).sqrt()
}

/// The progress bar of long work on standard error: `message`, the bar,
/// the count of `len` and the time left.
pub fn progress_bar(len: usize, message: impl Into<String>) -> ProgressBar {
    let bar = ProgressBar::new(len as u64).with_style(
        ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} {eta}")
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar.set_message(message.into());
    bar
}

/// `value` as the one JSON object (line) a command prints.
pub fn json(value: &impl Serialize) -> Result<String, CliError> {
    Ok(serde_json::to_string(value)? + "\n")
}

/// Creates the directory that `path` is in.
fn create_parent(path: &Path) -> Result<(), CliError> {
    match path.parent().filter(|d| !d.as_os_str().is_empty()) {
        Some(dir) => std::fs::create_dir_all(dir).map_err(|source| CliError::Write {
            path: dir.to_owned(),
            source,
        }),
        None => Ok(()),
    }
}

/// Writes `text` to `path`, creating its directory.
pub fn write_file(path: &Path, text: &str) -> Result<(), CliError> {
    create_parent(path)?;
    std::fs::write(path, text).map_err(|source| CliError::Write {
        path: path.to_owned(),
        source,
    })
}

/// A CSV file being written: a header, then rows of numbers and words.
pub struct Csv {
    writer: csv::Writer<File>,
    path: std::path::PathBuf,
}

impl Csv {
    /// Creates `path` (and its directory) and writes the `header` row.
    pub fn create<S: AsRef<str>>(path: &Path, header: &[S]) -> Result<Self, CliError> {
        create_parent(path)?;
        let writer = csv::Writer::from_path(path).map_err(|source| CliError::Csv {
            path: path.to_owned(),
            source,
        })?;
        let mut csv = Csv {
            writer,
            path: path.to_owned(),
        };
        csv.row(header.iter().map(AsRef::as_ref))?;
        Ok(csv)
    }

    /// Writes one row of cells (numbers as `Display` writes them).
    pub fn row<I, T>(&mut self, cells: I) -> Result<(), CliError>
    where
        I: IntoIterator<Item = T>,
        T: std::fmt::Display,
    {
        let cells: Vec<String> = cells.into_iter().map(|c| c.to_string()).collect();
        self.writer
            .write_record(&cells)
            .map_err(|source| self.error(source))
    }

    /// Flushes the file.
    pub fn finish(mut self) -> Result<(), CliError> {
        self.writer
            .flush()
            .map_err(|source| self.error(csv::Error::from(source)))
    }

    fn error(&self, source: csv::Error) -> CliError {
        CliError::Csv {
            path: self.path.clone(),
            source,
        }
    }
}

/// A flag that SIGINT and SIGTERM set, for a loop that stops cleanly
/// (`serve` parks the platform, `replay` stops sending).
pub fn stop_on_signals() -> Result<Arc<AtomicBool>, CliError> {
    let stop = Arc::new(AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(signal, Arc::clone(&stop)).map_err(CliError::Signal)?;
    }
    Ok(stop)
}

/// The key of `--key FILE`, refused with a format that has no tags.
pub fn load_key(
    path: Option<&std::path::Path>,
    format: live::Format,
) -> Result<Option<live::Key>, CliError> {
    let Some(path) = path else { return Ok(None) };
    if format != live::Format::Cuegen {
        return Err(CliError::KeyFormat { format });
    }
    Ok(Some(live::Key::from_file(path)?))
}
