//! Reading a system file: the tree of the file checked against the format of docs/SYSTEM.md and
//! compiled into a [`SystemModel`], with every problem of the file collected.

use covib_mount::Dof;

use crate::expr::Expr;
use crate::model::{
    BodyDef, CouplingDef, EndDef, Field, InertiaDef, MountDef, PointDef, SubsystemDef, SystemModel,
    WheelTrack,
};
use crate::params::{Parameter, Parameters, Quantity, Role};
use crate::problem::{Problem, Problems, closest, hint, hint_or_names};
use crate::tree::{self, Format, Key, LineIndex, Node, Position, Value};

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
        lines: LineIndex::new(source),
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
        // The value rules of the entries that did read, so that a file's broken rules come
        // with its other problems instead of after they are fixed. (A field that reads a
        // parameter with a problem of its own is not checked: see `build::Eval::get`. The
        // evaluation reads each entry's own fields only, never a body index, which may not
        // line up with `bodies` in a file with problems.)
        if let Some(model) = model
            && let Err(p) = model.evaluate(&model.parameters.baseline())
        {
            r.problems.extend(p.list);
        }
        Err(Problems::new(origin, r.problems))
    }
}

struct Reader<'s> {
    /// The line starts of the source, for the positions of its spans.
    lines: LineIndex<'s>,
    problems: Vec<Problem>,
    params: Parameters,
}

/// A table's entries, checked for unknown and repeated keys.
struct Table<'n> {
    entries: &'n [(Key<'n>, Node<'n>)],
    at: Option<Position>,
}

impl<'n> Table<'n> {
    fn get(&self, key: &str) -> Option<&'n Node<'n>> {
        self.entries
            .iter()
            .find(|(k, _)| k.name == key)
            .map(|(_, v)| v)
    }
}

/// `kind `name`` if the table has a string `name`, else `kind[i]`.
fn label(node: &Node, kind: &str, i: usize) -> String {
    match given_name(node) {
        Some(s) => format!("{kind} `{s}`"),
        None => format!("{kind}[{i}]"),
    }
}

/// The `name` string of an entry, whatever else is wrong with it.
fn given_name<'t>(node: &'t Node) -> Option<&'t str> {
    if let Value::Table(entries) = &node.value
        && let Some((_, n)) = entries.iter().find(|(k, _)| k.name == "name")
        && let Value::Str(s) = &n.value
    {
        return Some(s);
    }
    None
}

fn valid_name(s: &str) -> bool {
    !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
}

mod bodies;
mod coupling;
mod mounts;
mod parameters;
mod values;

impl Reader<'_> {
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
        // The names of every body entry, also of one with a problem of its own, so that a
        // mount or point naming it gets no second, misleading "not defined". (A file with any
        // problem is refused, so these line up with `bodies` whenever they are used.)
        let names: Vec<String> = match top.get("body").map(|n| &n.value) {
            Some(Value::Array(items)) => items
                .iter()
                .filter_map(given_name)
                .map(str::to_string)
                .collect(),
            _ => Vec::new(),
        };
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
}
