//! `screwkit solve`: one configuration with its velocities and accelerations. The solve, its
//! document and its text are `screwkit_api`'s (`SolveText`); this prints them.

use crate::args::SolveArgs;
use crate::commands::load;
use crate::diagnostics::CliError;
pub use screwkit_api::solve::{assignment, choose_inputs, per_input};

pub fn solve(a: SolveArgs) -> Result<(), CliError> {
    let (source, m) = load(&a.graph)?;
    let request = screwkit_api::SolveText {
        set: a.set,
        rate: a.rate,
        accel: a.accel,
        input: a.input,
        sensitivity: a.sensitivity,
        branch: a.branch,
        dynamics: a.dynamics,
    };
    let solution = request.solve(&m, &source)?;
    if a.json {
        println!("{}", solution.to_json());
    } else {
        print!("{}", solution.to_text());
    }
    Ok(())
}
