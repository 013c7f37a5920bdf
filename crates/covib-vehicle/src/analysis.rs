//! The coupling analysis of the truck: `γ_cab, γ_car, λ_cab, λ_car` and the modes
//! (paper eqs 26, 28, 58-62).

use covib_coupling::{Analyzer, Coefficients, Mode, StateSpace};

use crate::layout::BodyId;
use crate::{Params, Result, truck};

/// The basis and the sprung bodies, in coupling order: coupling 1 = cab, 2 = carriage.
const BASIS: &str = "chassis";
const SPRUNG: [&str; 2] = ["cab", "carriage"];

/// Coupling (eq 26) and attenuation (eq 28) coefficients of the cab and the carriage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TruckCoefficients {
    /// `γ_cab`: coupling coefficient of the chassis-cab subsystem.
    pub gamma_cab: f64,
    /// `γ_car`: coupling coefficient of the chassis-carriage subsystem.
    pub gamma_car: f64,
    /// `λ_cab = ‖H(D_coupled)‖₂ / ‖H(D_coupled − A_cab)‖₂` (as written; MODEL.md §2 choice).
    pub lambda_cab: f64,
    /// `λ_car = ‖H(D_coupled)‖₂ / ‖H(D_coupled − A_car)‖₂`.
    pub lambda_car: f64,
}

impl TruckCoefficients {
    fn from(c: &Coefficients) -> Self {
        TruckCoefficients {
            gamma_cab: c.gamma[0],
            gamma_car: c.gamma[1],
            lambda_cab: c.lambda[0],
            lambda_car: c.lambda[1],
        }
    }
}

/// The full analysis: coefficients and modes of `D_coupled`.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    /// The four coefficients.
    pub coefficients: TruckCoefficients,
    /// One entry per oscillatory pair and per real eigenvalue of `D_coupled`, sorted by
    /// frequency (MODEL.md §2).
    pub modes: Vec<Mode>,
}

/// The state-space model of the truck (eqs 58-62): basis chassis, couplings cab and
/// carriage, states `(ż, α̇, β̇, z, α, β)` per body in the order chassis, cab, carriage.
pub fn state_space(p: &Params) -> Result<StateSpace> {
    let asm = truck::assemble(p)?;
    Ok(StateSpace::new(&asm, BASIS, &SPRUNG)?)
}

/// Analyses the truck with the reference (generic) path: coefficients and modes.
///
/// # Errors
/// A mount-model error if the parameters give an invalid system; a coupling error if the
/// coupled or a decoupled state matrix is not asymptotically stable (there is then no
/// attenuation coefficient: the error names the eigenvalue).
pub fn analyze(p: &Params) -> Result<Analysis> {
    let ss = state_space(p)?;
    let gamma = ss.coupling_coefficients();
    let lambda = ss.attenuation_coefficients()?;
    let modes = ss.modes()?;
    Ok(Analysis {
        coefficients: TruckCoefficients::from(&Coefficients { gamma, lambda }),
        modes,
    })
}

/// A reusable workspace for many analyses (the design study's hot path): after the first
/// call it allocates only the assembly.
#[derive(Debug, Clone, Default)]
pub struct TruckAnalyzer {
    analyzer: Analyzer,
    out: Coefficients,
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
        let asm = truck::assemble(p)?;
        self.analyzer
            .analyze_into(&asm, BASIS, &SPRUNG, &mut self.out)?;
        Ok(TruckCoefficients::from(&self.out))
    }
}

/// The coordinates of the coupling model, in state order, as `(body, dof name)`.
pub const COORDINATES: [(BodyId, &str); 9] = [
    (BodyId::Chassis, "bounce"),
    (BodyId::Chassis, "roll"),
    (BodyId::Chassis, "pitch"),
    (BodyId::Cab, "bounce"),
    (BodyId::Cab, "roll"),
    (BodyId::Cab, "pitch"),
    (BodyId::Carriage, "bounce"),
    (BodyId::Carriage, "roll"),
    (BodyId::Carriage, "pitch"),
];

/// The share of each coordinate in the kinetic energy of a mode, `M_jj |φ_j|² / Σ M_kk |φ_k|²`
/// (the mass matrix is diagonal, eqs 35, 42, 47), in [`COORDINATES`] order. It tells which
/// body and motion dominates a mode, independent of the units of the shape's entries.
pub fn kinetic_energy_shares(p: &Params, mode: &Mode) -> [f64; 9] {
    let mass = truck::mass_diagonal(p);
    let mut e = [0.0; 9];
    for (j, v) in e.iter_mut().enumerate() {
        *v = mass[j] * mode.shape.get(j).map_or(0.0, |c| c.norm_sqr());
    }
    let total: f64 = e.iter().sum();
    if total > 0.0 {
        e.iter_mut().for_each(|v| *v /= total);
    }
    e
}

/// The coordinate with the largest kinetic-energy share in `mode`, and that share.
pub fn dominant_motion(p: &Params, mode: &Mode) -> ((BodyId, &'static str), f64) {
    let e = kinetic_energy_shares(p, mode);
    let (j, share) = e
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map_or((0, 0.0), |(j, s)| (j, *s));
    (COORDINATES[j], share)
}

/// The body a coupling index refers to: 0 = cab, 1 = carriage.
pub fn sprung_body(i: usize) -> Option<BodyId> {
    match i {
        0 => Some(BodyId::Cab),
        1 => Some(BodyId::Carriage),
        _ => None,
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
        // MODEL.md §2: at baseline the cab's roll and pitch are overdamped: 7 pairs and 4
        // real eigenvalues, 11 entries.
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
    fn energy_shares_sum_to_one_and_find_the_carriage_bounce() {
        let p = Params::baseline();
        let modes = analyze(&p).unwrap().modes;
        for m in &modes {
            let e = kinetic_energy_shares(&p, m);
            assert!((e.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        }
        // The carriage (10 t on 8 × 4.83 MN/m) bounces near sqrt(8k/m)/2π ≈ 9.9 Hz in
        // isolation; coupled to the chassis, some mode must be dominated by it.
        assert!(modes.iter().any(|m| {
            let ((b, d), share) = dominant_motion(&p, m);
            b == BodyId::Carriage && d == "bounce" && share > 0.3
        }));
    }

    #[test]
    fn undamped_truck_has_no_attenuation_coefficient() {
        let mut p = Params::baseline();
        for s in crate::REGISTRY.iter().filter(|s| s.name.starts_with("c_")) {
            p.set(s.name, 0.0).unwrap();
        }
        let e = analyze(&p).unwrap_err();
        assert!(matches!(e, crate::VehicleError::Coupling(_)), "{e}");
    }
}
