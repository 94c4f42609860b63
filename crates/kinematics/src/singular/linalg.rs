//! Small dense vector helpers of the analysis.

pub(super) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

pub(super) fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

pub(super) fn normalize(v: &[f64]) -> Vec<f64> {
    let n = dot(v, v).sqrt();
    if n > 0.0 {
        v.iter().map(|x| x / n).collect()
    } else {
        v.to_vec()
    }
}

/// The sign that makes the largest component positive.
pub(super) fn canonical_sign(v: &[f64]) -> Vec<f64> {
    let big = v
        .iter()
        .copied()
        .max_by(|a, b| a.abs().total_cmp(&b.abs()))
        .unwrap_or(0.0);
    if big < 0.0 {
        v.iter().map(|x| -x).collect()
    } else {
        v.to_vec()
    }
}

pub(super) fn identity(m: usize) -> Vec<Vec<f64>> {
    (0..m)
        .map(|i| (0..m).map(|j| if i == j { 1.0 } else { 0.0 }).collect())
        .collect()
}

/// Modified Gram–Schmidt (twice), dropping vectors that are within `tol` of the span so far.
pub(super) fn orthonormalize(vs: &[Vec<f64>], tol: f64) -> Vec<Vec<f64>> {
    let mut out: Vec<Vec<f64>> = Vec::new();
    for v in vs {
        let norm0 = dot(v, v).sqrt();
        if norm0 == 0.0 {
            continue;
        }
        let mut w = v.clone();
        for _ in 0..2 {
            for u in &out {
                let c = dot(u, &w);
                for (a, b) in w.iter_mut().zip(u) {
                    *a -= c * b;
                }
            }
        }
        if dot(&w, &w).sqrt() > tol * norm0 {
            out.push(normalize(&w));
        }
    }
    out
}

/// x (unit) is within `tol` of the span of the orthonormal `basis`.
pub(super) fn in_span(basis: &[Vec<f64>], x: &[f64], tol: f64) -> bool {
    let mut w = x.to_vec();
    for u in basis {
        let c = dot(u, &w);
        for (a, b) in w.iter_mut().zip(u) {
            *a -= c * b;
        }
    }
    dot(&w, &w).sqrt() <= tol
}

/// A deterministic xorshift generator: the analysis gives the same answer on every run.
pub(super) struct Rng(u64);

impl Rng {
    pub(super) fn new() -> Self {
        Self(0x9e37_79b9_7f4a_7c15)
    }

    /// Uniform in [−1, 1).
    pub(super) fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }

    /// A random unit vector of dimension m (normalised from a uniform cube sample).
    pub(super) fn unit(&mut self, m: usize) -> Vec<f64> {
        let v: Vec<f64> = (0..m).map(|_| self.uniform()).collect();
        normalize(&v)
    }
}
