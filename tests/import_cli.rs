//! URDF and MJCF models on the command line: `screwkit import`, every command reading a model
//! as it reads a graph file, the round trip graph → `export --mjcf` → import, and refusals
//! located at the model's line and column.

use crate::common;

use common::{TempDir, json_of, run, stdout_of};
use serde_json::Value;

const URDF: &str = "graphs/interop/four-bar.urdf";
const CLOSURES: &str = "graphs/interop/four-bar.closures.toml";
const MJCF: &str = "graphs/interop/four-bar-connect.xml";

/// Each example with an input value inside its regular range and its mobility counted by hand
/// (not by screwkit), so that a round trip that changes the mechanism cannot agree with itself.
/// (graph file, input values, hand-counted mobility, the count written out).
type RoundTrip = (
    &'static str,
    &'static [(&'static str, f64)],
    u64,
    &'static str,
);

const ROUND_TRIPS: &[RoundTrip] = &[
    (
        "four-bar.toml",
        &[("O2", 0.5)],
        1,
        "planar: 3(n − 1) − 2j = 3·3 − 2·4 = 1",
    ),
    (
        "four-bar-welded.toml",
        &[("O2", 0.5)],
        1,
        "the four-bar; its weld comes back as a <weld> that makes the two plates one body",
    ),
    (
        "slider-crank.toml",
        &[("O", 0.4)],
        1,
        "planar: 3·3 − 2·4 = 1",
    ),
    (
        "five-bar.toml",
        &[("O1", 0.2), ("O5", -0.1)],
        2,
        "planar: 3·4 − 2·5 = 2",
    ),
    (
        "spherical-four-bar.toml",
        &[("O1", 0.3)],
        1,
        "spherical: 3(n − 1) − 2j = 3·3 − 2·4 = 1",
    ),
    (
        "bennett.toml",
        &[("J1", 0.3)],
        1,
        "Bennett's 4R (Bennett 1903): one freedom, where Grübler–Kutzbach says −2",
    ),
    (
        "rssr.toml",
        &[("R1", 0.3)],
        2,
        "6(4 − 1 − 4) + (1 + 3 + 3 + 1) = 2: the crank's and the coupler's idle spin",
    ),
    (
        "six-bar.toml",
        &[("O2", 0.3)],
        1,
        "planar Watt/Stephenson: 3·5 − 2·7 = 1",
    ),
];

fn mobility(file: &str, extra: &[&str]) -> Value {
    let mut args = vec!["mobility", file, "--json"];
    args.extend_from_slice(extra);
    json_of(&args)
}

fn solve(file: &str, set: &[(&str, f64)]) -> Value {
    let mut args = vec!["solve".to_string(), file.to_string(), "--json".to_string()];
    for (j, v) in set {
        args.push("--set".into());
        args.push(format!("{j}={v}"));
    }
    json_of(&args)
}

fn position(v: &Value) -> [f64; 3] {
    let p = v["position"].as_array().expect("a position");
    [0, 1, 2].map(|i| p[i].as_f64().expect("a number"))
}

#[test]
fn the_examples_have_mobility_one_where_mujoco_counts_three() {
    // URDF + closures: the planar four-bar, 3·3 − 2·4 = 1.
    let u = mobility(URDF, &["--closures", CLOSURES]);
    assert_eq!(u["mobility"], 1, "{u}");
    assert_eq!(u["freedoms"], 4);
    // MuJoCo: three hinges (nv = 3) and a connect. The hinges and the connect's rotation about
    // z span the planar 3-system, its rotations about x and y add 2: rank 5 of 6, mobility 1.
    let m = mobility(MJCF, &[]);
    assert_eq!(m["mobility"], 1, "{m}");
    assert_eq!(m["freedoms"], 6);
    assert_eq!(m["rank"], 5);
    assert_eq!(m["finite_mobility"], 1);
}

#[test]
fn urdf_and_closures_give_the_graph_files_results() {
    let toml = solve("graphs/four-bar.toml", &[("O2", 1.1)]);
    let urdf = {
        let r = run(&[
            "solve",
            URDF,
            "--closures",
            CLOSURES,
            "--set",
            "O2=1.1",
            "--json",
        ]);
        r.success();
        r.json()
    };
    for id in ["O2", "A", "B", "O4"] {
        let (a, b) = (&toml["joints"][id]["q"], &urdf["joints"][id]["q"]);
        assert!(
            (a.as_f64().unwrap() - b.as_f64().unwrap()).abs() < 1e-12,
            "{id}: {a} vs {b}"
        );
    }
    let (a, b) = (
        position(&toml["points"]["P"]),
        position(&urdf["points"]["P"]),
    );
    assert!(
        (0..3).all(|i| (a[i] - b[i]).abs() < 1e-12),
        "P: {a:?} vs {b:?}"
    );
    // And the imported file, written out, is a graph file that gives the same.
    let dir = TempDir::new("import-urdf");
    let out = dir.path("four-bar.toml");
    run(&["import", URDF, "--closures", CLOSURES, "--out", &out]).status(0);
    let again = solve(&out, &[("O2", 1.1)]);
    assert_eq!(again["points"], urdf["points"]);
}

#[test]
fn graph_to_mjcf_to_graph_keeps_mobility_and_positions() {
    let dir = TempDir::new("import-round-trip");
    for &(name, set, expected, why) in ROUND_TRIPS {
        let graph = format!("graphs/{name}");
        let mjcf = stdout_of(&["export", &graph, "--mjcf"]);
        let xml = dir.write(&name.replace(".toml", ".xml"), &mjcf);
        let (before, after) = (mobility(&graph, &[]), mobility(&xml, &[]));
        assert_eq!(before["mobility"], expected, "{name} ({why}): {before}");
        assert_eq!(
            after["mobility"], expected,
            "{name} after the round trip ({why}): {after}"
        );
        assert_eq!(
            after["finite_mobility"], before["finite_mobility"],
            "{name}"
        );
        let (a, b) = (solve(&graph, set), solve(&xml, set));
        let points = a["points"].as_object().expect("points");
        assert!(!points.is_empty(), "{name} has no points to compare");
        for (id, p) in points {
            let (pa, pb) = (position(p), position(&b["points"][id]));
            assert!(
                (0..3).all(|i| (pa[i] - pb[i]).abs() < 1e-9),
                "{name}: point {id} at {set:?}: {pa:?} vs {pb:?}"
            );
        }
        // One MuJoCo joint per freedom, named by its label: the q of every freedom survives,
        // except those of a revolute or spherical chord the export closes with `connect`s
        // (no joint: it reads back as spherical joints at the connects' anchors).
        let model = json_of(&["export", &graph, "--json"]);
        let connected = connected_chord_freedoms(&model);
        for (label, q) in a["joints"].as_object().expect("joints") {
            let back = &b["joints"][label]["q"];
            if back.is_null() && connected.contains(label) {
                continue;
            }
            let (x, y) = (q["q"].as_f64().unwrap(), back.as_f64().unwrap_or(f64::NAN));
            assert!((x - y).abs() < 1e-9, "{name}: {label} = {x} vs {y}");
        }
    }
}

/// The labels of the freedoms of revolute and spherical chords without an input: the joints
/// outside the spanning tree of `export --json` that `export --mjcf` closes with `connect`s.
fn connected_chord_freedoms(model: &Value) -> Vec<String> {
    let in_tree: Vec<u64> = model["tree"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|t| t["factors"].as_array().unwrap())
        .map(|f| f["freedom"].as_u64().unwrap())
        .collect();
    let freedoms = model["freedoms"].as_array().unwrap();
    let inputs = model["inputs"].as_array().unwrap();
    freedoms
        .iter()
        .enumerate()
        .filter(|(i, f)| {
            !in_tree.contains(&(*i as u64))
                && (f["kind"] == "revolute" || f["kind"] == "spherical")
                && !freedoms
                    .iter()
                    .any(|g| g["joint"] == f["joint"] && inputs.contains(&g["label"]))
        })
        .map(|(_, f)| f["label"].as_str().unwrap().to_string())
        .collect()
}

#[test]
fn import_prints_or_writes_the_graph_file() {
    let text = stdout_of(&["import", MJCF]);
    assert!(text.contains("kind = \"spherical\""), "{text}");
    assert!(text.contains("id = \"O4\""));
    let dir = TempDir::new("import-out");
    let out = dir.path("m.toml");
    run(&["import", MJCF, "--out", &out]).status(0);
    assert_eq!(std::fs::read_to_string(&out).unwrap(), text);
    // Loops, reports and every other command read the model too.
    let loops = stdout_of(&["loops", URDF, "--closures", CLOSURES]);
    assert!(loops.contains("O4"), "{loops}");
}

#[test]
fn refusals_point_at_the_models_line() {
    let dir = TempDir::new("import-errors");
    let floating = dir.write(
        "f.urdf",
        "<robot name=\"r\">\n  <link name=\"a\"/>\n  <link name=\"b\"/>\n  <joint name=\"j\" type=\"floating\">\n    <parent link=\"a\"/><child link=\"b\"/>\n  </joint>\n</robot>\n",
    );
    run(&["mobility", &floating]).input_error(&[
        "f.urdf:4:25",
        "floating joint cannot be used",
        "fix the base",
    ]);
    let mimic = dir.write(
        "m.urdf",
        "<robot name=\"r\">\n  <link name=\"a\"/><link name=\"b\"/>\n  <joint name=\"j\" type=\"revolute\">\n    <parent link=\"a\"/><child link=\"b\"/>\n    <mimic joint=\"k\"/>\n  </joint>\n</robot>\n",
    );
    run(&["import", &mimic]).input_error(&["m.urdf:5:5", "mimic joints cannot be used"]);
    let free = dir.write(
        "free.xml",
        "<mujoco>\n  <worldbody>\n    <body name=\"b\">\n      <joint name=\"j\" type=\"free\"/>\n    </body>\n  </worldbody>\n</mujoco>\n",
    );
    run(&["solve", &free]).input_error(&["free.xml:4:29", "free joint cannot be used"]);
    let unknown = dir.write(
        "u.xml",
        "<mujoco>\n  <worldbody>\n    <body>\n      <joint type=\"hinj\"/>\n    </body>\n  </worldbody>\n</mujoco>\n",
    );
    run(&["mobility", &unknown]).input_error(&[
        "u.xml:4:20",
        "unknown type `hinj`",
        "hinge, slide, ball",
    ]);
    // An error in the closure file is located there.
    let closures = dir.write(
        "c.toml",
        "[[closure]]\nid = \"O4\"\nkind = \"revolute\"\nbodies = [\"frame\", \"rockr\"]\nat = [0.1, 0, 0]\naxis = [0, 0, 1]\n",
    );
    run(&["mobility", URDF, "--closures", &closures]).input_error(&[
        "c.toml:4:20",
        "the URDF has no link `rockr`",
        "`rocker`",
    ]);
    // A weld that is open at qpos0 cannot be assembled: exit 1.
    let open = dir.write(
        "open.xml",
        "<mujoco>\n  <worldbody>\n    <body name=\"a\">\n      <joint name=\"j\"/>\n    </body>\n  </worldbody>\n  <equality>\n    <weld body1=\"a\" relpose=\"0 0 1 1 0 0 0\"/>\n  </equality>\n</mujoco>\n",
    );
    run(&["mobility", &open]).fails(1, &["open.xml:8:30", "weld `weld1` is open at qpos0"]);
    run(&["mobility", "graphs/four-bar.toml", "--closures", CLOSURES])
        .input_error(&["--closures is for URDF models"]);
}
