//! The structure a mechanism becomes: its bodies' members as frame elements, its joints as
//! links that release the joints' freedoms at the analysed configuration, the ground's anchors
//! supported (contract: docs/graph-format.md, "Structure").
//!
//! **Nodes.** One node per body at each of its sites (anchors at one place,
//! [`screwkit_kinematics::bodies`]), placed in the solved configuration. Members are split into
//! `elements` equal elements. A rigid body ties its sites to its first one by links without
//! releases; in a body with listed members, a site on no member is tied rigidly to the nearest
//! site on one (a rigid bracket).
//!
//! **Joints.** A joint is a link between its two bodies' nodes at its site whose released
//! motions are the joint's freedoms at the configuration (the world screws of its freedoms,
//! carried to the node: translation v + ω × p, rotation ω); a latched joint releases nothing.
//! The ground body's sites hold all six freedoms, so what reaches the ground through a joint is
//! what the joint does not release.
//!
//! **Why a forest.** A link makes one node follow one other, so the links (joints and rigid
//! ties) must form a forest in which every supported node is a root. Loops of the mechanism are
//! closed by members, which are elastic; a loop made only of joints and rigid bodies (no member
//! on it) cannot be written with links and is refused, naming the joint that closes it.

use crate::element::BeamTheory;
use crate::error::StructureError;
use crate::material::Material;
use crate::model::{ALL, Element, ElementId, LinkId, LoadCase, Model, NodeId};
use crate::section::Section;
use nalgebra::Vector3;
use screwkit_graph::structure::{At, BeamSpec, MaterialSpec, SectionSpec, StructureSpec};
use screwkit_graph::{Anchor, BodyId, ErrorKind, GraphError, JointId, Mechanism};
use screwkit_kinematics::bodies::{Bodies, Shape};
use screwkit_kinematics::model::{body_poses, world_screws};
use screwkit_kinematics::{Kinematics, KinematicsError};

/// Why a mechanism's structural model could not be built.
#[derive(Debug, thiserror::Error)]
pub enum BuildError {
    /// The `[structure]` table asks for something impossible: an input error with a span.
    #[error(transparent)]
    Input(#[from] GraphError),
    /// The configuration (body poses, joint screws) could not be solved.
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// The model built is invalid (a section, material, element or link).
    #[error(transparent)]
    Structure(#[from] StructureError),
}

/// What a link stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinkRole {
    /// The joint with this index (file order): its released motions are the joint's freedoms.
    Joint(JointId),
    /// A rigid tie inside this body.
    Rigid(BodyId),
}

/// The model with the names a user reads results by.
#[derive(Debug, Clone)]
pub struct MechanismStructure {
    /// The structural model, in world axes at the solved configuration.
    pub model: Model,
    /// Every anchor (joints in file order, then points) with its id and the node reported for
    /// it: for a joint, the node of its first body.
    pub anchors: Vec<(Anchor, String, NodeId)>,
    /// Every (body, anchor) with its node: a joint appears once for each of its two bodies.
    pub body_anchors: Vec<(BodyId, Anchor, NodeId)>,
    /// The body of each element.
    pub element_body: Vec<BodyId>,
    /// What each link stands for.
    pub link_role: Vec<LinkRole>,
    /// Names of the rigid bodies.
    pub rigid_bodies: Vec<String>,
    /// Names of all bodies, by body index.
    pub body_names: Vec<String>,
    /// Ids of all joints, by joint index (file order).
    pub joint_ids: Vec<String>,
}

impl MechanismStructure {
    /// The joint ids that move in a mechanism motion (largest share first, each once).
    pub fn joints_in(&self, motion: &crate::error::Motion) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for (f, _) in &motion.freedoms {
            if let crate::error::Freedom::Link { link, .. } = f
                && let LinkRole::Joint(j) = self.link_role[link.0]
            {
                let id = &self.joint_ids[j];
                if !out.contains(id) {
                    out.push(id.clone());
                }
            }
        }
        out
    }

    /// The id of an anchor.
    pub fn anchor_id(&self, a: Anchor) -> &str {
        &self.anchors.iter().find(|x| x.0 == a).expect("anchor").1
    }

    /// The node reported for an anchor (for a joint, the node of its first body).
    pub fn node_of(&self, anchor: Anchor) -> NodeId {
        self.anchors
            .iter()
            .find(|a| a.0 == anchor)
            .map(|a| a.2)
            .expect("every anchor has a node")
    }
}

pub(crate) fn material(m: &At<MaterialSpec>) -> Result<Material, BuildError> {
    let r = match &m.value {
        MaterialSpec::Named(n) => Material::named(n),
        MaterialSpec::Values { e, nu, rho } => Material::new(*e, *nu, *rho),
    };
    r.map_err(|e| {
        spanned(
            e,
            &m.span,
            "material",
            "write a built-in name or `{ E = 71.7e9, nu = 0.33, rho = 2810 }`",
        )
    })
}

pub(crate) fn section(s: &At<SectionSpec>) -> Result<Section, BuildError> {
    let r = match s.value {
        SectionSpec::Tube { outer, wall } => Section::tube(outer, wall),
        SectionSpec::Solid { diameter } => Section::solid(diameter),
        SectionSpec::Generic {
            area,
            iy,
            iz,
            j,
            shear_coefficient,
            outer_fibre,
        } => (|| {
            let mut g = Section::generic(area, iy, iz, j)?;
            if let Some(k) = shear_coefficient {
                g = g.with_shear_coefficient(k)?;
            }
            if let Some(c) = outer_fibre {
                g = g.with_outer_fibre(c)?;
            }
            Ok(g)
        })(),
    };
    r.map_err(|e| {
        spanned(
            e,
            &s.span,
            "section",
            "check the section's sizes and their units",
        )
    })
}

/// A structure error about a value of the file becomes an input error at its span.
fn spanned(
    e: StructureError,
    span: &Option<std::ops::Range<usize>>,
    label: &str,
    help: &str,
) -> BuildError {
    let mut g = GraphError::new(ErrorKind::BadValue, e.to_string()).help(help);
    if let Some(s) = span {
        g = g.at(s.clone(), label);
    }
    BuildError::Input(g)
}

/// Union–find over nodes, for the forest of links.
struct Forest(Vec<usize>);

impl Forest {
    fn find(&mut self, mut i: usize) -> usize {
        while self.0[i] != i {
            self.0[i] = self.0[self.0[i]];
            i = self.0[i];
        }
        i
    }
    fn union(&mut self, a: usize, b: usize) -> bool {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra == rb {
            return false;
        }
        self.0[ra] = rb;
        true
    }
}

/// Build the structure of `m` in the configuration `q` of `k` (joint values from the
/// reference, as `solve` reaches them) with the table `spec`.
pub fn build(
    m: &Mechanism,
    k: &Kinematics,
    q: &[f64],
    spec: &StructureSpec,
) -> Result<MechanismStructure, BuildError> {
    let bodies = Bodies::new(m, &spec.members)?;
    let poses = body_poses(&k.model, &k.geometry, q);
    let screws = world_screws(&k.model, &k.geometry, &poses, q);
    let sites = bodies.posed(&poses);
    let mut model = Model::new();
    let theory = match spec.beam {
        BeamSpec::Timoshenko => BeamTheory::Timoshenko,
        BeamSpec::EulerBernoulli => BeamTheory::EulerBernoulli,
    };
    let mat = material(&spec.material)?;

    // Nodes: one per body per site.
    let node: Vec<Vec<NodeId>> = sites
        .iter()
        .map(|s| s.iter().map(|p| model.add_node(*p)).collect())
        .collect();
    // The held body: the table's `mount`, else the mechanism's ground.
    let ground = spec.mount.unwrap_or(m.ground).index();
    let mut fixed: Vec<(NodeId, [bool; 6])> = node[ground].iter().map(|&n| (n, ALL)).collect();

    // Members.
    let mut element_body = Vec::new();
    let mut ties: Vec<(NodeId, NodeId, usize)> = Vec::new(); // master, slave, body
    for (b, body) in bodies.bodies.iter().enumerate() {
        if b == ground {
            continue;
        }
        match &body.shape {
            Shape::Point => {}
            Shape::Rigid => {
                for s in 1..body.sites.len() {
                    ties.push((node[b][0], node[b][s], b));
                }
            }
            Shape::Members { members, .. } => {
                for (i, [s, t]) in members.iter().enumerate() {
                    let own = spec
                        .members
                        .iter()
                        .filter(|x| x.body.index() == b)
                        .find(|x| {
                            let ends = [body.site(x.between[0]), body.site(x.between[1])];
                            ends == [Some(*s), Some(*t)]
                        })
                        .and_then(|x| x.section.as_ref());
                    let sec = section(own.unwrap_or_else(|| spec.section_of(BodyId::new(b))))?;
                    let template = Element {
                        nodes: [node[b][*s], node[b][*t]],
                        section: sec,
                        material: mat,
                        theory,
                        reference: None,
                    };
                    let before = model.elements.len();
                    model
                        .add_member(node[b][*s], node[b][*t], spec.elements, &template)
                        .map_err(|e| {
                            StructureError::Model(format!(
                                "member {} of body `{}`: {e}",
                                i + 1,
                                body.name
                            ))
                        })?;
                    element_body.extend(std::iter::repeat_n(
                        BodyId::new(b),
                        model.elements.len() - before,
                    ));
                }
                // Sites on no member: a rigid bracket to the nearest site on one.
                let on: Vec<usize> = members.iter().flatten().copied().collect();
                for s in 0..body.sites.len() {
                    if on.contains(&s) {
                        continue;
                    }
                    let nearest = on.iter().copied().min_by(|&x, &y| {
                        let d = |t: usize| (sites[b][t] - sites[b][s]).norm();
                        d(x).total_cmp(&d(y))
                    });
                    if let Some(t) = nearest {
                        ties.push((node[b][t], node[b][s], b));
                    } else if s > 0 {
                        ties.push((node[b][0], node[b][s], b));
                    }
                }
            }
        }
    }

    // Links: joints and rigid ties, as edges of a forest rooted at the supported nodes.
    struct Edge {
        a: NodeId,
        b: NodeId,
        released: Vec<[f64; 6]>,
        role: LinkRole,
    }
    let mut edges: Vec<Edge> = ties
        .into_iter()
        .map(|(a, b, body)| Edge {
            a,
            b,
            released: Vec::new(),
            role: LinkRole::Rigid(BodyId::new(body)),
        })
        .collect();
    // Per joint, once: `latched` lists every joint of a ring latched "all" (50,000 of them).
    let mut latched = vec![false; m.joints.len()];
    for &j in &spec.latched {
        if let Some(l) = latched.get_mut(j.index()) {
            *l = true;
        }
    }
    for (j, joint) in m.joints.iter().enumerate() {
        let [ba, bb] = joint.bodies.map(|b| b.index());
        let site = |b: usize| {
            bodies.bodies[b]
                .site(Anchor::Joint(JointId::new(j)))
                .expect("a joint is an anchor of its bodies")
        };
        let (na, nb) = (node[ba][site(ba)], node[bb][site(bb)]);
        let released = if latched[j] {
            Vec::new()
        } else {
            let p = model.nodes[na.0];
            k.model
                .joint_freedoms(JointId::new(j))
                .map(|f| {
                    let s = &screws[f];
                    let v = s.v + s.w.cross(&p);
                    [v.x, v.y, v.z, s.w.x, s.w.y, s.w.z]
                })
                .collect()
        };
        edges.push(Edge {
            a: na,
            b: nb,
            released,
            role: LinkRole::Joint(JointId::new(j)),
        });
    }

    // Anchors and the node each is reported at.
    let mut anchors = Vec::new();
    for (j, joint) in m.joints.iter().enumerate() {
        let b = joint.bodies[0];
        let s = bodies.bodies[b]
            .site(Anchor::Joint(JointId::new(j)))
            .expect("on its body");
        anchors.push((Anchor::Joint(JointId::new(j)), joint.id.clone(), node[b][s]));
    }
    for (p, point) in m.points.iter().enumerate() {
        let s = bodies.bodies[point.body]
            .site(Anchor::Point(p))
            .expect("on its body");
        anchors.push((Anchor::Point(p), point.id.clone(), node[point.body][s]));
    }
    let mut body_anchors = Vec::new();
    for (b, body) in bodies.bodies.iter().enumerate() {
        for (i, a) in body.anchors.iter().enumerate() {
            body_anchors.push((BodyId::new(b), *a, node[b][body.site_of[i]]));
        }
    }
    let mut node_of_anchor = std::collections::HashMap::new();
    for x in &anchors {
        node_of_anchor.entry(x.0).or_insert(x.2);
    }
    let anchor_node = |a: Anchor| *node_of_anchor.get(&a).expect("anchor");
    for s in &spec.supports {
        let n = anchor_node(s.at);
        if !fixed.iter().any(|(x, _)| *x == n) {
            fixed.push((n, s.fix));
        } else if let Some((_, f)) = fixed.iter_mut().find(|(x, _)| *x == n) {
            f.iter_mut().zip(s.fix).for_each(|(a, b)| *a |= b);
        }
    }

    // The forest: supported nodes share one root set, so a chain of links between two of them
    // is a cycle too.
    let nn = model.nodes.len();
    let mut forest = Forest((0..=nn).collect());
    for (n, _) in &fixed {
        forest.union(n.0, nn);
    }
    let mut adjacency: Vec<Vec<usize>> = vec![Vec::new(); nn];
    for (e, edge) in edges.iter().enumerate() {
        if !forest.union(edge.a.0, edge.b.0) {
            let what = match edge.role {
                LinkRole::Joint(j) => format!("joint `{}`", m.joints[j].id),
                LinkRole::Rigid(b) => format!("rigid body `{}`", m.bodies[b]),
            };
            let supported =
                fixed.iter().any(|(n, _)| *n == edge.a) && fixed.iter().any(|(n, _)| *n == edge.b);
            return Err(BuildError::Input(
                GraphError::new(
                    ErrorKind::BadValue,
                    format!(
                        "{}: {what} closes a loop of joints and rigid bodies with no member on it{}",
                        m.file,
                        if supported { " (or joins two supported anchors directly)" } else { "" }
                    ),
                )
                .help(
                    "a loop must pass through at least one elastic member: list [[structure.member]]s for one rigid body on the loop, or move the support",
                ),
            ));
        }
        adjacency[edge.a.0].push(e);
        adjacency[edge.b.0].push(e);
    }
    // Orient from the roots: supported nodes first, then any node of each remaining tree.
    let mut seen = vec![false; nn];
    let mut order: Vec<usize> = fixed.iter().map(|(n, _)| n.0).collect();
    order.extend(0..nn);
    let mut link_role = Vec::new();
    let mut pending: Vec<(usize, usize, bool)> = Vec::new(); // edge, slave, slave is edge.b
    for root in order {
        if seen[root] {
            continue;
        }
        seen[root] = true;
        let mut stack = vec![root];
        while let Some(u) = stack.pop() {
            for &e in &adjacency[u] {
                let edge = &edges[e];
                let v = if edge.a.0 == u { edge.b.0 } else { edge.a.0 };
                if seen[v] {
                    continue;
                }
                seen[v] = true;
                pending.push((e, v, edge.b.0 == v));
                stack.push(v);
            }
        }
    }
    for (e, slave, forward) in pending {
        let edge = &edges[e];
        let master = if forward { edge.a } else { edge.b };
        model.add_link(master, NodeId(slave), edge.released.clone())?;
        link_role.push(edge.role);
    }
    for (n, f) in &fixed {
        model.support(*n, *f)?;
    }

    // Load cases, in the order first named.
    for name in spec.case_names() {
        let mut case = LoadCase::new(name.clone());
        for l in spec.loads.iter().filter(|l| l.case == name) {
            if let Some(a) = l.at {
                case.nodal.push(crate::model::NodalLoad {
                    node: anchor_node(a),
                    force: Vector3::from(l.force),
                    moment: Vector3::from(l.moment),
                });
            }
            if let Some(acc) = l.acceleration {
                let a = Vector3::from(acc);
                case.acceleration = Some(case.acceleration.unwrap_or_else(Vector3::zeros) + a);
            }
        }
        model.add_case(case)?;
    }

    Ok(MechanismStructure {
        model,
        anchors,
        body_anchors,
        element_body,
        link_role,
        rigid_bodies: bodies.rigid().into_iter().map(String::from).collect(),
        body_names: m.bodies.clone(),
        joint_ids: m.joints.iter().map(|j| j.id.clone()).collect(),
    })
}

/// The element ids of a body.
pub fn elements_of(s: &MechanismStructure, body: BodyId) -> Vec<ElementId> {
    s.element_body
        .iter()
        .enumerate()
        .filter(|(_, b)| **b == body)
        .map(|(i, _)| ElementId(i))
        .collect()
}

/// The link of a joint, if it has one.
pub fn link_of(s: &MechanismStructure, joint: JointId) -> Option<LinkId> {
    s.link_role
        .iter()
        .position(|r| *r == LinkRole::Joint(joint))
        .map(LinkId)
}
