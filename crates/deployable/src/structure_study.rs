//! The TSDAM ring as a structure (the paper's Sec. 5, Tables 4–5): the latched ring of
//! `graphs/tsdam-ring-latched.toml` as a 3D frame of 7075-T6 tubes, with the paper's horizontal
//! links (the chords L34 and L56) switched by its `upper_links` / `lower_links` params.
//!
//! **What is ours.** The paper gives no sections, supports or loads. The file's `[structure]`
//! states ours and why: every pin bonded (as SolidWorks bonds an assembly by default), one tube
//! 50 × 2 mm for every bar, self-weight at 1 g with the ring axis vertical (case `1g`) and in
//! the ring's plane (`1g-lateral`). The ring is held as on a ground-test fixture: three bottom
//! hubs 120° apart clamped (hubB#1, the file's `mount`, and hubB#(1 + N/3), hubB#(1 + 2N/3));
//! the alternative, every bottom hub held, is [`RingResult::supported`]. Rings of 18 and 24
//! units are the 25 m rings of Table 2 (the unit scaled, [`Scaling::Aperture25`]), as is the
//! ring of 12 (scale ≈ 1).
//!
//! **What it measures.** For N = 12, 18, 24 and each link variant: the maximum deformation (the
//! largest node translation, interior nodes included, as an FE code reports it), the mass and
//! the lowest natural frequencies; how the deformation scales with the tube ([`SectionPoint`],
//! against the beam-theory law for self-weight); the stiffness along the deployment, the ring
//! latched at several angles; the convergence under element refinement (Table 4's question);
//! and the section-independent floor of the self-weight deformation ([`RingResult::floor`]):
//! the same frame with members rigid in bending, whose axial and shear compliance alone carry
//! the weight — what no choice of uniform section can go below.
//!
//! The chords are bent at the knees B, H at any φ below the lock; their two members per chord
//! are listed here (A–B, B–C; G–H, H–I) so that a chord is never a rigid body.

use crate::geometry::{GeometryError, Scaling, table2_column};
use screwkit_graph::structure::{At, MemberSpec, SectionSpec, StructureSpec, SupportSpec};
use screwkit_graph::{Anchor, BodyId, JointId, Mechanism, ParamOverride, Source, Topology, load};
use screwkit_kinematics::Kinematics;
use screwkit_structure::analysis::{ModalOptions, modal, solve_static};
use screwkit_structure::from_mechanism::{BuildError, MechanismStructure, build};
use screwkit_structure::results::case_summary;

/// The latched ring file, with its `[structure]`.
pub const RING_LATCHED_GRAPH: &str = include_str!("../../../graphs/tsdam-ring-latched.toml");
/// The unit height of Table 1 (m): the file's `height`, scaled for the 25 m rings.
pub const TABLE1_HEIGHT: f64 = 5.09;
/// The self-weight case with the ring axis vertical (the file's first case).
pub const AXIAL_CASE: &str = "1g";
/// The self-weight case in the ring's plane.
pub const LATERAL_CASE: &str = "1g-lateral";

/// Why the study could not be computed.
#[derive(Debug, thiserror::Error)]
pub enum StructureStudyError {
    /// The ring file could not be read or resolved.
    #[error("the ring file: {0}")]
    Graph(String),
    /// The ring's configuration does not solve.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    /// A frame analysis failed.
    #[error("the ring of {units} units ({links}): {message}")]
    Analysis {
        /// Units of the ring.
        units: usize,
        /// Its links ([`Links::name`]).
        links: &'static str,
        /// The frame model's message.
        message: String,
    },
}

/// Which of the paper's horizontal links (Table 5) the ring has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Links {
    /// Neither chord ("without links").
    None,
    /// The bottom chord L56 only ("with lower links").
    Lower,
    /// Both chords ("with top and bottom links", the file's default).
    Both,
}

impl Links {
    /// The three, in Table 5's order.
    pub const ALL: [Links; 3] = [Links::None, Links::Lower, Links::Both];

    /// The name in the study's paths.
    pub fn name(self) -> &'static str {
        match self {
            Links::None => "none",
            Links::Lower => "lower",
            Links::Both => "both",
        }
    }

    /// The file's (`upper_links`, `lower_links`).
    pub fn params(self) -> (u8, u8) {
        match self {
            Links::None => (0, 0),
            Links::Lower => (0, 1),
            Links::Both => (1, 1),
        }
    }
}

/// One analysis of the ring.
#[derive(Debug, Clone, PartialEq)]
pub struct RingCase {
    /// Units of the ring.
    pub units: usize,
    /// Which chords it has.
    pub links: Links,
    /// Half scissor angle at which the ring is latched (deg; the lock is 40).
    pub phi_deg: f64,
    /// The tube of every bar (m); `None`: the file's.
    pub tube: Option<(f64, f64)>,
    /// Elements per member; `None`: the file's.
    pub elements: Option<usize>,
    /// Natural frequencies wanted (0: none).
    pub modes: usize,
    /// Also compute the bending-rigid floor of the self-weight deformation.
    pub floor: bool,
}

impl RingCase {
    /// The file's ring of `units` at the lock with `links`, 6 modes.
    pub fn deployed(units: usize, links: Links) -> Self {
        RingCase {
            units,
            links,
            phi_deg: 40.0,
            tube: None,
            elements: None,
            modes: 6,
            floor: false,
        }
    }
}

/// The frame drawn: node positions, element ends, the `1g` displacement and mode shapes.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RingDrawing {
    /// Node positions (m).
    pub nodes: Vec<[f64; 3]>,
    /// Each element's two nodes (indices into `nodes`).
    pub elements: Vec<[usize; 2]>,
    /// Translation of every node under the axial self-weight case (m).
    pub displacement: Vec<[f64; 3]>,
    /// Translation of every node in each computed mode (mass-normalised).
    pub modes: Vec<Vec<[f64; 3]>>,
}

/// One analysis' results.
#[derive(Debug, Clone, PartialEq)]
pub struct RingResult {
    /// What was analysed.
    pub case: RingCase,
    /// The Table 2 scale applied to Table 1's unit (25 m across the hubs).
    pub scale: f64,
    /// Nodes of the frame model.
    pub nodes: usize,
    /// Its elements.
    pub elements: usize,
    /// Free freedoms of the stiffness (after supports and links).
    pub dofs: usize,
    /// Bars only (kg): hubs, hinges and the mesh are not modelled.
    pub mass: f64,
    /// Largest node translation under `1g` (m), and the anchor nearest to it.
    pub max_deformation: f64,
    /// That anchor's id.
    pub max_deformation_at: String,
    /// Largest node translation under `1g-lateral` (m).
    pub max_deformation_lateral: f64,
    /// Largest outer-fibre von Mises stress under `1g` (Pa).
    pub max_von_mises: f64,
    /// The lowest natural frequencies (Hz).
    pub frequencies: Vec<f64>,
    /// The `1g` deformation with every member rigid in bending (same area and shear area):
    /// the axial and shear floor (m), when asked for.
    pub floor: Option<f64>,
    /// With every bottom hub held as well (the ring resting on its lower corners): the `1g`
    /// deformation and its bending-rigid floor (m), when the floor is asked for.
    pub supported: Option<(f64, f64)>,
    /// ‖f − K u‖ / ‖f‖ of the `1g` solve.
    pub residual: f64,
    /// The drawing (kept for the 12-unit rings).
    pub drawing: Option<RingDrawing>,
}

fn analysis_error(case: &RingCase, message: impl Into<String>) -> StructureStudyError {
    StructureStudyError::Analysis {
        units: case.units,
        links: case.links.name(),
        message: message.into(),
    }
}

/// The ring file for `case`, its configuration and its structure table.
fn ring_of(case: &RingCase) -> Result<(Mechanism, f64, StructureSpec), StructureStudyError> {
    let scale = table2_column(case.units, Scaling::Aperture25)?.scale;
    let (upper, lower) = case.links.params();
    let overrides = [
        format!("units={}", case.units),
        format!("height={:.17}", TABLE1_HEIGHT * scale),
        format!("phi={:.17}deg", case.phi_deg),
        format!("upper_links={upper}"),
        format!("lower_links={lower}"),
    ];
    let ov = overrides
        .iter()
        .map(|o| ParamOverride::parse(o).map_err(|e| StructureStudyError::Graph(format!("{e:?}"))))
        .collect::<Result<Vec<_>, _>>()?;
    let m = load(
        &Source::new("tsdam-ring-latched.toml", RING_LATCHED_GRAPH),
        &ov,
    )
    .map_err(|e| StructureStudyError::Graph(format!("{e:?}")))?;
    let mut spec = m
        .structure
        .clone()
        .ok_or_else(|| StructureStudyError::Graph("no [structure] table".into()))?;
    if let Some((outer, wall)) = case.tube {
        spec.section = At::default_value(SectionSpec::Tube { outer, wall });
    }
    if let Some(e) = case.elements {
        spec.elements = e;
    }
    spec.members.extend(chord_members(&m));
    Ok((m, scale, spec))
}

/// The two members of every chord present: A1–B–C1 (L34#k), G1–H–I1 (L56#k).
fn chord_members(m: &Mechanism) -> Vec<MemberSpec> {
    let joint = |id: &str| {
        m.joints
            .iter()
            .position(|j| j.id == id)
            .map(|j| Anchor::Joint(JointId::new(j)))
    };
    let point = |id: &str| m.points.iter().position(|p| p.id == id).map(Anchor::Point);
    let body = |id: &str| m.bodies.iter().position(|b| b == id).map(BodyId::new);
    let mut out = Vec::new();
    for k in 1.. {
        if m.joints.iter().all(|j| j.id != format!("O#{k}")) {
            break;
        }
        for (bar, a, knee, c) in [("L34", "A1", "B", "C1"), ("L56", "G1", "H", "I1")] {
            let (Some(b), Some(a), Some(knee), Some(c)) = (
                body(&format!("{bar}#{k}")),
                joint(&format!("{a}#{k}")),
                point(&format!("{knee}#{k}")),
                joint(&format!("{c}#{k}")),
            ) else {
                continue;
            };
            for between in [[a, knee], [knee, c]] {
                out.push(MemberSpec {
                    body: b,
                    between,
                    section: None,
                    span: 0..0,
                });
            }
        }
    }
    out
}

fn built(
    case: &RingCase,
    m: &Mechanism,
    spec: &StructureSpec,
) -> Result<MechanismStructure, StructureStudyError> {
    let k =
        Kinematics::new(m, &Topology::new(m)).map_err(|e| analysis_error(case, e.to_string()))?;
    let q = k.reference();
    build(m, &k, &q, spec).map_err(|e| match e {
        BuildError::Input(g) => analysis_error(case, format!("{g:?}")),
        BuildError::Kinematics(e) => analysis_error(case, e.to_string()),
        BuildError::Structure(e) => analysis_error(case, e.to_string()),
    })
}

fn max_translation(d: &[[f64; 6]]) -> f64 {
    d.iter()
        .map(|x| (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt())
        .fold(0.0, f64::max)
}

/// Analyse one ring; `draw` keeps the geometry, the `1g` displacement and the mode shapes.
pub fn analyse_ring(case: &RingCase, draw: bool) -> Result<RingResult, StructureStudyError> {
    let (m, scale, file_spec) = ring_of(case)?;
    if !case.units.is_multiple_of(3) {
        return Err(analysis_error(
            case,
            "the three-point mount needs N divisible by 3",
        ));
    }
    // The three-point mount: hubB#1 (the file's), hubB#(1 + N/3), hubB#(1 + 2N/3).
    let spec = on_bottom_hubs(&m, &file_spec, case.units / 3);
    let s = built(case, &m, &spec)?;
    let err = |e: screwkit_structure::StructureError| analysis_error(case, e.to_string());
    let statics = solve_static(&s.model).map_err(err)?;
    let find = |name: &str| {
        statics
            .iter()
            .find(|c| c.case == name)
            .ok_or_else(|| analysis_error(case, format!("the file has no load case `{name}`")))
    };
    let axial = find(AXIAL_CASE)?;
    let lateral = find(LATERAL_CASE)?;
    let summary = case_summary(&s, axial);
    let modes = if case.modes == 0 {
        None
    } else {
        let options = ModalOptions {
            modes: case.modes,
            ..ModalOptions::default()
        };
        Some(modal(&s.model, &options).map_err(err)?)
    };
    let (floor, supported) = if case.floor {
        let held = on_bottom_hubs(&m, &file_spec, 1);
        let s_held = built(case, &m, &held)?;
        let d_held = solve_static(&s_held.model).map_err(err)?;
        let d_held = d_held
            .iter()
            .find(|c| c.case == AXIAL_CASE)
            .map(|c| max_translation(&c.displacements))
            .unwrap_or(f64::NAN);
        (
            Some(bending_rigid_floor(case, &m, &spec)?),
            Some((d_held, bending_rigid_floor(case, &m, &held)?)),
        )
    } else {
        (None, None)
    };
    let max_deformation = max_translation(&axial.displacements);
    // The anchor nearest to the node of the largest translation. A symmetric ring has that
    // translation at several nodes, equal but for roundoff: the first node within 1e-9 of the
    // largest is taken, so the name does not follow the last bits of the solve.
    let squared: Vec<f64> = axial
        .displacements
        .iter()
        .map(|x| x[0] * x[0] + x[1] * x[1] + x[2] * x[2])
        .collect();
    let top = squared.iter().copied().fold(0.0, f64::max);
    let imax = squared
        .iter()
        .position(|&t| t >= top * (1.0 - 2e-9))
        .unwrap_or(0);
    let at = s.model.nodes[imax];
    let max_deformation_at = s
        .anchors
        .iter()
        .min_by(|a, b| {
            let da = (s.model.nodes[a.2.0] - at).norm();
            let db = (s.model.nodes[b.2.0] - at).norm();
            da.total_cmp(&db)
        })
        .map(|a| a.1.clone())
        .unwrap_or_default();
    let t3 = |x: &[f64; 6]| [x[0], x[1], x[2]];
    let drawing = draw.then(|| RingDrawing {
        nodes: s.model.nodes.iter().map(|p| [p.x, p.y, p.z]).collect(),
        elements: s
            .model
            .elements
            .iter()
            .map(|e| [e.nodes[0].0, e.nodes[1].0])
            .collect(),
        displacement: axial.displacements.iter().map(t3).collect(),
        modes: modes
            .as_ref()
            .map(|ms| {
                ms.modes
                    .iter()
                    .map(|md| md.shape.iter().map(t3).collect())
                    .collect()
            })
            .unwrap_or_default(),
    });
    Ok(RingResult {
        case: case.clone(),
        scale,
        nodes: s.model.nodes.len(),
        elements: s.model.elements.len(),
        dofs: axial.reduced.len(),
        mass: s.model.mass().map_err(err)?,
        max_deformation,
        max_deformation_at,
        max_deformation_lateral: max_translation(&lateral.displacements),
        max_von_mises: summary.max_von_mises.unwrap_or(f64::NAN),
        frequencies: modes
            .map(|ms| ms.modes.iter().map(|x| x.frequency).collect())
            .unwrap_or_default(),
        floor,
        supported,
        residual: axial.residual,
        drawing,
    })
}

/// `spec` with bottom hubs held in all six freedoms (at their joint Q2_L9#k): every one
/// (`every` = 1) or every `every`-th from hubB#1 on, which the file's `mount` holds already.
pub fn on_bottom_hubs(m: &Mechanism, spec: &StructureSpec, every: usize) -> StructureSpec {
    let mut held = spec.clone();
    for (i, j) in m.joints.iter().enumerate() {
        let Some(k) =
            j.id.strip_prefix("Q2_L9#")
                .and_then(|k| k.parse::<usize>().ok())
        else {
            continue;
        };
        if k != 1 && (k - 1).is_multiple_of(every) {
            held.supports.push(SupportSpec {
                at: Anchor::Joint(JointId::new(i)),
                fix: [true; 6],
                span: 0..0,
            });
        }
    }
    held
}

/// The `1g` deformation of the same frame with its members made rigid in bending and torsion
/// (second moments of a section of radius of gyration [`FLOOR_GYRATION`]) but keeping the
/// tube's area and Cowper shear area: the weight (∝ A) against axial and shear stiffness (∝ A)
/// gives a deformation independent of the section, ∝ ρ g L² / E. Uniform members of any size
/// deform at least about this much (bending only adds).
fn bending_rigid_floor(
    case: &RingCase,
    m: &Mechanism,
    spec: &StructureSpec,
) -> Result<f64, StructureStudyError> {
    let (outer, wall) = match (case.tube, &spec.section.value) {
        (Some(t), _) => t,
        (None, SectionSpec::Tube { outer, wall }) => (*outer, *wall),
        _ => return Err(analysis_error(case, "the floor needs a tube section")),
    };
    let tube = screwkit_structure::Section::tube(outer, wall)
        .map_err(|e| analysis_error(case, e.to_string()))?;
    let area = tube.area();
    let nu = screwkit_structure::Material::named("al7075-t6")
        .map_err(|e| analysis_error(case, e.to_string()))?
        .nu;
    let kappa = tube
        .shear_coefficient(nu)
        .ok_or_else(|| analysis_error(case, "a tube has a shear coefficient"))?;
    let i = area * FLOOR_GYRATION * FLOOR_GYRATION;
    let mut rigid = spec.clone();
    rigid.section = At::default_value(SectionSpec::Generic {
        area,
        iy: i,
        iz: i,
        j: 2.0 * i,
        shear_coefficient: Some(kappa),
        outer_fibre: None,
    });
    let s = built(case, m, &rigid)?;
    let statics = solve_static(&s.model).map_err(|e| analysis_error(case, e.to_string()))?;
    let axial = statics
        .iter()
        .find(|c| c.case == AXIAL_CASE)
        .ok_or_else(|| analysis_error(case, "no `1g` case"))?;
    Ok(max_translation(&axial.displacements))
}

/// Radius of gyration (m) of the bending-rigid floor's sections: 20 m, so that bending adds
/// (L/20 m)² ≲ 1e-3 of the members' axial flexibility for elements up to 0.7 m.
pub const FLOOR_GYRATION: f64 = 20.0;

/// One point of the section scaling.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionPoint {
    /// The tube's outer diameter (m).
    pub outer: f64,
    /// Its wall (m).
    pub wall: f64,
    /// Largest node translation under `1g` (m).
    pub max_deformation: f64,
    /// Lowest natural frequency (Hz).
    pub first_frequency: f64,
    /// Bars only (kg).
    pub mass: f64,
}

/// The beam-theory law of self-weight bending: with every member the same tube, the weight per
/// length is ρ g A and the bending stiffness E I, so a bending-dominated deflection goes as
/// A / I = 16 / (D² + d²) (d = D − 2t) and a frequency as √(I / A); axial and shear
/// deformation under self-weight do not depend on the section at all.
pub fn bending_law(outer: f64, wall: f64) -> f64 {
    let d = outer - 2.0 * wall;
    16.0 / (outer * outer + d * d)
}

/// Least-squares slope of log y against log x.
pub fn log_slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x.ln(), b + y.ln()));
    let (mx, my) = (sx / n, sy / n);
    let (num, den) = points.iter().fold((0.0, 0.0), |(a, b), (x, y)| {
        let dx = x.ln() - mx;
        (a + dx * (y.ln() - my), b + dx * dx)
    });
    num / den
}

/// Relative changes of a frequency below this are not resolved by the eigen-solution: the two
/// modal solvers this crate has had (subspace iteration, block Lanczos) agree on the refined
/// ring's first frequency to 2e-9, not to roundoff.
pub const FREQUENCY_FLOOR: f64 = 1e-8;

/// The observed order of convergence of a refinement sequence `f` (elements doubling): from
/// the finest three levels whose two changes are both above `floor` relative to the finest
/// value (a change at the floor measures the solver, not the discretisation). `None` when no
/// three levels qualify.
pub fn refinement_order(f: &[f64], floor: f64) -> Option<f64> {
    let scale = f.last()?.abs().max(f64::MIN_POSITIVE);
    (2..f.len()).rev().find_map(|i| {
        let (a, b) = ((f[i - 2] - f[i - 1]).abs(), (f[i - 1] - f[i]).abs());
        (a > floor * scale && b > floor * scale).then(|| (a / b).log2())
    })
}

/// The observed order of convergence from three solutions at h, h/2, h/4:
/// log2(|e(h) − e(h/2)| / |e(h/2) − e(h/4)|); `None` when the differences are at round-off.
pub fn observed_order(coarse: f64, mid: f64, fine: f64) -> Option<f64> {
    let (a, b) = ((coarse - mid).abs(), (mid - fine).abs());
    let scale = fine.abs().max(f64::MIN_POSITIVE);
    if a / scale < 1e-11 || b / scale < 1e-12 {
        return None;
    }
    Some((a / b).log2())
}
