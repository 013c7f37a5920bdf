//! The typed getters of the reader: tables with their allowed keys, strings, names,
//! numbers, booleans, and numeric fields (a number or an expression over the parameters).

use super::*;

impl Reader<'_> {
    pub(super) fn pos(&self, span: &Option<std::ops::Range<usize>>) -> Option<Position> {
        span.as_ref().map(|s| self.lines.position(s.start))
    }

    pub(super) fn problem(&mut self, at: Option<Position>, entry: &str, message: String) {
        self.problems.push(Problem {
            at,
            entry: entry.to_string(),
            message,
        });
    }

    /// `node` as a table whose keys are among `allowed`.
    pub(super) fn table<'n>(
        &mut self,
        node: &'n Node<'n>,
        entry: &str,
        allowed: &[&str],
    ) -> Option<Table<'n>> {
        let t = self.entries(node, entry)?;
        for (k, _) in t.entries {
            if !allowed.contains(&&*k.name) {
                let at = self.pos(&k.span);
                self.problem(
                    at,
                    entry,
                    format!(
                        "unknown key `{}`{} (the keys are {})",
                        k.name,
                        hint(closest(&k.name, allowed.iter().copied())),
                        allowed.join(", ")
                    ),
                );
            }
        }
        Some(t)
    }

    /// `node` as a table with any keys, each given once.
    pub(super) fn entries<'n>(&mut self, node: &'n Node<'n>, entry: &str) -> Option<Table<'n>> {
        let Value::Table(entries) = &node.value else {
            let at = self.pos(&node.span);
            self.problem(
                at,
                entry,
                format!("must be a table, got {}", node.value.kind()),
            );
            return None;
        };
        for (i, (k, _)) in entries.iter().enumerate() {
            if entries[..i].iter().any(|(o, _)| o.name == k.name) {
                let at = self.pos(&k.span);
                self.problem(
                    at,
                    entry,
                    format!("key `{}` is given more than once", k.name),
                );
            }
        }
        Some(Table {
            entries,
            at: self.pos(&node.span),
        })
    }

    pub(super) fn require<'n>(
        &mut self,
        t: &Table<'n>,
        key: &str,
        entry: &str,
    ) -> Option<&'n Node<'n>> {
        let v = t.get(key);
        if v.is_none() {
            self.problem(t.at, entry, format!("the required key `{key}` is missing"));
        }
        v
    }

    pub(super) fn string(&mut self, node: &Node, entry: &str, key: &str) -> Option<String> {
        match &node.value {
            Value::Str(s) => Some(s.to_string()),
            v => {
                let at = self.pos(&node.span);
                self.problem(
                    at,
                    entry,
                    format!("`{key}` must be a string, got {}", v.kind()),
                );
                None
            }
        }
    }

    pub(super) fn name(&mut self, t: &Table<'_>, entry: &str) -> Option<String> {
        let node = self.require(t, "name", entry)?;
        let s = self.string(node, entry, "name")?;
        if !valid_name(&s) {
            let at = self.pos(&node.span);
            self.problem(
                at,
                entry,
                format!("name `{s}` must be letters, digits and `_` only (and not empty)"),
            );
            return None;
        }
        Some(s)
    }

    pub(super) fn number(&mut self, node: &Node, entry: &str, key: &str) -> Option<f64> {
        match node.value {
            Value::Number(v) => Some(v),
            ref v => {
                let at = self.pos(&node.span);
                self.problem(
                    at,
                    entry,
                    format!("`{key}` must be a number, got {}", v.kind()),
                );
                None
            }
        }
    }

    pub(super) fn boolean(&mut self, node: &Node, entry: &str, key: &str) -> Option<bool> {
        match node.value {
            Value::Bool(v) => Some(v),
            ref v => {
                let at = self.pos(&node.span);
                self.problem(
                    at,
                    entry,
                    format!("`{key}` must be true or false, got {}", v.kind()),
                );
                None
            }
        }
    }

    /// A numeric field: a number, or a string expression over the parameters.
    pub(super) fn field(&mut self, node: &Node, entry: &str, key: &str) -> Option<Field> {
        self.field_keyed(node, entry, key.to_string())
    }

    /// As [`Reader::field`], with the key already built (no second copy of it).
    fn field_keyed(&mut self, node: &Node, entry: &str, key: String) -> Option<Field> {
        let at = self.pos(&node.span);
        let expr = match &node.value {
            Value::Number(v) => Expr::constant(*v),
            Value::Str(text) => {
                let params = &self.params;
                match Expr::compile(text, &|n| params.index(n), &|n| params.unknown_hint(n)) {
                    Ok(e) => e,
                    Err(e) => {
                        self.problem(at, entry, format!("`{key}` = \"{text}\": {e}"));
                        return None;
                    }
                }
            }
            v => {
                self.problem(
                    at,
                    entry,
                    format!(
                        "`{key}` must be a number or an expression string, got {}",
                        v.kind()
                    ),
                );
                return None;
            }
        };
        Some(Field { expr, key, at })
    }

    /// An array of exactly three numeric fields.
    pub(super) fn vec3(&mut self, node: &Node, entry: &str, key: &str) -> Option<[Field; 3]> {
        let Value::Array(items) = &node.value else {
            let at = self.pos(&node.span);
            self.problem(
                at,
                entry,
                format!(
                    "`{key}` must be an array of 3 numbers, got {}",
                    node.value.kind()
                ),
            );
            return None;
        };
        if items.len() != 3 {
            let at = self.pos(&node.span);
            self.problem(
                at,
                entry,
                format!("`{key}` must have 3 entries, got {}", items.len()),
            );
            return None;
        }
        let f: Vec<Option<Field>> = items
            .iter()
            .enumerate()
            .map(|(i, n)| self.field_keyed(n, entry, indexed(key, i)))
            .collect();
        let [a, b, c]: [Option<Field>; 3] = f.try_into().ok()?;
        Some([a?, b?, c?])
    }

    pub(super) fn zeros(key: &str) -> [Field; 3] {
        std::array::from_fn(|i| Field {
            expr: Expr::constant(0.0),
            key: indexed(key, i),
            at: None,
        })
    }
}

/// `key[i]`, built without the formatting machinery: a read builds hundreds of these keys
/// (three per vector of every body and mount), and `format!` took 7 % of reading the
/// truck's file.
pub(super) fn indexed(key: &str, i: usize) -> String {
    let mut s = String::with_capacity(key.len() + 4);
    s.push_str(key);
    s.push('[');
    match u8::try_from(i) {
        Ok(d) if d < 10 => s.push(char::from(b'0' + d)),
        _ => s.push_str(&i.to_string()),
    }
    s.push(']');
    s
}

#[cfg(test)]
mod tests {
    use super::indexed;

    /// The keys are those `format!("{key}[{i}]")` writes, for one digit and for more.
    #[test]
    fn indexed_keys_are_the_formatted_ones() {
        for i in [0usize, 1, 2, 9, 10, 255, 256, 12345] {
            assert_eq!(indexed("at", i), format!("at[{i}]"));
        }
        assert_eq!(indexed("", 3), "[3]");
    }
}
