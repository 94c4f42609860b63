//! The TSDAM report's 3D view (`screwkit_deployable::view`): its frames are the deployment's
//! samples, its vertices the ring's nodes where the deployment has them (ring frame), and its
//! bars keep their lengths while the ring opens.

use screwkit_deployable::deployment::{DeploymentSpec, deploy_ring};
use screwkit_deployable::view::deployment_view;

#[test]
fn the_view_is_the_deployment_in_the_ring_frame() {
    let spec = DeploymentSpec {
        steps: 10,
        ..DeploymentSpec::default()
    };
    let dep = deploy_ring(3, &spec).unwrap();
    let view = deployment_view(&dep).unwrap().expect("a view");
    assert_eq!(view.frames.len(), dep.times.len());
    assert_eq!(view.ground, None, "no bar is fixed in the ring frame");
    assert_eq!(view.quantities.len(), 2);
    let scale = view.size;
    assert!(scale > 1.0, "the ring is metres across: {scale}");
    for (i, f) in view.frames.iter().enumerate() {
        assert_eq!(f.values, vec![dep.times[i], dep.scissor_deg[i]]);
        for (n, node) in dep.nodes.iter().enumerate() {
            let name = format!("{}#{}", node.node, node.unit);
            let v = view
                .vertex_names
                .iter()
                .position(|x| x.split(", ").any(|s| s == name))
                .unwrap_or_else(|| panic!("no vertex {name}"));
            let want = dep.ring_frame[i][n].position;
            let got = f.positions[v];
            for c in 0..3 {
                assert!(
                    (got[c] - want[c]).abs() < 1e-9 * scale,
                    "{name} at sample {i}: {got:?} vs {want:?}"
                );
            }
        }
    }
    // Rigid bars: every segment keeps its length; and the ring opens.
    let mut segments = 0;
    for body in &view.bodies {
        for &[a, b] in &body.segments {
            segments += 1;
            let l0 = (view.frames[0].positions[a] - view.frames[0].positions[b]).norm();
            assert!(l0 > 0.0, "{}", body.name);
            for f in &view.frames {
                let l = (f.positions[a] - f.positions[b]).norm();
                assert!((l - l0).abs() < 1e-9 * scale, "{}: {l} vs {l0}", body.name);
            }
        }
    }
    assert!(segments >= 3 * 14, "{segments} segments");
    let radius = |k: usize| {
        view.frames[k]
            .positions
            .iter()
            .map(|p| p.x.hypot(p.y))
            .fold(0.0, f64::max)
    };
    assert!(radius(view.frames.len() - 1) > 1.5 * radius(0));
}
