//! Sobol indices beside Table 2: the truck's variance-based total indices `ST` of `γ_cab`
//! and `γ_car` (covib-study's sensitivity, the same as `covib sensitivity`) against the
//! regression contributions of the design study, top ten by each, and the Spearman rank
//! correlation of the two rankings over all 55 study variables.
//!
//! Spearman's `ρ` is Pearson's correlation of the ranks (Spearman 1904); with no ties it
//! equals `1 − 6 Σ d_i² / (n (n² − 1))`, `d_i` the rank differences.

use anyhow::Result;
use covib_format::csv::{Cell, Csv};
use covib_format::{sig, stable_sig};
use covib_study::{Sensitivity, SensitivityConfig, sensitivity};

use crate::Settings;

/// The section's files and its Markdown.
pub struct SobolOut {
    /// `sobol_top10.csv` and `sobol_indices.csv`.
    pub files: Vec<(String, String)>,
    /// The report section (title, text and tables).
    pub markdown: String,
}

/// Ranks with ties averaged (1 = largest), as Spearman's coefficient needs them.
fn average_ranks(values: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&a, &b| values[b].total_cmp(&values[a]));
    let mut rank = vec![0.0; values.len()];
    let mut i = 0;
    while i < order.len() {
        let mut j = i;
        while j + 1 < order.len() && values[order[j + 1]] == values[order[i]] {
            j += 1;
        }
        // Positions i..=j (0-based) share the mean of ranks i + 1 ..= j + 1.
        let mean = (i + j) as f64 / 2.0 + 1.0;
        for &k in &order[i..=j] {
            rank[k] = mean;
        }
        i = j + 1;
    }
    rank
}

/// Spearman's rank correlation of `a` and `b` (the same length, at least 2).
pub fn spearman(a: &[f64], b: &[f64]) -> f64 {
    let (ra, rb) = (average_ranks(a), average_ranks(b));
    let n = ra.len() as f64;
    let (ma, mb) = (ra.iter().sum::<f64>() / n, rb.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in ra.iter().zip(&rb) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    sab / (saa * sbb).sqrt()
}

/// Indices of `values`, largest first (ties by index).
fn top(values: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&a, &b| values[b].total_cmp(&values[a]).then(a.cmp(&b)));
    order
}

/// Runs the truck's sensitivity study (base size `s.sobol_samples`, seed `s.seed`) and
/// compares it with `contributions`: per study variable (in file order) its regression
/// contribution to `γ_cab` and to `γ_car`, %.
pub fn run(s: &Settings, contributions: &[(String, [f64; 2])]) -> Result<SobolOut> {
    let truck = covib_vehicle::model();
    let config = SensitivityConfig::new(s.sobol_samples, s.seed);
    let sens = sensitivity(truck, &truck.parameters.baseline(), &config, &|_| {})?;
    compare(&sens, contributions)
}

fn compare(sens: &Sensitivity, contributions: &[(String, [f64; 2])]) -> Result<SobolOut> {
    anyhow::ensure!(
        contributions.len() == sens.parameters.len()
            && contributions
                .iter()
                .zip(&sens.parameters)
                .all(|(c, p)| &c.0 == p),
        "the contributions and the Sobol indices are over different variables"
    );
    let mut top10 = Csv::new(&[
        "output",
        "rank",
        "parameter_by_st",
        "ST",
        "ST_conf",
        "S1",
        "parameter_by_contribution",
        "contribution_pct",
    ]);
    let mut all = Csv::new(&["output", "parameter", "S1", "S1_conf", "ST", "ST_conf"]);
    let mut md = String::from("## Sobol indices beside Table 2 (variance-based sensitivity)\n\n");
    md.push_str(&format!(
        "Total indices `ST` (Jansen 1999) and first-order `S1` (Saltelli et al. 2010) of \
         γ_cab and γ_car over the 55 study variables, each uniform on its bounds: the \
         Saltelli design on a scrambled Sobol' sequence of base size N = {n} ({evals} coupling \
         analyses, seed {seed}; the same as `covib sensitivity --samples {n} --seed {seed}`), \
         95 % half-widths from {res} bootstrap resamples. Beside them the top ten by the \
         regression contribution of the study above (single variables, not pairs). Spearman's \
         ρ compares the two rankings over all 55 variables. Data: \
         [sobol_top10.csv](figures/sobol_top10.csv), all indices: \
         [sobol_indices.csv](figures/sobol_indices.csv).\n\n",
        n = sens.config.samples,
        evals = sens.evaluations(),
        seed = sens.config.seed,
        res = sens.config.resamples,
    ));
    for (k, name) in ["gamma_cab", "gamma_car"].iter().enumerate() {
        let o = sens
            .outputs
            .iter()
            .position(|x| x == name)
            .ok_or_else(|| anyhow::anyhow!("the truck has no output {name}"))?;
        let ix = &sens.indices[o];
        let c: Vec<f64> = contributions.iter().map(|c| c.1[k]).collect();
        let rho = spearman(&ix.st, &c);
        let (by_st, by_c) = (top(&ix.st), top(&c));
        let label = if k == 0 { "γ_cab" } else { "γ_car" };
        let shared = by_st[..10]
            .iter()
            .filter(|i| by_c[..10].contains(i))
            .count();
        md.push_str(&format!(
            "**{label}**: Spearman ρ(ST, contribution) = {} over 55 variables; {shared} of the \
             ten are in both top tens; Σ S1 = {}.\n\n",
            sig(rho, 3),
            sig(ix.s1.iter().sum::<f64>(), 3)
        ));
        md.push_str("| rank | by ST | ST ± 95 % | S1 | by contribution | contribution |\n");
        md.push_str("|---|---|---|---|---|---|\n");
        for r in 0..10 {
            let (i, j) = (by_st[r], by_c[r]);
            md.push_str(&format!(
                "| {} | {} | {} ± {} | {} | {} | {} % |\n",
                r + 1,
                sens.parameters[i],
                sig(ix.st[i], 3),
                sig(ix.st_conf[i], 2),
                sig(ix.s1[i], 3),
                sens.parameters[j],
                sig(c[j], 3)
            ));
            top10.row(&[
                Cell::Text(name),
                Cell::Num((r + 1) as f64),
                Cell::Text(&sens.parameters[i]),
                Cell::Text(&stable_sig(ix.st[i], 6)),
                Cell::Text(&stable_sig(ix.st_conf[i], 6)),
                Cell::Text(&stable_sig(ix.s1[i], 6)),
                Cell::Text(&sens.parameters[j]),
                Cell::Text(&stable_sig(c[j], 6)),
            ]);
        }
        md.push('\n');
    }
    for (o, ix) in sens.outputs.iter().zip(&sens.indices) {
        for (i, p) in sens.parameters.iter().enumerate() {
            all.row(&[
                Cell::Text(o),
                Cell::Text(p),
                Cell::Text(&stable_sig(ix.s1[i], 6)),
                Cell::Text(&stable_sig(ix.s1_conf[i], 6)),
                Cell::Text(&stable_sig(ix.st[i], 6)),
                Cell::Text(&stable_sig(ix.st_conf[i], 6)),
            ]);
        }
    }
    Ok(SobolOut {
        files: vec![
            ("sobol_top10.csv".into(), top10.finish()),
            ("sobol_indices.csv".into(), all.finish()),
        ],
        markdown: md,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Wikipedia's "Spearman's rank correlation coefficient" worked example (IQ against
    /// hours of TV per week, ten people, no ties): Σ d² = 194, ρ = 1 − 6·194 / (10·99)
    /// = −29/165 ≈ −0.175 757 6.
    #[test]
    fn spearman_matches_the_textbook_example() {
        let iq = [
            106.0, 100.0, 86.0, 101.0, 99.0, 103.0, 97.0, 113.0, 112.0, 110.0,
        ];
        let tv = [7.0, 27.0, 2.0, 50.0, 28.0, 29.0, 20.0, 12.0, 6.0, 17.0];
        assert!((spearman(&iq, &tv) + 29.0 / 165.0).abs() < 1e-12);
    }

    /// Ties share the mean rank; a monotone map gives ρ = 1, a reversing one −1.
    #[test]
    fn ties_average_and_monotone_maps_are_exact() {
        assert_eq!(average_ranks(&[3.0, 1.0, 3.0, 2.0]), [1.5, 4.0, 1.5, 3.0]);
        let a = [0.3, 0.1, 0.9, 0.5];
        let b: Vec<f64> = a.iter().map(|x: &f64| x.exp()).collect();
        let c: Vec<f64> = a.iter().map(|x| -x * x * x).collect();
        assert!((spearman(&a, &b) - 1.0).abs() < 1e-15);
        assert!((spearman(&a, &c) + 1.0).abs() < 1e-15);
    }
}
