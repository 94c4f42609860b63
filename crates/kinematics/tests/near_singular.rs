//! Accuracy near singular configurations, against closed forms.
//!
//! 1. The offset slider-crank (graphs/slider-crank.toml) driven by its slider towards the far
//!    end of its stroke, where crank and rod fall in line (a dead centre: the slider cannot
//!    drive the crank through it). Rates and accelerations of every joint agree with the closed
//!    form to within the passive Jacobian's condition number times a stated ε; where that
//!    Jacobian is too close to losing rank (`CONDITIONING_CUTOFF`) the solver refuses with
//!    `Failure::Singular`, and at or beyond the stroke end with `Failure::Boundary`.
//! 2. A planar four-bar 1e-4 from the Grashof change point, driven towards its flat pose in
//!    small steps and in one large step: the branch guard keeps the open assembly (Freudenstein's
//!    closed form) wherever it exists, and names the dead centre where it does not.

use screwkit_graph::{Source, load};
use screwkit_kinematics::{
    CONDITIONING_CUTOFF, Configuration, Engine, Failure, Kinematics, KinematicsError,
};
use screwkit_kinematics::{QR_MEMORY, QR_TRIGGER, SparseFailure, SparseStructure};
use screwkit_test_support::{kinematics_of, overrides, read_graph};

/// A graph given as text (an example file's, or one written here), loaded.
fn kinematics(name: &str, text: &str, params: &[&str]) -> Kinematics {
    kinematics_of(&load(&Source::new(name, text.to_string()), &overrides(params)).unwrap())
}

fn largest(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

/// max_i |got_i − want_i| / max_i |want_i|.
fn relative_error(got: &[f64], want: &[f64]) -> f64 {
    let diff: Vec<f64> = got.iter().zip(want).map(|(g, w)| g - w).collect();
    largest(&diff) / largest(want)
}

// ---------------------------------------------------------------------------------------------
// 1. slider-crank at its dead centre

/// The file's crank r, rod l, offset e, and reference crank angle.
const R: f64 = 0.05;
const L: f64 = 0.15;
const E: f64 = 0.02;
const THETA_REF: f64 = std::f64::consts::FRAC_PI_4;

/// The joints O, A, B (radians) of the closed form, then the slider S (metres): the model's
/// freedom order, checked below.
struct SliderCrank {
    q: [f64; 4],
    qd: [f64; 4],
    qdd: [f64; 4],
    /// σ_min/σ_max of the passive (O, A, B) Jacobian built from the closed-form positions.
    ratio: f64,
}

/// Far end of the stroke (crank and rod stretched in line) and its length.
fn stroke() -> (f64, f64) {
    let far = ((L + R).powi(2) - E * E).sqrt();
    let near = ((L - R).powi(2) - E * E).sqrt();
    (far, far - near)
}

/// Slider position of the reference configuration (the file's `Bx`).
fn slider_reference() -> f64 {
    let (ax, ay) = (R * THETA_REF.cos(), R * THETA_REF.sin());
    ax + (L * L - (E - ay).powi(2)).sqrt()
}

/// The closed form, `d` metres before the far end of the stroke, slider rate `xd` and
/// acceleration `xdd`.
///
/// Crank angle θ (O→A), rod angle φ (A→B), slider at B = (x, e):
///   x = r cos θ + l cos φ,   e = r sin θ + l sin φ.
/// With β = φ − θ (the rod against the crank), |OB|² = r² + l² + 2 r l cos β, so
///   x_far² − x² = 2 r l (1 − cos β) = 4 r l sin²(β/2)
/// and, with x = x_far − d, sin(β/2) = ±√(d (2 x_far − d) / (4 r l)): no cancellation as d → 0
/// (β < 0 on the file's branch: the rod points below the crank). The angle ψ = θ − atan2(e, x)
/// between OA and OB follows from the sine rule, sin ψ = l sin|β| / |OB|.
/// Rates: differentiating the two loop equations,
///   M (θ̇, φ̇)ᵀ = (ẋ, 0)ᵀ,   M = [[−r sin θ, −l sin φ], [r cos θ, l cos φ]],   det M = r l sin β,
/// so θ̇ = ẋ cos φ / (r sin β), φ̇ = −ẋ cos θ / (l sin β): unbounded at the dead centre β = 0.
/// Accelerations: once more,
///   M (θ̈, φ̈)ᵀ = (ẍ + r cos θ θ̇² + l cos φ φ̇²,  r sin θ θ̇² + l sin φ φ̇²)ᵀ,
/// solved by Cramer's rule. Joints: O turns the crank (θ), A the rod on the crank (β), B the
/// slider on the rod (−φ, the slider does not turn), S slides along +x; each minus its
/// reference value.
fn slider_crank(d: f64, xd: f64, xdd: f64, center: [f64; 2], length_scale: f64) -> SliderCrank {
    let (far, _) = stroke();
    let x = far - d;
    let beta = -2.0 * (d * (2.0 * far - d) / (4.0 * R * L)).sqrt().asin();
    let ob = x.hypot(E);
    let theta = E.atan2(x) + (L * (-beta).sin() / ob).asin();
    let phi = theta + beta;
    let ay = R * THETA_REF.sin();
    let phi_ref = (E - ay).atan2((L * L - (E - ay).powi(2)).sqrt());
    let (s, c) = (beta.sin(), [theta.cos(), phi.cos()]);
    let det = R * L * s;
    let thd = xd * c[1] / (R * s);
    let phd = -xd * c[0] / (L * s);
    let b1 = xdd + R * c[0] * thd * thd + L * c[1] * phd * phd;
    let b2 = R * theta.sin() * thd * thd + L * phi.sin() * phd * phd;
    let thdd = (L * c[1] * b1 + L * phi.sin() * b2) / det;
    let phdd = -(R * c[0] * b1 + R * theta.sin() * b2) / det;
    // The passive columns, revolutes about z at O, A, B: ω = (0, 0, 1) and, conditioned as the
    // solver does (about `center`, linear part over `length_scale`), v = (p_y − c_y, c_x − p_x)/s.
    // The other three rows are zero.
    let a = [R * theta.cos(), R * theta.sin()];
    let pts = [[0.0, 0.0], a, [x, E]];
    let m = nalgebra::Matrix3::from_fn(|i, j| match i {
        0 => 1.0,
        1 => (pts[j][1] - center[1]) / length_scale,
        _ => (center[0] - pts[j][0]) / length_scale,
    });
    let sv = m.singular_values();
    SliderCrank {
        q: [
            theta - THETA_REF,
            beta - (phi_ref - THETA_REF),
            -(phi - phi_ref),
            x - slider_reference(),
        ],
        qd: [thd, phd - thd, -phd, xd],
        qdd: [thdd, phdd - thdd, -phdd, xdd],
        ratio: sv.min() / sv.max(),
    }
}

fn slider_driven() -> Kinematics {
    let mut k = kinematics("slider-crank.toml", &read_graph("slider-crank.toml"), &[]);
    k.set_inputs(&["S".to_string()]).unwrap();
    let labels: Vec<&str> = k.model.freedoms.iter().map(|f| f.label.as_str()).collect();
    assert_eq!(
        labels,
        ["O", "A", "B", "S"],
        "the closed form's joint order"
    );
    k
}

/// The rates are solved with a Jacobian of condition number κ = σ_max/σ_min, from a position
/// the corrector closes to the tolerance 1e-12: for the distances the issue asks about
/// (1e-2 … 1e-8 of the stroke, κ up to 2.4e4) the relative error of q̇ and q̈ is bounded by κ·ε
/// with ε = 1e-11, ten times that tolerance (measured: at most 1.2e-12 κ, at 1e-7).
const EPS: f64 = 1e-11;
/// Closer in, the rates depend on the position with the condition number once more (θ̇ ∝
/// 1/sin β, and β is known to about κ times the closure's roundoff): the error grows like κ²·ε₂
/// up to the cut-off, ε₂ = 1e-14 (measured: at most 1.5e-15 κ², near κ = 4e5 … 8e5 where the
/// corrector's last step no longer takes the position to roundoff; 1e-3 relative just above
/// the cut-off, which is why there is one).
const EPS2: f64 = 1e-14;
/// Slider rate (m/s) and acceleration (m/s²) at every distance.
const XD: f64 = 0.3;
const XDD: f64 = 0.7;

/// The error bound at condition number κ, wherever the solver answers.
fn bound(cond: f64) -> f64 {
    (cond * EPS).max(cond * cond * EPS2)
}

/// One measured distance: the solve, its conditioning and its errors against the closed form.
struct Measured {
    delta: f64,
    cond: f64,
    err_q: f64,
    err_qd: f64,
    err_qdd: f64,
}

/// Solve at `delta` (fraction of the stroke before its far end) from `from`, compare.
fn measure(
    k: &Kinematics,
    from: &[f64],
    delta: f64,
) -> Result<(Configuration, Measured), KinematicsError> {
    let (_, length) = stroke();
    let center = [k.model.center.x, k.model.center.y];
    let truth = slider_crank(delta * length, XD, XDD, center, k.model.length_scale);
    let c = k.position(from, &[truth.q[3]])?;
    let conditioning = c
        .conditioning
        .expect("a dense solve reports its conditioning");
    let s = k.motion(&c.q, &[XD], &[XDD]).unwrap();
    // The input is held exactly.
    assert_eq!((s.q[3], s.qd[3], s.qdd[3]), (truth.q[3], XD, XDD));
    let m = Measured {
        delta,
        cond: 1.0 / conditioning.ratio,
        err_q: relative_error(&c.q[..3], &truth.q[..3]),
        err_qd: relative_error(&s.qd[..3], &truth.qd[..3]),
        err_qdd: relative_error(&s.qdd[..3], &truth.qdd[..3]),
    };
    // The reported conditioning is the closed-form one (the passive Jacobian at the true
    // configuration), to the accuracy the position has (σ_min ∝ sin β, as the rates' 1/sin β).
    assert!(
        (conditioning.ratio / truth.ratio - 1.0).abs() <= bound(m.cond),
        "δ = {delta:e}: reported σ_min/σ_max {:e}, closed form {:e}",
        conditioning.ratio,
        truth.ratio
    );
    Ok((c, m))
}

/// Distances 10^(−k/2) of the stroke from 1e-2 inwards. Each solve continues from the last:
/// a continuation step that brings the crank-rod angle β more than about 3 times closer to the
/// dead centre is refused as a branch jump (the tangent overshoots at a fold), and the smallest
/// step is `min_step` (1e-7 m of slider travel), so a single solve from the reference gives up
/// short of 1e-7 of the stroke. A slider decelerating into its stroke end is driven like this.
fn distances() -> impl Iterator<Item = f64> {
    (4..).map(|k| 10f64.powf(-(k as f64) / 2.0))
}

#[test]
fn slider_crank_rates_near_its_dead_centre_agree_with_the_closed_form() {
    let k = slider_driven();
    let mut q = k.reference();
    let mut seen = Vec::new();
    for delta in distances().take_while(|&d| d >= 0.99e-8) {
        let (c, m) =
            measure(&k, &q, delta).unwrap_or_else(|e| panic!("δ = {delta:e} of the stroke: {e}"));
        q = c.q;
        eprintln!(
            "slider-crank δ = {:.1e}: κ = {:.3e}  |Δq| {:.1e}  |Δq̇|/|q̇| {:.1e} ({:.2e} κ)  |Δq̈|/|q̈| {:.1e} ({:.2e} κ)",
            m.delta,
            m.cond,
            m.err_q,
            m.err_qd,
            m.err_qd / m.cond,
            m.err_qdd,
            m.err_qdd / m.cond
        );
        for (what, err) in [("q", m.err_q), ("q̇", m.err_qd), ("q̈", m.err_qdd)] {
            assert!(
                err <= m.cond * EPS,
                "δ = {delta:e}: {what} relative error {err:e} > κ·ε = {:e}",
                m.cond * EPS
            );
        }
        seen.push(m.cond);
    }
    assert_eq!(seen.len(), 13, "1e-2 … 1e-8 in half decades");
    // The conditioning goes as √δ: each decade closer multiplies κ by √10.
    for w in seen.windows(2) {
        let growth = w[1] / w[0];
        assert!(
            (growth / 10f64.powf(0.25) - 1.0).abs() < 0.01,
            "κ grew by {growth} over half a decade"
        );
    }
}

#[test]
fn slider_crank_refuses_below_the_conditioning_cut_off() {
    let k = slider_driven();
    let mut q = k.reference();
    let mut last_ratio = f64::NAN;
    for delta in distances() {
        let (_, length) = stroke();
        let center = [k.model.center.x, k.model.center.y];
        let ratio = slider_crank(delta * length, XD, XDD, center, k.model.length_scale).ratio;
        match measure(&k, &q, delta) {
            Ok((c, m)) => {
                // Above the cut-off every answer is within its stated bound: no silent garbage.
                assert!(
                    ratio >= CONDITIONING_CUTOFF,
                    "δ = {delta:e}: solved with σ_min/σ_max = {ratio:e}, below the cut-off"
                );
                for (what, err) in [("q̇", m.err_qd), ("q̈", m.err_qdd)] {
                    let bound = bound(m.cond);
                    assert!(
                        err <= bound,
                        "δ = {delta:e}, κ = {:e}: {what} relative error {err:e} > {bound:e}",
                        m.cond
                    );
                }
                eprintln!(
                    "slider-crank δ = {delta:.1e}: κ = {:.3e}, |Δq̇|/|q̇| {:.1e}, |Δq̈|/|q̈| {:.1e}",
                    m.cond, m.err_qd, m.err_qdd
                );
                q = c.q;
                last_ratio = ratio;
            }
            Err(KinematicsError::Solve {
                failure: Failure::Singular { sigma, .. },
                ..
            }) => {
                // Refused exactly where the closed-form conditioning crosses the cut-off
                // (half a decade of δ moves σ_min/σ_max by 10^¼).
                assert!(
                    ratio < CONDITIONING_CUTOFF && last_ratio >= CONDITIONING_CUTOFF,
                    "δ = {delta:e}: refused at σ_min/σ_max = {ratio:e} (previous {last_ratio:e})"
                );
                assert!(
                    (sigma / ratio - 1.0).abs() < 1e-3,
                    "the error reports σ_min/σ_max {sigma:e}, the closed form {ratio:e}"
                );
                eprintln!("slider-crank δ = {delta:.1e}: refused, σ_min/σ_max = {sigma:.2e}");
                break;
            }
            Err(e) => panic!("δ = {delta:e}: expected a singular configuration, got {e}"),
        }
    }
    assert!(last_ratio.is_finite(), "nothing was solved");
    // At the stroke end and beyond it, whether from the reference or from as close as the
    // solver came: a dead centre the slider cannot drive through.
    let (far, length) = stroke();
    for start in [k.reference(), q.clone()] {
        for delta in [0.0, -1e-8, -1e-3] {
            let target = far - delta * length - slider_reference();
            match k.position(&start, &[target]) {
                Err(KinematicsError::Solve {
                    failure:
                        Failure::Boundary {
                            sigma,
                            sigma_reference,
                        },
                    ..
                }) => assert!(sigma < 1e-2 * sigma_reference),
                other => panic!("δ = {delta:e}: expected the workspace boundary, got {other:?}"),
            }
        }
    }
}

/// The slider-driven slider-crank and its closed form `fraction` of the stroke before its far
/// end, slider rate `XD`.
fn slider_near_the_stroke_end(fraction: f64) -> (Kinematics, SliderCrank) {
    let k = slider_driven();
    let (_, length) = stroke();
    let center = [k.model.center.x, k.model.center.y];
    let truth = slider_crank(fraction * length, XD, 0.0, center, k.model.length_scale);
    (k, truth)
}

/// At 1e-14 of the stroke from its end (κ ≈ 2e7, far below the dense cut-off) the sparse
/// normal equations square the condition number to about 1e-1/ε: their refinement stalls above
/// `QR_TRIGGER` (measured 1.9e-9), and the sparse QR of the system, which does not square it,
/// is asked and kept only because its residual is smaller (measured 5.4e-10). At the
/// closed-form configuration itself, so no position solve is involved, both answers are as
/// accurate as a backward-stable method can be: error ≤ 10 κ ε with ε the machine epsilon
/// (measured 5.1e-10 and 4.8e-10 against 10 κ ε = 5.4e-8). That is what the refinement of the
/// corrected semi-normal equations buys (Björck 1987): the normal equations alone, or stopped
/// after their first refinement, leave errors of order κ² ε (1.5e-6 measured with one).
#[test]
fn sparse_qr_takes_over_where_the_normal_equations_stall() {
    let (k, truth) = slider_near_the_stroke_end(1e-14);
    let cond = 1.0 / truth.ratio;
    assert!(cond > 1e6, "κ = {cond:e}");
    let passive = [0, 1, 2];
    let st = SparseStructure::new(&k.model, &passive).unwrap();
    let state = screwkit_kinematics::engine::evaluate(&k.model, &k.geometry, &truth.q);
    let factor = st.factor(&state.columns).unwrap();
    let rhs = factor.rhs(None, &[0.0, 0.0, 0.0, XD]);
    let rates = |x: &[f64]| -> Vec<f64> {
        passive
            .iter()
            .map(|&f| x[st.unknown_of(f).unwrap()])
            .collect()
    };
    let (normal, rel_normal) = factor.solve_with(&rhs, XD, false);
    let (qr, rel_qr) = factor.solve_with(&rhs, XD, true);
    let err = |x: &[f64]| relative_error(&rates(x), &truth.qd[..3]);
    eprintln!(
        "slider-crank 1e-14 of the stroke, κ = {cond:.2e}: normal equations residual {rel_normal:.1e}, error {:.1e}; sparse QR residual {rel_qr:.1e}, error {:.1e}",
        err(&normal),
        err(&qr)
    );
    assert!(
        rel_normal > QR_TRIGGER,
        "the normal equations did not stall: {rel_normal:e}"
    );
    // The QR answer is returned only when it is better: strictly smaller means it was made.
    assert!(
        rel_qr < rel_normal,
        "QR residual {rel_qr:e}, normal {rel_normal:e}"
    );
    assert!(!factor.qr_refused());
    let bound = 10.0 * cond * f64::EPSILON;
    for (what, x) in [("normal equations", &normal), ("QR", &qr)] {
        assert!(
            err(x) <= bound,
            "{what}: rates off by {:e} (10 κ ε = {bound:e})",
            err(x),
        );
    }
}

// ---------------------------------------------------------------------------------------------
// 2. four-bar next to its change point

/// Crank a, coupler b, rocker c (graphs/four-bar-change-point.toml's), frame d = b + c − a + gap:
/// a + d = b + c + gap, 1e-4 from the Grashof equality on either side. The reference is the
/// open assembly at crank angle 150° (B above the diagonal A–O4, as in graphs/four-bar.toml).
const FOUR_BAR: &str = r#"
name = "planar four-bar next to its change point"
ground = "frame"

[params]
a = 0.04
b = 0.08
c = 0.06
gap = 1e-4
d = "b + c - a + gap"
theta = "150 deg"
Ax = "a*cos(theta)"
Ay = "a*sin(theta)"
e = "sqrt((d - Ax)^2 + Ay^2)"
phi = "atan2(-Ay, d - Ax)"
gamma = "acos((b^2 + e^2 - c^2)/(2*b*e))"
Bx = "Ax + b*cos(phi + gamma)"
By = "Ay + b*sin(phi + gamma)"

[[joint]]
id = "O2"
kind = "revolute"
bodies = ["frame", "crank"]
at = [0, 0, 0]
axis = [0, 0, 1]

[[joint]]
id = "A"
kind = "revolute"
bodies = ["crank", "coupler"]
at = ["Ax", "Ay", 0]
axis = [0, 0, 1]

[[joint]]
id = "B"
kind = "revolute"
bodies = ["coupler", "rocker"]
at = ["Bx", "By", 0]
axis = [0, 0, 1]

[[joint]]
id = "O4"
kind = "revolute"
bodies = ["frame", "rocker"]
at = ["d", 0, 0]
axis = [0, 0, 1]

[input]
joints = ["O2"]
"#;

const FB_A: f64 = 0.04;
const FB_B: f64 = 0.08;
const FB_C: f64 = 0.06;
const FB_THETA_REF: f64 = 150.0 * std::f64::consts::PI / 180.0;

/// Absolute angles (θ2 crank, θ3 coupler, θ4 rocker O4→B) of one assembly branch at crank
/// angle θ2, by Freudenstein's equation. With the loop a e^{iθ2} + b e^{iθ3} = d + c e^{iθ4},
/// |d + c e^{iθ4} − a e^{iθ2}|² = b² gives
///   K1 cos θ4 − K2 cos θ2 + K3 = cos(θ2 − θ4),  K1 = d/a, K2 = d/c, K3 = (a² − b² + c² + d²)/(2ac),
/// i.e. P cos θ4 + Q sin θ4 + S = 0 with P = K1 − cos θ2, Q = −sin θ2, S = K3 − K2 cos θ2, so
///   θ4 = atan2(Q, P) + σ acos(−S / √(P² + Q²)),  σ = ±1 the branch
/// (P > 0 here since d > a, so atan2(Q, P) is continuous; the branches meet only where the acos
/// is 0 or π: the change point and the dead centres). None where no assembly exists.
fn freudenstein(gap: f64, theta2: f64, sigma: f64) -> Option<[f64; 3]> {
    let (a, b, c) = (FB_A, FB_B, FB_C);
    let d = b + c - a + gap;
    let (k1, k2, k3) = (
        d / a,
        d / c,
        (a * a - b * b + c * c + d * d) / (2.0 * a * c),
    );
    let (p, q, s) = (k1 - theta2.cos(), -theta2.sin(), k3 - k2 * theta2.cos());
    let x = -s / p.hypot(q);
    if x.abs() > 1.0 {
        return None;
    }
    let theta4 = q.atan2(p) + sigma * x.acos();
    let (bx, by) = (d + c * theta4.cos(), c * theta4.sin());
    let theta3 = (by - a * theta2.sin()).atan2(bx - a * theta2.cos());
    Some([theta2, theta3, theta4])
}

/// The joint values O2, A, B, O4 of a branch, relative to the reference (each joint turns its
/// second body: O2 = θ2, A = θ3 − θ2, B = θ4 − θ3, O4 = θ4).
fn four_bar_joints(gap: f64, theta2: f64, sigma: f64) -> Option<[f64; 4]> {
    let abs = |t: [f64; 3]| [t[0], t[1] - t[0], t[2] - t[1], t[2]];
    let now = abs(freudenstein(gap, theta2, sigma)?);
    let reference = abs(freudenstein(gap, FB_THETA_REF, sigma)?);
    Some(std::array::from_fn(|i| now[i] - reference[i]))
}

/// The difference of two angles, wrapped to (−π, π].
fn angle_diff(x: f64, y: f64) -> f64 {
    let t = std::f64::consts::TAU;
    let r = (x - y).rem_euclid(t);
    if r > std::f64::consts::PI { r - t } else { r }
}

fn near_change_point(gap: f64, large_step: bool) -> (Kinematics, f64) {
    let gap_param = format!("gap={gap:e}");
    let mut k = kinematics("four-bar-near-change-point.toml", FOUR_BAR, &[&gap_param]);
    if large_step {
        // One continuation step across the whole drive: only the branch guard (a corrector that
        // moves more than half the predictor's step, or a tangent that turns back, is refused
        // and the step halved) keeps it off the crossed assembly.
        k.options.max_step = 100.0;
    }
    // Which root of Freudenstein's equation the file's open reference is.
    let sigma = [1.0, -1.0]
        .into_iter()
        .find(|&s| {
            let [.., t4] = freudenstein(gap, FB_THETA_REF, s).unwrap();
            let g = &k.geometry;
            // O4's and B's axes pass through O4 = (d, 0) and B: the rocker's direction.
            let b = g.screws[k.freedom("B").unwrap()].v;
            let o4 = g.screws[k.freedom("O4").unwrap()].v;
            // v = p × ω for ω = z: (p_y, −p_x); B − O4 = (v_y(O4) − v_y(B), v_x(B) − v_x(O4)).
            let r = [o4.y - b.y, b.x - o4.x];
            angle_diff(r[1].atan2(r[0]), t4).abs() < 1e-12
        })
        .expect("the reference is one of Freudenstein's roots");
    let labels: Vec<&str> = k.model.freedoms.iter().map(|f| f.label.as_str()).collect();
    assert_eq!(
        labels,
        ["O2", "A", "B", "O4"],
        "the closed form's joint order"
    );
    (k, sigma)
}

/// |solved − open branch| over every joint, radians.
fn branch_error(gap: f64, sigma: f64, q: &[f64]) -> f64 {
    let want = four_bar_joints(gap, FB_THETA_REF + q[0], sigma).expect("an assembly exists");
    (0..4)
        .map(|i| angle_diff(q[i], want[i]).abs())
        .fold(0.0, f64::max)
}

/// Grashof side (a + d = b + c − 1e-4): the crank turns fully, and at θ2 = 180° the coupler and
/// rocker are within 1e-4 of stretched in line, the open and crossed assemblies nearly meeting.
/// Driven through it — in small steps and in one — the solver must stay on the open branch.
#[test]
fn four_bar_keeps_the_open_branch_through_the_near_change_point() {
    let gap = -1e-4;
    for large_step in [false, true] {
        let (k, sigma) = near_change_point(gap, large_step);
        // The crossed assembly is a different configuration here (the test could not tell
        // them apart otherwise): its rocker is off by more than 1e-3 rad.
        let open = four_bar_joints(gap, std::f64::consts::PI, sigma).unwrap();
        let crossed = four_bar_joints(gap, std::f64::consts::PI, -sigma).unwrap();
        assert!(angle_diff(open[3], crossed[3]).abs() > 1e-3);
        for deg in [180.0, 210.0] {
            let target = f64::to_radians(deg) - FB_THETA_REF;
            let c = k
                .position(&k.reference(), &[target])
                .unwrap_or_else(|e| panic!("large step {large_step}, {deg}°: {e}"));
            let err = branch_error(gap, sigma, &c.q);
            let cond = 1.0 / c.conditioning.unwrap().ratio;
            eprintln!(
                "four-bar gap {gap:e}, large step {large_step}, {deg}°: κ = {cond:.2e}, |q − open| = {err:.1e} rad, {} steps",
                c.steps
            );
            assert!(
                err <= cond * EPS,
                "large step {large_step}, {deg}°: {err:e} rad from the open branch (κ = {cond:e})"
            );
        }
    }
}

/// The sparse solver keeps the open branch through the near change point too, at its default
/// continuation step. (It has no orientation guard — it computes no SVD — and driven through in
/// one step of the whole drive it lands on the crossed assembly, 0.97 rad away: the dense solver
/// is the one that refuses that step; see the module notes of `position`.)
#[test]
fn sparse_solver_keeps_the_open_branch_through_the_near_change_point() {
    let gap = -1e-4;
    let (mut k, sigma) = near_change_point(gap, false);
    k.engine = Engine::Sparse;
    for deg in [180.0, 210.0] {
        let target = f64::to_radians(deg) - FB_THETA_REF;
        let c = k
            .position(&k.reference(), &[target])
            .unwrap_or_else(|e| panic!("sparse, {deg}°: {e}"));
        assert!(c.sparse, "the sparse solver answered");
        let err = branch_error(gap, sigma, &c.q);
        let cond = 1.0 / k.passive_conditioning(&c.q).unwrap().ratio;
        eprintln!(
            "four-bar gap {gap:e}, sparse, {deg}°: κ = {cond:.2e}, |q − open| = {err:.1e} rad, {} steps",
            c.steps
        );
        assert!(
            err <= cond * EPS,
            "sparse, {deg}°: {err:e} rad from the open branch (κ = {cond:e})"
        );
    }
}

/// Non-Grashof side (a + d = b + c + 1e-4): the crank cannot reach 180°; it stops at the dead
/// centre θ_max where the diagonal A–O4 equals b + c (coupler and rocker in line), where the
/// open and crossed assemblies meet. Up to just short of it the open branch is kept; driven
/// through it the solve must stop there and name a dead centre, in small steps and in one.
#[test]
fn four_bar_names_the_dead_centre_short_of_the_change_point() {
    let gap = 1e-4;
    let d = FB_B + FB_C - FB_A + gap;
    let (a, bc) = (FB_A, FB_B + FB_C);
    let theta_max = ((a * a + d * d - bc * bc) / (2.0 * a * d)).acos();
    assert!(freudenstein(gap, theta_max + 1e-9, 1.0).is_none() && theta_max < 3.1);
    for large_step in [false, true] {
        let (k, sigma) = near_change_point(gap, large_step);
        let short = theta_max - 1e-3 - FB_THETA_REF;
        let c = k
            .position(&k.reference(), &[short])
            .unwrap_or_else(|e| panic!("large step {large_step}, 1e-3 rad short of θ_max: {e}"));
        let err = branch_error(gap, sigma, &c.q);
        let cond = 1.0 / c.conditioning.unwrap().ratio;
        eprintln!(
            "four-bar gap {gap:e}, large step {large_step}, θ_max − 1e-3: κ = {cond:.2e}, |q − open| = {err:.1e} rad, {} steps",
            c.steps
        );
        // The crossed assembly is 2√(2·1e-3·…) away: far beyond this bound.
        assert!(
            err <= cond * EPS,
            "{err:e} rad from the open branch (κ = {cond:e})"
        );
        let through = std::f64::consts::PI - FB_THETA_REF;
        match k.position(&k.reference(), &[through]) {
            Err(KinematicsError::Solve {
                at,
                failure:
                    Failure::Boundary {
                        sigma,
                        sigma_reference,
                    },
            }) => {
                assert!(sigma < 1e-2 * sigma_reference);
                // It stopped at the dead centre, not before it.
                let stopped: f64 = at.strip_prefix("O2 = ").unwrap().parse().unwrap();
                assert!(
                    (stopped - (theta_max - FB_THETA_REF)).abs() < 1e-3,
                    "stopped at O2 = {stopped}, the dead centre is at {}",
                    theta_max - FB_THETA_REF
                );
            }
            other => panic!("large step {large_step}: expected the dead centre, got {other:?}"),
        }
    }
}

/// Closer still, 1e-16 of the stroke (κ ≈ 2.4e8): the refined normal equations leave a relative
/// residual above the consistency tolerance (measured 8e-5), and only the sparse QR gives rates
/// that solve the equations (measured 9e-9). A structure allowed one byte for that QR cannot
/// have it, and the rate solve names the cause — too ill-conditioned for the normal equations,
/// with the memory limit that stopped the QR — instead of calling the equations inconsistent.
#[test]
fn sparse_rates_without_memory_for_the_qr_are_named_ill_conditioned() {
    let (k, truth) = slider_near_the_stroke_end(1e-16);
    let passive = [0, 1, 2];
    let state = screwkit_kinematics::engine::evaluate(&k.model, &k.geometry, &truth.q);
    let known = [0.0, 0.0, 0.0, XD];
    for (qr_memory, allowed) in [(QR_MEMORY, true), (1, false)] {
        let st = SparseStructure::new(&k.model, &passive)
            .unwrap()
            .with_qr_memory(qr_memory);
        let factor = st.factor(&state.columns).unwrap();
        let result = screwkit_kinematics::engine::velocity(&st, &factor, &known);
        eprintln!(
            "slider-crank 1e-16 of the stroke, κ = {:.2e}, QR memory {qr_memory}: {result:?}",
            1.0 / truth.ratio
        );
        assert_eq!(factor.qr_refused(), !allowed);
        match result {
            Ok(qd) if allowed => {
                let err = relative_error(&qd[..3], &truth.qd[..3]);
                let cond = 1.0 / truth.ratio;
                // As accurate as a backward-stable method (measured 1.2e-8, 10 κ ε = 5.4e-7).
                let bound = 10.0 * cond * f64::EPSILON;
                eprintln!("  rates off by {err:.1e} (10 κ ε = {bound:.1e})");
                assert!(err <= bound, "rates off by {err:e}");
            }
            Err(SparseFailure::IllConditioned {
                residual,
                qr_memory: limit,
            }) if !allowed => {
                assert!(residual > 1e-7, "{residual:e}");
                assert_eq!(limit, 1, "the structure's own limit, not the default");
            }
            other => panic!("QR memory {qr_memory}: {other:?}"),
        }
    }
}
