//! The `cuegen` command-line tool.
fn main() {}
