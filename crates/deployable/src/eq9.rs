//! Eq. 9 against the engine: the screw the unit file generates for one of its Y-axis pins,
//! for the report's eq. 9 table (the audit's eq. 9 claims read the same screw through
//! [`crate::measure::Geometry`]).

/// Eq. 9 against the engine: the screw the unit file generates for one of its Y-axis pins.
#[derive(Debug, Clone, PartialEq)]
pub struct Eq9Check {
    /// The pin's position r = (n + L sin(θ/2), 0, L cos(θ/2)) (unit frame, m).
    pub r: [f64; 3],
    /// The generated screw (ω; v) with v = r × ω.
    pub screw: [f64; 6],
    /// Which joint of which file.
    pub joint: String,
}

/// Eq. 9's check from the unit file (`graphs/tsdam-unit.toml`, compiled in): the screw the
/// file generates for the corner pin C1 at its reference φ = 25°, at r = (2u, 0, 2v) =
/// (a sin φ, 0, a cos φ), i.e. n = 0, L = a, θ = 2φ.
pub fn eq9_from_unit_file() -> Result<Eq9Check, String> {
    let m = crate::deployment::load_graph("tsdam-unit.toml", crate::deployment::UNIT_GRAPH, &[])
        .map_err(|e| e.to_string())?;
    let params = m.param_values_f64();
    let j = m
        .joint_index("C1")
        .ok_or("graphs/tsdam-unit.toml has no joint C1")?;
    let pos = m
        .joint_positions::<f64>(&params)
        .map_err(|e| format!("graphs/tsdam-unit.toml: {e:?}"))?;
    let tw = m
        .joint_twists::<f64>(&params)
        .map_err(|e| format!("graphs/tsdam-unit.toml: {e:?}"))?;
    let t = &tw[j][0];
    let r = pos[j];
    Ok(Eq9Check {
        r: [r.x, r.y, r.z],
        screw: [t.w.x, t.w.y, t.w.z, t.v.x, t.v.y, t.v.z],
        joint: "C1 of graphs/tsdam-unit.toml (phi = 25°)".into(),
    })
}
