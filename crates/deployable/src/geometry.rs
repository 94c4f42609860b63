//! Table 1, eqs. 1–6 and Table 2 of the TSDAM paper, recomputed: what the mechanism of the
//! paper's inputs does, and which formulas regenerate the printed numbers.
//!
//! **Measured how.** Every ring quantity is a distance between named nodes, so it does not
//! depend on the frame:
//!
//! * stretched length — edge line to edge line of one unit, `|E − Q|` = `W = 3a sin φ`;
//! * height between the chords — chord end to chord end, `|A − G|` = `2a cos φ` (eqs. 5–6);
//! * overall height — knee to knee, `|B − H|`; the knees fold outward, so the stowed unit is
//!   taller than the deployed one; this is also the height of the bounding cylinder;
//! * diameter across the hubs — opposite shared nodes, `|Q#1 − Q#(1+N/2)|`; the shared nodes
//!   are the points farthest from the axis, so this is also the bounding cylinder's diameter;
//! * diameter across the flats — `2r`, twice the distance of the unit planes from the axis;
//! * volume — of the bounding cylinder, `π (D/2)² H` with D across the hubs and H knee to knee;
//! * storage ratio — deployed over stowed, per quantity (the paper's Table 2 convention: its
//!   height ratio 0.465 < 1 is deployed/stowed).
//!
//! Deployed is the lock φ = 40° (80° between the scissors), stowed φ = 6.27° (12.54°).
//!
//! **Scaling.** The paper fixes the aperture at 25 m for 12, 18 and 24 units (Sec. 4), but
//! gives link lengths (Table 1) only once, and N units of the Table-1 unit make a ring of
//! `W / sin(π/N)` across the hubs: 24.75 m, 36.90 m, 49.09 m. Both readings are computed:
//! [`Scaling::Table1`] keeps every unit at Table 1's lengths; [`Scaling::Aperture25`] scales
//! the unit uniformly so that the deployed ring is 25 m across the hubs (the paper's
//! "stretched length" 6.47 / 4.34 / 3.26 m is exactly the side of an N-gon inscribed in 25 m,
//! `25 sin(π/N)`, so that is the reading the paper implies). Scaling multiplies every length
//! by `s`, every volume by `s³` and leaves every ratio alone.
//!
//! The closed form here (lattice + ring placement) is the same construction the ring file
//! `graphs/tsdam-ring.toml` uses; [`measure_points`] measures any solved configuration the same
//! way, and [`solve_ring`] solves the ring file with the kinematics engine, so the two can be
//! compared (`tests/geometry.rs`).

use crate::lattice::{LatticeError, Node, TsdamDimensions};
use nalgebra::{Rotation3, Vector3};
use screwkit_graph::{Mechanism, ParamOverride, Source, Topology, load};
use screwkit_kinematics::{DEFAULT_RANK_TOLERANCE, Kinematics, Mobility};
use std::f64::consts::PI;
use std::path::Path;

mod mobility_table;
pub use mobility_table::*;

mod table2_formulas;
pub use table2_formulas::*;

/// The paper's deployed half scissor angle (40°) in radians.
pub fn deployed_phi() -> f64 {
    40f64.to_radians()
}

/// The paper's stowed half scissor angle (12.54°/2 = 6.27°) in radians.
pub fn stowed_phi() -> f64 {
    (12.54f64 / 2.0).to_radians()
}

/// The half scissor angle of the graph files' reference configuration (25°).
pub const REFERENCE_PHI_DEG: f64 = 25.0;

/// Aperture the paper fixes for every ring (m), Sec. 4.
pub const PAPER_APERTURE: f64 = 25.0;

/// What can go wrong computing the geometry or the mobility table.
#[derive(Debug, thiserror::Error)]
pub enum GeometryError {
    /// The closed-form lattice refused the dimensions or the angle.
    #[error(transparent)]
    Lattice(#[from] LatticeError),
    /// A graph file could not be read or resolved.
    #[error("{file}: {message}")]
    File {
        /// The file.
        file: String,
        /// Why.
        message: String,
    },
    /// A configuration of a graph file does not solve.
    #[error("{file}: {message}")]
    Solve {
        /// The file.
        file: String,
        /// The solver's message.
        message: String,
    },
    /// The file names no point of that id.
    #[error("a measurement needs point `{0}`, which the configuration does not name")]
    MissingPoint(String),
    /// The diameter across the hubs was asked of a ring with an odd number of units.
    #[error("the diameter across the hubs needs an even number of units, got {0}")]
    OddUnits(usize),
}

// ------------------------------------------------------------------ Table 1, eqs. 1–6

/// Table 1 and eqs. 1–6, recomputed unrounded from the paper's inputs (5.09 m, 80°, 50°).
#[derive(Debug, Clone, PartialEq)]
pub struct PaperEquations {
    /// The fourteen link lengths, L1 first (eqs. 1–4), m.
    pub links: [f64; 14],
    /// Eq. 1: L3 = 2.545 · tan 40°.
    pub eq1_l3: f64,
    /// Eq. 2: L1 = 5.09 / sin 50°.
    pub eq2_l1: f64,
    /// Eq. 3: L7 = L1 / 2 (from the unrounded L1).
    pub eq3_l7: f64,
    /// Eq. 3 from the paper's rounded L1 = 6.645: 3.3225 — how 3.323 arises.
    pub eq3_l7_from_rounded: f64,
    /// Eq. 4: L11 = L7 / 2.
    pub eq4_l11: f64,
    /// Eq. 4 from the paper's rounded L7 = 3.323: 1.6615 — how 1.662 arises.
    pub eq4_l11_from_rounded: f64,
    /// Eq. 5, W = L√(2(1 + cos θ1)) solved for θ1 with W = 5.09, L = 3.32 (the paper's
    /// substitution), degrees.
    pub eq5_theta1_deg_rounded: f64,
    /// The same with the unrounded L = L7, degrees (80 exactly, up to roundoff).
    pub eq5_theta1_deg_exact: f64,
    /// Eq. 5 forward: L7 √(2(1 + cos 80°)) — the deployed height between chords, m.
    pub eq5_w: f64,
    /// Eq. 6: L7 √(2(1 + cos 12.54°)) — the stowed height between the chord ends, m.
    pub eq6_h: f64,
}

/// Recompute Table 1 and eqs. 1–6.
pub fn paper_equations() -> PaperEquations {
    let d = TsdamDimensions::from_paper();
    let theta = |w: f64, l: f64| (w * w / (2.0 * l * l) - 1.0).acos().to_degrees();
    let rule = |l: f64, th_deg: f64| l * (2.0 * (1.0 + th_deg.to_radians().cos())).sqrt();
    PaperEquations {
        links: d.links(),
        eq1_l3: 2.545 * 40f64.to_radians().tan(),
        eq2_l1: 5.09 / 50f64.to_radians().sin(),
        eq3_l7: d.side,
        eq3_l7_from_rounded: 6.645 / 2.0,
        eq4_l11: d.support,
        eq4_l11_from_rounded: 3.323 / 2.0,
        eq5_theta1_deg_rounded: theta(5.09, 3.32),
        eq5_theta1_deg_exact: theta(5.09, d.side),
        eq5_w: rule(d.side, 80.0),
        eq6_h: rule(d.side, 12.54),
    }
}

/// Table 1 as printed (m).
pub const TABLE1_PRINTED: [f64; 14] = [
    6.64, 6.64, 2.14, 2.14, 2.14, 2.14, 3.32, 3.32, 3.32, 3.32, 1.66, 1.66, 1.66, 1.66,
];

// ------------------------------------------------------------------ ring measurements

/// Frame-independent measurements of one ring configuration (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RingMeasure {
    /// `|E#1 − Q#1|`: edge line to edge line of unit 1 (the polygon's side).
    pub stretched_length: f64,
    /// `|A#1 − G#1|`: chord end to chord end.
    pub height_between_chords: f64,
    /// `|B#1 − H#1|`: knee to knee (= the bounding cylinder's height).
    pub overall_height: f64,
    /// `|Q#1 − Q#(1+N/2)|`: across opposite shared nodes (hubs).
    pub hub_diameter: f64,
    /// Twice the largest distance of any named point from the ring axis.
    pub bounding_diameter: f64,
    /// Extent of all named points along the ring axis.
    pub bounding_height: f64,
}

impl RingMeasure {
    /// Volume of the bounding cylinder, `π (D/2)² H` (m³).
    pub fn bounding_volume(&self) -> f64 {
        PI * (self.bounding_diameter / 2.0).powi(2) * self.bounding_height
    }

    /// The same configuration with every length multiplied by `s`.
    pub fn scaled(&self, s: f64) -> Self {
        Self {
            stretched_length: s * self.stretched_length,
            height_between_chords: s * self.height_between_chords,
            overall_height: s * self.overall_height,
            hub_diameter: s * self.hub_diameter,
            bounding_diameter: s * self.bounding_diameter,
            bounding_height: s * self.bounding_height,
        }
    }

    /// Largest relative difference of any field from `other`'s.
    pub fn max_relative_difference(&self, other: &Self) -> f64 {
        let pairs = [
            (self.stretched_length, other.stretched_length),
            (self.height_between_chords, other.height_between_chords),
            (self.overall_height, other.overall_height),
            (self.hub_diameter, other.hub_diameter),
            (self.bounding_diameter, other.bounding_diameter),
            (self.bounding_height, other.bounding_height),
        ];
        pairs
            .iter()
            .map(|(a, b)| (a - b).abs() / b.abs().max(1e-300))
            .fold(0.0, f64::max)
    }
}

/// Where the ring file puts a unit-frame point for unit `k` (1-based) of `n`: unit 1 is the
/// unit turned by Rz(90°) and moved to x = r; unit k is unit 1 turned by (k−1)·2π/n about z.
pub fn ring_place(local: Vector3<f64>, k: usize, n: usize, r: f64) -> Vector3<f64> {
    let unit1 = Vector3::new(r - local.y, local.x, local.z);
    let turn = (k - 1) as f64 * std::f64::consts::TAU / n as f64;
    Rotation3::from_axis_angle(&Vector3::z_axis(), turn) * unit1
}

/// Every node of every unit of the closed-form ring at half scissor angle `phi`, named as the
/// ring file names its points (`A#3`).
pub fn ring_points(
    dims: &TsdamDimensions<f64>,
    units: usize,
    phi: f64,
) -> Result<Vec<(String, Vector3<f64>)>, LatticeError> {
    let r = dims.ring_radius(units, phi)?;
    let mut out = Vec::with_capacity(17 * units);
    for k in 1..=units {
        for node in Node::ALL {
            let p = ring_place(dims.node_position(node, phi)?, k, units, r);
            out.push((format!("{}#{k}", node.name()), p));
        }
    }
    Ok(out)
}

/// Measure a ring configuration given by its named points (closed form or solved; any frame).
/// The ring axis is taken through the centroid of the shared nodes (Q#k, Q2#k), along the
/// unit's vertical A#1 − G#1.
pub fn measure_points(
    points: &[(String, Vector3<f64>)],
    units: usize,
) -> Result<RingMeasure, GeometryError> {
    if !units.is_multiple_of(2) {
        return Err(GeometryError::OddUnits(units));
    }
    let get = |name: &str| -> Result<Vector3<f64>, GeometryError> {
        points
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, p)| *p)
            .ok_or_else(|| GeometryError::MissingPoint(name.to_string()))
    };
    let mut hubs = Vec::with_capacity(2 * units);
    for k in 1..=units {
        hubs.push(get(&format!("Q#{k}"))?);
        hubs.push(get(&format!("Q2#{k}"))?);
    }
    let centre = hubs.iter().sum::<Vector3<f64>>() / hubs.len() as f64;
    let axis = (get("A#1")? - get("G#1")?).normalize();
    let (mut rmax, mut zmin, mut zmax) = (0.0f64, f64::INFINITY, f64::NEG_INFINITY);
    for (_, p) in points {
        let d = p - centre;
        let z = d.dot(&axis);
        rmax = rmax.max((d - axis * z).norm());
        zmin = zmin.min(z);
        zmax = zmax.max(z);
    }
    Ok(RingMeasure {
        stretched_length: (get("E#1")? - get("Q#1")?).norm(),
        height_between_chords: (get("A#1")? - get("G#1")?).norm(),
        overall_height: (get("B#1")? - get("H#1")?).norm(),
        hub_diameter: (get("Q#1")? - get(&format!("Q#{}", 1 + units / 2))?).norm(),
        bounding_diameter: 2.0 * rmax,
        bounding_height: zmax - zmin,
    })
}

/// The closed-form ring of Table-1 units at `phi`, measured.
pub fn measure_closed_form(units: usize, phi: f64) -> Result<RingMeasure, GeometryError> {
    let dims = TsdamDimensions::from_paper();
    measure_points(&ring_points(&dims, units, phi)?, units)
}

/// Load a graph file with `name=value` overrides.
pub fn load_graph(path: &Path, overrides: &[String]) -> Result<Mechanism, GeometryError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| GeometryError::File {
        file: file.clone(),
        message: e.to_string(),
    })?;
    let overrides = overrides
        .iter()
        .map(|o| ParamOverride::parse(o))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| GeometryError::File {
            file: file.clone(),
            message: format!("{e:?}"),
        })?;
    load(&Source::new(file.clone(), text), &overrides).map_err(|e| GeometryError::File {
        file,
        message: format!("{e:?}"),
    })
}

/// A ring configuration solved by the kinematics engine.
#[derive(Debug, Clone)]
pub struct SolvedRing {
    /// Units of the ring.
    pub units: usize,
    /// The half scissor angle driven to (rad).
    pub phi: f64,
    /// Every named point of the file, ground frame.
    pub points: Vec<(String, Vector3<f64>)>,
    /// Largest loop-closure residual of the converged configuration (rad and m).
    pub residual: f64,
    /// Continuation steps taken from the φ = 25° reference.
    pub steps: usize,
}

/// Solve `graphs/tsdam-ring.toml` (in `graphs_dir`) with `units` units: drive the input O#1
/// from the φ = 25° reference to half scissor angle `phi` by continuation. O#1 is the relative
/// rotation of L2 to L1, which *decreases* the scissor angle 2φ as it grows: the target is
/// `2·(25° − φ)`. The dead-centre lock φ = 40° itself is singular and cannot be reached by
/// driving O (the solver stops there); solve the stowed state, or the lock's neighbourhood.
pub fn solve_ring(graphs_dir: &Path, units: usize, phi: f64) -> Result<SolvedRing, GeometryError> {
    let path = graphs_dir.join("tsdam-ring.toml");
    let m = load_graph(&path, &[format!("units={units}")])?;
    let file = path.display().to_string();
    let err = |e: screwkit_kinematics::KinematicsError| GeometryError::Solve {
        file: file.clone(),
        message: e.to_string(),
    };
    let k = Kinematics::new(&m, &Topology::new(&m)).map_err(err)?;
    let target = 2.0 * (REFERENCE_PHI_DEG.to_radians() - phi);
    let conf = k.position(&k.reference(), &[target]).map_err(err)?;
    let state = k.motion(&conf.q, &[0.0], &[0.0]).map_err(err)?;
    let points = m
        .points
        .iter()
        .zip(&state.points)
        .map(|(pt, pm)| (pt.id.clone(), pm.position))
        .collect();
    Ok(SolvedRing {
        units,
        phi,
        points,
        residual: conf.residual,
        steps: conf.steps,
    })
}

/// The ring file's own reference configuration at half scissor angle `phi`
/// (`--param phi=…`): no solve, the file's placement expressions (used for the lock, which a
/// continuation cannot reach). Returns the named points and the loop-closure residual there.
pub fn ring_file_at(
    graphs_dir: &Path,
    units: usize,
    phi: f64,
) -> Result<(NamedPoints, f64), GeometryError> {
    let path = graphs_dir.join("tsdam-ring.toml");
    let m = load_graph(&path, &[format!("units={units}"), format!("phi={phi:.17}")])?;
    let file = path.display().to_string();
    let err = |e: screwkit_kinematics::KinematicsError| GeometryError::Solve {
        file: file.clone(),
        message: e.to_string(),
    };
    let k = Kinematics::new(&m, &Topology::new(&m)).map_err(err)?;
    let q = k.reference();
    let residual = screwkit_kinematics::residual_norm(&k.model, &k.geometry, &q);
    let params = m.param_values_f64();
    let pos = m
        .point_positions::<f64>(&params)
        .map_err(|e| GeometryError::File {
            file: file.clone(),
            message: format!("{e:?}"),
        })?;
    let points = m.points.iter().map(|p| p.id.clone()).zip(pos).collect();
    Ok((points, residual))
}

// ------------------------------------------------------------------ Table 2 (a)

/// Named points of a configuration (`A#3`, position).
pub type NamedPoints = Vec<(String, Vector3<f64>)>;

/// Which unit a ring of N is built from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scaling {
    /// Table 1's lengths for every N (the aperture then grows with N).
    Table1,
    /// The unit scaled uniformly so that the deployed ring is 25 m across the hubs.
    Aperture25,
}

impl std::fmt::Display for Scaling {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Scaling::Table1 => "table1-lengths",
            Scaling::Aperture25 => "aperture-25m",
        })
    }
}

/// One column of Table 2 as our mechanism gives it.
#[derive(Debug, Clone, PartialEq)]
pub struct Table2Column {
    /// Units of the ring.
    pub units: usize,
    /// How Table 1's lengths are scaled.
    pub scaling: Scaling,
    /// Length scale applied to Table 1 (1 for [`Scaling::Table1`]).
    pub scale: f64,
    /// The ring at the lock.
    pub deployed: RingMeasure,
    /// The ring stowed.
    pub stowed: RingMeasure,
}

impl Table2Column {
    /// A Table 2 quantity by its row name (`stretched_length`, `deployed_height`, …,
    /// `storage_ratio_volume`), as the audit ids and the report spell them.
    pub fn quantity(&self, name: &str) -> Option<f64> {
        Some(match name {
            "stretched_length" => self.deployed.stretched_length,
            "deployed_height" => self.deployed.overall_height,
            "stowed_height" => self.stowed.overall_height,
            "deployed_diameter" => self.deployed.bounding_diameter,
            "stowed_diameter" => self.stowed.bounding_diameter,
            "deployed_volume" => self.deployed_volume(),
            "stowed_volume" => self.stowed_volume(),
            "storage_ratio_diameter" => self.storage_ratio_diameter(),
            "storage_ratio_height" => self.storage_ratio_height(),
            "storage_ratio_volume" => self.storage_ratio_volume(),
            _ => return None,
        })
    }

    /// The deployed ring's bounding volume (m³).
    pub fn deployed_volume(&self) -> f64 {
        self.deployed.bounding_volume()
    }
    /// The stowed ring's bounding volume (m³).
    pub fn stowed_volume(&self) -> f64 {
        self.stowed.bounding_volume()
    }
    /// Deployed over stowed bounding diameter.
    pub fn storage_ratio_diameter(&self) -> f64 {
        self.deployed.bounding_diameter / self.stowed.bounding_diameter
    }
    /// Deployed over stowed overall (knee-to-knee) height.
    pub fn storage_ratio_height(&self) -> f64 {
        self.deployed.overall_height / self.stowed.overall_height
    }
    /// Deployed over stowed chord-end height (eq. 5 over eq. 6).
    pub fn storage_ratio_height_between_chords(&self) -> f64 {
        self.deployed.height_between_chords / self.stowed.height_between_chords
    }
    /// Deployed over stowed bounding-cylinder volume.
    pub fn storage_ratio_volume(&self) -> f64 {
        self.deployed_volume() / self.stowed_volume()
    }
}

/// Table 2 column from the closed form (identical to the solved ring: see `tests/geometry.rs`).
pub fn table2_column(units: usize, scaling: Scaling) -> Result<Table2Column, GeometryError> {
    let deployed = measure_closed_form(units, deployed_phi())?;
    let stowed = measure_closed_form(units, stowed_phi())?;
    let scale = match scaling {
        Scaling::Table1 => 1.0,
        Scaling::Aperture25 => PAPER_APERTURE / deployed.bounding_diameter,
    };
    Ok(Table2Column {
        units,
        scaling,
        scale,
        deployed: deployed.scaled(scale),
        stowed: stowed.scaled(scale),
    })
}

/// Table 2 (a) for 12, 18 and 24 units under both scalings, Table1 first.
pub fn table2_ours() -> Result<Vec<Table2Column>, GeometryError> {
    let mut out = Vec::new();
    for scaling in [Scaling::Table1, Scaling::Aperture25] {
        for n in [12, 18, 24] {
            out.push(table2_column(n, scaling)?);
        }
    }
    Ok(out)
}
