//! Paper Fig 15: the trained network's `λ_cab` and `λ_car` over normalized
//! `(γ_cab, γ_car)` as heat maps, with samples overlaid; rows N1-N4.

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::plot::{self, FONT, SIZE, colormap};
use crate::surface::Surface;
use crate::verdict::{Part, Row};
use covib_format::csv::{Cell, Csv};
use covib_format::sig;

/// `fig15_grid.csv`, `fig15_samples.csv` and `fig15.svg`.
pub fn files(s: &Surface) -> Result<Vec<(String, String)>> {
    let mut g = Csv::new(&[
        "gamma_cab_normalized",
        "gamma_car_normalized",
        "lambda_cab_network_normalized",
        "lambda_car_network_normalized",
    ]);
    for p in &s.grid {
        g.row(&[
            Cell::Num(p[0]),
            Cell::Num(p[1]),
            Cell::Text(&covib_format::stable_sig(p[2], 5)),
            Cell::Text(&covib_format::stable_sig(p[3], 5)),
        ]);
    }
    let mut m = Csv::new(&[
        "gamma_cab_normalized",
        "gamma_car_normalized",
        "lambda_cab_normalized",
        "lambda_car_normalized",
    ]);
    for p in &s.samples {
        let c: Vec<String> = p.iter().map(|&v| covib_format::stable_sig(v, 6)).collect();
        m.row(&[
            Cell::Text(&c[0]),
            Cell::Text(&c[1]),
            Cell::Text(&c[2]),
            Cell::Text(&c[3]),
        ]);
    }
    Ok(vec![
        ("fig15_grid.csv".into(), g.finish()),
        ("fig15_samples.csv".into(), m.finish()),
        ("fig15.svg".into(), svg(s)?),
    ])
}

fn panel(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    s: &Surface,
    k: usize,
    caption: &str,
) -> Result<()> {
    let (w, _) = area.dim_in_pixel();
    let (chart_area, bar) = area.split_horizontally(w - 76);
    let mut c = ChartBuilder::on(&chart_area)
        .caption(caption, (FONT, 17))
        .margin(8)
        .x_label_area_size(42)
        .y_label_area_size(56)
        .build_cartesian_2d(0.0..1.0, 0.0..1.0)
        .map_err(plot::err)?;
    c.configure_mesh()
        .disable_mesh()
        .x_desc("γ_cab, normalized (min-max over the study, -)")
        .y_desc("γ_car, normalized (-)")
        .x_label_formatter(&plot::tick)
        .y_label_formatter(&plot::tick)
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 14))
        .draw()
        .map_err(plot::err)?;
    let n = (s.grid.len() as f64).sqrt().round() as usize;
    let h = 0.5 / (n - 1) as f64;
    c.draw_series(s.grid.iter().map(|p| {
        let (x0, x1) = ((p[0] - h).max(0.0), (p[0] + h).min(1.0));
        let (y0, y1) = ((p[1] - h).max(0.0), (p[1] + h).min(1.0));
        Rectangle::new([(x0, y0), (x1, y1)], colormap(p[2 + k]).filled())
    }))
    .map_err(plot::err)?;
    c.draw_series(
        s.samples
            .iter()
            .map(|p| Circle::new((p[0], p[1]), 2, WHITE.mix(0.8).filled())),
    )
    .map_err(plot::err)?;
    let (px, py) = s.peak[k];
    c.draw_series([EmptyElement::at((px, py))
        + Cross::new((0, 0), 9, RED.stroke_width(3))
        + Circle::new((0, 0), 10, RED.stroke_width(2))])
        .map_err(plot::err)?;
    // Colour bar.
    let (bw, bh) = bar.dim_in_pixel();
    let (top, bottom) = (40i32, bh as i32 - 50);
    let steps = 60;
    for i in 0..steps {
        let t0 = i as f64 / steps as f64;
        let y0 = bottom - ((bottom - top) as f64 * t0) as i32;
        let y1 = bottom - ((bottom - top) as f64 * (t0 + 1.0 / steps as f64)) as i32;
        bar.draw(&Rectangle::new(
            [(8, y1), (26, y0)],
            colormap(t0 + 0.5 / steps as f64).filled(),
        ))
        .map_err(plot::err)?;
    }
    bar.draw(&Rectangle::new(
        [(8, top), (26, bottom)],
        BLACK.stroke_width(1),
    ))
    .map_err(plot::err)?;
    for t in [0.0, 0.25, 0.5, 0.75, 1.0] {
        let y = bottom - ((bottom - top) as f64 * t) as i32;
        bar.draw(&Text::new(
            plot::tick(&t),
            (30, y - 6),
            (FONT, 12).into_font().color(&BLACK),
        ))
        .map_err(plot::err)?;
    }
    let label = if k == 0 {
        "λ_cab (scaled)"
    } else {
        "λ_car (scaled)"
    };
    bar.draw(&Text::new(
        label,
        (2, top - 24),
        (FONT, 12).into_font().color(&BLACK),
    ))
    .map_err(plot::err)?;
    let _ = bw;
    Ok(())
}

fn svg(s: &Surface) -> Result<String> {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, SIZE).into_drawing_area();
        let body = plot::titled(
            &root,
            "Paper Fig 15: network λ over normalized (γ_cab, γ_car), min-max scaled",
        )?;
        let h = body.dim_in_pixel().1;
        let (charts, strip) = body.split_vertically(h - 40);
        let areas = charts.split_evenly((1, 2));
        panel(&areas[0], s, 0, "(a) cab: λ_cab")?;
        panel(&areas[1], s, 1, "(b) carriage: λ_car")?;
        let (w, _) = strip.dim_in_pixel();
        strip
            .draw(&Rectangle::new(
                [(60, 2), (w as i32 - 20, 34)],
                RGBColor(150, 150, 150).stroke_width(1),
            ))
            .map_err(plot::err)?;
        strip
            .draw(&Circle::new((90, 18), 3, RGBColor(120, 120, 120).filled()))
            .map_err(plot::err)?;
        let font = (FONT, 15).into_font().color(&BLACK);
        strip
            .draw(&Text::new(
                format!(
                    "samples (every {}th; white dots)",
                    crate::surface::SAMPLE_STEP
                ),
                (104, 10),
                font.clone(),
            ))
            .map_err(plot::err)?;
        strip
            .draw(
                &(EmptyElement::at((440, 18))
                    + Cross::new((0, 0), 7, RED.stroke_width(3))
                    + Circle::new((0, 0), 8, RED.stroke_width(2))),
            )
            .map_err(plot::err)?;
        strip
            .draw(&Text::new(
                "maximum of the network on the grid",
                (456, 10),
                font,
            ))
            .map_err(plot::err)?;
        root.present().map_err(plot::err)?;
    }
    Ok(out)
}

/// Rows N1-N4.
pub fn rows(s: &Surface, mse: &[f64], corr: f64) -> Vec<Row> {
    let at = |p: (f64, f64)| format!("(γ_cab = {}, γ_car = {})", sig(p.0, 2), sig(p.1, 2));
    let near = |p: (f64, f64), q: (f64, f64)| (p.0 - q.0).abs() <= 0.1 && (p.1 - q.1).abs() <= 0.1;
    let [pc, pr] = s.peak;
    // How much data supports a peak: samples within 0.1 of it, and where the largest
    // sampled value lies.
    let support = |p: (f64, f64)| {
        s.all
            .iter()
            .filter(|q| (q[0] - p.0).abs() <= 0.1 && (q[1] - p.1).abs() <= 0.1)
            .count()
    };
    let best = |k: usize| {
        let q = s
            .all
            .iter()
            .max_by(|a, b| a[k].total_cmp(&b[k]))
            .copied()
            .unwrap_or([f64::NAN; 4]);
        (q[0], q[1])
    };
    let data_note = |p: (f64, f64), k: usize| {
        format!(
            " {} of the {} samples lie within 0.1 of the maximum (where none do, the maximum \
             is the network's extrapolation); the sample with the largest value is at {}.",
            support(p),
            s.all.len(),
            at(best(k))
        )
    };
    let dist = ((pc.0 - pr.0).powi(2) + (pc.1 - pr.1).powi(2)).sqrt();
    vec![
        Row::from_parts(
            "N1",
            "15",
            "BPNN 2-10-2 test MSE 0.0898 (λ_cab) and 0.0537 (λ_car)",
            &[
                Part::value("λ_cab test MSE", 0.0898, mse[0]),
                Part::value("λ_car test MSE", 0.0537, mse[1]),
            ],
            "MSE on the [0, 1] min-max scale over the test samples (MODEL.md §5); the paper \
             does not say on which set. An error far from the paper's either way is *differs*.",
        ),
        Row::from_parts(
            "N2",
            "15(a)",
            "λ_cab peaks at (γ_car = 0, γ_cab = 1), normalized",
            &[Part::holds(
                format!("network maximum of λ_cab at {}", at(pc)),
                near(pc, (1.0, 0.0)),
            )],
            &format!(
                "Peak = grid maximum of the network over the normalized square, within 0.1 of \
                 the corner on both axes. λ is eq 28 as written, min-max scaled (MODEL.md §2).{}",
                data_note(pc, 2)
            ),
        ),
        Row::from_parts(
            "N3",
            "15(b)",
            "λ_car peaks at the opposite corner (γ_car = 1, γ_cab = 0)",
            &[Part::holds(
                format!("network maximum of λ_car at {}", at(pr)),
                near(pr, (0.0, 1.0)),
            )],
            &format!("As N2.{}", data_note(pr, 3)),
        ),
        Row::from_parts(
            "N4",
            "15",
            "no design maximizes both: a trade-off",
            &[Part::holds(
                format!(
                    "the two maxima are {} apart (normalized; a trade-off read as ≥ 0.5)",
                    sig(dist, 2)
                ),
                dist >= 0.5,
            )],
            &format!(
                "Correlation of λ_cab and λ_car over the samples: {}.",
                sig(corr, 2)
            ),
        ),
    ]
}
