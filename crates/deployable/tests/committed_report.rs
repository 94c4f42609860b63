//! The committed TSDAM report, checked against the closed-form lattice — without re-solving.
//!
//! `reports/tsdam/deployment.csv` and `node-stats.csv` are what the solver, the moving frames
//! and the statistics produced (graph file → Newton continuation → Lie-bracket rates →
//! frame-relative motion by num-dual). Here every number in them is recomputed from nothing but
//! the unit's closed form (`lattice.rs`: node positions as functions of the half scissor angle
//! φ), the ring's placement of each unit, and the drive profile written out below; time
//! derivatives come exactly from second-order dual numbers in `t`. No graph-file solve, no
//! kinematics, no frames code is involved, so a wrong committed number cannot agree by
//! construction.
//!
//! The Table 6 rows of `audit.csv` are then checked against the paper's own printed table
//! (parsed from `shared/paper/tsdam-paper.md`) and the committed statistics: the printed value,
//! ours, and the verdict each follow by rule.

use num_dual::{Dual2_64, DualNum};
use screwkit_deployable::lattice::{Node, TsdamDimensions};
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

type D = Dual2_64;

/// The report's drive (its `DEPLOYMENT_CHOICES`): scissor angle 12.54° → 80° in 53 s along the
/// quintic rest-to-rest profile s(τ) = 10τ³ − 15τ⁴ + 6τ⁵, τ = t / 53 s, in a 12-unit ring.
const STOWED_SCISSOR_DEG: f64 = 12.54;
const DEPLOYED_SCISSOR_DEG: f64 = 80.0;
const DURATION: f64 = 53.0;
const UNITS: usize = 12;

/// Relative agreement of the committed full-precision statistics with the closed form, as a
/// fraction of each quantity's largest value over all nodes (so that zeros and near-zeros are
/// judged on the quantity's scale). Measured: 3e-13 at worst.
const STATS_TOL: f64 = 1e-12;
/// The knees' accelerations (linear and angular) peak at the last solved sample, 0.5 s before
/// the dead centre (φd − φ = 4.9e-6 rad), where the closure is so ill-conditioned that the
/// solver's roundoff (closure residual 7e-15 there) is amplified into the accelerations:
/// measured 8.4e-10 of the scale for their maxima, 4e-12 for their averages.
const KNEE_ACCEL_TOL: f64 = 2e-9;
/// The knees' rates (linear and angular velocity) near the same dead centre: the velocity solve
/// there amplifies roundoff by the closure's conditioning (smallest kept σ/σ_max ≈ 1e-6 at the
/// last samples), so agreement beyond about 1e-16/1e-6 of the scale cannot be asked. Measured
/// after the time step of a driven motion (kinematics/src/step.rs, rates on the predictor's
/// factorisation): 3.2e-12 of the scale for the knee's angular-velocity average.
const KNEE_RATE_TOL: f64 = 1e-11;
/// deployment.csv prints positions and magnitudes with 7 significant digits (`%.6e`): half a
/// unit in the last digit, plus an absolute floor for values that are zero in the closed form
/// and roundoff (~1e-15 m) in the solver's output.
const PRINTED_REL: f64 = 5.000_1e-7;
const PRINTED_ABS: f64 = 1e-12;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn read(rel: &str) -> String {
    let p = repo().join(rel);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn dual(x: f64) -> D {
    D::from(x)
}

/// 2φ(t) in radians, with its first and second time derivatives carried by the dual number.
fn scissor(t: f64) -> D {
    let tau = D::new(t / DURATION, 1.0 / DURATION, 0.0);
    let s = tau.powi(3) * 10.0 - tau.powi(4) * 15.0 + tau.powi(5) * 6.0;
    (s * (DEPLOYED_SCISSOR_DEG - STOWED_SCISSOR_DEG) + STOWED_SCISSOR_DEG)
        * (std::f64::consts::PI / 180.0)
}

/// Which kind of bar a node's point is attached to in the ring file: the node's angular
/// motion is that bar's. Read from the graph file's `[[module.point]]` table (input data, not
/// a computed result).
fn point_bodies() -> HashMap<String, String> {
    let file: toml::Table = read("graphs/tsdam-ring.toml")
        .parse()
        .expect("ring file parses");
    let points = file["module"][0]["point"]
        .as_array()
        .expect("module points");
    points
        .iter()
        .map(|p| {
            (
                p["id"].as_str().unwrap().to_string(),
                p["body"].as_str().unwrap().to_string(),
            )
        })
        .collect()
}

/// One node's closed-form motion at one instant in one frame: position, velocity,
/// acceleration (m, m/s, m/s²) and the angle of its bar in the unit plane (rad) with its rates.
struct Closed {
    position: [D; 3],
    bar_angle: D,
}

impl Closed {
    fn speed(&self) -> f64 {
        norm(self.position.map(|x| x.v1))
    }
    fn acceleration(&self) -> f64 {
        norm(self.position.map(|x| x.v2))
    }
    fn angular_speed(&self) -> f64 {
        self.bar_angle.v1.abs()
    }
    fn angular_acceleration(&self) -> f64 {
        self.bar_angle.v2.abs()
    }
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Debug)]
enum Frame {
    Unit,
    Ring,
}

struct Model {
    dims: TsdamDimensions<D>,
    bodies: HashMap<String, String>,
}

impl Model {
    fn new() -> Self {
        let dims = TsdamDimensions::new(
            dual(5.09),
            dual(DEPLOYED_SCISSOR_DEG.to_radians()),
            dual(50f64.to_radians()),
        )
        .unwrap();
        // The knee formula below relies on the chords being exactly straight at 80°.
        let straight = dims.a().re * (DEPLOYED_SCISSOR_DEG / 2.0).to_radians().sin();
        assert!((dims.chord.re - straight).abs() <= 4.0 * f64::EPSILON * straight);
        Self {
            dims,
            bodies: point_bodies(),
        }
    }

    /// How far a knee stands above its corners, √(L3² − a² sin² φ). With the paper's unit
    /// L3 = a sin φd (φd = 40°, the lock: the chords straight), so it is written here as
    /// a·√(sin(φd − φ)·sin(φd + φ)), free of the cancellation of the difference of squares
    /// that costs five digits half a second before the lock.
    fn knee_rise(&self, phi: D) -> D {
        let lock = dual((DEPLOYED_SCISSOR_DEG / 2.0).to_radians());
        self.dims.a() * ((lock - phi).sin() * (lock + phi).sin()).sqrt()
    }

    /// Node `node` of unit `k` (1-based) at time `t`.
    ///
    /// Unit frame: the lattice's own coordinates (origin O, X along E→Q, Z up). Ring frame:
    /// unit 1's plane stands at the apothem r(φ) on +X with its X along +Y, unit k turned by
    /// (k − 1)·2π/N about the axis Z; the ring frame's origin (the centroid of the shared E, E2
    /// nodes) is on that axis at the lattice's z = 0, and the unit planes only translate, so a
    /// bar's angular motion is the same in both frames.
    fn node(&self, node: Node, k: usize, t: f64, frame: Frame) -> Closed {
        let phi = scissor(t) * 0.5;
        let local = match node {
            Node::B | Node::H => {
                let z = self.dims.a() * phi.cos() + self.knee_rise(phi);
                nalgebra::Vector3::new(dual(0.0), dual(0.0), if node == Node::B { z } else { -z })
            }
            _ => self.dims.node_position(node, phi).unwrap(),
        };
        let position = match frame {
            Frame::Unit => [local.x, local.y, local.z],
            Frame::Ring => {
                let r = self.dims.ring_radius(UNITS, phi).unwrap();
                let (x1, y1) = (r - local.y, local.x);
                let turn = (k - 1) as f64 * std::f64::consts::TAU / UNITS as f64;
                let (s, c) = turn.sin_cos();
                [x1 * c - y1 * s, x1 * s + y1 * c, local.z]
            }
        };
        let body = &self.bodies[node.name()];
        let bar_angle = match body.as_str() {
            // The chords L3..L6 run from a corner to a knee: corner (∓a sin φ, ±a cos φ), knee
            // (0, ±(a cos φ + rise)), so their angle to the X axis is ±atan(rise / (a sin φ)).
            "L3" | "L4" | "L5" | "L6" => (self.knee_rise(phi) / (self.dims.a() * phi.sin())).atan(),
            // Every other bar lies along a lattice direction, at ±φ (+ const) to Z.
            _ => phi,
        };
        Closed {
            position,
            bar_angle,
        }
    }
}

/// A CSV with a header and no quoted fields, as columns by name.
fn columns(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

fn num(s: &str) -> f64 {
    s.parse()
        .unwrap_or_else(|e| panic!("`{s}` is not a number: {e}"))
}

fn check_printed(what: &str, committed: f64, closed: f64, worst: &mut f64) {
    let err = (committed - closed).abs();
    let allowed = PRINTED_REL * closed.abs() + PRINTED_ABS;
    *worst = worst.max(err / allowed);
    assert!(
        err <= allowed,
        "{what}: committed {committed:e}, closed form {closed:e} (|Δ| {err:e} > {allowed:e})"
    );
}

fn node_of(label: &str) -> (Node, usize) {
    let (name, unit) = label.split_once('#').unwrap();
    (Node::from_name(name).unwrap(), unit.parse().unwrap())
}

/// The sample times of the committed deployment (a choice of the report: every 0.5 s, the lock
/// sample at 53 s excluded because the lock is a dead centre).
fn sample_times() -> Vec<f64> {
    let (_, rows) = columns(&read("reports/tsdam/deployment.csv"));
    rows.iter().map(|r| num(&r[0])).collect()
}

#[test]
fn deployment_samples_follow_the_closed_form() {
    let model = Model::new();
    let (header, rows) = columns(&read("reports/tsdam/deployment.csv"));
    assert_eq!(rows.len(), 106, "0 s to 52.5 s every 0.5 s");
    let mut worst: f64 = 0.0;
    let mut checked = 0usize;
    for (i, row) in rows.iter().enumerate() {
        let t = num(&row[0]);
        assert!((t - 0.5 * i as f64).abs() < 1e-9, "sample {i} at t = {t}");
        let s = scissor(t);
        let deg = |x: f64| x.to_degrees();
        for (col, want) in [
            (1, deg(s.re)),
            (2, deg(s.v1)),
            (3, deg(s.v2)),
            (4, deg(s.re)),
        ] {
            // Ten significant digits printed.
            let got = num(&row[col]);
            let allowed = 5.0001e-10 * want.abs() + 1e-12;
            assert!(
                (got - want).abs() <= allowed,
                "t = {t}: {} committed {got}, closed form {want}",
                header[col]
            );
        }
        assert!(num(&row[5]) < 1e-12, "closure residual {}", row[5]);
        for (col, name) in header.iter().enumerate().skip(6) {
            let mut parts = name.split(':');
            let (frame, label, what) = (
                parts.next().unwrap(),
                parts.next().unwrap(),
                parts.next().unwrap(),
            );
            let frame = if frame == "unit" {
                Frame::Unit
            } else {
                Frame::Ring
            };
            let (node, unit) = node_of(label);
            let c = model.node(node, unit, t, frame);
            let want = match what {
                "x" => c.position[0].re,
                "y" => c.position[1].re,
                "z" => c.position[2].re,
                "v" => c.speed(),
                "w" => c.angular_speed(),
                "a" => c.acceleration(),
                "e" => c.angular_acceleration(),
                other => panic!("unknown column kind {other}"),
            };
            check_printed(
                &format!("t = {t}, {name}"),
                num(&row[col]),
                want,
                &mut worst,
            );
            checked += 1;
        }
    }
    // Every column beyond the drive's: 2 frames × (17 positions × 3 + 2 units × 17 × 4).
    assert_eq!(checked, 106 * 2 * (17 * 3 + 2 * 17 * 4));
    println!("deployment.csv: {checked} numbers, worst |Δ| / allowed = {worst:.3}");
}

struct Stat {
    max: f64,
    min: f64,
    avg: f64,
}

/// Maximum, minimum and trapezoidal time average over the samples (the statistics' stated
/// definition, `stats.rs`).
fn stat(times: &[f64], values: &[f64]) -> Stat {
    let mut integral = 0.0;
    for i in 1..times.len() {
        integral += 0.5 * (values[i] + values[i - 1]) * (times[i] - times[i - 1]);
    }
    Stat {
        max: values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        min: values.iter().copied().fold(f64::INFINITY, f64::min),
        avg: integral / (times[times.len() - 1] - times[0]),
    }
}

type StatKey = (Frame, usize, String);

/// The closed-form statistics of every node of every unit in both frames:
/// key → [v, w, a, e] statistics.
fn closed_stats(times: &[f64]) -> BTreeMap<StatKey, [Stat; 4]> {
    let model = Model::new();
    let mut out = BTreeMap::new();
    for frame in [Frame::Unit, Frame::Ring] {
        for unit in 1..=UNITS {
            for node in Node::ALL {
                let series: Vec<Closed> = times
                    .iter()
                    .map(|&t| model.node(node, unit, t, frame))
                    .collect();
                let of =
                    |f: fn(&Closed) -> f64| stat(times, &series.iter().map(f).collect::<Vec<_>>());
                out.insert(
                    (frame, unit, node.name().to_string()),
                    [
                        of(Closed::speed),
                        of(Closed::angular_speed),
                        of(Closed::acceleration),
                        of(Closed::angular_acceleration),
                    ],
                );
            }
        }
    }
    out
}

#[test]
fn node_statistics_follow_the_closed_form() {
    let times = sample_times();
    let closed = closed_stats(&times);
    let (header, rows) = columns(&read("reports/tsdam/node-stats.csv"));
    assert_eq!(
        header.join(","),
        "frame,unit,node,v_max,v_min,v_avg,w_max,w_min,w_avg,a_max,a_min,a_avg,e_max,e_min,e_avg"
    );
    assert_eq!(
        rows.len(),
        2 * UNITS * 17,
        "every node of every unit, both frames"
    );
    // Each quantity's scale: its largest closed-form maximum over every node and frame.
    let mut scale = [0.0f64; 4];
    for stats in closed.values() {
        for (q, s) in stats.iter().enumerate() {
            scale[q] = scale[q].max(s.max);
        }
    }
    let mut worst = [0.0f64; 4];
    for row in &rows {
        let frame = match row[0].as_str() {
            "unit" => Frame::Unit,
            "ring" => Frame::Ring,
            other => panic!("unknown frame {other}"),
        };
        let key = (frame, num(&row[1]) as usize, row[2].clone());
        let want = &closed[&key];
        for q in 0..4 {
            for (j, w) in [want[q].max, want[q].min, want[q].avg]
                .into_iter()
                .enumerate()
            {
                let got = num(&row[3 + 3 * q + j]);
                let rel = (got - w).abs() / scale[q];
                worst[q] = worst[q].max(rel);
                let knee = key.2 == "B" || key.2 == "H";
                let tol = match (knee, q) {
                    (true, 2..) => KNEE_ACCEL_TOL,
                    (true, _) => KNEE_RATE_TOL,
                    _ => STATS_TOL,
                };
                assert!(
                    rel <= tol,
                    "{:?} unit {} node {}: {} committed {got:e}, closed form {w:e} ({rel:.1e} of the scale)",
                    key.0,
                    key.1,
                    key.2,
                    header[3 + 3 * q + j]
                );
            }
        }
    }
    println!("node-stats.csv: worst deviation / scale for v, w, a, e: {worst:?}");
}

/// The paper's Table 6, as printed: (node, unit) → the twelve cells (v, w, a, e × max, min, avg).
fn paper_table6() -> Vec<(String, usize, Vec<String>)> {
    let paper = std::fs::read_to_string(repo().join("../shared/paper/tsdam-paper.md"))
        .expect("shared/paper/tsdam-paper.md beside the checkout");
    let start = paper.find("**Table 6.**").expect("Table 6 caption");
    let mut out = Vec::new();
    let mut node = String::new();
    for line in paper[start..].lines().skip(1) {
        if line.starts_with("## ") {
            break;
        }
        let cells: Vec<&str> = line
            .trim()
            .trim_matches('|')
            .split('|')
            .map(str::trim)
            .collect();
        if cells.len() != 14 || cells[1].parse::<usize>().is_err() {
            continue;
        }
        if !cells[0].is_empty() {
            node = cells[0].trim_matches('*').to_string();
        }
        let unit = cells[1].parse().unwrap();
        out.push((
            node.clone(),
            unit,
            cells[2..].iter().map(|s| s.to_string()).collect(),
        ));
    }
    out
}

/// Path length (m) of a lattice node (i, j) in the unit frame as φ goes from φ0 to φ1:
/// |dp/dφ| = (a/2)·√((i − j)² cos² φ + (i + j)² sin² φ), integrated by 16-point Gauss–Legendre on
/// 64 panels (a method independent of the report's polyline; converged far below 1e-12).
fn lattice_path(a: f64, i: i32, j: i32, phi0: f64, phi1: f64) -> f64 {
    const X: [f64; 8] = [
        0.095_012_509_837_637_44,
        0.281_603_550_779_258_9,
        0.458_016_777_657_227_4,
        0.617_876_244_402_643_7,
        0.755_404_408_355_003,
        0.865_631_202_387_831_7,
        0.944_575_023_073_232_6,
        0.989_400_934_991_649_9,
    ];
    const W: [f64; 8] = [
        0.189_450_610_455_068_5,
        0.182_603_415_044_923_6,
        0.169_156_519_395_002_5,
        0.149_595_988_816_576_7,
        0.124_628_971_255_533_9,
        0.095_158_511_682_492_78,
        0.062_253_523_938_647_89,
        0.027_152_459_411_754_09,
    ];
    let (p, q) = (f64::from(i - j), f64::from(i + j));
    let speed = |phi: f64| 0.5 * a * ((p * phi.cos()).powi(2) + (q * phi.sin()).powi(2)).sqrt();
    let panels = 64;
    let h = (phi1 - phi0) / panels as f64;
    let mut total = 0.0;
    for k in 0..panels {
        let mid = phi0 + (k as f64 + 0.5) * h;
        for (x, w) in X.iter().zip(W) {
            total += w * 0.5 * h * (speed(mid - 0.5 * h * x) + speed(mid + 0.5 * h * x));
        }
    }
    total
}

/// What a node travels from stowed to half scissor angle `phi1` in the unit frame, whatever the
/// drive profile:
/// (path length in m, total turn of its bar in rad). The knees move along Z monotonically and
/// their chords turn monotonically, so both are differences of end values there.
fn travel(node: Node, phi1: f64) -> (f64, f64) {
    let dims = TsdamDimensions::from_paper();
    let phi0 = (STOWED_SCISSOR_DEG / 2.0).to_radians();
    match node.lattice_index() {
        Some((i, j)) => (lattice_path(dims.a(), i, j, phi0, phi1), phi1 - phi0),
        None => {
            let z = |phi: f64| dims.node_position(node, phi).unwrap().z;
            let angle = |phi: f64| (dims.knee_rise(phi).unwrap() / (dims.a() * phi.sin())).atan();
            ((z(phi1) - z(phi0)).abs(), (angle(phi1) - angle(phi0)).abs())
        }
    }
}

/// Half a unit in the last printed digit of a decimal `text` (`0.3075` → 5e-5; `1.2e-4` →
/// 5e-6): the printed tolerance of the contract.
fn half_unit(text: &str) -> f64 {
    let (mantissa, exponent) = match text.split_once(['e', 'E']) {
        Some((m, e)) => (m, e.parse::<i32>().unwrap()),
        None => (text, 0),
    };
    let decimals = mantissa.split_once('.').map_or(0, |(_, f)| f.len()) as i32;
    0.5 * 10f64.powi(exponent - decimals)
}

/// Whether `text` (ours as the audit prints it) is `value` to its printed digits.
fn agrees_printed(text: &str, value: f64) -> bool {
    (num(text) - value).abs() <= half_unit(text) * 1.0001 + 1e-300
}

/// A minimal CSV reader for audit.csv (quoted fields may hold commas and doubled quotes).
fn csv_records(text: &str) -> Vec<Vec<String>> {
    let mut records = Vec::new();
    let (mut record, mut field, mut quoted) = (Vec::new(), String::new(), false);
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                field.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => record.push(std::mem::take(&mut field)),
            ('\n', false) => {
                record.push(std::mem::take(&mut field));
                records.push(std::mem::take(&mut record));
            }
            (c, _) => field.push(c),
        }
    }
    records
}

/// The checks between Table 6's printed numbers (and Sec. 8.1's text), written out here from
/// the rule of docs/claims.md: which cells a failed check makes inconsistent. A relation
/// fails when no value within every printed tolerance satisfies it (its extreme corner).
fn failed_cells(table: &[(String, usize, Vec<String>)]) -> BTreeMap<String, Vec<String>> {
    let mut failed: BTreeMap<String, Vec<String>> = BTreeMap::new();
    let mut fail = |cells: &[String], why: &str| {
        for c in cells {
            failed.entry(c.clone()).or_default().push(why.to_string());
        }
    };
    let cell =
        |node: &str, unit: usize, q: &str| format!("table6.{}.{q}.unit{unit}", node.to_lowercase());
    // (value, half unit) of a printed cell.
    let printed = |cells: &[String], i: usize| (num(&cells[i]), half_unit(&cells[i]));
    for (node, unit, cells) in table {
        let u = *unit;
        for (k, kind) in ["v", "w", "a", "e"].iter().enumerate() {
            let (max, tmax) = printed(cells, 3 * k);
            let (min, tmin) = printed(cells, 3 * k + 1);
            let (avg, tavg) = printed(cells, 3 * k + 2);
            if min - tmin > avg + tavg {
                fail(
                    &[
                        cell(node, u, &format!("{kind}_min")),
                        cell(node, u, &format!("{kind}_avg")),
                    ],
                    "min > avg",
                );
            }
            if avg - tavg > max + tmax {
                fail(
                    &[
                        cell(node, u, &format!("{kind}_avg")),
                        cell(node, u, &format!("{kind}_max")),
                    ],
                    "avg > max",
                );
            }
        }
        // From rest to rest in T = 53 s: a_avg·T ≥ 2·v_max and a_max·T/2 ≥ v_max (and the
        // same for the angular columns), in consistent units (mm and rad alike).
        for (vel, acc) in [(0, 6), (3, 9)] {
            let (vmax, tv) = printed(cells, vel);
            let (amax, ta) = printed(cells, acc);
            let (aavg, taa) = printed(cells, acc + 2);
            let name = |i: usize| ["v", "w", "a", "e"][i / 3];
            if (aavg + taa) * DURATION < 2.0 * (vmax - tv) {
                fail(
                    &[
                        cell(node, u, &format!("{}_avg", name(acc))),
                        cell(node, u, &format!("{}_max", name(vel))),
                    ],
                    "rest to rest: avg accel",
                );
            }
            if (amax + ta) * DURATION / 2.0 < vmax - tv {
                fail(
                    &[
                        cell(node, u, &format!("{}_max", name(acc))),
                        cell(node, u, &format!("{}_max", name(vel))),
                    ],
                    "rest to rest: peak accel",
                );
            }
        }
    }
    // Sec. 8.1's text against the table (unit 1).
    let get = |node: &str, i: usize| {
        let row = table.iter().find(|(n, u, _)| n == node && *u == 1).unwrap();
        printed(&row.2, i)
    };
    let (bv, tbv) = get("B", 0);
    if 150.0 - 0.5 > bv + tbv {
        fail(&[cell("B", 1, "v_max")], "text: B reaches 150 mm/s");
    }
    let (bw, tbw) = get("B", 3);
    if 2.0 - 0.5 > bw + tbw {
        fail(&[cell("B", 1, "w_max")], "text: B at 2 rad/s");
    }
    let (ba, tba) = get("B", 7);
    if 25.0 + 0.5 < ba - tba {
        fail(&[cell("B", 1, "a_min")], "text: B at 25 mm/s²");
    }
    let (dv, tdv) = get("D", 0);
    if dv - tdv > 100.0 + 0.5 {
        fail(&[cell("D", 1, "v_max")], "text: D under 100 mm/s");
    }
    let (dw, tdw) = get("D", 3);
    if dw - tdw > 1.0 + 0.5 {
        fail(&[cell("D", 1, "w_max")], "text: D below 1 rad/s");
    }
    failed
}

#[test]
fn table6_verdicts_follow_from_the_printed_table_and_the_closed_form() {
    let audit = read("reports/tsdam/audit.csv");
    let records = csv_records(&audit);
    assert_eq!(
        records[0].join(","),
        "id,source,quantity,paper,ours,unit,verdict,reason"
    );
    let by_id: HashMap<&str, &Vec<String>> =
        records[1..].iter().map(|r| (r[0].as_str(), r)).collect();
    let times = sample_times();
    let closed = closed_stats(&times);
    let span = times[times.len() - 1] - times[0];
    let kinds = [("v", 1000.0), ("w", 1.0), ("a", 1000.0), ("e", 1.0)];
    let table = paper_table6();
    assert_eq!(table.len(), 24, "12 nodes × 2 units");
    let failed = failed_cells(&table);
    let mut counts: BTreeMap<&str, usize> = BTreeMap::new();
    for (node, unit, cells) in &table {
        let nd = Node::from_name(node).unwrap();
        let unit_stats = &closed[&(Frame::Unit, *unit, node.clone())];
        let ring_stats = &closed[&(Frame::Ring, *unit, node.clone())];
        // The two readings of the unstated frame: the unit frame's full closed-form travel,
        // and the ring frame's travel over the solved span (average speed × span).
        let (path, turn) = travel(nd, (DEPLOYED_SCISSOR_DEG / 2.0).to_radians());
        let ring_path = ring_stats[0].avg * span;
        let ring_turn = ring_stats[1].avg * span;
        for (q, (kind, conv)) in kinds.iter().enumerate() {
            // Speeds and accelerations travel the path; angular ones the turn.
            let (travel_unit, travel_ring) = if q % 2 == 0 {
                (path, ring_path)
            } else {
                (turn, ring_turn)
            };
            for (j, st) in ["max", "min", "avg"].iter().enumerate() {
                let id = format!("table6.{}.{kind}_{st}.unit{unit}", node.to_lowercase());
                let row = by_id
                    .get(id.as_str())
                    .unwrap_or_else(|| panic!("audit.csv has no row {id}"));
                let (paper, ours, verdict, reason) = (&row[3], &row[4], &row[6], &row[7]);
                assert_eq!(paper, &cells[3 * q + j], "{id}: the printed value");
                let p = num(paper);
                let t = half_unit(paper);
                let t2 = DURATION * DURATION;
                // (judged values, judged lower bounds), in the printed unit.
                let (values, bounds): (Vec<f64>, Vec<f64>) = match (*kind, *st) {
                    ("v" | "w", "avg") => (
                        vec![conv * travel_unit / DURATION, conv * travel_ring / DURATION],
                        vec![],
                    ),
                    ("v" | "w", "max") => (
                        vec![],
                        vec![conv * travel_unit / DURATION, conv * travel_ring / DURATION],
                    ),
                    ("a" | "e", "max") => (
                        vec![],
                        vec![4.0 * conv * travel_unit / t2, 4.0 * conv * travel_ring / t2],
                    ),
                    ("a" | "e", "avg") => (
                        vec![],
                        vec![2.0 * conv * travel_unit / t2, 2.0 * conv * travel_ring / t2],
                    ),
                    _ => (vec![], vec![]),
                };
                // `ours`: the first value reading — the closed form's travel for the averages
                // of speeds, else our quintic drive's statistic in the unit frame.
                let shown = values
                    .first()
                    .copied()
                    .unwrap_or(conv * [unit_stats[q].max, unit_stats[q].min, unit_stats[q].avg][j]);
                assert!(
                    agrees_printed(ours, shown),
                    "{id}: audit says ours = {ours}, the closed form gives {shown:e}"
                );
                let agree: Vec<bool> = values
                    .iter()
                    .map(|v| (v - p).abs() <= t * (1.0 + 1e-9))
                    .collect();
                let violated: Vec<bool> =
                    bounds.iter().map(|b| p + t < *b * (1.0 - 1e-9)).collect();
                let judged = agree.len() + violated.len();
                let contradicting =
                    agree.iter().filter(|a| !**a).count() + violated.iter().filter(|v| **v).count();
                // A failed check between printed numbers, or every reading contradicted.
                let expected =
                    if failed.contains_key(&id) || (judged > 0 && contradicting == judged) {
                        "inconsistent"
                    } else if !agree.is_empty() && bounds.is_empty() && agree.iter().all(|a| *a) {
                        "reproduced"
                    } else {
                        // Peaks, minima and accelerations depend on the unstated drive profile, or
                        // the verdict on the unstated frame.
                        "not-reproducible"
                    };
                assert_eq!(verdict, expected, "{id}: {reason}");
                *counts.entry(expected).or_default() += 1;
            }
        }
    }
    // Every cell of the printed table was judged, each by the rule written out above.
    let total: usize = counts.values().sum();
    assert_eq!(total, 288, "{counts:?}");
}

#[test]
fn dual_numbers_carry_the_second_derivative_itself() {
    // The chain rule above relies on num-dual's Dual2 carrying f'' (not f''/2): sin at 0.3.
    let x = D::new(0.3, 1.0, 0.0).sin();
    assert!((x.v1 - 0.3f64.cos()).abs() < 1e-15);
    assert!((x.v2 + 0.3f64.sin()).abs() < 1e-15);
}
