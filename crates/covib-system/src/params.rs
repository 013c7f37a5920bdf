//! The parameters of a system: names, values, bounds, units, meanings, roles, and the
//! `--config` overrides over them.

use std::collections::HashMap;

use covib_format::{sig, typed};
use serde::Serialize;

use crate::problem::{Problem, Problems, closest, hint_or_names};
use crate::tree::{self, Format, LineIndex, Value};

/// What a parameter stands for physically; it fixes the values a `--config` may give it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// A distance (m): finite and `>= 0`.
    Length,
    /// A coordinate or any signed number: finite.
    Coordinate,
    /// An angle (any unit the file says): finite.
    Angle,
    /// A mass (kg): finite and `> 0`.
    Mass,
    /// A moment of inertia (kg m²): finite and `> 0`.
    Inertia,
    /// A stiffness (N/m): finite and `>= 0`.
    Stiffness,
    /// A viscous damping (N s/m): finite and `>= 0`.
    Damping,
}

impl Quantity {
    /// The names a file may give, in order.
    pub const NAMES: [(&'static str, Quantity); 7] = [
        ("length", Quantity::Length),
        ("coordinate", Quantity::Coordinate),
        ("angle", Quantity::Angle),
        ("mass", Quantity::Mass),
        ("inertia", Quantity::Inertia),
        ("stiffness", Quantity::Stiffness),
        ("damping", Quantity::Damping),
    ];

    /// Whether `value` is admissible.
    pub fn admits(self, value: f64) -> bool {
        value.is_finite()
            && match self {
                Quantity::Mass | Quantity::Inertia => value > 0.0,
                Quantity::Length | Quantity::Stiffness | Quantity::Damping => value >= 0.0,
                Quantity::Coordinate | Quantity::Angle => true,
            }
    }

    /// The rule in words.
    pub fn rule(self) -> &'static str {
        match self {
            Quantity::Length => "a length must be finite and >= 0",
            Quantity::Coordinate => "a coordinate must be finite",
            Quantity::Angle => "an angle must be finite",
            Quantity::Mass => "a mass must be finite and > 0",
            Quantity::Inertia => "a moment of inertia must be finite and > 0",
            Quantity::Stiffness => "a stiffness must be finite and >= 0",
            Quantity::Damping => "a damping must be finite and >= 0",
        }
    }

    /// The SI unit it is given in by default.
    pub fn default_unit(self) -> &'static str {
        match self {
            Quantity::Length | Quantity::Coordinate => "m",
            Quantity::Angle => "deg",
            Quantity::Mass => "kg",
            Quantity::Inertia => "kg m^2",
            Quantity::Stiffness => "N/m",
            Quantity::Damping => "N s/m",
        }
    }
}

/// Where a parameter's value comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// A design variable (for the truck: one of the paper's Table 1).
    Design,
    /// A value the source uses but does not give: assumed.
    Assumed,
    /// An assumed value used only by the ride model (road and tyres).
    RideAssumed,
}

impl Role {
    /// The names a file may give.
    pub const NAMES: [(&'static str, Role); 3] = [
        ("design", Role::Design),
        ("assumed", Role::Assumed),
        ("ride-assumed", Role::RideAssumed),
    ];

    /// A short label: `design`, `assumed` or `ride-assumed`.
    pub fn label(self) -> &'static str {
        match self {
            Role::Design => "design",
            Role::Assumed => "assumed",
            Role::RideAssumed => "ride-assumed",
        }
    }
}

/// One parameter of a system.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Parameter {
    /// Its name (letters, digits and `_`).
    pub name: String,
    /// Its value in the file (the baseline).
    pub value: f64,
    /// Lower and upper bound of its study range, if given.
    pub bounds: Option<[f64; 2]>,
    /// Its unit as the file says (default from the quantity, else empty).
    pub unit: String,
    /// What it means.
    pub meaning: String,
    /// Whether `covib study` varies it (needs `bounds`).
    pub study: bool,
    /// Where its value comes from, if the file says.
    pub role: Option<Role>,
    /// What it stands for physically, if the file says.
    pub quantity: Option<Quantity>,
}

impl Parameter {
    /// A parameter of this name and nothing else known: value NaN, no bounds, unit,
    /// meaning, role or quantity, not studied.
    pub fn declared(name: &str) -> Self {
        Parameter {
            name: name.to_string(),
            value: f64::NAN,
            bounds: None,
            unit: String::new(),
            meaning: String::new(),
            study: false,
            role: None,
            quantity: None,
        }
    }

    /// Checks `value` against the parameter's quantity (finite if none).
    pub fn check(&self, value: f64) -> Result<(), String> {
        match self.quantity {
            Some(q) if !q.admits(value) => Err(format!("{}, got {}", q.rule(), typed(value))),
            None if !value.is_finite() => {
                Err(format!("a value must be finite, got {}", typed(value)))
            }
            _ => Ok(()),
        }
    }

    /// The lower bound of the study range (the value itself without bounds).
    pub fn lower(&self) -> f64 {
        self.bounds.map_or(self.value, |b| b[0])
    }

    /// The upper bound of the study range (the value itself without bounds).
    pub fn upper(&self) -> f64 {
        self.bounds.map_or(self.value, |b| b[1])
    }

    /// A warning if `value` lies outside the bounds, else `None`.
    pub fn bounds_warning(&self, value: f64) -> Option<String> {
        let [lo, hi] = self.bounds?;
        if value >= lo && value <= hi {
            return None;
        }
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        let far = if value > hi && hi > 0.0 && value >= 2.0 * hi {
            format!(" ({} times the upper bound)", sig(value / hi, 4))
        } else if value < lo && value > 0.0 && lo >= 2.0 * value {
            format!(" (the lower bound is {} times it)", sig(lo / value, 4))
        } else {
            String::new()
        };
        let (value, lo, hi) = (typed(value), typed(lo), typed(hi));
        Some(format!(
            "`{}` = {value}{unit} is outside its bounds [{lo}, {hi}]{unit}{far}; results there are \
             extrapolations of the model the bounds were set for",
            self.name
        ))
    }
}

/// The parameters of a system, in file order, with a name index built once.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Parameters {
    list: Vec<Parameter>,
    index: HashMap<String, usize>,
}

/// The values in effect after `--config`, and the warnings about them.
#[derive(Debug, Clone, PartialEq)]
pub struct Overrides {
    /// Every parameter's value, indexed as [`Parameters::list`].
    pub values: Vec<f64>,
    /// `warning:` lines (values outside their bounds).
    pub warnings: Vec<String>,
}

impl Parameters {
    pub(crate) fn new(list: Vec<Parameter>) -> Parameters {
        let index = list
            .iter()
            .enumerate()
            .map(|(i, p)| (p.name.clone(), i))
            .collect();
        Parameters { list, index }
    }

    /// Every parameter, in file order.
    pub fn list(&self) -> &[Parameter] {
        &self.list
    }

    /// Number of parameters.
    pub fn len(&self) -> usize {
        self.list.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// The index of `name`.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.index.get(name).copied()
    }

    /// The parameter called `name`.
    pub fn get(&self, name: &str) -> Option<&Parameter> {
        self.index(name).map(|i| &self.list[i])
    }

    /// The closest valid name to `name`, for hints.
    pub fn closest(&self, name: &str) -> Option<&str> {
        closest(name, self.list.iter().map(|p| p.name.as_str()))
    }

    /// What an error says after the unknown parameter `name`: `"; did you mean `x`?"`
    /// for a close valid name, else the valid names (or, for a long list, their number).
    pub fn unknown_hint(&self, name: &str) -> String {
        hint_or_names(
            name,
            "parameters",
            self.list.iter().map(|p| p.name.as_str()),
        )
    }

    /// Every parameter's value in the file (the baseline).
    pub fn baseline(&self) -> Vec<f64> {
        self.list.iter().map(|p| p.value).collect()
    }

    /// The indices of the study parameters (`study = true`), in file order.
    pub fn study(&self) -> Vec<usize> {
        (0..self.list.len())
            .filter(|&i| self.list[i].study)
            .collect()
    }

    /// The values with `text` (a JSON object name → number) applied over the baseline.
    ///
    /// Every problem is reported at once: invalid JSON (with its line and column), not an
    /// object, a key given twice, an unknown name (with the closest valid name), a
    /// non-number, a value its quantity does not admit. Values outside the bounds are
    /// warnings.
    ///
    /// # Errors
    /// [`Problems`] with `origin` as the file name.
    pub fn overrides(&self, text: &str, origin: &str) -> Result<Overrides, Problems> {
        let mut values = self.baseline();
        let root = tree::parse(text, Format::Json).map_err(|e| {
            Problems::new(
                origin,
                vec![Problem {
                    at: e.at,
                    entry: String::new(),
                    message: format!("not valid JSON: {}", e.message),
                }],
            )
        })?;
        let Value::Table(entries) = root.value else {
            return Err(Problems::new(
                origin,
                vec![Problem {
                    at: None,
                    entry: String::new(),
                    message: format!(
                        "must be a JSON object of parameter name -> number, got {}",
                        root.value.kind()
                    ),
                }],
            ));
        };
        let mut problems = Vec::new();
        let mut warnings = Vec::new();
        let mut seen: Vec<&str> = Vec::new();
        let lines = LineIndex::new(text);
        for (key, node) in &entries {
            let entry = format!("parameter `{}`", key.name);
            let mut push = |message: String| {
                problems.push(Problem {
                    at: key.span.as_ref().map(|s| lines.position(s.start)),
                    entry: entry.clone(),
                    message,
                })
            };
            if seen.contains(&&*key.name) {
                push("is given more than once; give each parameter once".into());
                continue;
            }
            seen.push(&key.name);
            let Some(i) = self.index(&key.name) else {
                push(format!("unknown parameter{}", self.unknown_hint(&key.name)));
                continue;
            };
            let Value::Number(x) = node.value else {
                push(format!("must be a number, got {}", node.value.kind()));
                continue;
            };
            match self.list[i].check(x) {
                Ok(()) => {
                    values[i] = x;
                    warnings.extend(self.list[i].bounds_warning(x));
                }
                Err(rule) => push(rule),
            }
        }
        if problems.is_empty() {
            Ok(Overrides { values, warnings })
        } else {
            Err(Problems::new(origin, problems))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> Parameters {
        let p = |name: &str, value, q| Parameter {
            name: name.into(),
            value,
            bounds: Some([0.9 * value, 1.1 * value]),
            unit: String::new(),
            meaning: String::new(),
            study: true,
            role: None,
            quantity: Some(q),
        };
        Parameters::new(vec![
            p("l11", 0.977, Quantity::Length),
            p("m_cab", 2280.0, Quantity::Mass),
            p("k_cab1", 48000.0, Quantity::Stiffness),
        ])
    }

    #[test]
    fn overrides_change_only_the_named_values() {
        let o = params().overrides(r#"{"l11": 1.0}"#, "c.json").unwrap();
        assert_eq!(o.values, vec![1.0, 2280.0, 48000.0]);
        assert!(o.warnings.is_empty());
    }

    #[test]
    fn every_problem_at_once() {
        let e = params()
            .overrides(
                r#"{"l111": 1, "m_cab": 0, "k_cab1": "stiff", "l11": 1, "l11": 2}"#,
                "c.json",
            )
            .unwrap_err();
        let text = e.to_string();
        assert_eq!(e.list.len(), 4, "{text}");
        assert!(text.contains("parameter `l111`: unknown parameter; did you mean `l11`?"));
        assert!(text.contains("parameter `m_cab`: a mass must be finite and > 0, got 0"));
        assert!(text.contains("parameter `k_cab1`: must be a number, got a string"));
        assert!(text.contains("parameter `l11`: is given more than once"));
        assert!(text.lines().all(|l| l.starts_with("c.json: ")), "{text}");
    }

    #[test]
    fn far_outside_the_bounds_is_a_warning() {
        let o = params().overrides(r#"{"m_cab": 50000}"#, "c.json").unwrap();
        assert_eq!(o.values[1], 50000.0);
        assert_eq!(o.warnings.len(), 1);
        assert!(
            o.warnings[0].contains("outside its bounds"),
            "{}",
            o.warnings[0]
        );
        assert!(
            o.warnings[0].contains("19.94 times the upper bound"),
            "{}",
            o.warnings[0]
        );
    }

    #[test]
    fn bad_json_has_a_line() {
        let e = params().overrides("{\n\"l11\": ,}", "c.json").unwrap_err();
        assert!(e.to_string().starts_with("c.json:2:"), "{e}");
        let e = params().overrides("[1]", "c.json").unwrap_err();
        assert!(e.to_string().contains("got an array"), "{e}");
    }
}
