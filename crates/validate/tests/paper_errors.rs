//! Every way a paper file can be wrong is refused at the offending text, `file:line:column`,
//! with a hint. The expected place is found in the test's own text (where the bad word is), not
//! taken from the implementation.

use screwkit_test_support::graph_path;
use screwkit_validate::{PaperErrorKind as K, ValidateError, validate};
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

/// A paper with three studies on the four-bar (solve `fb`, simulate `sim`, mobility `mob`)
/// followed by `rest`.
fn paper(rest: &str) -> String {
    let g = graph_path("four-bar.toml").display().to_string();
    format!(
        "[paper]\ntitle = \"t\"\ncitation = \"c\"\n\n\
         [[study]]\nid = \"fb\"\ngraph = '{g}'\ntask = \"solve\"\nset = {{ O2 = \"10 deg\" }}\n\n\
         [[study]]\nid = \"sim\"\ngraph = '{g}'\ntask = \"simulate\"\ninput = \"O2\"\nto = \"30 deg\"\nduration = 1\nsteps = 4\n\n\
         [[study]]\nid = \"mob\"\ngraph = '{g}'\ntask = \"mobility\"\n\n{rest}"
    )
}

fn claim(fields: &str) -> String {
    format!("[[claim]]\nid = \"c1\"\nsource = \"Table 1\"\nquantity = \"q\"\n{fields}\n")
}

fn write(text: &str) -> PathBuf {
    static N: AtomicUsize = AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!(
        "screwkit-validate-errors-{}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("paper.toml");
    std::fs::write(&file, text).unwrap();
    file
}

/// `file:line:column` of the `nth` (0-based) occurrence of `needle` in `text`, columns from 1.
/// Occurrences inside the graph file's path are not counted: the path is the checkout's, and a
/// checkout in `/tmp/ci-13` holds a `-1` that no error points at.
fn place(file: &std::path::Path, text: &str, needle: &str, nth: usize) -> String {
    let g = graph_path("four-bar.toml").display().to_string();
    let in_path = |at: usize| {
        text.match_indices(g.as_str())
            .any(|(start, _)| (start..start + g.len()).contains(&at))
    };
    let at = text
        .match_indices(needle)
        .filter(|(at, _)| !in_path(*at))
        .nth(nth)
        .unwrap_or_else(|| panic!("`{needle}` not in the test's text"))
        .0;
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let col = before[before.rfind('\n').map_or(0, |i| i + 1)..]
        .chars()
        .count()
        + 1;
    format!("{}:{line}:{col}", file.display())
}

/// Validate `text`; it must fail as a paper error of `kind` at the `nth` `needle`.
#[track_caller]
fn refused(text: &str, kind: K, needle: &str, nth: usize, says: &str) {
    let file = write(text);
    let err = match validate(&file) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e,
    };
    assert!(err.is_input_error(), "{err}");
    let ValidateError::Paper {
        file: source,
        error,
    } = &err
    else {
        panic!("not a paper error: {err}");
    };
    assert_eq!(error.kind, kind, "{err}");
    let span = error.span.clone().expect("a span");
    assert_eq!(
        source.location(span.start),
        place(&file, text, needle, nth),
        "{err}"
    );
    assert!(
        err.to_string()
            .starts_with(&place(&file, text, needle, nth)),
        "{err}"
    );
    assert!(error.message.contains(says), "`{says}` not in: {err}");
    assert!(!error.help.is_empty(), "no hint: {err}");
    let _ = std::fs::remove_dir_all(file.parent().unwrap());
}

#[test]
fn an_unknown_field_is_refused_at_its_key() {
    let t = paper(&claim(
        "paper = \"1\"\nunti = \"mm\"\nours = \"fb.joints.A.q\"",
    ));
    refused(&t, K::UnknownField, "unti", 0, "unknown field");
}

#[test]
fn an_unknown_study_is_refused_at_the_name() {
    let t = paper(&claim(
        "paper = \"1\"\nunit = \"rad\"\nours = \"2 * fx.joints.A.q\"",
    ));
    refused(&t, K::UnknownStudy, "fx.joints", 0, "unknown study `fx`");
}

#[test]
fn an_unknown_task_is_refused_at_the_task() {
    let t = paper("[[study]]\nid = \"k\"\ngraph = \"g.toml\"\ntask = \"kinematics\"\n");
    refused(
        &t,
        K::UnknownTask,
        "\"kinematics\"",
        0,
        "unknown task `kinematics`",
    );
}

#[test]
fn structure_settings_are_checked_at_their_field() {
    let st = "[[study]]\nid = \"st\"\ngraph = \"g.toml\"\ntask = \"structure\"\n";
    let t = paper(&format!("{st}modes = -1\n"));
    refused(
        &t,
        K::BadValue,
        "-1",
        0,
        "modes = -1 is not a number of modes",
    );
    let t = paper(&format!("{st}rate = {{ O2 = 1 }}\n"));
    refused(
        &t,
        K::UnknownField,
        "{ O2 = 1 }",
        0,
        "`rate` belongs to solve studies",
    );
    let t = paper("[[study]]\nid = \"s\"\ngraph = \"g.toml\"\ntask = \"solve\"\nmodes = 37\n");
    refused(
        &t,
        K::UnknownField,
        "37",
        0,
        "`modes` belongs to structure studies",
    );
}

#[test]
fn a_path_the_result_does_not_have_is_refused_at_the_name() {
    let t = paper(&claim(
        "paper = \"1\"\nunit = \"rad\"\nours = \"fb.joints.Q.q\"",
    ));
    refused(&t, K::UnknownPath, "fb.joints.Q.q", 0, "has no `Q`");
    // A simulate study has no `speed`; a mobility study no `joints`.
    let t = paper(&claim(
        "paper = \"1\"\nunit = \"m/s\"\nours = \"max(sim.points.P.speed)\"",
    ));
    refused(
        &t,
        K::UnknownPath,
        "sim.points.P.speed",
        0,
        "has no `speed`",
    );
    let t = paper(&claim(
        "paper = \"1\"\nunit = \"-\"\nours = \"mob.joints.A.q\"",
    ));
    // (its `joints` is the number of joints)
    refused(
        &t,
        K::UnknownPath,
        "mob.joints",
        0,
        "`joints` is a number and has no `A.q`",
    );
    // A component beyond z.
    let t = paper(&claim(
        "paper = \"1\"\nunit = \"m\"\nours = \"fb.points.P.position.3\"",
    ));
    refused(
        &t,
        K::UnknownPath,
        "fb.points.P.position.3",
        0,
        "has no `3`",
    );
}

#[test]
fn an_unknown_unit_is_refused_at_the_unit() {
    let t = paper(&claim(
        "paper = \"1\"\nunit = \"mmm\"\nours = \"fb.joints.A.q\"",
    ));
    refused(&t, K::UnknownUnit, "\"mmm\"", 0, "unknown unit `mmm`");
}

#[test]
fn a_duplicate_id_is_refused_at_the_second() {
    let c = claim("paper = \"1\"\nunit = \"rad\"\nours = \"fb.joints.A.q\"");
    let t = paper(&format!("{c}\n{c}"));
    refused(
        &t,
        K::DuplicateId,
        "\"c1\"",
        1,
        "a second claim with the id `c1`",
    );
    let t = paper("[[study]]\nid = \"fb\"\ngraph = \"g.toml\"\ntask = \"mobility\"\n");
    refused(&t, K::DuplicateId, "\"fb\"", 1, "a second study");
}

#[test]
fn a_claim_with_neither_ours_nor_needs_is_refused_at_its_id() {
    let t = paper(&claim("paper = \"1\"\nunit = \"rad\""));
    refused(&t, K::NoOurs, "\"c1\"", 0, "neither `ours` nor `needs`");
}

#[test]
fn ours_must_parse_and_be_a_number() {
    let t = paper(&claim(
        "paper = \"1\"\nunit = \"rad\"\nours = \"fb.joints.A.q +\" # end",
    ));
    // The end of the expression: the closing quote.
    refused(&t, K::Expression, "\" # end", 0, "ends too soon");
    let t = paper(&claim(
        "paper = \"1\"\nunit = \"m\"\nours = \"fb.points.P.position\"",
    ));
    refused(
        &t,
        K::Expression,
        "\"fb.points.P.position\"",
        0,
        "a vector, not a number",
    );
    let t = paper(&claim(
        "paper = \"1\"\nunit = \"m\"\nours = \"max(fb.joints.A.q)\"",
    ));
    refused(&t, K::Expression, "fb.joints.A.q)", 0, "takes a series");
}

#[test]
fn the_printed_value_is_the_printed_text() {
    let t = paper(&claim(
        "paper = 1.50\nunit = \"rad\"\nours = \"fb.joints.A.q\"",
    ));
    refused(&t, K::BadValue, "1.50", 0, "printed text");
    let t = paper(&claim(
        "paper = \"1,5\"\nunit = \"rad\"\nours = \"fb.joints.A.q\"",
    ));
    refused(&t, K::BadValue, "\"1,5\"", 0, "not a number as printed");
}

#[test]
fn a_check_names_declared_claims_of_one_dimension() {
    let c = claim("paper = \"1\"\nunit = \"rad\"\nours = \"fb.joints.A.q\"");
    let t = paper(&format!(
        "{c}\n[[check]]\nid = \"k\"\nclaims = [\"c1\", \"c9\"]\n"
    ));
    refused(&t, K::UnknownClaim, "\"c9\"", 0, "names no claim `c9`");
    let d = "[[claim]]\nid = \"c2\"\nsource = \"s\"\nquantity = \"q\"\npaper = \"1\"\nunit = \"mm\"\nours = \"fb.points.P.position.0\"\n";
    let t = paper(&format!(
        "{c}\n{d}\n[[check]]\nid = \"k\"\nclaims = [\"c1\", \"c2\"]\n"
    ));
    refused(
        &t,
        K::UnknownUnit,
        "\"c2\"]",
        0,
        "compares `c1` (rad) with `c2` (mm)",
    );
}

#[test]
fn a_study_names_joints_the_mechanism_has() {
    let t = paper("[[study]]\nid = \"bad\"\ngraph = 'G'\ntask = \"solve\"\nset = { Q9 = 0.5 }\n")
        .replace(
            "'G'",
            &format!("'{}'", graph_path("four-bar.toml").display()),
        );
    refused(&t, K::UnknownJoint, "0.5", 0, "Q9");
    let t = paper("[[study]]\nid = \"bad\"\ngraph = 'G'\ntask = \"simulate\"\ninput = \"Q9\"\nto = 1\nduration = 1\nsteps = 2\n")
        .replace("'G'", &format!("'{}'", graph_path("four-bar.toml").display()));
    refused(&t, K::UnknownJoint, "\"Q9\"", 0, "Q9");
}

#[test]
fn a_missing_graph_file_is_refused_at_its_path() {
    let t =
        paper("[[study]]\nid = \"gone\"\ngraph = \"no-such-graph.toml\"\ntask = \"mobility\"\n");
    refused(
        &t,
        K::BadValue,
        "\"no-such-graph.toml\"",
        0,
        "cannot read the graph file",
    );
}
