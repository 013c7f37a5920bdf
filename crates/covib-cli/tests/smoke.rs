//! Smoke test of the `covib` binary. Its presence also makes `cargo test` build the binary,
//! which the workspace-level end-to-end tests in `tests/` run.

use std::process::Command;

#[test]
fn help_and_version_exit_zero() {
    let bin = env!("CARGO_BIN_EXE_covib");
    let help = Command::new(bin).arg("--help").output().unwrap();
    assert!(help.status.success());
    let text = String::from_utf8(help.stdout).unwrap();
    for sub in ["params", "analyze", "sweep"] {
        assert!(text.contains(sub), "--help lists `{sub}`");
    }
    let version = Command::new(bin).arg("--version").output().unwrap();
    assert!(version.status.success());
}

#[test]
fn no_subcommand_is_an_error() {
    let o = Command::new(env!("CARGO_BIN_EXE_covib")).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(o.stdout.is_empty());
    assert!(String::from_utf8(o.stderr).unwrap().starts_with("error:"));
}
