//! The mobility table: `screwkit mobility` of the TSDAM unit and ring files at the generic
//! reference, stowed, at the lock, and at the lock with the knees latched.

use super::*;

/// One line of the mobility table: `screwkit mobility` of a graph file.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MobilityRow {
    /// What it is, e.g. `ring N = 12, phi = 40 deg (lock), knees latched`.
    pub mechanism: String,
    /// The graph file, relative to `graphs/`.
    pub file: String,
    /// Ring units; `None` for a single unit.
    pub units: Option<usize>,
    /// Half scissor angle of the configuration, degrees.
    pub phi_deg: f64,
    /// The knees latched (the `*-latched.toml` files).
    pub latched: bool,
    /// As `screwkit mobility` counts them.
    pub bodies: usize,
    /// Joint freedoms.
    pub freedoms: usize,
    /// Independent loops.
    pub loops: usize,
    /// Rank of the loop-closure Jacobian.
    pub rank: usize,
    /// Instantaneous mobility: freedoms − rank.
    pub mobility: usize,
    /// 6·loops − rank.
    pub redundant_constraints: usize,
    /// The smallest singular value counted in the rank.
    pub smallest_kept_sigma: Option<f64>,
    /// The largest singular value counted out of it.
    pub largest_dropped_sigma: Option<f64>,
}

/// Mobility of `file` (in `graphs_dir`) with `units` units at half scissor angle `phi_deg`.
pub fn mobility_row(
    graphs_dir: &Path,
    file: &str,
    units: Option<usize>,
    phi_deg: f64,
) -> Result<MobilityRow, GeometryError> {
    let mut overrides = vec![format!("phi={phi_deg}deg")];
    if let Some(n) = units {
        overrides.push(format!("units={n}"));
    }
    let m = load_graph(&graphs_dir.join(file), &overrides)?;
    // The paper's table prints the dense SVD's margins (the 24-unit ring is within its limit).
    let mob = Mobility::spectrum_at_reference(
        &m,
        &Topology::new(&m),
        DEFAULT_RANK_TOLERANCE,
        screwkit_kinematics::Par::Seq,
    )
    .map_err(|e| GeometryError::Solve {
        file: file.to_string(),
        message: e.to_string(),
    })?;
    let latched = file.contains("latched");
    let what = match units {
        Some(n) => format!("ring N = {n}"),
        None => "unit".to_string(),
    };
    let lock = if (phi_deg - 40.0).abs() < 1e-9 {
        " (lock)"
    } else {
        ""
    };
    Ok(MobilityRow {
        mechanism: format!(
            "{what}, phi = {phi_deg} deg{lock}{}",
            if latched { ", knees latched" } else { "" }
        ),
        file: file.to_string(),
        units,
        phi_deg,
        latched,
        bodies: mob.bodies,
        freedoms: mob.freedoms,
        loops: mob.loops,
        rank: mob.rank,
        mobility: mob.mobility,
        redundant_constraints: mob.redundant_constraints,
        smallest_kept_sigma: mob.smallest_kept_sigma,
        largest_dropped_sigma: mob.largest_dropped_sigma,
    })
}

/// The mobility table: unit and hub ring (12/18/24) at the generic reference φ = 25°, the
/// stowed unit, the lock φ = 40° (unit, ring 12), and the lock with the knees latched
/// (`graphs/tsdam-unit-latched.toml`, `graphs/tsdam-ring-latched.toml`, unit and 12/18/24).
pub fn mobility_rows(graphs_dir: &Path) -> Result<Vec<MobilityRow>, GeometryError> {
    let stowed_deg = stowed_phi().to_degrees();
    let mut rows = vec![
        mobility_row(graphs_dir, "tsdam-unit.toml", None, REFERENCE_PHI_DEG)?,
        mobility_row(graphs_dir, "tsdam-unit.toml", None, stowed_deg)?,
    ];
    for n in [12, 18, 24] {
        rows.push(mobility_row(
            graphs_dir,
            "tsdam-ring.toml",
            Some(n),
            REFERENCE_PHI_DEG,
        )?);
    }
    rows.push(mobility_row(graphs_dir, "tsdam-unit.toml", None, 40.0)?);
    rows.push(mobility_row(graphs_dir, "tsdam-ring.toml", Some(12), 40.0)?);
    rows.push(mobility_row(
        graphs_dir,
        "tsdam-unit-latched.toml",
        None,
        40.0,
    )?);
    for n in [12, 18, 24] {
        rows.push(mobility_row(
            graphs_dir,
            "tsdam-ring-latched.toml",
            Some(n),
            40.0,
        )?);
    }
    Ok(rows)
}
