//! Phase timing of `screwkit structure` on the latched TSDAM ring, for profiling by hand:
//! graph load, kinematics, the frame model, freedom map, assembly, factorisation with the
//! mechanism probe, the static solution, and (held at one hub) the 10 lowest modes.
//!
//! From the repository root:
//! `cargo run --release -p screwkit-structure --example phases -- UNITS ELEMENTS [hubs]`,
//! e.g. `-- 24 8` (the issue's ring) or `-- 2000 4 hubs` (resting on every bottom hub).

use screwkit_graph::structure::SupportSpec;
use screwkit_graph::{Anchor, JointId, ParamOverride, Source, Topology, load};
use screwkit_kinematics::Kinematics;
use screwkit_structure::analysis::factor::Factor;
use screwkit_structure::assembly::{self, DofMap};
use screwkit_structure::from_mechanism::build;
use std::time::Instant;
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let units: usize = a[1].parse().unwrap();
    let ne: usize = a[2].parse().unwrap();
    let hubs = a.len() > 3;
    let t = Instant::now();
    let text = std::fs::read_to_string("graphs/tsdam-ring-latched.toml").unwrap();
    let m = load(
        &Source::new("r", text),
        &[ParamOverride::parse(&format!("units={units}")).unwrap()],
    )
    .unwrap();
    eprintln!("load {:?}", t.elapsed());
    let t = Instant::now();
    let k = Kinematics::new(&m, &Topology::new(&m)).unwrap();
    eprintln!("kinematics new {:?}", t.elapsed());
    let t = Instant::now();
    let q = k.reference();
    eprintln!("reference {:?}", t.elapsed());
    let mut s = m.structure.clone().unwrap();
    s.elements = ne;
    if hubs {
        for (i, j) in m.joints.iter().enumerate() {
            if j.id.starts_with("Q2_L9#") && j.id != "Q2_L9#1" {
                s.supports.push(SupportSpec {
                    at: Anchor::Joint(JointId::new(i)),
                    fix: [true; 6],
                    span: 0..0,
                });
            }
        }
    }
    let t = Instant::now();
    let st = build(&m, &k, &q, &s).unwrap();
    eprintln!("build {:?}", t.elapsed());
    let t = Instant::now();
    let map = DofMap::new(&st.model).unwrap();
    eprintln!("dofmap {:?} free {}", t.elapsed(), map.free);
    let t = Instant::now();
    let asm = assembly::stiffness(&st.model, &map).unwrap();
    eprintln!("stiffness {:?} nnz {}", t.elapsed(), asm.k_ff.val().len());
    let t = Instant::now();
    let f = Factor::new(&asm.k_ff, &map, screwkit_structure::Par::Seq).unwrap();
    eprintln!(
        "factor+probe {:?} smallest {:e}",
        t.elapsed(),
        f.smallest_relative_eigenvalue
    );
    let t = Instant::now();
    let r = screwkit_structure::solve_static(&st.model).unwrap();
    eprintln!("solve_static {:?} {}", t.elapsed(), r.len());
    if !hubs {
        let t = Instant::now();
        let o = screwkit_structure::ModalOptions {
            modes: 10,
            ..Default::default()
        };
        let md = screwkit_structure::modal(&st.model, &o).unwrap();
        eprintln!(
            "modal {:?} iterations {} p {}",
            t.elapsed(),
            md.iterations,
            md.subspace
        );
        for x in &md.modes {
            eprint!("{} ", x.frequency);
        }
        eprintln!();
        let t = Instant::now();
        let _ = screwkit_structure::equilibrium(&st.model, &Default::default());
        eprintln!("equilibrium attempt {:?}", t.elapsed());
    }
}
