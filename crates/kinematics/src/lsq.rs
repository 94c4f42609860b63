//! Rank-revealing least squares by SVD (faer).
//!
//! Loop-closure Jacobians of overconstrained mechanisms are rank deficient at every point, so
//! every linear solve here is a truncated-SVD minimum-norm least-squares solve, and every
//! factorisation reports its rank and the singular-value gap it decided on. One factorisation
//! serves many right-hand sides (the velocity and acceleration solves of a step).

use crate::error::KinematicsError;
use faer::{Mat, Par};

/// A truncated SVD of a matrix, ready to solve with.
#[derive(Debug, Clone)]
pub struct LeastSquares {
    u: Mat<f64>,
    s: Vec<f64>,
    v: Mat<f64>,
    /// Singular values kept.
    pub rank: usize,
    /// Rows of the matrix.
    pub rows: usize,
    /// Its columns.
    pub cols: usize,
    /// Singular values at or below this times the largest are dropped.
    pub tolerance: f64,
    /// The threads of the products made with the factors.
    par: Par,
}

impl LeastSquares {
    /// Factor `a` on `par`'s threads; singular values at or below `tolerance · σ_max` count as
    /// zero.
    pub fn new(a: &Mat<f64>, tolerance: f64, par: Par) -> Result<Self, KinematicsError> {
        let (rows, cols) = (a.nrows(), a.ncols());
        if rows == 0 || cols == 0 {
            return Ok(Self {
                u: Mat::zeros(rows, 0),
                s: Vec::new(),
                v: Mat::identity(cols, cols),
                rank: 0,
                rows,
                cols,
                tolerance,
                par,
            });
        }
        // A wide matrix needs the full V to expose its whole null space.
        let svd = crate::dense::svd(a.as_ref(), rows >= cols, par)
            .map_err(|_| KinematicsError::Svd { rows, cols })?;
        let s = svd.s;
        let largest = s.first().copied().unwrap_or(0.0);
        let rank = if largest > 0.0 {
            s.iter().take_while(|&&x| x > tolerance * largest).count()
        } else {
            0
        };
        Ok(Self {
            u: svd.u,
            s,
            v: svd.v,
            rank,
            rows,
            cols,
            tolerance,
            par,
        })
    }

    /// The singular values, largest first.
    pub fn singular_values(&self) -> &[f64] {
        &self.s
    }

    /// Singular values relative to the largest.
    pub fn relative_singular_values(&self) -> Vec<f64> {
        let largest = self.s.first().copied().unwrap_or(0.0);
        if largest > 0.0 {
            self.s.iter().map(|x| x / largest).collect()
        } else {
            vec![0.0; self.s.len()]
        }
    }

    /// The smallest kept singular value relative to the largest (`None` at rank 0).
    pub fn smallest_kept(&self) -> Option<f64> {
        self.rank
            .checked_sub(1)
            .map(|i| self.relative_singular_values()[i])
    }

    /// The largest dropped one relative to the largest (`None` at full rank).
    pub fn largest_dropped(&self) -> Option<f64> {
        self.relative_singular_values().get(self.rank).copied()
    }

    /// The minimum-norm x minimising |A x − b|.
    pub fn solve(&self, b: &[f64]) -> Vec<f64> {
        let mut x = vec![0.0; self.cols];
        for k in 0..self.rank {
            let mut c = 0.0;
            for (i, bi) in b.iter().enumerate() {
                c += self.u[(i, k)] * bi;
            }
            c /= self.s[k];
            for (j, xj) in x.iter_mut().enumerate() {
                *xj += self.v[(j, k)] * c;
            }
        }
        x
    }

    /// The sign of det(U_rᵀ A V_r) over the kept singular directions (+1, −1, or 0): +1 for
    /// every matrix A of this shape near the factored one (U_rᵀ A V_r is then near the positive
    /// diagonal Σ_r); −1 when A maps those directions mirrored, as the passive Jacobian of
    /// another assembly branch does (the other side of a dead centre or a change point).
    pub fn orientation_of(&self, a: &Mat<f64>) -> f64 {
        let r = self.rank;
        // U_rᵀ (A V_r): two products, O(rows·cols·r), not a sum per entry of the r × r result.
        let av = crate::dense::mul(a.as_ref(), self.v.as_ref().subcols(0, r), self.par);
        let product = crate::dense::mul(
            self.u.as_ref().subcols(0, r).transpose(),
            av.as_ref(),
            self.par,
        );
        let mut m: Vec<Vec<f64>> = (0..r)
            .map(|i| (0..r).map(|j| product[(i, j)]).collect())
            .collect();
        // The sign of the determinant by Gaussian elimination with partial pivoting.
        let mut sign = 1.0;
        for k in 0..r {
            let p = (k..r)
                .max_by(|&x, &y| m[x][k].abs().total_cmp(&m[y][k].abs()))
                .expect("k < r");
            if m[p][k] == 0.0 {
                return 0.0;
            }
            if p != k {
                m.swap(p, k);
                sign = -sign;
            }
            if m[k][k] < 0.0 {
                sign = -sign;
            }
            let (top, below) = m.split_at_mut(k + 1);
            let pivot = &top[k];
            for row in below {
                let f = row[k] / pivot[k];
                for (x, p) in row[k..].iter_mut().zip(&pivot[k..]) {
                    *x -= f * p;
                }
            }
        }
        sign
    }

    /// An orthonormal basis of the null space (the columns of V beyond the rank).
    pub fn null_space(&self) -> Vec<Vec<f64>> {
        (self.rank..self.v.ncols())
            .map(|k| (0..self.cols).map(|j| self.v[(j, k)]).collect())
            .collect()
    }
}

/// |A x − b| / max(|b|, floor): how far a least-squares solution is from solving the system.
pub fn relative_residual(a: &Mat<f64>, x: &[f64], b: &[f64], floor: f64) -> f64 {
    let mut r2 = 0.0;
    for i in 0..a.nrows() {
        let mut ax = 0.0;
        for (j, xj) in x.iter().enumerate() {
            ax += a[(i, j)] * xj;
        }
        r2 += (ax - b[i]).powi(2);
    }
    let b2: f64 = b.iter().map(|v| v * v).sum();
    r2.sqrt() / b2.sqrt().max(floor)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn minimum_norm_solution_of_a_rank_deficient_system() {
        // Rows (1, 1, 0) twice: rank 1; b = (2, 2) → x = (1, 1, 0), the minimum-norm solution.
        let a = Mat::from_fn(2, 3, |_, j| if j < 2 { 1.0 } else { 0.0 });
        let ls = LeastSquares::new(&a, 1e-12, Par::Seq).unwrap();
        assert_eq!(ls.rank, 1);
        let x = ls.solve(&[2.0, 2.0]);
        assert!((x[0] - 1.0).abs() < 1e-14 && (x[1] - 1.0).abs() < 1e-14 && x[2].abs() < 1e-14);
        let null = ls.null_space();
        assert_eq!(null.len(), 2);
        for n in &null {
            assert!(
                (n[0] + n[1]).abs() < 1e-14,
                "null vectors satisfy x0 + x1 = 0"
            );
        }
        assert!(relative_residual(&a, &x, &[2.0, 2.0], 1e-300) < 1e-15);
        // An inconsistent right-hand side leaves a residual.
        let x = ls.solve(&[1.0, 3.0]);
        assert!(relative_residual(&a, &x, &[1.0, 3.0], 1e-300) > 0.4);
    }
}
