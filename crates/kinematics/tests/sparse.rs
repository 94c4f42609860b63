//! The sparse solver against the dense truncated-SVD reference, and its linear structure.
//!
//! The dense solver is the independent reference here: a different factorisation (SVD of the
//! world-frame matrix against Cholesky of the loop-frame normal equations with auxiliary
//! running sums), different frames, a different continuation corrector. Both must land on the
//! same configuration, rates and accelerations to 1e-9 relative.

use screwkit_graph::Topology;
use screwkit_kinematics::{Engine, RankMethod};
use screwkit_kinematics::{SparseFailure, SparseStructure};
use screwkit_test_support::{graph_files, kinematics, load_graph};

fn rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(1e-300f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale.max(1.0)
}

/// Solve with both engines and compare everything.
fn compare(file: &str, params: &[&str], targets: &[f64], rates: &[f64], accels: &[f64]) {
    let mut dense = kinematics(file, params);
    dense.engine = Engine::Dense;
    let mut sparse = dense.clone();
    sparse.engine = Engine::Sparse;
    let from = dense.reference();
    let (cd, sd) = dense
        .position_and_motion(&from, targets, rates, accels)
        .unwrap();
    let (cs, ss) = sparse
        .position_and_motion(&from, targets, rates, accels)
        .unwrap();
    assert!(!cd.sparse);
    assert!(cs.sparse, "{file}: the sparse solver answered");
    let tol = 1e-9;
    assert!(
        rel(&cs.q, &cd.q) < tol,
        "{file}: q differs by {:e}",
        rel(&cs.q, &cd.q)
    );
    assert!(
        rel(&ss.qd, &sd.qd) < tol,
        "{file}: qd differs by {:e}",
        rel(&ss.qd, &sd.qd)
    );
    assert!(
        rel(&ss.qdd, &sd.qdd) < tol,
        "{file}: qdd differs by {:e}",
        rel(&ss.qdd, &sd.qdd)
    );
    for (ps, pd) in ss.points.iter().zip(&sd.points) {
        for (a, b) in [
            (ps.position, pd.position),
            (ps.velocity, pd.velocity),
            (ps.acceleration, pd.acceleration),
        ] {
            assert!(
                (a - b).amax() < tol * b.amax().max(1.0),
                "{file}: point motion differs"
            );
        }
    }
    assert!(cs.residual < 1e-10, "{file}: residual {:e}", cs.residual);
    // The standalone motion solve agrees with the combined one.
    let again = sparse.motion(&cs.q, rates, accels).unwrap();
    assert!(rel(&again.qdd, &ss.qdd) < tol);
}

#[test]
fn sparse_matches_dense_on_the_examples() {
    compare("four-bar.toml", &[], &[2.0], &[1.3], &[-0.4]);
    compare("slider-crank.toml", &[], &[-1.1], &[0.7], &[0.2]);
    compare(
        "five-bar.toml",
        &[],
        &[0.4, -0.3],
        &[1.0, 0.5],
        &[0.1, -0.2],
    );
    compare("six-bar.toml", &[], &[0.9], &[1.0], &[0.3]);
    compare("bennett.toml", &[], &[1.2], &[1.0], &[0.5]);
    compare("sarrus.toml", &[], &[0.5], &[0.8], &[0.0]);
    compare("bricard-line-symmetric.toml", &[], &[0.3], &[1.0], &[0.0]);
    compare("spherical-four-bar.toml", &[], &[1.0], &[1.0], &[0.5]);
    compare("tsdam-unit.toml", &[], &[0.2], &[0.1], &[0.02]);
}

#[test]
fn sparse_matches_dense_on_long_chains_and_rings() {
    // A 40-cell lazy-tongs chain and a 12-unit TSDAM ring: the ring's loop round the hubs is
    // longer than a direct block, so it is solved with auxiliary running sums.
    compare("lazy-tongs.toml", &["n=40"], &[0.004], &[0.01], &[0.001]);
    compare("tsdam-ring.toml", &["units=12"], &[0.3], &[0.05], &[0.01]);
}

#[test]
fn an_idle_freedom_falls_back_to_the_dense_solver() {
    // RSSR: the coupler's spin about its own line is free whatever the input; the normal matrix
    // is singular, the sparse factorisation says so, and the dense solver answers (holding the
    // spin still, as its minimum-norm solution does).
    let k = kinematics("rssr.toml", &[]);
    let passive: Vec<usize> = (0..k.model.freedom_count())
        .filter(|&f| !k.inputs.contains(&screwkit_graph::FreedomId::new(f)))
        .collect();
    let st = SparseStructure::new(&k.model, &passive).unwrap();
    let state = screwkit_kinematics::engine::evaluate(&k.model, &k.geometry, &k.reference());
    assert_eq!(
        st.factor(&state.columns).err(),
        Some(SparseFailure::NotPositiveDefinite)
    );
    let mut sparse = k.clone();
    sparse.engine = Engine::Sparse;
    let (c, s) = sparse
        .position_and_motion(&k.reference(), &[0.4], &[1.0], &[0.0])
        .unwrap();
    assert!(c.residual < 1e-10);
    assert!(!c.sparse, "the dense solver answered");
    assert_eq!(s.info.idle, 1);
}

#[test]
fn the_normal_matrix_grows_linearly() {
    // Entries of the normal matrix per freedom stay bounded as the mechanism grows: the cycle
    // basis keeps loops local and the ring's long loop is cut into segments. (A dense block for
    // the ring's loop alone would hold ~(4N)²/2 entries: 460 000 at N = 96.)
    let per_freedom = |file: &str, param: &str| {
        let k = kinematics(file, &[param]);
        let passive: Vec<usize> = (0..k.model.freedom_count())
            .filter(|&f| !k.inputs.contains(&screwkit_graph::FreedomId::new(f)))
            .collect();
        let st = SparseStructure::new(&k.model, &passive).unwrap();
        st.normal_entries() as f64 / k.model.freedom_count() as f64
    };
    for (file, small, large) in [
        ("lazy-tongs.toml", "n=20", "n=400"),
        ("tsdam-ring.toml", "units=12", "units=96"),
    ] {
        let (a, b) = (per_freedom(file, small), per_freedom(file, large));
        assert!(
            b < 1.2 * a,
            "{file}: {a:.1} entries per freedom at {small}, {b:.1} at {large}"
        );
    }
}

fn mobility(file: &str, params: &[&str], sparse: bool) -> screwkit_kinematics::Mobility {
    let m = load_graph(file, params);
    let t = Topology::new(&m);
    let tol = screwkit_kinematics::DEFAULT_RANK_TOLERANCE;
    if sparse {
        screwkit_kinematics::Mobility::sparse_at_reference(
            &m,
            &t,
            tol,
            screwkit_kinematics::Par::Seq,
        )
        .unwrap()
    } else {
        screwkit_kinematics::Mobility::from_matrix(
            &m,
            &t,
            &screwkit_kinematics::ConstraintMatrix::reference(&m, &t).unwrap(),
            tol,
            screwkit_kinematics::Par::Seq,
        )
        .unwrap()
    }
}

/// The matrix the sparse rank decision iterates on (the loop-frame loop-closure matrix over
/// the freedoms that are in a loop, [`SparseStructure::loop_apply`]), assembled densely column
/// by column, and its singular values relative to the largest, decreasing: nalgebra's dense
/// SVD, independent of the shift-invert iteration, the power iteration for σ_max and the
/// Rayleigh–Ritz step.
fn dense_spectrum_of_the_sparse_matrix(file: &str) -> Vec<f64> {
    let k = kinematics(file, &[]);
    let model = &k.model;
    let n = model.freedom_count();
    let mut in_loop = vec![false; n];
    for f in model.loops.iter().flatten() {
        in_loop[f.freedom] = true;
    }
    let unknowns: Vec<usize> = (0..n).filter(|&f| in_loop[f]).collect();
    if unknowns.is_empty() {
        // An open chain (graphs/pendulum.toml): no loop, no matrix, rank 0.
        return Vec::new();
    }
    let st = SparseStructure::new(model, &unknowns).unwrap();
    let state = screwkit_kinematics::engine::evaluate(model, &k.geometry, &vec![0.0; n]);
    let mut columns = Vec::new();
    for &f in &unknowns {
        let mut v = vec![0.0; n];
        v[f] = 1.0;
        let column: Vec<f64> = st
            .loop_apply(&state.columns, &v)
            .iter()
            .flatten()
            .copied()
            .collect();
        columns.push(nalgebra::DVector::from_vec(column));
    }
    let a = nalgebra::DMatrix::from_columns(&columns);
    let mut s: Vec<f64> = a.singular_values().iter().copied().collect();
    s.sort_by(|x, y| y.total_cmp(x));
    // A matrix wider than tall maps the extra directions to zero.
    s.resize(unknowns.len(), 0.0);
    let largest = s[0];
    s.iter().map(|x| x / largest).collect()
}

/// The sparse decision's smallest kept singular value relative to σ_max, against the dense
/// SVD's σ_rank/σ_max of the same matrix, relative. The smallest kept value converges fast
/// (shift-invert, by μ/(σ² + μ) per iteration: measured 3e-8 at worst, Bricard and four-bar),
/// but the ratio also carries σ_max from 30 power iterations, which converge from below at
/// (σ₂/σ₁)⁶⁰ and give "a few digits" (sparse_rank.rs): 1.3e-3 on the RSSR, whose largest two
/// singular values are close.
const SPARSE_SIGMA_TOLERANCE: f64 = 1e-2;

#[test]
fn sparse_rank_matches_the_dense_svd_on_every_graph() {
    let files = graph_files();
    assert!(files.len() >= 20);
    for f in &files {
        let (d, s) = (mobility(f, &[], false), mobility(f, &[], true));
        // The rank of the world-frame matrix (the dense reference) and of the loop-frame one
        // the sparse solver uses are the same decision.
        assert_eq!((s.rank, s.mobility), (d.rank, d.mobility), "{f}");
        assert_eq!(s.method, RankMethod::SparseShiftInvert);
        let spectrum = dense_spectrum_of_the_sparse_matrix(f);
        let constrained = spectrum.len();
        let rank = spectrum
            .iter()
            .filter(|&&x| x > screwkit_kinematics::DEFAULT_RANK_TOLERANCE)
            .count();
        assert_eq!(s.rank, rank, "{f}: {spectrum:?}");
        // The dropped values are |J v| of null vectors: roundoff, like the SVD's.
        if let Some(x) = s.largest_dropped_sigma {
            assert!(x < 1e-12, "{f}: largest dropped {x:e}");
            assert!(rank < constrained, "{f}");
        }
        match (s.smallest_kept_sigma, rank.checked_sub(1)) {
            (Some(ks), Some(i)) => {
                let want = spectrum[i];
                assert!(
                    (ks - want).abs() <= SPARSE_SIGMA_TOLERANCE * want,
                    "{f}: smallest kept {ks:e}, dense SVD of the same matrix {want:e}"
                );
                // A Ritz value is an upper bound on the singular value it approximates
                // (interlacing), and σ_max by power iteration converges from below.
                assert!(ks >= want * (1.0 - 1e-12), "{f}: {ks:e} below {want:e}");
            }
            (None, None) => {}
            other => panic!("{f}: kept {other:?}"),
        }
    }
}

#[test]
fn sparse_rank_of_large_mechanisms_matches_their_closed_forms() {
    // Closed forms from the files' headers: the TSDAM ring has mobility 1 for every N; the
    // spherical-hub ring N − 2; lazy tongs 1 for every n (a 400-cell chain is already
    // ill-conditioned: its smallest kept singular value is near 1e-6).
    assert_eq!(mobility("tsdam-ring.toml", &["units=96"], true).mobility, 1);
    assert_eq!(
        mobility("tsdam-ring-spherical.toml", &["units=30"], true).mobility,
        28
    );
    assert_eq!(mobility("lazy-tongs.toml", &["n=400"], true).mobility, 1);
}

/// The structure's bookkeeping on the four-bar, counted by hand: one loop of four terms (below
/// `DIRECT_TERMS`, so one block and no auxiliary unknowns), the three passive freedoms as
/// unknowns and the input as none, and a dense 3 × 3 normal matrix: 6 entries in its lower
/// triangle.
#[test]
fn the_four_bar_structure_counted_by_hand() {
    let k = kinematics("four-bar.toml", &[]);
    let input = k.inputs[0].index();
    let passive: Vec<usize> = (0..4).filter(|&f| f != input).collect();
    let st = SparseStructure::new(&k.model, &passive).unwrap();
    assert_eq!(st.blocks(), 1);
    assert_eq!(st.normal_entries(), 6);
    assert_eq!(st.unknown_of(input), None);
    let mut unknowns: Vec<usize> = passive.iter().map(|&f| st.unknown_of(f).unwrap()).collect();
    unknowns.sort();
    assert_eq!(unknowns, [0, 1, 2]);
}

/// `loop_apply_transpose` is the adjoint of `loop_apply`: ⟨J v, w⟩ = ⟨v, Jᵀ w⟩ for any v, w
/// (here fixed pseudo-random ones), on a single loop and on a ring whose long loop is cut into
/// segments.
#[test]
fn the_loop_transpose_is_the_adjoint() {
    for (file, params) in [
        ("bennett.toml", &[][..]),
        ("tsdam-ring.toml", &["units=12"][..]),
    ] {
        let k = kinematics(file, params);
        let n = k.model.freedom_count();
        let all: Vec<usize> = (0..n).collect();
        let st = SparseStructure::new(&k.model, &all).unwrap();
        let state = screwkit_kinematics::engine::evaluate(&k.model, &k.geometry, &vec![0.0; n]);
        let mut next = screwkit_test_support::noise(0x2545_f491_4f6c_dd1d);
        let v: Vec<f64> = (0..n).map(|_| next()).collect();
        let w: Vec<[f64; 6]> = (0..k.model.loops.len())
            .map(|_| std::array::from_fn(|_| next()))
            .collect();
        let jv = st.loop_apply(&state.columns, &v);
        let jtw = st.loop_apply_transpose(&state.columns, &w, n);
        let lhs: f64 = jv
            .iter()
            .flatten()
            .zip(w.iter().flatten())
            .map(|(a, b)| a * b)
            .sum();
        let rhs: f64 = v.iter().zip(&jtw).map(|(a, b)| a * b).sum();
        let size: f64 = jv.iter().flatten().map(|x| x.abs()).sum();
        assert!(size > 1e-3, "{file}: J v vanished");
        assert!(
            (lhs - rhs).abs() <= 1e-12 * size,
            "{file}: ⟨Jv, w⟩ = {lhs:e}, ⟨v, Jᵀw⟩ = {rhs:e}"
        );
    }
}

/// Every failure says what it is in words a user can act on; the ill-conditioned one states the
/// memory budget of the sparse QR it refused (`QR_MEMORY`, 256 MiB).
#[test]
fn sparse_failures_explain_themselves() {
    for (failure, words) in [
        (
            SparseFailure::Unconstrained {
                freedom: screwkit_graph::FreedomId::new(3),
            },
            &["freedom 3 is in no loop"][..],
        ),
        (
            SparseFailure::NotPositiveDefinite,
            &["dependent", "singular configuration", "smaller copy"][..],
        ),
        (
            SparseFailure::IllConditioned {
                residual: 2.5e-9,
                qr_memory: 256 << 20,
            },
            &["ill-conditioned", "2.5e-9", "256 MB"][..],
        ),
        (
            SparseFailure::Inconsistent { residual: 1.5e-3 },
            &["no exact solution", "1.5e-3"][..],
        ),
        (
            SparseFailure::Factorization("out of memory".into()),
            &["sparse factorisation failed: out of memory"][..],
        ),
    ] {
        let text = failure.to_string();
        for w in words {
            assert!(text.contains(w), "{failure:?}: `{text}` lacks `{w}`");
        }
    }
}

/// Dependent inputs on the sparse engine itself (the facade hands them to the dense solver):
/// the four-bar driven at both grounded pivots, crank turning and rocker held, has no rates —
/// the rest is a rigid triangle. The failure is an inconsistency, not an ill-conditioned
/// system whose QR was refused.
#[test]
fn sparse_rates_of_dependent_inputs_are_inconsistent() {
    let mut k = kinematics("four-bar.toml", &[]);
    k.set_inputs(&["O2".to_string(), "O4".to_string()]).unwrap();
    let unknowns: Vec<usize> = (0..4)
        .filter(|&f| !k.inputs.contains(&screwkit_graph::FreedomId::new(f)))
        .collect();
    let st = SparseStructure::new(&k.model, &unknowns).unwrap();
    let state = screwkit_kinematics::engine::evaluate(&k.model, &k.geometry, &k.reference());
    let factor = st.factor(&state.columns).unwrap();
    let mut known = vec![0.0; 4];
    known[k.inputs[0]] = 1.0;
    match screwkit_kinematics::engine::velocity(&st, &factor, &known) {
        Err(SparseFailure::Inconsistent { residual }) => assert!(residual > 1e-3, "{residual:e}"),
        other => panic!("expected an inconsistency, got {other:?}"),
    }
    assert!(!factor.qr_refused());
}

/// The reusable factorisation (its up-looking factorisation and direct triangular sweeps on
/// a layout read off faer's symbolic analysis, with the fill-reducing permutation) solves
/// the normal equations as faer's own factorisation and solve do, to the roundoff the
/// conditioning allows: on the four-bar (one block), the Bennett linkage (dependent rows)
/// and a ring whose long loop is segmented (auxiliary unknowns).
#[test]
fn the_direct_sweeps_solve_as_faer_does() {
    for (file, params) in [
        ("four-bar.toml", &[][..]),
        ("bennett.toml", &[][..]),
        ("tsdam-ring.toml", &["units=12"][..]),
    ] {
        let k = kinematics(file, params);
        let passive: Vec<usize> = (0..k.model.freedom_count())
            .filter(|&f| !k.inputs.contains(&screwkit_graph::FreedomId::new(f)))
            .collect();
        let st = SparseStructure::new(&k.model, &passive).unwrap();
        let state = screwkit_kinematics::engine::evaluate(&k.model, &k.geometry, &k.reference());
        let mut factor = st.numeric_factor().unwrap();
        let mut columns = state.columns.clone();
        factor.refactor(&st, &mut columns).unwrap();
        let mut next = screwkit_test_support::noise(7);
        let y: Vec<f64> = (0..st.unknowns).map(|_| next()).collect();
        let (mut direct, mut by_faer) = (y.clone(), y.clone());
        factor.solve_normal_in_place(&st, &mut direct);
        factor.solve_normal_in_place_by_faer(&st, &mut by_faer);
        let scale = by_faer.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let d = direct
            .iter()
            .zip(&by_faer)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        // Two backward-stable factorisations of the same normal matrix (the plan's up-looking
        // one and faer's) agree to about κ(N) ε, not bit for bit: κ(N) ≈ 7e5 on the 12-unit
        // ring (computed in sparse::reuse's unit test), so 1e-10.
        assert!(d <= 1e-10 * scale, "{file}: {d:e} of {scale:e}");
        assert!(
            st.simplicial(),
            "{file}: the direct sweeps were not exercised"
        );
    }
}
