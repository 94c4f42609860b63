//! The audit's rows: well-formed, CSV round-trips, and known verdicts. Node statistics are a
//! fixture (a constant-rate deployment in the closed form), not the deployment module's.

use screwkit_deployable::Node;
use screwkit_deployable::audit::{
    AUDIT_CSV_HEADER, AuditInputs, AuditRow, DeploymentFacts, Verdict, audit, audit_csv,
    eq9_from_unit_file, node_bar_rotation, node_path_length, verdict_counts,
};
use screwkit_deployable::geometry::{self, mobility_rows, paper_equations, table2_ours};
use screwkit_deployable::stats::{AdjacentUnits, Frame, NodeStat, Stat};
use std::collections::BTreeSet;
use std::sync::OnceLock;

const T: f64 = 53.0;

/// Constant φ̇ over 53 s: average speed = path / T, angular speed Δφ / T (lattice bars).
fn fixture_stats() -> Vec<NodeStat> {
    let mut out = Vec::new();
    for unit in [1, 2] {
        for node in Node::ALL {
            let v = node_path_length(node) / T;
            let w = node_bar_rotation(node) / T;
            let st = |x: f64| Stat {
                max: 1.2 * x,
                min: 0.8 * x,
                avg: x,
            };
            out.push(NodeStat {
                frame: Frame::Unit,
                unit,
                node: node.name().to_string(),
                v: st(v),
                w: st(w),
                a: st(1e-4),
                e: st(1e-5),
            });
        }
    }
    out
}

fn rows() -> &'static Vec<AuditRow> {
    static ROWS: OnceLock<Vec<AuditRow>> = OnceLock::new();
    ROWS.get_or_init(|| {
        let dir = geometry::default_graphs_dir();
        let inputs = AuditInputs {
            equations: paper_equations(),
            table2: table2_ours().unwrap(),
            mobility: mobility_rows(&dir).unwrap(),
            node_stats: fixture_stats(),
            adjacent: AdjacentUnits {
                mse_velocity: 0.0,
                rmse_velocity: 0.0,
                mse_acceleration: 0.0,
                rmse_acceleration: 0.0,
                description: "fixture".into(),
            },
            deployment: DeploymentFacts {
                duration: T,
                cycle: "fixture: constant rate, stowed to deployed".into(),
                intermediate_scissor_deg_at_26s: 45.0,
            },
            eq9: eq9_from_unit_file(&dir).unwrap(),
        };
        audit(&inputs)
    })
}

fn verdict(id: &str) -> Verdict {
    rows()
        .iter()
        .find(|r| r.id == id)
        .unwrap_or_else(|| panic!("no row {id}"))
        .verdict
}

/// A minimal RFC-4180 reader: fields, quotes, doubled quotes, newlines inside quotes.
fn parse_csv(text: &str) -> Vec<Vec<String>> {
    let mut records = Vec::new();
    let mut record = Vec::new();
    let mut field = String::new();
    let mut quoted = false;
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        if quoted {
            if c == '"' {
                if chars.peek() == Some(&'"') {
                    field.push('"');
                    chars.next();
                } else {
                    quoted = false;
                }
            } else {
                field.push(c);
            }
        } else {
            match c {
                '"' => quoted = true,
                ',' => record.push(std::mem::take(&mut field)),
                '\n' => {
                    record.push(std::mem::take(&mut field));
                    records.push(std::mem::take(&mut record));
                }
                _ => field.push(c),
            }
        }
    }
    assert!(!quoted, "unterminated quote");
    if !field.is_empty() || !record.is_empty() {
        record.push(field);
        records.push(record);
    }
    records
}

#[test]
fn rows_are_well_formed() {
    let rows = rows();
    let mut ids = BTreeSet::new();
    for r in rows {
        assert!(!r.reason.trim().is_empty(), "{}: empty reason", r.id);
        assert_eq!(r.id, r.id.to_lowercase(), "{}", r.id);
        assert!(ids.insert(r.id.clone()), "duplicate id {}", r.id);
        let parts: Vec<&str> = r.id.split('.').collect();
        assert!(parts.len() >= 2, "{}", r.id);
        assert_eq!(parts[0], r.source, "{}", r.id);
        assert!(parts.iter().all(|p| !p.is_empty()), "{}", r.id);
        assert!(r.id.contains(&r.quantity.to_lowercase()), "{}", r.id);
        assert!(
            ["reproduced", "inconsistent", "not-reproducible"]
                .contains(&r.verdict.to_string().as_str())
        );
        assert!(!r.paper.is_empty() && !r.ours.is_empty() && !r.unit.is_empty());
    }
    for source in [
        "abstract",
        "conclusion",
        "table1",
        "table2",
        "table3",
        "table4",
        "table5",
        "table6",
        "eq1",
        "eq2",
        "eq3",
        "eq4",
        "eq5",
        "eq6",
        "eq9",
        "sec8",
    ] {
        assert!(rows.iter().any(|r| r.source == source), "no {source} rows");
    }
    // One row per number: 14 in Table 1, 30 in Table 2, 18 in Table 4, 288 in Table 6.
    let count = |s: &str| rows.iter().filter(|r| r.source == s).count();
    assert_eq!(count("table1"), 14);
    assert_eq!(count("table2"), 30);
    assert_eq!(count("table4"), 18);
    assert_eq!(
        rows.iter()
            .filter(|r| r.source == "table6" && r.quantity != "text")
            .count(),
        288
    );
}

#[test]
fn csv_header_is_exact_and_round_trips() {
    let rows = rows();
    let csv = audit_csv(rows);
    assert_eq!(csv.lines().next(), Some(AUDIT_CSV_HEADER));
    assert_eq!(
        AUDIT_CSV_HEADER,
        "id,source,quantity,paper,ours,unit,verdict,reason"
    );
    let records = parse_csv(&csv);
    assert_eq!(records.len(), rows.len() + 1);
    for (rec, r) in records[1..].iter().zip(rows) {
        assert_eq!(rec.len(), 8, "{}", r.id);
        let want = [
            r.id.clone(),
            r.source.clone(),
            r.quantity.clone(),
            r.paper.clone(),
            r.ours.clone(),
            r.unit.clone(),
            r.verdict.to_string(),
            r.reason.clone(),
        ];
        assert_eq!(rec.as_slice(), want.as_slice());
    }
    // Quoting itself.
    let tricky = AuditRow {
        id: "x.y".into(),
        source: "x".into(),
        quantity: "y".into(),
        paper: "a, \"b\"\nc".into(),
        ours: "-".into(),
        unit: "-".into(),
        verdict: Verdict::Reproduced,
        reason: "r".into(),
    };
    let back = parse_csv(&audit_csv(std::slice::from_ref(&tricky)));
    assert_eq!(back[1][3], tricky.paper);
}

#[test]
fn known_verdicts() {
    use Verdict::*;
    for i in 1..=14 {
        assert_eq!(verdict(&format!("table1.l{i}")), Reproduced);
    }
    assert_eq!(verdict("abstract.storage_ratio"), Inconsistent);
    assert_eq!(verdict("conclusion.storage_ratio"), Inconsistent);
    assert_eq!(verdict("abstract.dof"), Reproduced);
    assert_eq!(verdict("sec6.loops"), Reproduced);
    for r in rows().iter().filter(|r| r.source == "table4") {
        assert_eq!(r.verdict, NotReproducible, "{}", r.id);
    }
    assert_eq!(verdict("table5.deformation_entire.12"), Inconsistent);
    assert_eq!(verdict("eq2.l1"), Reproduced);
    assert_eq!(verdict("eq3.l7"), Inconsistent);
    assert_eq!(verdict("eq4.l11"), Inconsistent);
    assert_eq!(verdict("eq5.theta1"), Reproduced);
    assert_eq!(verdict("eq9.moment_x"), Inconsistent);
    assert_eq!(verdict("eq9.moment_z"), Reproduced);
    assert_eq!(verdict("eq9.direction"), Reproduced);
    assert_eq!(verdict("table2.stretched_length.18"), Reproduced);
    assert_eq!(verdict("table2.stretched_length.12"), Inconsistent);
    assert_eq!(verdict("table2.storage_ratio_diameter.24"), Inconsistent);
    assert_eq!(verdict("table2.stowed_height.12"), Inconsistent);
    assert_eq!(verdict("table6.b.e_avg.unit1"), Inconsistent);
    // With the fixture's constant-rate stats the averages are path/T: the paper's are not.
    assert_eq!(verdict("table6.a.v_avg.unit1"), Inconsistent);
    assert_eq!(verdict("table6.a.w_avg.unit1"), Inconsistent);
    assert_eq!(verdict("sec8.mse_velocity"), Inconsistent);
    assert_eq!(verdict("sec8.rmse_velocity.sqrt_mse"), Reproduced);
    assert_eq!(verdict("table6.text.b_velocity"), Inconsistent);
}

#[test]
fn eq9_engine_screw_is_r_cross_omega() {
    let c = eq9_from_unit_file(&geometry::default_graphs_dir()).unwrap();
    let [x, y, z] = c.r;
    assert!(y.abs() < 1e-15 && x > 0.0 && z > 0.0);
    let want = [0.0, 1.0, 0.0, -z, 0.0, x];
    for (g, w) in c.screw.iter().zip(want) {
        assert!((g - w).abs() < 1e-12, "{:?} vs {want:?}", c.screw);
    }
}

#[test]
fn path_lengths_and_bar_turns_by_hand() {
    // stowed φ = 6.27° to the lock φ = 40°. node_path_length sums 20 000 chords, whose relative
    // shortfall on a smooth path is about Δφ²/(24·20 000²) ≈ 4e-11: checked to 1e-9.
    let a = 5.09 / 50f64.to_radians().sin() / 2.0;
    let (p0, p1) = (6.27f64.to_radians(), 40f64.to_radians());
    let dphi = p1 - p0;
    let rel = |got: f64, want: f64, what: &str| {
        assert!((got - want).abs() <= 1e-9 * want, "{what}: {got} vs {want}");
    };
    // Corner A circles O at radius a: path a·Δφ.
    rel(node_path_length(Node::A), a * dphi, "A");
    // Quarter point M at lattice (0, 1), radius a/2.
    rel(node_path_length(Node::M), a / 2.0 * dphi, "M");
    assert!(node_path_length(Node::O) < 1e-15);
    // Edge node E at lattice (−1, 2): (x, z) = (a/2)(−3 sin φ, cos φ), speed
    // (a/2)√(9 cos²φ + sin²φ) per radian; integrated by Simpson's rule (1000 panels, error
    // ~1e-14 relative).
    let speed = |phi: f64| a / 2.0 * (9.0 * phi.cos().powi(2) + phi.sin().powi(2)).sqrt();
    let n = 1000;
    let h = dphi / n as f64;
    let simpson: f64 = (0..=n)
        .map(|i| {
            let w = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            w * speed(p0 + i as f64 * h)
        })
        .sum::<f64>()
        * h
        / 3.0;
    rel(node_path_length(Node::E), simpson, "E");
    // Lattice bars turn by Δφ; the knee half L3 (node B) from its stowed angle above the chord
    // line, cos β = sin φ / sin 40° (eqs. 1–2), to 0 at the lock.
    rel(node_bar_rotation(Node::A), dphi, "bar of A");
    let beta_stowed = (p0.sin() / p1.sin()).acos();
    rel(node_bar_rotation(Node::B), beta_stowed, "knee L3");
    rel(node_bar_rotation(Node::H), beta_stowed, "knee L5");
}

#[test]
fn verdict_counts_add_up_to_the_rows() {
    use Verdict::*;
    let rows = rows();
    let (r, i, n) = verdict_counts(rows);
    let count = |v: Verdict| rows.iter().filter(|row| row.verdict == v).count();
    assert_eq!(
        (r, i, n),
        (
            count(Reproduced),
            count(Inconsistent),
            count(NotReproducible)
        )
    );
    assert_eq!(r + i + n, rows.len());
    // Table 4's 18 rows are not reproducible (no FEA here), so at least those.
    assert!(n >= 18 && r > 0 && i > 0, "{r} {i} {n}");
}
