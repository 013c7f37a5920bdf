//! One-at-a-time sweeps (paper §4.5-4.7, Figs 5-14) and the paper's figure groups.

use crate::analysis::{TruckAnalyzer, TruckCoefficients};
use crate::error::{ParamError, Result, VehicleError};
use crate::{Params, registry};

/// One step of a sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepPoint {
    /// The factor applied to every swept parameter (1 = unswept).
    pub factor: f64,
    /// The coefficients at this step.
    pub coefficients: TruckCoefficients,
    /// `100 (γ_cab / γ_cab,0 − 1)`: percentage change from the unswept value.
    pub gamma_cab_change_pct: f64,
    /// `100 (γ_car / γ_car,0 − 1)`.
    pub gamma_car_change_pct: f64,
}

/// A sweep's result: the unswept coefficients and every step.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// The swept parameter names.
    pub names: Vec<String>,
    /// The coefficients at factor 1.
    pub reference: TruckCoefficients,
    /// Steps from `1 - span` to `1 + span`.
    pub points: Vec<SweepPoint>,
}

/// Sweeps the named parameters together from `(1 − span)` to `(1 + span)` times their value
/// in `base`, in `steps` equal steps (`steps >= 2`).
///
/// # Errors
/// An unknown name (with a suggestion), `span` not in `[0, 1)` or `steps < 2` (as a
/// [`VehicleError::Sweep`]), or an analysis error at some step.
pub fn sweep(base: &Params, names: &[&str], span: f64, steps: usize) -> Result<Sweep> {
    if names.is_empty() {
        return Err(VehicleError::Sweep(
            "--param needs at least one parameter name".into(),
        ));
    }
    let mut idx = Vec::with_capacity(names.len());
    let mut problems = Vec::new();
    for n in names {
        match registry::lookup(n) {
            Some((i, _)) => idx.push(i),
            None => problems.push(ParamError::Unknown {
                name: n.to_string(),
                suggestion: registry::closest_name(n),
            }),
        }
    }
    if !problems.is_empty() {
        return Err(VehicleError::Params(problems));
    }
    if !(span.is_finite() && (0.0..1.0).contains(&span)) {
        return Err(VehicleError::Sweep(format!(
            "span must be in [0, 1) so that every factor 1 ± span stays positive, got {span}"
        )));
    }
    if steps < 2 {
        return Err(VehicleError::Sweep(format!(
            "steps must be at least 2 (the two ends of the range), got {steps}"
        )));
    }
    let mut analyzer = TruckAnalyzer::new();
    let reference = analyzer.coefficients(base)?;
    let mut points = Vec::with_capacity(steps);
    let mut p = base.clone();
    for k in 0..steps {
        let factor = 1.0 - span + 2.0 * span * k as f64 / (steps - 1) as f64;
        for &i in &idx {
            p.set_at(i, base.at(i) * factor)?;
        }
        let c = analyzer.coefficients(&p)?;
        points.push(SweepPoint {
            factor,
            coefficients: c,
            gamma_cab_change_pct: 100.0 * (c.gamma_cab / reference.gamma_cab - 1.0),
            gamma_car_change_pct: 100.0 * (c.gamma_car / reference.gamma_car - 1.0),
        });
    }
    Ok(Sweep {
        names: names.iter().map(|s| s.to_string()).collect(),
        reference,
        points,
    })
}

/// One curve of a paper figure: a label and the parameters swept together.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Curve {
    /// The legend label, e.g. `k_cab1,2 (front)`.
    pub label: &'static str,
    /// The parameters swept together.
    pub params: &'static [&'static str],
}

/// One of the paper's sweep figures (Figs 5-14).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FigureGroup {
    /// The paper's figure number.
    pub figure: u32,
    /// What it shows, after the paper's caption.
    pub title: &'static str,
    /// Its curves.
    pub curves: &'static [Curve],
}

const fn c(label: &'static str, params: &'static [&'static str]) -> Curve {
    Curve { label, params }
}

/// The parameter groups of the paper's Figs 5-14, each curve a ±10 % one-at-a-time sweep.
/// Pairs of mounts that the paper treats as one variable (`K_cab1,2`) are swept together.
pub static FIGURE_GROUPS: &[FigureGroup] = &[
    FigureGroup {
        figure: 5,
        title: "position of the cab mounts",
        curves: &[
            c("l11", &["l11"]),
            c("l12", &["l12"]),
            c("l13", &["l13"]),
            c("l14", &["l14"]),
        ],
    },
    FigureGroup {
        figure: 6,
        title: "position of the carriage mounts",
        curves: &[
            c("l21", &["l21"]),
            c("l22", &["l22"]),
            c("l23", &["l23"]),
            c("l24", &["l24"]),
            c("l25", &["l25"]),
            c("l26", &["l26"]),
            c("l27", &["l27"]),
            c("l28", &["l28"]),
        ],
    },
    FigureGroup {
        figure: 7,
        title: "position of the suspensions",
        curves: &[
            c("l1", &["l1"]),
            c("l2", &["l2"]),
            c("l3", &["l3"]),
            c("l4", &["l4"]),
        ],
    },
    FigureGroup {
        figure: 8,
        title: "position of the substructure centroids",
        curves: &[c("l5", &["l5"]), c("l6", &["l6"])],
    },
    FigureGroup {
        figure: 9,
        title: "stiffness of the suspensions",
        curves: &[
            c("k_sus1,2 (front)", &["k_sus1", "k_sus2"]),
            c("k_sus3,4 (rear)", &["k_sus3", "k_sus4"]),
        ],
    },
    FigureGroup {
        figure: 10,
        title: "stiffness of the cab mounts",
        curves: &[
            c("k_cab1,2 (front)", &["k_cab1", "k_cab2"]),
            c("k_cab3,4 (rear)", &["k_cab3", "k_cab4"]),
        ],
    },
    FigureGroup {
        figure: 11,
        title: "stiffness of the carriage mounts",
        curves: &[
            c("k_car1,2 (front)", &["k_car1", "k_car2"]),
            c("k_car3,4 (middle front)", &["k_car3", "k_car4"]),
            c("k_car5,6 (middle rear)", &["k_car5", "k_car6"]),
            c("k_car7,8 (rear)", &["k_car7", "k_car8"]),
        ],
    },
    FigureGroup {
        figure: 12,
        title: "inertia of the cab",
        curves: &[
            c("m_cab", &["m_cab"]),
            c("ix_cab", &["ix_cab"]),
            c("iy_cab", &["iy_cab"]),
        ],
    },
    FigureGroup {
        figure: 13,
        title: "inertia of the carriage",
        curves: &[
            c("m_car", &["m_car"]),
            c("ix_car", &["ix_car"]),
            c("iy_car", &["iy_car"]),
        ],
    },
    FigureGroup {
        figure: 14,
        title: "inertia of the chassis",
        curves: &[
            c("m_cha", &["m_cha"]),
            c("ix_cha", &["ix_cha"]),
            c("iy_cha", &["iy_cha"]),
        ],
    },
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn factor_one_reproduces_the_reference() {
        let s = sweep(&Params::baseline(), &["l11"], 0.1, 21).unwrap();
        assert_eq!(s.points.len(), 21);
        let mid = s.points[10];
        assert!((mid.factor - 1.0).abs() < 1e-15);
        assert!(mid.gamma_cab_change_pct.abs() < 1e-9);
        assert!((s.points[0].factor - 0.9).abs() < 1e-15);
        assert!((s.points[20].factor - 1.1).abs() < 1e-15);
    }

    #[test]
    fn sweeping_a_pair_moves_both() {
        // Sweeping k_cab1 and k_cab2 together equals setting both by hand.
        let s = sweep(&Params::baseline(), &["k_cab1", "k_cab2"], 0.1, 2).unwrap();
        let mut p = Params::baseline();
        p.set("k_cab1", 48000.0 * 1.1).unwrap();
        p.set("k_cab2", 48000.0 * 1.1).unwrap();
        let direct = crate::analyze(&p).unwrap().coefficients;
        let got = s.points[1].coefficients;
        assert!((got.gamma_cab - direct.gamma_cab).abs() < 1e-12 * direct.gamma_cab);
    }

    #[test]
    fn bad_sweeps_are_errors() {
        let b = Params::baseline();
        assert!(matches!(
            sweep(&b, &["l111"], 0.1, 5),
            Err(VehicleError::Params(_))
        ));
        assert!(matches!(
            sweep(&b, &[], 0.1, 5),
            Err(VehicleError::Sweep(_))
        ));
        let e = sweep(&b, &["l1"], 1.5, 5).unwrap_err();
        assert!(e.to_string().contains("span"), "{e}");
        let e = sweep(&b, &["l1"], f64::NAN, 5).unwrap_err();
        assert!(e.to_string().contains("span"), "{e}");
        let e = sweep(&b, &["l1"], 0.1, 1).unwrap_err();
        assert!(e.to_string().contains("steps"), "{e}");
    }

    #[test]
    fn figure_groups_name_registered_parameters() {
        for g in FIGURE_GROUPS {
            for c in g.curves {
                for p in c.params {
                    assert!(registry::lookup(p).is_some(), "{p}");
                }
            }
        }
    }
}
