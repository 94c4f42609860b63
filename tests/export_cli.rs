//! `screwkit export --json`: the exported model means what its `convention` says. Checked
//! independently of screwkit's numerics: take a configuration from `screwkit solve`, multiply
//! the exported loop factors with an SE(3) exponential written here (Rodrigues), and the
//! product must be the identity.

use crate::common;

use common::{TempDir, json_of, run, stdout_of};
use serde_json::Value;

type M4 = [[f64; 4]; 4];

fn mul(a: &M4, b: &M4) -> M4 {
    let mut c = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            c[i][j] = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

/// exp of the twist θ·(ω; v) with |ω| = 1 or ω = 0 (Murray, Li, Sastry, Prop. 2.8).
fn exp(s: &[f64], theta: f64) -> M4 {
    let (w, v) = ([s[0], s[1], s[2]], [s[3], s[4], s[5]]);
    let n = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
    let mut g = [[0.0; 4]; 4];
    g[3][3] = 1.0;
    if n < 1e-12 {
        for i in 0..3 {
            g[i][i] = 1.0;
            g[i][3] = v[i] * theta;
        }
        return g;
    }
    let k = [[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]];
    let (st, ct) = (theta.sin(), theta.cos());
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let kk: f64 = (0..3).map(|m| k[i][m] * k[m][j]).sum();
            r[i][j] = if i == j { 1.0 } else { 0.0 } + st * k[i][j] + (1.0 - ct) * kk;
        }
    }
    // p = (I − R)(ω × v) + ω ωᵀ v θ
    let wxv = [
        w[1] * v[2] - w[2] * v[1],
        w[2] * v[0] - w[0] * v[2],
        w[0] * v[1] - w[1] * v[0],
    ];
    let wv = w[0] * v[0] + w[1] * v[1] + w[2] * v[2];
    for i in 0..3 {
        g[i][3] = wxv[i] - (0..3).map(|j| r[i][j] * wxv[j]).sum::<f64>() + w[i] * wv * theta;
        g[i][..3].copy_from_slice(&r[i]);
    }
    g
}

#[test]
fn exported_loops_close_at_a_solved_configuration() {
    for (file, set) in [
        ("graphs/bennett.toml", "J1=1.1"),
        ("graphs/rssr.toml", "R1=0.9"),
        ("graphs/six-bar.toml", "O2=0.7"),
    ] {
        let model = json_of(&["export", file, "--json"]);
        let input = model["inputs"][0].as_str().unwrap().to_string();
        let set = format!("{input}={}", set.split('=').nth(1).unwrap());
        let solved = json_of(&["solve", file, "--set", &set, "--json"]);
        let freedoms = model["freedoms"].as_array().unwrap();
        let q: Vec<f64> = freedoms
            .iter()
            .map(|f| {
                solved["joints"][f["label"].as_str().unwrap()]["q"]
                    .as_f64()
                    .unwrap()
            })
            .collect();
        let screws: Vec<Vec<f64>> = freedoms
            .iter()
            .map(|f| {
                f["screw"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
                    .collect()
            })
            .collect();
        for lp in model["loops"].as_array().unwrap() {
            let mut g: M4 = [
                [1.0, 0.0, 0.0, 0.0],
                [0.0, 1.0, 0.0, 0.0],
                [0.0, 0.0, 1.0, 0.0],
                [0.0, 0.0, 0.0, 1.0],
            ];
            for factor in lp.as_array().unwrap() {
                let f = factor["freedom"].as_u64().unwrap() as usize;
                let sign = factor["sign"].as_f64().unwrap();
                g = mul(&g, &exp(&screws[f], sign * q[f]));
            }
            for (i, row) in g.iter().enumerate() {
                for (j, x) in row.iter().enumerate() {
                    let want = if i == j { 1.0 } else { 0.0 };
                    assert!(
                        (x - want).abs() < 1e-9,
                        "{file}: loop product [{i}][{j}] = {x}"
                    );
                }
            }
        }
        // Sanity: the configuration is far from the reference, so closure is not trivial.
        assert!(q.iter().any(|x| x.abs() > 0.5), "{file}: {q:?}");
    }
}

#[test]
fn export_requires_a_format() {
    run(&["export", "graphs/bennett.toml"]).status(2);
}

// ---- `screwkit export --mjcf` -------------------------------------------------------------
//
// The MJCF is read with roxmltree (so it must be well-formed XML) and its kinematics is
// evaluated here with MuJoCo's documented semantics: a body's frame is its parent's moved by
// `pos`; its joints act in order, each in the body frame as moved by the ones before it (a
// hinge rotates about `axis` through `pos`, a slide translates along `axis`); a weld holds
// body2 at `relpose` in body1's frame; a connect holds body1's `anchor` (in its frame) on the
// point of body2 where it is at qpos = 0. The counts are checked against the JSON export, the
// positions against `screwkit solve` and against the JSON model's own tree and loops.

const IDENTITY: M4 = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

fn translation(p: [f64; 3]) -> M4 {
    let mut g = IDENTITY;
    for i in 0..3 {
        g[i][3] = p[i];
    }
    g
}

/// Inverse of a rigid transform.
fn inverse(g: &M4) -> M4 {
    let mut h = IDENTITY;
    for i in 0..3 {
        for j in 0..3 {
            h[i][j] = g[j][i];
        }
        h[i][3] = -(0..3).map(|k| g[k][i] * g[k][3]).sum::<f64>();
    }
    h
}

fn max_diff(a: &M4, b: &M4) -> f64 {
    (0..4)
        .flat_map(|i| (0..4).map(move |j| (a[i][j] - b[i][j]).abs()))
        .fold(0.0, f64::max)
}

fn numbers(s: &str) -> Vec<f64> {
    s.split_whitespace().map(|x| x.parse().unwrap()).collect()
}

fn vec3_attr(n: roxmltree::Node, name: &str) -> [f64; 3] {
    n.attribute(name).map_or([0.0; 3], |s| {
        let v = numbers(s);
        [v[0], v[1], v[2]]
    })
}

#[derive(Debug)]
struct MjJoint {
    name: String,
    hinge: bool,
    pos: [f64; 3],
    axis: [f64; 3],
}

#[derive(Debug)]
struct MjBody {
    name: String,
    parent: Option<usize>,
    pos: [f64; 3],
    joints: Vec<MjJoint>,
}

#[derive(Debug, Default)]
struct Mjcf {
    bodies: Vec<MjBody>,
    /// (name, body, pos)
    sites: Vec<(String, usize, [f64; 3])>,
    /// (name, body1, body2, relpose)
    welds: Vec<(String, usize, usize, Vec<f64>)>,
    /// (name, body1, body2, anchor in body1's frame)
    connects: Vec<(String, usize, usize, [f64; 3])>,
    /// (joint1, joint2, polycoef): joint1 = Σ c_i joint2^i
    couplings: Vec<(String, String, Vec<f64>)>,
    /// (name, joint)
    actuators: Vec<(String, String)>,
}

fn parse_mjcf(xml: &str) -> Mjcf {
    let doc = roxmltree::Document::parse(xml).expect("well-formed XML");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "mujoco");
    let section = |tag: &str| {
        root.children()
            .filter(|n| n.has_tag_name(tag))
            .flat_map(|n| n.descendants().skip(1))
            .filter(|n| n.is_element())
            .collect::<Vec<_>>()
    };
    let world = section("worldbody");
    let mut out = Mjcf::default();
    let mut index = std::collections::HashMap::new();
    for n in world.iter().copied().filter(|n| n.has_tag_name("body")) {
        assert!(n.attribute("quat").is_none() && n.attribute("euler").is_none());
        let parent = n
            .ancestors()
            .skip(1)
            .find(|a| a.has_tag_name("body"))
            .map(|a| index[&a.id()]);
        let joints = n
            .children()
            .filter(|c| c.has_tag_name("joint"))
            .map(|c| MjJoint {
                name: c.attribute("name").unwrap().to_string(),
                hinge: match c.attribute("type") {
                    Some("hinge") => true,
                    Some("slide") => false,
                    t => panic!("joint type {t:?}"),
                },
                pos: vec3_attr(c, "pos"),
                axis: vec3_attr(c, "axis"),
            })
            .collect();
        index.insert(n.id(), out.bodies.len());
        out.bodies.push(MjBody {
            name: n.attribute("name").unwrap().to_string(),
            parent,
            pos: vec3_attr(n, "pos"),
            joints,
        });
    }
    let body = |name: &str| {
        out.bodies
            .iter()
            .position(|b| b.name == name)
            .unwrap_or_else(|| panic!("no body {name}"))
    };
    let mut sites = Vec::new();
    for n in world.iter().filter(|n| n.has_tag_name("site")) {
        let b = n.ancestors().find(|a| a.has_tag_name("body")).unwrap();
        sites.push((
            n.attribute("name").unwrap().to_string(),
            body(b.attribute("name").unwrap()),
            vec3_attr(*n, "pos"),
        ));
    }
    let mut welds = Vec::new();
    let mut connects = Vec::new();
    let mut couplings = Vec::new();
    for n in section("equality") {
        match n.tag_name().name() {
            "weld" => welds.push((
                n.attribute("name").unwrap().to_string(),
                body(n.attribute("body1").unwrap()),
                body(n.attribute("body2").unwrap()),
                numbers(n.attribute("relpose").unwrap()),
            )),
            "connect" => connects.push((
                n.attribute("name").unwrap().to_string(),
                body(n.attribute("body1").unwrap()),
                body(n.attribute("body2").unwrap()),
                vec3_attr(n, "anchor"),
            )),
            "joint" => couplings.push((
                n.attribute("joint1").unwrap().to_string(),
                n.attribute("joint2").unwrap().to_string(),
                numbers(n.attribute("polycoef").unwrap()),
            )),
            t => panic!("unexpected equality {t}"),
        }
    }
    let actuators = section("actuator")
        .iter()
        .map(|n| {
            assert!(n.has_tag_name("position"));
            (
                n.attribute("name").unwrap().to_string(),
                n.attribute("joint").unwrap().to_string(),
            )
        })
        .collect();
    out.sites = sites;
    out.welds = welds;
    out.connects = connects;
    out.couplings = couplings;
    out.actuators = actuators;
    out
}

/// Rotation by `angle` about the unit `axis` through `p`, as a 4×4 transform.
fn hinge(p: [f64; 3], axis: [f64; 3], angle: f64) -> M4 {
    let n = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
    let w = [axis[0] / n, axis[1] / n, axis[2] / n];
    let v = [
        p[1] * w[2] - p[2] * w[1],
        p[2] * w[0] - p[0] * w[2],
        p[0] * w[1] - p[1] * w[0],
    ];
    exp(&[w[0], w[1], w[2], v[0], v[1], v[2]], angle)
}

impl Mjcf {
    /// World pose of every body for joint values `q` (by MuJoCo joint name; absent = 0).
    fn poses(&self, q: &std::collections::HashMap<String, f64>) -> Vec<M4> {
        let mut q = q.clone();
        for (j1, j2, c) in &self.couplings {
            let x = q.get(j2).copied().unwrap_or(0.0);
            q.insert(j1.clone(), c[0] + c[1] * x + c[2] * x * x);
        }
        let mut poses: Vec<M4> = Vec::with_capacity(self.bodies.len());
        for b in &self.bodies {
            let mut g = mul(
                &b.parent.map_or(IDENTITY, |p| poses[p]),
                &translation(b.pos),
            );
            for j in &b.joints {
                let x = q.get(&j.name).copied().unwrap_or(0.0);
                let t = if j.hinge {
                    hinge(j.pos, j.axis, x)
                } else {
                    translation([j.axis[0] * x, j.axis[1] * x, j.axis[2] * x])
                };
                g = mul(&g, &t);
            }
            poses.push(g);
        }
        poses
    }

    fn site_positions(&self, poses: &[M4]) -> Vec<(String, [f64; 3])> {
        self.sites
            .iter()
            .map(|(name, b, p)| {
                let g = mul(&poses[*b], &translation(*p));
                (name.clone(), [g[0][3], g[1][3], g[2][3]])
            })
            .collect()
    }

    /// Each weld's violation body1 · relpose · body2⁻¹ (the identity when it holds).
    fn weld_errors(&self, poses: &[M4]) -> Vec<(String, M4)> {
        self.welds
            .iter()
            .map(|(name, b1, b2, rel)| {
                assert_eq!(
                    &rel[3..],
                    &[1.0, 0.0, 0.0, 0.0],
                    "{name}: relpose quaternion"
                );
                let e = mul(
                    &mul(&poses[*b1], &translation([rel[0], rel[1], rel[2]])),
                    &inverse(&poses[*b2]),
                );
                (name.clone(), e)
            })
            .collect()
    }

    /// Each connect's violation (m): body1's anchor against its partner on body2, the point of
    /// body2 where the anchor is at qpos = 0 (MuJoCo's compiler computes it so).
    fn connect_errors(&self, poses: &[M4]) -> Vec<(String, f64)> {
        let reference = self.poses(&std::collections::HashMap::new());
        let point = |g: &M4, p: [f64; 3]| mul(g, &translation(p));
        self.connects
            .iter()
            .map(|(name, b1, b2, anchor)| {
                let at = point(&reference[*b1], *anchor);
                let on2 = mul(&inverse(&reference[*b2]), &at);
                let (x1, x2) = (point(&poses[*b1], *anchor), mul(&poses[*b2], &on2));
                let e = (0..3)
                    .map(|i| (x1[i][3] - x2[i][3]).abs())
                    .fold(0.0, f64::max);
                (name.clone(), e)
            })
            .collect()
    }
}

/// What the JSON export says the MJCF must contain.
struct Expected {
    bodies: usize,
    joints: usize,
    welds: usize,
    connects: usize,
    couplings: usize,
    sites: usize,
    actuators: usize,
}

/// The chords (joints no tree entry crosses; a `fixed` chord has no freedom but is one):
/// (kind, freedoms, carries an input).
fn chords(model: &Value) -> Vec<(String, usize, bool)> {
    let in_tree: std::collections::HashSet<&str> = model["tree"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["joint"].as_str().unwrap())
        .collect();
    let inputs = model["inputs"].as_array().unwrap();
    let freedoms = model["freedoms"].as_array().unwrap();
    model["joints"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|j| !in_tree.contains(j["id"].as_str().unwrap()))
        .map(|j| {
            let own: Vec<&Value> = freedoms.iter().filter(|f| f["joint"] == j["id"]).collect();
            let input = own.iter().any(|f| inputs.iter().any(|x| *x == f["label"]));
            (j["kind"].as_str().unwrap().to_string(), own.len(), input)
        })
        .collect()
}

/// A chord is closed by connects (spherical: one, revolute: two) unless it carries an input
/// or is of another kind: then by a closure body and a weld.
fn connects_of(kind: &str, input: bool) -> usize {
    match kind {
        _ if input => 0,
        "spherical" => 1,
        "revolute" => 2,
        _ => 0,
    }
}

fn expected_counts(model: &Value) -> Expected {
    let freedoms = model["freedoms"].as_array().unwrap();
    let helical = freedoms.iter().filter(|f| f["kind"] == "helical").count();
    let loops = model["loops"].as_array().unwrap().len();
    let chords = chords(model);
    assert_eq!(chords.len(), loops, "one chord per loop");
    let welded: Vec<_> = chords
        .iter()
        .filter(|(k, _, i)| connects_of(k, *i) == 0)
        .collect();
    let connected: usize = chords.iter().map(|(k, _, i)| connects_of(k, *i)).sum();
    let unjointed: usize = chords
        .iter()
        .filter(|(k, _, i)| connects_of(k, *i) > 0)
        .map(|c| c.1)
        .sum();
    Expected {
        // every graph body, plus one closure body per welded chord
        bodies: model["bodies"].as_array().unwrap().len() + welded.len(),
        // a connected chord's freedoms have no MuJoCo joint
        joints: freedoms.len() + helical - unjointed,
        welds: welded.len(),
        connects: connected,
        couplings: helical,
        sites: model["points"].as_array().unwrap().len(),
        actuators: model["inputs"].as_array().unwrap().len(),
    }
}

fn check_counts(what: &str, mjcf: &Mjcf, model: &Value) {
    let e = expected_counts(model);
    let joints: usize = mjcf.bodies.iter().map(|b| b.joints.len()).sum();
    assert_eq!(mjcf.bodies.len(), e.bodies, "{what}: bodies");
    assert_eq!(joints, e.joints, "{what}: joints");
    assert_eq!(mjcf.welds.len(), e.welds, "{what}: welds");
    assert_eq!(mjcf.connects.len(), e.connects, "{what}: connects");
    assert_eq!(
        mjcf.couplings.len(),
        e.couplings,
        "{what}: helical couplings"
    );
    assert_eq!(mjcf.sites.len(), e.sites, "{what}: sites");
    assert_eq!(mjcf.actuators.len(), e.actuators, "{what}: actuators");
    // The ground has no joint; every other graph body has exactly its tree joint's freedoms.
    let ground = model["ground"].as_str().unwrap();
    let g = mjcf.bodies.iter().find(|b| b.name == ground).unwrap();
    assert!(g.joints.is_empty() && g.parent.is_none(), "{what}: ground");
    for (name, _, _) in &mjcf.sites {
        assert!(
            model["points"]
                .as_array()
                .unwrap()
                .iter()
                .any(|p| p["id"] == name.as_str()),
            "{what}: site {name} is no point"
        );
    }
    for (name, joint) in &mjcf.actuators {
        assert_eq!(
            name, joint,
            "{what}: an actuator drives the joint it is named after"
        );
        assert!(
            model["inputs"]
                .as_array()
                .unwrap()
                .iter()
                .any(|i| i == joint.as_str())
        );
    }
}

#[test]
fn mjcf_counts_match_the_model_for_the_example_graphs() {
    for (file, params) in [
        ("graphs/four-bar.toml", None),
        ("graphs/four-bar-welded.toml", None),
        ("graphs/slider-crank.toml", None),
        ("graphs/rssr.toml", None),
        ("graphs/sarrus.toml", None),
        ("graphs/lazy-tongs.toml", Some("n=5")),
        ("graphs/tsdam-ring.toml", Some("units=4")),
        ("graphs/tsdam-ring-spherical.toml", Some("units=3")),
    ] {
        let mut args = vec!["export", file];
        if let Some(p) = params {
            args.extend(["--param", p]);
        }
        let model = json_of(&[args.as_slice(), &["--json"]].concat());
        let mjcf = parse_mjcf(&stdout_of(&[args.as_slice(), &["--mjcf"]].concat()));
        check_counts(file, &mjcf, &model);
    }
}

#[test]
fn mjcf_sites_and_welds_match_a_solved_configuration() {
    for (file, value) in [
        ("graphs/four-bar-welded.toml", "1.2"),
        ("graphs/bennett.toml", "1.1"),
        ("graphs/rssr.toml", "0.9"),
        ("graphs/six-bar.toml", "0.7"),
        ("graphs/slider-crank.toml", "0.6"),
        ("graphs/tsdam-unit.toml", "0.2"),
    ] {
        let model = json_of(&["export", file, "--json"]);
        let mjcf = parse_mjcf(&stdout_of(&["export", file, "--mjcf"]));
        let input = model["inputs"][0].as_str().unwrap();
        let solved = json_of(&[
            "solve",
            file,
            "--set",
            &format!("{input}={value}"),
            "--json",
        ]);
        let q: std::collections::HashMap<String, f64> = solved["joints"]
            .as_object()
            .unwrap()
            .iter()
            .map(|(k, v)| (k.clone(), v["q"].as_f64().unwrap()))
            .collect();
        assert!(
            q.values().any(|x| x.abs() > 0.1),
            "{file}: trivial configuration"
        );
        let poses = mjcf.poses(&q);
        for (name, x) in mjcf.site_positions(&poses) {
            let want = &solved["points"][&name]["position"];
            for i in 0..3 {
                let w = want[i].as_f64().unwrap();
                assert!(
                    (x[i] - w).abs() < 1e-9,
                    "{file}: site {name}[{i}] {} vs {w}",
                    x[i]
                );
            }
        }
        for (name, e) in mjcf.weld_errors(&poses) {
            assert!(
                max_diff(&e, &IDENTITY) < 1e-9,
                "{file}: weld {name} violated: {e:?}"
            );
        }
        for (name, e) in mjcf.connect_errors(&poses) {
            assert!(e < 1e-9, "{file}: connect {name} violated by {e:e} m");
        }
        // The same closures are violated away from the closed configuration.
        let open: std::collections::HashMap<String, f64> =
            q.keys().map(|k| (k.clone(), 0.3)).collect();
        let poses = mjcf.poses(&open);
        let worst = mjcf
            .weld_errors(&poses)
            .iter()
            .map(|(_, e)| max_diff(e, &IDENTITY))
            .chain(mjcf.connect_errors(&poses).into_iter().map(|(_, e)| e))
            .fold(0.0, f64::max);
        assert!(worst > 1e-3, "{file}: closures hold everywhere? {worst}");
    }
}

/// Every joint kind in the tree (some against the tree's direction) and as a chord, on bodies
/// and points whose names need escaping, a body called `world` and a joint whose id is the name
/// the helical slide would get. Every chord's loop passes through the ground, so a loop product
/// of the JSON model is the chord's weld violation itself.
const ALL_KINDS: &str = r#"
name = "all <kinds> & \"quotes\" 'here'"
ground = "g<&>\"'"

[[joint]]
id = "R<1>"
kind = "revolute"
bodies = ["g<&>\"'", "a&1"]
at = [0, 0, 0]
axis = [0, 0, 1]

[[joint]]
id = "P\"2"
kind = "prismatic"
bodies = ["b'2", "g<&>\"'"]
axis = [1, 0.2, 0]

[[joint]]
id = "H3"
kind = "helical"
bodies = ["g<&>\"'", "c>3"]
at = [0.3, 0.1, 0]
axis = [0, 1, 0.3]
pitch = 0.05

[[joint]]
id = "C4"
kind = "cylindrical"
bodies = ["d", "g<&>\"'"]
at = [0.1, -0.4, 0.2]
axis = [0.2, 0, 1]

[[joint]]
id = "U5"
kind = "universal"
bodies = ["g<&>\"'", "e"]
at = [-0.3, 0.2, 0.1]
axes = [[1, 0, 0], [0, 1, 0.5]]

[[joint]]
id = "S6"
kind = "spherical"
bodies = ["f", "g<&>\"'"]
at = [0.2, 0.5, -0.1]

[[joint]]
id = "R13"
kind = "revolute"
bodies = ["a&1", "world"]
at = [0.4, 0.4, 0]
axis = [0, 1, 0]

[[joint]]
id = "H3~slide"
kind = "revolute"
bodies = ["e", "h"]
at = [-0.5, 0.3, 0.1]
axis = [1, 1, 0]

[[joint]]
id = "S7"
kind = "spherical"
bodies = ["a&1", "b'2"]
at = [0.5, 0.1, 0.0]

[[joint]]
id = "U8"
kind = "universal"
bodies = ["c>3", "d"]
at = [0.2, -0.2, 0.3]
axes = [[0, 0, 1], [1, 0, 0]]

[[joint]]
id = "C9"
kind = "cylindrical"
bodies = ["e", "f"]
at = [0, 0.4, 0]
axis = [1, 0, 0]

[[joint]]
id = "H10"
kind = "helical"
bodies = ["a&1", "c>3"]
at = [0.3, 0.3, 0.3]
axis = [1, 0, 1]
pitch = -0.02

[[joint]]
id = "P11"
kind = "prismatic"
bodies = ["d", "e"]
axis = [0, 1, 1]

[[joint]]
id = "R12"
kind = "revolute"
bodies = ["f", "a&1"]
at = [0.1, 0.2, 0.6]
axis = [0, 0.6, 0.8]

[[joint]]
id = "R14"
kind = "revolute"
bodies = ["world", "b'2"]
at = [0.6, 0.3, 0.1]
axis = [0, 0, 1]

[[point]]
id = "tip <1> & \"2\""
body = "world"
at = [0.7, 0.7, 0]

[[point]]
id = "p'g"
body = "g<&>\"'"
at = [0.1, 0.1, 0.1]

[[point]]
id = "pc"
body = "c>3"
at = [0.3, 0.4, 0.2]

[[point]]
id = "ph"
body = "h"
at = [-0.6, 0.5, 0.3]

[input]
joints = ["R<1>"]
"#;

#[test]
fn mjcf_carries_every_joint_kind_and_escapes_every_name() {
    let dir = TempDir::new("mjcf");
    let file = &dir.write("all-kinds.toml", ALL_KINDS);
    let model = json_of(&["export", file, "--json"]);
    let xml = stdout_of(&["export", file, "--mjcf"]);
    let mjcf = parse_mjcf(&xml);
    check_counts("all kinds", &mjcf, &model);
    // Seven chords: the spherical and revolute ones without an input closed by connects (one,
    // two), the others by welds.
    let chords = chords(&model);
    assert_eq!(chords.len(), 7);
    let connected = chords
        .iter()
        .filter(|(k, _, i)| connects_of(k, *i) > 0)
        .count();
    assert!(connected >= 1, "{chords:?}");
    assert_eq!(mjcf.welds.len(), 7 - connected);
    assert_eq!(mjcf.couplings.len(), 2);

    // Names survive escaping exactly; `world` (MuJoCo's) and the slide's name are made unique.
    let doc = roxmltree::Document::parse(&xml).unwrap();
    assert_eq!(
        doc.root_element().attribute("model"),
        Some("all <kinds> & \"quotes\" 'here'")
    );
    let names: Vec<&str> = mjcf.bodies.iter().map(|b| b.name.as_str()).collect();
    for b in ["g<&>\"'", "a&1", "b'2", "c>3", "world~2"] {
        assert!(names.contains(&b), "body {b} in {names:?}");
    }
    // The spherical chord S7 is one connect, the revolute chords R12 and R14 two each.
    let mut connects: Vec<&str> = mjcf.connects.iter().map(|c| c.0.as_str()).collect();
    connects.sort_unstable();
    assert_eq!(
        connects,
        ["R12", "R12~2", "R14", "R14~2", "S7"],
        "{chords:?}"
    );
    // A welded chord's closure body is named after it; a connected chord has none.
    for (name, _, _, _) in &mjcf.welds {
        let closure = format!("{name}~closure");
        assert!(names.contains(&closure.as_str()), "{closure} in {names:?}");
    }
    for (name, _, _, _) in &mjcf.connects {
        let id = name.trim_end_matches("~2");
        assert!(
            !names.contains(&format!("{id}~closure").as_str()),
            "{id} has a closure body"
        );
    }
    assert!(!names.contains(&"world"));
    let joints: Vec<&str> = mjcf
        .bodies
        .iter()
        .flat_map(|b| b.joints.iter().map(|j| j.name.as_str()))
        .collect();
    for j in [
        "R<1>",
        "P\"2",
        "H3",
        "H3~slide",
        "H3~slide~2",
        "U8.2",
        "H10~slide",
    ] {
        assert!(joints.contains(&j), "joint {j} in {joints:?}");
    }
    let unique: std::collections::HashSet<&&str> = joints.iter().collect();
    assert_eq!(unique.len(), joints.len(), "joint names are unique");
    assert!(
        mjcf.sites.iter().any(|(n, _, _)| n == "tip <1> & \"2\""),
        "{:?}",
        mjcf.sites
    );
    assert!(xml.contains("&lt;") && xml.contains("&amp;") && xml.contains("&quot;"));

    // At an arbitrary configuration (closed or not) the MJCF places every body, site and weld
    // exactly where the JSON model's tree and loops do.
    let freedoms = model["freedoms"].as_array().unwrap();
    let screws: Vec<Vec<f64>> = freedoms
        .iter()
        .map(|f| {
            f["screw"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect();
    let q: Vec<f64> = (0..freedoms.len())
        .map(|i| 0.7 * ((i as f64 * 1.37 + 0.4).sin()))
        .collect();
    let q_named: std::collections::HashMap<String, f64> = freedoms
        .iter()
        .zip(&q)
        .map(|(f, &x)| (f["label"].as_str().unwrap().to_string(), x))
        .collect();
    let product = |factors: &[Value]| -> M4 {
        factors.iter().fold(IDENTITY, |g, fac| {
            let f = fac["freedom"].as_u64().unwrap() as usize;
            mul(&g, &exp(&screws[f], fac["sign"].as_f64().unwrap() * q[f]))
        })
    };
    // E_b(q): the displacement of every body from its reference pose, by the JSON tree.
    let mut displacement = std::collections::HashMap::new();
    displacement.insert(model["ground"].as_str().unwrap().to_string(), IDENTITY);
    for t in model["tree"].as_array().unwrap() {
        let parent = displacement[t["parent"].as_str().unwrap()];
        let g = mul(&parent, &product(t["factors"].as_array().unwrap()));
        displacement.insert(t["body"].as_str().unwrap().to_string(), g);
    }
    let reference = mjcf.poses(&std::collections::HashMap::new());
    let moved = mjcf.poses(&q_named);
    for (i, b) in mjcf.bodies.iter().enumerate() {
        if let Some(e) = displacement.get(&b.name.replace("world~2", "world")) {
            let want = mul(e, &reference[i]);
            assert!(max_diff(&moved[i], &want) < 1e-12, "body {}", b.name);
        }
    }
    for (name, x) in mjcf.site_positions(&moved) {
        let p = model["points"]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p["id"] == name.as_str())
            .unwrap();
        let e = displacement[p["body"].as_str().unwrap()];
        for i in 0..3 {
            let want = e[i][3]
                + (0..3)
                    .map(|k| e[i][k] * p["position"][k].as_f64().unwrap())
                    .sum::<f64>();
            assert!((x[i] - want).abs() < 1e-12, "site {name}");
        }
    }
    // At an open q every weld is violated. (Comparing each violation with its chord's loop
    // product held while loops were fundamental cycles from the ground; loops of the short
    // cycle basis start elsewhere and hold earlier chords, so that check needs the chord's
    // fundamental cycle, which the export does not list.)
    for (name, err) in mjcf.weld_errors(&moved) {
        assert!(
            max_diff(&err, &IDENTITY) > 1e-3,
            "weld {name} holds at an open q"
        );
    }
    for (name, err) in mjcf.connect_errors(&moved) {
        assert!(err > 1e-3, "connect {name} holds at an open q: {err:e}");
    }
}

#[test]
fn export_takes_exactly_one_format() {
    for args in [
        &["export", "graphs/bennett.toml", "--json", "--mjcf"][..],
        &["export", "graphs/bennett.toml"][..],
    ] {
        let r = run(args);
        r.status(2);
        let err = &r.stderr;
        assert!(err.contains("--json") && err.contains("--mjcf"), "{err}");
    }
    let help = stdout_of(&["export", "--help"]);
    assert!(help.contains("--mjcf") && help.contains("<weld>") && help.contains("qpos"));
}
