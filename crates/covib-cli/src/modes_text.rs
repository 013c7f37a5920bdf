//! How modes are described for people and programs: dominant motions, the energy grid of the
//! normal modes, mode tables and their JSON.

use covib_coupling::Mode;
use covib_system::{NormalMode, complex_energy_shares};
use nalgebra::DMatrix;

use crate::output::Table;

/// The word for a DOF's motion: `x` fore-aft, `y` lateral, `z` bounce, `rx` roll, `ry`
/// pitch, `rz` yaw.
pub fn motion(dof: &str) -> &'static str {
    match dof {
        "x" => "fore-aft",
        "y" => "lateral",
        "z" => "bounce",
        "rx" => "roll",
        "ry" => "pitch",
        "rz" => "yaw",
        _ => "motion",
    }
}

/// `(body, dof)` of a coordinate label `body.dof`.
pub fn split(label: &str) -> (&str, &str) {
    label.rsplit_once('.').unwrap_or((label, ""))
}

/// The coordinates with the largest kinetic-energy share of a (complex) mode shape over the
/// coordinates `labels` with mass matrix `m`, and that share (0..1): the first of them, then
/// any that tie with it (see [`tied`]), in coordinate order.
pub fn dominant<'a>(m: &DMatrix<f64>, labels: &'a [String], mode: &Mode) -> (Vec<&'a str>, f64) {
    let e = complex_energy_shares(m, &mode.shape);
    let top = tied(&e);
    let share = top.first().map_or(0.0, |&j| e[j]);
    let names = top
        .iter()
        .map(|&j| labels.get(j).map_or("", String::as_str))
        .collect();
    (names, share)
}

/// The JSON of a mode of a first-order form (`D_coupled`, or the whole system's).
pub fn mode_json(m: &DMatrix<f64>, labels: &[String], mode: &Mode) -> serde_json::Value {
    let mut v = serde_json::json!({
        "frequency_hz": mode.frequency_hz,
        "damping_ratio": mode.damping_ratio,
        "oscillatory": mode.oscillatory,
        "eigenvalue": { "re": mode.eigenvalue.re, "im": mode.eigenvalue.im },
    });
    let (top, share) = dominant(m, labels, mode);
    let (body, dof) = split(top.first().copied().unwrap_or(""));
    v["dominant"] = serde_json::json!({
        "body": body,
        "dof": dof,
        "motion": motion(dof),
        "kinetic_energy_share": share,
    });
    if let Some(tc) = mode.time_constant {
        v["time_constant_s"] = serde_json::json!(tc);
    }
    v
}

/// A table of modes of a first-order form: frequency, damping, kind, time constant and the
/// dominant motion.
pub fn mode_table(m: &DMatrix<f64>, labels: &[String], modes: &[Mode]) -> String {
    let mut t = Table::new(
        &[
            "mode",
            "frequency Hz",
            "damping ratio",
            "kind",
            "time constant s",
            "dominant motion (kinetic energy share)",
        ],
        &[true, true, true, false, true, false],
    );
    for (i, mode) in modes.iter().enumerate() {
        let (top, share) = dominant(m, labels, mode);
        let motions: Vec<String> = top
            .iter()
            .map(|l| {
                let (body, dof) = split(l);
                format!("{body} {}", motion(dof))
            })
            .collect();
        let each = if top.len() > 1 { " each" } else { "" };
        t.row(vec![
            (i + 1).to_string(),
            covib_format::sig(mode.frequency_hz, 4),
            covib_format::sig(mode.damping_ratio, 3),
            if mode.oscillatory {
                "oscillatory"
            } else {
                "overdamped (real)"
            }
            .into(),
            mode.time_constant
                .map_or(String::new(), |t| covib_format::sig(t, 3)),
            format!("{} ({:.0} %{each})", motions.join(", "), 100.0 * share),
        ]);
    }
    t.render()
}

/// The index of the largest entry; of entries that tie (see [`tied`]), the first.
pub fn argmax(v: &[f64]) -> usize {
    tied(v).first().copied().unwrap_or(0)
}

/// The indices of the entries equal to the largest up to rounding (within `1e-9` of it,
/// relatively), in order. A mode that two symmetric coordinates share equally (the tandem
/// axles of a truck bouncing in opposition) gives both, so the dominant coordinate does not
/// hang on the last bit of a computed share.
pub fn tied(v: &[f64]) -> Vec<usize> {
    let max = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let floor = max - 1e-9 * max.abs();
    (0..v.len()).filter(|&j| v[j] >= floor).collect()
}

/// The normal modes' kinetic-energy distribution as a compact grid: one row per mode, one
/// column per DOF grouped under its body, percentages to 0.1, `.` below 0.05 %, the dominant
/// DOF of each mode marked `*` (each of them where two tie, see [`tied`]).
pub fn energy_grid(labels: &[String], modes: &[NormalMode]) -> String {
    const W: usize = 6;
    // Groups of consecutive coordinates of one body.
    let mut groups: Vec<(&str, Vec<&str>)> = Vec::new();
    for l in labels {
        let (body, dof) = split(l);
        match groups.last_mut() {
            Some((b, dofs)) if *b == body => dofs.push(dof),
            _ => groups.push((body, vec![dof])),
        }
    }
    let lead = format!("{:>4}  {:>8}", "mode", "f Hz");
    let mut head1 = format!("{:w$}", "", w = lead.chars().count());
    let mut head2 = lead.clone();
    for (body, dofs) in &groups {
        let width = dofs.len() * (W + 1);
        let name: String = body.chars().take(width - 1).collect();
        head1.push_str(&format!(" |{name:<width$}", width = width));
        head2.push_str(" |");
        for d in dofs {
            head2.push_str(&format!("{d:>W$} "));
        }
    }
    let mut out = String::new();
    out.push_str(head1.trim_end());
    out.push('\n');
    out.push_str(head2.trim_end());
    out.push('\n');
    for (j, mode) in modes.iter().enumerate() {
        let top = tied(&mode.energy_pct);
        let mut line = format!(
            "{:>4}  {:>8}",
            j + 1,
            covib_format::sig(mode.frequency_hz, 4)
        );
        let mut k = 0;
        for (_, dofs) in &groups {
            line.push_str(" |");
            for _ in dofs {
                let e = mode.energy_pct[k];
                let cell = if e.abs() < 0.05 {
                    ".".to_string()
                } else {
                    format!("{e:.1}")
                };
                let cell = if top.contains(&k) {
                    format!("*{cell}")
                } else {
                    cell
                };
                line.push_str(&format!("{cell:>W$} "));
                k += 1;
            }
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Shares equal up to rounding tie, whichever carries the larger last bit; the first
    /// of them is the dominant one. A real difference does not tie.
    #[test]
    fn ties_are_rounding_level_and_the_first_wins() {
        let half = 0.5f64;
        let up = f64::from_bits(half.to_bits() + 3);
        assert_eq!(tied(&[0.1, half, up]), vec![1, 2]);
        assert_eq!(argmax(&[0.1, half, up]), 1);
        assert_eq!(argmax(&[0.1, up, half]), 1);
        assert_eq!(tied(&[0.5, 0.5 + 1e-6, 0.1]), vec![1]);
        assert_eq!(argmax(&[]), 0);
        assert_eq!(argmax(&[f64::NAN, 2.0]), 1);
    }
}
