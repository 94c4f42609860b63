//! User text in every output format, end to end through the binary: a mechanism whose name,
//! body, joint, point and param ids and even its file name are hostile to HTML, SVG, MathML,
//! LaTeX, CSV and JSON, run through `loops` (text, LaTeX, JSON), `mobility --json`,
//! `solve --json`, `simulate` (CSV), `export --json` and `report` (HTML, SVG, CSV).
//!
//! JSON and CSV must carry every string exactly (read back, they are the originals); LaTeX,
//! HTML, SVG and MathML must carry it escaped, so that it can change nothing of the document's
//! structure: LaTeX is compared, line by line, with the output of a benign twin file of the same
//! structure; SVG files are checked to be well-formed XML, HTML to hold no raw user markup.

use crate::common;

use common::{TempDir, read_csv, stdout_of};
use serde_json::Value;
use std::collections::BTreeSet;

const NAME: &str =
    "<script>alert(1)</script> & \"quotes\" 'apos' \\ { } $ % # _ ^ ~ , x\ny \u{1}\u{1b}[31m";
const GROUND: &str = "fr<am>e";
const CRANK: &str = "crank";
const COUPLER: &str = "coupler \"c\" </td>";
const ROCKER: &str = "rocker";
/// Joint ids: plain; LaTeX's specials; HTML's; CSV separators with a line break and a control
/// character.
const O2: &str = "O2";
const A: &str = "A\\}{$%#_^~&";
const B: &str = "B<b>&\"'";
const O4: &str = "O4,\"x\"\nz\u{1}";
const P: &str = "P,\"Q\"\n<p>\u{2}";
const PARAM: &str = "we<ird>&\"";
/// Part of the file name: a report names its file.
const FILE_STEM: &str = "h<o>s&t'i\"le";

/// The names of one fixture.
struct Names<'a> {
    name: &'a str,
    bodies: [&'a str; 4],
    joints: [&'a str; 4],
    point: &'a str,
    param: &'a str,
}

const HOSTILE: Names = Names {
    name: NAME,
    bodies: [GROUND, CRANK, COUPLER, ROCKER],
    joints: [O2, A, B, O4],
    point: P,
    param: PARAM,
};

/// The same mechanism with plain names: LaTeX of the hostile file must have its structure.
const BENIGN: Names = Names {
    name: "N",
    bodies: ["frame", "crank", "coupler", "rocker"],
    joints: ["O2", "A", "B", "O4"],
    point: "P",
    param: "w",
};

/// A TOML basic string holding `s` exactly.
fn toml_str(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => out.push_str(&format!("\\u{:04X}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// A four-bar crank-rocker (the BASE of tests/cli.rs) whose first two axes are expressions, so
/// that the screws of `O2` and `A` are written with named unit axes `u_ID`.
fn fixture(n: &Names) -> String {
    let [g, c1, c2, c3] = n.bodies.map(toml_str);
    let [j1, j2, j3, j4] = n.joints.map(toml_str);
    format!(
        "name = {}\nground = {g}\n\n[params]\na = 0.04\nb = \"a/2\"\none = 1\n{} = 2\n\n\
         [[joint]]\nid = {j1}\nkind = \"revolute\"\nbodies = [{g}, {c1}]\nat = [0, 0, 0]\naxis = [0, 0, \"one\"]\n\n\
         [[joint]]\nid = {j2}\nkind = \"revolute\"\nbodies = [{c1}, {c2}]\nat = [\"a\", 0, 0]\naxis = [0, 0, \"one\"]\n\n\
         [[joint]]\nid = {j3}\nkind = \"revolute\"\nbodies = [{c2}, {c3}]\nat = [\"a\", \"b\", 0]\naxis = [0, 0, 1]\n\n\
         [[joint]]\nid = {j4}\nkind = \"revolute\"\nbodies = [{c3}, {g}]\nat = [0, 0.1, 0]\naxis = [0, 0, 1]\n\n\
         [[point]]\nid = {}\nbody = {c2}\nat = [\"a\", 0.01, 0]\n\n[input]\njoints = [{j1}]\n",
        toml_str(n.name),
        toml_str(n.param),
        toml_str(n.point),
    )
}

fn hostile_file(dir: &TempDir) -> String {
    dir.write(&format!("{FILE_STEM}.toml"), &fixture(&HOSTILE))
}

/// Control characters other than tab, line feed and carriage return in `s`.
fn controls(s: &str) -> Vec<char> {
    s.chars()
        .filter(|c| c.is_control() && !matches!(c, '\t' | '\n' | '\r'))
        .collect()
}

fn json(text: &str) -> Value {
    serde_json::from_str(text).unwrap_or_else(|e| panic!("not JSON ({e}): {text}"))
}

fn strings(v: &Value) -> BTreeSet<String> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|s| s.as_str().expect("a string").to_string())
        .collect()
}

fn set(items: &[&str]) -> BTreeSet<String> {
    items.iter().map(|s| s.to_string()).collect()
}

// ---------------------------------------------------------------------------------------------
// JSON: every string read back exactly; control characters only as escapes

#[test]
fn json_outputs_carry_every_string_exactly() {
    let dir = TempDir::new("json");
    let file = hostile_file(&dir);
    let joints = set(&HOSTILE.joints);
    let bodies = set(&HOSTILE.bodies);

    let check_raw = |what: &str, text: &str| {
        // serde_json writes control characters as \uXXXX: the output is one line.
        assert_eq!(
            controls(text),
            Vec::<char>::new(),
            "{what}: raw control characters"
        );
        assert_eq!(text.trim_end().lines().count(), 1, "{what}: {text}");
    };

    let out = stdout_of(&["mobility", &file, "--json"]);
    check_raw("mobility", &out);
    assert_eq!(json(&out)["mechanism"], NAME);

    let out = stdout_of(&["loops", &file, "--format", "json"]);
    check_raw("loops", &out);
    let v = json(&out);
    assert_eq!(v["mechanism"], NAME);
    let terms: BTreeSet<String> = v["loops"][0]["terms"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["joint"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(terms, joints);
    let screws = v["screws"].as_array().unwrap();
    let ids: Vec<&str> = screws
        .iter()
        .map(|s| s["joint"].as_str().unwrap())
        .collect();
    assert_eq!(ids, HOSTILE.joints);
    assert_eq!(strings(&screws[0]["bodies"]), set(&[GROUND, CRANK]));
    assert_eq!(screws[1]["freedoms"][0]["label"], A);

    let out = stdout_of(&[
        "solve", &file, "--set", "O2=5deg", "--rate", "O2=1", "--json",
    ]);
    check_raw("solve", &out);
    let v = json(&out);
    let keys = |k: &str| -> BTreeSet<String> {
        v[k].as_object()
            .unwrap_or_else(|| panic!("no `{k}` object"))
            .keys()
            .cloned()
            .collect()
    };
    assert_eq!(keys("joints"), joints);
    assert_eq!(keys("bodies"), bodies);
    assert_eq!(keys("points"), set(&[P]));
    assert_eq!(strings(&v["inputs"]), set(&[O2]));

    let out = stdout_of(&["export", &file, "--json"]);
    check_raw("export", &out);
    let v = json(&out);
    assert_eq!(v["mechanism"], NAME);
    assert_eq!(v["ground"], GROUND);
    assert_eq!(strings(&v["bodies"]), bodies);
    let labels: BTreeSet<String> = v["freedoms"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["label"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(labels, joints);
    assert_eq!(v["points"][0]["id"], P);
    assert_eq!(v["points"][0]["body"], COUPLER);
}

// ---------------------------------------------------------------------------------------------
// text: the ids as written (a terminal format has nothing to escape)

#[test]
fn loops_text_shows_the_ids_as_written() {
    let dir = TempDir::new("text");
    let out = stdout_of(&["loops", &hostile_file(&dir)]);
    assert!(out.starts_with(NAME), "{out}");
    for id in [A, B, O4] {
        assert!(
            out.contains(&format!("$_{id}")),
            "no screw of `{id}`: {out}"
        );
    }
    assert!(out.contains(&format!("u_{A} = (0, 0, one)")), "{out}");
}

// ---------------------------------------------------------------------------------------------
// LaTeX: user text changes nothing of the document's structure

/// The characters that mean something to LaTeX outside a control sequence, counted; the
/// control words used; whether the braces balance. Escaped characters (`\#`) are skipped.
struct LatexLine {
    specials: Vec<(char, usize)>,
    words: BTreeSet<String>,
    balanced: bool,
}

fn latex_line(line: &str) -> LatexLine {
    let mut counts = std::collections::BTreeMap::new();
    let mut words = BTreeSet::new();
    let mut depth = 0i64;
    let mut balanced = true;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' => {
                let mut word = String::new();
                while let Some(&l) = chars.peek().filter(|l| l.is_ascii_alphabetic()) {
                    word.push(l);
                    chars.next();
                }
                if word.is_empty() {
                    chars.next(); // a control symbol: `\#`, `\{`, `\,`, `\\`
                } else {
                    words.insert(word);
                }
            }
            '{' => depth += 1,
            '}' => {
                depth -= 1;
                balanced &= depth >= 0;
            }
            '#' | '$' | '%' | '&' | '_' | '^' | '~' => *counts.entry(c).or_insert(0) += 1,
            _ => {}
        }
    }
    LatexLine {
        specials: counts.into_iter().collect(),
        words,
        balanced: balanced && depth == 0,
    }
}

#[test]
fn loops_latex_escapes_every_special_character() {
    let dir = TempDir::new("latex");
    let hostile = stdout_of(&["loops", &hostile_file(&dir), "--format", "latex"]);
    let benign = stdout_of(&[
        "loops",
        &dir.write("benign.toml", &fixture(&BENIGN)),
        "--format",
        "latex",
    ]);
    assert_eq!(controls(&hostile), Vec::<char>::new(), "{hostile}");
    let (h, b): (Vec<&str>, Vec<&str>) = (hostile.lines().collect(), benign.lines().collect());
    // A line break in the name cannot end the `%` comment: the lines are the benign file's.
    assert_eq!(h.len(), b.len(), "{hostile}\n---\n{benign}");
    assert!(
        h[0].starts_with("% ") && h[1] == "\\begin{align*}",
        "{hostile}"
    );
    // The escapes the ids need, all valid in math mode (amsmath's \text).
    let allowed: BTreeSet<String> = ["text", "textbackslash", "textasciicircum", "textasciitilde"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    for (i, (hl, bl)) in h.iter().zip(&b).enumerate().skip(1) {
        let (hl_, bl_) = (latex_line(hl), latex_line(bl));
        assert_eq!(
            hl_.specials,
            bl_.specials,
            "line {}: user text added special characters\n{hl}\n{bl}",
            i + 1
        );
        assert!(hl_.balanced, "line {}: braces do not balance: {hl}", i + 1);
        let extra: Vec<&String> = hl_.words.difference(&bl_.words).collect();
        assert!(
            extra.iter().all(|w| allowed.contains(*w)),
            "line {}: user text added control words {extra:?}: {hl}",
            i + 1
        );
    }
    // The ids are there, escaped, in the equations and in the unit-axis symbols.
    assert!(hostile.contains("\\mathrm{A\\text{\\textbackslash}\\}\\{\\$\\%\\#\\_\\text{\\textasciicircum}\\text{\\textasciitilde}\\&}"), "{hostile}");
    assert!(
        hostile.contains("\\mathit{u\\_A\\text{\\textbackslash}\\}"),
        "{hostile}"
    );
    assert!(hostile.contains("\\mathrm{B<b>\\&\"'}"), "{hostile}");
}

// ---------------------------------------------------------------------------------------------
// CSV

fn columns(freedom: &[&str], per: &[&str], point: &[&str], per_point: &[&str]) -> Vec<String> {
    let mut out = Vec::new();
    for f in freedom {
        out.extend(per.iter().map(|p| format!("{p}:{f}")));
    }
    for q in point {
        out.extend(per_point.iter().map(|p| format!("{p}:{q}")));
    }
    out
}

#[test]
fn simulate_csv_header_reads_back_as_the_ids() {
    let dir = TempDir::new("csv");
    let file = hostile_file(&dir);
    let out = stdout_of(&[
        "simulate",
        &file,
        "--input",
        "O2",
        "--from",
        "0",
        "--to",
        "10deg",
        "--duration",
        "1",
        "--steps",
        "4",
    ]);
    let records = read_csv(&out);
    let mut want = vec!["t".to_string()];
    want.extend(columns(
        &HOSTILE.joints,
        &["q", "qd", "qdd"],
        &[P],
        &["x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az"],
    ));
    assert_eq!(records[0], want);
    assert_eq!(records.len(), 6, "a header and 5 samples");
    for r in &records[1..] {
        assert_eq!(r.len(), want.len());
        assert!(r.iter().all(|x| x.parse::<f64>().is_ok()), "{r:?}");
    }
}

// ---------------------------------------------------------------------------------------------
// report: HTML, SVG, CSV

/// Whether `s` at a `&` starts a character reference XML knows.
fn reference_at(s: &str) -> bool {
    let Some(end) = s.find(';') else { return false };
    let name = &s[1..end];
    matches!(name, "amp" | "lt" | "gt" | "quot" | "apos")
        || name
            .strip_prefix("#x")
            .is_some_and(|h| !h.is_empty() && h.chars().all(|c| c.is_ascii_hexdigit()))
        || name
            .strip_prefix('#')
            .is_some_and(|d| !d.is_empty() && d.chars().all(|c| c.is_ascii_digit()))
}

/// A well-formedness check of an XML document (what an SVG file must be to display at all):
/// characters XML allows, every `&` a reference, every `<` a tag, tags nested and closed,
/// attribute values quoted and free of `<`.
fn check_xml(what: &str, s: &str) {
    assert_eq!(
        controls(s),
        Vec::<char>::new(),
        "{what}: control characters"
    );
    let mut stack: Vec<String> = Vec::new();
    let mut rest = s;
    while let Some(i) = rest.find(['<', '&']) {
        let at = &rest[i..];
        if let Some(r) = at.strip_prefix('&') {
            assert!(
                reference_at(at),
                "{what}: a bare `&` at {:?}",
                at.chars().take(30).collect::<String>()
            );
            rest = r;
            continue;
        }
        if let Some(r) = at.strip_prefix("<?") {
            rest = &r[r.find("?>").expect("`?>`") + 2..];
            continue;
        }
        if let Some(r) = at.strip_prefix("<!--") {
            rest = &r[r.find("-->").expect("`-->`") + 3..];
            continue;
        }
        let end = at
            .find('>')
            .unwrap_or_else(|| panic!("{what}: an unclosed tag"));
        let tag = &at[1..end];
        rest = &at[end + 1..];
        if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(
                stack.pop().as_deref(),
                Some(name.trim()),
                "{what}: </{name}>"
            );
            continue;
        }
        let (tag, empty) = match tag.strip_suffix('/') {
            Some(t) => (t, true),
            None => (tag, false),
        };
        let name_end = tag.find(char::is_whitespace).unwrap_or(tag.len());
        let (name, mut attrs) = tag.split_at(name_end);
        assert!(
            !name.is_empty()
                && name
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == ':' || c == '-'),
            "{what}: tag `{name}`"
        );
        loop {
            attrs = attrs.trim_start();
            if attrs.is_empty() {
                break;
            }
            let eq = attrs
                .find("=\"")
                .unwrap_or_else(|| panic!("{what}: attribute in <{tag}>"));
            let key = &attrs[..eq];
            assert!(
                key.chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == ':' || c == '-'),
                "{what}: attribute `{key}` in <{tag}>"
            );
            let value_end = attrs[eq + 2..].find('"').expect("a closing quote") + eq + 2;
            let value = &attrs[eq + 2..value_end];
            assert!(!value.contains('<'), "{what}: `<` in {key}");
            for (j, _) in value.match_indices('&') {
                assert!(
                    reference_at(&value[j..]),
                    "{what}: a bare `&` in {key}=\"{value}\""
                );
            }
            attrs = &attrs[value_end + 1..];
        }
        if !empty {
            stack.push(name.to_string());
        }
    }
    assert!(stack.is_empty(), "{what}: unclosed {stack:?}");
}

/// `s` escaped as the report's HTML and SVG escape it.
fn escaped(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&#39;")
        .chars()
        .map(|c| {
            if controls(&c.to_string()).is_empty() {
                c
            } else {
                '\u{FFFD}'
            }
        })
        .collect()
}

#[test]
fn report_escapes_user_text_in_html_svg_and_csv() {
    let dir = TempDir::new("report");
    let file = hostile_file(&dir);
    let out_dir = dir.join("out");
    stdout_of(&["report", &file, "--out", out_dir.to_str().unwrap()]);
    let read = |name: &str| -> String {
        std::fs::read_to_string(out_dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
    };
    let mut names: Vec<String> = std::fs::read_dir(&out_dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    for f in [
        "index.html",
        "topology.svg",
        "mechanism.svg",
        "mobility.svg",
        "motion.csv",
    ] {
        assert!(names.iter().any(|n| n == f), "{f} missing from {names:?}");
    }
    for name in names.iter().filter(|n| n.ends_with(".svg")) {
        let svg = read(name);
        check_xml(name, &svg);
        for raw in ["<script", "fr<am>e", "<b>&", "<p>"] {
            assert!(!svg.contains(raw), "{name} carries `{raw}` raw");
        }
    }
    // The ids are drawn in the topology and the mechanism, escaped.
    for (svg, text) in [
        ("topology.svg", escaped(GROUND)),
        ("topology.svg", escaped(B)),
        ("mechanism.svg", escaped(NAME)),
        ("mechanism.svg", escaped(P)),
    ] {
        assert!(read(svg).contains(&text), "{svg} lacks `{text}`");
    }

    let html = read("index.html");
    assert_eq!(
        controls(&html),
        Vec::<char>::new(),
        "index.html: control characters"
    );
    // Raw, each of these would be markup (A holds nothing HTML escapes). The page's only scripts
    // are the 3D view's two files beside it, loaded by `src`.
    let mut rest = html.clone();
    for tag in [
        "<script src=\"view-data.js\"></script>",
        "<script src=\"view.js\"></script>",
    ] {
        assert_eq!(html.matches(tag).count(), 1, "index.html: {tag}");
        rest = rest.replace(tag, "");
    }
    for raw in ["<script", NAME, GROUND, COUPLER, B, O4, P, PARAM, FILE_STEM] {
        assert!(!rest.contains(raw), "index.html carries `{raw}` raw");
    }
    for text in [NAME, GROUND, COUPLER, A, B, O4, P, PARAM, FILE_STEM] {
        assert!(
            html.contains(&escaped(text)),
            "index.html lacks `{}`",
            escaped(text)
        );
    }
    // Every `&` of the page is a reference (the MathML is built outside tera's autoescape).
    for (i, _) in html.match_indices('&') {
        assert!(
            reference_at(&html[i..]),
            "a bare `&` at {:?}",
            html[i..].chars().take(30).collect::<String>()
        );
    }
    // The MathML blocks are XML: balanced, escaped.
    let mut math = html.as_str();
    let mut blocks = 0;
    while let Some(start) = math.find("<math") {
        let end = math[start..].find("</math>").expect("</math>") + start + "</math>".len();
        check_xml("a <math> block", &math[start..end]);
        math = &math[end..];
        blocks += 1;
    }
    assert!(blocks >= 4, "{blocks} MathML blocks");

    let csv = read_csv(&read("motion.csv"));
    let want = columns(
        &HOSTILE.joints,
        &["q"],
        &[P],
        &["x", "y", "z", "vx", "vy", "vz", "speed"],
    );
    assert_eq!(csv[0], want);
    assert!(csv.len() > 10 && csv[1..].iter().all(|r| r.len() == want.len()));
}

/// Tests that can fail: the LaTeX check catches an unescaped id (the benign file with one id
/// replaced by raw LaTeX is different in structure), and the XML check a raw `&` and `<`.
#[test]
fn the_checks_catch_unescaped_text() {
    let raw = latex_line("\\omega_{\\mathrm{A}#1}");
    let good = latex_line("\\omega_{\\mathrm{A}\\#1}");
    assert_ne!(raw.specials, good.specials);
    assert!(!latex_line("\\mathrm{A}}{").balanced);
    assert!(latex_line("\\input{x}").words.contains("input"));
    for bad in [
        "<svg><text>a & b</text></svg>",
        "<svg><text>a<b</text></svg>",
        "<svg a=\"<\"/>",
    ] {
        assert!(
            std::panic::catch_unwind(|| check_xml("t", bad)).is_err(),
            "{bad}"
        );
    }
    check_xml("t", "<svg a=\"&amp;&#39;\"><text>&lt;b&gt;</text></svg>");
}
