//! `[[mount]]` and `[[point]]` entries: the two ends (a body, the ground with an optional
//! road input, or a lever over several bodies), position, stiffness, damping, Euler angles;
//! response points on a body.

use super::values::indexed;
use super::*;

impl Reader<'_> {
    pub(super) fn body_ref(
        &mut self,
        node: &Node,
        entry: &str,
        key: &str,
        names: &[String],
    ) -> Option<usize> {
        let s = self.string(node, entry, key)?;
        match names.iter().position(|n| *n == s) {
            Some(i) => Some(i),
            None => {
                let at = self.pos(&node.span);
                self.problem(
                    at,
                    entry,
                    format!(
                        "`{key}` names body `{s}`, which is not defined{}",
                        hint_or_names(&s, "bodies", names.iter().map(String::as_str))
                    ),
                );
                None
            }
        }
    }

    pub(super) fn end(
        &mut self,
        node: &Node,
        entry: &str,
        key: &str,
        names: &[String],
    ) -> Option<EndDef> {
        match &node.value {
            Value::Str(s) if s == "ground" => Some(EndDef::Ground),
            Value::Str(_) => self.body_ref(node, entry, key, names).map(EndDef::Body),
            Value::Table(_) => {
                let lever_entry = format!("{entry}, `{key}`");
                let t = self.table(node, &lever_entry, &LEVER_KEYS)?;
                let bodies = self.require(&t, "bodies", &lever_entry);
                let weights = self.require(&t, "weights", &lever_entry);
                let (bodies, weights) = (bodies?, weights?);
                let (Value::Array(b), Value::Array(w)) = (&bodies.value, &weights.value) else {
                    self.problem(
                        t.at,
                        &lever_entry,
                        "`bodies` and `weights` must be arrays of the same length".into(),
                    );
                    return None;
                };
                if b.len() != w.len() || b.is_empty() {
                    self.problem(
                        t.at,
                        &lever_entry,
                        format!(
                            "`bodies` and `weights` must be non-empty arrays of the same length, \
                             got {} and {}",
                            b.len(),
                            w.len()
                        ),
                    );
                    return None;
                }
                let parts: Vec<Option<(usize, Field)>> = b
                    .iter()
                    .zip(w)
                    .enumerate()
                    .map(|(i, (bn, wn))| {
                        let body = self.body_ref(bn, &lever_entry, "bodies", names);
                        let weight = self.field(wn, &lever_entry, &indexed("weights", i));
                        Some((body?, weight?))
                    })
                    .collect();
                parts
                    .into_iter()
                    .collect::<Option<Vec<_>>>()
                    .map(EndDef::Lever)
            }
            v => {
                let at = self.pos(&node.span);
                self.problem(
                    at,
                    entry,
                    format!(
                        "`{key}` must be a body name, \"ground\", or a lever \
                         {{ bodies = [...], weights = [...] }}, got {}",
                        v.kind()
                    ),
                );
                None
            }
        }
    }

    pub(super) fn mount(&mut self, node: &Node, i: usize, names: &[String]) -> Option<MountDef> {
        let t = self.table(node, &label(node, "mount", i), &MOUNT_KEYS)?;
        let name = self.name(&t, &format!("mount[{i}]"))?;
        let entry = format!("mount `{name}`");
        let from = self
            .require(&t, "from", &entry)
            .and_then(|n| self.end(n, &entry, "from", names));
        let to = self
            .require(&t, "to", &entry)
            .and_then(|n| self.end(n, &entry, "to", names));
        let at = self
            .require(&t, "at", &entry)
            .and_then(|n| self.vec3(n, &entry, "at"));
        let stiffness = self
            .require(&t, "stiffness", &entry)
            .and_then(|n| self.vec3(n, &entry, "stiffness"));
        let damping = match t.get("damping") {
            Some(n) => self.vec3(n, &entry, "damping"),
            None => Some(Self::zeros("damping")),
        };
        let euler_deg = match t.get("euler_zxz_deg") {
            Some(n) => self.vec3(n, &entry, "euler_zxz_deg"),
            None => Some(Self::zeros("euler_zxz_deg")),
        };
        let input = match t.get("input") {
            Some(n) => self.choice(
                n,
                &entry,
                "input",
                &[("left", WheelTrack::Left), ("right", WheelTrack::Right)],
            ),
            None => None,
        };
        let (from, to) = (from?, to?);
        if from == EndDef::Ground && to == EndDef::Ground {
            self.problem(t.at, &entry, "both ends are the ground".into());
            return None;
        }
        let mut all = from.bodies();
        all.extend(to.bodies());
        for (k, b) in all.iter().enumerate() {
            if all[..k].contains(b) {
                self.problem(
                    t.at,
                    &entry,
                    format!(
                        "body `{}` appears at both ends (or twice in a lever); a mount joins \
                         distinct bodies",
                        names[*b]
                    ),
                );
                return None;
            }
        }
        if input.is_some() && from != EndDef::Ground && to != EndDef::Ground {
            let at = t.get("input").and_then(|n| self.pos(&n.span));
            self.problem(
                at,
                &entry,
                "`input` needs a ground end (`to = \"ground\"`): the road moves the ground point"
                    .into(),
            );
        }
        Some(MountDef {
            name,
            at_entry: t.at,
            from,
            to,
            at: at?,
            stiffness: stiffness?,
            damping: damping?,
            euler_deg: euler_deg?,
            input,
        })
    }

    pub(super) fn point(&mut self, node: &Node, i: usize, names: &[String]) -> Option<PointDef> {
        let t = self.table(node, &label(node, "point", i), &POINT_KEYS)?;
        let name = self.name(&t, &format!("point[{i}]"))?;
        let entry = format!("point `{name}`");
        let body = self
            .require(&t, "body", &entry)
            .and_then(|n| self.body_ref(n, &entry, "body", names));
        let at = self
            .require(&t, "at", &entry)
            .and_then(|n| self.vec3(n, &entry, "at"));
        Some(PointDef {
            name,
            at_entry: t.at,
            body: body?,
            at: at?,
        })
    }

    pub(super) fn body_list(
        &mut self,
        node: &Node,
        entry: &str,
        names: &[String],
    ) -> Option<Vec<usize>> {
        match &node.value {
            Value::Array(items) if !items.is_empty() => items
                .iter()
                .map(|n| self.body_ref(n, entry, "bodies", names))
                .collect::<Vec<_>>()
                .into_iter()
                .collect(),
            v => {
                let at = self.pos(&node.span);
                self.problem(
                    at,
                    entry,
                    format!("must be a non-empty array of body names, got {}", v.kind()),
                );
                None
            }
        }
    }
}
