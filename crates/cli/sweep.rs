//! `screwkit sweep`: one task (mobility or a position solve) over a grid of param values.
//!
//! A thin caller of `screwkit_api::sweep`, which owns the grid, the runner (configurations in
//! parallel on `--jobs` one-thread workers, rows in sweep order, a failed configuration a row
//! with its message) and the table, CSV and JSON. Here: the arguments, checked before anything is
//! computed (exit status 2), the progress bar, and where the output goes.

use crate::args::{SweepArgs, SweepFormat, SweepTask};
use crate::diagnostics::CliError;
use crate::progress::{print_stdout, progress_bar};
use screwkit_api::sweep::{Request, Task};
use std::time::Instant;

// the command

pub fn sweep(a: SweepArgs) -> Result<(), CliError> {
    if let Some(out) = &a.out {
        screwkit_api::load::check_out_dir(out, "sweep.csv")?;
    }
    let request = Request {
        vary: a.vary.clone(),
        task: match a.task {
            SweepTask::Mobility => Task::Mobility,
            SweepTask::Solve => Task::Solve,
        },
        params: a.graph.params.clone(),
        set: a.set.clone(),
        input: a.input.clone(),
        tolerance: a.tolerance,
        finite: a.finite,
    };
    // Everything the user typed is checked before the file is read.
    let plan = request.plan(|| {
        screwkit_api::load::graph_source(&a.graph.file, a.graph.closures.as_deref())
            .map(crate::import::noted)
    })?;
    let jobs = plan.workers(a.jobs.map(|j| j as usize));
    let start = Instant::now();
    let bar = progress_bar(
        plan.configs.len(),
        "sweep [{bar:40}] {pos}/{len} configurations, {elapsed} (eta {eta})",
    );
    if let Some(b) = &bar {
        b.tick();
    }
    let rows = plan.run(jobs, |_| {
        if let Some(b) = &bar {
            b.inc(1);
        }
    });
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let rows = rows?;
    let wall = start.elapsed().as_secs_f64();

    let sweep = plan.output(&rows);
    let text = match a.format {
        SweepFormat::Table => sweep.table(),
        SweepFormat::Csv => sweep.csv(),
        SweepFormat::Json => format!("{}\n", sweep.json()),
    };
    write_output(&text, a.out.as_deref())?;

    match sweep.summary(wall, jobs) {
        Ok(line) => {
            eprintln!("{line}");
            Ok(())
        }
        Err(failure) => Err(CliError::compute(failure)),
    }
}

fn write_output(text: &str, out: Option<&std::path::Path>) -> Result<(), CliError> {
    match out {
        Some(path) => std::fs::write(path, text.as_bytes()).map_err(|e| {
            CliError::input(
                format!("cannot write `{}`: {e}", path.display()),
                "give a writable file path for --out",
            )
        }),
        // `screwkit sweep … | head` is not an error.
        None => print_stdout(text),
    }
}
