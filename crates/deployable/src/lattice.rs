//! Closed-form geometry of the TSDAM unit: link lengths from the paper's inputs (eqs. 1–4), the
//! rhombic lattice's node positions, widths and heights, and the ring radius.
//!
//! The unit is the reconstruction of `shared/design/tsdam-model.md`: a planar pantograph
//! lattice of ten diagonal bars plus two kneed chords, all in the unit's XZ plane, every pin
//! along Y. With `a = L1/2` and `φ` half the scissor angle (40° deployed, 6.27° stowed),
//! lattice node `(i, j)` is at
//!
//! ```text
//! x = (i − j)·(a/2)·sin φ,    z = (i + j)·(a/2)·cos φ
//! ```
//!
//! in the **unit frame** (origin at the central node O, X along E→Q, Z up, the paper's Sec. 6
//! frame). The knees are `B = (0, a cos φ + √(L3² − a² sin² φ))` and `H = −B`.
//!
//! Everything here is derived from those formulas and the paper's four numbers; nothing is
//! taken from a graph file or from the kinematics engine, so the tests of the graph files can
//! use it as an independent reference. Generic over [`Scalar`]: evaluate with `f64`, or with
//! dual numbers for exact derivatives (e.g. a node's velocity per unit of `φ̇`).

use nalgebra::Vector3;
use screwkit_screw::Scalar;

/// The paper's unit height between the chords at full deployment (m), Sec. 4.
pub const PAPER_HEIGHT: f64 = 5.09;
/// The paper's deployed angle between the scissors L1 and L2 (degrees), Sec. 3.
pub const PAPER_SCISSOR_DEG: f64 = 80.0;
/// The paper's deployed angle between the diagonal L1 and the chord (degrees), Sec. 3 / eq. 2.
pub const PAPER_CHORD_DEG: f64 = 50.0;
/// The paper's stowed angle between the scissors (degrees), Sec. 3 (so φ = 6.27°).
pub const PAPER_STOWED_SCISSOR_DEG: f64 = 12.54;

/// What can go wrong evaluating the lattice.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LatticeError {
    /// A design input is not a positive finite number (or an angle is not in (0°, 180°)).
    #[error("design input `{name}` = {value} is out of range: {expected}")]
    BadInput {
        /// The input's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The range it must be in.
        expected: &'static str,
    },
    /// The chords cannot reach: beyond the dead-centre lock the knees do not exist.
    #[error(
        "phi = {phi_deg}° is beyond the dead-centre lock at {lock_deg}°: the chords (L3 = {chord} m) cannot span the corners"
    )]
    BeyondLock {
        /// The half scissor angle asked for (deg).
        phi_deg: f64,
        /// The lock's half scissor angle (deg).
        lock_deg: f64,
        /// The chord length L3 (m).
        chord: f64,
    },
    /// A ring needs at least three units.
    #[error("a ring needs at least 3 units, got {0}")]
    TooFewUnits(usize),
}

/// The unit's link lengths from the paper's design inputs (eqs. 1–4), unrounded.
///
/// Table 1 of the paper prints these rounded to 1 cm (6.64, 2.14, 3.32, 1.66 m); every
/// computation here keeps the full values, so the graph files and the audit can be checked to
/// rounding precision.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TsdamDimensions<T> {
    /// Unit height between the (straight) chords at full deployment, m.
    pub height: T,
    /// Deployed angle between the scissors L1 and L2, rad (80°).
    pub scissor_angle: T,
    /// Deployed angle between the diagonal L1 and the chord, rad (50°).
    pub chord_angle: T,
    /// L1 = L2 = height / sin(chord angle), eq. 2.
    pub diagonal: T,
    /// L3 = L4 = L5 = L6 = (height/2)·tan(scissor angle / 2), eq. 1: the four chord halves.
    pub chord: T,
    /// L7 = L8 = L9 = L10 = L1/2, eq. 3: the side scissors.
    pub side: T,
    /// L11 = L12 = L13 = L14 = L7/2, eq. 4: the supporting links.
    pub support: T,
}

impl TsdamDimensions<f64> {
    /// The paper's unit: height 5.09 m, 80° between the scissors, 50° between L1 and the chord.
    ///
    /// L1 = 5.09/sin 50° = 6.6445 m, L3 = 2.545·tan 40° = 2.1355 m, L7 = 3.3223 m,
    /// L11 = 1.6611 m.
    pub fn from_paper() -> Self {
        let deg = std::f64::consts::PI / 180.0;
        let height = PAPER_HEIGHT;
        let scissor_angle = PAPER_SCISSOR_DEG * deg;
        let chord_angle = PAPER_CHORD_DEG * deg;
        Self::from_valid_inputs(height, scissor_angle, chord_angle)
    }
}

impl<T: Scalar> TsdamDimensions<T> {
    /// The lengths from a height and the two deployed angles (radians), by eqs. 1–4.
    ///
    /// The paper's two angles are not independent in its own geometry: the chord is straight
    /// at full deployment exactly when `chord_angle = 90° − scissor_angle/2` (50° = 90° − 40°).
    /// Other values are accepted (the equations still define lengths), and
    /// [`Self::lock_half_angle`] then differs from `scissor_angle/2`.
    pub fn new(height: T, scissor_angle: T, chord_angle: T) -> Result<Self, LatticeError> {
        let pi = std::f64::consts::PI;
        check_range(
            "height",
            height.value(),
            0.0,
            f64::INFINITY,
            "a positive length in m",
        )?;
        check_range(
            "scissor_angle",
            scissor_angle.value(),
            0.0,
            pi,
            "an angle in (0, pi) rad",
        )?;
        check_range(
            "chord_angle",
            chord_angle.value(),
            0.0,
            pi,
            "an angle in (0, pi) rad",
        )?;
        Ok(Self::from_valid_inputs(height, scissor_angle, chord_angle))
    }

    fn from_valid_inputs(height: T, scissor_angle: T, chord_angle: T) -> Self {
        let two = T::cst(2.0);
        let diagonal = height / chord_angle.sin();
        let chord = height / two * (scissor_angle / two).tan();
        let side = diagonal / two;
        let support = side / two;
        Self {
            height,
            scissor_angle,
            chord_angle,
            diagonal,
            chord,
            side,
            support,
        }
    }

    /// The length of link `Ln`, `n` = 1…14 (the paper's Table 1 numbering); `None` otherwise.
    pub fn link(&self, n: usize) -> Option<T> {
        match n {
            1 | 2 => Some(self.diagonal),
            3..=6 => Some(self.chord),
            7..=10 => Some(self.side),
            11..=14 => Some(self.support),
            _ => None,
        }
    }

    /// All fourteen lengths, L1 first.
    pub fn links(&self) -> [T; 14] {
        let (d, c, s, p) = (self.diagonal, self.chord, self.side, self.support);
        [d, d, c, c, c, c, s, s, s, s, p, p, p, p]
    }

    /// `a = L1/2`: the length of two lattice cells along a diagonal (centre O to a corner).
    pub fn a(&self) -> T {
        self.diagonal / T::cst(2.0)
    }

    /// The half scissor angle at which the chords are straight, `asin(L3/a)`: the dead-centre
    /// lock (40° for the paper's unit, since a·sin 40° = (5.09/2)·tan 40° = L3). Beyond it the
    /// chords cannot span the corners. `π/2` if the chords are longer than `a` (never locks).
    pub fn lock_half_angle(&self) -> T {
        let ratio = self.chord / self.a();
        if ratio.value() >= 1.0 {
            T::frac_pi_2()
        } else {
            ratio.asin()
        }
    }

    /// Position of a lattice node `(i, j)` at half scissor angle `phi`, unit frame:
    /// `((i − j)(a/2) sin φ, 0, (i + j)(a/2) cos φ)`.
    pub fn lattice_point(&self, i: i32, j: i32, phi: T) -> Vector3<T> {
        let half_a = self.a() / T::cst(2.0);
        let x = T::cst(f64::from(i - j)) * half_a * phi.sin();
        let z = T::cst(f64::from(i + j)) * half_a * phi.cos();
        Vector3::new(x, T::zero(), z)
    }

    /// How far the knee B stands above the top corners A, C: `√(L3² − a² sin² φ)`; zero at the
    /// lock. Rounding-level negatives of the radicand (the paper's lock, where `a sin 40°` and
    /// `L3` agree to one ulp) count as the lock itself; larger ones are an error.
    pub fn knee_rise(&self, phi: T) -> Result<T, LatticeError> {
        let half_width = self.a() * phi.sin();
        let radicand = self.chord * self.chord - half_width * half_width;
        let scale = (self.chord * self.chord).value();
        let r = radicand.value();
        if r >= 0.0 {
            Ok(radicand.sqrt())
        } else if r >= -64.0 * f64::EPSILON * scale {
            // At the lock: the exact value is 0 (its derivative in phi is infinite there, which
            // a dual number cannot carry; the value is what matters).
            Ok(T::zero())
        } else {
            Err(LatticeError::BeyondLock {
                phi_deg: phi.value().to_degrees(),
                lock_deg: self.lock_half_angle().value().to_degrees(),
                chord: self.chord.value(),
            })
        }
    }

    /// Position of `node` at half scissor angle `phi`, in the unit frame (origin O, X along
    /// E→Q, Z up; the unit lies in y = 0). Lattice nodes never fail; the knees B and H fail
    /// beyond the lock.
    pub fn node_position(&self, node: Node, phi: T) -> Result<Vector3<T>, LatticeError> {
        match node.lattice_index() {
            Some((i, j)) => Ok(self.lattice_point(i, j, phi)),
            None => {
                let zb = self.a() * phi.cos() + self.knee_rise(phi)?;
                let z = if node == Node::H { -zb } else { zb };
                Ok(Vector3::new(T::zero(), T::zero(), z))
            }
        }
    }

    /// Width between the unit's edge lines E–E2 and Q–Q2: `W = 3a sin φ` (nodes with
    /// i − j = ∓3). This is the side of the ring's polygon.
    pub fn width(&self, phi: T) -> T {
        T::cst(3.0) * self.a() * phi.sin()
    }

    /// Width between the corners A and C (= G to I): `2a sin φ`, the span of a chord.
    pub fn corner_width(&self, phi: T) -> T {
        T::cst(2.0) * self.a() * phi.sin()
    }

    /// Height between the chords measured at their ends (corner A or C to G or I):
    /// `2a cos φ`. At the lock the chords are straight and this is the unit height of the
    /// paper (5.09 m); it is also the paper's eqs. 5–6 `L√(2(1 + cos θ))` with L = a = L7.
    pub fn height_between_chords(&self, phi: T) -> T {
        T::cst(2.0) * self.a() * phi.cos()
    }

    /// Overall height, knee B to knee H: `2(a cos φ + √(L3² − a² sin² φ))`; the knees fold
    /// outward when stowing, so this grows as the unit closes.
    pub fn overall_height(&self, phi: T) -> Result<T, LatticeError> {
        Ok(T::cst(2.0) * (self.a() * phi.cos() + self.knee_rise(phi)?))
    }

    /// Height of an edge line, E to E2 (= Q to Q2): `a cos φ`. Where ring units join, both
    /// sides' edges must have it equal, which is what forces one common φ on the ring.
    pub fn edge_height(&self, phi: T) -> T {
        self.a() * phi.cos()
    }

    /// Distance of each unit plane from the ring axis for `units` units: the apothem of the
    /// regular polygon of side W, `r = (W/2)/tan(π/N)`.
    pub fn ring_radius(&self, units: usize, phi: T) -> Result<T, LatticeError> {
        let half_angle = ring_half_angle::<T>(units)?;
        Ok(self.width(phi) / T::cst(2.0) / half_angle.tan())
    }

    /// Distance of the shared edges (the polygon's vertices) from the ring axis:
    /// `(W/2)/sin(π/N)`; twice this is the ring's diameter across its vertices.
    pub fn ring_vertex_radius(&self, units: usize, phi: T) -> Result<T, LatticeError> {
        let half_angle = ring_half_angle::<T>(units)?;
        Ok(self.width(phi) / T::cst(2.0) / half_angle.sin())
    }
}

fn ring_half_angle<T: Scalar>(units: usize) -> Result<T, LatticeError> {
    if units < 3 {
        return Err(LatticeError::TooFewUnits(units));
    }
    // Exact for any count a ring can have (f64 holds every integer below 2^53).
    Ok(T::pi() / T::cst(units as f64))
}

fn check_range(
    name: &'static str,
    value: f64,
    low: f64,
    high: f64,
    expected: &'static str,
) -> Result<(), LatticeError> {
    if value.is_finite() && value > low && value < high {
        Ok(())
    } else {
        Err(LatticeError::BadInput {
            name,
            value,
            expected,
        })
    }
}

/// The paper's node letters (Sec. 6, Figs. 12–16, Table 6) plus the reconstruction's E2, Q2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Node {
    /// Centre (0, 0): the pivot of the central scissor L1 × L2.
    O,
    /// Top-left corner (0, 2): end of L2, chord half L3, supporting link L11.
    A,
    /// Top knee: L3 × L4.
    B,
    /// Top-right corner (2, 0): end of L1, chord half L4, supporting link L13.
    C,
    /// Left side pivot (−1, 1): L7 × L8.
    D,
    /// Upper left edge node (−1, 2): end of L8 and L11.
    E,
    /// Lower left edge node (−2, 1): end of L7 and L12.
    E2,
    /// Right side pivot (1, −1): L9 × L10.
    F,
    /// Bottom-left corner (−2, 0): end of L1, chord half L5, supporting link L12.
    G,
    /// Bottom knee: L5 × L6.
    H,
    /// Bottom-right corner (0, −2): end of L2, chord half L6, supporting link L14.
    I,
    /// Upper right quarter point (1, 0) of L1: L1 × L9.
    K,
    /// Lower right quarter point (0, −1) of L2: L2 × L10.
    L,
    /// Upper left quarter point (0, 1) of L2: L2 × L7.
    M,
    /// Lower left quarter point (−1, 0) of L1: L1 × L8.
    N,
    /// Upper right edge node (2, −1): end of L10 and L13.
    Q,
    /// Lower right edge node (1, −2): end of L9 and L14.
    Q2,
}

impl Node {
    /// Every node, in the paper's alphabetical order with E2 after E and Q2 after Q.
    pub const ALL: [Node; 17] = [
        Node::O,
        Node::A,
        Node::B,
        Node::C,
        Node::D,
        Node::E,
        Node::E2,
        Node::F,
        Node::G,
        Node::H,
        Node::I,
        Node::K,
        Node::L,
        Node::M,
        Node::N,
        Node::Q,
        Node::Q2,
    ];

    /// The node's letter as the paper and the graph files write it.
    pub fn name(self) -> &'static str {
        match self {
            Node::O => "O",
            Node::A => "A",
            Node::B => "B",
            Node::C => "C",
            Node::D => "D",
            Node::E => "E",
            Node::E2 => "E2",
            Node::F => "F",
            Node::G => "G",
            Node::H => "H",
            Node::I => "I",
            Node::K => "K",
            Node::L => "L",
            Node::M => "M",
            Node::N => "N",
            Node::Q => "Q",
            Node::Q2 => "Q2",
        }
    }

    /// The node with this letter.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|n| n.name() == name)
    }

    /// Lattice indices `(i, j)`: `i` counts cells along L1 (towards C), `j` along L2 (towards
    /// A). `None` for the knees B and H, which are off the lattice.
    pub fn lattice_index(self) -> Option<(i32, i32)> {
        match self {
            Node::O => Some((0, 0)),
            Node::A => Some((0, 2)),
            Node::C => Some((2, 0)),
            Node::G => Some((-2, 0)),
            Node::I => Some((0, -2)),
            Node::M => Some((0, 1)),
            Node::N => Some((-1, 0)),
            Node::K => Some((1, 0)),
            Node::L => Some((0, -1)),
            Node::D => Some((-1, 1)),
            Node::F => Some((1, -1)),
            Node::E => Some((-1, 2)),
            Node::E2 => Some((-2, 1)),
            Node::Q => Some((2, -1)),
            Node::Q2 => Some((1, -2)),
            Node::B | Node::H => None,
        }
    }
}

/// The unit's bars as the reconstruction lays them out: link number, and the nodes along it
/// from one end to the other (the ends first and last). The source of truth for "which joints
/// are the ends of which bar" in tests and reports.
pub const BARS: [(usize, &[Node]); 14] = [
    (1, &[Node::G, Node::N, Node::O, Node::K, Node::C]),
    (2, &[Node::I, Node::L, Node::O, Node::M, Node::A]),
    (3, &[Node::A, Node::B]),
    (4, &[Node::B, Node::C]),
    (5, &[Node::G, Node::H]),
    (6, &[Node::H, Node::I]),
    (7, &[Node::M, Node::D, Node::E2]),
    (8, &[Node::N, Node::D, Node::E]),
    (9, &[Node::K, Node::F, Node::Q2]),
    (10, &[Node::L, Node::F, Node::Q]),
    (11, &[Node::E, Node::A]),
    (12, &[Node::E2, Node::G]),
    (13, &[Node::Q, Node::C]),
    (14, &[Node::Q2, Node::I]),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for n in Node::ALL {
            assert_eq!(Node::from_name(n.name()), Some(n));
        }
        assert_eq!(Node::from_name("Z"), None);
    }

    #[test]
    fn bad_inputs_are_errors_not_panics() {
        assert!(TsdamDimensions::new(-1.0, 1.0, 1.0).is_err());
        assert!(TsdamDimensions::new(1.0, f64::NAN, 1.0).is_err());
        let d = TsdamDimensions::from_paper();
        assert_eq!(d.ring_radius(2, 0.4), Err(LatticeError::TooFewUnits(2)));
        assert!(matches!(
            d.node_position(Node::B, 41f64.to_radians()),
            Err(LatticeError::BeyondLock { .. })
        ));
        assert_eq!(d.link(0), None);
        assert_eq!(d.link(15), None);
    }
}
