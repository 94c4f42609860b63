//! From the raw file to a validated [`Mechanism`]: params (with command-line overrides),
//! repeated modules expanded into qualified copies, and every rule of the format checked with
//! a span to point at.

use crate::error::{ErrorKind, GraphError, Result, Span};
use crate::expr::{self, Expr};
use crate::ids::{BodyId, JointId};
use crate::model::{Joint, JointKind, Mechanism, Param, Point, Vec3Expr};
use crate::raw::{self, RawFile, RawJoint, RawModule, RawNumber, RawPoint, SNum, SStr, SVec};
use crate::source::Source;
use crate::topology;
use serde_spanned::Spanned;
use std::collections::{HashMap, HashSet};

mod cyclic;
mod dynamics;
mod placement;
mod structure;

pub use cyclic::{CyclicLoad, CyclicRing, SYMMETRY_TOLERANCE, load_cyclic};
use placement::{Placement, PlacementExprs, zero3};

/// The most copies a module may have: far beyond any real structure, small enough that a typo
/// (`count = "1e9"`) is an error rather than an out-of-memory.
pub const MAX_MODULE_COPIES: usize = 1_000_000;

/// The most joints, points and module copies a file may expand to, in all. A per-module count
/// alone does not bound the work: a few lines with several joints per copy, or several modules,
/// multiply it (a 400-byte file of three-joint copies timed out the fuzzer, and took 33 s and
/// 3.4 GB for `screwkit loops`). Checked before anything is expanded. At this size the general
/// path's `mobility` takes about 1 GB (the TSDAM ring at 4 000 units, 172 000 elements: 0.97 GB);
/// twice it does not fit in 4 GiB (9 300 units: past 4.2 GB and 10 minutes, measured), so it
/// stays. `screwkit mobility` of a cyclically symmetric ring expands only copy 1
/// (`load_cyclic`) and is bounded by [`MAX_MODULE_COPIES`] alone.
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

/// Module-local variables: the copy number `k` (1-based, as in qualified ids) and the count `N`.
#[derive(Clone, Copy)]
struct Locals {
    k: usize,
    n: usize,
}

impl Locals {
    fn lookup(&self, name: &str) -> Option<f64> {
        match name {
            "k" => Some(self.k as f64),
            "N" => Some(self.n as f64),
            _ => None,
        }
    }

    fn substitute(&self, e: &Expr) -> Expr {
        e.substitute(&|name: &str| self.lookup(name).map(Expr::number))
    }
}

/// How body names of a joint table map to bodies of the mechanism.
struct Naming<'a> {
    /// `None` at top level; `Some` inside a module copy.
    copy: Option<CopyNaming<'a>>,
}

struct CopyNaming<'a> {
    k: usize,
    n: usize,
    shared: &'a HashSet<String>,
    /// In `[[module.link]]` tables `next:` names a body of copy k+1.
    link: bool,
}

impl Naming<'_> {
    fn id(&self, id: &str) -> String {
        match &self.copy {
            None => id.to_string(),
            Some(c) => format!("{id}#{}", c.k),
        }
    }

    fn body(&self, name: &Spanned<String>) -> Result<String> {
        let raw = name.get_ref().as_str();
        let Some(c) = &self.copy else {
            return Ok(raw.to_string());
        };
        if let Some(rest) = raw.strip_prefix("next:") {
            if !c.link {
                return Err(GraphError::new(
                    ErrorKind::BadModule,
                    format!("`{raw}`: `next:` bodies belong in `[[module.link]]` joints"),
                )
                .at(name.span(), "`next:` outside a link joint")
                .help("move this joint to a `[[module.link]]` table, or drop the `next:` prefix"));
            }
            if c.shared.contains(rest) {
                return Err(GraphError::new(
                    ErrorKind::BadModule,
                    format!("`{raw}`: `{rest}` is shared by all copies, it has no `next` copy"),
                )
                .at(name.span(), "shared body")
                .help(format!("write `{rest}` without the `next:` prefix")));
            }
            return Ok(format!("{rest}#{}", c.k % c.n + 1));
        }
        if c.shared.contains(raw) {
            Ok(raw.to_string())
        } else {
            Ok(format!("{raw}#{}", c.k))
        }
    }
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

    // ---------------------------------------------------------------- params

    fn resolve_params(&mut self, raw: &raw::RawParams, overrides: &[ParamOverride]) -> Result<()> {
        let mut parsed: Vec<(String, Expr, Option<Span>, bool)> = Vec::new();
        for (name, value) in &raw.0 {
            if name == "k" || name == "N" {
                return Err(GraphError::new(
                    ErrorKind::BadValue,
                    format!(
                        "param `{name}` is reserved: inside modules it is the copy number or count"
                    ),
                )
                .at(value.span(), "reserved name")
                .help("rename the param"));
            }
            parsed.push((name.clone(), self.expr(value)?, Some(value.span()), false));
        }
        for o in overrides {
            let Some(slot) = parsed.iter_mut().find(|p| p.0 == o.name) else {
                return Err(GraphError::new(
                    ErrorKind::BadOverride,
                    format!("`--param {}`: the file has no param `{}`", o.name, o.name),
                )
                .help(format!(
                    "the params of this file are: {}",
                    list(&raw.0.iter().map(|p| p.0.clone()).collect::<Vec<_>>())
                )));
            };
            let e = expr::parse(&o.value).map_err(|err| {
                GraphError::new(
                    ErrorKind::BadOverride,
                    format!("`--param {}={}`: {}", o.name, o.value, err),
                )
                .help("the value is a number or an expression, e.g. `18`, `25deg`, `2*pi/3`")
            })?;
            slot.1 = e;
            slot.2 = None;
            slot.3 = true;
        }

        // Order params so that each follows those it uses (files may use later ones too).
        let names: HashMap<&str, usize> = parsed
            .iter()
            .enumerate()
            .map(|(i, p)| (p.0.as_str(), i))
            .collect();
        let mut state = vec![0u8; parsed.len()]; // 0 new, 1 on stack, 2 done
        let mut order = Vec::with_capacity(parsed.len());
        for start in 0..parsed.len() {
            visit_param(start, &parsed, &names, &mut state, &mut order)?;
        }
        for i in order {
            let (name, e, span, overridden) = parsed[i].clone();
            let value = self.eval(&e, None).map_err(|err| {
                // An override's spans are offsets into the command-line value, not the file:
                // say so instead of underlining whatever the file has there.
                match overrides
                    .iter()
                    .rev()
                    .find(|o| overridden && o.name == name)
                {
                    Some(o) => GraphError::new(
                        ErrorKind::BadOverride,
                        format!("`--param {}={}`: {}", o.name, o.value, err.message),
                    )
                    .help(err.help),
                    None => err,
                }
            })?;
            self.param_index.insert(name.clone(), self.params.len());
            self.params.push(Param {
                name,
                expr: e,
                value,
                overridden,
                span,
            });
        }
        Ok(())
    }

    // ---------------------------------------------------------------- expressions

    /// Parse a written number into an expression whose spans are byte ranges of the file.
    fn expr(&self, n: &SNum) -> Result<Expr> {
        let span = n.span();
        match n.get_ref() {
            RawNumber::Int(i) => Ok(with_span(Expr::number(*i as f64), span)),
            RawNumber::Float(x) if x.is_finite() => Ok(with_span(Expr::number(*x), span)),
            RawNumber::Float(_) => Err(GraphError::new(
                ErrorKind::BadValue,
                "a number here must be finite (not inf or nan)",
            )
            .at(span, "not finite")
            .help("write a finite number")),
            RawNumber::Expr(text) => {
                // The span covers the quotes (and any escapes); map each offset of the text to
                // where that character is written.
                let token = self.src.text.get(span.clone()).unwrap_or("");
                let offsets = StringOffsets::new(token, text, span.start);
                let mut e = expr::parse(text).map_err(|err| {
                    let at = offsets.span(err.span.start..err.span.end.max(err.span.start));
                    GraphError::new(
                        ErrorKind::ExpressionSyntax,
                        format!("expression `{text}`: {}", err.message),
                    )
                    .at(at, err.message.clone())
                    .help(err.help.clone())
                })?;
                map_spans(&mut e, &offsets);
                Ok(e)
            }
        }
    }

    fn expr3(&self, v: &SVec, what: &str) -> Result<Vec3Expr> {
        let items = v.get_ref();
        if items.len() != 3 {
            return Err(GraphError::new(
                ErrorKind::BadValue,
                format!("`{what}` needs three coordinates, got {}", items.len()),
            )
            .at(v.span(), "expected [x, y, z]")
            .help(format!(
                "write `{what} = [x, y, z]` (numbers or expression strings)"
            )));
        }
        Ok([
            self.expr(&items[0])?,
            self.expr(&items[1])?,
            self.expr(&items[2])?,
        ])
    }

    /// Evaluate in f64 with the params (and module locals), turning every failure into an
    /// error at the offending sub-expression.
    fn eval(&self, e: &Expr, locals: Option<Locals>) -> Result<f64> {
        let values: Vec<f64> = self.params.iter().map(|p| p.value).collect();
        let lookup = |name: &str| -> Option<f64> {
            locals
                .and_then(|l| l.lookup(name))
                .or_else(|| self.param_index.get(name).map(|&i| values[i]))
        };
        e.eval(&lookup)
            .map_err(|err| self.eval_error(e, err, locals.is_some()))
    }

    fn eval_error(&self, e: &Expr, err: expr::EvalError, in_module: bool) -> GraphError {
        let span = err.span();
        let span = if span.is_empty() {
            e.span.clone()
        } else {
            span
        };
        let (kind, help) = match &err {
            expr::EvalError::UnknownVariable { name, .. } => (
                ErrorKind::UnknownParameter,
                format!(
                    "`{name}` is not a param{}; declare it in [params] (params so far: {})",
                    if in_module { " nor a module variable (k, N)" } else { "" },
                    list(&self.params.iter().map(|p| p.name.clone()).collect::<Vec<_>>())
                ),
            ),
            expr::EvalError::DivisionByZero { .. } => (
                ErrorKind::DivisionByZero,
                "the divisor evaluates to zero with these params: change the expression or the params"
                    .to_string(),
            ),
            _ => (
                ErrorKind::ExpressionDomain,
                "the expression cannot be evaluated with these params: check its arguments"
                    .to_string(),
            ),
        };
        GraphError::new(kind, format!("expression `{e}`: {err}"))
            .at(span, err.to_string())
            .help(help)
    }

    fn eval3(&self, v: &Vec3Expr, locals: Option<Locals>) -> Result<[f64; 3]> {
        Ok([
            self.eval(&v[0], locals)?,
            self.eval(&v[1], locals)?,
            self.eval(&v[2], locals)?,
        ])
    }

    // ---------------------------------------------------------------- modules

    /// A module's id (for messages) and its number of copies, checked against
    /// [`MAX_MODULE_COPIES`].
    fn module_count<'m>(&self, m: &'m Spanned<RawModule>) -> Result<(&'m str, usize, Span)> {
        let span = m.span();
        let raw = m.get_ref();
        let module_id = raw.id.as_ref().map_or("module", |s| s.get_ref().as_str());
        let count_raw = raw.count.as_ref().ok_or_else(|| {
            GraphError::new(
                ErrorKind::MissingField,
                format!("module `{module_id}` has no `count`"),
            )
            .at(span.clone(), "this module")
            .help("say how many copies: `count = 12` or `count = \"units\"` (a param)")
        })?;
        let count_expr = self.expr(count_raw)?;
        let count = self.eval(&count_expr, None)?;
        if !(count >= 1.0 && count.fract() == 0.0 && count <= MAX_MODULE_COPIES as f64) {
            return Err(GraphError::new(
                ErrorKind::BadModule,
                format!("module `{module_id}`: count must be a whole number from 1 to {MAX_MODULE_COPIES}, got {count}"),
            )
            .at(count_raw.span(), "not a valid count")
            .help("use a positive whole number (or a param holding one)"));
        }
        Ok((module_id, count as usize, count_raw.span()))
    }

    fn expand_module(&mut self, m: &Spanned<RawModule>) -> Result<()> {
        let span = m.span();
        let raw = m.get_ref();
        let (module_id, n, count_span) = self.module_count(m)?;
        // Checked before anything is expanded, so a file over the limit costs nothing.
        let per_copy = 1 + raw.joint.len() + raw.point.len() + raw.link.len();
        let total = self.joints.len() + self.points.len() + self.copies;
        if n.saturating_mul(per_copy).saturating_add(total) > MAX_GRAPH_ELEMENTS {
            return Err(GraphError::new(
                ErrorKind::TooLarge,
                format!(
                    "the graph is too large: module `{module_id}` would make {n} copies of {} joints and points, {} elements with the {total} before it, above the limit of {MAX_GRAPH_ELEMENTS} joints, points and copies in all",
                    per_copy - 1,
                    n.saturating_mul(per_copy).saturating_add(total)
                ),
            )
            .at(count_span, "too many copies")
            .help("analyse fewer copies (a smaller `count`, e.g. `--param n=…`); `screwkit mobility` of a cyclically symmetric ring needs no expansion (\"Cyclic symmetry\" in docs/graph-format.md); see \"Limits\" there"));
        }
        self.copies += n;
        let cyclic = raw.cyclic.as_ref().is_some_and(|c| *c.get_ref());
        let shared: HashSet<String> = raw.shared.iter().map(|s| s.get_ref().clone()).collect();

        let placement = PlacementExprs::parse(self, raw, module_id, span)?;
        let mut placements = Vec::with_capacity(n);
        for k in 1..=n {
            placements.push(placement.of(self, module_id, k, n)?);
        }
        // Copy k's ids: its own (`link: false`) or the link joints' between k and k + 1.
        let copy_naming = |k: usize, link: bool| Naming {
            copy: Some(CopyNaming {
                k,
                n,
                shared: &shared,
                link,
            }),
        };
        for k in 1..=n {
            let locals = Locals { k, n };
            let naming = copy_naming(k, false);
            for j in &raw.joint {
                self.add_joint(j, &naming, Some(locals), &placements[k - 1], None)?;
            }
            for p in &raw.point {
                self.add_point(p, &naming, Some(locals), &placements[k - 1])?;
            }
        }
        let links = if cyclic { n } else { n - 1 };
        for k in 1..=links {
            let locals = Locals { k, n };
            let naming = copy_naming(k, true);
            let next = &placements[k % n];
            for j in &raw.link {
                self.add_joint(j, &naming, Some(locals), &placements[k - 1], Some(next))?;
            }
        }
        // Mass properties last: every body of every copy exists by now.
        for k in 1..=n {
            let locals = Locals { k, n };
            let naming = copy_naming(k, false);
            for t in &raw.body {
                let b = self.body_mass(t, Some((&naming, locals, &placements[k - 1])))?;
                self.module_bodies.push(b);
            }
        }
        Ok(())
    }

    // ---------------------------------------------------------------- joints and points

    fn body(&mut self, name: String, span: Span) -> BodyId {
        if let Some(&i) = self.body_index.get(&name) {
            return i;
        }
        let i = BodyId::new(self.bodies.len());
        self.body_index.insert(name.clone(), i);
        self.bodies.push(name);
        self.body_span.push(span);
        i
    }

    fn add_joint(
        &mut self,
        table: &Spanned<RawJoint>,
        naming: &Naming,
        locals: Option<Locals>,
        this: &Placement,
        next: Option<&Placement>,
    ) -> Result<()> {
        let span = table.span();
        let j = table.get_ref();
        if !self.present(&j.when, locals)? {
            return Ok(());
        }
        let id_raw = required_in(&j.id, "id", &span, "joint", "id = \"J1\"")?;
        if id_raw.get_ref().trim().is_empty() {
            return Err(
                GraphError::new(ErrorKind::MissingField, "a joint id must not be empty")
                    .at(id_raw.span(), "empty id")
                    .help("give the joint a name, e.g. `id = \"J1\"`"),
            );
        }
        let id = naming.id(id_raw.get_ref());
        if let Some(first) = self.joint_ids.get(&id) {
            let (line, _) = self.src.line_col(first.start);
            return Err(GraphError::new(
                ErrorKind::DuplicateId,
                format!("duplicate joint id `{id}`"),
            )
            .at(id_raw.span(), "used again here")
            .help(format!(
                "joint ids must be unique; `{id}` is first defined on line {line}: rename one"
            )));
        }

        let kind_raw = required_in(
            &j.kind,
            "kind",
            &span,
            &format!("joint `{id}`"),
            "kind = \"revolute\"",
        )?;
        let kind = JointKind::from_name(kind_raw.get_ref()).ok_or_else(|| {
            GraphError::new(
                ErrorKind::UnknownKind,
                format!("joint `{id}`: unknown kind `{}`", kind_raw.get_ref()),
            )
            .at(kind_raw.span(), "unknown joint kind")
            .help(format!(
                "the kinds are: {}",
                JointKind::ALL.map(|k| k.name()).join(", ")
            ))
        })?;

        let bodies_raw = required_in(
            &j.bodies,
            "bodies",
            &span,
            &format!("joint `{id}`"),
            "bodies = [\"frame\", \"crank\"]",
        )?;
        if bodies_raw.get_ref().len() != 2 {
            return Err(GraphError::new(
                ErrorKind::BadValue,
                format!(
                    "joint `{id}`: `bodies` needs exactly two bodies, got {}",
                    bodies_raw.get_ref().len()
                ),
            )
            .at(bodies_raw.span(), "expected [body_a, body_b]")
            .help("a joint joins two bodies: `bodies = [\"a\", \"b\"]`"));
        }
        let names = [
            naming.body(&bodies_raw.get_ref()[0])?,
            naming.body(&bodies_raw.get_ref()[1])?,
        ];
        for (name, raw) in names.iter().zip(bodies_raw.get_ref()) {
            if name.trim().is_empty() || name.ends_with('#') {
                return Err(GraphError::new(
                    ErrorKind::BadValue,
                    format!("joint `{id}`: empty body name"),
                )
                .at(raw.span(), "empty name")
                .help("name the body"));
            }
        }
        if names[0] == names[1] {
            return Err(GraphError::new(
                ErrorKind::SameBodies,
                format!("joint `{id}` joins body `{}` to itself", names[0]),
            )
            .at(bodies_raw.span(), "the same body twice")
            .help("a joint joins two different bodies; name the second body it connects"));
        }

        if let Some(p) = &j.placement
            && next.is_none()
        {
            return Err(GraphError::new(
                ErrorKind::UnknownField,
                format!("joint `{id}`: `placement` is only for `[[module.link]]` joints"),
            )
            .at(p.span(), "not a link joint")
            .help("remove `placement`"));
        }
        let placement = match j.placement.as_ref().map(|p| p.get_ref().as_str()) {
            None | Some("this") => this,
            Some("next") => next.unwrap_or(this),
            Some(other) => {
                let p = j
                    .placement
                    .as_ref()
                    .map(|p| p.span())
                    .unwrap_or(span.clone());
                return Err(GraphError::new(ErrorKind::BadValue, format!("joint `{id}`: unknown placement `{other}`"))
                    .at(p, "expected \"this\" or \"next\"")
                    .help("`placement = \"next\"` gives the geometry in copy k+1's placement; the default is copy k's"));
            }
        };

        let ctx = format!("joint `{id}`");
        let forbid = |present: bool, field: &str, why: &str| -> Result<()> {
            if present {
                Err(GraphError::new(
                    ErrorKind::UnknownField,
                    format!("{ctx}: a {} joint has no `{field}`", kind.name()),
                )
                .at(span.clone(), format!("`{field}` not allowed here"))
                .help(why.to_string()))
            } else {
                Ok(())
            }
        };
        forbid(
            j.pitch.is_some() && kind != JointKind::Helical,
            "pitch",
            "only helical joints have a pitch: remove it or make the joint helical",
        )?;
        forbid(
            j.axis.is_some()
                && matches!(
                    kind,
                    JointKind::Universal | JointKind::Spherical | JointKind::Fixed
                ),
            "axis",
            "universal joints take `axes = [[..], [..]]`; spherical joints take only their centre `at`, fixed ones only where they join (`at`)",
        )?;
        forbid(
            j.axes.is_some() && kind != JointKind::Universal,
            "axes",
            "only universal joints take two axes; others take `axis = [x, y, z]`",
        )?;

        let at = match &j.at {
            Some(v) => self.expr3(v, "at")?,
            None if kind == JointKind::Prismatic => zero3(),
            None => {
                return Err(missing(
                    &span,
                    &ctx,
                    "at",
                    "at = [x, y, z]  # a point on the axis",
                ));
            }
        };
        self.check_point(&at, locals)?;
        let axis = match (&j.axis, kind) {
            (Some(v), _) => {
                let a = self.expr3(v, "axis")?;
                self.check_axis(&a, locals, v.span(), &id)?;
                Some(a)
            }
            (None, JointKind::Universal | JointKind::Spherical | JointKind::Fixed) => None,
            (None, _) => return Err(missing(&span, &ctx, "axis", "axis = [0, 0, 1]")),
        };
        let axes = match (&j.axes, kind) {
            (Some(v), _) => {
                if v.get_ref().len() != 2 {
                    return Err(GraphError::new(
                        ErrorKind::BadValue,
                        format!("{ctx}: `axes` needs two axes, got {}", v.get_ref().len()),
                    )
                    .at(v.span(), "expected [[x, y, z], [x, y, z]]")
                    .help("a universal joint has two axes, the first on body_a's side"));
                }
                let a0 = self.expr3(&v.get_ref()[0], "axes[0]")?;
                let a1 = self.expr3(&v.get_ref()[1], "axes[1]")?;
                self.check_axis(&a0, locals, v.get_ref()[0].span(), &id)?;
                self.check_axis(&a1, locals, v.get_ref()[1].span(), &id)?;
                let (u, w) = (self.eval3(&a0, locals)?, self.eval3(&a1, locals)?);
                let cross = [
                    u[1] * w[2] - u[2] * w[1],
                    u[2] * w[0] - u[0] * w[2],
                    u[0] * w[1] - u[1] * w[0],
                ];
                if norm(&cross) <= 1e-9 * norm(&u) * norm(&w) {
                    return Err(GraphError::new(
                        ErrorKind::BadAxis,
                        format!("{ctx}: the two axes of a universal joint are parallel"),
                    )
                    .at(v.span(), "parallel axes")
                    .help("a universal joint's axes must cross at an angle (usually 90°)"));
                }
                Some([a0, a1])
            }
            (None, JointKind::Universal) => {
                return Err(missing(
                    &span,
                    &ctx,
                    "axes",
                    "axes = [[0, 0, 1], [1, 0, 0]]",
                ));
            }
            (None, _) => None,
        };
        let pitch = match (&j.pitch, kind) {
            (Some(p), _) => {
                let e = self.expr(p)?;
                self.eval(&e, locals)?;
                Some(e)
            }
            (None, JointKind::Helical) => {
                return Err(missing(
                    &span,
                    &ctx,
                    "pitch",
                    "pitch = 0.005  # metres per radian",
                ));
            }
            (None, _) => None,
        };

        // Substitute module locals and place the copy.
        let sub = |e: Expr| match locals {
            Some(l) => l.substitute(&e),
            None => e,
        };
        let at = placement.point(at.map(sub));
        let axis = axis.map(|a| placement.vector(a.map(sub)));
        let axes = axes.map(|[a, b]| [placement.vector(a.map(sub)), placement.vector(b.map(sub))]);
        let pitch = pitch.map(sub);

        let b0 = self.body(names[0].clone(), id_raw.span());
        let b1 = self.body(names[1].clone(), id_raw.span());
        self.joint_ids.insert(id.clone(), id_raw.span());
        self.joints.push(Joint {
            id,
            kind,
            bodies: [b0, b1],
            at,
            axis,
            axes,
            pitch,
            span: id_raw.span(),
        });
        Ok(())
    }

    /// Whether a joint or point with this `when` exists: the expression is evaluated with the
    /// params (and the copy's `k`, `N`); zero leaves the table out, anything else keeps it.
    fn present(&self, when: &Option<SNum>, locals: Option<Locals>) -> Result<bool> {
        let Some(w) = when else { return Ok(true) };
        let e = self.expr(w)?;
        let v = self.eval(&e, locals)?;
        if !v.is_finite() {
            return Err(GraphError::new(
                ErrorKind::BadValue,
                format!("`when` must be a finite number, got {v}"),
            )
            .at(w.span(), "not finite")
            .help("write an expression of the params that is 0 (leave out) or nonzero (keep), e.g. `when = \"upper_links\"`"));
        }
        Ok(v != 0.0)
    }

    fn check_point(&self, p: &Vec3Expr, locals: Option<Locals>) -> Result<()> {
        self.eval3(p, locals).map(|_| ())
    }

    fn check_axis(&self, a: &Vec3Expr, locals: Option<Locals>, span: Span, id: &str) -> Result<()> {
        let v = self.eval3(a, locals)?;
        if !nonzero(&v) {
            return Err(GraphError::new(
                ErrorKind::BadAxis,
                format!("joint `{id}`: the axis is zero"),
            )
            .at(span, "zero axis")
            .help("give the axis direction, e.g. [0, 0, 1]; its length does not matter"));
        }
        Ok(())
    }

    fn add_point(
        &mut self,
        table: &Spanned<RawPoint>,
        naming: &Naming,
        locals: Option<Locals>,
        placement: &Placement,
    ) -> Result<()> {
        let span = table.span();
        let p: &RawPoint = table.get_ref();
        if !self.present(&p.when, locals)? {
            return Ok(());
        }
        let id_raw = required_in(&p.id, "id", &span, "point", "id = \"P\"")?;
        let id = naming.id(id_raw.get_ref());
        let ctx = format!("point `{id}`");
        if let Some(first) = self.point_ids.get(&id) {
            let (line, _) = self.src.line_col(first.start);
            return Err(GraphError::new(
                ErrorKind::DuplicateId,
                format!("duplicate point id `{id}`"),
            )
            .at(id_raw.span(), "used again here")
            .help(format!(
                "point ids must be unique; `{id}` is first defined on line {line}: rename one"
            )));
        }
        let body_raw = required_in(&p.body, "body", &span, &ctx, "body = \"coupler\"")?;
        let body_name = naming.body(body_raw)?;
        let at_raw = required_in(&p.at, "at", &span, &ctx, "at = [x, y, z]")?;
        let at = self.expr3(at_raw, "at")?;
        self.check_point(&at, locals)?;
        let at = match locals {
            Some(l) => at.map(|e| l.substitute(&e)),
            None => at,
        };
        let at = placement.point(at);
        // Bodies must already exist: modules are expanded before top-level points, and a
        // module's points come after its own joints, so only a real typo lands here.
        let Some(&body) = self.body_index.get(&body_name) else {
            return Err(GraphError::new(
                ErrorKind::UnknownBody,
                format!("{ctx} is on body `{body_name}`, which no joint names"),
            )
            .at(body_raw.span(), "unknown body")
            .help(format!(
                "bodies exist when a joint names them; the bodies here are: {}",
                list(&self.bodies)
            )));
        };
        self.point_ids.insert(id.clone(), id_raw.span());
        self.points.push(Point {
            id,
            body,
            at,
            span: id_raw.span(),
        });
        Ok(())
    }

    fn resolve_inputs(&self, raw: &RawFile) -> Result<Vec<JointId>> {
        let Some(input) = &raw.input else {
            return Ok(Vec::new());
        };
        let mut seen = HashSet::new();
        let mut out = Vec::new();
        for name in input.get_ref().joints.get_ref() {
            let Some(i) = self.joints.iter().position(|j| &j.id == name.get_ref()) else {
                return Err(GraphError::new(
                    ErrorKind::UnknownJoint,
                    format!("input `{}` is not a joint", name.get_ref()),
                )
                .at(name.span(), "no such joint")
                .help(format!(
                    "inputs name joints by id; the joints are: {}",
                    list(&self.joints.iter().map(|j| j.id.clone()).collect::<Vec<_>>())
                )));
            };
            if self.joints[i].kind == JointKind::Fixed {
                return Err(GraphError::new(
                    ErrorKind::BadValue,
                    format!(
                        "input `{}` is a fixed joint: it has no freedom to drive",
                        name.get_ref()
                    ),
                )
                .at(name.span(), "a weld")
                .help("drive a joint that moves, or make this one revolute or prismatic"));
            }
            if !seen.insert(i) {
                return Err(GraphError::new(
                    ErrorKind::DuplicateId,
                    format!("input `{}` is listed twice", name.get_ref()),
                )
                .at(name.span(), "listed again")
                .help("list each input joint once"));
            }
            out.push(JointId::new(i));
        }
        Ok(out)
    }
}

fn visit_param(
    i: usize,
    parsed: &[(String, Expr, Option<Span>, bool)],
    names: &HashMap<&str, usize>,
    state: &mut [u8],
    order: &mut Vec<usize>,
) -> Result<()> {
    match state[i] {
        2 => return Ok(()),
        1 => {
            let (name, e, span, _) = &parsed[i];
            let mut err = GraphError::new(
                ErrorKind::UnknownParameter,
                format!("param `{name}` depends on itself (through `{e}`)"),
            )
            .help("params may not refer to each other in a circle: give one of them a value");
            if let Some(s) = span {
                err = err.at(s.clone(), "circular definition");
            }
            return Err(err);
        }
        _ => {}
    }
    state[i] = 1;
    let (name, e, span, _) = &parsed[i];
    for (var, var_span) in e.variables() {
        match names.get(var.as_str()) {
            Some(&dep) => visit_param(dep, parsed, names, state, order)?,
            None => {
                let mut err = GraphError::new(
                    ErrorKind::UnknownParameter,
                    format!("param `{name}` uses `{var}`, which is not a param"),
                )
                .help(format!(
                    "declare `{var}` in [params]; the params are: {}",
                    list(&parsed.iter().map(|p| p.0.clone()).collect::<Vec<_>>())
                ));
                if span.is_some() {
                    err = err.at(var_span, "unknown parameter");
                }
                return Err(err);
            }
        }
    }
    state[i] = 2;
    order.push(i);
    Ok(())
}

fn with_span(mut e: Expr, span: Span) -> Expr {
    e.span = span;
    e
}

fn map_spans(e: &mut Expr, offsets: &StringOffsets) {
    use crate::expr::ExprKind;
    e.span = offsets.span(e.span.clone());
    match &mut e.kind {
        ExprKind::Number(_) | ExprKind::Pi | ExprKind::Var(_) => {}
        ExprKind::Deg(a) | ExprKind::Neg(a) => map_spans(a, offsets),
        ExprKind::Binary { lhs, rhs, .. } => {
            map_spans(lhs, offsets);
            map_spans(rhs, offsets);
        }
        ExprKind::Call { args, .. } => args.iter_mut().for_each(|a| map_spans(a, offsets)),
    }
}

/// Where in the file each byte of a TOML string's value is written. An expression's spans are
/// offsets into the value; the file has quotes around it and may spell characters as escapes
/// (`"\t"`, `"\u00e9"`) or continue lines with a backslash, so a constant shift would
/// underline the wrong text, or cut a character in two.
struct StringOffsets {
    /// For each byte offset of the value (and its end), the file offset of the character.
    file: Vec<usize>,
    /// The whole string token, for values this does not decode exactly.
    token: Span,
}

impl StringOffsets {
    /// `token` is the string as written at file offset `start`, `value` what it means.
    fn new(token: &str, value: &str, start: usize) -> Self {
        let file = decode_offsets(token, value)
            .map(|rel| rel.into_iter().map(|o| start + o).collect())
            .unwrap_or_default();
        StringOffsets {
            file,
            token: start..start + token.len(),
        }
    }

    /// The file span of a span of the value. A value this cannot map character by character
    /// (a spelling of TOML it does not know) gets the whole string underlined: coarse, but
    /// inside the file and on character boundaries.
    fn span(&self, s: Span) -> Span {
        match (self.file.get(s.start), self.file.get(s.end)) {
            (Some(&a), Some(&b)) => a..b.max(a),
            _ => self.token.clone(),
        }
    }
}

/// Decodes a TOML string token (basic, literal, and their multi-line forms) recording, for each
/// byte of the result, the offset in `token` of the character it comes from; `None` unless the
/// result is exactly `value` (what the TOML parser read), so a mistake here cannot misplace a
/// span, only coarsen it.
fn decode_offsets(token: &str, value: &str) -> Option<Vec<usize>> {
    let (delim, basic) = if token.starts_with("\"\"\"") {
        (3, true)
    } else if token.starts_with("'''") {
        (3, false)
    } else if token.starts_with('"') {
        (1, true)
    } else if token.starts_with('\'') {
        (1, false)
    } else {
        return None;
    };
    let end = token.len().checked_sub(delim)?;
    let mut i = delim;
    // A newline right after the opening delimiter of a multi-line string is not part of it.
    if delim == 3 {
        if token[i..].starts_with("\r\n") {
            i += 2;
        } else if token[i..].starts_with('\n') {
            i += 1;
        }
    }
    let mut decoded = String::with_capacity(value.len());
    let mut offsets = Vec::with_capacity(value.len() + 1);
    while i < end {
        let c = token.get(i..)?.chars().next()?;
        if !(basic && c == '\\') {
            offsets.extend(i..i + c.len_utf8());
            decoded.push(c);
            i += c.len_utf8();
            continue;
        }
        let rest = token.get(i + 1..end)?;
        let hex = |n: usize| -> Option<char> {
            let digits = rest.get(1..1 + n)?;
            char::from_u32(u32::from_str_radix(digits, 16).ok()?)
        };
        let (c, len) = match rest.chars().next()? {
            'b' => ('\u{8}', 2),
            't' => ('\t', 2),
            'n' => ('\n', 2),
            'f' => ('\u{c}', 2),
            'r' => ('\r', 2),
            'e' => ('\u{1b}', 2),
            '"' => ('"', 2),
            '\\' => ('\\', 2),
            'x' => (hex(2)?, 4),
            'u' => (hex(4)?, 6),
            'U' => (hex(8)?, 10),
            // A line-ending backslash: it and all whitespace and newlines after it vanish.
            ' ' | '\t' | '\r' | '\n' if delim == 3 => {
                let kept = rest.trim_start_matches([' ', '\t', '\r', '\n']).len();
                i += 1 + rest.len() - kept;
                continue;
            }
            _ => return None,
        };
        offsets.extend(std::iter::repeat_n(i, c.len_utf8()));
        decoded.push(c);
        i += len;
    }
    offsets.push(i);
    (decoded == value).then_some(offsets)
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
