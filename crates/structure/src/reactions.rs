//! The joint wrenches of a moving overconstrained mechanism from its members' elasticity: the
//! compliant solution the contract asks for where the rigid-body reactions are not unique
//! (`shared/design/dynamics.md`, "Outputs"; the rigid ones are
//! [`screwkit_kinematics::dynamics::reactions`]).
//!
//! **The problem.** At the solved configuration the mechanism becomes its frame model
//! ([`crate::from_mechanism::build`]: members as beams, joints as links releasing their
//! freedoms, the ground's sites clamped) with every input freedom *held*, so that the input's
//! link carries the drive force; a mechanism of mobility n with its n inputs held is a
//! structure. Each moving body is loaded with the d'Alembert wrench −W_b (minus what the body
//! needs to follow its motion: inertia and weight, [`DriveState::wrenches`]), and the linear
//! static problem is solved. The wrench each joint's link transmits is its reaction. The file's
//! latched joints, extra supports and load cases are the static study's and are left out: the
//! mechanism moves, and only the ground holds it.
//!
//! **Where the load goes.** Each body's wrench is applied at one node, the body's anchor node
//! nearest its centre of mass (moved there exactly: force −f, moment about the node). Why not
//! spread along the members: a `[[body]]` table gives the resultant only (the distribution of
//! the mass along the body is not in the file), and the resultant is what the rigid-body
//! equations balance, so every body stays in equilibrium with the same W_b as the minimum-norm
//! solution, and the two differ only by states of self-stress. Where the load sits inside an
//! elastic body changes that body's own bending, which shifts the split of the redundant
//! wrenches by the body's compliance between the two points: nothing for rigid bodies, a local
//! effect for members.
//!
//! **Reading a link's wrench.** A link carries its slave node rigidly, so the wrench it applies
//! to the slave is what the slave's side needs: the forces the slave node puts into its
//! elements (Kₑ uₑ, no element loads here), minus the load applied at the node, plus what the
//! slave passes on to the links it is master of (carried to its position). Done from the
//! forest's leaves to its roots. The wrench has no power on the link's released motions at
//! equilibrium; that residual is reported ([`CompliantReactions::release_residual`]).
//!
//! Determinate joints (no state of self-stress loads them) come out as the rigid-body ones:
//! both solve the same equilibrium, and what is not fixed by it is only the self-stress.

use crate::analysis::solve_static;
use crate::assembly;
use crate::from_mechanism::{BuildError, build, link_of};
use crate::model::{LoadCase, NodalLoad, NodeId};
use nalgebra::Vector3;
use screwkit_graph::{Anchor, ErrorKind, GraphError, JointId, Mechanism};
use screwkit_kinematics::dynamics::{DriveState, InverseDynamics, Reactions};
use screwkit_kinematics::{Kinematics, MotionState};

/// A joint's compliant wrench: on its second body, from its first, at the rigid reaction's
/// point (the joint's `at` point in this configuration), world axes.
#[derive(Debug, Clone, PartialEq)]
pub struct CompliantReaction {
    /// The joint's id.
    pub joint: String,
    /// Where the wrench is reduced (m, world axes).
    pub point: Vector3<f64>,
    /// N.
    pub force: Vector3<f64>,
    /// About `point`, N·m.
    pub moment: Vector3<f64>,
}

/// Every joint's compliant wrench, in file order, with the checks of the static solve.
#[derive(Debug, Clone, PartialEq)]
pub struct CompliantReactions {
    /// One per joint, in file order.
    pub joints: Vec<CompliantReaction>,
    /// ‖f − K u‖ / ‖f‖ of the static solve.
    pub residual: f64,
    /// The largest power of a joint's wrench on one of its released unit motions, relative to
    /// the largest |f| L + |m| of any joint (L the mechanism's length scale): zero at
    /// equilibrium, roundoff in practice.
    pub release_residual: f64,
    /// The stiffness's smallest relative eigenvalue (≈ 1/condition number).
    pub smallest_relative_eigenvalue: f64,
    /// Nodes, elements and links of the frame model.
    pub size: [usize; 3],
}

/// The compliant joint wrenches of `m` (which must have a `[structure]` table) at `state`, a
/// motion state of `k`, under the drive state `drive` of `inv`; `rigid` gives the points the
/// moments are taken about.
pub fn compliant_reactions(
    m: &Mechanism,
    k: &Kinematics,
    inv: &InverseDynamics,
    state: &MotionState,
    drive: &DriveState,
    rigid: &Reactions,
) -> Result<CompliantReactions, BuildError> {
    let mut all = compliant_reactions_of_cases(m, k, inv, state, &[drive], rigid)?;
    Ok(all.pop().expect("one case"))
}

/// The compliant joint wrenches of several load cases at one configuration, in the order of
/// `drives` (the same motion with and without gravity, or strokes of different speed through
/// the same configuration): one frame model and one factorisation of its stiffness serve them
/// all, each case its own right-hand side. Each case is what [`compliant_reactions`] gives.
pub fn compliant_reactions_of_cases(
    m: &Mechanism,
    k: &Kinematics,
    inv: &InverseDynamics,
    state: &MotionState,
    drives: &[&DriveState],
    rigid: &Reactions,
) -> Result<Vec<CompliantReactions>, BuildError> {
    let Some(file_spec) = &m.structure else {
        return Err(BuildError::Input(
            GraphError::new(
                ErrorKind::BadValue,
                format!(
                    "{}: the compliant joint wrenches need a [structure] table",
                    m.file
                ),
            )
            .help("add `[structure]` (its defaults: 40 × 2 mm al7075-T6 tubes)"),
        ));
    };
    let mut spec = file_spec.clone();
    spec.latched.clear();
    spec.supports.clear();
    spec.loads.clear();
    let mut s = build(m, k, &state.q, &spec)?;
    let joint_link: Vec<_> = (0..m.joints.len())
        .map(|j| link_of(&s, JointId::new(j)))
        .collect();
    let model = &mut s.model;

    // Hold the inputs: their link no longer releases them.
    let mut held: Vec<(usize, usize)> = (k.inputs.iter())
        .map(|&f| {
            let j = k.model.freedoms[f].joint;
            (j.index(), f.index() - k.model.joint_freedoms(j).start)
        })
        .collect();
    held.sort_unstable_by(|a, b| b.cmp(a));
    for (j, index) in held {
        if let Some(link) = joint_link[j] {
            model.links[link.0].released.remove(index);
        }
    }

    // Each moving body's d'Alembert wrench at its anchor node nearest its centre of mass.
    let mut carrier: Vec<Option<NodeId>> = vec![None; m.bodies.len()];
    for (b, c) in carrier.iter_mut().enumerate() {
        let com = state.bodies[b]
            .pose
            .transform_point(&inv.mass.bodies[b].com);
        *c = (s.body_anchors.iter())
            .filter(|(body, _, _)| body.index() == b)
            .map(|x| x.2)
            .min_by(|x, y| {
                let d = |n: &NodeId| (model.nodes[n.0] - com).norm();
                d(x).total_cmp(&d(y))
            });
    }
    for (i, drive) in drives.iter().enumerate() {
        let mut case = LoadCase::new(format!("d'Alembert {}", i + 1));
        for (b, w) in drive.wrenches.iter().enumerate() {
            if b == m.ground.index() || (w.f.norm() == 0.0 && w.m.norm() == 0.0) {
                continue;
            }
            let Some(node) = carrier[b] else {
                return Err(BuildError::Structure(crate::StructureError::Model(
                    format!("body `{}` has mass but no node to carry it", m.bodies[b]),
                )));
            };
            let x = model.nodes[node.0];
            case.nodal.push(NodalLoad {
                node,
                force: -w.f,
                moment: -(w.m - x.cross(&w.f)),
            });
        }
        model.add_case(case)?;
    }
    let solutions = solve_static(model)?;
    let frames = assembly::frames(model)?;
    let model = &*model;
    let n = model.nodes.len();

    // Links from the leaves to the roots (deepest slave first).
    let mut depth = vec![0usize; n];
    let mut master_of = vec![None; n];
    for (i, l) in model.links.iter().enumerate() {
        master_of[l.slave.0] = Some(i);
    }
    for (node, d) in depth.iter_mut().enumerate() {
        let mut at = node;
        while let Some(i) = master_of[at] {
            *d += 1;
            at = model.links[i].master.0;
        }
    }
    let mut order: Vec<usize> = (0..model.links.len()).collect();
    order.sort_by_key(|&i| std::cmp::Reverse(depth[model.links[i].slave.0]));

    let mut out = Vec::with_capacity(drives.len());
    for (solution, case) in solutions.iter().zip(&model.cases) {
        // What each node puts into its elements, and what is applied at it.
        let mut into = vec![[Vector3::zeros(); 2]; n];
        for (e, frame) in model.elements.iter().zip(&frames) {
            let u = nalgebra::SVector::<f64, 12>::from_fn(|i, _| {
                solution.displacements[e.nodes[i / 6].0][i % 6]
            });
            let f = frame.global_stiffness() * u;
            for end in 0..2 {
                let o = 6 * end;
                into[e.nodes[end].0][0] += Vector3::new(f[o], f[o + 1], f[o + 2]);
                into[e.nodes[end].0][1] += Vector3::new(f[o + 3], f[o + 4], f[o + 5]);
            }
        }
        for l in &case.nodal {
            into[l.node.0][0] -= l.force;
            into[l.node.0][1] -= l.moment;
        }

        // Links from the leaves up: a slave's wrench is what its side needs, and its master then
        // needs that too, carried to the master's position.
        let mut carried = vec![[Vector3::zeros(); 2]; model.links.len()];
        for &i in &order {
            let l = &model.links[i];
            let [f, mom] = into[l.slave.0];
            carried[i] = [f, mom];
            let arm = model.nodes[l.slave.0] - model.nodes[l.master.0];
            into[l.master.0][0] += f;
            into[l.master.0][1] += mom + arm.cross(&f);
        }

        let length = k.model.length_scale;
        let mut largest = 0.0f64;
        let mut release = 0.0f64;
        let mut joints = Vec::with_capacity(m.joints.len());
        for (j, joint) in m.joints.iter().enumerate() {
            let point = rigid.joints[j].point;
            let Some(link) = joint_link[j] else {
                return Err(BuildError::Structure(crate::StructureError::Model(
                    format!("joint `{}` has no link in the frame model", joint.id),
                )));
            };
            let l = &model.links[link.0];
            let [f, mom] = carried[link.0];
            for r in &l.released {
                let power = f.dot(&Vector3::new(r[0], r[1], r[2]))
                    + mom.dot(&Vector3::new(r[3], r[4], r[5]));
                let unit = Vector3::new(r[0], r[1], r[2]).norm() / length
                    + Vector3::new(r[3], r[4], r[5]).norm();
                release = release.max(power.abs() / unit.max(f64::MIN_POSITIVE));
            }
            largest = largest.max(f.norm() * length + mom.norm());
            // On the slave, about the node; the reaction is on the second body.
            let second = s
                .body_anchors
                .iter()
                .find(|(b, a, _)| *b == joint.bodies[1] && *a == Anchor::Joint(JointId::new(j)))
                .map(|x| x.2);
            let sign = if second == Some(l.slave) { 1.0 } else { -1.0 };
            let x = model.nodes[l.slave.0];
            let (force, moment) = (f * sign, (mom + (x - point).cross(&f)) * sign);
            joints.push(CompliantReaction {
                joint: joint.id.clone(),
                point,
                force,
                moment,
            });
        }
        out.push(CompliantReactions {
            joints,
            residual: solution.residual,
            release_residual: if largest > 0.0 {
                release / largest
            } else {
                0.0
            },
            smallest_relative_eigenvalue: solution.smallest_relative_eigenvalue,
            size: [model.nodes.len(), model.elements.len(), model.links.len()],
        });
    }
    Ok(out)
}
