//! The parameter groups of the paper's sweep figures (Figs 5-14).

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
    fn figure_groups_name_parameters_of_the_truck() {
        for g in FIGURE_GROUPS {
            for c in g.curves {
                for p in c.params {
                    assert!(crate::registry::lookup(p).is_some(), "{p}");
                }
            }
        }
    }
}
