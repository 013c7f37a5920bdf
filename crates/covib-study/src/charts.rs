//! SVG charts of the studies (plotters, `sans-serif` text, no timestamps, so the same
//! data give the same bytes): the Sobol indices of one output as bars, and a Pareto front
//! (one panel for two objectives, pairwise panels for more).

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::{Result, StudyError};
use crate::optimize::{Optimum, Sense};
use crate::sensitivity::Sensitivity;

/// Width and height of every chart, pixels.
pub const SIZE: (u32, u32) = (960, 600);

/// How many parameters the indices chart shows: the largest by `ST`.
pub const TOP: usize = 15;

const FONT: &str = "sans-serif";
const ST_COLOR: RGBColor = RGBColor(31, 119, 180);
const S1_COLOR: RGBColor = RGBColor(255, 127, 14);
const POINT_COLOR: RGBColor = RGBColor(31, 119, 180);

fn chart_error(what: &str) -> impl Fn(String) -> StudyError + '_ {
    move |reason| StudyError::Chart {
        what: what.to_string(),
        reason,
    }
}

/// Tick labels: up to 4 significant digits, no trailing zeros.
fn tick(v: &f64) -> String {
    let v = *v;
    if v.abs() < 1e-15 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.2e}");
    }
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

/// `indices_OUTPUT.svg`: for the [`TOP`] parameters of output `k` by `ST`, a bar of `ST`
/// with its 95 % interval and beside it `S1` with its interval.
///
/// # Errors
/// A drawing failure (none is expected of an SVG string).
pub fn indices_svg(s: &Sensitivity, k: usize) -> Result<String> {
    let what = format!("the Sobol chart of {}", s.outputs[k]);
    let e = chart_error(&what);
    let ix = &s.indices[k];
    let order: Vec<usize> = s.by_total(k).into_iter().take(TOP).collect();
    let n = order.len();
    let lo = order
        .iter()
        .map(|&i| (ix.s1[i] - ix.s1_conf[i]).min(ix.st[i] - ix.st_conf[i]))
        .fold(0.0_f64, f64::min);
    let hi = order
        .iter()
        .map(|&i| (ix.s1[i] + ix.s1_conf[i]).max(ix.st[i] + ix.st_conf[i]))
        .fold(0.0_f64, f64::max);
    let span = (hi - lo).max(1e-12);
    let (y0, y1) = (lo - 0.04 * span * f64::from(lo < 0.0), hi + 0.06 * span);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(|x| e(format!("{x:?}")))?;
        let title = format!(
            "Sobol indices of {}: the top {n} of {} parameters by ST (N = {}, {} evaluations, seed {})",
            s.outputs[k],
            s.parameters.len(),
            s.config.samples,
            s.evaluations(),
            s.config.seed
        );
        let body = root
            .titled(&title, (FONT, 18).into_font().color(&BLACK))
            .map_err(|x| e(format!("{x:?}")))?;
        let (w, h) = body.dim_in_pixel();
        let (area, legend) = body.split_vertically(h - 36);
        let mut c = ChartBuilder::on(&area)
            .margin(10)
            .x_label_area_size(46)
            .y_label_area_size(64)
            .build_cartesian_2d(-0.5..(n as f64 - 0.5), y0..y1)
            .map_err(|x| e(format!("{x:?}")))?;
        c.configure_mesh()
            .disable_x_mesh()
            .x_labels(0)
            .x_desc("parameter")
            .y_desc("index (share of the variance of the output, -)")
            .y_label_formatter(&tick)
            .label_style((FONT, 13))
            .axis_desc_style((FONT, 14))
            .light_line_style(RGBColor(244, 244, 244))
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()
            .map_err(|x| e(format!("{x:?}")))?;
        let half = 0.36;
        for (slot, &i) in order.iter().enumerate() {
            let x = slot as f64;
            for (x0, x1, v, conf, color) in [
                (x - half, x - 0.02, ix.st[i], ix.st_conf[i], ST_COLOR),
                (x + 0.02, x + half, ix.s1[i], ix.s1_conf[i], S1_COLOR),
            ] {
                c.draw_series([Rectangle::new([(x0, 0.0), (x1, v)], color.filled())])
                    .map_err(|x| e(format!("{x:?}")))?;
                let xm = 0.5 * (x0 + x1);
                let (a, b) = (v - conf, v + conf);
                let cap = 0.25 * (x1 - x0);
                for seg in [
                    vec![(xm, a), (xm, b)],
                    vec![(xm - cap, a), (xm + cap, a)],
                    vec![(xm - cap, b), (xm + cap, b)],
                ] {
                    c.draw_series([PathElement::new(seg, BLACK.stroke_width(1))])
                        .map_err(|x| e(format!("{x:?}")))?;
                }
            }
            let (px, py) = c.backend_coord(&(x, y0));
            root.draw(&Text::new(
                s.parameters[i].clone(),
                (px, py + 8),
                (FONT, 13)
                    .into_font()
                    .color(&BLACK)
                    .pos(Pos::new(HPos::Center, VPos::Top)),
            ))
            .map_err(|x| e(format!("{x:?}")))?;
        }
        let font = (FONT, 14).into_font().color(&BLACK);
        let mid = w as i32 / 2;
        for (dx, color, label) in [
            (-380, ST_COLOR, "ST, total index (Jansen 1999)"),
            (-80, S1_COLOR, "S1, first order (Saltelli 2010)"),
        ] {
            legend
                .draw(&Rectangle::new(
                    [(mid + dx, 10), (mid + dx + 18, 24)],
                    color.filled(),
                ))
                .map_err(|x| e(format!("{x:?}")))?;
            legend
                .draw(&Text::new(label, (mid + dx + 26, 10), font.clone()))
                .map_err(|x| e(format!("{x:?}")))?;
        }
        legend
            .draw(&Text::new(
                "bars: 95 % bootstrap intervals",
                (mid + 220, 10),
                font,
            ))
            .map_err(|x| e(format!("{x:?}")))?;
        root.present().map_err(|x| e(format!("{x:?}")))?;
    }
    Ok(svg)
}

/// The axis label of column `c` of a result.
fn axis_label(o: &Optimum, c: usize) -> String {
    match o.senses.get(c) {
        Some(Sense::Minimize) => format!("{} (minimized)", o.columns[c]),
        Some(Sense::Maximize) => format!("{} (maximized)", o.columns[c]),
        None => o.columns[c].clone(),
    }
}

fn range(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    let pad = if hi > lo {
        0.06 * (hi - lo)
    } else {
        0.05 * lo.abs().max(1e-9)
    };
    (lo - pad, hi + pad)
}

/// One scatter panel of `points` with the caption and axis labels given.
fn scatter(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    caption: &str,
    labels: (&str, &str),
    points: &[(f64, f64)],
    step: bool,
) -> std::result::Result<(), String> {
    let (x0, x1) = range(points.iter().map(|p| p.0));
    let (y0, y1) = range(points.iter().map(|p| p.1));
    let mut c = ChartBuilder::on(area)
        .caption(caption, (FONT, 15))
        .margin(10)
        .x_label_area_size(42)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|x| format!("{x:?}"))?;
    c.configure_mesh()
        .x_desc(labels.0)
        .y_desc(labels.1)
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .x_labels(6)
        .y_labels(6)
        .label_style((FONT, 12))
        .axis_desc_style((FONT, 13))
        .light_line_style(RGBColor(244, 244, 244))
        .bold_line_style(RGBColor(215, 215, 215))
        .draw()
        .map_err(|x| format!("{x:?}"))?;
    if step {
        let mut sorted = points.to_vec();
        sorted.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        c.draw_series([PathElement::new(
            sorted,
            POINT_COLOR.mix(0.5).stroke_width(1),
        )])
        .map_err(|x| format!("{x:?}"))?;
    }
    c.draw_series(
        points
            .iter()
            .map(|&p| Circle::new(p, 3, POINT_COLOR.filled())),
    )
    .map_err(|x| format!("{x:?}"))?;
    Ok(())
}

/// `pareto.svg`: the front of two objectives against each other, pairwise panels for more,
/// and the objective over the designs for one.
///
/// # Errors
/// A drawing failure (none is expected of an SVG string).
pub fn pareto_svg(o: &Optimum) -> Result<String> {
    let e = chart_error("the Pareto chart");
    let m = o.senses.len();
    let n = o.len();
    let col = |c: usize| (0..n).map(move |i| o.value(i, c));
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(|x| e(format!("{x:?}")))?;
        let title = format!(
            "Pareto front: {n} non-dominated feasible designs (NSGA-II, population {}, {} \
             generations, seed {})",
            o.config.population, o.config.generations, o.config.seed
        );
        let body = root
            .titled(&title, (FONT, 18).into_font().color(&BLACK))
            .map_err(|x| e(format!("{x:?}")))?;
        if m == 1 {
            let pts: Vec<(f64, f64)> = col(0)
                .enumerate()
                .map(|(i, v)| ((i + 1) as f64, v))
                .collect();
            scatter(
                &body,
                "",
                ("design (row of pareto.csv)", &axis_label(o, 0)),
                &pts,
                false,
            )
            .map_err(&e)?;
        } else {
            let pairs: Vec<(usize, usize)> = (0..m)
                .flat_map(|a| (a + 1..m).map(move |b| (a, b)))
                .collect();
            let cols = (pairs.len() as f64).sqrt().ceil() as usize;
            let rows = pairs.len().div_ceil(cols);
            let areas = body.split_evenly((rows, cols));
            for (&(a, b), area) in pairs.iter().zip(areas.iter()) {
                let pts: Vec<(f64, f64)> = col(a).zip(col(b)).collect();
                let caption = if m == 2 {
                    String::new()
                } else {
                    format!("{} against {}", o.columns[b], o.columns[a])
                };
                scatter(
                    area,
                    &caption,
                    (&axis_label(o, a), &axis_label(o, b)),
                    &pts,
                    m == 2,
                )
                .map_err(&e)?;
            }
        }
        root.present().map_err(|x| e(format!("{x:?}")))?;
    }
    Ok(svg)
}
