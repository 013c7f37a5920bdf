//! End-to-end tests of systems described in files (docs/SYSTEM.md): `covib check`,
//! `--system` on every subcommand, the truck's file against the embedded truck, the errors.

use covib_tests::{assert_error, run, stdout, temp_file};
use serde_json::Value;

fn example(name: &str) -> String {
    format!("{}/../examples/systems/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn json(args: &[&str]) -> Value {
    let o = run(args);
    assert!(o.status.success(), "{args:?}: {}", covib_tests::stderr(&o));
    serde_json::from_str(&stdout(&o)).expect("stdout is one JSON document")
}

/// A file in a temporary folder with the right extension (the extension picks the format).
fn system_file(text: &str, ext: &str) -> (tempfile::TempDir, String) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(format!("sys.{ext}"));
    std::fs::write(&path, text).unwrap();
    let p = path.to_str().unwrap().to_string();
    (dir, p)
}

#[test]
fn the_truck_file_gives_the_embedded_truck_exactly() {
    let truck = example("truck.toml");
    let strip = |mut v: Value| {
        v.as_object_mut().unwrap().remove("system");
        v
    };
    let embedded = strip(json(&["analyze", "--format", "json"]));
    let file = strip(json(&["analyze", "--system", &truck, "--format", "json"]));
    assert_eq!(embedded, file);
    let args = [
        "sweep", "--param", "l11", "--steps", "5", "--format", "json",
    ];
    let mut with = args.to_vec();
    with.extend(["--system", truck.as_str()]);
    assert_eq!(json(&args), json(&with));
    assert_eq!(
        json(&["params", "--format", "json"]),
        json(&["params", "--system", &truck, "--format", "json"])
    );
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    for (out, system) in [(&a, None), (&b, Some(truck.as_str()))] {
        let mut args = vec![
            "study",
            "--samples",
            "40",
            "--seed",
            "3",
            "--skip-fit",
            "--out",
            out.to_str().unwrap(),
        ];
        if let Some(s) = system {
            args.extend(["--system", s]);
        }
        let o = run(&args);
        assert!(o.status.success(), "{}", covib_tests::stderr(&o));
    }
    let read = |d: &std::path::Path| std::fs::read(d.join("samples.csv")).unwrap();
    assert_eq!(read(&a), read(&b));
}

#[test]
fn a_file_and_its_json_form_give_identical_results() {
    let text = std::fs::read_to_string(example("powertrain.toml")).unwrap();
    let value: toml::Value = toml::from_str(&text).unwrap();
    let (_d, path) = system_file(&serde_json::to_string_pretty(&value).unwrap(), "json");
    let strip = |mut v: Value| {
        v.as_object_mut().unwrap().remove("system");
        v
    };
    let t = strip(json(&[
        "analyze",
        "--system",
        &example("powertrain.toml"),
        "--format",
        "json",
    ]));
    let j = strip(json(&["analyze", "--system", &path, "--format", "json"]));
    assert_eq!(t, j);
}

#[test]
fn every_example_checks_and_analyzes() {
    for name in [
        "truck.toml",
        "powertrain.toml",
        "two_stage.toml",
        "bus.toml",
    ] {
        let o = run(&["check", &example(name)]);
        assert!(o.status.success(), "{name}: {}", covib_tests::stderr(&o));
        assert!(stdout(&o).contains(": valid"), "{name}");
        let v = json(&["analyze", "--system", &example(name), "--format", "json"]);
        for m in v["normal_modes"].as_array().unwrap() {
            let sum: f64 = m["energy_pct"]
                .as_object()
                .unwrap()
                .values()
                .map(|e| e.as_f64().unwrap())
                .sum();
            assert!((sum - 100.0).abs() < 1e-9, "{name}: {sum}");
        }
        assert!(
            v["static"]["mounts"].as_object().unwrap().len() >= 4,
            "{name}"
        );
    }
}

#[test]
fn check_lists_each_mounts_axes_and_rates() {
    // the powertrain's front-left mount: inclined 40° (θ about the local x after ψ = 0),
    // shear 1e5 and compression 3e5 N/m, damping 110 and 320 N s/m (the file's parameters)
    let o = run(&["check", &example("powertrain.toml")]);
    assert!(o.status.success());
    let t = stdout(&o);
    let row = |table_header: &str, name: &str| -> Vec<String> {
        t.split("\n\n")
            .find(|block| block.starts_with(table_header))
            .and_then(|block| block.lines().find(|l| l.starts_with(name)))
            .unwrap_or_else(|| panic!("no {name} under {table_header}:\n{t}"))
            .split("  ")
            .map(str::trim)
            .filter(|c| !c.is_empty())
            .map(str::to_string)
            .collect()
    };
    assert_eq!(
        row("mount                from", "mount_front_left"),
        [
            "mount_front_left",
            "powertrain",
            "subframe",
            "0.3200, 0.2800, 0.1200",
            "0, -40.00, 0"
        ]
    );
    assert_eq!(
        row("mount                from", "bushing_rear_right")[4],
        "global"
    );
    assert_eq!(
        row("mount                k u", "mount_front_left"),
        [
            "mount_front_left",
            "100000, 100000, 300000",
            "110.0, 110.0, 320.0"
        ]
    );
}

#[test]
fn powertrain_table_has_the_energy_grid_statics_and_forces() {
    let o = run(&["analyze", "--system", &example("powertrain.toml")]);
    assert!(o.status.success());
    let t = stdout(&o);
    assert!(t.contains("normal modes of the whole system"), "{t}");
    assert!(t.contains("|powertrain") && t.contains("|subframe"), "{t}");
    assert!(
        t.contains("static state under gravity") && t.contains("mount_front_left"),
        "{t}"
    );
    assert!(t.contains("subframe-powertrain"), "{t}");
    // 12 modes, each with one dominant DOF marked.
    let grid = t.split("normal modes of the whole system").nth(1).unwrap();
    let grid = grid.split("damped modes").next().unwrap();
    let rows = covib_tests::mode_rows(grid);
    assert_eq!(rows.len(), 12, "{grid}");
    assert!(rows.iter().all(|l| l.matches('*').count() == 1), "{grid}");
}

/// The mount table prints a component below 1e-12 of the table's largest as 0 (round-off of
/// a component that symmetry makes zero: the powertrain's mounts carry no load along u, where
/// the solve leaves about 1e-18 of the largest), and every other one as the JSON's value to
/// its four digits.
#[test]
fn mount_table_prints_round_off_as_zero() {
    let path = example("powertrain.toml");
    let t = stdout(&run(&["analyze", "--system", &path]));
    let v = json(&["analyze", "--system", &path, "--format", "json"]);
    let mounts = v["static"]["mounts"].as_object().unwrap();
    let largest = |key: &str| {
        mounts
            .values()
            .flat_map(|m| m[key].as_array().unwrap().iter())
            .fold(0.0f64, |a, x| a.max(x.as_f64().unwrap().abs()))
    };
    let (def_max, force_max) = (largest("deformation_m"), largest("force_n"));
    let table = t.split("mount deformation and force").nth(1).unwrap();
    let mut zeroed = 0;
    for (name, m) in mounts {
        let line = table
            .lines()
            .find(|l| l.split_whitespace().next() == Some(name.as_str()))
            .unwrap_or_else(|| panic!("no row for {name} in {table}"));
        let cells: Vec<&str> = line[name.len()..]
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|c| !c.is_empty())
            .collect();
        assert_eq!(cells.len(), 6, "{line}");
        let values = m["deformation_m"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| (x, 1e3, def_max));
        let values = values.chain(
            m["force_n"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| (x, 1.0, force_max)),
        );
        for ((x, scale, max), cell) in values.zip(&cells) {
            let x = x.as_f64().unwrap();
            let shown: f64 = cell.parse().unwrap_or_else(|_| panic!("{cell} in {line}"));
            if x.abs() <= 1e-12 * max {
                assert_eq!(*cell, "0", "{line}");
                zeroed += usize::from(x != 0.0);
            } else {
                assert!(
                    (shown - scale * x).abs() <= 5e-4 * (scale * x).abs(),
                    "{cell} vs {x} in {line}"
                );
            }
        }
    }
    // the case the rule is for occurs in this example
    assert!(zeroed > 0, "{table}");
}

const TWO_BODIES: &str = r#"
[[body]]
name = "a"
mass = 10
cg = [0, 0, 1]
inertia = [1, 1, 1]

[[body]]
name = "b"
mass = 5
cg = [0, 0, 2]
dofs = ["z"]

[[mount]]
name = "m1"
from = "a"
to = "ground"
at = [0.5, 0, 0]
stiffness = [1000, 1000, 1000]
damping = [10, 10, 10]

[[mount]]
name = "m2"
from = "a"
to = "ground"
at = [-0.5, 0.4, 0]
stiffness = [1000, 1000, 1000]
damping = [10, 10, 10]

[[mount]]
name = "m3"
from = "a"
to = "ground"
at = [-0.5, -0.4, 0.1]
stiffness = [1000, 1000, 1000]
damping = [10, 10, 10]

[[mount]]
name = "m4"
from = "b"
to = "a"
at = [0, 0, 1.5]
stiffness = [0, 0, 2000]
damping = [0, 0, 20]

[coupling]
base = "a"
subsystems = { top = ["b"] }
"#;

#[test]
fn errors_name_the_file_line_and_entry() {
    let (_d, good) = system_file(TWO_BODIES, "toml");
    let o = run(&["check", &good]);
    assert!(o.status.success(), "{}", covib_tests::stderr(&o));
    let cases = [
        (
            TWO_BODIES.replace("to = \"a\"", "to = \"c\""),
            "sys.toml:",
            "names body `c`, which is not defined",
        ),
        (
            TWO_BODIES.replace("stiffness = [0, 0, 2000]", "stifness = [0, 0, 2000]"),
            "sys.toml:",
            "did you mean `stiffness`?",
        ),
        (
            TWO_BODIES.replace("mass = 5", "mass = -5"),
            "body `b`",
            "`mass` must be > 0, got -5",
        ),
        (
            TWO_BODIES.replace("name = \"b\"\nmass", "name = \"a\"\nmass"),
            "body `a`",
            "already defined",
        ),
        (
            TWO_BODIES.replace("damping = [0, 0, 20]", "damping = [0, 0, -20]"),
            "mount `m4`",
            "`damping[2]` must be >= 0",
        ),
        (
            TWO_BODIES.replace("top = [\"b\"]", "top = [\"b\", \"a\"]"),
            "coupling",
            "in the base",
        ),
        (
            TWO_BODIES.replace(
                "[[body]]\nname = \"a\"",
                "[[body]]\nname = \"a\"\ncolour = 1",
            ),
            "body `a`",
            "unknown key `colour`",
        ),
    ];
    for (text, place, rule) in cases {
        let (_d, path) = system_file(&text, "toml");
        for cmd in [
            vec!["check", path.as_str()],
            vec!["analyze", "--system", path.as_str()],
        ] {
            let err = assert_error(&run(&cmd));
            assert!(err.contains(place) && err.contains(rule), "{cmd:?}: {err}");
            assert!(!err.contains("panicked"), "{err}");
        }
    }
    // The line and column of a TOML problem.
    let (_d, path) = system_file(&TWO_BODIES.replace("mass = 5", "mass = \"m5\""), "toml");
    let err = assert_error(&run(&["check", &path]));
    let line = TWO_BODIES.lines().position(|l| l == "mass = 5").unwrap() + 1;
    assert!(
        err.contains(&format!(
            "sys.toml:{line}:8: body `b`: `mass` = \"m5\": unknown parameter `m5`; the system \
             has no parameters"
        )),
        "{err}"
    );
    // ... and only that problem: the mount and the coupling set that name body `b` are not
    // told that `b` is not defined because one of its fields is wrong.
    assert_eq!(err.lines().count(), 1, "{err}");
}

#[test]
fn a_free_dof_and_bad_files_are_errors() {
    // Body b keeps x too, which nothing holds along x.
    let free = TWO_BODIES.replace("dofs = [\"z\"]", "dofs = [\"x\", \"z\"]");
    let (_d, path) = system_file(&free, "toml");
    let err = assert_error(&run(&["analyze", "--system", &path]));
    assert!(
        err.contains("zero-frequency") && err.contains("b.x"),
        "{err}"
    );
    let (_d, path) = system_file(TWO_BODIES, "yaml");
    let err = assert_error(&run(&["analyze", "--system", &path]));
    assert!(err.contains(".toml or .json"), "{err}");
    let err = assert_error(&run(&["analyze", "--system", "/nonexistent/sys.toml"]));
    assert!(
        err.contains("/nonexistent/sys.toml") && err.contains("cannot read"),
        "{err}"
    );
    let (_d, path) = system_file("{\"body\": [}", "json");
    let err = assert_error(&run(&["check", &path]));
    assert!(
        err.contains("sys.json:1:") && err.contains("not valid JSON"),
        "{err}"
    );
}

#[test]
fn an_unstable_coupling_set_warns_in_analyze_and_stops_a_study() {
    // No damping at all: the coupling set's motions do not decay.
    let undamped = TWO_BODIES
        .replace("damping = [10, 10, 10]", "damping = [0, 0, 0]")
        .replace("damping = [0, 0, 20]", "damping = [0, 0, 0]");
    let undamped = format!(
        "[parameters.k]\nvalue = 2000.0\nbounds = [1000.0, 3000.0]\nstudy = true\nquantity = \"stiffness\"\n{}",
        undamped.replace("[0, 0, 2000]", "[0, 0, \"k\"]")
    );
    let (_d, path) = system_file(&undamped, "toml");
    let o = run(&["analyze", "--system", &path, "--format", "json"]);
    assert!(o.status.success(), "{}", covib_tests::stderr(&o));
    let err = covib_tests::stderr(&o);
    assert!(
        err.starts_with("warning:") && err.contains("eigenvalue"),
        "{err}"
    );
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!(v["attenuation"]["top"].is_null());
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s");
    let err = assert_error(&run(&[
        "study",
        "--system",
        &path,
        "--samples",
        "5",
        "--skip-fit",
        "--out",
        out.to_str().unwrap(),
    ]));
    assert!(
        err.contains("sample 0") && err.contains("eigenvalue"),
        "{err}"
    );
    // samples.csv was being written when the study stopped: nothing of it is left, nor the
    // folder the run created
    assert!(!out.exists(), "{}", out.display());
}

#[test]
fn config_over_a_system_file() {
    let with_param = format!(
        "[parameters.kt]\nvalue = 2000.0\nbounds = [1000.0, 3000.0]\nquantity = \"stiffness\"\n{}",
        TWO_BODIES.replace("[0, 0, 2000]", "[0, 0, \"kt\"]")
    );
    let (_d, path) = system_file(&with_param, "toml");
    let f = temp_file(r#"{"kt": 2500}"#);
    let v = json(&[
        "analyze",
        "--system",
        &path,
        "--config",
        f.path().to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert_eq!(v["parameters"]["kt"].as_f64(), Some(2500.0));
    let f = temp_file(r#"{"kt": 25000}"#);
    let o = run(&[
        "analyze",
        "--system",
        &path,
        "--config",
        f.path().to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let err = covib_tests::stderr(&o);
    assert!(
        err.starts_with("warning: `kt` = 25000") && err.contains("outside its bounds"),
        "{err}"
    );
    let f = temp_file(r#"{"kt": 1, "kt": 2}"#);
    let err = assert_error(&run(&[
        "analyze",
        "--system",
        &path,
        "--config",
        f.path().to_str().unwrap(),
    ]));
    assert!(
        err.contains("parameter `kt`: is given more than once"),
        "{err}"
    );
}

/// The truck's middle and rear axles are the same axle on either side of the tandem's
/// centre, so the modes in which they move in opposition share the energy equally between
/// them: the energy grid marks both, and the mode tables name both, whichever share the
/// rounding makes larger.
#[test]
fn modes_the_tandem_axles_share_equally_name_both() {
    let o = run(&["analyze"]);
    assert!(o.status.success());
    let out = stdout(&o);
    let grid_rows: Vec<&str> = out
        .lines()
        .filter(|l| l.contains(" |") && l.matches("*50.0").count() == 2)
        .collect();
    assert!(grid_rows.len() >= 2, "{out}");
    assert!(
        out.contains("middle_axle bounce, rear_axle bounce (50 % each)"),
        "{out}"
    );
    assert!(
        out.contains("middle_axle roll, rear_axle roll (50 % each)"),
        "{out}"
    );
    // the JSON's one dominant coordinate of such a mode is the first of the two
    let v = json(&["analyze", "--format", "json"]);
    let tied: Vec<&Value> = v["normal_modes"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|m| {
            let e = &m["energy_pct"];
            (e["middle_axle.z"].as_f64().unwrap_or(0.0) - 50.0).abs() < 1e-6
        })
        .collect();
    assert!(!tied.is_empty());
    for m in tied {
        assert_eq!(m["dominant"], "middle_axle.z", "{m}");
    }
}
