//! Studies in shards (CLI.md, docs/SCALING.md): `--shard K/N` on `study` and
//! `sensitivity`, each shard a separate process, and `covib merge` writing the single
//! run's files byte for byte; every mismatch of shards is an error naming the folder.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use covib_tests::{assert_error, covib, stderr, stdout};

fn covib_in(args: &[&str], out: &Path) -> Output {
    Command::new(covib())
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

fn ok(o: Output) -> String {
    assert!(o.status.success(), "{}", stderr(&o));
    stdout(&o)
}

fn powertrain() -> String {
    format!(
        "{}/../examples/systems/powertrain.toml",
        env!("CARGO_MANIFEST_DIR")
    )
}

/// The files of a folder but `run.json`, with their bytes.
fn outputs(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap())
        .map(|e| {
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .filter(|(n, _)| n != "run.json")
        .collect();
    v.sort();
    v
}

fn assert_same_files(single: &Path, merged: &Path, expect: &[&str]) {
    let (a, b) = (outputs(single), outputs(merged));
    let names: Vec<&str> = a.iter().map(|f| f.0.as_str()).collect();
    assert_eq!(names, expect);
    assert_eq!(
        b.iter().map(|f| f.0.as_str()).collect::<Vec<_>>(),
        names,
        "the merge writes the single run's files"
    );
    for (x, y) in a.iter().zip(&b) {
        assert!(
            x.1 == y.1,
            "{} differs between the single run and the merge",
            x.0
        );
    }
}

/// Runs shards `1..=n` of `args` as separate processes, three at a time, into
/// `root/shard{K}`.
fn shards(args: &[&str], n: usize, root: &Path) -> Vec<PathBuf> {
    let dirs: Vec<PathBuf> = (1..=n).map(|k| root.join(format!("shard{k}"))).collect();
    let children: Vec<_> = dirs
        .iter()
        .enumerate()
        .map(|(i, d)| {
            Command::new(covib())
                .args(args)
                .args(["--shard", &format!("{}/{n}", i + 1), "--out"])
                .arg(d)
                .stdout(std::process::Stdio::piped())
                .stderr(std::process::Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    for c in children {
        let o = c.wait_with_output().unwrap();
        assert!(o.status.success(), "{}", stderr(&o));
    }
    dirs
}

fn merge(out: &Path, dirs: &[PathBuf]) -> Output {
    Command::new(covib())
        .arg("merge")
        .arg("--out")
        .arg(out)
        .args(dirs)
        .output()
        .unwrap()
}

#[test]
fn three_study_shards_merge_into_the_single_run() {
    let tmp = tempfile::tempdir().unwrap();
    let args = ["study", "--samples", "300", "--seed", "8", "--skip-fit"];
    ok(covib_in(&args, &tmp.path().join("single")));
    let dirs = shards(&args, 3, tmp.path());
    // What a shard holds: its rows, the system it ran on, and which shard it is.
    let names: Vec<String> = outputs(&dirs[1]).into_iter().map(|f| f.0).collect();
    assert_eq!(names, ["rows.csv", "system.toml"]);
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dirs[1].join("run.json")).unwrap()).unwrap();
    assert_eq!(run["shard"]["index"].as_u64(), Some(2));
    assert_eq!(run["shard"]["count"].as_u64(), Some(3));
    assert_eq!(run["shard"]["rows"], serde_json::json!([100, 200]));
    assert_eq!(run["shard"]["design_rows"].as_u64(), Some(300));
    let rows = std::fs::read_to_string(dirs[1].join("rows.csv")).unwrap();
    assert_eq!(rows.lines().count(), 101);
    assert!(rows.lines().nth(1).unwrap().starts_with("100,"));
    // Merged in any order.
    let merged = tmp.path().join("merged");
    let reversed: Vec<PathBuf> = dirs.iter().rev().cloned().collect();
    let s = ok(merge(&merged, &reversed));
    assert!(s.contains("300 Latin hypercube samples"), "{s}");
    assert_same_files(&tmp.path().join("single"), &merged, &["samples.csv"]);
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(merged.join("run.json")).unwrap()).unwrap();
    assert_eq!(m["command"], "merge");
    assert_eq!(m["merged"]["command"], "study");
    assert_eq!(m["merged"]["shards"].as_array().unwrap().len(), 3);
}

#[test]
fn a_fitted_study_of_the_powertrain_merges_into_the_single_run() {
    // 16 study variables: 153 quadratic terms, 200 samples leave 160 to fit.
    let tmp = tempfile::tempdir().unwrap();
    let sys = powertrain();
    let args = ["study", "--system", &sys, "--samples", "200", "--seed", "2"];
    ok(covib_in(&args, &tmp.path().join("single")));
    let dirs = shards(&args, 3, tmp.path());
    ok(merge(&tmp.path().join("merged"), &dirs));
    assert_same_files(
        &tmp.path().join("single"),
        &tmp.path().join("merged"),
        &[
            "bpnn.json",
            "contributions.csv",
            "contributions.json",
            "samples.csv",
        ],
    );
}

#[test]
fn three_sensitivity_shards_merge_into_the_single_run() {
    let tmp = tempfile::tempdir().unwrap();
    let args = ["sensitivity", "--samples", "8", "--seed", "6"];
    ok(covib_in(&args, &tmp.path().join("single")));
    let dirs = shards(&args, 3, tmp.path());
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dirs[2].join("run.json")).unwrap()).unwrap();
    // 8 × 57 = 456 rows: shard 3 holds rows 304..456.
    assert_eq!(run["shard"]["rows"], serde_json::json!([304, 456]));
    assert_eq!(run["shard"]["design"], "saltelli");
    ok(merge(&tmp.path().join("merged"), &dirs));
    assert_same_files(
        &tmp.path().join("single"),
        &tmp.path().join("merged"),
        &[
            "indices.csv",
            "indices.json",
            "indices_gamma_cab.svg",
            "indices_gamma_car.svg",
            "indices_lambda_cab.svg",
            "indices_lambda_car.svg",
        ],
    );
}

#[test]
fn shards_of_different_designs_are_refused_naming_the_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let args = ["study", "--samples", "60", "--seed", "1", "--skip-fit"];
    let dirs = shards(&args, 3, t);
    let out = t.join("merged");
    let name = |p: &Path| p.display().to_string();
    let refused = |list: &[PathBuf]| {
        let err = assert_error(&merge(&out, list));
        assert!(!out.exists(), "a refused merge writes nothing");
        err
    };
    // A missing shard; a shard given twice.
    let err = refused(&dirs[..2]);
    assert!(err.contains("shard 3/3 is missing"), "{err}");
    let err = refused(&[dirs[0].clone(), dirs[1].clone(), dirs[1].clone()]);
    assert!(
        err.contains("are both shard 2/3") && err.contains(&name(&dirs[1])),
        "{err}"
    );
    // Another seed, another N, another split, another system, another command.
    let other = |extra: &[&str], k: &str, dir: &str| {
        let d = t.join(dir);
        let mut a: Vec<&str> = extra.to_vec();
        a.extend(["--shard", k]);
        ok(covib_in(&a, &d));
        d
    };
    let seed = other(
        &["study", "--samples", "60", "--seed", "2", "--skip-fit"],
        "3/3",
        "seed",
    );
    let err = refused(&[dirs[0].clone(), dirs[1].clone(), seed.clone()]);
    assert!(
        err.contains(&format!("shard folder {} does not match", name(&seed)))
            && err.contains("seed"),
        "{err}"
    );
    let n = other(
        &["study", "--samples", "61", "--seed", "1", "--skip-fit"],
        "3/3",
        "n",
    );
    let err = refused(&[dirs[0].clone(), dirs[1].clone(), n.clone()]);
    assert!(err.contains(&name(&n)) && err.contains("settings"), "{err}");
    let split = other(
        &["study", "--samples", "60", "--seed", "1", "--skip-fit"],
        "2/2",
        "split",
    );
    let err = refused(&[dirs[0].clone(), dirs[1].clone(), split.clone()]);
    assert!(
        err.contains(&name(&split)) && err.contains("shard.count"),
        "{err}"
    );
    let sys = powertrain();
    let system = other(
        &[
            "study",
            "--system",
            &sys,
            "--samples",
            "60",
            "--seed",
            "1",
            "--skip-fit",
        ],
        "3/3",
        "system",
    );
    let err = refused(&[dirs[0].clone(), dirs[1].clone(), system.clone()]);
    assert!(
        err.contains(&name(&system)) && err.contains("system file"),
        "{err}"
    );
    let sens = other(
        &["sensitivity", "--samples", "2", "--seed", "1"],
        "3/3",
        "sens",
    );
    let err = refused(&[dirs[0].clone(), dirs[1].clone(), sens.clone()]);
    assert!(
        err.contains(&name(&sens)) && err.contains("command"),
        "{err}"
    );
    // A whole run, not a shard; a folder that holds no run.
    let whole = t.join("whole");
    ok(covib_in(&args, &whole));
    let err = refused(&[dirs[0].clone(), dirs[1].clone(), whole.clone()]);
    assert!(
        err.contains(&name(&whole)) && err.contains("not a shard"),
        "{err}"
    );
    let empty = t.join("empty");
    std::fs::create_dir(&empty).unwrap();
    let err = refused(&[dirs[0].clone(), dirs[1].clone(), empty.clone()]);
    assert!(
        err.contains(&name(&empty)) && err.contains("run.json"),
        "{err}"
    );
    // A shard whose rows were changed after its run.
    let rows = dirs[2].join("rows.csv");
    let text = std::fs::read_to_string(&rows).unwrap();
    std::fs::write(&rows, text.replacen("40,", "41,", 1)).unwrap();
    let err = refused(&dirs);
    assert!(
        err.contains(&name(&dirs[2])) && err.contains("rows.csv"),
        "{err}"
    );
    // The good three still merge.
    std::fs::write(&rows, text).unwrap();
    ok(merge(&out, &dirs));
}
