//! `screwkit validate` end to end: the classic-linkages paper, a planted wrong claim, a failed
//! check, a `needs`, and bad files (exit 2 at file:line:column; exit 1 naming the study).

use crate::common;

use common::{TempDir, read_csv, root, run};

const HEADER: [&str; 8] = [
    "id", "source", "quantity", "paper", "ours", "unit", "verdict", "reason",
];

/// The claim ids of a paper file in file order, read with a plain line scan (not the crate's
/// parser): the `id` line that follows each `[[claim]]`.
fn claim_ids(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut in_claim = false;
    for line in text.lines().map(str::trim) {
        if line.starts_with("[[") || line.starts_with('[') {
            in_claim = line == "[[claim]]";
        } else if in_claim && let Some(v) = line.strip_prefix("id = \"") {
            out.push(v.trim_end_matches('"').to_string());
            in_claim = false;
        }
    }
    out
}

fn classic_text() -> String {
    std::fs::read_to_string(root().join("papers/classic-linkages/paper.toml")).unwrap()
}

/// The classic paper in a temp dir, its graph paths made absolute, with `extra` appended.
fn planted(dir: &TempDir, extra: &str) -> String {
    let graphs = format!("{}/", root().join("graphs").display());
    let text = classic_text().replace("../../graphs/", &graphs);
    std::fs::create_dir_all(dir.join("p")).unwrap();
    dir.write("p/paper.toml", &format!("{text}\n{extra}"))
}

fn audit(dir: &TempDir, out: &str) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(dir.join(out).join("audit.csv")).expect("audit.csv written");
    read_csv(&text)
}

fn row<'a>(rows: &'a [Vec<String>], id: &str) -> &'a [String] {
    rows.iter()
        .find(|r| r[0] == id)
        .unwrap_or_else(|| panic!("no row `{id}`"))
}

#[test]
fn the_classic_linkages_paper_is_reproduced() {
    let dir = TempDir::new("classic");
    let r = run(&[
        "validate",
        "papers/classic-linkages",
        "--out",
        &dir.path("out"),
    ]);
    r.success();
    let rows = audit(&dir, "out");
    assert_eq!(rows[0], HEADER);
    let ids: Vec<&str> = rows[1..].iter().map(|r| r[0].as_str()).collect();
    let expected = claim_ids(&classic_text());
    assert!(expected.len() >= 20, "{expected:?}");
    assert_eq!(ids, expected, "rows in file order");
    // Every claim is a published result (Bennett 1903/1914, Delassus 1922, Bricard 1897/Baker
    // 1980, Sarrus 1853, Grashof 1883) or a closed form evaluated by hand: all must reproduce.
    for r in &rows[1..] {
        assert_eq!(r.len(), 8, "{r:?}");
        assert_eq!(r[6], "reproduced", "{r:?}");
    }
    let b = row(&rows, "bennett.mobility");
    assert_eq!(
        (b[3].as_str(), b[4].as_str(), b[5].as_str()),
        ("1", "1", "-")
    );
    assert_eq!(row(&rows, "bennett.tilted.mobility")[4], "0");
    assert_eq!(row(&rows, "generic4r.mobility")[4], "0");
    assert_eq!(row(&rows, "bennett.gruebler_kutzbach")[4], "-2");
    assert!(
        r.stdout.contains(&format!(
            "{} claims: {} reproduced",
            expected.len(),
            expected.len()
        )),
        "{}",
        r.stdout
    );
    let html = std::fs::read_to_string(dir.join("out/index.html")).unwrap();
    assert!(html.contains("Classical results on closed-loop linkages"));
    assert!(html.contains("class=\"reproduced\""));
    assert!(
        !html.contains("<script") && !html.contains("http"),
        "offline page"
    );
    // Deterministic: a second run writes the same bytes.
    run(&[
        "validate",
        "papers/classic-linkages",
        "--out",
        &dir.path("again"),
    ])
    .success();
    for f in ["audit.csv", "index.html"] {
        assert_eq!(
            std::fs::read(dir.join("out").join(f)).unwrap(),
            std::fs::read(dir.join("again").join(f)).unwrap(),
            "{f}"
        );
    }
}

#[test]
fn a_wrong_claim_a_failed_check_and_a_needs_get_their_verdicts() {
    let dir = TempDir::new("planted");
    let extra = r#"
[[claim]]
id = "planted.bennett.two"
source = "a misprint"
quantity = "degrees of freedom of Bennett's loop"
paper = "2"
unit = "-"
ours = "bennett.mobility"
tolerance = "exact"

[[claim]]
id = "planted.swing.other"
source = "another table"
quantity = "rocker swing"
paper = "65.3"
unit = "deg"
needs = "the table's rounding rule"

[[claim]]
id = "planted.needs"
source = "Fig. 9"
quantity = "coupler curve area"
paper = "12.5"
unit = "mm"
needs = "the coupler point's position"
note = "the figure has no scale"

[[check]]
id = "planted.swing.tables"
claims = ["grashof.crank_rocker.swing", "planted.swing.other"]
"#;
    let paper = planted(&dir, extra);
    run(&["validate", &dir.path("p"), "--out", &dir.path("out")]).success();
    let rows = audit(&dir, "out");
    let ids: Vec<&str> = rows[1..].iter().map(|r| r[0].as_str()).collect();
    assert_eq!(ids, claim_ids(&std::fs::read_to_string(&paper).unwrap()));
    let wrong = row(&rows, "planted.bennett.two");
    assert_eq!(wrong[6], "inconsistent", "{wrong:?}");
    assert!(
        wrong[7].starts_with("ours 1; printed 2; deviation -1"),
        "{wrong:?}"
    );
    // 65.17 ± 0.005 and 65.3 ± 0.05 deg share no value: both claims of the check fail, the one
    // that alone is reproduced included, each naming the check.
    for id in ["grashof.crank_rocker.swing", "planted.swing.other"] {
        let r = row(&rows, id);
        assert_eq!(r[6], "inconsistent", "{r:?}");
        assert!(
            r[7].contains("check `planted.swing.tables` failed"),
            "{r:?}"
        );
    }
    let n = row(&rows, "planted.needs");
    assert_eq!((n[4].as_str(), n[6].as_str()), ("-", "not-reproducible"));
    assert!(
        n[7].contains("not reproducible without the coupler point's position")
            && n[7].ends_with("the figure has no scale"),
        "{n:?}"
    );
    // The rest is untouched.
    assert_eq!(row(&rows, "bennett.mobility")[6], "reproduced");
}

#[test]
fn the_default_directory_is_reports_name() {
    let dir = TempDir::new("default");
    let paper = planted(&dir, "");
    let named = dir.join("classic-copy");
    std::fs::rename(dir.join("p"), &named).unwrap();
    let _ = paper;
    let cwd = dir.join("cwd");
    std::fs::create_dir_all(&cwd).unwrap();
    let out = common::screwkit()
        .current_dir(&cwd)
        .args(["validate", &named.display().to_string()])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(cwd.join("reports/classic-copy/audit.csv").is_file());
    assert!(cwd.join("reports/classic-copy/index.html").is_file());
}

/// The 1-based line and column of `needle` in `text`.
fn line_col(text: &str, needle: &str) -> (usize, usize) {
    let at = text.find(needle).unwrap_or_else(|| panic!("`{needle}`"));
    let before = &text[..at];
    (
        before.matches('\n').count() + 1,
        at - before.rfind('\n').map_or(0, |i| i + 1) + 1,
    )
}

#[test]
fn a_bad_file_exits_2_at_file_line_column() {
    let dir = TempDir::new("bad");
    let bad_unit = "[[claim]]\nid = \"x\"\nsource = \"s\"\nquantity = \"q\"\npaper = \"1\"\nunit = \"furlong\"\nours = \"bennett.mobility\"\n";
    let paper = planted(&dir, bad_unit);
    let text = std::fs::read_to_string(&paper).unwrap();
    let (l, c) = line_col(&text, "\"furlong\"");
    let r = run(&["validate", &paper, "--out", &dir.path("out")]);
    r.input_error(&[
        &format!("{paper}:{l}:{c}"),
        "unknown unit `furlong`",
        "the units are",
    ]);
    assert!(!dir.join("out/audit.csv").exists(), "nothing written");

    let bad_study = "[[claim]]\nid = \"x\"\nsource = \"s\"\nquantity = \"q\"\npaper = \"1\"\nunit = \"-\"\nours = \"benett.mobility\"\n";
    let paper = planted(&dir, bad_study);
    let text = std::fs::read_to_string(&paper).unwrap();
    let (l, c) = line_col(&text, "benett.mobility");
    run(&["validate", &paper]).input_error(&[
        &format!("{paper}:{l}:{c}"),
        "unknown study `benett`",
        "the studies are: bennett,",
    ]);

    let bad_path = "[[claim]]\nid = \"x\"\nsource = \"s\"\nquantity = \"q\"\npaper = \"1\"\nunit = \"-\"\nours = \"bennett.mobilty\"\n";
    let paper = planted(&dir, bad_path);
    let text = std::fs::read_to_string(&paper).unwrap();
    let (l, c) = line_col(&text, "bennett.mobilty");
    run(&["validate", &paper]).input_error(&[&format!("{paper}:{l}:{c}"), "has no `mobilty`"]);

    run(&["validate", &dir.path("nowhere")]).input_error(&["cannot read"]);
}

#[test]
fn a_study_that_cannot_be_computed_exits_1_naming_it() {
    let dir = TempDir::new("compute");
    // The crank-rocker's rocker swings 65.17 deg between its toggles: driven as the input to
    // 90 deg from the reference it leaves the workspace.
    let study = "[[study]]\nid = \"rocker_too_far\"\ngraph = \"G\"\ntask = \"solve\"\ninputs = [\"O4\"]\nset = { O4 = \"90 deg\" }\n"
        .replace("G", &root().join("graphs/four-bar.toml").display().to_string());
    let paper = planted(&dir, &study);
    let r = run(&["validate", &paper, "--out", &dir.path("out")]);
    r.fails(
        1,
        &["study `rocker_too_far` cannot be computed", "four-bar.toml"],
    );
    assert!(!dir.join("out/audit.csv").exists(), "nothing written");
}

#[test]
fn a_structure_study_of_a_mechanism_exits_1_naming_its_motion() {
    let dir = TempDir::new("structure");
    // The four-bar unlatched is no structure: its one motion is left, and the refusal says
    // which joints move in it and how to fix it, as `screwkit structure` does.
    let study = "[[study]]\nid = \"free_four_bar\"\ngraph = \"G\"\ntask = \"structure\"\n".replace(
        "G",
        &root().join("graphs/four-bar.toml").display().to_string(),
    );
    let paper = planted(&dir, &study);
    let r = run(&["validate", &paper, "--out", &dir.path("out")]);
    r.fails(
        1,
        &[
            "study `free_four_bar` cannot be computed",
            "the structure is a mechanism: 1 independent motion remains",
            "fix it: latch joints",
        ],
    );
}

#[test]
fn a_bad_graph_file_of_a_study_exits_2_in_that_file() {
    let dir = TempDir::new("badgraph");
    // The four-bar with one joint kind misspelt: the error is in the graph file, where it is.
    let good = std::fs::read_to_string(root().join("graphs/four-bar.toml")).unwrap();
    let bad = good.replacen("kind = \"revolute\"", "kind = \"revolut\"", 1);
    let graph = dir.write("broken.toml", &bad);
    let (l, c) = line_col(&bad, "\"revolut\"");
    let study = format!("[[study]]\nid = \"broken\"\ngraph = '{graph}'\ntask = \"mobility\"\n");
    let paper = planted(&dir, &study);
    let r = run(&["validate", &paper, "--out", &dir.path("out")]);
    r.input_error(&[
        &format!("{graph}:{l}:{c}"),
        "revolut",
        "the graph of study `broken`",
    ]);
    assert!(
        r.stderr.contains(&format!("[{graph}:{l}:{c}]")),
        "{}",
        r.describe()
    );
    // A params override the graph file does not declare: at the study's entry.
    let study =
        "[[study]]\nid = \"over\"\ngraph = \"G\"\nparams = { nosuch = 2 }\ntask = \"mobility\"\n"
            .replace(
                "G",
                &root().join("graphs/four-bar.toml").display().to_string(),
            );
    let paper = planted(&dir, &study);
    let text = std::fs::read_to_string(&paper).unwrap();
    let at = text.rfind("nosuch = 2").unwrap() + "nosuch = ".len();
    let (l, c) = (
        text[..at].matches('\n').count() + 1,
        at - text[..at].rfind('\n').unwrap(),
    );
    run(&["validate", &paper]).input_error(&[
        &format!("{paper}:{l}:{c}"),
        "study `over`: params: `nosuch`",
        "nosuch",
    ]);
}

#[test]
fn validate_help_teaches_with_an_example_claim() {
    let r = run(&["validate", "--help"]);
    r.success();
    for s in [
        "[[claim]]",
        "ours = \"bennett.mobility\"",
        "tolerance",
        "not-reproducible",
        "audit.csv",
        "Exit status",
        "task = \"measure\"",
        "task = \"structure\"",
        "readings",
        "[[table]]",
    ] {
        assert!(r.stdout.contains(s), "help lacks `{s}`\n{}", r.describe());
    }
    // Every unit the engine knows is listed (the list is typed in the help text).
    let units = r
        .stdout
        .split("Units of claims:")
        .nth(1)
        .unwrap_or_default();
    let mut listed: Vec<&str> = Vec::new();
    for w in units.split_whitespace() {
        listed.push(w.trim_end_matches('.'));
        if w.ends_with('.') {
            break;
        }
    }
    for u in screwkit_validate::units::UNITS {
        assert!(
            listed.contains(&u.name),
            "the help's unit list lacks `{}`: {listed:?}",
            u.name
        );
    }
}

/// The TSDAM audit is `papers/tsdam/paper.toml`: `screwkit validate papers/tsdam` writes the
/// committed report's `audit.csv`, with every id the hand-written audit had (kept, so that
/// links and diffs across versions hold; the list is tests/fixtures/tsdam-audit-ids.txt).
#[test]
fn the_tsdam_paper_is_the_reports_audit_and_keeps_its_ids() {
    let dir = TempDir::new("tsdam-paper");
    let r = run(&["validate", "papers/tsdam", "--out", &dir.path("out")]);
    r.success();
    let fresh = std::fs::read_to_string(dir.join("out/audit.csv")).unwrap();
    let committed = std::fs::read_to_string(root().join("reports/tsdam/audit.csv")).unwrap();
    assert_eq!(
        fresh, committed,
        "reports/tsdam/audit.csv is not what papers/tsdam/paper.toml gives: run `cargo run --release` and commit"
    );
    let rows = audit(&dir, "out");
    assert_eq!(rows[0], HEADER);
    let ids: std::collections::BTreeSet<&str> = rows[1..].iter().map(|r| r[0].as_str()).collect();
    assert_eq!(ids.len(), rows.len() - 1, "ids are unique");
    let kept = std::fs::read_to_string(root().join("tests/fixtures/tsdam-audit-ids.txt")).unwrap();
    for id in kept.lines() {
        assert!(ids.contains(id), "the audit lost the id `{id}`");
    }
    for r in &rows[1..] {
        assert!(
            ["reproduced", "inconsistent", "not-reproducible"].contains(&r[6].as_str()),
            "{r:?}"
        );
        assert!(!r[7].is_empty(), "{}: a reason", r[0]);
    }
}
