//! `REPRODUCTION.md`.

use crate::choices::CHOICES;
use crate::verdict::Row;
use crate::{GENERATED, Settings};

fn cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

/// The report.
pub fn markdown(
    s: &Settings,
    rows: &[Row],
    files: &[(String, String)],
    study: &str,
    sobol: &str,
    ride: &str,
) -> String {
    let mut m = String::new();
    m.push_str(GENERATED);
    m.push_str("# Reproduction of Zhang, Guo, Lin & Wang (2015)\n\n");
    if s.quick {
        m.push_str(
            "> **Quick run** (`--quick`): fewer samples and shorter simulations than the full \
             run; its numbers are a smoke test, not the reproduction.\n\n",
        );
    }
    m.push_str(&format!(
        "Run: design study with {} Latin hypercube samples over the 55 study variables, seed \
         {} (the network: 90 % for training and validation, 10 % test); road seed {}, {} s simulated per speed after \
         settling; sweeps of ±10 % in 21 steps. Figures and data: `docs/figures/` (links below \
         are relative to `docs/`).\n\n",
        s.samples, s.seed, s.road_seed, s.ride_duration_s
    ));
    m.push_str("## Verdicts\n\n");
    m.push_str(
        "*matches*: every direction the paper states holds and every magnitude is within a \
         factor of 1.5 (a bound \"< x %\" counts up to 1.5 x); *sign only*: every direction \
         holds, some magnitude is off by more; *differs*: some stated direction or ordering \
         fails; *not reproducible*: cannot be checked (reason given). Percentages of the \
         sweeps are the change over the whole ±10 % range (a 20 % span), \
         Δ = 100 (γ(1.1 x₀) − γ(0.9 x₀)) / γ(x₀), as the paper's.\n\n",
    );
    let mut counts: Vec<(&str, usize)> = Vec::new();
    for r in rows {
        let k = r.verdict.short();
        match counts.iter_mut().find(|c| c.0 == k) {
            Some(c) => c.1 += 1,
            None => counts.push((k, 1)),
        }
    }
    m.push_str("Summary: ");
    m.push_str(
        &counts
            .iter()
            .map(|(k, n)| format!("{n} {k}"))
            .collect::<Vec<_>>()
            .join(", "),
    );
    m.push_str(&format!(" ({} rows).\n\n", rows.len()));

    m.push_str("## Tables and figures\n\n");
    m.push_str("| the paper | ours | data |\n|---|---|---|\n");
    m.push_str(
        "| Table 1 (design variables) | [table1.md](figures/table1.md): every registered \
         parameter with meaning, unit, baseline, ±10 % range and role | \
         [table1.csv](figures/table1.csv) |\n",
    );
    m.push_str(
        "| Figs 2-3 (the truck and its model) | one plan view, [fig02_03.svg](figures/fig02_03.svg), \
         drawn from the parameters: bodies, CoGs, every mount and suspension (every element is \
         vertical, so the plan carries all of the model's geometry; body outlines are boxes \
         around their mounts) | [fig02_03.csv](figures/fig02_03.csv) |\n",
    );
    m.push_str(
        "| Fig 4 (carriage floor acceleration) | [fig04.svg](figures/fig04.svg): RMS at 40-80 \
         km/h, time and frequency domain, and the PSD at each speed | \
         [fig04.csv](figures/fig04.csv), [fig04_psd.csv](figures/fig04_psd.csv) |\n",
    );
    for f in 5..=14 {
        m.push_str(&format!(
            "| Fig {f} | [fig{f:02}.svg](figures/fig{f:02}.svg): ±10 % one-at-a-time sweeps, (a) \
             γ_cab, (b) γ_car | [fig{f:02}.csv](figures/fig{f:02}.csv) |\n"
        ));
    }
    m.push_str(
        "| Table 2 (top-ten contributions) | the rows below | [table2.csv](figures/table2.csv), \
         all 55: [contributions.csv](figures/contributions.csv) |\n",
    );
    m.push_str(
        "| Fig 15 (network λ over γ) | [fig15.svg](figures/fig15.svg): heat maps with samples | \
         [fig15_grid.csv](figures/fig15_grid.csv), \
         [fig15_samples.csv](figures/fig15_samples.csv) |\n",
    );
    m.push_str(
        "| Fig 15 / N4 (the trade-off) | [fig15_pareto.svg](figures/fig15_pareto.svg): the \
         NSGA-II front of λ_cab against λ_car, both minimized | \
         [fig15_pareto.csv](figures/fig15_pareto.csv) |\n",
    );
    m.push_str(
        "| Table 2 beside Sobol indices | the section after Table 2: top ten by ST against \
         top ten by contribution | [sobol_top10.csv](figures/sobol_top10.csv), \
         [sobol_indices.csv](figures/sobol_indices.csv) |\n\n",
    );

    let section = |m: &mut String, title: &str, intro: &str, pred: &dyn Fn(&Row) -> bool| {
        m.push_str(&format!("## {title}\n\n"));
        m.push_str(intro);
        m.push_str("| id | paper's figure | the paper | ours | verdict | note |\n");
        m.push_str("|---|---|---|---|---|---|\n");
        for r in rows.iter().filter(|r| pred(r)) {
            m.push_str(&format!(
                "| {} | {} | {} | {} | {} | {} |\n",
                r.id,
                cell(&r.figure),
                cell(&r.paper),
                cell(&r.ours),
                r.verdict,
                cell(&r.note)
            ));
        }
        m.push('\n');
    };
    section(
        &mut m,
        "Coupling coefficients (§4.5-4.7, Figs 5-14)",
        "",
        &|r| r.id.starts_with('C'),
    );
    section(&mut m, "Contributions (§4.4, Table 2)", study, &|r| {
        r.id.starts_with("T2")
    });
    m.push_str(sobol);
    section(
        &mut m,
        "Attenuation and the neural network (§4.8, Fig 15)",
        "",
        &|r| r.id.starts_with('N'),
    );
    section(&mut m, "Time response (§4.1, Fig 4)", ride, &|r| {
        r.id == "T1"
    });

    m.push_str("## Modelling choices (MODEL.md)\n\n");
    for (sec, text) in CHOICES {
        m.push_str(&format!("- **{sec}**: {text}\n"));
    }
    m.push_str("\n## Files\n\n");
    let mut names: Vec<&str> = files.iter().map(|f| f.0.as_str()).collect();
    names.push("REPRODUCTION.md");
    names.sort_unstable();
    for n in names {
        m.push_str(&format!("- `{n}`\n"));
    }
    m
}
