//! The generic report of any graph file: summary, parameters, bodies and joints, topology
//! drawing, mechanism drawing, loop-closure equations (MathML), mobility with its
//! singular-value spectrum, and — when the file has inputs — a sweep of the first input with
//! the motion of every point.

use crate::ReportError;
use crate::ReportFiles;
use crate::chart::{LineChart, Series, SpectrumChart};
use crate::format::{csv_field, degrees, fixed, sci, sig, snap};
use crate::html::{Figure, KeyValue, SectionLink, engine, render};
use crate::projection::{Scene, mechanism_svg};
use crate::svg::colour;
use crate::topology::{kind_letter, topology_svg};
use screwkit_graph::{JointKind, LoopClosure, Mechanism, Topology};
use screwkit_kinematics::input_sweep::{NoSweep, Sweep};
use screwkit_kinematics::{Mobility, ReferenceStudy};
use serde::Serialize;

/// Most loops and screws written out; the rest are counted.
const MAX_LOOPS: usize = 24;
const MAX_SCREWS: usize = 96;
/// Most points given their own position chart.
const MAX_POINT_CHARTS: usize = 8;
/// Series per chart: one per palette colour, so that no two lines share one.
const PER_CHART: usize = crate::svg::PALETTE.len();
const MAX_JOINT_CHARTS: usize = 4;

#[derive(Serialize)]
struct FileLink {
    name: String,
    what: String,
}

#[derive(Serialize)]
struct ParamRow {
    name: String,
    expr: String,
    value: String,
    note: String,
}

#[derive(Serialize)]
struct JointRow {
    id: String,
    kind: String,
    bodies: String,
    at: String,
    axis: String,
    loops: String,
}

#[derive(Serialize)]
struct PointRow {
    id: String,
    body: String,
    at: String,
}

#[derive(Serialize)]
struct LoopView {
    number: usize,
    chord: String,
    base: String,
    size: usize,
    colour: String,
    sum: String,
    branches: String,
}

#[derive(Serialize)]
struct ScrewView {
    label: String,
    kind: String,
    mathml: String,
    axes: Vec<String>,
    w: String,
    v: String,
}

#[derive(Serialize)]
struct MotionView {
    text: String,
    stops: Vec<String>,
    figures: Vec<Figure>,
    notes: Vec<String>,
}

#[derive(Serialize)]
struct Page {
    version: String,
    kind: String,
    title: String,
    subtitle: String,
    sections: Vec<SectionLink>,
    verdict: String,
    summary: Vec<KeyValue>,
    inputs_note: String,
    files: Vec<FileLink>,
    params: Vec<ParamRow>,
    params_open: bool,
    overridden: usize,
    bodies_text: String,
    joints: Vec<JointRow>,
    points: Vec<PointRow>,
    topology_text: String,
    topology_figure: Figure,
    mechanism_figure: Option<Figure>,
    loops: Vec<LoopView>,
    loops_more: String,
    screws: Vec<ScrewView>,
    screws_more: String,
    mobility_text: String,
    mobility_rows: Vec<KeyValue>,
    spectrum_figure: Figure,
    motion: Option<MotionView>,
    motion_missing: String,
    branches: Option<crate::branches::BranchesView>,
    view: Option<crate::view::ViewSection>,
}

/// `(x, y, z)` to 4 digits, roundoff beside `scale` shown as 0.
fn vec3(v: &nalgebra::Vector3<f64>, scale: f64) -> String {
    let c = |x: f64| sig(snap(x, scale), 4);
    format!("({}, {}, {})", c(v.x), c(v.y), c(v.z))
}

fn plural(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// The generic report of a mechanism from its study (`ReferenceStudy::compute`): `index.html`
/// and its figures and data.
pub fn generic_report(m: &Mechanism, study: &ReferenceStudy) -> Result<ReportFiles, ReportError> {
    let topology = Topology::new(m);
    let mobility = &study.mobility;
    let closure = LoopClosure::new(m, &topology);
    let swept: &Result<Sweep, NoSweep> = &study.sweep;
    let mut files = ReportFiles::new();
    let mut links: Vec<FileLink> = Vec::new();
    let mut link = |name: &str, what: &str| {
        links.push(FileLink {
            name: name.to_string(),
            what: what.to_string(),
        })
    };
    let params = m.param_values_f64();
    let joint_at = m.joint_positions::<f64>(&params).ok();
    let twists = m.joint_twists::<f64>(&params).ok();
    let length = mobility.length_scale;

    // --- summary
    let kinds: Vec<String> = JointKind::ALL
        .iter()
        .filter_map(|k| {
            let c = m.joints.iter().filter(|j| j.kind == *k).count();
            (c > 0).then(|| format!("{c} {}", k.name()))
        })
        .collect();
    let gk = mobility.gruebler_kutzbach;
    let verdict = verdict_text(mobility);
    let inputs: Vec<String> = m.inputs.iter().map(|&j| m.joints[j].id.clone()).collect();
    let summary = vec![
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
    ];
    let inputs_note = if !inputs.is_empty()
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
    };

    // --- parameters
    let param_rows: Vec<ParamRow> = m
        .params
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
        .collect();
    let overridden = m.params.iter().filter(|p| p.overridden).count();

    // --- joints
    let mut in_loops: Vec<Vec<usize>> = vec![Vec::new(); m.joints.len()];
    for (l, lp) in topology.loops.iter().enumerate() {
        for t in &lp.terms {
            in_loops[t.joint].push(l + 1);
        }
    }
    let joint_rows: Vec<JointRow> = m
        .joints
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
        .collect();
    let point_at = m.point_positions::<f64>(&params).ok();
    let point_rows: Vec<PointRow> = m
        .points
        .iter()
        .enumerate()
        .map(|(i, p)| PointRow {
            id: p.id.clone(),
            body: m.bodies[p.body].clone(),
            at: point_at
                .as_ref()
                .map_or_else(String::new, |a| vec3(&a[i], length)),
        })
        .collect();
    let bodies_text = format!(
        "{}: {}. A joint's rates are the motion of its second body relative to its first, positive about (along) its axis.",
        plural(m.bodies.len(), "body", "bodies"),
        m.bodies.join(", ")
    );

    // --- topology
    files.insert("topology.svg", topology_svg(m, &topology));
    link("topology.svg", "the topology drawing");
    let chords: Vec<String> = topology
        .loops
        .iter()
        .map(|l| m.joints[l.chord].id.clone())
        .collect();
    let topology_text = format!(
        "The breadth-first spanning tree from the ground takes {} of the joints; {} ({}) {} outside it, and each closes one independent loop of the cycle basis.",
        plural(topology.tree.len(), "", "").trim_end(),
        plural(chords.len(), "joint", "joints"),
        if chords.is_empty() {
            "none".to_string()
        } else {
            chords.join(", ")
        },
        if chords.len() == 1 { "lies" } else { "lie" },
    );
    let topology_figure = Figure {
        src: "topology.svg".to_string(),
        alt: format!("Topology graph of {}", m.name),
        caption: "Bodies are nodes (the ground dark), joints are edges labelled with their id and kind; each loop of the cycle basis has its own colour, and the chord that closes it is dashed. Rows are the depths of the breadth-first spanning tree from the ground.".to_string(),
    };

    // --- mechanism
    let scene = Scene::new(m, swept.as_ref().ok());
    let mechanism_figure = scene.map(|scene| {
        let (svg, view) = mechanism_svg(&scene);
        files.insert("mechanism.svg", svg);
        Figure {
            src: "mechanism.svg".to_string(),
            alt: format!("Drawing of {} in its reference configuration", m.name),
            caption: format!(
                "The reference configuration: {view}. Bodies are lines (outlines for three or more joints and points), joints dots with their axes dashed.{}",
                match swept {
                    Ok(s) if s.samples.len() > 1 && m.bodies.len() <= crate::projection::BUSY => format!(
                        " In grey, the mechanism at the ends of the sweep of {}; thin lines, the paths of the points.",
                        s.label
                    ),
                    Ok(s) if s.samples.len() > 1 => format!(
                        " Thin lines: the paths of the points while {} sweeps (with {} bodies, body names and the end poses are left out; the bodies table names them).",
                        s.label,
                        m.bodies.len()
                    ),
                    _ => String::new(),
                }
            ),
        }
    });
    if mechanism_figure.is_some() {
        link("mechanism.svg", "the mechanism drawing");
    }
    let view = study
        .view
        .as_ref()
        .map(|v| crate::view::generic_view(&mut files, m, v, swept.as_ref().ok()));
    if view.is_some() {
        link("view.js", "the 3D view's renderer");
        link(
            "view-data.js",
            "the 3D view's frames: every bar's ends at every frame",
        );
    }

    // --- equations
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
    let flat: Vec<&screwkit_screw::Twist<f64>> = twists.iter().flatten().flatten().collect();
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

    // --- mobility
    let spectrum = SpectrumChart {
        title: format!(
            "Singular values of the {}×{} loop-closure screw matrix",
            6 * mobility.loops,
            mobility.freedoms
        ),
        values: mobility.singular_values.clone(),
        tolerance: mobility.tolerance,
        rank: mobility.rank,
    };
    files.insert("mobility.svg", spectrum.to_svg()?);
    link("mobility.svg", "the singular-value spectrum");
    let mut csv = String::from("index,sigma_over_sigma_max,kept\n");
    for (i, s) in mobility.singular_values.iter().enumerate() {
        csv.push_str(&format!("{},{},{}\n", i + 1, sci(*s, 9), i < mobility.rank));
    }
    files.insert("singular-values.csv", csv);
    link(
        "singular-values.csv",
        "the singular values (σ/σ_max) and which count in the rank",
    );
    let gap = mobility.gap();
    let mobility_rows = vec![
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
    ];
    let mobility_text = "The rank of the stacked loop-closure screws decides the mobility: a singular value counts when it exceeds the tolerance times the largest. A wide gap between the smallest kept and the largest dropped value means the decision does not depend on the tolerance.".to_string();
    let spectrum_figure = Figure {
        src: "mobility.svg".to_string(),
        alt: "Singular values on a log scale with the tolerance".to_string(),
        caption: "Singular values relative to the largest, on a log scale; the dashed line is the tolerance and the bracket the gap between the kept and the dropped values.".to_string(),
    };

    // --- motion
    let (motion, motion_missing) = match swept {
        Ok(s) => {
            let model = study.model.as_ref().ok_or_else(|| {
                ReportError::Model("a study with a sweep carries its kinematic model".into())
            })?;
            let mut view = motion_section(m, model, s, &mut files)?;
            link(
                "motion.csv",
                "the sweep's samples: joint values, point positions and velocities",
            );
            match &study.drive {
                Some(Ok(d)) => {
                    view.figures
                        .extend(crate::drive::drive_figures(s, d, &mut files)?);
                    link(
                        "drive.csv",
                        "the drive forces, power and energies at the sweep's samples",
                    );
                }
                Some(Err(e)) => view
                    .notes
                    .push(format!("The drive forces could not be computed: {e}.")),
                None => {}
            }
            for f in &view.figures {
                link(&f.src, &f.alt);
            }
            (Some(view), String::new())
        }
        Err(NoSweep::NoInputs) => (
            None,
            if mobility.mobility == 0 {
                "The mechanism is rigid at the reference (mobility 0) and the file names no input: there is no motion to plot.".to_string()
            } else {
                format!(
                    "The file has no [input], so no motion is plotted. Add `[input] joints = [\"…\"]` with {} to see it move.",
                    plural(mobility.mobility, "joint", "joints")
                )
            },
        ),
        Err(NoSweep::AtReference(e)) if mobility.mobility == 0 => (
            None,
            format!(
                "The mechanism is rigid at the reference (mobility 0): its input cannot move it, so no motion is plotted (the velocity solve says: {e})."
            ),
        ),
        Err(NoSweep::AtReference(e)) => (
            None,
            format!(
                "The motion at the reference could not be solved, so no motion is plotted: {e}."
            ),
        ),
    };

    let mut sections = vec![
        SectionLink::new("summary", "Summary"),
        SectionLink::new("params", "Parameters"),
        SectionLink::new("joints", "Bodies and joints"),
        SectionLink::new("topology", "Topology"),
        SectionLink::new("mechanism", "The mechanism"),
        SectionLink::new("equations", "Loop-closure equations"),
        SectionLink::new("mobility", "Mobility"),
    ];
    sections.push(SectionLink::new("motion", "Motion"));
    let branches = study.branches.as_ref().map(crate::branches::branches_view);
    if branches.is_some() {
        sections.push(SectionLink::new("branches", "Motion branches"));
    }
    let page = Page {
        version: env!("CARGO_PKG_VERSION").to_string(),
        kind: "screwkit mechanism report".to_string(),
        title: m.name.clone(),
        subtitle: format!("from {}", m.file),
        sections,
        verdict,
        summary,
        inputs_note,
        files: links,
        params_open: param_rows.len() <= 16,
        params: param_rows,
        overridden,
        bodies_text,
        joints: joint_rows,
        points: point_rows,
        topology_text,
        topology_figure,
        mechanism_figure,
        loops,
        loops_more,
        screws,
        screws_more,
        mobility_text,
        mobility_rows,
        spectrum_figure,
        motion,
        motion_missing,
        branches,
        view,
    };
    let tera = engine(&[])?;
    files.insert("index.html", render(&tera, "generic.html", &page)?);
    Ok(files)
}

/// The one-sentence verdict of the summary.
fn verdict_text(mob: &Mobility) -> String {
    let gk = mob.gruebler_kutzbach;
    let what = match mob.mobility {
        0 => "rigid (a structure) at the reference configuration".to_string(),
        1 => "a mechanism with one degree of freedom".to_string(),
        k => format!("a mechanism with {k} degrees of freedom"),
    };
    let over = match mob.redundant_constraints {
        0 => "no redundant constraint".to_string(),
        r => format!(
            "{} redundant constraint{}",
            r,
            if r == 1 { "" } else { "s" }
        ),
    };
    let count = if gk == mob.mobility as i64 {
        format!("The Grübler–Kutzbach count ({gk}) agrees.")
    } else {
        format!(
            "The Grübler–Kutzbach count says {gk}: it cannot see the special geometry (parallel, intersecting or otherwise dependent joint axes) that makes the loop-closure screws dependent."
        )
    };
    format!(
        "By the rank of its loop-closure screws ({} of {} constraint rows), this is {what}, with {over}. {count}",
        mob.rank,
        6 * mob.loops
    )
}

/// Charts and CSV of a sweep.
fn motion_section(
    m: &Mechanism,
    model: &screwkit_kinematics::model::KinematicModel,
    s: &Sweep,
    files: &mut ReportFiles,
) -> Result<MotionView, ReportError> {
    let unit_in = if s.linear { "m" } else { "deg" };
    let to_axis = |x: f64| if s.linear { x } else { x.to_degrees() };
    let x_label = format!("input {} from the reference ({unit_in})", s.label);
    let first = s.samples.first().map_or(0.0, |x| x.input);
    let last = s.samples.last().map_or(0.0, |x| x.input);
    let range = |x: f64| {
        if s.linear {
            format!("{} m", sig(x, 3))
        } else {
            degrees(x, 3)
        }
    };
    let signed = |x: f64| {
        let r = range(x);
        if x > 0.0 { format!("+{r}") } else { r }
    };
    let mut text = format!(
        "The input {} is driven from the reference down to {} and up to {} in steps of {}, each step continuing from the last along the assembly branch (the other inputs held at the reference{}). {} samples reach {} … {}. Velocities are at unit input rate (1 {}/s).",
        s.label,
        signed(-s.span),
        signed(s.span),
        range(s.span / s.steps.max(1) as f64),
        if s.held.is_empty() {
            String::new()
        } else {
            format!(": {}", s.held.join(", "))
        },
        s.samples.len(),
        signed(first),
        signed(last),
        if s.linear { "m" } else { "rad" },
    );
    if s.stop_below.is_none() && s.stop_above.is_none() {
        text.push_str(" The whole range was reached.");
    }
    let stops: Vec<String> = [("Below", &s.stop_below), ("Above", &s.stop_above)]
        .iter()
        .filter_map(|(side, stop)| {
            stop.as_ref().map(|st| {
                format!(
                    "{side} the reference the sweep stopped at {} = {} (stepping to {}): {}",
                    s.label,
                    signed(st.reached),
                    signed(st.target),
                    st.reason
                )
            })
        })
        .collect();

    let mut figures = Vec::new();
    let mut notes = Vec::new();
    let xs: Vec<f64> = s.samples.iter().map(|x| to_axis(x.input)).collect();
    let marker = Some((0.0, "reference configuration".to_string()));

    // Joint values, rotations and translations apart (degrees and metres do not share an axis).
    for (linear, what, unit) in [(false, "angles", "deg"), (true, "slides", "m")] {
        let freedoms: Vec<usize> = model
            .freedoms
            .iter()
            .enumerate()
            .filter(|(f, fr)| {
                *f != s.freedom.index()
                    && m.joints[fr.joint].kind.is_translation(fr.index) == linear
            })
            .map(|(f, _)| f)
            .collect();
        let chunks: Vec<&[usize]> = freedoms.chunks(PER_CHART).collect();
        let shown = chunks.len().min(MAX_JOINT_CHARTS);
        for (c, chunk) in chunks.iter().take(shown).enumerate() {
            let suffix = if chunks.len() > 1 {
                format!(" ({} of {})", c + 1, chunks.len())
            } else {
                String::new()
            };
            let mut chart = LineChart::new(
                format!("Joint {what} vs {}{suffix}", s.label),
                x_label.clone(),
                format!(
                    "joint {} from the reference ({unit})",
                    if linear { "slide" } else { "angle" }
                ),
            );
            chart.x_marker = marker.clone();
            chart.min_y_span = if linear {
                0.01 * model.length_scale
            } else {
                1.0
            };
            for &f in chunk.iter() {
                let pts = s
                    .samples
                    .iter()
                    .zip(&xs)
                    .map(|(x, &xa)| (xa, if linear { x.q[f] } else { x.q[f].to_degrees() }))
                    .collect();
                chart
                    .series
                    .push(Series::new(model.freedoms[f].label.clone(), pts));
            }
            let name = format!(
                "joint-{what}{}.svg",
                if chunks.len() > 1 {
                    format!("-{}", c + 1)
                } else {
                    String::new()
                }
            );
            files.insert(name.clone(), chart.to_svg()?);
            figures.push(Figure {
                src: name,
                alt: format!("Joint {what} against the input {}{suffix}", s.label),
                caption: format!("The passive joint {what} (displacements from the reference) as the input {} sweeps.", s.label),
            });
        }
        if chunks.len() > shown {
            notes.push(format!(
                "{} more joint {what} are not plotted; motion.csv has them all.",
                freedoms.len() - shown * PER_CHART
            ));
        }
    }

    // Points: position, then speed.
    let ids = &model.point_ids;
    for (p, id) in ids.iter().enumerate().take(MAX_POINT_CHARTS) {
        let mut chart = LineChart::new(
            format!("Position of point {id} vs {}", s.label),
            x_label.clone(),
            "position in the ground frame (m)",
        );
        chart.x_marker = marker.clone();
        chart.min_y_span = 0.05 * model.length_scale;
        for (c, axis) in ["x", "y", "z"].iter().enumerate() {
            let pts = s
                .samples
                .iter()
                .zip(&xs)
                .map(|(x, &xa)| (xa, x.points[p].0[c]))
                .collect();
            chart
                .series
                .push(Series::new(format!("{axis} of {id}"), pts));
        }
        let name = format!("point-{}-position.svg", p + 1);
        files.insert(name.clone(), chart.to_svg()?);
        figures.push(Figure {
            src: name,
            alt: format!("Position of point {id} against the input {}", s.label),
            caption: format!(
                "Ground-frame coordinates of point {id} (on body {}) as the input {} sweeps.",
                m.bodies[m.points[p].body], s.label
            ),
        });
    }
    if ids.len() > MAX_POINT_CHARTS {
        notes.push(format!(
            "{} more points are not plotted; motion.csv has them all.",
            ids.len() - MAX_POINT_CHARTS
        ));
    }
    if !ids.is_empty() {
        let chunks: Vec<Vec<usize>> = (0..ids.len().min(MAX_POINT_CHARTS))
            .collect::<Vec<_>>()
            .chunks(PER_CHART)
            .map(<[usize]>::to_vec)
            .collect();
        for (c, chunk) in chunks.iter().enumerate() {
            let suffix = if chunks.len() > 1 {
                format!(" ({} of {})", c + 1, chunks.len())
            } else {
                String::new()
            };
            let rate = if s.linear { "m/s" } else { "rad/s" };
            let mut chart = LineChart::new(
                format!("Speed of the points vs {}{suffix}", s.label),
                x_label.clone(),
                format!("speed |v| (m/s at 1 {rate} of {})", s.label),
            );
            chart.x_marker = marker.clone();
            chart.min_y_span = 0.05 * model.length_scale;
            for &p in chunk {
                let pts = s
                    .samples
                    .iter()
                    .zip(&xs)
                    .map(|(x, &xa)| (xa, x.points[p].1.norm()))
                    .collect();
                chart
                    .series
                    .push(Series::new(format!("|v| of {}", ids[p]), pts));
            }
            let name = format!(
                "speed{}.svg",
                if chunks.len() > 1 {
                    format!("-{}", c + 1)
                } else {
                    String::new()
                }
            );
            files.insert(name.clone(), chart.to_svg()?);
            figures.push(Figure {
                src: name,
                alt: format!("Speed of the points against the input {}{suffix}", s.label),
                caption: format!("The points' speeds when {} turns at unit rate (their velocities are in motion.csv).", s.label),
            });
        }
    } else {
        notes.push(
            "The file names no points ([[point]] tables), so only the joints' motion is plotted."
                .to_string(),
        );
    }

    // CSV: every freedom, then every point.
    let mut header: Vec<String> = model
        .freedoms
        .iter()
        .map(|f| csv_field(&format!("q:{}", f.label)))
        .collect();
    for id in ids {
        for c in ["x", "y", "z", "vx", "vy", "vz", "speed"] {
            header.push(csv_field(&format!("{c}:{id}")));
        }
    }
    let mut csv = header.join(",");
    csv.push('\n');
    for x in &s.samples {
        let mut row: Vec<String> = x.q.iter().map(|v| fixed(*v, 9)).collect();
        for (pos, vel) in &x.points {
            for c in 0..3 {
                row.push(fixed(pos[c], 9));
            }
            for c in 0..3 {
                row.push(fixed(vel[c], 9));
            }
            row.push(fixed(vel.norm(), 9));
        }
        csv.push_str(&row.join(","));
        csv.push('\n');
    }
    files.insert("motion.csv", csv);
    notes.push(format!(
        "motion.csv: one row per sample in increasing {} — q:ID for every freedom (rad or m, from the reference), then x, y, z (m), vx, vy, vz and speed (m/s at unit input rate) for every point; the columns of `screwkit simulate`.",
        s.label
    ));
    Ok(MotionView {
        text,
        stops,
        figures,
        notes,
    })
}
