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

// ------------------------------------------------------------------ Table 2 (b)

/// Table 2 as printed: `(quantity, [12, 18, 24])`.
pub const TABLE2_PRINTED: [(&str, [f64; 3]); 10] = [
    ("stretched_length", [6.470, 4.34, 3.26]),
    ("deployed_height", [5.09, 3.436, 2.581]),
    ("stowed_height", [11.010, 7.386, 5.548]),
    ("deployed_diameter", [25.0, 25.0, 25.0]),
    ("stowed_diameter", [3.246, 2.176, 1.634]),
    ("deployed_volume", [2400.584, 724.61, 307.109]),
    ("stowed_volume", [86.979, 26.211, 11.114]),
    ("storage_ratio_diameter", [7.702, 11.5, 15.3]),
    ("storage_ratio_height", [0.465, 0.465, 0.465]),
    ("storage_ratio_volume", [27.6, 27.6, 27.6]),
];

/// The printed Table 2 value of `quantity` for `units`.
pub fn table2_printed(quantity: &str, units: usize) -> Option<f64> {
    let col = [12, 18, 24].iter().position(|&n| n == units)?;
    TABLE2_PRINTED
        .iter()
        .find(|(q, _)| *q == quantity)
        .map(|(_, v)| v[col])
}

/// Half a unit in the last printed digit of `x` as printed in `text`.
pub fn printed_half_ulp(text: &str) -> f64 {
    let decimals = text.split_once('.').map_or(0, |(_, d)| d.len());
    0.5 * 10f64.powi(-(decimals as i32))
}

/// A candidate formula for a printed Table 2 number: no free parameters, only the paper's own
/// numbers (25 m, N, the printed or text values) and geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct FormulaRow {
    /// The Table 2 row (as [`Table2Column::quantity`] names it).
    pub quantity: &'static str,
    /// Units of the ring.
    pub units: usize,
    /// As printed.
    pub paper: f64,
    /// The printed text of the number (for its precision).
    pub paper_text: String,
    /// The formula, in words.
    pub formula: String,
    /// Its value; `None` when no formula reproducing the number was found.
    pub value: Option<f64>,
    /// `value` rounds to the printed number (within half a unit of its last printed digit).
    pub reproduces: bool,
}

fn printed_text(quantity: &str, units: usize) -> String {
    // The number as the paper prints it (trailing zeros matter for the precision).
    let t = match (quantity, units) {
        ("stretched_length", 12) => "6.470",
        ("stretched_length", 18) => "4.34",
        ("stretched_length", 24) => "3.26",
        ("deployed_height", 12) => "5.09",
        ("deployed_height", 18) => "3.436",
        ("deployed_height", 24) => "2.581",
        ("stowed_height", 12) => "11.010",
        ("stowed_height", 18) => "7.386",
        ("stowed_height", 24) => "5.548",
        ("deployed_diameter", _) => "25",
        ("stowed_diameter", 12) => "3.246",
        ("stowed_diameter", 18) => "2.176",
        ("stowed_diameter", 24) => "1.634",
        ("deployed_volume", 12) => "2400.584",
        ("deployed_volume", 18) => "724.61",
        ("deployed_volume", 24) => "307.109",
        ("stowed_volume", 12) => "86.979",
        ("stowed_volume", 18) => "26.211",
        ("stowed_volume", 24) => "11.114",
        ("storage_ratio_diameter", 12) => "7.702",
        ("storage_ratio_diameter", 18) => "11.5",
        ("storage_ratio_diameter", 24) => "15.3",
        ("storage_ratio_height", _) => "0.465",
        ("storage_ratio_volume", _) => "27.6",
        _ => "",
    };
    t.to_string()
}

/// The text's 12-unit deployed height (Sec. 4: "a larger deployed height (5.122m)").
pub const TEXT_HEIGHT_12: f64 = 5.122;

/// Table 2 (b): for every printed number, the parameter-free formula that regenerates it, or
/// `None` where none was found. Searched: 25 sin(π/N); the unit geometry (eqs. 1–6, knee to
/// knee); scaling the 12-unit column by the printed stretched lengths or heights; cylinder
/// and regular-polygon prisms; the ratios of the printed numbers.
pub fn table2_formulas() -> Vec<FormulaRow> {
    let p = |q: &str, n: usize| table2_printed(q, n).unwrap_or(f64::NAN);
    let mut rows = Vec::new();
    let mut push = |quantity: &'static str, units: usize, formula: String, value: Option<f64>| {
        let paper = p(quantity, units);
        let paper_text = printed_text(quantity, units);
        let reproduces = value
            .is_some_and(|v| (v - paper).abs() <= printed_half_ulp(&paper_text) * (1.0 + 1e-9));
        rows.push(FormulaRow {
            quantity,
            units,
            paper,
            paper_text,
            formula,
            value,
            reproduces,
        });
    };
    for n in [12usize, 18, 24] {
        let nf = n as f64;
        push(
            "stretched_length",
            n,
            format!("25·sin(π/{n}): the side of a {n}-gon inscribed in the 25 m aperture"),
            Some(PAPER_APERTURE * (PI / nf).sin()),
        );
    }
    push(
        "deployed_height",
        12,
        "the design input 5.09 m (Sec. 4; the text's 5.122 m differs)".into(),
        Some(5.09),
    );
    for n in [18usize, 24] {
        push(
            "deployed_height",
            n,
            format!(
                "5.122 × {} / 6.47: the text's 12-unit height scaled by the printed stretched lengths",
                p("stretched_length", n)
            ),
            Some(TEXT_HEIGHT_12 * p("stretched_length", n) / 6.47),
        );
    }
    push(
        "stowed_height",
        12,
        "none found: 11.010/5.122 = 2.1496 exceeds the unit's largest possible stowed/deployed height (a + L3)/(a cos 40°) = 2.1445".into(),
        None,
    );
    for n in [18usize, 24] {
        push(
            "stowed_height",
            n,
            format!(
                "11.010 × {} / 5.122: the 12-unit stowed height scaled by the printed deployed heights",
                p("deployed_height", n)
            ),
            Some(11.010 * p("deployed_height", n) / TEXT_HEIGHT_12),
        );
    }
    for n in [12usize, 18, 24] {
        push(
            "deployed_diameter",
            n,
            "the design input (Sec. 4)".into(),
            Some(PAPER_APERTURE),
        );
    }
    push(
        "stowed_diameter",
        12,
        "none found (25/7.702; ≈ 39/N but 3.246·12 = 38.95, 2.176·18 = 39.17, 1.634·24 = 39.22)"
            .into(),
        None,
    );
    for n in [18usize, 24] {
        push(
            "stowed_diameter",
            n,
            format!(
                "nearest: 3.246 × {} / 5.122 (scaled with the height), not at printed precision",
                p("deployed_height", n)
            ),
            Some(3.246 * p("deployed_height", n) / TEXT_HEIGHT_12),
        );
    }
    // Volumes: a regular 12-gon prism inscribed in the diameter, (12/8)·sin 30°·D²·h = 0.75 D² h.
    let prism12 = |d: f64, h: f64| 12.0 / 8.0 * (PI / 6.0).sin() * d * d * h;
    push(
        "deployed_volume",
        12,
        "nearest: 12-gon prism inscribed in 25 m × 5.122 m = 0.75·25²·5.122 (a 25 m cylinder × 5.122 gives 2514.2)".into(),
        Some(prism12(PAPER_APERTURE, TEXT_HEIGHT_12)),
    );
    for n in [18usize, 24] {
        push(
            "deployed_volume",
            n,
            format!(
                "nearest: 2400.584 × ({} / 5.122)³ — as if the whole antenna, aperture too, scaled with the height (contradicts the fixed 25 m)",
                p("deployed_height", n)
            ),
            Some(2400.584 * (p("deployed_height", n) / TEXT_HEIGHT_12).powi(3)),
        );
    }
    for n in [12usize, 18, 24] {
        push(
            "stowed_volume",
            n,
            format!(
                "nearest: 12-gon prism 0.75 × {}² × {} (a cylinder π/4·D²·h gives {:.3})",
                p("stowed_diameter", n),
                p("stowed_height", n),
                PI / 4.0 * p("stowed_diameter", n).powi(2) * p("stowed_height", n)
            ),
            Some(prism12(p("stowed_diameter", n), p("stowed_height", n))),
        );
    }
    for n in [12usize, 18, 24] {
        push(
            "storage_ratio_diameter",
            n,
            format!("25 / {} (printed diameters)", p("stowed_diameter", n)),
            Some(PAPER_APERTURE / p("stowed_diameter", n)),
        );
    }
    for n in [12usize, 18, 24] {
        let h = if n == 12 {
            TEXT_HEIGHT_12
        } else {
            p("deployed_height", n)
        };
        push(
            "storage_ratio_height",
            n,
            format!(
                "{h} / {} (deployed/stowed; for 12 units only with the text's 5.122, 5.09/11.010 = 0.4623)",
                p("stowed_height", n)
            ),
            Some(h / p("stowed_height", n)),
        );
    }
    for n in [12usize, 18, 24] {
        push(
            "storage_ratio_volume",
            n,
            format!(
                "{} / {} (printed volumes)",
                p("deployed_volume", n),
                p("stowed_volume", n)
            ),
            Some(p("deployed_volume", n) / p("stowed_volume", n)),
        );
    }
    rows
}

/// The formula row for `quantity`, `units`.
pub fn table2_formula(quantity: &str, units: usize) -> Option<FormulaRow> {
    table2_formulas()
        .into_iter()
        .find(|r| r.quantity == quantity && r.units == units)
}

// ------------------------------------------------------------------ mobility table

/// One line of the mobility table: `screwkit mobility` of a graph file.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MobilityRow {
    /// What it is, e.g. `ring N = 12, phi = 40 deg (lock), knees latched`.
    pub mechanism: String,
    /// The graph file, relative to `graphs/`.
    pub file: String,
    /// Ring units; `None` for a single unit.
    pub units: Option<usize>,
    /// Half scissor angle of the configuration, degrees.
    pub phi_deg: f64,
    /// The knees latched (the `*-latched.toml` files).
    pub latched: bool,
    /// As `screwkit mobility` counts them.
    pub bodies: usize,
    /// Joint freedoms.
    pub freedoms: usize,
    /// Independent loops.
    pub loops: usize,
    /// Rank of the loop-closure Jacobian.
    pub rank: usize,
    /// Instantaneous mobility: freedoms − rank.
    pub mobility: usize,
    /// 6·loops − rank.
    pub redundant_constraints: usize,
    /// The smallest singular value counted in the rank.
    pub smallest_kept_sigma: Option<f64>,
    /// The largest singular value counted out of it.
    pub largest_dropped_sigma: Option<f64>,
}

/// Mobility of `file` (in `graphs_dir`) with `units` units at half scissor angle `phi_deg`.
pub fn mobility_row(
    graphs_dir: &Path,
    file: &str,
    units: Option<usize>,
    phi_deg: f64,
) -> Result<MobilityRow, GeometryError> {
    let mut overrides = vec![format!("phi={phi_deg}deg")];
    if let Some(n) = units {
        overrides.push(format!("units={n}"));
    }
    let m = load_graph(&graphs_dir.join(file), &overrides)?;
    // The paper's table prints the dense SVD's margins (the 24-unit ring is within its limit).
    let mob = Mobility::spectrum_at_reference(
        &m,
        &Topology::new(&m),
        DEFAULT_RANK_TOLERANCE,
        screwkit_kinematics::Par::Seq,
    )
    .map_err(|e| GeometryError::Solve {
        file: file.to_string(),
        message: e.to_string(),
    })?;
    let latched = file.contains("latched");
    let what = match units {
        Some(n) => format!("ring N = {n}"),
        None => "unit".to_string(),
    };
    let lock = if (phi_deg - 40.0).abs() < 1e-9 {
        " (lock)"
    } else {
        ""
    };
    Ok(MobilityRow {
        mechanism: format!(
            "{what}, phi = {phi_deg} deg{lock}{}",
            if latched { ", knees latched" } else { "" }
        ),
        file: file.to_string(),
        units,
        phi_deg,
        latched,
        bodies: mob.bodies,
        freedoms: mob.freedoms,
        loops: mob.loops,
        rank: mob.rank,
        mobility: mob.mobility,
        redundant_constraints: mob.redundant_constraints,
        smallest_kept_sigma: mob.smallest_kept_sigma,
        largest_dropped_sigma: mob.largest_dropped_sigma,
    })
}

/// The mobility table: unit and hub ring (12/18/24) at the generic reference φ = 25°, the
/// stowed unit, the lock φ = 40° (unit, ring 12), and the lock with the knees latched
/// (`graphs/tsdam-unit-latched.toml`, `graphs/tsdam-ring-latched.toml`, unit and 12/18/24).
pub fn mobility_rows(graphs_dir: &Path) -> Result<Vec<MobilityRow>, GeometryError> {
    let stowed_deg = stowed_phi().to_degrees();
    let mut rows = vec![
        mobility_row(graphs_dir, "tsdam-unit.toml", None, REFERENCE_PHI_DEG)?,
        mobility_row(graphs_dir, "tsdam-unit.toml", None, stowed_deg)?,
    ];
    for n in [12, 18, 24] {
        rows.push(mobility_row(
            graphs_dir,
            "tsdam-ring.toml",
            Some(n),
            REFERENCE_PHI_DEG,
        )?);
    }
    rows.push(mobility_row(graphs_dir, "tsdam-unit.toml", None, 40.0)?);
    rows.push(mobility_row(graphs_dir, "tsdam-ring.toml", Some(12), 40.0)?);
    rows.push(mobility_row(
        graphs_dir,
        "tsdam-unit-latched.toml",
        None,
        40.0,
    )?);
    for n in [12, 18, 24] {
        rows.push(mobility_row(
            graphs_dir,
            "tsdam-ring-latched.toml",
            Some(n),
            40.0,
        )?);
    }
    Ok(rows)
}
