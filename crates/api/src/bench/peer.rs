//! The peer beside screwkit: `benches/peers/numpy_peer.py` (screwkit's algorithm in
//! NumPy/SciPy) on the same configuration, its times and whether it computed the same.
//!
//! The peer reads the model of `screwkit export FILE --json` on its standard input (`-`) and
//! prints one JSON object: per task (`mobility`, `position`, `trajectory1000`) its `mean_s`,
//! `min_s` and `reps`, and what it computed (the mobility; the points after `position` and after
//! the 1000-step quintic). Its tasks are screwkit's mobility, position (the same increment,
//! `--position-value`) and step (`trajectory1000` over 1000 steps of the same average increment,
//! `--trajectory-to`; its time per step is the run's divided by 1000). Agreement, as
//! `benches/peers/peers.py` checks it: the same mobility as screwkit's; the points within
//! [`TOLERANCE_M`] of screwkit's after the same position solve (all inputs at the increment, and
//! at the travel for the trajectory).
//!
//! Owns the call (arguments and input), reading the answer and the agreement. Not: starting
//! the process (the caller's [`super::PeerRunner`]).

use super::tasks::{self, Case, Outcome, Task};
use super::{Runs, Timed};
use crate::export::model_json;
use serde_json::Value;

/// Points within this distance (m) of screwkit's agree (as `benches/peers/peers.py`).
pub const TOLERANCE_M: f64 = 1e-6;

/// The peer's name in the outputs.
pub const NAME: &str = "numpy";

/// What the peer is asked: its arguments after the script's path, and its standard input.
#[derive(Debug, Clone, PartialEq)]
pub struct PeerCall {
    /// `- --tasks … --position-value V --trajectory-to T`.
    pub args: Vec<String>,
    /// The model (`screwkit export --json`), with the inputs the benchmark drives.
    pub stdin: String,
}

/// One task of the peer on one configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct PeerTiming {
    /// screwkit's task it stands beside.
    pub task: Task,
    /// Its runs as the peer reports them: the mean and the fastest (s; per step for step).
    pub mean_s: f64,
    /// The fastest run (s).
    pub min_s: f64,
    /// How many runs the peer timed.
    pub reps: usize,
    /// Whether it computed the same as screwkit, and by how much; None: nothing compared.
    pub agreement: Option<String>,
    /// What else to say (the peer's task name, its linear algebra).
    pub note: String,
}

fn peer_task(t: Task) -> Option<&'static str> {
    match t {
        Task::Mobility => Some("mobility"),
        Task::Position => Some("position"),
        Task::Step => Some("trajectory1000"),
        Task::Motion => None,
    }
}

/// Run the peer on `case` for the `tasks` it has, and read its answer against screwkit's
/// `timed` results. Err: why there are no peer times (said in one line).
pub fn run(
    case: &Case<'_>,
    tasks: &[Task],
    timed: &[Timed],
    runner: &mut super::PeerRunner<'_>,
) -> Result<Vec<PeerTiming>, String> {
    let k = case.kinematics;
    let names: Vec<&str> = tasks.iter().filter_map(|&t| peer_task(t)).collect();
    if names.is_empty() {
        return Err("the peer has none of these tasks (motion is screwkit's alone)".to_string());
    }
    let increment = match k.inputs.first() {
        Some(&f) => tasks::increment(k, f, case.increment),
        None => 0.0,
    };
    let travel = tasks::travel(increment);
    let call = PeerCall {
        args: vec![
            "-".to_string(),
            "--tasks".to_string(),
            names.join(","),
            "--position-value".to_string(),
            increment.to_string(),
            "--trajectory-to".to_string(),
            travel.to_string(),
        ],
        stdin: model_json(case.mechanism, k),
    };
    let out = runner(&call)?;
    let doc: Value = serde_json::from_str(out.trim())
        .map_err(|e| format!("the peer's output is not one JSON object: {e}"))?;
    let algebra = doc["linear_algebra"].as_str().unwrap_or("").to_string();
    let mut rows = Vec::new();
    for &task in tasks {
        let Some(name) = peer_task(task) else {
            continue;
        };
        let entry = &doc[name];
        let (Some(mean), Some(min)) = (entry["mean_s"].as_f64(), entry["min_s"].as_f64()) else {
            return Err(format!("the peer's output has no `{name}` times"));
        };
        let per = if task == Task::Step { 1000.0 } else { 1.0 };
        let ours = timed.iter().find(|t| t.task == task).map(|t| &t.result);
        rows.push(PeerTiming {
            task,
            mean_s: mean / per,
            min_s: min / per,
            reps: entry["reps"].as_u64().unwrap_or(1) as usize,
            agreement: agreement(case, task, entry, ours, travel),
            note: match task {
                // numpy_peer.py's mobility is a dense SVD whatever its linear algebra.
                Task::Mobility => "dense SVD".to_string(),
                Task::Step => format!("trajectory1000 / 1000 steps; {algebra}"),
                _ => algebra.clone(),
            },
        });
    }
    Ok(rows)
}

type Ours<'a> = Option<&'a Result<(Runs, Outcome), String>>;

fn agreement(
    case: &Case<'_>,
    task: Task,
    entry: &Value,
    ours: Ours<'_>,
    travel: f64,
) -> Option<String> {
    match task {
        Task::Mobility => {
            let theirs = entry["mobility"].as_u64()?;
            let Some(Ok((_, Outcome::Mobility { mobility, .. }))) = ours else {
                return Some(format!("not checked (peer {theirs}; screwkit's failed)"));
            };
            let same = theirs == *mobility as u64;
            Some(format!(
                "{} (mobility {theirs}, screwkit {mobility})",
                if same { "yes" } else { "NO" }
            ))
        }
        Task::Position => {
            let q = match ours {
                Some(Ok((_, Outcome::Position(q)))) => q.clone(),
                _ => return Some("not checked (screwkit's failed)".to_string()),
            };
            Some(points_agree(case, &entry["points"], &q))
        }
        Task::Step => {
            // The peer drives every input to the travel: screwkit's solve there.
            let k = case.kinematics;
            let targets = vec![travel; k.inputs.len()];
            match k.position(&k.reference(), &targets) {
                Ok(c) => Some(points_agree(case, &entry["points"], &c.q)),
                Err(e) => Some(format!("not checked (screwkit's solve at {travel}: {e})")),
            }
        }
        Task::Motion => None,
    }
}

/// The largest coordinate difference between the peer's `{id: [x, y, z]}` and screwkit's points
/// at `q`, against [`TOLERANCE_M`].
fn points_agree(case: &Case<'_>, theirs: &Value, q: &[f64]) -> String {
    let k = case.kinematics;
    if k.model.point_ids.is_empty() {
        return "not checked (the file has no points)".to_string();
    }
    let zeros = vec![0.0; k.inputs.len()];
    let state = match k.motion(q, &zeros, &zeros) {
        Ok(s) => s,
        Err(e) => return format!("not checked (screwkit's points: {e})"),
    };
    let mut worst = 0.0f64;
    for (id, p) in k.model.point_ids.iter().zip(&state.points) {
        let Some(xyz) = theirs[id.as_str()].as_array() else {
            return format!("NO (the peer has no point `{id}`)");
        };
        for (a, b) in xyz.iter().zip(p.position.iter()) {
            let d = (a.as_f64().unwrap_or(f64::NAN) - b).abs();
            // A missing or non-finite coordinate is no agreement.
            worst = if d.is_finite() {
                worst.max(d)
            } else {
                f64::INFINITY
            };
        }
    }
    let ok = worst <= TOLERANCE_M;
    format!(
        "{} (points within {worst:.1e} m)",
        if ok { "yes" } else { "NO" }
    )
}
