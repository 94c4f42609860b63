//! `screwkit solve --json` reports the conditioning of the passive Jacobian
//! (docs/solve-json.md), checked against the slider-crank's closed form: near its stroke end
//! the passive joints O, A, B fall in line and σ_min/σ_max goes to 0 as √(distance).

use crate::common;

use common::{field, graph, json_of, num, run};

const R: f64 = 0.05;
const L: f64 = 0.15;
const E: f64 = 0.02;

/// The slider's joint value `delta` of the stroke before its far end, and the closed-form
/// σ_min/σ_max of the passive columns (z-revolutes at O, A, B: rows ω_z = 1 and the linear
/// part about `center` over `scale`, v = (p_y − c_y, c_x − p_x)/scale; the other rows zero).
/// Geometry as in crates/kinematics/tests/near_singular.rs: x_far² − x² = 4 r l sin²(β/2).
fn slider_crank(delta: f64, center: [f64; 2], scale: f64) -> (f64, f64) {
    let far = ((L + R).powi(2) - E * E).sqrt();
    let near = ((L - R).powi(2) - E * E).sqrt();
    let d = delta * (far - near);
    let x = far - d;
    let beta = -2.0 * (d * (2.0 * far - d) / (4.0 * R * L)).sqrt().asin();
    let theta = E.atan2(x) + (L * (-beta).sin() / x.hypot(E)).asin();
    let t = std::f64::consts::FRAC_PI_4;
    let reference = R * t.cos() + (L * L - (E - R * t.sin()).powi(2)).sqrt();
    let pts = [[0.0, 0.0], [R * theta.cos(), R * theta.sin()], [x, E]];
    let m = nalgebra::Matrix3::from_fn(|i, j| match i {
        0 => 1.0,
        1 => (pts[j][1] - center[1]) / scale,
        _ => (center[0] - pts[j][0]) / scale,
    });
    let sv = m.singular_values();
    (x - reference, sv.min() / sv.max())
}

#[test]
fn slider_crank_conditioning_follows_the_closed_form_to_the_stroke_end() {
    let file = graph("slider-crank.toml");
    let model = json_of(&["export", &file, "--json"]);
    let cond = field(&model, "conditioning");
    let c = field(cond, "center");
    let center = [c[0].as_f64().unwrap(), c[1].as_f64().unwrap()];
    let scale = num(cond, "length_scale");
    for delta in [1e-2, 1e-4, 1e-6] {
        let (s, want) = slider_crank(delta, center, scale);
        let set = format!("S={s:.17e}");
        let v = json_of(&["solve", &file, "--input", "S", "--set", &set, "--json"]);
        // Additive: every field of the contract is still there.
        for key in [
            "converged",
            "residual",
            "iterations",
            "steps",
            "inputs",
            "idle_freedoms",
        ] {
            field(&v, key);
        }
        for key in ["joints", "points", "bodies"] {
            assert!(field(&v, key).is_object(), "{key}");
        }
        let c = field(&v, "conditioning");
        let (lo, hi, ratio) = (
            num(c, "passive_sigma_min"),
            num(c, "passive_sigma_max"),
            num(c, "ratio"),
        );
        assert_eq!(field(c, "passive_rank").as_u64(), Some(3), "{c}");
        assert!(0.0 < lo && lo <= hi && (ratio - lo / hi).abs() <= 1e-15 * ratio.max(1e-300));
        // κ ≤ 2.5e3 here: the position, so the Jacobian, is good to about κ·1e-12.
        assert!(
            (ratio / want - 1.0).abs() <= 1e-8,
            "δ = {delta:e}: ratio {ratio:e}, closed form {want:e}"
        );
    }
    // At the stroke end itself the slider cannot drive the crank: refused, not a ratio of 0.
    let (s, _) = slider_crank(0.0, center, scale);
    run(&[
        "solve",
        &file,
        "--input",
        "S",
        "--set",
        &format!("S={s:.17e}"),
        "--json",
    ])
    .fails(1, &["workspace boundary", "dead centre"]);
}

#[test]
fn the_crank_driven_slider_crank_is_well_conditioned_at_its_dead_centre() {
    // Driven by the crank the same dead centre is harmless (the slide line is not along O-A-B):
    // the passive joints A, B, S keep a ratio of order 1 there.
    let file = graph("slider-crank.toml");
    let dead = (E / (L + R)).asin() - std::f64::consts::FRAC_PI_4;
    let v = json_of(&["solve", &file, "--set", &format!("O={dead:.17e}"), "--json"]);
    let ratio = num(field(&v, "conditioning"), "ratio");
    assert!(ratio > 1e-2, "{ratio:e}");
}

#[test]
fn a_sparse_solve_reports_its_conditioning_too() {
    // 30 cells: above the dense solver's 64 freedoms, so the conditioning comes from the one
    // dense SVD `solve` adds.
    let v = json_of(&[
        "solve",
        &graph("lazy-tongs.toml"),
        "--param",
        "n=30",
        "--set",
        "S=0.001",
        "--json",
    ]);
    let freedoms = field(&v, "joints").as_object().unwrap().len();
    assert!(freedoms > 64, "{freedoms} freedoms");
    let c = field(&v, "conditioning");
    assert!(c.is_object(), "{v}");
    let (lo, hi, ratio) = (
        num(c, "passive_sigma_min"),
        num(c, "passive_sigma_max"),
        num(c, "ratio"),
    );
    assert!(0.0 < ratio && ratio <= 1.0 && (ratio - lo / hi).abs() <= 1e-15);
    assert_eq!(field(c, "passive_rank").as_u64(), Some(freedoms as u64 - 1));
}
