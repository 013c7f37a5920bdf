//! End-to-end tests of the output-folder rule of `covib study` (`--out`, `--force`,
//! `run.json`) and of its summary and progress.

use std::path::Path;
use std::process::{Command, Output};

use covib_tests::{assert_error, covib, run_on_terminal, stderr, stdout};

fn study(dir: &Path, args: &[&str]) -> Output {
    Command::new(covib())
        .arg("study")
        .args(args)
        .arg("--out")
        .arg(dir)
        .output()
        .unwrap()
}

fn ok(o: Output) -> String {
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(o.stderr.is_empty(), "not a terminal: silent stderr");
    stdout(&o)
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn manifest(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).unwrap()).unwrap()
}

/// SHA-256 by coreutils' `sha256sum`, an implementation independent of the binary's.
fn sha256sum(path: &Path) -> String {
    let o = Command::new("sha256sum").arg(path).output().unwrap();
    assert!(o.status.success());
    stdout(&o).split_whitespace().next().unwrap().to_string()
}

const SMALL: &[&str] = &["--samples", "200", "--seed", "5", "--skip-fit"];

#[test]
fn run_json_records_the_command_the_parameters_and_every_file() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path().join("new/nested");
    ok(study(&d, SMALL));
    assert_eq!(names(&d), ["run.json", "samples.csv"]);
    let m = manifest(&d);
    assert_eq!(m["command"], "study");
    assert_eq!(m["complete"], true);
    assert_eq!(m["covib_version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(m["seed"].as_u64(), Some(5));
    assert_eq!(m["settings"]["samples"].as_u64(), Some(200));
    assert_eq!(m["settings"]["skip_fit"], true);
    let line: Vec<&str> = m["command_line"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(&line[1..6], ["study", "--samples", "200", "--seed", "5"]);
    assert_eq!(line.last().copied(), d.to_str());
    // The parameters in effect: those `covib analyze` reports for the baseline.
    let a = covib_tests::run(&["analyze", "--format", "json"]);
    let a: serde_json::Value = serde_json::from_str(&stdout(&a)).unwrap();
    assert_eq!(m["parameters"], a["parameters"]);
    let files = m["files"].as_array().unwrap();
    assert_eq!(files.len(), 1);
    assert_eq!(files[0]["name"], "samples.csv");
    let p = d.join("samples.csv");
    assert_eq!(
        files[0]["bytes"].as_u64(),
        Some(std::fs::metadata(&p).unwrap().len())
    );
    assert_eq!(files[0]["sha256"].as_str().unwrap(), sha256sum(&p));
}

#[test]
fn a_folder_with_an_earlier_run_is_protected_and_force_replaces_it_whole() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    ok(study(d, SMALL));
    let before = std::fs::read(d.join("samples.csv")).unwrap();
    // Without --force: an error naming the folder, the run and --force; nothing changes.
    let err = assert_error(&study(d, &["--samples", "100", "--skip-fit"]));
    assert!(err.contains(d.to_str().unwrap()), "{err}");
    assert!(
        err.contains("earlier run") && err.contains("--force"),
        "{err}"
    );
    assert!(
        err.contains("samples.csv") && err.contains("run.json"),
        "{err}"
    );
    assert!(
        err.contains("--samples 200"),
        "names the earlier command: {err}"
    );
    assert_eq!(std::fs::read(d.join("samples.csv")).unwrap(), before);
    // The user's own file beside the run, and an earlier run's file the new run does not
    // write (as a full study leaves): --force removes the second, keeps the first.
    std::fs::write(d.join("notes.txt"), "mine").unwrap();
    let mut m = manifest(d);
    m["files"]
        .as_array_mut()
        .unwrap()
        .push(serde_json::json!({"name": "contributions.json", "bytes": 2, "sha256": ""}));
    std::fs::write(d.join("run.json"), m.to_string()).unwrap();
    std::fs::write(d.join("contributions.json"), "{}").unwrap();
    let err = assert_error(&study(d, &["--samples", "100", "--skip-fit"]));
    assert!(
        err.contains("1 entry covib did not write: notes.txt"),
        "{err}"
    );
    let summary = ok(study(
        d,
        &["--samples", "100", "--seed", "7", "--skip-fit", "--force"],
    ));
    assert_eq!(names(d), ["notes.txt", "run.json", "samples.csv"]);
    assert_eq!(
        std::fs::read_to_string(d.join("notes.txt")).unwrap(),
        "mine"
    );
    let csv = std::fs::read_to_string(d.join("samples.csv")).unwrap();
    assert_eq!(csv.lines().count(), 101);
    assert_eq!(manifest(d)["seed"].as_u64(), Some(7));
    assert!(
        summary.contains("kept 1 entry covib did not write: notes.txt"),
        "{summary}"
    );
    assert!(summary.contains("replaced the earlier run's"), "{summary}");
}

#[test]
fn files_of_an_older_covib_without_run_json_count_as_an_earlier_run() {
    // What covib wrote before run.json existed: the outputs, no manifest.
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    for f in [
        "samples.csv",
        "contributions.csv",
        "contributions.json",
        "bpnn.json",
    ] {
        std::fs::write(d.join(f), "old").unwrap();
    }
    let err = assert_error(&study(d, SMALL));
    assert!(err.contains("files of an earlier covib run"), "{err}");
    ok(study(d, &[SMALL, &["--force"]].concat()));
    assert_eq!(names(d), ["run.json", "samples.csv"]);
}

#[test]
fn an_interrupted_run_is_named_and_force_removes_all_of_it() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    // A run killed while moving its files in: the journal lists what it was replacing, and
    // its scratch folder is still there.
    std::fs::write(
        d.join("run.json"),
        r#"{"command": "study", "complete": false, "files": [{"name": "samples.csv"}],
            "replacing": ["samples.csv", "bpnn.json"]}"#,
    )
    .unwrap();
    std::fs::write(d.join("bpnn.json"), "half").unwrap();
    std::fs::create_dir(d.join(".covib-partial-x1")).unwrap();
    std::fs::write(d.join(".covib-partial-x1/samples.csv"), "half").unwrap();
    let err = assert_error(&study(d, SMALL));
    assert!(err.contains("an interrupted covib run"), "{err}");
    ok(study(d, &[SMALL, &["--force"]].concat()));
    assert_eq!(names(d), ["run.json", "samples.csv"]);
    assert_eq!(manifest(d)["complete"], true);
}

#[test]
fn a_folder_in_use_by_another_run_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let lock = std::fs::File::create(tmp.path().join(".covib-lock")).unwrap();
    lock.try_lock().unwrap();
    let err = assert_error(&study(tmp.path(), SMALL));
    assert!(err.contains("another covib run"), "{err}");
    drop(lock);
    ok(study(tmp.path(), SMALL));
}

#[test]
fn a_failed_run_leaves_no_folder_behind() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path().join("never");
    // Too few samples for the fit: refused before anything is written.
    assert_error(&study(&d, &["--samples", "100"]));
    assert!(!d.exists());
}

#[test]
fn skip_fit_summary_gives_the_ranges_and_the_files() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let s = ok(study(d, SMALL));
    assert!(s.contains("200 Latin hypercube samples of the 55 study variables, seed 5"));
    assert!(s.contains(&format!("files in {}:", d.display())), "{s}");
    assert!(s.contains("samples.csv") && s.contains("run.json"));
    // The ranges, recomputed from samples.csv (printed to 6 significant digits).
    let csv = std::fs::read_to_string(d.join("samples.csv")).unwrap();
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    for (k, name) in ["gamma_cab", "gamma_car", "lambda_cab", "lambda_car"]
        .iter()
        .enumerate()
    {
        let col: Vec<f64> = rows.iter().map(|r| r[55 + k]).collect();
        let lo = col.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = col.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let line = s
            .lines()
            .find(|l| l.starts_with(name))
            .unwrap_or_else(|| panic!("{name} row in {s}"));
        let cells: Vec<f64> = line
            .split_whitespace()
            .skip(1)
            .map(|c| c.parse().unwrap())
            .collect();
        assert!((cells[0] / lo - 1.0).abs() < 1e-5, "{name} min {line}");
        assert!((cells[1] / hi - 1.0).abs() < 1e-5, "{name} max {line}");
    }
}

#[test]
fn progress_is_drawn_on_a_terminal_and_the_summary_still_goes_to_stdout() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().to_str().unwrap();
    let r = run_on_terminal(&["study", "--samples", "1000", "--skip-fit", "--out", out]);
    assert!(r.status.success(), "{}", r.terminal);
    assert!(r.terminal.contains("samples"), "{}", r.terminal);
    assert!(
        r.terminal.contains("γ and λ of every sample: done in"),
        "{}",
        r.terminal
    );
    assert!(r.stdout.contains("1000 Latin hypercube samples"));
    assert!(!r.stdout.contains("done in"), "progress stays off stdout");
}
