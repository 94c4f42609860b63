//! Bennett's linkage: four revolute joints in one spatial loop. Grübler–Kutzbach counts
//! 6·(4 − 1) − 5·4 = −2 (a structure); the rank of the loop's screw matrix says it moves with one
//! freedom, carried by three redundant constraints — the special geometry (a₁/sin α₁ = a₂/sin α₂)
//! that the counting formula cannot see.
//!
//! `cargo run --example bennett_mobility`

use screwkit::prelude::*;

fn main() -> Result<(), Error> {
    let m = Mechanism::load("graphs/bennett.toml")?;
    let a = m.mobility(DEFAULT_RANK_TOLERANCE)?;
    let mob = &a.mobility;
    println!("{}", m.graph().name);
    println!(
        "  Grübler–Kutzbach {}, rank {} of a {}×{} matrix: mobility {}, redundant constraints {}",
        mob.gruebler_kutzbach,
        mob.rank,
        6 * m.topology().loops.len(),
        m.graph().joints.len(),
        mob.mobility,
        mob.redundant_constraints
    );
    // The finite mobility: does the first-order motion exist to higher order? (It does: Bennett
    // is a genuine mechanism, not a shaky structure.)
    if let Some(f) = &a.finite {
        println!(
            "  finite mobility {} ({})",
            f.finite,
            if f.singular { "singular" } else { "regular" }
        );
    }
    // Which joints carry the states of self-stress (all four: one loop, every joint loaded).
    if let Some(s) = &a.stress {
        for (k, joints) in s.basis.iter().enumerate() {
            println!("  state of self-stress {}: {}", k + 1, joints.join(", "));
        }
    }
    assert_eq!((mob.mobility, mob.redundant_constraints), (1, 3));
    Ok(())
}

#[test]
fn runs() {
    main().unwrap();
}
