//! End-to-end tests of `covib params`, `covib analyze` and `covib sweep` against the CLI
//! contract (README.md, "The `covib` command").

use covib_tests::{assert_error, run, stdout, temp_file};
use proptest::prelude::*;
use serde_json::Value;

fn json(args: &[&str]) -> Value {
    let o = run(args);
    assert!(o.status.success(), "{args:?}: {}", covib_tests::stderr(&o));
    serde_json::from_str(&stdout(&o)).expect("stdout is one JSON document")
}

#[test]
fn baseline_analyze_json_has_every_key() {
    let v = json(&["analyze", "--format", "json"]);
    for sub in ["cab", "carriage"] {
        assert!(v["coupling"][sub].as_f64().unwrap() > 0.0);
        assert!(v["attenuation"][sub].as_f64().unwrap() > 0.0);
    }
    let modes = v["modes"].as_array().unwrap();
    // docs/MODEL.md §2: at baseline 7 oscillatory pairs and 4 real eigenvalues.
    assert_eq!(modes.len(), 11);
    let mut last = 0.0;
    for m in modes {
        let f = m["frequency_hz"].as_f64().unwrap();
        assert!(f >= last, "modes sorted by frequency");
        last = f;
        assert!(m["damping_ratio"].as_f64().unwrap() > 0.0);
        assert!(m["oscillatory"].is_boolean());
    }
    let params = v["parameters"].as_object().unwrap();
    assert_eq!(params.len(), covib_vehicle::registry::all().len());
    assert_eq!(params["l1"].as_f64(), Some(3.2));
    // The claim C1 (paper §4.5): γ_car much larger than γ_cab.
    assert!(
        v["coupling"]["carriage"].as_f64().unwrap() > 10.0 * v["coupling"]["cab"].as_f64().unwrap()
    );
}

#[test]
fn analyze_table_is_for_people() {
    let o = run(&["analyze"]);
    assert!(o.status.success());
    let t = stdout(&o);
    assert!(t.contains("chassis-cab") && t.contains("chassis-carriage"));
    assert!(t.contains("frequency Hz"));
    // docs/MODEL.md §2: 7 oscillatory pairs at baseline, one table row each, in the table
    // of D_coupled's modes (the whole system's damped modes follow in a table of their own).
    let coupled = t
        .split("modes of D_coupled")
        .nth(1)
        .and_then(|r| r.split("normal modes of the whole system").next())
        .expect("a D_coupled section before the normal modes");
    let rows = coupled
        .lines()
        .filter(|l| l.split("  ").any(|c| c.trim() == "oscillatory"))
        .count();
    assert_eq!(rows, 7);
    // The energy grid: one row per normal mode of the 15-DOF truck, each with its dominant
    // DOF marked (two where the tandem axles share a mode equally: they are the same axle).
    let grid = t
        .split("normal modes of the whole system")
        .nth(1)
        .and_then(|r| r.split("damped modes").next())
        .unwrap();
    let rows = covib_tests::mode_rows(grid);
    assert_eq!(rows.len(), 15, "{grid}");
    for l in &rows {
        let starred: Vec<&str> = l
            .split_whitespace()
            .filter_map(|c| c.strip_prefix('*'))
            .collect();
        assert!(
            starred.len() == 1 || (starred.len() == 2 && starred[0] == starred[1]),
            "{l}"
        );
    }
    assert!(t.contains("static state under gravity") && t.contains("cab_mount_1"));
}

#[test]
fn partial_config_changes_exactly_the_named_values() {
    let f = temp_file(r#"{"l11": 1.0, "k_cab3": 31000}"#);
    let path = f.path().to_str().unwrap();
    let v = json(&["analyze", "--config", path, "--format", "json"]);
    let base = json(&["analyze", "--format", "json"]);
    let (p, b) = (
        v["parameters"].as_object().unwrap(),
        base["parameters"].as_object().unwrap(),
    );
    for (name, value) in p {
        match name.as_str() {
            "l11" => assert_eq!(value.as_f64(), Some(1.0)),
            "k_cab3" => assert_eq!(value.as_f64(), Some(31000.0)),
            _ => assert_eq!(value, &b[name], "{name} must stay at baseline"),
        }
    }
    assert_ne!(v["coupling"]["cab"], base["coupling"]["cab"]);
}

#[test]
fn bad_configs_are_errors_naming_the_parameter() {
    let cases = [
        (
            r#"{"k_cab_1": 5}"#,
            "k_cab_1",
            Some("did you mean `k_cab1`"),
        ),
        (r#"{"m_cab": "heavy"}"#, "m_cab", Some("must be a number")),
        (r#"{"m_cab": 0}"#, "m_cab", Some("> 0")),
        (r#"{"iy_car": -3}"#, "iy_car", Some("> 0")),
        (r#"{"k_sus2": -1}"#, "k_sus2", Some(">= 0")),
        (r#"{"c_car4": -1}"#, "c_car4", Some(">= 0")),
        (r#"{"l3": 1e999}"#, "", Some("not valid JSON")),
        (r#"{"l3": null}"#, "l3", Some("must be a number")),
        ("[1, 2]", "", Some("JSON object")),
        ("{", "", Some("not valid JSON")),
    ];
    for (text, name, hint) in cases {
        let f = temp_file(text);
        for cmd in [&["analyze"][..], &["sweep", "--param", "l1"][..]] {
            let mut args = cmd.to_vec();
            args.extend(["--config", f.path().to_str().unwrap()]);
            let err = assert_error(&run(&args));
            assert!(err.contains(name), "{text}: {err}");
            if let Some(h) = hint {
                assert!(err.contains(h), "{text}: {err}");
            }
        }
    }
}

#[test]
fn every_problem_of_a_config_is_listed() {
    let f = temp_file(r#"{"bogus": 1, "m_car": -2}"#);
    let err = assert_error(&run(&["analyze", "--config", f.path().to_str().unwrap()]));
    assert!(err.contains("bogus") && err.contains("m_car"), "{err}");
}

#[test]
fn undamped_system_keeps_its_modes_and_warns_that_lambda_is_undefined() {
    // Without any damping the system is conservative: no attenuation coefficient exists,
    // but the modes, γ and the static state do (docs/SYSTEM.md "Names and errors").
    let zero: Vec<String> = covib_vehicle::registry::all()
        .iter()
        .filter(|s| s.name.starts_with("c_") && !s.name.starts_with("c_tyre"))
        .map(|s| format!("\"{}\": 0", s.name))
        .collect();
    let f = temp_file(&format!("{{{}}}", zero.join(",")));
    let path = f.path().to_str().unwrap();
    let o = run(&["analyze", "--config", path, "--format", "json"]);
    assert!(o.status.success(), "{}", covib_tests::stderr(&o));
    let err = covib_tests::stderr(&o);
    assert!(
        err.starts_with("warning: ") && err.contains("eigenvalue"),
        "{err}"
    );
    assert!(
        err.contains("c_cab1 = 0"),
        "the warning names the changed values: {err}"
    );
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!(v["attenuation"]["cab"].is_null() && v["attenuation"]["carriage"].is_null());
    assert!(v["coupling"]["cab"].as_f64().unwrap() > 0.0);
    // Undamped: every mode of D_coupled is a pair on the imaginary axis.
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 9);
    assert!(
        modes
            .iter()
            .all(|m| m["damping_ratio"].as_f64().unwrap().abs() < 1e-9)
    );
    assert_eq!(v["normal_modes"].as_array().unwrap().len(), 15);
    let t = run(&["analyze", "--config", path]);
    assert!(t.status.success());
    assert!(stdout(&t).contains("undefined"), "{}", stdout(&t));
}

#[test]
fn other_bad_inputs_are_errors() {
    let cases: [&[&str]; 9] = [
        &["analyze", "--config", "/nonexistent/covib.json"],
        &["analyze", "--format", "csv"],
        &["analyze", "--format", "xml"],
        &["sweep"],
        &["sweep", "--param", "l111"],
        &["sweep", "--param", "l1", "--span", "1.5"],
        &["sweep", "--param", "l1", "--steps", "1"],
        &["sweep", "--param", "l1", "--steps", "-3"],
        &["frobnicate"],
    ];
    for args in cases {
        assert_error(&run(args));
    }
    let err = assert_error(&run(&["sweep", "--param", "l111"]));
    assert!(err.contains("did you mean `l11`"), "{err}");
    // A name close to none: no far-fetched guess, but how many names there are (the truck
    // has too many to list) or, for a small system, the names themselves.
    let err = assert_error(&run(&["sweep", "--param", "nosuch"]));
    let n = covib_vehicle::registry::all().len();
    assert!(
        err.contains(&format!(
            "unknown parameter `nosuch`; none of the system's {n} parameters has a similar name"
        )) && !err.contains("did you mean"),
        "{err}"
    );
    let powertrain = covib_tests::example_system("powertrain.toml");
    let err = assert_error(&run(&["sweep", "--system", &powertrain, "--param", "zzz"]));
    assert!(
        err.contains("unknown parameter `zzz`; the parameters are `m_pt`, `x_pt`,")
            && err.contains("`k_comp`"),
        "{err}"
    );
}

#[test]
fn params_lists_every_parameter_in_every_format() {
    let v = json(&["params", "--format", "json"]);
    let rows = v["parameters"].as_array().unwrap();
    assert_eq!(rows.len(), covib_vehicle::registry::all().len());
    assert_eq!(rows.iter().filter(|r| r["role"] == "design").count(), 52);
    assert_eq!(rows.iter().filter(|r| r["study"] == true).count(), 55);
    let l1 = rows.iter().find(|r| r["name"] == "l1").unwrap();
    assert_eq!(l1["unit"], "m");
    assert!((l1["lower"].as_f64().unwrap() - 2.88).abs() < 1e-12); // Table 1
    let csv = stdout(&run(&["params", "--format", "csv"]));
    assert!(csv.starts_with("name,meaning,unit,baseline,lower,upper,role,study\n"));
    assert_eq!(
        csv.lines().count(),
        covib_vehicle::registry::all().len() + 1
    );
    let table = stdout(&run(&["params"]));
    assert!(table.contains("k_sus4") && table.contains("N/m"));
}

#[test]
fn sweep_formats_agree() {
    let v = json(&[
        "sweep",
        "--param",
        "k_cab1,k_cab2",
        "--steps",
        "3",
        "--format",
        "json",
    ]);
    let steps = v["steps"].as_array().unwrap();
    assert_eq!(steps.len(), 3);
    assert_eq!(steps[1]["gamma_cab_change_pct"].as_f64(), Some(0.0));
    // Paper Fig 10 (C11): stiffer front cab mounts raise γ_cab.
    assert!(steps[2]["gamma_cab"].as_f64() > steps[0]["gamma_cab"].as_f64());
    let csv = stdout(&run(&[
        "sweep",
        "--param",
        "k_cab1,k_cab2",
        "--steps",
        "3",
        "--format",
        "csv",
    ]));
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "factor,gamma_cab,gamma_car,lambda_cab,lambda_car,gamma_cab_change_pct,\
         gamma_car_change_pct,lambda_cab_change_pct,lambda_car_change_pct"
    );
    assert_eq!(lines.len(), 4);
    let first: f64 = lines[1].split(',').nth(1).unwrap().parse().unwrap();
    assert_eq!(first, steps[0]["gamma_cab"].as_f64().unwrap());
}

#[test]
fn analyze_mode_fields_agree_with_their_eigenvalue() {
    let v = json(&["analyze", "--format", "json"]);
    let coords: Vec<(String, String)> = ["chassis", "cab", "carriage"]
        .iter()
        .flat_map(|b| ["bounce", "roll", "pitch"].map(|m| (b.to_string(), m.to_string())))
        .collect();
    for m in v["modes"].as_array().unwrap() {
        let (re, im) = (
            m["eigenvalue"]["re"].as_f64().unwrap(),
            m["eigenvalue"]["im"].as_f64().unwrap(),
        );
        let r = re.hypot(im);
        let oscillatory = m["oscillatory"].as_bool().unwrap();
        // An oscillatory pair is listed once, by its eigenvalue with im > 0.
        assert_eq!(oscillatory, im > 0.0, "{m}");
        // docs/MODEL.md §2: f = |s|/2π, ζ = −Re s/|s| (1 for a real, decaying eigenvalue).
        let f = m["frequency_hz"].as_f64().unwrap();
        assert!(
            (f * 2.0 * std::f64::consts::PI / r - 1.0).abs() < 1e-12,
            "{m}"
        );
        let zeta = m["damping_ratio"].as_f64().unwrap();
        assert!((zeta - (-re / r)).abs() < 1e-12, "{m}");
        // A time constant 1/|s| for real modes only.
        match m.get("time_constant_s") {
            Some(tc) => {
                assert!(!oscillatory, "{m}");
                assert!((tc.as_f64().unwrap() * r - 1.0).abs() < 1e-12, "{m}");
            }
            None => assert!(oscillatory, "a real mode has a time constant: {m}"),
        }
        let d = &m["dominant"];
        let (body, motion) = (d["body"].as_str().unwrap(), d["motion"].as_str().unwrap());
        assert!(
            coords.iter().any(|(b, dof)| b == body && dof == motion),
            "{body} {motion} is a coordinate of the truck"
        );
        let share = d["kinetic_energy_share"].as_f64().unwrap();
        // The largest of nine shares that sum to 1: at least 1/9.
        assert!(share > 1.0 / 9.0 - 1e-12 && share <= 1.0 + 1e-12, "{m}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 16, ..ProptestConfig::default() })]

    /// Any configuration inside the study bounds, all 55 study variables at random values,
    /// gives through the binary exactly the γ and λ the library computes for it.
    #[test]
    fn binary_and_library_agree_on_any_config_inside_the_study_bounds(
        u in proptest::collection::vec(0.0f64..=1.0, 55)
    ) {
        let study: Vec<_> = covib_vehicle::registry::study_variables().collect();
        prop_assert_eq!(study.len(), 55);
        let mut params = covib_vehicle::Params::baseline();
        let mut cfg = serde_json::Map::new();
        for (s, u) in study.iter().zip(&u) {
            let x = s.lower() + u * (s.upper() - s.lower());
            params.set(&s.name, x).unwrap();
            cfg.insert(s.name.to_string(), serde_json::json!(x));
        }
        let f = temp_file(&Value::Object(cfg).to_string());
        let o = run(&["analyze", "--config", f.path().to_str().unwrap(), "--format", "json"]);
        prop_assert!(o.status.success(), "{}", covib_tests::stderr(&o));
        let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
        let c = covib_vehicle::analyze(&params).unwrap().coefficients;
        prop_assert_eq!(v["coupling"]["cab"].as_f64(), Some(c.gamma_cab));
        prop_assert_eq!(v["coupling"]["carriage"].as_f64(), Some(c.gamma_car));
        prop_assert_eq!(v["attenuation"]["cab"].as_f64(), Some(c.lambda_cab));
        prop_assert_eq!(v["attenuation"]["carriage"].as_f64(), Some(c.lambda_car));
    }
}
