//! The error of a configuration file, located by file, line, column and
//! field: what the chain's reader (`kinematics-gen`) and the controller's
//! `[mpc]` table (`cuegen-mpc`) both report, so that neither needs the
//! other for it.

use std::fmt;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// An error in a configuration file, located by file, line and column.
#[derive(Clone, Debug, PartialEq)]
pub struct ConfigError {
    /// The file.
    pub file: PathBuf,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// Dotted path of the field (`stages[2].limits.phi.position`).
    pub field: String,
    /// What is wrong and what would be valid.
    pub message: String,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}:{}: {}: {}",
            self.file.display(),
            self.line,
            self.column,
            self.field,
            self.message
        )
    }
}

impl std::error::Error for ConfigError {}

impl ConfigError {
    /// The error `message` about `field` at byte `offset` of the
    /// configuration `text` read from `file` (line and column counted from
    /// the text).
    ///
    /// # Example
    /// ```
    /// use std::path::Path;
    /// let e = cuegen_runtime::ConfigError::at(Path::new("a.toml"), "x = 1\ny = 2\n", 10, "y", "too big");
    /// assert_eq!(e.to_string(), "a.toml:2:5: y: too big");
    /// ```
    pub fn at(
        file: &Path,
        text: &str,
        offset: usize,
        field: &str,
        message: impl Into<String>,
    ) -> ConfigError {
        let start = offset.min(text.len());
        let before = &text[..start];
        ConfigError {
            file: file.to_owned(),
            line: before.matches('\n').count() + 1,
            column: before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1,
            field: field.to_owned(),
            message: message.into(),
        }
    }

    /// The error of deserialising the TOML `text` read from `file`, from
    /// the deserialiser's `message` at its byte `span`: located, with the
    /// dotted path of the field there (the table header above it, the key
    /// of its line, the key inside an inline table), or for serde's
    /// "missing field" the path of the table that lacks it, then the field.
    ///
    /// # Example
    /// ```
    /// use std::path::Path;
    /// let text = "[mpc]\nhorizon = -1\n";
    /// let e = cuegen_runtime::ConfigError::from_deserialize(Path::new("a.toml"), text, Some(16..18), "invalid value");
    /// assert_eq!(e.to_string(), "a.toml:2:11: mpc.horizon: invalid value");
    /// ```
    pub fn from_deserialize(
        file: &Path,
        text: &str,
        span: Option<Range<usize>>,
        message: &str,
    ) -> ConfigError {
        let span = span.unwrap_or(0..0);
        let message = message.trim();
        let missing = message
            .strip_prefix("missing field `")
            .and_then(|m| m.split('`').next());
        let field = field_at(text, span.start, missing);
        ConfigError::at(file, text, span.start, &field, message)
    }

    /// The error of deserialising the configuration `text` read from
    /// `file`, located, with the dotted path of the field it is about
    /// (`mpc.weights.input`): [`ConfigError::from_deserialize`] of a
    /// `toml` error (feature `toml`).
    #[cfg(feature = "toml")]
    pub fn from_toml(file: &Path, text: &str, error: &toml::de::Error) -> ConfigError {
        ConfigError::from_deserialize(file, text, error.span(), error.message())
    }
}

/// The dotted path of the field at `offset` of `text`: the table header
/// above it (`stages[1]` for the second `[[stages]]`), the key of its line
/// and the key inside an inline table. With `missing`, the path of the table
/// that lacks the field `missing`, then `missing`.
fn field_at(text: &str, offset: usize, missing: Option<&str>) -> String {
    let start = offset.min(text.len());
    let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[start..].find('\n').map_or(text.len(), |i| start + i);
    let line = &text[line_start..line_end];
    let head = &text[line_start..start];
    let mut path: Vec<String> = table_at(text, line_end).into_iter().collect();
    // A missing field is reported at the start of its table: a header,
    // an inline table, or (for the root) the first key.
    let table_start = missing.is_some() && head.trim().is_empty();
    if !line.trim_start().starts_with('[') && !table_start {
        if let Some((key, _)) = line.split_once('=') {
            path.push(key.trim().to_owned());
        }
        if let Some(open) = head.rfind('{') {
            let entry = head[open + 1..].rsplit(',').next().unwrap_or_default();
            let inline = match entry.split_once('=') {
                Some((key, _)) => key.trim(),
                None => {
                    let rest = &text[start..];
                    let end = rest
                        .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '-'))
                        .unwrap_or(rest.len());
                    &rest[..end]
                }
            };
            if !inline.is_empty() {
                path.push(inline.to_owned());
            }
        }
    }
    path.extend(missing.map(str::to_owned));
    path.join(".")
}

/// The table header at or above the line of `text` that ends at
/// `line_end`, with the index of an array of tables (`stages[2]`).
fn table_at(text: &str, line_end: usize) -> Option<String> {
    // A header is `[key]` or `[[key]]`; lines of a multi-line array
    // (`[0.1, 0.2, 0.0],`) start with `[` too, but not with a key.
    let is_header = |l: &str| {
        let inner = l.trim_start_matches('[').trim_end_matches(']').trim();
        l.starts_with('[')
            && l.ends_with(']')
            && inner.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_' || c == '"')
            && inner
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "_-.\" ".contains(c))
    };
    let headers = text[..line_end]
        .lines()
        .map(|l| l.split('#').next().unwrap_or_default().trim())
        .filter(|l| is_header(l));
    let last = headers.clone().next_back()?;
    let name = last.trim_matches(|c| c == '[' || c == ']').trim();
    if last.starts_with("[[") {
        let index = headers.filter(|l| *l == last).count() - 1;
        Some(format!("{name}[{index}]"))
    } else {
        Some(name.to_owned())
    }
}
