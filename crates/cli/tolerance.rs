//! `screwkit tolerance`: the first-order scatter of the points under the params' errors, and a
//! Monte Carlo beside it. The analysis is `screwkit_api::tolerance`; this prints it.

use crate::args::ToleranceArgs;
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
        let file = a.graph.file.display().to_string();
        print!("{}", t.to_text(&file, monte_carlo.as_ref()));
    }
    Ok(())
}

/// The Monte Carlo, its progress shown on a terminal.
fn monte_carlo(t: &Tolerance, a: &ToleranceArgs) -> MonteCarlo {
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
    let mc = t.monte_carlo(a.seed, a.samples, a.jobs, |done| {
        if let Some(b) = &bar {
            b.set_position(done);
        }
    });
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    mc
}
