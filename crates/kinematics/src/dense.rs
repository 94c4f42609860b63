//! faer's dense factorisations with the parallelism passed in, never read from faer's global
//! setting.
//!
//! faer's convenience methods (`Mat::svd`, `thin_svd`, `singular_values`, `qr`, `col_piv_qr`,
//! `a * b`) each read the process-wide parallelism; these call the same low-level routines
//! with the same parameters and an explicit [`Par`], so a run's numbers depend on the
//! options it was given ([`crate::SolverOptions::par`]) and on nothing else in the process.

use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::svd::{ComputeSvdVectors, SvdError};
use faer::linalg::{householder, matmul, qr, svd as faer_svd};
use faer::{Accum, Conj, Mat, MatRef, Par};

/// The factors of a singular value decomposition A = U Σ Vᵀ, singular values largest first.
pub struct Svd {
    /// The left singular vectors, one a column.
    pub u: Mat<f64>,
    /// The singular values, largest first.
    pub s: Vec<f64>,
    /// The right singular vectors, one a column.
    pub v: Mat<f64>,
}

/// The SVD of `a`: thin (min(rows, cols) columns of U and V) or full (square U and V).
pub fn svd(a: MatRef<'_, f64>, thin: bool, par: Par) -> Result<Svd, SvdError> {
    let (m, n) = a.shape();
    let size = m.min(n);
    let (cols_u, cols_v, compute) = if thin {
        (size, size, ComputeSvdVectors::Thin)
    } else {
        (m, n, ComputeSvdVectors::Full)
    };
    let mut u = Mat::zeros(m, cols_u);
    let mut v = Mat::zeros(n, cols_v);
    let mut s = Diag::<f64>::zeros(size);
    let scratch = faer_svd::svd_scratch::<f64>(m, n, compute, compute, par, Default::default());
    faer_svd::svd(
        a,
        s.as_mut(),
        Some(u.as_mut()),
        Some(v.as_mut()),
        par,
        MemStack::new(&mut MemBuffer::new(scratch)),
        Default::default(),
    )?;
    Ok(Svd {
        u,
        s: s.column_vector().iter().copied().collect(),
        v,
    })
}

/// The singular values of `a`, largest first (no singular vectors).
pub(crate) fn singular_values(a: MatRef<'_, f64>, par: Par) -> Result<Vec<f64>, SvdError> {
    let (m, n) = a.shape();
    let mut s = Diag::<f64>::zeros(m.min(n));
    let no = ComputeSvdVectors::No;
    let scratch = faer_svd::svd_scratch::<f64>(m, n, no, no, par, Default::default());
    faer_svd::svd(
        a,
        s.as_mut(),
        None,
        None,
        par,
        MemStack::new(&mut MemBuffer::new(scratch)),
        Default::default(),
    )?;
    Ok(s.column_vector().iter().copied().collect())
}

/// The product `a · b`.
pub(crate) fn mul(a: MatRef<'_, f64>, b: MatRef<'_, f64>, par: Par) -> Mat<f64> {
    let mut out = Mat::zeros(a.nrows(), b.ncols());
    matmul::matmul(out.as_mut(), Accum::Replace, a, b, 1.0, par);
    out
}

/// A Householder QR, with or without column pivoting, in faer's blocked form: the Householder
/// basis (unit lower trapezoidal), its block coefficients, R (upper trapezoidal) and the
/// column permutation when pivoted.
pub(crate) struct HouseholderQr {
    basis: Mat<f64>,
    coeff: Mat<f64>,
    r: Mat<f64>,
    perm: Option<(Vec<usize>, Vec<usize>)>,
}

impl HouseholderQr {
    /// A = Q R without pivoting.
    pub(crate) fn new(a: MatRef<'_, f64>, par: Par) -> Self {
        Self::factor(a, false, par)
    }

    /// A P = Q R with column pivoting.
    pub(crate) fn pivoted(a: MatRef<'_, f64>, par: Par) -> Self {
        Self::factor(a, true, par)
    }

    fn factor(a: MatRef<'_, f64>, pivoted: bool, par: Par) -> Self {
        let (m, n) = a.shape();
        let size = m.min(n);
        let mut qr_mat = a.to_owned();
        let block = qr::no_pivoting::factor::recommended_block_size::<f64>(m, n);
        let mut coeff = Mat::zeros(block, size);
        let perm = if pivoted {
            let (mut fwd, mut bwd) = (vec![0usize; n], vec![0usize; n]);
            let scratch = qr::col_pivoting::factor::qr_in_place_scratch::<usize, f64>(
                m,
                n,
                block,
                par,
                Default::default(),
            );
            qr::col_pivoting::factor::qr_in_place(
                qr_mat.as_mut(),
                coeff.as_mut(),
                &mut fwd,
                &mut bwd,
                par,
                MemStack::new(&mut MemBuffer::new(scratch)),
                Default::default(),
            );
            Some((fwd, bwd))
        } else {
            let scratch = qr::no_pivoting::factor::qr_in_place_scratch::<f64>(
                m,
                n,
                block,
                par,
                Default::default(),
            );
            qr::no_pivoting::factor::qr_in_place(
                qr_mat.as_mut(),
                coeff.as_mut(),
                par,
                MemStack::new(&mut MemBuffer::new(scratch)),
                Default::default(),
            );
            None
        };
        // Split as faer's Qr does: R the upper triangle, the basis the strict lower part
        // with a unit diagonal.
        let r = Mat::from_fn(size, n, |i, j| if i <= j { qr_mat[(i, j)] } else { 0.0 });
        let basis = Mat::from_fn(m, size, |i, j| match i.cmp(&j) {
            std::cmp::Ordering::Greater => qr_mat[(i, j)],
            std::cmp::Ordering::Equal => 1.0,
            std::cmp::Ordering::Less => 0.0,
        });
        Self {
            basis,
            coeff,
            r,
            perm,
        }
    }

    /// The first cols columns of Q: an orthonormal basis of A's columns (A full rank).
    pub(crate) fn thin_q(&self, par: Par) -> Mat<f64> {
        let (m, n) = self.basis.shape();
        let mut q = Mat::identity(m, n);
        let scratch = householder::apply_block_householder_sequence_on_the_left_in_place_scratch::<
            f64,
        >(m, self.coeff.nrows(), n);
        householder::apply_block_householder_sequence_on_the_left_in_place_with_conj(
            self.basis.as_ref(),
            self.coeff.as_ref(),
            Conj::No,
            q.as_mut(),
            par,
            MemStack::new(&mut MemBuffer::new(scratch)),
        );
        q
    }

    /// The least-squares solution x of min |A x − b| (A tall, of full column rank), one column
    /// per column of `b`.
    pub(crate) fn solve_lstsq(&self, b: MatRef<'_, f64>, par: Par) -> Mat<f64> {
        let (m, n) = (self.basis.nrows(), self.r.ncols());
        assert!(m >= n, "least squares by QR needs rows ≥ cols");
        let k = b.ncols();
        let block = self.coeff.nrows();
        let mut rhs = b.to_owned();
        match &self.perm {
            Some((fwd, bwd)) => {
                let perm = faer::perm::PermRef::new_checked(fwd, bwd, n);
                let scratch = qr::col_pivoting::solve::solve_lstsq_in_place_scratch::<usize, f64>(
                    m, n, block, k, par,
                );
                qr::col_pivoting::solve::solve_lstsq_in_place_with_conj(
                    self.basis.as_ref(),
                    self.coeff.as_ref(),
                    self.r.as_ref(),
                    perm,
                    Conj::No,
                    rhs.as_mut(),
                    par,
                    MemStack::new(&mut MemBuffer::new(scratch)),
                );
            }
            None => {
                let scratch = qr::no_pivoting::solve::solve_lstsq_in_place_scratch::<f64>(
                    m, n, block, k, par,
                );
                qr::no_pivoting::solve::solve_lstsq_in_place_with_conj(
                    self.basis.as_ref(),
                    self.coeff.as_ref(),
                    self.r.as_ref(),
                    Conj::No,
                    rhs.as_mut(),
                    par,
                    MemStack::new(&mut MemBuffer::new(scratch)),
                );
            }
        }
        rhs.subrows(0, n).to_owned()
    }
}
