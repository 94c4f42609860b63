//! URDF: links are bodies, the root link is the ground, joints are joints, their world
//! geometry composed along the `origin` chain at zero joint values (the reference).
//!
//! `revolute` and `continuous` are revolute, `prismatic` is prismatic, `fixed` welds its two
//! links into one body; `floating` and `planar` joints and `<mimic>` are refused (a floating
//! base is no mechanism; planar and mimic couplings have no graph-file equivalent yet). Limits,
//! dynamics, inertia, visuals and transmissions do not change the kinematics and are ignored.

use crate::closures;
use crate::error::{ImportError, ImportErrorKind as Kind, Result};
use crate::model::{Builder, Imported, Joint};
use crate::pose;
use crate::xml::{self, attr, child, required, tag_span};
use nalgebra::Vector3;
use roxmltree::Node;
use screwkit_graph::{JointKind, Source};
use screwkit_screw::Transform;
use std::collections::HashMap;

/// A URDF joint as read.
struct UrdfJoint<'a> {
    node: Node<'a, 'a>,
    name: String,
    kind: Option<JointKind>,
    parent: usize,
    child: usize,
    origin: Transform<f64>,
    axis: Vector3<f64>,
}

/// The graph file of a URDF model and, when given, its closure file.
pub fn read(model: &Source, closure_file: Option<&Source>) -> Result<Imported> {
    let doc = xml::parse(&model.text)?;
    let robot = doc.root_element();
    if robot.tag_name().name() != "robot" {
        return Err(ImportError::new(
            Kind::UnknownFormat,
            format!(
                "a URDF file's root element is <robot>, not <{}>",
                robot.tag_name().name()
            ),
        )
        .at(tag_span(robot), "not <robot>")
        .help("give a URDF model (.urdf) or an MJCF model (.xml, root <mujoco>)"));
    }
    let name = attr(robot, "name").map_or_else(|| "robot".to_string(), |a| a.value.to_string());

    // Links, by name, with the element that defines each.
    let mut link_names: Vec<String> = Vec::new();
    let mut link_nodes: Vec<Node> = Vec::new();
    let mut link_index: HashMap<String, usize> = HashMap::new();
    for link in elements(robot, "link") {
        let n = required(link, "name", "the link's name, which joints refer to")?;
        if let Some(&first) = link_index.get(n.value) {
            return Err(duplicate("link", n.value, n.span, model, link_nodes[first]));
        }
        link_index.insert(n.value.to_string(), link_names.len());
        link_names.push(n.value.to_string());
        link_nodes.push(link);
    }

    let mut joints: Vec<UrdfJoint> = Vec::new();
    let mut joint_index: HashMap<String, usize> = HashMap::new();
    let mut parent_joint: Vec<Option<usize>> = vec![None; link_names.len()];
    for node in elements(robot, "joint") {
        let j = read_joint(node, &link_index, &link_names)?;
        if let Some(&first) = joint_index.get(&j.name) {
            let span = attr(node, "name").map_or_else(|| tag_span(node), |a| a.span);
            return Err(duplicate("joint", &j.name, span, model, joints[first].node));
        }
        if let Some(first) = parent_joint[j.child] {
            let first = &joints[first];
            let (line, _) = model.line_col(first.node.range().start);
            return Err(ImportError::new(
                Kind::NotATree,
                format!(
                    "link `{}` is the child of two joints, `{}` and `{}`: URDF is a tree",
                    link_names[j.child], first.name, j.name
                ),
            )
            .at(tag_span(node), "second parent")
            .help(format!(
                "a link has one parent joint (the first is on line {line}); give the joint that \
                 closes a loop in the --closures file instead"
            )));
        }
        parent_joint[j.child] = Some(joints.len());
        joint_index.insert(j.name.clone(), joints.len());
        joints.push(j);
    }

    let roots: Vec<usize> = (0..link_names.len())
        .filter(|&l| parent_joint[l].is_none())
        .collect();
    let root = match roots.as_slice() {
        [r] => *r,
        [] if link_names.is_empty() => {
            return Err(ImportError::new(Kind::NoJoints, "the URDF has no <link>")
                .at(tag_span(robot), "no links")
                .help("a URDF model has links joined by joints"));
        }
        [] => {
            return Err(ImportError::new(
                Kind::NotATree,
                "every link is the child of a joint: the joints form a cycle, and URDF has no root",
            )
            .at(tag_span(robot), "no root link")
            .help("URDF is a tree: cut the cycle at one joint and give that joint in the --closures file"));
        }
        [_, second, ..] => {
            let names: Vec<&str> = roots.iter().map(|&r| link_names[r].as_str()).collect();
            return Err(ImportError::new(
                Kind::NotATree,
                format!(
                    "the URDF has {} root links ({}): its joints do not join every link into one tree",
                    roots.len(),
                    names.join(", ")
                ),
            )
            .at(tag_span(link_nodes[*second]), "a second root")
            .help("join every link to the tree with a joint (a `fixed` one to weld it), or give loop closures in --closures"));
        }
    };

    // World poses at the reference, parents before children (iteratively: chains may be long).
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); link_names.len()];
    for (j, joint) in joints.iter().enumerate() {
        children[joint.parent].push(j);
    }
    let mut pose: Vec<Option<Transform<f64>>> = vec![None; link_names.len()];
    let mut depth = vec![0usize; link_names.len()];
    pose[root] = Some(Transform::identity());
    let mut order = vec![root];
    let mut next = 0;
    while next < order.len() {
        let l = order[next];
        next += 1;
        let parent_pose = pose[l].expect("placed before its children");
        for &j in &children[l] {
            let c = joints[j].child;
            pose[c] = Some(parent_pose.compose(&joints[j].origin));
            depth[c] = depth[l] + 1;
            order.push(c);
        }
    }
    if let Some(lost) = (0..link_names.len()).find(|&l| pose[l].is_none()) {
        return Err(ImportError::new(
            Kind::NotATree,
            format!(
                "link `{}` cannot be reached from the root link `{}`: its joints form a cycle",
                link_names[lost], link_names[root]
            ),
        )
        .at(tag_span(link_nodes[lost]), "in a cycle")
        .help(
            "URDF is a tree: cut the cycle at one joint and give that joint in the --closures file",
        ));
    }

    let mut b = Builder::new(&name, "URDF", &link_names[root]);
    let mut body = vec![0usize; link_names.len()];
    for &l in &order[1..] {
        body[l] = b.body(&link_names[l], depth[l]);
    }
    // Ids as the graph format reads them (an empty name becomes `unnamed`); fixed joints keep
    // theirs too, so that no closure takes it.
    let ids: Vec<String> = joints.iter().map(|j| b.joint_ids.claim(&j.name)).collect();
    for (j, id) in joints.iter().zip(ids) {
        let world = pose[j.child].as_ref().expect("every link is placed");
        let (p, q) = (body[j.parent], body[j.child]);
        match j.kind {
            None => b.weld(p, q),
            Some(kind) => {
                let axis = world.rotation * j.axis;
                b.joint(Joint::new(id, kind, [p, q], world.translation, Some(axis)));
            }
        }
    }
    if let Some(c) = closure_file {
        let links: HashMap<&str, usize> = link_index
            .iter()
            .map(|(n, &l)| (n.as_str(), body[l]))
            .collect();
        closures::add(c, &mut b, &links)?;
    }
    b.finish(&model.name)
}

/// The element children of `node` named `name`.
fn elements<'a, 'i>(node: Node<'a, 'i>, name: &'a str) -> impl Iterator<Item = Node<'a, 'i>> {
    node.children()
        .filter(move |c| c.is_element() && c.tag_name().name() == name)
}

fn duplicate(what: &str, name: &str, span: crate::Span, src: &Source, first: Node) -> ImportError {
    let (line, _) = src.line_col(first.range().start);
    ImportError::new(
        Kind::DuplicateName,
        format!("duplicate {what} name `{name}`"),
    )
    .at(span, "used again here")
    .help(format!(
        "{what} names must be unique; `{name}` is first defined on line {line}: rename one"
    ))
}

fn read_joint<'a>(
    node: Node<'a, 'a>,
    links: &HashMap<String, usize>,
    link_names: &[String],
) -> Result<UrdfJoint<'a>> {
    let name = required(
        node,
        "name",
        "the joint's name, its id in screwkit's outputs",
    )?;
    let ty = required(node, "type", "revolute, continuous, prismatic or fixed")?;
    let kind = match ty.value {
        "revolute" | "continuous" => Some(JointKind::Revolute),
        "prismatic" => Some(JointKind::Prismatic),
        "fixed" => None,
        "floating" | "planar" => {
            return Err(ImportError::new(
                Kind::Unsupported,
                format!(
                    "joint `{}`: a {} joint cannot be used",
                    name.value, ty.value
                ),
            )
            .at(ty.span, "not supported")
            .help(if ty.value == "floating" {
                "a floating joint is a free body, not a mechanism: fix the base (make the joint \
                 `fixed`) or leave the free body out"
            } else {
                "a planar joint has no graph-file equivalent: model it as two prismatic joints \
                 and a revolute one through intermediate links"
            }));
        }
        other => {
            return Err(ImportError::new(
                Kind::UnknownJointType,
                format!("joint `{}`: unknown type `{other}`", name.value),
            )
            .at(ty.span, "unknown type")
            .help("URDF joint types: revolute, continuous, prismatic, fixed (floating and planar are refused)"));
        }
    };
    if let Some(m) = child(node, "mimic") {
        return Err(ImportError::new(
            Kind::Unsupported,
            format!("joint `{}`: mimic joints cannot be used", name.value),
        )
        .at(tag_span(m), "mimic")
        .help(
            "a mimic joint couples two joint values, which the graph format cannot say: remove \
               <mimic> (the joint becomes independent) or model the coupling as a linkage",
        ));
    }
    let link = |tag: &str| -> Result<usize> {
        let Some(e) = child(node, tag) else {
            return Err(ImportError::new(
                Kind::Missing,
                format!("joint `{}` has no <{tag}>", name.value),
            )
            .at(tag_span(node), format!("needs <{tag} link=\"…\"/>"))
            .help(format!("add <{tag} link=\"LINK\"/>")));
        };
        let l = required(e, "link", "a link's name")?;
        links.get(l.value).copied().ok_or_else(|| {
            ImportError::new(
                Kind::UnknownName,
                format!("joint `{}`: no link is named `{}`", name.value, l.value),
            )
            .at(l.span.clone(), "no such link")
            .help(format!("the links are: {}", list(link_names)))
        })
    };
    let parent = link("parent")?;
    let child_link = link("child")?;
    if parent == child_link {
        return Err(ImportError::new(
            Kind::NotATree,
            format!(
                "joint `{}` joins link `{}` to itself",
                name.value, link_names[parent]
            ),
        )
        .at(tag_span(node), "same link twice")
        .help("a joint's parent and child are two different links"));
    }
    let mut origin = Transform::identity();
    if let Some(o) = child(node, "origin") {
        let xyz = match attr(o, "xyz") {
            Some(a) => xml::vector3(&a, "origin xyz")?,
            None => Vector3::zeros(),
        };
        let r = match attr(o, "rpy") {
            Some(a) => {
                let [r, p, y] = xml::numbers::<3>(&a, "origin rpy")?;
                pose::rpy(r, p, y)
            }
            None => nalgebra::Matrix3::identity(),
        };
        origin = Transform::new(r, xyz);
    }
    // URDF's default axis is x.
    let axis = match child(node, "axis").and_then(|a| attr(a, "xyz")) {
        Some(a) if kind.is_some() => xml::direction(&a, &format!("joint `{}`: axis", name.value))?,
        _ => Vector3::x(),
    };
    Ok(UrdfJoint {
        node,
        name: name.value.to_string(),
        kind,
        parent,
        child: child_link,
        origin,
        axis,
    })
}

/// Names for a hint: the first ten, then how many more.
pub fn list(names: &[String]) -> String {
    let mut s: Vec<String> = names.iter().take(10).map(|n| format!("`{n}`")).collect();
    if names.len() > 10 {
        s.push(format!("… ({} more)", names.len() - 10));
    }
    if s.is_empty() {
        "(none)".to_string()
    } else {
        s.join(", ")
    }
}
