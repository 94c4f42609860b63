//! The sparse solver against the dense truncated-SVD reference, and its linear structure.
//!
//! The dense solver is the independent reference here: a different factorisation (SVD of the
//! world-frame matrix against Cholesky of the loop-frame normal equations with auxiliary
//! running sums), different frames, a different continuation corrector. Both must land on the
//! same configuration, rates and accelerations to 1e-9 relative.

use screwkit_graph::{ParamOverride, Source, Topology, load};
use screwkit_kinematics::sparse::{SparseFailure, SparseStructure};
use screwkit_kinematics::{Engine, Kinematics};

fn kinematics(file: &str, params: &[&str]) -> Kinematics {
    let path = format!("{}/../../graphs/{file}", env!("CARGO_MANIFEST_DIR"));
    let overrides: Vec<ParamOverride> = params
        .iter()
        .map(|p| ParamOverride::parse(p).unwrap())
        .collect();
    let m = load(
        &Source::new(file, std::fs::read_to_string(&path).unwrap()),
        &overrides,
    )
    .unwrap();
    Kinematics::new(&m, &Topology::new(&m)).unwrap()
}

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
        .filter(|f| !k.inputs.contains(f))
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
            .filter(|f| !k.inputs.contains(f))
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
    let path = format!("{}/../../graphs/{file}", env!("CARGO_MANIFEST_DIR"));
    let overrides: Vec<ParamOverride> = params
        .iter()
        .map(|p| ParamOverride::parse(p).unwrap())
        .collect();
    let m = load(
        &Source::new(file, std::fs::read_to_string(&path).unwrap()),
        &overrides,
    )
    .unwrap();
    let t = Topology::new(&m);
    let tol = screwkit_kinematics::DEFAULT_RANK_TOLERANCE;
    if sparse {
        screwkit_kinematics::Mobility::sparse_at_reference(&m, &t, tol).unwrap()
    } else {
        screwkit_kinematics::Mobility::from_matrix(
            &m,
            &t,
            &screwkit_kinematics::ConstraintMatrix::reference(&m, &t).unwrap(),
            tol,
        )
        .unwrap()
    }
}

#[test]
fn sparse_rank_matches_the_dense_svd_on_every_graph() {
    let dir = format!("{}/../../graphs", env!("CARGO_MANIFEST_DIR"));
    let mut files: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|f| f.ends_with(".toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 20);
    for f in &files {
        let (d, s) = (mobility(f, &[], false), mobility(f, &[], true));
        assert_eq!((s.rank, s.mobility), (d.rank, d.mobility), "{f}");
        assert_eq!(s.method, "sparse shift-invert");
        // The dropped values are |J v| of null vectors: roundoff, like the SVD's.
        if let Some(x) = s.largest_dropped_sigma {
            assert!(x < 1e-12, "{f}: largest dropped {x:e}");
        }
        // The smallest kept one is an upper bound on σ_(m+1), and close to it.
        if let (Some(ks), Some(kd)) = (s.smallest_kept_sigma, d.smallest_kept_sigma) {
            assert!(
                ks >= kd * (1.0 - 1e-6),
                "{f}: kept {ks:e} below the SVD's {kd:e}"
            );
            assert!(
                ks <= 10.0 * kd,
                "{f}: kept {ks:e} far above the SVD's {kd:e}"
            );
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
