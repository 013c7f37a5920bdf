//! Parameter values of the truck by name: the file's baseline, overridden by a (partial)
//! JSON object.

use covib_system::{Parameter, Problem, Problems};

use crate::error::Result;
use crate::{ORIGIN, model};

/// A value for every parameter of the truck, indexed like [`crate::registry::all`].
///
/// Every value held satisfies its parameter's rule: [`Params::set`] and the JSON readers
/// check.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    values: Vec<f64>,
}

impl Default for Params {
    fn default() -> Self {
        Self::baseline()
    }
}

fn unknown(name: &str) -> Problems {
    covib_system::Problems {
        origin: ORIGIN.to_string(),
        list: vec![Problem {
            at: None,
            entry: format!("parameter `{name}`"),
            message: format!("unknown parameter{}", model().parameters.unknown_hint(name)),
        }],
    }
}

impl Params {
    /// The embedded truck's values.
    pub fn baseline() -> Self {
        Params {
            values: model().parameters.baseline(),
        }
    }

    /// Values by index (as the file lists the parameters).
    pub fn from_values(values: Vec<f64>) -> Self {
        Params { values }
    }

    /// Every value, indexed like [`crate::registry::all`].
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The value of `name`.
    ///
    /// # Errors
    /// An unknown name, with the closest valid one.
    pub fn get(&self, name: &str) -> Result<f64> {
        let i = model()
            .parameters
            .index(name)
            .ok_or_else(|| unknown(name))?;
        Ok(self.values[i])
    }

    /// Sets `name` to `value` after checking the parameter's rule.
    ///
    /// # Errors
    /// An unknown name or a value the parameter does not admit.
    pub fn set(&mut self, name: &str, value: f64) -> Result<()> {
        let i = model()
            .parameters
            .index(name)
            .ok_or_else(|| unknown(name))?;
        self.set_at(i, value)
    }

    /// The value at index `i`.
    ///
    /// # Panics
    /// If `i` is out of range.
    pub fn at(&self, i: usize) -> f64 {
        self.values[i]
    }

    /// Sets the value at index `i` after checking the rule.
    ///
    /// # Errors
    /// A value the parameter does not admit.
    ///
    /// # Panics
    /// If `i` is out of range.
    pub fn set_at(&mut self, i: usize, value: f64) -> Result<()> {
        let p = &model().parameters.list()[i];
        p.check(value).map_err(|message| Problems {
            origin: ORIGIN.to_string(),
            list: vec![Problem {
                at: None,
                entry: format!("parameter `{}`", p.name),
                message,
            }],
        })?;
        self.values[i] = value;
        Ok(())
    }

    /// Every `(parameter, value)` pair, in file order.
    pub fn iter(&self) -> impl Iterator<Item = (&'static Parameter, f64)> + '_ {
        model()
            .parameters
            .list()
            .iter()
            .zip(self.values.iter().copied())
    }

    /// Parses a JSON object of name → number over the baseline (every problem at once; see
    /// [`covib_system::Parameters::overrides`]). Warnings (values outside their bounds) are
    /// dropped; use the system's `overrides` to see them.
    ///
    /// # Errors
    /// Every problem of the text.
    pub fn from_json_str(text: &str) -> Result<Self> {
        let o = model().parameters.overrides(text, "the configuration")?;
        Ok(Params { values: o.values })
    }

    /// Every value as a JSON object of name → number (keys sorted).
    pub fn to_json(&self) -> serde_json::Value {
        let map: serde_json::Map<String, serde_json::Value> = self
            .iter()
            .map(|(s, v)| (s.name.clone(), serde_json::json!(v)))
            .collect();
        serde_json::Value::Object(map)
    }
}

impl std::ops::Index<&str> for Params {
    type Output = f64;

    /// The value of a parameter of the truck.
    ///
    /// # Panics
    /// If `name` is not a parameter of the truck: this is for code that names parameters
    /// literally. Use [`Params::get`] for names that come from users.
    fn index(&self, name: &str) -> &f64 {
        match model().parameters.index(name) {
            Some(i) => &self.values[i],
            None => panic!("`{name}` is not a parameter of the truck"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Table 1 of the paper: every design variable's range, lower-upper (the baseline is the
    /// midpoint). Pairs the table gives once (`l3, l4`, `k_cab1..2`) are expanded.
    const TABLE_1: &[(&str, f64, f64)] = &[
        ("l1", 2.88, 3.52),
        ("l2", 0.7875, 0.9625),
        ("l3", 0.81, 0.99),
        ("l4", 0.81, 0.99),
        ("l5", 2.4336, 2.9744),
        ("l6", 0.18, 0.22),
        ("l11", 0.8793, 1.0747),
        ("l12", 0.8793, 1.0747),
        ("l13", 0.72, 0.88),
        ("l14", 0.72, 0.88),
        ("l21", 0.99, 1.21),
        ("l22", 0.99, 1.21),
        ("l23", 1.8, 2.2),
        ("l24", 1.8, 2.2),
        ("l25", 0.9, 1.1),
        ("l26", 0.9, 1.1),
        ("l27", 0.9, 1.1),
        ("l28", 0.9, 1.1),
        ("m_cab", 2052.0, 2508.0),
        ("ix_cab", 282.6, 345.4),
        ("iy_cab", 430.2, 525.8),
        ("m_car", 9000.0, 11000.0),
        ("ix_car", 1131.3, 1382.7),
        ("iy_car", 1367.1, 1670.9),
        ("c_cab1", 4770.0, 5830.0),
        ("c_cab2", 4770.0, 5830.0),
        ("c_cab3", 5490.0, 6710.0),
        ("c_cab4", 5490.0, 6710.0),
        ("c_car1", 1170.0, 1430.0),
        ("c_car2", 1170.0, 1430.0),
        ("c_car3", 1170.0, 1430.0),
        ("c_car4", 1170.0, 1430.0),
        ("c_car5", 1170.0, 1430.0),
        ("c_car6", 1170.0, 1430.0),
        ("c_car7", 1170.0, 1430.0),
        ("c_car8", 1170.0, 1430.0),
        ("k_cab1", 43200.0, 52800.0),
        ("k_cab2", 43200.0, 52800.0),
        ("k_cab3", 27000.0, 33000.0),
        ("k_cab4", 27000.0, 33000.0),
        ("k_car1", 4347000.0, 5313000.0),
        ("k_car2", 4347000.0, 5313000.0),
        ("k_car3", 4347000.0, 5313000.0),
        ("k_car4", 4347000.0, 5313000.0),
        ("k_car5", 4347000.0, 5313000.0),
        ("k_car6", 4347000.0, 5313000.0),
        ("k_car7", 4347000.0, 5313000.0),
        ("k_car8", 4347000.0, 5313000.0),
        ("k_sus1", 535851.0, 654929.0),
        ("k_sus2", 535851.0, 654929.0),
        ("k_sus3", 1396980.0, 1707420.0),
        ("k_sus4", 1396980.0, 1707420.0),
    ];

    #[test]
    fn every_table_1_baseline_and_range() {
        let p = Params::baseline();
        assert_eq!(TABLE_1.len(), 52);
        for &(name, lo, hi) in TABLE_1 {
            let (_, s) = crate::registry::lookup(name).unwrap();
            assert_eq!(s.bounds, Some([lo, hi]), "{name}");
            let mid = 0.5 * (lo + hi);
            assert!(
                (p[name] - mid).abs() <= 1e-12 * mid,
                "{name}: {} vs {mid}",
                p[name]
            );
            assert_eq!(s.role, Some(covib_system::Role::Design), "{name}");
        }
        let design: Vec<&str> = crate::registry::design_variables()
            .map(|s| s.name.as_str())
            .collect();
        let table: Vec<&str> = TABLE_1.iter().map(|t| t.0).collect();
        assert_eq!(design, table);
    }

    #[test]
    fn partial_file_changes_only_named_values() {
        let p = Params::from_json_str(r#"{"l11": 1.05, "k_cab1": 50000}"#).unwrap();
        let base = Params::baseline();
        for ((s, v), (_, b)) in p.iter().zip(base.iter()) {
            match s.name.as_str() {
                "l11" => assert_eq!(v, 1.05),
                "k_cab1" => assert_eq!(v, 50000.0),
                _ => assert_eq!(v, b, "{} changed", s.name),
            }
        }
    }

    #[test]
    fn rules_and_names_are_enforced() {
        for (text, rule) in [
            (r#"{"m_cab": 0}"#, "> 0"),
            (r#"{"ix_car": -1}"#, "> 0"),
            (r#"{"k_sus1": -5}"#, ">= 0"),
            (r#"{"c_car3": -0.1}"#, ">= 0"),
            (r#"{"l3": -0.9}"#, ">= 0"),
            (r#"{"k_cab_1": 1}"#, "did you mean `k_cab1`"),
        ] {
            let e = Params::from_json_str(text).unwrap_err();
            assert!(e.to_string().contains(rule), "{text}: {e}");
        }
        let mut p = Params::baseline();
        assert!(
            p.set("k_cab1", f64::NAN)
                .unwrap_err()
                .to_string()
                .contains("finite")
        );
        assert!(p.get("nope").is_err());
        assert_eq!(p, Params::baseline());
        assert_eq!(p["iy_cab"], 478.0);
    }
}
