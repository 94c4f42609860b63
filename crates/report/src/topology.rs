//! The topology drawing: bodies as nodes, joints as edges, each independent loop in its own
//! colour.
//!
//! Layout is layered by the breadth-first spanning tree: the ground on top, each body one row
//! below its tree parent, rows ordered by their parents' positions (then by body order), so
//! the same graph always gives the same picture. Parallel joints between the same two bodies
//! are drawn as separate arcs; a joint between bodies of one row arcs above it. Every edge
//! carries one coloured stroke per loop through it; a chord (the joint that closes a loop,
//! outside the spanning tree) is dashed.

use crate::svg::{Anchor, Svg, colour, n, text_width};
use screwkit_graph::{BodyId, JointKind, Mechanism, Topology};

const NODE_H: f64 = 28.0;
const ROW: f64 = 104.0;
const FONT_NODE: f64 = 13.0;
const FONT_EDGE: f64 = 11.0;
const MARGIN: f64 = 30.0;
const TITLE_H: f64 = 36.0;

/// The one-letter symbol of a joint kind, as in the mechanism literature (R, P, H, C, U, S; a
/// weld, which the literature draws as one body, is F).
pub fn kind_letter(k: JointKind) -> &'static str {
    match k {
        JointKind::Revolute => "R",
        JointKind::Prismatic => "P",
        JointKind::Helical => "H",
        JointKind::Cylindrical => "C",
        JointKind::Universal => "U",
        JointKind::Spherical => "S",
        JointKind::Fixed => "F",
    }
}

/// Body positions: `(x, y)` of each node's centre, and the drawing's size.
fn layout(m: &Mechanism, t: &Topology) -> (Vec<(f64, f64)>, Vec<f64>, f64, f64) {
    let nb = m.bodies.len();
    let widths: Vec<f64> = m
        .bodies
        .iter()
        .enumerate()
        .map(|(b, name)| node_label(m, b, name).1 + 24.0)
        .collect();
    let rows = t.depth.iter().copied().max().unwrap_or(0) + 1;
    let mut layers: Vec<Vec<usize>> = vec![Vec::new(); rows];
    // Breadth-first order puts each body after its parent, so ordering a row by its parents'
    // slots is well defined.
    let mut slot = vec![0usize; nb];
    let mut order: Vec<usize> = (0..nb).collect();
    order.sort_by_key(|&b| (t.depth[b], b));
    for (d, layer) in layers.iter_mut().enumerate() {
        let mut row: Vec<usize> = order.iter().copied().filter(|&b| t.depth[b] == d).collect();
        row.sort_by_key(|&b| (t.parent[b].map(|(_, p)| slot[p]).unwrap_or(0), b));
        for (i, &b) in row.iter().enumerate() {
            slot[b] = i;
        }
        *layer = row;
    }
    let gap = 40.0;
    let row_width = |row: &[usize]| -> f64 {
        row.iter().map(|&b| widths[b]).sum::<f64>() + gap * row.len().saturating_sub(1) as f64
    };
    let inner = layers
        .iter()
        .map(|r| row_width(r))
        .fold(0.0, f64::max)
        .max(320.0);
    let width = inner + 2.0 * MARGIN + 40.0;
    let mut pos = vec![(0.0, 0.0); nb];
    for (d, row) in layers.iter().enumerate() {
        // Spread each row over the full width so that edges between rows stay short.
        let total = row_width(row);
        let spare = (inner - total).max(0.0) / (row.len() as f64 + 1.0);
        let mut x = MARGIN + 20.0 + spare;
        for &b in row {
            pos[b] = (
                x + widths[b] / 2.0,
                TITLE_H + MARGIN + NODE_H / 2.0 + d as f64 * ROW,
            );
            x += widths[b] + gap.max(spare);
        }
    }
    let height = TITLE_H + 2.0 * MARGIN + NODE_H + (rows - 1) as f64 * ROW;
    (pos, widths, width, height)
}

fn node_label(m: &Mechanism, b: usize, name: &str) -> (String, f64) {
    let text = if b == m.ground.index() {
        format!("{name} (ground)")
    } else {
        name.to_string()
    };
    let w = text_width(&text, FONT_NODE);
    (text, w)
}

/// The topology drawing as an SVG document, and its height in px.
pub fn topology_svg(m: &Mechanism, t: &Topology) -> String {
    let (pos, widths, width, graph_h) = layout(m, t);
    // Loops through each joint.
    let mut through: Vec<Vec<usize>> = vec![Vec::new(); m.joints.len()];
    for (l, lp) in t.loops.iter().enumerate() {
        for term in &lp.terms {
            through[term.joint].push(l);
        }
    }
    // Wide enough for the title and the legend too.
    let legend_texts: Vec<String> = t
        .loops
        .iter()
        .enumerate()
        .take(12)
        .map(|(l, lp)| loop_legend(m, l, lp))
        .chain([
            CHORD_TEXT.to_string(),
            GREY_TEXT.to_string(),
            TITLE.to_string(),
        ])
        .collect();
    let needed = legend_texts
        .iter()
        .map(|s| text_width(s, 13.0) + MARGIN * 2.0 + 40.0)
        .fold(0.0, f64::max);
    let offset = ((needed - width) / 2.0).max(0.0);
    let width = width.max(needed);
    let pos: Vec<(f64, f64)> = pos.iter().map(|&(x, y)| (x + offset, y)).collect();
    let legend_rows = t.loops.len().min(12) + 2;
    let legend_h = 22.0 * legend_rows as f64 + 16.0;
    let height = graph_h + legend_h;
    let mut svg = Svg::new(
        width,
        height,
        &format!("Topology of {}: bodies and joints", m.name),
    );
    svg.text((MARGIN, 24.0), TITLE, 16.0, Anchor::Start, "#222222", true);

    // Parallel joints: index among the joints joining the same pair.
    let mut parallel = vec![(0usize, 1usize); m.joints.len()];
    for (j, joint) in m.joints.iter().enumerate() {
        let key = sorted(joint.bodies);
        let same: Vec<usize> = (0..m.joints.len())
            .filter(|&k| sorted(m.joints[k].bodies) == key)
            .collect();
        parallel[j] = (same.iter().position(|&k| k == j).unwrap_or(0), same.len());
    }
    let mut labels: Vec<((f64, f64), String)> = Vec::new();
    for (j, joint) in m.joints.iter().enumerate() {
        let [a, b] = joint.bodies;
        let (pa, pb) = (pos[a], pos[b]);
        let (dx, dy) = (pb.0 - pa.0, pb.1 - pa.1);
        let len = dx.hypot(dy).max(1e-9);
        let (nx, ny) = (-dy / len, dx / len);
        let (k, count) = parallel[j];
        // Bend: parallel joints fan out; same-row joints arc upwards.
        let mut bend = (k as f64 - (count as f64 - 1.0) / 2.0) * 34.0;
        if (pa.1 - pb.1).abs() < 1.0 {
            let up = if ny < 0.0 { 1.0 } else { -1.0 };
            bend += up * (28.0 + 0.12 * len);
        }
        let control = (
            (pa.0 + pb.0) / 2.0 + nx * bend * 2.0,
            (pa.1 + pb.1) / 2.0 + ny * bend * 2.0,
        );
        let mid = (
            0.25 * pa.0 + 0.5 * control.0 + 0.25 * pb.0,
            0.25 * pa.1 + 0.5 * control.1 + 0.25 * pb.1,
        );
        let chord = t.loops.iter().any(|l| l.chord.index() == j);
        let dash = if chord { Some("7 4") } else { None };
        let loops = &through[j];
        if loops.is_empty() {
            svg.path(
                &quad(pa, control, pb, (0.0, 0.0)),
                "#9a9a9a",
                2.5,
                "none",
                dash,
                1.0,
            );
        } else {
            let c = loops.len() as f64;
            for (r, &l) in loops.iter().enumerate() {
                let off = (r as f64 - (c - 1.0) / 2.0) * 4.5;
                svg.path(
                    &quad(pa, control, pb, (nx * off, ny * off)),
                    colour(l),
                    3.0,
                    "none",
                    dash,
                    1.0,
                );
            }
        }
        labels.push((mid, format!("{} ({})", joint.id, kind_letter(joint.kind))));
    }
    for (b, name) in m.bodies.iter().enumerate() {
        let (x, y) = pos[b];
        let w = widths[b];
        let ground = b == m.ground.index();
        let (fill, text) = if ground {
            ("#333333", "#ffffff")
        } else {
            ("#ffffff", "#111111")
        };
        svg.rect(
            (x - w / 2.0, y - NODE_H / 2.0),
            (w, NODE_H),
            7.0,
            fill,
            "#333333",
            1.5,
            1.0,
        );
        svg.text(
            (x, y + FONT_NODE * 0.36),
            &node_label(m, b, name).0,
            FONT_NODE,
            Anchor::Middle,
            text,
            ground,
        );
    }
    for ((x, y), text) in &labels {
        let w = text_width(text, FONT_EDGE) + 8.0;
        svg.rect(
            (x - w / 2.0, y - 8.5),
            (w, 17.0),
            4.0,
            "#ffffff",
            "#bbbbbb",
            0.8,
            0.95,
        );
        svg.text(
            (*x, y + FONT_EDGE * 0.36),
            text,
            FONT_EDGE,
            Anchor::Middle,
            "#111111",
            false,
        );
    }

    // Legend.
    let mut y = graph_h + 10.0;
    svg.text(
        (MARGIN, y + 4.0),
        "Legend",
        13.0,
        Anchor::Start,
        "#222222",
        true,
    );
    y += 22.0;
    for (l, lp) in t.loops.iter().enumerate().take(12) {
        svg.line((MARGIN, y), (MARGIN + 28.0, y), colour(l), 3.0, None, 1.0);
        svg.text(
            (MARGIN + 36.0, y + 4.0),
            &loop_legend(m, l, lp),
            12.0,
            Anchor::Start,
            "#222222",
            false,
        );
        y += 22.0;
    }
    if t.loops.len() > 12 {
        svg.text(
            (MARGIN + 36.0, y + 4.0),
            &format!("… and {} more loops (colours repeat)", t.loops.len() - 12),
            12.0,
            Anchor::Start,
            "#222222",
            false,
        );
        y += 22.0;
    }
    svg.line(
        (MARGIN, y),
        (MARGIN + 28.0, y),
        "#555555",
        3.0,
        Some("7 4"),
        1.0,
    );
    svg.text(
        (MARGIN + 36.0, y + 4.0),
        CHORD_TEXT,
        12.0,
        Anchor::Start,
        "#222222",
        false,
    );
    y += 22.0;
    svg.line((MARGIN, y), (MARGIN + 28.0, y), "#9a9a9a", 2.5, None, 1.0);
    svg.text(
        (MARGIN + 36.0, y + 4.0),
        GREY_TEXT,
        12.0,
        Anchor::Start,
        "#222222",
        false,
    );
    svg.finish()
}

const TITLE: &str = "Topology: bodies (nodes), joints (edges), loops (colours)";
const CHORD_TEXT: &str = "dashed: chord — the joint outside the spanning tree that closes a loop";
const GREY_TEXT: &str = "grey: a joint in no loop; labels are id (kind: R P H C U S)";

fn loop_legend(m: &Mechanism, l: usize, lp: &screwkit_graph::Loop) -> String {
    format!(
        "loop {}: {} joints, closed by {} (from body {})",
        l + 1,
        lp.terms.len(),
        m.joints[lp.chord].id,
        m.bodies[lp.base]
    )
}

fn sorted([a, b]: [BodyId; 2]) -> [usize; 2] {
    let [a, b] = [a.index(), b.index()];
    if a <= b { [a, b] } else { [b, a] }
}

/// A quadratic Bézier from `a` to `b` through control `c`, shifted by `off`.
fn quad(a: (f64, f64), c: (f64, f64), b: (f64, f64), off: (f64, f64)) -> String {
    format!(
        "M {} {} Q {} {} {} {}",
        n(a.0 + off.0),
        n(a.1 + off.1),
        n(c.0 + off.0),
        n(c.1 + off.1),
        n(b.0 + off.0),
        n(b.1 + off.1)
    )
}
