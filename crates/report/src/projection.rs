//! The mechanism drawn in its reference configuration: a 3D projection of bodies as lines (or
//! outlines, for bodies with three or more joints and points) between their joints, joints as
//! dots with their axes, named points, and — when a sweep ran — the points' paths and the
//! mechanism at both ends of the sweep in grey.
//!
//! The view is chosen per mechanism from the principal axes (PCA) of its joint and point
//! positions: a planar mechanism is seen straight along its plane's normal; a spatial one from
//! 30° off its least-spread direction, so that its depth shows. World z (or y, when looking
//! along z) points up the page. Labels are placed by trying positions around their anchor and
//! keeping the first that overlaps nothing placed before.

use crate::format::sig;
use crate::svg::{Anchor, Occupied, Svg, colour, preferred_offsets};
use nalgebra::{Matrix3, SymmetricEigen, Vector3};
use screwkit_graph::{JointKind, Mechanism};
use screwkit_kinematics::input_sweep::{Sweep, SweepSample};

const W: f64 = 760.0;
/// The plot's height follows the mechanism's aspect ratio, within these bounds.
const PLOT_H_MIN: f64 = 300.0;
const PLOT_H_MAX: f64 = 620.0;
const TITLE_H: f64 = 40.0;
const MARGIN: f64 = 60.0;
const GROUND: &str = "#555555";
/// Named points and their paths (a colour no body takes).
const POINT: &str = "#6A3D9A";
const GHOST: &str = "#d4d4d4";
/// Above this many bodies the drawing leaves out body labels and the sweep's end poses.
pub const BUSY: usize = 10;

/// How the mechanism is looked at.
#[derive(Debug, Clone, PartialEq)]
pub struct View {
    pub center: Vector3<f64>,
    /// Screen right, screen up, and towards the viewer (world frame, orthonormal).
    pub right: Vector3<f64>,
    pub up: Vector3<f64>,
    pub toward: Vector3<f64>,
    pub planar: bool,
    /// A sentence for the figure caption.
    pub description: String,
}

impl View {
    /// The view of `points` by principal component analysis.
    pub fn principal(points: &[Vector3<f64>]) -> Self {
        let n = points.len().max(1) as f64;
        let center = points.iter().fold(Vector3::zeros(), |a, p| a + p) / n;
        let mut cov = Matrix3::zeros();
        for p in points {
            let d = p - center;
            cov += d * d.transpose();
        }
        cov /= n;
        let eig = SymmetricEigen::new(cov);
        let mut order = [0usize, 1, 2];
        order.sort_by(|&a, &b| {
            eig.eigenvalues[b]
                .total_cmp(&eig.eigenvalues[a])
                .then(a.cmp(&b))
        });
        let e: Vec<Vector3<f64>> = order
            .iter()
            .map(|&i| canonical_sign(eig.eigenvectors.column(i).into_owned()))
            .collect();
        let l: Vec<f64> = order.iter().map(|&i| eig.eigenvalues[i].max(0.0)).collect();
        let planar = l[2] <= 1e-10 * l[0].max(1e-300);
        let (toward, description) = if planar {
            let axis = world_axis_name(&e[2]);
            (
                e[2],
                format!("planar mechanism, seen along the normal of its plane{axis}"),
            )
        } else {
            let tilt = 30f64.to_radians();
            let side = (e[0] + e[1]).normalize();
            (
                (e[2] * tilt.cos() + side * tilt.sin()).normalize(),
                "spatial mechanism, seen from 30° off its least-spread principal direction (PCA of the joint and point positions)".to_string(),
            )
        };
        let world_up = if toward.z.abs() < 0.9 {
            Vector3::z()
        } else {
            Vector3::y()
        };
        let right = world_up.cross(&toward).normalize();
        let up = toward.cross(&right);
        Self {
            center,
            right,
            up,
            toward,
            planar,
            description,
        }
    }

    /// Screen coordinates (right, up) and depth (towards the viewer), in metres.
    pub fn project(&self, p: &Vector3<f64>) -> (f64, f64, f64) {
        let d = p - self.center;
        (d.dot(&self.right), d.dot(&self.up), d.dot(&self.toward))
    }
}

/// Flip `v` so that its largest component is positive (eigenvectors have no sign).
fn canonical_sign(v: Vector3<f64>) -> Vector3<f64> {
    let i = v.iamax();
    if v[i] < 0.0 { -v } else { v }
}

fn world_axis_name(v: &Vector3<f64>) -> &'static str {
    if v.z.abs() > 0.999 {
        " (world z)"
    } else if v.y.abs() > 0.999 {
        " (world y)"
    } else if v.x.abs() > 0.999 {
        " (world x)"
    } else {
        ""
    }
}

/// Everything the drawing shows.
pub struct Scene<'a> {
    pub m: &'a Mechanism,
    /// Joint `at` points at the reference.
    pub joints: Vec<Vector3<f64>>,
    /// Per joint: its unit axes (rotation axes; translation directions for prismatic).
    pub axes: Vec<Vec<Vector3<f64>>>,
    /// Named points at the reference.
    pub points: Vec<Vector3<f64>>,
    pub sweep: Option<&'a Sweep>,
}

impl<'a> Scene<'a> {
    /// The reference geometry of `m`; `None` if it does not evaluate.
    pub fn new(m: &'a Mechanism, sweep: Option<&'a Sweep>) -> Option<Self> {
        let params = m.param_values_f64();
        let joints = m.joint_positions::<f64>(&params).ok()?;
        let points = m.point_positions::<f64>(&params).ok()?;
        let twists = m.joint_twists::<f64>(&params).ok()?;
        let axes = m
            .joints
            .iter()
            .zip(&twists)
            .map(|(j, ts)| match j.kind {
                JointKind::Spherical => Vec::new(),
                JointKind::Prismatic => ts.iter().map(|t| t.v.normalize()).collect(),
                JointKind::Cylindrical => ts.iter().take(1).map(|t| t.w.normalize()).collect(),
                _ => ts.iter().map(|t| t.w.normalize()).collect(),
            })
            .collect();
        Some(Self {
            m,
            joints,
            axes,
            points,
            sweep,
        })
    }
}

/// Bodies' vertices: the joints on them and their points.
fn body_vertices(
    m: &Mechanism,
    joints: &[Vector3<f64>],
    points: &[Vector3<f64>],
) -> Vec<Vec<Vector3<f64>>> {
    let mut v: Vec<Vec<Vector3<f64>>> = vec![Vec::new(); m.bodies.len()];
    for (j, joint) in m.joints.iter().enumerate() {
        for &b in &joint.bodies {
            v[b].push(joints[j]);
        }
    }
    for (p, point) in m.points.iter().enumerate() {
        if let Some(x) = points.get(p) {
            v[point.body].push(*x);
        }
    }
    v
}

/// The mechanism drawing as an SVG document, and the sentence describing the view.
pub fn mechanism_svg(scene: &Scene) -> (String, String) {
    let m = scene.m;
    let mut all: Vec<Vector3<f64>> = scene.joints.clone();
    all.extend(scene.points.iter().copied());
    let view = View::principal(&all);

    // Everything that must fit: reference, ghosts, paths.
    let mut extent: Vec<Vector3<f64>> = all.clone();
    // Ghosts and body labels only while they stay readable.
    let busy = m.bodies.len() > BUSY;
    let ends: Vec<&SweepSample> = match scene.sweep {
        Some(s) if s.samples.len() > 1 && !busy => {
            vec![&s.samples[0], &s.samples[s.samples.len() - 1]]
        }
        _ => Vec::new(),
    };
    if let Some(s) = scene.sweep {
        for sample in &s.samples {
            extent.extend(sample.points.iter().map(|p| p.0));
            extent.extend(sample.joints.iter().copied());
        }
    }
    let proj: Vec<(f64, f64, f64)> = extent.iter().map(|p| view.project(p)).collect();
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (x, y, _) in &proj {
        x0 = x0.min(*x);
        x1 = x1.max(*x);
        y0 = y0.min(*y);
        y1 = y1.max(*y);
    }
    let span = (x1 - x0).max(y1 - y0).max(1e-9);
    let (x0, x1, y0, y1) = if x1 - x0 < 1e-9 * span || y1 - y0 < 1e-9 * span {
        let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
        (
            cx - span / 2.0,
            cx + span / 2.0,
            cy - span / 2.0,
            cy + span / 2.0,
        )
    } else {
        (x0, x1, y0, y1)
    };
    let scale = ((W - 2.0 * MARGIN) / (x1 - x0)).min((PLOT_H_MAX - 2.0 * MARGIN) / (y1 - y0));
    let plot_h = (scale * (y1 - y0) + 2.0 * MARGIN).clamp(PLOT_H_MIN, PLOT_H_MAX);
    let ox = W / 2.0 - scale * (x0 + x1) / 2.0;
    let oy = TITLE_H + plot_h / 2.0 + scale * (y0 + y1) / 2.0;
    let screen = |p: &Vector3<f64>| -> (f64, f64) {
        let (x, y, _) = view.project(p);
        (ox + scale * x, oy - scale * y)
    };

    let has_paths = scene.sweep.is_some_and(|s| s.samples.len() > 1) && !scene.points.is_empty();
    let legend_rows = 4 + usize::from(!ends.is_empty()) + usize::from(has_paths);
    let height = TITLE_H + plot_h + 22.0 * legend_rows as f64 + 20.0;
    let mut svg = Svg::new(
        W,
        height,
        &format!("{} in its reference configuration", m.name),
    );
    svg.text(
        (20.0, 26.0),
        &format!("Mechanism: {}", m.name),
        16.0,
        Anchor::Start,
        "#222222",
        true,
    );
    let bounds = [4.0, TITLE_H, W - 4.0, TITLE_H + plot_h];

    // The mechanism at the ends of the sweep, in grey.
    for end in &ends {
        let moved = body_vertices(
            m,
            &end.joints,
            &end.points.iter().map(|p| p.0).collect::<Vec<_>>(),
        );
        for (_, verts) in moved
            .iter()
            .enumerate()
            .filter(|(b, _)| *b != m.ground.index())
        {
            draw_body(
                &mut svg,
                &verts.iter().map(&screen).collect::<Vec<_>>(),
                GHOST,
                1.5,
                0.0,
                None,
            );
        }
    }
    // The points' paths.
    if let Some(s) = scene.sweep.filter(|_| has_paths) {
        for p in 0..scene.points.len() {
            let path: Vec<(f64, f64)> = s
                .samples
                .iter()
                .filter_map(|x| x.points.get(p))
                .map(|x| screen(&x.0))
                .collect();
            svg.polyline(&path, POINT, 1.4, None, 0.8);
        }
    }
    // Bodies, far to near.
    let verts = body_vertices(m, &scene.joints, &scene.points);
    let mut bodies: Vec<(usize, f64)> = verts
        .iter()
        .enumerate()
        .map(|(b, v)| {
            let depth = if v.is_empty() {
                0.0
            } else {
                v.iter().map(|p| view.project(p).2).sum::<f64>() / v.len() as f64
            };
            (b, depth)
        })
        .collect();
    bodies.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
    let body_colour = |b: usize| {
        if b == m.ground.index() {
            GROUND
        } else {
            colour(b.saturating_sub(usize::from(b > m.ground.index())))
        }
    };
    let mut body_anchor: Vec<Option<LabelAnchor>> = vec![None; m.bodies.len()];
    for &(b, _) in &bodies {
        let pts: Vec<(f64, f64)> = verts[b].iter().map(&screen).collect();
        let ground = b == m.ground.index();
        body_anchor[b] = draw_body(
            &mut svg,
            &pts,
            body_colour(b),
            if ground { 2.5 } else { 5.0 },
            if ground { 0.06 } else { 0.14 },
            if ground { Some("8 5") } else { None },
        );
    }
    // Joint axes.
    let axis_len = 0.09 * span * scale;
    for (j, axes) in scene.axes.iter().enumerate() {
        let c = screen(&scene.joints[j]);
        for a in axes {
            let (dx, dy, _) = (a.dot(&view.right), -a.dot(&view.up), 0.0);
            if dx.hypot(dy) < 0.08 {
                continue; // seen end-on
            }
            svg.line(
                (c.0 - dx * axis_len, c.1 - dy * axis_len),
                (c.0 + dx * axis_len, c.1 + dy * axis_len),
                "#333333",
                1.2,
                Some("4 3"),
                0.8,
            );
        }
    }
    // Joint dots (ground joints with the fixed-pivot triangle); labels avoid them.
    let mut occupied = Occupied::default();
    let dots: Vec<(f64, f64)> = scene.joints.iter().map(&screen).collect();
    for (j, joint) in m.joints.iter().enumerate() {
        let (x, y) = dots[j];
        if joint.bodies.contains(&m.ground) {
            svg.polygon(
                &[(x, y), (x - 7.0, y + 11.0), (x + 7.0, y + 11.0)],
                GROUND,
                1.0,
                GROUND,
                0.85,
            );
            occupied.add([x - 8.0, y, x + 8.0, y + 12.0]);
        }
        if joint.kind == JointKind::Spherical {
            svg.circle((x, y), 8.0, "none", "#333333", 1.2);
        }
        svg.circle((x, y), 5.0, "#ffffff", "#111111", 2.0);
        occupied.add([x - 6.0, y - 6.0, x + 6.0, y + 6.0]);
    }
    for x in &scene.points {
        let (sx, sy) = screen(x);
        svg.polygon(
            &[
                (sx, sy - 6.0),
                (sx + 6.0, sy),
                (sx, sy + 6.0),
                (sx - 6.0, sy),
            ],
            "#111111",
            1.2,
            POINT,
            1.0,
        );
        occupied.add([sx - 7.0, sy - 7.0, sx + 7.0, sy + 7.0]);
    }
    // Joint labels: coincident joints share one label; labels point away from the middle.
    let mid = (W / 2.0, TITLE_H + plot_h / 2.0);
    let mut done = vec![false; m.joints.len()];
    for j in 0..m.joints.len() {
        if done[j] {
            continue;
        }
        let group: Vec<usize> = (j..m.joints.len())
            .filter(|&k| !done[k] && (dots[k].0 - dots[j].0).hypot(dots[k].1 - dots[j].1) < 2.0)
            .collect();
        let text = group
            .iter()
            .map(|&k| m.joints[k].id.as_str())
            .collect::<Vec<_>>()
            .join(", ");
        for &k in &group {
            done[k] = true;
        }
        let away = unit((dots[j].0 - mid.0, dots[j].1 - mid.1));
        let ((lx, ly), anchor) =
            occupied.place(dots[j], &text, 13.0, &preferred_offsets(14.0, away), bounds);
        svg.label((lx, ly), &text, 13.0, anchor, "#111111");
    }
    for (p, point) in m.points.iter().enumerate() {
        let c = screen(&scene.points[p]);
        let away = unit((c.0 - mid.0, c.1 - mid.1));
        let ((lx, ly), anchor) =
            occupied.place(c, &point.id, 12.0, &preferred_offsets(13.0, away), bounds);
        svg.label((lx, ly), &point.id, 12.0, anchor, POINT);
    }
    for (b, name) in m.bodies.iter().enumerate().filter(|_| !busy) {
        let Some((at, normal)) = body_anchor[b] else {
            continue;
        };
        let text = if b == m.ground.index() {
            format!("{name} (ground)")
        } else {
            name.clone()
        };
        let ((lx, ly), anchor) =
            occupied.place(at, &text, 12.0, &preferred_offsets(12.0, normal), bounds);
        svg.label(
            (lx, ly),
            &text,
            12.0,
            anchor,
            if b == m.ground.index() {
                GROUND
            } else {
                body_colour(b)
            },
        );
    }

    // Scale bar and the world axes.
    let bar = screwkit_kinematics::input_sweep::nice(0.25 * span);
    let (bx, by) = (24.0, TITLE_H + plot_h - 14.0);
    svg.line((bx, by), (bx + bar * scale, by), "#222222", 2.0, None, 1.0);
    svg.line((bx, by - 5.0), (bx, by + 5.0), "#222222", 2.0, None, 1.0);
    svg.line(
        (bx + bar * scale, by - 5.0),
        (bx + bar * scale, by + 5.0),
        "#222222",
        2.0,
        None,
        1.0,
    );
    svg.text(
        (bx + bar * scale / 2.0, by - 8.0),
        &format!("{} m", sig(bar, 2)),
        12.0,
        Anchor::Middle,
        "#222222",
        false,
    );
    let (tx, ty) = (W - 60.0, TITLE_H + plot_h - 40.0);
    for (i, (name, a)) in [
        ("x", Vector3::x()),
        ("y", Vector3::y()),
        ("z", Vector3::z()),
    ]
    .iter()
    .enumerate()
    {
        let (dx, dy) = (a.dot(&view.right) * 26.0, -a.dot(&view.up) * 26.0);
        let c = ["#b2182b", "#1b7837", "#2166ac"][i];
        if dx.hypot(dy) < 3.0 {
            // Seen end-on: towards the viewer (dot) or away (cross).
            let toward = a.dot(&view.toward) > 0.0;
            svg.circle((tx, ty), 4.0, "none", c, 1.5);
            if toward {
                svg.circle((tx, ty), 1.5, c, c, 1.0);
            }
            svg.text(
                (tx + 8.0, ty + 14.0),
                &format!(
                    "{name} {}",
                    if toward {
                        "(out of page)"
                    } else {
                        "(into page)"
                    }
                ),
                11.0,
                Anchor::Middle,
                c,
                false,
            );
            continue;
        }
        svg.line((tx, ty), (tx + dx, ty + dy), c, 2.0, None, 1.0);
        let (ux, uy) = unit((dx, dy));
        svg.text(
            (tx + dx + ux * 9.0, ty + dy + uy * 9.0 + 4.0),
            name,
            12.0,
            Anchor::Middle,
            c,
            true,
        );
    }

    // Legend.
    let mut y = TITLE_H + plot_h + 18.0;
    let lx = 24.0;
    svg.text((lx, y), "Legend", 13.0, Anchor::Start, "#222222", true);
    y += 22.0;
    svg.line(
        (lx, y - 4.0),
        (lx + 28.0, y - 4.0),
        colour(0),
        5.0,
        None,
        1.0,
    );
    svg.text(
        (lx + 38.0, y),
        "body: a line between its joints, an outline for three or more",
        12.0,
        Anchor::Start,
        "#222222",
        false,
    );
    y += 22.0;
    svg.circle((lx + 14.0, y - 4.0), 5.0, "#ffffff", "#111111", 2.0);
    svg.line(
        (lx, y - 4.0),
        (lx + 28.0, y - 4.0),
        "#333333",
        1.2,
        Some("4 3"),
        0.8,
    );
    svg.text(
        (lx + 38.0, y),
        "joint, dashed: its axis (hidden when seen end-on); ring: spherical",
        12.0,
        Anchor::Start,
        "#222222",
        false,
    );
    y += 22.0;
    svg.polygon(
        &[
            (lx + 14.0, y - 8.0),
            (lx + 7.0, y + 3.0),
            (lx + 21.0, y + 3.0),
        ],
        GROUND,
        1.0,
        GROUND,
        0.85,
    );
    svg.text(
        (lx + 38.0, y),
        "joint to the ground (dashed grey outline: the ground body)",
        12.0,
        Anchor::Start,
        "#222222",
        false,
    );
    y += 22.0;
    svg.polygon(
        &[
            (lx + 14.0, y - 10.0),
            (lx + 20.0, y - 4.0),
            (lx + 14.0, y + 2.0),
            (lx + 8.0, y - 4.0),
        ],
        "#111111",
        1.2,
        POINT,
        1.0,
    );
    svg.text(
        (lx + 38.0, y),
        "named point",
        12.0,
        Anchor::Start,
        "#222222",
        false,
    );
    if has_paths {
        y += 22.0;
        svg.line((lx, y - 4.0), (lx + 28.0, y - 4.0), POINT, 1.4, None, 0.8);
        let s = scene.sweep.expect("has_paths needs a sweep");
        svg.text(
            (lx + 38.0, y),
            &format!("path of a point while {} sweeps", s.label),
            12.0,
            Anchor::Start,
            "#222222",
            false,
        );
    }
    if !ends.is_empty() {
        y += 22.0;
        svg.line((lx, y - 4.0), (lx + 28.0, y - 4.0), GHOST, 1.5, None, 1.0);
        svg.text(
            (lx + 38.0, y),
            "grey: the mechanism at the two ends of the sweep",
            12.0,
            Anchor::Start,
            "#222222",
            false,
        );
    }
    (svg.finish(), view.description)
}

fn unit((x, y): (f64, f64)) -> (f64, f64) {
    let l = x.hypot(y);
    if l < 1e-9 {
        (0.0, -1.0)
    } else {
        (x / l, y / l)
    }
}

/// Where a label goes, and the direction away from what it names.
type LabelAnchor = ((f64, f64), (f64, f64));

/// Draw one body from its vertices on screen; returns where its label goes and the direction
/// away from it.
fn draw_body(
    svg: &mut Svg,
    pts: &[(f64, f64)],
    stroke: &str,
    width: f64,
    fill_opacity: f64,
    dash: Option<&str>,
) -> Option<LabelAnchor> {
    let mut unique: Vec<(f64, f64)> = Vec::new();
    for p in pts {
        if !unique.iter().any(|q| (q.0 - p.0).hypot(q.1 - p.1) < 0.5) {
            unique.push(*p);
        }
    }
    match unique.len() {
        0 | 1 => None,
        2 => {
            let (a, b) = (unique[0], unique[1]);
            match dash {
                Some(d) => svg.line(a, b, stroke, width, Some(d), 1.0),
                None => svg.line(a, b, stroke, width, None, 0.9),
            }
            let mid = ((a.0 + b.0) / 2.0, (a.1 + b.1) / 2.0);
            let normal = unit((-(b.1 - a.1), b.0 - a.0));
            let normal = if normal.1 > 0.0 {
                (-normal.0, -normal.1)
            } else {
                normal
            };
            Some((mid, normal))
        }
        _ => {
            let hull = convex_hull(&unique);
            if hull.len() < 3 {
                // Collinear: a line through the extremes.
                let (a, b) = (hull[0], hull[hull.len() - 1]);
                svg.line(a, b, stroke, width, dash, 0.9);
                let mid = ((a.0 + b.0) / 2.0, (a.1 + b.1) / 2.0);
                return Some((mid, unit((-(b.1 - a.1), b.0 - a.0))));
            }
            let mut d = String::new();
            for (i, p) in hull.iter().enumerate() {
                d.push_str(&format!(
                    "{} {} {} ",
                    if i == 0 { "M" } else { "L" },
                    crate::svg::n(p.0),
                    crate::svg::n(p.1)
                ));
            }
            d.push('Z');
            svg.polygon(&hull, "none", 0.0, stroke, fill_opacity);
            svg.path(&d, stroke, width, "none", dash, 0.9);
            let c = hull.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
            let c = (c.0 / hull.len() as f64, c.1 / hull.len() as f64);
            Some((c, (0.0, 0.0)))
        }
    }
}

/// Andrew's monotone chain, counter-clockwise, deterministic.
fn convex_hull(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut p = points.to_vec();
    p.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    if p.len() < 3 {
        return p;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut lower: Vec<(f64, f64)> = Vec::new();
    for &q in &p {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], q) <= 1e-9 {
            lower.pop();
        }
        lower.push(q);
    }
    let mut upper: Vec<(f64, f64)> = Vec::new();
    for &q in p.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], q) <= 1e-9 {
            upper.pop();
        }
        upper.push(q);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}
