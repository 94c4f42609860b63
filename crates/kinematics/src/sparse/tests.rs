//! The sparse structure and factor against rules stated independently of the code: the
//! documented cutting of loops into blocks, A and Aᵀ as adjoints, the QR fallback against a
//! known solution, and the relative residual as a relative measure. On the 12-unit TSDAM ring,
//! whose long loop is cut into segments (several blocks, auxiliary running sums).

use super::*;
use crate::solve::Kinematics;
use screwkit_graph::{Source, Topology, load};

/// The ring's kinematics, its structure (every non-input freedom unknown) and the columns at
/// the reference configuration.
pub(super) fn ring() -> (Kinematics, SparseStructure, Vec<[f64; 6]>, usize) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../graphs/tsdam-ring.toml");
    let text = std::fs::read_to_string(path).unwrap();
    let m = load(&Source::new(path, text), &[]).unwrap();
    let k = Kinematics::new(&m, &Topology::new(&m)).unwrap();
    let n = k.model.freedom_count();
    let unknowns: Vec<usize> = (0..n)
        .filter(|&f| !k.inputs.contains(&screwkit_graph::FreedomId::new(f)))
        .collect();
    let passive = unknowns.len();
    let st = SparseStructure::new(&k.model, &unknowns).unwrap();
    let state = crate::engine::evaluate(&k.model, &k.geometry, &vec![0.0; n]);
    (k, st, state.columns, passive)
}

fn inner(a: &[[f64; 6]], b: &[[f64; 6]]) -> f64 {
    a.iter()
        .flatten()
        .zip(b.iter().flatten())
        .map(|(p, q)| p * q)
        .sum()
}

/// A loop of at most `DIRECT_TERMS` terms is one block; a longer one is cut into
/// ⌈terms / SEGMENT_TERMS⌉ segments joined by running sums of six unknowns each.
#[test]
fn loops_are_cut_into_blocks_as_documented() {
    let (k, st, _, passive) = ring();
    let lengths: Vec<usize> = st.term_offset.windows(2).map(|w| w[1] - w[0]).collect();
    assert_eq!(lengths.len(), k.model.loops.len());
    let segments: Vec<usize> = lengths
        .iter()
        .map(|&t| {
            if t <= DIRECT_TERMS {
                1
            } else {
                t.div_ceil(SEGMENT_TERMS)
            }
        })
        .collect();
    assert!(
        segments.iter().any(|&s| s > 1),
        "no loop is long: {lengths:?}"
    );
    assert_eq!(st.blocks(), segments.iter().sum::<usize>());
    let running_sums: usize = segments.iter().map(|s| s - 1).sum();
    assert_eq!(st.unknowns, passive + 6 * running_sums);
}

/// The factor's A and Aᵀ, auxiliary running sums included, are adjoint:
/// ⟨A x, b⟩ = ⟨x, Aᵀ b⟩ for fixed pseudo-random x and b. (A wrong Aᵀ is invisible to a
/// consistent solve, which refinement drives to r = 0 whatever Aᵀ it uses, but not to a
/// least-squares one.)
#[test]
fn the_augmented_transpose_is_the_adjoint() {
    let (_, st, columns, _) = ring();
    let factor = st.factor(&columns).unwrap();
    let mut next = screwkit_test_support::noise(0x9e37_79b9_7f4a_7c15);
    let x: Vec<f64> = (0..st.unknowns).map(|_| next()).collect();
    let b: Vec<[f64; 6]> = (0..st.blocks())
        .map(|_| std::array::from_fn(|_| next()))
        .collect();
    let ax = factor.apply(&x);
    let atb = factor.apply_transpose(&b);
    let lhs = inner(&ax, &b);
    let rhs: f64 = x.iter().zip(&atb).map(|(p, q)| p * q).sum();
    let size: f64 = ax.iter().flatten().map(|v| v.abs()).sum();
    assert!(size > 1e-3, "A x vanished");
    assert!(
        (lhs - rhs).abs() <= 1e-12 * size,
        "⟨Ax, b⟩ = {lhs:e}, ⟨x, Aᵀb⟩ = {rhs:e}"
    );
}

/// The QR fallback of a system of several blocks solves it: for b = A x₀ the sparse QR's
/// least-squares solution is x₀ (A has full column rank: the normal matrix factored), to
/// 1e-10 relative, like the normal equations'.
#[test]
fn the_qr_fallback_recovers_a_known_solution() {
    let (_, st, columns, _) = ring();
    assert!(st.blocks() > 1);
    let factor = st.factor(&columns).unwrap();
    let mut next = screwkit_test_support::noise(0x2545_f491_4f6c_dd1d);
    let x0: Vec<f64> = (0..st.unknowns).map(|_| next()).collect();
    let b = factor.apply(&x0);
    let qr = factor.qr().expect("the ring's QR fits the default memory");
    let rows = 6 * st.blocks();
    let mut rhs = faer::Mat::from_fn(rows, 1, |i, _| b[i / 6][i % 6]);
    qr_lstsq_in_place(qr, rhs.as_mut(), st.par());
    let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let err: Vec<f64> = (0..st.unknowns).map(|i| rhs[(i, 0)] - x0[i]).collect();
    assert!(
        norm(&err) <= 1e-10 * norm(&x0),
        "QR: |x − x₀| = {:e}",
        norm(&err)
    );
    let (x, rel) = factor.solve(&b, 0.0);
    let err: Vec<f64> = x.iter().zip(&x0).map(|(a, b)| a - b).collect();
    assert!(
        norm(&err) <= 1e-10 * norm(&x0),
        "normal: |x − x₀| = {:e}",
        norm(&err)
    );
    assert!(rel <= 1e-13, "relative residual {rel:e}");
}

/// The relative residual is relative: scaling the right-hand side by λ (no floor) scales the
/// least-squares solution by λ and leaves the reported residual as it is, for a right-hand
/// side A cannot reach (pseudo-random: a residual of order one) — with the normal equations
/// alone and with the QR fallback, which such a residual always asks for (`accurate`), several
/// blocks of right-hand side and all.
#[test]
fn the_relative_residual_does_not_depend_on_the_scale() {
    for accurate in [false, true] {
        scaled_solves(accurate);
    }
}

fn scaled_solves(accurate: bool) {
    let (_, st, columns, _) = ring();
    let factor = st.factor(&columns).unwrap();
    let mut next = screwkit_test_support::noise(0x1234_5678_9abc_def1);
    let b: Vec<[f64; 6]> = (0..st.blocks())
        .map(|_| std::array::from_fn(|_| next()))
        .collect();
    let (x1, rel1) = factor.solve_with(&b, 0.0, accurate);
    assert!(rel1 > 1e-3, "b is (nearly) in the range of A: {rel1:e}");
    assert!(rel1 > QR_TRIGGER && !factor.qr_refused());
    for lambda in [1e-6, 1e6] {
        let scaled: Vec<[f64; 6]> = b.iter().map(|r| r.map(|v| lambda * v)).collect();
        let (x, rel) = factor.solve_with(&scaled, 0.0, accurate);
        assert!(
            (rel - rel1).abs() <= 1e-12 * rel1,
            "accurate {accurate}, λ = {lambda:e}: residual {rel:e}, unscaled {rel1:e}"
        );
        for (a, b) in x.iter().zip(&x1) {
            assert!((a - lambda * b).abs() <= 1e-10 * lambda * (1.0 + b.abs()));
        }
    }
}

/// The QR fallback's memory is counted as its factors' values (8 bytes each) and indices
/// (4 bytes each, `u32`) from faer's symbolic analysis: exactly at that many bytes the QR is
/// made, one byte less and it is refused.
#[test]
fn the_qr_memory_limit_is_exact() {
    let (_, st, columns, _) = ring();
    let sizes = faer::sparse::linalg::qr::factorize_symbolic_qr(st.a_pattern(), Default::default())
        .unwrap();
    let bytes = 8 * sizes.len_val() + 4 * sizes.len_idx();
    assert!(bytes > 1000, "{bytes} bytes");
    for (limit, made) in [(bytes, true), (bytes - 1, false)] {
        let (_, st, _, _) = ring();
        let st = st.with_qr_memory(limit);
        let factor = st.factor(&columns).unwrap();
        assert_eq!(
            factor.qr().is_some(),
            made,
            "limit {limit} for {bytes} bytes"
        );
        assert_eq!(factor.qr_refused(), !made);
    }
}

/// The fused residual and transposed product is the residual `per_loop` − J v, put on each
/// loop's last block and multiplied by Aᵀ, done in three separate passes: on the ring, whose
/// long loop has several blocks (auxiliary unknowns on the last one), with and without a
/// loop-level right-hand side.
#[test]
fn the_fused_residual_is_the_residual_then_the_transpose() {
    let (k, st, columns, _) = ring();
    let mut next = screwkit_test_support::noise(0x0bad_cafe_f00d_0001);
    let v: Vec<f64> = (0..k.model.freedom_count()).map(|_| next()).collect();
    let loops = st.term_offset.len() - 1;
    let given: Vec<[f64; 6]> = (0..loops)
        .map(|_| std::array::from_fn(|_| next()))
        .collect();
    for per_loop in [None, Some(&given[..])] {
        let applied = st.loop_apply(&columns, &v);
        let residual: Vec<[f64; 6]> = (0..loops)
            .map(|l| std::array::from_fn(|i| per_loop.map_or(0.0, |p| p[l][i]) - applied[l][i]))
            .collect();
        let norm = residual.iter().flatten().map(|x| x * x).sum::<f64>().sqrt();
        let mut blocks = vec![[0.0; 6]; st.blocks()];
        st.loop_rhs_into(&residual, &mut blocks);
        let mut expected = vec![0.0; st.unknowns];
        st.apply_transpose_into(&columns, &blocks, &mut expected);
        let mut fused = vec![f64::NAN; st.unknowns];
        let fused_norm = st.loop_residual_transpose_into(&columns, per_loop, &v, &mut fused);
        assert!(
            (fused_norm - norm).abs() <= 1e-14 * norm,
            "{fused_norm} {norm}"
        );
        let scale = expected.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let d = fused
            .iter()
            .zip(&expected)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        assert!(d <= 1e-13 * scale, "{d:e} of {scale:e}");
        assert!(
            expected
                .iter()
                .skip(st.unknown_freedoms.len())
                .any(|&x| x != 0.0)
        );
    }
}
