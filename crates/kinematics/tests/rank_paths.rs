//! The fast rank decision (sparse shift-invert, `Mobility::at_reference` from
//! `FAST_RANK_ENTRIES`) against the dense SVD (`Mobility::dense_at_reference`, the reference),
//! on every graph in `graphs/` and on the medium and near-singular sizes the fast path exists
//! for.
//!
//! The claims:
//! - wherever the sparse iteration says it is sure ([`Mobility::is_trusted`]), its rank and
//!   mobility are the dense SVD's, its smallest kept σ/σ_max agrees with the dense one to
//!   [`KEPT_TOLERANCE`] and its largest dropped one is roundoff as the dense one is (below
//!   [`DROPPED_FLOOR`]) or agrees with it to [`KEPT_TOLERANCE`];
//! - `Mobility::at_reference` is then either that sure sparse answer or the dense SVD's exactly
//!   (the fallback): within the dense limit it is never less sure than the dense SVD.

use screwkit_graph::{Mechanism, Topology};
use screwkit_kinematics::mobility::{DENSE_RANK_ENTRIES, FAST_RANK_ENTRIES};
use screwkit_kinematics::{DEFAULT_RANK_TOLERANCE, Mobility, Par, RankMethod};
use screwkit_test_support::{graph_files, load_graph};

/// Relative agreement of the smallest kept singular value (and of a dropped one above roundoff)
/// with the dense SVD's. The iteration stops when the extrapolated error of the value is below
/// 1e-7, and σ_max (Lanczos, to a residual of 1e-6 of σ_max²) carries 5e-7; but within a cluster of
/// nearly equal singular values the block converges to the cluster, not to its lowest member:
/// the latched 20-unit ring has dozens within 1e-6 of each other, and its smallest kept value
/// comes out 1.2e-6 above the dense SVD's (elsewhere 1e-8 and below).
const KEPT_TOLERANCE: f64 = 1e-5;

/// Dropped values at or below this (relative to σ_max) are roundoff in both methods: the dense
/// SVD's are ~1e-16, the iteration's |J v| of its null vectors up to ~1e-14.
const DROPPED_FLOOR: f64 = 1e-12;

fn paths(m: &Mechanism) -> (Mobility, Mobility, Mobility) {
    let t = Topology::new(m);
    let tol = DEFAULT_RANK_TOLERANCE;
    (
        Mobility::dense_at_reference(m, &t, tol, Par::Seq).unwrap(),
        Mobility::sparse_at_reference(m, &t, tol, Par::Seq).unwrap(),
        Mobility::at_reference(m, &t, tol, Par::Seq).unwrap(),
    )
}

fn close(got: f64, want: f64) -> bool {
    (got - want).abs() <= KEPT_TOLERANCE * want.abs()
}

/// A sure sparse decision against the dense one; returns whether the sparse one was sure.
fn check_sparse(what: &str, dense: &Mobility, sparse: &Mobility) -> bool {
    assert_eq!(sparse.method, RankMethod::SparseShiftInvert, "{what}");
    if !sparse.is_trusted() {
        return false;
    }
    assert_eq!(
        (sparse.rank, sparse.mobility, sparse.redundant_constraints),
        (dense.rank, dense.mobility, dense.redundant_constraints),
        "{what}: a sure sparse decision differs from the dense SVD's"
    );
    match (sparse.smallest_kept_sigma, dense.smallest_kept_sigma) {
        (Some(s), Some(d)) => assert!(close(s, d), "{what}: smallest kept {s:e}, dense {d:e}"),
        (None, None) => {}
        other => panic!("{what}: smallest kept {other:?}"),
    }
    match (sparse.largest_dropped_sigma, dense.largest_dropped_sigma) {
        (Some(s), Some(d)) => assert!(
            (s <= DROPPED_FLOOR && d <= DROPPED_FLOOR) || close(s, d),
            "{what}: largest dropped {s:e}, dense {d:e}"
        ),
        (None, None) => {}
        other => panic!("{what}: largest dropped {other:?}"),
    }
    true
}

/// `at_reference` is the sure sparse decision or exactly the dense one, by size.
fn check_at_reference(what: &str, m: &Mechanism, dense: &Mobility, fast: &Mobility) {
    let entries = 6 * dense.loops * dense.freedoms;
    let sparse_allowed = (FAST_RANK_ENTRIES..=DENSE_RANK_ENTRIES).contains(&entries);
    match fast.method {
        RankMethod::SparseShiftInvert => {
            assert!(sparse_allowed, "{what}: sparse at {entries} entries");
            assert!(
                check_sparse(what, dense, fast),
                "{what}: unsure sparse kept"
            );
        }
        RankMethod::DenseSvd => {
            assert_eq!(fast.singular_values, dense.singular_values, "{what}");
            assert_eq!(fast.rank, dense.rank, "{what}");
        }
        // `at_reference` works on an expanded mechanism: the cyclic blocks are the file
        // loader's choice (screwkit_api::symmetry), never this function's.
        RankMethod::CyclicFourier => panic!("{what}: at_reference chose the cyclic blocks"),
    }
    // Never less sure than the dense SVD within the dense limit.
    if dense.is_trusted() {
        assert!(fast.is_trusted(), "{what}: {:?}", fast.rank_warning());
    }
    assert!(fast.within_dense_limit(), "{what} ({})", m.name);
}

#[test]
fn the_sparse_decision_agrees_with_the_dense_svd_on_every_graph() {
    let files = graph_files();
    assert!(files.len() >= 20);
    let mut sure = 0;
    for f in &files {
        let m = load_graph(f, &[]);
        let (dense, sparse, fast) = paths(&m);
        if check_sparse(f, &dense, &sparse) {
            sure += 1;
        }
        check_at_reference(f, &m, &dense, &fast);
    }
    // Every file in graphs/ has a clear rank decision: the iteration is sure on all of them.
    assert_eq!(sure, files.len());
}

/// Medium sizes (the ring from 100 to 600 joints, the lazy tongs and the A02 benchmark chain)
/// where `at_reference` takes the sparse path, and where it must.
#[test]
fn medium_sizes_are_decided_sparse_and_agree_with_the_dense_svd() {
    for (file, params) in [
        ("tsdam-ring.toml", &["units=4"][..]),
        ("tsdam-ring.toml", &["units=20"]),
        ("tsdam-ring.toml", &["units=24"]),
        ("tsdam-ring-latched.toml", &["units=20"]),
        ("tsdam-ring-spherical.toml", &["units=20"]),
        ("lazy-tongs.toml", &["n=100"]),
        ("n-four-bar.toml", &["n=60"]),
    ] {
        let what = format!("{file} {params:?}");
        let m = load_graph(file, params);
        let (dense, sparse, fast) = paths(&m);
        assert!(check_sparse(&what, &dense, &sparse), "{what}: unsure");
        assert_eq!(fast.method, RankMethod::SparseShiftInvert, "{what}");
        check_at_reference(&what, &m, &dense, &fast);
    }
}

/// Near-singular and singular configurations: the TSDAM ring at and next to its lock (rank
/// 23N at phi = 40°, the deployment freedom's singular value → 0 as phi → 40°), the A02 chain
/// flat (theta = 0), the four-bar next to its change point. The iteration must agree or say it
/// is unsure, and `at_reference` then gives the dense SVD's answer.
#[test]
fn near_singular_configurations_agree_or_fall_back_to_the_dense_svd() {
    let mut fell_back = 0;
    for (file, params) in [
        ("tsdam-ring.toml", &["phi=40deg"][..]),
        ("tsdam-ring.toml", &["units=20", "phi=40deg"]),
        ("tsdam-ring.toml", &["units=20", "phi=39.9deg"]),
        ("tsdam-ring.toml", &["units=20", "phi=39.999deg"]),
        ("tsdam-ring.toml", &["units=20", "phi=39.99999deg"]),
        ("tsdam-ring.toml", &["units=20", "phi=39.9999999deg"]),
        ("tsdam-ring.toml", &["units=20", "phi=39.999999999deg"]),
        ("n-four-bar.toml", &["n=60", "theta=0"]),
        ("n-four-bar.toml", &["n=60", "theta=1e-4"]),
        ("four-bar-change-point.toml", &[]),
    ] {
        let what = format!("{file} {params:?}");
        let m = load_graph(file, params);
        let (dense, sparse, fast) = paths(&m);
        if !check_sparse(&what, &dense, &sparse) {
            fell_back += 1;
            assert_eq!(fast.method, RankMethod::DenseSvd, "{what}");
        }
        check_at_reference(&what, &m, &dense, &fast);
    }
    // The nearest approaches to the lock are beyond what the normal equations resolve: at
    // least one case exercises the fallback.
    assert!(fell_back >= 1);
}
