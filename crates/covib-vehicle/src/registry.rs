//! The truck's parameters, as its file lists them: names, meanings, units, baselines,
//! bounds, roles and the 55 study flags. There is no second list: this reads the file.

use covib_system::{Parameter, Role};

use crate::model;

/// Every parameter of the truck, in file order (Table 1, then the assumed values).
pub fn all() -> &'static [Parameter] {
    model().parameters.list()
}

/// The parameter called `name`, with its index.
pub fn lookup(name: &str) -> Option<(usize, &'static Parameter)> {
    let params = &model().parameters;
    params.index(name).map(|i| (i, &params.list()[i]))
}

/// The parameter name closest to `name`, for hints.
pub fn closest_name(name: &str) -> Option<&'static str> {
    model().parameters.closest(name)
}

/// The 52 Table 1 design variables, in file order.
pub fn design_variables() -> impl Iterator<Item = &'static Parameter> {
    all().iter().filter(|s| s.role == Some(Role::Design))
}

/// The 55 study variables (docs/MODEL.md §3 choice), in file order.
pub fn study_variables() -> impl Iterator<Item = &'static Parameter> {
    all().iter().filter(|s| s.study)
}

#[cfg(test)]
mod tests {
    use super::*;
    use covib_system::Quantity;

    #[test]
    fn counts_match_the_paper() {
        assert_eq!(all().len(), 73);
        // The paper's conclusions: 18 lengths, 6 inertias, 12 dampings, 16 stiffnesses = 52.
        let count = |q: Quantity| design_variables().filter(|s| s.quantity == Some(q)).count();
        assert_eq!(count(Quantity::Length), 18);
        assert_eq!(count(Quantity::Mass) + count(Quantity::Inertia), 6);
        assert_eq!(count(Quantity::Damping), 12);
        assert_eq!(count(Quantity::Stiffness), 16);
        assert_eq!(design_variables().count(), 52);
        assert_eq!(study_variables().count(), 55);
    }

    #[test]
    fn closest_name_suggests_a_typo_fix() {
        assert_eq!(closest_name("l111"), Some("l11"));
        assert_eq!(closest_name("kcab1"), Some("k_cab1"));
        assert_eq!(closest_name("M_CAB"), Some("m_cab"));
    }
}
