//! The generic report, end to end through the library: escaping of user text, byte-for-byte
//! determinism, offline self-containment, readable charts, and a sweep that stops cleanly.

use screwkit_graph::{Mechanism, Source, load};
use screwkit_kinematics::{ReferenceStudy, StudyOptions};
use screwkit_report::{ReportFiles, generic_report};
use screwkit_test_support::{load_graph, read_graph};

/// The generic report of `m` with the default study (the CLI's `screwkit report FILE`).
fn report(m: &Mechanism) -> Result<ReportFiles, screwkit_report::ReportError> {
    let study = ReferenceStudy::compute(m, &StudyOptions::default()).expect("the study");
    generic_report(m, &study)
}

fn from_text(text: &str) -> Mechanism {
    load(&Source::new("test.toml", text), &[]).unwrap()
}

/// A planar four-bar whose name, body and joint ids are hostile to HTML, SVG, MathML and CSV.
const HOSTILE: &str = r#"
name = "<script>alert(1)</script>"
ground = "frame"
[[joint]]
id = "O2"
kind = "revolute"
bodies = ["frame", "cr<ank>"]
at = [0, 0, 0]
axis = [0, 0, 1]
[[joint]]
id = "A&\"1"
kind = "revolute"
bodies = ["cr<ank>", "coupler"]
at = [0.02, 0.034641016151377546, 0]
axis = [0, 0, 1]
[[joint]]
id = "B"
kind = "revolute"
bodies = ["coupler", "rocker"]
at = [0.12881904510252076, 0.08527036446661393, 0]
axis = [0, 0, 1]
[[joint]]
id = "O4"
kind = "revolute"
bodies = ["frame", "rocker"]
at = [0.1, 0, 0]
axis = [0, 0, 1]
[[point]]
id = "P,\"Q\""
body = "coupler"
at = [0.07, 0.1, 0]
[input]
joints = ["O2"]
"#;

/// The only scripts of a page: the 3D view's data and renderer, beside it.
const VIEW_SCRIPTS: [&str; 2] = [
    "<script src=\"view-data.js\"></script>",
    "<script src=\"view.js\"></script>",
];

fn text(files: &ReportFiles, name: &str) -> String {
    String::from_utf8(
        files
            .get(name)
            .unwrap_or_else(|| panic!("{name} missing"))
            .to_vec(),
    )
    .unwrap()
}

#[test]
fn user_text_is_escaped_everywhere() {
    let files = report(&from_text(HOSTILE)).unwrap();
    for (name, bytes) in files.iter() {
        let s = String::from_utf8_lossy(bytes);
        assert_eq!(
            s.matches("<script").count(),
            if name == "index.html" {
                VIEW_SCRIPTS.len()
            } else {
                0
            },
            "{name} carries a raw <script>"
        );
        assert!(!s.contains("cr<ank>"), "{name} carries a raw body name");
        if name.ends_with(".html") || name.ends_with(".svg") {
            assert!(!s.contains("A&\"1"), "{name} carries a raw joint id");
        }
    }
    let html = text(&files, "index.html");
    assert!(
        html.contains("&lt;script&gt;alert(1)&lt;"),
        "the name is shown, escaped"
    );
    assert!(
        html.contains("A&amp;&quot;1"),
        "the joint id is shown, escaped"
    );
    assert!(html.contains("cr&lt;ank&gt;"));
    // The MathML equations carry the id too, escaped by the graph crate.
    assert!(html.contains("<mtext>A&amp;&quot;1</mtext>"));
    let svg = text(&files, "topology.svg");
    assert!(svg.contains("A&amp;&quot;1"));
    // CSV: fields with quotes and commas are quoted.
    let csv = text(&files, "motion.csv");
    let header = csv.lines().next().unwrap();
    assert!(header.contains("\"q:A&\"\"1\""), "{header}");
    assert!(header.contains("\"x:P,\"\"Q\"\"\""), "{header}");
}

#[test]
fn regenerating_gives_the_same_bytes() {
    let m = load_graph("bennett.toml", &[]);
    let a = report(&m).unwrap();
    let b = report(&m).unwrap();
    assert_eq!(a, b);
    // And through the file system.
    let base = std::env::temp_dir().join(format!("screwkit-report-det-{}", std::process::id()));
    let (d1, d2) = (base.join("one"), base.join("two"));
    a.write(&d1).unwrap();
    b.write(&d2).unwrap();
    let mut names: Vec<_> = std::fs::read_dir(&d1)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    names.sort();
    assert_eq!(names.len(), a.len());
    for n in &names {
        assert_eq!(
            std::fs::read(d1.join(n)).unwrap(),
            std::fs::read(d2.join(n)).unwrap(),
            "{n:?} differs"
        );
    }
    std::fs::remove_dir_all(&base).unwrap();
}

#[test]
fn reports_are_offline_and_self_contained() {
    for g in ["four-bar.toml", "bennett.toml", "spatial-4r-generic.toml"] {
        let files = report(&load_graph(g, &[])).unwrap();
        for (name, bytes) in files.iter() {
            let s = String::from_utf8(bytes.to_vec()).unwrap();
            // The SVG namespace is a name, not a link; nothing else may say http.
            let rest = s.replace("xmlns=\"http://www.w3.org/2000/svg\"", "");
            assert!(
                !rest.contains("http://") && !rest.contains("https://"),
                "{g}: {name} has a URL"
            );
            assert!(
                !rest.contains("//www.") && !rest.contains("url("),
                "{g}: {name}"
            );
            // No script but the 3D view's two files, loaded by the page (none inline).
            if name == "index.html" {
                assert_eq!(s.matches("<script").count(), VIEW_SCRIPTS.len(), "{g}");
                for tag in VIEW_SCRIPTS {
                    assert!(s.contains(tag), "{g}: {tag}");
                }
            } else {
                assert!(!s.contains("<script"), "{g}: {name} has a script");
            }
            assert!(
                !s.contains("@import") && !s.contains("@font-face"),
                "{g}: {name}"
            );
        }
        let html = text(&files, "index.html");
        assert!(html.contains("<style>"), "CSS inline");
        assert!(
            html.contains("<math display=\"block\">"),
            "equations as MathML"
        );
        assert!(!html.contains("<link"), "no external stylesheet");
        // Every src and href points into the report.
        for attr in ["src=\"", "href=\""] {
            for part in html.split(attr).skip(1) {
                let target = &part[..part.find('"').unwrap()];
                assert!(
                    target.starts_with('#') || files.get(target).is_some(),
                    "{g}: {attr}{target} is not a file of the report"
                );
            }
        }
    }
}

#[test]
fn every_chart_has_a_title_axis_labels_with_units_and_a_legend() {
    let files = report(&load_graph("four-bar.toml", &[])).unwrap();
    let charts = [
        (
            "mobility.svg",
            "Singular values of the 6×4 loop-closure screw matrix",
            "index i",
            "log scale, dimensionless",
        ),
        (
            "joint-angles.svg",
            "Joint angles vs O2",
            "input O2 from the reference (deg)",
            "joint angle from the reference (deg)",
        ),
        (
            "point-1-position.svg",
            "Position of point P vs O2",
            "input O2 from the reference (deg)",
            "position in the ground frame (m)",
        ),
        (
            "speed.svg",
            "Speed of the points vs O2",
            "input O2 from the reference (deg)",
            "speed |v| (m/s at 1 rad/s of O2)",
        ),
    ];
    for (name, title, x, y) in charts {
        let svg = text(&files, name);
        for want in [title, x, y, "Legend"] {
            assert!(svg.contains(want), "{name}: `{want}` missing");
        }
    }
    // The drawings, too, have a title and a legend.
    for name in ["topology.svg", "mechanism.svg"] {
        let svg = text(&files, name);
        assert!(svg.contains("<title>") && svg.contains("Legend"), "{name}");
    }
    let mech = text(&files, "mechanism.svg");
    assert!(
        mech.contains(" m</text>"),
        "the mechanism drawing has a scale bar in metres"
    );
}

#[test]
fn a_sweep_into_a_dead_centre_stops_and_says_so() {
    // Driving the rocker of a crank-rocker ±60° runs into its extreme positions.
    let m = load_graph("four-bar.toml", &[]);
    let text_in = read_graph("four-bar.toml").replace("joints = [\"O2\"]", "joints = [\"O4\"]");
    assert_ne!(m.inputs, from_text(&text_in).inputs);
    let files = report(&from_text(&text_in)).unwrap();
    let html = text(&files, "index.html");
    assert!(
        html.contains("the sweep stopped at O4 ="),
        "the stop is reported"
    );
    assert!(
        files.get("motion.csv").is_some(),
        "the samples before the stop are kept"
    );
}

#[test]
fn a_file_without_inputs_says_why_there_is_no_motion() {
    let files = report(&load_graph("spatial-4r-generic.toml", &[])).unwrap();
    let html = text(&files, "index.html");
    assert!(html.contains("rigid at the reference (mobility 0)"));
    assert!(files.get("motion.csv").is_none());
    assert!(files.get("mobility.svg").is_some());
}

#[test]
fn loop_closure_mathml_is_balanced_and_escaped() {
    use screwkit_graph::{LoopClosure, Topology};
    let m = from_text(HOSTILE);
    let t = Topology::new(&m);
    let c = LoopClosure::new(&m, &t);
    let all = c.to_mathml();
    assert!(all.starts_with("<math display=\"block\"><mtable"));
    for tag in [
        "math", "mtable", "mtr", "mtd", "mrow", "msub", "mtext", "mfrac",
    ] {
        let open =
            all.matches(&format!("<{tag}>")).count() + all.matches(&format!("<{tag} ")).count();
        let close = all.matches(&format!("</{tag}>")).count();
        assert_eq!(open, close, "<{tag}> in {all}");
    }
    assert!(all.contains("<mtext>A&amp;&quot;1</mtext>"));
    assert!(!all.contains("A&\"1"));
    let screws = c.screws_mathml();
    assert_eq!(screws.len(), m.freedoms());
    assert!(c.loop_branches_mathml(0).contains("<mo>=</mo>"));
}
