//! Moving frames defined by points, and the exact relative kinematics of points and bodies in
//! them.
//!
//! A [`FrameSpec`] builds a right-handed orthonormal frame from named points of the mechanism:
//! an origin (the centroid of one or more points), a primary axis direction and a hint for a
//! second one. With [`Primary::X`] (the usual case): X = the primary direction normalised,
//! Z = the hint's component orthogonal to X, normalised, Y = Z × X. With [`Primary::Z`]:
//! Z = the primary direction, X = the hint's component orthogonal to Z, Y = Z × X. Directions
//! are [`Direction`]s: from one centroid of points to another, from the origin towards a
//! centroid, fixed in the ground, or fixed in a body.
//!
//! Relative kinematics are computed exactly, not by finite differences: along the path
//! q(t) = q + t q̇ + t²/2 q̈ every body pose and point is evaluated in `Dual2_64` by the forward
//! kinematics ([`body_poses`]), the frame is built from them in `Dual2_64`, and the first and
//! second time derivatives are read off (`v1`, `v2`). So for a point p with ground position
//! p(t) and a frame (o(t), R(t)) (R's columns the frame axes in ground coordinates):
//!
//! * relative position  r = Rᵀ (p − o),
//! * relative velocity  ṙ = d/dt [Rᵀ (p − o)]  (the derivative of the frame coordinates),
//! * relative acceleration r̈,
//!
//! and for a body b with rotation R_b(t), its rotation relative to the frame
//! R_rel = Rᵀ R_b, the relative angular velocity ω_rel = vee(Ṙ_rel R_relᵀ) and the relative
//! angular acceleration α_rel = dω_rel/dt = vee(skew(R̈_rel R_relᵀ)), both expressed in the
//! frame (ω_rel = Rᵀ(ω_b − ω_frame)). Everything is exact to roundoff at an assembled
//! configuration with consistent rates q̇, q̈ (from [`crate::Kinematics::motion`]).

use crate::model::{Geometry, KinematicModel, body_poses};
use nalgebra::{Matrix3, Vector3};
use num_dual::Dual2_64;
use screwkit_graph::BodyId;
use screwkit_screw::{Transform, vee};

type D2 = Dual2_64;

/// What can go wrong building a frame.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FrameError {
    /// A point name that the mechanism does not have.
    #[error("`{0}` is not a point of the mechanism")]
    UnknownPoint(String),
    /// A point or body index out of range.
    #[error("{what} index {index} is out of range (the mechanism has {count})")]
    BadIndex {
        /// `point` or `body`.
        what: &'static str,
        /// The index given.
        index: usize,
        /// How many there are.
        count: usize,
    },
    /// A centroid of no points.
    #[error("a frame origin or direction needs at least one point")]
    NoPoints,
    /// The primary direction vanishes, or the hint is parallel to it.
    #[error("the frame's {what} is degenerate (length {length:.3e})")]
    Degenerate {
        /// Which direction.
        what: &'static str,
        /// Its length before normalisation.
        length: f64,
    },
}

/// A direction used to build a frame.
#[derive(Debug, Clone, PartialEq)]
pub enum Direction {
    /// From the centroid of `from` to the centroid of `to` (point indices).
    Between {
        /// Point indices of the start.
        from: Vec<usize>,
        /// Point indices of the end.
        to: Vec<usize>,
    },
    /// From the frame's origin towards the centroid of these points.
    Toward(Vec<usize>),
    /// Fixed in the ground frame.
    Ground(Vector3<f64>),
    /// Fixed in a body: `direction` is given in ground coordinates at the reference
    /// configuration and turns with the body.
    Body {
        /// The body (index into the mechanism's bodies).
        body: BodyId,
        /// Ground coordinates at the reference.
        direction: Vector3<f64>,
    },
}

/// Which of the two given directions is kept exactly.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Primary {
    /// X is the first direction; Z is the hint made orthogonal to it.
    #[default]
    X,
    /// Z is the hint direction; X is the first direction made orthogonal to it.
    Z,
}

/// A frame defined by points: origin, an X direction and a Z direction (one of them exact, the
/// other orthogonalised, see [`Primary`]); Y = Z × X.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameSpec {
    /// Point indices whose centroid is the origin.
    pub origin: Vec<usize>,
    /// The X direction.
    pub x: Direction,
    /// The Z direction (the hint).
    pub z: Direction,
    /// Which of the two is kept exactly.
    pub primary: Primary,
}

impl FrameSpec {
    /// Origin at point `origin`, X from point `x_from` to `x_to`, Z the hint orthogonalised.
    pub fn from_points(origin: usize, x_from: usize, x_to: usize, z_hint: Direction) -> Self {
        Self {
            origin: vec![origin],
            x: Direction::Between {
                from: vec![x_from],
                to: vec![x_to],
            },
            z: z_hint,
            primary: Primary::X,
        }
    }

    /// [`Self::from_points`] by point names; a `z_toward` point gives the hint "from the origin
    /// towards that point".
    pub fn by_names(
        model: &KinematicModel,
        origin: &str,
        x_from: &str,
        x_to: &str,
        z_toward: &str,
    ) -> Result<Self, FrameError> {
        let p = |n: &str| point_index(model, n);
        Ok(Self::from_points(
            p(origin)?,
            p(x_from)?,
            p(x_to)?,
            Direction::Toward(vec![p(z_toward)?]),
        ))
    }

    fn check(&self, points: usize, bodies: usize) -> Result<(), FrameError> {
        let check_points = |v: &[usize]| -> Result<(), FrameError> {
            if v.is_empty() {
                return Err(FrameError::NoPoints);
            }
            for &i in v {
                if i >= points {
                    return Err(FrameError::BadIndex {
                        what: "point",
                        index: i,
                        count: points,
                    });
                }
            }
            Ok(())
        };
        check_points(&self.origin)?;
        for d in [&self.x, &self.z] {
            match d {
                Direction::Between { from, to } => {
                    check_points(from)?;
                    check_points(to)?;
                }
                Direction::Toward(v) => check_points(v)?,
                Direction::Ground(_) => {}
                Direction::Body { body, .. } => {
                    if body.index() >= bodies {
                        return Err(FrameError::BadIndex {
                            what: "body",
                            index: body.index(),
                            count: bodies,
                        });
                    }
                }
            }
        }
        Ok(())
    }
}

/// Index of a named point.
pub fn point_index(model: &KinematicModel, name: &str) -> Result<usize, FrameError> {
    model
        .point_ids
        .iter()
        .position(|p| p == name)
        .ok_or_else(|| FrameError::UnknownPoint(name.to_string()))
}

/// Every body pose and point along q(t) = q + t q̇ + t²/2 q̈, in `Dual2_64` (value, first and
/// second time derivative at t = 0), ground frame.
#[derive(Debug, Clone)]
pub struct PathState {
    /// Every body's pose, in the order of the mechanism's bodies.
    pub poses: Vec<Transform<D2>>,
    /// Every named point, in file order.
    pub points: Vec<Vector3<D2>>,
}

impl PathState {
    /// Forward kinematics of every body and named point along the path.
    pub fn new(
        model: &KinematicModel,
        geo: &Geometry<f64>,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
    ) -> Self {
        let geo2 = Geometry::<D2> {
            screws: geo.screws.iter().map(|s| s.map(D2::from)).collect(),
            points: geo.points.iter().map(|p| p.map(D2::from)).collect(),
        };
        let q2: Vec<D2> = (0..q.len()).map(|i| D2::new(q[i], qd[i], qdd[i])).collect();
        let poses = body_poses(model, &geo2, &q2);
        let points = model
            .point_body
            .iter()
            .zip(&geo2.points)
            .map(|(&b, p)| poses[b].transform_point(p))
            .collect();
        Self { poses, points }
    }

    fn centroid(&self, idx: &[usize]) -> Vector3<D2> {
        let mut c = Vector3::<D2>::zeros();
        for &i in idx {
            c += self.points[i];
        }
        c / D2::from(idx.len() as f64)
    }

    fn direction(&self, d: &Direction, origin: &Vector3<D2>) -> Vector3<D2> {
        match d {
            Direction::Between { from, to } => self.centroid(to) - self.centroid(from),
            Direction::Toward(p) => self.centroid(p) - origin,
            Direction::Ground(v) => v.map(D2::from),
            Direction::Body { body, direction } => {
                self.poses[*body].rotation * direction.map(D2::from)
            }
        }
    }

    /// The frame of `spec` along the path.
    pub fn frame(&self, spec: &FrameSpec) -> Result<MovingFrame, FrameError> {
        spec.check(self.points.len(), self.poses.len())?;
        let origin = self.centroid(&spec.origin);
        let dx = self.direction(&spec.x, &origin);
        let dz = self.direction(&spec.z, &origin);
        let (first, second) = match spec.primary {
            Primary::X => (dx, dz),
            Primary::Z => (dz, dx),
        };
        let scale = first.norm().re.max(second.norm().re).max(f64::MIN_POSITIVE);
        let n1 = first.norm();
        if n1.re.is_nan() || n1.re <= 1e-12 * scale {
            return Err(FrameError::Degenerate {
                what: "primary direction",
                length: n1.re,
            });
        }
        let e1 = first / n1;
        let ortho = second - e1 * e1.dot(&second);
        let n2 = ortho.norm();
        if n2.re.is_nan() || n2.re <= 1e-9 * second.norm().re.max(f64::MIN_POSITIVE) {
            return Err(FrameError::Degenerate {
                what: "hint (parallel to the primary direction)",
                length: n2.re,
            });
        }
        let e2 = ortho / n2;
        let (ex, ez) = match spec.primary {
            Primary::X => (e1, e2),
            Primary::Z => (e2, e1),
        };
        let ey = ez.cross(&ex);
        let axes = Matrix3::from_columns(&[ex, ey, ez]);
        Ok(MovingFrame { origin, axes })
    }

    /// Motion of point `i` relative to the frame (see [`MovingFrame::point`]).
    pub fn relative_point(&self, frame: &MovingFrame, i: usize) -> RelativePoint {
        frame.point(&self.points[i])
    }

    /// Rotation of body `b` relative to the frame (see [`MovingFrame::rotation`]).
    pub fn relative_body(&self, frame: &MovingFrame, b: BodyId) -> RelativeRotation {
        frame.rotation(&self.poses[b].rotation)
    }
}

/// Position, velocity and acceleration, in the frame's coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RelativePoint {
    /// m.
    pub position: Vector3<f64>,
    /// m/s.
    pub velocity: Vector3<f64>,
    /// m/s².
    pub acceleration: Vector3<f64>,
}

/// A rotation and its angular velocity and acceleration, relative to a frame and expressed in
/// it (or, for [`MovingFrame::absolute`], relative to and expressed in the ground).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RelativeRotation {
    /// The orientation: its columns are the body's axes in the frame's coordinates.
    pub rotation: Matrix3<f64>,
    /// rad/s.
    pub angular_velocity: Vector3<f64>,
    /// rad/s².
    pub angular_acceleration: Vector3<f64>,
}

/// A frame along a path: origin and axes (columns X, Y, Z in ground coordinates), in
/// `Dual2_64`.
#[derive(Debug, Clone)]
pub struct MovingFrame {
    /// Ground coordinates.
    pub origin: Vector3<D2>,
    /// Columns X, Y, Z in ground coordinates.
    pub axes: Matrix3<D2>,
}

fn parts(v: &Vector3<D2>) -> RelativePoint {
    RelativePoint {
        position: v.map(|c| c.re),
        velocity: v.map(|c| c.v1),
        acceleration: v.map(|c| c.v2),
    }
}

fn angular(r: &Matrix3<D2>) -> RelativeRotation {
    let r0 = r.map(|c| c.re);
    let r1 = r.map(|c| c.v1);
    let r2 = r.map(|c| c.v2);
    let skew = |m: Matrix3<f64>| (m - m.transpose()) * 0.5;
    let w = skew(r1 * r0.transpose());
    // d/dt(Ṙ Rᵀ) = R̈ Rᵀ + Ṙ Ṙᵀ; the second term is symmetric.
    let a = skew(r2 * r0.transpose() + r1 * r1.transpose());
    RelativeRotation {
        rotation: r0,
        angular_velocity: vee(&w),
        angular_acceleration: vee(&a),
    }
}

impl MovingFrame {
    /// Motion of a ground-frame point (in `Dual2_64`) relative to this frame: the frame
    /// coordinates Rᵀ(p − o) and their first two time derivatives.
    pub fn point(&self, p: &Vector3<D2>) -> RelativePoint {
        parts(&(self.axes.transpose() * (p - self.origin)))
    }

    /// A ground-frame direction (a free vector, in `Dual2_64`) in frame coordinates, with its
    /// time derivatives.
    pub fn vector(&self, v: &Vector3<D2>) -> RelativePoint {
        parts(&(self.axes.transpose() * v))
    }

    /// A body rotation (ground frame, `Dual2_64`) relative to this frame: Rᵀ R_b, with the
    /// relative angular velocity and acceleration expressed in the frame.
    pub fn rotation(&self, rb: &Matrix3<D2>) -> RelativeRotation {
        angular(&(self.axes.transpose() * rb))
    }

    /// The frame's own motion relative to the ground: its axes, angular velocity and
    /// acceleration (ground coordinates).
    pub fn absolute(&self) -> RelativeRotation {
        angular(&self.axes)
    }

    /// The origin's ground position, velocity and acceleration.
    pub fn origin_motion(&self) -> RelativePoint {
        parts(&self.origin)
    }
}

/// Relative motion of chosen points and bodies in one frame.
/// Every point and body of the mechanism relative to a moving frame.
#[derive(Debug, Clone)]
pub struct RelativeMotion {
    /// The frame's origin (ground position, velocity, acceleration).
    pub origin: RelativePoint,
    /// The frame's axes and angular motion relative to the ground.
    pub frame: RelativeRotation,
    /// Every named point, in file order.
    pub points: Vec<RelativePoint>,
    /// Every body, in the order of the mechanism's bodies.
    pub bodies: Vec<RelativeRotation>,
}

/// Relative motion of `points` and `bodies` (indices) in the frame `spec` at configuration `q`
/// with joint rates `qd` and accelerations `qdd` (all freedoms, e.g. from
/// [`crate::MotionState`]).
pub fn relative_motion(
    model: &KinematicModel,
    geo: &Geometry<f64>,
    spec: &FrameSpec,
    state: (&[f64], &[f64], &[f64]),
    points: &[usize],
    bodies: &[BodyId],
) -> Result<RelativeMotion, FrameError> {
    let (q, qd, qdd) = state;
    let path = PathState::new(model, geo, q, qd, qdd);
    let frame = path.frame(spec)?;
    let mut out_points = Vec::with_capacity(points.len());
    for &i in points {
        if i >= path.points.len() {
            return Err(FrameError::BadIndex {
                what: "point",
                index: i,
                count: path.points.len(),
            });
        }
        out_points.push(path.relative_point(&frame, i));
    }
    let mut out_bodies = Vec::with_capacity(bodies.len());
    for &b in bodies {
        if b.index() >= path.poses.len() {
            return Err(FrameError::BadIndex {
                what: "body",
                index: b.index(),
                count: path.poses.len(),
            });
        }
        out_bodies.push(path.relative_body(&frame, b));
    }
    Ok(RelativeMotion {
        origin: frame.origin_motion(),
        frame: frame.absolute(),
        points: out_points,
        bodies: out_bodies,
    })
}
