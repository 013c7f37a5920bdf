//! The design study (paper §4.2-4.4, 4.8): Latin hypercube over the 55 study variables,
//! `γ` and `λ` per sample, the quadratic regression and its contributions (Table 2), and
//! the 2-10-2 network from `(γ_cab, γ_car)` to `(λ_cab, λ_car)` (Fig 15, rows N1-N4).
//!
//! Built from `covib_study` on the truck's file (the same as `covib study`), following
//! docs/MODEL.md §5.

use anyhow::{Result, anyhow};
use covib_study::{self as doe_study, StudyConfig};
use covib_vehicle::TruckCoefficients;

use crate::Settings;
use crate::verdict::{Part, Row};
use covib_format::csv::{Cell, Csv};
use covib_format::{sig, stable_sig};

/// The study's files, rows and a summary paragraph.
pub struct StudyOut {
    /// Generated files.
    pub files: Vec<(String, String)>,
    /// Table 2 rows.
    pub table2_rows: Vec<Row>,
    /// N1-N4.
    pub n_rows: Vec<Row>,
    /// What was run, for the report.
    pub summary: String,
    /// Our contribution of each study variable to `γ_car`, %.
    pub car_contributions: Vec<(String, f64)>,
    /// Our contribution of each study variable to `γ_cab` and to `γ_car`, %, in file order.
    pub contributions: Vec<(String, [f64; 2])>,
}

/// The samples' coefficients, with the study variables.
struct Samples {
    vars: Vec<String>,
    y: Vec<TruckCoefficients>,
}

impl Samples {
    fn new(s: &doe_study::StudySamples) -> Samples {
        let y =
            s.y.chunks_exact(s.responses.len())
                .map(|r| TruckCoefficients {
                    gamma_cab: r[0],
                    gamma_car: r[1],
                    lambda_cab: r[2],
                    lambda_car: r[3],
                })
                .collect();
        Samples {
            vars: s.variables.clone(),
            y,
        }
    }
}

/// A Table 2 entry: the paper's name, the paper's %, and our variables it stands for.
struct Entry {
    paper: &'static str,
    pct: f64,
    ours: &'static [&'static str],
}

const fn e(paper: &'static str, pct: f64, ours: &'static [&'static str]) -> Entry {
    Entry { paper, pct, ours }
}

/// Paper Table 2, cab column (ranks 1-10), in our names (docs/MODEL.md §3 map).
const TABLE2_CAB: [Entry; 10] = [
    e("l11", 15.49, &["l11"]),
    e("Kcab1(2)", 12.20, &["k_cab1", "k_cab2"]),
    e("Iv,cab (iy_cab)", 6.59, &["iy_cab"]),
    e("Iv,car (iy_car)", 5.06, &["iy_car"]),
    e("Iu,cha (ix_cha)", 4.36, &["ix_cha"]),
    e("eq l17 (= l24)", 4.15, &["l24"]),
    e("eq l16 (= l23)", 4.00, &["l23"]),
    e("Kcar7(8)", 3.68, &["k_car7", "k_car8"]),
    e("Kcar1(2)", 3.57, &["k_car1", "k_car2"]),
    e("eq l24 (= l27, our reading)", 3.13, &["l27"]),
];

/// Paper Table 2, carriage column.
const TABLE2_CAR: [Entry; 10] = [
    e("l4", 15.60, &["l4"]),
    e("eq l17 (= l24)", 12.84, &["l24"]),
    e("Iu,cha (ix_cha)", 12.16, &["ix_cha"]),
    e("Iv,car (iy_car)", 10.00, &["iy_car"]),
    e("Kcar7(8)", 9.44, &["k_car7", "k_car8"]),
    e("Ksus,r1(2) (k_sus3(4))", 8.06, &["k_sus3", "k_sus4"]),
    e("l3", 5.93, &["l3"]),
    e("l22", 4.44, &["l22"]),
    e("Kcar5(6)", 3.97, &["k_car5", "k_car6"]),
    e("Ksus,f1(2) (k_sus1(2))", 3.28, &["k_sus1", "k_sus2"]),
];

/// The left/right pair a variable belongs to (`k_cab1` → `k_cab1(2)`), or itself.
fn pair_key(name: &str) -> String {
    for prefix in ["k_cab", "c_cab", "k_car", "c_car", "k_sus", "c_sus"] {
        if let Some(n) = name
            .strip_prefix(prefix)
            .and_then(|n| n.parse::<usize>().ok())
        {
            let odd = if n % 2 == 1 { n } else { n - 1 };
            return format!("{prefix}{odd}({})", odd + 1);
        }
    }
    name.to_string()
}

/// Contributions ranked with each left/right pair as one rank, valued by the sum of the
/// two: `(key, sum, larger of the pair)`, best first.
fn merged_ranking(vars: &[String], c: &[f64]) -> Vec<(String, f64, f64)> {
    let mut out: Vec<(String, f64, f64)> = Vec::new();
    for (v, &ci) in vars.iter().zip(c) {
        let k = pair_key(v);
        match out.iter_mut().find(|o| o.0 == k) {
            Some(o) => {
                o.1 += ci;
                o.2 = o.2.max(ci);
            }
            None => out.push((k, ci, ci)),
        }
    }
    out.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
    out
}

struct Fit {
    contributions: Vec<f64>,
    r2: f64,
    held_r2: f64,
}

fn fits(c: &doe_study::ContributionStudy) -> (Fit, Fit) {
    let one = |q: &covib_doe::QuadraticSurface,
               h: &covib_doe::QuadraticSurface,
               f: &dyn Fn(&doe_study::ContributionRow) -> f64| Fit {
        contributions: c.rows.iter().map(f).collect(),
        r2: q.r_squared(),
        held_r2: h.held_out().map_or(f64::NAN, |h| h.r_squared),
    };
    (
        one(&c.surfaces[0], &c.holdout[0], &|r| r.pct[0]),
        one(&c.surfaces[1], &c.holdout[1], &|r| r.pct[1]),
    )
}

/// How many Table 2 pair rows there are, and how many would match valued by the sum of
/// the pair and by the larger of the two.
#[derive(Default)]
struct PairCounts {
    pairs: usize,
    sum_match: usize,
    larger_match: usize,
}

fn table2(sm: &Samples, cab: &Fit, car: &Fit) -> (String, String, Vec<Row>, PairCounts) {
    let mut counts = PairCounts::default();
    let mut csv = Csv::new(&[
        "column",
        "rank",
        "paper_variable",
        "paper_pct",
        "our_variables",
        "our_pct_sum",
        "our_pct_larger",
        "our_rank",
        "our_variable_at_rank",
        "our_pct_at_rank",
    ]);
    let mut rows = Vec::new();
    for (col, entries, fitres) in [("cab", &TABLE2_CAB, cab), ("carriage", &TABLE2_CAR, car)] {
        let ranking = merged_ranking(&sm.vars, &fitres.contributions);
        for (k, en) in entries.iter().enumerate() {
            let key = pair_key(en.ours[0]);
            let (rank, entry) = ranking
                .iter()
                .enumerate()
                .find(|(_, r)| r.0 == key)
                .map(|(i, r)| (i + 1, r.clone()))
                .unwrap_or((0, (key.clone(), f64::NAN, f64::NAN)));
            let at = &ranking[k];
            csv.row(&[
                Cell::Text(col),
                Cell::Num((k + 1) as f64),
                Cell::Text(en.paper),
                Cell::Num(en.pct),
                Cell::Text(&en.ours.join("+")),
                Cell::Text(&stable_sig(entry.1, 6)),
                Cell::Text(&stable_sig(entry.2, 6)),
                Cell::Num(rank as f64),
                Cell::Text(&at.0),
                Cell::Text(&stable_sig(at.1, 6)),
            ]);
            let pair = en.ours.len() == 2;
            if pair {
                counts.pairs += 1;
                counts.sum_match += usize::from(crate::verdict::within(en.pct, entry.1));
                counts.larger_match += usize::from(crate::verdict::within(en.pct, entry.2));
            }
            let what = if pair {
                format!(
                    "{} (sum of the pair; larger one {} %):",
                    key,
                    sig(entry.2, 3)
                )
            } else {
                format!("{key}:")
            };
            let part = Part::value(&what, en.pct, entry.1);
            let row = Row::from_parts(
                &format!("T2-{col}-{}", k + 1),
                "Table 2",
                &format!("rank {} ({col}): {} {:.2} %", k + 1, en.paper, en.pct),
                &[part],
                &format!(
                    "our rank {rank}; our rank {} is {} ({} %)",
                    k + 1,
                    at.0,
                    sig(at.1, 3)
                ),
            );
            rows.push(row);
        }
    }
    let mut all = Csv::new(&[
        "variable",
        "gamma_cab_pct",
        "gamma_car_pct",
        "rank_cab",
        "rank_car",
    ]);
    let rk_cab = covib_doe::ranks(&cab.contributions);
    let rk_car = covib_doe::ranks(&car.contributions);
    for (i, v) in sm.vars.iter().enumerate() {
        all.row(&[
            Cell::Text(v),
            Cell::Text(&stable_sig(cab.contributions[i], 6)),
            Cell::Text(&stable_sig(car.contributions[i], 6)),
            Cell::Num(rk_cab[i] as f64),
            Cell::Num(rk_car[i] as f64),
        ]);
    }
    (csv.finish(), all.finish(), rows, counts)
}

/// Runs the study through `covib_study` on the truck's file, as `covib study` does.
pub fn run(s: &Settings) -> Result<StudyOut> {
    let truck = covib_vehicle::model();
    let raw = doe_study::sample(
        truck,
        &truck.parameters.baseline(),
        &StudyConfig {
            samples: s.samples,
            seed: s.seed,
        },
        &|_| {},
    )?;
    let cs = doe_study::contribution_study(&raw, s.seed)?;
    let net = doe_study::attenuation_network(&raw, s.seed)?;
    let sm = Samples::new(&raw);
    let n = sm.y.len();
    let (cab, car) = fits(&cs);
    let (t2, contrib, table2_rows, pc) = table2(&sm, &cab, &car);
    let mse = net
        .test_mse()
        .ok_or_else(|| anyhow!("the network has no test set"))?
        .to_vec();
    let (n_train, n_val, n_test) = net.split_sizes();
    let surf = crate::surface::surface(&sm.y, &net)?;
    let mut files = vec![
        ("table2.csv".to_string(), t2),
        ("contributions.csv".to_string(), contrib),
    ];
    files.extend(crate::fig15::files(&surf)?);
    let n_rows = crate::fig15::rows(&surf, &mse, sm_lambda_correlation(&sm));

    let share_cha: [f64; 2] = [&cab, &car].map(|f| {
        sm.vars
            .iter()
            .zip(&f.contributions)
            .filter(|(v, _)| v.ends_with("_cha"))
            .map(|(_, c)| c)
            .sum()
    });
    let lc = crate::surface::minmax(sm.y.iter().map(|c| c.lambda_cab));
    let lr = crate::surface::minmax(sm.y.iter().map(|c| c.lambda_car));
    let summary = format!(
        "The design study (`covib_study`, the same as `covib study`): {n} Latin \
         hypercube samples (plain LHS, ChaCha8 seed {seed}) over \
         the 55 study variables within ±10 % of baseline; per sample γ and λ of the cab and \
         the carriage. Quadratic regression (1596 terms, 20 % of the samples held out, seed \
         {seed}): R² = {r2c} (held out {h2c}) for γ_cab, {r2r} (held out {h2r}) for γ_car. \
         **Our study has 55 variables, not the paper's 52** (the chassis mass and inertias are \
         added, MODEL.md §3): every contribution's denominator changes; the three chassis \
         variables take {cc} % (cab) and {cr} % (carriage) of the total. A pair such as \
         k_cab1(2) is one rank, valued by the **sum** of its two variables (the pair as one \
         design variable, as the paper's Figs 9-11 sweep it); the larger of the two is shown \
         too. We computed both: of the {pairs} pair rows, {sum_match} are within a factor 1.5 \
         of the paper valued by the sum, {larger_match} valued by the larger one. The sum is a \
         reading of the paper's notation, not a change of the model. Table 2 \
         names lengths in the paper's equation numbering (MODEL.md §3 map). Network 2-10-2: \
         {n_train} training, {n_val} validation, {n_test} test samples, {epochs} epochs \
         (stop: {stop:?}). Over the study, λ_cab ranges {lc0}-{lc1} and λ_car {lr0}-{lr1} \
         (eq 28 as written). Files: [table2.csv](figures/table2.csv), \
         [contributions.csv](figures/contributions.csv), [Fig 15](figures/fig15.svg).\n\n",
        seed = s.seed,
        pairs = pc.pairs,
        sum_match = pc.sum_match,
        larger_match = pc.larger_match,
        r2c = sig(cab.r2, 4),
        h2c = sig(cab.held_r2, 4),
        r2r = sig(car.r2, 4),
        h2r = sig(car.held_r2, 4),
        cc = sig(share_cha[0], 3),
        cr = sig(share_cha[1], 3),
        epochs = net.report().epochs,
        stop = net.report().stop,
        lc0 = sig(lc.0, 4),
        lc1 = sig(lc.1, 4),
        lr0 = sig(lr.0, 4),
        lr1 = sig(lr.1, 4),
    );
    let car_contributions = sm
        .vars
        .iter()
        .cloned()
        .zip(car.contributions.iter().copied())
        .collect();
    let contributions = sm
        .vars
        .iter()
        .enumerate()
        .map(|(i, v)| (v.clone(), [cab.contributions[i], car.contributions[i]]))
        .collect();
    Ok(StudyOut {
        files,
        table2_rows,
        n_rows,
        summary,
        car_contributions,
        contributions,
    })
}

/// Pearson correlation of `λ_cab` and `λ_car` over the samples.
fn sm_lambda_correlation(sm: &Samples) -> f64 {
    let n = sm.y.len() as f64;
    let (ma, mb) = sm.y.iter().fold((0.0, 0.0), |(a, b), c| {
        (a + c.lambda_cab / n, b + c.lambda_car / n)
    });
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for c in &sm.y {
        let (a, b) = (c.lambda_cab - ma, c.lambda_car - mb);
        sab += a * b;
        saa += a * a;
        sbb += b * b;
    }
    sab / (saa * sbb).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairs_merge_left_and_right() {
        assert_eq!(pair_key("k_cab2"), "k_cab1(2)");
        assert_eq!(pair_key("k_car7"), "k_car7(8)");
        assert_eq!(pair_key("c_sus4"), "c_sus3(4)");
        assert_eq!(pair_key("l24"), "l24");
    }
}
