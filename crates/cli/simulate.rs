//! `screwkit simulate`: a driven motion of one input joint, sampled in time, as CSV (or, with
//! `--format npy` or an `--out F.npy`, as a NumPy structured array of the same columns).
//!
//! The whole table is built in memory and written only when the run has finished: a run that
//! stops part-way (exit status 1) writes nothing — no partial `--out` file and no partial CSV on
//! stdout — and says on stderr at which time it stopped, why, and how many samples it had.

use crate::args::SimulateArgs;
use crate::commands::load;
use crate::diagnostics::CliError;
use crate::progress::progress_bar;
use screwkit_api::simulate::{self, DURATION_HELP, TableFormat, VALUE_HELP, value};
use screwkit_graph::Topology;
use screwkit_kinematics::trajectory::short;
use screwkit_kinematics::{Kinematics, Trajectory, TrajectorySpec};
use std::io::Write as _;

pub fn simulate(a: SimulateArgs) -> Result<(), CliError> {
    let from = value(&a.from, "--from", VALUE_HELP)?;
    let to = value(&a.to, "--to", VALUE_HELP)?;
    let duration = value(&a.duration, "--duration", DURATION_HELP)?;
    let profile = simulate::profile(&a.profile)?;
    simulate::check_settings(a.steps, duration)?;
    if let Some(out) = &a.out {
        screwkit_api::load::check_out_dir(out, "motion.csv")?;
    }

    let (source, m) = load(&a.graph)?;
    let inverse = a
        .dynamics
        .then(|| screwkit_api::dynamics::inverse_dynamics(&m, &source))
        .transpose()?;
    let topology = Topology::new(&m);
    let mut k = Kinematics::new(&m, &topology)
        .map_err(|e| crate::commands::kinematics_error(e, &source))?;
    k.branch = a.branch;
    let spec = TrajectorySpec {
        input: a.input.clone(),
        from,
        to,
        duration,
        steps: a.steps,
        profile,
    };
    let traj = Trajectory::new(&k, spec).map_err(|e| simulate::invalid(e, &source, &a.input))?;

    let format = simulate::table_format(a.format.as_deref(), a.out.as_deref())?;
    let nothing = match a.out.as_deref() {
        Some(p) => format!("nothing was written to `{}`", p.display()),
        None => "no CSV was written".to_string(),
    };
    let bar = progress_bar(
        traj.len(),
        "simulate [{bar:40}] {pos}/{len} samples, {msg} (eta {eta})",
    );
    if let Some(b) = &bar {
        b.set_message("t = 0 s");
    }
    let table = simulate::run_table(&traj, inverse.as_ref(), &source, &nothing, |s| {
        if let Some(b) = &bar {
            b.set_position(s.index as u64 + 1);
            b.set_message(format!("t = {:.3} s", s.t));
        }
    });
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let table = table?;

    let bytes = match format {
        TableFormat::Csv => simulate::csv(&table.names, &table.values).into_bytes(),
        TableFormat::Npy => simulate::npy(&table.names, &table.values),
    };
    match &a.out {
        Some(path) => {
            std::fs::write(path, &bytes).map_err(|e| {
                CliError::input(
                    format!("cannot write `{}`: {e}", path.display()),
                    "give a writable file path for --out",
                )
            })?;
            eprintln!(
                "{}: wrote {} samples of {} from {} to {} over {} s ({}) to {}",
                source.name,
                table.samples,
                traj.spec().input,
                short(from),
                short(to),
                short(duration),
                profile,
                path.display()
            );
        }
        None => {
            let mut stdout = std::io::stdout().lock();
            match stdout.write_all(&bytes).and_then(|_| stdout.flush()) {
                Ok(()) => {}
                // `screwkit simulate … | head` is not an error.
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {}
                Err(e) => return Err(CliError::compute(format!("cannot write the CSV: {e}"))),
            }
        }
    }
    Ok(())
}
