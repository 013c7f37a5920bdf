//! `covib check FILE`: validates a system file and prints what it holds.

use std::path::PathBuf;

use covib_system::{EndDef, InertiaDef, SystemModel};

use crate::output::{self, Table};
use crate::read_dof_names;

/// Arguments of `covib check`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The system description file (.toml or .json).
    #[arg(value_name = "FILE")]
    file: PathBuf,
}

fn end(m: &SystemModel, e: &EndDef) -> String {
    match e {
        EndDef::Ground => "ground".into(),
        EndDef::Body(b) => m.bodies[*b].name.clone(),
        EndDef::Lever(parts) => {
            let p: Vec<String> = parts
                .iter()
                .map(|(b, w)| {
                    let w = w
                        .expr
                        .as_constant()
                        .map_or_else(|| w.expr.text().to_string(), |v| covib_format::sig(v, 4));
                    format!("{} × {w}", m.bodies[*b].name)
                })
                .collect();
            format!("lever({})", p.join(" + "))
        }
    }
}

/// Runs `covib check`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let m = crate::system::read_system(&args.file)?;
    let values = m.parameters.baseline();
    let ev = m.evaluate(&values)?;
    let ndof: usize = m.bodies.iter().map(|b| b.dofs.len()).sum();
    let mut out = format!(
        "{}: valid{}\n{} bodies ({ndof} DOFs), {} mounts ({} with a road input), {} response \
         points, {} parameters ({} studied)\n",
        m.origin,
        m.name.as_ref().map_or(String::new(), |n| format!(" ({n})")),
        m.bodies.len(),
        m.mounts.len(),
        m.mounts.iter().filter(|x| x.input.is_some()).count(),
        m.points.len(),
        m.parameters.len(),
        m.parameters.study().len(),
    );
    let mut b = Table::new(
        &["body", "DOFs", "mass kg", "CoG x, y, z (m)", "inertia"],
        &[false, false, true, false, false],
    );
    for (def, v) in m.bodies.iter().zip(&ev.bodies) {
        b.row(vec![
            def.name.clone(),
            read_dof_names(&def.dofs),
            covib_format::sig(v.mass, 6),
            v.cg.iter()
                .map(|x| covib_format::sig(*x, 4))
                .collect::<Vec<_>>()
                .join(", "),
            match def.inertia {
                InertiaDef::Principal(_) => "principal".into(),
                InertiaDef::Tensor(_) => "full tensor".into(),
                InertiaDef::None => "none (no rotation kept)".into(),
            },
        ]);
    }
    out.push_str(&format!("\n{}", b.render()));
    let three = |x: &nalgebra::Vector3<f64>| {
        x.iter()
            .map(|x| covib_format::sig(*x, 4))
            .collect::<Vec<_>>()
            .join(", ")
    };
    // where each mount is and how its axes turn, then its rates along those axes
    let mut t = Table::new(
        &[
            "mount",
            "from",
            "to",
            "at x, y, z (m)",
            "axes ψ, θ, φ (deg, z-x-z)",
            "input",
        ],
        &[false; 6],
    );
    let mut r = Table::new(
        &["mount", "k u, v, w (N/m)", "c u, v, w (N s/m)"],
        &[false; 3],
    );
    for (def, v) in m.mounts.iter().zip(&ev.mounts) {
        t.row(vec![
            def.name.clone(),
            end(&m, &def.from),
            end(&m, &def.to),
            three(&v.at),
            if v.euler_deg == nalgebra::Vector3::zeros() {
                "global".into()
            } else {
                three(&v.euler_deg)
            },
            def.input
                .map_or(String::new(), |i| format!("{i:?}").to_lowercase()),
        ]);
        r.row(vec![
            def.name.clone(),
            three(&v.stiffness),
            three(&v.damping),
        ]);
    }
    out.push_str(&format!("\n{}", t.render()));
    out.push_str(&format!("\n{}", r.render()));
    if !m.points.is_empty() {
        let mut p = Table::new(&["point", "body", "at x, y, z (m)"], &[false, false, false]);
        for (def, at) in m.points.iter().zip(&ev.points) {
            p.row(vec![
                def.name.clone(),
                m.bodies[def.body].name.clone(),
                three(at),
            ]);
        }
        out.push_str(&format!("\n{}", p.render()));
    }
    match &m.coupling {
        Some(c) => {
            out.push_str(&format!("\ncoupling: base {}", c.base_name));
            for s in &c.subsystems {
                let names: Vec<&str> = s
                    .bodies
                    .iter()
                    .map(|&b| m.bodies[b].name.as_str())
                    .collect();
                out.push_str(&format!(
                    "; subsystem {} (label {}) = [{}]",
                    s.name,
                    s.label,
                    names.join(", ")
                ));
            }
            let held: Vec<&str> = (0..m.bodies.len())
                .filter(|b| !c.bodies().contains(b))
                .map(|b| m.bodies[b].name.as_str())
                .collect();
            if !held.is_empty() {
                out.push_str(&format!(
                    "; held for the coupling analysis: {}",
                    held.join(", ")
                ));
            }
            out.push('\n');
        }
        None => out.push_str("\nno [coupling] section: analyze reports modes and statics only\n"),
    }
    let mut p = Table::new(
        &["parameter", "value", "unit", "bounds", "study", "meaning"],
        &[false, true, false, false, false, false],
    );
    for q in m.parameters.list() {
        p.row(vec![
            q.name.clone(),
            covib_format::sig(q.value, 6),
            q.unit.clone(),
            q.bounds.map_or(String::new(), |[lo, hi]| {
                format!(
                    "{} .. {}",
                    covib_format::sig(lo, 6),
                    covib_format::sig(hi, 6)
                )
            }),
            if q.study { "yes".into() } else { String::new() },
            q.meaning.clone(),
        ]);
    }
    out.push_str(&format!("\n{}", p.render()));
    output::emit(&out)
}
