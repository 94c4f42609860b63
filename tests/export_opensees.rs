//! `screwkit export FILE --opensees`: the OpenSeesPy script of the structure `screwkit
//! structure` analyses. Its tables are checked against the graph files' geometry, sections and
//! loads worked out here by hand (closed forms of the portal frame and of the TSDAM unit at its
//! lock); when OpenSeesPy can be imported (`python3`, or the interpreter named by
//! SCREWKIT_OPENSEES_PYTHON), the script is run and its displacements and frequencies must
//! agree with `screwkit structure --json` to 1e-6 relative (benches/peers/.venv is used when
//! `benches/peers/run` has made it). Without OpenSeesPy that comparison is skipped with a note on
//! stderr (the suite installs nothing).

use crate::common;

use common::{TempDir, graph, json_of, run, stdout_of};
use serde_json::Value;
use std::f64::consts::PI;
use std::process::Command;

/// Relative agreement of OpenSees with screwkit: displacements (per case and per kind,
/// relative to the largest translation or rotation of the case) and frequencies.
const AGREE: f64 = 1e-6;

/// The rows of a table `NAME = [ … ]` of the script: every number on each line (parentheses,
/// commas and comments dropped; `INF` is infinity).
fn table(script: &str, name: &str) -> Vec<Vec<f64>> {
    let start = format!("{name} = [");
    let mut lines = script.lines().skip_while(|l| *l != start);
    assert!(lines.next().is_some(), "no table {name} in the script");
    lines
        .take_while(|l| *l != "]")
        .map(|l| {
            let l = l.split('#').next().unwrap();
            l.split([',', '(', ')', ' '])
                .filter(|t| !t.is_empty())
                .map(|t| match t {
                    "INF" => f64::INFINITY,
                    t => t.parse().unwrap_or_else(|_| panic!("`{t}` in {name}: {l}")),
                })
                .collect()
        })
        .collect()
}

/// A load case of the script: its name, nodal loads and uniform element loads.
type Case = (String, Vec<Vec<f64>>, Vec<Vec<f64>>);

fn cases(script: &str) -> Vec<Case> {
    let mut out: Vec<Case> = Vec::new();
    let mut in_uniform = false;
    let rows = script.lines().skip_while(|l| *l != "CASES = [").skip(1);
    for l in rows.take_while(|l| *l != "]") {
        let t = l.trim();
        if let Some(rest) = t.strip_prefix("{\"case\": \"") {
            out.push((rest.split('"').next().unwrap().into(), vec![], vec![]));
            in_uniform = false;
        } else if t.starts_with("], \"uniform\"") {
            in_uniform = true;
        } else if t.starts_with('(') {
            let v: Vec<f64> = t
                .split([',', '(', ')', ' '])
                .filter(|x| !x.is_empty())
                .map(|x| x.parse().unwrap())
                .collect();
            let c = out.last_mut().expect("a case first");
            if in_uniform { &mut c.2 } else { &mut c.1 }.push(v);
        }
    }
    out
}

fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
}

/// Node tag of the node at `p` (panics unless exactly one node sits there).
fn node_at(nodes: &[Vec<f64>], p: [f64; 3]) -> Vec<usize> {
    nodes
        .iter()
        .filter(|n| close(&n[1..4], &p, 1e-12))
        .map(|n| n[0] as usize)
        .collect()
}

/// Al 7075-T6 as the contract gives it.
const E: f64 = 71.7e9;
const NU: f64 = 0.33;
const RHO: f64 = 2810.0;

/// Area, second moment and Cowper's shear coefficient of a circular tube (outer D, wall t).
fn tube(d: f64, t: f64) -> (f64, f64, f64) {
    let (ro, ri) = (d / 2.0, d / 2.0 - t);
    let area = PI * (ro * ro - ri * ri);
    let i = PI / 4.0 * (ro.powi(4) - ri.powi(4));
    let m2 = (ri / ro).powi(2);
    let kappa = 6.0 * (1.0 + NU) * (1.0 + m2).powi(2)
        / ((7.0 + 6.0 * NU) * (1.0 + m2).powi(2) + (20.0 + 12.0 * NU) * m2);
    (area, i, kappa)
}

/// The element's properties: E G A J Iy Iz Avy Avz and the mass per length.
fn check_elements(elements: &[Vec<f64>], nodes: &[Vec<f64>], d: f64, t: f64, timoshenko: bool) {
    let (area, i, kappa) = tube(d, t);
    let g = E / (2.0 * (1.0 + NU));
    let shear = if timoshenko {
        kappa * area
    } else {
        f64::INFINITY
    };
    let rel = |a: f64, b: f64| a == b || (a - b).abs() <= 1e-12 * b.abs();
    for e in elements {
        assert_eq!(e.len(), 15, "{e:?}");
        let want = [E, g, area, 2.0 * i, i, i, shear, shear];
        for (k, (a, b)) in e[3..11].iter().zip(want).enumerate() {
            assert!(
                rel(*a, b),
                "element {}: property {k} is {a}, want {b}",
                e[0]
            );
        }
        assert!(
            rel(e[14], RHO * area),
            "element {} mass per length {}",
            e[0],
            e[14]
        );
        // vecxz: a unit vector across the element's axis.
        let pos = |tag: f64| nodes[tag as usize - 1][1..4].to_vec();
        let (a, b) = (pos(e[1]), pos(e[2]));
        let axis: Vec<f64> = (0..3).map(|k| b[k] - a[k]).collect();
        let dot: f64 = (0..3).map(|k| axis[k] * e[11 + k]).sum();
        let norm: f64 = e[11..14].iter().map(|x| x * x).sum::<f64>().sqrt();
        // … and it is our local z: ex × Z normalised (ex × X for a member along Z), the default
        // reference of crates/structure's local_axes, so that OpenSees's y = vecxz × x is ours.
        let l = dot_self(&axis).sqrt();
        let ex: Vec<f64> = axis.iter().map(|x| x / l).collect();
        let reference = if ex[2].abs() < 0.1f64.to_radians().cos() {
            [0.0, 0.0, 1.0]
        } else {
            [1.0, 0.0, 0.0]
        };
        let z = cross(&ex, &reference);
        let zn = dot_self(&z).sqrt();
        assert!(
            close(
                &e[11..14],
                &z.iter().map(|x| x / zn).collect::<Vec<_>>(),
                1e-12
            ),
            "element {}: vecxz {:?} is not ex × {reference:?}",
            e[0],
            &e[11..14]
        );
        assert!(
            (norm - 1.0).abs() < 1e-12 && dot.abs() < 1e-12,
            "element {} vecxz {:?}",
            e[0],
            &e[11..14]
        );
    }
}

fn dot_self(a: &[f64]) -> f64 {
    a.iter().map(|x| x * x).sum()
}

fn cross(a: &[f64], b: &[f64]) -> Vec<f64> {
    vec![
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// A python that can import OpenSeesPy, or None (said on stderr).
fn opensees_python() -> Option<String> {
    // The peers' venv (benches/peers/run installs OpenSeesPy there) when it exists.
    let venv = common::root().join("benches/peers/.venv/bin/python");
    let py = std::env::var("SCREWKIT_OPENSEES_PYTHON").unwrap_or_else(|_| {
        if venv.exists() {
            venv.display().to_string()
        } else {
            "python3".into()
        }
    });
    let ok = Command::new(&py)
        .args(["-c", "import openseespy.opensees"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        eprintln!(
            "export_opensees: `{py} -c \"import openseespy.opensees\"` fails: OpenSeesPy is not \
             installed, so the scripts are checked as text only and not run (pip install \
             openseespy, or set SCREWKIT_OPENSEES_PYTHON to a python that has it)"
        );
    }
    ok.then_some(py)
}

/// Run the script with OpenSees and compare with `screwkit structure FILE --json`.
fn agrees_with_opensees(script_path: &str, file: &str) {
    let Some(py) = opensees_python() else { return };
    let out = Command::new(&py)
        .arg(script_path)
        .output()
        .expect("python runs");
    assert!(
        out.status.success(),
        "the OpenSees script failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    // OpenSees may print its own lines on stdout: the result is the JSON line.
    let line = text
        .lines()
        .find(|l| l.starts_with('{'))
        .expect("a JSON line");
    let ops: Value = serde_json::from_str(line).unwrap();
    let sk = json_of(&["structure", file, "--json"]);
    let (oc, sc) = (
        ops["cases"].as_array().unwrap(),
        sk["cases"].as_array().unwrap(),
    );
    assert_eq!(oc.len(), sc.len());
    for (o, s) in oc.iter().zip(sc) {
        assert_eq!(o["case"], s["case"]);
        for kind in ["displacement", "rotation"] {
            let anchors = s["anchors"].as_object().unwrap();
            let get = |v: &Value| -> Vec<f64> {
                v.as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
                    .collect()
            };
            let scale = anchors
                .values()
                .flat_map(|a| get(&a[kind]))
                .fold(0.0f64, |m, x| m.max(x.abs()));
            assert!(scale > 0.0, "case {} moves nothing", s["case"]);
            for (id, a) in anchors {
                let (x, y) = (get(&o["anchors"][id][kind]), get(&a[kind]));
                for (p, q) in x.iter().zip(&y) {
                    assert!(
                        (p - q).abs() <= AGREE * scale,
                        "case {} anchor {id} {kind}: OpenSees {x:?}, screwkit {y:?} (scale {scale:e})",
                        s["case"]
                    );
                }
            }
        }
    }
    let (om, sm) = (
        ops["modes"].as_array().unwrap(),
        sk["modes"].as_array().unwrap(),
    );
    assert_eq!(om.len(), sm.len());
    assert!(!sm.is_empty());
    for (o, s) in om.iter().zip(sm) {
        let (f, g) = (
            o["frequency"].as_f64().unwrap(),
            s["frequency"].as_f64().unwrap(),
        );
        assert!(
            (f - g).abs() <= AGREE * g,
            "frequency: OpenSees {f} Hz, screwkit {g} Hz"
        );
    }
}

#[test]
fn portal_frame_script_is_the_frame_and_agrees_with_opensees() {
    let (h, b) = (3.0, 4.0);
    let dir = TempDir::new("opensees-portal");
    let path = dir.path("portal.py");
    run(&[
        "export",
        &graph("portal-frame.toml"),
        "--opensees",
        "--out",
        &path,
    ])
    .status(0);
    let script = std::fs::read_to_string(&path).unwrap();
    assert_eq!(
        script,
        stdout_of(&["export", &graph("portal-frame.toml"), "--opensees"])
    );

    // Nodes: each of the 4 bodies' two ends (the ground's two feet too), plus 7 interior nodes on
    // each 8-element member: 8 + 21; 24 elements.
    let nodes = table(&script, "NODES");
    let elements = table(&script, "ELEMENTS");
    assert_eq!(nodes.len(), 29);
    assert_eq!(elements.len(), 24);
    for (k, n) in nodes.iter().enumerate() {
        assert_eq!(n[0] as usize, k + 1, "node tags are 1, 2, …");
    }
    let mut expected: Vec<[f64; 3]> = Vec::new();
    for k in 0..=8 {
        let s = k as f64 / 8.0;
        expected.extend([[0.0, 0.0, s * h], [b, 0.0, s * h], [s * b, 0.0, h]]);
    }
    for n in &nodes {
        assert!(
            expected.iter().any(|p| close(&n[1..4], p, 1e-12)),
            "node {n:?} is off the frame"
        );
    }
    for p in &expected {
        assert!(!node_at(&nodes, *p).is_empty(), "no node at {p:?}");
    }
    // Every element is an eighth of its member.
    for e in &elements {
        let (p, q) = (&nodes[e[1] as usize - 1], &nodes[e[2] as usize - 1]);
        let l = (0..3)
            .map(|k| (p[k + 1] - q[k + 1]).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(
            (l - h / 8.0).abs() < 1e-12 || (l - b / 8.0).abs() < 1e-12,
            "element {e:?} length {l}"
        );
    }
    check_elements(&elements, &nodes, 0.08, 0.005, false);
    let sk = json_of(&[
        "structure",
        &graph("portal-frame.toml"),
        "--json",
        "--modes",
        "1",
    ]);
    assert_eq!(sk["nodes"].as_u64(), Some(nodes.len() as u64));
    assert_eq!(sk["elements"].as_u64(), Some(elements.len() as u64));

    // Supports: the ground's two feet, all six freedoms.
    let fixes = table(&script, "FIXES");
    let feet: Vec<usize> = [[0.0, 0.0, 0.0], [b, 0.0, 0.0]]
        .iter()
        .flat_map(|p| node_at(&nodes, *p))
        .collect();
    assert_eq!(fixes.len(), 2);
    for f in &fixes {
        assert!(
            feet.contains(&(f[0] as usize)),
            "support at node {} is not a foot",
            f[0]
        );
        assert_eq!(&f[1..], &[1.0; 6]);
    }
    // Links: the four latched joints, all six freedoms tied between coincident nodes.
    let equal = table(&script, "EQUAL_DOFS");
    assert_eq!(equal.len(), 4);
    for l in &equal {
        assert_eq!(&l[2..], &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0], "{l:?}");
        let (p, q) = (&nodes[l[0] as usize - 1], &nodes[l[1] as usize - 1]);
        assert!(
            close(&p[1..4], &q[1..4], 1e-12),
            "link {l:?} joins distinct places"
        );
    }
    assert!(table(&script, "RIGID_LINKS").is_empty());
    // The load: 1000 N along x at the knee B (0, 0, h), on the left column's node there.
    let cs = cases(&script);
    assert_eq!(cs.len(), 1);
    assert_eq!(cs[0].0, "sway");
    assert_eq!(cs[0].1.len(), 1);
    let load = &cs[0].1[0];
    assert!(node_at(&nodes, [0.0, 0.0, h]).contains(&(load[0] as usize)));
    assert_eq!(&load[1..], &[1000.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    assert!(cs[0].2.is_empty(), "no self-weight in this case");
    assert!(script.contains("MODES = 6\n"));

    agrees_with_opensees(&path, &graph("portal-frame.toml"));
}

/// The latched TSDAM unit with a structure table: Timoshenko tubes, 19 revolutes about y, a
/// nodal load at the knee and a self-weight case.
const UNIT_STRUCTURE: &str = r#"
[structure]
material = "al7075-t6"
section = { tube = { outer = "50 mm", wall = "3 mm" } }
elements = 4

[[structure.load]]
case = "knee"
at = "B"
force = [200, 300, -1000]

[[structure.load]]
case = "1g"
acceleration = [0, 0, -9.80665]
"#;

#[test]
fn tsdam_unit_script_releases_the_pins_and_agrees_with_opensees() {
    let dir = TempDir::new("opensees-unit");
    let text =
        std::fs::read_to_string(common::root().join(graph("tsdam-unit-latched.toml"))).unwrap();
    let file = dir.write("unit.toml", &format!("{text}{UNIT_STRUCTURE}"));
    let path = dir.path("unit.py");
    run(&["export", &file, "--opensees", "--out", &path]).status(0);
    let script = std::fs::read_to_string(&path).unwrap();
    let nodes = table(&script, "NODES");
    let elements = table(&script, "ELEMENTS");

    // The lattice at the lock (phi = 40°): a = L1/2, L1 = 5.09/sin 50°, node (i, j) at
    // ((i − j) u, 0, (i + j) v) with u = (a/2) sin φ, v = (a/2) cos φ; the knee B at (0, 0, 2v).
    let a = 5.09 / 50f64.to_radians().sin() / 2.0;
    let (u, v) = (
        a / 2.0 * 40f64.to_radians().sin(),
        a / 2.0 * 40f64.to_radians().cos(),
    );
    let lattice = [
        (0, 0),
        (2, 0),
        (-2, 0),
        (0, 2),
        (0, -2),
        (1, 0),
        (-1, 0),
        (0, 1),
        (0, -1),
        (-1, 1),
        (1, -1),
        (-1, 2),
        (-2, 1),
        (2, -1),
        (1, -2),
    ];
    for (i, j) in lattice {
        let p = [(i - j) as f64 * u, 0.0, (i + j) as f64 * v];
        assert!(
            !node_at(&nodes, p).is_empty(),
            "no node at lattice node ({i}, {j}) {p:?}"
        );
    }
    assert!(
        !node_at(&nodes, [0.0, 0.0, 2.0 * v]).is_empty(),
        "no node at the knee B"
    );
    for n in &nodes {
        assert!(
            n[2].abs() < 1e-12,
            "node {n:?} is out of the unit's plane y = 0"
        );
    }
    // 11 moving bars of 2–5 anchors each, 4 elements between neighbouring anchors: as counted
    // by `structure`.
    let sk = json_of(&["structure", &file, "--json", "--modes", "1"]);
    assert_eq!(sk["nodes"].as_u64(), Some(nodes.len() as u64));
    assert_eq!(sk["elements"].as_u64(), Some(elements.len() as u64));
    check_elements(&elements, &nodes, 0.05, 0.003, true);

    // The ground bar L1's five anchors (G, N, O, K, C) are the supports.
    let fixes = table(&script, "FIXES");
    assert_eq!(fixes.len(), 5);
    for (i, j) in [(-2, 0), (-1, 0), (0, 0), (1, 0), (2, 0)] {
        let at = node_at(&nodes, [(i - j) as f64 * u, 0.0, (i + j) as f64 * v]);
        assert!(
            fixes
                .iter()
                .any(|f| at.contains(&(f[0] as usize)) && f[1..] == [1.0; 6])
        );
    }
    // 19 revolutes about y: each ties ux uy uz rx rz of two coincident nodes and releases ry.
    let equal = table(&script, "EQUAL_DOFS");
    assert_eq!(equal.len(), 19);
    for l in &equal {
        assert_eq!(&l[2..], &[1.0, 2.0, 3.0, 4.0, 6.0], "{l:?}");
        let (p, q) = (&nodes[l[0] as usize - 1], &nodes[l[1] as usize - 1]);
        assert!(
            close(&p[1..4], &q[1..4], 1e-12),
            "joint {l:?} joins distinct places"
        );
    }
    assert_eq!(script.matches("(revolute), releases ry").count(), 19);
    // Self-weight: every element carries ρA g, downwards, in its own axes.
    let cs = cases(&script);
    assert_eq!(cs.len(), 2);
    assert_eq!((cs[0].0.as_str(), cs[1].0.as_str()), ("knee", "1g"));
    assert_eq!(cs[0].1.len(), 1);
    assert!(node_at(&nodes, [0.0, 0.0, 2.0 * v]).contains(&(cs[0].1[0][0] as usize)));
    assert_eq!(&cs[0].1[0][1..], &[200.0, 300.0, -1000.0, 0.0, 0.0, 0.0]);
    let (area, _, _) = tube(0.05, 0.003);
    assert_eq!(cs[1].2.len(), elements.len());
    for (q, e) in cs[1].2.iter().zip(&elements) {
        assert_eq!(q[0], e[0]);
        let w = (q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
        assert!(
            (w - RHO * area * 9.80665).abs() < 1e-9 * w,
            "element {} carries {w} N/m",
            e[0]
        );
        // In local axes: ex along the element, ez = vecxz, ey = ez × ex (OpenSees's y).
        let (p, r) = (&nodes[e[1] as usize - 1], &nodes[e[2] as usize - 1]);
        let axis: Vec<f64> = (0..3).map(|k| r[k + 1] - p[k + 1]).collect();
        let ex: Vec<f64> = axis.iter().map(|x| x / dot_self(&axis).sqrt()).collect();
        let ez = &e[11..14];
        let ey = cross(ez, &ex);
        let gravity = [0.0, 0.0, -RHO * area * 9.80665];
        let local = |d: &[f64]| (0..3).map(|k| d[k] * gravity[k]).sum::<f64>();
        // the script's order is wy, wz, wx (OpenSees's -beamUniform)
        let want = [local(&ey), local(ez), local(&ex)];
        assert!(
            close(&q[1..4], &want, 1e-9 * w),
            "element {}: load {:?}, want {want:?}",
            e[0],
            &q[1..4]
        );
    }

    agrees_with_opensees(&path, &file);
}

#[test]
fn skew_joint_axes_cannot_be_written_and_say_why() {
    let dir = TempDir::new("opensees-bennett");
    let text = std::fs::read_to_string(common::root().join(graph("bennett.toml"))).unwrap();
    let file = dir.write(
        "bennett.toml",
        &format!("{text}\n[structure]\nlatched = [\"J1\"]\n"),
    );
    run(&["export", &file, "--opensees"]).fails(
        1,
        &["not along world axes", "(revolute)", "latch that joint"],
    );
    // Latched everywhere, the same linkage is exported.
    let file = dir.write(
        "bennett-all.toml",
        &format!("{text}\n[structure]\nlatched = \"all\"\n"),
    );
    let script = stdout_of(&["export", &file, "--opensees"]);
    assert_eq!(table(&script, "EQUAL_DOFS").len(), 4);
    // The OpenSees-only flags need --opensees.
    run(&[
        "export",
        &graph("portal-frame.toml"),
        "--json",
        "--modes",
        "3",
    ])
    .usage_error(&["--opensees"]);
}
