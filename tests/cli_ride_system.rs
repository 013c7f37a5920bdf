//! `covib simulate --system FILE`: the ride of any system file with road inputs and
//! response points (the bus and a quarter car), and the error for one without inputs.

use covib_tests::{assert_error, run, stdout};
use serde_json::Value;

fn example(name: &str) -> String {
    format!("{}/../examples/systems/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn quarter_car() -> String {
    format!(
        "{}/../crates/covib-road/tests/data/quarter_car.toml",
        env!("CARGO_MANIFEST_DIR")
    )
}

fn ok(args: &[&str]) -> String {
    let o = run(args);
    assert!(o.status.success(), "{args:?}: {}", covib_tests::stderr(&o));
    stdout(&o)
}

fn sim<'a>(system: &'a str, format: &'a str) -> Vec<&'a str> {
    vec![
        "simulate",
        "--system",
        system,
        "--road",
        "C",
        "--speed-kmh",
        "50",
        "--duration",
        "8",
        "--dt",
        "0.002",
        "--format",
        format,
    ]
}

#[test]
fn the_bus_reports_every_point_in_every_format() {
    let bus = example("bus.toml");
    let v: Value = serde_json::from_str(&ok(&sim(&bus, "json"))).unwrap();
    let names = ["driver_floor", "rear_bench_floor"];
    let points = v["points"].as_object().unwrap();
    assert_eq!(points.keys().collect::<Vec<_>>(), names);
    for n in names {
        let p = points[n].as_object().unwrap();
        let mut k: Vec<&str> = p.keys().map(|k| k.as_str()).collect();
        k.sort();
        assert_eq!(k, ["rms_frequency_domain_m_s2", "rms_m_s2", "wk_rms_m_s2"]);
        let rms = p["rms_m_s2"].as_f64().unwrap();
        assert!(rms > 0.0 && rms < 9.80665, "{n}: {rms}");
        assert_eq!(
            v[n], points[n],
            "a top-level key per point that clashes with none"
        );
    }
    assert_eq!(v["system"]["name"], "two-axle city bus");
    // CSV: t_s, then NAME_m_s2 per point; the history after settling gives the JSON RMS.
    let csv = ok(&sim(&bus, "csv"));
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("t_s,driver_floor_m_s2,rear_bench_floor_m_s2")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 4001);
    let settled: Vec<&Vec<f64>> = rows.iter().filter(|r| r[0] >= 5.0 - 1e-9).collect();
    for (col, n) in names.iter().enumerate() {
        let ms = settled.iter().map(|r| r[col + 1].powi(2)).sum::<f64>() / settled.len() as f64;
        let rms = v[n]["rms_m_s2"].as_f64().unwrap();
        assert!((ms.sqrt() / rms - 1.0).abs() < 1e-12, "{n}");
    }
    let table = ok(&sim(&bus, "table"));
    assert!(table.starts_with("two-axle city bus"), "{table}");
    for n in names {
        assert!(table.lines().any(|l| l.starts_with(n)), "{n} in {table}");
    }
}

#[test]
fn the_quarter_car_fixture_simulates() {
    let q = quarter_car();
    let v: Value = serde_json::from_str(&ok(&sim(&q, "json"))).unwrap();
    let p = &v["points"]["seat_floor"];
    let (t, f) = (
        p["rms_m_s2"].as_f64().unwrap(),
        p["rms_frequency_domain_m_s2"].as_f64().unwrap(),
    );
    // 3 s of statistics only: the two estimates of one random road agree loosely.
    assert!(t > 0.0 && (t / f - 1.0).abs() < 0.5, "{t} vs {f}");
    assert_eq!(v["seat_floor"], *p);
}

#[test]
fn a_system_without_road_input_is_an_error() {
    // The powertrain stands on mounts to a fixed ground: nothing to drive on a road.
    let o = run(&sim(&example("powertrain.toml"), "json"));
    let err = assert_error(&o);
    assert!(
        err.contains("the system has no road input")
            && err.contains("input = \"left\"")
            && err.contains("\"right\""),
        "{err}"
    );
}
