//! A planar four-bar driven once round by its crank: the coupler curve of point P, with the
//! velocity and acceleration of every joint at each step from the exact (Lie-bracket) rates.
//!
//! `cargo run --example four_bar_motion`

use screwkit::prelude::*;

fn main() -> Result<(), Error> {
    let m = Mechanism::load("graphs/four-bar.toml")?;
    // One crank turn in 2 s, cycloidal (zero rate and acceleration at both ends), 72 steps.
    let spec = TrajectorySpec {
        input: "O2".to_string(),
        from: 0.0,
        to: std::f64::consts::TAU,
        duration: 2.0,
        steps: 72,
        profile: Profile::Cycloidal,
    };
    let (k, samples) = m.simulate(spec)?;
    let p = k
        .model
        .point_ids
        .iter()
        .position(|id| id == "P")
        .expect("P");
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    let mut fastest = 0.0f64;
    for s in &samples {
        let point = &s.state.points[p];
        for i in 0..2 {
            lo[i] = lo[i].min(point.position[i]);
            hi[i] = hi[i].max(point.position[i]);
        }
        fastest = fastest.max(point.velocity.norm());
    }
    let worst = samples.iter().map(|s| s.residual).fold(0.0, f64::max);
    println!(
        "coupler curve of P over {} samples: x in [{:.4}, {:.4}] m, y in [{:.4}, {:.4}] m",
        samples.len(),
        lo[0],
        hi[0],
        lo[1],
        hi[1]
    );
    println!("fastest |v_P| {fastest:.4} m/s; worst closure residual {worst:.1e}");
    // A full turn of a crank-rocker comes back where it started.
    let (first, last) = (&samples[0].state.points[p], &samples[72].state.points[p]);
    assert!((first.position - last.position).norm() < 1e-9);
    Ok(())
}

#[test]
fn runs() {
    main().unwrap();
}
