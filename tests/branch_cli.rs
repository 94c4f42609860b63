//! End-to-end tests of `--branch K` (`solve`, `simulate`) at the flat parallelogram
//! (graphs/parallelogram-flat.toml: crank = rocker = a = 0.04, coupler = frame = b = 0.10, all
//! pivots on one line). Expected values, closed form: the parallelogram branch keeps the coupler
//! level and the rocker parallel to the crank, joints (u, −u, u, u); the other assembly at crank
//! angle u puts B at the second intersection of the circles about A (radius b) and O4 (radius a).

use crate::common;

use common::{json_of, read_csv, run};

const FILE: &str = "graphs/parallelogram-flat.toml";

/// The number `mobility` gives the parallelogram branch: the one whose tangent keeps the
/// coupler level, A = −O2 (header: ω3 = 0).
fn parallelogram_branch() -> usize {
    let m = json_of(&["mobility", FILE, "--json"]);
    let list = m["branch_list"].as_array().unwrap();
    assert_eq!(list.len(), 2, "header: two branches cross");
    let level = |b: &serde_json::Value| {
        let t = &b["tangents"][0];
        (t["A"].as_f64().unwrap() + t["O2"].as_f64().unwrap()).abs() < 1e-6
    };
    let k: Vec<usize> = (0..2).filter(|&i| level(&list[i])).collect();
    assert_eq!(k.len(), 1, "{m}");
    k[0] + 1
}

/// The rocker angle (joint O4) of the crossed assembly at crank angle u.
fn crossed_rocker(u: f64) -> f64 {
    let (a, b) = (0.04f64, 0.10f64);
    let (ax, ay) = (a * u.cos(), a * u.sin());
    let (dx, dy) = (b - ax, -ay);
    let e = dx.hypot(dy);
    let along = (b * b - a * a + e * e) / (2.0 * e);
    let across = (b * b - along * along).sqrt();
    let candidates = [1.0, -1.0].map(|side| {
        let bx = ax + (along * dx - side * across * dy) / e;
        let by = ay + (along * dy + side * across * dx) / e;
        by.atan2(bx - b)
    });
    // The parallelogram's rocker is at u; the crossed one is the other.
    if (candidates[0] - u).abs() > (candidates[1] - u).abs() {
        candidates[0]
    } else {
        candidates[1]
    }
}

fn solve(branch: Option<usize>, u: &str) -> common::Run {
    let mut args = vec![
        "solve".to_string(),
        FILE.into(),
        "--set".into(),
        format!("O2={u}"),
    ];
    if let Some(k) = branch {
        args.extend(["--branch".to_string(), k.to_string()]);
    }
    args.push("--json".into());
    run(&args)
}

#[test]
fn solve_leaves_the_fold_along_the_branch_asked_for() {
    let p = parallelogram_branch();
    let u = 0.3;
    let r = solve(Some(p), "0.3");
    let q = |j: &serde_json::Value, id: &str| j["joints"][id]["q"].as_f64().unwrap();
    let j = r.success().json();
    for (id, want) in [("O2", u), ("A", -u), ("B", u), ("O4", u)] {
        assert!((q(&j, id) - want).abs() < 1e-9, "{id}: {j}");
    }
    let j = solve(Some(3 - p), "0.3").success().json();
    let w = crossed_rocker(u);
    assert!((q(&j, "O4") - w).abs() < 1e-9, "O4 {} vs {w}", q(&j, "O4"));
}

#[test]
fn solve_without_a_branch_names_the_branches_it_cannot_tell_apart() {
    solve(None, "0.3").input_error(&[
        "cannot tell the motion branches apart",
        "branches 1 and 2 both move O2",
        "--branch K",
    ]);
    solve(Some(3), "0.3").input_error(&["branch 3 does not exist", "2 motion branches"]);
    run(&[
        "solve",
        "graphs/four-bar.toml",
        "--set",
        "O2=0.1",
        "--branch",
        "1",
    ])
    .input_error(&["the reference configuration is regular"]);
}

/// From −30° to 30° in three steps on the parallelogram branch: the approach leaves the fold
/// along it, the motion passes back through the fold between samples 1 and 2 and stays on it.
#[test]
fn simulate_stays_on_its_branch_through_the_fold() {
    let p = parallelogram_branch().to_string();
    let r = run(&[
        "simulate",
        FILE,
        "--input",
        "O2",
        "--branch",
        &p,
        "--from",
        "-30deg",
        "--to",
        "30deg",
        "--duration",
        "1",
        "--steps",
        "3",
    ]);
    r.success();
    let rows = read_csv(&r.stdout);
    let col = |name: &str| rows[0].iter().position(|h| h == name).unwrap();
    let (o2, o4) = (col("q:O2"), col("q:O4"));
    assert_eq!(rows.len(), 5);
    for row in &rows[1..] {
        let (u, w): (f64, f64) = (row[o2].parse().unwrap(), row[o4].parse().unwrap());
        assert!((u - w).abs() < 1e-9, "rocker {w} off the crank {u}");
    }
}
