//! Shared plotting: line charts in one or more panels with a common legend strip, heat
//! maps and the colour palette, all rendered to SVG strings (plotters, `sans-serif` text).

use anyhow::{Result, anyhow};
use plotters::coord::Shift;
use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::prelude::*;

/// Width and height of every figure, in pixels.
pub const SIZE: (u32, u32) = (960, 600);

/// Eight colours that stay distinguishable (the Tableau 10 palette, first eight).
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

/// The font family of every text.
pub const FONT: &str = "sans-serif";

/// Marker shapes, cycled with the colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// No marker.
    None,
    /// A filled circle.
    Circle,
    /// A triangle.
    Triangle,
    /// A square.
    Square,
    /// A cross.
    Cross,
}

/// The marker of style index `i`.
pub fn marker(i: usize) -> Marker {
    [
        Marker::Circle,
        Marker::Triangle,
        Marker::Square,
        Marker::Cross,
    ][i % 4]
}

/// One line of a chart.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend label (also the key that merges the legends of several panels).
    pub label: String,
    /// The points, in drawing order.
    pub points: Vec<(f64, f64)>,
    /// Colour index into [`PALETTE`].
    pub color: usize,
    /// Marker at every point.
    pub marker: Marker,
    /// Draw the connecting line.
    pub line: bool,
    /// Dashed line.
    pub dashed: bool,
    /// Thin and half transparent (for noisy estimates under a smooth curve).
    pub faint: bool,
}

impl Series {
    /// A solid line with the marker of its colour index.
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>, color: usize) -> Self {
        Series {
            label: label.into(),
            points,
            color,
            marker: marker(color),
            line: true,
            dashed: false,
            faint: false,
        }
    }
}

/// Axis scaling.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    /// Linear.
    Linear,
    /// Logarithmic (every value must be > 0).
    Log,
}

/// One chart panel.
#[derive(Debug, Clone)]
pub struct Panel {
    /// Panel caption, e.g. `(a) γ_cab`.
    pub caption: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// x scaling.
    pub x_scale: Scale,
    /// y scaling.
    pub y_scale: Scale,
    /// Fixed x range, else from the data.
    pub x_range: Option<(f64, f64)>,
}

impl Panel {
    /// A linear panel without fixed ranges.
    pub fn new(caption: impl Into<String>, x_label: &str, y_label: &str) -> Self {
        Panel {
            caption: caption.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            x_scale: Scale::Linear,
            y_scale: Scale::Linear,
            x_range: None,
        }
    }
}

/// A plotters error as ours: every figure maps its drawing errors through this.
pub fn err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("plotting failed: {e:?}")
}

/// The data range of `values`, padded by 5 % (linear) or a fraction of a decade (log);
/// a degenerate range is widened so that the axis is never empty.
pub fn padded_range(values: impl Iterator<Item = f64>, scale: Scale) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite() && (scale == Scale::Linear || *v > 0.0)) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return if scale == Scale::Log {
            (0.1, 10.0)
        } else {
            (-1.0, 1.0)
        };
    }
    match scale {
        Scale::Linear => {
            let span = hi - lo;
            let pad = if span > 0.0 {
                0.05 * span
            } else {
                0.05 * lo.abs().max(1e-3)
            };
            (lo - pad, hi + pad)
        }
        Scale::Log => {
            let (a, b) = (lo.log10(), hi.log10());
            let pad = (0.05 * (b - a)).max(0.05);
            (10f64.powf(a - pad), 10f64.powf(b + pad))
        }
    }
}

/// Compact tick labels: up to 4 significant digits, no trailing zeros.
pub fn tick(v: &f64) -> String {
    let v = *v;
    // Tick positions are computed; round-off around zero must print as 0.
    if v.abs() < 1e-15 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.1e}");
    }
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

/// Draws `title` over the area and returns the rest.
pub fn titled<'a>(
    root: &DrawingArea<SVGBackend<'a>, Shift>,
    title: &str,
) -> Result<DrawingArea<SVGBackend<'a>, Shift>> {
    root.fill(&WHITE).map_err(err)?;
    root.titled(title, (FONT, 22).into_font().color(&BLACK))
        .map_err(err)
}

/// A figure of line-chart panels on a `rows × cols` grid with one legend strip under
/// them (entries merged by label), as an SVG string.
pub fn line_figure(title: &str, panels: &[Panel], rows: usize, cols: usize) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        let body = titled(&root, title)?;
        let mut legend: Vec<Series> = Vec::new();
        for p in panels {
            for s in &p.series {
                if !s.label.is_empty() && !legend.iter().any(|l| l.label == s.label) {
                    legend.push(s.clone());
                }
            }
        }
        // As many columns as the longest label allows (about 8.5 px per character).
        let longest = legend
            .iter()
            .map(|s| s.label.chars().count())
            .max()
            .unwrap_or(1);
        let per_row = ((SIZE.0 as usize - 100) / (longest * 17 / 2 + 44)).clamp(1, 4);
        let legend_rows = legend.len().div_ceil(per_row);
        let legend_h = 12 + 22 * legend_rows as u32;
        let (h, _) = (body.dim_in_pixel().1, 0);
        let (charts, strip) = body.split_vertically(h.saturating_sub(legend_h));
        let areas = charts.split_evenly((rows, cols));
        for (p, a) in panels.iter().zip(areas.iter()) {
            draw_panel(a, p)?;
        }
        draw_legend(&strip, &legend, per_row)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}

fn draw_panel(area: &DrawingArea<SVGBackend<'_>, Shift>, p: &Panel) -> Result<()> {
    let xs = || p.series.iter().flat_map(|s| s.points.iter().map(|q| q.0));
    let ys = || p.series.iter().flat_map(|s| s.points.iter().map(|q| q.1));
    let (x0, x1) = p.x_range.unwrap_or_else(|| padded_range(xs(), p.x_scale));
    let (y0, y1) = padded_range(ys(), p.y_scale);
    let mut b = ChartBuilder::on(area);
    b.caption(&p.caption, (FONT, 17))
        .margin(8)
        .x_label_area_size(42)
        .y_label_area_size(64);
    match (p.x_scale, p.y_scale) {
        (Scale::Linear, Scale::Linear) => {
            let c = b.build_cartesian_2d(x0..x1, y0..y1).map_err(err)?;
            fill_chart(c, p)
        }
        (Scale::Log, Scale::Log) => {
            let c = b
                .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
                .map_err(err)?;
            fill_chart(c, p)
        }
        (Scale::Linear, Scale::Log) => {
            let c = b
                .build_cartesian_2d(x0..x1, (y0..y1).log_scale())
                .map_err(err)?;
            fill_chart(c, p)
        }
        (Scale::Log, Scale::Linear) => {
            let c = b
                .build_cartesian_2d((x0..x1).log_scale(), y0..y1)
                .map_err(err)?;
            fill_chart(c, p)
        }
    }
}

fn fill_chart<X, Y>(
    mut c: ChartContext<'_, SVGBackend<'_>, Cartesian2d<X, Y>>,
    p: &Panel,
) -> Result<()>
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    c.configure_mesh()
        .x_desc(p.x_label.as_str())
        .y_desc(p.y_label.as_str())
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 15))
        .light_line_style(RGBColor(244, 244, 244))
        .bold_line_style(RGBColor(205, 205, 205))
        .x_labels(8)
        .y_labels(8)
        .draw()
        .map_err(err)?;
    for s in &p.series {
        let color = PALETTE[s.color % PALETTE.len()];
        let style = if s.faint {
            color.mix(0.55).stroke_width(1)
        } else {
            color.stroke_width(2)
        };
        let pts = s.points.clone();
        if s.line {
            if s.dashed {
                c.draw_series(DashedLineSeries::new(pts.clone(), 8, 5, style))
                    .map_err(err)?;
            } else {
                c.draw_series(LineSeries::new(pts.clone(), style))
                    .map_err(err)?;
            }
        }
        draw_markers(&mut c, &pts, s.marker, color)?;
    }
    Ok(())
}

fn draw_markers<X, Y>(
    c: &mut ChartContext<'_, SVGBackend<'_>, Cartesian2d<X, Y>>,
    pts: &[(f64, f64)],
    m: Marker,
    color: RGBColor,
) -> Result<()>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let p = pts.iter().copied();
    match m {
        Marker::None => Ok(()),
        Marker::Circle => c
            .draw_series(p.map(|q| Circle::new(q, 3, color.filled())))
            .map(|_| ())
            .map_err(err),
        Marker::Triangle => c
            .draw_series(p.map(|q| TriangleMarker::new(q, 4, color.filled())))
            .map(|_| ())
            .map_err(err),
        Marker::Square => c
            .draw_series(
                p.map(|q| EmptyElement::at(q) + Rectangle::new([(-3, -3), (3, 3)], color.filled())),
            )
            .map(|_| ())
            .map_err(err),
        Marker::Cross => c
            .draw_series(p.map(|q| Cross::new(q, 4, color.stroke_width(2))))
            .map(|_| ())
            .map_err(err),
    }
}

/// Draws one legend sample (line and marker) with its centre at `(x, y)` in pixels.
pub fn legend_sample(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    s: &Series,
    x: i32,
    y: i32,
) -> Result<()> {
    let color = PALETTE[s.color % PALETTE.len()];
    if s.line {
        if s.dashed {
            for k in 0..3 {
                let a = x - 14 + 11 * k;
                area.draw(&PathElement::new(
                    vec![(a, y), (a + 6, y)],
                    color.stroke_width(2),
                ))
                .map_err(err)?;
            }
        } else {
            area.draw(&PathElement::new(
                vec![(x - 14, y), (x + 14, y)],
                color.stroke_width(2),
            ))
            .map_err(err)?;
        }
    }
    let q = (x, y);
    match s.marker {
        Marker::None => {}
        Marker::Circle => area.draw(&Circle::new(q, 3, color.filled())).map_err(err)?,
        Marker::Triangle => area
            .draw(&TriangleMarker::new(q, 4, color.filled()))
            .map_err(err)?,
        Marker::Square => area
            .draw(&Rectangle::new(
                [(x - 3, y - 3), (x + 3, y + 3)],
                color.filled(),
            ))
            .map_err(err)?,
        Marker::Cross => area
            .draw(&Cross::new(q, 4, color.stroke_width(2)))
            .map_err(err)?,
    }
    Ok(())
}

/// A legend strip: entries in rows of `per_row`, framed.
pub fn draw_legend(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    entries: &[Series],
    per_row: usize,
) -> Result<()> {
    if entries.is_empty() {
        return Ok(());
    }
    let (w, h) = area.dim_in_pixel();
    let (w, h) = (w as i32, h as i32);
    area.draw(&Rectangle::new(
        [(60, 2), (w - 20, h - 4)],
        RGBColor(150, 150, 150).stroke_width(1),
    ))
    .map_err(err)?;
    let col_w = (w - 100) / per_row as i32;
    for (i, s) in entries.iter().enumerate() {
        let (r, c) = ((i / per_row) as i32, (i % per_row) as i32);
        let x = 90 + c * col_w;
        let y = 16 + 22 * r;
        legend_sample(area, s, x, y)?;
        area.draw(&Text::new(
            s.label.clone(),
            (x + 22, y - 8),
            (FONT, 15).into_font().color(&BLACK),
        ))
        .map_err(err)?;
    }
    Ok(())
}

/// The colour of `t ∈ [0, 1]` on a perceptually ordered map (viridis, piecewise linear
/// through five of its anchor colours).
pub fn colormap(t: f64) -> RGBColor {
    const A: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let s = t * 4.0;
    let k = (s.floor() as usize).min(3);
    let f = s - k as f64;
    let (a, b) = (A[k], A[k + 1]);
    let mix = |x: f64, y: f64| (x + (y - x) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}
