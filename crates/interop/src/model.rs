//! What the readers build, format-neutral: bodies, joints in world coordinates at the reference
//! configuration, welds, points and inputs — and the graph file it becomes.
//!
//! Welds (URDF `fixed` joints, MJCF bodies without joints and `<weld>` equalities, `fixed`
//! closures) make their bodies one body: the graph format has no joint without freedoms yet,
//! and one body is exactly what a weld is. The merged body keeps the name of the body nearest
//! the ground (the tree depth), earlier in the file on a tie; the ground always keeps its own.

use crate::error::{ImportError, ImportErrorKind as Kind, Result};
use nalgebra::Vector3;
use screwkit_graph::JointKind;
use screwkit_graph::build::MAX_GRAPH_ELEMENTS;
use std::collections::HashSet;
use std::fmt::Write as _;

/// A joint of the graph to be written, its geometry in world coordinates at the reference.
#[derive(Debug, Clone)]
pub struct Joint {
    pub id: String,
    pub kind: JointKind,
    pub bodies: [usize; 2],
    pub at: Vector3<f64>,
    /// Unit axis (revolute, prismatic, helical, cylindrical).
    pub axis: Option<Vector3<f64>>,
    /// The two axes of a universal joint.
    pub axes: Option<[Vector3<f64>; 2]>,
    pub pitch: Option<f64>,
}

impl Joint {
    /// A joint of one axis (revolute, prismatic) or none (spherical).
    pub fn new(
        id: String,
        kind: JointKind,
        bodies: [usize; 2],
        at: Vector3<f64>,
        axis: Option<Vector3<f64>>,
    ) -> Self {
        Joint {
            id,
            kind,
            bodies,
            at,
            axis,
            axes: None,
            pitch: None,
        }
    }
}

#[derive(Debug, Clone)]
struct Body {
    name: String,
    depth: usize,
    /// Union-find parent (itself when a representative).
    merged_into: usize,
}

/// Unique names in one namespace: `want` if free, else `want~2`, `want~3`, … (the suffix the
/// MJCF writer uses). Names the graph format would read otherwise are adjusted: an empty one
/// becomes `unnamed`, and a leading `next:` (a module-link prefix) gets a `_` before it.
#[derive(Debug, Default)]
pub struct Names {
    used: HashSet<String>,
}

impl Names {
    pub fn contains(&self, name: &str) -> bool {
        self.used.contains(name)
    }

    pub fn claim(&mut self, want: &str) -> String {
        let base = if want.trim().is_empty() {
            "unnamed".to_string()
        } else if want.starts_with("next:") {
            format!("_{want}")
        } else {
            want.to_string()
        };
        if self.used.insert(base.clone()) {
            return base;
        }
        let mut i = 2usize;
        loop {
            let candidate = format!("{base}~{i}");
            if self.used.insert(candidate.clone()) {
                return candidate;
            }
            i += 1;
        }
    }
}

/// The model being read.
#[derive(Debug)]
pub struct Builder {
    name: String,
    /// "URDF" or "MJCF", for the header comment.
    format: &'static str,
    bodies: Vec<Body>,
    body_names: Names,
    pub joint_ids: Names,
    pub point_ids: Names,
    joints: Vec<Joint>,
    points: Vec<(String, usize, Vector3<f64>)>,
    inputs: Vec<String>,
    notes: Vec<String>,
}

/// The import: the graph file's text and what the reader reports beside it (welds merged,
/// elements left out and why).
#[derive(Debug, Clone)]
pub struct Imported {
    /// The graph file (TOML) that [`screwkit_graph::load`] reads.
    pub toml: String,
    /// What the import merged or left out, one sentence each.
    pub notes: Vec<String>,
}

impl Builder {
    /// A model whose ground body (index 0) is `ground`.
    pub fn new(name: &str, format: &'static str, ground: &str) -> Self {
        let mut b = Builder {
            name: name.to_string(),
            format,
            bodies: Vec::new(),
            body_names: Names::default(),
            joint_ids: Names::default(),
            point_ids: Names::default(),
            joints: Vec::new(),
            points: Vec::new(),
            inputs: Vec::new(),
            notes: Vec::new(),
        };
        b.body(ground, 0);
        b
    }

    /// A new body at tree depth `depth`; returns its index. The name is made unique.
    pub fn body(&mut self, name: &str, depth: usize) -> usize {
        let name = self.body_names.claim(name);
        let i = self.bodies.len();
        self.bodies.push(Body {
            name,
            depth,
            merged_into: i,
        });
        i
    }

    pub fn body_name(&self, b: usize) -> &str {
        &self.bodies[b].name
    }

    pub fn joint(&mut self, j: Joint) {
        self.joints.push(j);
    }

    pub fn point(&mut self, id: String, body: usize, at: Vector3<f64>) {
        self.points.push((id, body, at));
    }

    pub fn input(&mut self, joint_id: String) {
        if !self.inputs.contains(&joint_id) {
            self.inputs.push(joint_id);
        }
    }

    pub fn note(&mut self, note: impl Into<String>) {
        self.notes.push(note.into());
    }

    fn find(&mut self, mut b: usize) -> usize {
        while self.bodies[b].merged_into != b {
            let up = self.bodies[b].merged_into;
            // Path halving keeps long chains of welds (a URDF of 10 000 fixed links) linear.
            self.bodies[b].merged_into = self.bodies[up].merged_into;
            b = up;
        }
        b
    }

    /// Make bodies `a` and `b` one body.
    pub fn weld(&mut self, a: usize, b: usize) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra == rb {
            return;
        }
        let key = |r: usize, s: &Self| (r != 0, s.bodies[r].depth, r);
        let (keep, gone) = if key(ra, self) <= key(rb, self) {
            (ra, rb)
        } else {
            (rb, ra)
        };
        self.bodies[gone].merged_into = keep;
    }

    /// The graph file. Refuses a model in which nothing moves and one beyond the graph crate's
    /// size limit.
    pub fn finish(mut self, file: &str) -> Result<Imported> {
        let reps: Vec<usize> = (0..self.bodies.len()).map(|b| self.find(b)).collect();
        let mut merged: Vec<Vec<usize>> = vec![Vec::new(); self.bodies.len()];
        for (b, &r) in reps.iter().enumerate() {
            if r != b {
                merged[r].push(b);
            }
        }
        for (r, gone) in merged.iter().enumerate().filter(|(_, g)| !g.is_empty()) {
            let names: Vec<&str> = gone.iter().map(|&b| self.bodies[b].name.as_str()).collect();
            self.notes.push(format!(
                "welded into body `{}`: {}",
                self.bodies[r].name,
                names.join(", ")
            ));
        }
        let mut kept = Vec::with_capacity(self.joints.len());
        for j in std::mem::take(&mut self.joints) {
            let [a, b] = [reps[j.bodies[0]], reps[j.bodies[1]]];
            if a == b {
                self.notes.push(format!(
                    "joint `{}` left out: welds make its two bodies one (`{}`), so it cannot move",
                    j.id, self.bodies[a].name
                ));
                continue;
            }
            kept.push(Joint {
                bodies: [a, b],
                ..j
            });
        }
        if kept.is_empty() {
            return Err(ImportError::new(
                Kind::NoJoints,
                "nothing moves: the model has no joint screwkit can use",
            )
            .help("screwkit analyses mechanisms: give the model at least one revolute, prismatic or spherical joint"));
        }
        // Finite numbers compose to an infinite one only beyond about 1e308: refuse it here
        // rather than write a graph file the loader refuses.
        let finite = |v: &Vector3<f64>| v.iter().all(|x| x.is_finite());
        let bad = kept
            .iter()
            .find(|j| !finite(&j.at) || !j.axis.as_ref().is_none_or(finite))
            .map(|j| format!("joint `{}`", j.id))
            .or_else(|| {
                self.points
                    .iter()
                    .find(|p| !finite(&p.2))
                    .map(|p| format!("point `{}`", p.0))
            });
        if let Some(what) = bad {
            return Err(ImportError::new(
                Kind::BadValue,
                format!("{what} is not at a finite place: the poses overflow"),
            )
            .help("the model's positions compose beyond the largest number: rescale it"));
        }
        let elements = kept.len() + self.points.len();
        if elements > MAX_GRAPH_ELEMENTS {
            return Err(ImportError::new(
                Kind::TooLarge,
                format!(
                    "the model is too large: {elements} joints and points, more than \
                     {MAX_GRAPH_ELEMENTS}"
                ),
            )
            .help("split the model"));
        }
        let mut inputs = Vec::new();
        for i in std::mem::take(&mut self.inputs) {
            if kept.iter().any(|j| j.id == i) {
                inputs.push(i);
            } else {
                self.notes
                    .push(format!("input `{i}` left out: it is no joint that moves"));
            }
        }
        let mut out = String::new();
        let _ = writeln!(
            out,
            "# Imported by `screwkit import` from {} ({}). Geometry in world coordinates at the \
             reference\n# configuration (every joint value zero); joint ids are the model's joint \
             names.",
            comment(file),
            self.format
        );
        for n in &self.notes {
            let _ = writeln!(out, "# note: {}", comment(n));
        }
        let _ = writeln!(out, "name = {}", string(&self.name));
        let _ = writeln!(out, "ground = {}", string(&self.bodies[reps[0]].name));
        for j in &kept {
            let _ = write!(
                out,
                "\n[[joint]]\nid = {}\nkind = \"{}\"\nbodies = [{}, {}]\nat = {}\n",
                string(&j.id),
                j.kind.name(),
                string(&self.bodies[j.bodies[0]].name),
                string(&self.bodies[j.bodies[1]].name),
                vec3(&j.at)
            );
            if let Some(a) = &j.axis {
                let _ = writeln!(out, "axis = {}", vec3(a));
            }
            if let Some([a, b]) = &j.axes {
                let _ = writeln!(out, "axes = [{}, {}]", vec3(a), vec3(b));
            }
            if let Some(p) = j.pitch {
                let _ = writeln!(out, "pitch = {}", num(p));
            }
        }
        for (id, body, at) in &self.points {
            let _ = write!(
                out,
                "\n[[point]]\nid = {}\nbody = {}\nat = {}\n",
                string(id),
                string(&self.bodies[reps[*body]].name),
                vec3(at)
            );
        }
        if !inputs.is_empty() {
            let list: Vec<String> = inputs.iter().map(|i| string(i)).collect();
            let _ = write!(out, "\n[input]\njoints = [{}]\n", list.join(", "));
        }
        Ok(Imported {
            toml: out,
            notes: self.notes,
        })
    }
}

/// A TOML basic string, escaped by the toml crate (quotes, backslashes, control characters).
fn string(s: &str) -> String {
    toml::Value::String(s.to_string()).to_string()
}

/// Text for a `#` comment: one line.
fn comment(s: &str) -> String {
    s.chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect()
}

/// A number as TOML: Rust's shortest text that reads back to the same `f64` (`{:?}` keeps the
/// `.0` of whole numbers and switches to an exponent for very large and small ones, both TOML).
/// Negative zero is written as 0.
fn num(x: f64) -> String {
    if x == 0.0 {
        "0".to_string()
    } else {
        format!("{x:?}")
    }
}

fn vec3(v: &Vector3<f64>) -> String {
    format!("[{}, {}, {}]", num(v.x), num(v.y), num(v.z))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_back_exactly() {
        for x in [0.1, 1.0, -2.5e-12, 1e300, 0.1 + 0.2, -0.0] {
            let v: toml::Value = toml::from_str(&format!("x = {}", num(x))).unwrap();
            let back = v["x"].as_float().or(v["x"].as_integer().map(|i| i as f64));
            assert_eq!(back, Some(if x == 0.0 { 0.0 } else { x }), "{x}");
        }
    }

    #[test]
    fn names_are_unique_and_readable_as_graph_names() {
        let mut n = Names::default();
        assert_eq!(n.claim("a"), "a");
        assert_eq!(n.claim("a"), "a~2");
        assert_eq!(n.claim(""), "unnamed");
        assert_eq!(n.claim("next:b"), "_next:b");
    }

    #[test]
    fn welds_keep_the_body_nearest_the_ground() {
        let mut b = Builder::new("m", "URDF", "base");
        let l1 = b.body("l1", 1);
        let l2 = b.body("l2", 2);
        let l3 = b.body("l3", 3);
        b.weld(l3, l2);
        b.weld(l2, l1);
        b.joint(Joint::new(
            "J".into(),
            JointKind::Revolute,
            [0, l3],
            Vector3::zeros(),
            Some(Vector3::z()),
        ));
        b.joint(Joint::new(
            "K".into(),
            JointKind::Revolute,
            [l1, l2],
            Vector3::zeros(),
            Some(Vector3::z()),
        ));
        let out = b.finish("f").unwrap();
        assert!(
            out.toml.contains("bodies = [\"base\", \"l1\"]"),
            "{}",
            out.toml
        );
        assert!(!out.toml.contains("id = \"K\""));
        assert!(out.notes.iter().any(|n| n.contains("joint `K` left out")));
    }
}
