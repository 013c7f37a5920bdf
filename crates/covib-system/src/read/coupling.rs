//! The `[coupling]` section: the base bodies and the subsystems.

use super::*;

impl Reader<'_> {
    pub(super) fn coupling(&mut self, node: &Node, names: &[String]) -> Option<CouplingDef> {
        let entry = "coupling";
        let t = self.table(node, entry, &COUPLING_KEYS)?;
        let base_node = self.require(&t, "base", entry);
        let subs_node = self.require(&t, "subsystems", entry);
        let (base_node, subs_node) = (base_node?, subs_node?);
        let (base, base_name) = match &base_node.value {
            Value::Str(s) => (
                vec![self.body_ref(base_node, entry, "base", names)?],
                s.to_string(),
            ),
            Value::Array(_) => {
                let b = self.body_list(base_node, "coupling, `base`", names)?;
                let n = b
                    .iter()
                    .map(|&i| names[i].as_str())
                    .collect::<Vec<_>>()
                    .join("+");
                (b, n)
            }
            v => {
                let at = self.pos(&base_node.span);
                self.problem(
                    at,
                    entry,
                    format!(
                        "`base` must be a body name or a list of them, got {}",
                        v.kind()
                    ),
                );
                return None;
            }
        };
        let entries = self.entries(subs_node, "coupling, `subsystems`")?.entries;
        if entries.is_empty() {
            let at = self.pos(&subs_node.span);
            self.problem(
                at,
                entry,
                "`subsystems` must name at least one subsystem".into(),
            );
            return None;
        }
        let mut subsystems = Vec::new();
        for (key, value) in entries {
            let sub_entry = format!("coupling subsystem `{}`", key.name);
            let at = self.pos(&key.span);
            if !valid_name(&key.name) {
                self.problem(
                    at,
                    &sub_entry,
                    "a name must be letters, digits and `_` only".into(),
                );
                continue;
            }
            let (bodies, label) = match &value.value {
                Value::Table(_) => {
                    let Some(st) = self.table(value, &sub_entry, &SUBSYSTEM_KEYS) else {
                        continue;
                    };
                    let bodies = self
                        .require(&st, "bodies", &sub_entry)
                        .and_then(|n| self.body_list(n, &sub_entry, names));
                    let label = match st.get("label") {
                        Some(n) => self.string(n, &sub_entry, "label"),
                        None => Some(key.name.to_string()),
                    };
                    (bodies, label)
                }
                _ => (
                    self.body_list(value, &sub_entry, names),
                    Some(key.name.to_string()),
                ),
            };
            let (Some(bodies), Some(label)) = (bodies, label) else {
                continue;
            };
            if !valid_name(&label) {
                self.problem(
                    at,
                    &sub_entry,
                    format!("label `{label}` must be letters, digits and `_`"),
                );
                continue;
            }
            subsystems.push(SubsystemDef {
                name: key.name.to_string(),
                label,
                bodies,
            });
        }
        // A body in two places of the coupling set.
        let mut seen: Vec<(usize, String)> =
            base.iter().map(|&b| (b, "the base".to_string())).collect();
        for s in &subsystems {
            for &b in &s.bodies {
                if let Some((_, other)) = seen.iter().find(|(x, _)| *x == b) {
                    let at = self.pos(&subs_node.span);
                    let msg = format!(
                        "body `{}` is in subsystem `{}` and in {other}; a body belongs to one \
                         place of the coupling set",
                        names[b], s.name
                    );
                    self.problem(at, entry, msg);
                } else {
                    seen.push((b, format!("subsystem `{}`", s.name)));
                }
            }
        }
        for (k, s) in subsystems.iter().enumerate() {
            if subsystems[..k].iter().any(|o| o.label == s.label) {
                let at = self.pos(&subs_node.span);
                self.problem(
                    at,
                    entry,
                    format!(
                        "label `{}` is used by two subsystems; labels must be unique",
                        s.label
                    ),
                );
            }
        }
        Some(CouplingDef {
            base,
            base_name,
            subsystems,
        })
    }
}
