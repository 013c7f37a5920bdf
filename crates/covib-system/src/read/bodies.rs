//! `[[body]]` entries: mass, centre of gravity, inertia (principal moments or the full
//! tensor), DOF subsets.

use super::values::indexed;
use super::*;

impl Reader<'_> {
    pub(super) fn body(&mut self, node: &Node, i: usize) -> Option<BodyDef> {
        let t = self.table(node, &label(node, "body", i), &BODY_KEYS)?;
        let name = self.name(&t, &format!("body[{i}]"))?;
        let entry = format!("body `{name}`");
        if name == "ground" {
            self.problem(
                t.at,
                &entry,
                "`ground` is reserved for the fixed ground".into(),
            );
        }
        let mass = self
            .require(&t, "mass", &entry)
            .and_then(|n| self.field(n, &entry, "mass"));
        let cg = self
            .require(&t, "cg", &entry)
            .and_then(|n| self.vec3(n, &entry, "cg"));
        let dofs = match t.get("dofs") {
            Some(n) => self.dofs(n, &entry)?,
            None => Dof::ALL.to_vec(),
        };
        let keeps_rotation = dofs.iter().any(|d| d.is_rotation());
        let inertia = match (t.get("inertia"), t.get("inertia_tensor")) {
            (Some(_), Some(n)) => {
                let at = self.pos(&n.span);
                self.problem(
                    at,
                    &entry,
                    "give `inertia` (principal moments) or `inertia_tensor`, not both".into(),
                );
                None
            }
            (Some(n), None) => self.vec3(n, &entry, "inertia").map(InertiaDef::Principal),
            (None, Some(n)) => self
                .tensor(n, &entry)
                .map(|t| InertiaDef::Tensor(Box::new(t))),
            (None, None) if keeps_rotation => {
                self.problem(
                    t.at,
                    &entry,
                    "the body keeps a rotation, so it needs `inertia = [Ix, Iy, Iz]` or \
                     `inertia_tensor`"
                        .into(),
                );
                None
            }
            (None, None) => Some(InertiaDef::None),
        };
        Some(BodyDef {
            name,
            at: t.at,
            mass: mass?,
            cg: cg?,
            inertia: inertia?,
            dofs,
        })
    }

    pub(super) fn tensor(&mut self, node: &Node, entry: &str) -> Option<[[Field; 3]; 3]> {
        let at = self.pos(&node.span);
        let Value::Array(rows) = &node.value else {
            self.problem(
                at,
                entry,
                "`inertia_tensor` must be 3 rows of 3 numbers".into(),
            );
            return None;
        };
        if rows.len() != 3 {
            self.problem(
                at,
                entry,
                format!("`inertia_tensor` must have 3 rows, got {}", rows.len()),
            );
            return None;
        }
        let r: Vec<Option<[Field; 3]>> = rows
            .iter()
            .enumerate()
            .map(|(i, row)| self.vec3(row, entry, &indexed("inertia_tensor", i)))
            .collect();
        let [a, b, c]: [Option<[Field; 3]>; 3] = r.try_into().ok()?;
        Some([a?, b?, c?])
    }

    pub(super) fn dofs(&mut self, node: &Node, entry: &str) -> Option<Vec<Dof>> {
        let at = self.pos(&node.span);
        let Value::Array(items) = &node.value else {
            self.problem(at, entry, "`dofs` must be an array of DOF names".into());
            return None;
        };
        let all: Vec<&str> = DOF_NAMES.iter().map(|(n, _)| *n).collect();
        let mut out: Vec<Dof> = Vec::new();
        let mut ok = true;
        for item in items {
            let at = self.pos(&item.span);
            let Some(s) = self.string(item, entry, "dofs") else {
                ok = false;
                continue;
            };
            match DOF_NAMES.iter().find(|(n, _)| *n == s) {
                Some(&(_, d)) if out.contains(&d) => {
                    self.problem(at, entry, format!("DOF `{s}` is listed more than once"));
                    ok = false;
                }
                Some(&(_, d)) => out.push(d),
                None => {
                    self.problem(
                        at,
                        entry,
                        format!(
                            "unknown DOF `{s}`{} (the DOFs are {})",
                            hint(closest(&s, all.iter().copied())),
                            all.join(", ")
                        ),
                    );
                    ok = false;
                }
            }
        }
        if ok && out.is_empty() {
            self.problem(at, entry, "`dofs` must list at least one DOF".into());
            return None;
        }
        out.sort();
        ok.then_some(out)
    }
}
