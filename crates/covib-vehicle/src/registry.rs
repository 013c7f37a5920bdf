//! The parameter registry: every name of MODEL.md §3-4 with its meaning, unit, baseline and
//! role. It is the single source of truth read by the CLI, the design study, the xtask
//! tables and the docs.

use serde::Serialize;

/// What a parameter stands for physically; it decides the validity rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// A distance in metres; must be finite and `>= 0`.
    Length,
    /// A mass in kg; must be finite and `> 0`.
    Mass,
    /// A moment of inertia in kg m²; must be finite and `> 0`.
    Inertia,
    /// A viscous damping in N s/m; must be finite and `>= 0`.
    Damping,
    /// A stiffness in N/m; must be finite and `>= 0`.
    Stiffness,
}

impl Quantity {
    /// Whether `value` is physically admissible for this quantity.
    pub fn admits(self, value: f64) -> bool {
        value.is_finite()
            && match self {
                Quantity::Mass | Quantity::Inertia => value > 0.0,
                Quantity::Length | Quantity::Damping | Quantity::Stiffness => value >= 0.0,
            }
    }

    /// The validity rule in words, as error messages state it.
    pub fn rule(self) -> &'static str {
        match self {
            Quantity::Length => "a length must be finite and >= 0",
            Quantity::Mass => "a mass must be finite and > 0",
            Quantity::Inertia => "a moment of inertia must be finite and > 0",
            Quantity::Damping => "a damping must be finite and >= 0",
            Quantity::Stiffness => "a stiffness must be finite and >= 0",
        }
    }
}

/// Where a parameter's value comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// One of the 52 design variables of the paper's Table 1 (baseline = midpoint of its
    /// ±10 % range).
    Design,
    /// Used by the paper's coupling model but never given: an assumed value (MODEL.md §3).
    Assumed,
    /// Used only by the 15-DOF ride model, never given by the paper: an assumed value
    /// (MODEL.md §4).
    RideAssumed,
}

impl Role {
    /// A short label for tables: `design`, `assumed` or `ride-assumed`.
    pub fn label(self) -> &'static str {
        match self {
            Role::Design => "design",
            Role::Assumed => "assumed",
            Role::RideAssumed => "ride-assumed",
        }
    }
}

/// One registered parameter.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ParamSpec {
    /// Canonical name (MODEL.md), e.g. `l11`, `k_cab1`.
    pub name: &'static str,
    /// What it means.
    pub meaning: &'static str,
    /// SI unit.
    pub unit: &'static str,
    /// Baseline value.
    pub baseline: f64,
    /// Physical kind, which fixes the validity rule.
    pub quantity: Quantity,
    /// Where the value comes from.
    pub role: Role,
    /// Whether the parameter is one of the 55 study variables (the 52 design variables and
    /// the chassis mass and inertias; MODEL.md §3 choice).
    pub study: bool,
}

impl ParamSpec {
    /// Lower bound of the study range: 90 % of the baseline (Table 1: ±10 %).
    pub fn lower(&self) -> f64 {
        0.9 * self.baseline
    }

    /// Upper bound of the study range: 110 % of the baseline.
    pub fn upper(&self) -> f64 {
        1.1 * self.baseline
    }
}

const fn p(
    name: &'static str,
    meaning: &'static str,
    baseline: f64,
    quantity: Quantity,
    role: Role,
    study: bool,
) -> ParamSpec {
    let unit = match quantity {
        Quantity::Length => "m",
        Quantity::Mass => "kg",
        Quantity::Inertia => "kg m^2",
        Quantity::Damping => "N s/m",
        Quantity::Stiffness => "N/m",
    };
    ParamSpec {
        name,
        meaning,
        unit,
        baseline,
        quantity,
        role,
        study,
    }
}

use Quantity::{Damping as C, Inertia as I, Length as L, Mass as M, Stiffness as K};
use Role::{Assumed as A, Design as D, RideAssumed as R};

/// Every parameter, in the order of Table 1, then the assumed values.
pub static REGISTRY: [ParamSpec; COUNT] = [
    // Positions (Table 1; MODEL.md §3 layout).
    p(
        "l1",
        "front suspension, longitudinal distance ahead of the chassis CoG",
        3.2,
        L,
        D,
        true,
    ),
    p(
        "l2",
        "middle+rear suspension, longitudinal distance behind the chassis CoG",
        0.875,
        L,
        D,
        true,
    ),
    p(
        "l3",
        "front suspension, lateral distance from the chassis CoG",
        0.9,
        L,
        D,
        true,
    ),
    p(
        "l4",
        "middle+rear suspension, lateral distance from the chassis CoG",
        0.9,
        L,
        D,
        true,
    ),
    p(
        "l5",
        "cab CoG, longitudinal distance ahead of the chassis CoG",
        2.704,
        L,
        D,
        true,
    ),
    p(
        "l6",
        "carriage CoG, longitudinal distance behind the chassis CoG",
        0.2,
        L,
        D,
        true,
    ),
    p(
        "l11",
        "cab front mounts, longitudinal distance ahead of the cab CoG",
        0.977,
        L,
        D,
        true,
    ),
    p(
        "l12",
        "cab rear mounts, longitudinal distance behind the cab CoG",
        0.977,
        L,
        D,
        true,
    ),
    p(
        "l13",
        "cab front mounts, lateral distance from the cab CoG",
        0.8,
        L,
        D,
        true,
    ),
    p(
        "l14",
        "cab rear mounts, lateral distance from the cab CoG",
        0.8,
        L,
        D,
        true,
    ),
    p(
        "l21",
        "carriage middle-front mounts (3, 4), longitudinal distance ahead of the carriage CoG",
        1.1,
        L,
        D,
        true,
    ),
    p(
        "l22",
        "carriage middle-rear mounts (5, 6), longitudinal distance behind the carriage CoG",
        1.1,
        L,
        D,
        true,
    ),
    p(
        "l23",
        "carriage front mounts (1, 2), longitudinal distance ahead of the carriage CoG",
        2.0,
        L,
        D,
        true,
    ),
    p(
        "l24",
        "carriage rear mounts (7, 8), longitudinal distance behind the carriage CoG",
        2.0,
        L,
        D,
        true,
    ),
    p(
        "l25",
        "carriage front mounts (1, 2), lateral distance from the carriage CoG",
        1.0,
        L,
        D,
        true,
    ),
    p(
        "l26",
        "carriage middle-front mounts (3, 4), lateral distance from the carriage CoG",
        1.0,
        L,
        D,
        true,
    ),
    p(
        "l27",
        "carriage middle-rear mounts (5, 6), lateral distance from the carriage CoG",
        1.0,
        L,
        D,
        true,
    ),
    p(
        "l28",
        "carriage rear mounts (7, 8), lateral distance from the carriage CoG",
        1.0,
        L,
        D,
        true,
    ),
    // Inertia.
    p("m_cab", "cab mass", 2280.0, M, D, true),
    p(
        "ix_cab",
        "cab roll moment of inertia (about x)",
        314.0,
        I,
        D,
        true,
    ),
    p(
        "iy_cab",
        "cab pitch moment of inertia (about y)",
        478.0,
        I,
        D,
        true,
    ),
    p("m_car", "carriage mass", 10000.0, M, D, true),
    p(
        "ix_car",
        "carriage roll moment of inertia (about x)",
        1257.0,
        I,
        D,
        true,
    ),
    p(
        "iy_car",
        "carriage pitch moment of inertia (about y)",
        1519.0,
        I,
        D,
        true,
    ),
    // Damping.
    p(
        "c_cab1",
        "cab mount 1 (front left) damping",
        5300.0,
        C,
        D,
        true,
    ),
    p(
        "c_cab2",
        "cab mount 2 (front right) damping",
        5300.0,
        C,
        D,
        true,
    ),
    p(
        "c_cab3",
        "cab mount 3 (rear left) damping",
        6100.0,
        C,
        D,
        true,
    ),
    p(
        "c_cab4",
        "cab mount 4 (rear right) damping",
        6100.0,
        C,
        D,
        true,
    ),
    p(
        "c_car1",
        "carriage mount 1 (front left) damping",
        1300.0,
        C,
        D,
        true,
    ),
    p(
        "c_car2",
        "carriage mount 2 (front right) damping",
        1300.0,
        C,
        D,
        true,
    ),
    p(
        "c_car3",
        "carriage mount 3 (middle-front left) damping",
        1300.0,
        C,
        D,
        true,
    ),
    p(
        "c_car4",
        "carriage mount 4 (middle-front right) damping",
        1300.0,
        C,
        D,
        true,
    ),
    p(
        "c_car5",
        "carriage mount 5 (middle-rear left) damping",
        1300.0,
        C,
        D,
        true,
    ),
    p(
        "c_car6",
        "carriage mount 6 (middle-rear right) damping",
        1300.0,
        C,
        D,
        true,
    ),
    p(
        "c_car7",
        "carriage mount 7 (rear left) damping",
        1300.0,
        C,
        D,
        true,
    ),
    p(
        "c_car8",
        "carriage mount 8 (rear right) damping",
        1300.0,
        C,
        D,
        true,
    ),
    // Stiffness.
    p(
        "k_cab1",
        "cab mount 1 (front left) stiffness",
        48000.0,
        K,
        D,
        true,
    ),
    p(
        "k_cab2",
        "cab mount 2 (front right) stiffness",
        48000.0,
        K,
        D,
        true,
    ),
    p(
        "k_cab3",
        "cab mount 3 (rear left) stiffness",
        30000.0,
        K,
        D,
        true,
    ),
    p(
        "k_cab4",
        "cab mount 4 (rear right) stiffness",
        30000.0,
        K,
        D,
        true,
    ),
    p(
        "k_car1",
        "carriage mount 1 (front left) stiffness",
        4830000.0,
        K,
        D,
        true,
    ),
    p(
        "k_car2",
        "carriage mount 2 (front right) stiffness",
        4830000.0,
        K,
        D,
        true,
    ),
    p(
        "k_car3",
        "carriage mount 3 (middle-front left) stiffness",
        4830000.0,
        K,
        D,
        true,
    ),
    p(
        "k_car4",
        "carriage mount 4 (middle-front right) stiffness",
        4830000.0,
        K,
        D,
        true,
    ),
    p(
        "k_car5",
        "carriage mount 5 (middle-rear left) stiffness",
        4830000.0,
        K,
        D,
        true,
    ),
    p(
        "k_car6",
        "carriage mount 6 (middle-rear right) stiffness",
        4830000.0,
        K,
        D,
        true,
    ),
    p(
        "k_car7",
        "carriage mount 7 (rear left) stiffness",
        4830000.0,
        K,
        D,
        true,
    ),
    p(
        "k_car8",
        "carriage mount 8 (rear right) stiffness",
        4830000.0,
        K,
        D,
        true,
    ),
    p(
        "k_sus1",
        "suspension 1 (front left) stiffness",
        595390.0,
        K,
        D,
        true,
    ),
    p(
        "k_sus2",
        "suspension 2 (front right) stiffness",
        595390.0,
        K,
        D,
        true,
    ),
    p(
        "k_sus3",
        "suspension 3 (middle+rear left) stiffness",
        1552200.0,
        K,
        D,
        true,
    ),
    p(
        "k_sus4",
        "suspension 4 (middle+rear right) stiffness",
        1552200.0,
        K,
        D,
        true,
    ),
    // Assumed values of the coupling model (MODEL.md §3). The chassis mass and inertias are
    // study variables (choice: the paper's Fig 14 and Table 2 vary them).
    p("m_cha", "chassis mass (assumed)", 3500.0, M, A, true),
    p(
        "ix_cha",
        "chassis roll moment of inertia (assumed)",
        800.0,
        I,
        A,
        true,
    ),
    p(
        "iy_cha",
        "chassis pitch moment of inertia (assumed)",
        20000.0,
        I,
        A,
        true,
    ),
    p(
        "c_sus1",
        "suspension 1 (front left) damping (assumed)",
        12000.0,
        C,
        A,
        false,
    ),
    p(
        "c_sus2",
        "suspension 2 (front right) damping (assumed)",
        12000.0,
        C,
        A,
        false,
    ),
    p(
        "c_sus3",
        "suspension 3 (middle+rear left) damping (assumed)",
        24000.0,
        C,
        A,
        false,
    ),
    p(
        "c_sus4",
        "suspension 4 (middle+rear right) damping (assumed)",
        24000.0,
        C,
        A,
        false,
    ),
    // Assumed values of the 15-DOF ride model only (MODEL.md §4).
    p(
        "b_tandem",
        "half spacing of the middle and rear axles around x = -l2 (assumed)",
        0.675,
        L,
        R,
        false,
    ),
    p(
        "y_tyre",
        "tyre lateral position +-y_tyre (assumed)",
        0.95,
        L,
        R,
        false,
    ),
    p("m_ax1", "front axle mass (assumed)", 600.0, M, R, false),
    p("m_ax2", "middle axle mass (assumed)", 900.0, M, R, false),
    p("m_ax3", "rear axle mass (assumed)", 900.0, M, R, false),
    p(
        "ix_ax1",
        "front axle roll moment of inertia (assumed)",
        250.0,
        I,
        R,
        false,
    ),
    p(
        "ix_ax2",
        "middle axle roll moment of inertia (assumed)",
        370.0,
        I,
        R,
        false,
    ),
    p(
        "ix_ax3",
        "rear axle roll moment of inertia (assumed)",
        370.0,
        I,
        R,
        false,
    ),
    p(
        "k_tyre1",
        "front tyre stiffness, per side (assumed)",
        1.2e6,
        K,
        R,
        false,
    ),
    p(
        "k_tyre2",
        "middle tyre stiffness, per side (assumed)",
        2.4e6,
        K,
        R,
        false,
    ),
    p(
        "k_tyre3",
        "rear tyre stiffness, per side (assumed)",
        2.4e6,
        K,
        R,
        false,
    ),
    p(
        "c_tyre1",
        "front tyre damping, per side (assumed; the paper has springs only)",
        0.0,
        C,
        R,
        false,
    ),
    p(
        "c_tyre2",
        "middle tyre damping, per side (assumed; the paper has springs only)",
        0.0,
        C,
        R,
        false,
    ),
    p(
        "c_tyre3",
        "rear tyre damping, per side (assumed; the paper has springs only)",
        0.0,
        C,
        R,
        false,
    ),
];

/// Number of registered parameters.
pub const COUNT: usize = 73;

/// The registered parameter called `name`, with its index in [`REGISTRY`].
pub fn lookup(name: &str) -> Option<(usize, &'static ParamSpec)> {
    // The truck's assembly looks up about a hundred names per design (hot in a study): a
    // hash map built once instead of a linear scan of the 73 names (measured: the assembly
    // 7.5 -> 6.4 µs; a binary search in a sorted table was slower than the scan).
    static INDEX: std::sync::OnceLock<std::collections::HashMap<&'static str, usize>> =
        std::sync::OnceLock::new();
    let index = INDEX.get_or_init(|| {
        REGISTRY
            .iter()
            .enumerate()
            .map(|(i, s)| (s.name, i))
            .collect()
    });
    index.get(name).map(|&i| (i, &REGISTRY[i]))
}

/// The registered name closest to `name` (normalized Levenshtein similarity), for
/// "did you mean" hints; `None` if nothing is reasonably close.
pub fn closest_name(name: &str) -> Option<&'static str> {
    let lower = name.to_ascii_lowercase();
    REGISTRY
        .iter()
        .map(|s| (s.name, strsim::normalized_levenshtein(&lower, s.name)))
        .filter(|&(_, score)| score > 0.3)
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(n, _)| n)
}

/// The 52 Table 1 design variables, in registry order.
pub fn design_variables() -> impl Iterator<Item = &'static ParamSpec> {
    REGISTRY.iter().filter(|s| s.role == Role::Design)
}

/// The 55 study variables (MODEL.md §3 choice), in registry order.
pub fn study_variables() -> impl Iterator<Item = &'static ParamSpec> {
    REGISTRY.iter().filter(|s| s.study)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_match_model_md() {
        assert_eq!(REGISTRY.len(), COUNT);
        // MODEL.md §3: 18 lengths, 6 inertias, 12 dampings, 16 stiffnesses = 52.
        let count = |q: Quantity| design_variables().filter(|s| s.quantity == q).count();
        assert_eq!(count(Quantity::Length), 18);
        assert_eq!(count(Quantity::Mass) + count(Quantity::Inertia), 6);
        assert_eq!(count(Quantity::Damping), 12);
        assert_eq!(count(Quantity::Stiffness), 16);
        assert_eq!(design_variables().count(), 52);
        assert_eq!(study_variables().count(), 55);
    }

    #[test]
    fn names_are_unique() {
        for (i, a) in REGISTRY.iter().enumerate() {
            for b in &REGISTRY[i + 1..] {
                assert_ne!(a.name, b.name);
            }
        }
    }

    #[test]
    fn bounds_reproduce_table_1_ranges() {
        // Table 1 of the paper, lower-upper, for a sample of rows.
        let table1 = [
            ("l1", 2.88, 3.52),
            ("l2", 0.7875, 0.9625),
            ("l5", 2.4336, 2.9744),
            ("l11", 0.8793, 1.0747),
            ("m_cab", 2052.0, 2508.0),
            ("ix_car", 1131.3, 1382.7),
            ("iy_car", 1367.1, 1670.9),
            ("c_cab3", 5490.0, 6710.0),
            ("k_car5", 4347000.0, 5313000.0),
            ("k_sus1", 535851.0, 654929.0),
            ("k_sus4", 1396980.0, 1707420.0),
        ];
        for (name, lo, hi) in table1 {
            let (_, s) = lookup(name).unwrap();
            assert!((s.lower() - lo).abs() <= 1e-9 * lo, "{name} lower");
            assert!((s.upper() - hi).abs() <= 1e-9 * hi, "{name} upper");
        }
    }

    #[test]
    fn closest_name_suggests_a_typo_fix() {
        assert_eq!(closest_name("l111"), Some("l11"));
        assert_eq!(closest_name("kcab1"), Some("k_cab1"));
        assert_eq!(closest_name("M_CAB"), Some("m_cab"));
    }
}
