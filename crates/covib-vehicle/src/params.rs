//! A set of parameter values: the baseline, overridden by a (partial) JSON file.

use crate::error::{ParamError, Result, VehicleError};
use crate::registry::{self, ParamSpec, REGISTRY};

/// A value for every registered parameter, indexed like [`REGISTRY`].
///
/// Every value held satisfies its parameter's physical rule: construction and
/// [`Params::set`] validate.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    values: [f64; registry::COUNT],
}

impl Default for Params {
    fn default() -> Self {
        Self::baseline()
    }
}

impl Params {
    /// The embedded baseline truck (MODEL.md §3-4).
    pub fn baseline() -> Self {
        let mut values = [0.0; registry::COUNT];
        for (v, s) in values.iter_mut().zip(REGISTRY) {
            *v = s.baseline;
        }
        Params { values }
    }

    /// The value of `name`, or an [`ParamError::Unknown`] error with a suggestion.
    pub fn get(&self, name: &str) -> Result<f64> {
        let (i, _) = lookup_or_err(name)?;
        Ok(self.values[i])
    }

    /// Sets `name` to `value` after checking the parameter's rule.
    pub fn set(&mut self, name: &str, value: f64) -> Result<()> {
        let (i, spec) = lookup_or_err(name)?;
        check(spec, value).map_err(|e| VehicleError::Params(vec![e]))?;
        self.values[i] = value;
        Ok(())
    }

    /// The value at registry index `i` (see [`registry::lookup`]).
    ///
    /// # Panics
    /// If `i >= registry::COUNT`.
    pub fn at(&self, i: usize) -> f64 {
        self.values[i]
    }

    /// Sets the value at registry index `i` after checking the rule.
    pub fn set_at(&mut self, i: usize, value: f64) -> Result<()> {
        let spec = REGISTRY.get(i).ok_or_else(|| {
            VehicleError::Params(vec![ParamError::Unknown {
                name: format!("#{i}"),
                suggestion: None,
            }])
        })?;
        check(spec, value).map_err(|e| VehicleError::Params(vec![e]))?;
        self.values[i] = value;
        Ok(())
    }

    /// Every `(spec, value)` pair, in registry order.
    pub fn iter(&self) -> impl Iterator<Item = (&'static ParamSpec, f64)> + '_ {
        REGISTRY.iter().zip(self.values.iter().copied())
    }

    /// Parses a JSON object of name → number over the baseline.
    ///
    /// Every problem is collected, so that one run reports every bad entry: unknown names
    /// (with the closest valid name), non-numbers, and values that break a rule.
    pub fn from_json_str(text: &str) -> Result<Self> {
        let mut p = Self::baseline();
        p.apply_json_str(text)?;
        Ok(p)
    }

    /// Applies a JSON object of name → number on top of the current values.
    pub fn apply_json_str(&mut self, text: &str) -> Result<()> {
        let value: serde_json::Value =
            serde_json::from_str(text).map_err(|e| VehicleError::Json(e.to_string()))?;
        let obj = match value {
            serde_json::Value::Object(o) => o,
            other => return Err(VehicleError::NotAnObject(json_kind(&other))),
        };
        let mut problems = Vec::new();
        let mut updates = Vec::new();
        for (name, v) in &obj {
            let Some((i, spec)) = registry::lookup(name) else {
                problems.push(ParamError::Unknown {
                    name: name.clone(),
                    suggestion: registry::closest_name(name),
                });
                continue;
            };
            let Some(x) = v.as_f64() else {
                problems.push(ParamError::NotANumber {
                    name: name.clone(),
                    found: describe(v),
                });
                continue;
            };
            match check(spec, x) {
                Ok(()) => updates.push((i, x)),
                Err(e) => problems.push(e),
            }
        }
        if !problems.is_empty() {
            return Err(VehicleError::Params(problems));
        }
        for (i, x) in updates {
            self.values[i] = x;
        }
        Ok(())
    }

    /// Every value as a JSON object of name → number (keys sorted).
    pub fn to_json(&self) -> serde_json::Value {
        let map: serde_json::Map<String, serde_json::Value> = self
            .iter()
            .map(|(s, v)| (s.name.to_string(), serde_json::json!(v)))
            .collect();
        serde_json::Value::Object(map)
    }
}

impl std::ops::Index<&str> for Params {
    type Output = f64;

    /// The value of a registered parameter.
    ///
    /// # Panics
    /// If `name` is not registered: this is for code that names parameters literally. Use
    /// [`Params::get`] for names that come from users.
    fn index(&self, name: &str) -> &f64 {
        match registry::lookup(name) {
            Some((i, _)) => &self.values[i],
            None => panic!("`{name}` is not a registered parameter"),
        }
    }
}

fn lookup_or_err(name: &str) -> Result<(usize, &'static ParamSpec)> {
    registry::lookup(name).ok_or_else(|| {
        VehicleError::Params(vec![ParamError::Unknown {
            name: name.to_string(),
            suggestion: registry::closest_name(name),
        }])
    })
}

fn check(spec: &'static ParamSpec, value: f64) -> std::result::Result<(), ParamError> {
    if spec.quantity.admits(value) {
        Ok(())
    } else {
        Err(ParamError::OutOfRange {
            name: spec.name,
            value,
            rule: spec.quantity.rule(),
        })
    }
}

fn json_kind(v: &serde_json::Value) -> &'static str {
    match v {
        serde_json::Value::Null => "null",
        serde_json::Value::Bool(_) => "a boolean",
        serde_json::Value::Number(_) => "a number",
        serde_json::Value::String(_) => "a string",
        serde_json::Value::Array(_) => "an array",
        serde_json::Value::Object(_) => "an object",
    }
}

fn describe(v: &serde_json::Value) -> String {
    let mut text = v.to_string();
    if text.len() > 40 {
        text.truncate(37);
        text.push_str("...");
    }
    format!("{} ({text})", json_kind(v))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn problems(r: Result<Params>) -> Vec<ParamError> {
        match r {
            Err(VehicleError::Params(p)) => p,
            other => panic!("expected parameter problems, got {other:?}"),
        }
    }

    #[test]
    fn partial_file_changes_only_named_values() {
        let p = Params::from_json_str(r#"{"l11": 1.05, "k_cab1": 50000}"#).unwrap();
        let base = Params::baseline();
        for ((s, v), (_, b)) in p.iter().zip(base.iter()) {
            match s.name {
                "l11" => assert_eq!(v, 1.05),
                "k_cab1" => assert_eq!(v, 50000.0),
                _ => assert_eq!(v, b, "{} changed", s.name),
            }
        }
    }

    #[test]
    fn unknown_name_suggests_the_closest() {
        let p = problems(Params::from_json_str(r#"{"k_cab_1": 1}"#));
        assert_eq!(
            p,
            vec![ParamError::Unknown {
                name: "k_cab_1".into(),
                suggestion: Some("k_cab1")
            }]
        );
        assert!(p[0].to_string().contains("did you mean `k_cab1`"));
    }

    #[test]
    fn non_number_is_named() {
        let p = problems(Params::from_json_str(r#"{"m_cab": "heavy"}"#));
        assert!(matches!(&p[0], ParamError::NotANumber { name, .. } if name == "m_cab"));
        assert!(p[0].to_string().contains("must be a number"));
    }

    #[test]
    fn rules_are_enforced() {
        for (text, name, rule) in [
            (r#"{"m_cab": 0}"#, "m_cab", "> 0"),
            (r#"{"ix_car": -1}"#, "ix_car", "> 0"),
            (r#"{"k_sus1": -5}"#, "k_sus1", ">= 0"),
            (r#"{"c_car3": -0.1}"#, "c_car3", ">= 0"),
            (r#"{"l3": -0.9}"#, "l3", ">= 0"),
        ] {
            let p = problems(Params::from_json_str(text));
            match &p[0] {
                ParamError::OutOfRange { name: n, .. } => assert_eq!(*n, name),
                other => panic!("{other:?}"),
            }
            assert!(p[0].to_string().contains(rule), "{}", p[0]);
        }
    }

    #[test]
    fn non_finite_is_rejected_by_set() {
        let mut p = Params::baseline();
        let e = p.set("k_cab1", f64::NAN).unwrap_err();
        assert!(e.to_string().contains("finite"), "{e}");
        let e = p.set("l1", f64::INFINITY).unwrap_err();
        assert!(e.to_string().contains("finite"), "{e}");
        assert_eq!(p, Params::baseline());
    }

    #[test]
    fn every_problem_is_reported() {
        let p = problems(Params::from_json_str(
            r#"{"bogus": 1, "m_cab": -2, "l1": true}"#,
        ));
        assert_eq!(p.len(), 3);
    }

    #[test]
    fn bad_json_and_non_objects() {
        assert!(matches!(
            Params::from_json_str("{not json"),
            Err(VehicleError::Json(_))
        ));
        assert!(matches!(
            Params::from_json_str("[1, 2]"),
            Err(VehicleError::NotAnObject("an array"))
        ));
    }

    #[test]
    fn index_and_get_agree() {
        let p = Params::baseline();
        assert_eq!(p["iy_cab"], 478.0);
        assert_eq!(p.get("iy_cab").unwrap(), 478.0);
        assert!(p.get("nope").is_err());
    }
}
