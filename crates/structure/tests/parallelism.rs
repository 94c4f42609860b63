//! Every factorisation of the frame analysis takes its parallelism from the call: one thread and
//! two give the same numbers to roundoff, and no path reads faer's process-wide setting (a child
//! process disables it; faer then panics on any read).

use screwkit_structure::from_mechanism::build;
use screwkit_structure::{Par, StructureAnalysis, analyse_with};
use screwkit_test_support::graphs::{kinematics_of, load_graph};
use std::num::NonZeroUsize;

/// The portal frame of `graphs/portal-frame.toml` (latched, 8 elements a member, its `sway`
/// case), analysed with statics, three modes, the equilibrium counts and the buckling of `sway`.
fn portal(par: Par) -> StructureAnalysis {
    let m = load_graph("portal-frame.toml", &[]);
    let k = kinematics_of(&m);
    let spec = m.structure.clone().expect("the portal has a [structure]");
    let s = build(&m, &k, &k.reference(), &spec).expect("the portal builds");
    analyse_with(&s, 3, Some(("sway", 1)), par).expect("the portal is analysed")
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

#[test]
fn two_threads_agree_with_one() {
    let one = portal(Par::Seq);
    let two = portal(Par::Rayon(NonZeroUsize::new(2).unwrap()));
    // Roundoff of a different summation order, amplified by the conditioning of K (the
    // portal's is about 1e6): 1e-9 relative leaves three digits of margin.
    let tol = 1e-9;
    for (a, b) in one.frequencies.iter().zip(&two.frequencies) {
        assert!(relative(*a, *b) < tol, "frequency {a} vs {b}");
    }
    for (a, b) in one.statics.iter().zip(&two.statics) {
        // Each freedom against the largest of its kind (translation or rotation).
        let largest = |kind: std::ops::Range<usize>| {
            a.displacements
                .iter()
                .flat_map(|d| d[kind.clone()].iter().map(|x| x.abs()))
                .fold(f64::MIN_POSITIVE, f64::max)
        };
        let scale = [largest(0..3), largest(3..6)];
        for (x, y) in a.displacements.iter().zip(&b.displacements) {
            for i in 0..6 {
                let d = (x[i] - y[i]).abs() / scale[i / 3];
                assert!(d < tol, "displacement {x:?} vs {y:?}");
            }
        }
    }
    let (a, b) = (one.buckling.unwrap(), two.buckling.unwrap());
    assert!(relative(a.modes[0].load_factor, b.modes[0].load_factor) < 1e-6);
}

/// Set by [`no_factorisation_reads_the_global_parallelism`] for its child process.
const CHILD: &str = "SCREWKIT_TEST_STRUCTURE_GLOBAL_PARALLELISM_DISABLED";

#[test]
fn no_factorisation_reads_the_global_parallelism() {
    // The global is process-wide and the tests of this binary run side by side, so the check
    // runs alone in a child: this binary again, filtered to the ignored test below (a faer
    // call that reads the global panics there).
    screwkit_test_support::run_ignored_test_alone(
        "parallelism::every_analysis_runs_with_the_global_disabled",
        CHILD,
    );
}

#[test]
#[ignore = "run in a child process by no_factorisation_reads_the_global_parallelism"]
fn every_analysis_runs_with_the_global_disabled() {
    if std::env::var_os(CHILD).is_none() {
        return;
    }
    // From here any read of faer's global parallelism panics.
    faer::disable_global_parallelism();
    // Equilibrium counts (dense SVD), the factorisation with its mechanism probe, the statics,
    // the modes and the buckling.
    let a = portal(Par::Seq);
    assert!(a.equilibrium.is_some() && !a.frequencies.is_empty() && a.buckling.is_some());
}
