//! The generic report of any graph file: summary, parameters, bodies and joints, topology
//! drawing, mechanism drawing, loop-closure equations (MathML), mobility with its
//! singular-value spectrum, and — when the file has inputs — a sweep of the first input with
//! the motion of every point.

use crate::ReportError;
use crate::ReportFiles;
use crate::chart::{LineChart, Series, SpectrumChart};
use crate::format::{csv_field, degrees, fixed, sci, sig};
use crate::html::{Figure, KeyValue, SectionLink, engine, render};
use crate::projection::{Scene, mechanism_svg};
use crate::topology::topology_svg;
use screwkit_graph::{LoopClosure, Mechanism, Topology};
use screwkit_kinematics::input_sweep::{NoSweep, Sweep};
use screwkit_kinematics::{Mobility, ReferenceStudy};
use serde::Serialize;
use tables::{JointRow, LoopView, ParamRow, PointRow, ScrewView, plural};

mod tables;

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
    let verdict = verdict_text(mobility);
    let inputs: Vec<String> = m.inputs.iter().map(|&j| m.joints[j].id.clone()).collect();
    let summary = tables::summary_rows(m, mobility, &inputs);
    let inputs_note = tables::inputs_note(m, mobility, &inputs);

    // --- parameters
    let param_rows = tables::param_rows(m);
    let overridden = m.params.iter().filter(|p| p.overridden).count();

    // --- joints
    let joint_rows =
        tables::joint_rows(m, &topology, twists.as_deref(), joint_at.as_deref(), length);
    let point_at = m.point_positions::<f64>(&params).ok();
    let point_rows = tables::point_rows(m, point_at.as_deref(), length);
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
    let (loops, loops_more) = tables::loop_views(m, &topology, &closure);
    let (screws, screws_more) = tables::screw_views(m, &closure, twists.as_deref(), length);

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
    let mobility_rows = tables::mobility_rows(mobility);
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
