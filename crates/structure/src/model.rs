//! The structural model: nodes, frame elements, links (joints and rigid offsets), supports and
//! load cases. Freedoms are six per node in world axes, ordered ux uy uz rx ry rz.
//!
//! A **link** makes a node (the slave) follow another (the master): the slave moves with the
//! master's rigid motion carried to the slave's position (translation t + θ × r, rotation θ)
//! plus any combination of its *released* motions, each a 6-vector (translation; rotation) at
//! the slave. A joint between two bodies is a link between their two coincident nodes whose
//! released motions are the joint's freedoms (a revolute: the rotation about its axis); a rigid
//! body is links with no releases. The released amplitudes are freedoms of the problem, so a
//! mechanism motion names the joints that move in it.
//!
//! Why links and not condensed element end releases: a body can meet a joint with several
//! members (a scissor bar's two halves at its pivot), and those must stay rigidly connected to
//! each other while the joint releases them from the *other* body. Condensing a release at each
//! element end would hinge the bar's halves to each other too.

use crate::element::{BeamTheory, Frame};
use crate::error::StructureError;
use crate::material::Material;
use crate::section::Section;
use nalgebra::Vector3;

/// A node: its index in [`Model::nodes`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeId(pub usize);
/// An element: its index in [`Model::elements`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ElementId(pub usize);
/// A link: its index in [`Model::links`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct LinkId(pub usize);

/// A prismatic 3D frame element between two nodes; local x runs from `nodes[0]` to `nodes[1]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Element {
    /// End nodes, start then end (distinct positions).
    pub nodes: [NodeId; 2],
    /// Cross-section, in the element's local y–z axes.
    pub section: Section,
    /// Material.
    pub material: Material,
    /// Whether shear deformation is included.
    pub theory: BeamTheory,
    /// A vector in the local x–y plane (see [`crate::element::local_axes`] for the default).
    pub reference: Option<Vector3<f64>>,
}

/// A node (the slave) that follows another's rigid motion plus its released motions (see the
/// module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// The node whose rigid motion is followed.
    pub master: NodeId,
    /// The following node; it may follow only one master and may not be supported.
    pub slave: NodeId,
    /// Released motions at the slave, each (translation; rotation) in world axes.
    pub released: Vec<[f64; 6]>,
}

/// A released motion: rotation about `axis` (a revolute's freedom).
pub fn rotation_about(axis: Vector3<f64>) -> [f64; 6] {
    let a = axis.normalize();
    [0.0, 0.0, 0.0, a.x, a.y, a.z]
}

/// A released motion: translation along `axis` (a prismatic's freedom).
pub fn translation_along(axis: Vector3<f64>) -> [f64; 6] {
    let a = axis.normalize();
    [a.x, a.y, a.z, 0.0, 0.0, 0.0]
}

/// A released motion: the screw motion about `axis` through the slave with `pitch` (m/rad),
/// a helical joint's freedom.
pub fn screw_about(axis: Vector3<f64>, pitch: f64) -> [f64; 6] {
    let a = axis.normalize();
    [pitch * a.x, pitch * a.y, pitch * a.z, a.x, a.y, a.z]
}

/// A force and moment applied at a node.
#[derive(Debug, Clone, PartialEq)]
pub struct NodalLoad {
    /// The loaded node.
    pub node: NodeId,
    /// N, world axes.
    pub force: Vector3<f64>,
    /// N m, world axes.
    pub moment: Vector3<f64>,
}

/// Loads that act together; a result per case.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LoadCase {
    /// Name; results are reported under it.
    pub name: String,
    /// Nodal forces and moments.
    pub nodal: Vec<NodalLoad>,
    /// Body acceleration (m/s²) giving every element's self-weight as a consistent load; for
    /// gravity, g pointing down (e.g. (0, 0, −9.80665)).
    pub acceleration: Option<Vector3<f64>>,
}

impl LoadCase {
    /// An empty case named `name`.
    pub fn new(name: impl Into<String>) -> Self {
        LoadCase {
            name: name.into(),
            ..Default::default()
        }
    }

    /// Adds a force (N, world axes) at `node`.
    pub fn force(mut self, node: NodeId, force: Vector3<f64>) -> Self {
        self.nodal.push(NodalLoad {
            node,
            force,
            moment: Vector3::zeros(),
        });
        self
    }

    /// Adds a moment (N m, world axes) at `node`.
    pub fn moment(mut self, node: NodeId, moment: Vector3<f64>) -> Self {
        self.nodal.push(NodalLoad {
            node,
            force: Vector3::zeros(),
            moment,
        });
        self
    }

    /// Sets the body acceleration (m/s²) of the self-weight load.
    pub fn acceleration(mut self, a: Vector3<f64>) -> Self {
        self.acceleration = Some(a);
        self
    }
}

/// A linear frame model: nodes, elements, links, supports and load cases.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Model {
    /// Node positions (m, world axes).
    pub nodes: Vec<Vector3<f64>>,
    /// Frame elements.
    pub elements: Vec<Element>,
    /// Links; add them with [`Model::add_link`], which checks that a slave has one master.
    pub links: Vec<Link>,
    /// Fixed freedoms per node (ux uy uz rx ry rz); only independent nodes may be supported.
    pub supports: Vec<(NodeId, [bool; 6])>,
    /// Load cases, analysed independently.
    pub cases: Vec<LoadCase>,
    /// Which nodes already follow a master: [`Model::add_link`]'s check without a scan of every
    /// link (quadratic on a ring of 50,000 joints).
    followers: Followers,
}

/// Per node, whether a link made by [`Model::add_link`] has it as slave. A cache, so it takes no
/// part in equality; `links` is public, so the freedom map checks the links themselves too.
#[derive(Debug, Clone, Default)]
struct Followers(Vec<bool>);

impl PartialEq for Followers {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

/// Every freedom of a node.
pub const ALL: [bool; 6] = [true; 6];
/// The translations only (a pin).
pub const PINNED: [bool; 6] = [true, true, true, false, false, false];

impl Model {
    /// An empty model.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a node at `position` (m, world axes).
    pub fn add_node(&mut self, position: Vector3<f64>) -> NodeId {
        self.nodes.push(position);
        NodeId(self.nodes.len() - 1)
    }

    fn check_node(&self, n: NodeId) -> Result<(), StructureError> {
        if n.0 < self.nodes.len() {
            Ok(())
        } else {
            Err(StructureError::Model(format!(
                "node {} does not exist ({} nodes)",
                n.0,
                self.nodes.len()
            )))
        }
    }

    /// Add an element; refuses unknown or coincident nodes and a reference along the axis.
    pub fn add_element(&mut self, element: Element) -> Result<ElementId, StructureError> {
        self.check_node(element.nodes[0])?;
        self.check_node(element.nodes[1])?;
        let id = ElementId(self.elements.len());
        self.frame_of(id, &element)?;
        self.elements.push(element);
        Ok(id)
    }

    /// A straight member from node `a` to node `b` split into `divisions` equal elements;
    /// returns the nodes along it, `a` and `b` included.
    pub fn add_member(
        &mut self,
        a: NodeId,
        b: NodeId,
        divisions: usize,
        template: &Element,
    ) -> Result<Vec<NodeId>, StructureError> {
        self.check_node(a)?;
        self.check_node(b)?;
        if divisions == 0 {
            return Err(StructureError::Model(
                "a member needs at least one element".into(),
            ));
        }
        let (xa, xb) = (self.nodes[a.0], self.nodes[b.0]);
        let mut along = vec![a];
        for i in 1..divisions {
            along.push(self.add_node(xa + (xb - xa) * (i as f64 / divisions as f64)));
        }
        along.push(b);
        for w in along.windows(2) {
            self.add_element(Element {
                nodes: [w[0], w[1]],
                ..template.clone()
            })?;
        }
        Ok(along)
    }

    /// Make `slave` follow `master` with the given released motions (see the module docs).
    pub fn add_link(
        &mut self,
        master: NodeId,
        slave: NodeId,
        released: Vec<[f64; 6]>,
    ) -> Result<LinkId, StructureError> {
        self.check_node(master)?;
        self.check_node(slave)?;
        if master == slave {
            return Err(StructureError::Model(format!(
                "node {} cannot be linked to itself",
                slave.0
            )));
        }
        let followed = self.followers.0.get(slave.0).copied().unwrap_or(false);
        if let Some(k) = followed
            .then(|| self.links.iter().position(|l| l.slave == slave))
            .flatten()
        {
            return Err(StructureError::Model(format!(
                "node {} already follows a master (link {k}); a node has at most one",
                slave.0
            )));
        }
        // Released motions must be independent: Gram determinant by Cholesky.
        let r = released.len();
        if r > 6 || released.iter().flatten().any(|x| !x.is_finite()) {
            return Err(StructureError::Model(
                "a link releases at most six finite motions".into(),
            ));
        }
        let gram = nalgebra::DMatrix::from_fn(r, r, |i, j| {
            (0..6).map(|k| released[i][k] * released[j][k]).sum::<f64>()
        });
        let scale = (0..r).map(|i| gram[(i, i)]).fold(0.0, f64::max);
        let independent = r == 0
            || (scale > 0.0
                && nalgebra::Cholesky::new(gram / scale)
                    .is_some_and(|c| c.l().diagonal().iter().all(|d| *d > 1e-6)));
        if !independent {
            return Err(StructureError::Model(format!(
                "the released motions of the link {} → {} are zero or dependent",
                master.0, slave.0
            )));
        }
        if self.followers.0.len() <= slave.0 {
            self.followers.0.resize(slave.0 + 1, false);
        }
        self.followers.0[slave.0] = true;
        self.links.push(Link {
            master,
            slave,
            released,
        });
        Ok(LinkId(self.links.len() - 1))
    }

    /// Fix freedoms of a node (added to any already fixed).
    pub fn support(&mut self, node: NodeId, fixed: [bool; 6]) -> Result<(), StructureError> {
        self.check_node(node)?;
        match self.supports.iter_mut().find(|(n, _)| *n == node) {
            Some((_, f)) => f.iter_mut().zip(fixed).for_each(|(a, b)| *a |= b),
            None => self.supports.push((node, fixed)),
        }
        Ok(())
    }

    /// Add a load case; refuses unknown nodes, non-finite values and a repeated name.
    pub fn add_case(&mut self, case: LoadCase) -> Result<(), StructureError> {
        let bad = |reason: String| StructureError::Load {
            case: case.name.clone(),
            reason,
        };
        if self.cases.iter().any(|c| c.name == case.name) {
            return Err(bad("a case of this name exists already".into()));
        }
        for l in &case.nodal {
            if l.node.0 >= self.nodes.len() {
                return Err(bad(format!("node {} does not exist", l.node.0)));
            }
            if l.force
                .iter()
                .chain(l.moment.iter())
                .any(|x| !x.is_finite())
            {
                return Err(bad(format!("a load at node {} is not finite", l.node.0)));
            }
        }
        if case
            .acceleration
            .is_some_and(|a| a.iter().any(|x| !x.is_finite()))
        {
            return Err(bad("the acceleration is not finite".into()));
        }
        self.cases.push(case);
        Ok(())
    }

    /// The element's geometry and matrices maker.
    pub fn frame(&self, id: ElementId) -> Result<Frame, StructureError> {
        self.frame_of(id, &self.elements[id.0])
    }

    fn frame_of(&self, id: ElementId, e: &Element) -> Result<Frame, StructureError> {
        Frame::new(
            id,
            &self.nodes[e.nodes[0].0],
            &self.nodes[e.nodes[1].0],
            e.reference,
            e.section,
            e.material,
            e.theory,
        )
    }

    /// Total mass of the elements (kg).
    pub fn mass(&self) -> Result<f64, StructureError> {
        (0..self.elements.len())
            .map(|i| self.frame(ElementId(i)).map(|f| f.mass()))
            .sum()
    }
}
