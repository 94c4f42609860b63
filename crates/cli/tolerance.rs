//! `screwkit tolerance`: the first-order scatter of the points under the params' errors, and a
//! Monte Carlo beside it. The analysis is `screwkit_api::tolerance`; this prints it.

use crate::args::{GraphArgs, ToleranceArgs};
use crate::commands::load;
use crate::diagnostics::CliError;
use screwkit_api::tolerance::{MonteCarlo, Request, Tolerance, tolerance_json};
use std::io::IsTerminal;

pub fn tolerance(a: ToleranceArgs) -> Result<(), CliError> {
    let (source, m) = load(&a.graph)?;
    let request = Request {
        sigma: a.sigma.clone(),
        set: a.set.clone(),
        input: a.input.clone(),
        points: a.point.clone(),
    };
    let t = request.analyse(&m, &source)?;
    let monte_carlo = (a.samples > 0).then(|| monte_carlo(&t, &a));
    if a.json {
        println!("{}", tolerance_json(&t, monte_carlo.as_ref()));
    } else {
        print!("{}", text(&a.graph, &t, monte_carlo.as_ref()));
    }
    Ok(())
}

/// The samples in blocks, so a long run shows its progress.
fn monte_carlo(t: &Tolerance, a: &ToleranceArgs) -> MonteCarlo {
    let workers = a.jobs.unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
    });
    let bar = std::io::stderr().is_terminal().then(|| {
        let bar = indicatif::ProgressBar::with_draw_target(
            Some(a.samples),
            indicatif::ProgressDrawTarget::stderr(),
        );
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "monte carlo [{bar:40}] {pos}/{len} designs, {elapsed} (eta {eta})",
        ) {
            bar.set_style(style.progress_chars("=> "));
        }
        bar
    });
    let block = 64 * workers as u64;
    let mut results = Vec::with_capacity(a.samples as usize);
    let mut start = 0;
    while start < a.samples {
        let end = (start + block).min(a.samples);
        results.extend(t.samples(a.seed, start..end, workers));
        if let Some(b) = &bar {
            b.set_position(end);
        }
        start = end;
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    t.statistics(a.seed, &results)
}

fn text(graph: &GraphArgs, t: &Tolerance, mc: Option<&MonteCarlo>) -> String {
    use std::fmt::Write;
    let mm = |x: f64| x * 1e3;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{}: first-order scatter (closure residual {:.1e})",
        graph.file.display(),
        t.residual
    );
    for p in &t.params {
        let follow = if p.dependents.len() > 1 {
            format!(" (followed by {})", p.dependents[1..].join(", "))
        } else {
            String::new()
        };
        let _ = writeln!(
            s,
            "  σ({}) = {:.4e} about {:.6}{follow}",
            p.name, p.sigma, p.value
        );
    }
    for (i, p) in t.points.iter().enumerate() {
        let _ = writeln!(
            s,
            "point {}: nominal ({:.6}, {:.6}, {:.6}) m",
            p.point, p.position[0], p.position[1], p.position[2]
        );
        s.push_str(&scatter_line("first order", &p.std, p.rms_distance));
        for (param, c) in t.params.iter().zip(&p.contributions) {
            let _ = writeln!(
                s,
                "    1σ of {:<10} moves it ({:+.4}, {:+.4}, {:+.4}) mm",
                param.name,
                mm(c[0]),
                mm(c[1]),
                mm(c[2])
            );
        }
        if let Some(mc) = mc {
            let q = &mc.points[i];
            s.push_str(&scatter_line("monte carlo", &q.std, q.rms_distance));
        }
    }
    if let Some(mc) = mc {
        let n = mc.samples - mc.failed;
        let _ = writeln!(
            s,
            "monte carlo: {} designs (seed {}), {} solved, {} failed; a standard deviation's \
             sampling error is about {:.1} %",
            mc.samples,
            mc.seed,
            n,
            mc.failed,
            100.0 / (2.0 * (n.max(2) - 1) as f64).sqrt()
        );
        for f in &mc.failures {
            let _ = writeln!(s, "  failed: {f}");
        }
    }
    s
}

/// `  LABEL:  std x … y … z … mm, rms distance … mm`.
fn scatter_line(label: &str, std: &[f64; 3], rms: f64) -> String {
    format!(
        "  {:<13} std x {:.4} y {:.4} z {:.4} mm, rms distance {:.4} mm\n",
        format!("{label}:"),
        std[0] * 1e3,
        std[1] * 1e3,
        std[2] * 1e3,
        rms * 1e3
    )
}
