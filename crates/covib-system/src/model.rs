//! The compiled description of a system: what the file says, every number a compiled
//! [`Expr`] over the parameters, every name resolved to an index.

use covib_mount::Dof;

use crate::expr::Expr;
use crate::params::Parameters;
use crate::tree::Position;

/// A numeric field: its compiled expression and where it stands in the file.
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    /// The compiled value.
    pub expr: Expr,
    /// The key, e.g. `mass`, `at[1]`, `stiffness[2]`.
    pub key: String,
    /// Line and column of the value in the file, where the format gives them.
    pub at: Option<Position>,
}

/// A body of the file.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyDef {
    /// Its name.
    pub name: String,
    /// Where its entry starts in the file.
    pub at: Option<Position>,
    /// Mass, kg.
    pub mass: Field,
    /// Global position of the CoG, m.
    pub cg: [Field; 3],
    /// The inertia tensor about the CoG, kg m², axes global.
    pub inertia: InertiaDef,
    /// The kept DOFs, canonical order.
    pub dofs: Vec<Dof>,
}

/// How a body's inertia is given.
// One per body, read once per file: the size of `None` does not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum InertiaDef {
    /// Principal moments `[I_x, I_y, I_z]` about axes parallel to the global ones.
    Principal([Field; 3]),
    /// The full tensor (rows), `[[Ixx, −Ixy, −Ixz], [−Ixy, Iyy, −Iyz], [−Ixz, −Iyz, Izz]]`.
    Tensor(Box<[[Field; 3]; 3]>),
    /// Not given: the body keeps no rotation, so it does not enter.
    None,
}

/// One end of a mount.
#[derive(Debug, Clone, PartialEq)]
pub enum EndDef {
    /// The ground.
    Ground,
    /// A body (index into [`SystemModel::bodies`]).
    Body(usize),
    /// A lever: bodies with their weights.
    Lever(Vec<(usize, Field)>),
}

impl EndDef {
    /// The bodies this end moves with.
    pub fn bodies(&self) -> Vec<usize> {
        match self {
            EndDef::Ground => Vec::new(),
            EndDef::Body(b) => vec![*b],
            EndDef::Lever(parts) => parts.iter().map(|p| p.0).collect(),
        }
    }
}

/// The wheel track a road input runs on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum WheelTrack {
    /// The left track (`y > 0` for a vehicle going forward along `x`).
    Left,
    /// The right track.
    Right,
}

/// A mount of the file.
#[derive(Debug, Clone, PartialEq)]
pub struct MountDef {
    /// Its name.
    pub name: String,
    /// Where its entry starts.
    pub at_entry: Option<Position>,
    /// The first end (`s` of `Δ = E_s q_s − E_b q_b`).
    pub from: EndDef,
    /// The second end.
    pub to: EndDef,
    /// The joint, one global point for both ends, m.
    pub at: [Field; 3],
    /// Principal stiffness along the local axes, N/m.
    pub stiffness: [Field; 3],
    /// Principal damping along the local axes, N s/m.
    pub damping: [Field; 3],
    /// z-x-z Euler angles ψ, θ, φ of the local axes, degrees.
    pub euler_deg: [Field; 3],
    /// The road input at its ground end, if any.
    pub input: Option<WheelTrack>,
}

/// A response point of the file.
#[derive(Debug, Clone, PartialEq)]
pub struct PointDef {
    /// Its name.
    pub name: String,
    /// Where its entry starts.
    pub at_entry: Option<Position>,
    /// The body it lies on.
    pub body: usize,
    /// Its global position, m.
    pub at: [Field; 3],
}

/// A subsystem of the coupling analysis.
#[derive(Debug, Clone, PartialEq)]
pub struct SubsystemDef {
    /// Its name (the key in `coupling` and `attenuation` outputs).
    pub name: String,
    /// The short label of column names (`gamma_LABEL`, `lambda_LABEL`); default the name.
    pub label: String,
    /// Its bodies, in file order of the list.
    pub bodies: Vec<usize>,
}

/// The `[coupling]` section.
#[derive(Debug, Clone, PartialEq)]
pub struct CouplingDef {
    /// The base's bodies (usually one).
    pub base: Vec<usize>,
    /// The base's name (the body's name for a single body).
    pub base_name: String,
    /// The subsystems, in file order.
    pub subsystems: Vec<SubsystemDef>,
}

impl CouplingDef {
    /// Every body of the coupling set, base first, then each subsystem's: the order of the
    /// coupling analysis's coordinates.
    pub fn bodies(&self) -> Vec<usize> {
        let mut out = self.base.clone();
        for s in &self.subsystems {
            out.extend(&s.bodies);
        }
        out
    }
}

/// A system as its file describes it, compiled: evaluate it for any parameter values with
/// [`SystemModel::evaluate`](crate::SystemModel::evaluate).
#[derive(Debug, Clone, PartialEq)]
pub struct SystemModel {
    /// The file's `name`, if given.
    pub name: Option<String>,
    /// Where it came from (a file name, or `embedded truck`), for messages.
    pub origin: String,
    /// The parameters.
    pub parameters: Parameters,
    /// The bodies, in file order (the order of the coordinates).
    pub bodies: Vec<BodyDef>,
    /// The mounts, in file order.
    pub mounts: Vec<MountDef>,
    /// The response points.
    pub points: Vec<PointDef>,
    /// The coupling section.
    pub coupling: Option<CouplingDef>,
}

impl SystemModel {
    /// The index of the body called `name`.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    /// Every numeric field of the file with the entry it belongs to.
    pub fn fields(&self) -> Vec<(String, &Field)> {
        let mut out = Vec::new();
        for b in &self.bodies {
            let e = format!("body `{}`", b.name);
            out.push((e.clone(), &b.mass));
            out.extend(b.cg.iter().map(|f| (e.clone(), f)));
            match &b.inertia {
                InertiaDef::Principal(p) => out.extend(p.iter().map(|f| (e.clone(), f))),
                InertiaDef::Tensor(t) => out.extend(t.iter().flatten().map(|f| (e.clone(), f))),
                InertiaDef::None => {}
            }
        }
        for m in &self.mounts {
            let e = format!("mount `{}`", m.name);
            for f in
                m.at.iter()
                    .chain(&m.stiffness)
                    .chain(&m.damping)
                    .chain(&m.euler_deg)
            {
                out.push((e.clone(), f));
            }
            for end in [&m.from, &m.to] {
                if let EndDef::Lever(parts) = end {
                    out.extend(parts.iter().map(|(_, f)| (e.clone(), f)));
                }
            }
        }
        for p in &self.points {
            let e = format!("point `{}`", p.name);
            out.extend(p.at.iter().map(|f| (e.clone(), f)));
        }
        out
    }

    /// Whether the coupling analysis reads parameter `index` (through any field of a body of
    /// the coupling set or of a mount touching it). Without a `[coupling]` section: `false`.
    pub fn coupling_reads(&self, index: usize) -> bool {
        let Some(c) = &self.coupling else {
            return false;
        };
        let set = c.bodies();
        let reads = |f: &Field| f.expr.parameters().contains(&index);
        let body_reads = |b: &BodyDef| {
            reads(&b.mass)
                || b.cg.iter().any(reads)
                || match &b.inertia {
                    InertiaDef::Principal(p) => p.iter().any(reads),
                    InertiaDef::Tensor(t) => t.iter().flatten().any(reads),
                    InertiaDef::None => false,
                }
        };
        if set.iter().any(|&i| body_reads(&self.bodies[i])) {
            return true;
        }
        self.mounts.iter().any(|m| {
            let touches = m
                .from
                .bodies()
                .iter()
                .chain(&m.to.bodies())
                .any(|b| set.contains(b));
            let lever_reads = [&m.from, &m.to].iter().any(|e| match e {
                EndDef::Lever(parts) => parts.iter().any(|(_, f)| reads(f)),
                _ => false,
            });
            touches
                && (m
                    .at
                    .iter()
                    .chain(&m.stiffness)
                    .chain(&m.damping)
                    .chain(&m.euler_deg)
                    .any(reads)
                    || lever_reads)
        })
    }
}
