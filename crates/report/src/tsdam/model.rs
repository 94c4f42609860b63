//! The TSDAM page's model: the rows, cells and groups the template shows, and the helpers
//! that name and group the audit's rows.

use super::*;

// ------------------------------------------------------------------ page model

#[derive(Serialize, Clone)]
pub(super) struct Cell {
    pub(super) t: String,
    pub(super) c: String,
}

pub(super) fn cell(t: impl Into<String>) -> Cell {
    Cell {
        t: t.into(),
        c: String::new(),
    }
}

pub(super) fn num(t: impl Into<String>) -> Cell {
    Cell {
        t: t.into(),
        c: "num".into(),
    }
}

pub(super) fn classed(t: impl Into<String>, c: &str) -> Cell {
    Cell {
        t: t.into(),
        c: c.into(),
    }
}

/// A plain table: header cells, then rows of cells (`c` is the cell's CSS class).
#[derive(Serialize)]
pub(super) struct DataTable {
    pub(super) caption: String,
    pub(super) head: Vec<Cell>,
    pub(super) rows: Vec<Vec<Cell>>,
}

#[derive(Serialize)]
pub(super) struct Badge {
    pub(super) verdict: String,
    pub(super) class: String,
    pub(super) count: usize,
    pub(super) what: String,
}

#[derive(Serialize)]
pub(super) struct AuditRowView {
    pub(super) id: String,
    pub(super) quantity: String,
    pub(super) paper: String,
    pub(super) ours: String,
    pub(super) unit: String,
    pub(super) verdict: String,
    pub(super) class: String,
    pub(super) reason: String,
}

#[derive(Serialize)]
pub(super) struct AuditGroup {
    pub(super) source: String,
    pub(super) title: String,
    pub(super) open: bool,
    pub(super) counts: String,
    pub(super) rows: Vec<AuditRowView>,
}

#[derive(Serialize)]
pub(super) struct LoopView {
    pub(super) number: usize,
    pub(super) roman: String,
    pub(super) chord: String,
    pub(super) base: String,
    pub(super) size: usize,
    pub(super) branches: String,
}

#[derive(Serialize)]
pub(super) struct T6Cell {
    pub(super) paper: String,
    pub(super) ours: String,
    pub(super) dev: String,
    pub(super) class: String,
}

#[derive(Serialize)]
pub(super) struct T6Row {
    pub(super) node: String,
    pub(super) unit: usize,
    pub(super) first: bool,
    pub(super) cells: Vec<T6Cell>,
}

#[derive(Serialize)]
pub(super) struct FileLink {
    pub(super) name: String,
    pub(super) what: String,
}

#[derive(Serialize)]
pub(super) struct Choice {
    pub(super) head: String,
    pub(super) text: String,
}

#[derive(Serialize)]
pub(super) struct Page {
    pub(super) version: String,
    pub(super) kind: String,
    pub(super) title: String,
    pub(super) subtitle: String,
    pub(super) sections: Vec<SectionLink>,
    pub(super) badges: Vec<Badge>,
    pub(super) audit_total: usize,
    /// The paper's conclusions and the claims they rest on (from the paper file).
    pub(super) conclusions: Vec<screwkit_validate::audit::ConclusionRow>,
    pub(super) lead: String,
    pub(super) files: Vec<FileLink>,
    pub(super) ring_units: usize,
    pub(super) samples: usize,
    // geometry
    pub(super) geometry_audit: Vec<AuditGroup>,
    pub(super) table2: DataTable,
    pub(super) table2_formulas: DataTable,
    pub(super) table2_none: Vec<String>,
    // deployment
    pub(super) states_figure: Figure,
    pub(super) animation_figure: Figure,
    pub(super) view: Option<crate::view::ViewSection>,
    pub(super) table3: DataTable,
    pub(super) choices: Vec<Choice>,
    pub(super) drive_figures: Vec<Figure>,
    pub(super) lock_text: String,
    pub(super) lock_failure: String,
    // mobility
    pub(super) loops: Vec<LoopView>,
    pub(super) mobility: DataTable,
    pub(super) lock_mobility: String,
    pub(super) eq9_text: String,
    pub(super) mobility_audit: Vec<AuditGroup>,
    // kinematics
    pub(super) time_figures: Vec<Figure>,
    pub(super) bar_figures: Vec<Figure>,
    pub(super) stats_tables: Vec<DataTable>,
    pub(super) table6_head: Vec<String>,
    pub(super) table6: Vec<T6Row>,
    pub(super) table6_counts: String,
    // adjacent
    pub(super) adjacent_figures: Vec<Figure>,
    pub(super) mse: DataTable,
    pub(super) mse_text: Vec<String>,
    pub(super) adjacent_table: DataTable,
    // audit
    pub(super) audit_groups: Vec<AuditGroup>,
    // fea
    pub(super) fea_groups: Vec<AuditGroup>,
    pub(super) fea_contradictions: Vec<String>,
    pub(super) dynamics: DynamicsView,
    pub(super) structure: StructureView,
}

// ------------------------------------------------------------------ helpers

pub(super) fn verdict_class(v: AuditVerdict) -> &'static str {
    match v {
        AuditVerdict::Reproduced => "v-reproduced",
        AuditVerdict::Inconsistent => "v-inconsistent",
        AuditVerdict::NotReproducible => "v-not-reproducible",
    }
}

pub(super) fn source_title(source: &str) -> String {
    let t = match source {
        "abstract" => "Abstract",
        "conclusion" => "Conclusion",
        "text" => "Text (claims in the prose)",
        "table1" => "Table 1 — link lengths",
        "table2" => "Table 2 — ring dimensions and storage ratios",
        "table3" => "Table 3 — deployment times",
        "table4" => "Table 4 — mesh convergence (FEA)",
        "table5" => "Table 5 — deformation (FEA)",
        "table6" => "Table 6 — node kinematics of two adjacent units",
        "sec4" => "Sec. 4 — geometry text",
        "sec6" => "Sec. 6 — mobility",
        "sec8" => "Sec. 8 — virtual experiments",
        "eq9" => "Eq. 9 — the scissor pin's screw",
        other => {
            if let Some(k) = other.strip_prefix("eq") {
                return format!("Eq. {k}");
            }
            other
        }
    };
    t.to_string()
}

pub(super) fn counts_text(rows: &[&AuditRow]) -> String {
    let c = |v| rows.iter().filter(|r| r.verdict == v).count();
    let parts: Vec<String> = [
        (AuditVerdict::Reproduced, "reproduced"),
        (AuditVerdict::Inconsistent, "inconsistent"),
        (AuditVerdict::NotReproducible, "not-reproducible"),
    ]
    .iter()
    .filter(|(v, _)| c(*v) > 0)
    .map(|(v, w)| format!("{} {w}", c(*v)))
    .collect();
    format!(
        "{} row{}: {}",
        rows.len(),
        if rows.len() == 1 { "" } else { "s" },
        parts.join(", ")
    )
}

/// The audit rows grouped by source in the order the audit gives them; groups of at most
/// `open_max` rows start open.
pub(super) fn audit_groups(
    rows: &[AuditRow],
    sources: Option<&[&str]>,
    open_max: usize,
) -> Vec<AuditGroup> {
    let mut order: Vec<&str> = Vec::new();
    for r in rows {
        if !order.contains(&r.source.as_str()) {
            order.push(&r.source);
        }
    }
    order
        .into_iter()
        .filter(|s| sources.is_none_or(|list| list.contains(s)))
        .map(|s| {
            let group: Vec<&AuditRow> = rows.iter().filter(|r| r.source == s).collect();
            AuditGroup {
                source: s.to_string(),
                title: source_title(s),
                open: group.len() <= open_max,
                counts: counts_text(&group),
                rows: group
                    .iter()
                    .map(|r| AuditRowView {
                        id: r.id.clone(),
                        quantity: r.quantity.replace('_', " "),
                        paper: r.paper.clone(),
                        ours: r.ours.clone(),
                        unit: r.unit.clone(),
                        verdict: r.verdict.to_string(),
                        class: verdict_class(r.verdict).to_string(),
                        reason: r.reason.clone(),
                    })
                    .collect(),
            }
        })
        .collect()
}

pub(super) fn roman(k: usize) -> &'static str {
    [
        "I", "II", "III", "IV", "V", "VI", "VII", "VIII", "IX", "X", "XI", "XII",
    ]
    .get(k)
    .copied()
    .unwrap_or("?")
}

pub(super) fn frame_name(f: Frame) -> &'static str {
    match f {
        Frame::Unit => "unit frame",
        Frame::Ring => "ring frame",
    }
}

/// The four magnitudes of a node's motion: (key, label, unit, factor from SI).
pub(super) const QUANTITIES: [(&str, &str, &str, f64); 4] = [
    ("v", "linear speed |v|", "mm/s", 1000.0),
    ("w", "angular speed |ω|", "rad/s", 1.0),
    ("a", "linear acceleration |a|", "mm/s²", 1000.0),
    ("e", "angular acceleration |α|", "rad/s²", 1.0),
];

pub(super) fn magnitude(k: &NodeKinematics, q: &str) -> f64 {
    match q {
        "v" => k.speed(),
        "w" => k.angular_speed(),
        "a" => k.acceleration_magnitude(),
        _ => k.angular_acceleration_magnitude(),
    }
}

pub(super) fn stat_of(s: &NodeStat, q: &str) -> screwkit_deployable::stats::Stat {
    match q {
        "v" => s.v,
        "w" => s.w,
        "a" => s.a,
        _ => s.e,
    }
}
