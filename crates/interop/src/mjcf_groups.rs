//! Graph joints that `screwkit export --mjcf` writes as several MuJoCo joints, read back as
//! one: MuJoCo has no universal or cylindrical joint, and the writer spells a spherical joint
//! as three hinges about world x, y, z (screwkit's coordinates, not a quaternion `ball`).
//!
//! The writer's spelling is exact and recognisable: consecutive joints of one body at one
//! point, named `ID.1`, `ID.2`(, `ID.3`) — or in reverse order with negated axes when the tree
//! crosses the joint from its second body to its first. Read as separate hinges the mechanism
//! would be the same to first order, but a spherical joint's spin about a line through two of
//! them is an idle freedom only when it is one joint, and the ids would not round-trip.

use crate::model::Joint;
use nalgebra::Vector3;
use screwkit_graph::JointKind;

/// The joints of one body, in the order written, with groups joined: each with `true` when its
/// bodies are the other way round (the child body first).
pub fn group(joints: Vec<Joint>, scale: f64) -> Vec<(Joint, bool)> {
    let mut out = Vec::with_capacity(joints.len());
    let mut i = 0;
    while i < joints.len() {
        match joined(&joints[i..], scale) {
            Some((j, n, reversed)) => {
                out.push((j, reversed));
                i += n;
            }
            None => {
                out.push((joints[i].clone(), false));
                i += 1;
            }
        }
    }
    out
}

/// `ID.k` as (`ID`, k) for k = 1, 2, 3.
fn label(id: &str) -> Option<(&str, usize)> {
    let (base, k) = id.rsplit_once('.')?;
    let k: usize = k.parse().ok()?;
    (!base.is_empty() && (1..=3).contains(&k)).then_some((base, k))
}

fn joined(js: &[Joint], scale: f64) -> Option<(Joint, usize, bool)> {
    for n in [3usize, 2] {
        let Some(window) = js.get(..n) else { continue };
        let labels: Option<Vec<(&str, usize)>> = window.iter().map(|j| label(&j.id)).collect();
        let Some(labels) = labels else { continue };
        let base = labels[0].0;
        if labels.iter().any(|(b, _)| *b != base) {
            continue;
        }
        let ks: Vec<usize> = labels.iter().map(|l| l.1).collect();
        let ascending = ks.iter().enumerate().all(|(i, &k)| k == i + 1);
        let descending = ks.iter().enumerate().all(|(i, &k)| k == n - i);
        if !ascending && !descending {
            continue;
        }
        let mut parts = window.to_vec();
        if descending {
            parts.reverse();
            for p in &mut parts {
                p.axis = p.axis.map(|a| -a);
            }
        }
        let at = parts[0].at;
        if parts.iter().any(|p| (p.at - at).norm() > 1e-9 * scale) {
            continue;
        }
        let Some(axes) = parts
            .iter()
            .map(|p| p.axis)
            .collect::<Option<Vec<Vector3<f64>>>>()
        else {
            continue;
        };
        let kinds: Vec<JointKind> = parts.iter().map(|p| p.kind).collect();
        let same = |a: &Vector3<f64>, b: &Vector3<f64>| (a - b).norm() <= 1e-12;
        use JointKind::{Prismatic as P, Revolute as R};
        let joint = match kinds.as_slice() {
            [R, R, R]
                if same(&axes[0], &Vector3::x())
                    && same(&axes[1], &Vector3::y())
                    && same(&axes[2], &Vector3::z()) =>
            {
                Joint::new(base.to_string(), JointKind::Spherical, [0, 0], at, None)
            }
            [R, R] if axes[0].cross(&axes[1]).norm() > 1e-9 => Joint {
                axes: Some([axes[0], axes[1]]),
                ..Joint::new(base.to_string(), JointKind::Universal, [0, 0], at, None)
            },
            [R, P] if same(&axes[0], &axes[1]) => Joint::new(
                base.to_string(),
                JointKind::Cylindrical,
                [0, 0],
                at,
                Some(axes[0]),
            ),
            _ => continue,
        };
        return Some((joint, n, descending));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn j(id: &str, kind: JointKind, axis: Vector3<f64>) -> Joint {
        Joint::new(
            id.into(),
            kind,
            [0, 0],
            Vector3::new(1.0, 2.0, 3.0),
            Some(axis),
        )
    }

    #[test]
    fn the_writers_spellings_are_joined() {
        use JointKind::*;
        let (x, y, z) = (Vector3::x(), Vector3::y(), Vector3::z());
        let s = group(
            vec![
                j("S.1", Revolute, x),
                j("S.2", Revolute, y),
                j("S.3", Revolute, z),
            ],
            1.0,
        );
        assert_eq!(s.len(), 1);
        assert_eq!(
            (s[0].0.id.as_str(), s[0].0.kind, s[0].1),
            ("S", Spherical, false)
        );
        // Crossed the other way: reversed and negated.
        let s = group(
            vec![
                j("S.3", Revolute, -z),
                j("S.2", Revolute, -y),
                j("S.1", Revolute, -x),
            ],
            1.0,
        );
        assert_eq!((s[0].0.kind, s[0].1), (Spherical, true));
        let u = group(vec![j("U.2", Revolute, -x), j("U.1", Revolute, -z)], 1.0);
        assert_eq!(u[0].0.kind, Universal);
        assert_eq!(u[0].0.axes, Some([z, x]));
        let c = group(vec![j("C.1", Revolute, y), j("C.2", Prismatic, y)], 1.0);
        assert_eq!(c[0].0.kind, Cylindrical);
        // Not the writer's: other axes, other names, or apart.
        assert_eq!(
            group(
                vec![
                    j("S.1", Revolute, y),
                    j("S.2", Revolute, x),
                    j("S.3", Revolute, z)
                ],
                1.0
            )
            .len(),
            2
        );
        assert_eq!(
            group(vec![j("a", Revolute, x), j("b", Revolute, y)], 1.0).len(),
            2
        );
        let mut far = j("U.2", Revolute, y);
        far.at.x += 1.0;
        assert_eq!(group(vec![j("U.1", Revolute, x), far], 1.0).len(), 2);
    }
}
