//! MJCF (MuJoCo's XML): nested bodies are bodies, the world body is the ground, `hinge` is
//! revolute, `slide` prismatic, `ball` spherical; `<equality><connect>` is a spherical closure at
//! its anchor and `<weld>` makes its two bodies one.
//!
//! Poses compose as MuJoCo's compiler does: each body's `pos` and orientation (`quat`,
//! `axisangle`, `euler` with the compiler's `eulerseq`, `xyaxes`, `zaxis`; angles in the
//! compiler's `angle` unit, degrees unless it says radians) relative to its parent, `<frame>`s
//! in between; joint `pos` and `axis` in the body's frame. The model as written is `qpos0`,
//! screwkit's reference. Several joints in one body act in the order written, parent side
//! first: they become a chain through auxiliary bodies `BODY~1`, `BODY~2`, … — except the
//! spellings `screwkit export --mjcf` writes for a spherical, universal or cylindrical joint,
//! which are read back as that joint (`mjcf_groups`). A body without joints is welded to its
//! parent.
//!
//! MuJoCo computes a body-form `connect`'s anchor on `body2` and a `weld`'s relative pose from
//! `qpos0` when none is given, so those closures hold at the reference by definition; an
//! explicit `relpose`, or `connect` between two sites, must hold there too, or the model is
//! refused (screwkit does not assemble MJCF models). Actuators on hinges and slides become the
//! `[input]`. Geoms, inertia, tendons, contacts, sensors, assets and options do not change the
//! kinematics and are ignored.

use crate::error::{ImportError, ImportErrorKind as Kind, Result};
use crate::mjcf_defaults::{Defaults, MAIN};
use crate::model::{Builder, Imported, Joint};
use crate::pose;
use crate::xml::{self, Attr, attr, tag_span};
use nalgebra::{Matrix3, Vector3};
use roxmltree::Node;
use screwkit_graph::{JointKind, Source};
use screwkit_screw::Transform;
use std::collections::HashMap;

/// Elements that add bodies, joints or files in ways the reader does not follow.
const UNSUPPORTED: [(&str, &str); 6] = [
    (
        "include",
        "flatten the model first (MuJoCo's `compile` sample, or `mj_saveLastXML`, writes it as one file)",
    ),
    (
        "replicate",
        "flatten the model first: MuJoCo's `mj_saveLastXML` writes the copies out",
    ),
    (
        "attach",
        "flatten the model first: MuJoCo's `mj_saveLastXML` writes the attached model out",
    ),
    (
        "composite",
        "composites are soft bodies and ropes, not linkages: leave it out",
    ),
    (
        "flexcomp",
        "flexes are deformable bodies, not linkages: leave it out",
    ),
    (
        "freejoint",
        "a free joint is a floating body, not a mechanism: remove it to fix the body to its parent",
    ),
];

struct Compiler {
    degrees: bool,
    eulerseq: String,
}

/// A body as read: its builder index and world pose at the reference.
struct Placed {
    body: usize,
    pose: Transform<f64>,
}

/// A body's child to visit: the element, the body it belongs to, the frame it is given in, its
/// depth, and the class its elements default to.
struct Visit<'a, 'i> {
    node: Node<'a, 'i>,
    parent: usize,
    frame: Transform<f64>,
    depth: usize,
    class: String,
}

/// The graph file of an MJCF model.
pub fn read(model: &Source) -> Result<Imported> {
    let doc = xml::parse(&model.text)?;
    let root = doc.root_element();
    if root.tag_name().name() != "mujoco" {
        return Err(ImportError::new(
            Kind::UnknownFormat,
            format!(
                "an MJCF file's root element is <mujoco>, not <{}>",
                root.tag_name().name()
            ),
        )
        .at(tag_span(root), "not <mujoco>")
        .help("give an MJCF model (root <mujoco>) or a URDF model (.urdf, root <robot>)"));
    }
    for node in root.descendants().filter(|n| n.is_element()) {
        if let Some((tag, hint)) = UNSUPPORTED
            .iter()
            .find(|(t, _)| *t == node.tag_name().name())
        {
            return Err(
                ImportError::new(Kind::Unsupported, format!("<{tag}> cannot be used"))
                    .at(tag_span(node), "not supported")
                    .help(*hint),
            );
        }
    }
    let compiler = read_compiler(root)?;
    let defaults = Defaults::read(root)?;
    let name =
        attr(root, "model").map_or_else(|| "MuJoCo model".to_string(), |a| a.value.to_string());
    let mut r = Reader {
        src: model,
        compiler,
        defaults,
        b: Builder::new(&name, "MJCF", "world"),
        bodies: HashMap::new(),
        joints: HashMap::new(),
        sites: HashMap::new(),
        body_count: 1,
        joint_count: 0,
        site_count: 0,
        scale: 1.0,
    };
    for wb in children(root, "worldbody") {
        r.worldbody(wb)?;
    }
    for eq in children(root, "equality") {
        r.equalities(eq)?;
    }
    for act in children(root, "actuator") {
        r.actuators(act)?;
    }
    r.b.finish(&model.name)
}

fn children<'a, 'i>(node: Node<'a, 'i>, name: &'a str) -> impl Iterator<Item = Node<'a, 'i>> {
    node.children()
        .filter(move |c| c.is_element() && c.tag_name().name() == name)
}

fn read_compiler(root: Node) -> Result<Compiler> {
    let mut c = Compiler {
        degrees: true,
        eulerseq: "xyz".to_string(),
    };
    for node in children(root, "compiler") {
        if let Some(a) = attr(node, "angle") {
            c.degrees = match a.value {
                "degree" => true,
                "radian" => false,
                other => {
                    return Err(ImportError::new(
                        Kind::BadValue,
                        format!("compiler angle `{other}`"),
                    )
                    .at(a.span, "degree or radian")
                    .help("angle=\"degree\" (MuJoCo's default) or angle=\"radian\""));
                }
            };
        }
        if let Some(a) = attr(node, "eulerseq") {
            if pose::euler([0.0; 3], a.value).is_none() {
                return Err(
                    ImportError::new(Kind::BadValue, format!("eulerseq `{}`", a.value))
                        .at(a.span, "three of x y z X Y Z")
                        .help("eulerseq is three letters of xyzXYZ, e.g. \"xyz\" or \"XYZ\""),
                );
            }
            c.eulerseq = a.value.to_string();
        }
        if let Some(a) = attr(node, "coordinate").filter(|a| a.value != "local") {
            return Err(ImportError::new(Kind::Unsupported, "coordinate=\"global\" cannot be used")
                .at(a.span, "global coordinates")
                .help("MuJoCo itself dropped global coordinates (2.3.3): write the model in local coordinates"));
        }
    }
    Ok(c)
}

struct Reader<'s, 'a, 'i> {
    src: &'s Source,
    compiler: Compiler,
    defaults: Defaults<'a, 'i>,
    b: Builder,
    bodies: HashMap<String, (Placed, Node<'a, 'i>)>,
    /// Joint name → (its element, scalar: a hinge or slide).
    joints: HashMap<String, (Node<'a, 'i>, bool)>,
    /// Site name → (its body, world position, element).
    sites: HashMap<String, (usize, Vector3<f64>, Node<'a, 'i>)>,
    body_count: usize,
    joint_count: usize,
    site_count: usize,
    /// The largest distance of a body from the world origin (at least 1), for tolerances.
    scale: f64,
}

impl<'a, 'i> Reader<'_, 'a, 'i> {
    fn worldbody(&mut self, wb: Node<'a, 'i>) -> Result<()> {
        let world = Transform::identity();
        self.bodies.insert(
            "world".to_string(),
            (
                Placed {
                    body: 0,
                    pose: world,
                },
                wb,
            ),
        );
        let mut stack: Vec<Visit> = Vec::new();
        self.push_children(&mut stack, wb, 0, &world, 0, MAIN);
        while let Some(v) = stack.pop() {
            match v.node.tag_name().name() {
                "body" => self.body(&mut stack, v)?,
                "frame" => {
                    let class = self.childclass(v.node, &v.class)?;
                    let frame = v.frame.compose(&self.local_pose(v.node)?);
                    self.push_children(&mut stack, v.node, v.parent, &frame, v.depth, &class);
                }
                "site" => self.site(v)?,
                "joint" if v.parent == 0 => {
                    return Err(ImportError::new(
                        Kind::Unsupported,
                        "a joint in <worldbody> itself",
                    )
                    .at(tag_span(v.node), "the world cannot move")
                    .help("put the joint in the <body> it moves"));
                }
                // Geoms, inertials, cameras, lights, plugins: no kinematics. Joints were read
                // with their body.
                _ => {}
            }
        }
        Ok(())
    }

    /// Queue `node`'s element children, first child on top (MuJoCo numbers bodies, joints and
    /// sites depth-first in document order, and unnamed ones are named by that number).
    fn push_children(
        &self,
        stack: &mut Vec<Visit<'a, 'i>>,
        node: Node<'a, 'i>,
        parent: usize,
        frame: &Transform<f64>,
        depth: usize,
        class: &str,
    ) {
        let start = stack.len();
        for c in node.children().filter(|c| c.is_element()) {
            stack.push(Visit {
                node: c,
                parent,
                frame: *frame,
                depth,
                class: class.to_string(),
            });
        }
        stack[start..].reverse();
    }

    /// The class an element's children default to.
    fn childclass(&self, node: Node<'a, 'i>, inherited: &str) -> Result<String> {
        match attr(node, "childclass") {
            Some(a) => {
                self.defaults.check(&a)?;
                Ok(a.value.to_string())
            }
            None => Ok(inherited.to_string()),
        }
    }

    /// The class of a `joint` or `site`.
    fn class_of(&self, node: Node<'a, 'i>, inherited: &str) -> Result<String> {
        match attr(node, "class") {
            Some(a) => {
                self.defaults.check(&a)?;
                Ok(a.value.to_string())
            }
            None => Ok(inherited.to_string()),
        }
    }

    fn angle(&self, x: f64) -> f64 {
        if self.compiler.degrees {
            x.to_radians()
        } else {
            x
        }
    }

    /// A body's or frame's pose in its parent: `pos` and at most one orientation attribute.
    fn local_pose(&self, node: Node<'a, 'i>) -> Result<Transform<f64>> {
        let pos = match attr(node, "pos") {
            Some(a) => xml::vector3(&a, "pos")?,
            None => Vector3::zeros(),
        };
        let given: Vec<Attr> = ["quat", "axisangle", "euler", "xyaxes", "zaxis"]
            .iter()
            .filter_map(|n| attr(node, n))
            .collect();
        if given.len() > 1 {
            return Err(
                ImportError::new(Kind::BadValue, "two orientations for one frame")
                    .at(given[1].span.clone(), "a second orientation")
                    .help(
                        "give one of quat, axisangle, euler, xyaxes, zaxis (MuJoCo refuses more)",
                    ),
            );
        }
        let rotation = match given.first() {
            None => Some(Matrix3::identity()),
            Some(a) => {
                let which = node
                    .attributes()
                    .find(|x| x.range_value() == a.span)
                    .map_or("", |x| x.name());
                match which {
                    "quat" => {
                        let [w, x, y, z] = xml::numbers::<4>(a, "quat")?;
                        pose::quat(w, x, y, z)
                    }
                    "axisangle" => {
                        let [x, y, z, t] = xml::numbers::<4>(a, "axisangle")?;
                        pose::axis_angle(Vector3::new(x, y, z), self.angle(t))
                    }
                    "euler" => {
                        let e = xml::numbers::<3>(a, "euler")?.map(|x| self.angle(x));
                        pose::euler(e, &self.compiler.eulerseq)
                    }
                    "xyaxes" => {
                        let [a1, a2, a3, b1, b2, b3] = xml::numbers::<6>(a, "xyaxes")?;
                        pose::xyaxes(Vector3::new(a1, a2, a3), Vector3::new(b1, b2, b3))
                    }
                    _ => pose::zaxis(xml::vector3(a, "zaxis")?),
                }
            }
        };
        let Some(rotation) = rotation else {
            let a = &given[0];
            return Err(
                ImportError::new(Kind::BadAxis, "this orientation is degenerate")
                    .at(a.span.clone(), "no rotation")
                    .help("a zero quaternion or axis, or parallel xyaxes, give no orientation"),
            );
        };
        Ok(Transform::new(rotation, pos))
    }

    fn unique<T>(
        &self,
        map: &HashMap<String, T>,
        name: &Attr,
        what: &str,
        first: impl Fn(&T) -> Node<'a, 'i>,
    ) -> Result<()> {
        if let Some(prev) = map.get(name.value) {
            let (line, _) = self.src.line_col(first(prev).range().start);
            return Err(ImportError::new(
                Kind::DuplicateName,
                format!("duplicate {what} name `{}`", name.value),
            )
            .at(name.span.clone(), "used again here")
            .help(format!(
                "{what} names must be unique; `{}` is first defined on line {line}: rename one",
                name.value
            )));
        }
        Ok(())
    }

    fn body(&mut self, stack: &mut Vec<Visit<'a, 'i>>, v: Visit<'a, 'i>) -> Result<()> {
        let node = v.node;
        let id = self.body_count;
        self.body_count += 1;
        // Unnamed elements get MuJoCo's numbering as a name, but only named ones can be
        // referred to (by equalities and actuators), as in MuJoCo.
        let given = attr(node, "name");
        if let Some(a) = &given {
            self.unique(&self.bodies, a, "body", |p| p.1)?;
        }
        let name = given
            .as_ref()
            .map_or_else(|| format!("body{id}"), |a| a.value.to_string());
        let class = self.childclass(node, &v.class)?;
        let pose = v.frame.compose(&self.local_pose(node)?);
        self.scale = self.scale.max(pose.translation.norm());
        let joints: Vec<Node> = node
            .children()
            .filter(|c| c.is_element() && c.tag_name().name() == "joint")
            .collect();
        let depth = v.depth + 1;
        let read = joints
            .iter()
            .map(|j| self.joint(*j, &class, &pose))
            .collect::<Result<Vec<Joint>>>()?;
        let groups = crate::mjcf_groups::group(read, self.scale);
        let body = if groups.is_empty() {
            let b = self.b.body(&name, depth);
            self.b.weld(v.parent, b);
            b
        } else {
            let mut prev = v.parent;
            for (k, (j, reversed)) in groups.iter().enumerate() {
                let next = if k + 1 == groups.len() {
                    self.b.body(&name, depth)
                } else {
                    self.b.body(&format!("{name}~{}", k + 1), depth)
                };
                let id = self.b.joint_ids.claim(&j.id);
                let bodies = if *reversed {
                    [next, prev]
                } else {
                    [prev, next]
                };
                self.b.joint(Joint {
                    id,
                    bodies,
                    ..j.clone()
                });
                prev = next;
            }
            prev
        };
        if given.is_some() {
            self.bodies.insert(name, (Placed { body, pose }, node));
        }
        self.push_children(stack, node, body, &pose, depth, &class);
        Ok(())
    }

    fn joint(
        &mut self,
        node: Node<'a, 'i>,
        inherited: &str,
        body_pose: &Transform<f64>,
    ) -> Result<Joint> {
        let id = self.joint_count;
        self.joint_count += 1;
        let class = self.class_of(node, inherited)?;
        let given = attr(node, "name");
        if let Some(a) = &given {
            self.unique(&self.joints, a, "joint", |p| p.0)?;
        }
        let name = given
            .as_ref()
            .map_or_else(|| format!("joint{id}"), |a| a.value.to_string());
        let ty = self.defaults.get(node, &class, "type");
        let kind = match ty.as_ref().map_or("hinge", |a| a.value) {
            "hinge" => JointKind::Revolute,
            "slide" => JointKind::Prismatic,
            "ball" => JointKind::Spherical,
            "free" => {
                let span = ty.map_or_else(|| tag_span(node), |a| a.span);
                return Err(ImportError::new(Kind::Unsupported, format!("joint `{name}`: a free joint cannot be used"))
                    .at(span, "free joint")
                    .help("a free joint is a floating body, not a mechanism: remove it to fix the body to its parent"));
            }
            other => {
                let span = ty.map_or_else(|| tag_span(node), |a| a.span);
                return Err(ImportError::new(
                    Kind::UnknownJointType,
                    format!("joint `{name}`: unknown type `{other}`"),
                )
                .at(span, "unknown type")
                .help("MJCF joint types: hinge, slide, ball (free is refused)"));
            }
        };
        let pos = match self.defaults.get(node, &class, "pos") {
            Some(a) => xml::vector3(&a, "joint pos")?,
            None => Vector3::zeros(),
        };
        let axis = match (kind, self.defaults.get(node, &class, "axis")) {
            (JointKind::Spherical, _) => None,
            (_, Some(a)) => {
                Some(body_pose.rotation * xml::direction(&a, &format!("joint `{name}`: axis"))?)
            }
            (_, None) => Some(body_pose.rotation * Vector3::z()),
        };
        let at = body_pose.transform_point(&pos);
        let scalar = kind != JointKind::Spherical;
        if given.is_some() {
            self.joints.insert(name.clone(), (node, scalar));
        }
        // The id is claimed when the joint is added (after the writer's groups are joined).
        Ok(Joint::new(name, kind, [0, 0], at, axis))
    }

    fn site(&mut self, v: Visit<'a, 'i>) -> Result<()> {
        let id = self.site_count;
        self.site_count += 1;
        let class = self.class_of(v.node, &v.class)?;
        let given = attr(v.node, "name");
        if let Some(a) = &given {
            self.unique(&self.sites, a, "site", |p| p.2)?;
        }
        let name = given
            .as_ref()
            .map_or_else(|| format!("site{id}"), |a| a.value.to_string());
        let pos = match self.defaults.get(v.node, &class, "pos") {
            Some(a) => xml::vector3(&a, "site pos")?,
            None => Vector3::zeros(),
        };
        let at = v.frame.transform_point(&pos);
        if given.is_some() {
            self.sites.insert(name.clone(), (v.parent, at, v.node));
        }
        let id = self.b.point_ids.claim(&name);
        self.b.point(id, v.parent, at);
        Ok(())
    }

    /// A body named by an equality's attribute (`world` when `optional` and absent).
    fn body_ref(&self, node: Node<'a, 'i>, name: &str, optional: bool) -> Result<Option<&Placed>> {
        let Some(a) = attr(node, name) else {
            if optional {
                return Ok(self.bodies.get("world").map(|p| &p.0));
            }
            return Ok(None);
        };
        self.bodies.get(a.value).map(|p| Some(&p.0)).ok_or_else(|| {
            ImportError::new(Kind::UnknownName, format!("no body is named `{}`", a.value))
                .at(a.span.clone(), "no such body")
                .help("name a <body> of the <worldbody> (or `world`)")
        })
    }

    fn site_ref(&self, node: Node<'a, 'i>, name: &str) -> Result<Option<(usize, Vector3<f64>)>> {
        let Some(a) = attr(node, name) else {
            return Ok(None);
        };
        self.sites
            .get(a.value)
            .map(|s| Some((s.0, s.1)))
            .ok_or_else(|| {
                ImportError::new(Kind::UnknownName, format!("no site is named `{}`", a.value))
                    .at(a.span.clone(), "no such site")
                    .help("name a <site> of the <worldbody>")
            })
    }

    fn equalities(&mut self, eq: Node<'a, 'i>) -> Result<()> {
        let (mut connects, mut welds) = (0usize, 0usize);
        for node in eq.children().filter(|c| c.is_element()) {
            let tag = node.tag_name().name();
            let n = match tag {
                "connect" => {
                    connects += 1;
                    connects
                }
                "weld" => {
                    welds += 1;
                    welds
                }
                other => {
                    return Err(ImportError::new(Kind::Unsupported, format!("<{other}> equalities cannot be used"))
                        .at(tag_span(node), "not supported")
                        .help("screwkit reads <connect> (a spherical closure) and <weld> (a rigid one); joint, tendon and flex couplings have no graph-file equivalent"));
                }
            };
            let name =
                attr(node, "name").map_or_else(|| format!("{tag}{n}"), |a| a.value.to_string());
            if attr(node, "active").is_some_and(|a| a.value == "false") {
                self.b.note(format!(
                    "equality `{name}` left out: it is inactive (active=\"false\")"
                ));
                continue;
            }
            if tag == "connect" {
                self.connect(node, &name)?;
            } else {
                self.weld(node, &name)?;
            }
        }
        Ok(())
    }

    fn connect(&mut self, node: Node<'a, 'i>, name: &str) -> Result<()> {
        let (b1, b2, at) = if let Some((s1, p1)) = self.site_ref(node, "site1")? {
            let Some((s2, p2)) = self.site_ref(node, "site2")? else {
                return Err(missing(node, "site2", "the second site of the connection"));
            };
            if (p1 - p2).norm() > 1e-9 * self.scale {
                return Err(ImportError::new(
                    Kind::Open,
                    format!("connect `{name}` is open at qpos0: its sites are {:.3e} apart", (p1 - p2).norm()),
                )
                .at(tag_span(node), "open")
                .help("screwkit does not assemble MJCF models: place the two sites at one point in the model as written"));
            }
            (s1, s2, p1)
        } else {
            let Some(body1) = self.body_ref(node, "body1", false)? else {
                return Err(missing(
                    node,
                    "body1",
                    "the first body (or site1 and site2)",
                ));
            };
            let body2 = self
                .body_ref(node, "body2", true)?
                .expect("world is placed");
            let anchor = match attr(node, "anchor") {
                Some(a) => xml::vector3(&a, "anchor")?,
                None => {
                    return Err(missing(
                        node,
                        "anchor",
                        "the connection point in body1's frame",
                    ));
                }
            };
            // MuJoCo takes body2's anchor from qpos0: the closure holds at the reference.
            (body1.body, body2.body, body1.pose.transform_point(&anchor))
        };
        if b1 == b2 {
            return Err(ImportError::new(
                Kind::BadValue,
                format!("connect `{name}` joins a body to itself"),
            )
            .at(tag_span(node), "one body")
            .help("a connect joins two different bodies (a body without joints is its parent's)"));
        }
        if self.b.joint_ids.contains(name) {
            let span = attr(node, "name").map_or_else(|| tag_span(node), |a| a.span);
            return Err(ImportError::new(
                Kind::DuplicateName,
                format!("closure `{name}`: a joint has that name"),
            )
            .at(span, "taken")
            .help("a closure's name is a joint id: rename the equality or the joint"));
        }
        let id = self.b.joint_ids.claim(name);
        self.b
            .joint(Joint::new(id, JointKind::Spherical, [b1, b2], at, None));
        Ok(())
    }

    fn weld(&mut self, node: Node<'a, 'i>, name: &str) -> Result<()> {
        if attr(node, "site1").is_some() || attr(node, "site2").is_some() {
            return Err(ImportError::new(
                Kind::Unsupported,
                format!("weld `{name}` between sites cannot be used"),
            )
            .at(tag_span(node), "site weld")
            .help("name the bodies: <weld body1=\"…\" body2=\"…\"/>"));
        }
        let Some(p1) = self.body_ref(node, "body1", false)? else {
            return Err(missing(node, "body1", "the first body"));
        };
        let p2 = self
            .body_ref(node, "body2", true)?
            .expect("world is placed");
        let (b1, b2) = (p1.body, p2.body);
        if let Some(a) = attr(node, "relpose") {
            let [x, y, z, qw, qx, qy, qz] = xml::numbers::<7>(&a, "relpose")?;
            // All-zero quaternion: MuJoCo takes the pose at qpos0 (its default).
            if [qw, qx, qy, qz] != [0.0; 4] {
                let rot = pose::quat(qw, qx, qy, qz).expect("a non-zero quaternion");
                let rel = p1.pose.inverse().compose(&p2.pose);
                let dp = (rel.translation - Vector3::new(x, y, z)).norm();
                let dr = (rel.rotation - rot).norm();
                if dp > 1e-9 * self.scale || dr > 1e-9 {
                    return Err(ImportError::new(
                        Kind::Open,
                        format!("weld `{name}` is open at qpos0: relpose is {dp:.3e} m and {dr:.3e} (rotation) from the bodies' relative pose"),
                    )
                    .at(a.span, "not the pose at qpos0")
                    .help("screwkit does not assemble MJCF models: leave relpose out (MuJoCo then takes the pose at qpos0) or set it to that pose"));
                }
            }
        }
        self.b.note(format!(
            "weld `{name}` makes `{}` and `{}` one body",
            self.b.body_name(b1),
            self.b.body_name(b2)
        ));
        self.b.weld(b1, b2);
        Ok(())
    }

    fn actuators(&mut self, act: Node<'a, 'i>) -> Result<()> {
        for node in act.children().filter(|c| c.is_element()) {
            let Some(j) = attr(node, "joint") else {
                self.b.note(format!(
                    "actuator <{}> on line {} left out of [input]: it drives no joint",
                    node.tag_name().name(),
                    self.src.line_col(node.range().start).0
                ));
                continue;
            };
            match self.joints.get(j.value) {
                Some((_, true)) => {
                    let id = j.value.to_string();
                    self.b.input(id);
                }
                Some((_, false)) => self.b.note(format!(
                    "actuator on ball joint `{}` left out of [input]: inputs are single freedoms",
                    j.value
                )),
                None => {
                    return Err(ImportError::new(
                        Kind::UnknownName,
                        format!("no joint is named `{}`", j.value),
                    )
                    .at(j.span, "no such joint")
                    .help("an actuator's joint is a <joint> of the <worldbody>"));
                }
            }
        }
        Ok(())
    }
}

fn missing(node: Node, name: &str, what: &str) -> ImportError {
    ImportError::new(
        Kind::Missing,
        format!("<{}> has no `{name}`", node.tag_name().name()),
    )
    .at(tag_span(node), format!("needs `{name}`"))
    .help(format!("add {name}=\"…\": {what}"))
}
