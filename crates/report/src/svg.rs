//! A small SVG writer for the drawings plotters does not do well (the topology graph, the
//! mechanism projection): fixed coordinate format, escaped text, no external reference.

use crate::format::fixed;

/// Escape text for SVG/HTML element content and attribute values.
pub use screwkit_graph::equations::mathml_escape as escape;

/// The SVG namespace: the one `http` string a standalone SVG file carries (a name, never
/// fetched).
pub const SVG_NAMESPACE: &str = "http://www.w3.org/2000/svg";

/// The font stack of every figure: the viewer's own sans-serif (no web font).
pub const FONT: &str = "sans-serif";

/// A colour-blind-safe palette (Okabe & Ito), without its yellow (unreadable on white).
pub const PALETTE: [&str; 7] = [
    "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000",
];

/// The colour of series `i`, cycling through [`PALETTE`].
pub fn colour(i: usize) -> &'static str {
    PALETTE[i % PALETTE.len()]
}

/// Coordinates with one decimal: enough for a screen, and the same bytes every time.
pub fn n(x: f64) -> String {
    fixed(x, 1)
}

/// An estimate of the width of `text` at `size` px in a sans-serif font (for layout only; the
/// viewer lays the text out).
pub fn text_width(text: &str, size: f64) -> f64 {
    text.chars()
        .map(|c| match c {
            'i' | 'j' | 'l' | '.' | ',' | ':' | ';' | '|' | '!' | '\'' | ' ' => 0.3,
            'm' | 'w' | 'M' | 'W' => 0.85,
            'A'..='Z' => 0.68,
            '0'..='9' => 0.56,
            _ => 0.55,
        })
        .sum::<f64>()
        * size
}

/// How text is anchored horizontally.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Anchor {
    Start,
    Middle,
    End,
}

impl Anchor {
    fn name(self) -> &'static str {
        match self {
            Anchor::Start => "start",
            Anchor::Middle => "middle",
            Anchor::End => "end",
        }
    }
}

/// An SVG document under construction.
#[derive(Debug, Clone)]
pub struct Svg {
    width: f64,
    height: f64,
    title: String,
    body: String,
}

impl Svg {
    /// A `width`×`height` px drawing whose `<title>` (and accessible name) is `title`.
    pub fn new(width: f64, height: f64, title: &str) -> Self {
        Self {
            width,
            height,
            title: title.to_string(),
            body: String::new(),
        }
    }

    /// A straight line; `dash` is an SVG dash array such as `"6 3"`.
    #[allow(clippy::too_many_arguments)]
    pub fn line(
        &mut self,
        (x1, y1): (f64, f64),
        (x2, y2): (f64, f64),
        stroke: &str,
        width: f64,
        dash: Option<&str>,
        opacity: f64,
    ) {
        self.body.push_str(&format!(
            "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{stroke}\" stroke-width=\"{}\"{}{} stroke-linecap=\"round\"/>\n",
            n(x1),
            n(y1),
            n(x2),
            n(y2),
            n(width),
            dash_attr(dash),
            opacity_attr(opacity),
        ));
    }

    /// A path from its `d` attribute (built with [`n`]).
    pub fn path(
        &mut self,
        d: &str,
        stroke: &str,
        width: f64,
        fill: &str,
        dash: Option<&str>,
        opacity: f64,
    ) {
        self.body.push_str(&format!(
            "<path d=\"{d}\" stroke=\"{stroke}\" stroke-width=\"{}\" fill=\"{fill}\"{}{} stroke-linejoin=\"round\" stroke-linecap=\"round\"/>\n",
            n(width),
            dash_attr(dash),
            opacity_attr(opacity),
        ));
    }

    /// A polyline through `points`.
    pub fn polyline(
        &mut self,
        points: &[(f64, f64)],
        stroke: &str,
        width: f64,
        dash: Option<&str>,
        opacity: f64,
    ) {
        if points.len() < 2 {
            return;
        }
        let pts: Vec<String> = points
            .iter()
            .map(|(x, y)| format!("{},{}", n(*x), n(*y)))
            .collect();
        self.body.push_str(&format!(
            "<polyline points=\"{}\" stroke=\"{stroke}\" stroke-width=\"{}\" fill=\"none\"{}{} stroke-linejoin=\"round\" stroke-linecap=\"round\"/>\n",
            pts.join(" "),
            n(width),
            dash_attr(dash),
            opacity_attr(opacity),
        ));
    }

    /// A closed polygon.
    pub fn polygon(
        &mut self,
        points: &[(f64, f64)],
        stroke: &str,
        width: f64,
        fill: &str,
        fill_opacity: f64,
    ) {
        let pts: Vec<String> = points
            .iter()
            .map(|(x, y)| format!("{},{}", n(*x), n(*y)))
            .collect();
        self.body.push_str(&format!(
            "<polygon points=\"{}\" stroke=\"{stroke}\" stroke-width=\"{}\" fill=\"{fill}\" fill-opacity=\"{}\" stroke-linejoin=\"round\"/>\n",
            pts.join(" "),
            n(width),
            fixed(fill_opacity, 2),
        ));
    }

    pub fn circle(&mut self, (cx, cy): (f64, f64), r: f64, fill: &str, stroke: &str, width: f64) {
        self.body.push_str(&format!(
            "<circle cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"{fill}\" stroke=\"{stroke}\" stroke-width=\"{}\"/>\n",
            n(cx),
            n(cy),
            n(r),
            n(width),
        ));
    }

    /// A rectangle with rounded corners of radius `rx`.
    #[allow(clippy::too_many_arguments)]
    pub fn rect(
        &mut self,
        (x, y): (f64, f64),
        (w, h): (f64, f64),
        rx: f64,
        fill: &str,
        stroke: &str,
        width: f64,
        fill_opacity: f64,
    ) {
        self.body.push_str(&format!(
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" rx=\"{}\" fill=\"{fill}\" fill-opacity=\"{}\" stroke=\"{stroke}\" stroke-width=\"{}\"/>\n",
            n(x),
            n(y),
            n(w),
            n(h),
            n(rx),
            fixed(fill_opacity, 2),
            n(width),
        ));
    }

    /// Text whose baseline-centre (or start/end) is at `(x, y)`; the text is escaped.
    pub fn text(
        &mut self,
        (x, y): (f64, f64),
        text: &str,
        size: f64,
        anchor: Anchor,
        fill: &str,
        bold: bool,
    ) {
        self.body.push_str(&format!(
            "<text x=\"{}\" y=\"{}\" font-size=\"{}\" text-anchor=\"{}\" fill=\"{fill}\"{}>{}</text>\n",
            n(x),
            n(y),
            n(size),
            anchor.name(),
            if bold { " font-weight=\"bold\"" } else { "" },
            escape(text),
        ));
    }

    /// Text with a white halo, readable over lines.
    pub fn label(&mut self, (x, y): (f64, f64), text: &str, size: f64, anchor: Anchor, fill: &str) {
        self.body.push_str(&format!(
            "<text x=\"{}\" y=\"{}\" font-size=\"{}\" text-anchor=\"{}\" fill=\"{fill}\" stroke=\"#ffffff\" stroke-width=\"3\" paint-order=\"stroke\" stroke-linejoin=\"round\">{}</text>\n",
            n(x),
            n(y),
            n(size),
            anchor.name(),
            escape(text),
        ));
    }

    /// Raw markup (already escaped and formatted by the caller), e.g. SMIL `<animate>` elements.
    pub fn raw(&mut self, markup: &str) {
        self.body.push_str(markup);
    }

    /// The finished document: namespace, size, view box, `<title>`, white background.
    pub fn finish(self) -> String {
        format!(
            "<svg xmlns=\"{SVG_NAMESPACE}\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"{FONT}\" role=\"img\" aria-label=\"{title}\">\n<title>{title}</title>\n<rect x=\"0\" y=\"0\" width=\"{w}\" height=\"{h}\" fill=\"#ffffff\"/>\n{body}</svg>\n",
            w = n(self.width),
            h = n(self.height),
            title = escape(&self.title),
            body = self.body,
        )
    }
}

fn dash_attr(dash: Option<&str>) -> String {
    dash.map(|d| format!(" stroke-dasharray=\"{d}\""))
        .unwrap_or_default()
}

fn opacity_attr(opacity: f64) -> String {
    if opacity >= 1.0 {
        String::new()
    } else {
        format!(" stroke-opacity=\"{}\"", fixed(opacity, 2))
    }
}

/// Axis-aligned boxes of placed labels, to keep new labels off them.
#[derive(Debug, Clone, Default)]
pub struct Occupied {
    boxes: Vec<[f64; 4]>,
}

impl Occupied {
    /// Mark `[x0, y0, x1, y1]` as taken.
    pub fn add(&mut self, b: [f64; 4]) {
        self.boxes.push(b);
    }

    /// Whether `b` overlaps anything taken.
    pub fn hits(&self, b: &[f64; 4]) -> bool {
        self.boxes
            .iter()
            .any(|o| b[0] < o[2] && o[0] < b[2] && b[1] < o[3] && o[1] < b[3])
    }

    /// The box of a label of `text` at `size` with its anchor at `(x, y)` (baseline).
    pub fn text_box(x: f64, y: f64, text: &str, size: f64, anchor: Anchor) -> [f64; 4] {
        let w = text_width(text, size);
        let x0 = match anchor {
            Anchor::Start => x,
            Anchor::Middle => x - w / 2.0,
            Anchor::End => x - w,
        };
        [x0 - 2.0, y - size * 0.8, x0 + w + 2.0, y + size * 0.25]
    }

    /// Place a label near `(x, y)`: the first of the candidate offsets (in order) whose box is
    /// free and inside `bounds`, else the first candidate. Returns the anchor point and
    /// anchor, and marks the box taken.
    pub fn place(
        &mut self,
        (x, y): (f64, f64),
        text: &str,
        size: f64,
        candidates: &[(f64, f64)],
        bounds: [f64; 4],
    ) -> ((f64, f64), Anchor) {
        let mut first = None;
        for &(dx, dy) in candidates {
            let anchor = if dx > 1.0 {
                Anchor::Start
            } else if dx < -1.0 {
                Anchor::End
            } else {
                Anchor::Middle
            };
            // Vertical offsets move the text's middle, not its baseline.
            let p = (x + dx, y + dy + size * 0.35);
            let b = Self::text_box(p.0, p.1, text, size, anchor);
            if first.is_none() {
                first = Some((p, anchor, b));
            }
            let inside =
                b[0] >= bounds[0] && b[1] >= bounds[1] && b[2] <= bounds[2] && b[3] <= bounds[3];
            if inside && !self.hits(&b) {
                self.add(b);
                return (p, anchor);
            }
        }
        let (p, anchor, b) = first.expect("at least one candidate");
        self.add(b);
        (p, anchor)
    }
}

/// Offsets around a point at radius `r` and `2r`, in the order right, up-right, up, up-left,
/// left, down-left, down, down-right: the candidates for [`Occupied::place`].
pub fn ring_offsets(r: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(24);
    for k in [1.0, 1.8, 2.8] {
        for i in 0..8 {
            let a = std::f64::consts::FRAC_PI_4 * f64::from(i);
            out.push((k * r * a.cos(), -k * r * a.sin()));
        }
    }
    out
}

/// Offsets for a label near `(x, y)` that prefer the direction `(ux, uy)` (a unit vector
/// pointing away from what the label belongs to), then the ring.
pub fn preferred_offsets(r: f64, (ux, uy): (f64, f64)) -> Vec<(f64, f64)> {
    let mut out = vec![(r * ux, r * uy), (1.8 * r * ux, 1.8 * r * uy)];
    // Ring offsets sorted by how well they agree with the preferred direction.
    let mut ring = ring_offsets(r);
    ring.sort_by(|a, b| {
        let sa = -(a.0 * ux + a.1 * uy) / (a.0.hypot(a.1)) + a.0.hypot(a.1) / r * 0.4;
        let sb = -(b.0 * ux + b.1 * uy) / (b.0.hypot(b.1)) + b.0.hypot(b.1) / r * 0.4;
        sa.total_cmp(&sb)
    });
    out.extend(ring);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_escaped_and_namespace_is_the_only_url() {
        let mut s = Svg::new(100.0, 50.0, "a <b> & \"c\"");
        s.text(
            (10.0, 10.0),
            "<script>alert(1)</script>",
            12.0,
            Anchor::Start,
            "#000",
            false,
        );
        let out = s.finish();
        assert!(!out.contains("<script>"));
        assert!(out.contains("&lt;script&gt;"));
        assert!(out.contains("a &lt;b&gt; &amp; &quot;c&quot;"));
        assert_eq!(out.matches("http").count(), 1);
    }

    #[test]
    fn placement_avoids_taken_boxes() {
        let mut o = Occupied::default();
        let bounds = [0.0, 0.0, 500.0, 500.0];
        let (a, _) = o.place((100.0, 100.0), "J1", 12.0, &ring_offsets(8.0), bounds);
        let (b, _) = o.place((100.0, 100.0), "J1", 12.0, &ring_offsets(8.0), bounds);
        assert_ne!(a, b);
    }
}
