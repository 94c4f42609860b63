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

/// An anchor of a body: a joint's `at` point or a named point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Anchor {
    Joint(usize),
    Point(usize),
}

#[derive(Debug, Clone, PartialEq)]
pub enum MaterialSpec {
    /// A built-in material by name (the structure crate knows the names).
    Named(String),
    /// E (Pa), ν, ρ (kg/m³).
    Values { e: f64, nu: f64, rho: f64 },
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SectionSpec {
    Tube {
        outer: f64,
        wall: f64,
    },
    Solid {
        diameter: f64,
    },
    Generic {
        area: f64,
        iy: f64,
        iz: f64,
        j: f64,
        shear_coefficient: Option<f64>,
        outer_fibre: Option<f64>,
    },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BeamSpec {
    Timoshenko,
    EulerBernoulli,
}

/// A value with where it was written (`None` for defaults and files without `[structure]`).
#[derive(Debug, Clone, PartialEq)]
pub struct At<T> {
    pub value: T,
    pub span: Option<Span>,
}

impl<T> At<T> {
    pub fn default_value(value: T) -> Self {
        At { value, span: None }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct MemberSpec {
    pub body: usize,
    pub between: [Anchor; 2],
    /// This member's own section, if given.
    pub section: Option<At<SectionSpec>>,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub struct SupportSpec {
    pub at: Anchor,
    /// ux uy uz rx ry rz (world axes) held.
    pub fix: [bool; 6],
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub struct LoadSpec {
    pub case: String,
    pub at: Option<Anchor>,
    /// N, world frame.
    pub force: [f64; 3],
    /// N m, world frame.
    pub moment: [f64; 3],
    /// m/s², the self-weight of every member.
    pub acceleration: Option<[f64; 3]>,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub struct StructureSpec {
    pub material: At<MaterialSpec>,
    /// The section of members with no other.
    pub section: At<SectionSpec>,
    /// Sections by body (each body at most once).
    pub body_sections: Vec<(usize, At<SectionSpec>)>,
    pub beam: BeamSpec,
    pub elements: usize,
    /// Joints that transmit everything, in file order.
    pub latched: Vec<usize>,
    /// The body whose anchors are held, all six freedoms (`mount = "B"`); `None`: the
    /// mechanism's ground.
    pub mount: Option<usize>,
    pub members: Vec<MemberSpec>,
    pub supports: Vec<SupportSpec>,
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
    pub fn section_of(&self, body: usize) -> &At<SectionSpec> {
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
