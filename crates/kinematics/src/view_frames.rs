//! The frames of a report's 3D view: the mechanism drawn as its bars ([`crate::bodies`], the
//! one geometry of the structure, the glTF export and the view) at a sequence of
//! configurations — a generic report's input sweep, the TSDAM deployment. Computed here from
//! body poses ([`crate::model::body_poses`]); the report crate only serialises it.
//!
//! The bodies' sites become **vertices**: a body's sites are its own, and the two sites a
//! joint puts on its two bodies are one vertex when they stay together (within 1e-6 of the
//! mechanism's size) in every frame — a revolute or spherical joint's point, not a slider's.
//! Each body lists its vertices and its segments ([`crate::bodies::Body::segments`]) between
//! them; each frame holds every vertex's position and the values of the quantities that label
//! it (an input's value, a time).

use crate::bodies::Bodies;
use nalgebra::Vector3;
use screwkit_graph::{Anchor, BodyId, JointId, Mechanism};
use screwkit_screw::Transform;

/// Most frames a view keeps (a sweep of 2 × 60 steps every other one).
pub const MAX_FRAMES: usize = 61;
/// Most coordinates a view keeps over all its frames (three per vertex per frame): fewer
/// frames for a large mechanism, and no view above it for one frame.
pub const MAX_COORDINATES: usize = 300_000;
/// Relative tolerance (of the mechanism's size) under which a joint's two sites are one vertex.
pub const VERTEX_TOLERANCE: f64 = 1e-6;

/// A body as the view draws it.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewBody {
    /// The body's name.
    pub name: String,
    /// Its vertices (indices into [`ViewFrames::vertex_names`]), one per site.
    pub vertices: Vec<usize>,
    /// Its segments, as pairs of vertex indices.
    pub segments: Vec<[usize; 2]>,
}

/// A quantity that labels the frames, e.g. the driven input (rad) or the time (s).
#[derive(Debug, Clone, PartialEq)]
pub struct ViewQuantity {
    /// Its name.
    pub name: String,
    /// SI unit symbol, or `deg` for an angle given in degrees.
    pub unit: String,
}

/// One configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewFrame {
    /// The value of each of [`ViewFrames::quantities`].
    pub values: Vec<f64>,
    /// Every vertex's position (m).
    pub positions: Vec<Vector3<f64>>,
}

/// The bars of a mechanism at a sequence of configurations.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewFrames {
    /// Every body drawn.
    pub bodies: Vec<ViewBody>,
    /// The ground body (index into `bodies`), when it is drawn in the world frame.
    pub ground: Option<BodyId>,
    /// Each vertex's name: the joints and points at it.
    pub vertex_names: Vec<String>,
    /// What labels each frame.
    pub quantities: Vec<ViewQuantity>,
    /// The configurations, in order.
    pub frames: Vec<ViewFrame>,
    /// The diagonal of the box around every vertex of every frame (m).
    pub size: f64,
}

/// Indices of at most `max` of `n` samples, evenly strided from the first, the last always
/// among them (the stride is the smallest that fits).
pub fn pick(n: usize, max: usize) -> Vec<usize> {
    if n == 0 || max == 0 {
        return Vec::new();
    }
    if max == 1 || n == 1 {
        return vec![0];
    }
    let stride = (n - 1).div_ceil(max - 1).max(1);
    let mut out: Vec<usize> = (0..n).step_by(stride).collect();
    if out.last() != Some(&(n - 1)) {
        if out.len() == max {
            out.pop();
        }
        out.push(n - 1);
    }
    out
}

fn anchor_name(m: &Mechanism, a: &Anchor) -> String {
    match *a {
        Anchor::Joint(j) => m.joints.get(j.index()).map(|x| x.id.clone()),
        Anchor::Point(p) => m.points.get(p).map(|x| x.id.clone()),
    }
    .unwrap_or_default()
}

fn find(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

impl ViewFrames {
    /// The view of `m` (whose bodies are `bodies`, [`Bodies::new`]) in the configurations
    /// `frames`: each the quantities' values and every body's pose (in the order of
    /// [`Bodies::bodies`]; identity is the reference configuration). Frames beyond what
    /// [`MAX_FRAMES`] and [`MAX_COORDINATES`] allow are thinned by [`pick`]; `None` when there
    /// is no frame, a frame's pose count is not the body count, or one frame alone is too
    /// large.
    pub fn new(
        m: &Mechanism,
        bodies: &Bodies,
        ground: Option<BodyId>,
        quantities: Vec<ViewQuantity>,
        frames: &[(Vec<f64>, Vec<Transform<f64>>)],
    ) -> Option<Self> {
        let nb = bodies.bodies.len();
        if frames.is_empty() || frames.iter().any(|(_, p)| p.len() != nb) {
            return None;
        }
        // Global site ids: body by body.
        let mut offset = Vec::with_capacity(nb + 1);
        offset.push(0);
        for b in &bodies.bodies {
            offset.push(offset.last().copied().unwrap_or(0) + b.sites.len());
        }
        let sites = offset[nb];
        if sites == 0 {
            return None;
        }
        let posed: Vec<Vec<Vector3<f64>>> = frames
            .iter()
            .map(|(_, poses)| bodies.posed(poses).into_iter().flatten().collect())
            .collect();
        let (mut lo, mut hi) = (
            Vector3::repeat(f64::INFINITY),
            Vector3::repeat(f64::NEG_INFINITY),
        );
        for p in posed.iter().flatten() {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        let size = (hi - lo).norm();
        if !size.is_finite() {
            return None;
        }
        let tol = VERTEX_TOLERANCE * size;
        // A joint's two sites are one vertex when they stay together in every frame.
        let mut parent: Vec<usize> = (0..sites).collect();
        for (j, joint) in m.joints.iter().enumerate() {
            let [a, b] = joint.bodies.map(BodyId::index);
            if a == b || a >= nb || b >= nb {
                continue;
            }
            let (Some(sa), Some(sb)) = (
                bodies.bodies[a].site(Anchor::Joint(JointId::new(j))),
                bodies.bodies[b].site(Anchor::Joint(JointId::new(j))),
            ) else {
                continue;
            };
            let (ga, gb) = (offset[a] + sa, offset[b] + sb);
            if posed.iter().all(|f| (f[ga] - f[gb]).norm() <= tol) {
                let (ra, rb) = (find(&mut parent, ga), find(&mut parent, gb));
                if ra != rb {
                    parent[ra.max(rb)] = ra.min(rb);
                }
            }
        }
        // Vertices in order of their first site; each named by the anchors at it.
        let mut vertex_of_root = vec![usize::MAX; sites];
        let mut vertex_site: Vec<usize> = Vec::new();
        let mut names: Vec<Vec<String>> = Vec::new();
        let mut site_vertex = vec![0usize; sites];
        for (b, body) in bodies.bodies.iter().enumerate() {
            for (i, anchor) in body.anchors.iter().enumerate() {
                let g = offset[b] + body.site_of[i];
                let r = find(&mut parent, g);
                if vertex_of_root[r] == usize::MAX {
                    vertex_of_root[r] = vertex_site.len();
                    vertex_site.push(g);
                    names.push(Vec::new());
                }
                let v = vertex_of_root[r];
                site_vertex[g] = v;
                let name = anchor_name(m, anchor);
                if !names[v].contains(&name) {
                    names[v].push(name);
                }
            }
        }
        let vertices = vertex_site.len();
        let per_frame = 3 * vertices;
        if per_frame > MAX_COORDINATES {
            return None;
        }
        let keep = pick(frames.len(), MAX_FRAMES.min(MAX_COORDINATES / per_frame));
        let view_bodies = bodies
            .bodies
            .iter()
            .enumerate()
            .map(|(b, body)| ViewBody {
                name: body.name.clone(),
                vertices: (0..body.sites.len())
                    .map(|s| site_vertex[offset[b] + s])
                    .collect(),
                segments: body
                    .segments()
                    .into_iter()
                    .map(|[s, t]| [site_vertex[offset[b] + s], site_vertex[offset[b] + t]])
                    .collect(),
            })
            .collect();
        Some(Self {
            bodies: view_bodies,
            ground: ground.filter(|g| g.index() < nb),
            vertex_names: names.into_iter().map(|n| n.join(", ")).collect(),
            quantities,
            frames: keep
                .into_iter()
                .map(|k| ViewFrame {
                    values: frames[k].0.clone(),
                    positions: vertex_site.iter().map(|&g| posed[k][g]).collect(),
                })
                .collect(),
            size,
        })
    }

    /// The view of `m` in its reference configuration alone (no quantity).
    pub fn reference(m: &Mechanism, bodies: &Bodies) -> Option<Self> {
        let identity = vec![Transform::identity(); bodies.bodies.len()];
        Self::new(
            m,
            bodies,
            Some(m.ground),
            Vec::new(),
            &[(Vec::new(), identity)],
        )
    }
}

#[cfg(test)]
mod tests {
    use super::pick;

    #[test]
    fn pick_strides_and_keeps_the_ends() {
        assert_eq!(pick(0, 5), Vec::<usize>::new());
        assert_eq!(pick(1, 5), vec![0]);
        assert_eq!(pick(4, 1), vec![0]);
        assert_eq!(pick(5, 10), vec![0, 1, 2, 3, 4]);
        assert_eq!(pick(121, 61), (0..=120).step_by(2).collect::<Vec<_>>());
        assert_eq!(pick(107, 61), (0..=106).step_by(2).collect::<Vec<_>>());
        // 10 samples into 4: stride 3 reaches the last exactly.
        assert_eq!(pick(10, 4), vec![0, 3, 6, 9]);
        // 11 into 4: stride 4 misses the last, which is appended.
        assert_eq!(pick(11, 4), vec![0, 4, 8, 10]);
        for n in 1..200 {
            for max in 1..70 {
                let p = pick(n, max);
                assert!(p.len() <= max && !p.is_empty(), "{n} {max}");
                assert_eq!(p[0], 0);
                if max > 1 {
                    assert_eq!(*p.last().unwrap(), n - 1, "{n} {max}");
                }
                assert!(p.windows(2).all(|w| w[0] < w[1]));
            }
        }
    }
}
