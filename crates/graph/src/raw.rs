//! The graph file exactly as written: serde structures whose values keep their byte spans.
//!
//! Unknown fields are rejected here (`deny_unknown_fields`); everything semantic — ids, kinds,
//! expressions, connectivity — is checked when the raw file is built into a
//! [`Mechanism`](crate::Mechanism), so that every message can point at the offending value.

use serde::Deserialize;
use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde_spanned::Spanned;
use std::fmt;

/// A number as written: a TOML integer, float, or an expression string.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum RawNumber {
    /// A TOML integer.
    Int(i64),
    /// A TOML float.
    Float(f64),
    /// A string: an expression of the params, perhaps with a unit (`"40 mm"`, `"90deg"`).
    Expr(String),
}

/// A number with its span.
pub type SNum = Spanned<RawNumber>;
/// A vector of numbers with its span (and each number's).
pub type SVec = Spanned<Vec<SNum>>;
/// A string with its span.
pub type SStr = Spanned<String>;

/// A whole graph file as written (docs/graph-format.md).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawFile {
    /// `name`: the mechanism's name.
    pub name: Option<SStr>,
    /// `ground`: the fixed body.
    pub ground: Option<SStr>,
    /// `[params]`, in the order written.
    #[serde(default)]
    pub params: RawParams,
    /// `[[joint]]` tables.
    #[serde(default)]
    pub joint: Vec<Spanned<RawJoint>>,
    /// `[[point]]` tables.
    #[serde(default)]
    pub point: Vec<Spanned<RawPoint>>,
    /// `[input]`: the actuated joints.
    pub input: Option<Spanned<RawInput>>,
    /// `[[module]]` tables: repeated units.
    #[serde(default)]
    pub module: Vec<Spanned<RawModule>>,
    /// `[structure]`: the frame the mechanism becomes (see [`crate::structure`]).
    pub structure: Option<Spanned<crate::raw_structure::RawStructure>>,
    /// `[[body]]`: mass properties of bodies (see [`crate::DynamicsSpec`]).
    #[serde(default)]
    pub body: Vec<Spanned<RawBody>>,
    /// `[dynamics]`: gravity.
    pub dynamics: Option<Spanned<RawDynamics>>,
}

/// One `[[body]]` table: a body's mass, centre of mass and inertia about it.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawBody {
    /// `id`: the body's name (one some joint names).
    pub id: Option<SStr>,
    /// `mass` (kg).
    pub mass: Option<SNum>,
    /// `com`: the centre of mass (m), world frame at the reference configuration.
    pub com: Option<SVec>,
    /// `inertia`: Ixx Iyy Izz Ixy Ixz Iyz about the centre of mass (kg m²), world axes.
    pub inertia: Option<SVec>,
}

/// The `[dynamics]` table.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawDynamics {
    /// `gravity` (m/s², world frame).
    pub gravity: Option<SVec>,
}

/// One `[[joint]]` table (or a module's `[[module.joint]]`, `[[module.link]]`).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawJoint {
    /// `id`: unique among the joints.
    pub id: Option<SStr>,
    /// `kind`: one of [`crate::JointKind::ALL`] by name.
    pub kind: Option<SStr>,
    /// `bodies`: the two bodies it joins, `[a, b]` (b moves relative to a).
    pub bodies: Option<Spanned<Vec<SStr>>>,
    /// `at`: a point on the axis, or the centre (m).
    pub at: Option<SVec>,
    /// `axis`: the axis direction (revolute, prismatic, helical, cylindrical).
    pub axis: Option<SVec>,
    /// `axes`: the two axes of a universal joint.
    pub axes: Option<Spanned<Vec<SVec>>>,
    /// `pitch`: a helical joint's metres per radian.
    pub pitch: Option<SNum>,
    /// Link joints of a module only: `"this"` (default) or `"next"`, the copy whose placement
    /// the geometry is given in.
    pub placement: Option<SStr>,
    /// The joint exists when this expression of the params is nonzero (default: always).
    pub when: Option<SNum>,
}

/// One `[[point]]` table: a named point fixed to a body.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawPoint {
    /// `id`: unique among the points.
    pub id: Option<SStr>,
    /// `body`: the body it is fixed to.
    pub body: Option<SStr>,
    /// `at`: where it is in the reference configuration (m).
    pub at: Option<SVec>,
    /// The point exists when this expression of the params is nonzero (default: always).
    pub when: Option<SNum>,
}

/// The `[input]` table.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawInput {
    /// `joints`: the actuated joints, by id, in input order.
    pub joints: Spanned<Vec<SStr>>,
}

/// One `[[module]]` table: a unit repeated `count` times, copy k placed by its own rotation
/// and translation (docs/graph-format.md, "Repeated modules").
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawModule {
    /// `id`: the module's name (for messages).
    pub id: Option<SStr>,
    /// `count`: the number of copies N (an expression of the params, a whole number ≥ 1).
    pub count: Option<SNum>,
    /// `cyclic`: link joints also join copy N back to copy 1 (a ring); default false.
    pub cyclic: Option<Spanned<bool>>,
    /// `shared`: bodies not copied: one body that every copy refers to.
    #[serde(default)]
    pub shared: Vec<SStr>,
    /// `rotate_axis`: copy k's placement rotates about this axis through `rotate_at`.
    pub rotate_axis: Option<SVec>,
    /// `rotate_angle`: by this angle (an expression of the params, `k` and `N`).
    pub rotate_angle: Option<SNum>,
    /// `rotate_at`: a point on that axis (m; default the origin).
    pub rotate_at: Option<SVec>,
    /// `translate`: then translates by this (m; default none).
    pub translate: Option<SVec>,
    /// `[[module.joint]]`: the joints of one copy.
    #[serde(default)]
    pub joint: Vec<Spanned<RawJoint>>,
    /// `[[module.point]]`: the points of one copy.
    #[serde(default)]
    pub point: Vec<Spanned<RawPoint>>,
    /// `[[module.link]]`: joints between copy k and copy k + 1 (`next:` names a body of k + 1).
    #[serde(default)]
    pub link: Vec<Spanned<RawJoint>>,
    /// `[[module.body]]`: mass properties of a body of every copy, placed with the copy.
    #[serde(default)]
    pub body: Vec<Spanned<RawBody>>,
}

/// `[params]` in the order written (a map would lose it, and the order is what users read).
#[derive(Debug, Default)]
pub struct RawParams(pub Vec<(String, SNum)>);

impl<'de> Deserialize<'de> for RawParams {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = RawParams;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a table of named numbers or expression strings")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<RawParams, A::Error> {
                let mut out = Vec::new();
                while let Some(key) = map.next_key::<String>()? {
                    let value: SNum = map
                        .next_value()
                        .map_err(|e: A::Error| de::Error::custom(format!("param `{key}`: {e}")))?;
                    out.push((key, value));
                }
                Ok(RawParams(out))
            }
        }
        d.deserialize_map(V)
    }
}

/// Parse TOML text into the raw model; the error carries toml's span.
pub fn parse(text: &str) -> Result<RawFile, toml::de::Error> {
    toml::from_str(text)
}
