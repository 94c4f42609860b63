//! The motion branches of a family of mechanisms: a graph file whose `[[module]]` count is a
//! param (A02's `n`), analysed at its reference configuration for counts 1, 2, … — first-order
//! and finite mobility, the branches named by the ground joints that turn along them, and what
//! the analysis cost. Computed here for the generic report (`screwkit-report`, which runs no
//! solver) to render.

use crate::error::KinematicsError;
use crate::singular::{Branch, FiniteMobility};
use crate::solve::Kinematics;
use screwkit_graph::{Mechanism, ParamOverride, Source, Topology};
use std::time::Instant;

/// A ground joint's rate along a unit tangent below this counts as still (tangents at degenerate
/// parts of the cone are found to about 1e-6).
const STILL: f64 = 1e-4;

/// Counts analysed: 1 … this (the finite-mobility analysis of A02 grows like N⁴).
pub const LARGEST_COUNT: usize = 6;

/// One branch, named.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedBranch {
    /// Its dimension (the finite mobility along it).
    pub dimension: usize,
    /// Whether the rank stays deficient along it.
    pub rank_deficient: bool,
    /// The ground joints (pivots on the fixed body) that turn along the branch's first tangent,
    /// and those that stay, in file order.
    pub turn: Vec<String>,
    /// The ground joints that stay still along it.
    pub stay: Vec<String>,
}

/// The analysis at one count.
#[derive(Debug, Clone, PartialEq)]
pub struct CountRow {
    /// The module count.
    pub count: usize,
    /// Joint freedoms at that count.
    pub freedoms: usize,
    /// First-order (instantaneous) mobility.
    pub first_order: usize,
    /// Finite mobility.
    pub finite: usize,
    /// Whether the reference is singular.
    pub singular: bool,
    /// Its branches, as `mobility` lists them.
    pub branches: Vec<NamedBranch>,
    /// Wall time of the finite-mobility analysis (model built, analysed), milliseconds.
    pub millis: f64,
    /// Why this count could not be analysed (its other fields are then 0 and empty).
    pub failure: Option<String>,
}

/// The family study: which param was varied, at which other settings, and one row per count.
#[derive(Debug, Clone, PartialEq)]
pub struct BranchStudy {
    /// The module-count param.
    pub param: String,
    /// The `--param` overrides the family was analysed with (the count's own excepted).
    pub settings: Vec<String>,
    /// One per count, 1 … [`LARGEST_COUNT`].
    pub rows: Vec<CountRow>,
}

/// The param a `[[module]]` count names, when the file has one (the first such module).
pub fn module_count_param(source: &Source) -> Option<String> {
    let raw = screwkit_graph::raw::parse(&source.text).ok()?;
    raw.module
        .iter()
        .find_map(|m| match m.get_ref().count.as_ref()?.get_ref() {
            screwkit_graph::raw::RawNumber::Expr(e) => {
                let e = e.trim();
                (!e.is_empty() && e.chars().all(|c| c.is_alphanumeric() || c == '_'))
                    .then(|| e.to_string())
            }
            _ => None,
        })
}

impl BranchStudy {
    /// The study of `source` with `overrides`, varying its module count param from 1 to
    /// [`LARGEST_COUNT`]; None when the file has no such param. (Which files get one is the
    /// caller's choice: the generic report asks where the reference is singular.)
    pub fn compute(
        source: &Source,
        overrides: &[ParamOverride],
    ) -> Result<Option<Self>, KinematicsError> {
        let Some(param) = module_count_param(source) else {
            return Ok(None);
        };
        let others: Vec<ParamOverride> = overrides
            .iter()
            .filter(|o| o.name != param)
            .cloned()
            .collect();
        let mut rows = Vec::new();
        for count in 1..=LARGEST_COUNT {
            let mut with = others.clone();
            with.push(ParamOverride {
                name: param.clone(),
                value: count.to_string(),
            });
            let start = Instant::now();
            // A count the file does not build or the analysis refuses is a row that says why.
            let analysed = screwkit_graph::load(source, &with)
                .map_err(KinematicsError::from)
                .and_then(|m| {
                    let k = Kinematics::new(&m, &Topology::new(&m))?;
                    let fm = k.finite_mobility(&k.reference())?;
                    Ok((m, k, fm))
                });
            let millis = start.elapsed().as_secs_f64() * 1e3;
            rows.push(match analysed {
                Ok((m, k, fm)) => row(&m, &k, &fm, count, millis),
                Err(e) => CountRow {
                    count,
                    freedoms: 0,
                    first_order: 0,
                    finite: 0,
                    singular: false,
                    branches: Vec::new(),
                    millis,
                    failure: Some(e.to_string()),
                },
            });
        }
        Ok(Some(Self {
            param,
            settings: others
                .iter()
                .map(|o| format!("{}={}", o.name, o.value))
                .collect(),
            rows,
        }))
    }
}

fn row(m: &Mechanism, k: &Kinematics, fm: &FiniteMobility, count: usize, millis: f64) -> CountRow {
    // The freedoms of the joints on the ground body, by label.
    let ground: Vec<String> = (m.joint_ids().zip(&m.joints))
        .filter(|(_, j)| j.bodies.contains(&m.ground))
        .flat_map(|(i, _)| k.model.joint_freedoms(i))
        .map(|f| k.model.freedoms[f].label.clone())
        .collect();
    CountRow {
        count,
        freedoms: k.model.freedom_count(),
        first_order: fm.first_order,
        finite: fm.finite,
        singular: fm.singular,
        branches: fm.branch_list.iter().map(|b| name(b, &ground)).collect(),
        millis,
        failure: None,
    }
}

fn name(b: &Branch, ground: &[String]) -> NamedBranch {
    let (mut turn, mut stay) = (Vec::new(), Vec::new());
    if let Some(t) = b.tangents.first() {
        for g in ground {
            match t.get(g) {
                Some(x) if x.abs() > STILL => turn.push(g.clone()),
                Some(_) => stay.push(g.clone()),
                None => {}
            }
        }
    }
    NamedBranch {
        dimension: b.dimension,
        rank_deficient: b.rank_deficient,
        turn,
        stay,
    }
}
