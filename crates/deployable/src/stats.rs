//! Node statistics of a deployment (the paper's Table 6, Figs. 13–16 and Sec. 8.2): maximum,
//! minimum and time average of speed-like magnitudes, and the comparison of adjacent units.
//!
//! The numbers are computed by [`crate::deployment::node_stats`] and
//! [`crate::deployment::adjacent_units`]; this module holds the types and the CSV writer.
//! Units are SI throughout: m/s, rad/s, m/s², rad/s² (the paper's Table 6 uses mm/s and
//! mm/s²).

use serde::Serialize;

/// The frame a statistic is taken in.
///
/// * `Unit`: unit k's own frame — origin at its central node O#k, X along E#k→Q#k, Z in the
///   unit plane towards A#k (up). In it every unit deploys as the closed-form lattice.
/// * `Ring`: origin on the ring axis at the centroid of the shared nodes E#k/E2#k (the hubs),
///   Z along the axis (centroid of the E# minus centroid of the E2#), X towards unit 1's O.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum Frame {
    /// Unit k's own frame.
    Unit,
    /// The ring's frame.
    Ring,
}

impl std::fmt::Display for Frame {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Frame::Unit => "unit",
            Frame::Ring => "ring",
        })
    }
}

/// Maximum, minimum and time average of one magnitude over a deployment.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Stat {
    /// The largest sample.
    pub max: f64,
    /// The smallest sample.
    pub min: f64,
    /// Time average, (1/(t_n − t_0)) ∫ x dt by the trapezoidal rule over the samples.
    pub avg: f64,
}

impl Stat {
    /// The statistic of `values` sampled at `times` (same length, at least one sample; with a
    /// single sample the average is that value). NaN everywhere if there are no samples.
    pub fn of(times: &[f64], values: &[f64]) -> Stat {
        let n = values.len().min(times.len());
        if n == 0 {
            return Stat {
                max: f64::NAN,
                min: f64::NAN,
                avg: f64::NAN,
            };
        }
        let max = values[..n]
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        let min = values[..n].iter().copied().fold(f64::INFINITY, f64::min);
        let span = times[n - 1] - times[0];
        let avg = if n == 1 || span <= 0.0 {
            values[0]
        } else {
            let mut integral = 0.0;
            for i in 1..n {
                integral += 0.5 * (values[i] + values[i - 1]) * (times[i] - times[i - 1]);
            }
            integral / span
        };
        Stat { max, min, avg }
    }
}

/// Statistics of one node of one unit in one frame.
///
/// `v` is the node's linear speed |v| and `a` the magnitude of its linear acceleration |a|
/// (time derivatives of its coordinates in the frame). `w` and `e` are the angular speed |ω|
/// and angular acceleration magnitude |α| **of the bar the node's point is attached to in the
/// graph file** (e.g. A on L2, B on the chord half L3, E on L8; see `graphs/tsdam-unit.toml`),
/// relative to the frame. A node is a pin where two or three bars meet; the file's bar is
/// the one the paper's node letter names, and it makes the choice reproducible. In the unit
/// frame every diagonal bar (L1, L2, L7–L14) turns at ±φ̇, so all lattice nodes share one
/// `w`; only the knees B and H (on L3, L5) differ.
#[derive(Debug, Clone, Serialize)]
pub struct NodeStat {
    /// The frame the magnitudes are relative to.
    pub frame: Frame,
    /// 1-based unit number (1 for the single unit).
    pub unit: usize,
    /// The paper's node letter (E2, Q2 for the lower edge nodes).
    pub node: String,
    /// |v| (m/s).
    pub v: Stat,
    /// |ω| of the node's bar (rad/s).
    pub w: Stat,
    /// |a| (m/s²).
    pub a: Stat,
    /// |α| of the node's bar (rad/s²).
    pub e: Stat,
}

/// The CSV header of [`node_stats_csv`].
pub const NODE_STATS_HEADER: &str =
    "frame,unit,node,v_max,v_min,v_avg,w_max,w_min,w_avg,a_max,a_min,a_avg,e_max,e_min,e_avg";

/// The statistics as CSV, one row per node, SI units, full precision (`{:e}` round-trips).
pub fn node_stats_csv(stats: &[NodeStat]) -> String {
    let mut out = String::from(NODE_STATS_HEADER);
    out.push('\n');
    for s in stats {
        out.push_str(&format!("{},{},{}", s.frame, s.unit, s.node));
        for st in [s.v, s.w, s.a, s.e] {
            out.push_str(&format!(",{:e},{:e},{:e}", st.max, st.min, st.avg));
        }
        out.push('\n');
    }
    out
}

/// The paper's Sec. 8.2 comparison of two adjacent units: mean squared error and its root
/// between unit 1's and unit 2's speed time series.
#[derive(Debug, Clone, Serialize)]
pub struct AdjacentUnits {
    /// Mean over every node and sample of (|v|₁ − |v|₂)², (m/s)².
    pub mse_velocity: f64,
    /// √mse_velocity, m/s.
    pub rmse_velocity: f64,
    /// Mean over every node and sample of (|a|₁ − |a|₂)², (m/s²)².
    pub mse_acceleration: f64,
    /// √mse_acceleration, m/s².
    pub rmse_acceleration: f64,
    /// What was compared, in which frame, over how many samples, and why it comes out as it
    /// does.
    pub description: String,
}
