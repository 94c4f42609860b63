//! `mobility` of a file: the cyclic Fourier-block decision for a large symmetric ring, else
//! the general path ([`MobilityAnalysis::at_reference`]).
//!
//! Owns which path decides the rank of a file (`--symmetry auto|off`), the note when a ring's
//! symmetry is broken, and the cyclic decision's line of text and JSON object. Not: the
//! symmetry check (crates/graph) or the blocks (crates/kinematics).

use crate::Error;
use crate::load::{kinematics_error, resolve, resolve_cyclic};
use crate::mobility::MobilityAnalysis;
use screwkit_graph::{CyclicLoad, ErrorKind, ParamOverride, Source};
use screwkit_kinematics::mobility::DENSE_RANK_ENTRIES;
use screwkit_kinematics::{CyclicSummary, cyclic_mobility};
use serde_json::{Value, json};

/// Whether `mobility` may use a ring's cyclic symmetry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Symmetry {
    /// The cyclic decision for a symmetric ring above the dense limit, else the general path.
    #[default]
    Auto,
    /// Always the general path (the full expansion).
    Off,
}

/// A file's mobility analysis, with how its symmetry was used.
#[derive(Debug, Clone)]
pub struct FileMobility {
    /// The analysis (finite mobility and self-stress None on the cyclic path, as on the
    /// sparse one).
    pub analysis: MobilityAnalysis,
    /// The Fourier blocks, when the cyclic decision decided.
    pub cyclic: Option<CyclicSummary>,
    /// Why a large ring took the general path (its symmetry is broken), for one line on stderr.
    pub note: Option<String>,
}

impl FileMobility {
    /// The text `screwkit mobility` prints: the analysis, then the blocks' line.
    pub fn to_text(&self) -> String {
        let mut out = self.analysis.to_text();
        if let Some(c) = &self.cyclic {
            out.push_str(&format!("  {}\n", c.text()));
        }
        out
    }

    /// The object `screwkit mobility --json` prints: the analysis's, and where the cyclic
    /// decision decided a `cyclic` object saying the blocks (absent on the general path, whose
    /// document stays the library's, `MobilityAnalysis::to_json`).
    pub fn to_json(&self) -> Value {
        let mut v = self.analysis.to_json();
        if let Some(o) = v.as_object_mut() {
            let cyclic = self.cyclic.as_ref().map(|c| {
                json!({
                    "module": c.module,
                    "copies": c.copies,
                    "blocks_computed": c.blocks_computed,
                    "block_rows": c.rows,
                    "block_cols": c.cols,
                    "nullity": c.nullity,
                })
            });
            if let Some(cyclic) = cyclic {
                o.insert(
                    "self_stress_note".into(),
                    json!("not analysed: the rank was decided by the cyclic Fourier blocks, which give no basis of the states"),
                );
                o.insert("cyclic".into(), cyclic);
            }
        }
        v
    }
}

/// The mobility of the graph file `source` at its reference configuration: by the cyclic
/// Fourier blocks when it is a symmetric ring whose loop-closure matrix is above the dense
/// limit (and `symmetry` allows), else by [`MobilityAnalysis::at_reference`] on the full
/// expansion. `spectrum` asks the general path for every singular value (a dense SVD, see
/// [`MobilityAnalysis::at_reference_with`]); the cyclic decision is then not taken.
pub fn file_mobility(
    source: &Source,
    overrides: &[ParamOverride],
    tolerance: f64,
    symmetry: Symmetry,
    spectrum: bool,
) -> Result<FileMobility, Error> {
    let mut note = None;
    if symmetry == Symmetry::Auto && !spectrum {
        // A file the cyclic loader cannot read is left to the general load's messages.
        match resolve_cyclic(source, overrides) {
            Ok(CyclicLoad::Symmetric(ring)) => {
                let entries = (6 * ring.loops()).saturating_mul(ring.freedoms());
                if entries > DENSE_RANK_ENTRIES {
                    let (mobility, summary) = cyclic_mobility(&ring, tolerance)
                        .map_err(|e| kinematics_error(e, source))?;
                    return Ok(FileMobility {
                        analysis: MobilityAnalysis {
                            mobility,
                            finite: None,
                            stress: None,
                            spectrum: false,
                        },
                        cyclic: Some(summary),
                        note: None,
                    });
                }
            }
            Ok(CyclicLoad::NotSymmetric { ring: true, why }) => note = Some(why),
            Ok(CyclicLoad::NotSymmetric { ring: false, .. }) | Err(_) => {}
        }
    }
    let m = resolve(source, overrides).map_err(|e| with_symmetry_help(e, note.as_deref()))?;
    let analysis = MobilityAnalysis::at_reference_with(&m, tolerance, source, spectrum)?;
    // The note matters where the cyclic decision would have decided: above the dense limit.
    let entries = (6 * m.loop_count()).saturating_mul(m.freedoms());
    let note = note
        .filter(|_| entries > DENSE_RANK_ENTRIES)
        .map(|why| format!("not cyclically symmetric ({why}): the general path decides"));
    Ok(FileMobility {
        analysis,
        cyclic: None,
        note,
    })
}

/// A ring too large to expand: the help says why the cyclic path was not taken.
fn with_symmetry_help(e: Error, why: Option<&str>) -> Error {
    match (e, why) {
        (Error::Graph { mut error, file }, Some(why)) if error.kind == ErrorKind::TooLarge => {
            error.help = format!(
                "{}; `screwkit mobility` of a cyclically symmetric ring needs no expansion, but this one is not symmetric: {why}",
                error.help
            );
            Error::Graph { error, file }
        }
        (e, _) => e,
    }
}
