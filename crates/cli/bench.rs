//! `screwkit bench`: the user's own benchmark, with the NumPy peer beside it when installed.
//!
//! A thin caller of `screwkit_api::bench`, which owns the tasks, the clock, the rows and their
//! table, CSV, JSON and chart data. Here: the arguments (checked before anything is timed, exit
//! status 2), finding and starting the peer's Python, progress on stderr, and where the outputs
//! go (the page drawn by `screwkit_report::bench_report`).

use crate::args::{BenchArgs, PeersMode};
use crate::diagnostics::CliError;
use crate::progress::{print_stdout, progress_bar};
use screwkit_api::bench::{Bench, PeerCall, Progress, Request};
use std::io::{Read as _, Write as _};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The peers' directory, relative to the checkout.
const PEERS_DIR: &str = "benches/peers";
/// The peer's script and its environment's Python, in the peers' directory.
const PEER_SCRIPT: &str = "numpy_peer.py";
const PEER_PYTHON: &str = ".venv/bin/python";
/// Where the peers are when not in the checkout (and how the tests point at an empty one).
const PEERS_ENV: &str = "SCREWKIT_PEERS_DIR";

pub fn bench(a: BenchArgs) -> Result<(), CliError> {
    if let Some(out) = &a.csv {
        screwkit_api::load::check_out_dir(out, "bench.csv")?;
    }
    let request = Request {
        vary: a.vary.clone(),
        params: a.graph.params.clone(),
        tasks: a.task.clone(),
        repeats: a.repeats,
        budget_s: a.budget,
        input: a.input.clone(),
        steps: a.steps,
        increment: a.increment.clone(),
    };
    let plan = request.plan(|| {
        screwkit_api::load::graph_source(&a.graph.file, a.graph.closures.as_deref())
            .map(crate::import::noted)
    })?;
    let peer = find_peer(&a)?;
    let timeout = Duration::from_secs_f64(60.0 + 20.0 * a.budget.min(1e6));

    let start = Instant::now();
    let total = plan.values().len() * (plan.tasks.len() + usize::from(peer.is_some()));
    let bar = progress_bar(
        total,
        "bench [{bar:30}] {pos}/{len} {msg}, {elapsed} (eta {eta})",
    );
    if let Some(b) = &bar {
        b.tick();
    }
    let name = plan.axis.as_ref().map(|x| x.name.clone());
    let mut last_config = usize::MAX;
    let mut started = 0u64;
    // Called before each task and before the peer of each configuration.
    let progress = |at: Progress<'_>| {
        let what = describe(name.as_deref(), &at);
        match &bar {
            Some(b) => {
                b.set_position(started);
                b.set_message(what);
            }
            // Not a terminal (a log): one line per configuration.
            None if at.index != last_config => {
                eprintln!("bench: {}/{} {what}", at.index + 1, at.total)
            }
            None => {}
        }
        started += 1;
        last_config = at.index;
    };
    let configs = match &peer {
        Some((python, script)) => {
            let mut runner = |call: &PeerCall| run_peer(python, script, call, timeout);
            plan.run(progress, Some(&mut runner))
        }
        None => plan.run(progress, None),
    };
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let wall = start.elapsed().as_secs_f64();
    let bench = Bench {
        plan: &plan,
        configs: &configs,
    };
    let text = if a.json {
        format!("{}\n", bench.json())
    } else {
        bench.table()
    };
    print_stdout(&text)?;
    let csv = bench.csv();
    if let Some(out) = &a.csv {
        std::fs::write(out, csv.as_bytes()).map_err(|e| {
            CliError::input(
                format!("cannot write `{}`: {e}", out.display()),
                "give a writable file path for --csv",
            )
        })?;
    }
    if let Some(dir) = &a.report {
        let files = screwkit_report::bench_report(&bench.chart(), &bench.rows(), &csv)
            .map_err(|e| CliError::compute(format!("{}: {e}", plan.source.name)))?;
        files.write(dir).map_err(|e| {
            CliError::input(
                format!("--report `{}`: {e}", dir.display()),
                "give a directory you can write to with --report DIR",
            )
        })?;
        eprintln!("wrote {}", dir.join("index.html").display());
    }
    match bench.summary(wall) {
        Ok(line) => {
            eprintln!("{line}");
            Ok(())
        }
        Err(failure) => Err(CliError::compute(failure)),
    }
}

/// `units=12 (300 joints) position`, for the progress bar and the log lines.
fn describe(name: Option<&str>, at: &Progress<'_>) -> String {
    let mut s = match (name, at.value) {
        (Some(n), Some(v)) => format!("{n}={}", screwkit_api::simulate::number(v)),
        _ => "the file".to_string(),
    };
    if let Some(size) = at.size {
        s.push_str(&format!(" ({} joints)", size.joints));
    }
    s.push(' ');
    s.push_str(at.task.map_or("peer", |t| t.name()));
    s
}

/// The peers' directory: $SCREWKIT_PEERS_DIR when set, else benches/peers of the working
/// directory or an ancestor, else of the checkout this binary was built from.
fn peers_dir() -> Option<PathBuf> {
    if let Some(dir) = std::env::var_os(PEERS_ENV) {
        return Some(PathBuf::from(dir));
    }
    let here = std::env::current_dir().ok();
    let built = Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf();
    here.iter()
        .flat_map(|d| d.ancestors())
        .map(Path::to_path_buf)
        .chain(std::iter::once(built))
        .map(|d| d.join(PEERS_DIR))
        .find(|d| d.join(PEER_SCRIPT).is_file())
}

/// The peer's Python and script, or None (said in one line when `auto` finds no environment).
fn find_peer(a: &BenchArgs) -> Result<Option<(PathBuf, PathBuf)>, CliError> {
    if a.peers == PeersMode::Off {
        return Ok(None);
    }
    let dir = peers_dir();
    let script = dir
        .as_ref()
        .map(|d| d.join(PEER_SCRIPT))
        .filter(|s| s.is_file());
    if let Some(python) = &a.python {
        if !python.is_file() {
            return Err(CliError::input(
                format!("--python `{}`: no such file", python.display()),
                "give the Python of the peers' environment (benches/peers/.venv/bin/python), or --peers off",
            ));
        }
        let Some(script) = script else {
            return Err(CliError::input(
                format!("--python: the peer's script {PEERS_DIR}/{PEER_SCRIPT} is not here"),
                format!(
                    "run screwkit bench inside the screwkit checkout, set {PEERS_ENV} to its benches/peers, or give --peers off"
                ),
            ));
        };
        return Ok(Some((python.clone(), script)));
    }
    let python = dir.map(|d| d.join(PEER_PYTHON)).filter(|p| p.is_file());
    match (python, script) {
        (Some(p), Some(s)) => Ok(Some((p, s))),
        _ => {
            eprintln!(
                "peers: not installed ({PEERS_DIR}/{PEER_PYTHON} is missing), timing screwkit alone; `benches/peers/run --help` says how to install them (or give --python PATH; --peers off skips this)"
            );
            Ok(None)
        }
    }
}

/// Run the peer once: its standard output, or why it failed (with the end of its stderr).
fn run_peer(
    python: &Path,
    script: &Path,
    call: &PeerCall,
    timeout: Duration,
) -> Result<String, String> {
    let mut child = Command::new(python)
        .arg(script)
        .args(&call.args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot start `{}`: {e}", python.display()))?;
    let mut stdin = child.stdin.take().expect("piped stdin");
    let input = call.stdin.clone();
    // Writing, reading and waiting at once: a large model fills the pipes otherwise.
    let writer = std::thread::spawn(move || stdin.write_all(input.as_bytes()));
    let mut stdout = child.stdout.take().expect("piped stdout");
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        stdout.read_to_string(&mut s).map(|_| s)
    });
    let mut stderr = child.stderr.take().expect("piped stderr");
    let errors = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = stderr.read_to_string(&mut s);
        s
    });
    let deadline = Instant::now() + timeout;
    let status = loop {
        match child.try_wait() {
            Ok(Some(status)) => break status,
            Ok(None) if Instant::now() < deadline => std::thread::sleep(Duration::from_millis(20)),
            Ok(None) => {
                let _ = child.kill();
                let _ = child.wait();
                return Err(format!(
                    "the peer was stopped after {:.0} s (60 s + 20 × --budget)",
                    timeout.as_secs_f64()
                ));
            }
            Err(e) => return Err(format!("waiting for the peer: {e}")),
        }
    };
    let _ = writer.join();
    let out = reader
        .join()
        .map_err(|_| "reading the peer's output".to_string())?
        .map_err(|e| format!("reading the peer's output: {e}"))?;
    let err = errors.join().unwrap_or_default();
    if !status.success() {
        let last = err
            .lines()
            .rev()
            .find(|l| !l.trim().is_empty())
            .unwrap_or("");
        return Err(format!("the peer exited with {status}: {last}"));
    }
    Ok(out)
}
