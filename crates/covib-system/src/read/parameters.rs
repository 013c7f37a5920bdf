//! The `[parameters]` table: each parameter's value, bounds, unit, meaning, study flag,
//! role and quantity.

use super::*;

impl Reader<'_> {
    pub(super) fn parameters(&mut self, node: &Node) {
        let Some(t) = self.entries(node, "parameters") else {
            return;
        };
        let mut list = Vec::new();
        for (key, value) in t.entries {
            let entry = format!("parameter `{}`", key.name);
            let at = self.pos(&key.span);
            if !valid_name(&key.name) {
                self.problem(
                    at,
                    &entry,
                    "a name must be letters, digits and `_` only".into(),
                );
                continue;
            }
            if key.name == "ground" {
                self.problem(at, &entry, "`ground` is reserved".into());
            }
            // A parameter with a problem of its own still counts as declared (its value NaN,
            // never used: a file with a problem is refused), so an expression naming it gets
            // no second, misleading "unknown parameter".
            list.push(
                self.parameter(&key.name, value, &entry, at)
                    .unwrap_or_else(|| Parameter::declared(&key.name)),
            );
        }
        self.params = Parameters::new(list);
    }

    pub(super) fn parameter(
        &mut self,
        name: &str,
        node: &Node,
        entry: &str,
        at: Option<Position>,
    ) -> Option<Parameter> {
        // every path that returns the parameter sets its value
        let mut p = Parameter::declared(name);
        if let Value::Number(v) = node.value {
            p.value = v;
        } else {
            let t = self.table(node, entry, &PARAM_KEYS)?;
            let v = self.require(&t, "value", entry)?;
            if matches!(v.value, Value::Str(_)) {
                let at = self.pos(&v.span);
                self.problem(
                    at,
                    entry,
                    "`value` must be a number: parameters may not refer to each other".into(),
                );
                return None;
            }
            p.value = self.number(v, entry, "value")?;
            if let Some(b) = t.get("bounds") {
                p.bounds = self.bounds(b, entry);
            }
            if let Some(u) = t.get("unit") {
                p.unit = self.string(u, entry, "unit").unwrap_or_default();
            }
            if let Some(m) = t.get("meaning") {
                p.meaning = self.string(m, entry, "meaning").unwrap_or_default();
            }
            if let Some(s) = t.get("study") {
                p.study = self.boolean(s, entry, "study").unwrap_or(false);
            }
            if let Some(r) = t.get("role") {
                p.role = self.choice(r, entry, "role", &Role::NAMES);
            }
            if let Some(q) = t.get("quantity") {
                p.quantity = self.choice(q, entry, "quantity", &Quantity::NAMES);
            }
            if p.unit.is_empty()
                && let Some(q) = p.quantity
            {
                p.unit = q.default_unit().to_string();
            }
            // (bounds given but wrong have their own problem)
            if p.study && t.get("bounds").is_none() {
                self.problem(
                    t.at,
                    entry,
                    "`study = true` needs `bounds = [lower, upper]`".into(),
                );
            }
        }
        if let Err(rule) = p.check(p.value) {
            self.problem(at, entry, format!("`value`: {rule}"));
        }
        if let Some([lo, hi]) = p.bounds
            && !(lo <= p.value && p.value <= hi)
        {
            self.problem(
                at,
                entry,
                format!(
                    "`value` {} lies outside its own bounds [{lo}, {hi}]",
                    p.value
                ),
            );
        }
        Some(p)
    }

    pub(super) fn bounds(&mut self, node: &Node, entry: &str) -> Option<[f64; 2]> {
        let at = self.pos(&node.span);
        let items = match &node.value {
            Value::Array(items) if items.len() == 2 => items,
            v => {
                self.problem(
                    at,
                    entry,
                    format!("`bounds` must be [lower, upper], got {}", v.kind()),
                );
                return None;
            }
        };
        let lo = self.number(&items[0], entry, "bounds[0]")?;
        let hi = self.number(&items[1], entry, "bounds[1]")?;
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            self.problem(
                at,
                entry,
                format!("`bounds` [{lo}, {hi}] must be finite with lower < upper"),
            );
            return None;
        }
        Some([lo, hi])
    }

    pub(super) fn choice<T: Copy>(
        &mut self,
        node: &Node,
        entry: &str,
        key: &str,
        names: &[(&str, T)],
    ) -> Option<T> {
        let s = self.string(node, entry, key)?;
        if let Some((_, v)) = names.iter().find(|(n, _)| *n == s) {
            return Some(*v);
        }
        let at = self.pos(&node.span);
        let all: Vec<&str> = names.iter().map(|(n, _)| *n).collect();
        self.problem(
            at,
            entry,
            format!(
                "`{key}` = \"{s}\" is not one of {}{}",
                all.join(", "),
                hint(closest(&s, all.iter().copied()))
            ),
        );
        None
    }
}
