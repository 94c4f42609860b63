//! From the raw file to a validated [`Mechanism`]: params (with command-line overrides),
//! repeated modules expanded into qualified copies, and every rule of the format checked with
//! a span to point at.

use crate::error::{ErrorKind, GraphError, Result, Span};
use crate::expr::Expr;
use crate::ids::BodyId;
use crate::model::{Joint, Mechanism, Param, Point};
use crate::raw::{self, RawFile, SStr};
use crate::source::Source;
use crate::topology;
use serde_spanned::Spanned;
use std::cell::RefCell;
use std::collections::HashMap;

mod cyclic;
mod dynamics;
mod expressions;
mod joints;
mod modules;
mod params;
mod placement;
mod points;
mod structure;

pub use cyclic::{CyclicLoad, CyclicRing, SYMMETRY_TOLERANCE, load_cyclic};
use modules::{CopyNaming, Locals, Naming};
use placement::Placement;

/// The most copies a module may have: far beyond any real structure, small enough that a typo
/// (`count = "1e9"`) is an error rather than an out-of-memory.
pub const MAX_MODULE_COPIES: usize = 1_000_000;

/// The most joints, points and module copies a file may expand to, in all. A per-module count
/// alone does not bound the work: a few lines with several joints per copy, or several modules,
/// multiply it (a 400-byte file of three-joint copies timed out the fuzzer, and took 33 s and
/// 3.4 GB for `screwkit loops`). Checked before anything is expanded. The expansion itself is
/// about 2.1 kB a joint (copies share their trees: the TSDAM ring at 2 000 units, 50 000 joints,
/// loads in 106 MB, was 303 MB), so it is not what bounds this: the general path's `mobility`
/// is, which past about 2 000 ring units can no longer decide a ring's rank (the ring's bending
/// modes fall below the roundoff of the normal equations it iterates on; docs/graph-format.md,
/// "Limits"), and the limit stays. `screwkit mobility` of a cyclically symmetric ring expands
/// only copy 1 (`load_cyclic`) and is bounded by [`MAX_MODULE_COPIES`] alone.
pub const MAX_GRAPH_ELEMENTS: usize = 200_000;

/// A `--param NAME=VALUE` given on the command line: VALUE is an expression (`18`, `90deg`).
#[derive(Debug, Clone)]
pub struct ParamOverride {
    /// The param's name.
    pub name: String,
    /// Its value as written: an expression of the file's params (`18`, `90deg`, `2*a`).
    pub value: String,
}

impl ParamOverride {
    /// Parse `NAME=VALUE`.
    pub fn parse(text: &str) -> Result<Self> {
        match text.split_once('=') {
            Some((name, value)) if !name.trim().is_empty() && !value.trim().is_empty() => {
                Ok(Self {
                    name: name.trim().to_string(),
                    value: value.trim().to_string(),
                })
            }
            _ => Err(GraphError::new(
                ErrorKind::BadOverride,
                format!("`--param {text}` is not of the form NAME=VALUE"),
            )
            .help("write it as e.g. `--param units=18` or `--param phi=25deg`")),
        }
    }
}

/// Read, resolve and validate a graph file.
pub fn load(source: &Source, overrides: &[ParamOverride]) -> Result<Mechanism> {
    let raw = raw::parse(&source.text).map_err(toml_error)?;
    Builder::new(source).build(raw, overrides)
}

fn toml_error(e: toml::de::Error) -> GraphError {
    let message = e.message().trim().to_string();
    let (kind, label, help) = if message.contains("unknown field") {
        (
            ErrorKind::UnknownField,
            "unknown field",
            "remove it or correct its spelling; the fields this table accepts are listed above",
        )
    } else if message.contains("missing field") {
        (ErrorKind::MissingField, "here", "add the missing field")
    } else if message.contains("did not match any variant") || message.contains("invalid type") {
        (
            ErrorKind::BadValue,
            "wrong type",
            "numbers are written as numbers (`1.5`) or expression strings (`\"L1/2\"`, \"80 deg\"); \
             lists of three for points and axes",
        )
    } else {
        (
            ErrorKind::Syntax,
            "invalid TOML",
            "fix the TOML syntax at this place (see https://toml.io for the rules)",
        )
    };
    let message = message.replace(
        "data did not match any variant of untagged enum RawNumber",
        "expected a number or an expression string",
    );
    let mut err = GraphError::new(kind, message).help(help);
    if let Some(span) = e.span() {
        err = err.at(span, label);
    }
    err
}

struct Builder<'a> {
    src: &'a Source,
    params: Vec<Param>,
    param_index: HashMap<String, usize>,
    bodies: Vec<String>,
    body_index: HashMap<String, BodyId>,
    /// For each body, the span of the first joint naming it (for connectivity messages).
    body_span: Vec<Span>,
    joints: Vec<Joint>,
    joint_ids: HashMap<String, Span>,
    points: Vec<Point>,
    point_ids: HashMap<String, Span>,
    /// Module copies made so far, counted against [`MAX_GRAPH_ELEMENTS`].
    copies: usize,
    /// `[[module.body]]` tables, one per copy, placed (checked with the top-level ones).
    module_bodies: Vec<crate::dynamics::BodyMass>,
    /// Module expressions that name neither `k` nor `N`, by span: as written and as every copy
    /// has them ([`Builder::in_copy`]).
    copy_trees: RefCell<HashMap<(usize, usize), (Expr, Expr)>>,
}

impl<'a> Builder<'a> {
    fn new(src: &'a Source) -> Self {
        Self {
            src,
            params: Vec::new(),
            param_index: HashMap::new(),
            bodies: Vec::new(),
            body_index: HashMap::new(),
            body_span: Vec::new(),
            joints: Vec::new(),
            joint_ids: HashMap::new(),
            points: Vec::new(),
            point_ids: HashMap::new(),
            copies: 0,
            module_bodies: Vec::new(),
            copy_trees: RefCell::new(HashMap::new()),
        }
    }

    fn build(mut self, raw: RawFile, overrides: &[ParamOverride]) -> Result<Mechanism> {
        let name = required(
            &raw.name,
            "name",
            "the top of the file",
            "name = \"planar four-bar\"",
        )?;
        let ground = required(
            &raw.ground,
            "ground",
            "the top of the file",
            "ground = \"frame\"",
        )?;
        self.resolve_params(&raw.params, overrides)?;

        let top = Naming { copy: None };
        for j in &raw.joint {
            self.add_joint(j, &top, None, &Placement::identity(), None)?;
        }
        for m in &raw.module {
            self.expand_module(m)?;
        }
        for p in &raw.point {
            self.add_point(p, &top, None, &Placement::identity())?;
        }
        // Points inside modules were added during expansion; their bodies are checked below
        // together with the top-level ones, once every joint (and so every body) exists.

        let ground_index = *self.body_index.get(ground.get_ref()).ok_or_else(|| {
            GraphError::new(
                ErrorKind::UnknownGround,
                format!("ground `{}` is not a body of any joint", ground.get_ref()),
            )
            .at(ground.span(), "no joint names this body")
            .help(format!(
                "bodies exist when a joint names them; the bodies here are: {}",
                list(&self.bodies)
            ))
        })?;

        let inputs = self.resolve_inputs(&raw)?;
        let structure = raw
            .structure
            .as_ref()
            .map(|s| self.structure(s))
            .transpose()?;
        let module_bodies = std::mem::take(&mut self.module_bodies);
        let dynamics = self.dynamics(&raw.body, module_bodies, raw.dynamics.as_ref())?;
        let mechanism = Mechanism {
            name: name.get_ref().clone(),
            file: self.src.name.clone(),
            ground: ground_index,
            bodies: self.bodies,
            joints: self.joints,
            points: self.points,
            inputs,
            params: self.params,
            structure,
            dynamics,
        };
        if let Some(body) = topology::unreachable_body(&mechanism) {
            let span = self.body_span[body.index()].clone();
            let unreachable = topology::unreachable_bodies(&mechanism);
            return Err(GraphError::new(
                ErrorKind::Disconnected,
                format!(
                    "the graph is not connected: {} bod{} cannot be reached from the ground `{}`",
                    unreachable.len(),
                    if unreachable.len() == 1 { "y" } else { "ies" },
                    mechanism.bodies[mechanism.ground]
                ),
            )
            .at(
                span,
                format!("`{}` is not joined to the ground", mechanism.bodies[body]),
            )
            .help(format!(
                "join these bodies to the rest with a joint, or remove them: {}",
                list(
                    &unreachable
                        .iter()
                        .map(|&b| mechanism.bodies[b].clone())
                        .collect::<Vec<_>>()
                )
            )));
        }
        let terms = topology::loop_terms_up_to(&mechanism, topology::MAX_LOOP_TERMS);
        if terms > topology::MAX_LOOP_TERMS {
            return Err(GraphError::new(
                ErrorKind::TooLarge,
                format!(
                    "the graph is too large: its {} independent loops would hold more than {} joint terms in all (the limit)",
                    mechanism.loop_count(),
                    topology::MAX_LOOP_TERMS,
                ),
            )
            .help(
                "analyse fewer module copies (a smaller `count`, e.g. `--param n=…`) or split the mechanism; see \"Limits\" in docs/graph-format.md",
            ));
        }
        Ok(mechanism)
    }
}

fn required<'r>(
    field: &'r Option<SStr>,
    name: &str,
    place: &str,
    example: &str,
) -> Result<&'r SStr> {
    field.as_ref().ok_or_else(|| {
        GraphError::new(
            ErrorKind::MissingField,
            format!("missing `{name}` at {place}"),
        )
        .at(0..0, format!("`{name}` is required"))
        .help(format!("add `{example}` before the first table"))
    })
}

fn required_in<'r, T>(
    field: &'r Option<Spanned<T>>,
    name: &str,
    table: &Span,
    what: &str,
    example: &str,
) -> Result<&'r Spanned<T>> {
    field
        .as_ref()
        .ok_or_else(|| missing(table, what, name, example))
}

fn missing(table: &Span, what: &str, name: &str, example: &str) -> GraphError {
    GraphError::new(ErrorKind::MissingField, format!("{what} has no `{name}`"))
        .at(
            table.start..table.start,
            format!("`{name}` missing in this table"),
        )
        .help(format!("add `{example}`"))
}

fn norm(v: &[f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

fn nonzero(v: &[f64; 3]) -> bool {
    let n = norm(v);
    n.is_finite() && n > 1e-12
}

/// A short list of names for help texts (long lists are cut).
fn list(names: &[String]) -> String {
    const MAX: usize = 12;
    if names.is_empty() {
        return "(none)".to_string();
    }
    let shown: Vec<String> = names.iter().take(MAX).map(|n| format!("`{n}`")).collect();
    if names.len() > MAX {
        format!("{}, … ({} in all)", shown.join(", "), names.len())
    } else {
        shown.join(", ")
    }
}
