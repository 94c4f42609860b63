//! The Pellegrino–Calladine identity on every graph in `graphs/`: the structure a mechanism
//! becomes (bodies as members, joints as releases, the ground supported) has as many
//! mechanisms (m = rows − rank of its equilibrium matrix) as the mechanism's screw mobility and
//! as many states of self-stress (s = columns − rank) as its redundant constraints
//! (6·loops − rank of the loop-closure matrix) — with the latched joints locked, i.e. their
//! columns removed from the loop-closure matrix. The two ranks come from different matrices of
//! different sizes (frame element forces against node and release freedoms; joint screws
//! against loops), so agreement is a real check of the whole translation.
//!
//! Latch sets per file: none, every joint ("all", so m = 0), and the first joint alone.
//! Members are one element each: the counts do not depend on division (an interior node adds
//! six rows and an element six columns), and it keeps the dense SVD of the equilibrium matrix
//! below its size limit for the larger files.

use screwkit_graph::structure::StructureSpec;
use screwkit_graph::{JointId, Topology};
use screwkit_kinematics::ConstraintMatrix;
use screwkit_structure::equilibrium::DENSE_LIMIT;
use screwkit_structure::from_mechanism::build;
use screwkit_structure::{EquilibriumOptions, StructureError, equilibrium};
use screwkit_test_support::graphs::{graph_files, load_graph};

/// Relative rank tolerance of both decisions (the default of `mobility` and of the
/// equilibrium analysis).
const TOLERANCE: f64 = 1e-9;

/// (mobility, redundant constraints) from the loop-closure matrix without the latched joints'
/// columns: an SVD of the screws alone, nothing of the structure.
fn screw_counts(m: &screwkit_graph::Mechanism, latched: &[usize]) -> (usize, usize) {
    let topology = Topology::new(m);
    let c = ConstraintMatrix::reference(m, &topology).expect("constraint matrix");
    let offsets = m.freedom_offsets();
    let keep: Vec<usize> = (0..m.joints.len())
        .filter(|j| !latched.contains(j))
        .flat_map(|j| offsets[j]..offsets[j] + m.joints[j].kind.freedoms())
        .collect();
    let rows = c.matrix.nrows();
    let a = nalgebra::DMatrix::from_fn(rows, keep.len(), |i, k| c.matrix[(i, keep[k])]);
    let sv = if rows == 0 || keep.is_empty() {
        Vec::new()
    } else {
        a.singular_values().iter().copied().collect::<Vec<f64>>()
    };
    let largest = sv.iter().copied().fold(0.0, f64::max);
    let rank = sv.iter().filter(|&&s| s > TOLERANCE * largest).count();
    (keep.len() - rank, rows - rank)
}

#[test]
fn equilibrium_counts_equal_mobility_and_redundancy_on_every_graph() {
    let mut checked = 0;
    let mut skipped = Vec::new();
    let mut failures = Vec::new();
    for name in graph_files() {
        let m = load_graph(&name, &[]);
        let k = screwkit_test_support::graphs::kinematics_of(&m);
        let q = k.reference();
        let latch_sets: Vec<(&str, Vec<usize>)> = vec![
            ("none", vec![]),
            ("all", (0..m.joints.len()).collect()),
            ("first", vec![0]),
        ];
        for (label, latched) in latch_sets {
            let mut spec: StructureSpec = m.structure.clone().unwrap_or_default();
            spec.latched = latched.iter().copied().map(JointId::new).collect();
            spec.elements = 1;
            spec.loads.clear();
            spec.supports.clear();
            let s = match build(&m, &k, &q, &spec) {
                Ok(s) => s,
                Err(e) => {
                    failures.push(format!("{name} ({label}): {e}"));
                    continue;
                }
            };
            let eq = match equilibrium(&s.model, &EquilibriumOptions::default()) {
                Ok(eq) => eq,
                Err(StructureError::TooLarge { size, .. }) => {
                    skipped.push(format!("{name} ({label}): {size} > {DENSE_LIMIT}"));
                    continue;
                }
                Err(e) => panic!("{name} ({label}): {e}"),
            };
            let (mobility, redundant) = screw_counts(&m, &latched);
            if (eq.mechanisms, eq.self_stress_states) != (mobility, redundant) {
                failures.push(format!(
                    "{name} ({label} latched): structure m = {}, s = {} (gap {:?}); screws mobility {mobility}, redundant {redundant}",
                    eq.mechanisms, eq.self_stress_states, eq.gap
                ));
            }
            if label == "all" {
                assert_eq!(mobility, 0, "{name}: every joint latched leaves no motion");
            }
            checked += 1;
        }
    }
    eprintln!("checked {checked} structures; skipped (dense limit): {skipped:?}");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // Every file with its three latch sets, except the ones above the dense limit.
    assert!(
        checked + skipped.len() == 3 * graph_files().len() && checked >= 3 * 18,
        "checked {checked}, skipped {skipped:?}"
    );
}
