//! The TSDAM's measurement plugins, named in `papers/tsdam/paper.toml` by
//! `task = "measure"`: what no generic task expresses — the paper's equations and Table 2's
//! stowage measures under both readings of its scaling (`tsdam.geometry`), and the node
//! statistics of the ring deployment in the unit and ring frames (`tsdam.deployment`).
//!
//! Every value is SI (angles in rad); the claims convert to the printed unit. The claims,
//! the printed numbers and the verdicts are data (`papers/tsdam/`); nothing here knows them.

use crate::deployment::{Deployment, DeploymentSpec, adjacent_units, deploy_ring, node_stats};
use crate::geometry::{Scaling, deployed_phi, paper_equations, stowed_phi, table2_column};
use crate::lattice::{BARS, Node, TsdamDimensions};
use crate::stats::{AdjacentUnits, Frame, NodeStat, Stat};
use screwkit_validate::tree::{Node as Tree, Shape};
use screwkit_validate::{Measurement, Options};
use std::sync::{Arc, Mutex};

fn map(entries: Vec<(String, Tree)>) -> Tree {
    Tree::Map(entries)
}

fn entry(k: &str, v: Tree) -> (String, Tree) {
    (k.to_string(), v)
}

/// The Table 2 rows, as the claims name them.
pub const TABLE2_QUANTITIES: [&str; 10] = [
    "stretched_length",
    "deployed_height",
    "stowed_height",
    "deployed_diameter",
    "stowed_diameter",
    "deployed_volume",
    "stowed_volume",
    "storage_ratio_diameter",
    "storage_ratio_height",
    "storage_ratio_volume",
];

/// Path length (m) of `node` in the unit frame from stowed to deployed, whatever the drive
/// profile: the polyline of 20,000 closed-form positions (converged to 1e-9 relative).
pub fn node_path_length(node: Node) -> f64 {
    let d = TsdamDimensions::from_paper();
    let (a, b) = (stowed_phi(), deployed_phi());
    let steps = 20_000;
    let mut len = 0.0;
    let mut prev = d.node_position(node, a).unwrap_or_default();
    for i in 1..=steps {
        let phi = a + (b - a) * i as f64 / steps as f64;
        let p = d.node_position(node, phi).unwrap_or(prev);
        len += (p - prev).norm();
        prev = p;
    }
    len
}

/// Total turn (rad) of the bar a node's point is on (B on L3, H on L5; every other node on a
/// lattice bar, which turns by exactly Δφ), stowed to deployed in the unit frame.
pub fn node_bar_rotation(node: Node) -> f64 {
    let (a, b) = (stowed_phi(), deployed_phi());
    match node {
        Node::B | Node::H => {
            let d = TsdamDimensions::from_paper();
            let ang = |phi: f64| {
                let c = d.node_position(Node::A, phi).unwrap_or_default();
                let k = d.node_position(Node::B, phi).unwrap_or_default();
                (k.z - c.z).atan2(k.x - c.x)
            };
            (ang(b) - ang(a)).abs()
        }
        _ => b - a,
    }
}

/// `tsdam.geometry`: the unit's closed form and the paper's equations, no options.
///
/// `links.L1`…`links.L14` (eqs. 1–4 unrounded); `eq.l3` (eq. 1), `eq.l1` (eq. 2), `eq.l7`,
/// `eq.l7_from_rounded` (eq. 3 from the printed 6.645), `eq.l11`, `eq.l11_from_rounded`,
/// `eq.theta1_rounded` (eq. 5 solved with W = 5.09, L = 3.32), `eq.theta1_exact`, `eq.w`
/// (eq. 5 forward), `eq.h` (eq. 6); `unit.width` (3·L7·sin 40°), `unit.height_between_chords`,
/// `unit.overall_height` deployed and `unit.stowed_overall_height` (knee to knee), their
/// ratio's upper limit `unit.max_height_ratio` (folded flat), `unit.bar_length` (all 14 bars);
/// `table2.READING.N.QUANTITY` for READING `aperture25` (unit rescaled to a 25 m ring) and
/// `table1` (Table 1's lengths), N = 12, 18, 24, with `scale`; `nodes.X.path` and
/// `nodes.X.turn` (unit frame, stowed to deployed, any profile); `eq9.r.0..2` and
/// `eq9.screw.0..5`, the screw the unit file generates for its pin C1 at φ = 25°.
#[derive(Default)]
pub struct Geometry;

impl Geometry {
    fn tree(&self) -> Result<Tree, String> {
        let eqs = paper_equations();
        let d = TsdamDimensions::from_paper();
        let mut out = Vec::new();
        out.push(entry(
            "links",
            map(eqs
                .links
                .iter()
                .enumerate()
                .map(|(i, &l)| entry(&format!("L{}", i + 1), Tree::num(l)))
                .collect()),
        ));
        let rad = |deg: f64| deg.to_radians();
        out.push(entry(
            "eq",
            map(vec![
                entry("l3", Tree::num(eqs.eq1_l3)),
                entry("l1", Tree::num(eqs.eq2_l1)),
                entry("l7", Tree::num(eqs.eq3_l7)),
                entry("l7_from_rounded", Tree::num(eqs.eq3_l7_from_rounded)),
                entry("l11", Tree::num(eqs.eq4_l11)),
                entry("l11_from_rounded", Tree::num(eqs.eq4_l11_from_rounded)),
                entry("theta1_rounded", Tree::num(rad(eqs.eq5_theta1_deg_rounded))),
                entry("theta1_exact", Tree::num(rad(eqs.eq5_theta1_deg_exact))),
                entry("w", Tree::num(eqs.eq5_w)),
                entry("h", Tree::num(eqs.eq6_h)),
            ]),
        ));
        let lat = |e: crate::lattice::LatticeError| e.to_string();
        let (up, down) = (deployed_phi(), stowed_phi());
        let deployed_h = d.overall_height(up).map_err(lat)?;
        let stowed_h = d.overall_height(down).map_err(lat)?;
        let flat_h = d.overall_height(0.0).map_err(lat)?;
        let bar_length: f64 = BARS.iter().filter_map(|(n, _)| d.link(*n)).sum();
        out.push(entry(
            "unit",
            map(vec![
                entry("width", Tree::num(d.width(up))),
                entry(
                    "height_between_chords",
                    Tree::num(d.height_between_chords(up)),
                ),
                entry("overall_height", Tree::num(deployed_h)),
                entry("stowed_overall_height", Tree::num(stowed_h)),
                entry(
                    "max_height_ratio",
                    Tree::num(flat_h / d.height_between_chords(up)),
                ),
                entry("bar_length", Tree::num(bar_length)),
            ]),
        ));
        let mut t2 = Vec::new();
        for (name, scaling) in [
            ("aperture25", Scaling::Aperture25),
            ("table1", Scaling::Table1),
        ] {
            let mut cols = Vec::new();
            for n in [12usize, 18, 24] {
                let c = table2_column(n, scaling).map_err(|e| e.to_string())?;
                let mut q: Vec<(String, Tree)> = TABLE2_QUANTITIES
                    .iter()
                    .map(|k| entry(k, Tree::num(c.quantity(k).unwrap_or(f64::NAN))))
                    .collect();
                q.push(entry("scale", Tree::num(c.scale)));
                q.push(entry(
                    "bar_length",
                    Tree::num(n as f64 * bar_length * c.scale),
                ));
                cols.push(entry(&n.to_string(), map(q)));
            }
            t2.push(entry(name, map(cols)));
        }
        out.push(entry("table2", map(t2)));
        out.push(entry(
            "nodes",
            map(Node::ALL
                .iter()
                .map(|&n| {
                    entry(
                        n.name(),
                        map(vec![
                            entry("path", Tree::num(node_path_length(n))),
                            entry("turn", Tree::num(node_bar_rotation(n))),
                        ]),
                    )
                })
                .collect()),
        ));
        out.push(entry("eq9", eq9()?));
        Ok(map(out))
    }
}

/// The screw of pin C1 of the unit file at its reference φ = 25°: position and (ω; v).
fn eq9() -> Result<Tree, String> {
    let c = crate::eq9::eq9_from_unit_file()?;
    let list = |v: &[f64]| {
        map(v
            .iter()
            .enumerate()
            .map(|(i, &x)| entry(&i.to_string(), Tree::num(x)))
            .collect())
    };
    Ok(map(vec![
        entry("r", list(&c.r)),
        entry("screw", list(&c.screw)),
    ]))
}

impl Measurement for Geometry {
    fn name(&self) -> &'static str {
        "tsdam.geometry"
    }
    fn describe(&self) -> &'static str {
        "the TSDAM unit's closed form: Table 1 and eqs. 1–6, Table 2 under both scalings, node paths, eq. 9's screw; no options"
    }
    fn shape(&self, options: &Options) -> Result<Shape, String> {
        options.unknown(&[])?;
        // Cheap (closed form): the shape is that of the result.
        Ok(self.tree()?.shape("geometry"))
    }
    fn run(&self, options: &Options) -> Result<Tree, String> {
        options.unknown(&[])?;
        self.tree()
    }
}

/// `tsdam.deployment`: the hub ring deployed along a drive profile, and the statistics of
/// units 1 and 2 in the unit frame (origin O, X along E→Q) and the ring frame (ring axis).
///
/// Options: `units` (12), `steps` (106), `duration` (53, s), `profile` (`quintic`).
/// Paths: `duration`, `span` (solved time span), `scissor_at_26s` (rad, the profile's
/// 2φ at t = 26 s), `FRAME.uK.NODE.{v,w,a,e}.{max,min,avg}` for FRAME `unit` or `ring`, K = 1,
/// 2, with `FRAME.uK.NODE.path` = ∫|v| dt and `turn` = ∫|ω| dt over the solved span (profile
/// independent); `adjacent.FRAME.{mse_velocity, rmse_velocity, mse_acceleration,
/// rmse_acceleration}` (Sec. 8.2, SI squared).
///
/// The deployment is kept after a run ([`DeploymentMeasure::deployment`]) so that the report
/// draws the same motion the claims were judged on.
#[derive(Default)]
pub struct DeploymentMeasure {
    last: Mutex<Option<(DeploymentSpec, Arc<Deployment>)>>,
    /// Ring size and step count that replace the paper's options (a cheaper run of the same
    /// audit, for tests); `None` keeps them.
    pub overrides: (Option<usize>, Option<usize>),
}

const DEPLOYMENT_OPTIONS: [&str; 4] = ["units", "steps", "duration", "profile"];

fn spec_of(
    options: &Options,
    overrides: (Option<usize>, Option<usize>),
) -> Result<(DeploymentSpec, usize), String> {
    options.unknown(&DEPLOYMENT_OPTIONS)?;
    let d = DeploymentSpec::default();
    let units = match overrides.0 {
        Some(n) => n,
        None => options.count("units", 12)?,
    };
    if units < 3 {
        return Err(format!("units = {units}: a ring needs at least 3"));
    }
    let steps = match overrides.1 {
        Some(n) => n,
        None => options.count("steps", d.steps)?,
    };
    let duration = match options.get("duration") {
        None => d.duration,
        Some(v) => v
            .trim()
            .trim_end_matches(" s")
            .parse::<f64>()
            .map_err(|_| format!("option `duration` = `{v}` is not seconds"))?,
    };
    let spec = DeploymentSpec {
        steps,
        duration,
        profile: options.get("profile").unwrap_or(&d.profile).to_string(),
        ..d
    };
    spec.profile().map_err(|e| e.to_string())?;
    Ok((spec, units))
}

impl DeploymentMeasure {
    /// The deployment of the last run, if any.
    pub fn deployment(&self) -> Option<Arc<Deployment>> {
        self.last
            .lock()
            .ok()
            .and_then(|l| l.as_ref().map(|(_, d)| d.clone()))
    }

    /// The spec of the last run.
    pub fn spec(&self) -> Option<DeploymentSpec> {
        self.last
            .lock()
            .ok()
            .and_then(|l| l.as_ref().map(|(s, _)| s.clone()))
    }

    fn tree(spec: &DeploymentSpec, dep: Option<&Deployment>) -> Result<Tree, String> {
        let stats = |frame: Frame| -> Vec<NodeStat> {
            match dep {
                Some(d) => node_stats(d, frame, &[1, 2]),
                None => Vec::new(),
            }
        };
        let span = dep.map_or(f64::NAN, |d| {
            d.times.last().copied().unwrap_or(0.0) - d.times.first().copied().unwrap_or(0.0)
        });
        let stat = |s: Option<Stat>| {
            let s = s.unwrap_or(Stat {
                max: f64::NAN,
                min: f64::NAN,
                avg: f64::NAN,
            });
            map(vec![
                entry("max", Tree::num(s.max)),
                entry("min", Tree::num(s.min)),
                entry("avg", Tree::num(s.avg)),
            ])
        };
        let frame_tree = |frame: Frame| {
            let all = stats(frame);
            map([1usize, 2]
                .iter()
                .map(|&u| {
                    let nodes = crate::deployment::STAT_NODES
                        .iter()
                        .map(|n| {
                            let s = all.iter().find(|s| s.unit == u && s.node == n.name());
                            map(vec![
                                entry("v", stat(s.map(|s| s.v))),
                                entry("w", stat(s.map(|s| s.w))),
                                entry("a", stat(s.map(|s| s.a))),
                                entry("e", stat(s.map(|s| s.e))),
                                entry("path", Tree::num(s.map_or(f64::NAN, |s| s.v.avg * span))),
                                entry("turn", Tree::num(s.map_or(f64::NAN, |s| s.w.avg * span))),
                            ])
                        })
                        .zip(crate::deployment::STAT_NODES.iter())
                        .map(|(t, n)| entry(n.name(), t))
                        .collect();
                    entry(&format!("u{u}"), map(nodes))
                })
                .collect())
        };
        let adjacent = |frame: Frame| {
            let a: Option<AdjacentUnits> = dep.map(|d| adjacent_units(d, frame));
            let f = |g: fn(&AdjacentUnits) -> f64| Tree::num(a.as_ref().map_or(f64::NAN, g));
            map(vec![
                entry("mse_velocity", f(|a| a.mse_velocity)),
                entry("rmse_velocity", f(|a| a.rmse_velocity)),
                entry("mse_acceleration", f(|a| a.mse_acceleration)),
                entry("rmse_acceleration", f(|a| a.rmse_acceleration)),
            ])
        };
        let profile = spec.profile().map_err(|e| e.to_string())?;
        let at_26 = spec.scissor_at_tau(profile, 26.0 / spec.duration)[0].to_radians();
        Ok(map(vec![
            entry("duration", Tree::num(spec.duration)),
            entry("span", Tree::num(span)),
            entry("scissor_at_26s", Tree::num(at_26)),
            entry("unit", frame_tree(Frame::Unit)),
            entry("ring", frame_tree(Frame::Ring)),
            entry(
                "adjacent",
                map(vec![
                    entry("unit", adjacent(Frame::Unit)),
                    entry("ring", adjacent(Frame::Ring)),
                ]),
            ),
        ]))
    }
}

impl Measurement for DeploymentMeasure {
    fn name(&self) -> &'static str {
        "tsdam.deployment"
    }
    fn describe(&self) -> &'static str {
        "the TSDAM hub ring deployed 12.54° → 80°; options units (12), steps (106), duration (53 s), profile (quintic)"
    }
    fn shape(&self, options: &Options) -> Result<Shape, String> {
        let (spec, _) = spec_of(options, self.overrides)?;
        Ok(Self::tree(&spec, None)?.shape("deployment"))
    }
    fn run(&self, options: &Options) -> Result<Tree, String> {
        let (spec, units) = spec_of(options, self.overrides)?;
        let dep = Arc::new(deploy_ring(units, &spec).map_err(|e| e.to_string())?);
        let tree = Self::tree(&spec, Some(&dep))?;
        if let Ok(mut last) = self.last.lock() {
            *last = Some((spec, dep));
        }
        Ok(tree)
    }
}

/// Every TSDAM measurement, for a validation run (`screwkit validate`, the report).
#[derive(Default)]
pub struct TsdamMeasurements {
    /// Table 2's lengths, volumes and storage ratios, and the mobility table.
    pub geometry: Geometry,
    /// The deployment's node statistics (Table 6, Figs. 13–16).
    pub deployment: DeploymentMeasure,
    /// The frame analyses of the latched ring (Table 5).
    pub structure: crate::structure_measure::StructureMeasure,
}

impl TsdamMeasurements {
    /// The measurements at the paper's options, nothing run yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// As the validation engine takes them.
    pub fn list(&self) -> screwkit_validate::Measurements<'_> {
        screwkit_validate::Measurements(vec![&self.geometry, &self.deployment, &self.structure])
    }
}
