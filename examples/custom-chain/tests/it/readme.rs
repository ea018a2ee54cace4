//! The README's "Using a chain from your own crate" quotes this crate: every
//! Rust block there that starts with a `// <file>` line appears verbatim in
//! that file of this crate, which the workspace compiles and tests.

use std::path::Path;

#[test]
fn readme_snippets_are_this_crate() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(dir.join("../../README.md")).unwrap();
    let start = readme
        .find("\n## Using a chain from your own crate\n")
        .expect("the README has the section");
    let section = &readme[start + 1..];
    let section = &section[..section[3..].find("\n## ").map_or(section.len(), |e| e + 3)];
    let mut quoted = Vec::new();
    for block in section.split("```rust").skip(1) {
        let code = &block[block.find('\n').unwrap() + 1..block.find("```").unwrap()];
        let (first, body) = code.split_once('\n').unwrap();
        let file = first
            .strip_prefix("// ")
            .and_then(|f| f.split_whitespace().next())
            .unwrap_or_else(|| panic!("a quoted block starts with `// <file>`: {first}"));
        let text = std::fs::read_to_string(dir.join(file)).unwrap();
        assert!(
            text.contains(body),
            "README block of {file} is not in examples/custom-chain/{file}:\n{body}"
        );
        quoted.push(file);
    }
    assert_eq!(quoted, ["build.rs", "src/lib.rs"]);
}
