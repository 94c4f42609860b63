//! Geometry of bodies: each body's anchors and the straight members between them, placed in
//! any configuration. One module for every consumer — the structure (frame members), and the
//! glTF export and 3D view (bars to draw) — so a body looks the same in all of them.
//!
//! It lives here, in kinematics, because placing a body needs its solved pose
//! ([`crate::model::body_poses`]) and every consumer already sits above kinematics; it reads
//! the `[structure]` table's explicit members from the graph crate, below.
//!
//! **Anchors** of a body are the `at` points of the joints that touch it (file order), then
//! the named points on it. Anchors at one place (within 1e-9 of the mechanism's size, the
//! diagonal of the box around all anchors: a body's own size is no scale for a hub whose
//! anchors differ by roundoff) form one **site**: a bar ends there once. **Members**, by the contract (docs/graph-format.md,
//! "Structure"): the `[[structure.member]]`s listed for the body if any; else two sites give
//! one member; three or more sites on one line give members between neighbours along it; any
//! other body is **rigid** (its anchors move as one); a body with one site is a **point**.

use crate::error::KinematicsError;
use nalgebra::Vector3;
use screwkit_graph::structure::MemberSpec;
use screwkit_graph::{Anchor, JointId, Mechanism};
use screwkit_screw::Transform;

/// Relative tolerance (of the mechanism's size) for coincident sites and for collinearity.
pub const GEOMETRY_TOLERANCE: f64 = 1e-9;

/// How a body is built.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// All anchors at one site.
    Point,
    /// Members between sites (indices into [`Body::sites`]), and whether they were listed in
    /// the file (`true`) or follow from the geometry.
    Members {
        /// Pairs of sites.
        members: Vec<[usize; 2]>,
        /// Listed in the file (`true`) or following from the geometry.
        listed: bool,
    },
    /// Three or more sites not on one line and no member listed.
    Rigid,
}

#[derive(Debug, Clone)]
/// One body: its anchors grouped into sites, and how it is drawn and built.
pub struct Body {
    /// The body's name.
    pub name: String,
    /// Its anchors: the `at` points of the joints that touch it (file order), then its named points.
    pub anchors: Vec<Anchor>,
    /// Each anchor's position in the reference configuration (world frame).
    pub reference: Vec<Vector3<f64>>,
    /// The site of each anchor.
    pub site_of: Vec<usize>,
    /// Each site's first anchor (index into `anchors`).
    pub sites: Vec<usize>,
    /// How it is built from its sites.
    pub shape: Shape,
}

impl Body {
    /// The site of an anchor, if the anchor is on this body.
    pub fn site(&self, a: Anchor) -> Option<usize> {
        self.anchors
            .iter()
            .position(|x| *x == a)
            .map(|i| self.site_of[i])
    }

    /// Each site's position when the body has pose `g`.
    pub fn site_positions(&self, g: &Transform<f64>) -> Vec<Vector3<f64>> {
        self.sites
            .iter()
            .map(|&a| g.transform_point(&self.reference[a]))
            .collect()
    }

    /// The straight segments that draw the body, as pairs of site indices: its members; for a
    /// rigid body a segment between every two of its sites; none for a point. The glTF export
    /// and the report's 3D view draw these.
    pub fn segments(&self) -> Vec<[usize; 2]> {
        match &self.shape {
            Shape::Point => Vec::new(),
            Shape::Members { members, .. } => members.clone(),
            Shape::Rigid => {
                let n = self.sites.len();
                (0..n)
                    .flat_map(|i| (i + 1..n).map(move |j| [i, j]))
                    .collect()
            }
        }
    }

    /// The body's size: the largest distance between two of its sites (reference).
    pub fn size(&self) -> f64 {
        let p: Vec<&Vector3<f64>> = self.sites.iter().map(|&a| &self.reference[a]).collect();
        let mut s: f64 = 0.0;
        for i in 0..p.len() {
            for j in i + 1..p.len() {
                s = s.max((p[i] - p[j]).norm());
            }
        }
        s
    }
}

/// Every body's anchors and members, in the order of [`Mechanism::bodies`].
#[derive(Debug, Clone)]
pub struct Bodies {
    /// One per body.
    pub bodies: Vec<Body>,
}

impl Bodies {
    /// The bodies of `m` at its params, with `members` the `[[structure.member]]`s (empty for
    /// the geometric rules alone).
    pub fn new(m: &Mechanism, members: &[MemberSpec]) -> Result<Self, KinematicsError> {
        let params = m.param_values_f64();
        let joints = m.joint_positions::<f64>(&params)?;
        let points = m.point_positions::<f64>(&params)?;
        let mut anchors: Vec<Vec<Anchor>> = vec![Vec::new(); m.bodies.len()];
        for (j, joint) in m.joints.iter().enumerate() {
            for &b in &joint.bodies {
                anchors[b].push(Anchor::Joint(JointId::new(j)));
            }
        }
        for (p, point) in m.points.iter().enumerate() {
            anchors[point.body].push(Anchor::Point(p));
        }
        let position = |a: &Anchor| match *a {
            Anchor::Joint(j) => joints[j],
            Anchor::Point(p) => points[p],
        };
        let (mut lo, mut hi) = (
            Vector3::repeat(f64::INFINITY),
            Vector3::repeat(f64::NEG_INFINITY),
        );
        for p in joints.iter().chain(&points) {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        let size = if joints.is_empty() {
            0.0
        } else {
            (hi - lo).norm()
        };
        let tol = (GEOMETRY_TOLERANCE * size).max(f64::MIN_POSITIVE);
        let bodies = anchors
            .into_iter()
            .enumerate()
            .map(|(b, anchors)| {
                let reference: Vec<Vector3<f64>> = anchors.iter().map(position).collect();
                let listed: Vec<[Anchor; 2]> = members
                    .iter()
                    .filter(|s| s.body.index() == b)
                    .map(|s| s.between)
                    .collect();
                build_body(m.bodies[b].clone(), anchors, reference, &listed, tol)
            })
            .collect();
        Ok(Bodies { bodies })
    }

    /// Every body's site positions in the configuration with body poses `poses`
    /// ([`crate::model::body_poses`]).
    pub fn posed(&self, poses: &[Transform<f64>]) -> Vec<Vec<Vector3<f64>>> {
        self.bodies
            .iter()
            .zip(poses)
            .map(|(b, g)| b.site_positions(g))
            .collect()
    }

    /// The bodies that are rigid, by name.
    pub fn rigid(&self) -> Vec<&str> {
        self.bodies
            .iter()
            .filter(|b| b.shape == Shape::Rigid)
            .map(|b| b.name.as_str())
            .collect()
    }
}

fn build_body(
    name: String,
    anchors: Vec<Anchor>,
    reference: Vec<Vector3<f64>>,
    listed: &[[Anchor; 2]],
    tol: f64,
) -> Body {
    let mut sites: Vec<usize> = Vec::new();
    let site_of: Vec<usize> = (0..anchors.len())
        .map(|i| {
            match sites
                .iter()
                .position(|&s| (reference[s] - reference[i]).norm() <= tol)
            {
                Some(s) => s,
                None => {
                    sites.push(i);
                    sites.len() - 1
                }
            }
        })
        .collect();
    let site = |a: &Anchor| {
        site_of[anchors
            .iter()
            .position(|x| x == a)
            .expect("checked on body")]
    };
    let shape = if !listed.is_empty() {
        let mut members: Vec<[usize; 2]> = Vec::new();
        for [a, b] in listed {
            let (s, t) = (site(a), site(b));
            // A member between coincident anchors has no length: the site is one node already.
            if s != t && !members.contains(&[s, t]) && !members.contains(&[t, s]) {
                members.push([s, t]);
            }
        }
        Shape::Members {
            members,
            listed: true,
        }
    } else {
        match sites.len() {
            0 | 1 => Shape::Point,
            2 => Shape::Members {
                members: vec![[0, 1]],
                listed: false,
            },
            _ => match along_a_line(
                &sites.iter().map(|&s| reference[s]).collect::<Vec<_>>(),
                tol,
            ) {
                Some(order) => Shape::Members {
                    members: order.windows(2).map(|w| [w[0], w[1]]).collect(),
                    listed: false,
                },
                None => Shape::Rigid,
            },
        }
    };
    Body {
        name,
        anchors,
        reference,
        site_of,
        sites,
        shape,
    }
}

/// The sites in order along their common line, or `None` when they are not on one line.
fn along_a_line(p: &[Vector3<f64>], tol: f64) -> Option<Vec<usize>> {
    // The line through the two sites farthest apart: every other site must lie on it.
    let (mut a, mut b, mut far) = (0, 0, 0.0);
    for i in 0..p.len() {
        for j in i + 1..p.len() {
            let d = (p[i] - p[j]).norm();
            if d > far {
                (a, b, far) = (i, j, d);
            }
        }
    }
    let dir = (p[b] - p[a]) / far;
    let mut t: Vec<(f64, usize)> = Vec::with_capacity(p.len());
    for (i, x) in p.iter().enumerate() {
        let r = x - p[a];
        let along = r.dot(&dir);
        if (r - dir * along).norm() > tol {
            return None;
        }
        t.push((along, i));
    }
    t.sort_by(|x, y| x.0.total_cmp(&y.0));
    Some(t.into_iter().map(|(_, i)| i).collect())
}
