//! End-to-end tests of `covib study` (docs/CLI.md): files, byte-for-byte reproducibility for any
//! thread count, and its errors.

use std::process::Command;

use covib_tests::{assert_error, covib, run};

fn study(
    dir: &std::path::Path,
    samples: &str,
    extra: &[&str],
    threads: &str,
) -> std::process::Output {
    Command::new(covib())
        .args(["study", "--samples", samples, "--seed", "5", "--out"])
        .arg(dir)
        .args(extra)
        .env("RAYON_NUM_THREADS", threads)
        .output()
        .unwrap()
}

#[test]
fn skip_fit_writes_samples_identically_for_any_thread_count() {
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let oa = study(a.path(), "300", &["--skip-fit"], "1");
    let ob = study(b.path(), "300", &["--skip-fit"], "2");
    assert!(
        oa.status.success() && ob.status.success(),
        "{}",
        String::from_utf8_lossy(&oa.stderr)
    );
    // Not a terminal: no progress on stderr; the summary on stdout.
    assert!(oa.stderr.is_empty());
    assert!(String::from_utf8_lossy(&oa.stdout).contains("300 Latin hypercube samples"));
    let sa = std::fs::read(a.path().join("samples.csv")).unwrap();
    assert_eq!(sa, std::fs::read(b.path().join("samples.csv")).unwrap());
    let text = String::from_utf8(sa).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 301);
    assert_eq!(lines[0].split(',').count(), 55 + 4);
    assert!(lines[0].ends_with("gamma_cab,gamma_car,lambda_cab,lambda_car"));
    assert!(!a.path().join("contributions.csv").exists());
}

#[test]
fn full_study_writes_every_file_identically_for_any_thread_count() {
    // 2000 samples: the smallest round number whose 80 % fit part covers the 1596 terms.
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let oa = study(a.path(), "2000", &[], "1");
    let ob = study(b.path(), "2000", &[], "2");
    assert!(
        oa.status.success(),
        "{}",
        String::from_utf8_lossy(&oa.stderr)
    );
    assert!(
        ob.status.success(),
        "{}",
        String::from_utf8_lossy(&ob.stderr)
    );
    for f in [
        "samples.csv",
        "contributions.csv",
        "contributions.json",
        "bpnn.json",
    ] {
        let x = std::fs::read(a.path().join(f)).unwrap();
        // Compared as a bool: a failure names the file instead of dumping megabytes.
        let same = x == std::fs::read(b.path().join(f)).unwrap();
        assert!(same, "{f} differs between 1 and 2 threads");
    }
    let csv = std::fs::read_to_string(a.path().join("contributions.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 55);
    let total: f64 = rows.iter().map(|r| r[1].parse::<f64>().unwrap()).sum();
    assert!(
        (total - 100.0).abs() < 1e-9,
        "contributions sum to 100 %: {total}"
    );
    let bpnn: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(a.path().join("bpnn.json")).unwrap())
            .unwrap();
    for k in ["lambda_cab", "lambda_car"] {
        let mse = bpnn["test_mse"][k].as_f64().unwrap();
        assert!(mse.is_finite() && mse >= 0.0);
    }
    assert!(bpnn["network"]["net"]["weights"].as_array().unwrap().len() == 52);
    // The summary: the top five of each output as contributions.csv ranks them, and the
    // network's test MSE as bpnn.json holds it.
    let summary = String::from_utf8(oa.stdout).unwrap();
    let top: Vec<Vec<&str>> = summary
        .lines()
        .skip_while(|l| !l.starts_with("top five contributions"))
        .skip(3)
        .take(5)
        .map(|l| l.split_whitespace().collect())
        .collect();
    assert_eq!(top.len(), 5, "{summary}");
    for (i, t) in top.iter().enumerate() {
        let rank = (i + 1).to_string();
        assert_eq!(t[0], rank);
        for (col, name, pct) in [(3, t[1], t[2]), (4, t[3], t[4])] {
            let row = rows.iter().find(|r| r[col] == rank).unwrap();
            assert_eq!(row[0], name, "rank {rank}: {summary}");
            let p: f64 = row[col - 2].parse().unwrap();
            assert_eq!(format!("{p:.2}"), pct);
        }
    }
    // "test MSE <cab> (lambda_cab), <car> (lambda_car) on ...", each to 4 significant digits.
    let line = summary.lines().find(|l| l.contains("test MSE")).unwrap();
    let rest = line.split("test MSE ").nth(1).unwrap();
    let cab: f64 = rest
        .split(" (lambda_cab), ")
        .next()
        .unwrap()
        .parse()
        .unwrap();
    let car: f64 = rest
        .split(" (lambda_cab), ")
        .nth(1)
        .and_then(|r| r.split(" (lambda_car)").next())
        .unwrap()
        .parse()
        .unwrap();
    for (k, shown) in [("lambda_cab", cab), ("lambda_car", car)] {
        let mse = bpnn["test_mse"][k].as_f64().unwrap();
        assert!((shown / mse - 1.0).abs() < 5e-4, "{k} {mse}: {line}");
    }
    study_files_agree_with_their_samples(a.path());
    // The user's case: a smaller --skip-fit run over the full one with --force leaves no
    // file of the full run behind.
    let oc = study(a.path(), "500", &["--skip-fit", "--force"], "2");
    assert!(
        oc.status.success(),
        "{}",
        String::from_utf8_lossy(&oc.stderr)
    );
    let mut left: Vec<String> = std::fs::read_dir(a.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left, ["run.json", "samples.csv"]);
    let csv = std::fs::read_to_string(a.path().join("samples.csv")).unwrap();
    assert_eq!(csv.lines().count(), 501);
}

/// The files of a full study read back: `bpnn.json` loads as a network whose test error,
/// recomputed from `samples.csv` and the net's own split, is the one it states;
/// `contributions.json` carries the held-out R² the summary prints and ranks the paper's
/// Table 2 leaders near the top.
fn study_files_agree_with_their_samples(dir: &std::path::Path) {
    let read = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap();
    let bpnn: serde_json::Value = serde_json::from_str(&read("bpnn.json")).unwrap();
    let net = covib_doe::TrainedNet::from_json(&bpnn["network"].to_string()).unwrap();
    let csv = read("samples.csv");
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 2000);
    let (inputs, outputs) = (["gamma_cab", "gamma_car"], ["lambda_cab", "lambda_car"]);
    let test = net.split().indices(rows.len()).test;
    assert_eq!(test.len(), 200);
    let lo = &bpnn["network"]["output_map"]["min"];
    let hi = &bpnn["network"]["output_map"]["max"];
    let mut se = [0.0; 2];
    for &i in &test {
        let x: Vec<f64> = inputs.iter().map(|n| rows[i][col(n)]).collect();
        let y = net.predict(&x).unwrap();
        for (k, n) in outputs.iter().enumerate() {
            let span = hi[k].as_f64().unwrap() - lo[k].as_f64().unwrap();
            se[k] += ((y[k] - rows[i][col(n)]) / span).powi(2);
        }
    }
    for (k, n) in outputs.iter().enumerate() {
        let mse = se[k] / test.len() as f64;
        let stated = bpnn["test_mse"][n].as_f64().unwrap();
        assert!((mse / stated - 1.0).abs() < 1e-9, "{n}: {mse} vs {stated}");
    }
    // The held-out fit: 80 % fitted, 20 % judged, R² well above what a quadratic fit of
    // noise would give, and the summary's figure.
    let c: serde_json::Value = serde_json::from_str(&read("contributions.json")).unwrap();
    for g in ["gamma_cab", "gamma_car"] {
        let h = &c["fit"][g]["held_out"];
        assert_eq!(h["fitted_samples"], 1600);
        assert_eq!(h["samples"], 400);
        let r2 = h["r_squared"].as_f64().unwrap();
        assert!(r2 > 0.9 && r2 < 1.0, "{g} held-out R² {r2}");
    }
    // The paper's Table 2 leaders (single variables): for γ_cab l11 (rank 1), iy_cab (3)
    // and iy_car (4); for γ_car l4 (1), l24 (2), ix_cha (3) and iy_car (4). Each must be in
    // our top six of 55.
    let rank = |v: &str, g: &str| {
        c["variables"]
            .as_array()
            .unwrap()
            .iter()
            .find(|e| e["variable"] == v)
            .unwrap_or_else(|| panic!("{v} in contributions.json"))[format!("rank_{g}")]
        .as_u64()
        .unwrap()
    };
    for v in ["l11", "iy_cab", "iy_car"] {
        assert!(rank(v, "cab") <= 6, "{v}: rank {}", rank(v, "cab"));
    }
    for v in ["l4", "l24", "ix_cha", "iy_car"] {
        assert!(rank(v, "car") <= 6, "{v}: rank {}", rank(v, "car"));
    }
}

#[test]
fn bad_study_requests_are_errors() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().to_str().unwrap();
    let err = assert_error(&run(&["study", "--samples", "0", "--out", out]));
    assert!(err.contains("--samples"), "{err}");
    let err = assert_error(&run(&["study", "--samples", "100", "--out", out]));
    assert!(
        err.contains("too few") && err.contains("--skip-fit"),
        "{err}"
    );
    assert_error(&run(&["study", "--samples", "ten", "--out", out]));
    assert_error(&run(&["study", "--samples", "10"]));
    // An output path that is a file, not a folder.
    let f = covib_tests::temp_file("x");
    let err = assert_error(&run(&[
        "study",
        "--samples",
        "10",
        "--skip-fit",
        "--out",
        f.path().to_str().unwrap(),
    ]));
    assert!(err.contains("output folder"), "{err}");
}

/// A study whose bounds reach a design the system rejects (a machine mass that can be
/// negative) fails at the first such sample, whatever the thread count: exit 2, the sample,
/// its row and the broken rule named once, and no output folder. The Sobol design of the
/// same space fails the same way.
#[test]
fn a_study_that_reaches_a_broken_design_names_the_first_one_and_writes_nothing() {
    let text = std::fs::read_to_string(covib_tests::example_system("two_stage.toml")).unwrap();
    let bad = text.replace(
        "m_mach = { value = 400.0, bounds = [360.0, 440.0]",
        "m_mach = { value = 400.0, bounds = [-40.0, 440.0]",
    );
    assert_ne!(bad, text, "the example's machine mass line");
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("bad_stage.toml");
    std::fs::write(&path, bad).unwrap();
    let system = path.to_str().unwrap();
    // a failed run: the error contract, where it failed, the broken rule once, no folder
    let failed = |subcommand: &str, args: &[&str], threads: &str, place: &str| -> String {
        let d = tmp.path().join(format!("{subcommand}{threads}"));
        let mut all = vec!["--system", system];
        all.extend(args);
        let err = assert_error(&covib_tests::run_into(subcommand, &d, &all, threads));
        assert!(
            err.contains(place) && err.contains("`mass` must be > 0"),
            "{err}"
        );
        assert_eq!(
            err.matches("must be > 0").count(),
            1,
            "the cause once: {err}"
        );
        assert!(!d.exists(), "no folder after a failed {subcommand}");
        err
    };
    let study = ["--samples", "300", "--skip-fit"];
    let one = failed("study", &study, "1", "of the study (row ");
    let two = failed("study", &study, "2", "of the study (row ");
    assert_eq!(
        one, two,
        "the same first failing sample for 1 and 2 threads"
    );
    failed(
        "sensitivity",
        &["--samples", "64"],
        "2",
        "of the Saltelli design",
    );
}
