//! The template of a cyclically symmetric ring, loaded without expanding its copies.
//!
//! A file whose only joints are one `cyclic = true` module, every copy placed by the rotation
//! (k − 1)·α about one axis (α·N ≡ 0 mod 2π) and every copy's geometry that of copy 1 placed,
//! is a ring with the symmetry of the cyclic group C_N: copy k is copy 1 moved by S^(k−1). Its
//! rank decision needs copy 1's own joints, copy 1's link joints to copy 2 and S, not the N
//! copies of expression trees (about 10 KB a joint through the pipeline; a 1 000 000-joint ring
//! would not fit in memory). [`load_cyclic`] builds that template — memory O(module) — and
//! checks the symmetry numerically copy by copy (O(N) numbers, no trees). Anything it cannot
//! show symmetric is [`CyclicLoad::NotSymmetric`] with the reason, and the caller takes the
//! general path (the full expansion, with all its checks).

use super::placement::{NumericPlacement, PlacementExprs, names_k};
use super::{Builder, CopyNaming, Locals, Naming, Placement, required, toml_error};
use crate::error::Result;
use crate::expr::Expr;
use crate::ids::{BodyId, JointId};
use crate::model::{Mechanism, Vec3Expr};
use crate::raw::{self, RawJoint, RawModule};
use crate::source::Source;
use crate::{DynamicsSpec, ParamOverride};
use serde_spanned::Spanned;
use std::collections::{HashMap, HashSet};

/// Relative tolerance of the symmetry check: copies whose placement or geometry differ by more
/// than this (times the template's length scale for lengths, times 2π for angles) are not
/// symmetric. Geometry that is symmetric by construction agrees to rounding (1e-16 relative);
/// a perturbation that matters to a rank decision is far larger.
pub const SYMMETRY_TOLERANCE: f64 = 1e-12;

/// What [`load_cyclic`] found.
#[derive(Debug, Clone)]
pub enum CyclicLoad {
    /// The file is a cyclically symmetric ring: its template.
    Symmetric(Box<CyclicRing>),
    /// It is not (or not provably).
    NotSymmetric {
        /// Whether the file has a `cyclic = true` module at all (a ring whose symmetry is
        /// broken, rather than a file that is no ring).
        ring: bool,
        /// Why, naming the module, copy and joint where it can.
        why: String,
    },
}

/// A ring of N copies of one module with the cyclic symmetry C_N: copy 1 and the rotation that
/// carries copy k to copy k + 1.
#[derive(Debug, Clone)]
pub struct CyclicRing {
    /// Copy 1's own joints (ids `J#1`), then copy 1's link joints to copy 2 (`L#1`): the
    /// template. Its bodies are copy 1's and the copy-2 bodies its link joints name; its inputs
    /// and points are left out (the rank decision needs neither), its ground is copy 1's body
    /// of the ground's template body (the ring is analysed free-floating, so which copy does
    /// not matter).
    pub template: Mechanism,
    /// The module's id.
    pub module: String,
    /// N, the number of copies.
    pub copies: usize,
    /// How many of the template's joints (the first ones) are copy 1's own; the rest are its
    /// link joints.
    pub own_joints: usize,
    /// For every body of the template: its template body (an index into `template_bodies`)
    /// and the copy it belongs to relative to copy 1 (0: copy 1, 1: copy 2).
    pub body_copy: Vec<(usize, usize)>,
    /// The module's body names (copy 1's `L1#1` is `L1`), in the template's order.
    pub template_bodies: Vec<String>,
    /// The symmetry S: rotation by `step_angle` about the unit `axis` through `center`
    /// (`axis` None: S is the identity).
    pub axis: Option<[f64; 3]>,
    /// A point on the symmetry axis (world, m).
    pub center: [f64; 3],
    /// α, the angle from copy k to copy k + 1 (rad); N·α ≡ 0 (mod 2π).
    pub step_angle: f64,
}

impl CyclicRing {
    /// Bodies of the whole ring.
    pub fn bodies(&self) -> usize {
        self.copies * self.template_bodies.len()
    }

    /// Joints of the whole ring.
    pub fn joints(&self) -> usize {
        self.copies * self.template.joints.len()
    }

    /// Joint freedoms of the whole ring.
    pub fn freedoms(&self) -> usize {
        self.copies * self.template.freedoms()
    }

    /// Independent loops of the whole ring (connected: joints − bodies + 1).
    pub fn loops(&self) -> usize {
        (self.joints() + 1).saturating_sub(self.bodies())
    }

    /// The Grübler–Kutzbach count of the whole ring.
    pub fn gruebler_kutzbach(&self) -> i64 {
        6 * (self.bodies() as i64 - 1 - self.joints() as i64) + self.freedoms() as i64
    }

    /// The template's joint ids.
    pub fn joint_ids(&self) -> impl ExactSizeIterator<Item = JointId> + use<> {
        self.template.joint_ids()
    }
}

/// Load `source` as a cyclically symmetric ring, if it is one (see the module docs). Errors
/// are the file's errors in what this reads (params, the module's count, placement and joints);
/// everything else that is not a symmetric ring is `NotSymmetric`, and the general load reports
/// its errors.
pub fn load_cyclic(source: &Source, overrides: &[ParamOverride]) -> Result<CyclicLoad> {
    let raw = raw::parse(&source.text).map_err(toml_error)?;
    let ring = raw
        .module
        .iter()
        .any(|m| m.get_ref().cyclic.as_ref().is_some_and(|c| *c.get_ref()));
    let not = |why: String| Ok(CyclicLoad::NotSymmetric { ring, why });
    let [module] = raw.module.as_slice() else {
        return not(format!(
            "the file has {} modules, not one cyclic module",
            raw.module.len()
        ));
    };
    let m = module.get_ref();
    let id = m.id.as_ref().map_or("module", |s| s.get_ref().as_str());
    if !m.cyclic.as_ref().is_some_and(|c| *c.get_ref()) {
        return not(format!("module `{id}` is not cyclic"));
    }
    if !m.shared.is_empty() {
        return not(format!("module `{id}` has shared bodies"));
    }
    if !raw.joint.is_empty() {
        return not(format!(
            "the file has {} top-level joints besides module `{id}`",
            raw.joint.len()
        ));
    }
    let name = required(&raw.name, "name", "the top of the file", "name = \"ring\"")?;
    let ground = required(
        &raw.ground,
        "ground",
        "the top of the file",
        "ground = \"L1#1\"",
    )?;
    let mut b = Builder::new(source);
    b.resolve_params(&raw.params, overrides)?;
    let (id, n, _) = b.module_count(module)?;
    if n < 3 {
        return not(format!(
            "module `{id}` has {n} copies (the ring needs 3 or more)"
        ));
    }
    let exprs = PlacementExprs::parse(&b, m, id, module.span())?;
    let (axis, center, step_angle) = match b.placement_symmetry(&exprs, id, n)? {
        Ok(symmetry) => symmetry,
        Err(why) => return not(why),
    };
    let placements = [exprs.of(&b, id, 1, n)?, exprs.of(&b, id, 2, n)?];
    let own_joints = b.expand_template(m, n, &placements)?;
    if let Some(why) = b.check_copies(m, id, n)? {
        return not(why);
    }
    let Some((template_bodies, body_copy)) = template_bodies(&b.bodies) else {
        return not(format!(
            "a link joint of module `{id}` names a body of copy 2 that copy 1's own joints do not"
        ));
    };
    if let Some(why) = copy_disconnected(&b, own_joints, &body_copy, template_bodies.len()) {
        return not(format!("module `{id}`: {why}"));
    }
    let within = |qualified: &str| -> bool {
        qualified.rsplit_once('#').is_some_and(|(base, k)| {
            k.parse::<usize>().is_ok_and(|k| (1..=n).contains(&k))
                && template_bodies.iter().any(|t| t == base)
        })
    };
    if let Some(why) = unresolved(&raw, &b, &template_bodies, n) {
        return not(why);
    }
    let Some(ground_template) = ground
        .get_ref()
        .rsplit_once('#')
        .filter(|_| within(ground.get_ref()))
        .and_then(|(base, _)| b.body_index.get(&format!("{base}#1")).copied())
    else {
        return not(format!(
            "the ground `{}` is not a body of the ring",
            ground.get_ref()
        ));
    };
    let template = Mechanism {
        name: name.get_ref().clone(),
        file: source.name.clone(),
        ground: ground_template,
        bodies: std::mem::take(&mut b.bodies),
        joints: std::mem::take(&mut b.joints),
        points: Vec::new(),
        inputs: Vec::new(),
        params: std::mem::take(&mut b.params),
        structure: None,
        dynamics: DynamicsSpec::default(),
    };
    Ok(CyclicLoad::Symmetric(Box::new(CyclicRing {
        template,
        module: id.to_string(),
        copies: n,
        own_joints,
        body_copy,
        template_bodies,
        axis,
        center,
        step_angle,
    })))
}

/// What the general load would resolve and this one cannot vouch for, if anything: an input
/// that is no joint of some copy, a point (top-level or in the module) on no body of the ring.
/// The general path then reports it with its span.
fn unresolved(
    raw: &raw::RawFile,
    b: &Builder,
    template_bodies: &[String],
    n: usize,
) -> Option<String> {
    let copy_of = |name: &str| -> Option<(String, usize)> {
        let (base, k) = name.rsplit_once('#')?;
        let k = k.parse::<usize>().ok().filter(|k| (1..=n).contains(k))?;
        Some((base.to_string(), k))
    };
    let template_joints: HashSet<String> = b
        .joints
        .iter()
        .filter_map(|j| j.id.strip_suffix("#1").map(str::to_string))
        .collect();
    let inputs = raw.input.iter().flat_map(|i| i.get_ref().joints.get_ref());
    for input in inputs {
        if !copy_of(input.get_ref()).is_some_and(|(base, _)| template_joints.contains(&base)) {
            return Some(format!(
                "input `{}` is not a joint of the ring",
                input.get_ref()
            ));
        }
    }
    let is_body = |name: &str| template_bodies.iter().any(|t| t == name);
    for p in &raw.point {
        let body = p.get_ref().body.as_ref().map(|s| s.get_ref().as_str());
        if !body
            .and_then(copy_of)
            .is_some_and(|(base, _)| is_body(&base))
        {
            return Some(format!(
                "a point is on `{}`, no body of the ring",
                body.unwrap_or("")
            ));
        }
    }
    let module_points = raw.module.iter().flat_map(|m| &m.get_ref().point);
    for p in module_points {
        let body = p.get_ref().body.as_ref().map(|s| s.get_ref().as_str());
        if !body.is_some_and(is_body) {
            return Some(format!(
                "a module point is on `{}`, no body of the module",
                body.unwrap_or("")
            ));
        }
    }
    None
}

/// The module's body names and, for every template body id, (template index, copy shift):
/// None when a `#2` body is not also a `#1` body.
fn template_bodies(bodies: &[String]) -> Option<(Vec<String>, Vec<BodyCopy>)> {
    let mut names: Vec<String> = Vec::new();
    let mut index: HashMap<&str, usize> = HashMap::new();
    for body in bodies {
        if let Some(base) = body.strip_suffix("#1") {
            index.insert(base, names.len());
            names.push(base.to_string());
        }
    }
    let mut body_copy = Vec::with_capacity(bodies.len());
    for body in bodies {
        let (base, k) = body.rsplit_once('#')?;
        let shift = match k {
            "1" => 0,
            "2" => 1,
            _ => return None,
        };
        body_copy.push((*index.get(base)?, shift));
    }
    Some((names, body_copy))
}

/// Why copy 1's own joints do not join all its bodies, if they do not (the elimination of the
/// body twists inside a copy, and the count of six rigid motions, need a connected copy).
fn copy_disconnected(
    b: &Builder,
    own_joints: usize,
    body_copy: &[(usize, usize)],
    template_bodies: usize,
) -> Option<String> {
    let mut parent: Vec<usize> = (0..template_bodies).collect();
    fn find(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for j in &b.joints[..own_joints] {
        let [x, y] = j.bodies.map(|body: BodyId| body_copy[body.index()].0);
        let (rx, ry) = (find(&mut parent, x), find(&mut parent, y));
        parent[rx] = ry;
    }
    let root = find(&mut parent, 0);
    let apart = (0..template_bodies)
        .filter(|&i| find(&mut parent, i) != root)
        .count();
    (apart > 0).then(|| {
        format!("{apart} bodies of a copy are joined to the rest only through other copies")
    })
}

/// A template body's (template index, copy relative to copy 1).
type BodyCopy = (usize, usize);

/// The symmetry S of a ring: the unit rotation axis (None: the identity), a point on it, α.
type Symmetry = (Option<[f64; 3]>, [f64; 3], f64);

/// The joint fields whose values must agree between copies.
struct JointExprs {
    id: String,
    at: Option<Vec3Expr>,
    axes: Vec<Vec3Expr>,
    pitch: Option<Expr>,
    when: Option<Expr>,
}

impl Builder<'_> {
    /// The symmetry of the placements: Ok((axis, centre, α)) when copy k is placed by the
    /// rotation θ_1 + (k − 1)·α about one axis through one centre, without translation, and
    /// N·α ≡ 0 (mod 2π); Err(why not) otherwise.
    fn placement_symmetry(
        &self,
        exprs: &PlacementExprs,
        id: &str,
        n: usize,
    ) -> Result<std::result::Result<Symmetry, String>> {
        let tau = std::f64::consts::TAU;
        let first = exprs.numeric(self, id, 1, n)?;
        let second = exprs.numeric(self, id, 2, n)?;
        let alpha = second.angle - first.angle;
        let scale = 1.0 + norm3(first.center);
        let varies = exprs.depends_on_k();
        for k in 1..=n {
            let p = if varies || k <= 2 {
                exprs.numeric(self, id, k, n)?
            } else {
                first
            };
            if let Some(why) = differs(&first, &p, alpha, k, scale) {
                return Ok(Err(format!("module `{id}`: copy {k} {why}")));
            }
            if !varies && k >= 2 {
                break;
            }
        }
        let closure = n as f64 * alpha;
        let closure = closure - tau * (closure / tau).round();
        if closure.abs() > SYMMETRY_TOLERANCE * (tau + n as f64 * alpha.abs()) {
            return Ok(Err(format!(
                "module `{id}`: N·α = {n}·{alpha:e} rad does not close the ring (off by {closure:.3e} rad)"
            )));
        }
        Ok(Ok((first.axis, first.center, alpha)))
    }

    /// Copy 1's own joints and its link joints to copy 2, as the full expansion makes them;
    /// returns how many are its own.
    fn expand_template(
        &mut self,
        m: &RawModule,
        n: usize,
        placements: &[Placement; 2],
    ) -> Result<usize> {
        let shared = HashSet::new();
        let naming = |link: bool| Naming {
            copy: Some(CopyNaming {
                k: 1,
                n,
                shared: &shared,
                link,
            }),
        };
        let locals = Some(Locals { k: 1, n });
        for j in &m.joint {
            self.add_joint(j, &naming(false), locals, &placements[0], None)?;
        }
        let own = self.joints.len();
        for j in &m.link {
            self.add_joint(
                j,
                &naming(true),
                locals,
                &placements[0],
                Some(&placements[1]),
            )?;
        }
        Ok(own)
    }

    /// Why some copy's joints differ from copy 1's (unplaced, so equal means symmetric once the
    /// placements are): only the expressions that name `k` can differ, and only those are
    /// evaluated for every copy.
    fn check_copies(&self, m: &RawModule, id: &str, n: usize) -> Result<Option<String>> {
        let tables = m.joint.iter().chain(&m.link);
        let mut varying = Vec::new();
        for t in tables {
            let e = self.joint_exprs(t)?;
            let any = e.at.iter().flatten().chain(e.axes.iter().flatten());
            if any.chain(&e.pitch).chain(&e.when).any(names_k) {
                varying.push(e);
            }
        }
        if varying.is_empty() {
            return Ok(None);
        }
        let scale = self
            .joints
            .iter()
            .flat_map(|j| self.eval3(&j.at, None).unwrap_or([0.0; 3]))
            .fold(1e-300f64, |a, x| a.max(x.abs()));
        for e in &varying {
            let one = self.joint_values(e, 1, n)?;
            for k in 2..=n {
                let other = self.joint_values(e, k, n)?;
                if let Some(what) = one.differs(&other, scale) {
                    return Ok(Some(format!(
                        "module `{id}`: joint `{}` of copy {k} is not copy 1's placed ({what})",
                        e.id
                    )));
                }
            }
        }
        Ok(None)
    }

    fn joint_exprs(&self, t: &Spanned<RawJoint>) -> Result<JointExprs> {
        let j = t.get_ref();
        let mut axes = Vec::new();
        if let Some(a) = &j.axis {
            axes.push(self.expr3(a, "axis")?);
        }
        if let Some(list) = &j.axes {
            for a in list.get_ref() {
                axes.push(self.expr3(a, "axes")?);
            }
        }
        Ok(JointExprs {
            id: j
                .id
                .as_ref()
                .map_or_else(String::new, |s| s.get_ref().clone()),
            at: j.at.as_ref().map(|v| self.expr3(v, "at")).transpose()?,
            axes,
            pitch: j.pitch.as_ref().map(|p| self.expr(p)).transpose()?,
            when: j.when.as_ref().map(|w| self.expr(w)).transpose()?,
        })
    }

    fn joint_values(&self, e: &JointExprs, k: usize, n: usize) -> Result<JointValues> {
        let locals = Some(Locals { k, n });
        Ok(JointValues {
            at: e.at.as_ref().map(|a| self.eval3(a, locals)).transpose()?,
            axes: (e.axes.iter())
                .map(|a| self.eval3(a, locals).map(unit))
                .collect::<Result<_>>()?,
            pitch: e.pitch.as_ref().map(|p| self.eval(p, locals)).transpose()?,
            present: e
                .when
                .as_ref()
                .map(|w| self.eval(w, locals).map(|v| v != 0.0))
                .transpose()?,
        })
    }
}

/// One copy's joint values, unplaced.
struct JointValues {
    at: Option<[f64; 3]>,
    axes: Vec<[f64; 3]>,
    pitch: Option<f64>,
    present: Option<bool>,
}

impl JointValues {
    fn differs(&self, other: &JointValues, scale: f64) -> Option<String> {
        if self.present != other.present {
            return Some("`when` differs".to_string());
        }
        if let (Some(a), Some(b)) = (self.at, other.at) {
            let d = dist(a, b);
            if d > SYMMETRY_TOLERANCE * scale {
                return Some(format!("`at` differs by {d:.3e} m"));
            }
        }
        for (a, b) in self.axes.iter().zip(&other.axes) {
            let d = dist(*a, *b);
            if d > SYMMETRY_TOLERANCE {
                return Some(format!("the axis direction differs by {d:.3e}"));
            }
        }
        if let (Some(a), Some(b)) = (self.pitch, other.pitch)
            && (a - b).abs() > SYMMETRY_TOLERANCE * scale
        {
            return Some(format!("`pitch` differs by {:.3e} m/rad", (a - b).abs()));
        }
        None
    }
}

/// Why copy k's placement is not copy 1's turned by (k − 1)·α, if it is not.
fn differs(
    first: &NumericPlacement,
    p: &NumericPlacement,
    alpha: f64,
    k: usize,
    scale: f64,
) -> Option<String> {
    let tau = std::f64::consts::TAU;
    if norm3(p.translation) > SYMMETRY_TOLERANCE * scale {
        return Some(format!(
            "is translated by {:.3e} m (a ring's copies are only rotated)",
            norm3(p.translation)
        ));
    }
    let (a1, ak) = match (first.axis, p.axis) {
        (None, None) => return None,
        (Some(a1), Some(ak)) => (a1, ak),
        _ => return Some("has no rotation axis where copy 1 has one".to_string()),
    };
    if dist(a1, ak) > SYMMETRY_TOLERANCE {
        return Some("turns about another axis direction than copy 1".to_string());
    }
    let off = sub(p.center, first.center);
    if norm3(cross(off, a1)) > SYMMETRY_TOLERANCE * scale {
        return Some("turns about another axis line than copy 1".to_string());
    }
    let expected = first.angle + (k - 1) as f64 * alpha;
    let d = p.angle - expected;
    let d = d - tau * (d / tau).round();
    let size = tau + p.angle.abs() + expected.abs();
    (d.abs() > SYMMETRY_TOLERANCE * size).then(|| {
        format!(
            "is turned by {:.6e} rad, not (k − 1)·α = {expected:.6e} rad",
            p.angle
        )
    })
}

fn unit(v: [f64; 3]) -> [f64; 3] {
    let l = norm3(v);
    if l > 0.0 { v.map(|x| x / l) } else { v }
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn norm3(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    norm3(sub(a, b))
}
