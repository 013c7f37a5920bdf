//! End-to-end tests of errors in the user's terms: a flag's error names the flag, the value
//! as typed, its unit and the allowed range; `--help` lists exactly the formats that work;
//! clap's hints carry no `error:`; the sweep's own checks; simulate's defaults.

use covib_tests::{assert_error, run, stdout};

fn err(args: &[&str]) -> String {
    assert_error(&run(args))
}

fn has(e: &str, needles: &[&str]) {
    for n in needles {
        assert!(e.contains(n), "`{n}` missing from: {e}");
    }
}

/// The ISO 8608 band every CLI road uses (docs/MODEL.md §4), cycles/m.
const N_LO: f64 = 0.011;
const N_HI: f64 = 2.83;

#[test]
fn negative_numbers_are_values_rejected_by_the_flags_own_range() {
    for args in [
        &["simulate", "--speed-kmh", "-5"][..],
        &["simulate", "--speed-kmh=-5"][..],
    ] {
        let e = err(args);
        has(&e, &["--speed-kmh", "'-5'", "km/h", "> 0"]);
        assert!(
            !e.contains("m/s") && !e.contains("unexpected argument"),
            "{e}"
        );
        assert!(!e.contains("1.38"), "not converted to m/s: {e}");
    }
    has(
        &err(&["sweep", "--param", "l1", "--span", "-0.1"]),
        &["--span", "'-0.1'", "> 0 and < 1"],
    );
    has(
        &err(&["road", "--class", "B", "--length", "-1"]),
        &["--length", "'-1'", "> 0 m"],
    );
    has(
        &err(&["sweep", "--param", "l1", "--steps", "-3"]),
        &["--steps", "'-3'", "at least 2"],
    );
    has(
        &err(&["study", "--samples", "-1", "--out", "/tmp/covib-never"]),
        &["--samples", "'-1'"],
    );
    has(&err(&["simulate", "--seed", "-1"]), &["--seed", "'-1'"]);
}

#[test]
fn a_road_too_long_names_length_as_typed_and_the_largest_allowed() {
    // covib-road draws ceil((n_hi - n_lo)·L) harmonic components, at most 2^24.
    let largest = (f64::from(1u32 << 24) / (N_HI - N_LO)).floor();
    let e = err(&["road", "--class", "B", "--length", "1e7"]);
    has(&e, &["--length", "'1e7'", &format!("<= {largest} m")]);
    assert!(!e.contains("18446744073709551615"), "{e}");
    let e = err(&[
        "road",
        "--class",
        "B",
        "--length",
        &(largest + 1.0).to_string(),
    ]);
    has(&e, &["--length", &format!("<= {largest} m")]);
    // The largest length passes the component rule; at any allowed dx it then needs more
    // samples than covib-road takes (2^26), which names both flags.
    let l = largest.to_string();
    let e = err(&["road", "--class", "B", "--length", &l, "--dx", "0.088"]);
    has(
        &e,
        &[&format!("--length {l} m"), "--dx 0.088 m", "67108864"],
    );
}

#[test]
fn rules_joining_two_flags_name_both_as_typed() {
    // dt <= 1/(10·v·n_hi) at v = 60 km/h: 1/(10 × 16.667 × 2.83) = 0.0021201 s.
    let e = err(&["simulate", "--dt", "1e-2"]);
    has(
        &e,
        &[
            "--dt 1e-2 s",
            "--speed-kmh 60 km/h",
            "1/(10·v·n_hi)",
            "0.0021201",
        ],
    );
    // At the default dt = 1 ms the fastest speed is 3.6/(10 × 0.001 × 2.83) = 127.208 km/h.
    let e = err(&["simulate", "--speed-kmh", "200"]);
    has(&e, &["--speed-kmh 200 km/h", "--dt 0.001 s", "127.2"]);
    let e = err(&["road", "--class", "B", "--length", "5e6", "--dx", "0.01"]);
    has(&e, &["--length 5e6 m", "--dx 0.01 m"]);
}

#[test]
fn clap_hints_follow_the_error_without_the_error_prefix() {
    let e = err(&["analyze", "--bogus"]);
    let lines: Vec<&str> = e.lines().collect();
    assert_eq!(lines[0], "error: unexpected argument '--bogus' found");
    assert!(lines.contains(&"Usage: covib analyze [OPTIONS]"), "{e}");
    assert_eq!(e.matches("error:").count(), 1, "{e}");
    // A missing required flag: the message lines (the flag list) keep the prefix.
    let e = err(&["study", "--samples", "10"]);
    assert!(e.contains("error:   --out <DIR>"), "{e}");
    assert!(
        e.lines().any(|l| l.starts_with("Usage: covib study")),
        "{e}"
    );
}

/// The formats `covib CMD -h` lists after `--format`.
fn listed_formats(cmd: &str) -> Vec<String> {
    let help = stdout(&run(&[cmd, "-h"]));
    let start = help.find("--format").unwrap();
    let rest = &help[start..];
    let list = rest
        .split("[possible values: ")
        .nth(1)
        .and_then(|r| r.split(']').next())
        .unwrap_or_else(|| panic!("{cmd} -h: {help}"));
    list.split(", ").map(str::to_string).collect()
}

#[test]
fn help_lists_exactly_the_formats_that_work() {
    let cases: [(&str, &[&str], &[&str]); 5] = [
        ("params", &[], &["table", "json", "csv"]),
        ("analyze", &[], &["table", "json"]),
        (
            "sweep",
            &["--param", "l1", "--steps", "2"],
            &["table", "json", "csv"],
        ),
        (
            "road",
            &["--class", "A", "--length", "10"],
            &["csv", "json"],
        ),
        (
            "simulate",
            &["--duration", "5.2", "--dt", "0.002"],
            &["table", "json", "csv"],
        ),
    ];
    for (cmd, extra, formats) in cases {
        assert_eq!(listed_formats(cmd), formats, "{cmd}");
        for f in ["table", "json", "csv"] {
            let mut args = vec![cmd];
            args.extend(extra);
            args.extend(["--format", f]);
            let o = run(&args);
            if formats.contains(&f) {
                assert!(o.status.success(), "{args:?}: {}", covib_tests::stderr(&o));
            } else {
                let e = assert_error(&o);
                has(&e, &["--format", &format!("'{f}'"), "allowed"]);
                for ok in formats {
                    assert!(e.contains(ok), "{e}");
                }
            }
        }
    }
}

#[test]
fn a_sweep_of_nothing_or_of_a_name_twice_is_refused() {
    has(
        &err(&["sweep", "--param", "l1", "--span", "0"]),
        &["--span", "'0'", "sweeps nothing"],
    );
    has(
        &err(&["sweep", "--param", "l11,l11"]),
        &["--param l11,l11", "`l11` twice"],
    );
    has(
        &err(&["sweep", "--param", "k_cab1,l11,k_cab1"]),
        &["`k_cab1` twice"],
    );
}

#[test]
fn simulate_defaults_to_class_b_at_60_kmh_and_says_so() {
    let help = stdout(&run(&["simulate", "--help"]));
    let line = |flag: &str| {
        let i = help.find(flag).unwrap();
        help[i..].split("\n\n").next().unwrap().to_string()
    };
    assert!(line("--road").contains("[default: B]"), "{help}");
    assert!(line("--speed-kmh").contains("[default: 60]"), "{help}");
    let short = ["simulate", "--duration", "6", "--format", "json"];
    let long = [
        "simulate",
        "--road",
        "B",
        "--speed-kmh",
        "60",
        "--duration",
        "6",
        "--format",
        "json",
    ];
    let (a, b) = (stdout(&run(&short)), stdout(&run(&long)));
    assert_eq!(a, b);
    let v: serde_json::Value = serde_json::from_str(&a).unwrap();
    assert_eq!(v["road"], "B");
    assert_eq!(v["speed_kmh"].as_f64(), Some(60.0));
}

#[test]
fn absurd_config_values_are_quoted_short_and_named_in_the_error() {
    // 1e300 N/m printed with `{}` is a 301-digit number; the user typed `1e300`.
    let f = covib_tests::temp_file(r#"{"k_cab1": 1e300}"#);
    let o = run(&["analyze", "--config", f.path().to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(o.stdout.is_empty());
    let all = covib_tests::stderr(&o);
    let e = all.lines().find(|l| l.starts_with("error:")).unwrap();
    has(e, &["k_cab1 = 1e300 from --config"]);
    has(
        &all,
        &["`k_cab1` = 1e300 N/m is outside its bounds [43200, 52800] N/m"],
    );
    for line in all.lines() {
        assert!(
            line.len() < 400,
            "a line of {} characters: {line}",
            line.len()
        );
    }
}

#[test]
fn a_sweep_of_a_value_the_coupling_does_not_read_warns() {
    let o = run(&["sweep", "--param", "c_tyre1", "--steps", "3"]);
    assert!(o.status.success(), "{}", covib_tests::stderr(&o));
    let err = covib_tests::stderr(&o);
    has(
        &err,
        &["warning: parameter `c_tyre1` does not enter the coupling analysis"],
    );
    assert!(!stdout(&o).is_empty());
}

#[test]
fn a_parameter_given_twice_in_a_config_is_an_error() {
    let f = covib_tests::temp_file(r#"{"l11": 1.0, "l11": 1.1}"#);
    let path = f.path().to_str().unwrap().to_string();
    let e = err(&["analyze", "--config", &path]);
    has(&e, &[&path, "parameter `l11`", "is given more than once"]);
}
