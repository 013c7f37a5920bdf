//! The 15-DOF three-axle truck of the ride model assembled by hand (docs/MODEL.md §4): 9
//! body DOFs plus 3 axles × (bounce, roll) on 6 tyres, every element a vertical spring
//! `k gᵀg` with its row `g` written out. This was the crate's own truck before the ride
//! model was built from system files; the tests keep it as the independent assembly the
//! file-built model is checked against.

#![allow(dead_code)]

use covib_road::{CAB_FLOOR, CARRIAGE_FLOOR, ResponsePoint, RideModel, RoadInput, Track};
use covib_vehicle::Params;
use nalgebra::{DMatrix, DVector, SMatrix, SVector};

/// Number of DOFs.
pub const NDOF: usize = 15;
/// A 15 × 15 matrix.
pub type Mat15 = SMatrix<f64, NDOF, NDOF>;
/// A 15-vector.
pub type Vec15 = SVector<f64, NDOF>;

/// DOF index of the chassis bounce `z` (then roll `α` = 1, pitch `β` = 2).
pub const CHASSIS_Z: usize = 0;
/// DOF index of the cab bounce (then roll 4, pitch 5).
pub const CAB_Z: usize = 3;
/// DOF index of the carriage bounce (then roll 7, pitch 8).
pub const CARRIAGE_Z: usize = 6;
/// DOF index of the front axle bounce (roll 10); middle axle 11, 12; rear axle 13, 14.
pub const AXLE_Z: [usize; 3] = [9, 11, 13];

/// DOF names, in order.
pub const DOF_NAMES: [&str; NDOF] = [
    "chassis z",
    "chassis roll",
    "chassis pitch",
    "cab z",
    "cab roll",
    "cab pitch",
    "carriage z",
    "carriage roll",
    "carriage pitch",
    "front axle z",
    "front axle roll",
    "middle axle z",
    "middle axle roll",
    "rear axle z",
    "rear axle roll",
];

/// One tyre: a vertical spring (and damper) from the road to an axle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tyre {
    /// Axle 0 (front), 1 (middle), 2 (rear).
    pub axle: usize,
    /// The wheel track it runs on (left tyres `y > 0`).
    pub track: Track,
    /// Longitudinal position relative to the chassis CoG, m.
    pub x: f64,
    /// Lateral position `±y_tyre`, m.
    pub y: f64,
    /// Stiffness `k_tyre_j`, N/m.
    pub k: f64,
    /// Damping `c_tyre_j`, N s/m.
    pub c: f64,
}

impl Tyre {
    /// The tyre's row `g` (its contact point's vertical displacement is `g·q`):
    /// `1` on the axle bounce, `y` on the axle roll.
    pub fn row(&self) -> Vec15 {
        let mut g = Vec15::zeros();
        g[AXLE_Z[self.axle]] = 1.0;
        g[AXLE_Z[self.axle] + 1] = self.y;
        g
    }
}

/// The assembled ride model: `M q̈ + C q̇ + K q = Σ_j g_jᵀ (k_j w_j + c_j ẇ_j)`.
#[derive(Debug, Clone, PartialEq)]
pub struct TruckModel {
    /// Mass matrix (diagonal).
    pub m: Mat15,
    /// Damping matrix, tyres included.
    pub c: Mat15,
    /// Stiffness matrix, tyres included.
    pub k: Mat15,
    /// The six tyres: front left, front right, middle left, middle right, rear left, rear
    /// right.
    pub tyres: [Tyre; 6],
}

/// Vertical row of a body with DOFs `(z, α, β)` at plan point `(x, y)` from its CoG:
/// `(1, y, −x)` (MODEL.md §1).
fn body_row(g: &mut Vec15, body: usize, x: f64, y: f64, sign: f64) {
    g[3 * body] += sign;
    g[3 * body + 1] += sign * y;
    g[3 * body + 2] -= sign * x;
}

/// Vertical row of an axle with DOFs `(z, α)` at lateral position `y`: `(1, y)`.
fn axle_row(g: &mut Vec15, axle: usize, y: f64, scale: f64) {
    g[AXLE_Z[axle]] += scale;
    g[AXLE_Z[axle] + 1] += scale * y;
}

fn add(mat: &mut Mat15, value: f64, g: &Vec15) {
    mat.ger(value, g, g, 1.0);
}

impl TruckModel {
    /// Assembles the model from the parameter set (MODEL.md §3 positions, §4 ride values).
    pub fn from_params(p: &Params) -> Self {
        let mut m = Mat15::zeros();
        let bodies = [
            "m_cha", "ix_cha", "iy_cha", "m_cab", "ix_cab", "iy_cab", "m_car", "ix_car", "iy_car",
        ]
        .map(|n| p[n]);
        let axles = [
            p["m_ax1"],
            p["ix_ax1"],
            p["m_ax2"],
            p["ix_ax2"],
            p["m_ax3"],
            p["ix_ax3"],
        ];
        for (i, v) in bodies.into_iter().chain(axles).enumerate() {
            m[(i, i)] = v;
        }
        let mut k = Mat15::zeros();
        let mut c = Mat15::zeros();
        let (cha, cab, car) = (0, 1, 2);
        let (l5, l6) = (p["l5"], p["l6"]);
        // Cab mounts: (x, y) from the cab CoG; the chassis point is offset by (l5, 0).
        let cab_mounts = [
            (p["l11"], p["l13"]),
            (p["l11"], -p["l13"]),
            (-p["l12"], p["l14"]),
            (-p["l12"], -p["l14"]),
        ];
        for (i, (x, y)) in cab_mounts.into_iter().enumerate() {
            let mut g = Vec15::zeros();
            body_row(&mut g, cab, x, y, 1.0);
            body_row(&mut g, cha, l5 + x, y, -1.0);
            add(&mut k, p[format!("k_cab{}", i + 1).as_str()], &g);
            add(&mut c, p[format!("c_cab{}", i + 1).as_str()], &g);
        }
        // Carriage mounts 1..8, front to rear; the chassis point is offset by (−l6, 0).
        let car_mounts = [
            (p["l23"], p["l25"]),
            (p["l23"], -p["l25"]),
            (p["l21"], p["l26"]),
            (p["l21"], -p["l26"]),
            (-p["l22"], p["l27"]),
            (-p["l22"], -p["l27"]),
            (-p["l24"], p["l28"]),
            (-p["l24"], -p["l28"]),
        ];
        for (i, (x, y)) in car_mounts.into_iter().enumerate() {
            let mut g = Vec15::zeros();
            body_row(&mut g, car, x, y, 1.0);
            body_row(&mut g, cha, x - l6, y, -1.0);
            add(&mut k, p[format!("k_car{}", i + 1).as_str()], &g);
            add(&mut c, p[format!("c_car{}", i + 1).as_str()], &g);
        }
        // Front suspensions: chassis (l1, ±l3) to the front axle at y = ±l3.
        for (i, y) in [p["l3"], -p["l3"]].into_iter().enumerate() {
            let mut g = Vec15::zeros();
            body_row(&mut g, cha, p["l1"], y, 1.0);
            axle_row(&mut g, 0, y, -1.0);
            add(&mut k, p[format!("k_sus{}", i + 1).as_str()], &g);
            add(&mut c, p[format!("c_sus{}", i + 1).as_str()], &g);
        }
        // Rear suspensions: chassis (−l2, ±l4) to a massless balance beam whose pivot
        // moves with the mean of the middle and rear axles (E row ½ on each; choice).
        for (i, y) in [p["l4"], -p["l4"]].into_iter().enumerate() {
            let mut g = Vec15::zeros();
            body_row(&mut g, cha, -p["l2"], y, 1.0);
            axle_row(&mut g, 1, y, -0.5);
            axle_row(&mut g, 2, y, -0.5);
            add(&mut k, p[format!("k_sus{}", i + 3).as_str()], &g);
            add(&mut c, p[format!("c_sus{}", i + 3).as_str()], &g);
        }
        let b = p["b_tandem"];
        let xs = [p["l1"], -p["l2"] + b, -p["l2"] - b];
        let yt = p["y_tyre"];
        let tyre = |axle: usize, track: Track| Tyre {
            axle,
            track,
            x: xs[axle],
            y: if track == Track::Left { yt } else { -yt },
            k: p[format!("k_tyre{}", axle + 1).as_str()],
            c: p[format!("c_tyre{}", axle + 1).as_str()],
        };
        let tyres = [
            tyre(0, Track::Left),
            tyre(0, Track::Right),
            tyre(1, Track::Left),
            tyre(1, Track::Right),
            tyre(2, Track::Left),
            tyre(2, Track::Right),
        ];
        for t in &tyres {
            let g = t.row();
            add(&mut k, t.k, &g);
            add(&mut c, t.c, &g);
        }
        TruckModel { m, c, k, tyres }
    }

    /// The baseline truck.
    pub fn baseline() -> Self {
        Self::from_params(&Params::baseline())
    }

    /// Longitudinal position of the front axle, m.
    pub fn x_front(&self) -> f64 {
        self.tyres
            .iter()
            .map(|t| t.x)
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// Longitudinal position of the rearmost axle, m.
    pub fn x_rear(&self) -> f64 {
        self.tyres.iter().map(|t| t.x).fold(f64::INFINITY, f64::min)
    }

    /// Road delay of a tyre behind the front axle at speed `v`: `τ = (x_front − x)/v`.
    pub fn delay(&self, tyre: &Tyre, v: f64) -> f64 {
        (self.x_front() - tyre.x) / v
    }
}

/// Names of the truck's tyres in [`TruckModel::tyres`] order (the file's mount names).
pub const TYRE_NAMES: [&str; 6] = [
    "tyre_front_left",
    "tyre_front_right",
    "tyre_middle_left",
    "tyre_middle_right",
    "tyre_rear_left",
    "tyre_rear_right",
];

/// The hand-built truck as a generic ride model: tyre `j` is the input `k_j g_j`, `c_j g_j`
/// at its axle's `x` on its track; the points `carriage_floor` and `cab_floor` are the
/// carriage and cab CoG plan points, rows `e_6` and `e_3`.
pub fn ride_model(t: &TruckModel) -> RideModel {
    let dm = |a: &Mat15| DMatrix::from_fn(NDOF, NDOF, |i, j| a[(i, j)]);
    let inputs = t
        .tyres
        .iter()
        .zip(TYRE_NAMES)
        .map(|(ty, name)| {
            let g = ty.row();
            RoadInput {
                name: name.into(),
                track: ty.track,
                x: ty.x,
                stiffness: DVector::from_iterator(NDOF, g.iter().map(|gi| ty.k * gi)),
                damping: DVector::from_iterator(NDOF, g.iter().map(|gi| ty.c * gi)),
            }
        })
        .collect();
    let unit = |i: usize| {
        let mut r = DVector::zeros(NDOF);
        r[i] = 1.0;
        r
    };
    RideModel {
        m: dm(&t.m),
        c: dm(&t.c),
        k: dm(&t.k),
        dof_names: DOF_NAMES.iter().map(|s| s.to_string()).collect(),
        inputs,
        points: vec![
            ResponsePoint {
                name: CARRIAGE_FLOOR.into(),
                row: unit(CARRIAGE_Z),
            },
            ResponsePoint {
                name: CAB_FLOOR.into(),
                row: unit(CAB_Z),
            },
        ],
    }
}
