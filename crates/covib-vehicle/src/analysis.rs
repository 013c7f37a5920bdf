//! The coupling analysis of the truck by name: `γ_cab, γ_car, λ_cab, λ_car` and the modes
//! (paper eqs 26, 28, 58-62), through `covib-system`'s generic analysis of the file.

use covib_coupling::{Coefficients, Mode, StateSpace};
use covib_system::CouplingRunner;

use crate::{Params, Result, model};

/// Coupling (eq 26) and attenuation (eq 28) coefficients of the cab and the carriage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TruckCoefficients {
    /// `γ_cab`: coupling coefficient of the chassis-cab subsystem.
    pub gamma_cab: f64,
    /// `γ_car`: coupling coefficient of the chassis-carriage subsystem.
    pub gamma_car: f64,
    /// `λ_cab = ‖H(D_coupled)‖₂ / ‖H(D_coupled − A_cab)‖₂` (as written; docs/MODEL.md §2).
    pub lambda_cab: f64,
    /// `λ_car = ‖H(D_coupled)‖₂ / ‖H(D_coupled − A_car)‖₂`.
    pub lambda_car: f64,
}

impl TruckCoefficients {
    /// From the file's subsystem order: cab, then carriage.
    pub fn from_coefficients(c: &Coefficients) -> Self {
        TruckCoefficients {
            gamma_cab: c.gamma[0],
            gamma_car: c.gamma[1],
            lambda_cab: c.lambda[0],
            lambda_car: c.lambda[1],
        }
    }
}

/// The coefficients and the modes of `D_coupled`.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    /// The four coefficients.
    pub coefficients: TruckCoefficients,
    /// One entry per oscillatory pair and per real eigenvalue of `D_coupled`, sorted by
    /// frequency (docs/MODEL.md §2).
    pub modes: Vec<Mode>,
}

/// The state-space model of the truck (eqs 58-62): basis chassis, couplings cab and
/// carriage, states `(ż, α̇, β̇, z, α, β)` per body in the order chassis, cab, carriage.
///
/// # Errors
/// A value that breaks a rule of the file.
pub fn state_space(p: &Params) -> Result<StateSpace> {
    let asm = crate::truck::assemble(p)?;
    Ok(StateSpace::new(&asm, "chassis", &["cab", "carriage"])?)
}

/// The truck's coefficients and modes by the reference path.
///
/// # Errors
/// A value that breaks a rule of the file; a coupling error, including a coupling set that
/// is not asymptotically stable (there is then no attenuation coefficient: the error names
/// the eigenvalue).
pub fn analyze(p: &Params) -> Result<Analysis> {
    let m = model();
    let ev = m.evaluate(p.values())?;
    let c = m
        .coupling_analysis(&ev)?
        .expect("the truck file has a [coupling] section");
    let lambda = c.lambda?;
    Ok(Analysis {
        coefficients: TruckCoefficients::from_coefficients(&Coefficients {
            gamma: c.gamma,
            lambda,
        }),
        modes: c.modes,
    })
}

/// A reusable workspace for many analyses (the fast path of the design study).
#[derive(Debug, Clone, Default)]
pub struct TruckAnalyzer {
    runner: CouplingRunner,
}

impl TruckAnalyzer {
    /// A new workspace.
    pub fn new() -> Self {
        Self::default()
    }

    /// `γ` and `λ` of the cab and the carriage for `p` (fast path; agrees with
    /// [`analyze`] to round-off).
    ///
    /// # Errors
    /// As [`analyze`].
    pub fn coefficients(&mut self, p: &Params) -> Result<TruckCoefficients> {
        let c = self.runner.coefficients(model(), p.values())?;
        Ok(TruckCoefficients::from_coefficients(c))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn coeffs(p: &Params) -> TruckCoefficients {
        analyze(p).unwrap().coefficients
    }

    fn scaled(name: &str, factor: f64) -> Params {
        let mut p = Params::baseline();
        let v = p[name];
        p.set(name, v * factor).unwrap();
        p
    }

    #[test]
    fn carriage_couples_much_more_than_cab() {
        // Paper §4.5 (claim C1): γ_car is much larger than γ_cab.
        let c = coeffs(&Params::baseline());
        assert!(c.gamma_car > 10.0 * c.gamma_cab, "{c:?}");
    }

    #[test]
    fn l11_raises_and_iy_cab_lowers_gamma_cab() {
        // Paper §4.5 (C2): γ_cab rises as l11 grows; §4.7 (C13, C15): it falls as the cab
        // pitch inertia grows.
        let base = coeffs(&Params::baseline()).gamma_cab;
        assert!(coeffs(&scaled("l11", 1.1)).gamma_cab > base);
        assert!(coeffs(&scaled("l11", 0.9)).gamma_cab < base);
        assert!(coeffs(&scaled("iy_cab", 1.1)).gamma_cab < base);
    }

    #[test]
    fn fast_path_agrees_with_reference() {
        let mut fast = TruckAnalyzer::new();
        for p in [Params::baseline(), scaled("k_cab1", 1.1), scaled("l4", 0.9)] {
            let a = coeffs(&p);
            let b = fast.coefficients(&p).unwrap();
            for (x, y) in [
                (a.gamma_cab, b.gamma_cab),
                (a.gamma_car, b.gamma_car),
                (a.lambda_cab, b.lambda_cab),
                (a.lambda_car, b.lambda_car),
            ] {
                assert!((x - y).abs() <= 1e-9 * x.abs(), "{x} vs {y}");
            }
        }
    }

    #[test]
    fn baseline_modes_are_seven_pairs_and_four_real() {
        // docs/MODEL.md §2: at baseline the cab's roll and pitch are overdamped: 7 pairs
        // and 4 real eigenvalues, 11 entries.
        let modes = analyze(&Params::baseline()).unwrap().modes;
        assert_eq!(modes.len(), 11);
        assert_eq!(modes.iter().filter(|m| m.oscillatory).count(), 7);
        assert!(
            modes
                .windows(2)
                .all(|w| w[0].frequency_hz <= w[1].frequency_hz)
        );
    }

    #[test]
    fn undamped_truck_has_no_attenuation_coefficient() {
        let mut p = Params::baseline();
        for (i, s) in crate::registry::all().iter().enumerate() {
            if s.name.starts_with("c_") {
                p.set_at(i, 0.0).unwrap();
            }
        }
        let e = analyze(&p).unwrap_err();
        assert!(
            e.to_string().contains("Hurwitz") || e.to_string().contains("stable"),
            "{e}"
        );
    }
}
