//! End-to-end tests of `covib sweep`: its JSON keys, its table, and its end points against
//! two independent `covib analyze --config` runs at the end factors.
//!
//! `sweep` computes through covib-vehicle's fast analyzer (`TruckAnalyzer`, the one the study
//! uses), `analyze` through the full analysis (`covib_vehicle::analyze`, which also gives the
//! modes): the two reach the same norms by different operations and agree to about 1e-14
//! relative, not bit for bit (measured at baseline: γ_car 1 ulp apart, λ_cab 44 ulps, that
//! is 1e-14). The tests hold them to 1e-13 relative, and the sweep to its own numbers
//! exactly.

use covib_tests::{run, stdout, temp_file};
use serde_json::{Value, json};

/// `|a/b − 1|`, the relative difference of two JSON numbers.
fn rel(a: &Value, b: &Value) -> f64 {
    (a.as_f64().unwrap() / b.as_f64().unwrap() - 1.0).abs()
}

fn json_of(args: &[&str]) -> Value {
    let o = run(args);
    assert!(o.status.success(), "{args:?}: {}", covib_tests::stderr(&o));
    serde_json::from_str(&stdout(&o)).expect("one JSON document")
}

const SWEEP: [&str; 7] = [
    "sweep",
    "--param",
    "k_cab1,k_cab2",
    "--span",
    "0.2",
    "--steps",
    "5",
];

#[test]
fn json_keys_reference_and_end_points_agree_with_analyze_exactly() {
    let v = json_of(&[&SWEEP[..], &["--format", "json"]].concat());
    assert_eq!(v["params"], json!(["k_cab1", "k_cab2"]));
    assert_eq!(v["span"].as_f64(), Some(0.2));
    let base = json_of(&["analyze", "--format", "json"]);
    let pairs = [
        ("gamma_cab", "coupling", "cab"),
        ("gamma_car", "coupling", "carriage"),
        ("lambda_cab", "attenuation", "cab"),
        ("lambda_car", "attenuation", "carriage"),
    ];
    for (k, group, sub) in pairs {
        let d = rel(&v["reference"][k], &base[group][sub]);
        assert!(d < 1e-13, "reference {k}: {d:e} relative");
    }
    let steps = v["steps"].as_array().unwrap();
    assert_eq!(steps.len(), 5);
    let factor = |i: usize| steps[i]["factor"].as_f64().unwrap();
    assert!((factor(0) - 0.8).abs() < 1e-15 && (factor(4) - 1.2).abs() < 1e-15);
    assert_eq!(factor(2), 1.0);
    assert_eq!(steps[2]["gamma_cab_change_pct"].as_f64(), Some(0.0));
    assert_eq!(steps[2]["lambda_car_change_pct"].as_f64(), Some(0.0));
    for i in [0, 4] {
        // The same parameters written as a config file: both swept values times the factor.
        let f = factor(i);
        let cfg = json!({
            "k_cab1": base["parameters"]["k_cab1"].as_f64().unwrap() * f,
            "k_cab2": base["parameters"]["k_cab2"].as_f64().unwrap() * f,
        });
        let file = temp_file(&cfg.to_string());
        let a = json_of(&[
            "analyze",
            "--config",
            file.path().to_str().unwrap(),
            "--format",
            "json",
        ]);
        for (k, group, sub) in pairs {
            let d = rel(&steps[i][k], &a[group][sub]);
            assert!(d < 1e-13, "step {i} {k}: {d:e} relative");
        }
        for (k, group, sub) in pairs {
            let shown = steps[i][format!("{k}_change_pct")].as_f64().unwrap();
            // Exactly the change of the sweep's own numbers ...
            let own =
                100.0 * (steps[i][k].as_f64().unwrap() / v["reference"][k].as_f64().unwrap() - 1.0);
            assert_eq!(shown, own, "step {i} {k} change");
            // ... and, from the two analyze runs, the same change to the 1e-13 above:
            // 100·(γ/γ0 − 1) (and the same of λ) moves by at most 100 × 2e-13 = 2e-11.
            let g = a[group][sub].as_f64().unwrap();
            let g0 = base[group][sub].as_f64().unwrap();
            let pct = 100.0 * (g / g0 - 1.0);
            assert!(
                (shown - pct).abs() < 2e-11,
                "step {i} {k}: {shown} vs {pct}"
            );
        }
    }
}

#[test]
fn table_rows_are_the_json_steps_rounded() {
    let v = json_of(&[&SWEEP[..], &["--format", "json"]].concat());
    let o = run(&SWEEP);
    assert!(o.status.success());
    let t = stdout(&o);
    assert!(
        t.starts_with("covib sweep of three-axle truck")
            && t.lines().next().unwrap().ends_with(
                ": k_cab1, k_cab2 together, factor 0.8 to 1.2 in 5 steps; Δ = change from the unswept value"
            ),
        "{t}"
    );
    // one parameter is swept alone, not "together"
    let one = stdout(&run(&["sweep", "--param", "k_cab1", "--steps", "3"]));
    assert!(
        one.lines()
            .next()
            .unwrap()
            .ends_with(": k_cab1, factor 0.9 to 1.1 in 3 steps; Δ = change from the unswept value"),
        "{one}"
    );
    let header = t
        .lines()
        .find(|l| l.contains("factor") && l.contains("γ_cab"))
        .unwrap();
    let cols: Vec<&str> = header.split_whitespace().collect();
    assert_eq!(
        cols,
        [
            "factor", "γ_cab", "γ_car", "λ_cab", "λ_car", "Δγ_cab", "%", "Δγ_car", "%", "Δλ_cab",
            "%", "Δλ_car", "%"
        ]
    );
    let rows: Vec<Vec<f64>> = t
        .lines()
        .skip_while(|l| !l.starts_with('-'))
        .skip(1)
        .map(|l| l.split_whitespace().map(|c| c.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 5);
    for (r, s) in rows.iter().zip(v["steps"].as_array().unwrap()) {
        let x = |k: &str| s[k].as_f64().unwrap();
        assert!((r[0] - x("factor")).abs() < 5e-5);
        // Coefficients to 6 significant digits (relative 1e-5); changes to 3 decimals.
        for (c, k) in [
            "gamma_cab",
            "gamma_car",
            "lambda_cab",
            "lambda_car",
            "gamma_cab_change_pct",
            "gamma_car_change_pct",
            "lambda_cab_change_pct",
            "lambda_car_change_pct",
        ]
        .into_iter()
        .enumerate()
        .map(|(i, k)| (i + 1, k))
        {
            let off = if k.ends_with("_pct") {
                (r[c] - x(k)).abs() - (5e-4 + 1e-12)
            } else {
                (r[c] / x(k) - 1.0).abs() - 1e-5
            };
            assert!(off <= 0.0, "{k}: {} vs {}", r[c], x(k));
        }
    }
}
