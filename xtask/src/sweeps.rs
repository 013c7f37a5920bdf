//! Paper Figs 5-14: one-at-a-time sweeps over ±10 % of each figure's parameter groups
//! ([`covib_vehicle::FIGURE_GROUPS`]), as percentage changes of `γ_cab` and `γ_car`.

use anyhow::{Context, Result};
use covib_system::Sweep;
use covib_vehicle::{FIGURE_GROUPS, Params};
use rayon::prelude::*;

use crate::plot::{self, Panel, Series};
use covib_format::csv::{Cell, Csv};

/// Relative half-span of every sweep: ±10 % (the paper's Table 1 range).
pub const SPAN: f64 = 0.1;
/// Steps per sweep: every 1 % from 90 % to 110 %.
pub const STEPS: usize = 21;

/// One curve: a label, the parameters swept together, and the result.
#[derive(Debug, Clone)]
pub struct CurveResult {
    /// Legend label.
    pub label: String,
    /// The result.
    pub sweep: Sweep,
}

impl CurveResult {
    /// Change of `γ_cab` over the whole sweep, from 90 % to 110 %, in percent of its
    /// baseline value (the paper's "for a 20 % variation").
    pub fn cab_span(&self) -> f64 {
        let p = &self.sweep.points;
        p[p.len() - 1].gamma_change_pct[0] - p[0].gamma_change_pct[0]
    }

    /// Change of `γ_car` over the whole sweep, in percent of its baseline value.
    pub fn car_span(&self) -> f64 {
        let p = &self.sweep.points;
        p[p.len() - 1].gamma_change_pct[1] - p[0].gamma_change_pct[1]
    }
}

/// One figure's curves.
#[derive(Debug, Clone)]
pub struct FigureResult {
    /// The paper's figure number.
    pub figure: u32,
    /// What it shows.
    pub title: String,
    /// Its curves, in the order of [`FIGURE_GROUPS`].
    pub curves: Vec<CurveResult>,
}

/// All sweeps of Figs 5-14, plus the joint sweep of `l13` and `l14` that claim C4 needs.
#[derive(Debug, Clone)]
pub struct Sweeps {
    /// Figs 5-14.
    pub figures: Vec<FigureResult>,
    /// `l13` and `l14` swept together (claim C4).
    pub l13_l14: CurveResult,
}

impl Sweeps {
    /// The curve labelled `label` of figure `figure`.
    pub fn curve(&self, figure: u32, label: &str) -> Result<&CurveResult> {
        self.figures
            .iter()
            .find(|f| f.figure == figure)
            .and_then(|f| f.curves.iter().find(|c| c.label == label))
            .with_context(|| format!("no curve {label:?} in Fig {figure}"))
    }
}

/// Runs every sweep (in parallel, collected in a fixed order).
pub fn run(base: &Params) -> Result<Sweeps> {
    let jobs: Vec<(usize, &str, &[&str])> = FIGURE_GROUPS
        .iter()
        .enumerate()
        .flat_map(|(g, fg)| fg.curves.iter().map(move |c| (g, c.label, c.params)))
        .chain([(usize::MAX, "l13 and l14", &["l13", "l14"][..])])
        .collect();
    let results: Vec<Result<CurveResult>> = jobs
        .par_iter()
        .map(|&(_, label, params)| {
            let s = covib_vehicle::model()
                .sweep(base.values(), params, SPAN, STEPS)
                .with_context(|| format!("sweep of {params:?}"))?;
            Ok(CurveResult {
                label: label.to_string(),
                sweep: s,
            })
        })
        .collect();
    let mut figures: Vec<FigureResult> = FIGURE_GROUPS
        .iter()
        .map(|g| FigureResult {
            figure: g.figure,
            title: g.title.to_string(),
            curves: Vec::new(),
        })
        .collect();
    let mut joint = None;
    for (&(g, _, _), r) in jobs.iter().zip(results) {
        let r = r?;
        if g == usize::MAX {
            joint = Some(r);
        } else {
            figures[g].curves.push(r);
        }
    }
    Ok(Sweeps {
        figures,
        l13_l14: joint.context("the joint l13, l14 sweep is missing")?,
    })
}

/// File stem of a figure: `fig05`.
pub fn stem(figure: u32) -> String {
    format!("fig{figure:02}")
}

/// The figure's data: `curve,parameters,factor,gamma_cab,gamma_car,gamma_cab_change_pct,
/// gamma_car_change_pct` (parameters joined by `+`).
pub fn csv(f: &FigureResult) -> String {
    let mut c = Csv::new(&[
        "curve",
        "parameters",
        "factor",
        "gamma_cab",
        "gamma_car",
        "gamma_cab_change_pct",
        "gamma_car_change_pct",
    ]);
    for cr in &f.curves {
        let params = cr.sweep.names.join("+");
        for p in &cr.sweep.points {
            c.row(&[
                Cell::Text(&cr.label),
                Cell::Text(&params),
                Cell::Num(p.factor),
                Cell::Num(p.coefficients.gamma[0]),
                Cell::Num(p.coefficients.gamma[1]),
                Cell::Num(p.gamma_change_pct[0]),
                Cell::Num(p.gamma_change_pct[1]),
            ]);
        }
    }
    c.finish()
}

/// The figure: panel (a) the change of `γ_cab`, panel (b) that of `γ_car`, against the
/// change of the swept parameters, one line per curve.
pub fn svg(f: &FigureResult) -> Result<String> {
    let x_label = "change of the swept parameter(s) (%)";
    let mut a = Panel::new(
        format!(
            "(a) cab coupling coefficient γ_cab (baseline {})",
            covib_format::sig(f.curves[0].sweep.reference.gamma[0], 4)
        ),
        x_label,
        "change of γ_cab (%)",
    );
    let mut b = Panel::new(
        format!(
            "(b) carriage coupling coefficient γ_car (baseline {})",
            covib_format::sig(f.curves[0].sweep.reference.gamma[1], 4)
        ),
        x_label,
        "change of γ_car (%)",
    );
    a.x_range = Some((-10.5, 10.5));
    b.x_range = Some((-10.5, 10.5));
    for (i, cr) in f.curves.iter().enumerate() {
        let xs = cr.sweep.points.iter().map(|p| 100.0 * (p.factor - 1.0));
        let ca: Vec<_> = xs
            .clone()
            .zip(cr.sweep.points.iter().map(|p| p.gamma_change_pct[0]))
            .collect();
        let cb: Vec<_> = xs
            .zip(cr.sweep.points.iter().map(|p| p.gamma_change_pct[1]))
            .collect();
        let mut sa = Series::line(&cr.label, ca, i);
        let mut sb = Series::line(&cr.label, cb, i);
        // Sparse markers keep overlapping lines apart without clutter.
        sa.dashed = i >= 4;
        sb.dashed = i >= 4;
        a.series.push(sa);
        b.series.push(sb);
    }
    let title = format!("Paper Fig {}: effect of the {}", f.figure, f.title);
    plot::line_figure(&title, &[a, b], 1, 2)
}
