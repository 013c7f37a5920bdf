//! Property: every configuration inside the study bounds (all 55 study variables at once,
//! anywhere in their ±10 % ranges) analyzes without error, and the fast path agrees.

use covib_vehicle::{Params, TruckAnalyzer, analyze, registry};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn any_config_inside_the_study_bounds_analyzes(u in proptest::collection::vec(0.0f64..=1.0, 55)) {
        let mut p = Params::baseline();
        for (s, u) in registry::study_variables().zip(&u) {
            p.set(s.name, s.lower() + u * (s.upper() - s.lower())).unwrap();
        }
        let a = analyze(&p).unwrap();
        let c = a.coefficients;
        prop_assert!(c.gamma_cab > 0.0 && c.gamma_car > c.gamma_cab);
        prop_assert!(c.lambda_cab.is_finite() && c.lambda_car.is_finite());
        prop_assert_eq!(a.modes.iter().map(|m| if m.oscillatory { 2 } else { 1 }).sum::<usize>(), 18);
        let fast = TruckAnalyzer::new().coefficients(&p).unwrap();
        for (f, r) in [(fast.lambda_cab, c.lambda_cab), (fast.lambda_car, c.lambda_car), (fast.gamma_cab, c.gamma_cab), (fast.gamma_car, c.gamma_car)] {
            prop_assert!((f - r).abs() <= 1e-9 * r, "fast {f} vs reference {r}: relative {}", (f - r).abs() / r);
        }
    }
}
