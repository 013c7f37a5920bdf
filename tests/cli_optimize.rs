//! End-to-end tests of `covib optimize` (CLI.md): the front's files, the same bytes for any
//! thread count, its designs re-analysed by `covib analyze`, and every bad input.

use std::path::Path;
use std::process::Output;

use covib_tests::{assert_error, run, stdout, temp_file};

fn optimize(dir: &Path, args: &[&str], threads: &str) -> Output {
    covib_tests::run_into("optimize", dir, args, threads)
}

fn ok(o: &Output) -> String {
    covib_tests::silent_ok(o)
}

fn powertrain() -> String {
    covib_tests::example_system("powertrain.toml")
}

/// `pareto.csv` as its header and rows of numbers.
fn front(dir: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(dir.join("pareto.csv")).unwrap();
    let mut lines = text.lines();
    let head = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    (head, rows)
}

#[test]
fn truck_front_is_feasible_non_dominated_and_the_same_for_any_thread_count() {
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let args = [
        "--minimize",
        "lambda_cab,lambda_car",
        "--constraint",
        "f1 >= 1.15",
        "--population",
        "12",
        "--generations",
        "5",
        "--seed",
        "4",
    ];
    let summary = ok(&optimize(a.path(), &args, "1"));
    ok(&optimize(b.path(), &args, "2"));
    for f in ["pareto.csv", "pareto.json", "pareto.svg"] {
        let same =
            std::fs::read(a.path().join(f)).unwrap() == std::fs::read(b.path().join(f)).unwrap();
        assert!(same, "{f} differs between 1 and 2 threads");
    }
    let (head, rows) = front(a.path());
    assert_eq!(head.len(), 55 + 3);
    assert_eq!(head[0], "l1");
    assert_eq!(&head[55..], ["lambda_cab", "lambda_car", "f1"]);
    assert!(!rows.is_empty());
    for (i, r) in rows.iter().enumerate() {
        assert!(r[57] >= 1.15, "row {i} infeasible: f1 = {}", r[57]);
        for (j, q) in rows.iter().enumerate() {
            let dominates = q[55] <= r[55] && q[56] <= r[56] && (q[55] < r[55] || q[56] < r[56]);
            assert!(!dominates, "row {j} dominates row {i}");
        }
    }
    // The summary names the front size and the hypervolume's reference point.
    assert!(
        summary.contains(&format!(
            "front: {} non-dominated feasible designs",
            rows.len()
        )),
        "{summary}"
    );
    assert!(summary.contains("hypervolume") && summary.contains("reference point"));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(a.path().join("pareto.json")).unwrap())
            .unwrap();
    assert_eq!(json["evaluations"].as_u64(), Some(12 * 6));
    assert_eq!(json["front"].as_array().unwrap().len(), rows.len());
    assert_eq!(json["constraints"][0]["relation"], ">=");
    let svg = std::fs::read_to_string(a.path().join("pareto.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("lambda_car (minimized)"));

    // Re-analyse the first design of the front by `covib analyze --config` (the reference
    // coupling path, nalgebra's Schur form, and the normal modes of `analyze`).
    let list = run(&["params", "--format", "json"]);
    let params: serde_json::Value = serde_json::from_str(&stdout(&list)).unwrap();
    let study: Vec<&str> = params["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| p["study"] == true)
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        study,
        head[..55].iter().map(String::as_str).collect::<Vec<_>>()
    );
    let config: serde_json::Map<String, serde_json::Value> = head[..55]
        .iter()
        .zip(&rows[0])
        .map(|(n, v)| (n.clone(), serde_json::json!(v)))
        .collect();
    let cfg = temp_file(&serde_json::Value::Object(config).to_string());
    let o = run(&[
        "analyze",
        "--config",
        cfg.path().to_str().unwrap(),
        "--format",
        "json",
    ]);
    let an: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    assert!(rel(an["attenuation"]["cab"].as_f64().unwrap(), rows[0][55]) < 1e-9);
    assert!(rel(an["attenuation"]["carriage"].as_f64().unwrap(), rows[0][56]) < 1e-9);
    assert!(
        rel(
            an["normal_modes"][0]["frequency_hz"].as_f64().unwrap(),
            rows[0][57]
        ) < 1e-12
    );
}

#[test]
fn powertrain_maximizes_a_frequency_under_a_coupling_bound() {
    let d = tempfile::tempdir().unwrap();
    let s = ok(&optimize(
        d.path(),
        &[
            "--system",
            &powertrain(),
            "--maximize",
            "f1",
            "--minimize",
            "gamma_powertrain",
            "--constraint",
            "lambda_powertrain<=2",
            "--population",
            "8",
            "--generations",
            "3",
        ],
        "2",
    ));
    assert!(s.contains("over the 16 study variables"), "{s}");
    let (head, rows) = front(d.path());
    assert_eq!(&head[16..], ["gamma_powertrain", "f1", "lambda_powertrain"]);
    assert!(rows.iter().all(|r| r[18] <= 2.0));
    // Maximizing f1: no front design has both a larger f1 and a smaller γ than another.
    for r in &rows {
        for q in &rows {
            assert!(!(q[17] >= r[17] && q[16] <= r[16] && (q[17] > r[17] || q[16] < r[16])));
        }
    }
}

#[test]
fn bad_goals_are_errors_naming_the_flag_and_the_text() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("x");
    let out = out.to_str().unwrap();
    let e = |args: &[&str]| {
        let mut v = vec!["optimize"];
        v.extend_from_slice(args);
        v.extend_from_slice(&["--population", "4", "--generations", "1", "--out", out]);
        assert_error(&run(&v))
    };
    let err = e(&["--minimize", "lamda_cab"]);
    assert!(err.contains("--minimize lamda_cab"), "{err}");
    assert!(err.contains("did you mean `lambda_cab`?"), "{err}");
    let err = e(&["--minimize", "lambda_cab", "--maximize", "f99"]);
    assert!(
        err.contains("--maximize f99") && err.contains("f1 to f15"),
        "{err}"
    );
    let err = e(&["--minimize", "lambda_cab", "--maximize", "lambda_cab"]);
    assert!(
        err.contains("`lambda_cab` is both minimized and maximized"),
        "{err}"
    );
    let err = e(&["--minimize", "lambda_cab,lambda_cab"]);
    assert!(err.contains("named twice"), "{err}");
    for (c, rule) in [
        ("f1 < 2", "must be `OUT <= V` or `OUT >= V`"),
        ("f1 <= two", "V = `two` is not a finite number"),
        ("gama_cab >= 0", "did you mean `gamma_cab`?"),
    ] {
        let err = e(&["--minimize", "lambda_cab", "--constraint", c]);
        assert!(err.contains(&format!("--constraint \"{c}\"")), "{err}");
        assert!(err.contains(rule), "{err}");
    }
    let err = assert_error(&run(&["optimize", "--out", out]));
    assert!(err.contains("--minimize or --maximize"), "{err}");
    for p in ["5", "2", "x"] {
        let err = assert_error(&run(&[
            "optimize",
            "--minimize",
            "f1",
            "--population",
            p,
            "--out",
            out,
        ]));
        assert!(
            err.contains(&format!("'{p}'")) && err.contains("even"),
            "{err}"
        );
    }
    let err = assert_error(&run(&[
        "optimize",
        "--minimize",
        "f1",
        "--generations",
        "0",
        "--out",
        out,
    ]));
    assert!(err.contains("--generations"), "{err}");
    assert!(!Path::new(out).exists(), "a refused run leaves no folder");
}

#[test]
fn constraints_no_design_meets_are_an_error() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("x");
    let err = assert_error(&run(&[
        "optimize",
        "--minimize",
        "lambda_cab",
        "--constraint",
        "f1 >= 1000",
        "--population",
        "4",
        "--generations",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]));
    assert!(
        err.contains("no design of the last generation satisfies"),
        "{err}"
    );
    assert!(err.contains("f1 >= 1000"), "{err}");
}
