//! Freedoms of the reduced problem and sparse assembly (triplets → faer CSC).
//!
//! Reduced freedoms are the six of every independent node (not a link's slave) and the
//! released motions of every link; supported node freedoms are the *fixed* ones. Free freedoms
//! are numbered first, fixed ones after. Every node freedom is a linear combination of reduced
//! ones (u_node = T u_reduced); an element's matrices enter as Tᵀ K T.

use crate::element::{Frame, Matrix12, Vector12};
use crate::error::{Freedom, StructureError};
use crate::model::{ElementId, LinkId, LoadCase, Model, NodeId};
use faer::sparse::{SparseColMat, SymbolicSparseColMat};
use nalgebra::DMatrix;

/// The sparse matrix type of every assembled operator.
pub type Csc = SparseColMat<usize, f64>;

/// A node freedom as Σ coefficient · reduced freedom.
pub type Combination = Vec<(usize, f64)>;

/// The numbering of the reduced freedoms of a model and each node freedom's expression in them.
#[derive(Debug, Clone)]
pub struct DofMap {
    /// Number of free reduced freedoms (indices `0..free`).
    pub free: usize,
    /// Number of fixed (supported) freedoms (indices `free..free + fixed`).
    pub fixed: usize,
    /// The name of each reduced freedom (index: free ones first, then fixed).
    pub names: Vec<Freedom>,
    node_dofs: Vec<[Combination; 6]>,
}

impl DofMap {
    /// The map of `model`; refuses a node following two masters and a supported slave.
    pub fn new(model: &Model) -> Result<Self, StructureError> {
        let n = model.nodes.len();
        let mut slave_of: Vec<Option<usize>> = vec![None; n];
        for (k, l) in model.links.iter().enumerate() {
            if let Some(first) = slave_of[l.slave.0] {
                return Err(StructureError::Model(format!(
                    "node {} already follows a master (link {first}); a node has at most one",
                    l.slave.0
                )));
            }
            slave_of[l.slave.0] = Some(k);
        }
        let mut fixed = vec![[false; 6]; n];
        for (node, f) in &model.supports {
            if let Some(k) = slave_of[node.0] {
                return Err(StructureError::Model(format!(
                    "node {} is supported but follows node {} (link {k}): support the master instead",
                    node.0, model.links[k].master.0
                )));
            }
            for d in 0..6 {
                fixed[node.0][d] |= f[d];
            }
        }
        // Number free freedoms first, then fixed ones.
        let mut names = Vec::new();
        let mut own = vec![[usize::MAX; 6]; n];
        let mut free = 0;
        for pass_fixed in [false, true] {
            for i in 0..n {
                if slave_of[i].is_some() {
                    continue;
                }
                for d in 0..6 {
                    if fixed[i][d] == pass_fixed {
                        own[i][d] = names.len();
                        names.push(Freedom::Node {
                            node: NodeId(i),
                            dof: d,
                        });
                    }
                }
            }
            if !pass_fixed {
                for (k, l) in model.links.iter().enumerate() {
                    for index in 0..l.released.len() {
                        names.push(Freedom::Link {
                            link: LinkId(k),
                            index,
                        });
                    }
                }
                free = names.len();
            }
        }
        let fixed_count = names.len() - free;
        // First reduced index of each link's released motions.
        let mut link_start = Vec::with_capacity(model.links.len());
        let mut next = names
            .iter()
            .position(|f| matches!(f, Freedom::Link { .. }))
            .unwrap_or(0);
        for l in &model.links {
            link_start.push(next);
            next += l.released.len();
        }
        let mut node_dofs: Vec<Option<[Combination; 6]>> = vec![None; n];
        for i in 0..n {
            resolve(
                model,
                i,
                &slave_of,
                &own,
                &link_start,
                &mut node_dofs,
                &mut Vec::new(),
            )?;
        }
        Ok(DofMap {
            free,
            fixed: fixed_count,
            names,
            node_dofs: node_dofs
                .into_iter()
                .map(|c| c.expect("resolved"))
                .collect(),
        })
    }

    /// The six freedoms of a node as combinations of reduced freedoms.
    pub fn node(&self, node: NodeId) -> &[Combination; 6] {
        &self.node_dofs[node.0]
    }

    /// A node's six displacements from the free reduced displacements (fixed ones are zero).
    pub fn node_displacement(&self, node: NodeId, u: &[f64]) -> [f64; 6] {
        std::array::from_fn(|d| {
            self.node_dofs[node.0][d]
                .iter()
                .filter(|(i, _)| *i < self.free)
                .map(|(i, c)| c * u[*i])
                .sum()
        })
    }

    /// The reduced freedom of each of the element's 12 end freedoms when each is one reduced
    /// freedom with coefficient 1 (both nodes independent), else `None`.
    pub fn direct_rows(&self, nodes: [NodeId; 2]) -> Option<[usize; 12]> {
        let mut idx = [0usize; 12];
        for (a, n) in nodes.iter().enumerate() {
            for (d, c) in self.node(*n).iter().enumerate() {
                match c.as_slice() {
                    [(i, v)] if *v == 1.0 => idx[6 * a + d] = *i,
                    _ => return None,
                }
            }
        }
        Some(idx)
    }

    /// The element's 12 end freedoms (node 1 then node 2) as combinations: the reduced
    /// freedoms they involve and the 12 × that matrix T.
    pub fn element_rows(&self, nodes: [NodeId; 2]) -> (Vec<usize>, DMatrix<f64>) {
        let combos: Vec<&Combination> = nodes.iter().flat_map(|n| self.node(*n).iter()).collect();
        let mut idx: Vec<usize> = combos
            .iter()
            .flat_map(|c| c.iter().map(|(i, _)| *i))
            .collect();
        idx.sort_unstable();
        idx.dedup();
        let mut t = DMatrix::zeros(12, idx.len());
        for (a, c) in combos.iter().enumerate() {
            for (i, v) in c.iter() {
                let col = idx.binary_search(i).expect("collected above");
                t[(a, col)] += v;
            }
        }
        (idx, t)
    }
}

/// Express node `i`'s freedoms through its master chain; `stack` detects a cycle of links.
fn resolve(
    model: &Model,
    i: usize,
    slave_of: &[Option<usize>],
    own: &[[usize; 6]],
    link_start: &[usize],
    out: &mut Vec<Option<[Combination; 6]>>,
    stack: &mut Vec<usize>,
) -> Result<(), StructureError> {
    if out[i].is_some() {
        return Ok(());
    }
    let Some(k) = slave_of[i] else {
        out[i] = Some(std::array::from_fn(|d| vec![(own[i][d], 1.0)]));
        return Ok(());
    };
    if stack.contains(&i) {
        return Err(StructureError::Model(format!(
            "links form a cycle through node {i}: each chain of links must end at a node that follows no other"
        )));
    }
    stack.push(i);
    let link = &model.links[k];
    let m = link.master.0;
    resolve(model, m, slave_of, own, link_start, out, stack)?;
    stack.pop();
    let master = out[m].clone().expect("resolved");
    let r = model.nodes[i] - model.nodes[m];
    // Translation of the slave: t + θ × r = t − [r]× θ.
    let minus_rx = [[0.0, r.z, -r.y], [-r.z, 0.0, r.x], [r.y, -r.x, 0.0]];
    let mut combos: [Combination; 6] = std::array::from_fn(|d| master[d].clone());
    for (a, row) in minus_rx.iter().enumerate() {
        for (b, coef) in row.iter().enumerate() {
            if *coef != 0.0 {
                combos[a].extend(master[3 + b].iter().map(|(j, v)| (*j, v * coef)));
            }
        }
    }
    for (q, motion) in link.released.iter().enumerate() {
        for (d, v) in motion.iter().enumerate() {
            if *v != 0.0 {
                combos[d].push((link_start[k] + q, *v));
            }
        }
    }
    for c in combos.iter_mut() {
        c.sort_by_key(|(j, _)| *j);
        c.dedup_by(|b, a| {
            if a.0 == b.0 {
                a.1 += b.1;
                true
            } else {
                false
            }
        });
    }
    out[i] = Some(combos);
    Ok(())
}

/// Sparse matrices of the reduced problem.
pub struct Assembled {
    /// Stiffness on the free freedoms (both triangles stored).
    pub k_ff: SparseColMat<usize, f64>,
    /// Stiffness rows of the fixed freedoms, columns of the free ones (for reactions).
    pub k_sf: SparseColMat<usize, f64>,
    /// Every element's frame data, in element order.
    pub frames: Vec<Frame>,
}

/// Every element's [`Frame`], in element order.
pub fn frames(model: &Model) -> Result<Vec<Frame>, StructureError> {
    (0..model.elements.len())
        .map(|i| model.frame(ElementId(i)))
        .collect()
}

/// One entry of an element matrix on its way into a CSC matrix: 16 bytes where faer's
/// `Triplet<usize, usize, f64>` takes 24 — a 200,000-element frame makes 28 million of them.
#[derive(Clone, Copy)]
struct Entry {
    row: u32,
    col: u32,
    val: f64,
}

/// A CSC matrix from triplets, duplicates summed: a counting sort by column, then each column
/// sorted by row (a few dozen entries). Several times faster than faer's general
/// `try_new_from_triplets` on the tens of millions of triplets of a large frame.
fn build(
    n_rows: usize,
    n_cols: usize,
    t: &[Entry],
) -> Result<SparseColMat<usize, f64>, StructureError> {
    if t.iter()
        .any(|x| x.row as usize >= n_rows || x.col as usize >= n_cols)
    {
        return Err(StructureError::Numerical(
            "sparse assembly: a triplet outside the matrix".into(),
        ));
    }
    let mut start = vec![0usize; n_cols + 1];
    for x in t {
        start[x.col as usize + 1] += 1;
    }
    for j in 0..n_cols {
        start[j + 1] += start[j];
    }
    let mut rows = vec![0usize; t.len()];
    let mut vals = vec![0.0f64; t.len()];
    let mut next = start.clone();
    for x in t {
        let c = x.col as usize;
        let p = next[c];
        rows[p] = x.row as usize;
        vals[p] = x.val;
        next[c] += 1;
    }
    let mut col_ptr = vec![0usize; n_cols + 1];
    let mut pairs: Vec<(usize, f64)> = Vec::new();
    let mut w = 0;
    for j in 0..n_cols {
        pairs.clear();
        pairs.extend((start[j]..start[j + 1]).map(|p| (rows[p], vals[p])));
        pairs.sort_unstable_by_key(|p| p.0);
        // w <= start[j]: the column is written over entries already copied into `pairs`.
        for &(r, v) in &pairs {
            if w > col_ptr[j] && rows[w - 1] == r {
                vals[w - 1] += v;
            } else {
                rows[w] = r;
                vals[w] = v;
                w += 1;
            }
        }
        col_ptr[j + 1] = w;
    }
    rows.truncate(w);
    vals.truncate(w);
    let symbolic = SymbolicSparseColMat::new_checked(n_rows, n_cols, col_ptr, None, rows);
    Ok(SparseColMat::new(symbolic, vals))
}

/// Scatter an element matrix (`value(p, q)` at its rows `idx`) into the free–free and
/// support–free triplets; columns of supported freedoms and zero entries are skipped.
fn scatter(
    idx: &[usize],
    value: impl Fn(usize, usize) -> f64,
    free: usize,
    ff: &mut Vec<Entry>,
    sf: &mut Vec<Entry>,
) {
    for (q, &j) in idx.iter().enumerate() {
        if j >= free {
            continue;
        }
        for (p, &i) in idx.iter().enumerate() {
            let v = value(p, q);
            if v == 0.0 {
                continue;
            }
            if i < free {
                ff.push(Entry {
                    row: i as u32,
                    col: j as u32,
                    val: v,
                });
            } else {
                sf.push(Entry {
                    row: (i - free) as u32,
                    col: j as u32,
                    val: v,
                });
            }
        }
    }
}

/// Assemble Σ Tᵀ Kₑ T of every element's world matrix from `matrix`.
fn assemble(
    model: &Model,
    map: &DofMap,
    frames: &[Frame],
    matrix: impl Fn(usize, &Frame) -> Matrix12,
) -> Result<(Csc, Csc), StructureError> {
    if map.free + map.fixed > u32::MAX as usize {
        return Err(StructureError::Numerical(format!(
            "sparse assembly: {} freedoms, above the 2³² an assembly entry indexes",
            map.free + map.fixed
        )));
    }
    let (mut ff, mut sf) = (Vec::with_capacity(144 * model.elements.len()), Vec::new());
    for (i, (e, f)) in model.elements.iter().zip(frames).enumerate() {
        let k = matrix(i, f);
        // An element between two independent nodes: its twelve freedoms are reduced ones.
        if let Some(idx) = map.direct_rows(e.nodes) {
            scatter(&idx, |p, q| k[(p, q)], map.free, &mut ff, &mut sf);
            continue;
        }
        let (idx, t) = map.element_rows(e.nodes);
        let k_dyn = DMatrix::from_fn(12, 12, |i, j| k[(i, j)]);
        let kr = t.transpose() * k_dyn * &t;
        scatter(&idx, |p, q| kr[(p, q)], map.free, &mut ff, &mut sf);
    }
    Ok((
        build(map.free, map.free, &ff)?,
        build(map.fixed, map.free, &sf)?,
    ))
}

/// The reduced stiffness of `model` under `map`, with the element frames it used.
pub fn stiffness(model: &Model, map: &DofMap) -> Result<Assembled, StructureError> {
    let frames = frames(model)?;
    let (k_ff, k_sf) = assemble(model, map, &frames, |_, f| f.global_stiffness())?;
    Ok(Assembled { k_ff, k_sf, frames })
}

/// Consistent mass on the free freedoms.
pub fn mass(
    model: &Model,
    map: &DofMap,
    frames: &[Frame],
) -> Result<SparseColMat<usize, f64>, StructureError> {
    Ok(assemble(model, map, frames, |_, f| f.global_mass())?.0)
}

/// Geometric stiffness on the free freedoms of the elements' axial forces `axial` (N, tension
/// positive; one per element).
pub fn geometric_stiffness(
    model: &Model,
    map: &DofMap,
    frames: &[Frame],
    axial: &[f64],
) -> Result<SparseColMat<usize, f64>, StructureError> {
    Ok(assemble(model, map, frames, |i, f| {
        f.global_geometric_stiffness(axial[i])
    })?
    .0)
}

/// Reduced load vector of a case over all reduced freedoms (free then fixed), and the world
/// element loads of self-weight (needed for member end forces).
pub fn loads(
    model: &Model,
    map: &DofMap,
    frames: &[Frame],
    case: &LoadCase,
) -> (Vec<f64>, Vec<Vector12>) {
    let mut f = vec![0.0; map.free + map.fixed];
    for l in &case.nodal {
        let v = [
            l.force.x, l.force.y, l.force.z, l.moment.x, l.moment.y, l.moment.z,
        ];
        for (d, c) in map.node(l.node).iter().enumerate() {
            for (i, coef) in c {
                f[*i] += coef * v[d];
            }
        }
    }
    let mut element_loads = vec![Vector12::zeros(); frames.len()];
    if let Some(a) = case.acceleration {
        for ((e, frame), fe) in model
            .elements
            .iter()
            .zip(frames)
            .zip(element_loads.iter_mut())
        {
            *fe = frame.self_weight(&a);
            for (k, n) in e.nodes.iter().enumerate() {
                for (d, c) in map.node(*n).iter().enumerate() {
                    for (i, coef) in c {
                        f[*i] += coef * fe[6 * k + d];
                    }
                }
            }
        }
    }
    (f, element_loads)
}

/// y = A x for a CSC matrix.
pub fn matvec(a: &SparseColMat<usize, f64>, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; a.nrows()];
    let (cp, ri, v) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    for (j, xj) in x.iter().enumerate().take(a.ncols()) {
        for p in cp[j]..cp[j + 1] {
            y[ri[p]] += v[p] * xj;
        }
    }
    y
}

/// The diagonal of a square CSC matrix.
pub fn diagonal(a: &SparseColMat<usize, f64>) -> Vec<f64> {
    let mut d = vec![0.0; a.ncols()];
    let (cp, ri, v) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    for (j, dj) in d.iter_mut().enumerate() {
        for p in cp[j]..cp[j + 1] {
            if ri[p] == j {
                *dj += v[p];
            }
        }
    }
    d
}
