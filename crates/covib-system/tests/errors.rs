//! Every error of a system file (docs/SYSTEM.md "Names and errors"): each names the entry
//! and the rule, with the line and column in TOML, and all problems of a file come at once.

use covib_system::{Format, Problems, read};

fn problems(text: &str) -> Problems {
    match read(text, Format::Toml, "sys.toml") {
        Ok(_) => panic!("expected problems in:\n{text}"),
        Err(p) => p,
    }
}

/// A valid two-body system the cases below break one piece at a time.
const BASE: &str = r#"
[parameters.k]
value = 1000.0
quantity = "stiffness"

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
at = [0, 0, 0]
stiffness = ["k", "k", "k"]

[[mount]]
name = "m2"
from = "b"
to = "a"
at = [0, 0, 1.5]
stiffness = [0, 0, "2 * k"]
"#;

#[test]
fn the_base_reads() {
    let m = read(BASE, Format::Toml, "sys.toml").unwrap();
    assert_eq!(m.bodies.len(), 2);
    assert_eq!(m.mounts.len(), 2);
}

fn expect(text: &str, line: usize, needles: &[&str]) {
    let p = problems(text);
    let all = p.to_string();
    let hit = p
        .list
        .iter()
        .find(|x| needles.iter().all(|n| x.to_string().contains(n)));
    let Some(hit) = hit else {
        panic!("no problem with {needles:?} in:\n{all}");
    };
    assert_eq!(hit.at.map(|a| a.line), Some(line), "{all}");
    assert!(all.lines().all(|l| l.starts_with("sys.toml:")), "{all}");
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap() + 1
}

#[test]
fn unknown_body_suggests_the_closest() {
    let t = BASE.replace("to = \"a\"", "to = \"aa\"");
    expect(
        &t,
        line_of(&t, "to = \"aa\""),
        &["mount `m2`", "body `aa`", "did you mean `a`?"],
    );
    // no close name: the bodies there are
    let t = BASE.replace("to = \"a\"", "to = \"engine\"");
    expect(
        &t,
        line_of(&t, "to = \"engine\""),
        &["body `engine`, which is not defined; the bodies are `a`, `b`"],
    );
}

#[test]
fn duplicate_names() {
    let t = BASE.replace("name = \"b\"", "name = \"a\"");
    let p = problems(&t);
    let hit = p
        .list
        .iter()
        .find(|x| x.to_string().contains("already defined"))
        .unwrap();
    assert!(
        hit.to_string().starts_with("body `a`: a body of this name"),
        "{p}"
    );
    assert!(hit.at.is_some(), "{p}");
    let t = BASE.replace("name = \"m2\"", "name = \"m1\"");
    let p = problems(&t).to_string();
    assert!(
        p.contains("mount `m1`: a mount of this name is already defined"),
        "{p}"
    );
}

#[test]
fn missing_required_key() {
    let t = BASE.replace("mass = 5\n", "");
    let p = problems(&t).to_string();
    assert!(
        p.contains("body `b`: the required key `mass` is missing"),
        "{p}"
    );
}

#[test]
fn unknown_key_suggests_the_closest() {
    let t = BASE.replace(
        "stiffness = [0, 0, \"2 * k\"]",
        "stifness = [0, 0, \"2 * k\"]",
    );
    expect(
        &t,
        line_of(&t, "stifness"),
        &[
            "mount `m2`",
            "unknown key `stifness`",
            "did you mean `stiffness`?",
        ],
    );
    let t = format!("colour = \"red\"\n{BASE}");
    expect(&t, 1, &["unknown key `colour`"]);
}

#[test]
fn masses_and_inertias_must_be_positive() {
    let t = BASE.replace("mass = 5", "mass = -5");
    expect(
        &t,
        line_of(&t, "mass = -5"),
        &["body `b`", "`mass` must be > 0, got -5"],
    );
    let t = BASE.replace("inertia = [1, 1, 1]", "inertia = [1, 0, 1]");
    let p = problems(&t).to_string();
    assert!(
        p.contains("body `a`") && p.contains("positive definite"),
        "{p}"
    );
}

#[test]
fn negative_stiffness_and_damping() {
    let t = BASE.replace(
        "stiffness = [0, 0, \"2 * k\"]",
        "stiffness = [0, 0, \"-2 * k\"]\ndamping = [-1, 0, 0]",
    );
    let p = problems(&t).to_string();
    assert!(
        p.contains(
            "mount `m2`: `stiffness[2]` must be >= 0, got -2000 (from \"-2 * k\" with k = 1000)"
        ),
        "{p}"
    );
    assert!(
        p.contains("mount `m2`: `damping[0]` must be >= 0, got -1"),
        "{p}"
    );
}

#[test]
fn expressions_name_their_field() {
    let t = BASE.replace("\"2 * k\"", "\"2 * kk\"");
    expect(
        &t,
        line_of(&t, "2 * kk"),
        &[
            "mount `m2`",
            "`stiffness[2]` = \"2 * kk\"",
            "unknown parameter `kk`",
            "did you mean `k`?",
        ],
    );
    let t = BASE.replace("\"2 * k\"", "\"2 * (k\"");
    expect(&t, line_of(&t, "2 * (k"), &["not closed"]);
    let t = BASE.replace("\"2 * k\"", "\"k / 0\"");
    let p = problems(&t).to_string();
    assert!(
        p.contains("`stiffness[2]` must be finite, got inf (from \"k / 0\" with k = 1000)"),
        "{p}"
    );
}

#[test]
fn a_body_in_two_places_of_the_coupling_set() {
    let t = format!(
        "{BASE}\n[coupling]\nbase = \"a\"\nsubsystems = {{ one = [\"b\"], two = [\"b\", \"a\"] }}\n"
    );
    let p = problems(&t).to_string();
    assert!(
        p.contains("body `b` is in subsystem `two` and in subsystem `one`"),
        "{p}"
    );
    assert!(
        p.contains("body `a` is in subsystem `two` and in the base"),
        "{p}"
    );
}

#[test]
fn every_problem_at_once() {
    let t = BASE
        .replace("mass = 5", "mass = \"m_b\"")
        .replace("to = \"a\"", "to = \"c\"")
        .replace("cg = [0, 0, 1]", "cg = [0, 1]");
    let p = problems(&t);
    assert!(p.list.len() >= 3, "{p}");
    let s = p.to_string();
    assert!(
        s.contains("unknown parameter `m_b`") && s.contains("body `c`") && s.contains("3 entries"),
        "{s}"
    );
}

#[test]
fn the_value_rules_come_with_the_other_problems() {
    // an unknown name in one body and a negative constant damping in a mount: both at once,
    // not the second only after the first is fixed
    let t = BASE.replace("mass = 5", "mass = \"m_b\"").replace(
        "stiffness = [0, 0, \"2 * k\"]",
        "stiffness = [0, 0, \"2 * k\"]\ndamping = [0, -3, 0]",
    );
    let p = problems(&t);
    let s = p.to_string();
    assert_eq!(p.list.len(), 2, "{s}");
    assert!(
        s.contains("unknown parameter `m_b`") && s.contains("`damping[1]` must be >= 0, got -3"),
        "{s}"
    );
}

#[test]
fn an_entry_with_a_problem_brings_no_second_one_from_those_that_name_it() {
    // a parameter whose value is wrong is still declared: the stiffness that reads it is
    // neither an unknown name nor a non-finite value
    let t = BASE.replace("value = 1000.0", "value = \"heavy\"");
    let p = problems(&t);
    assert_eq!(p.list.len(), 1, "{p}");
    assert!(
        p.to_string()
            .contains("parameter `k`: `value` must be a number"),
        "{p}"
    );
    // a body with a wrong field is still defined for the mounts that name it
    let t = BASE.replace("cg = [0, 0, 2]", "cg = [0, 2]");
    let p = problems(&t);
    assert!(
        p.list.len() == 1 && p.to_string().contains("body `b`"),
        "{p}"
    );
    // bounds given but wrong are one problem, not also "study needs bounds"
    let t = BASE.replace(
        "value = 1000.0",
        "value = 1000.0\nbounds = [2000, 500]\nstudy = true",
    );
    let p = problems(&t);
    assert_eq!(p.list.len(), 1, "{p}");
    assert!(
        p.to_string().contains("must be finite with lower < upper"),
        "{p}"
    );
}

#[test]
fn reserved_and_bad_names() {
    let t = BASE.replace("name = \"b\"", "name = \"ground\"");
    let p = problems(&t).to_string();
    assert!(p.contains("`ground` is reserved"), "{p}");
    let t = BASE.replace("name = \"m1\"", "name = \"m 1\"");
    let p = problems(&t).to_string();
    assert!(p.contains("letters, digits and `_`"), "{p}");
}

#[test]
fn ends_and_inputs() {
    let t = BASE.replace("to = \"a\"", "to = \"b\"");
    assert!(problems(&t).to_string().contains("appears at both ends"));
    let t = BASE.replace(
        "from = \"a\"\nto = \"ground\"",
        "from = \"ground\"\nto = \"ground\"",
    );
    assert!(
        problems(&t)
            .to_string()
            .contains("both ends are the ground")
    );
    let t = BASE.replace(
        "stiffness = [0, 0, \"2 * k\"]",
        "stiffness = [0, 0, \"2 * k\"]\ninput = \"left\"",
    );
    assert!(
        problems(&t)
            .to_string()
            .contains("`input` needs a ground end")
    );
    let t = BASE.replace("to = \"ground\"", "to = \"ground\"\ninput = \"middle\"");
    let p = problems(&t).to_string();
    assert!(
        p.contains("`input` = \"middle\" is not one of left, right"),
        "{p}"
    );
}

#[test]
fn dofs_and_parameters() {
    let t = BASE.replace("dofs = [\"z\"]", "dofs = [\"z\", \"rotx\", \"z\"]");
    let p = problems(&t).to_string();
    assert!(
        p.contains("unknown DOF `rotx`") && p.contains("listed more than once"),
        "{p}"
    );
    let t = BASE.replace("value = 1000.0", "value = 1000.0\nbounds = [0, 10]");
    assert!(problems(&t).to_string().contains("outside its own bounds"));
    let t = BASE.replace("value = 1000.0", "value = \"2 * x\"");
    assert!(
        problems(&t)
            .to_string()
            .contains("may not refer to each other")
    );
    let t = BASE.replace(
        "quantity = \"stiffness\"",
        "quantity = \"stifness\"\nstudy = true",
    );
    let p = problems(&t).to_string();
    assert!(
        p.contains("did you mean `stiffness`?") && p.contains("`study = true` needs `bounds"),
        "{p}"
    );
}

#[test]
fn syntax_errors_have_a_position() {
    let p = problems("[[body]\nname = 1");
    assert_eq!(p.list.len(), 1);
    assert_eq!(p.list[0].at.map(|a| a.line), Some(1), "{p}");
    let p = read("{\"body\": [}", Format::Json, "sys.json").unwrap_err();
    assert!(p.to_string().starts_with("sys.json:1:"), "{p}");
    let p = read("{\"body\": [], \"body\": []}", Format::Json, "sys.json").unwrap_err();
    assert!(
        p.to_string().contains("key `body` is given more than once"),
        "{p}"
    );
}
