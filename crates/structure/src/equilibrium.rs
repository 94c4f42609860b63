//! The equilibrium-matrix analysis of Pellegrino & Calladine (1986, *Int. J. Solids Struct.*
//! 22, 409), for frames: A t = f, with rows the free freedoms (node freedoms and link releases,
//! supports removed) and columns the six independent internal forces of each element
//! t = (N, T, Mz1, Mz2, My1, My2) ([`crate::element::Frame::basic_forces`]). Its transpose is
//! the compatibility matrix. With r = rank A (SVD): mechanisms m = rows − r (rigid-body motions
//! included when the supports leave any), states of self-stress s = columns − r; the null
//! vectors of Aᵀ and A are their bases. Releases enter through the links: a released motion's
//! row says its generalised force is zero. Counts do not depend on how members are divided
//! (an interior node adds six rows and an element six columns).
//!
//! Units are balanced before the SVD: moment rows are divided and moment columns multiplied
//! by a length scale (the mean element length), so every entry is a force ratio.
//! Dense SVD (faer): at most [`DENSE_LIMIT`] rows or columns.

use crate::assembly::DofMap;
use crate::error::{Freedom, StructureError};
use crate::model::{ElementId, Model};
use faer::{Mat, Par};
use nalgebra::DMatrix;

/// The largest number of rows or columns of the equilibrium matrix the dense SVD accepts.
pub const DENSE_LIMIT: usize = 2500;
/// Names of an element's internal-force unknowns, in column order.
pub const UNKNOWN_NAMES: [&str; 6] = ["N", "T", "Mz1", "Mz2", "My1", "My2"];

/// Options of [`equilibrium`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EquilibriumOptions {
    /// Singular values at or below this times the largest count as zero.
    pub tolerance: f64,
    /// Analyse only the in-plane problem of a structure in a plane z = const (freedoms
    /// ux uy rz, the in-plane internal forces): the classical planar counts. Refused when the
    /// in-plane and out-of-plane problems are coupled.
    pub planar: bool,
    /// faer's parallelism for the dense SVD (one thread by default: the same numbers on every
    /// machine).
    pub par: Par,
}

impl Default for EquilibriumOptions {
    fn default() -> Self {
        EquilibriumOptions {
            tolerance: 1e-9,
            planar: false,
            par: Par::Seq,
        }
    }
}

/// The result of [`equilibrium`]: the counts, the spectrum they rest on and the bases.
#[derive(Debug, Clone)]
pub struct EquilibriumAnalysis {
    /// Rows of A: the free freedoms analysed.
    pub rows: usize,
    /// Columns of A: six internal-force unknowns per element (fewer if planar).
    pub unknowns: usize,
    /// Numerical rank r of A.
    pub rank: usize,
    /// m = rows − r, rigid-body motions included.
    pub mechanisms: usize,
    /// s = unknowns − r.
    pub self_stress_states: usize,
    /// The relative singular-value tolerance used.
    pub tolerance: f64,
    /// Singular values over the largest, descending.
    pub singular_values: Vec<f64>,
    /// Smallest kept and largest dropped relative singular value, and their ratio.
    pub smallest_kept: Option<f64>,
    /// Largest relative singular value counted as zero, if any.
    pub largest_dropped: Option<f64>,
    /// `smallest_kept / largest_dropped`, when both exist: how clear the rank decision is.
    pub gap: Option<f64>,
    /// The freedom of each row and the (element, unknown index) of each column.
    pub row_names: Vec<Freedom>,
    /// Each column's element and unknown index (into [`UNKNOWN_NAMES`]).
    pub column_names: Vec<(ElementId, usize)>,
    /// Self-stress states, physical units (N, N m), each scaled to a largest entry of 1.
    pub self_stress: Vec<Vec<f64>>,
    /// Mechanism displacements on the rows (m, rad), each scaled to a largest entry of 1.
    pub mechanism_modes: Vec<Vec<f64>>,
    /// The length (m, the mean element length) that balanced moment rows and columns.
    pub length_scale: f64,
}

/// The equilibrium-matrix analysis of `model`'s supported structure (see the module docs);
/// refuses a matrix above [`DENSE_LIMIT`].
pub fn equilibrium(
    model: &Model,
    options: &EquilibriumOptions,
) -> Result<EquilibriumAnalysis, StructureError> {
    // Refuse a model too large by its element count alone before building anything.
    if 6 * model.elements.len() > DENSE_LIMIT {
        return Err(StructureError::TooLarge {
            what: "the equilibrium matrix",
            size: 6 * model.elements.len(),
            limit: DENSE_LIMIT,
        });
    }
    let map = DofMap::new(model)?;
    let frames = crate::assembly::frames(model)?;
    let ne = frames.len();
    let scale = if ne == 0 {
        1.0
    } else {
        frames.iter().map(|f| f.length).sum::<f64>() / ne as f64
    };
    let n = map.free;
    if n.max(6 * ne) > DENSE_LIMIT {
        return Err(StructureError::TooLarge {
            what: "the equilibrium matrix",
            size: n.max(6 * ne),
            limit: DENSE_LIMIT,
        });
    }
    // Whether a row is a moment (scaled by 1/L) and whether it lies in the plane.
    let (row_moment, row_in_plane): (Vec<bool>, Vec<Option<bool>>) = map.names[..n]
        .iter()
        .map(|f| match *f {
            Freedom::Node { dof, .. } => (dof >= 3, Some(matches!(dof, 0 | 1 | 5))),
            Freedom::Link { link, index } => {
                let r = model.links[link.0].released[index];
                let inp = r[0] != 0.0 || r[1] != 0.0 || r[5] != 0.0;
                let out = r[2] != 0.0 || r[3] != 0.0 || r[4] != 0.0;
                let plane = match (inp, out) {
                    (true, false) => Some(true),
                    (false, true) => Some(false),
                    _ => None,
                };
                (r[3] != 0.0 || r[4] != 0.0 || r[5] != 0.0, plane)
            }
        })
        .unzip();
    let mut a = DMatrix::<f64>::zeros(n, 6 * ne);
    for (e, (el, f)) in model.elements.iter().zip(&frames).enumerate() {
        let g = f.transformation().transpose() * f.basic_forces();
        let (idx, t) = map.element_rows(el.nodes);
        for (p, &i) in idx.iter().enumerate() {
            if i >= n {
                continue;
            }
            for c in 0..6 {
                let v: f64 = (0..12).map(|q| t[(q, p)] * g[(q, c)]).sum();
                let row = if row_moment[i] { 1.0 / scale } else { 1.0 };
                let col = if c >= 1 { scale } else { 1.0 };
                a[(i, 6 * e + c)] += v * row * col;
            }
        }
    }
    let mut rows: Vec<usize> = (0..n).collect();
    let mut cols: Vec<usize> = (0..6 * ne).collect();
    if options.planar {
        let big = a.amax();
        let col_in_plane: Vec<Option<bool>> = (0..6 * ne)
            .map(|c| {
                let (mut inp, mut out) = (false, false);
                for i in 0..n {
                    if a[(i, c)].abs() > 1e-12 * big {
                        match row_in_plane[i] {
                            Some(true) => inp = true,
                            Some(false) => out = true,
                            None => {
                                inp = true;
                                out = true;
                            }
                        }
                    }
                }
                match (inp, out) {
                    (true, true) => None,
                    (true, false) => Some(true),
                    _ => Some(false),
                }
            })
            .collect();
        if let Some(c) = col_in_plane.iter().position(|c| c.is_none()) {
            return Err(StructureError::Model(format!(
                "not a planar problem: internal force {} of element {} acts both in and out of the plane z = const (or a link releases a motion mixing both)",
                UNKNOWN_NAMES[c % 6],
                c / 6
            )));
        }
        rows.retain(|&i| row_in_plane[i] == Some(true));
        cols.retain(|&c| col_in_plane[c] == Some(true));
    }
    let sub = Mat::from_fn(rows.len(), cols.len(), |i, j| a[(rows[i], cols[j])]);
    let (nr, nc) = (rows.len(), cols.len());
    let (sv, u, v) = if nr == 0 || nc == 0 {
        (Vec::new(), Mat::identity(nr, nr), Mat::identity(nc, nc))
    } else {
        let svd = screwkit_kinematics::dense::svd(sub.as_ref(), false, options.par)
            .map_err(|e| StructureError::Numerical(format!("dense SVD: {e:?}")))?;
        (svd.s, svd.u, svd.v)
    };
    let largest = sv.first().copied().unwrap_or(0.0);
    let relative: Vec<f64> = sv
        .iter()
        .map(|s| if largest > 0.0 { s / largest } else { 0.0 })
        .collect();
    let rank = relative.iter().filter(|&&s| s > options.tolerance).count();
    let smallest_kept = rank.checked_sub(1).map(|i| relative[i]);
    let largest_dropped = relative.get(rank).copied();
    let gap = match (smallest_kept, largest_dropped) {
        (Some(k), Some(d)) if d > 0.0 => Some(k / d),
        (Some(_), Some(_)) => Some(f64::INFINITY),
        _ => None,
    };
    let unit = |x: Vec<f64>| {
        let big = x
            .iter()
            .copied()
            .fold(0.0f64, |m, v| if v.abs() > m.abs() { v } else { m });
        x.into_iter().map(|v| v / big).collect::<Vec<f64>>()
    };
    let self_stress = (rank..nc)
        .map(|k| {
            unit(
                (0..nc)
                    .map(|j| v[(j, k)] * if cols[j] % 6 >= 1 { scale } else { 1.0 })
                    .collect(),
            )
        })
        .collect();
    let mechanism_modes = (rank..nr)
        .map(|k| {
            unit(
                (0..nr)
                    .map(|i| u[(i, k)] / if row_moment[rows[i]] { scale } else { 1.0 })
                    .collect(),
            )
        })
        .collect();
    Ok(EquilibriumAnalysis {
        rows: nr,
        unknowns: nc,
        rank,
        mechanisms: nr - rank,
        self_stress_states: nc - rank,
        tolerance: options.tolerance,
        singular_values: relative,
        smallest_kept,
        largest_dropped,
        gap,
        row_names: rows.iter().map(|&i| map.names[i]).collect(),
        column_names: cols.iter().map(|&c| (ElementId(c / 6), c % 6)).collect(),
        self_stress,
        mechanism_modes,
        length_scale: scale,
    })
}
