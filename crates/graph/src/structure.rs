//! The `[structure]` table of a graph file, resolved: what the mechanism becomes as a structure
//! when its bars are beams and some joints are locked (contract: docs/graph-format.md,
//! "Structure"). Every number is evaluated with the file's params (lengths in metres, `"40 mm"`
//! allowed) and every name is checked here, with a span to point at; building the frame model
//! is the structure crate's job.
//!
//! A file without the table gets [`StructureSpec::default`]: aluminium 7075-T6, a circular
//! tube 40 mm × 2 mm for every member, Timoshenko beams, 4 elements a member, nothing latched,
//! no loads — so any mechanism can be analysed (`screwkit structure`).

use crate::error::Span;
use crate::ids::{BodyId, JointId};

/// An anchor of a body: a joint's `at` point or a named point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Anchor {
    /// The `at` point of a joint (index into [`Mechanism::joints`](crate::Mechanism::joints)).
    Joint(JointId),
    /// A named point (index into [`Mechanism::points`](crate::Mechanism::points)).
    Point(usize),
}

/// The material of every member.
#[derive(Debug, Clone, PartialEq)]
pub enum MaterialSpec {
    /// A built-in material by name (the structure crate knows the names).
    Named(String),
    /// The material by its values.
    Values {
        /// Young's modulus E (Pa).
        e: f64,
        /// Poisson's ratio ν.
        nu: f64,
        /// Density ρ (kg/m³).
        rho: f64,
    },
}

/// A member's cross-section (lengths in metres).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SectionSpec {
    /// A circular tube.
    Tube {
        /// Outer diameter (m).
        outer: f64,
        /// Wall thickness (m), less than the outer radius.
        wall: f64,
    },
    /// A solid circular bar.
    Solid {
        /// Diameter (m).
        diameter: f64,
    },
    /// Any section by its properties.
    Generic {
        /// Area A (m²).
        area: f64,
        /// Second moment of area about the section's y axis (m⁴).
        iy: f64,
        /// Second moment of area about the section's z axis (m⁴).
        iz: f64,
        /// Torsion constant J (m⁴), at most Iy + Iz.
        j: f64,
        /// Timoshenko shear coefficient κ in (0, 1], if given.
        shear_coefficient: Option<f64>,
        /// Outer-fibre distance (m) for stresses, if given.
        outer_fibre: Option<f64>,
    },
}

/// The beam theory of the elements.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BeamSpec {
    /// With shear deformation (`"timoshenko"`, the default).
    Timoshenko,
    /// Without it (`"euler-bernoulli"`).
    EulerBernoulli,
}

/// A value with where it was written (`None` for defaults and files without `[structure]`).
#[derive(Debug, Clone, PartialEq)]
pub struct At<T> {
    /// The value.
    pub value: T,
    /// Where it was written.
    pub span: Option<Span>,
}

impl<T> At<T> {
    /// A default: `value` written nowhere.
    pub fn default_value(value: T) -> Self {
        At { value, span: None }
    }
}

/// A `[[structure.member]]`: a beam of a body between two of its anchors.
#[derive(Debug, Clone, PartialEq)]
pub struct MemberSpec {
    /// The body (index into [`Mechanism::bodies`](crate::Mechanism::bodies)).
    pub body: BodyId,
    /// Its two ends, anchors of that body.
    pub between: [Anchor; 2],
    /// This member's own section, if given.
    pub section: Option<At<SectionSpec>>,
    /// Where it is written.
    pub span: Span,
}

/// A `[[structure.support]]`: an anchor held in some world directions.
#[derive(Debug, Clone, PartialEq)]
pub struct SupportSpec {
    /// The anchor held.
    pub at: Anchor,
    /// ux uy uz rx ry rz (world axes) held.
    pub fix: [bool; 6],
    /// Where it is written.
    pub span: Span,
}

/// A `[[structure.load]]`: a force and moment at an anchor, or an acceleration of every member.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadSpec {
    /// The load case it belongs to, by name.
    pub case: String,
    /// Where the force and moment act; `None` for an acceleration.
    pub at: Option<Anchor>,
    /// N, world frame.
    pub force: [f64; 3],
    /// N m, world frame.
    pub moment: [f64; 3],
    /// m/s², the self-weight of every member.
    pub acceleration: Option<[f64; 3]>,
    /// Where it is written.
    pub span: Span,
}

/// The `[structure]` table resolved, or its defaults ([`StructureSpec::default`]).
#[derive(Debug, Clone, PartialEq)]
pub struct StructureSpec {
    /// The material of every member.
    pub material: At<MaterialSpec>,
    /// The section of members with no other.
    pub section: At<SectionSpec>,
    /// Sections by body (each body at most once).
    pub body_sections: Vec<(BodyId, At<SectionSpec>)>,
    /// The beam theory.
    pub beam: BeamSpec,
    /// Elements per member (default [`DEFAULT_ELEMENTS`]).
    pub elements: usize,
    /// Joints that transmit everything, in file order.
    pub latched: Vec<JointId>,
    /// The body whose anchors are held, all six freedoms (`mount = "B"`); `None`: the
    /// mechanism's ground.
    pub mount: Option<BodyId>,
    /// Members listed explicitly (other bodies get members from their anchors).
    pub members: Vec<MemberSpec>,
    /// Supports besides the mount.
    pub supports: Vec<SupportSpec>,
    /// Load cases' loads, in file order.
    pub loads: Vec<LoadSpec>,
    /// Where the table is (`None` when the file has none).
    pub span: Option<Span>,
}

/// The default section: a circular tube 40 mm outer diameter, 2 mm wall.
pub const DEFAULT_TUBE: SectionSpec = SectionSpec::Tube {
    outer: 0.040,
    wall: 0.002,
};
/// The default material, a built-in name.
pub const DEFAULT_MATERIAL: &str = "al7075-t6";
/// Elements per member unless the file says otherwise.
pub const DEFAULT_ELEMENTS: usize = 4;

impl Default for StructureSpec {
    fn default() -> Self {
        StructureSpec {
            material: At::default_value(MaterialSpec::Named(DEFAULT_MATERIAL.into())),
            section: At::default_value(DEFAULT_TUBE),
            body_sections: Vec::new(),
            beam: BeamSpec::Timoshenko,
            elements: DEFAULT_ELEMENTS,
            latched: Vec::new(),
            mount: None,
            members: Vec::new(),
            supports: Vec::new(),
            loads: Vec::new(),
            span: None,
        }
    }
}

impl StructureSpec {
    /// The section of a member of `body` (its body's, else the default).
    pub fn section_of(&self, body: BodyId) -> &At<SectionSpec> {
        self.body_sections
            .iter()
            .find(|(b, _)| *b == body)
            .map_or(&self.section, |(_, s)| s)
    }

    /// Names of the load cases in the order first written.
    pub fn case_names(&self) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for l in &self.loads {
            if !out.contains(&l.case) {
                out.push(l.case.clone());
            }
        }
        out
    }
}

/// Names of the six freedoms `fix` accepts, in order.
pub const FIX_NAMES: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];
