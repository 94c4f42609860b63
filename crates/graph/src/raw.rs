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
    Int(i64),
    Float(f64),
    Expr(String),
}

pub type SNum = Spanned<RawNumber>;
pub type SVec = Spanned<Vec<SNum>>;
pub type SStr = Spanned<String>;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawFile {
    pub name: Option<SStr>,
    pub ground: Option<SStr>,
    #[serde(default)]
    pub params: RawParams,
    #[serde(default)]
    pub joint: Vec<Spanned<RawJoint>>,
    #[serde(default)]
    pub point: Vec<Spanned<RawPoint>>,
    pub input: Option<Spanned<RawInput>>,
    #[serde(default)]
    pub module: Vec<Spanned<RawModule>>,
    pub structure: Option<Spanned<crate::raw_structure::RawStructure>>,
    /// `[[body]]`: mass properties of bodies (see [`crate::dynamics`]).
    #[serde(default)]
    pub body: Vec<Spanned<RawBody>>,
    pub dynamics: Option<Spanned<RawDynamics>>,
}

/// One `[[body]]` table: a body's mass, centre of mass and inertia about it.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawBody {
    pub id: Option<SStr>,
    pub mass: Option<SNum>,
    pub com: Option<SVec>,
    pub inertia: Option<SVec>,
}

/// The `[dynamics]` table.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawDynamics {
    pub gravity: Option<SVec>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawJoint {
    pub id: Option<SStr>,
    pub kind: Option<SStr>,
    pub bodies: Option<Spanned<Vec<SStr>>>,
    pub at: Option<SVec>,
    pub axis: Option<SVec>,
    pub axes: Option<Spanned<Vec<SVec>>>,
    pub pitch: Option<SNum>,
    /// Link joints of a module only: `"this"` (default) or `"next"`, the copy whose placement
    /// the geometry is given in.
    pub placement: Option<SStr>,
    /// The joint exists when this expression of the params is nonzero (default: always).
    pub when: Option<SNum>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawPoint {
    pub id: Option<SStr>,
    pub body: Option<SStr>,
    pub at: Option<SVec>,
    /// The point exists when this expression of the params is nonzero (default: always).
    pub when: Option<SNum>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawInput {
    pub joints: Spanned<Vec<SStr>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawModule {
    pub id: Option<SStr>,
    pub count: Option<SNum>,
    pub cyclic: Option<Spanned<bool>>,
    #[serde(default)]
    pub shared: Vec<SStr>,
    pub rotate_axis: Option<SVec>,
    pub rotate_angle: Option<SNum>,
    pub rotate_at: Option<SVec>,
    pub translate: Option<SVec>,
    #[serde(default)]
    pub joint: Vec<Spanned<RawJoint>>,
    #[serde(default)]
    pub point: Vec<Spanned<RawPoint>>,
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
