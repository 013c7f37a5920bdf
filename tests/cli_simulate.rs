//! End-to-end tests of `covib simulate`'s seed and of its CSV history against its JSON RMS.

use covib_tests::{run, stdout};
use serde_json::Value;

fn ok(args: &[&str]) -> String {
    let o = run(args);
    assert!(o.status.success(), "{args:?}: {}", covib_tests::stderr(&o));
    stdout(&o)
}

const RUN: [&str; 9] = [
    "simulate",
    "--road",
    "C",
    "--speed-kmh",
    "50",
    "--duration",
    "8",
    "--dt",
    "0.002",
];

fn with<'a>(extra: &[&'a str]) -> Vec<&'a str> {
    let mut v = RUN.to_vec();
    v.extend_from_slice(extra);
    v
}

#[test]
fn the_same_seed_gives_the_same_bytes_and_another_seed_another_road() {
    let a = ok(&with(&["--seed", "3", "--format", "json"]));
    assert_eq!(a, ok(&with(&["--seed", "3", "--format", "json"])));
    assert_eq!(
        ok(&with(&["--seed", "3", "--format", "csv"])),
        ok(&with(&["--seed", "3", "--format", "csv"]))
    );
    let b = ok(&with(&["--seed", "4", "--format", "json"]));
    let (a, b): (Value, Value) = (
        serde_json::from_str(&a).unwrap(),
        serde_json::from_str(&b).unwrap(),
    );
    assert_eq!(a["seed"].as_u64(), Some(3));
    assert_eq!(b["seed"].as_u64(), Some(4));
    for out in ["carriage_floor", "cab_floor"] {
        for k in ["rms_m_s2", "wk_rms_m_s2"] {
            assert_ne!(a[out][k], b[out][k], "{out}.{k}: new phases, a new road");
        }
    }
}

#[test]
fn the_csv_history_after_settling_gives_the_json_rms() {
    let j: Value = serde_json::from_str(&ok(&with(&["--seed", "3", "--format", "json"]))).unwrap();
    let csv = ok(&with(&["--seed", "3", "--format", "csv"]));
    let rows: Vec<[f64; 3]> = csv
        .lines()
        .skip(1)
        .map(|l| {
            let c: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            [c[0], c[1], c[2]]
        })
        .collect();
    assert_eq!(rows.len(), 4001);
    // The statistics use the samples at t >= 5 s, the settling time the table states
    // ("statistics after 5 s"); the CSV holds every value in shortest round-trip form, so
    // only the order of summation can differ: 1e-12 relative.
    let table = ok(&RUN);
    assert!(table.contains("statistics after 5 s"), "{table}");
    let settled: Vec<&[f64; 3]> = rows.iter().filter(|r| r[0] >= 5.0 - 1e-9).collect();
    assert_eq!(settled.len(), 1501);
    for (col, out) in [(1, "carriage_floor"), (2, "cab_floor")] {
        let ms = settled.iter().map(|r| r[col] * r[col]).sum::<f64>() / settled.len() as f64;
        let rms = j[out]["rms_m_s2"].as_f64().unwrap();
        assert!(
            (ms.sqrt() / rms - 1.0).abs() < 1e-12,
            "{out}: {} from the CSV, {rms} in the JSON",
            ms.sqrt()
        );
    }
}

#[test]
fn a_simulation_shows_progress_on_a_terminal_only() {
    let r = covib_tests::run_on_terminal(&RUN);
    assert!(r.status.success(), "{}", r.terminal);
    assert!(
        r.terminal.contains("simulating 15 DOFs: done in"),
        "{}",
        r.terminal
    );
    assert!(r.stdout.contains("carriage_floor") && !r.stdout.contains("done in"));
    let o = run(&RUN);
    assert!(
        o.status.success() && o.stderr.is_empty(),
        "silent off a terminal"
    );
}
