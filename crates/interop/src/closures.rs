//! The closure file of a URDF (`--closures C.toml`): the joints that close its loops, which
//! URDF cannot express, and — beyond the contract — the named points and inputs a graph file
//! would have.
//!
//! ```toml
//! [[closure]]
//! id = "O4"                     # a joint id, like any other in the outputs
//! kind = "revolute"             # any graph-file joint kind, or "fixed" (a weld)
//! bodies = ["rocker", "base"]   # URDF link names
//! at = [0.1, 0, 0]              # world coordinates at the reference (zero joint values)
//! axis = [0, 0, 1]
//!
//! [[point]]
//! id = "P"
//! body = "coupler"
//! at = [0.05, 0.07, 0]
//!
//! [input]
//! joints = ["O2"]
//! ```
//! Numbers may be expression strings of the graph format without params (`"60 deg"`,
//! `"sqrt(2)/2"`). A closure given in world coordinates at the reference is closed there by
//! construction.

use crate::error::{ImportError, ImportErrorKind as Kind, Result, Span};
use crate::model::{Builder, Joint};
use crate::urdf::list;
use nalgebra::Vector3;
use screwkit_graph::raw::{RawNumber, SNum, SStr, SVec};
use screwkit_graph::{JointKind, Source, expr};
use serde::Deserialize;
use serde_spanned::Spanned;
use std::collections::HashMap;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawClosures {
    #[serde(default)]
    closure: Vec<Spanned<RawClosure>>,
    #[serde(default)]
    point: Vec<Spanned<RawPoint>>,
    input: Option<Spanned<RawInput>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawClosure {
    id: Option<SStr>,
    kind: Option<SStr>,
    bodies: Option<Spanned<Vec<SStr>>>,
    at: Option<SVec>,
    axis: Option<SVec>,
    axes: Option<Spanned<Vec<SVec>>>,
    pitch: Option<SNum>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPoint {
    id: Option<SStr>,
    body: Option<SStr>,
    at: Option<SVec>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawInput {
    joints: Spanned<Vec<SStr>>,
}

/// Add the closures, points and inputs of `file` to the model; `links` maps URDF link names to
/// the builder's bodies.
pub fn add(file: &Source, b: &mut Builder, links: &HashMap<&str, usize>) -> Result<()> {
    add_inner(file, b, links).map_err(ImportError::in_closures)
}

fn add_inner(file: &Source, b: &mut Builder, links: &HashMap<&str, usize>) -> Result<()> {
    let raw: RawClosures = toml::from_str(&file.text).map_err(|e| {
        let span = e.span().unwrap_or(0..0);
        ImportError::new(Kind::ClosureSyntax, e.message().trim().to_string())
            .at(span, "here")
            .help("a closure file has [[closure]] tables (id, kind, bodies, at, axis), and may have [[point]] tables and an [input]")
    })?;
    let mut names: Vec<String> = links.keys().map(|s| s.to_string()).collect();
    names.sort();
    let link = |s: &SStr| -> Result<usize> {
        links.get(s.get_ref().as_str()).copied().ok_or_else(|| {
            ImportError::new(
                Kind::UnknownName,
                format!("the URDF has no link `{}`", s.get_ref()),
            )
            .at(s.span(), "no such link")
            .help(format!(
                "closures join URDF links; the links are: {}",
                list(&names)
            ))
        })
    };
    let mut closure_lines: HashMap<String, Span> = HashMap::new();
    for c in &raw.closure {
        let span = c.span();
        let c = c.get_ref();
        let id = required(&c.id, "id", &span, "id = \"O4\"")?;
        if b.joint_ids.contains(id.get_ref()) || id.get_ref().trim().is_empty() {
            let first = closure_lines
                .get(id.get_ref())
                .map(|s| format!(" (first on line {})", file.line_col(s.start).0))
                .unwrap_or_else(|| " (a joint of the URDF)".to_string());
            return Err(ImportError::new(
                Kind::DuplicateName,
                format!("closure id `{}` is taken{first}", id.get_ref()),
            )
            .at(id.span(), "taken")
            .help(
                "a closure's id is a joint id: give it a name no URDF joint or other closure has",
            ));
        }
        closure_lines.insert(id.get_ref().clone(), id.span());
        let kind_s = required(&c.kind, "kind", &span, "kind = \"revolute\"")?;
        let kind = match kind_s.get_ref().as_str() {
            "fixed" => None,
            k => Some(JointKind::from_name(k).ok_or_else(|| {
                ImportError::new(Kind::UnknownJointType, format!("closure `{}`: unknown kind `{k}`", id.get_ref()))
                    .at(kind_s.span(), "unknown kind")
                    .help("the kinds: fixed, revolute, prismatic, helical, cylindrical, universal, spherical")
            })?),
        };
        let bodies = required(
            &c.bodies,
            "bodies",
            &span,
            "bodies = [\"rocker\", \"base\"]",
        )?;
        let [a, bb] = bodies.get_ref().as_slice() else {
            return Err(ImportError::new(
                Kind::BadValue,
                format!(
                    "closure `{}`: `bodies` needs two link names, got {}",
                    id.get_ref(),
                    bodies.get_ref().len()
                ),
            )
            .at(bodies.span(), "two names")
            .help("bodies = [\"LINK_A\", \"LINK_B\"]"));
        };
        let (ba, bb_) = (link(a)?, link(bb)?);
        if a.get_ref() == bb.get_ref() {
            return Err(ImportError::new(
                Kind::BadValue,
                format!(
                    "closure `{}` joins link `{}` to itself",
                    id.get_ref(),
                    a.get_ref()
                ),
            )
            .at(bodies.span(), "the same link twice")
            .help("a closure joins two different links"));
        }
        let Some(kind) = kind else {
            b.weld(ba, bb_);
            b.joint_ids.claim(id.get_ref());
            continue;
        };
        let at = match (&c.at, kind) {
            (Some(v), _) => vector(v)?,
            (None, JointKind::Prismatic) => Vector3::zeros(),
            (None, _) => return Err(missing("at", id.get_ref(), &span, "at = [0.1, 0, 0]")),
        };
        let needs_axis = matches!(
            kind,
            JointKind::Revolute
                | JointKind::Prismatic
                | JointKind::Helical
                | JointKind::Cylindrical
        );
        let axis = match (&c.axis, needs_axis) {
            (Some(v), true) => Some(direction(v, id.get_ref())?),
            (None, true) => return Err(missing("axis", id.get_ref(), &span, "axis = [0, 0, 1]")),
            _ => None,
        };
        let axes = match (&c.axes, kind) {
            (Some(v), JointKind::Universal) => {
                let [p, q] = v.get_ref().as_slice() else {
                    return Err(ImportError::new(
                        Kind::BadValue,
                        format!("closure `{}`: `axes` needs two axes", id.get_ref()),
                    )
                    .at(v.span(), "two axes")
                    .help("axes = [[0, 0, 1], [1, 0, 0]]"));
                };
                let (p, q) = (direction(p, id.get_ref())?, direction(q, id.get_ref())?);
                if p.cross(&q).norm() <= 1e-9 {
                    return Err(ImportError::new(
                        Kind::BadAxis,
                        format!("closure `{}`: the two axes are parallel", id.get_ref()),
                    )
                    .at(v.span(), "parallel")
                    .help("a universal joint's two axes cross at an angle"));
                }
                Some([p, q])
            }
            (None, JointKind::Universal) => {
                return Err(missing(
                    "axes",
                    id.get_ref(),
                    &span,
                    "axes = [[0, 0, 1], [1, 0, 0]]",
                ));
            }
            _ => None,
        };
        let pitch = match (&c.pitch, kind) {
            (Some(p), JointKind::Helical) => Some(number(p)?),
            (None, JointKind::Helical) => {
                return Err(missing("pitch", id.get_ref(), &span, "pitch = 0.01"));
            }
            _ => None,
        };
        let id = b.joint_ids.claim(id.get_ref());
        b.joint(Joint {
            axes,
            pitch,
            ..Joint::new(id, kind, [ba, bb_], at, axis)
        });
    }
    for p in &raw.point {
        let span = p.span();
        let p = p.get_ref();
        let id = required(&p.id, "id", &span, "id = \"P\"")?;
        if b.point_ids.contains(id.get_ref()) || id.get_ref().trim().is_empty() {
            return Err(ImportError::new(
                Kind::DuplicateName,
                format!("point id `{}` is taken or empty", id.get_ref()),
            )
            .at(id.span(), "taken")
            .help("point ids are unique and not empty"));
        }
        let body = link(required(&p.body, "body", &span, "body = \"coupler\"")?)?;
        let at = vector(required(&p.at, "at", &span, "at = [0.05, 0.07, 0]")?)?;
        let id = b.point_ids.claim(id.get_ref());
        b.point(id, body, at);
    }
    if let Some(input) = &raw.input {
        for j in input.get_ref().joints.get_ref() {
            if !b.joint_ids.contains(j.get_ref()) {
                return Err(ImportError::new(
                    Kind::UnknownName,
                    format!("input `{}` is not a joint", j.get_ref()),
                )
                .at(j.span(), "no such joint")
                .help("inputs name URDF joints or closures by their id"));
            }
            b.input(j.get_ref().clone());
        }
    }
    Ok(())
}

fn required<'a, T>(
    v: &'a Option<Spanned<T>>,
    field: &str,
    table: &Span,
    example: &str,
) -> Result<&'a Spanned<T>> {
    v.as_ref().ok_or_else(|| {
        ImportError::new(Kind::Missing, format!("this table has no `{field}`"))
            .at(table.clone(), format!("needs `{field}`"))
            .help(format!("add `{example}`"))
    })
}

fn missing(field: &str, id: &str, table: &Span, example: &str) -> ImportError {
    ImportError::new(Kind::Missing, format!("closure `{id}` has no `{field}`"))
        .at(table.clone(), format!("needs `{field}`"))
        .help(format!("add `{example}`"))
}

/// A number, or an expression of the graph format without params.
fn number(n: &SNum) -> Result<f64> {
    let bad = |message: String, help: String| {
        ImportError::new(Kind::BadValue, message)
            .at(n.span(), "here")
            .help(help)
    };
    let x = match n.get_ref() {
        RawNumber::Int(i) => *i as f64,
        RawNumber::Float(x) => *x,
        RawNumber::Expr(s) => {
            let e = expr::parse(s)
                .map_err(|e| bad(format!("expression `{s}`: {}", e.message), e.help.clone()))?;
            e.eval::<f64>(&|_| None)
                .map_err(|e| bad(format!("expression `{s}`: {e}"), "a closure file has no params: write numbers, units (deg, mm) and functions only".to_string()))?
        }
    };
    if x.is_finite() {
        Ok(x)
    } else {
        Err(bad(
            "a number here must be finite".to_string(),
            "write a finite number".to_string(),
        ))
    }
}

fn vector(v: &SVec) -> Result<Vector3<f64>> {
    let [x, y, z] = v.get_ref().as_slice() else {
        return Err(ImportError::new(
            Kind::BadValue,
            format!("needs three coordinates, got {}", v.get_ref().len()),
        )
        .at(v.span(), "three numbers")
        .help("write [x, y, z]"));
    };
    Ok(Vector3::new(number(x)?, number(y)?, number(z)?))
}

fn direction(v: &SVec, id: &str) -> Result<Vector3<f64>> {
    let d = vector(v)?;
    let n = d.norm();
    if n > 0.0 && n.is_finite() {
        Ok(d / n)
    } else {
        Err(ImportError::new(
            Kind::BadAxis,
            format!("closure `{id}`: the axis is zero or too large"),
        )
        .at(v.span(), "no direction")
        .help("give a non-zero axis of moderate size, e.g. [0, 0, 1]"))
    }
}
