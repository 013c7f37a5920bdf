//! Workspace-level integration tests: they run the `covib` binary end to end.
//!
//! The test files live beside this one (`tests/*.rs`, declared in `Cargo.toml`). The helpers
//! here locate the binary that `cargo test --workspace` (or `cargo test -p covib-cli -p
//! covib-tests`) builds (cargo builds `covib` because the `covib-cli` package has an
//! integration test of its own), refuse a binary older than the sources, and run it.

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
        "{} is missing: run `cargo test -p covib-cli -p covib-tests` or `cargo test --workspace`",
        bin.display()
    );
    static FRESH: std::sync::OnceLock<()> = std::sync::OnceLock::new();
    FRESH.get_or_init(|| assert_fresh(&bin));
    bin
}

/// Panics if a source file of the workspace's crates is newer than the binary: the tests
/// would check an old `covib`. (`cargo test -p covib-tests` alone does not rebuild it; a
/// test run that names `covib-cli` too, or the whole workspace, does.)
fn assert_fresh(bin: &std::path::Path) {
    fn newest(dir: &std::path::Path, best: &mut Option<(std::time::SystemTime, PathBuf)>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for e in entries.flatten() {
            let path = e.path();
            if path.is_dir() {
                newest(&path, best);
            } else if let Ok(t) = e.metadata().and_then(|m| m.modified())
                && best.as_ref().is_none_or(|(b, _)| t > *b)
            {
                *best = Some((t, path));
            }
        }
    }
    let Ok(built) = std::fs::metadata(bin).and_then(|m| m.modified()) else {
        return;
    };
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ is inside the workspace");
    let mut best = None;
    if let Ok(crates) = std::fs::read_dir(root.join("crates")) {
        for c in crates.flatten() {
            newest(&c.path().join("src"), &mut best);
            newest_file(&c.path().join("Cargo.toml"), &mut best);
        }
    }
    fn newest_file(p: &std::path::Path, best: &mut Option<(std::time::SystemTime, PathBuf)>) {
        if let Ok(t) = std::fs::metadata(p).and_then(|m| m.modified())
            && best.as_ref().is_none_or(|(b, _)| t > *b)
        {
            *best = Some((t, p.to_path_buf()));
        }
    }
    if let Some((t, path)) = best {
        assert!(
            t <= built,
            "{} was built before {} changed: run `cargo test -p covib-cli -p covib-tests` (no --test \
             filter) or `cargo test --workspace`, which rebuild it",
            bin.display(),
            path.display()
        );
    }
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

/// Asserts the error contract: exit code 2, nothing on stdout, the message lines (every
/// line up to the first blank one) start with `error:`, anything after them is one of clap's
/// hints (`tip:`, the usage line, the pointer to `--help`) and carries no `error:`, no panic
/// message; returns stderr.
pub fn assert_error(o: &Output) -> String {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "exit code; stderr: {err}");
    assert!(o.stdout.is_empty(), "stdout must be empty: {}", stdout(o));
    assert!(!err.is_empty(), "stderr must say what was wrong");
    let mut in_message = true;
    for line in err.lines() {
        if line.is_empty() {
            in_message = false;
        } else if in_message {
            assert!(line.starts_with("error:"), "line without `error:`: {line}");
        } else {
            assert!(
                !line.starts_with("error:"),
                "a hint line with `error:`: {line}"
            );
            let hint = line.trim_start();
            assert!(
                hint.starts_with("tip:")
                    || hint.starts_with("Usage:")
                    || hint.starts_with("For more information")
                    || line.starts_with(' '),
                "unexpected line after the error message: {line}"
            );
        }
    }
    assert!(
        err.starts_with("error:"),
        "the first line is the error: {err}"
    );
    assert!(!err.contains("panicked"), "panic: {err}");
    err
}

/// What a run with stderr on a terminal left: its exit status, its stdout (a pipe) and what
/// it drew on the terminal.
pub struct TerminalRun {
    /// Exit status.
    pub status: std::process::ExitStatus,
    /// Stdout (a pipe).
    pub stdout: String,
    /// Everything written to the terminal that stderr was.
    pub terminal: String,
}

/// Runs `covib` with stderr on a fresh pseudo-terminal (stdout stays a pipe).
///
/// # Panics
/// If the pseudo-terminal cannot be opened.
pub fn run_on_terminal(args: &[&str]) -> TerminalRun {
    use rustix::pty::{OpenptFlags, grantpt, openpt, ptsname, unlockpt};
    use std::io::Read;
    let master = openpt(OpenptFlags::RDWR | OpenptFlags::NOCTTY).expect("openpt");
    grantpt(&master).expect("grantpt");
    unlockpt(&master).expect("unlockpt");
    let name = ptsname(&master, Vec::new()).expect("ptsname");
    let slave = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .open(name.to_str().expect("pts path"))
        .expect("open the terminal");
    let mut master = std::fs::File::from(master);
    let reader = std::thread::spawn(move || {
        let mut seen = Vec::new();
        let mut buf = [0u8; 4096];
        // Linux answers EIO once every writer has closed the terminal.
        while let Ok(n) = master.read(&mut buf) {
            if n == 0 {
                break;
            }
            seen.extend_from_slice(&buf[..n]);
        }
        seen
    });
    let out = Command::new(covib())
        .args(args)
        .stderr(slave)
        .output()
        .expect("covib runs");
    let seen = reader.join().expect("reader thread");
    TerminalRun {
        status: out.status,
        stdout: String::from_utf8(out.stdout).expect("stdout is UTF-8"),
        terminal: String::from_utf8_lossy(&seen).into_owned(),
    }
}

/// Writes `text` to a fresh temporary file and returns it (kept alive by the caller).
pub fn temp_file(text: &str) -> tempfile::NamedTempFile {
    use std::io::Write;
    let mut f = tempfile::NamedTempFile::new().expect("temp file");
    f.write_all(text.as_bytes()).expect("write temp file");
    f
}

/// The rows of an energy grid (`covib analyze`'s table): the lines that start with a mode
/// number.
pub fn mode_rows(grid: &str) -> Vec<&str> {
    grid.lines()
        .filter(|l| {
            l.split_whitespace()
                .next()
                .is_some_and(|w| w.parse::<usize>().is_ok())
        })
        .collect()
}

/// Runs `covib SUBCOMMAND ARGS --out DIR` with `RAYON_NUM_THREADS = threads`: the commands
/// that write a folder, for the byte-identity tests across thread counts.
pub fn run_into(subcommand: &str, dir: &std::path::Path, args: &[&str], threads: &str) -> Output {
    Command::new(covib())
        .arg(subcommand)
        .args(args)
        .arg("--out")
        .arg(dir)
        .env("RAYON_NUM_THREADS", threads)
        .output()
        .unwrap()
}

/// The stdout of a successful run that was not on a terminal, so said nothing on stderr.
pub fn silent_ok(o: &Output) -> String {
    assert!(o.status.success(), "{}", stderr(o));
    assert!(o.stderr.is_empty(), "not a terminal: silent stderr");
    stdout(o)
}

/// The path of a shipped example system, `examples/systems/NAME`.
pub fn example_system(name: &str) -> String {
    format!("{}/../examples/systems/{name}", env!("CARGO_MANIFEST_DIR"))
}
