//! End-to-end tests of `covib road` and `covib simulate` against docs/CLI.md.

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
fn road_json_has_its_keys_and_the_variance_of_its_amplitudes() {
    // A class D profile of L = 5000 m at 8 cm: K = ceil((2.83 − 0.011)·L) = 14 095 = 2.819 L
    // components, so Δn = 1/L and n_k L = 55 + k + ½ (n_lo L = 55). On the first
    // N = L/dx = 62 500 samples (one period of w², the last sample x = L left out) every
    // product cos(2π n_k x + φ_k) cos(2π n_l x + φ_l), k ≠ l, and every cos² − ½ sums to
    // zero exactly (their frequencies n_k ± n_l are whole multiples of 1/L, below the
    // grid's 1/dx), so the mean square is σ² = Σ a_k²/2 up to round-off (seen 2e-14),
    // whatever the phases. Reference: a_k² = 2 G_d(n_k) Δn with ISO 8608's
    // G_d(n) = G_d(n0)(n/n0)^−2, G_d(n0) = 1024e-6 m³ (class D), n0 = 0.1 cycles/m,
    // n_k = n_lo + (k + ½)Δn. Tolerance 1e-9: a 10 % amplitude error (21 % on σ²) fails
    // by eight orders of magnitude.
    let (k, dn) = (14_095usize, (2.83 - 0.011) / 14_095.0);
    let var: f64 = (0..k)
        .map(|i| 1024e-6 * ((0.011 + (i as f64 + 0.5) * dn) / 0.1f64).powi(-2) * dn)
        .sum();
    for seed in ["4", "5"] {
        let v = json(&[
            "road", "--class", "D", "--length", "5000", "--dx", "0.08", "--seed", seed, "--format",
            "json",
        ]);
        let obj = v.as_object().unwrap();
        let mut keys: Vec<&str> = obj.keys().map(|k| k.as_str()).collect();
        keys.sort();
        assert_eq!(
            keys,
            [
                "class",
                "components",
                "dx_m",
                "g_d_n0_m3",
                "left_m",
                "length_m",
                "n0_cycles_per_m",
                "n_hi_cycles_per_m",
                "n_lo_cycles_per_m",
                "right_m",
                "seed",
                "waviness",
                "x_m"
            ]
        );
        assert_eq!(v["class"], "D");
        assert_eq!(v["length_m"].as_f64(), Some(5000.0));
        assert_eq!(v["dx_m"].as_f64(), Some(0.08));
        assert_eq!(v["seed"].as_u64(), Some(seed.parse().unwrap()));
        assert_eq!(v["g_d_n0_m3"].as_f64(), Some(1024e-6));
        assert_eq!(v["n0_cycles_per_m"].as_f64(), Some(0.1));
        assert_eq!(v["waviness"].as_f64(), Some(2.0));
        assert_eq!(v["n_lo_cycles_per_m"].as_f64(), Some(0.011));
        assert_eq!(v["n_hi_cycles_per_m"].as_f64(), Some(2.83));
        assert_eq!(v["components"].as_u64(), Some(k as u64));
        let x: Vec<f64> = v["x_m"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert_eq!(x.len(), 62_501);
        for (m, xm) in x.iter().enumerate().step_by(4999) {
            assert!((xm - m as f64 * 0.08).abs() < 1e-9);
        }
        for key in ["left_m", "right_m"] {
            let w: Vec<f64> = v[key]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            assert_eq!(w.len(), 62_501);
            let ms = w[..62_500].iter().map(|x| x * x).sum::<f64>() / 62_500.0;
            assert!(
                (ms / var - 1.0).abs() < 1e-9,
                "seed {seed} {key}: {ms} vs {var}"
            );
        }
        assert_ne!(v["left_m"], v["right_m"], "the two tracks differ");
    }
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
            "points",
            "road",
            "seed",
            "speed_kmh",
            "system"
        ]
    );
    // Every point under `points`, the same values as the truck's top-level keys.
    let points = v["points"].as_object().unwrap();
    assert_eq!(points.len(), 2);
    for out in ["carriage_floor", "cab_floor"] {
        assert_eq!(points[out], v[out]);
    }
    assert_eq!(v["system"]["file"], "examples/systems/truck.toml");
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
    assert!(
        t.contains("carriage_floor") && t.contains("cab_floor"),
        "{t}"
    );
    assert!(
        t.starts_with("three-axle truck"),
        "the table names the system: {t}"
    );
}

#[test]
fn simulate_warns_when_a_point_accelerates_beyond_g() {
    // Class H (4096 × the PSD of class B) at 100 km/h shakes the carriage floor at
    // several g; class A at 40 km/h stays far below g (about 0.2 m/s² RMS).
    let o = run(&[
        "simulate",
        "--road",
        "H",
        "--speed-kmh",
        "100",
        "--duration",
        "8",
        "--format",
        "json",
    ]);
    assert!(o.status.success());
    let err = covib_tests::stderr(&o);
    assert!(
        err.lines()
            .any(|l| l.starts_with("warning: point `carriage_floor` reaches")
                && l.contains("beyond g")
                && l.contains("the tyres would leave the road")),
        "{err}"
    );
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!(v["carriage_floor"]["rms_m_s2"].as_f64().unwrap() > 9.80665 / 3.0);
    let o = run(&[
        "simulate",
        "--road",
        "A",
        "--speed-kmh",
        "40",
        "--duration",
        "8",
        "--format",
        "json",
    ]);
    assert!(
        o.status.success() && o.stderr.is_empty(),
        "{}",
        covib_tests::stderr(&o)
    );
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
