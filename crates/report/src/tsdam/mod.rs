//! The TSDAM paper reproduction: every table, equation and figure of the paper that a
//! kinematic model can check, recomputed from the deployable crate, beside the paper's
//! numbers, with the audit of every number.
//!
//! [`build_tsdam`] computes everything ([`tsdam_report`]) and writes `index.html`, its SVG
//! figures and CSV data into a directory. The page follows the paper: geometry (Table 1,
//! eqs. 1–6, Table 2), deployment (Fig. 7, Table 3, the drive), mobility (Sec. 6, loops
//! I–VIII, eq. 9), kinematics (Figs. 13–16, Table 6), adjacent units (Figs. 18–19, the
//! MSE/RMSE), the audit and the FEA tables (not reproduced). Every section says which frame
//! its numbers use.
//!
//! Deterministic: no timestamp and no run time reaches a file; every number goes through
//! [`crate::format`]; SVG coordinates have one decimal.

use crate::chart::{LineChart, Series};
use crate::format::{fixed, sci, sig};
use crate::html::{Figure, SectionLink, engine, render};
use crate::svg::{Anchor, PALETTE, Svg, escape, n};
use crate::{ReportError, ReportFiles};
use nalgebra::Vector3;
use screwkit_deployable::deployment::{DEPLOYMENT_CHOICES, Deployment, NodeKinematics, STAT_NODES};
use screwkit_deployable::geometry::{Scaling, Table2Column};
use screwkit_deployable::measure::TABLE2_QUANTITIES;
use screwkit_deployable::stats::{Frame, NodeStat, node_stats_csv};
use screwkit_deployable::{BARS, Node};
use screwkit_graph::{LoopClosure, Topology};
use screwkit_validate::Verdict as AuditVerdict;
use screwkit_validate::audit::{Row as AuditRow, audit_csv};
use serde::Serialize;
use std::path::{Path, PathBuf};

const TEMPLATE: (&str, &str) = ("tsdam.html", include_str!("../../templates/tsdam.html"));

pub use screwkit_deployable::report_data::{KNEE_STEPS, TsdamData, TsdamOptions};

/// What was built.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TsdamSummary {
    /// The page (`DIR/index.html`).
    pub index: PathBuf,
    /// Files written (the page, figures and data).
    pub files: usize,
    /// Rows of the paper's audit.
    pub audit_rows: usize,
    /// Rows whose value ours matches within its tolerance.
    pub reproduced: usize,
    /// Rows ours does not match, or whose paper's own numbers disagree.
    pub inconsistent: usize,
    /// Rows that need what the paper does not give.
    pub not_reproducible: usize,
    /// Why the deployment stopped short of the lock, if it did.
    pub deployment_failure: Option<String>,
}

/// Why the TSDAM report could not be rendered.
#[derive(Debug, thiserror::Error)]
pub enum TsdamError {
    /// The report could not be built or written.
    #[error(transparent)]
    Report(#[from] ReportError),
}

/// Render the computed reproduction into `out_dir` (created if missing).
pub fn build_tsdam(
    out_dir: &Path,
    data: &TsdamData,
    progress: &mut dyn FnMut(&str),
) -> Result<TsdamSummary, TsdamError> {
    let (files, mut summary) = tsdam_report(data, progress)?;
    progress(&format!(
        "writing {} files into {}",
        files.len(),
        out_dir.display()
    ));
    files.write(out_dir)?;
    summary.index = out_dir.join("index.html");
    Ok(summary)
}

mod drawings;
mod dynamics;
mod figures;
mod model;
mod structure;
use drawings::*;
use dynamics::*;
use figures::*;
use model::*;
use structure::*;

// ------------------------------------------------------------------ the report

/// Compute the TSDAM reproduction: the files of the report (not yet written) and its summary
/// (`index` relative: `index.html`).
pub fn tsdam_report(
    data: &TsdamData,
    progress: &mut dyn FnMut(&str),
) -> Result<(ReportFiles, TsdamSummary), TsdamError> {
    let mut files = ReportFiles::new();
    let mut links: Vec<FileLink> = Vec::new();
    let mut link = |name: &str, what: &str| {
        links.push(FileLink {
            name: name.to_string(),
            what: what.to_string(),
        })
    };
    let table2 = &data.table2;
    let formulas = &data.formulas;
    let mobility = &data.mobility;
    let eq9 = &data.eq9;
    // The loop equations are printed from the unit file's graph (symbolic, nothing solved).
    let unit_topology = Topology::new(&data.unit);
    let closure = LoopClosure::new(&data.unit, &unit_topology);
    let dep: &Deployment = &data.deployment;
    let spec = &data.spec;
    let intermediate_deg = spec
        .profile()
        .map(|p| spec.scissor_at_tau(p, 26.0 / spec.duration)[0])
        .unwrap_or(f64::NAN);
    let stats = &data.stats;
    let adjacent_ring = &data.adjacent_ring;
    let adjacent_unit = &data.adjacent_unit;
    let outcome_report = &data.validation;
    let rows = outcome_report.rows.clone();
    let counts = outcome_report.counts;
    let (n_rep, n_inc, n_nr) = (
        counts.reproduced,
        counts.inconsistent,
        counts.not_reproducible,
    );

    files.insert("audit.csv", audit_csv(&rows));
    files.insert("node-stats.csv", node_stats_csv(stats));
    files.insert("deployment.csv", deployment_csv(dep));

    // --- figures
    progress("figures: ring states, animation, drive, kinematics, adjacent units");
    files.insert("deployment-states.svg", states_svg(dep));
    files.insert("deployment-animated.svg", animated_svg(dep));
    let states_figure = Figure {
        src: "deployment-states.svg".into(),
        alt: "The ring and one unit at the stowed, intermediate and deployed states".into(),
        caption: format!(
            "Fig. 7 analogue. Top: the {n}-unit hub ring in the ring frame (origin on the ring axis at the centroid of the hubs, Z up the axis, X towards unit 1's centre node O#1), drawn to one scale in an oblique view, at t = 0 s (stowed, 12.54°), t = 26 s (the paper's intermediate state, {mid}° with the quintic drive) and t = {end} s (deployed, 80°). Unit 1 is blue, unit 2 orange, the others grey; bars behind the axis are lighter. Bottom: unit 1 in its unit frame (origin O, X along E→Q, Z up in the unit plane) at the same instants; the knees B and H fold outward as the unit stows.",
            n = dep.units,
            mid = sig(intermediate_deg, 4),
            end = sig(*dep.times.last().unwrap_or(&spec.duration), 4),
        ),
    };
    let last_solved = dep.times.last().copied().unwrap_or(spec.duration);
    let animation_figure = Figure {
        src: "deployment-animated.svg".into(),
        alt: "Animated deployment and retraction of the ring".into(),
        caption: format!(
            "The symmetric cycle, animated (SVG SMIL, no script): stowed → deployed in {t} s (the last solved sample), then the same motion reversed back to stowed ({c} s in all), played {x}× faster than real time. Ring frame, oblique view, unit 1 blue, unit 2 orange. Open the SVG on its own to watch it from the start.",
            t = sig(last_solved, 4),
            c = sig(2.0 * last_solved, 4),
            x = ANIMATION_SPEEDUP
        ),
    };
    let view = data
        .view
        .as_ref()
        .map(|v| crate::view::tsdam_view(&mut files, dep, v));
    let drive_figures = drive_charts(data, &mut files)?;
    let time_figures = time_charts(dep, &mut files)?;
    let bar_figures = bar_charts(stats, &mut files);
    let adjacent_figures = adjacent_charts(dep, &mut files)?;
    progress("dynamics: torque and energy charts, hinge forces");
    let dynamics = dynamics_view(&data.dynamics, &mut files)?;
    progress("structure: deformation and mode drawings, frequency, deployment and section charts");
    let structure = structure_view(&data.structure, &mut files)?;

    // --- geometry views (Table 1 and eqs. 1–6 are the audit's rows: geometry_audit)
    let col = |n: usize, s: Scaling| -> Option<&Table2Column> {
        table2.iter().find(|c| c.units == n && c.scaling == s)
    };
    let value = |c: &Table2Column, q: &str| -> f64 { c.quantity(q).unwrap_or(f64::NAN) };
    let q_label = |q: &str| -> (&'static str, &'static str) {
        match q {
            "stretched_length" => ("stretched length (|E−Q|)", "m"),
            "deployed_height" => ("deployed height (knee to knee)", "m"),
            "stowed_height" => ("stowed height (knee to knee)", "m"),
            "deployed_diameter" => ("deployed diameter (across the hubs)", "m"),
            "stowed_diameter" => ("stowed diameter (across the hubs)", "m"),
            "deployed_volume" => ("deployed volume (bounding cylinder)", "m³"),
            "stowed_volume" => ("stowed volume (bounding cylinder)", "m³"),
            "storage_ratio_diameter" => ("storage ratio, diameter", ""),
            "storage_ratio_height" => ("storage ratio, height", ""),
            _ => ("storage ratio, volume", ""),
        }
    };
    let by_id = |id: &str| rows.iter().find(|r| r.id == id);
    let mut t2rows = Vec::new();
    let mut t2f_rows = Vec::new();
    let mut t2_none = Vec::new();
    // The printed numbers are the audit's `paper` column (papers/tsdam/table2.csv).
    let printed = |id: &str| by_id(id).map_or_else(|| "—".to_string(), |r| r.paper.clone());
    for q in TABLE2_QUANTITIES {
        let (label, unit) = q_label(q);
        for (k, &units) in [12usize, 18, 24].iter().enumerate() {
            let formula = formulas
                .iter()
                .find(|f| f.quantity == q && f.units == units);
            let verdict = by_id(&format!("table2.{q}.{units}"));
            let (o25, ot1) = (
                col(units, Scaling::Aperture25).map(|c| value(c, q)),
                col(units, Scaling::Table1).map(|c| value(c, q)),
            );
            let fmt = |x: Option<f64>| x.map_or("—".to_string(), |v| sig(v, 5));
            let paper_text = printed(&format!("table2.{q}.{units}"));
            t2rows.push(vec![
                cell(if k == 0 { label } else { "" }),
                num(units.to_string()),
                num(paper_text.clone()),
                num(fmt(o25)),
                num(fmt(ot1)),
                num(unit),
                verdict.map_or(cell("—"), |r| {
                    classed(r.verdict.to_string(), verdict_class(r.verdict))
                }),
            ]);
            if let Some(f) = formula {
                let (val, re) = match f.value {
                    Some(v) => (
                        sig(v, 6),
                        if f.reproduces {
                            classed("regenerates", "v-reproduced")
                        } else {
                            classed("does not", "v-inconsistent")
                        },
                    ),
                    None => ("—".into(), classed("none found", "v-not-reproducible")),
                };
                if f.value.is_none() {
                    let why = f
                        .formula
                        .trim_start_matches("none found")
                        .trim_start_matches([':', ' ']);
                    t2_none.push(format!("{label}, {units} units ({}): {why}", f.paper_text));
                }
                t2f_rows.push(vec![
                    cell(if k == 0 { label } else { "" }),
                    num(units.to_string()),
                    num(f.paper_text.clone()),
                    cell(f.formula.clone()),
                    num(val),
                    re,
                ]);
            }
        }
    }
    let table2_view = DataTable {
        caption: "Table 2 — what our mechanism does (bounding cylinder and named nodes; deployed 80°, stowed 12.54°)".into(),
        head: vec![
            cell("quantity"),
            num("units"),
            num("paper"),
            num("ours, unit scaled to a 25 m ring"),
            num("ours, Table-1 lengths"),
            cell("unit"),
            cell("audit verdict (25 m reading)"),
        ],
        rows: t2rows,
    };
    let table2_formulas_view = DataTable {
        caption: "Table 2 — the parameter-free formulas that regenerate the printed numbers (searched: 25 sin(π/N), the unit's geometry, scaling the 12-unit column, cylinders and prisms, ratios of printed numbers)".into(),
        head: vec![
            cell("quantity"),
            num("units"),
            num("paper"),
            cell("formula"),
            num("its value"),
            cell("to the printed digits"),
        ],
        rows: t2f_rows,
    };

    // --- Table 3
    let last_t = dep.times.last().copied().unwrap_or(0.0);
    let table3 = DataTable {
        caption: "Table 3 — deployment process times (s)".into(),
        head: vec![
            cell("antenna mechanism"),
            num("aperture (m)"),
            num("units"),
            num("intermediate"),
            num("complete deployed"),
            num("complete cycle"),
        ],
        rows: vec![
            vec![
                cell("Triple scissor (paper)"),
                num("25"),
                num("12"),
                num("26"),
                num("53"),
                num("102"),
            ],
            vec![
                classed(
                    format!(
                        "Triple scissor (ours: {} drive, an input, not a result)",
                        spec.profile
                    ),
                    "ours",
                ),
                num(format!(
                    "{} (Table-1 lengths)",
                    col(12, Scaling::Table1)
                        .map_or("—".into(), |c| sig(c.deployed.bounding_diameter, 4))
                )),
                num(dep.units.to_string()),
                num(format!("26 (scissor {}°)", sig(intermediate_deg, 4))),
                num(sig(spec.duration, 4)),
                num(format!(
                    "{} (53 + 53, symmetric)",
                    sig(2.0 * spec.duration, 4)
                )),
            ],
            vec![
                cell("Single ring truss (paper, [57])"),
                num("25"),
                num("24"),
                num("50"),
                num("140"),
                num("--"),
            ],
            vec![
                cell("Double ring truss (paper, [28])"),
                num("5"),
                num("18"),
                num("60"),
                num("102"),
                num("--"),
            ],
        ],
    };
    let choices = split_choices(DEPLOYMENT_CHOICES);
    let lock_text = match &dep.closest_to_lock {
        None => format!(
            "Every sample solved, the lock included: the last sample is t = {} s at scissor {}°. The quintic arrives with zero rate and zero acceleration, so the velocity problem at the dead centre has the zero solution (largest closure residual {}).",
            sig(last_t, 5),
            sig(*dep.scissor_deg.last().unwrap_or(&f64::NAN), 6),
            sci(dep.residuals.iter().copied().fold(0.0, f64::max), 1)
        ),
        Some(l) => format!(
            "The exact lock sample (t = {} s, {}°) cannot be solved: at 80° the deployment freedom is lost (dead centre). The closest solvable instant is t = {} s at {}° ({}° short); the statistics run over the samples up to t = {} s.",
            sig(l.failed_t, 5),
            sig(l.failed_scissor_deg, 6),
            sig(l.t, 9),
            sig(l.scissor_deg, 9),
            sci(l.gap_deg, 2),
            sig(last_t, 5)
        ),
    };
    let lock_failure = dep.failure.clone().unwrap_or_default();

    // --- mobility views
    let loops: Vec<LoopView> = unit_topology
        .loops
        .iter()
        .enumerate()
        .map(|(i, l)| LoopView {
            number: i + 1,
            roman: roman(i).to_string(),
            chord: data.unit.joints[l.chord].id.clone(),
            base: data.unit.bodies[l.base].clone(),
            size: l.terms.len(),
            branches: closure.loop_branches_mathml(i),
        })
        .collect();
    let opt_sci = |x: Option<f64>| x.map_or("none".to_string(), |v| sci(v, 3));
    let mobility_view = DataTable {
        caption:
            "Mobility from the rank of the loop-closure screw matrix (relative SVD tolerance 1e-9)"
                .into(),
        head: vec![
            cell("mechanism"),
            cell("file"),
            num("bodies"),
            num("freedoms"),
            num("loops"),
            num("rank"),
            num("mobility"),
            num("redundant"),
            num("smallest kept σ"),
            num("largest dropped σ"),
        ],
        rows: mobility
            .iter()
            .map(|m| {
                vec![
                    cell(m.mechanism.replace("phi", "φ").replace(" deg", "°")),
                    classed(m.file.clone(), "mono"),
                    num(m.bodies.to_string()),
                    num(m.freedoms.to_string()),
                    num(m.loops.to_string()),
                    num(m.rank.to_string()),
                    classed(m.mobility.to_string(), "num strong"),
                    num(m.redundant_constraints.to_string()),
                    num(opt_sci(m.smallest_kept_sigma)),
                    num(opt_sci(m.largest_dropped_sigma)),
                ]
            })
            .collect(),
    };
    let lock_rows: Vec<String> = mobility
        .iter()
        .filter(|m| (m.phi_deg - 40.0).abs() < 1e-9)
        .map(|m| {
            format!(
                "{}: mobility {} (rank {} of {})",
                m.mechanism.replace("phi", "φ").replace(" deg", "°"),
                m.mobility,
                m.rank,
                m.freedoms
            )
        })
        .collect();
    let lock_mobility = format!(
        "At the 80° lock (φ = 40°) the chords are straight: {}. Free, the knees flutter at the dead centre and the deployment freedom is gone; latched (the paper's horizontal links fixing the stretched length), the unit and the rings are rigid, which is what a deployed antenna must be.",
        lock_rows.join("; ")
    );
    let eq9_text = format!(
        "A revolute about ω = (0, 1, 0) through r = (x, 0, z) has the moment v = r × ω = (−z, 0, x); eq. 9 writes (L cos(θ/2), 0, n + L sin(θ/2)) = (+z, 0, x), which is neither r × ω nor ω × r = (z, 0, −x). The engine's screw ({}) is r × ω. The sign of one component does not change the rank, so the mobility stands.",
        eq9.joint
    );

    // --- Table 6
    let stats_tables = stats_tables(stats);
    let (table6_head, table6, table6_counts) = table6_view(&rows);

    // --- adjacent units
    // The printed numbers are the audit's `paper` column (papers/tsdam/paper.toml, sec8.*).
    let paper_mse = [
        "sec8.mse_velocity",
        "sec8.rmse_velocity",
        "sec8.mse_acceleration",
        "sec8.rmse_acceleration",
    ]
    .map(|id| by_id(id).map_or_else(|| "—".to_string(), |r| r.paper.clone()));
    let names = [
        "MSE of |v| ((m/s)²)",
        "RMSE of |v| (m/s)",
        "MSE of |a| ((m/s²)²)",
        "RMSE of |a| (m/s²)",
    ];
    let ring_v = [
        adjacent_ring.mse_velocity,
        adjacent_ring.rmse_velocity,
        adjacent_ring.mse_acceleration,
        adjacent_ring.rmse_acceleration,
    ];
    let unit_v = [
        adjacent_unit.mse_velocity,
        adjacent_unit.rmse_velocity,
        adjacent_unit.mse_acceleration,
        adjacent_unit.rmse_acceleration,
    ];
    let mse = DataTable {
        caption: "Sec. 8.2 — unit 1 vs unit 2: mean squared error and its root over every node and sample".into(),
        head: vec![
            cell("quantity"),
            num("paper (units unstated)"),
            num("ours, ring frame"),
            num("ours, unit frame"),
        ],
        rows: (0..4)
            .map(|i| {
                vec![
                    cell(names[i]),
                    num(paper_mse[i].clone()),
                    num(sci(ring_v[i], 2)),
                    num(sci(unit_v[i], 2)),
                ]
            })
            .collect(),
    };
    let mse_text = vec![
        adjacent_ring.description.clone(),
        adjacent_unit.description.clone(),
    ];
    let adjacent_table = adjacent_table(stats);

    // --- audit and FEA
    let audit_groups_all = audit_groups(&rows, None, 24);
    let geometry_audit = audit_groups(
        &rows,
        Some(&["table1", "eq1", "eq2", "eq3", "eq4", "eq5", "eq6"]),
        0,
    );
    let mobility_audit = audit_groups(&rows, Some(&["sec6", "eq9"]), 0);
    let fea_groups = audit_groups(&rows, Some(&["table4", "table5"]), 0);
    let fea_contradictions: Vec<String> = rows
        .iter()
        .filter(|r| {
            r.verdict == AuditVerdict::Inconsistent
                && (r.source == "table4"
                    || r.source == "table5"
                    || r.quantity.contains("deformation")
                    || r.quantity.contains("mass"))
        })
        .map(|r| format!("{} — {}", r.id, r.reason))
        .collect();

    let badges = vec![
        Badge {
            verdict: "reproduced".into(),
            class: "v-reproduced".into(),
            count: n_rep,
            what: "ours agrees within the tolerance the reason states".into(),
        },
        Badge {
            verdict: "inconsistent".into(),
            class: "v-inconsistent".into(),
            count: n_inc,
            what: "contradicts itself, another number of the paper, or the kinematics".into(),
        },
        Badge {
            verdict: "not-reproducible".into(),
            class: "v-not-reproducible".into(),
            count: n_nr,
            what: "needs the FEA model or inputs the paper does not give".into(),
        },
    ];
    let lead = format!(
        "Aamir et al., “Innovative Modular Design and Kinematic Approach based on Screw Theory for Triple Scissors Links Deployable Space Antenna Mechanism”, recomputed with screwkit: the unit and the {}-unit hub ring built from the paper's inputs (height 5.09 m, scissor 80°, chord angle 50°), their mobility from the rank of the loop-closure screws, and the {} s deployment solved at {} samples with node velocities and accelerations in two frames. {} numbers and claims of the paper are audited below.",
        dep.units,
        sig(spec.duration, 4),
        dep.times.len(),
        rows.len()
    );

    link("index.html", "this page");
    link(
        "audit.csv",
        "the audit: one row per number or claim of the paper (id, source, quantity, paper, ours, unit, verdict, reason)",
    );
    link(
        "node-stats.csv",
        "max/min/time-average of |v|, |ω|, |a|, |α| per node, per unit, in the unit and ring frames (SI)",
    );
    link(
        "deployment.csv",
        "the deployment per sample: scissor angle, its rate and acceleration, the measured angle, the closure residual; node positions of unit 1 and the magnitudes of units 1 and 2 in both frames (SI)",
    );
    link(
        "dynamics.csv",
        "the deployment dynamics per stroke and sample (ours): time, fraction, scissor angle, input value and rate, drive torque in space and in 1 g, kinetic and potential energy, power and the drive's work (SI)",
    );
    link(
        "knee-speed.csv",
        "the knees' closed-form angular speed and acceleration under the quintic and the constant-rate drives",
    );
    link(
        "deployment-states.svg",
        "Fig. 7 analogue: ring and unit at stowed, 26 s and deployed",
    );
    link(
        "deployment-animated.svg",
        "the animated deployment cycle (SMIL)",
    );
    if view.is_some() {
        link("view.js", "the 3D view's renderer");
        link(
            "view-data.js",
            "the 3D view's frames: every bar's ends at every other sample of the deployment, ring frame",
        );
    }
    for f in drive_figures
        .iter()
        .chain(&time_figures)
        .chain(&bar_figures)
        .chain(&adjacent_figures)
        .chain(&dynamics.figures)
        .chain(&structure.figures)
    {
        link(&f.src, &f.alt);
    }

    let sections = vec![
        SectionLink::new("summary", "Summary"),
        SectionLink::new("geometry", "Geometry"),
        SectionLink::new("deployment", "Deployment"),
        SectionLink::new("mobility", "Mobility"),
        SectionLink::new("kinematics", "Kinematics"),
        SectionLink::new("adjacent", "Adjacent units"),
        SectionLink::new("dynamics", "Dynamics (ours)"),
        SectionLink::new("audit", "Audit"),
        SectionLink::new("fea", "Structure (Tables 4–5)"),
        SectionLink::new("files", "Files and method"),
    ];
    let page = Page {
        version: env!("CARGO_PKG_VERSION").to_string(),
        kind: "screwkit paper reproduction".into(),
        title: "TSDAM — triple scissors links deployable antenna mechanism".into(),
        subtitle: "Aamir, Sattar, Junejo, Abbasi: geometry, deployment, screw-theory mobility and kinematics, recomputed and audited".into(),
        sections,
        badges,
        audit_total: rows.len(),
        conclusions: outcome_report.conclusions.clone(),
        lead,
        files: links,
        ring_units: dep.units,
        samples: dep.times.len(),
        geometry_audit,
        table2: table2_view,
        table2_formulas: table2_formulas_view,
        table2_none: t2_none,
        states_figure,
        animation_figure,
        view,
        table3,
        choices,
        drive_figures,
        lock_text,
        lock_failure,
        loops,
        mobility: mobility_view,
        lock_mobility,
        eq9_text,
        mobility_audit,
        time_figures,
        bar_figures,
        stats_tables,
        table6_head,
        table6,
        table6_counts,
        adjacent_figures,
        mse,
        mse_text,
        adjacent_table,
        dynamics,
        audit_groups: audit_groups_all,
        fea_groups,
        fea_contradictions,
        structure,
    };
    progress("rendering the page");
    let tera = engine(&[TEMPLATE])?;
    files.insert("index.html", render(&tera, "tsdam.html", &page)?);
    let summary = TsdamSummary {
        index: PathBuf::from("index.html"),
        files: files.len(),
        audit_rows: rows.len(),
        reproduced: n_rep,
        inconsistent: n_inc,
        not_reproducible: n_nr,
        deployment_failure: dep.failure.clone(),
    };
    Ok((files, summary))
}

fn split_choices(text: &str) -> Vec<Choice> {
    let heads = [
        "Drive:",
        "Input:",
        "Lock:",
        "Knee angular speed",
        "Cycle:",
        "Intermediate state:",
        "Frames:",
        "Angular speed at a node:",
    ];
    let mut cuts: Vec<(usize, &str)> = heads
        .iter()
        .filter_map(|h| text.find(h).map(|i| (i, *h)))
        .collect();
    cuts.sort();
    if cuts.is_empty() {
        return vec![Choice {
            head: String::new(),
            text: text.to_string(),
        }];
    }
    let mut out = Vec::new();
    for (k, &(i, h)) in cuts.iter().enumerate() {
        let end = cuts.get(k + 1).map_or(text.len(), |c| c.0);
        let body = text[i + h.len()..end].trim();
        out.push(Choice {
            head: h.trim_end_matches(':').to_string(),
            text: pretty(body),
        });
    }
    out
}

/// The ASCII notation of [`DEPLOYMENT_CHOICES`] in the page's notation.
fn pretty(text: &str) -> String {
    let mut t = text.to_string();
    for (a, b) in [
        ("10t^3-15t^4+6t^5", "10τ³ − 15τ⁴ + 6τ⁵"),
        ("phidot", "φ̇"),
        ("40deg-phi", "40° − φ"),
        ("40deg+phi", "40° + φ"),
        ("2phi", "2φ"),
        ("phi", "φ"),
        (" deg", "°"),
        ("sqrt", "√"),
        ("->", "→"),
        ("2x53", "2 × 53"),
        ("T-t", "T − t"),
        ("50° - 2φ", "50° − 2φ"),
    ] {
        t = t.replace(a, b);
    }
    t
}

// ------------------------------------------------------------------ CSV

fn deployment_csv(dep: &Deployment) -> String {
    let mut head = vec![
        "t".to_string(),
        "scissor_deg".into(),
        "scissor_rate_deg_s".into(),
        "scissor_accel_deg_s2".into(),
        "measured_scissor_deg".into(),
        "closure_residual".into(),
    ];
    // One list in header order: (frame, node index, whether it is the position group). Rows
    // are written from the same list, so a cell always sits under its own header.
    let mut cols: Vec<(Frame, usize, bool)> = Vec::new();
    for frame in [Frame::Unit, Frame::Ring] {
        if dep.frame(frame).is_none() {
            continue;
        }
        for node in STAT_NODES {
            if let Some(i) = dep.node_index(1, node) {
                for c in ["x", "y", "z"] {
                    head.push(format!("{frame}:{}#1:{c}", node.name()));
                }
                cols.push((frame, i, true));
            }
        }
        for u in [1usize, 2] {
            for node in STAT_NODES {
                if let Some(i) = dep.node_index(u, node) {
                    for q in ["v", "w", "a", "e"] {
                        head.push(format!("{frame}:{}#{u}:{q}", node.name()));
                    }
                    cols.push((frame, i, false));
                }
            }
        }
    }
    let mut out = head.join(",");
    out.push('\n');
    for s in 0..dep.times.len() {
        let mut row = vec![
            fixed(dep.times[s], 6),
            sci(dep.scissor_deg[s], 10),
            sci(dep.scissor_rate[s], 10),
            sci(dep.scissor_accel[s], 10),
            sci(dep.measured_scissor_deg[s], 10),
            sci(dep.residuals[s], 2),
        ];
        for &(frame, i, position) in &cols {
            let Some(data) = dep.frame(frame) else {
                continue;
            };
            if position {
                for c in 0..3 {
                    row.push(sci(data[s][i].position[c], 7));
                }
            } else {
                for q in ["v", "w", "a", "e"] {
                    row.push(sci(magnitude(&data[s][i], q), 7));
                }
            }
        }
        out.push_str(&row.join(","));
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn choices_split_at_their_headings() {
        let c = split_choices(DEPLOYMENT_CHOICES);
        assert!(c.len() >= 6, "{}", c.len());
        assert_eq!(c[0].head, "Drive");
        assert!(c.iter().all(|x| !x.text.is_empty()));
    }

    #[test]
    fn nice_axes() {
        assert_eq!(nice_axis(360.0), (100.0, 400.0));
        assert_eq!(nice_axis(0.0), (0.2, 1.0));
        let (s, t) = nice_axis(0.0123);
        assert!(t >= 0.0123 && s > 0.0);
    }
}
