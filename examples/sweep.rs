//! A design sweep: the mobility of the TSDAM ring for 6 … 24 units, configurations in
//! parallel, rows in sweep order — `screwkit sweep graphs/tsdam-ring.toml --vary units=6..24/6`
//! as a library call.
//!
//! `cargo run --example sweep`

use screwkit::api::load::read_text;
use screwkit::api::sweep::{Plan, Settings, Task, parse_vary};
use screwkit::prelude::*;

fn main() -> Result<(), Error> {
    let source = read_text("graphs/tsdam-ring.toml".as_ref(), "a graph file")?;
    let settings = Settings {
        task: Task::Mobility,
        tolerance: DEFAULT_RANK_TOLERANCE,
        finite: false,
        sets: Vec::new(),
        input: Vec::new(),
    };
    let plan = Plan::new(
        source,
        Vec::new(),
        &[parse_vary("units=6..24/6")?],
        settings,
    )?;
    // Two workers, each one thread: the numbers do not depend on the count.
    let rows = plan.run(plan.workers(Some(2)), |_| {})?;
    print!("{}", plan.output(&rows).table());
    assert_eq!(rows.len(), 4);
    assert!(rows.iter().all(|r| r.error().is_none()));
    Ok(())
}

#[test]
fn runs() {
    main().unwrap();
}
