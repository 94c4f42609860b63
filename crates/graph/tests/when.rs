//! `when = "expr"`: a joint or point is kept only where its expression of the params is nonzero.

use screwkit_graph::{ParamOverride, Source, load};

const TEXT: &str = r#"
name = "switchable"
ground = "frame"

[params]
extra = 1

[[joint]]
id = "A"
kind = "revolute"
bodies = ["frame", "bar"]
at = [0, 0, 0]
axis = [0, 0, 1]

[[joint]]
id = "B"
kind = "revolute"
bodies = ["bar", "tip"]
at = [1, 0, 0]
axis = [0, 0, 1]
when = "extra"

[[point]]
id = "P"
body = "tip"
at = [2, 0, 0]
when = "extra"

[[module]]
id = "m"
count = 3
shared = ["frame"]
[[module.joint]]
id = "C"
kind = "revolute"
bodies = ["frame", "arm"]
at = ["k", 1, 0]
axis = [0, 0, 1]
when = "k - 2"
"#;

fn ids(overrides: &[&str]) -> (Vec<String>, Vec<String>) {
    let ov: Vec<ParamOverride> = overrides
        .iter()
        .map(|o| ParamOverride::parse(o).unwrap())
        .collect();
    let m = load(&Source::new("when.toml", TEXT), &ov).unwrap();
    (
        m.joints.iter().map(|j| j.id.clone()).collect(),
        m.points.iter().map(|p| p.id.clone()).collect(),
    )
}

#[test]
fn when_keeps_or_drops_joints_and_points() {
    let (joints, points) = ids(&[]);
    assert_eq!(joints, ["A", "B", "C#1", "C#3"]);
    assert_eq!(points, ["P"]);
    let (joints, points) = ids(&["extra=0"]);
    assert_eq!(joints, ["A", "C#1", "C#3"]);
    assert!(points.is_empty());
}
