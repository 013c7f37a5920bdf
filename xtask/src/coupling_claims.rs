//! Rows C1-C15 (paper §4.5-4.7, Figs 5-14), computed from the sweeps.
//!
//! A percentage is the change over the whole sweep, `Δ = 100 (γ(1.1 x₀) − γ(0.9 x₀)) / γ(x₀)`:
//! the paper's percentages are for a ±10 % change (a 20 % span).

use anyhow::Result;

use crate::sweeps::Sweeps;
use crate::verdict::{Part, Row};

const UP: f64 = 1.0;
const DOWN: f64 = -1.0;

/// The rows C1-C15.
pub fn rows(s: &Sweeps) -> Result<Vec<Row>> {
    let cab = |fig: u32, l: &str| s.curve(fig, l).map(|c| c.cab_span());
    let car = |fig: u32, l: &str| s.curve(fig, l).map(|c| c.car_span());
    let mut rows = Vec::new();

    // C1: the smallest γ_car / γ_cab over every point of Figs 5-8.
    let mut min_ratio = f64::INFINITY;
    for f in s.figures.iter().filter(|f| (5..=8).contains(&f.figure)) {
        for c in &f.curves {
            for p in &c.sweep.points {
                min_ratio = min_ratio.min(p.coefficients.gamma[1] / p.coefficients.gamma[0]);
            }
        }
    }
    let g0 = &s.figures[0].curves[0].sweep.reference;
    rows.push(Row::from_parts(
        "C1",
        "5-8",
        "γ_car is much larger than γ_cab",
        &[Part::holds(
            format!(
                "baseline γ_cab = {}, γ_car = {}; smallest γ_car/γ_cab over Figs 5-8 = {}",
                covib_format::sig(g0.gamma[0], 4),
                covib_format::sig(g0.gamma[1], 4),
                covib_format::sig(min_ratio, 3)
            ),
            min_ratio >= 10.0,
        )],
        "\"Much larger\" read as at least ten times, at every point of Figs 5-8.",
    ));

    rows.push(Row::from_parts(
        "C2",
        "5",
        "γ_cab rises 30.8 % as l11 increases",
        &[Part::signed("l11: Δγ_cab", 30.8, cab(5, "l11")?)],
        "",
    ));
    rows.push(Row::from_parts(
        "C3",
        "5",
        "γ_cab falls 4.3 % as l12 increases",
        &[Part::signed("l12: Δγ_cab", -4.3, cab(5, "l12")?)],
        "",
    ));
    rows.push(Row::from_parts(
        "C4",
        "5",
        "l13 and l14 both raise γ_cab; +20 % in them gives +5.2 %",
        &[
            Part::direction("l13 alone: Δγ_cab", UP, cab(5, "l13")?),
            Part::direction("l14 alone: Δγ_cab", UP, cab(5, "l14")?),
            Part::signed("l13 and l14 together: Δγ_cab", 5.2, s.l13_l14.cab_span()),
        ],
        "\"+20 % in them\" read as both lateral distances changed together (a joint sweep, \
         not drawn in Fig 5).",
    ));
    let mut c5 = Vec::new();
    for l in ["l11", "l12", "l13", "l14"] {
        let (a, b) = (cab(5, l)?, car(5, l)?);
        c5.push(Part::holds(
            format!(
                "{l}: Δγ_car {} against Δγ_cab {} (paper: opposite signs)",
                covib_format::pct(b, 2),
                covib_format::pct(a, 3)
            ),
            a * b < 0.0,
        ));
        c5.push(Part::bound(&format!("{l}: |Δγ_car|"), 1.0, b));
    }
    rows.push(Row::from_parts(
        "C5",
        "5",
        "cab mount positions move γ_car the other way, by less than 1 %",
        &c5,
        "",
    ));
    let mut c6 = Vec::new();
    for l in ["l21", "l22", "l23", "l24", "l25", "l26", "l27", "l28"] {
        c6.push(Part::direction(&format!("{l}: Δγ_cab"), DOWN, cab(6, l)?));
        c6.push(Part::direction(&format!("{l}: Δγ_car"), UP, car(6, l)?));
    }
    rows.push(Row::from_parts(
        "C6",
        "6",
        "γ_cab falls as carriage mount distances increase; γ_car rises",
        &c6,
        "All eight carriage-mount distances l21-l28.",
    ));
    rows.push(Row::from_parts(
        "C7",
        "6",
        "l23 7.3 %, l24 7.5 %; l21 and l22 \"both 5.63 %\" (also \"5.63 % lateral, 5.59 % \
         longitudinal\")",
        &[
            Part::signed("l23: Δγ_car", 7.3, car(6, "l23")?),
            Part::signed("l24: Δγ_car", 7.5, car(6, "l24")?),
            Part::signed("l21: Δγ_car", 5.63, car(6, "l21")?),
            Part::signed("l22: Δγ_car", 5.63, car(6, "l22")?),
        ],
        &format!(
            "The paper never names the coefficient: γ_car is our reading (CLAIMS.md), with the \
             rising sign of C6. The paper contradicts itself on l21, l22 (5.63 % and 5.59 %); \
             both are within the same factor, we compare with 5.63 %. For information, not \
             part of the verdict: on γ_cab our l23, l24, l21, l22 give {}, {}, {}, {}.",
            covib_format::pct(cab(6, "l23")?, 3),
            covib_format::pct(cab(6, "l24")?, 3),
            covib_format::pct(cab(6, "l21")?, 3),
            covib_format::pct(cab(6, "l22")?, 3)
        ),
    ));
    let mut c8 = Vec::new();
    for l in ["l3", "l4"] {
        c8.push(Part::direction(&format!("{l}: Δγ_cab"), DOWN, cab(7, l)?));
        c8.push(Part::direction(&format!("{l}: Δγ_car"), DOWN, car(7, l)?));
    }
    for l in ["l1", "l2", "l3", "l4"] {
        c8.push(Part::bound(&format!("{l}: |Δγ_cab|"), 1.0, cab(7, l)?));
        c8.push(Part::bound(&format!("{l}: |Δγ_car|"), 1.0, car(7, l)?));
    }
    rows.push(Row::from_parts(
        "C8",
        "7",
        "both γ fall as the suspension span l3, l4 increases; l1-l4 each change both by < 1 % \
         for a 20 % variation",
        &c8,
        "",
    ));
    let (l5, l6) = (cab(8, "l5")?, cab(8, "l6")?);
    rows.push(Row::from_parts(
        "C9",
        "8",
        "l5 moves γ_cab most of the CoG positions (3.2 %), upward as l5 grows",
        &[
            Part::signed("l5: Δγ_cab", 3.2, l5),
            Part::holds(
                format!("|Δγ_cab| of l5 > that of l6 ({})", covib_format::pct(l6, 2)),
                l5.abs() > l6.abs(),
            ),
        ],
        "",
    ));
    let (fc, fr) = ("k_sus1,2 (front)", "k_sus3,4 (rear)");
    let rear_max = if cab(9, fr)?.abs() >= car(9, fr)?.abs() {
        cab(9, fr)?
    } else {
        car(9, fr)?
    };
    rows.push(Row::from_parts(
        "C10",
        "9",
        "both γ fall as suspension stiffness increases, each by < 1 %; rear 0.15 %",
        &[
            Part::direction("k_sus1,2: Δγ_cab", DOWN, cab(9, fc)?),
            Part::direction("k_sus1,2: Δγ_car", DOWN, car(9, fc)?),
            Part::direction("k_sus3,4: Δγ_cab", DOWN, cab(9, fr)?),
            Part::direction("k_sus3,4: Δγ_car", DOWN, car(9, fr)?),
            Part::bound("k_sus1,2: |Δγ_cab|", 1.0, cab(9, fc)?),
            Part::bound("k_sus1,2: |Δγ_car|", 1.0, car(9, fc)?),
            Part::bound("k_sus3,4: |Δγ_cab|", 1.0, cab(9, fr)?),
            Part::bound("k_sus3,4: |Δγ_car|", 1.0, car(9, fr)?),
            Part::magnitude("k_sus3,4: larger of |Δγ_cab|, |Δγ_car|", 0.15, rear_max),
        ],
        "Pairs swept together (both sides). The paper does not say which γ the 0.15 % is: we \
         take the larger.",
    ));
    let (kf, kr) = ("k_cab1,2 (front)", "k_cab3,4 (rear)");
    rows.push(Row::from_parts(
        "C11",
        "10",
        "cab mount stiffness: front 23.8 %, rear 4.7 % on γ_cab; γ_car moves < 1 %",
        &[
            Part::signed("k_cab1,2: Δγ_cab", 23.8, cab(10, kf)?),
            Part::magnitude("k_cab3,4: Δγ_cab", 4.7, cab(10, kr)?),
            Part::bound("k_cab1,2: |Δγ_car|", 1.0, car(10, kf)?),
            Part::bound("k_cab3,4: |Δγ_car|", 1.0, car(10, kr)?),
        ],
        "Front: the paper says raising it gives \"a great increment\" (positive); the rear's \
         sign is not stated.",
    ));
    let c12 = [
        ("k_car1,2 (front)", 6.4),
        ("k_car5,6 (middle rear)", 6.7),
        ("k_car3,4 (middle front)", 3.8),
        ("k_car7,8 (rear)", 3.6),
    ];
    let mut p12 = Vec::new();
    for (l, v) in c12 {
        let short = l.split(' ').next().unwrap_or(l);
        p12.push(Part::signed(&format!("{short}: Δγ_cab"), -v, cab(11, l)?));
    }
    for (l, _) in c12 {
        let short = l.split(' ').next().unwrap_or(l);
        p12.push(Part::bound(&format!("{short}: |Δγ_car|"), 0.2, car(11, l)?));
    }
    rows.push(Row::from_parts(
        "C12",
        "11",
        "carriage mount stiffness lowers γ_cab: front 6.4 %, middle rear 6.7 %, middle front \
         3.8 %, rear 3.6 %; on γ_car all < 0.2 %",
        &p12,
        "",
    ));
    let mut p13 = Vec::new();
    for l in ["m_cab", "ix_cab", "iy_cab"] {
        p13.push(Part::direction(&format!("{l}: Δγ_cab"), DOWN, cab(12, l)?));
    }
    for l in ["m_car", "ix_car", "iy_car"] {
        p13.push(Part::direction(&format!("{l}: Δγ_car"), DOWN, car(13, l)?));
    }
    rows.push(Row::from_parts(
        "C13",
        "12-13",
        "γ_cab (γ_car) falls as cab (carriage) inertia grows",
        &p13,
        "Inertia read as the mass and both moments of inertia.",
    ));
    let mut p14 = Vec::new();
    for l in ["m_cha", "ix_cha", "iy_cha"] {
        p14.push(Part::direction(&format!("{l}: Δγ_cab"), UP, cab(14, l)?));
        p14.push(Part::direction(&format!("{l}: Δγ_car"), UP, car(14, l)?));
    }
    rows.push(Row::from_parts(
        "C14",
        "14",
        "both γ rise as chassis inertia grows",
        &p14,
        "The chassis mass and inertias are assumed values (MODEL.md §3), not the paper's.",
    ));
    let mut inertias = Vec::new();
    for (fig, names) in [
        (12, ["m_cab", "ix_cab", "iy_cab"]),
        (13, ["m_car", "ix_car", "iy_car"]),
        (14, ["m_cha", "ix_cha", "iy_cha"]),
    ] {
        for l in names {
            inertias.push((l, cab(fig, l)?));
        }
    }
    inertias.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()).then(a.0.cmp(b.0)));
    let mut top: Vec<&str> = inertias.iter().take(3).map(|x| x.0).collect();
    let order = top.join(", ");
    top.sort_unstable();
    rows.push(Row::from_parts(
        "C15",
        "12-14",
        "the three most sensitive inertias for γ_cab: iy_cab 12.2 %, iy_car 9.3 %, ix_cha 8.0 %",
        &[
            Part::signed("iy_cab: Δγ_cab", -12.2, cab(12, "iy_cab")?),
            Part::magnitude("iy_car: Δγ_cab", 9.3, cab(13, "iy_car")?),
            Part::signed("ix_cha: Δγ_cab", 8.0, cab(14, "ix_cha")?),
            Part::holds(
                format!("our top three by |Δγ_cab|: {order}"),
                top == ["ix_cha", "iy_cab", "iy_car"],
            ),
        ],
        "Signs from C13 (iy_cab lowers γ_cab) and C14 (ix_cha raises it); the sign of iy_car \
         on γ_cab is not stated.",
    ));
    Ok(rows)
}

/// The paper's two conflicts (CLAIMS.md): C8 against Table 2's carriage rank 1 (l4) and
/// C10 against its rank 6 (k_sus3(4)). Appends to the four rows' notes what the paper
/// says and what our numbers say; `car_share(names)` is our contribution of those
/// variables (summed) to `γ_car`, %.
pub fn conflict_notes(
    rows: &mut [Row],
    s: &Sweeps,
    car_share: &dyn Fn(&[&str]) -> f64,
) -> Result<()> {
    let l4 = s.curve(7, "l4")?.car_span();
    let ks = s.curve(9, "k_sus3,4 (rear)")?.car_span();
    let (sl4, sks) = (car_share(&["l4"]), car_share(&["k_sus3", "k_sus4"]));
    let explain = |what: &str, delta: f64, share: f64, paper: &str| {
        format!(
            "Conflict in the paper: {paper}. Our model has both: {what} changes γ_car by only \
             {} over its ±10 % yet takes {} % of the regression's total for γ_car. A \
             contribution is a share of the (small) total variation of γ_car, not a \
             percentage change, so the two statements need not contradict each other.",
            covib_format::pct(delta, 2),
            covib_format::sig(share, 3)
        )
    };
    let c8 = explain(
        "l4",
        l4,
        sl4,
        "C8 (§4.5) says l1-l4 change both γ by < 1 %, while Table 2 ranks l4 first for the \
         carriage (15.60 %)",
    );
    let c10 = explain(
        "k_sus3,4",
        ks,
        sks,
        "C10 (§4.6) says suspension stiffness changes both γ by < 1 %, while Table 2 ranks \
         k_sus3(4) sixth for the carriage (8.06 %)",
    );
    for r in rows.iter_mut() {
        let note = match r.id.as_str() {
            "C8" | "T2-carriage-1" => &c8,
            "C10" | "T2-carriage-6" => &c10,
            _ => continue,
        };
        if !r.note.is_empty() {
            r.note
                .push_str(if r.note.ends_with('.') { " " } else { ". " });
        }
        r.note.push_str(note);
    }
    Ok(())
}
