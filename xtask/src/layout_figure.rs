//! Paper Figs 2-3 as one plan view (`fig02_03.svg`): the bodies, their CoGs and every
//! mount and suspension at its position, drawn from the truck's system file (the bodies of
//! its `[coupling]` set and every mount they carry). The paper's Figs 2 (side view) and 3
//! (plan view) show the
//! same layout; since every element is vertical and the model is planar in `(x, y)`, one
//! plan view carries all of its geometry.

use anyhow::{Result, anyhow};
use covib_system::{EndDef, SystemModel};
use covib_vehicle::Params;
use plotters::prelude::*;

use crate::plot::{self, FONT, Marker, PALETTE, Series};
use covib_format::csv::{Cell, Csv};

/// Figure size: wide, because the truck is long.
const SIZE: (u32, u32) = (960, 560);
const LEGEND_H: u32 = 56;
const MARGIN: u32 = 10;
const X_AREA: u32 = 42;
const Y_AREA: u32 = 60;

/// The three bodies of the coupling set, in its order: chassis, cab, carriage.
const CHASSIS: usize = 0;
const CAB: usize = 1;
const CARRIAGE: usize = 2;

/// A mount of the coupling set in plan: its name, the body it carries (index in the set),
/// what supports it, and its position globally and relative to that body's CoG.
struct Element {
    name: String,
    upper: usize,
    support: String,
    global: [f64; 2],
    local: [f64; 2],
}

/// The coupling set in plan: its bodies, their CoGs, and every mount they carry.
pub struct Layout {
    names: Vec<String>,
    cog: Vec<[f64; 2]>,
    elements: Vec<Element>,
}

/// The plan layout of `model`'s coupling set at `values`. A mount to a held body (the
/// truck's suspensions to the axles) is supported by the ground there, as in the coupling
/// analysis.
///
/// # Errors
/// A value that breaks a rule of the file, or a file without `[coupling]`.
pub fn layout(model: &SystemModel, values: &[f64]) -> Result<Layout> {
    let set = model
        .coupling
        .as_ref()
        .ok_or_else(|| anyhow!("the system has no [coupling] section"))?
        .bodies();
    let ev = model.evaluate(values)?;
    let cog = set
        .iter()
        .map(|&b| [ev.bodies[b].cg.x, ev.bodies[b].cg.y])
        .collect();
    let mut elements = Vec::new();
    for (m, mv) in model.mounts.iter().zip(&ev.mounts) {
        let EndDef::Body(upper) = m.from else {
            continue;
        };
        let Some(k) = set.iter().position(|&b| b == upper) else {
            continue;
        };
        let support = match &m.to {
            EndDef::Body(b) if set.contains(b) => model.bodies[*b].name.clone(),
            _ => "ground".to_string(),
        };
        let cg = ev.bodies[upper].cg;
        elements.push(Element {
            name: m.name.clone(),
            upper: k,
            support,
            global: [mv.at.x, mv.at.y],
            local: [mv.at.x - cg.x, mv.at.y - cg.y],
        });
    }
    Ok(Layout {
        names: set.iter().map(|&b| model.bodies[b].name.clone()).collect(),
        cog,
        elements,
    })
}

/// `fig02_03.csv`: one row per CoG and element: `item,body,support,x_m,y_m,local_x_m,local_y_m`
/// (global = relative to the chassis CoG; local = relative to the upper body's CoG).
pub fn csv(layout: &Layout) -> String {
    let mut c = Csv::new(&[
        "item",
        "body",
        "support",
        "x_m",
        "y_m",
        "local_x_m",
        "local_y_m",
    ]);
    for (b, xy) in layout.names.iter().zip(&layout.cog) {
        let item = format!("{b}_cog");
        c.row(&[
            Cell::Text(&item),
            Cell::Text(b),
            Cell::Text(""),
            Cell::Num(xy[0]),
            Cell::Num(xy[1]),
            Cell::Num(0.0),
            Cell::Num(0.0),
        ]);
    }
    for e in &layout.elements {
        c.row(&[
            Cell::Text(&e.name),
            Cell::Text(&layout.names[e.upper]),
            Cell::Text(&e.support),
            Cell::Num(e.global[0]),
            Cell::Num(e.global[1]),
            Cell::Num(e.local[0]),
            Cell::Num(e.local[1]),
        ]);
    }
    c.finish()
}

fn bbox(points: impl Iterator<Item = [f64; 2]>, pad: f64) -> [(f64, f64); 2] {
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for p in points {
        x0 = x0.min(p[0]);
        x1 = x1.max(p[0]);
        y0 = y0.min(p[1]);
        y1 = y1.max(p[1]);
    }
    [(x0 - pad, y0 - pad), (x1 + pad, y1 + pad)]
}

fn short(name: &str) -> String {
    let n = name.rsplit('_').next().unwrap_or("");
    if name.starts_with("suspension") {
        format!("S{n}")
    } else if name.starts_with("cab") {
        format!("C{n}")
    } else {
        format!("M{n}")
    }
}

/// `fig02_03.svg`.
pub fn svg(params: &Params) -> Result<String> {
    let layout = layout(covib_vehicle::model(), params.values())?;
    let of = |b: usize| layout.elements.iter().filter(move |e| e.upper == b);
    let all = layout.elements.iter().map(|e| e.global);
    let chassis = bbox(all.chain(layout.cog.iter().copied()), 0.3);
    let cab = bbox(of(CAB).map(|e| e.global).chain([layout.cog[CAB]]), 0.2);
    let car = bbox(
        of(CARRIAGE).map(|e| e.global).chain([layout.cog[CARRIAGE]]),
        0.15,
    );
    // Equal scale on both axes: the y range follows from the plot area's aspect.
    let (x0, x1) = (chassis[0].0 - 0.3, chassis[1].0 + 0.3);
    let title_h = 34;
    let plot_w = (SIZE.0 - 2 * MARGIN - Y_AREA) as f64;
    let plot_h = (SIZE.1 - title_h - LEGEND_H - 2 * MARGIN - X_AREA) as f64;
    let half_y = 0.5 * (x1 - x0) * plot_h / plot_w;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        let body = plot::titled(
            &root,
            "Paper Figs 2-3: plan view of the three-axle truck (baseline parameters)",
        )?;
        let h = body.dim_in_pixel().1;
        let (top, strip) = body.split_vertically(h - LEGEND_H);
        let mut c = ChartBuilder::on(&top)
            .margin(MARGIN)
            .x_label_area_size(X_AREA)
            .y_label_area_size(Y_AREA)
            .build_cartesian_2d(x0..x1, -half_y..half_y)
            .map_err(plot::err)?;
        c.configure_mesh()
            .x_desc("x, forward of the chassis CoG (m)")
            .y_desc("y, left (m)")
            .x_label_formatter(&plot::tick)
            .y_label_formatter(&plot::tick)
            .label_style((FONT, 13))
            .axis_desc_style((FONT, 15))
            .light_line_style(RGBColor(240, 240, 240))
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()
            .map_err(plot::err)?;
        // Labels: chassis at its lower left, carriage at its lower left inside, cab at
        // its lower right inside, clear of the mount labels.
        let fills = [
            (
                chassis,
                RGBColor(150, 150, 150),
                "chassis",
                (chassis[0].0 + 0.05, chassis[0].1 + 0.16),
            ),
            (
                car,
                PALETTE[1],
                "carriage",
                (car[0].0 + 0.05, car[0].1 + 0.35),
            ),
            (cab, PALETTE[0], "cab", (cab[0].0 + 0.45, cab[1].1 - 0.06)),
        ];
        for (r, col, name, at) in fills {
            c.draw_series([Rectangle::new(r, col.mix(0.15).filled())])
                .map_err(plot::err)?;
            c.draw_series([Rectangle::new(r, col.stroke_width(2))])
                .map_err(plot::err)?;
            c.draw_series([Text::new(name, at, (FONT, 16).into_font().color(&col))])
                .map_err(plot::err)?;
        }
        let small = (FONT, 12).into_font().color(&BLACK);
        for e in &layout.elements {
            let p = (e.global[0], e.global[1]);
            let (col, m) = match e.upper {
                CHASSIS => (BLACK, Marker::Square),
                CAB => (PALETTE[0], Marker::Triangle),
                _ => (PALETTE[3], Marker::Circle),
            };
            match m {
                Marker::Square => c
                    .draw_series([
                        EmptyElement::at(p) + Rectangle::new([(-5, -5), (5, 5)], col.filled())
                    ])
                    .map(|_| ())
                    .map_err(plot::err)?,
                Marker::Triangle => c
                    .draw_series([TriangleMarker::new(p, 6, col.filled())])
                    .map(|_| ())
                    .map_err(plot::err)?,
                _ => c
                    .draw_series([Circle::new(p, 5, col.filled())])
                    .map(|_| ())
                    .map_err(plot::err)?,
            }
            // Labels outside the body, above for the left side and below for the right.
            let dy = if e.global[1] > 0.0 { -22 } else { 8 };
            c.draw_series([
                EmptyElement::at(p) + Text::new(short(&e.name), (-8, dy), small.clone())
            ])
            .map_err(plot::err)?;
        }
        let names = ["chassis CoG", "cab CoG", "carriage CoG"];
        for (k, xy) in layout.cog.iter().enumerate() {
            let p = (xy[0], xy[1]);
            c.draw_series([EmptyElement::at(p)
                + Circle::new((0, 0), 7, BLACK.stroke_width(2))
                + Cross::new((0, 0), 7, BLACK.stroke_width(2))
                + Text::new(
                    names[k],
                    (-30, if k == 2 { -24 } else { 10 }),
                    small.clone(),
                )])
            .map_err(plot::err)?;
        }
        let entry = |label: &str, color: usize, marker: Marker| Series {
            label: label.into(),
            points: vec![],
            color,
            marker,
            line: false,
            dashed: false,
            faint: false,
        };
        // The legend colours are indices into PALETTE; suspensions are drawn in black,
        // so their legend entry uses its own sample below.
        let legend = [
            entry("cab mount C1-C4 (on chassis)", 0, Marker::Triangle),
            entry("carriage mount M1-M8 (on chassis)", 3, Marker::Circle),
        ];
        plot::draw_legend(&strip, &legend, 3)?;
        let (w, _) = strip.dim_in_pixel();
        let col_w = (w as i32 - 100) / 3;
        let x = 90 + 2 * col_w;
        strip
            .draw(&Rectangle::new([(x - 5, 11), (x + 5, 21)], BLACK.filled()))
            .map_err(plot::err)?;
        strip
            .draw(&Text::new(
                "suspension S1-S4 (to ground)",
                (x + 22, 8),
                (FONT, 15).into_font().color(&BLACK),
            ))
            .map_err(plot::err)?;
        let y2 = 38;
        strip
            .draw(
                &(EmptyElement::at((90, y2))
                    + Circle::new((0, 0), 7, BLACK.stroke_width(2))
                    + Cross::new((0, 0), 7, BLACK.stroke_width(2))),
            )
            .map_err(plot::err)?;
        strip
            .draw(&Text::new(
                "body CoG;  odd index = left (+y), even = right;  body outlines: boxes around their mounts (the paper gives no dimensions)",
                (112, y2 - 8),
                (FONT, 15).into_font().color(&BLACK),
            ))
            .map_err(plot::err)?;
        root.present().map_err(plot::err)?;
    }
    Ok(svg)
}
