//! The expansion of every graph in `graphs/` (and of rings and chains with other counts) is
//! what it was before module copies shared their expression trees: the same ids, bodies, kinds,
//! printed expressions and, bit for bit, the same evaluated joint screws, joint and point
//! positions. The reference is a digest of each graph, computed with the expansion that cloned
//! whole trees per copy (commit 6ee3648) and committed in `fixtures/expansion-digests.txt`.

use fnv::FnvHasher;
use screwkit_graph::expr::Expr;
use screwkit_graph::{Mechanism, Vec3Expr};
use screwkit_test_support::{graph_files, load_graph};
use std::hash::Hasher;

const DIGESTS: &str = include_str!("fixtures/expansion-digests.txt");

/// Graphs with module counts other than the file's, so copies beyond a handful are covered.
const VARIANTS: &[(&str, &[&str])] = &[
    ("tsdam-ring.toml", &["units=7"]),
    ("tsdam-ring.toml", &["units=40", "phi=12deg"]),
    ("tsdam-ring-spherical.toml", &["units=9"]),
    ("lazy-tongs.toml", &["n=17"]),
];

struct Digest(FnvHasher);

impl Digest {
    fn text(&mut self, s: &str) {
        self.0.write(s.as_bytes());
        self.0.write_u8(0xff);
    }

    fn number(&mut self, x: f64) {
        self.0.write_u64(x.to_bits());
    }

    fn expr(&mut self, e: &Expr, params: &dyn Fn(&str) -> Option<f64>) {
        self.text(&e.to_text());
        match e.eval::<f64>(params) {
            Ok(x) => self.number(x),
            Err(err) => self.text(&err.to_string()),
        }
    }

    fn vec3(&mut self, v: &Vec3Expr, params: &dyn Fn(&str) -> Option<f64>) {
        v.iter().for_each(|e| self.expr(e, params));
    }
}

fn digest(m: &Mechanism) -> String {
    let mut d = Digest(FnvHasher::default());
    let values = m.param_values_f64();
    let params = |name: &str| {
        m.params
            .iter()
            .position(|p| p.name == name)
            .map(|i| values[i])
    };
    m.bodies.iter().for_each(|b| d.text(b));
    for j in &m.joints {
        d.text(&j.id);
        d.text(j.kind.name());
        j.bodies.iter().for_each(|&b| d.text(&m.bodies[b]));
        d.vec3(&j.at, &params);
        j.axis.iter().for_each(|a| d.vec3(a, &params));
        j.axes.iter().flatten().for_each(|a| d.vec3(a, &params));
        j.pitch.iter().for_each(|p| d.expr(p, &params));
    }
    for p in &m.points {
        d.text(&p.id);
        d.text(&m.bodies[p.body]);
        d.vec3(&p.at, &params);
    }
    let twists = m.joint_twists(&values).expect("the screws evaluate");
    for t in twists.iter().flatten() {
        t.w.iter().chain(t.v.iter()).for_each(|&x| d.number(x));
    }
    let positions = m.joint_positions(&values).expect("the joints evaluate");
    let points = m.point_positions(&values).expect("the points evaluate");
    for v in positions.iter().chain(&points) {
        v.iter().for_each(|&x| d.number(x));
    }
    format!(
        "{} joints, {} points, {} bodies, {:016x}",
        m.joints.len(),
        m.points.len(),
        m.bodies.len(),
        d.0.finish()
    )
}

/// Each graph's line of the fixture: `NAME [PARAM=VALUE …]: digest`.
fn lines() -> Vec<String> {
    let plain = graph_files().into_iter().map(|name| (name, Vec::new()));
    let variants = VARIANTS
        .iter()
        .map(|(name, params)| (name.to_string(), params.to_vec()));
    plain
        .chain(variants)
        .map(|(name, params)| {
            let m = load_graph(&name, &params);
            let label = std::iter::once(name.as_str())
                .chain(params.iter().copied())
                .collect::<Vec<_>>()
                .join(" ");
            format!("{label}: {}", digest(&m))
        })
        .collect()
}

#[test]
fn expansion_is_unchanged_bit_for_bit() {
    let now = lines();
    let committed: Vec<&str> = DIGESTS.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(
        now.iter().map(String::as_str).collect::<Vec<_>>(),
        committed,
        "the expansion changed (every line is NAME [PARAMS]: counts, digest)"
    );
}
