//! `covib analyze`: everything every system gets (docs/SYSTEM.md "Outputs"): the normal
//! modes with their energy distribution, the damped modes, the static state under gravity,
//! and with a `[coupling]` section the coupling and attenuation coefficients and the modes of
//! `D_coupled`.

use covib_coupling::CouplingError;
use covib_system::{Analysis, CouplingAnalysis};

use crate::modes_text::{self, argmax, energy_grid, mode_json, mode_table};
use crate::output::{self, Format, Table};
use crate::system::{Loaded, SystemArgs};

/// Arguments of `covib analyze`.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    system: SystemArgs,
    /// Output format.
    #[arg(long, value_parser = output::formats(&[Format::Table, Format::Json]), default_value = "table")]
    format: Format,
}

/// Runs `covib analyze`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let loaded = args.system.load()?;
    let a = loaded
        .model
        .analyze(&loaded.values)
        .map_err(|e| loaded.explain(e))?;
    if let Some(c) = &a.coupling
        && let Err(e) = &c.lambda
    {
        output::warn(&unstable_warning(e, &loaded));
    }
    let text = match args.format {
        Format::Json => output::json(&json(&loaded, &a)),
        _ => table(&loaded, &a),
    };
    output::emit(&text)
}

/// Why λ is missing, in the user's terms: the eigenvalue, and the values `--config` moved.
fn unstable_warning(e: &CouplingError, loaded: &Loaded) -> String {
    let moved = loaded
        .changed_text()
        .map_or(String::new(), |c| format!(" (with {c} from --config)"));
    format!(
        "the attenuation coefficients λ do not exist for this system{moved}: {e}; λ needs a \
         coupling set whose motions all decay (every mount set damped); everything else is \
         reported"
    )
}

fn coupling_json(
    c: &CouplingAnalysis,
) -> (serde_json::Value, serde_json::Value, serde_json::Value) {
    let gamma: serde_json::Map<String, serde_json::Value> = c
        .names
        .iter()
        .zip(&c.gamma)
        .map(|(n, g)| (n.clone(), serde_json::json!(g)))
        .collect();
    let lambda: serde_json::Map<String, serde_json::Value> = c
        .names
        .iter()
        .enumerate()
        .map(|(i, n)| {
            let v = c.lambda.as_ref().ok().map(|l| l[i]);
            (n.clone(), serde_json::json!(v))
        })
        .collect();
    let modes: Vec<serde_json::Value> = c
        .modes
        .iter()
        .map(|m| mode_json(&c.mass, &c.coordinates, m))
        .collect();
    (gamma.into(), lambda.into(), modes.into())
}

fn json(loaded: &Loaded, a: &Analysis) -> serde_json::Value {
    let mut v = serde_json::json!({
        "system": { "name": loaded.model.name, "file": loaded.model.origin },
        "parameters": loaded.parameters_json(),
    });
    if let Some(c) = &a.coupling {
        let (g, l, m) = coupling_json(c);
        v["coupling"] = g;
        v["attenuation"] = l;
        v["modes"] = m;
    }
    let normal: Vec<serde_json::Value> = a
        .normal_modes
        .iter()
        .map(|m| {
            let energy: serde_json::Map<String, serde_json::Value> = a
                .coordinates
                .iter()
                .zip(&m.energy_pct)
                .map(|(k, e)| (k.clone(), serde_json::json!(e)))
                .collect();
            serde_json::json!({
                "frequency_hz": m.frequency_hz,
                "energy_pct": energy,
                "dominant": a.coordinates[argmax(&m.energy_pct)],
            })
        })
        .collect();
    v["normal_modes"] = normal.into();
    let mass = whole_mass(loaded, a);
    let damped: Vec<serde_json::Value> = a
        .damped_modes
        .iter()
        .map(|m| mode_json(&mass, &a.coordinates, m))
        .collect();
    v["damped_modes"] = damped.into();
    let displacement: serde_json::Map<String, serde_json::Value> = a
        .coordinates
        .iter()
        .zip(a.statics.displacement.iter())
        .map(|(k, q)| (k.clone(), serde_json::json!(q)))
        .collect();
    let mounts: serde_json::Map<String, serde_json::Value> = loaded
        .model
        .mounts
        .iter()
        .zip(&a.statics.mounts)
        .map(|(m, l)| {
            (
                m.name.clone(),
                serde_json::json!({ "deformation_m": l.deformation_m, "force_n": l.force_n }),
            )
        })
        .collect();
    v["static"] = serde_json::json!({
        "gravity_m_s2": covib_system::GRAVITY,
        "displacement": displacement,
        "mounts": mounts,
    });
    v
}

/// The whole system's mass matrix, for the energy shares of its damped modes.
fn whole_mass(loaded: &Loaded, _a: &Analysis) -> nalgebra::DMatrix<f64> {
    let m = &loaded.model;
    m.evaluate(&loaded.values)
        .ok()
        .and_then(|ev| m.mount_system(&ev).ok())
        .and_then(|s| s.assemble().ok())
        .map_or_else(|| nalgebra::DMatrix::zeros(0, 0), |asm| asm.m)
}

fn table(loaded: &Loaded, a: &Analysis) -> String {
    let mut out = format!("covib analyze: {}\n", loaded.source());
    if let Some(changed) = loaded.changed_text() {
        out.push_str(&format!("with --config: {changed}\n"));
    }
    if let Some(c) = &loaded.model.coupling
        && let Some(ca) = &a.coupling
    {
        out.push_str(
            "\nγ = ‖A_i‖_F / ‖D_coupled‖_F (eq 26); λ = ‖H(D_coupled)‖₂ / ‖H(D_coupled − A_i)‖₂ \
             (eq 28)\n\n",
        );
        let mut coef = Table::new(
            &["subsystem", "coupling γ", "attenuation λ"],
            &[false, true, true],
        );
        for (i, name) in ca.names.iter().enumerate() {
            coef.row(vec![
                format!("{}-{name}", c.base_name),
                covib_format::sig(ca.gamma[i], 5),
                ca.lambda
                    .as_ref()
                    .map_or("undefined".into(), |l| covib_format::sig(l[i], 6)),
            ]);
        }
        out.push_str(&coef.render());
        out.push_str(&format!(
            "\nmodes of D_coupled ({} oscillatory pairs, {} real eigenvalues)\n\n{}",
            ca.modes.iter().filter(|m| m.oscillatory).count(),
            ca.modes.iter().filter(|m| !m.oscillatory).count(),
            mode_table(&ca.mass, &ca.coordinates, &ca.modes)
        ));
    }
    out.push_str(&format!(
        "\nnormal modes of the whole system (undamped, K φ = ω² M φ, nothing held): kinetic \
         energy by DOF, %; * marks each mode's dominant DOF, . is below 0.05 %\n\n{}",
        energy_grid(&a.coordinates, &a.normal_modes)
    ));
    let mass = whole_mass(loaded, a);
    out.push_str(&format!(
        "\ndamped modes of the whole system ({} oscillatory pairs, {} real eigenvalues)\n\n{}",
        a.damped_modes.iter().filter(|m| m.oscillatory).count(),
        a.damped_modes.iter().filter(|m| !m.oscillatory).count(),
        mode_table(&mass, &a.coordinates, &a.damped_modes)
    ));
    out.push_str(&statics_table(loaded, a));
    out
}

/// Round-off of a value that symmetry makes zero prints as 0 in the statics tables: `v`,
/// or 0 where it is below 1e-12 of `largest`, the largest magnitude of its table.
fn without_round_off(v: f64, largest: f64) -> f64 {
    if v.abs() <= 1e-12 * largest { 0.0 } else { v }
}

fn statics_table(loaded: &Loaded, a: &Analysis) -> String {
    let mut q = Table::new(&["coordinate", "deflection"], &[false, true]);
    let largest_deflection = a.statics.displacement.amax();
    for (k, v) in a.coordinates.iter().zip(a.statics.displacement.iter()) {
        let v = without_round_off(*v, largest_deflection);
        let (_, dof) = modes_text::split(k);
        let cell = if dof.starts_with('r') {
            format!("{} mrad", covib_format::sig(1e3 * v, 4))
        } else {
            format!("{} mm", covib_format::sig(1e3 * v, 4))
        };
        q.row(vec![k.clone(), cell]);
    }
    let mut m = Table::new(
        &["mount", "deformation u, v, w (mm)", "force u, v, w (N)"],
        &[false, true, true],
    );
    // the same for a mount's component along an axis across the load
    let largest = |f: fn(&covib_system::MountLoad) -> &[f64; 3]| {
        a.statics
            .mounts
            .iter()
            .flat_map(|l| f(l).iter())
            .fold(0.0f64, |m, x| m.max(x.abs()))
    };
    let (largest_deformation, largest_force) =
        (largest(|l| &l.deformation_m), largest(|l| &l.force_n));
    let three = |v: &[f64; 3], scale: f64, largest: f64| {
        v.iter()
            .map(|x| covib_format::sig(scale * without_round_off(*x, largest), 4))
            .collect::<Vec<_>>()
            .join(", ")
    };
    for (def, l) in loaded.model.mounts.iter().zip(&a.statics.mounts) {
        m.row(vec![
            def.name.clone(),
            three(&l.deformation_m, 1e3, largest_deformation),
            three(&l.force_n, 1.0, largest_force),
        ]);
    }
    format!(
        "\nstatic state under gravity (g = {} m/s² along −z on every body that keeps z)\n\n{}\n\
         mount deformation and force along the mount's own axes (u, v, w); negative = compression\n\n{}",
        covib_system::GRAVITY,
        q.render(),
        m.render()
    )
}
