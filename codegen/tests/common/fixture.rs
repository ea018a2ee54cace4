//! Committed expected-output files checked against what the code produces
//! now (also used by the workspace's `tests/it/preset_fixtures.rs`).

use std::path::Path;

/// Checks that `path` holds `contents`; with `UPDATE_FIXTURES=1` rewrites it
/// instead (the rust-analyzer `ensure_file_contents` pattern).
pub fn ensure_file_contents(path: &Path, contents: &str) {
    let old = std::fs::read_to_string(path).unwrap_or_default();
    if old == contents {
        return;
    }
    if std::env::var_os("UPDATE_FIXTURES").is_some_and(|v| v == "1") {
        std::fs::write(path, contents).expect("fixture is writable");
        eprintln!("updated {}", path.display());
        return;
    }
    let line = old
        .lines()
        .zip(contents.lines())
        .position(|(a, b)| a != b)
        .unwrap_or_else(|| old.lines().count().min(contents.lines().count()));
    panic!(
        "{} is out of date (first difference at line {}); rerun with UPDATE_FIXTURES=1 and review the diff",
        path.display(),
        line + 1
    );
}
