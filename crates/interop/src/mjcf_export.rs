//! Writing MJCF: a mechanism as a MuJoCo model (`screwkit export --mjcf`), with the bodies'
//! mass properties when the graph file has them (for MuJoCo's inverse dynamics, `mj_inverse`),
//! else small uniform masses that only make the model steppable.

use nalgebra::{Matrix3, Vector3};
use screwkit_graph::{JointId, JointKind};
use screwkit_kinematics::{Kinematics, MassModel};
use std::collections::HashSet;
use std::fmt::Write as _;

/// Mass of every exported body (kg) when the file has no mass properties. The export is then
/// kinematic: MuJoCo needs a positive mass and inertia on every moving body, and these are
/// small and uniform so that no body dominates.
const BODY_MASS: f64 = 0.1;

/// With mass properties, the mass (kg) and inertia (kg m²) of a body that has none (and of the
/// chords' closure bodies): MuJoCo refuses a moving body without mass, and this one changes
/// an inverse dynamics by a negligible amount.
const NEGLIGIBLE_MASS: f64 = 1e-9;
const NEGLIGIBLE_INERTIA: f64 = 1e-12;

/// Half the distance between a revolute chord's two `connect` points, as a multiple of the
/// bodies' mean arm (the mean distance from a body origin to its joints): long enough that the
/// pair pins the axis well, short enough to stay near the joint.
const REVOLUTE_ARM: f64 = 0.5;

/// The natural frequency (Hz) the input servos are tuned for.
const SERVO_HZ: f64 = 50.0;

/// The time step written into `<option>` (s).
const TIME_STEP: f64 = 1e-3;

/// The welds' `solref` time constant (s): stiff, at MuJoCo's stable minimum of twice the step.
const WELD_TIMECONST: f64 = 2.0 * TIME_STEP;

/// The welds' impedance (`solimp` d0 = d_width): nearly hard. MuJoCo lets a fraction 1 − d of a
/// soft constraint's violating acceleration through, so a servo on a light tree joint that
/// drives a heavy closed chain tears default welds (d ≈ 0.9) visibly open.
const WELD_IMPEDANCE: f64 = 0.99999;

/// The armature (drive inertia) of an input joint, as a multiple of the inertia estimate of its
/// servo: it keeps the servo's unconstrained acceleration near the constrained one, without
/// which the nearly hard welds are not stable.
const INPUT_ARMATURE: f64 = 10.0;

/// The mechanism as a MuJoCo MJCF model (XML), in the reference configuration at qpos = 0.
///
/// - Bodies: the spanning tree as nested `<body>` elements under a joint-less body for the
///   ground (fixed to the world). Every body frame is parallel to the world frame at the
///   reference, its origin at the centroid of the `at` points of the body's joints, so the
///   reference configuration of the graph file is MuJoCo's `qpos0`.
/// - Joints: one MuJoCo joint per freedom, named by the freedom's label (`O2`, `S.2`), in the
///   child body of its tree joint: a rotation is a `hinge` through the joint's `at` point, a
///   translation a `slide`. Their order and sense are those of the product of exponentials
///   from the tree parent to the child (reversed and negated when the tree crosses the joint
///   from `bodies[1]` to `bodies[0]`), so `qpos` of every joint is screwkit's q of its freedom.
///   Cylindrical = hinge, slide; universal = two hinges; spherical = three hinges about world
///   x, y, z (screwkit's coordinates, not a quaternion `ball`); helical = a hinge (the
///   freedom) and a slide named `LABEL~slide` tied to it by an `<equality><joint>` with
///   `polycoef = "0 pitch 0 0 0"`.
/// - Chords (joints outside the tree) are closed by the lowest equality that holds exactly that
///   joint, anchored in `bodies[0]`'s frame (MuJoCo puts the anchor's partner on `bodies[1]`
///   at `qpos0`, the reference, so every closure holds there by construction):
///   - a spherical chord is one `<connect>` named after the chord at its `at` point (3
///     constraints: the joint's three rotations stay free);
///   - a revolute chord is two `<connect>`s named `ID` and `ID~2` at two points on its axis,
///     `at` ± h·axis with h `REVOLUTE_ARM` (0.5) times the bodies' mean arm (5 independent
///     constraints of 6: the rotation about the axis stays free, the redundant row is the
///     distance between the two points, which both bodies keep anyway);
///   - any other chord — and a revolute or spherical one carrying an input, which MuJoCo can
///     only actuate as a joint — is a child body `ID~closure` of `bodies[0]` at the joint's
///     `at` point carrying the chord's freedoms, held to `bodies[1]` by a `<weld>` named after
///     the chord at their relative pose at the reference (`relpose`: the pose of `body2` in
///     `body1`'s frame). No `anchor`: the weld point is `body2`'s origin (MuJoCo reads
///     `relpose`'s position as `body1`'s anchor point, so an anchor would have to be written
///     into both).
///
///   The freedoms of a chord closed by `connect`s have no MuJoCo joint (their values follow
///   from the bodies' poses).
/// - Points: a `<site>` per point, named by its id.
/// - Inputs: a `<position>` actuator per input freedom, named by its label; `ctrl` is the
///   target q. The joint gets an armature (a drive inertia) of `INPUT_ARMATURE` times an
///   estimate of the inertia it drives — every body turning rigidly about the input's axis (or
///   sliding along it), which is within a factor of 100 of what the mechanism really reflects
///   in the examples — and the servo is tuned to `SERVO_HZ`, critically damped, on both.
/// - Mass: with `mass` (the file's `[[body]]` tables or its `[structure]` members), each
///   body's `<inertial>` is its centre of mass (in the body frame), mass and `fullinertia`
///   (the tensor's entries Ixx Iyy Izz, then its off-diagonal entries, world axes = body axes
///   at the reference), massless bodies and closure bodies `NEGLIGIBLE_MASS` (1e-9 kg and kg m²), and `<option>`
///   has the file's gravity. Without, every body has the uniform `BODY_MASS` (0.1 kg). The inputs'
///   armature is written either way (`mj_inverse` adds armature·q̈ to an input's force).
/// - Options: no gravity (without `mass`), no contacts (the geoms are thin capsules for display only), the
///   `implicitfast` integrator, a 1 ms step, welds at `solref = 2 ms` and an impedance of
///   `WELD_IMPEDANCE`.
///
/// Names are made unique per MuJoCo namespace (`world` is reserved for bodies) by appending
/// `~2`, `~3`, …; every string is escaped for XML.
pub fn model_mjcf(
    k: &Kinematics,
    kinds: &[JointKind],
    anchors: &[Vector3<f64>],
    mass: Option<&MassModel<f64>>,
) -> String {
    let mut w = MjcfWriter::new(k, kinds, anchors);
    w.mass = mass;
    w.write()
}

struct MjcfWriter<'a> {
    k: &'a Kinematics,
    kinds: &'a [JointKind],
    anchors: &'a [Vector3<f64>],
    children: Vec<Vec<usize>>,
    chords_of: Vec<Vec<usize>>,
    points_of: Vec<Vec<usize>>,
    /// The `at` points of each body's joints.
    body_anchors: Vec<Vec<Vector3<f64>>>,
    /// Each body's frame origin (world, reference).
    origin: Vec<Vector3<f64>>,
    /// Display radius of capsules and sites.
    radius: f64,
    /// The mean distance from a body origin to its joints (the scale of a revolute chord's
    /// two `connect` points).
    arm: f64,
    /// How each joint outside the tree is closed (`None`: a tree joint).
    closure: Vec<Option<Closure>>,
    body_name: Vec<String>,
    closure_name: Vec<Option<String>>,
    joint_name: Vec<String>,
    slide_name: Vec<Option<String>>,
    /// Servo inertia estimate of each freedom that is an input.
    driven: Vec<Option<f64>>,
    sites: Names,
    equalities: Names,
    equality_lines: Vec<String>,
    /// The bodies' mass properties, when the file has them.
    mass: Option<&'a MassModel<f64>>,
    out: String,
}

impl<'a> MjcfWriter<'a> {
    fn new(k: &'a Kinematics, kinds: &'a [JointKind], anchors: &'a [Vector3<f64>]) -> Self {
        let model = &k.model;
        let nb = model.body_names.len();
        let nj = model.joint_ids.len();
        let mut in_tree = vec![false; nj];
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); nb];
        for &b in &model.tree_order[1..] {
            let (joint, parent) = model.parent[b].expect("non-ground bodies have a tree parent");
            in_tree[joint] = true;
            children[parent.index()].push(b.index());
        }
        let mut chords_of: Vec<Vec<usize>> = vec![Vec::new(); nb];
        for j in (0..nj).filter(|&j| !in_tree[j]) {
            chords_of[model.joint_bodies[j][0]].push(j);
        }
        let mut points_of: Vec<Vec<usize>> = vec![Vec::new(); nb];
        for (p, &b) in model.point_body.iter().enumerate() {
            points_of[b].push(p);
        }
        let mut body_anchors: Vec<Vec<Vector3<f64>>> = vec![Vec::new(); nb];
        for (j, bodies) in model.joint_bodies.iter().enumerate() {
            for &b in bodies {
                body_anchors[b].push(anchors[j]);
            }
        }
        let origin: Vec<Vector3<f64>> = body_anchors
            .iter()
            .map(|a| {
                let n = a.len().max(1) as f64;
                a.iter().fold(Vector3::zeros(), |s, p| s + p / n)
            })
            .collect();
        // Display radius: 2 % of the mean distance from a body origin to its joints, else 1 %
        // of the mechanism's size.
        let lengths: Vec<f64> = (0..nb)
            .flat_map(|b| {
                let o = origin[b];
                body_anchors[b].iter().map(move |p| (p - o).norm())
            })
            .filter(|&l| l > 1e-9 * model.length_scale)
            .collect();
        let arm = if lengths.is_empty() {
            0.5 * model.length_scale
        } else {
            lengths.iter().sum::<f64>() / lengths.len() as f64
        };
        let radius = 0.02 * arm;
        let input: HashSet<usize> = (k.inputs.iter())
            .map(|&f| model.freedoms[f].joint.index())
            .collect();
        let closure: Vec<Option<Closure>> = (0..nj)
            .map(|j| {
                (!in_tree[j]).then(|| match kinds[j] {
                    _ if input.contains(&j) => Closure::Weld,
                    JointKind::Spherical => Closure::Connect,
                    JointKind::Revolute => Closure::ConnectPair,
                    _ => Closure::Weld,
                })
            })
            .collect();

        let mut bodies = Names::new(&["world"]);
        let body_name = model.body_names.iter().map(|n| bodies.claim(n)).collect();
        let closure_name = (0..nj)
            .map(|j| {
                (closure[j] == Some(Closure::Weld))
                    .then(|| bodies.claim(&format!("{}~closure", model.joint_ids[j])))
            })
            .collect();
        let mut joints = Names::new(&[]);
        let joint_name = model
            .freedoms
            .iter()
            .map(|f| joints.claim(&f.label))
            .collect();
        let slide_name = model
            .freedoms
            .iter()
            .map(|f| {
                (kinds[f.joint] == JointKind::Helical)
                    .then(|| joints.claim(&format!("{}~slide", f.label)))
            })
            .collect();
        let mut w = Self {
            k,
            kinds,
            anchors,
            children,
            chords_of,
            points_of,
            body_anchors,
            origin,
            radius,
            arm,
            closure,
            body_name,
            closure_name,
            joint_name,
            slide_name,
            driven: vec![None; model.freedom_count()],
            sites: Names::new(&[]),
            equalities: Names::new(&[]),
            equality_lines: Vec::new(),
            mass: None,
            out: String::new(),
        };
        for &f in &k.inputs {
            w.driven[f] = Some(w.driven_inertia(f.index()));
        }
        w
    }

    /// RMS distance of a body's joint points from its origin.
    fn spread(&self, b: usize) -> f64 {
        let a = &self.body_anchors[b];
        let o = self.origin[b];
        (a.iter().map(|p| (p - o).norm_squared()).sum::<f64>() / a.len().max(1) as f64).sqrt()
    }

    fn inertia(&self, rho: f64) -> f64 {
        BODY_MASS * (rho * rho + self.radius * self.radius)
    }

    /// The inertia a servo on freedom `f` drives if every body turns rigidly about its axis (a
    /// rotation) or slides along it (a translation): Σ m (ρ² + r² + d²), d the body's distance
    /// from the axis; Σ m for a slide.
    fn driven_inertia(&self, f: usize) -> f64 {
        let s = &self.k.geometry.screws[f];
        let nb = self.origin.len();
        if s.w.norm() <= 0.5 {
            return BODY_MASS * nb as f64;
        }
        let p = self.anchors[self.k.model.freedoms[f].joint];
        (0..nb)
            .map(|b| {
                let r = self.origin[b] - p;
                let d2 = (r - s.w * r.dot(&s.w)).norm_squared();
                self.inertia(self.spread(b)) + BODY_MASS * d2
            })
            .sum()
    }

    fn write(mut self) -> String {
        let model = &self.k.model;
        let _ = writeln!(self.out, "<mujoco model=\"{}\">", xml_escape(&model.name));
        let _ = write!(
            self.out,
            "  <!-- Written by screwkit export (MJCF). The reference configuration of the graph \
             file\n       is qpos = 0; every joint's qpos is screwkit's joint variable q (rad, m); \
             every body frame is\n       parallel to the world frame at the reference. Graph \
             bodies {}, freedoms {}, chords {} (spherical: connect {}, revolute: connect pair {}, \
             weld {}), sites {}. -->\n",
            model.body_names.len(),
            model.freedom_count(),
            self.closure.iter().flatten().count(),
            self.closures(Closure::Connect),
            self.closures(Closure::ConnectPair),
            self.closures(Closure::Weld),
            model.point_ids.len()
        );
        let _ = writeln!(self.out, "  <compiler angle=\"radian\"/>");
        let _ = writeln!(
            self.out,
            "  <option timestep=\"{}\" gravity=\"{}\" integrator=\"implicitfast\">\n    \
             <flag contact=\"disable\"/>\n  </option>",
            num(TIME_STEP),
            self.mass.map_or("0 0 0".to_string(), |m| vec3(&m.gravity))
        );
        let _ = writeln!(
            self.out,
            "  <default>\n    <geom contype=\"0\" conaffinity=\"0\" rgba=\"0.6 0.6 0.7 1\"/>\n    \
             <site rgba=\"0.9 0.3 0.2 1\"/>\n    \
             <equality solref=\"{} 1\" solimp=\"{d} {d} 0.001 0.5 2\"/>\n  </default>",
            num(WELD_TIMECONST),
            d = num(WELD_IMPEDANCE)
        );
        let _ = writeln!(self.out, "  <worldbody>");
        // Depth-first, without recursion (trees of thousands of levels): (body, opening?).
        let mut stack: Vec<(usize, bool)> = vec![(model.ground.index(), true)];
        let mut depth = 0usize;
        while let Some((b, open)) = stack.pop() {
            if open {
                self.open_body(b, depth);
                depth += 1;
                stack.push((b, false));
                for &c in self.children[b].iter().rev() {
                    stack.push((c, true));
                }
            } else {
                depth -= 1;
                let _ = writeln!(self.out, "{}</body>", indent(depth + 2));
            }
        }
        let _ = writeln!(self.out, "  </worldbody>");
        if !self.equality_lines.is_empty() {
            let _ = writeln!(self.out, "  <equality>");
            for l in &self.equality_lines {
                let _ = writeln!(self.out, "    {l}");
            }
            let _ = writeln!(self.out, "  </equality>");
        }
        if !self.k.inputs.is_empty() {
            let mut actuators = Names::new(&[]);
            let _ = writeln!(self.out, "  <actuator>");
            let omega = 2.0 * std::f64::consts::PI * SERVO_HZ;
            for &f in &self.k.inputs {
                let i = self.driven[f].expect("inputs have an inertia estimate")
                    * (1.0 + INPUT_ARMATURE);
                let _ = writeln!(
                    self.out,
                    "    <position name=\"{}\" joint=\"{}\" kp=\"{}\" kv=\"{}\"/>",
                    xml_escape(&actuators.claim(&model.freedoms[f].label)),
                    xml_escape(&self.joint_name[f]),
                    num(i * omega * omega),
                    num(2.0 * i * omega)
                );
            }
            let _ = writeln!(self.out, "  </actuator>");
        }
        let _ = writeln!(self.out, "</mujoco>");
        self.out
    }

    /// A body's opening tag and everything in it but its child bodies.
    fn open_body(&mut self, b: usize, depth: usize) {
        let model = &self.k.model;
        let ind = indent(depth + 2);
        let inner = indent(depth + 3);
        let parent_origin = model.parent[b].map_or(Vector3::zeros(), |(_, p)| self.origin[p]);
        let _ = writeln!(
            self.out,
            "{ind}<body name=\"{}\" pos=\"{}\">",
            xml_escape(&self.body_name[b]),
            vec3(&(self.origin[b] - parent_origin))
        );
        self.inertial(&inner, Some(b), self.spread(b));
        if let Some((joint, parent)) = model.parent[b] {
            for f in model.crossing(joint, parent) {
                self.freedom(&inner, &self.origin[b].clone(), f.freedom, f.sign);
            }
        }
        self.geoms(&inner, b);
        for p in self.points_of[b].clone() {
            let name = self.sites.claim(&model.point_ids[p]);
            let _ = writeln!(
                self.out,
                "{inner}<site name=\"{}\" pos=\"{}\" size=\"{}\"/>",
                xml_escape(&name),
                vec3(&(self.k.geometry.points[p] - self.origin[b])),
                num(1.5 * self.radius)
            );
        }
        for j in self.chords_of[b].clone() {
            self.chord(j, b, depth);
        }
    }

    /// Body `b`'s `<inertial>` (`None`: a closure body).
    fn inertial(&mut self, ind: &str, b: Option<usize>, rho: f64) {
        if let Some(mass) = self.mass {
            let p = b.map(|b| mass.bodies[b]).filter(|p| !p.is_massless());
            let line = match (p, b) {
                (Some(p), Some(b)) => format!(
                    "{ind}<inertial pos=\"{}\" mass=\"{}\" fullinertia=\"{}\"/>",
                    vec3(&(p.com - self.origin[b])),
                    num(p.mass.max(NEGLIGIBLE_MASS)),
                    full_inertia(&p.inertia)
                ),
                _ => format!(
                    "{ind}<inertial pos=\"0 0 0\" mass=\"{}\" diaginertia=\"{i} {i} {i}\"/>",
                    num(NEGLIGIBLE_MASS),
                    i = num(NEGLIGIBLE_INERTIA)
                ),
            };
            let _ = writeln!(self.out, "{line}");
            return;
        }
        let _ = writeln!(
            self.out,
            "{ind}<inertial pos=\"0 0 0\" mass=\"{}\" diaginertia=\"{i} {i} {i}\"/>",
            num(BODY_MASS),
            i = num(self.inertia(rho))
        );
    }

    fn closures(&self, kind: Closure) -> usize {
        self.closure.iter().filter(|c| **c == Some(kind)).count()
    }

    /// A chord `j` on body `b` (its `bodies[0]`): `connect`s, or a closure body with the
    /// chord's freedoms and a weld.
    fn chord(&mut self, j: usize, b: usize, depth: usize) {
        let model = &self.k.model;
        let at = self.anchors[j];
        let b1 = model.joint_bodies[j][1];
        let anchors = match self.closure[j].expect("a chord has a closure") {
            Closure::Weld => return self.welded_chord(j, b, depth),
            Closure::Connect => vec![at],
            Closure::ConnectPair => {
                let f = model.joint_freedoms(JointId::new(j)).start;
                let h = REVOLUTE_ARM * self.arm * self.k.geometry.screws[f].w;
                vec![at - h, at + h]
            }
        };
        for p in anchors {
            let name = self.equalities.claim(&model.joint_ids[j]);
            self.equality_lines.push(format!(
                "<connect name=\"{}\" body1=\"{}\" body2=\"{}\" anchor=\"{}\"/>",
                xml_escape(&name),
                xml_escape(&self.body_name[b]),
                xml_escape(&self.body_name[b1]),
                vec3(&(p - self.origin[b]))
            ));
        }
    }

    /// A chord closed by a weld: its closure body with the chord's freedoms, and the weld.
    fn welded_chord(&mut self, j: usize, b: usize, depth: usize) {
        let model = &self.k.model;
        let inner = indent(depth + 3);
        let deeper = indent(depth + 4);
        let name = self.closure_name[j]
            .clone()
            .expect("a chord has a closure body");
        let at = self.anchors[j];
        let _ = writeln!(
            self.out,
            "{inner}<body name=\"{}\" pos=\"{}\">",
            xml_escape(&name),
            vec3(&(at - self.origin[b]))
        );
        self.inertial(&deeper, None, 0.0);
        for f in model.joint_freedoms(JointId::new(j)) {
            self.freedom(&deeper, &at, f, 1.0);
        }
        let _ = writeln!(self.out, "{inner}</body>");
        let b1 = model.joint_bodies[j][1];
        let weld = self.equalities.claim(&model.joint_ids[j]);
        self.equality_lines.push(format!(
            "<weld name=\"{}\" body1=\"{}\" body2=\"{}\" relpose=\"{} 1 0 0 0\"/>",
            xml_escape(&weld),
            xml_escape(&name),
            xml_escape(&self.body_name[b1]),
            vec3(&(self.origin[b1] - at))
        ));
    }

    /// Freedom `f` as a MuJoCo joint in a body whose frame has origin `origin`: `sign` −1 when
    /// the tree crosses the joint against its sense. A helical freedom adds its slide and
    /// coupling; an input its armature.
    fn freedom(&mut self, ind: &str, origin: &Vector3<f64>, f: usize, sign: f64) {
        let fr = &self.k.model.freedoms[f];
        let s = &self.k.geometry.screws[f];
        let pos = self.anchors[fr.joint] - origin;
        let rotates = s.w.norm() > 0.5;
        let axis = if rotates { s.w } else { s.v } * sign;
        let armature = self.driven[f]
            .map(|i| format!(" armature=\"{}\"", num(INPUT_ARMATURE * i)))
            .unwrap_or_default();
        let _ = writeln!(
            self.out,
            "{ind}<joint name=\"{}\" type=\"{}\" pos=\"{}\" axis=\"{}\"{armature}/>",
            xml_escape(&self.joint_name[f]),
            if rotates { "hinge" } else { "slide" },
            vec3(&pos),
            vec3(&axis)
        );
        if self.kinds[fr.joint] == JointKind::Helical {
            let slide = self.slide_name[f]
                .clone()
                .expect("a helical freedom has a slide");
            let _ = writeln!(
                self.out,
                "{ind}<joint name=\"{}\" type=\"slide\" pos=\"{}\" axis=\"{}\"/>",
                xml_escape(&slide),
                vec3(&pos),
                vec3(&axis)
            );
            let name = self.equalities.claim(&format!("{}~pitch", fr.label));
            self.equality_lines.push(format!(
                "<joint name=\"{}\" joint1=\"{}\" joint2=\"{}\" polycoef=\"0 {} 0 0 0\"/>",
                xml_escape(&name),
                xml_escape(&slide),
                xml_escape(&self.joint_name[f]),
                num(s.w.dot(&s.v))
            ));
        }
    }

    /// Display geometry: a capsule from the body origin to each of its joint points.
    fn geoms(&mut self, ind: &str, b: usize) {
        let scale = self.k.model.length_scale;
        let mut drawn: Vec<Vector3<f64>> = Vec::new();
        for a in &self.body_anchors[b] {
            let d = a - self.origin[b];
            if d.norm() <= 1e-9 * scale || drawn.iter().any(|e| (e - d).norm() <= 1e-9 * scale) {
                continue;
            }
            drawn.push(d);
            let _ = writeln!(
                self.out,
                "{ind}<geom type=\"capsule\" fromto=\"0 0 0 {}\" size=\"{}\"/>",
                vec3(&d),
                num(self.radius)
            );
        }
        if drawn.is_empty() {
            let _ = writeln!(
                self.out,
                "{ind}<geom type=\"sphere\" size=\"{}\"/>",
                num(self.radius)
            );
        }
    }
}

/// How a joint outside the spanning tree is closed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Closure {
    /// A spherical joint: one `connect` at its centre.
    Connect,
    /// A revolute joint: two `connect`s on its axis.
    ConnectPair,
    /// Anything else: the joint on a closure body, welded.
    Weld,
}

/// Unique names within one MuJoCo namespace.
struct Names {
    used: HashSet<String>,
}

impl Names {
    fn new(reserved: &[&str]) -> Self {
        Self {
            used: reserved.iter().map(|s| s.to_string()).collect(),
        }
    }

    /// `want` if it is free, else `want~2`, `want~3`, …; an empty name becomes `unnamed`.
    fn claim(&mut self, want: &str) -> String {
        let base = if want.is_empty() { "unnamed" } else { want };
        if self.used.insert(base.to_string()) {
            return base.to_string();
        }
        (2..)
            .map(|i| format!("{base}~{i}"))
            .find(|c| self.used.insert(c.clone()))
            .expect("an unused suffix exists")
    }
}

/// A string as XML attribute text: the five special characters as entities, tab and line
/// breaks as character references (so attribute normalisation keeps them), and the control
/// characters XML 1.0 cannot carry at all as U+FFFD.
pub fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\t' => out.push_str("&#9;"),
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            c if (c as u32) < 0x20 || c == '\u{FFFE}' || c == '\u{FFFF}' => out.push('\u{FFFD}'),
            c => out.push(c),
        }
    }
    out
}

/// A number for MJCF: the shortest text that reads back to the same `f64`, with an exponent
/// outside [1e-4, 1e15), and no negative zero.
fn num(x: f64) -> String {
    if x == 0.0 {
        return "0".to_string();
    }
    let a = x.abs();
    if (1e-4..1e15).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// MuJoCo's `fullinertia`: M11 M22 M33 M12 M13 M23 of the tensor (the products' negatives).
/// MuJoCo wants positive eigenvalues: a tensor with a zero one (a point mass, a slender rod's
/// axis) gets [`NEGLIGIBLE_INERTIA`] added to its diagonal.
fn full_inertia(i: &Matrix3<f64>) -> String {
    let smallest = i.symmetric_eigenvalues().min();
    let floor = if smallest <= NEGLIGIBLE_INERTIA {
        NEGLIGIBLE_INERTIA
    } else {
        0.0
    };
    format!(
        "{} {} {} {} {} {}",
        num(i[(0, 0)] + floor),
        num(i[(1, 1)] + floor),
        num(i[(2, 2)] + floor),
        num(i[(0, 1)]),
        num(i[(0, 2)]),
        num(i[(1, 2)])
    )
}

fn vec3(v: &Vector3<f64>) -> String {
    format!("{} {} {}", num(v.x), num(v.y), num(v.z))
}

/// Indentation for a nesting level, capped so that deep trees stay readable.
fn indent(level: usize) -> String {
    "  ".repeat(level.min(40))
}
