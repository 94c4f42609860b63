//! The kinematic model of a mechanism: its freedoms (joint variables), each loop as the ordered
//! list of exponential factors whose product is the identity, and the spanning tree that
//! places every body.
//!
//! Product of exponentials: a joint with unit screws ξ₁…ξₙ (world frame, reference
//! configuration) moves `bodies[1]` relative to `bodies[0]` by exp(q₁ξ₁)…exp(qₙξₙ). A loop
//! traverses joints with and against that sense; traversing against it inverts the product,
//! which reverses the order of the factors and negates them. The same ordering decides the
//! pairs in the Lie-bracket acceleration terms.

use crate::error::KinematicsError;
use nalgebra::Vector3;
use screwkit_graph::equations::freedom_labels;
use screwkit_graph::{BodyId, FreedomId, JointId, Mechanism, Topology};
use screwkit_screw::{Scalar, Transform, Twist};

/// One joint variable.
#[derive(Debug, Clone)]
pub struct Freedom {
    /// Its joint.
    pub joint: JointId,
    /// Which of the joint's freedoms (0 for one-freedom joints).
    pub index: usize,
    /// `id`, or `id.1`, `id.2`, … for multi-freedom joints.
    pub label: String,
}

/// One factor exp(sign · q_f · ξ_f) of a loop product or a tree path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Factor {
    /// Index of the freedom.
    pub freedom: usize,
    /// +1 or −1: the direction the loop or path crosses the joint.
    pub sign: f64,
}

/// What is fixed about a mechanism while it moves: freedoms, loops, tree, and points.
#[derive(Debug, Clone)]
pub struct KinematicModel {
    /// The mechanism's name.
    pub name: String,
    /// Every joint variable, joints in file order.
    pub freedoms: Vec<Freedom>,
    /// First freedom of each joint.
    pub offsets: Vec<usize>,
    /// Joint ids, in file order.
    pub joint_ids: Vec<String>,
    /// Each joint's two bodies (first, second).
    pub joint_bodies: Vec<[BodyId; 2]>,
    /// Body names, in file order.
    pub body_names: Vec<String>,
    /// The ground body.
    pub ground: BodyId,
    /// Each loop's factors in product order.
    pub loops: Vec<Vec<Factor>>,
    /// Bodies in breadth-first order from the ground (ground first).
    pub tree_order: Vec<BodyId>,
    /// For each body its tree joint and parent body (`None` for the ground).
    pub parent: Vec<Option<(JointId, BodyId)>>,
    /// Named point ids, in file order.
    pub point_ids: Vec<String>,
    /// The body each point is on.
    pub point_body: Vec<BodyId>,
    /// Centre and length scale for conditioning (see `crate::constraint`).
    pub center: Vector3<f64>,
    /// m: the linear rows are divided by it.
    pub length_scale: f64,
}

/// The geometry that depends on the params, in scalar `T` (dual numbers for sensitivities).
#[derive(Debug, Clone)]
pub struct Geometry<T: Scalar> {
    /// Unit screw of every freedom at the reference configuration (world frame).
    pub screws: Vec<Twist<T>>,
    /// Every named point at the reference configuration (world frame).
    pub points: Vec<Vector3<T>>,
}

impl KinematicModel {
    /// The model of `m` with the spanning tree and cycle basis of `topology`.
    pub fn new(m: &Mechanism, topology: &Topology) -> Result<Self, KinematicsError> {
        let mut freedoms = Vec::with_capacity(m.freedoms());
        let offsets = m.freedom_offsets();
        for j in m.joint_ids() {
            for (index, label) in freedom_labels(m, j).into_iter().enumerate() {
                freedoms.push(Freedom {
                    joint: j,
                    index,
                    label,
                });
            }
        }
        let model_loops = loop_factors(m, topology);
        let mut tree_order = vec![m.ground];
        let mut children: Vec<Vec<BodyId>> = vec![Vec::new(); m.bodies.len()];
        for (b, p) in m.body_ids().zip(&topology.parent) {
            if let Some((_, parent)) = p {
                children[parent.index()].push(b);
            }
        }
        let mut i = 0;
        while i < tree_order.len() {
            let b = tree_order[i];
            tree_order.extend(children[b.index()].iter().copied());
            i += 1;
        }
        let params = m.param_values_f64();
        let joint_points = m.joint_positions::<f64>(&params)?;
        let (center, length_scale) = crate::constraint::conditioning(&joint_points);
        Ok(Self {
            name: m.name.clone(),
            freedoms,
            offsets,
            joint_ids: m.joints.iter().map(|j| j.id.clone()).collect(),
            joint_bodies: m.joints.iter().map(|j| j.bodies).collect(),
            body_names: m.bodies.clone(),
            ground: m.ground,
            loops: model_loops,
            tree_order,
            parent: topology.parent.clone(),
            point_ids: m.points.iter().map(|p| p.id.clone()).collect(),
            point_body: m.points.iter().map(|p| p.body).collect(),
            center,
            length_scale,
        })
    }

    /// How many joint variables.
    pub fn freedom_count(&self) -> usize {
        self.freedoms.len()
    }

    /// The freedoms of a joint.
    pub fn joint_freedoms(&self, joint: JointId) -> std::ops::Range<usize> {
        let start = self.offsets[joint.index()];
        let end = self
            .offsets
            .get(joint.index() + 1)
            .copied()
            .unwrap_or(self.freedoms.len());
        start..end
    }

    /// The factors that carry body `from` across `joint` to its other body.
    pub fn crossing(&self, joint: JointId, from: BodyId) -> Vec<Factor> {
        let sign = if self.joint_bodies[joint.index()][0] == from {
            1.0
        } else {
            -1.0
        };
        let range = self.joint_freedoms(joint);
        let mut f: Vec<Factor> = range.map(|freedom| Factor { freedom, sign }).collect();
        if sign < 0.0 {
            f.reverse();
        }
        f
    }

    /// Index of a freedom by its label (`O2`, `S.2`).
    pub fn freedom_index(&self, label: &str) -> Option<FreedomId> {
        self.freedoms
            .iter()
            .position(|f| f.label == label)
            .map(FreedomId::new)
    }

    /// The joint ids in order.
    pub fn joint_ids(&self) -> impl ExactSizeIterator<Item = JointId> + use<> {
        (0..self.joint_ids.len()).map(JointId::new)
    }
}

/// Every loop's factors, in loop order: [`KinematicModel::loops`] without the rest of the
/// model (the rank decision needs only these).
pub(crate) fn loop_factors(m: &Mechanism, topology: &Topology) -> Vec<Vec<Factor>> {
    let offsets = m.freedom_offsets();
    topology
        .loops
        .iter()
        .map(|l| {
            l.terms
                .iter()
                .flat_map(|t| joint_factors(m, &offsets, t.joint, f64::from(t.sign)))
                .collect()
        })
        .collect()
}

fn joint_factors(m: &Mechanism, offsets: &[usize], joint: JointId, sign: f64) -> Vec<Factor> {
    let n = m.joints[joint].kind.freedoms();
    let mut f: Vec<Factor> = (0..n)
        .map(|i| Factor {
            freedom: offsets[joint.index()] + i,
            sign,
        })
        .collect();
    if sign < 0.0 {
        f.reverse();
    }
    f
}

impl<T: Scalar> Geometry<T> {
    /// Evaluate the geometry of a mechanism at param values `params` (in params order).
    pub fn new(m: &Mechanism, params: &[T]) -> Result<Self, KinematicsError> {
        let screws = m.joint_twists::<T>(params)?.into_iter().flatten().collect();
        let points = m.point_positions::<T>(params)?;
        Ok(Self { screws, points })
    }
}

/// exp(sign · q · ξ) for one factor.
pub fn factor_transform<T: Scalar>(geo: &Geometry<T>, q: &[T], f: Factor) -> Transform<T> {
    geo.screws[f.freedom]
        .scale(q[f.freedom] * T::cst(f.sign))
        .exp()
}

/// The displacement of every body from its reference pose, E_b(q), by walking the tree.
pub fn body_poses<T: Scalar>(
    model: &KinematicModel,
    geo: &Geometry<T>,
    q: &[T],
) -> Vec<Transform<T>> {
    let mut poses = vec![Transform::identity(); model.body_names.len()];
    for &b in &model.tree_order[1..] {
        let (joint, parent) =
            model.parent[b.index()].expect("non-ground bodies have a tree parent");
        let mut g = poses[parent.index()];
        for f in model.crossing(joint, parent) {
            g = g.compose(&factor_transform(geo, q, f));
        }
        poses[b.index()] = g;
    }
    poses
}

/// Every freedom's current unit screw in the world frame: S_f = Ad(E_a · Π_{g<f} exp(q_g ξ_g)) ξ_f
/// with `a` the joint's first body and g the joint's earlier freedoms.
pub fn world_screws<T: Scalar>(
    model: &KinematicModel,
    geo: &Geometry<T>,
    poses: &[Transform<T>],
    q: &[T],
) -> Vec<Twist<T>> {
    let mut out = Vec::with_capacity(model.freedoms.len());
    for (j, bodies) in model.joint_ids().zip(&model.joint_bodies) {
        let mut g = poses[bodies[0].index()];
        for f in model.joint_freedoms(j) {
            out.push(g.act_twist(&geo.screws[f]));
            g = g.compose(&geo.screws[f].scale(q[f]).exp());
        }
    }
    out
}
