//! The TSDAM reproduction, end to end through the library on a cheap configuration (a ring of
//! 3 units, 20 steps): byte-for-byte determinism, the CSV headers, the verdict counts, offline
//! and free of any script but the 3D view's two files. The full 12-unit report is
//! `screwkit report` with no file.

use screwkit_report::{TsdamOptions, TsdamSummary, build_tsdam};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn cheap() -> TsdamOptions {
    TsdamOptions {
        ring_units: 3,
        steps: 20,
        ..TsdamOptions::in_repository(
            screwkit_test_support::graphs_dir()
                .parent()
                .expect("graphs/ sits in the repository root"),
        )
    }
}

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("screwkit-tsdam-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn read_all(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect()
}

fn build(tag: &str) -> (PathBuf, TsdamSummary, Vec<String>) {
    let dir = temp_dir(tag);
    let mut stages = Vec::new();
    let mut progress = |s: &str| stages.push(s.to_string());
    let data = screwkit_deployable::report_data::compute(&cheap(), &mut progress).unwrap();
    let summary = build_tsdam(&dir, &data, &mut progress).unwrap();
    (dir, summary, stages)
}

#[test]
fn tsdam_report_is_deterministic_complete_and_offline() {
    let (a, summary, stages) = build("a");
    let (b, summary_b, _) = build("b");
    assert!(stages.len() >= 5, "a progress line per stage: {stages:?}");
    assert_eq!(summary.index, a.join("index.html"));

    // Determinism: the same files, the same bytes.
    let (fa, fb) = (read_all(&a), read_all(&b));
    assert_eq!(fa.keys().collect::<Vec<_>>(), fb.keys().collect::<Vec<_>>());
    for (name, bytes) in &fa {
        assert!(bytes == &fb[name], "{name} differs between two builds");
    }
    assert_eq!(summary.files, fa.len());
    assert_eq!(summary_b.audit_rows, summary.audit_rows);

    let text = |name: &str| -> String {
        String::from_utf8(
            fa.get(name)
                .unwrap_or_else(|| panic!("{name} missing"))
                .clone(),
        )
        .unwrap()
    };

    // The CSV headers, exactly.
    let stats = text("node-stats.csv");
    assert_eq!(
        stats.lines().next().unwrap(),
        "frame,unit,node,v_max,v_min,v_avg,w_max,w_min,w_avg,a_max,a_min,a_avg,e_max,e_min,e_avg"
    );
    for frame in ["unit", "ring"] {
        assert!(
            stats
                .lines()
                .any(|l| l.starts_with(&format!("{frame},1,A,"))),
            "{frame} frame rows"
        );
    }
    let audit = text("audit.csv");
    assert_eq!(
        audit.lines().next().unwrap(),
        "id,source,quantity,paper,ours,unit,verdict,reason"
    );
    assert!(text("deployment.csv").starts_with("t,scissor_deg,"));

    // Every verdict appears with its count, and the counts add up.
    let html = text("index.html");
    assert_eq!(
        summary.reproduced + summary.inconsistent + summary.not_reproducible,
        summary.audit_rows
    );
    for (count, verdict) in [
        (summary.reproduced, "reproduced"),
        (summary.inconsistent, "inconsistent"),
        (summary.not_reproducible, "not-reproducible"),
    ] {
        assert!(count > 0, "{verdict}");
        let badge = format!(
            "<div class=\"count\">{count}</div><span class=\"badge v-{verdict}\">{verdict}</span>"
        );
        assert!(html.contains(&badge), "{badge}");
        assert!(
            audit.contains(&format!(",{verdict},")),
            "{verdict} in audit.csv"
        );
    }
    // Every section of the paper is there.
    for id in [
        "summary",
        "geometry",
        "deployment",
        "mobility",
        "kinematics",
        "adjacent",
        "audit",
        "fea",
    ] {
        assert!(html.contains(&format!("<section id=\"{id}\">")), "{id}");
    }
    for needle in [
        "Table 1", "Table 2", "Table 3", "Table 6", "Loop 8", "<math",
    ] {
        assert!(html.contains(needle), "{needle}");
    }

    // Offline: the only URL is the SVG namespace; the animation is SMIL; the only scripts are
    // the 3D view's two files, loaded by the page (none inline).
    for (name, bytes) in &fa {
        let t = String::from_utf8_lossy(bytes);
        if name == "index.html" {
            assert_eq!(t.matches("<script").count(), 2, "{name}");
            assert!(t.contains("<script src=\"view-data.js\"></script>"));
            assert!(t.contains("<script src=\"view.js\"></script>"));
        } else {
            assert!(!t.contains("<script"), "{name} has a script");
        }
        let urls = t.matches("http://").count() + t.matches("https://").count();
        let ns = t.matches("http://www.w3.org/2000/svg").count();
        assert_eq!(urls, ns, "{name} has a URL other than the SVG namespace");
        if name.ends_with(".svg") {
            assert!(t.contains("<svg"), "{name} is an SVG document");
        }
    }
    assert!(text("deployment-animated.svg").contains("<animate attributeName=\"points\""));
    let figures = fa.keys().filter(|n| n.ends_with(".svg")).count();
    assert!(figures >= 20, "{figures} figures");

    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}
