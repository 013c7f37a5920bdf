//! Evaluating a [`SystemModel`] at parameter values and building the `covib-mount` system:
//! the whole system, or the coupling set with every other body held.

use covib_mount::{Assembly, Body, End, Mount, Orientation, System};
use nalgebra::{Matrix3, Vector3};

use crate::model::{BodyDef, EndDef, Field, InertiaDef, SystemModel};
use crate::problem::{Problem, Problems};

/// The numbers of one body at given parameter values.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyValues {
    /// Mass, kg.
    pub mass: f64,
    /// Global CoG, m.
    pub cg: Vector3<f64>,
    /// Inertia tensor about the CoG, kg m² (zero if the file gives none).
    pub inertia: Matrix3<f64>,
}

/// The numbers of one mount at given parameter values.
#[derive(Debug, Clone, PartialEq)]
pub struct MountValues {
    /// The joint, global, m.
    pub at: Vector3<f64>,
    /// Principal stiffness, N/m.
    pub stiffness: Vector3<f64>,
    /// Principal damping, N s/m.
    pub damping: Vector3<f64>,
    /// The z-x-z Euler angles ψ, θ, φ of the local axes as the file gives them, degrees.
    pub euler_deg: Vector3<f64>,
    /// The local axes.
    pub orientation: Orientation,
    /// Lever weights of the first and second end (empty for a plain end).
    pub weights: [Vec<f64>; 2],
}

/// A system evaluated at parameter values: every field a number, every rule checked.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluated {
    /// Per body, in file order.
    pub bodies: Vec<BodyValues>,
    /// Per mount, in file order.
    pub mounts: Vec<MountValues>,
    /// Per response point: its global position, m.
    pub points: Vec<Vector3<f64>>,
}

/// The entry a field belongs to (`body `cab``), written out only for a problem.
#[derive(Clone, Copy)]
struct Entry<'a> {
    kind: &'static str,
    name: &'a str,
}

impl std::fmt::Display for Entry<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} `{}`", self.kind, self.name)
    }
}

/// Collects field problems while evaluating.
struct Eval<'a> {
    model: &'a SystemModel,
    values: &'a [f64],
    problems: Vec<Problem>,
}

impl Eval<'_> {
    /// The field's value; a problem if it breaks `rule` (`None`: finite only), unless the
    /// field reads a parameter whose value is NaN: one declared with a problem of its own
    /// ([`crate::Parameter::declared`], while a file with problems is read), already
    /// reported.
    #[inline]
    fn get(&mut self, entry: Entry<'_>, f: &Field, rule: Option<Rule>) -> f64 {
        let v = f.expr.eval(self.values);
        // the usual case, every value of every design: finite and within its rule
        if v.is_finite() && rule.is_none_or(|(_, ok)| ok(v)) {
            return v;
        }
        self.check(entry, f, rule, v)
    }

    /// [`Eval::get`]'s value `v` that is not finite or breaks `rule`: its problem, unless it
    /// comes from a broken parameter.
    #[cold]
    #[inline(never)]
    fn check(&mut self, entry: Entry<'_>, f: &Field, rule: Option<Rule>, v: f64) -> f64 {
        let reads_a_broken_parameter =
            || f.expr.parameters().iter().any(|&i| self.values[i].is_nan());
        let broken = if v.is_nan() && reads_a_broken_parameter() {
            None
        } else if !v.is_finite() {
            Some("must be finite")
        } else {
            rule.and_then(|(words, ok)| (!ok(v)).then_some(words))
        };
        if let Some(words) = broken {
            let from = if f.expr.as_constant().is_some() && f.expr.text().is_empty() {
                String::new()
            } else {
                let names: Vec<String> = f
                    .expr
                    .parameters()
                    .iter()
                    .map(|&i| {
                        let p = &self.model.parameters.list()[i];
                        format!("{} = {}", p.name, self.values[i])
                    })
                    .collect();
                if names.is_empty() {
                    format!(" (from \"{}\")", f.expr.text())
                } else {
                    format!(" (from \"{}\" with {})", f.expr.text(), names.join(", "))
                }
            };
            self.problems.push(Problem {
                at: f.at,
                entry: entry.to_string(),
                message: format!("`{}` {words}, got {v}{from}", f.key),
            });
        }
        v
    }

    fn vec3(&mut self, entry: Entry<'_>, f: &[Field; 3], rule: Option<Rule>) -> Vector3<f64> {
        Vector3::new(
            self.get(entry, &f[0], rule),
            self.get(entry, &f[1], rule),
            self.get(entry, &f[2], rule),
        )
    }
}

/// A value rule: what the value must be, and the test.
type Rule = (&'static str, fn(f64) -> bool);

const POSITIVE: Option<Rule> = Some(("must be > 0", |v| v > 0.0));
const NON_NEGATIVE: Option<Rule> = Some(("must be >= 0", |v| v >= 0.0));

impl SystemModel {
    /// Evaluates every field at `values` (indexed as [`SystemModel::parameters`]) and checks
    /// the rules that hold for any values: finite numbers, masses `> 0`, stiffness and
    /// damping `>= 0`.
    ///
    /// # Errors
    /// Every broken rule, each naming the entry, the field, its expression and the values
    /// of the parameters it reads.
    ///
    /// # Panics
    /// If `values` is shorter than the parameter list.
    pub fn evaluate(&self, values: &[f64]) -> Result<Evaluated, Problems> {
        assert!(
            values.len() >= self.parameters.len(),
            "one value per parameter"
        );
        let mut e = Eval {
            model: self,
            values,
            problems: Vec::new(),
        };
        let bodies = self.bodies.iter().map(|b| body_values(&mut e, b)).collect();
        let mounts = self
            .mounts
            .iter()
            .map(|m| {
                let entry = Entry {
                    kind: "mount",
                    name: &m.name,
                };
                let at = e.vec3(entry, &m.at, None);
                let stiffness = e.vec3(entry, &m.stiffness, NON_NEGATIVE);
                let damping = e.vec3(entry, &m.damping, NON_NEGATIVE);
                let deg = e.vec3(entry, &m.euler_deg, None);
                let orientation = if deg == Vector3::zeros() || !deg.iter().all(|v| v.is_finite()) {
                    Orientation::identity()
                } else {
                    Orientation::euler(deg.x.to_radians(), deg.y.to_radians(), deg.z.to_radians())
                        .unwrap_or_else(|_| Orientation::identity())
                };
                let weights = [&m.from, &m.to].map(|end| match end {
                    EndDef::Lever(parts) => {
                        parts.iter().map(|(_, f)| e.get(entry, f, None)).collect()
                    }
                    _ => Vec::new(),
                });
                MountValues {
                    at,
                    stiffness,
                    damping,
                    euler_deg: deg,
                    orientation,
                    weights,
                }
            })
            .collect();
        let points = self
            .points
            .iter()
            .map(|p| {
                let entry = Entry {
                    kind: "point",
                    name: &p.name,
                };
                e.vec3(entry, &p.at, None)
            })
            .collect();
        if e.problems.is_empty() {
            Ok(Evaluated {
                bodies,
                mounts,
                points,
            })
        } else {
            Err(Problems::new(&self.origin, e.problems))
        }
    }

    /// The whole system as a `covib-mount` system: every body, every mount.
    ///
    /// # Errors
    /// A rule that only the assembled body can check (an inertia tensor that is not
    /// symmetric, or not positive definite on the kept rotations), naming the body.
    pub fn mount_system(&self, ev: &Evaluated) -> Result<System, Problems> {
        let all: Vec<usize> = (0..self.bodies.len()).collect();
        self.system_of(ev, &all)
    }

    /// The system of the bodies `keep` (in that order), every other body held fixed: a mount
    /// end on a held body acts as the ground at the same point (a lever keeps its parts on
    /// kept bodies), and a mount with no kept body is left out.
    ///
    /// # Errors
    /// As [`SystemModel::mount_system`].
    pub fn system_of(&self, ev: &Evaluated, keep: &[usize]) -> Result<System, Problems> {
        let mut sys = System::new();
        let mut problems = Vec::new();
        for &b in keep {
            let def = &self.bodies[b];
            let v = &ev.bodies[b];
            let body = Body::new(def.name.clone(), v.mass, v.inertia, &def.dofs)
                .and_then(|body| body.at(v.cg));
            match body.and_then(|body| sys.add_body(body)) {
                Ok(_) => {}
                Err(err) => problems.push(Problem {
                    at: def.at,
                    entry: format!("body `{}`", def.name),
                    message: strip_subject(&err.to_string(), &def.name),
                }),
            }
        }
        if !problems.is_empty() {
            return Err(Problems::new(&self.origin, problems));
        }
        for (m, v) in self.mounts.iter().zip(&ev.mounts) {
            // an end's parts on kept bodies (a held body acts as the ground)
            let end = |e: &EndDef, weights: &[f64]| -> End {
                let name = |b: usize| self.bodies[b].name.as_str();
                match e {
                    EndDef::Body(_) => match kept_parts(e, weights, v, ev, keep).next() {
                        Some((b, _, point)) => End::body(name(b), point),
                        None => End::Ground,
                    },
                    EndDef::Lever(_) => {
                        let kept: Vec<_> = kept_parts(e, weights, v, ev, keep)
                            .map(|(b, w, point)| (name(b), w.unwrap_or(1.0), point))
                            .collect();
                        if kept.is_empty() {
                            End::Ground
                        } else {
                            End::lever(kept)
                        }
                    }
                    EndDef::Ground => End::Ground,
                }
            };
            let first = end(&m.from, &v.weights[0]);
            let second = end(&m.to, &v.weights[1]);
            if first == End::Ground && second == End::Ground {
                continue;
            }
            let mount = Mount::new(
                m.name.clone(),
                first,
                second,
                v.orientation,
                v.stiffness,
                v.damping,
            )
            .and_then(|mount| sys.add_mount(mount));
            if let Err(err) = mount {
                problems.push(Problem {
                    at: m.at_entry,
                    entry: format!("mount `{}`", m.name),
                    message: err.to_string(),
                });
            }
        }
        if problems.is_empty() {
            Ok(sys)
        } else {
            Err(Problems::new(&self.origin, problems))
        }
    }

    /// Puts the numbers of `ev` into `sys`, a system that [`SystemModel::system_of`] built
    /// for the same `keep` at other values, so that it is the system `system_of` builds at
    /// `ev` (the same bodies, mounts and checks of the numbers, without allocating).
    /// `points` and `weights` are scratch space.
    ///
    /// # Errors
    /// A number that `system_of` would reject; `sys` may then hold some of the new numbers
    /// (build it again with `system_of`, which also gives the error in the file's terms).
    pub(crate) fn refill_system(
        &self,
        sys: &mut System,
        ev: &Evaluated,
        keep: &[usize],
        points: &mut Vec<Vector3<f64>>,
        weights: &mut Vec<f64>,
    ) -> covib_mount::Result<()> {
        for (slot, &b) in keep.iter().enumerate() {
            let v = &ev.bodies[b];
            sys.set_body_numbers(slot, v.mass, v.inertia, v.cg)?;
        }
        let mut index = 0;
        for (m, v) in self.mounts.iter().zip(&ev.mounts) {
            points.clear();
            weights.clear();
            for (e, w) in [(&m.from, &v.weights[0]), (&m.to, &v.weights[1])] {
                for (_, weight, point) in kept_parts(e, w, v, ev, keep) {
                    points.push(point);
                    weights.extend(weight);
                }
            }
            if points.is_empty() {
                // both ends held or ground: `system_of` leaves the mount out
                continue;
            }
            sys.set_mount_numbers(
                index,
                v.orientation,
                v.stiffness,
                v.damping,
                points,
                weights,
            )?;
            index += 1;
        }
        Ok(())
    }

    /// An error of the coupling set's assembly, as a problem of the file.
    pub(crate) fn assembly_problem(&self, e: &covib_mount::Error) -> Problems {
        Problems::new(
            &self.origin,
            vec![Problem {
                at: None,
                entry: "coupling".into(),
                message: e.to_string(),
            }],
        )
    }

    /// Renames and merges the body blocks of an assembly of the coupling set's bodies
    /// (in [`CouplingDef::bodies`](crate::model::CouplingDef::bodies) order) into one block
    /// per group, named after the base and the subsystems, in place.
    pub(crate) fn group_coupling_blocks(&self, asm: &mut Assembly) {
        let Some(c) = &self.coupling else {
            return;
        };
        let groups = std::iter::once((c.base_name.as_str(), c.base.len())).chain(
            c.subsystems
                .iter()
                .map(|s| (s.name.as_str(), s.bodies.len())),
        );
        // group g starts at member `next >= g`, so block g is written after it is read
        let mut next = 0;
        let mut count_groups = 0;
        for (g, (name, count)) in groups.enumerate() {
            let members = &asm.bodies[next..next + count];
            let offset = members[0].offset;
            let ndof = members.iter().map(|b| b.ndof).sum();
            let block = &mut asm.bodies[g];
            block.name.clear();
            block.name.push_str(name);
            block.offset = offset;
            block.ndof = ndof;
            next += count;
            count_groups = g + 1;
        }
        asm.bodies.truncate(count_groups);
    }

    /// The assembly of the coupling set (`[coupling]`): the base's and subsystems' bodies in
    /// that order, every other body held, one block per group (named after the base and the
    /// subsystems), ready for `covib-coupling`. `None` without a `[coupling]` section.
    ///
    /// # Errors
    /// As [`SystemModel::system_of`].
    pub fn coupling_assembly(&self, ev: &Evaluated) -> Result<Option<Assembly>, Problems> {
        let Some(c) = &self.coupling else {
            return Ok(None);
        };
        let sys = self.system_of(ev, &c.bodies())?;
        let mut asm = sys.assemble().map_err(|e| self.assembly_problem(&e))?;
        self.group_coupling_blocks(&mut asm);
        Ok(Some(asm))
    }
}

/// The parts of end `e` of a mount (its numbers `v`, the end's lever weights `weights`) on
/// the kept bodies `keep`: `(body, lever weight, point relative to the body's CoG)`, the
/// weight `None` for a plain end. A held body acts as the ground, so it has no part.
fn kept_parts<'a>(
    e: &'a EndDef,
    weights: &'a [f64],
    v: &'a MountValues,
    ev: &'a Evaluated,
    keep: &'a [usize],
) -> impl Iterator<Item = (usize, Option<f64>, Vector3<f64>)> + 'a {
    let (single, lever): (Option<usize>, &[(usize, crate::model::Field)]) = match e {
        EndDef::Body(b) => (Some(*b), &[]),
        EndDef::Lever(parts) => (None, parts.as_slice()),
        EndDef::Ground => (None, &[]),
    };
    let point = move |b: usize| v.at - ev.bodies[b].cg;
    single
        .filter(|b| keep.contains(b))
        .map(move |b| (b, None, point(b)))
        .into_iter()
        .chain(
            lever
                .iter()
                .zip(weights)
                .filter(|((b, _), _)| keep.contains(b))
                .map(move |((b, _), &w)| (*b, Some(w), point(*b))),
        )
}

fn body_values(e: &mut Eval<'_>, b: &BodyDef) -> BodyValues {
    let entry = Entry {
        kind: "body",
        name: &b.name,
    };
    let mass = e.get(entry, &b.mass, POSITIVE);
    let cg = e.vec3(entry, &b.cg, None);
    let inertia = match &b.inertia {
        InertiaDef::Principal(p) => Matrix3::from_diagonal(&e.vec3(entry, p, NON_NEGATIVE)),
        InertiaDef::Tensor(t) => {
            let mut m = Matrix3::zeros();
            for (i, row) in t.iter().enumerate() {
                for (j, f) in row.iter().enumerate() {
                    m[(i, j)] = e.get(entry, f, None);
                }
            }
            m
        }
        InertiaDef::None => Matrix3::zeros(),
    };
    BodyValues { mass, cg, inertia }
}

/// `covib-mount`'s messages name the body; the entry already does.
fn strip_subject(message: &str, name: &str) -> String {
    message
        .replace(&format!(" of body `{name}`"), "")
        .replace(&format!("body `{name}` "), "")
}

impl SystemModel {
    /// The bodies mount `index` moves with: `(body, signed weight, point relative to the
    /// body's CoG)`, `+w` for the first end and `−w` for the second (eq 7), at `ev`.
    pub fn mount_parts(&self, ev: &Evaluated, index: usize) -> Vec<(usize, f64, Vector3<f64>)> {
        let m = &self.mounts[index];
        let v = &ev.mounts[index];
        let mut out = Vec::new();
        for (end, sign, weights) in [(&m.from, 1.0, &v.weights[0]), (&m.to, -1.0, &v.weights[1])] {
            match end {
                EndDef::Ground => {}
                EndDef::Body(b) => out.push((*b, sign, v.at - ev.bodies[*b].cg)),
                EndDef::Lever(parts) => {
                    for ((b, _), w) in parts.iter().zip(weights) {
                        out.push((*b, sign * w, v.at - ev.bodies[*b].cg));
                    }
                }
            }
        }
        out
    }
}
