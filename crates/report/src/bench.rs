//! The page of `screwkit bench --report`: a pure renderer of the benchmark that
//! `screwkit_api::bench` measured ([`ChartData`] and its rows), which it neither times nor
//! recomputes. One log–log chart of the fastest run of each task against joints — screwkit's
//! series solid with dots, the peer's dashed with triangles, the O(n) reference line of slope 1
//! dotted grey — the table of every row, and the CSV beside it.

use crate::chart::{GREY, GRID_BOLD, GRID_LIGHT, HEIGHT, LEGEND, LegendEntry, WIDTH, draw_legend};
use crate::chart::{rgb, xml_chars};
use crate::format::sci;
use crate::html::{Figure, SectionLink, engine, render};
use crate::svg::FONT;
use crate::{ReportError, ReportFiles};
use plotters::prelude::*;
use screwkit_api::bench::output::{ChartData, Row, SCREWKIT, duration};
use serde::Serialize;

const TEMPLATE: (&str, &str) = ("bench.html", include_str!("../templates/bench.html"));

/// The chart's file beside the page.
pub const CHART: &str = "bench.svg";
/// The rows' CSV beside the page.
pub const CSV: &str = "bench.csv";

#[derive(Serialize)]
struct Page<'a> {
    version: &'static str,
    kind: &'static str,
    title: &'a str,
    subtitle: String,
    sections: Vec<SectionLink>,
    figure: Figure,
    method: &'a str,
    head: Vec<String>,
    rows: Vec<Vec<String>>,
    csv: &'static str,
}

/// The colour of a task: the same in every chart of a benchmark.
fn task_colour(task: &str) -> usize {
    ["mobility", "position", "motion", "step"]
        .iter()
        .position(|t| *t == task)
        .unwrap_or(4)
}

/// The log–log chart of `data` as an SVG document.
pub fn bench_chart(data: &ChartData) -> Result<String, ReportError> {
    let title = format!("Time per task against size: {}", data.mechanism);
    let fail = |e: &dyn std::fmt::Display| ReportError::Chart {
        chart: title.clone(),
        message: e.to_string(),
    };
    let points = || data.series.iter().flat_map(|s| s.points.iter().copied());
    if points().next().is_none() {
        return Err(ReportError::Model(
            "the benchmark has no timed row to plot".to_string(),
        ));
    }
    let fold = |f: fn(f64, f64) -> f64, init: f64, pick: fn((f64, f64)) -> f64| {
        points()
            .chain(data.reference.iter().flatten().copied())
            .map(pick)
            .fold(init, f)
    };
    let (x0, x1) = (
        fold(f64::min, f64::INFINITY, |p| p.0),
        fold(f64::max, 0.0, |p| p.0),
    );
    let (y0, y1) = (
        fold(f64::min, f64::INFINITY, |p| p.1),
        fold(f64::max, 0.0, |p| p.1),
    );
    // Whole decades around the data, a little wider than one decade at least.
    let decade_below = |v: f64| 10f64.powf((v.log10() - 0.05).floor());
    let decade_above = |v: f64| 10f64.powf((v.log10() + 0.05).ceil());
    let (x0, x1) = (decade_below(x0), decade_above(x1));
    let (y0, y1) = (decade_below(y0), decade_above(y1));
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| fail(&e))?;
        let body = root
            .titled(&title, (FONT, 17).into_font().style(FontStyle::Bold))
            .map_err(|e| fail(&e))?;
        let (plot, legend) = body.split_horizontally(WIDTH - LEGEND);
        let mut chart = ChartBuilder::on(&plot)
            .margin_left(8)
            .margin_right(16)
            .margin_top(6)
            .margin_bottom(8)
            .x_label_area_size(46)
            .y_label_area_size(78)
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
            .map_err(|e| fail(&e))?;
        let xfmt = |v: &f64| sci_or_whole(*v);
        let yfmt = |v: &f64| duration(*v);
        chart
            .configure_mesh()
            .x_desc("joints (log scale)")
            .y_desc("fastest run (s, log scale)")
            .axis_desc_style((FONT, 14))
            .label_style((FONT, 12))
            .light_line_style(GRID_LIGHT)
            .bold_line_style(GRID_BOLD)
            .x_label_formatter(&xfmt)
            .y_label_formatter(&yfmt)
            .draw()
            .map_err(|e| fail(&e))?;
        let mut entries = Vec::new();
        if let Some([a, b]) = data.reference {
            chart
                .draw_series(DashedLineSeries::new([a, b], 2, 4, GREY.stroke_width(2)))
                .map_err(|e| fail(&e))?;
            entries.push(LegendEntry::dashed("O(n): slope 1", GREY));
        }
        for s in &data.series {
            let colour = rgb(task_colour(s.task));
            let style = colour.stroke_width(2);
            let name = format!("{} ({})", s.task, s.implementation);
            if s.implementation == SCREWKIT {
                chart
                    .draw_series(LineSeries::new(s.points.iter().copied(), style))
                    .map_err(|e| fail(&e))?;
                chart
                    .draw_series(s.points.iter().map(|&p| Circle::new(p, 4, colour.filled())))
                    .map_err(|e| fail(&e))?;
                entries.push(LegendEntry::dot(&name, colour));
            } else {
                chart
                    .draw_series(DashedLineSeries::new(s.points.iter().copied(), 6, 4, style))
                    .map_err(|e| fail(&e))?;
                chart
                    .draw_series(
                        s.points
                            .iter()
                            .map(|&p| TriangleMarker::new(p, 6, colour.filled())),
                    )
                    .map_err(|e| fail(&e))?;
                entries.push(LegendEntry::triangle(&name, colour));
            }
        }
        draw_legend(&legend, &entries).map_err(|e| fail(&e))?;
        root.present().map_err(|e| fail(&e))?;
    }
    Ok(xml_chars(out))
}

/// `index.html`, `bench.svg` and `bench.csv` of a benchmark: `data` and `rows` as
/// `screwkit_api::bench::Bench` made them, `csv` its CSV.
pub fn bench_report(data: &ChartData, rows: &[Row], csv: &str) -> Result<ReportFiles, ReportError> {
    let tera = engine(&[TEMPLATE])?;
    let param = data.param.as_deref();
    // The param's name is user text: tera escapes it as every other cell.
    let mut head: Vec<String> = param.iter().map(|p| p.to_string()).collect();
    head.extend(Row::TIMING_HEADS.map(String::from));
    head.extend(["mobility", "agreement", "note"].map(String::from));
    let u = |x: Option<usize>| x.map_or_else(String::new, |v| v.to_string());
    let cells = rows
        .iter()
        .map(|r| {
            let mut c = Vec::new();
            if param.is_some() {
                c.push(r.value.map_or_else(String::new, sci_or_whole));
            }
            c.extend(r.timing_cells(""));
            c.extend([
                u(r.mobility),
                r.agreement.clone().unwrap_or_default(),
                if r.status == "ok" {
                    r.note.clone()
                } else {
                    format!("failed: {}", r.note)
                },
            ]);
            c
        })
        .collect();
    let page = Page {
        version: env!("CARGO_PKG_VERSION"),
        kind: "Benchmark",
        title: &data.mechanism,
        subtitle: match param {
            Some(p) => format!("{} — varied: {p}", data.file),
            None => data.file.clone(),
        },
        sections: vec![
            SectionLink::new("scaling", "Scaling"),
            SectionLink::new("rows", "Every row"),
        ],
        figure: Figure {
            src: CHART.to_string(),
            alt: format!(
                "log-log chart of the fastest run of each task against joints for {}",
                data.mechanism
            ),
            caption: "The fastest run of each task against the joints, both axes logarithmic: a \
                      series parallel to the O(n) line costs the same per joint at every size; \
                      a steeper one grows faster than the mechanism."
                .to_string(),
        },
        method: &data.method,
        head,
        rows: cells,
        csv: CSV,
    };
    let html = render(&tera, "bench.html", &page)?;
    let mut files = ReportFiles::new();
    files.insert("index.html", html);
    files.insert(CHART, bench_chart(data)?);
    files.insert(CSV, csv);
    Ok(files)
}

fn sci_or_whole(v: f64) -> String {
    if v.fract() == 0.0 && v.abs() < 1e15 {
        format!("{}", v as i64)
    } else {
        sci(v, 3)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use screwkit_api::bench::output::Series;

    fn data() -> ChartData {
        ChartData {
            mechanism: "ring <N>".into(),
            file: "graphs/ring.toml".into(),
            param: Some("units".into()),
            series: vec![
                Series {
                    task: "position",
                    implementation: "screwkit",
                    points: vec![(100.0, 1e-4), (1000.0, 1.1e-3)],
                },
                Series {
                    task: "position",
                    implementation: "numpy",
                    points: vec![(100.0, 1e-3), (1000.0, 5e-3)],
                },
            ],
            reference: Some([(100.0, 1e-4), (1000.0, 1e-3)]),
            method: "timed".into(),
        }
    }

    #[test]
    fn the_chart_has_log_axes_both_implementations_and_the_reference() {
        let svg = bench_chart(&data()).unwrap();
        assert!(svg.starts_with("<svg"), "{svg}");
        assert!(svg.contains("joints (log scale)"));
        assert!(svg.contains("fastest run (s, log scale)"));
        assert!(svg.contains("O(n): slope 1"));
        assert!(svg.contains("position (screwkit)") && svg.contains("position (numpy)"));
        assert!(svg.contains("ring &lt;N&gt;"), "escaped title");
        // Decades, evenly spaced: the labels of log axes.
        for label in [
            "\n100\n",
            "\n1000\n",
            "\n10.0 µs\n",
            "\n100 µs\n",
            "\n1.00 ms\n",
        ] {
            assert!(svg.contains(label), "{label:?} in {svg}");
        }
    }

    #[test]
    fn the_page_escapes_and_lists_every_row_beside_the_files() {
        let row = Row {
            value: Some(4.0),
            joints: Some(100),
            freedoms: Some(100),
            loops: Some(37),
            task: "position",
            implementation: "screwkit",
            runs: Some(5),
            min_s: Some(1e-4),
            median_s: Some(1.2e-4),
            mean_s: Some(1.3e-4),
            max_s: Some(2e-4),
            mobility: None,
            agreement: None,
            status: "ok",
            note: "<b>".into(),
        };
        let files = bench_report(&data(), &[row], "a,b\n").unwrap();
        let html = String::from_utf8(files.get("index.html").unwrap().to_vec()).unwrap();
        assert!(
            html.contains("ring &lt;N&gt;") && !html.contains("<b>"),
            "{html}"
        );
        assert!(
            html.contains("<td>100 µs</td>") && html.contains("<td>1.00 µs</td>"),
            "{html}"
        );
        assert!(html.contains("src=\"bench.svg\"") && html.contains("href=\"bench.csv\""));
        assert_eq!(files.get("bench.csv").unwrap(), b"a,b\n");
        assert!(files.get("bench.svg").is_some());
    }
}
