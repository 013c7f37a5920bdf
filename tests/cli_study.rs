//! End-to-end tests of `covib study` (CLI.md): files, byte-for-byte reproducibility for any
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
