//! End-to-end tests of `covib road` and `covib simulate` against `shared/spec/CLI.md`.

use covib_tests::{assert_error, run, stdout, temp_file};
use serde_json::Value;

fn ok(args: &[&str]) -> String {
    let o = run(args);
    assert!(o.status.success(), "{args:?}: {}", covib_tests::stderr(&o));
    stdout(&o)
}

fn json(args: &[&str]) -> Value {
    serde_json::from_str(&ok(args)).expect("stdout is one JSON document")
}

#[test]
fn road_csv_has_the_header_and_the_grid() {
    let text = ok(&["road", "--class", "B"]);
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("x_m,left_m,right_m"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    // Defaults: 1000 m at 0.05 m, both ends included.
    assert_eq!(rows.len(), 20001);
    for (m, r) in rows.iter().enumerate().step_by(997) {
        assert_eq!(r.len(), 3);
        assert!((r[0] - m as f64 * 0.05).abs() < 1e-9);
    }
    assert!(rows.iter().any(|r| r[1] != r[2]), "the two tracks differ");
    // Same seed, same profile; another seed, another profile.
    assert_eq!(text, ok(&["road", "--class", "B", "--seed", "1"]));
    assert_ne!(text, ok(&["road", "--class", "B", "--seed", "2"]));
}

#[test]
fn road_json_rms_matches_the_class() {
    // ISO 8608 with w = 2: σ² = ∫ G_d dn = G_d(n0) n0² (1/n_lo − 1/n_hi) (closed form);
    // class D: 1024e-6 × 0.01 × (1/0.011 − 1/2.83) = 9.27e-4 m². The variance of a 5 km
    // realisation is dominated by the longest waves (about 165 effective components,
    // a relative standard error of ~6 % on σ², 3 % on σ): tolerance 15 % on σ.
    let v = json(&[
        "road", "--class", "D", "--length", "5000", "--dx", "0.08", "--seed", "4", "--format",
        "json",
    ]);
    assert_eq!(v["class"], "D");
    assert_eq!(
        v["components"].as_u64(),
        Some(((2.83f64 - 0.011) * 5000.0).ceil() as u64)
    );
    let sigma = (1024e-6_f64 * 0.01 * (1.0 / 0.011 - 1.0 / 2.83)).sqrt();
    for key in ["left_m", "right_m"] {
        let w: Vec<f64> = v[key]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert_eq!(w.len(), 62501);
        let rms = (w.iter().map(|x| x * x).sum::<f64>() / w.len() as f64).sqrt();
        assert!((rms / sigma - 1.0).abs() < 0.15, "{key}: {rms} vs {sigma}");
    }
    assert_eq!(v["x_m"].as_array().unwrap().len(), 62501);
}

#[test]
fn simulate_json_has_exactly_the_cli_md_keys() {
    let v = json(&[
        "simulate",
        "--road",
        "B",
        "--speed-kmh",
        "60",
        "--duration",
        "20",
        "--format",
        "json",
    ]);
    let obj = v.as_object().unwrap();
    let mut keys: Vec<&str> = obj.keys().map(|k| k.as_str()).collect();
    keys.sort();
    assert_eq!(
        keys,
        [
            "cab_floor",
            "carriage_floor",
            "dt_s",
            "duration_s",
            "road",
            "seed",
            "speed_kmh"
        ]
    );
    assert_eq!(v["road"], "B");
    assert_eq!(v["speed_kmh"].as_f64(), Some(60.0));
    assert_eq!(v["duration_s"].as_f64(), Some(20.0));
    assert_eq!(v["dt_s"].as_f64(), Some(0.001));
    assert_eq!(v["seed"].as_u64(), Some(1));
    for out in ["carriage_floor", "cab_floor"] {
        let o = v[out].as_object().unwrap();
        let mut k: Vec<&str> = o.keys().map(|k| k.as_str()).collect();
        k.sort();
        assert_eq!(k, ["rms_frequency_domain_m_s2", "rms_m_s2", "wk_rms_m_s2"]);
        let (t, f, w) = (
            o["rms_m_s2"].as_f64().unwrap(),
            o["rms_frequency_domain_m_s2"].as_f64().unwrap(),
            o["wk_rms_m_s2"].as_f64().unwrap(),
        );
        // 15 s of statistics: time and frequency domain within 10 %; W_k only attenuates
        // (|W_k| ≤ 1.06 and < 1 outside 4-10 Hz), so the weighted RMS is smaller here.
        assert!((t / f - 1.0).abs() < 0.10, "{out}: {t} vs {f}");
        assert!(w > 0.0 && w < t, "{out}: {w} vs {t}");
    }
}

#[test]
fn simulate_is_linear_in_the_road_amplitude() {
    // Class C has 4× the PSD of class B: with the same seed (same phases) every RMS
    // doubles, exactly (the model is linear).
    let b = json(&[
        "simulate",
        "--road",
        "B",
        "--speed-kmh",
        "50",
        "--duration",
        "8",
        "--format",
        "json",
    ]);
    let c = json(&[
        "simulate",
        "--road",
        "C",
        "--speed-kmh",
        "50",
        "--duration",
        "8",
        "--format",
        "json",
    ]);
    for out in ["carriage_floor", "cab_floor"] {
        for key in ["rms_m_s2", "rms_frequency_domain_m_s2", "wk_rms_m_s2"] {
            let r = c[out][key].as_f64().unwrap() / b[out][key].as_f64().unwrap();
            assert!((r - 2.0).abs() < 1e-9, "{out}.{key}: {r}");
        }
    }
}

#[test]
fn simulate_csv_is_the_time_history_and_config_is_honoured() {
    let text = ok(&[
        "simulate",
        "--road",
        "A",
        "--speed-kmh",
        "40",
        "--duration",
        "6",
        "--dt",
        "0.002",
        "--format",
        "csv",
    ]);
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t_s,carriage_floor_m_s2,cab_floor_m_s2"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 3001);
    assert!((rows[3000][0] - 6.0).abs() < 1e-9);
    // A softer carriage mounting changes the carriage response.
    let f = temp_file(r#"{"k_car1": 2000000, "k_car2": 2000000}"#);
    let other = ok(&[
        "simulate",
        "--road",
        "A",
        "--speed-kmh",
        "40",
        "--duration",
        "6",
        "--dt",
        "0.002",
        "--format",
        "csv",
        "--config",
        f.path().to_str().unwrap(),
    ]);
    assert_ne!(text, other);
    // The default table is for people.
    let t = ok(&[
        "simulate",
        "--road",
        "A",
        "--speed-kmh",
        "40",
        "--duration",
        "6",
    ]);
    assert!(t.contains("carriage floor") && t.contains("cab floor"));
}

#[test]
fn bad_input_is_an_error_with_exit_code_2() {
    let cases: &[(&[&str], &str)] = &[
        (&["road", "--class", "Q"], "unknown road class"),
        (&["road", "--class", "B", "--length", "0"], "length"),
        (&["road", "--class", "B", "--length=-5"], "length"),
        (&["road", "--class", "B", "--dx", "0"], "dx"),
        (&["road", "--class", "B", "--dx", "0.2"], "1/(4·n_hi)"),
        (&["road", "--class", "B", "--format", "table"], "allowed"),
        (
            &["simulate", "--road", "Z", "--speed-kmh", "60"],
            "unknown road class",
        ),
        (&["simulate", "--road", "B", "--speed-kmh=0"], "speed"),
        (&["simulate", "--road", "B", "--speed-kmh=-5"], "speed"),
        (&["simulate", "--road", "B", "--speed-kmh", "nan"], "speed"),
        (
            &[
                "simulate",
                "--road",
                "B",
                "--speed-kmh",
                "60",
                "--duration",
                "0",
            ],
            "duration",
        ),
        (
            &[
                "simulate",
                "--road",
                "B",
                "--speed-kmh",
                "60",
                "--duration",
                "3",
            ],
            "settling",
        ),
        (
            &["simulate", "--road", "B", "--speed-kmh", "60", "--dt", "0"],
            "time step",
        ),
        (
            &[
                "simulate",
                "--road",
                "B",
                "--speed-kmh",
                "60",
                "--dt",
                "0.01",
            ],
            "1/(10·v·n_hi)",
        ),
    ];
    for (args, needle) in cases {
        let err = assert_error(&run(args));
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    let f = temp_file(r#"{"k_tyre_1": 1}"#);
    let err = assert_error(&run(&[
        "simulate",
        "--road",
        "B",
        "--speed-kmh",
        "60",
        "--config",
        f.path().to_str().unwrap(),
    ]));
    assert!(err.contains("k_tyre1"), "{err}");
}
