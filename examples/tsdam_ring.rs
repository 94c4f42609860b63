//! The triple-scissors deployable antenna ring (TSDAM, 12 units): one input deploys the whole
//! ring. Its mobility from the screw matrix, then the ring driven part way and how far its
//! bodies moved.
//!
//! `cargo run --example tsdam_ring`

use screwkit::prelude::*;

fn main() -> Result<(), Error> {
    let m = Mechanism::load_with("graphs/tsdam-ring.toml", &["units=12".to_string()], None)?;
    let a = m.mobility(DEFAULT_RANK_TOLERANCE)?;
    println!(
        "{}: {} joints, {} loops; mobility {}, redundant constraints {} (Grübler–Kutzbach {})",
        m.graph().name,
        m.graph().joints.len(),
        m.topology().loops.len(),
        a.mobility.mobility,
        a.mobility.redundant_constraints,
        a.mobility.gruebler_kutzbach
    );
    // Drive the input 0.2 rad from the reference, turning at 0.01 rad/s.
    let s = m.solve(&SolveRequest::new().set("O#1", 0.2).rate("O#1", 0.01))?;
    let state = &s.solved.state;
    let moved = state
        .bodies
        .iter()
        .map(|b| b.pose.translation.norm())
        .fold(0.0, f64::max);
    let fastest = state
        .bodies
        .iter()
        .map(|b| b.twist.w.norm())
        .fold(0.0, f64::max);
    println!(
        "at O#1 = 0.2 rad: closure residual {:.1e} after {} continuation steps; the farthest body \
         moved {moved:.3} m, the fastest turns at {fastest:.4} rad/s",
        s.solved.config.residual, s.solved.config.steps
    );
    assert_eq!(a.mobility.mobility, 1);
    Ok(())
}

#[test]
fn runs() {
    main().unwrap();
}
