//! The generic report's "Motion branches" section on A02 laid flat (graphs/n-four-bar.toml,
//! `--param theta=0`), against the hand count of the file's header: N cells have 3N + 1
//! freedoms, first-order mobility N + 1, finite mobility 1 and N + 1 branches; branch j (cranks
//! 0 … j − 1 flat, cranks j … N turning) is rank deficient along it for j ≥ 2. Branches are
//! numbered by the first freedom that moves, in file order (O0, P0, O#1, Q#1, O#2, …): branch j
//! is number j + 1.

use screwkit_graph::{ParamOverride, Source, load};
use screwkit_kinematics::{BranchStudy, ReferenceStudy, StudyOptions};
use screwkit_report::generic_report;
use screwkit_test_support::read_graph;

#[test]
fn a02_flat_has_its_branch_table_and_names() {
    let source = Source::new("graphs/n-four-bar.toml", read_graph("n-four-bar.toml"));
    let flat = vec![ParamOverride::parse("theta=0").unwrap()];
    let m = load(&source, &flat).unwrap();
    let mut study = ReferenceStudy::compute(&m, &StudyOptions::default()).unwrap();
    study.branches = BranchStudy::compute(&source, &flat).unwrap();
    let files = generic_report(&m, &study).unwrap();
    let html = String::from_utf8(files.get("index.html").unwrap().to_vec()).unwrap();
    assert!(html.contains(r#"<section id="branches">"#));
    let num = |x: usize| format!(r#"<td class="num">{x}</td>"#);
    for n in 1..=6 {
        let row = format!(
            "<tr>{}{}{}{}{}<td>singular</td>",
            num(n),
            num(3 * n + 1),
            num(n + 1),
            num(1),
            num(n + 1)
        );
        assert!(html.contains(&row), "N = {n}: no row {row}");
    }
    // N = 2: the cranks are O0, O#1, O#2 (the ground pivots).
    for name in [
        "branch 1: O0, O#1, O#2 turn",
        "branch 2: O#1, O#2 turn; O0 stay",
        "branch 3 (rank deficient along it): O#2 turn; O0, O#1 stay",
    ] {
        assert!(html.contains(name), "no `{name}`");
    }
}

#[test]
fn a02_vertical_has_no_singular_row() {
    let source = Source::new("graphs/n-four-bar.toml", read_graph("n-four-bar.toml"));
    let study = BranchStudy::compute(&source, &[]).unwrap().unwrap();
    assert_eq!(study.param, "n");
    // Squares: rank 3N, mobility 1, one motion, regular (header).
    for (i, r) in study.rows.iter().enumerate() {
        assert_eq!(
            (
                r.count,
                r.first_order,
                r.finite,
                r.branches.len(),
                r.singular
            ),
            (i + 1, 1, 1, 1, false)
        );
    }
}
