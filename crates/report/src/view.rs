//! The interactive 3D view of every HTML report: the mechanism drawn as its bars, orbit
//! (drag), zoom (wheel), pan (shift-drag), a slider and a play button to scrub the frames, and
//! the hovered body's name and the hovered point's coordinates.
//!
//! The frames are computed below the report ([`screwkit_kinematics::view_frames`]: the bars of
//! [`screwkit_kinematics::bodies`] posed at the sweep's or the deployment's samples); this
//! module only serialises them. Two files go beside `index.html`:
//! - `view.js`, the renderer: a small canvas-2D orthographic renderer of line segments, kept
//!   in this crate ([`VIEW_JS`]) — a few hundred lines where three.js would add ~600 kB to
//!   every report for a scene of a few hundred lines, and no network, no CDN;
//! - `view-data.js`, the frames as one JSON object assigned to `window.SCREWKIT_VIEW_DATA`
//!   (a script, not a `.json` to fetch: browsers refuse `fetch` from `file://`). Coordinates
//!   are integers in units of [`coordinate_unit`] (six significant digits of the mechanism's
//!   size), frame values rounded to six significant digits: deterministic bytes, small files.
//!
//! The page loads both with `<script src>` (no inline script) and keeps every SVG drawing for
//! print; the view is hidden when printing. `window.screwkitView` is a test hook: the current
//! frame, `setFrame(i)`, the drawn segments in canvas pixels and the projection, so that a
//! browser test can check what is drawn against the report's own numbers
//! (`scripts/test-browser`).

use crate::ReportFiles;
use crate::format::{sci, snap};
use crate::projection::View;
use crate::svg::colour;
use screwkit_kinematics::view_frames::ViewFrames;
use serde::Serialize;
use serde_json::{Value, json};

/// The renderer written into every report folder as `view.js`.
pub const VIEW_JS: &str = include_str!("view.js");
/// The colour of the ground's bars (as in the SVG drawing).
const GROUND: &str = "#555555";

/// What the page's `view3d` component shows.
#[derive(Debug, Clone, Serialize)]
pub struct ViewSection {
    /// Number of frames (1: no slider, no play button).
    pub frames: usize,
    /// The frame shown first, and the last frame's index (the slider's maximum).
    pub start: usize,
    pub last: usize,
    /// The canvas's accessible name.
    pub alt: String,
    pub caption: String,
}

/// The unit of the stored coordinates (m): a power of ten five decades below the mechanism's
/// size, so that every coordinate is an integer of at most six or seven digits.
pub fn coordinate_unit(size: f64) -> f64 {
    if !(size.is_finite() && size > 0.0) {
        return 1e-6;
    }
    10f64.powi(size.log10().floor() as i32 - 5)
}

/// `x` to six significant digits, as a JSON number (the shortest text of the rounded value).
fn number(x: f64) -> Value {
    sci(x, 6)
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .map_or(Value::Null, |v| json!(if v == 0.0 { 0.0 } else { v }))
}

/// The data file's text: `window.SCREWKIT_VIEW_DATA = {…};`.
fn data_js(title: &str, v: &ViewFrames, start: usize) -> String {
    let unit = coordinate_unit(v.size);
    let all: Vec<_> = v
        .frames
        .iter()
        .flat_map(|f| f.positions.iter().copied())
        .collect();
    let camera = View::principal(&all);
    let vec =
        |x: &nalgebra::Vector3<f64>, scale: f64| [x.x, x.y, x.z].map(|c| number(snap(c, scale)));
    let quantities: Vec<Value> = v
        .quantities
        .iter()
        .map(|q| {
            let unit = if q.unit == "rad" {
                "deg"
            } else {
                q.unit.as_str()
            };
            json!({ "name": q.name, "unit": unit })
        })
        .collect();
    let frames: Vec<Value> = v
        .frames
        .iter()
        .map(|f| {
            let values: Vec<Value> = f
                .values
                .iter()
                .zip(&v.quantities)
                .map(|(x, q)| number(if q.unit == "rad" { x.to_degrees() } else { *x }))
                .collect();
            let p: Vec<i64> = f
                .positions
                .iter()
                .flat_map(|x| [x.x, x.y, x.z])
                .map(|c| {
                    let i = (c / unit).round();
                    if i.is_finite() { i as i64 } else { 0 }
                })
                .collect();
            json!({ "values": values, "p": p })
        })
        .collect();
    let bodies: Vec<Value> = v
        .bodies
        .iter()
        .enumerate()
        .map(|(b, body)| {
            let ground = v.ground.map(|g| g.index()) == Some(b);
            json!({
                "name": body.name,
                "colour": if ground { GROUND } else { colour(b) },
                "ground": ground,
                "vertices": body.vertices,
                "segments": body.segments.iter().flatten().collect::<Vec<_>>(),
            })
        })
        .collect();
    let doc = json!({
        "title": title,
        "unit": unit,
        "size": number(v.size),
        "camera": {
            "center": vec(&camera.center, v.size),
            "right": vec(&camera.right, 1.0),
            "up": vec(&camera.up, 1.0),
        },
        "start": start,
        "quantities": quantities,
        "vertices": v.vertex_names,
        "bodies": bodies,
        "frames": frames,
    });
    // `<`, `>` and `&` as JSON escapes: a name stays text even if the file were ever inlined.
    let text = doc
        .to_string()
        .replace('<', "\\u003c")
        .replace('>', "\\u003e")
        .replace('&', "\\u0026");
    format!("window.SCREWKIT_VIEW_DATA = {text};\n")
}

/// Write `view.js` and `view-data.js` into `files` and say what the page shows: `title` names
/// the mechanism, `start` the frame shown first, `caption` what the frames are.
pub fn view_files(
    files: &mut ReportFiles,
    title: &str,
    v: &ViewFrames,
    start: usize,
    caption: String,
) -> ViewSection {
    let start = start.min(v.frames.len().saturating_sub(1));
    files.insert("view.js", VIEW_JS);
    files.insert("view-data.js", data_js(title, v, start));
    ViewSection {
        frames: v.frames.len(),
        start,
        last: v.frames.len().saturating_sub(1),
        alt: format!("Interactive 3D view of {title}"),
        caption,
    }
}

/// The generic report's view: the sweep's frames (started at the reference), or the
/// reference alone.
pub fn generic_view(
    files: &mut ReportFiles,
    m: &screwkit_graph::Mechanism,
    v: &ViewFrames,
    sweep: Option<&screwkit_kinematics::input_sweep::Sweep>,
) -> ViewSection {
    let start = (0..v.frames.len())
        .min_by(|&a, &b| {
            let at = |i: usize| v.frames[i].values.first().map_or(0.0, |x| x.abs());
            at(a).total_cmp(&at(b))
        })
        .unwrap_or(0);
    let caption = match sweep {
        Some(s) if v.frames.len() > 1 => format!(
            "The mechanism drawn as its bars (the bodies' members between their joints and points, as in the glTF export) at {} of the sweep's {} samples, {} driven from the reference (shown first); the ground dark. The slider and Play scrub the sweep; hover a bar for its body and the point's coordinates (m, ground frame).",
            v.frames.len(),
            s.samples.len(),
            s.label
        ),
        _ => "The mechanism drawn as its bars (the bodies' members between their joints and points, as in the glTF export) in its reference configuration, the ground dark; hover a bar for its body and the point's coordinates (m, ground frame).".to_string(),
    };
    view_files(files, &m.name, v, start, caption)
}

/// The TSDAM report's view: the deployment in the ring frame, from stowed.
pub fn tsdam_view(
    files: &mut ReportFiles,
    dep: &screwkit_deployable::deployment::Deployment,
    v: &ViewFrames,
) -> ViewSection {
    let caption = format!(
        "The {}-unit ring drawn as its bars (the bodies' members between their hinges and nodes, as in the glTF export) at {} of the deployment's {} samples, stowed (12.54°) to the lock (80°), in the ring frame (origin on the ring axis, Z up the axis, X towards O#1). The slider and Play scrub the deployment; hover a bar for its body and the point's coordinates (m, ring frame).",
        dep.units,
        v.frames.len(),
        dep.times.len()
    );
    view_files(files, "the TSDAM ring", v, 0, caption)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;
    use screwkit_kinematics::view_frames::{ViewBody, ViewFrame, ViewQuantity};

    fn two_frames() -> ViewFrames {
        let p = |x: f64, y: f64| Vector3::new(x, y, 0.0);
        ViewFrames {
            bodies: vec![
                ViewBody {
                    name: "frame".into(),
                    vertices: vec![0, 1],
                    segments: vec![[0, 1]],
                },
                ViewBody {
                    name: "</script><b>crank".into(),
                    vertices: vec![0, 2],
                    segments: vec![[0, 2]],
                },
            ],
            ground: Some(screwkit_graph::BodyId::new(0)),
            vertex_names: vec!["O".into(), "Q".into(), "A".into()],
            quantities: vec![ViewQuantity {
                name: "O".into(),
                unit: "rad".into(),
            }],
            frames: vec![
                ViewFrame {
                    values: vec![0.0],
                    positions: vec![p(0.0, 0.0), p(0.1, 0.0), p(0.04, 0.0)],
                },
                ViewFrame {
                    values: vec![std::f64::consts::FRAC_PI_2],
                    positions: vec![p(0.0, 0.0), p(0.1, 0.0), p(0.0, 0.04)],
                },
            ],
            size: 0.1077,
        }
    }

    #[test]
    fn coordinates_are_integers_of_six_digits() {
        assert_eq!(coordinate_unit(0.1077), 1e-6);
        assert_eq!(coordinate_unit(3.2), 1e-5);
        assert_eq!(coordinate_unit(0.0), 1e-6);
        let js = data_js("four-bar", &two_frames(), 1);
        let json = js
            .strip_prefix("window.SCREWKIT_VIEW_DATA = ")
            .and_then(|s| s.strip_suffix(";\n"))
            .expect("one assignment");
        let doc: Value = serde_json::from_str(json).expect("JSON");
        assert_eq!(
            doc["frames"][0]["p"],
            json!([0, 0, 0, 100000, 0, 0, 40000, 0, 0])
        );
        assert_eq!(
            doc["frames"][1]["p"],
            json!([0, 0, 0, 100000, 0, 0, 0, 40000, 0])
        );
        // Radians are shown in degrees.
        assert_eq!(doc["frames"][1]["values"], json!([90.0]));
        assert_eq!(doc["quantities"][0]["unit"], "deg");
        assert_eq!(doc["bodies"][0]["ground"], true);
        assert_eq!(doc["bodies"][0]["colour"], GROUND);
        assert_eq!(doc["bodies"][1]["segments"], json!([0, 2]));
        assert_eq!(doc["start"], 1);
        // A name is JSON text in a script file, never markup: `<` is escaped, and the page
        // never inlines this file anyway.
        assert_eq!(doc["bodies"][1]["name"], "</script><b>crank");
        assert!(
            !js.contains('<') && js.contains("\\u003c/script\\u003e"),
            "{js}"
        );
    }

    #[test]
    fn the_files_and_the_section() {
        let mut files = ReportFiles::new();
        let s = view_files(&mut files, "m", &two_frames(), 7, "c".into());
        assert_eq!((s.frames, s.start), (2, 1));
        assert_eq!(files.get("view.js"), Some(VIEW_JS.as_bytes()));
        assert!(files.get("view-data.js").is_some());
        // Offline: the renderer names no URL.
        assert!(!VIEW_JS.contains("http"), "view.js names a URL");
        assert!(!VIEW_JS.contains("fetch("));
    }
}
