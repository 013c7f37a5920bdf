//! Reading a system file: the tree of the file checked against the format of SYSTEM.md and
//! compiled into a [`SystemModel`], with every problem of the file collected.

use covib_mount::Dof;

use crate::expr::Expr;
use crate::model::{
    BodyDef, CouplingDef, EndDef, Field, InertiaDef, MountDef, PointDef, SubsystemDef, SystemModel,
    WheelTrack,
};
use crate::params::{Parameter, Parameters, Quantity, Role};
use crate::problem::{Problem, Problems, closest, hint};
use crate::tree::{self, Format, Key, Node, Position, Value, position};

const TOP_KEYS: [&str; 6] = ["name", "parameters", "body", "mount", "point", "coupling"];
const PARAM_KEYS: [&str; 7] = [
    "value", "bounds", "unit", "meaning", "study", "role", "quantity",
];
const BODY_KEYS: [&str; 6] = ["name", "mass", "cg", "inertia", "inertia_tensor", "dofs"];
const MOUNT_KEYS: [&str; 8] = [
    "name",
    "from",
    "to",
    "at",
    "stiffness",
    "damping",
    "euler_zxz_deg",
    "input",
];
const POINT_KEYS: [&str; 3] = ["name", "body", "at"];
const COUPLING_KEYS: [&str; 2] = ["base", "subsystems"];
const LEVER_KEYS: [&str; 2] = ["bodies", "weights"];
const SUBSYSTEM_KEYS: [&str; 2] = ["bodies", "label"];
/// DOF names of the file, in canonical order.
pub(crate) const DOF_NAMES: [(&str, Dof); 6] = [
    ("x", Dof::X),
    ("y", Dof::Y),
    ("z", Dof::Z),
    ("rx", Dof::Alpha),
    ("ry", Dof::Beta),
    ("rz", Dof::Gamma),
];

/// The file name of a DOF: `x, y, z, rx, ry, rz`.
pub fn dof_name(d: Dof) -> &'static str {
    DOF_NAMES[d.index()].0
}

/// Reads a system file's text. `origin` names it in messages; `format` is chosen by the
/// caller (by extension).
///
/// # Errors
/// Every problem of the file at once ([`Problems`]).
pub fn read(source: &str, format: Format, origin: &str) -> Result<SystemModel, Problems> {
    let root = tree::parse(source, format).map_err(|e| {
        Problems::new(
            origin,
            vec![Problem {
                at: e.at,
                entry: String::new(),
                message: format!(
                    "not valid {}: {}",
                    if format == Format::Toml {
                        "TOML"
                    } else {
                        "JSON"
                    },
                    e.message
                ),
            }],
        )
    })?;
    let mut r = Reader {
        source,
        problems: Vec::new(),
        params: Parameters::default(),
    };
    let model = r.system(&root);
    if r.problems.is_empty()
        && let Some(model) = model
    {
        let model = SystemModel {
            origin: origin.to_string(),
            ..model
        };
        // The rules on values (positive masses, definite inertias, non-negative rates,
        // finite expressions) at the file's own parameter values.
        let checked = model
            .evaluate(&model.parameters.baseline())
            .and_then(|ev| model.mount_system(&ev));
        match checked {
            Ok(_) => Ok(model),
            Err(p) => Err(p),
        }
    } else {
        Err(Problems::new(origin, r.problems))
    }
}

struct Reader<'s> {
    source: &'s str,
    problems: Vec<Problem>,
    params: Parameters,
}

/// A table's entries, checked for unknown and repeated keys.
struct Table<'n> {
    entries: &'n [(Key, Node)],
    at: Option<Position>,
}

impl<'n> Table<'n> {
    fn get(&self, key: &str) -> Option<&'n Node> {
        self.entries
            .iter()
            .find(|(k, _)| k.name == key)
            .map(|(_, v)| v)
    }
}

/// `kind `name`` if the table has a string `name`, else `kind[i]`.
fn label(node: &Node, kind: &str, i: usize) -> String {
    if let Value::Table(entries) = &node.value
        && let Some((_, n)) = entries.iter().find(|(k, _)| k.name == "name")
        && let Value::Str(s) = &n.value
    {
        return format!("{kind} `{s}`");
    }
    format!("{kind}[{i}]")
}

fn valid_name(s: &str) -> bool {
    !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
}

impl Reader<'_> {
    fn pos(&self, span: &Option<std::ops::Range<usize>>) -> Option<Position> {
        span.as_ref().map(|s| position(self.source, s.start))
    }

    fn problem(&mut self, at: Option<Position>, entry: &str, message: String) {
        self.problems.push(Problem {
            at,
            entry: entry.to_string(),
            message,
        });
    }

    /// `node` as a table whose keys are among `allowed`.
    fn table<'n>(&mut self, node: &'n Node, entry: &str, allowed: &[&str]) -> Option<Table<'n>> {
        let t = self.entries(node, entry)?;
        for (k, _) in t.entries {
            if !allowed.contains(&k.name.as_str()) {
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
    fn entries<'n>(&mut self, node: &'n Node, entry: &str) -> Option<Table<'n>> {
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

    fn require<'n>(&mut self, t: &Table<'n>, key: &str, entry: &str) -> Option<&'n Node> {
        let v = t.get(key);
        if v.is_none() {
            self.problem(t.at, entry, format!("the required key `{key}` is missing"));
        }
        v
    }

    fn string(&mut self, node: &Node, entry: &str, key: &str) -> Option<String> {
        match &node.value {
            Value::Str(s) => Some(s.clone()),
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

    fn name(&mut self, t: &Table<'_>, entry: &str) -> Option<String> {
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

    fn number(&mut self, node: &Node, entry: &str, key: &str) -> Option<f64> {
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

    fn boolean(&mut self, node: &Node, entry: &str, key: &str) -> Option<bool> {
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
    fn field(&mut self, node: &Node, entry: &str, key: &str) -> Option<Field> {
        let at = self.pos(&node.span);
        let expr = match &node.value {
            Value::Number(v) => Expr::constant(*v),
            Value::Str(text) => {
                let params = &self.params;
                match Expr::compile(text, &|n| params.index(n), &|n| {
                    params.closest(n).map(str::to_string)
                }) {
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
        Some(Field {
            expr,
            key: key.to_string(),
            at,
        })
    }

    /// An array of exactly three numeric fields.
    fn vec3(&mut self, node: &Node, entry: &str, key: &str) -> Option<[Field; 3]> {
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
            .map(|(i, n)| self.field(n, entry, &format!("{key}[{i}]")))
            .collect();
        let [a, b, c]: [Option<Field>; 3] = f.try_into().ok()?;
        Some([a?, b?, c?])
    }

    fn zeros(key: &str) -> [Field; 3] {
        std::array::from_fn(|i| Field {
            expr: Expr::constant(0.0),
            key: format!("{key}[{i}]"),
            at: None,
        })
    }

    fn system(&mut self, root: &Node) -> Option<SystemModel> {
        let top = self.table(root, "", &TOP_KEYS)?;
        let name = top.get("name").and_then(|n| self.string(n, "", "name"));
        if let Some(p) = top.get("parameters") {
            self.parameters(p);
        }
        let bodies = match top.get("body") {
            Some(n) => self.array_of(n, "body", |r, n, i| r.body(n, i)),
            None => {
                self.problem(
                    top.at,
                    "",
                    "the file has no `[[body]]`; a system needs at least one body".into(),
                );
                Vec::new()
            }
        };
        let names: Vec<String> = bodies.iter().map(|b| b.name.clone()).collect();
        self.unique("body", bodies.iter().map(|b| (&b.name, b.at)));
        let mounts = match top.get("mount") {
            Some(n) => self.array_of(n, "mount", |r, n, i| r.mount(n, i, &names)),
            None => Vec::new(),
        };
        self.unique("mount", mounts.iter().map(|m| (&m.name, m.at_entry)));
        let points = match top.get("point") {
            Some(n) => self.array_of(n, "point", |r, n, i| r.point(n, i, &names)),
            None => Vec::new(),
        };
        self.unique("point", points.iter().map(|p| (&p.name, p.at_entry)));
        let coupling = top.get("coupling").and_then(|n| self.coupling(n, &names));
        Some(SystemModel {
            name,
            origin: String::new(),
            parameters: std::mem::take(&mut self.params),
            bodies,
            mounts,
            points,
            coupling,
        })
    }

    fn unique<'a>(
        &mut self,
        kind: &str,
        items: impl Iterator<Item = (&'a String, Option<Position>)>,
    ) {
        let items: Vec<_> = items.collect();
        for (i, (name, at)) in items.iter().enumerate() {
            if items[..i].iter().any(|(o, _)| o == name) {
                self.problem(
                    *at,
                    &format!("{kind} `{name}`"),
                    format!(
                        "a {kind} of this name is already defined; {kind} names must be unique"
                    ),
                );
            }
        }
    }

    fn array_of<T>(
        &mut self,
        node: &Node,
        kind: &str,
        mut each: impl FnMut(&mut Self, &Node, usize) -> Option<T>,
    ) -> Vec<T> {
        let Value::Array(items) = &node.value else {
            let at = self.pos(&node.span);
            self.problem(
                at,
                kind,
                format!(
                    "must be an array of tables (`[[{kind}]]` in TOML), got {}",
                    node.value.kind()
                ),
            );
            return Vec::new();
        };
        items
            .iter()
            .enumerate()
            .filter_map(|(i, n)| each(self, n, i))
            .collect()
    }

    fn parameters(&mut self, node: &Node) {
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
            if let Some(p) = self.parameter(&key.name, value, &entry, at) {
                list.push(p);
            }
        }
        self.params = Parameters::new(list);
    }

    fn parameter(
        &mut self,
        name: &str,
        node: &Node,
        entry: &str,
        at: Option<Position>,
    ) -> Option<Parameter> {
        let mut p = Parameter {
            name: name.to_string(),
            value: 0.0,
            bounds: None,
            unit: String::new(),
            meaning: String::new(),
            study: false,
            role: None,
            quantity: None,
        };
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
            if p.study && p.bounds.is_none() {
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

    fn bounds(&mut self, node: &Node, entry: &str) -> Option<[f64; 2]> {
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

    fn choice<T: Copy>(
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

    fn body(&mut self, node: &Node, i: usize) -> Option<BodyDef> {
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

    fn tensor(&mut self, node: &Node, entry: &str) -> Option<[[Field; 3]; 3]> {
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
            .map(|(i, row)| self.vec3(row, entry, &format!("inertia_tensor[{i}]")))
            .collect();
        let [a, b, c]: [Option<[Field; 3]>; 3] = r.try_into().ok()?;
        Some([a?, b?, c?])
    }

    fn dofs(&mut self, node: &Node, entry: &str) -> Option<Vec<Dof>> {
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

    fn body_ref(&mut self, node: &Node, entry: &str, key: &str, names: &[String]) -> Option<usize> {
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
                        hint(closest(&s, names.iter().map(String::as_str)))
                    ),
                );
                None
            }
        }
    }

    fn end(&mut self, node: &Node, entry: &str, key: &str, names: &[String]) -> Option<EndDef> {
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
                        let weight = self.field(wn, &lever_entry, &format!("weights[{i}]"));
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

    fn mount(&mut self, node: &Node, i: usize, names: &[String]) -> Option<MountDef> {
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

    fn point(&mut self, node: &Node, i: usize, names: &[String]) -> Option<PointDef> {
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

    fn body_list(&mut self, node: &Node, entry: &str, names: &[String]) -> Option<Vec<usize>> {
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

    fn coupling(&mut self, node: &Node, names: &[String]) -> Option<CouplingDef> {
        let entry = "coupling";
        let t = self.table(node, entry, &COUPLING_KEYS)?;
        let base_node = self.require(&t, "base", entry);
        let subs_node = self.require(&t, "subsystems", entry);
        let (base_node, subs_node) = (base_node?, subs_node?);
        let (base, base_name) = match &base_node.value {
            Value::Str(s) => (
                vec![self.body_ref(base_node, entry, "base", names)?],
                s.clone(),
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
                        None => Some(key.name.clone()),
                    };
                    (bodies, label)
                }
                _ => (
                    self.body_list(value, &sub_entry, names),
                    Some(key.name.clone()),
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
                name: key.name.clone(),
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
