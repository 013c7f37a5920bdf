//! The exit status of `cargo xtask reproduce --check`, through the binary: 0 when the
//! docs are what a fresh run writes, 1 with every stale file named when they are not.
//! A quick run against a tree a quick run wrote (`--root`), so that it takes seconds.

use std::path::Path;
use std::process::{Command, Output};

fn check(root: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(["reproduce", "--check", "--quick", "--root"])
        .arg(root)
        .output()
        .unwrap()
}

#[test]
fn check_exits_1_on_a_stale_file_and_0_on_fresh_ones() {
    let out = tempfile::tempdir().unwrap();
    let root = tempfile::tempdir().unwrap();
    let report = xtask::reproduce(&xtask::Options {
        out: out.path().to_path_buf(),
        quick: true,
    })
    .unwrap();
    std::fs::create_dir_all(root.path().join("docs/figures")).unwrap();
    for f in &report.files {
        std::fs::copy(out.path().join(f), xtask::committed_path(root.path(), f)).unwrap();
    }
    let fresh = check(root.path());
    let err = String::from_utf8_lossy(&fresh.stderr);
    assert_eq!(fresh.status.code(), Some(0), "{err}");
    assert!(err.contains("up to date"), "{err}");

    // One digit of one figure's data changed: the check must see it.
    let f = root.path().join("docs/figures/fig05.csv");
    let text = std::fs::read_to_string(&f).unwrap();
    let i = text.find(|c: char| c.is_ascii_digit()).unwrap();
    let mut edited = text.clone().into_bytes();
    edited[i] = if edited[i] == b'9' {
        b'8'
    } else {
        edited[i] + 1
    };
    std::fs::write(&f, edited).unwrap();
    let stale = check(root.path());
    let err = String::from_utf8_lossy(&stale.stderr);
    assert_eq!(stale.status.code(), Some(1), "{err}");
    assert!(
        err.contains("stale generated files")
            && err.contains("docs/figures/fig05.csv (differs from a fresh run)"),
        "{err}"
    );
    assert!(stale.stdout.is_empty());
}

#[test]
fn usage_errors_exit_2() {
    let o = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(["reproduce", "--check", "--quick"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--root DIR"));
}
