//! Where everything sits: the truck's plan layout (MODEL.md §3 table), from the parameters.
//!
//! Axes: `x` forward, `y` left, `z` up; origin at the chassis CoG. Odd element index = left
//! (`+y`), even = right. Every mount and suspension is vertical.

use crate::Params;

/// The three bodies of the coupling model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BodyId {
    /// The chassis: the basis `B`.
    Chassis,
    /// The cab: sprung mass `S1`.
    Cab,
    /// The carriage: sprung mass `S2`.
    Carriage,
}

impl BodyId {
    /// All three, in state order (chassis, cab, carriage).
    pub const ALL: [BodyId; 3] = [BodyId::Chassis, BodyId::Cab, BodyId::Carriage];

    /// The body's name in the assembled system.
    pub fn name(self) -> &'static str {
        match self {
            BodyId::Chassis => "chassis",
            BodyId::Cab => "cab",
            BodyId::Carriage => "carriage",
        }
    }
}

/// A vertical spring-damper of the truck.
#[derive(Debug, Clone, PartialEq)]
pub struct Element {
    /// Its name, e.g. `cab_mount_3`, `suspension_1`.
    pub name: &'static str,
    /// The stiffness parameter's name, e.g. `k_cab3`.
    pub stiffness_param: &'static str,
    /// The damping parameter's name, e.g. `c_cab3`.
    pub damping_param: &'static str,
    /// The sprung (upper) body.
    pub upper: BodyId,
    /// The supporting body, or `None` for the ground (the suspensions in the coupling
    /// model).
    pub lower: Option<BodyId>,
    /// Plan position `(x, y)` relative to the upper body's CoG (m).
    pub local: [f64; 2],
    /// Plan position `(x, y)` relative to the chassis CoG (m).
    pub global: [f64; 2],
}

/// The plan layout of the truck: body CoGs and every element.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// Plan position of each body's CoG relative to the chassis CoG, in [`BodyId::ALL`] order.
    pub cog: [[f64; 2]; 3],
    /// The 4 suspensions, 4 cab mounts and 8 carriage mounts, in that order.
    pub elements: Vec<Element>,
}

const CAB_K: [&str; 4] = ["k_cab1", "k_cab2", "k_cab3", "k_cab4"];
const CAB_C: [&str; 4] = ["c_cab1", "c_cab2", "c_cab3", "c_cab4"];
const CAR_K: [&str; 8] = [
    "k_car1", "k_car2", "k_car3", "k_car4", "k_car5", "k_car6", "k_car7", "k_car8",
];
const CAR_C: [&str; 8] = [
    "c_car1", "c_car2", "c_car3", "c_car4", "c_car5", "c_car6", "c_car7", "c_car8",
];
const SUS_NAME: [&str; 4] = [
    "suspension_1",
    "suspension_2",
    "suspension_3",
    "suspension_4",
];
const CAB_NAME: [&str; 4] = ["cab_mount_1", "cab_mount_2", "cab_mount_3", "cab_mount_4"];
const CAR_NAME: [&str; 8] = [
    "carriage_mount_1",
    "carriage_mount_2",
    "carriage_mount_3",
    "carriage_mount_4",
    "carriage_mount_5",
    "carriage_mount_6",
    "carriage_mount_7",
    "carriage_mount_8",
];
const SUS_K: [&str; 4] = ["k_sus1", "k_sus2", "k_sus3", "k_sus4"];
const SUS_C: [&str; 4] = ["c_sus1", "c_sus2", "c_sus3", "c_sus4"];

impl Layout {
    /// The layout of MODEL.md §3 for these parameters.
    pub fn new(p: &Params) -> Layout {
        let cab = [p["l5"], 0.0];
        let car = [-p["l6"], 0.0];
        let mut elements = Vec::with_capacity(16);
        // Suspensions 1, 2 at (l1, ±l3); 3, 4 at (-l2, ±l4), relative to the chassis CoG.
        let sus = [
            [p["l1"], p["l3"]],
            [p["l1"], -p["l3"]],
            [-p["l2"], p["l4"]],
            [-p["l2"], -p["l4"]],
        ];
        for (i, xy) in sus.into_iter().enumerate() {
            elements.push(Element {
                name: SUS_NAME[i],
                stiffness_param: SUS_K[i],
                damping_param: SUS_C[i],
                upper: BodyId::Chassis,
                lower: None,
                local: xy,
                global: xy,
            });
        }
        // Cab mounts 1, 2 at (l11, ±l13); 3, 4 at (-l12, ±l14), relative to the cab CoG.
        let cab_mounts = [
            [p["l11"], p["l13"]],
            [p["l11"], -p["l13"]],
            [-p["l12"], p["l14"]],
            [-p["l12"], -p["l14"]],
        ];
        for (i, xy) in cab_mounts.into_iter().enumerate() {
            elements.push(Element {
                name: CAB_NAME[i],
                stiffness_param: CAB_K[i],
                damping_param: CAB_C[i],
                upper: BodyId::Cab,
                lower: Some(BodyId::Chassis),
                local: xy,
                global: [cab[0] + xy[0], cab[1] + xy[1]],
            });
        }
        // Carriage mounts, front to rear: (l23, ±l25), (l21, ±l26), (-l22, ±l27),
        // (-l24, ±l28), relative to the carriage CoG (MODEL.md §3; the assignment of
        // l25..l28 to the pairs is a choice).
        let car_mounts = [
            [p["l23"], p["l25"]],
            [p["l23"], -p["l25"]],
            [p["l21"], p["l26"]],
            [p["l21"], -p["l26"]],
            [-p["l22"], p["l27"]],
            [-p["l22"], -p["l27"]],
            [-p["l24"], p["l28"]],
            [-p["l24"], -p["l28"]],
        ];
        for (i, xy) in car_mounts.into_iter().enumerate() {
            elements.push(Element {
                name: CAR_NAME[i],
                stiffness_param: CAR_K[i],
                damping_param: CAR_C[i],
                upper: BodyId::Carriage,
                lower: Some(BodyId::Chassis),
                local: xy,
                global: [car[0] + xy[0], car[1] + xy[1]],
            });
        }
        Layout {
            cog: [[0.0, 0.0], cab, car],
            elements,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_follow_the_paper_equations() {
        // The paper's eqs 38-40 give the chassis-side rows (1, y, -x) of every element with
        // its own length numbering (MODEL.md §3 map: eq l15 -> l5, eq l20 -> l6, eq l16 ->
        // l23, eq l17 -> l24, eq l18 -> l25, eq l23 -> l26, eq l24 -> l27, eq l19 -> l28).
        let p = Params::baseline();
        let l = Layout::new(&p);
        let by = |n: &str| l.elements.iter().find(|e| e.name == n).unwrap().global;
        // eq 39, row 1: x = l11 + l15 = l11 + l5.
        assert_eq!(by("cab_mount_1"), [p["l11"] + p["l5"], p["l13"]]);
        // eq 39, row 4: x = l15 - l12 = l5 - l12, right side.
        assert_eq!(by("cab_mount_4"), [p["l5"] - p["l12"], -p["l14"]]);
        // eq 40, row 1: x = l16 - l20 = l23 - l6, y = l18 = l25.
        assert_eq!(by("carriage_mount_1"), [p["l23"] - p["l6"], p["l25"]]);
        // eq 40, row 3: x = l21 - l20 = l21 - l6, y = eq l23 = l26.
        assert_eq!(by("carriage_mount_3"), [p["l21"] - p["l6"], p["l26"]]);
        // eq 40, row 6: x = -(l22 + l20), y = -(eq l24) = -l27.
        assert_eq!(by("carriage_mount_6"), [-p["l22"] - p["l6"], -p["l27"]]);
        // eq 40, row 8: x = -(l17 + l20) = -(l24 + l6), y = -(l19) = -l28.
        assert_eq!(by("carriage_mount_8"), [-p["l24"] - p["l6"], -p["l28"]]);
        // eq 38: suspensions.
        assert_eq!(by("suspension_2"), [p["l1"], -p["l3"]]);
        assert_eq!(by("suspension_3"), [-p["l2"], p["l4"]]);
        assert_eq!(l.elements.len(), 16);
    }

    #[test]
    fn odd_elements_are_on_the_left() {
        let l = Layout::new(&Params::baseline());
        for e in &l.elements {
            let index: usize = e.name.rsplit('_').next().unwrap().parse().unwrap();
            assert_eq!(e.local[1] > 0.0, index % 2 == 1, "{}", e.name);
        }
    }
}
