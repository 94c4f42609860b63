//! End-to-end tests of `--dynamics` (contract: `shared/design/dynamics.md`): the columns of
//! `simulate` and the fields of `solve --json`, checked against the pendulum's closed form and
//! the energy balance; the outputs without the flag unchanged; files without mass properties
//! or with impossible ones refused with exit 2.

use crate::common;

use common::{TempDir, field, json_of, num, read_csv, run, stdout_of};

const PENDULUM: &str = "graphs/pendulum.toml";

/// The pendulum file's params (graphs/pendulum.toml): l, m, w, g.
const L: f64 = 0.5;
const M: f64 = 1.2;
const W: f64 = 0.02;
const G: f64 = 9.80665;

fn columns(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut records = read_csv(text).into_iter();
    let header = records.next().expect("a header");
    let rows = records
        .map(|r| r.iter().map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

const SIMULATE: [&str; 11] = [
    "simulate",
    PENDULUM,
    "--input",
    "O",
    "--from",
    "0",
    "--to",
    "150deg",
    "--duration",
    "1.5",
    "--steps",
];

#[test]
fn simulate_adds_tau_and_energies_that_follow_the_pendulum() {
    let mut args = SIMULATE.to_vec();
    args.extend(["300", "--dynamics"]);
    let (header, rows) = columns(&stdout_of(&args));
    let base = ["t", "q:O", "qd:O", "qdd:O"];
    let tip = ["x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az"].map(|c| format!("{c}:tip"));
    let mut want: Vec<String> = base.iter().map(|s| s.to_string()).collect();
    want.extend(tip);
    want.extend(["tau:O", "kinetic", "potential", "power"].map(String::from));
    assert_eq!(header, want);
    let (lc, i) = (L / 2.0, M * (L * L + W * W) / 12.0 + M * L * L / 4.0);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (q, qd, qdd, tau) = (col("q:O"), col("qd:O"), col("qdd:O"), col("tau:O"));
    let (kin, pot, pow) = (col("kinetic"), col("potential"), col("power"));
    for r in &rows {
        let want = i * r[qdd] + M * G * lc * r[q].sin();
        assert!(
            (r[tau] - want).abs() <= 1e-10 * (1.0 + want.abs()),
            "{} vs {want}",
            r[tau]
        );
        assert!((r[kin] - 0.5 * i * r[qd] * r[qd]).abs() <= 1e-12);
        assert!((r[pot] + M * G * lc * r[q].cos()).abs() <= 1e-12);
        assert!((r[pow] - r[tau] * r[qd]).abs() <= 1e-12 * (1.0 + r[pow].abs()));
    }
    // d(kinetic + potential)/dt = power, by central differences (dt = 5 ms, O(dt²)).
    let dt = rows[1][0] - rows[0][0];
    let peak = rows.iter().fold(0.0f64, |a, r| a.max(r[pow].abs()));
    for k in 1..rows.len() - 1 {
        let e = |r: &Vec<f64>| r[kin] + r[pot];
        let de = (e(&rows[k + 1]) - e(&rows[k - 1])) / (2.0 * dt);
        assert!(
            (de - rows[k][pow]).abs() <= 1e-3 * peak,
            "t = {}",
            rows[k][0]
        );
    }
}

#[test]
fn without_the_flag_the_columns_are_unchanged() {
    let mut plain = SIMULATE.to_vec();
    plain.push("20");
    let mut dynamic = plain.clone();
    dynamic.push("--dynamics");
    let (a, b) = (stdout_of(&plain), stdout_of(&dynamic));
    assert_eq!(a.lines().count(), b.lines().count());
    for (x, y) in a.lines().zip(b.lines()) {
        assert!(
            y.starts_with(x) && y[x.len()..].matches(',').count() == 4,
            "{x}\n{y}"
        );
    }
    let solve = [
        "solve",
        "graphs/four-bar.toml",
        "--set",
        "O2=1",
        "--rate",
        "O2=2",
        "--json",
    ];
    let v = json_of(&solve);
    assert!(v.get("tau").is_none() && v.get("reactions").is_none());
}

#[test]
fn solve_json_has_tau_and_reactions() {
    let v = json_of(&[
        "solve",
        PENDULUM,
        "--set",
        "O=60deg",
        "--rate",
        "O=2",
        "--accel",
        "O=-3",
        "--dynamics",
        "--json",
    ]);
    let th = 60f64.to_radians();
    let (lc, i) = (L / 2.0, M * (L * L + W * W) / 12.0 + M * L * L / 4.0);
    let tau = i * -3.0 + M * G * lc * th.sin();
    assert!((num(field(&v, "tau"), "O") - tau).abs() < 1e-10);
    assert!((num(&v, "power") - 2.0 * tau).abs() < 1e-10);
    assert!((num(&v, "kinetic") - 0.5 * i * 4.0).abs() < 1e-12);
    let o = field(field(&v, "reactions"), "O");
    assert_eq!(o["determinate"], true);
    let moment: Vec<f64> = o["moment"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert!(
        (moment[2] - tau).abs() < 1e-10,
        "about the pivot only the drive: {moment:?}"
    );
    // The pivot force holds the rod's weight and accelerates its centre of mass.
    let force: Vec<f64> = o["force"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let (s, c) = th.sin_cos();
    let cdd = [lc * (-3.0 * c - 4.0 * s), lc * (-3.0 * s + 4.0 * c)];
    assert!((force[0] - M * cdd[0]).abs() < 1e-10 && (force[1] - M * (cdd[1] + G)).abs() < 1e-10);

    // Overconstrained: the four-bar taken spatially leaves 3 states of self-stress.
    let v = json_of(&[
        "solve",
        "graphs/four-bar.toml",
        "--set",
        "O2=1",
        "--rate",
        "O2=2",
        "--dynamics",
        "--json",
    ]);
    let rank = field(&v, "reactions_rank");
    assert_eq!(rank["states_of_self_stress"], 3);
    assert_eq!(rank["rank"], 3);
    for j in ["O2", "A", "B", "O4"] {
        assert_eq!(
            field(field(&v, "reactions"), j)["determinate"],
            false,
            "{j}"
        );
    }
}

/// The three components of a JSON vector.
fn vec3(v: &serde_json::Value) -> [f64; 3] {
    let a = v.as_array().expect("a vector");
    std::array::from_fn(|i| a[i].as_f64().unwrap())
}

#[test]
fn with_a_structure_indeterminate_joints_get_the_compliant_wrench_and_keep_the_minimum_norm() {
    let dir = TempDir::new("compliant");
    let text = std::fs::read_to_string("graphs/bennett.toml").unwrap()
        + "\n[dynamics]\ngravity = [0, 0, -9.80665]\n\n[structure]\n";
    let file = dir.write("bennett.toml", &text);
    let v = json_of(&[
        "solve",
        &file,
        "--set",
        "J1=2",
        "--rate",
        "J1=1.5",
        "--dynamics",
        "--json",
    ]);
    let rank = field(&v, "reactions_rank");
    assert_eq!(rank["states_of_self_stress"], 3);
    assert!(
        rank["compliant"]["residual"].as_f64().unwrap() < 1e-9,
        "{rank}"
    );
    let mut differs = 0.0f64;
    for j in ["J1", "J2", "J3", "J4"] {
        let r = field(field(&v, "reactions"), j);
        assert_eq!(r["determinate"], false, "{j}");
        assert_eq!(r["method"], "compliant", "{j}");
        let (c, n) = (vec3(&r["force"]), vec3(&r["minimum_norm"]["force"]));
        differs = differs.max((0..3).map(|i| (c[i] - n[i]).abs()).fold(0.0, f64::max));
    }
    assert!(differs > 1e-6, "the two solutions coincide: {differs:e}");
    let text = stdout_of(&["solve", &file, "--set", "J1=2", "--dynamics"]);
    assert!(text.contains("compliant solution"), "{text}");

    // Determinate (no loop): the same wrench either way, and no compliant solve.
    let text = std::fs::read_to_string(PENDULUM).unwrap() + "\n[structure]\n";
    let file = dir.write("pendulum.toml", &text);
    let v = json_of(&["solve", &file, "--set", "O=1", "--dynamics", "--json"]);
    let o = field(field(&v, "reactions"), "O");
    assert_eq!(o["method"], "exact");
    assert!(o.get("minimum_norm").is_none());
    assert!(field(&v, "reactions_rank").get("compliant").is_none());
}

#[test]
fn solve_text_shows_the_drive_and_the_joints() {
    let out = stdout_of(&[
        "solve",
        "graphs/slider-crank.toml",
        "--set",
        "O=30deg",
        "--rate",
        "O=10",
        "--dynamics",
    ]);
    assert!(
        out.contains("tau (N·m or N)") && out.contains("drive power"),
        "{out}"
    );
    assert!(
        out.contains("not determinate") && out.contains("states of self-stress"),
        "{out}"
    );
}

#[test]
fn a_file_without_mass_properties_exits_2_saying_how_to_add_them() {
    run(&[
        "solve",
        "graphs/bennett.toml",
        "--set",
        "J1=0.2",
        "--dynamics",
    ])
    .input_error(&[
        "--dynamics needs mass properties",
        "[[body]]",
        "graphs/pendulum.toml",
    ]);
    run(&[
        "simulate",
        "graphs/bennett.toml",
        "--input",
        "J1",
        "--from",
        "0",
        "--to",
        "0.3",
        "--duration",
        "1",
        "--steps",
        "3",
        "--dynamics",
    ])
    .input_error(&["--dynamics needs mass properties"]);
}

#[test]
fn an_impossible_inertia_exits_2_at_its_place() {
    let tmp = TempDir::new("inertia");
    let text = std::fs::read_to_string(common::root().join(PENDULUM))
        .unwrap()
        .replace(
            "inertia = [\"m*(l^2 + w^2)/12\", \"m*w^2/6\", \"m*(l^2 + w^2)/12\", 0, 0, 0]",
            "inertia = [1, 1, 3, 0, 0, 0]",
        );
    let file = tmp.write("bad.toml", &text);
    let line = text.lines().position(|l| l.starts_with("inertia")).unwrap() + 1;
    run(&["solve", &file, "--set", "O=0", "--dynamics"]).input_error(&[
        &format!("bad.toml:{line}:11"),
        "triangle inequality",
        "∫ x y dm",
    ]);
}

#[test]
fn help_teaches_the_flag() {
    let s = stdout_of(&["simulate", "--help"]);
    assert!(
        s.contains("--dynamics") && s.contains("tau:ID") && s.contains("[[body]]"),
        "{s}"
    );
    let s = stdout_of(&["solve", "--help"]);
    assert!(
        s.contains("--dynamics") && s.contains("not determinate"),
        "{s}"
    );
}

#[test]
fn a_welded_coupler_needs_the_four_bars_drive_torque() {
    // four-bar-welded.toml is four-bar.toml with its coupler made of two bodies joined by a
    // `fixed` joint, the whole coupler's mass on one of them: one rigid body either way, so the
    // drive torque along the same motion is the same (the four-bar's is checked against
    // Lagrange's equations in crates/kinematics/tests/dynamics.rs). 1e-12 of the peak torque.
    let tau = |graph: &str| {
        let text = stdout_of(&[
            "simulate",
            &common::graph(graph),
            "--input",
            "O2",
            "--from",
            "0",
            "--to",
            "2",
            "--duration",
            "0.5",
            "--steps",
            "40",
            "--dynamics",
        ]);
        let (names, rows) = columns(&text);
        let c = names.iter().position(|n| n == "tau:O2").unwrap();
        rows.iter().map(|r| r[c]).collect::<Vec<f64>>()
    };
    let (plain, welded) = (tau("four-bar.toml"), tau("four-bar-welded.toml"));
    assert_eq!(plain.len(), 41);
    let peak = plain.iter().fold(0.0f64, |m, t| m.max(t.abs()));
    assert!(peak > 1e-3, "a motion that needs a torque: {peak}");
    for (i, (a, b)) in plain.iter().zip(&welded).enumerate() {
        assert!((a - b).abs() <= 1e-12 * peak, "sample {i}: {a} vs {b}");
    }
}

#[test]
fn the_generic_report_draws_the_pendulums_drive_torque() {
    // At a constant 1 rad/s the pendulum's hinge needs τ = m g (l/2) sin θ (no angular
    // acceleration; the centripetal force has no moment about the hinge), the power is τ·1 and
    // the kinetic energy I/2 with I = m(l² + w²)/12 + m l²/4 — the closed form, not our output.
    let dir = TempDir::new("report-drive");
    let out = dir.path("out");
    run(&["report", PENDULUM, "--out", &out]).status(0);
    let out = std::path::Path::new(&out);
    for f in ["drive-force.svg", "drive-power.svg"] {
        assert!(out.join(f).is_file(), "{f}");
        let html = std::fs::read_to_string(out.join("index.html")).unwrap();
        assert!(html.contains(f), "index.html shows {f}");
    }
    let (header, rows) = columns(&std::fs::read_to_string(out.join("drive.csv")).unwrap());
    assert_eq!(header, ["input", "tau:O", "power", "kinetic", "potential"]);
    assert!(rows.len() > 10, "{} samples", rows.len());
    let (lc, i) = (L / 2.0, M * (L * L + W * W) / 12.0 + M * L * L / 4.0);
    // drive.csv has 9 decimals: 1e-9 absolute.
    for r in &rows {
        let tau = M * G * lc * r[0].sin();
        assert!(
            (r[1] - tau).abs() <= 2e-9,
            "θ {}: τ {} vs {tau}",
            r[0],
            r[1]
        );
        assert!((r[2] - r[1]).abs() <= 2e-9, "power = τ at 1 rad/s");
        assert!((r[3] - 0.5 * i).abs() <= 2e-9, "kinetic {}", r[3]);
        assert!(
            (r[4] + M * G * lc * r[0].cos()).abs() <= 2e-9,
            "potential {}",
            r[4]
        );
    }
    // A file without mass properties has no drive figures.
    let plain = dir.path("plain");
    run(&["report", &common::graph("bennett.toml"), "--out", &plain]).status(0);
    assert!(!std::path::Path::new(&plain).join("drive.csv").exists());
}
