//! The generic report's tables, each from the mechanism and its study alone: the summary,
//! parameters, joints and points, loops and screws, and the mobility's decision.

use super::{MAX_LOOPS, MAX_SCREWS};
use crate::format::{sci, sig, snap};
use crate::html::KeyValue;
use crate::svg::colour;
use crate::topology::kind_letter;
use nalgebra::Vector3;
use screwkit_graph::{JointKind, LoopClosure, Mechanism, Topology};
use screwkit_kinematics::Mobility;
use screwkit_screw::Twist;
use serde::Serialize;

#[derive(Serialize)]
pub(super) struct ParamRow {
    pub(super) name: String,
    pub(super) expr: String,
    pub(super) value: String,
    pub(super) note: String,
}

#[derive(Serialize)]
pub(super) struct JointRow {
    pub(super) id: String,
    pub(super) kind: String,
    pub(super) bodies: String,
    pub(super) at: String,
    pub(super) axis: String,
    pub(super) loops: String,
}

#[derive(Serialize)]
pub(super) struct PointRow {
    pub(super) id: String,
    pub(super) body: String,
    pub(super) at: String,
}

#[derive(Serialize)]
pub(super) struct LoopView {
    pub(super) number: usize,
    pub(super) chord: String,
    pub(super) base: String,
    pub(super) size: usize,
    pub(super) colour: String,
    pub(super) sum: String,
    pub(super) branches: String,
}

#[derive(Serialize)]
pub(super) struct ScrewView {
    pub(super) label: String,
    pub(super) kind: String,
    pub(super) mathml: String,
    pub(super) axes: Vec<String>,
    pub(super) w: String,
    pub(super) v: String,
}

/// `(x, y, z)` to 4 digits, roundoff beside `scale` shown as 0.
pub(super) fn vec3(v: &nalgebra::Vector3<f64>, scale: f64) -> String {
    let c = |x: f64| sig(snap(x, scale), 4);
    format!("({}, {}, {})", c(v.x), c(v.y), c(v.z))
}

pub(super) fn plural(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// The summary's rows.
pub(super) fn summary_rows(m: &Mechanism, mobility: &Mobility, inputs: &[String]) -> Vec<KeyValue> {
    let kinds: Vec<String> = JointKind::ALL
        .iter()
        .filter_map(|k| {
            let c = m.joints.iter().filter(|j| j.kind == *k).count();
            (c > 0).then(|| format!("{c} {}", k.name()))
        })
        .collect();
    let gk = mobility.gruebler_kutzbach;
    vec![
        KeyValue::new("mechanism", m.name.clone(), ""),
        KeyValue::new(
            "ground",
            m.bodies[m.ground].clone(),
            "the body fixed to the world",
        ),
        KeyValue::new("bodies", m.bodies.len().to_string(), "the ground included"),
        KeyValue::new("joints", m.joints.len().to_string(), kinds.join(", ")),
        KeyValue::new(
            "freedoms",
            mobility.freedoms.to_string(),
            "joint variables: the sum of the joints' freedoms",
        ),
        KeyValue::new(
            "independent loops",
            mobility.loops.to_string(),
            "joints − bodies + 1",
        ),
        KeyValue::new(
            "mobility",
            mobility.mobility.to_string(),
            "freedoms − rank (first order, at the reference)",
        ),
        KeyValue::new(
            "rank",
            mobility.rank.to_string(),
            format!(
                "of the {}×{} loop-closure screw matrix",
                6 * mobility.loops,
                mobility.freedoms
            ),
        ),
        KeyValue::new(
            "redundant constraints",
            mobility.redundant_constraints.to_string(),
            "6·loops − rank: the degree of overconstraint",
        ),
        KeyValue::new(
            "Grübler–Kutzbach",
            gk.to_string(),
            "6(bodies − 1 − joints) + freedoms",
        ),
        KeyValue::new(
            "inputs",
            if inputs.is_empty() {
                "none".to_string()
            } else {
                inputs.join(", ")
            },
            "the file's [input] joints",
        ),
    ]
}

/// Why the inputs cannot drive the mechanism, when their freedoms are not the mobility (else
/// empty).
pub(super) fn inputs_note(m: &Mechanism, mobility: &Mobility, inputs: &[String]) -> String {
    if !inputs.is_empty()
        && m.inputs
            .iter()
            .map(|&j| m.joints[j].kind.freedoms())
            .sum::<usize>()
            != mobility.mobility
    {
        format!(
            "The inputs drive {} but the mobility is {}: the solver needs as many independent inputs as the mobility (idle freedoms, such as an RSSR coupler's spin, excepted).",
            plural(
                m.inputs.iter().map(|&j| m.joints[j].kind.freedoms()).sum(),
                "freedom",
                "freedoms"
            ),
            mobility.mobility
        )
    } else {
        String::new()
    }
}

/// The parameters' rows.
pub(super) fn param_rows(m: &Mechanism) -> Vec<ParamRow> {
    m.params
        .iter()
        .map(|p| ParamRow {
            name: p.name.clone(),
            expr: p.expr.to_text(),
            value: sig(p.value, 6),
            note: if p.overridden {
                "set with --param".to_string()
            } else {
                String::new()
            },
        })
        .collect()
}

/// The joints' rows: kind, bodies, position and axis at the reference, and the loops each is in.
pub(super) fn joint_rows(
    m: &Mechanism,
    topology: &Topology,
    twists: Option<&[Vec<Twist<f64>>]>,
    joint_at: Option<&[Vector3<f64>]>,
    length: f64,
) -> Vec<JointRow> {
    let mut in_loops: Vec<Vec<usize>> = vec![Vec::new(); m.joints.len()];
    for (l, lp) in topology.loops.iter().enumerate() {
        for t in &lp.terms {
            in_loops[t.joint].push(l + 1);
        }
    }
    m.joints
        .iter()
        .enumerate()
        .map(|(j, joint)| {
            let axis = twists.as_ref().map_or_else(String::new, |ts| {
                let ts = &ts[j];
                match joint.kind {
                    JointKind::Spherical => "any (3 rotations)".to_string(),
                    JointKind::Fixed => "none (welded)".to_string(),
                    JointKind::Prismatic => vec3(&ts[0].v, 1.0),
                    JointKind::Universal => {
                        format!("{}, {}", vec3(&ts[0].w, 1.0), vec3(&ts[1].w, 1.0))
                    }
                    _ => vec3(&ts[0].w, 1.0),
                }
            });
            JointRow {
                id: joint.id.clone(),
                kind: format!("{} ({})", joint.kind.name(), kind_letter(joint.kind)),
                bodies: format!(
                    "{} → {}",
                    m.bodies[joint.bodies[0]], m.bodies[joint.bodies[1]]
                ),
                at: joint_at
                    .as_ref()
                    .map_or_else(String::new, |a| vec3(&a[j], length)),
                axis,
                loops: if in_loops[j].is_empty() {
                    "—".to_string()
                } else {
                    in_loops[j]
                        .iter()
                        .map(|l| l.to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                },
            }
        })
        .collect()
}

/// The points' rows.
pub(super) fn point_rows(
    m: &Mechanism,
    point_at: Option<&[Vector3<f64>]>,
    length: f64,
) -> Vec<PointRow> {
    m.points
        .iter()
        .enumerate()
        .map(|(i, p)| PointRow {
            id: p.id.clone(),
            body: m.bodies[p.body].clone(),
            at: point_at
                .as_ref()
                .map_or_else(String::new, |a| vec3(&a[i], length)),
        })
        .collect()
}

/// The loops written out (at most [`MAX_LOOPS`]) and a line counting the rest.
pub(super) fn loop_views(
    m: &Mechanism,
    topology: &Topology,
    closure: &LoopClosure,
) -> (Vec<LoopView>, String) {
    let loops: Vec<LoopView> = topology
        .loops
        .iter()
        .enumerate()
        .take(MAX_LOOPS)
        .map(|(i, l)| LoopView {
            number: i + 1,
            chord: m.joints[l.chord].id.clone(),
            base: m.bodies[l.base].clone(),
            size: l.terms.len(),
            colour: colour(i).to_string(),
            sum: closure.loop_sum_mathml(i),
            branches: closure.loop_branches_mathml(i),
        })
        .collect();
    let loops_more = if topology.loops.len() > MAX_LOOPS {
        format!(
            "… and {} more loops: `screwkit loops {}` prints them all.",
            topology.loops.len() - MAX_LOOPS,
            m.file
        )
    } else {
        String::new()
    };
    (loops, loops_more)
}

/// The freedoms' screws written out (at most [`MAX_SCREWS`]) and a line counting the rest.
pub(super) fn screw_views(
    m: &Mechanism,
    closure: &LoopClosure,
    twists: Option<&[Vec<Twist<f64>>]>,
    length: f64,
) -> (Vec<ScrewView>, String) {
    let flat: Vec<&Twist<f64>> = twists.unwrap_or(&[]).iter().flatten().collect();
    let screws_all = closure.screws_mathml();
    let screws: Vec<ScrewView> = screws_all
        .iter()
        .enumerate()
        .take(MAX_SCREWS)
        .map(|(f, s)| {
            let joint = &m.joints[s.joint];
            let (w, v) = flat.get(f).map_or_else(
                || (String::new(), String::new()),
                |t| (vec3(&t.w, 1.0), vec3(&t.v, length)),
            );
            ScrewView {
                label: s.label.clone(),
                kind: joint.kind.name().to_string(),
                mathml: s.screw.clone(),
                axes: s.unit_axes.clone(),
                w,
                v,
            }
        })
        .collect();
    let screws_more = if screws_all.len() > MAX_SCREWS {
        format!("… and {} more freedoms.", screws_all.len() - MAX_SCREWS)
    } else {
        String::new()
    };

    (screws, screws_more)
}

/// The mobility section's rows: the matrix, the rank and its margin.
pub(super) fn mobility_rows(mobility: &Mobility) -> Vec<KeyValue> {
    let gk = mobility.gruebler_kutzbach;
    let gap = mobility.gap();
    vec![
        KeyValue::new(
            "matrix",
            format!("{} × {}", 6 * mobility.loops, mobility.freedoms),
            "6 rows per loop, one column per freedom",
        ),
        KeyValue::new(
            "rank",
            mobility.rank.to_string(),
            format!(
                "singular values above {} × the largest",
                sci(mobility.tolerance, 1)
            ),
        ),
        KeyValue::new("mobility", mobility.mobility.to_string(), "freedoms − rank"),
        KeyValue::new(
            "redundant constraints",
            mobility.redundant_constraints.to_string(),
            "6·loops − rank",
        ),
        KeyValue::new(
            "Grübler–Kutzbach",
            gk.to_string(),
            if gk == mobility.mobility as i64 {
                "agrees"
            } else {
                "differs: the count cannot see the special geometry"
            },
        ),
        KeyValue::new(
            "tolerance",
            sci(mobility.tolerance, 2),
            "relative to the largest singular value",
        ),
        KeyValue::new(
            "smallest kept σ/σ_max",
            mobility
                .smallest_kept_sigma
                .map_or_else(|| "none".to_string(), |s| sci(s, 3)),
            "",
        ),
        KeyValue::new(
            "largest dropped σ/σ_max",
            mobility
                .largest_dropped_sigma
                .map_or_else(|| "none".to_string(), |s| sci(s, 3)),
            "",
        ),
        KeyValue::new(
            "gap",
            if gap.is_finite() {
                sci(gap, 2)
            } else {
                "—".to_string()
            },
            "smallest kept / largest dropped: the margin of the decision",
        ),
        KeyValue::new(
            "length scale",
            format!("{} m", sig(mobility.length_scale, 4)),
            "linear screw parts are divided by it before the SVD",
        ),
    ]
}
