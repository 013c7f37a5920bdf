//! End-to-end tests of `covib sensitivity` (CLI.md): files, the same bytes for any thread
//! count, the indices against cases whose answer is known, and every bad input.

use std::path::Path;
use std::process::Output;

use covib_tests::{assert_error, run, stderr};

fn sensitivity(dir: &Path, args: &[&str], threads: &str) -> Output {
    covib_tests::run_into("sensitivity", dir, args, threads)
}

fn ok(o: &Output) -> String {
    covib_tests::silent_ok(o)
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// `indices.csv` as rows of (output, parameter, S1, S1_conf, ST, ST_conf).
fn indices(dir: &Path) -> Vec<(String, String, [f64; 4])> {
    let text = std::fs::read_to_string(dir.join("indices.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("output,parameter,S1,S1_conf,ST,ST_conf"));
    lines
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            let v: Vec<f64> = c[2..].iter().map(|x| x.parse().unwrap()).collect();
            (c[0].to_string(), c[1].to_string(), [v[0], v[1], v[2], v[3]])
        })
        .collect()
}

#[test]
fn truck_indices_are_the_same_bytes_for_one_and_two_threads() {
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let args = ["--samples", "16", "--seed", "3"];
    let sa = ok(&sensitivity(a.path(), &args, "1"));
    ok(&sensitivity(b.path(), &args, "2"));
    let files = [
        "indices.csv",
        "indices.json",
        "indices_gamma_cab.svg",
        "indices_gamma_car.svg",
        "indices_lambda_cab.svg",
        "indices_lambda_car.svg",
    ];
    let mut want: Vec<String> = files.iter().map(|s| s.to_string()).collect();
    want.push("run.json".into());
    want.sort();
    assert_eq!(names(a.path()), want);
    for f in files {
        let same =
            std::fs::read(a.path().join(f)).unwrap() == std::fs::read(b.path().join(f)).unwrap();
        assert!(same, "{f} differs between 1 and 2 threads");
    }
    // 55 parameters × 4 outputs; the JSON holds the same numbers.
    let rows = indices(a.path());
    assert_eq!(rows.len(), 4 * 55);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(a.path().join("indices.json")).unwrap())
            .unwrap();
    assert_eq!(json["evaluations"].as_u64(), Some(16 * 57));
    let list = json["indices"].as_array().unwrap();
    assert_eq!(list.len(), rows.len());
    for (r, j) in rows.iter().zip(list) {
        assert_eq!(j["output"], r.0.as_str());
        assert_eq!(j["parameter"], r.1.as_str());
        for (k, key) in ["S1", "S1_conf", "ST", "ST_conf"].iter().enumerate() {
            assert_eq!(
                j[key].as_f64().unwrap().to_bits(),
                r.2[k].to_bits(),
                "{key}"
            );
        }
    }
    // The summary's top five of γ_cab are the five largest ST of indices.csv.
    let mut cab: Vec<&(String, String, [f64; 4])> =
        rows.iter().filter(|r| r.0 == "gamma_cab").collect();
    cab.sort_by(|x, y| y.2[2].total_cmp(&x.2[2]));
    let block: Vec<&str> = sa
        .lines()
        .skip_while(|l| !l.starts_with("gamma_cab: top five by ST"))
        .skip(3)
        .take(5)
        .collect();
    for (i, line) in block.iter().enumerate() {
        let cells: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(cells[1], cab[i].1, "{sa}");
        assert_eq!(cells[2], format!("{:.4}", cab[i].2[2]));
    }
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(a.path().join("run.json")).unwrap()).unwrap();
    assert_eq!(run["command"], "sensitivity");
    assert_eq!(run["settings"]["samples"].as_u64(), Some(16));
    assert_eq!(run["seed"].as_u64(), Some(3));
    assert!(run["system_sha256"].as_str().unwrap().len() == 64);
    // Every chart is an SVG naming its output.
    let svg = std::fs::read_to_string(a.path().join("indices_lambda_car.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("Sobol indices of lambda_car"));
}

/// A system whose coupling reads one study parameter, `k`, and not the other, `unused`:
/// `γ` and `λ` are functions of `k` alone. Then (Sobol 1993) `S1_k = ST_k = 1` and
/// `S1 = ST = 0` for `unused`: the estimators give `unused` exactly 0 (its `A_B` rows
/// repeat `A`'s values bit for bit) and `k` within sampling error of 1.
const ONE_PARAMETER: &str = r#"
[parameters]
k = { value = 2.0e5, bounds = [1.5e5, 2.5e5], study = true, quantity = "stiffness" }
unused = { value = 1.0, bounds = [0.5, 1.5], study = true }
[coupling]
base = "frame"
subsystems = { machine = { bodies = ["machine"], label = "m" } }
[[body]]
name = "machine"
mass = 100
cg = [0, 0, 1]
dofs = ["z"]
[[body]]
name = "frame"
mass = 300
cg = [0, 0, 0.5]
dofs = ["z"]
[[mount]]
name = "upper"
from = "machine"
to = "frame"
at = [0, 0, 0.8]
stiffness = [0, 0, "k"]
damping = [0, 0, 800]
[[mount]]
name = "lower"
from = "frame"
to = "ground"
at = [0, 0, 0]
stiffness = [0, 0, 6e5]
damping = [0, 0, 3000]
"#;

/// The shipped powertrain example.
fn powertrain() -> String {
    covib_tests::example_system("powertrain.toml")
}

fn system_file(text: &str) -> tempfile::TempPath {
    let f = tempfile::Builder::new().suffix(".toml").tempfile().unwrap();
    std::fs::write(f.path(), text).unwrap();
    f.into_temp_path()
}

#[test]
fn a_parameter_that_acts_alone_takes_all_the_variance() {
    let sys = system_file(ONE_PARAMETER);
    let d = tempfile::tempdir().unwrap();
    ok(&sensitivity(
        d.path(),
        &["--system", sys.to_str().unwrap(), "--samples", "256"],
        "2",
    ));
    let rows = indices(d.path());
    assert_eq!(rows.len(), 4);
    for (out, p, v) in &rows {
        if p == "unused" {
            assert_eq!(*v, [0.0; 4], "{out}: {v:?}");
        } else {
            // S1 ≈ 1 within its interval (and 0.1), ST ≈ 1 likewise.
            assert!((v[0] - 1.0).abs() < 0.1_f64.max(v[1]), "{out} S1 {v:?}");
            assert!((v[2] - 1.0).abs() < 0.1_f64.max(v[3]), "{out} ST {v:?}");
        }
    }
    let outs: Vec<&str> = rows.iter().map(|r| r.0.as_str()).collect();
    assert_eq!(outs, ["gamma_m", "gamma_m", "lambda_m", "lambda_m"]);
}

#[test]
fn powertrain_writes_its_own_outputs() {
    let d = tempfile::tempdir().unwrap();
    let s = ok(&sensitivity(
        d.path(),
        &["--system", &powertrain(), "--samples", "8"],
        "2",
    ));
    assert!(s.contains("over the 16 study variables"), "{s}");
    assert!(s.contains("144 coupling analyses"), "{s}");
    assert_eq!(
        names(d.path()),
        [
            "indices.csv",
            "indices.json",
            "indices_gamma_powertrain.svg",
            "indices_lambda_powertrain.svg",
            "run.json"
        ]
    );
    assert_eq!(indices(d.path()).len(), 2 * 16);
}

#[test]
fn a_base_size_that_is_not_a_power_of_two_warns() {
    let d = tempfile::tempdir().unwrap();
    let o = sensitivity(d.path(), &["--samples", "12"], "2");
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.starts_with("warning: --samples 12 is not a power of two"),
        "{err}"
    );
    assert!(err.contains("16"), "{err}");
}

#[test]
fn bad_requests_are_errors_naming_the_culprit() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("x");
    let out = out.to_str().unwrap();
    for n in ["0", "1", "65537", "ten"] {
        let err = assert_error(&run(&["sensitivity", "--samples", n, "--out", out]));
        assert!(
            err.contains(&format!("'{n}'")) && err.contains("--samples"),
            "{err}"
        );
        assert!(err.contains("from 2 to 65536"), "{err}");
    }
    for (s, rule) in [
        ("0/3", "K must be from 1 to N = 3"),
        ("4/3", "K must be from 1 to N = 3"),
        ("3", "must be K/N"),
    ] {
        let err = assert_error(&run(&[
            "sensitivity",
            "--samples",
            "4",
            "--shard",
            s,
            "--out",
            out,
        ]));
        assert!(
            err.contains(&format!("'{s}'")) && err.contains("--shard"),
            "{err}"
        );
        assert!(err.contains(rule), "{err}");
    }
    // More shards than the 2 (d + 2) = 114 rows of the design.
    let err = assert_error(&run(&[
        "sensitivity",
        "--samples",
        "2",
        "--shard",
        "1/115",
        "--out",
        out,
    ]));
    assert!(
        err.contains("--shard 1/115") && err.contains("114 rows"),
        "{err}"
    );
    assert!(!Path::new(out).exists(), "a refused run leaves no folder");
    // A system without study parameters.
    let plain = system_file(&ONE_PARAMETER.replace("study = true", "study = false"));
    let err = assert_error(&run(&[
        "sensitivity",
        "--system",
        plain.to_str().unwrap(),
        "--samples",
        "4",
        "--out",
        out,
    ]));
    assert!(err.contains("study = true"), "{err}");
}

#[test]
fn an_unstable_system_stops_naming_the_row_and_the_eigenvalue() {
    // No damping at all: no coupling set is asymptotically stable, λ does not exist.
    let undamped = ONE_PARAMETER
        .replace("damping = [0, 0, 800]\n", "")
        .replace("damping = [0, 0, 3000]\n", "");
    let sys = system_file(&undamped);
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("u");
    let err = assert_error(&run(&[
        "sensitivity",
        "--system",
        sys.to_str().unwrap(),
        "--samples",
        "4",
        "--out",
        out.to_str().unwrap(),
    ]));
    assert!(
        err.contains("row 0 of the Saltelli design (base point 0, matrix A)"),
        "{err}"
    );
    assert!(err.contains("eigenvalue"), "{err}");
    assert!(!out.exists());
}
