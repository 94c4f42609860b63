//! Products with the loop matrix J itself (six rows per loop, no auxiliary unknowns) on the
//! term columns, for the solves that measure their residual on the exact rows: J v, Jᵀ w, and
//! the rate corrections' residual with Aᵀ of it in one pass.

use super::{Column, SparseStructure, dot};

impl SparseStructure {
    /// J v for the loop matrix itself (no auxiliary unknowns): Σ_i c_i v_(f_i) per loop, for a
    /// vector `v` over all freedoms.
    pub fn loop_apply(&self, c: &[[f64; 6]], v: &[f64]) -> Vec<[f64; 6]> {
        (0..self.term_offset.len() - 1)
            .map(|l| {
                let mut out = [0.0; 6];
                for t in self.term_offset[l]..self.term_offset[l + 1] {
                    let x = v[self.term_freedoms[t] as usize];
                    for (o, ci) in out.iter_mut().zip(&c[t]) {
                        *o += ci * x;
                    }
                }
                out
            })
            .collect()
    }

    /// The loop-level residual r_l = `per_loop`_l − Σ_t c_t v_(f_t) of every loop (`per_loop`
    /// zero when None), and in the same pass over the columns Aᵀ b for the block right-hand
    /// sides b that r makes (each loop's r on its last block, [`SparseStructure::loop_rhs_into`])
    /// into `out` (unknowns long): the normal-equations right-hand side of the correction that
    /// r calls for, made while the loop's columns are in cache. Returns ‖r‖₂. The blocks'
    /// auxiliary unknowns telescope out of the sum over a loop, so r needs no auxiliary
    /// values. The sum over a loop keeps two running sums, so that consecutive terms do not
    /// wait on each other.
    pub fn loop_residual_transpose_into(
        &self,
        c: &[[f64; 6]],
        per_loop: Option<&[[f64; 6]]>,
        v: &[f64],
        out: &mut [f64],
    ) -> f64 {
        out.fill(0.0);
        let mut sum = 0.0;
        for block in self.blocks.iter().filter(|b| b.last) {
            let l = block.loop_index;
            let terms = self.term_offset[l]..self.term_offset[l + 1];
            let (columns, freedoms) = (&c[terms.clone()], &self.term_freedoms[terms]);
            let mut even = per_loop.map_or([0.0; 6], |p| p[l]);
            let mut odd = [0.0; 6];
            let (mut cs, mut fs) = (columns.chunks_exact(2), freedoms.chunks_exact(2));
            for (cc, ff) in (&mut cs).zip(&mut fs) {
                let (x0, x1) = (v[ff[0] as usize], v[ff[1] as usize]);
                for i in 0..6 {
                    even[i] -= cc[0][i] * x0;
                    odd[i] -= cc[1][i] * x1;
                }
            }
            if let ([cl], [fl]) = (cs.remainder(), fs.remainder()) {
                let x = v[*fl as usize];
                for i in 0..6 {
                    even[i] -= cl[i] * x;
                }
            }
            let mut r = [0.0; 6];
            for i in 0..6 {
                r[i] = even[i] + odd[i];
                sum += r[i] * r[i];
            }
            for col in &self.columns[block.columns.clone()] {
                match *col {
                    Column::Term { term, unknown } => {
                        out[unknown as usize] += dot(&c[term as usize], &r);
                    }
                    Column::Aux {
                        unknown,
                        component,
                        sign,
                    } => out[unknown as usize] += sign * r[component as usize],
                }
            }
        }
        sum.sqrt()
    }

    /// Jᵀ w for per-loop `w`, over all freedoms (`freedoms` long).
    pub fn loop_apply_transpose(
        &self,
        c: &[[f64; 6]],
        w: &[[f64; 6]],
        freedoms: usize,
    ) -> Vec<f64> {
        let mut out = vec![0.0; freedoms];
        for (l, wl) in w.iter().enumerate() {
            for t in self.term_offset[l]..self.term_offset[l + 1] {
                out[self.term_freedoms[t] as usize] += dot(&c[t], wl);
            }
        }
        out
    }
}
