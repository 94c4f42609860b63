//! `screwkit structure` end to end: the worked portal frame against its slope-deflection closed
//! form, the equilibrium counts, the mechanism refusal and bad `[structure]` tables.

use crate::common;

use common::{TempDir, graph, num, run, uint};
use std::f64::consts::PI;

const E: f64 = 71.7e9;
const RHO: f64 = 2810.0;
const H: f64 = 1000.0;
const HEIGHT: f64 = 3.0;
const SPAN: f64 = 4.0;

fn tube() -> (f64, f64) {
    let (d, t) = (0.080, 0.005);
    let di = d - 2.0 * t;
    (
        PI / 4.0 * (d * d - di * di),
        PI / 64.0 * (d.powi(4) - di.powi(4)),
    )
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn portal_frame_sway_matches_slope_deflection() {
    let v = run(&[
        "structure",
        &graph("portal-frame.toml"),
        "--json",
        "--modes",
        "2",
    ])
    .success()
    .json();
    let (area, i) = tube();
    let k = HEIGHT / SPAN;
    let sway = H * HEIGHT.powi(3) * (2.0 + 3.0 * k) / (12.0 * E * i * (1.0 + 6.0 * k));
    let foot = (2.0 * E * i / HEIGHT) * (3.0 / (2.0 + 3.0 * k) - 3.0) * sway / HEIGHT;
    let case = &v["cases"][0];
    assert_eq!(case["case"], "sway");
    // The closed form takes the members axially rigid; the frame shortens them by N L / EA:
    // the columns' ±307 N and the beam's ~500 N move the knees by about 2e-5 m, 6e-4 of the
    // sway. Elements are exact for end loads (cubic Hermite), so that is all that differs:
    // 1e-3 relative for the sway and the foot moments.
    for knee in ["B", "C"] {
        let ux = case["anchors"][knee]["displacement"][0].as_f64().unwrap();
        assert!(rel(ux, sway) < 1e-3, "{knee}: {ux} vs {sway}");
    }
    for foot_id in ["A", "D"] {
        let r = &case["reactions"][foot_id];
        let my = r["moment"][1].as_f64().unwrap();
        assert!(
            rel(my.abs(), foot.abs()) < 1e-3,
            "{foot_id}: {my} vs {foot}"
        );
        // Each foot takes half the push (antisymmetry), to the same order.
        let fx = r["force"][0].as_f64().unwrap();
        assert!(rel(fx, -H / 2.0) < 1e-3, "{foot_id}: Fx {fx}");
    }
    // Equilibrium is exact whatever the model: the feet push back H in all (1e-9 relative).
    let fx: f64 = ["A", "D"]
        .iter()
        .map(|f| case["reactions"][*f]["force"][0].as_f64().unwrap())
        .sum();
    assert!(rel(fx, -H) < 1e-9, "sum of Fx {fx}");
    // Mass: ρ A (2h + b), exact up to roundoff.
    assert!(rel(num(&v, "mass"), RHO * area * (2.0 * HEIGHT + SPAN)) < 1e-12);
    // Three members, 8 elements each; fully latched four-bar: m = 0, s = 6·1 − 0.
    assert_eq!(uint(&v, "elements"), 24);
    assert_eq!(uint(&v, "mechanism_modes"), 0);
    assert_eq!(uint(&v, "self_stress_states"), 6);
    assert_eq!(v["modes"].as_array().unwrap().len(), 2);
    assert_eq!(case["max_displacement_at"].as_str().unwrap().len(), 1);
}

/// The portal with `latched` replaced.
fn portal_with(dir: &TempDir, latched: &str) -> String {
    let text = std::fs::read_to_string(graph("portal-frame.toml")).unwrap();
    let text = text.replace("latched = \"all\"", latched);
    dir.write("portal.toml", &text)
}

#[test]
fn an_unlatched_portal_is_a_mechanism_naming_its_joints() {
    let dir = TempDir::new("portal-mechanism");
    // Pinned knees and feet: the four-bar's sway, one motion through all four joints.
    let file = portal_with(&dir, "latched = []");
    run(&["structure", &file]).fails(
        1,
        &[
            "1 independent motion remains",
            "A",
            "B",
            "C",
            "D",
            "latch",
            "[[structure.support]]",
        ],
    );
    // Latching one knee leaves a three-hinge portal: the loop-closure matrix of the three
    // remaining revolutes has rank 3, so m = 3 − 3 = 0 and s = 6·1 − 3 = 3.
    let file = portal_with(&dir, "latched = [\"B\"]");
    let v = run(&["structure", &file, "--json", "--modes", "0"])
        .success()
        .json();
    assert_eq!(uint(&v, "mechanism_modes"), 0);
    assert_eq!(uint(&v, "self_stress_states"), 3);
}

#[test]
fn a_fixed_knee_is_a_latched_one() {
    // A weld releases nothing, as a latched revolute does: the portal with knee B written as a
    // `fixed` joint and only A, C, D latched is the same frame as the all-latched portal. The
    // two reach it by different routes (no freedom to release; a freedom not released), so the
    // sway and the counts must agree to roundoff (1e-12 relative).
    let dir = TempDir::new("portal-fixed-knee");
    let text = std::fs::read_to_string(graph("portal-frame.toml")).unwrap();
    let knee = "id = \"B\"                     # left column to beam\nkind = \"revolute\"\nbodies = [\"left\", \"beam\"]\nat = [0, 0, \"h\"]\naxis = [0, 1, 0]";
    assert!(
        text.contains(knee),
        "test bug: portal-frame.toml's knee B changed"
    );
    let text = text
        .replace(
            knee,
            "id = \"B\"\nkind = \"fixed\"\nbodies = [\"left\", \"beam\"]\nat = [0, 0, \"h\"]",
        )
        .replace("latched = \"all\"", "latched = [\"A\", \"C\", \"D\"]");
    let welded = dir.write("portal-welded.toml", &text);
    let args = |f: &str| {
        vec![
            "structure".to_string(),
            f.to_string(),
            "--json".into(),
            "--modes".into(),
            "0".into(),
        ]
    };
    let a = run(&args(&graph("portal-frame.toml"))).success().json();
    let b = run(&args(&welded)).success().json();
    for knee in ["B", "C"] {
        for i in 0..3 {
            let (x, y) = (
                a["cases"][0]["anchors"][knee]["displacement"][i]
                    .as_f64()
                    .unwrap(),
                b["cases"][0]["anchors"][knee]["displacement"][i]
                    .as_f64()
                    .unwrap(),
            );
            assert!(
                (x - y).abs() <= 1e-12 * x.abs().max(1e-6),
                "{knee}[{i}]: {x} vs {y}"
            );
        }
    }
    assert_eq!(uint(&b, "mechanism_modes"), 0);
    assert_eq!(uint(&b, "self_stress_states"), 6);
}

#[test]
fn nonsense_structure_tables_point_at_the_value() {
    let dir = TempDir::new("portal-bad");
    let text = std::fs::read_to_string(graph("portal-frame.toml")).unwrap();
    let cases = [
        (
            "wall = \"5 mm\"",
            "wall = \"40 mm\"",
            "not thinner than its outer radius",
        ),
        (
            "outer = \"80 mm\"",
            "outer = \"-80 mm\"",
            "must be positive",
        ),
        ("at = \"B\"\nforce", "at = \"Q\"\nforce", "`Q` is no anchor"),
        (
            "latched = \"all\"",
            "latched = [\"X\"]",
            "`X` is not a joint",
        ),
        (
            "material = \"al7075-t6\"",
            "material = \"unobtainium\"",
            "unknown material",
        ),
        ("force = [1000", "forse = [1000", "unknown field `forse`"),
        ("elements = 8", "elements = 2.5", "whole number"),
    ];
    for (from, to, message) in cases {
        assert!(text.contains(from), "{from}");
        let file = dir.write("bad.toml", &text.replacen(from, to, 1));
        let line = text[..text.find(from).unwrap()].matches('\n').count() + 1;
        run(&["structure", &file]).input_error(&[message, &format!("bad.toml:{line}:")]);
    }
}

/// The portal frame with a load case pressing both knees down by `p` (N; negative lifts them).
fn portal_pressed(dir: &TempDir, p: f64) -> String {
    let text = std::fs::read_to_string(graph("portal-frame.toml")).unwrap();
    let case = |at: &str| {
        format!(
            "\n[[structure.load]]\ncase = \"press\"\nat = \"{at}\"\nforce = [0, 0, {}]\n",
            -p
        )
    };
    dir.write("portal.toml", &format!("{text}{}{}", case("B"), case("C")))
}

#[test]
fn portal_frame_buckling_matches_closed_forms() {
    // Pressed at both knees the beam carries no axial force and each column exactly P. The
    // lowest mode is out of the plane: both columns sway in y as cantilevers, the beam
    // translating and twisting rigidly (it resists neither), P_cr = π²EI/(4h²). In the plane the
    // sway mode has the fixed-base column with a rotational spring 6EI/b at the knee (the
    // beam in double curvature): kh cot(kh) = −6h/b (Timoshenko & Gere, *Theory of Elastic
    // Stability*, §2.8). Errors: 8 elements a member (h⁴: 2e-6 for the cantilever, tolerance
    // 1e-5); the columns' axial shortening the closed forms ignore (P_cr/EA ≈ 5e-4 in the
    // plane, measured −2.2e-4; tolerance 1e-3).
    let dir = TempDir::new("portal-buckling");
    let p = 10_000.0;
    let file = portal_pressed(&dir, p);
    let v = run(&[
        "structure",
        &file,
        "--modes",
        "0",
        "--buckling",
        "press",
        "--buckling-modes",
        "3",
        "--json",
    ])
    .success()
    .json();
    let b = &v["buckling"];
    assert_eq!(b["case"], "press");
    assert_eq!(uint(b, "compressed_elements"), 16);
    let (_, i) = tube();
    let cantilever = PI * PI * E * i / (4.0 * HEIGHT * HEIGHT) / p;
    let lambda = |k: usize| num(&b["modes"][k], "load_factor");
    assert!(
        rel(lambda(0), cantilever) < 1e-5,
        "{} vs {cantilever}",
        lambda(0)
    );
    // The first mode moves B and C alike along y (largest node translation 1).
    for knee in ["B", "C"] {
        let uy = b["modes"][0]["anchors"][knee]["displacement"][1]
            .as_f64()
            .unwrap();
        assert!((uy.abs() - 1.0).abs() < 1e-6, "{knee}: {uy}");
    }
    let ratio = 6.0 * HEIGHT / SPAN;
    let (mut lo, mut hi) = (PI / 2.0 + 1e-12, PI - 1e-12);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid / mid.tan() > -ratio {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let kh = 0.5 * (lo + hi);
    let sway = kh * kh * E * i / (HEIGHT * HEIGHT) / p;
    // The in-plane mode is the one whose knees move along x.
    let in_plane = (0..3)
        .find(|&k| {
            b["modes"][k]["anchors"]["B"]["displacement"][0]
                .as_f64()
                .unwrap()
                .abs()
                > 0.9
        })
        .expect("an in-plane sway mode among the three lowest");
    assert!(
        rel(lambda(in_plane), sway) < 1e-3,
        "{} vs {sway}",
        lambda(in_plane)
    );
    // Text: the same factors.
    let text = run(&["structure", &file, "--modes", "0", "--buckling", "press"])
        .success()
        .stdout
        .clone();
    assert!(
        text.contains("buckling of case `press`") && text.contains("mode 1: λ = 1.6355"),
        "{text}"
    );
}

#[test]
fn buckling_in_tension_and_of_an_unknown_case() {
    let dir = TempDir::new("portal-buckling-tension");
    let file = portal_pressed(&dir, -10_000.0);
    let v = run(&[
        "structure",
        &file,
        "--modes",
        "0",
        "--buckling",
        "press",
        "--json",
    ])
    .success()
    .json();
    let b = &v["buckling"];
    assert_eq!(b["load_factors"].as_array().unwrap().len(), 0);
    assert_eq!(uint(b, "compressed_elements"), 0);
    assert!(
        b["note"]
            .as_str()
            .unwrap()
            .contains("no member is in compression")
    );
    run(&["structure", &file, "--buckling", "wind"]).input_error(&["--buckling wind", "`press`"]);
}
