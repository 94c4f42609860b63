//! `report FILE`: what the generic report of a graph file shows, computed — the reference
//! study, the branches of a family over its module count where the reference is singular, and
//! the drive forces along the sweep when the file has mass properties — and where it goes by
//! default.
//!
//! Owns those decisions. Not: the analyses (crates/kinematics' `ReferenceStudy`,
//! `BranchStudy`), the rendering (crates/report), the files written (the CLI).

use crate::Error;
use crate::load::{kinematics_error, param_overrides};
use screwkit_graph::{Mechanism, Source, Topology};
use screwkit_kinematics::{BranchStudy, Kinematics, ReferenceStudy, StudyOptions};
use std::path::{Path, PathBuf};

/// The study the generic report of `m` renders; `params` are the `--param` overrides the file
/// was resolved with (the branch study re-resolves the file at each module count).
pub fn reference_study(
    m: &Mechanism,
    source: &Source,
    params: &[String],
) -> Result<ReferenceStudy, Error> {
    let mut study = ReferenceStudy::compute(m, &StudyOptions::default())
        .map_err(|e| kinematics_error(e, source))?;
    // A family (a module count param) at a singular reference: its branches over the count.
    if study.mobility.mobility > 0
        && screwkit_kinematics::module_count_param(source).is_some()
        && singular_reference(m)
    {
        let overrides = param_overrides(params)?;
        study.branches =
            BranchStudy::compute(source, &overrides).map_err(|e| kinematics_error(e, source))?;
    }
    // With mass properties ([[body]] tables, or the [structure]'s members), the drive forces
    // along the sweep.
    if let Some(mass) = crate::dynamics::mass_model(m, source)? {
        study = study.with_drive(m, mass);
    }
    Ok(study)
}

/// Whether the finite-mobility analysis finds the reference singular (dense mechanisms only; a
/// mechanism it cannot analyse counts as not).
fn singular_reference(m: &Mechanism) -> bool {
    let topology = Topology::new(m);
    Kinematics::new(m, &topology)
        .ok()
        .filter(|k| k.dense_fits())
        .and_then(|k| k.finite_mobility(&k.reference()).ok())
        .is_some_and(|f| f.singular)
}

/// The report's directory when none is given: `reports/<file stem>/`.
pub fn default_dir(file: &Path) -> PathBuf {
    let stem = file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "report".to_string());
    PathBuf::from("reports").join(stem)
}
