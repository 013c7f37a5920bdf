//! Workspace-level integration tests: they run the `covib` binary end to end.
//!
//! The test files live beside this one (`tests/*.rs`, declared in `Cargo.toml`). The helpers
//! here locate the binary that `cargo test --workspace` builds (cargo builds `covib` because
//! the `covib-cli` package has an integration test of its own) and run it.

use std::path::PathBuf;
use std::process::{Command, Output};

/// The path of the `covib` binary built by this `cargo test` run.
///
/// # Panics
/// If the binary is not there: run the tests with `cargo test --workspace` (or build it first
/// with `cargo build -p covib-cli`).
pub fn covib() -> PathBuf {
    let exe = std::env::current_exe().expect("the test binary has a path");
    // target/<profile>/deps/<test> -> target/<profile>/covib
    let dir = exe
        .parent()
        .and_then(|d| d.parent())
        .expect("the test binary lives in target/<profile>/deps");
    let bin = dir.join(format!("covib{}", std::env::consts::EXE_SUFFIX));
    assert!(
        bin.exists(),
        "{} is missing: run `cargo test --workspace`, or `cargo build -p covib-cli` first",
        bin.display()
    );
    bin
}

/// Runs `covib` with `args` and returns its output.
pub fn run(args: &[&str]) -> Output {
    Command::new(covib())
        .args(args)
        .output()
        .expect("covib runs")
}

/// Stdout as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).expect("stdout is UTF-8")
}

/// Stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).expect("stderr is UTF-8")
}

/// Asserts the CLI.md error contract: exit code 2, nothing on stdout, every stderr line
/// starts with `error:`, no panic message; returns stderr.
pub fn assert_error(o: &Output) -> String {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "exit code; stderr: {err}");
    assert!(o.stdout.is_empty(), "stdout must be empty: {}", stdout(o));
    assert!(!err.is_empty(), "stderr must say what was wrong");
    for line in err.lines() {
        assert!(line.starts_with("error:"), "line without `error:`: {line}");
    }
    assert!(!err.contains("panicked"), "panic: {err}");
    err
}

/// Writes `text` to a fresh temporary file and returns it (kept alive by the caller).
pub fn temp_file(text: &str) -> tempfile::NamedTempFile {
    use std::io::Write;
    let mut f = tempfile::NamedTempFile::new().expect("temp file");
    f.write_all(text.as_bytes()).expect("write temp file");
    f
}
