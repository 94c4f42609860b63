//! The TSDAM report's 3D view: the deployed ring drawn as its bars ([`screwkit_kinematics::bodies`],
//! the geometry of the structure and the glTF export) at the deployment's samples, in the ring
//! frame (the single unit: in its unit frame), so that the ring opens about a fixed axis
//! instead of turning about the file's ground bar. The report crate serialises it.

use crate::deployment::{
    Deployment, DeploymentError, RING_GRAPH, UNIT_GRAPH, load_graph, ring_frame_spec,
};
use screwkit_graph::Topology;
use screwkit_kinematics::Kinematics;
use screwkit_kinematics::bodies::Bodies;
use screwkit_kinematics::frames::{Direction, FrameSpec, PathState, point_index};
use screwkit_kinematics::view_frames::{MAX_FRAMES, ViewFrames, ViewQuantity, pick};
use screwkit_screw::Transform;

/// The bars of the deployment's mechanism at (at most [`MAX_FRAMES`] of) its solved samples,
/// labelled by the time (s) and the scissor angle (deg); `None` when the deployment holds no
/// joint values (one built without the engine) or the view would be too large.
pub fn deployment_view(dep: &Deployment) -> Result<Option<ViewFrames>, DeploymentError> {
    let n = dep.q.len().min(dep.times.len()).min(dep.scissor_deg.len());
    if n == 0 {
        return Ok(None);
    }
    let m = if dep.ring {
        let ov = format!("units={}", dep.units);
        load_graph("tsdam-ring.toml", RING_GRAPH, &[&ov])?
    } else {
        load_graph("tsdam-unit.toml", UNIT_GRAPH, &[])?
    };
    let k = Kinematics::new(&m, &Topology::new(&m))?;
    let spec = if dep.ring {
        ring_frame_spec(&k.model, dep.units)?
    } else {
        let pt = |name: &str| point_index(&k.model, name);
        FrameSpec::from_points(
            pt("O")?,
            pt("E")?,
            pt("Q")?,
            Direction::Toward(vec![pt("A")?]),
        )
    };
    let members = m
        .structure
        .as_ref()
        .map(|s| s.members.as_slice())
        .unwrap_or(&[]);
    let bodies = Bodies::new(&m, members)?;
    let mut frames = Vec::new();
    for i in pick(n, MAX_FRAMES) {
        let q = &dep.q[i];
        if q.len() != k.model.freedoms.len() {
            return Ok(None);
        }
        let zero = vec![0.0; q.len()];
        let path = PathState::new(&k.model, &k.geometry, q, &zero, &zero);
        let frame = path.frame(&spec)?;
        // Ground → frame coordinates: p' = Rᵀ (p − o).
        let rt = frame.axes.map(|c| c.re).transpose();
        let o = frame.origin.map(|c| c.re);
        let to_frame = Transform::new(rt, -(rt * o));
        let poses = path
            .poses
            .iter()
            .map(|g| {
                to_frame.compose(&Transform::new(
                    g.rotation.map(|c| c.re),
                    g.translation.map(|c| c.re),
                ))
            })
            .collect();
        frames.push((vec![dep.times[i], dep.scissor_deg[i]], poses));
    }
    let quantities = vec![
        ViewQuantity {
            name: "t".to_string(),
            unit: "s".to_string(),
        },
        ViewQuantity {
            name: "scissor angle".to_string(),
            unit: "deg".to_string(),
        },
    ];
    // No body is fixed in the ring frame: none is drawn as the ground.
    Ok(ViewFrames::new(&m, &bodies, None, quantities, &frames))
}
