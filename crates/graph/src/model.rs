//! The resolved mechanism: bodies, joints with symbolic geometry, points, inputs and params.
//!
//! Geometry stays symbolic (expression trees of the params) so that loop equations can be
//! printed in terms of the design parameters and so that the same file can be evaluated with
//! `f64` or with dual numbers (exact design sensitivities). Evaluation is generic over
//! [`Scalar`].

use crate::error::{ErrorKind, GraphError, Result, Span};
use crate::expr::{Expr, SharedEval};
use crate::ids::{BodyId, JointId};
use nalgebra::Vector3;
use screwkit_screw::{Scalar, Twist};
use std::collections::HashMap;

/// A point or direction whose coordinates are expressions of the params.
pub type Vec3Expr = [Expr; 3];

/// The seven joint kinds of the format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum JointKind {
    /// One rotation about `axis` through `at`.
    Revolute,
    /// One translation along `axis`.
    Prismatic,
    /// A screw motion about `axis` through `at`: `pitch` metres of translation per radian.
    Helical,
    /// A rotation about `axis` through `at`, then a translation along it (two freedoms).
    Cylindrical,
    /// Two rotations through `at`, about the first then the second of `axes` (a Hooke joint).
    Universal,
    /// Three rotations about world x, y, z through the centre `at` (a ball joint).
    Spherical,
    /// A weld: no freedom, six constraints. Its two bodies keep their reference relative pose;
    /// `at` is where they are joined (the structure's link, the drawings' joint).
    Fixed,
}

impl JointKind {
    /// Every kind, in the order of the format's documentation.
    pub const ALL: [JointKind; 7] = [
        JointKind::Revolute,
        JointKind::Prismatic,
        JointKind::Helical,
        JointKind::Cylindrical,
        JointKind::Universal,
        JointKind::Spherical,
        JointKind::Fixed,
    ];

    /// The kind's name in a graph file (`kind = "revolute"`).
    pub fn name(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
            JointKind::Helical => "helical",
            JointKind::Cylindrical => "cylindrical",
            JointKind::Universal => "universal",
            JointKind::Spherical => "spherical",
            JointKind::Fixed => "fixed",
        }
    }

    /// The kind a graph file names, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }

    /// Whether freedom `index` of a joint of this kind is a translation (prismatic, or a
    /// cylindrical joint's second freedom) rather than a rotation.
    pub fn is_translation(self, index: usize) -> bool {
        matches!(
            (self, index),
            (JointKind::Prismatic, _) | (JointKind::Cylindrical, 1)
        )
    }

    /// Number of freedoms (joint variables): the relative motions this joint permits.
    pub fn freedoms(self) -> usize {
        match self {
            JointKind::Fixed => 0,
            JointKind::Revolute | JointKind::Prismatic | JointKind::Helical => 1,
            JointKind::Cylindrical | JointKind::Universal => 2,
            JointKind::Spherical => 3,
        }
    }
}

/// A joint: an edge of the mechanism graph.
#[derive(Debug, Clone)]
pub struct Joint {
    /// The joint's id (unique; joint `O` of a module's copy k is `O#k`).
    pub id: String,
    /// Its kind.
    pub kind: JointKind,
    /// `[body_a, body_b]`: the joint's rates are the motion of `body_b` relative to `body_a`.
    pub bodies: [BodyId; 2],
    /// A point on the axis (the centre of a spherical joint).
    pub at: Vec3Expr,
    /// The axis direction, as written (not normalised): revolute, prismatic, helical,
    /// cylindrical.
    pub axis: Option<Vec3Expr>,
    /// The two axes of a universal joint, the first on `body_a`'s side.
    pub axes: Option<[Vec3Expr; 2]>,
    /// Helical pitch in metres per radian.
    pub pitch: Option<Expr>,
    /// Where the joint is defined in the file (its id, or its table).
    pub span: Span,
}

/// A named point fixed to a body, whose motion is reported.
#[derive(Debug, Clone)]
pub struct Point {
    /// The point's id (unique; point `A` of a module's copy k is `A#k`).
    pub id: String,
    /// The body it is fixed to.
    pub body: BodyId,
    /// Where it is in the reference configuration (world frame, metres).
    pub at: Vec3Expr,
    /// Where the point is defined in the file.
    pub span: Span,
}

/// A design parameter: its defining expression (of earlier params) and its value.
#[derive(Debug, Clone)]
pub struct Param {
    /// The param's name.
    pub name: String,
    /// Its defining expression, of earlier params.
    pub expr: Expr,
    /// Its value, evaluated (with `--param` overrides applied).
    pub value: f64,
    /// Set from the command line rather than the file.
    pub overridden: bool,
    /// Where it is defined in the file (`None` when overridden from the command line).
    pub span: Option<Span>,
}

/// A mechanism graph, resolved and validated.
#[derive(Debug, Clone)]
pub struct Mechanism {
    /// The mechanism's `name`.
    pub name: String,
    /// The file it came from, for messages.
    pub file: String,
    /// The fixed body: the frame every pose is relative to.
    pub ground: BodyId,
    /// Body names, numbered by first mention (top-level joints, then modules in order).
    pub bodies: Vec<String>,
    /// Joints in file order (module copies expanded); each one edge of the graph.
    pub joints: Vec<Joint>,
    /// Named points in file order.
    pub points: Vec<Point>,
    /// Actuated joints, in the order of `[input]`.
    pub inputs: Vec<JointId>,
    /// Params in evaluation order (every param after those it uses).
    pub params: Vec<Param>,
    /// The `[structure]` table, when the file has one.
    pub structure: Option<crate::structure::StructureSpec>,
    /// `[[body]]` mass properties and `[dynamics]` (empty when the file has neither).
    pub dynamics: crate::dynamics::DynamicsSpec,
}

impl Mechanism {
    /// Number of freedoms (joint variables) of all joints together.
    pub fn freedoms(&self) -> usize {
        self.joints.iter().map(|j| j.kind.freedoms()).sum()
    }

    /// Column offset of each joint's first freedom in a joints-by-freedoms layout.
    pub fn freedom_offsets(&self) -> Vec<usize> {
        let mut offsets = Vec::with_capacity(self.joints.len());
        let mut next = 0;
        for j in &self.joints {
            offsets.push(next);
            next += j.kind.freedoms();
        }
        offsets
    }

    /// The body named `name`, if any.
    pub fn body_index(&self, name: &str) -> Option<BodyId> {
        self.bodies.iter().position(|b| b == name).map(BodyId::new)
    }

    /// The joint with id `id`, if any.
    pub fn joint_index(&self, id: &str) -> Option<JointId> {
        self.joints
            .iter()
            .position(|j| j.id == id)
            .map(JointId::new)
    }

    /// Every body's id, in order.
    pub fn body_ids(&self) -> impl ExactSizeIterator<Item = BodyId> + use<> {
        (0..self.bodies.len()).map(BodyId::new)
    }

    /// Every joint's id, in order.
    pub fn joint_ids(&self) -> impl ExactSizeIterator<Item = JointId> + use<> {
        (0..self.joints.len()).map(JointId::new)
    }

    /// The param named `name`, if any.
    pub fn param(&self, name: &str) -> Option<&Param> {
        self.params.iter().find(|p| p.name == name)
    }

    /// The params' values in `T`, in [`Mechanism::params`] order. `leaf` may pin a param to a
    /// value of its own (e.g. a dual number seeded for a sensitivity); every other param is
    /// evaluated from its expression, so derivatives flow to the params that depend on it.
    pub fn param_values<T: Scalar>(&self, leaf: &dyn Fn(&Param) -> Option<T>) -> Result<Vec<T>> {
        let mut values: Vec<T> = Vec::with_capacity(self.params.len());
        let index = self.param_index();
        for p in &self.params {
            let v = match leaf(p) {
                Some(v) => v,
                None => eval(&p.expr, &index, &values)?,
            };
            values.push(v);
        }
        Ok(values)
    }

    /// The params' values as `f64`.
    pub fn param_values_f64(&self) -> Vec<f64> {
        self.params.iter().map(|p| p.value).collect()
    }

    pub(crate) fn param_index(&self) -> HashMap<&str, usize> {
        self.params
            .iter()
            .enumerate()
            .map(|(i, p)| (p.name.as_str(), i))
            .collect()
    }

    /// Every joint's unit screws in the reference configuration (world frame), one per freedom:
    /// revolute, prismatic, helical one; cylindrical the rotation then the translation;
    /// universal the first then the second axis; spherical rotations about world x, y, z
    /// through the centre. Positive for `bodies[1]` relative to `bodies[0]`.
    pub fn joint_twists<T: Scalar>(&self, params: &[T]) -> Result<Vec<Vec<Twist<T>>>> {
        let index = self.param_index();
        let vars = param_lookup(&index, params);
        let mut shared = SharedEval::new(&vars);
        self.joints
            .iter()
            .map(|j| {
                let at = eval3_shared(&j.at, &mut shared)?;
                joint_twists_at(j, &at, &mut shared)
            })
            .collect()
    }

    /// Every point's position in the reference configuration (world frame).
    pub fn point_positions<T: Scalar>(&self, params: &[T]) -> Result<Vec<Vector3<T>>> {
        let index = self.param_index();
        let vars = param_lookup(&index, params);
        let mut shared = SharedEval::new(&vars);
        self.points
            .iter()
            .map(|p| eval3_shared(&p.at, &mut shared))
            .collect()
    }

    /// [`Self::joint_twists`] and [`Self::joint_positions`] together, each joint's `at`
    /// evaluated once (the rank decision needs both; the results are those of the two calls).
    pub fn joint_twists_and_positions<T: Scalar>(
        &self,
        params: &[T],
    ) -> Result<TwistsAndPositions<T>> {
        let index = self.param_index();
        let vars = param_lookup(&index, params);
        let mut shared = SharedEval::new(&vars);
        let mut twists = Vec::with_capacity(self.joints.len());
        let mut points = Vec::with_capacity(self.joints.len());
        for j in &self.joints {
            let at = eval3_shared(&j.at, &mut shared)?;
            twists.push(joint_twists_at(j, &at, &mut shared)?);
            points.push(at);
        }
        Ok((twists, points))
    }

    /// Every joint's `at` point in the reference configuration (world frame).
    pub fn joint_positions<T: Scalar>(&self, params: &[T]) -> Result<Vec<Vector3<T>>> {
        let index = self.param_index();
        let vars = param_lookup(&index, params);
        let mut shared = SharedEval::new(&vars);
        self.joints
            .iter()
            .map(|j| eval3_shared(&j.at, &mut shared))
            .collect()
    }

    /// Number of bodies, joints and independent loops (joints − bodies + 1, connected graph).
    pub fn loop_count(&self) -> usize {
        (self.joints.len() + 1).saturating_sub(self.bodies.len())
    }

    /// The Grübler–Kutzbach count 6(bodies − 1 − joints) + freedoms.
    pub fn gruebler_kutzbach(&self) -> i64 {
        6 * (self.bodies.len() as i64 - 1 - self.joints.len() as i64) + self.freedoms() as i64
    }
}

/// Every joint's unit screws and every joint's `at` point
/// ([`Mechanism::joint_twists_and_positions`]).
pub type TwistsAndPositions<T> = (Vec<Vec<Twist<T>>>, Vec<Vector3<T>>);

pub(crate) fn eval<T: Scalar>(e: &Expr, index: &HashMap<&str, usize>, values: &[T]) -> Result<T> {
    e.eval(&param_lookup(index, values))
        .map_err(|err| expression_error(e, err))
}

/// An expression without a value, as the graph's error.
fn expression_error(e: &Expr, err: crate::expr::EvalError) -> GraphError {
    GraphError::new(
        ErrorKind::ExpressionDomain,
        format!("expression `{e}`: {err}"),
    )
}

/// The params' values by name, for [`SharedEval`].
fn param_lookup<'a, T: Scalar>(
    index: &'a HashMap<&str, usize>,
    values: &'a [T],
) -> impl Fn(&str) -> Option<T> + 'a {
    move |name: &str| index.get(name).and_then(|&i| values.get(i).copied())
}

/// [`eval`] in a pass that evaluates each shared sub-expression once.
fn eval_shared<'e, T: Scalar>(e: &'e Expr, shared: &mut SharedEval<'e, T>) -> Result<T> {
    shared.eval(e).map_err(|err| expression_error(e, err))
}

/// [`eval3`] in a pass that evaluates each shared sub-expression once.
fn eval3_shared<'e, T: Scalar>(
    v: &'e Vec3Expr,
    shared: &mut SharedEval<'e, T>,
) -> Result<Vector3<T>> {
    Ok(Vector3::new(
        eval_shared(&v[0], shared)?,
        eval_shared(&v[1], shared)?,
        eval_shared(&v[2], shared)?,
    ))
}

pub(crate) fn eval3<T: Scalar>(
    v: &Vec3Expr,
    index: &HashMap<&str, usize>,
    values: &[T],
) -> Result<Vector3<T>> {
    Ok(Vector3::new(
        eval(&v[0], index, values)?,
        eval(&v[1], index, values)?,
        eval(&v[2], index, values)?,
    ))
}

/// A joint's unit screws, its `at` already evaluated.
fn joint_twists_at<'e, T: Scalar>(
    j: &'e Joint,
    at: &Vector3<T>,
    shared: &mut SharedEval<'e, T>,
) -> Result<Vec<Twist<T>>> {
    let at = *at;
    let axis = |a: &'e Option<Vec3Expr>, shared: &mut SharedEval<'e, T>| -> Result<Vector3<T>> {
        let a = a.as_ref().ok_or_else(|| {
            GraphError::new(
                ErrorKind::MissingField,
                format!("joint `{}` has no axis", j.id),
            )
        })?;
        eval3_shared(a, shared)
    };
    Ok(match j.kind {
        JointKind::Revolute => vec![Twist::revolute(&at, &axis(&j.axis, shared)?)],
        JointKind::Prismatic => vec![Twist::prismatic(&axis(&j.axis, shared)?)],
        JointKind::Helical => {
            let pitch = match &j.pitch {
                Some(p) => eval_shared(p, shared)?,
                None => T::zero(),
            };
            vec![Twist::helical(&at, &axis(&j.axis, shared)?, pitch)]
        }
        JointKind::Cylindrical => {
            let a = axis(&j.axis, shared)?;
            vec![Twist::revolute(&at, &a), Twist::prismatic(&a)]
        }
        JointKind::Universal => {
            let axes = j.axes.as_ref().ok_or_else(|| {
                GraphError::new(
                    ErrorKind::MissingField,
                    format!("joint `{}` has no axes", j.id),
                )
            })?;
            vec![
                Twist::revolute(&at, &eval3_shared(&axes[0], shared)?),
                Twist::revolute(&at, &eval3_shared(&axes[1], shared)?),
            ]
        }
        JointKind::Fixed => Vec::new(),
        JointKind::Spherical => (0..3)
            .map(|i| {
                let mut e = Vector3::zeros();
                e[i] = T::one();
                Twist::revolute(&at, &e)
            })
            .collect(),
    })
}
