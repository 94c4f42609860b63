//! The second-order tangent cone: the quadratic forms on the first-order motions and their real zeros.

use super::Candidate;
use super::linalg::{Rng, dot, identity, in_span, normalize, orthonormalize};
use super::local::Local;
use crate::lsq::LeastSquares;
use crate::model::KinematicModel;
use crate::motion::lie_bias;
use faer::{Mat, Par};

/// Symmetric matrices M_k with Q_k(x) = w_kᵀ b(Σ x_a k_a) / scale, by polarisation of the
/// quadratic bias, and the largest |(I − J J⁺) b| / scale over the pairs (the second-order
/// defect). Rather than a basis of the whole left null space of J (6·loops − rank vectors, an
/// SVD of Jᵀ), the w_k are an orthonormal basis of the span of the projected biases
/// (I − J J⁺) b(k_a, k_c): the only left-null directions in which any form can be nonzero.
pub(super) fn quadratic_forms(
    model: &KinematicModel,
    here: &Local,
    basis: &[Vec<f64>],
    form_tolerance: f64,
) -> (Vec<Vec<Vec<f64>>>, f64) {
    let m = basis.len();
    if m == 0 {
        return (Vec::new(), 0.0);
    }
    let bias = |v: &[f64]| here.outside_range(&lie_bias(model, &here.screws, v));
    let diag: Vec<Vec<f64>> = basis.iter().map(|k| bias(k)).collect();
    let mut pair = vec![vec![Vec::new(); m]; m];
    for a in 0..m {
        pair[a][a] = diag[a].clone();
        for c in a + 1..m {
            let sum: Vec<f64> = basis[a].iter().zip(&basis[c]).map(|(x, y)| x + y).collect();
            let bs = bias(&sum);
            let p: Vec<f64> = (0..bs.len())
                .map(|i| 0.5 * (bs[i] - diag[a][i] - diag[c][i]))
                .collect();
            pair[a][c] = p.clone();
            pair[c][a] = p;
        }
    }
    let largest = pair
        .iter()
        .flatten()
        .map(|p| dot(p, p).sqrt() / here.scale)
        .fold(0.0f64, f64::max);
    let significant: Vec<Vec<f64>> = pair
        .iter()
        .flatten()
        .filter(|p| dot(p, p).sqrt() > form_tolerance * here.scale)
        .cloned()
        .collect();
    let w = orthonormalize(&significant, 1e-8);
    let forms = w
        .iter()
        .map(|u| {
            (0..m)
                .map(|a| (0..m).map(|c| dot(u, &pair[a][c]) / here.scale).collect())
                .collect()
        })
        .collect();
    (forms, largest)
}

pub(super) fn quad(m: &[Vec<f64>], x: &[f64]) -> f64 {
    m.iter()
        .zip(x)
        .map(|(row, xi)| xi * dot(row, x))
        .sum::<f64>()
}

pub(super) fn mat_vec(m: &[Vec<f64>], x: &[f64]) -> Vec<f64> {
    m.iter().map(|row| dot(row, x)).collect()
}

pub(super) fn form_size(m: &[Vec<f64>]) -> f64 {
    m.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()))
}

/// The real cone of binary quadratic forms (K′ of dimension 2), in closed form: the roots of
/// the largest form from its eigen-decomposition, kept where every other form vanishes too.
pub(super) fn binary_cone(forms: &[Vec<Vec<f64>>]) -> Vec<Candidate> {
    let dominant = forms
        .iter()
        .max_by(|a, b| form_size(a).total_cmp(&form_size(b)))
        .expect("at least one nonzero form");
    let (a, b, c) = (dominant[0][0], dominant[0][1], dominant[1][1]);
    let mean = 0.5 * (a + c);
    let rad = (0.5 * (a - c)).hypot(b);
    let (l1, l2) = (mean + rad, mean - rad);
    let phi = 0.5 * (2.0 * b).atan2(a - c);
    let e1 = [phi.cos(), phi.sin()];
    let e2 = [-phi.sin(), phi.cos()];
    let big = l1.abs().max(l2.abs());
    let mut roots: Vec<(Vec<f64>, bool)> = Vec::new();
    if l1.abs() <= 1e-8 * big {
        roots.push((e1.to_vec(), true));
    } else if l2.abs() <= 1e-8 * big {
        roots.push((e2.to_vec(), true));
    } else if l1 * l2 < 0.0 {
        // Q = l1 y1² + l2 y2² = 0 at y1 : y2 = √(−l2) : ±√l1 (l1 > 0 > l2).
        let (s1, s2) = ((-l2).sqrt(), l1.sqrt());
        for sign in [1.0, -1.0] {
            let x = [
                s1 * e1[0] + sign * s2 * e2[0],
                s1 * e1[1] + sign * s2 * e2[1],
            ];
            roots.push((normalize(&x), false));
        }
    }
    let largest = forms.iter().map(|f| form_size(f)).fold(0.0, f64::max);
    roots
        .into_iter()
        .filter(|(x, _)| forms.iter().all(|f| quad(f, x).abs() <= 1e-6 * largest))
        .map(|(x, double)| {
            // Degenerate when no form has a nonzero gradient along the root.
            let flat = forms
                .iter()
                .all(|f| mat_vec(f, &x).iter().all(|g| g.abs() <= 1e-6 * largest));
            Candidate {
                basis: vec![x],
                degenerate: double && flat,
                dimension: 1,
            }
        })
        .collect()
}

/// The real cone of quadratic forms on a space of dimension ≥ 3, by multi-start Gauss–Newton
/// on the unit sphere. Each new zero x is classified by [`component_at`]: a linear component
/// (a smooth branch's tangent space) is kept once per subspace with its dimension; the zeros on
/// curved components (e.g. a quadric cone, the tangent cone of a 2-dimensional motion at its
/// vertex) are gathered into one candidate of up to three well-spread generators.
pub(super) fn sampled_cone(forms: &[Vec<Vec<f64>>], samples: usize, par: Par) -> Vec<Candidate> {
    let m = forms[0].len();
    let largest = forms.iter().map(|f| form_size(f)).fold(0.0, f64::max);
    let mut rng = Rng::new();
    let mut starts: Vec<Vec<f64>> = identity(m);
    // The branches of a chain of cells are lines whose basins shrink with the dimension.
    for _ in 0..samples.max(16 * m) {
        starts.push(rng.unit(m));
    }
    let mut linear: Vec<Candidate> = Vec::new();
    let mut curved: Vec<(Vec<f64>, bool, usize)> = Vec::new();
    for start in starts {
        let known: Vec<Vec<Vec<f64>>> = linear.iter().map(|c| c.basis.clone()).collect();
        let Some(x) = deflated_zero(forms, start, largest, &known, par) else {
            continue;
        };
        // A zero where the forms are degenerate converges only to ~1e-6: a looser test.
        if linear.iter().any(|c| in_span(&c.basis, &x, 1e-4))
            || curved
                .iter()
                .any(|(y, _, _)| in_span(std::slice::from_ref(y), &x, 1e-4))
        {
            continue;
        }
        let flat = forms
            .iter()
            .all(|f| mat_vec(f, &x).iter().all(|g| g.abs() <= 1e-6 * largest));
        let c = component_at(forms, &x, largest, &mut rng, par);
        if c.linear {
            linear.push(Candidate {
                basis: c.basis,
                degenerate: false,
                dimension: c.dimension,
            });
        } else {
            curved.push((x, flat, c.dimension));
        }
    }
    // Where two linear components meet (two planes along a line) the chords span both and the
    // zero reads as curved; it belongs to the components already found, as does a smaller
    // linear component inside a larger one.
    curved.retain(|(x, _, _)| !linear.iter().any(|c| in_span(&c.basis, x, 1e-4)));
    let inside = |a: &Candidate, b: &Candidate| {
        b.basis.len() > a.basis.len() && a.basis.iter().all(|v| in_span(&b.basis, v, 1e-4))
    };
    let keep: Vec<bool> = linear
        .iter()
        .map(|a| !linear.iter().any(|b| inside(a, b)))
        .collect();
    let mut linear: Vec<Candidate> = linear
        .into_iter()
        .zip(keep)
        .filter_map(|(c, k)| k.then_some(c))
        .collect();
    if !curved.is_empty() {
        // Greedy spread: each next generator is the one least aligned with those chosen.
        let mut chosen = vec![curved[0].clone()];
        while chosen.len() < 3.min(curved.len()) {
            let next = curved
                .iter()
                .min_by(|a, b| {
                    let worst = |x: &Vec<f64>| {
                        chosen
                            .iter()
                            .map(|(c, _, _)| dot(c, x).abs())
                            .fold(0.0, f64::max)
                    };
                    worst(&a.0).total_cmp(&worst(&b.0))
                })
                .expect("non-empty")
                .clone();
            if chosen
                .iter()
                .any(|(c, _, _)| dot(c, &next.0).abs() > 1.0 - 1e-9)
            {
                break;
            }
            chosen.push(next);
        }
        linear.push(Candidate {
            degenerate: chosen.iter().all(|(_, flat, _)| *flat),
            dimension: curved.iter().map(|c| c.2).max().unwrap_or(1),
            basis: chosen.into_iter().map(|(x, _, _)| x).collect(),
        });
    }
    linear
}

/// The component of the real cone through one of its zeros x.
pub(super) struct Component {
    /// x first, then an orthonormal basis of the cone's directions at x.
    pub(super) basis: Vec<Vec<f64>>,
    /// Every form vanishes on the span of `basis`: the component is that subspace.
    pub(super) linear: bool,
    /// The local dimension of the cone at x (x's own direction included).
    pub(super) dimension: usize,
}

/// The local dimension of the real cone {Q_k = 0} at its zero x, by testing directions jointly:
/// perturb x by ε in random directions normal to it, return each to the cone (Gauss–Newton on
/// the sphere, a near-orthogonal projection), and count the independent chords. A chord is the
/// cone's own direction at x, so the count is the dimension of the cone there, whatever the
/// forms' gradients say: where they vanish along a line the linearisation overstates the cone
/// (A02 flat: the branch where cells 1 … j−1 stay flat has a j-dimensional linearised cone but is
/// an isolated line), and the perturbations fall back onto x.
pub(super) fn component_at(
    forms: &[Vec<Vec<f64>>],
    x: &[f64],
    largest: f64,
    rng: &mut Rng,
    par: Par,
) -> Component {
    let m = x.len();
    let normal: Vec<Vec<f64>> = {
        let mut all = vec![x.to_vec()];
        all.extend(identity(m));
        orthonormalize(&all, 1e-6)[1..].to_vec()
    };
    const EPS: f64 = 1e-3;
    let samples = 2 * normal.len() + 2;
    let mut chords: Vec<Vec<f64>> = Vec::new();
    for _ in 0..samples {
        let y = rng.unit(normal.len());
        let start: Vec<f64> = (0..m)
            .map(|i| x[i] + EPS * normal.iter().zip(&y).map(|(n, c)| c * n[i]).sum::<f64>())
            .collect();
        let Some(mut z) = sphere_zero(forms, normalize(&start), largest, par) else {
            continue;
        };
        if dot(&z, x) < 0.0 {
            z.iter_mut().for_each(|v| *v = -*v);
        }
        // A projection lands within ε; farther is another component's basin.
        let along = dot(&z, x);
        let chord: Vec<f64> = z
            .iter()
            .zip(x)
            .map(|(a, b)| (a - along * b) / EPS)
            .collect();
        if dot(&chord, &chord).sqrt() <= 3.0 {
            chords.push(chord);
        }
    }
    let mut basis = vec![x.to_vec()];
    if !chords.is_empty() {
        let c = Mat::from_fn(chords.len(), m, |r, j| chords[r][j]);
        // Chords of unit perturbations onto a (d − 1)-dimensional set of directions have
        // singular values ≈ √(samples / (m − 1)) each; the others are O(ε).
        let expected = (chords.len() as f64 / normal.len() as f64).sqrt();
        if let Ok(svd) = crate::dense::svd(c.as_ref(), true, par) {
            for (i, &s) in svd.s.iter().enumerate() {
                if s > 0.1 * expected {
                    basis.push((0..m).map(|j| svd.v[(j, i)]).collect());
                }
            }
        }
    }
    let basis = orthonormalize(&basis, 1e-6);
    let linear = basis.iter().enumerate().all(|(i, a)| {
        basis[i..].iter().all(|b| {
            let s: Vec<f64> = a.iter().zip(b).map(|(p, q)| p + q).collect();
            forms
                .iter()
                .all(|f| quad(f, a).abs() <= 1e-6 * largest && quad(f, &s).abs() <= 1e-6 * largest)
        })
    });
    Component {
        dimension: basis.len(),
        basis,
        linear,
    }
}

/// Gauss–Newton for a common zero of the forms on the unit sphere.
pub(super) fn sphere_zero(
    forms: &[Vec<Vec<f64>>],
    x: Vec<f64>,
    largest: f64,
    par: Par,
) -> Option<Vec<f64>> {
    deflated_zero(forms, x, largest, &[], par)
}

/// Gauss–Newton for a common zero of the forms on the unit sphere away from the subspaces
/// `known` (orthonormal bases): the residual is multiplied by Π (1/d_c² + 1), d_c the distance
/// to subspace c, which is unbounded at every known zero and tends to 1 away from them
/// (deflation: Farrell, Birkisson and Funke, SIAM J. Sci. Comput. 2015). Without it the starts
/// keep falling into the widest basins; A02 with N ≥ 6 cells then misses branches.
pub(super) fn deflated_zero(
    forms: &[Vec<Vec<f64>>],
    mut x: Vec<f64>,
    largest: f64,
    known: &[Vec<Vec<f64>>],
    par: Par,
) -> Option<Vec<f64>> {
    let m = x.len();
    // Projection of x onto each known subspace and the squared distance 1 − |P x|².
    let deflation = |x: &[f64]| -> (f64, Vec<f64>) {
        let mut mu = 1.0;
        let mut grad_log = vec![0.0; m];
        for basis in known {
            let mut p = vec![0.0; m];
            for b in basis {
                let c = dot(b, x);
                for (pi, bi) in p.iter_mut().zip(b) {
                    *pi += c * bi;
                }
            }
            let d2 = (1.0 - dot(&p, &p)).max(1e-300);
            let f = 1.0 / d2 + 1.0;
            mu *= f;
            // d log f / dx = (−1/d2²) (∂d2/∂x) / f with ∂d2/∂x = −2 P x.
            for (g, pi) in grad_log.iter_mut().zip(&p) {
                *g += 2.0 * pi / (d2 * d2 * f);
            }
        }
        (mu, grad_log)
    };
    for _ in 0..60 {
        let r: Vec<f64> = forms.iter().map(|f| quad(f, &x)).collect();
        if r.iter().all(|v| v.abs() <= 1e-12 * largest) {
            break;
        }
        // Falling onto a known subspace: no new zero from this start (saves the iterations).
        if known.iter().any(|b| in_span(b, &x, 1e-3)) {
            return None;
        }
        let (mu, grad_log) = deflation(&x);
        let g = Mat::from_fn(forms.len() + 1, m, |k, j| {
            if k < forms.len() {
                // ∂(μ r_k) = μ (∂r_k + r_k ∂ log μ).
                mu * (2.0 * mat_vec(&forms[k], &x)[j] + r[k] * grad_log[j])
            } else {
                x[j]
            }
        });
        let mut rhs: Vec<f64> = r.iter().map(|v| -mu * v).collect();
        rhs.push(0.0);
        let step = LeastSquares::new(&g, 1e-12, par).ok()?.solve(&rhs);
        let moved: Vec<f64> = x.iter().zip(&step).map(|(a, d)| a + d).collect();
        x = normalize(&moved);
    }
    let ok = forms.iter().all(|f| quad(f, &x).abs() <= 1e-9 * largest);
    // Converging onto a known subspace is no new zero.
    let new = known.iter().all(|b| !in_span(b, &x, 1e-4));
    (ok && new).then_some(x)
}
