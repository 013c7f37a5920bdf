//! The short summaries on stdout that end the commands writing files: what was computed,
//! the headline numbers and where the files are.

use covib_doe::TrainedNet;
use covib_study::{ContributionStudy, StudyConfig, StudySamples};

use crate::outdir::{Committed, MANIFEST};
use crate::output::Table;

/// A size for people: bytes, kB, MB (powers of 1000).
pub fn size(bytes: u64) -> String {
    let b = bytes as f64;
    if b < 1e3 {
        format!("{bytes} B")
    } else if b < 1e6 {
        format!("{:.1} kB", b / 1e3)
    } else {
        format!("{:.1} MB", b / 1e6)
    }
}

/// The files of a finished run, what it replaced and what it kept.
pub fn files(done: &Committed) -> String {
    let mut t = Table::new(&["file", "size", "sha256"], &[false, true, false]);
    for f in &done.files {
        t.row(vec![
            f.name.clone(),
            size(f.bytes),
            f.sha256[..16].to_string(),
        ]);
    }
    t.row(vec![
        MANIFEST.to_string(),
        String::new(),
        "(this run's manifest)".into(),
    ]);
    let mut s = format!("files in {}:\n{}", done.dir.display(), t.render());
    if !done.replaced.is_empty() {
        s.push_str(&format!(
            "replaced the earlier run's {} file(s): {}\n",
            done.replaced.len(),
            done.replaced.join(", ")
        ));
    }
    if !done.kept.is_empty() {
        s.push_str(&format!(
            "kept {} {} covib did not write: {}\n",
            done.kept.len(),
            if done.kept.len() == 1 {
                "entry"
            } else {
                "entries"
            },
            done.kept.join(", ")
        ));
    }
    s
}

/// The summary of `covib study`.
pub fn study(
    samples: &StudySamples,
    config: &StudyConfig,
    fit: Option<(&ContributionStudy, &TrainedNet)>,
    done: &Committed,
) -> String {
    let mut s = format!(
        "covib study: {} Latin hypercube samples of the {} study variables, seed {}\n\n",
        samples.len(),
        samples.variables.len(),
        config.seed
    );
    let mut ranges = Table::new(&["response", "min", "max"], &[false, true, true]);
    for (k, name) in samples.responses.iter().enumerate() {
        let r = samples.response(k);
        let lo = r.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = r.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        ranges.row(vec![
            name.to_string(),
            covib_format::sig(lo, 6),
            covib_format::sig(hi, 6),
        ]);
    }
    s.push_str(&ranges.render());
    match fit {
        None => s.push_str("\n--skip-fit: no regression, no network\n"),
        Some((c, net)) => {
            let r2 = |q: &covib_doe::QuadraticSurface| {
                q.held_out().map_or_else(
                    || covib_format::sig(q.r_squared(), 6),
                    |h| covib_format::sig(h.r_squared, 6),
                )
            };
            let held: Vec<String> = c
                .labels
                .iter()
                .zip(&c.holdout)
                .map(|(l, q)| format!("{} for γ_{l}", r2(q)))
                .collect();
            s.push_str(&format!(
                "\ntop five contributions (quadratic regression on all samples; held-out R² of a \
                 fit on 80 %: {})\n",
                held.join(", ")
            ));
            let mut head = vec!["rank".to_string()];
            let mut numeric = vec![true];
            for l in &c.labels {
                head.push(format!("γ_{l}"));
                head.push("%".into());
                numeric.extend([false, true]);
            }
            let head_ref: Vec<&str> = head.iter().map(String::as_str).collect();
            let mut top = Table::new(&head_ref, &numeric);
            for rank in 1..=5.min(c.rows.len()) {
                let mut row = vec![rank.to_string()];
                for k in 0..c.labels.len() {
                    let r = c.rows.iter().find(|r| r.rank[k] == rank);
                    row.push(r.map_or(String::new(), |r| r.name.clone()));
                    row.push(r.map_or(String::new(), |r| format!("{:.2}", r.pct[k])));
                }
                top.row(row);
            }
            s.push_str(&top.render());
            let mse = net.test_mse().unwrap_or(&[]);
            let n = samples.subsystems();
            let (ins, outs) = samples.responses.split_at(n);
            let per: Vec<String> = outs
                .iter()
                .enumerate()
                .map(|(i, o)| {
                    format!(
                        "{} ({o})",
                        mse.get(i)
                            .map_or("n/a".to_string(), |x| covib_format::sig(*x, 4))
                    )
                })
                .collect();
            s.push_str(&format!(
                "\nnetwork {n}-10-{n} ({}) -> ({}): test MSE {} on the [0, 1] scale of each output\n",
                ins.join(", "),
                outs.join(", "),
                per.join(", ")
            ));
        }
    }
    s.push('\n');
    s.push_str(&files(done));
    s
}
