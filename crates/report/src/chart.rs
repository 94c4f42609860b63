//! Charts as SVG, drawn with plotters' SVG backend.
//!
//! Every chart has a title, axis labels that carry their units and a legend. The legend is
//! drawn in its own column beside the plot, so it never covers data. Text is laid out by the
//! viewer (plotters is built without a font backend: its text metrics are estimates, which is
//! all an SVG can have), in the viewer's own sans-serif.

use crate::ReportError;
use crate::format::{sci, sig, snap};
use crate::svg::{FONT, PALETTE};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Size of every chart (px) and of its legend column.
pub const WIDTH: u32 = 760;
pub const HEIGHT: u32 = 400;
pub(crate) const LEGEND: u32 = 190;

/// plotters escapes `& < > " '` in text, but passes control characters through, which XML
/// forbids: the only ones in a chart come from user text (ids in a legend), and become U+FFFD.
pub(crate) fn xml_chars(svg: String) -> String {
    match screwkit_graph::equations::replace_controls(&svg) {
        std::borrow::Cow::Borrowed(_) => svg,
        std::borrow::Cow::Owned(clean) => clean,
    }
}

/// The colour of series `i` as plotters wants it.
pub fn rgb(i: usize) -> RGBColor {
    hex(PALETTE[i % PALETTE.len()])
}

fn hex(s: &str) -> RGBColor {
    let v = u32::from_str_radix(s.trim_start_matches('#'), 16).unwrap_or(0);
    RGBColor((v >> 16) as u8, (v >> 8) as u8, v as u8)
}

pub(crate) const GRID_LIGHT: RGBColor = RGBColor(240, 240, 240);
pub(crate) const GRID_BOLD: RGBColor = RGBColor(215, 215, 215);
pub(crate) const GREY: RGBColor = RGBColor(120, 120, 120);

/// One line of a [`LineChart`].
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Shown in the legend.
    pub name: String,
    pub points: Vec<(f64, f64)>,
    /// Palette index of the line; `None`: the series' index.
    pub colour: Option<usize>,
    /// Line pattern (0 solid, 1 dashed, 2 dotted); `None`: cycling with the series' index.
    pub pattern: Option<usize>,
}

impl Series {
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            name: name.into(),
            points,
            colour: None,
            pattern: None,
        }
    }

    /// The same series drawn in palette colour `colour` with line pattern `pattern`.
    pub fn styled(mut self, colour: usize, pattern: usize) -> Self {
        self.colour = Some(colour);
        self.pattern = Some(pattern % DASHES.len());
        self
    }

    fn colour_index(&self, i: usize) -> usize {
        self.colour.unwrap_or(i)
    }

    fn pattern_index(&self, i: usize) -> usize {
        self.pattern.unwrap_or_else(|| line_style(i))
    }
}

/// Lines of y against x.
#[derive(Debug, Clone, PartialEq)]
pub struct LineChart {
    pub title: String,
    /// With its unit: `"input O2 from the reference (deg)"`.
    pub x_label: String,
    /// With its unit: `"position (m)"`.
    pub y_label: String,
    pub series: Vec<Series>,
    /// A vertical marker line, with its legend text (e.g. the reference configuration).
    pub x_marker: Option<(f64, String)>,
    /// The smallest y span shown (a constant series otherwise fills the plot with noise).
    pub min_y_span: f64,
}

impl LineChart {
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            x_marker: None,
            min_y_span: 0.0,
        }
    }

    /// The chart as an SVG document.
    pub fn to_svg(&self) -> Result<String, ReportError> {
        let fail = |e: &dyn std::fmt::Display| ReportError::Chart {
            chart: self.title.clone(),
            message: e.to_string(),
        };
        let finite = |v: f64| v.is_finite();
        let xs: Vec<f64> = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.0))
            .filter(|v| finite(*v))
            .chain(self.x_marker.as_ref().map(|m| m.0))
            .collect();
        let ys: Vec<f64> = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1))
            .filter(|v| finite(*v))
            .collect();
        let (x0, x1) = padded_range(&xs, 0.0, 0.0);
        let (y0, y1) = padded_range(&ys, 0.05, self.min_y_span);

        let mut out = String::new();
        {
            let root = SVGBackend::with_string(&mut out, (WIDTH, HEIGHT)).into_drawing_area();
            root.fill(&WHITE).map_err(|e| fail(&e))?;
            let body = root
                .titled(&self.title, (FONT, 17).into_font().style(FontStyle::Bold))
                .map_err(|e| fail(&e))?;
            let (plot, legend) = body.split_horizontally(WIDTH - LEGEND);
            let mut chart = ChartBuilder::on(&plot)
                .margin_left(8)
                .margin_right(16)
                .margin_top(6)
                .margin_bottom(8)
                .x_label_area_size(46)
                .y_label_area_size(78)
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(|e| fail(&e))?;
            // Tick values carry roundoff (-2.8e-17 for 0): snap it against the axis span.
            let (xspan, yspan) = (x1 - x0, y1 - y0);
            let xfmt = move |v: &f64| sig(snap(*v, xspan), 4);
            let yfmt = move |v: &f64| sig(snap(*v, yspan), 4);
            chart
                .configure_mesh()
                .x_desc(self.x_label.as_str())
                .y_desc(self.y_label.as_str())
                .axis_desc_style((FONT, 14))
                .label_style((FONT, 12))
                .light_line_style(GRID_LIGHT)
                .bold_line_style(GRID_BOLD)
                .x_label_formatter(&xfmt)
                .y_label_formatter(&yfmt)
                .x_labels(9)
                .y_labels(7)
                .draw()
                .map_err(|e| fail(&e))?;
            let mut entries: Vec<LegendEntry> = Vec::new();
            if let Some((x, label)) = &self.x_marker {
                chart
                    .draw_series(DashedLineSeries::new(
                        [(*x, y0), (*x, y1)],
                        5,
                        4,
                        GREY.stroke_width(1),
                    ))
                    .map_err(|e| fail(&e))?;
                entries.push(LegendEntry::dashed(label, GREY));
            }
            // Solid, then dashed, then dotted (see `line_style`), so that a line drawn over an
            // equal one leaves it visible through its gaps.
            let mut order: Vec<usize> = (0..self.series.len()).collect();
            order.sort_by_key(|&i| (self.series[i].pattern_index(i), i));
            for &i in &order {
                let s = &self.series[i];
                let c = rgb(s.colour_index(i));
                let points: Vec<(f64, f64)> = s
                    .points
                    .iter()
                    .copied()
                    .filter(|p| finite(p.0) && finite(p.1))
                    .collect();
                match s.pattern_index(i) {
                    0 => chart
                        .draw_series(LineSeries::new(points, c.stroke_width(2)))
                        .map(|_| ()),
                    k => {
                        let (on, off) = DASHES[k];
                        chart
                            .draw_series(DashedLineSeries::new(points, on, off, c.stroke_width(2)))
                            .map(|_| ())
                    }
                }
                .map_err(|e| fail(&e))?;
            }
            for (i, s) in self.series.iter().enumerate() {
                entries.push(LegendEntry::new(
                    &s.name,
                    rgb(s.colour_index(i)),
                    Mark::Pattern(s.pattern_index(i)),
                ));
            }
            draw_legend(&legend, &entries).map_err(|e| fail(&e))?;
            root.present().map_err(|e| fail(&e))?;
        }
        Ok(xml_chars(out))
    }
}

/// The singular values of a constraint matrix on a log scale, with the rank tolerance and the
/// gap between the smallest kept and the largest dropped value marked.
#[derive(Debug, Clone, PartialEq)]
pub struct SpectrumChart {
    pub title: String,
    /// σ_i / σ_max, decreasing.
    pub values: Vec<f64>,
    /// The relative threshold: values above it count in the rank.
    pub tolerance: f64,
    pub rank: usize,
}

impl SpectrumChart {
    /// The chart as an SVG document.
    pub fn to_svg(&self) -> Result<String, ReportError> {
        let fail = |e: &dyn std::fmt::Display| ReportError::Chart {
            chart: self.title.clone(),
            message: e.to_string(),
        };
        let n = self.values.len().max(1);
        let smallest = self
            .values
            .iter()
            .copied()
            .filter(|v| *v > 0.0 && v.is_finite())
            .fold(self.tolerance, f64::min);
        // Ten below the smallest positive value, at most 1e-20: values under it (and exact
        // zeros) are drawn on the floor with their own marker.
        let floor = 10f64.powi((smallest.log10().floor() as i32 - 1).max(-20));
        let top = 3.0;
        let mut out = String::new();
        {
            let root = SVGBackend::with_string(&mut out, (WIDTH, HEIGHT)).into_drawing_area();
            root.fill(&WHITE).map_err(|e| fail(&e))?;
            let body = root
                .titled(&self.title, (FONT, 17).into_font().style(FontStyle::Bold))
                .map_err(|e| fail(&e))?;
            let (plot, legend) = body.split_horizontally(WIDTH - LEGEND);
            let x1 = n as f64 + 0.5;
            let mut chart = ChartBuilder::on(&plot)
                .margin_left(8)
                .margin_right(16)
                .margin_top(6)
                .margin_bottom(8)
                .x_label_area_size(46)
                .y_label_area_size(78)
                .build_cartesian_2d(0.5f64..x1, (floor..top).log_scale())
                .map_err(|e| fail(&e))?;
            let xfmt = |v: &f64| {
                if (v - v.round()).abs() < 1e-6 && *v >= 1.0 {
                    format!("{}", v.round() as i64)
                } else {
                    String::new()
                }
            };
            let yfmt = |v: &f64| sci(*v, 1);
            chart
                .configure_mesh()
                .x_desc("index i of the singular value (largest first)")
                .y_desc("σᵢ / σ_max (log scale, dimensionless)")
                .axis_desc_style((FONT, 14))
                .label_style((FONT, 12))
                .light_line_style(GRID_LIGHT)
                .bold_line_style(GRID_BOLD)
                .x_label_formatter(&xfmt)
                .y_label_formatter(&yfmt)
                .x_labels(n.min(12) + 1)
                .y_labels(12)
                .draw()
                .map_err(|e| fail(&e))?;
            let kept_c = rgb(0);
            let dropped_c = rgb(1);
            let tol_c = RGBColor(150, 0, 0);
            let mut entries = Vec::new();
            chart
                .draw_series(DashedLineSeries::new(
                    [(0.5, self.tolerance), (x1, self.tolerance)],
                    6,
                    4,
                    tol_c.stroke_width(2),
                ))
                .map_err(|e| fail(&e))?;
            entries.push(LegendEntry::dashed(
                &format!("tolerance {}", sci(self.tolerance, 1)),
                tol_c,
            ));
            let kept: Vec<(f64, f64)> = self
                .values
                .iter()
                .enumerate()
                .take(self.rank)
                .map(|(i, v)| ((i + 1) as f64, v.max(floor)))
                .collect();
            let dropped: Vec<(f64, f64)> = self
                .values
                .iter()
                .enumerate()
                .skip(self.rank)
                .filter(|(_, v)| **v > floor)
                .map(|(i, v)| ((i + 1) as f64, *v))
                .collect();
            let under: Vec<(f64, f64)> = self
                .values
                .iter()
                .enumerate()
                .skip(self.rank)
                .filter(|(_, v)| **v <= floor)
                .map(|(i, _)| ((i + 1) as f64, floor))
                .collect();
            chart
                .draw_series(kept.iter().map(|p| Circle::new(*p, 5, kept_c.filled())))
                .map_err(|e| fail(&e))?;
            entries.push(LegendEntry::dot(
                &format!("kept: {} (the rank)", self.rank),
                kept_c,
            ));
            if !dropped.is_empty() || !under.is_empty() {
                chart
                    .draw_series(
                        dropped
                            .iter()
                            .map(|p| Cross::new(*p, 5, dropped_c.stroke_width(2))),
                    )
                    .map_err(|e| fail(&e))?;
                entries.push(LegendEntry::cross(
                    &format!("dropped: {}", self.values.len() - self.rank),
                    dropped_c,
                ));
            }
            if !under.is_empty() {
                chart
                    .draw_series(
                        under
                            .iter()
                            .map(|p| TriangleMarker::new(*p, 6, dropped_c.filled())),
                    )
                    .map_err(|e| fail(&e))?;
                entries.push(LegendEntry::triangle(
                    &format!("≤ {} (on the axis)", sci(floor, 1)),
                    dropped_c,
                ));
            }
            // The gap: a bracket between the smallest kept and the largest dropped value.
            if self.rank > 0 && self.rank < self.values.len() {
                let hi = self.values[self.rank - 1].max(floor);
                let lo = self.values[self.rank].max(floor);
                let x = self.rank as f64 + 0.5;
                let gap_c = RGBColor(60, 60, 60);
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(x - 0.12, hi), (x, hi), (x, lo), (x - 0.12, lo)],
                        gap_c.stroke_width(2),
                    )))
                    .map_err(|e| fail(&e))?;
                let ratio = if lo > 0.0 { hi / lo } else { f64::INFINITY };
                let mid = (hi * lo).sqrt();
                let text = if self.values[self.rank] > 0.0 {
                    format!("gap ×{}", sci(ratio, 2))
                } else {
                    "gap: dropped values are 0".to_string()
                };
                chart
                    .draw_series(std::iter::once(Text::new(
                        text,
                        (x + 0.08, mid),
                        TextStyle::from((FONT, 12).into_font())
                            .color(&gap_c)
                            .pos(Pos::new(HPos::Left, VPos::Center)),
                    )))
                    .map_err(|e| fail(&e))?;
                entries.push(LegendEntry::line("gap: kept / dropped", gap_c));
            }
            draw_legend(&legend, &entries).map_err(|e| fail(&e))?;
            root.present().map_err(|e| fail(&e))?;
        }
        Ok(xml_chars(out))
    }
}

/// `(min, max)` of `values`, padded by `pad` of the span on each side, and at least
/// `min_span` wide; `(-1, 1)` when there is nothing.
fn padded_range(values: &[f64], pad: f64, min_span: f64) -> (f64, f64) {
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !lo.is_finite() || !hi.is_finite() {
        return (-1.0, 1.0);
    }
    let mut span = hi - lo;
    let (mut lo, mut hi) = (lo, hi);
    let floor = min_span.max(1e-9 * lo.abs().max(hi.abs())).max(1e-12);
    if span < floor {
        let mid = 0.5 * (lo + hi);
        lo = mid - floor / 2.0;
        hi = mid + floor / 2.0;
        span = floor;
    }
    (lo - pad * span, hi + pad * span)
}

/// Dash patterns (on, off) in px: solid, dashed, dotted.
const DASHES: [(i32, i32); 3] = [(0, 0), (9, 5), (3, 4)];

/// The line pattern of series `i`: solid, dashed, dotted in turn (as well as its colour), so that
/// equal series — x, y, z of a point that does not move, say — stay distinguishable.
fn line_style(i: usize) -> usize {
    i % DASHES.len()
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mark {
    Line,
    Dashed,
    /// The line pattern of [`line_style`].
    Pattern(usize),
    Dot,
    Cross,
    Triangle,
}

pub(crate) struct LegendEntry {
    text: String,
    colour: RGBColor,
    mark: Mark,
}

impl LegendEntry {
    pub(crate) fn line(text: &str, colour: RGBColor) -> Self {
        Self::new(text, colour, Mark::Line)
    }
    pub(crate) fn dashed(text: &str, colour: RGBColor) -> Self {
        Self::new(text, colour, Mark::Dashed)
    }
    pub(crate) fn dot(text: &str, colour: RGBColor) -> Self {
        Self::new(text, colour, Mark::Dot)
    }
    fn cross(text: &str, colour: RGBColor) -> Self {
        Self::new(text, colour, Mark::Cross)
    }
    pub(crate) fn triangle(text: &str, colour: RGBColor) -> Self {
        Self::new(text, colour, Mark::Triangle)
    }
    fn new(text: &str, colour: RGBColor, mark: Mark) -> Self {
        Self {
            text: text.to_string(),
            colour,
            mark,
        }
    }
}

/// The legend, in its own column: a heading, then one row per entry (long names are cut
/// with an ellipsis so that they stay inside the column).
pub(crate) fn draw_legend(
    area: &DrawingArea<SVGBackend, Shift>,
    entries: &[LegendEntry],
) -> Result<(), DrawingAreaErrorKind<std::io::Error>> {
    let left = 6;
    let mut y = 22;
    area.draw(&Text::new(
        "Legend",
        (left, y),
        TextStyle::from((FONT, 14).into_font().style(FontStyle::Bold))
            .pos(Pos::new(HPos::Left, VPos::Center)),
    ))?;
    y += 22;
    let max_chars = 24;
    for e in entries {
        let (x0, x1) = (left, left + 26);
        let style = e.colour.stroke_width(2);
        match e.mark {
            Mark::Line => area.draw(&PathElement::new(vec![(x0, y), (x1, y)], style))?,
            Mark::Dashed => {
                for k in 0..3 {
                    let a = x0 + k * 10;
                    area.draw(&PathElement::new(vec![(a, y), (a + 6, y)], style))?;
                }
            }
            Mark::Pattern(0) => area.draw(&PathElement::new(vec![(x0, y), (x1, y)], style))?,
            Mark::Pattern(k) => {
                let (on, off) = DASHES[k];
                let mut a = x0;
                while a < x1 {
                    area.draw(&PathElement::new(
                        vec![(a, y), ((a + on).min(x1), y)],
                        style,
                    ))?;
                    a += on + off;
                }
            }
            Mark::Dot => area.draw(&Circle::new((x0 + 13, y), 5, e.colour.filled()))?,
            Mark::Cross => area.draw(&Cross::new((x0 + 13, y), 5, style))?,
            Mark::Triangle => {
                area.draw(&TriangleMarker::new((x0 + 13, y), 6, e.colour.filled()))?
            }
        }
        let text: String = if e.text.chars().count() > max_chars {
            let mut t: String = e.text.chars().take(max_chars - 1).collect();
            t.push('…');
            t
        } else {
            e.text.clone()
        };
        area.draw(&Text::new(
            text,
            (x1 + 8, y),
            TextStyle::from((FONT, 13).into_font()).pos(Pos::new(HPos::Left, VPos::Center)),
        ))?;
        y += 24;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chart() -> LineChart {
        let mut c = LineChart::new("Position of P", "input O2 (deg)", "position (m)");
        c.series.push(Series::new(
            "x of P",
            (0..20)
                .map(|i| (f64::from(i), f64::from(i).sin()))
                .collect(),
        ));
        c.series
            .push(Series::new("z of <P&\"Q\">", vec![(0.0, 0.0), (19.0, 0.0)]));
        c.series.push(Series::new(
            "y of R\u{1}\u{1b}",
            vec![(0.0, 1.0), (19.0, 1.0)],
        ));
        c.x_marker = Some((0.0, "reference".to_string()));
        c
    }

    #[test]
    fn line_chart_has_title_axes_and_legend() {
        let svg = chart().to_svg().unwrap();
        for text in [
            "Position of P",
            "input O2 (deg)",
            "position (m)",
            "Legend",
            "x of P",
            "reference",
        ] {
            assert!(svg.contains(text), "{text} missing");
        }
        assert!(svg.contains("z of &lt;P&amp;"), "legend text escaped");
        assert!(!svg.contains("<P&"));
        assert!(
            svg.contains("y of R\u{FFFD}\u{FFFD}"),
            "control characters replaced"
        );
        assert!(!svg.contains(['\u{1}', '\u{1b}']));
        assert_eq!(svg.matches("http").count(), 1, "only the SVG namespace");
        assert_eq!(svg, chart().to_svg().unwrap(), "deterministic");
    }

    #[test]
    fn spectrum_chart_marks_tolerance_and_gap() {
        let c = SpectrumChart {
            title: "Singular values".into(),
            values: vec![1.0, 0.4, 0.23, 6e-17, 0.0],
            tolerance: 1e-9,
            rank: 3,
        };
        let svg = c.to_svg().unwrap();
        for text in [
            "Singular values",
            "index i",
            "σᵢ / σ_max",
            "Legend",
            "tolerance 1e-9",
            "kept: 3",
            "gap ×",
        ] {
            assert!(svg.contains(text), "{text} missing");
        }
    }

    #[test]
    fn ranges() {
        assert_eq!(padded_range(&[], 0.05, 0.0), (-1.0, 1.0));
        let (lo, hi) = padded_range(&[0.0, 0.0], 0.0, 0.02);
        assert!((hi - lo - 0.02).abs() < 1e-15);
    }
}
