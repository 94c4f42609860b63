//! `screwkit sweep`: one task (mobility or a position solve) over a grid of param values.
//!
//! The configurations are computed in parallel on `--jobs` workers (each a one-thread rayon
//! pool, see [`run_all`]), one configuration per worker at a time; the rows are collected in
//! sweep order, so the output does not depend on which worker finishes first. Every configuration goes through the same library calls
//! and error mapping as the single-configuration commands (`commands::resolve`,
//! `Mobility::at_reference`, `solve::choose_inputs`, `Kinematics::position`, …); a configuration
//! that fails becomes a row with its message, and the sweep goes on. Everything the user typed is
//! checked before anything is computed (exit status 2).

use crate::args::{SweepArgs, SweepFormat, SweepTask};
use crate::commands::{check_tolerance, kinematics_error, param_overrides, read_source, resolve};
use crate::diagnostics::CliError;
use crate::simulate::{field, number};
use screwkit_graph::{Mechanism, ParamOverride, Source, Topology};
use screwkit_kinematics::trajectory::short;
use screwkit_kinematics::{DEFAULT_RANK_TOLERANCE, FiniteMobility, Kinematics, Mobility};
use serde_json::{Value, json};
use std::io::{IsTerminal, Write as _};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// The most configurations one sweep computes.
pub const MAX_CONFIGURATIONS: usize = 100_000;

const VARY_HELP: &str = "write it as NAME=FROM..TO (whole numbers by 1, e.g. `units=6..48`), \
     NAME=FROM..TO:COUNT (`a=1.0..2.0:11`), NAME=FROM..TO/STEP (`phi=10deg..40deg/5deg`) or \
     NAME=V1,V2,… (`units=12,18,24`); see `screwkit sweep --help`";

// ---------------------------------------------------------------------------------------------
// --vary

/// How a range is stepped.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Stepping {
    /// Whole numbers, by 1.
    Unit,
    /// This many evenly spaced values, both ends included.
    Count(usize),
    /// By this (positive) step, from FROM towards TO.
    Step(f64),
}

/// One `--vary`, as written (checked for syntax only).
#[derive(Debug, Clone, PartialEq)]
enum Values {
    Range { from: f64, to: f64, by: Stepping },
    List(Vec<f64>),
}

#[derive(Debug, Clone, PartialEq)]
struct Vary {
    /// The `--vary` text, for messages.
    text: String,
    name: String,
    values: Values,
}

fn vary_error(text: &str, why: impl std::fmt::Display) -> CliError {
    CliError::input(format!("`--vary {text}`: {why}"), VARY_HELP)
}

/// A number or an expression of numbers (`25deg`, `pi/4`, `-1e-3`), finite.
fn number_value(text: &str) -> Result<f64, String> {
    let t = text.trim();
    if t.is_empty() {
        return Err("a value is missing".to_string());
    }
    let expr = screwkit_graph::expr::parse(t).map_err(|e| format!("`{t}`: {}", e.message))?;
    let v = expr
        .eval::<f64>(&|_| None)
        .map_err(|e| format!("`{t}`: {e} (values are numbers, not params)"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("`{t}` is {v}, not a finite number"))
    }
}

/// The byte offsets of `sep` outside parentheses.
fn top_level(text: &str, sep: char) -> Vec<usize> {
    let mut depth = 0i32;
    let mut out = Vec::new();
    for (i, c) in text.char_indices() {
        match c {
            '(' => depth += 1,
            ')' => depth -= 1,
            c if c == sep && depth == 0 => out.push(i),
            _ => {}
        }
    }
    out
}

/// Parse `NAME=FROM..TO[:COUNT|/STEP]` or `NAME=V1,V2,…` (syntax and numbers only; whether the
/// file has the param and whether it counts by whole numbers is checked against the file).
fn parse_vary(text: &str) -> Result<Vary, CliError> {
    let bad = |why: &str| vary_error(text, why);
    let (name, spec) = text
        .split_once('=')
        .map(|(n, s)| (n.trim(), s.trim()))
        .filter(|(n, s)| !n.is_empty() && !s.is_empty())
        .ok_or_else(|| bad("not of the form NAME=RANGE"))?;
    if name.contains(|c: char| c.is_whitespace() || "=.,:/()".contains(c)) {
        return Err(bad(&format!("`{name}` is not a param name")));
    }
    let value = |t: &str| number_value(t).map_err(|why| bad(&why));
    let values = if let Some((from, rest)) = spec.split_once("..") {
        let (to, by) = if let Some((to, count)) = rest.rsplit_once(':') {
            let c = count.trim();
            let n: usize = c.parse().ok().filter(|&n| n >= 1).ok_or_else(|| {
                bad(&format!(
                    "the count `{c}` after `:` is not a whole number of values (1 or more)"
                ))
            })?;
            (to, Stepping::Count(n))
        } else if let Some(&i) = top_level(rest, '/').last() {
            let step = value(&rest[i + 1..])?;
            if step <= 0.0 {
                return Err(bad(&format!(
                    "the step after `/` is {step}; it must be positive (a TO below FROM counts down)"
                )));
            }
            (&rest[..i], Stepping::Step(step))
        } else {
            (rest, Stepping::Unit)
        };
        let (from, to) = (value(from)?, value(to)?);
        if let Stepping::Count(1) = by
            && from != to
        {
            return Err(bad(
                "a count of 1 gives FROM alone; give 2 or more values from FROM to TO",
            ));
        }
        Values::Range { from, to, by }
    } else {
        let items = split_at(spec, &top_level(spec, ','));
        Values::List(items.into_iter().map(value).collect::<Result<_, _>>()?)
    };
    Ok(Vary {
        text: text.to_string(),
        name: name.to_string(),
        values,
    })
}

fn split_at<'a>(text: &'a str, at: &[usize]) -> Vec<&'a str> {
    let mut out = Vec::with_capacity(at.len() + 1);
    let mut start = 0;
    for &i in at {
        out.push(&text[start..i]);
        start = i + 1;
    }
    out.push(&text[start..]);
    out
}

fn is_whole(x: f64) -> bool {
    x.fract() == 0.0 && x.abs() < 9.0e15
}

/// How many values a `--vary` gives (as a float: a tiny step can ask for more than fits).
fn value_count(v: &Vary) -> f64 {
    match &v.values {
        Values::List(items) => items.len() as f64,
        Values::Range { from, to, by } => match by {
            Stepping::Unit => (to - from).abs() + 1.0,
            Stepping::Count(n) => *n as f64,
            Stepping::Step(s) => steps_in((to - from).abs(), *s) + 1.0,
        },
    }
}

/// Whole steps of `step` in `span`, forgiving the rounding of a span that is a multiple of it
/// (`0..1/0.1` has 10 steps, not 9).
fn steps_in(span: f64, step: f64) -> f64 {
    let r = span / step;
    (r * (1.0 + 1e-12) + 1e-12).floor()
}

/// The values of a `--vary`, in sweep order (call only once [`value_count`] is bounded).
fn values(v: &Vary) -> Vec<f64> {
    match &v.values {
        Values::List(items) => items.clone(),
        &Values::Range { from, to, by } => {
            let dir = if to < from { -1.0 } else { 1.0 };
            let n = value_count(v) as usize;
            match by {
                Stepping::Unit => (0..n).map(|i| from + dir * i as f64).collect(),
                Stepping::Count(1) => vec![from],
                Stepping::Count(c) => (0..c)
                    .map(|i| {
                        if i + 1 == c {
                            to
                        } else {
                            from + (to - from) * i as f64 / (c - 1) as f64
                        }
                    })
                    .collect(),
                Stepping::Step(s) => (0..n)
                    .map(|i| {
                        let x = from + dir * s * i as f64;
                        // The last value lands on TO but for rounding: make it TO.
                        if (x - to).abs() <= 1e-9 * s { to } else { x }
                    })
                    .collect(),
            }
        }
    }
}

/// One varied param with its values.
#[derive(Debug, Clone)]
struct Axis {
    name: String,
    values: Vec<f64>,
}

/// Check the `--vary`s against the file (each a param of it, not also fixed by `--param`, not
/// varied twice, whole numbers where no count or step is given) and bound the product.
fn axes(
    varies: &[Vary],
    base: &Mechanism,
    fixed: &[ParamOverride],
    source: &Source,
) -> Result<Vec<Axis>, CliError> {
    let mut out: Vec<Axis> = Vec::new();
    let mut total = 1.0f64;
    for v in varies {
        let Some(param) = base.param(&v.name) else {
            return Err(CliError::input(
                format!(
                    "{}: `--vary {}`: the file has no param `{}`",
                    source.name, v.text, v.name
                ),
                format!(
                    "the params of this file are: {}",
                    screwkit_kinematics::sensitivity::param_names(base)
                ),
            ));
        };
        if out.iter().any(|a| a.name == v.name) {
            return Err(vary_error(
                &v.text,
                format!("`{}` is varied twice; give one --vary per param", v.name),
            ));
        }
        if fixed.iter().any(|p| p.name == v.name) {
            return Err(vary_error(
                &v.text,
                format!("`{}` is also fixed by --param; drop one of them", v.name),
            ));
        }
        if let Values::Range {
            from,
            to,
            by: Stepping::Unit,
        } = v.values
            && !(is_whole(from) && is_whole(to) && is_whole(param.value))
        {
            let why = if is_whole(param.value) {
                format!(
                    "{} and {} are not both whole numbers",
                    number(from),
                    number(to)
                )
            } else {
                format!(
                    "`{}` is {} in the file, not a whole number",
                    v.name,
                    short(param.value)
                )
            };
            return Err(CliError::input(
                format!(
                    "`--vary {}`: {why}, so there is no step of 1 to take",
                    v.text
                ),
                format!(
                    "give the number of values or the step: `{0}={1}..{2}:11` or `{0}={1}..{2}/0.1`",
                    v.name,
                    short(from),
                    short(to)
                ),
            ));
        }
        let count = value_count(v);
        total *= count;
        if total > MAX_CONFIGURATIONS as f64 {
            let sizes: Vec<String> = varies
                .iter()
                .map(|v| format!("{}: {} values", v.name, short(value_count(v))))
                .collect();
            return Err(CliError::input(
                format!(
                    "the sweep asks for {} configurations ({}), more than the limit of {MAX_CONFIGURATIONS}",
                    short(varies.iter().map(value_count).product::<f64>()),
                    sizes.join(" × ")
                ),
                "sweep fewer values: a larger /STEP, a smaller :COUNT, or fewer --vary",
            ));
        }
        out.push(Axis {
            name: v.name.clone(),
            values: values(v),
        });
    }
    Ok(out)
}

/// Every configuration of the cartesian product, the first axis changing slowest.
fn configurations(axes: &[Axis]) -> Vec<Vec<f64>> {
    let mut out: Vec<Vec<f64>> = vec![Vec::new()];
    for axis in axes {
        out = out
            .iter()
            .flat_map(|c| {
                axis.values.iter().map(move |&v| {
                    let mut next = c.clone();
                    next.push(v);
                    next
                })
            })
            .collect();
    }
    out
}

// ---------------------------------------------------------------------------------------------
// one configuration

/// What every configuration shares.
struct Job {
    source: Source,
    fixed: Vec<ParamOverride>,
    names: Vec<String>,
    task: SweepTask,
    tolerance: f64,
    finite: bool,
    sets: Vec<(String, f64)>,
    input: Vec<String>,
}

/// What a row shows of [`FiniteMobility`] (the rest, probes and tangents, is not kept: a sweep
/// holds every row until the end).
struct Finite {
    finite: usize,
    singular: bool,
    idle_freedoms: usize,
}

enum Outcome {
    Mobility {
        /// With its `singular_values` dropped, for the same reason.
        mobility: Box<Mobility>,
        finite: Option<Finite>,
    },
    Solve {
        residual: f64,
        iterations: usize,
        steps: usize,
        solve_s: f64,
    },
    /// The configuration is refused (a param value the file does not accept, an input it does
    /// not have): what the single command would exit 2 for.
    Invalid(String),
    /// The computation failed: what the single command would exit 1 for.
    Failed(String),
}

struct Row {
    values: Vec<f64>,
    outcome: Outcome,
    time_s: f64,
}

impl Row {
    fn error(&self) -> Option<&str> {
        match &self.outcome {
            Outcome::Invalid(e) | Outcome::Failed(e) => Some(e),
            _ => None,
        }
    }

    fn status(&self) -> &'static str {
        match self.outcome {
            Outcome::Invalid(_) => "invalid",
            Outcome::Failed(_) => "failed",
            _ => "ok",
        }
    }
}

impl Job {
    fn run(&self, values: &[f64]) -> Row {
        let start = Instant::now();
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            self.compute(values)
        }))
        .unwrap_or_else(|_| {
            Err(CliError::compute(
                "internal error: the computation panicked (a bug in screwkit; please report it with this file and these params)",
            ))
        });
        let outcome = match outcome {
            Ok(o) => o,
            Err(CliError::Input(r)) => Outcome::Invalid(r.to_string()),
            Err(CliError::Compute(r)) => Outcome::Failed(r.to_string()),
        };
        Row {
            values: values.to_vec(),
            outcome,
            time_s: start.elapsed().as_secs_f64(),
        }
    }

    /// The same calls, and the same errors, as `screwkit mobility` and `screwkit solve`.
    fn compute(&self, values: &[f64]) -> Result<Outcome, CliError> {
        let mut overrides = self.fixed.clone();
        overrides.extend(self.names.iter().zip(values).map(|(n, &v)| ParamOverride {
            name: n.clone(),
            value: number(v),
        }));
        let m = resolve(&self.source, &overrides)?;
        let topology = Topology::new(&m);
        let source = &self.source;
        match self.task {
            SweepTask::Mobility => {
                let mut mobility = Mobility::at_reference(&m, &topology, self.tolerance)
                    .map_err(|e| kinematics_error(e, source))?;
                mobility.singular_values = Vec::new();
                let finite = if self.finite {
                    let f: FiniteMobility =
                        screwkit_kinematics::singular::at_reference(&m, &topology, self.tolerance)
                            .map_err(|e| kinematics_error(e, source))?;
                    Some(Finite {
                        finite: f.finite,
                        singular: f.singular,
                        idle_freedoms: f.idle_freedoms,
                    })
                } else {
                    None
                };
                Ok(Outcome::Mobility {
                    mobility: Box::new(mobility),
                    finite,
                })
            }
            SweepTask::Solve => {
                let mut k =
                    Kinematics::new(&m, &topology).map_err(|e| kinematics_error(e, source))?;
                crate::solve::choose_inputs(&mut k, &self.input, &self.sets, source)?;
                let targets = crate::solve::per_input(&k, &self.sets, "--set", source)?;
                let start = Instant::now();
                let c = k
                    .position(&k.reference(), &targets)
                    .map_err(|e| kinematics_error(e, source))?;
                Ok(Outcome::Solve {
                    residual: c.residual,
                    iterations: c.iterations,
                    steps: c.steps,
                    solve_s: start.elapsed().as_secs_f64(),
                })
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// the command

/// The options that belong to the other task, refused rather than ignored.
fn check_task_options(a: &SweepArgs) -> Result<(), CliError> {
    let misplaced = match a.task {
        SweepTask::Mobility if !a.set.is_empty() => Some("--set"),
        SweepTask::Mobility if !a.input.is_empty() => Some("--input"),
        SweepTask::Solve if a.tolerance.is_some() => Some("--tolerance"),
        SweepTask::Solve if a.finite => Some("--finite"),
        _ => None,
    };
    match misplaced {
        Some(flag) => {
            let (belongs, task) = match flag {
                "--set" | "--input" => ("--task solve", "mobility"),
                _ => ("--task mobility", "solve"),
            };
            Err(CliError::input(
                format!("{flag} belongs to {belongs}, not to --task {task}"),
                "see `screwkit sweep --help` for what each task takes",
            ))
        }
        None => Ok(()),
    }
}

pub fn sweep(a: SweepArgs) -> Result<(), CliError> {
    // Everything the user typed, before the file is read.
    let varies = a
        .vary
        .iter()
        .map(|v| parse_vary(v))
        .collect::<Result<Vec<_>, _>>()?;
    check_task_options(&a)?;
    let tolerance = a.tolerance.unwrap_or(DEFAULT_RANK_TOLERANCE);
    check_tolerance(tolerance)?;
    let sets = a
        .set
        .iter()
        .map(|s| crate::solve::assignment(s, "--set"))
        .collect::<Result<Vec<_>, _>>()?;
    if let Some(out) = &a.out {
        let dir = out.parent().filter(|d| !d.as_os_str().is_empty());
        if dir.is_some_and(|d| !d.is_dir()) {
            return Err(CliError::input(
                format!("--out `{}`: the directory does not exist", out.display()),
                "give a file in an existing directory, e.g. --out sweep.csv",
            ));
        }
    }
    let fixed = param_overrides(&a.graph.params)?;
    let source = read_source(&a.graph)?;
    // The file with the fixed params must load: it names the params that can be varied.
    let base = resolve(&source, &fixed)?;
    let axes = axes(&varies, &base, &fixed, &source)?;
    let configs = configurations(&axes);

    let jobs = a
        .jobs
        .map(|j| j as usize)
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .min(configs.len())
        .max(1);
    let job = Job {
        source,
        fixed,
        names: axes.iter().map(|x| x.name.clone()).collect(),
        task: a.task,
        tolerance,
        finite: a.finite,
        sets,
        input: a.input.clone(),
    };
    let job = Arc::new(job);
    let start = Instant::now();
    let rows = run_all(&job, configs, jobs)?;
    let wall = start.elapsed().as_secs_f64();

    let sweep = Sweep {
        mechanism: &base.name,
        job: &job,
        axes: &axes,
        rows: &rows,
    };
    let text = match a.format {
        SweepFormat::Table => sweep.table(),
        SweepFormat::Csv => sweep.csv(),
        SweepFormat::Json => format!("{}\n", sweep.json()),
    };
    write_output(&text, a.out.as_deref())?;

    let failed: Vec<&Row> = rows.iter().filter(|r| r.error().is_some()).collect();
    let timing = format!("{wall:.2} s on {jobs} worker{}", plural(jobs));
    match failed.first() {
        None => {
            eprintln!(
                "sweep: {} configuration{} in {timing}, all ok",
                rows.len(),
                plural(rows.len())
            );
            Ok(())
        }
        Some(first) => Err(CliError::compute(format!(
            "sweep: {} of {} configuration{} failed ({timing}; their rows say why); the first, {}: {}",
            failed.len(),
            rows.len(),
            plural(rows.len()),
            sweep.label(&first.values),
            first.error().unwrap_or_default()
        ))),
    }
}

/// Compute every configuration on `jobs` workers and return the rows in sweep order.
///
/// Each worker is a one-thread rayon pool that takes the next configuration in sweep order
/// until none is left. One thread per pool, not one pool of `jobs` threads: the dense linear
/// algebra (faer) splits a large factorisation across the threads of the rayon pool it runs in,
/// so in a shared pool the solvers inside one configuration would use several threads, and
/// their last digits would depend on `--jobs`. This way the parallelism is across
/// configurations only and every configuration's numbers are what `--jobs 1` gives. The main
/// thread collects the rows (in whatever order they finish) and draws the progress bar.
fn run_all(job: &Arc<Job>, configs: Vec<Vec<f64>>, jobs: usize) -> Result<Vec<Row>, CliError> {
    let total = configs.len();
    let pools = (0..jobs)
        .map(|i| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(1)
                .thread_name(move |_| format!("sweep-{i}"))
                // As much stack as the main thread has: a configuration runs the same code.
                .stack_size(8 << 20)
                .build()
        })
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| CliError::compute(format!("cannot start the worker threads: {e}")))?;
    let shared = Arc::new((configs, AtomicUsize::new(0)));
    let (tx, rx) = std::sync::mpsc::channel::<(usize, Row)>();
    for pool in &pools {
        let (job, shared, tx) = (Arc::clone(job), Arc::clone(&shared), tx.clone());
        pool.spawn(move || {
            let (configs, next) = &*shared;
            loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(values) = configs.get(i) else { break };
                if tx.send((i, job.run(values))).is_err() {
                    break;
                }
            }
        });
    }
    drop(tx);
    let bar = progress_bar(total);
    let mut rows: Vec<Option<Row>> = (0..total).map(|_| None).collect();
    for (i, row) in rx {
        rows[i] = Some(row);
        if let Some(b) = &bar {
            b.inc(1);
        }
    }
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    drop(pools);
    rows.into_iter()
        .collect::<Option<Vec<Row>>>()
        .ok_or_else(|| {
            CliError::compute("internal error: a worker stopped before its configuration was done")
        })
}

fn plural(n: usize) -> &'static str {
    if n == 1 { "" } else { "s" }
}

fn write_output(text: &str, out: Option<&std::path::Path>) -> Result<(), CliError> {
    match out {
        Some(path) => std::fs::write(path, text.as_bytes()).map_err(|e| {
            CliError::input(
                format!("cannot write `{}`: {e}", path.display()),
                "give a writable file path for --out",
            )
        }),
        None => {
            let mut stdout = std::io::stdout().lock();
            match stdout
                .write_all(text.as_bytes())
                .and_then(|_| stdout.flush())
            {
                // `screwkit sweep … | head` is not an error.
                Ok(()) => Ok(()),
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
                Err(e) => Err(CliError::compute(format!("cannot write the output: {e}"))),
            }
        }
    }
}

fn progress_bar(len: usize) -> Option<indicatif::ProgressBar> {
    if !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(len as u64),
        indicatif::ProgressDrawTarget::stderr(),
    );
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "sweep [{bar:40}] {pos}/{len} configurations, {elapsed} (eta {eta})",
    ) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.tick();
    Some(bar)
}

// ---------------------------------------------------------------------------------------------
// output

struct Sweep<'a> {
    mechanism: &'a str,
    job: &'a Job,
    axes: &'a [Axis],
    rows: &'a [Row],
}

/// A param value in JSON: whole numbers as integers (`"units": 12`).
fn json_number(x: f64) -> Value {
    if is_whole(x) {
        json!(x as i64)
    } else {
        json!(x)
    }
}

fn sigma(x: Option<f64>) -> String {
    x.map_or_else(|| "none".to_string(), |v| format!("{v:.2e}"))
}

fn opt(x: Option<f64>) -> String {
    x.map_or_else(String::new, number)
}

impl Sweep<'_> {
    /// `units=6, phi=0.5`: a configuration in messages.
    fn label(&self, values: &[f64]) -> String {
        self.axes
            .iter()
            .zip(values)
            .map(|(a, &v)| format!("{}={}", a.name, number(v)))
            .collect::<Vec<_>>()
            .join(", ")
    }

    fn task_name(&self) -> &'static str {
        match self.job.task {
            SweepTask::Mobility => "mobility",
            SweepTask::Solve => "solve",
        }
    }

    /// The task's columns: (CSV name, table heading) and each row's cells (None: failed).
    fn columns(&self) -> Vec<(&'static str, &'static str)> {
        match self.job.task {
            SweepTask::Mobility => {
                let mut c = vec![
                    ("bodies", "bodies"),
                    ("joints", "joints"),
                    ("freedoms", "freedoms"),
                    ("loops", "loops"),
                    ("rank", "rank"),
                    ("mobility", "mobility"),
                    ("redundant_constraints", "redundant"),
                    ("gruebler_kutzbach", "GK"),
                    ("smallest_kept_sigma", "kept σ"),
                    ("largest_dropped_sigma", "dropped σ"),
                ];
                if self.job.finite {
                    c.push(("finite_mobility", "finite"));
                    c.push(("singular", "singular"));
                    c.push(("idle_freedoms", "idle"));
                }
                c.push(("time_s", "time (s)"));
                c
            }
            SweepTask::Solve => vec![
                ("converged", "converged"),
                ("residual", "residual"),
                ("iterations", "iterations"),
                ("steps", "steps"),
                ("solve_s", "solve (s)"),
                ("time_s", "time (s)"),
            ],
        }
    }

    /// The cells of a successful row: exact numbers for CSV, or short ones for the table.
    fn cells(&self, row: &Row, exact: bool) -> Vec<String> {
        let real = |x: f64| if exact { number(x) } else { format!("{x:.4}") };
        let time = real(row.time_s);
        match &row.outcome {
            Outcome::Mobility {
                mobility: m,
                finite,
            } => {
                let mut c = vec![
                    m.bodies.to_string(),
                    m.joints.to_string(),
                    m.freedoms.to_string(),
                    m.loops.to_string(),
                    m.rank.to_string(),
                    m.mobility.to_string(),
                    m.redundant_constraints.to_string(),
                    m.gruebler_kutzbach.to_string(),
                ];
                if exact {
                    c.push(opt(m.smallest_kept_sigma));
                    c.push(opt(m.largest_dropped_sigma));
                } else {
                    c.push(sigma(m.smallest_kept_sigma));
                    c.push(sigma(m.largest_dropped_sigma));
                }
                if let Some(f) = finite {
                    c.push(f.finite.to_string());
                    c.push(f.singular.to_string());
                    c.push(f.idle_freedoms.to_string());
                }
                c.push(time);
                c
            }
            Outcome::Solve {
                residual,
                iterations,
                steps,
                solve_s,
            } => vec![
                "true".to_string(),
                if exact {
                    number(*residual)
                } else {
                    format!("{residual:.1e}")
                },
                iterations.to_string(),
                steps.to_string(),
                real(*solve_s),
                time,
            ],
            Outcome::Invalid(_) | Outcome::Failed(_) => Vec::new(),
        }
    }

    fn warning(row: &Row) -> Option<String> {
        match &row.outcome {
            Outcome::Mobility { mobility, .. } => mobility.rank_warning(),
            _ => None,
        }
    }

    fn table(&self) -> String {
        let mut out = format!(
            "{}: {}, {} configuration{} ({})\n",
            self.mechanism,
            match self.job.task {
                SweepTask::Mobility => "mobility at the reference configuration",
                SweepTask::Solve => "position solve from the reference",
            },
            self.rows.len(),
            plural(self.rows.len()),
            self.axes
                .iter()
                .map(|a| format!(
                    "{}: {} value{}",
                    a.name,
                    a.values.len(),
                    plural(a.values.len())
                ))
                .collect::<Vec<_>>()
                .join(" × ")
        );
        let mut heads: Vec<String> = self.axes.iter().map(|a| a.name.clone()).collect();
        heads.extend(self.columns().iter().map(|(_, h)| h.to_string()));
        let body: Vec<(Vec<String>, Vec<String>, Option<String>)> = self
            .rows
            .iter()
            .map(|r| {
                let p: Vec<String> = r.values.iter().map(|&v| short(v)).collect();
                let note = match r.error() {
                    Some(e) => Some(format!("{}: {}", r.status(), e.replace('\n', " "))),
                    None => Self::warning(r).map(|w| format!("WARNING: {w}")),
                };
                (p, self.cells(r, false), note)
            })
            .collect();
        let mut width: Vec<usize> = heads.iter().map(|h| h.chars().count()).collect();
        for (p, c, _) in &body {
            for (i, cell) in p.iter().chain(c).enumerate() {
                width[i] = width[i].max(cell.chars().count());
            }
        }
        let line = |cells: &[&str]| {
            let mut l = String::new();
            for (i, cell) in cells.iter().enumerate() {
                if i > 0 {
                    l.push_str("  ");
                }
                let pad = width[i].saturating_sub(cell.chars().count());
                l.push_str(&" ".repeat(pad));
                l.push_str(cell);
            }
            l
        };
        out.push_str(&line(&heads.iter().map(String::as_str).collect::<Vec<_>>()));
        out.push('\n');
        for (p, c, note) in &body {
            let cells: Vec<&str> = p.iter().chain(c).map(String::as_str).collect();
            let mut l = line(&cells);
            if let Some(n) = note {
                l.push_str("  ");
                l.push_str(n);
            }
            out.push_str(l.trim_end());
            out.push('\n');
        }
        out
    }

    fn csv(&self) -> String {
        let mut cols: Vec<String> = self
            .axes
            .iter()
            .map(|a| field(&format!("param:{}", a.name)))
            .collect();
        cols.push("status".to_string());
        let task_cols = self.columns();
        cols.extend(task_cols.iter().map(|(c, _)| c.to_string()));
        if self.job.task == SweepTask::Mobility {
            cols.push("rank_warning".to_string());
        }
        cols.push("error".to_string());
        let mut out = cols.join(",");
        out.push('\n');
        for r in self.rows {
            let mut cells: Vec<String> = r.values.iter().map(|&v| number(v)).collect();
            cells.push(r.status().to_string());
            let mut task = self.cells(r, true);
            if task.is_empty() {
                task = vec![String::new(); task_cols.len()];
                // A solve that failed did not converge; the time is known either way.
                if self.job.task == SweepTask::Solve {
                    task[0] = "false".to_string();
                }
                let last = task_cols.len() - 1;
                task[last] = number(r.time_s);
            }
            cells.extend(task);
            if self.job.task == SweepTask::Mobility {
                cells.push(field(&Self::warning(r).unwrap_or_default()));
            }
            cells.push(field(r.error().unwrap_or_default()));
            out.push_str(&cells.join(","));
            out.push('\n');
        }
        out
    }

    fn json(&self) -> Value {
        let rows: Vec<Value> = self
            .rows
            .iter()
            .map(|r| {
                let params: serde_json::Map<String, Value> = self
                    .axes
                    .iter()
                    .zip(&r.values)
                    .map(|(a, &v)| (a.name.clone(), json_number(v)))
                    .collect();
                let mut o = json!({"params": params, "status": r.status()});
                match &r.outcome {
                    Outcome::Mobility {
                        mobility: m,
                        finite,
                    } => {
                        o["bodies"] = json!(m.bodies);
                        o["joints"] = json!(m.joints);
                        o["freedoms"] = json!(m.freedoms);
                        o["loops"] = json!(m.loops);
                        o["rank"] = json!(m.rank);
                        o["mobility"] = json!(m.mobility);
                        o["redundant_constraints"] = json!(m.redundant_constraints);
                        o["gruebler_kutzbach"] = json!(m.gruebler_kutzbach);
                        o["smallest_kept_sigma"] = json!(m.smallest_kept_sigma);
                        o["largest_dropped_sigma"] = json!(m.largest_dropped_sigma);
                        o["rank_warning"] = json!(m.rank_warning());
                        if let Some(f) = finite {
                            o["finite_mobility"] = json!(f.finite);
                            o["singular"] = json!(f.singular);
                            o["idle_freedoms"] = json!(f.idle_freedoms);
                        }
                    }
                    Outcome::Solve {
                        residual,
                        iterations,
                        steps,
                        solve_s,
                    } => {
                        o["converged"] = json!(true);
                        o["residual"] = json!(residual);
                        o["iterations"] = json!(iterations);
                        o["steps"] = json!(steps);
                        o["solve_s"] = json!(solve_s);
                    }
                    Outcome::Invalid(e) | Outcome::Failed(e) => {
                        if self.job.task == SweepTask::Solve {
                            o["converged"] = json!(false);
                        }
                        o["error"] = json!(e);
                    }
                }
                o["time_s"] = json!(r.time_s);
                o
            })
            .collect();
        let failed = self.rows.iter().filter(|r| r.error().is_some()).count();
        let mut out = json!({
            "mechanism": self.mechanism,
            "file": self.job.source.name,
            "task": self.task_name(),
            "fixed": self
                .job
                .fixed
                .iter()
                .map(|p| (p.name.clone(), Value::from(p.value.clone())))
                .collect::<serde_json::Map<_, _>>(),
            "vary": self
                .axes
                .iter()
                .map(|a| json!({"param": a.name, "values": a.values.iter().map(|&v| json_number(v)).collect::<Vec<_>>()}))
                .collect::<Vec<_>>(),
            "configurations": self.rows.len(),
            "ok": self.rows.len() - failed,
            "failed": failed,
        });
        match self.job.task {
            SweepTask::Mobility => out["tolerance"] = json!(self.job.tolerance),
            SweepTask::Solve => {
                out["set"] = self
                    .job
                    .sets
                    .iter()
                    .map(|(j, v)| (j.clone(), json!(v)))
                    .collect::<serde_json::Map<_, _>>()
                    .into()
            }
        }
        out["rows"] = Value::Array(rows);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parsed(text: &str) -> Vary {
        parse_vary(text).unwrap_or_else(|_| panic!("`{text}` parses"))
    }

    fn vals(text: &str) -> Vec<f64> {
        values(&parsed(text))
    }

    #[test]
    fn ranges_lists_counts_and_steps() {
        assert_eq!(vals("units=6..9"), [6.0, 7.0, 8.0, 9.0]);
        assert_eq!(vals("units=9..6"), [9.0, 8.0, 7.0, 6.0]);
        assert_eq!(vals("units=12..12"), [12.0]);
        assert_eq!(vals("a=1..2:3"), [1.0, 1.5, 2.0]);
        assert_eq!(vals("a=1.0..2.0:11").len(), 11);
        assert_eq!(vals("a=1.0..2.0:11")[10], 2.0);
        assert_eq!(vals("a=0..1/0.1").len(), 11);
        assert_eq!(vals("a=0..1/0.1")[10], 1.0);
        assert_eq!(vals("a=0..1/0.3").len(), 4);
        assert_eq!(
            vals("units=48..6/6"),
            [48.0, 42.0, 36.0, 30.0, 24.0, 18.0, 12.0, 6.0]
        );
        assert_eq!(vals("units=12,18,24"), [12.0, 18.0, 24.0]);
        assert_eq!(vals("x=-1..1:3"), [-1.0, 0.0, 1.0]);
        let d = vals("phi=0deg..90deg:3");
        assert!((d[1] - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
        // Parentheses keep a `/` and a `,` inside an expression.
        assert_eq!(vals("a=0..(1/2):2"), [0.0, 0.5]);
        assert_eq!(vals("a=0..(1/2)/(1/4)"), [0.0, 0.25, 0.5]);
        assert_eq!(vals("a=atan2(0, 1),1"), [0.0, 1.0]);
    }

    #[test]
    fn bad_syntax_is_refused() {
        for bad in [
            "units",
            "units=",
            "=6..9",
            "units=6..",
            "units=..9",
            "units=6..9:0",
            "units=6..9:x",
            "units=6..9:2.5",
            "a=0..1/0",
            "a=0..1/-1",
            "a=0..1:1",
            "a=x..2:3",
            "a=1,,2",
            "a b=1..2",
        ] {
            assert!(parse_vary(bad).is_err(), "`{bad}` should be refused");
        }
    }

    #[test]
    fn the_product_puts_the_first_axis_outermost() {
        let axes = [
            Axis {
                name: "a".into(),
                values: vec![1.0, 2.0],
            },
            Axis {
                name: "b".into(),
                values: vec![10.0, 20.0, 30.0],
            },
        ];
        let c = configurations(&axes);
        assert_eq!(c.len(), 6);
        assert_eq!(c[0], [1.0, 10.0]);
        assert_eq!(c[1], [1.0, 20.0]);
        assert_eq!(c[3], [2.0, 10.0]);
        assert_eq!(c[5], [2.0, 30.0]);
    }

    #[test]
    fn counts_do_not_overflow() {
        assert!(value_count(&parsed("a=0..1/1e-300")) > MAX_CONFIGURATIONS as f64);
        assert_eq!(steps_in(1.0, 0.1), 10.0);
        assert_eq!(steps_in(0.3, 0.1), 3.0);
    }
}
