//! Table 1 of the paper, from the truck's system file: every parameter with its meaning,
//! unit, baseline and ±10 % study range, and whether it is a Table 1 design variable, an
//! assumed value of the coupling model or an assumed value of the ride model.

use covib_system::Role;
use covib_vehicle::registry;

use covib_format::csv::{Cell, Csv};
use covib_format::stable;

/// `table1.csv`: `name,meaning,unit,baseline,lower,upper,role,study`. Lower and upper are
/// the ±10 % range for the 55 study variables and empty otherwise.
pub fn csv() -> String {
    let mut c = Csv::new(&[
        "name", "meaning", "unit", "baseline", "lower", "upper", "role", "study",
    ]);
    for s in registry::all().iter() {
        let (lo, hi) = if s.study {
            (stable(s.lower()), stable(s.upper()))
        } else {
            (String::new(), String::new())
        };
        c.row(&[
            Cell::Text(&s.name),
            Cell::Text(&s.meaning),
            Cell::Text(&s.unit),
            Cell::Num(s.value),
            Cell::Text(&lo),
            Cell::Text(&hi),
            Cell::Text(role(s)),
            Cell::Text(if s.study { "yes" } else { "no" }),
        ]);
    }
    c.finish()
}

/// `table1.md`: the same as a Markdown table, with a generated-file header.
pub fn markdown(header: &str) -> String {
    let mut m = String::new();
    m.push_str(header);
    m.push_str("# Table 1: design variables and assumed values\n\n");
    m.push_str(
        "From the truck's system file (`examples/systems/truck.toml`, its `[parameters]`). Role `design`: one of the \
         paper's 52 Table 1 variables (baseline = midpoint of its ±10 % range); `assumed`: \
         used by the coupling model but not given by the paper (the chassis mass and inertias \
         are study variables too: 55 in all); `ride-assumed`: used only by the 15-DOF ride \
         model.\n\n",
    );
    m.push_str("| name | meaning | unit | baseline | range (±10 %) | role |\n");
    m.push_str("|---|---|---|---|---|---|\n");
    for s in registry::all().iter() {
        let range = if s.study {
            format!("{} - {}", stable(s.lower()), stable(s.upper()))
        } else {
            "-".into()
        };
        m.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} |\n",
            s.name,
            s.meaning,
            s.unit,
            stable(s.value),
            range,
            role(s)
        ));
    }
    let n = |r: Role| registry::all().iter().filter(|s| s.role == Some(r)).count();
    m.push_str(&format!(
        "\n{} design variables, {} assumed (coupling model), {} assumed (ride model); {} study \
         variables.\n",
        n(Role::Design),
        n(Role::Assumed),
        n(Role::RideAssumed),
        registry::all().iter().filter(|s| s.study).count()
    ));
    m
}

fn role(s: &covib_system::Parameter) -> &'static str {
    s.role.map_or("-", Role::label)
}
