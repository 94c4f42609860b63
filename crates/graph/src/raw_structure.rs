//! The `[structure]` table exactly as written (see [`crate::structure`] for what it means).
//!
//! A few values take two shapes (`material` a name or a table, `latched` a list or `"all"`,
//! `fix` a list or `"all"`, `section` a table or an array of tables). They are read with small
//! visitors rather than `#[serde(untagged)]`, which buffers values and so would lose the spans
//! every message points at.

use crate::raw::{SNum, SStr, SVec};
use serde::Deserialize;
use serde::de::value::{MapAccessDeserializer, SeqAccessDeserializer};
use serde::de::{self, Deserializer, MapAccess, SeqAccess, Visitor};
use serde_spanned::Spanned;
use std::fmt;
use std::marker::PhantomData;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawStructure {
    pub material: Option<Spanned<StrOr<RawMaterial>>>,
    pub section: Option<Spanned<SectionField>>,
    pub beam: Option<SStr>,
    pub elements: Option<SNum>,
    pub latched: Option<Spanned<StrOr<Vec<SStr>>>>,
    /// The body the structure is held by (default: the mechanism's ground).
    pub mount: Option<SStr>,
    #[serde(default)]
    pub member: Vec<Spanned<RawMember>>,
    #[serde(default)]
    pub support: Vec<Spanned<RawSupport>>,
    #[serde(default)]
    pub load: Vec<Spanned<RawLoad>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawMaterial {
    #[serde(rename = "E")]
    pub e: Option<SNum>,
    pub nu: Option<SNum>,
    pub rho: Option<SNum>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSection {
    pub tube: Option<Spanned<RawTube>>,
    pub solid: Option<Spanned<RawSolid>>,
    pub generic: Option<Spanned<RawGeneric>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawTube {
    pub outer: Option<SNum>,
    pub wall: Option<SNum>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSolid {
    pub diameter: Option<SNum>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawGeneric {
    #[serde(rename = "A")]
    pub area: Option<SNum>,
    #[serde(rename = "Iy")]
    pub iy: Option<SNum>,
    #[serde(rename = "Iz")]
    pub iz: Option<SNum>,
    #[serde(rename = "J")]
    pub j: Option<SNum>,
    pub shear_coefficient: Option<SNum>,
    pub outer_fibre: Option<SNum>,
}

/// `[[structure.section]]`: a section for some bodies (for all, when `bodies` is absent).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawBodySection {
    pub bodies: Option<Spanned<Vec<SStr>>>,
    pub section: Option<Spanned<RawSection>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawMember {
    pub body: Option<SStr>,
    pub between: Option<Spanned<Vec<SStr>>>,
    pub section: Option<Spanned<RawSection>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSupport {
    pub at: Option<SStr>,
    pub fix: Option<Spanned<StrOr<Vec<SStr>>>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawLoad {
    pub case: Option<SStr>,
    pub at: Option<SStr>,
    pub force: Option<SVec>,
    pub moment: Option<SVec>,
    pub acceleration: Option<SVec>,
}

/// A string, or a table or array read as `T`.
#[derive(Debug)]
pub enum StrOr<T> {
    Str(String),
    Other(T),
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for StrOr<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V<T>(PhantomData<T>);
        impl<'de, T: Deserialize<'de>> Visitor<'de> for V<T> {
            type Value = StrOr<T>;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a name, a list or a table")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
                Ok(StrOr::Str(v.to_string()))
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Self::Value, A::Error> {
                T::deserialize(MapAccessDeserializer::new(map)).map(StrOr::Other)
            }
            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<Self::Value, A::Error> {
                T::deserialize(SeqAccessDeserializer::new(seq)).map(StrOr::Other)
            }
        }
        d.deserialize_any(V(PhantomData))
    }
}

/// `section`: one table (the default section) or an array of `[[structure.section]]` tables.
/// TOML cannot hold both under one key, so the array form gives the default as an entry
/// without `bodies`.
#[derive(Debug)]
pub enum SectionField {
    Default(Box<RawSection>),
    PerBody(Vec<Spanned<RawBodySection>>),
}

impl<'de> Deserialize<'de> for SectionField {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = SectionField;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a section table (`{ tube = { outer = \"40 mm\", wall = \"2 mm\" } }`) or [[structure.section]] tables")
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Self::Value, A::Error> {
                RawSection::deserialize(MapAccessDeserializer::new(map))
                    .map(|s| SectionField::Default(Box::new(s)))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<Self::Value, A::Error> {
                Vec::deserialize(SeqAccessDeserializer::new(seq)).map(SectionField::PerBody)
            }
        }
        d.deserialize_any(V)
    }
}
