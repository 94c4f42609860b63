//! Orientations as URDF and MJCF write them, as rotation matrices: URDF's roll-pitch-yaw, and
//! MJCF's quaternion, axis-angle, Euler angles (any `eulerseq`), `xyaxes` and `zaxis`. Poses
//! themselves are the screw crate's [`Transform`](screwkit_screw::Transform), composed exactly
//! (no re-orthonormalisation between links beyond what each conversion does once).

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use screwkit_screw::exp_so3;

/// A rotation of `angle` about the unit axis `axis`.
fn about(axis: &Vector3<f64>, angle: f64) -> Matrix3<f64> {
    exp_so3(&(axis * angle))
}

/// URDF `rpy`: roll about the fixed x axis, then pitch about fixed y, then yaw about fixed z,
/// R = Rz(yaw) Ry(pitch) Rx(roll) (the URDF specification, "origin").
pub fn rpy(roll: f64, pitch: f64, yaw: f64) -> Matrix3<f64> {
    about(&Vector3::z(), yaw) * about(&Vector3::y(), pitch) * about(&Vector3::x(), roll)
}

/// MJCF `quat = "w x y z"`, normalised as MuJoCo's compiler does; `None` when it is zero.
pub fn quat(w: f64, x: f64, y: f64, z: f64) -> Option<Matrix3<f64>> {
    let q = Quaternion::new(w, x, y, z);
    let n = q.norm();
    (n > 0.0 && n.is_finite()).then(|| {
        UnitQuaternion::from_quaternion(q)
            .to_rotation_matrix()
            .into_inner()
    })
}

/// MJCF `axisangle = "x y z a"`: `None` when the axis is zero.
pub fn axis_angle(axis: Vector3<f64>, angle: f64) -> Option<Matrix3<f64>> {
    let n = axis.norm();
    (n > 0.0 && n.is_finite()).then(|| about(&(axis / n), angle))
}

/// MJCF `euler` with the compiler's `eulerseq`: three letters of `xyzXYZ`; a lower-case letter
/// turns about the axis of the frame as rotated so far (post-multiplied), an upper-case one
/// about the fixed parent axis (pre-multiplied) — MuJoCo's rule. `None` for a bad sequence.
pub fn euler(angles: [f64; 3], seq: &str) -> Option<Matrix3<f64>> {
    let letters: Vec<char> = seq.chars().collect();
    if letters.len() != 3 {
        return None;
    }
    let mut r = Matrix3::identity();
    for (c, angle) in letters.into_iter().zip(angles) {
        let axis = match c.to_ascii_lowercase() {
            'x' => Vector3::x(),
            'y' => Vector3::y(),
            'z' => Vector3::z(),
            _ => return None,
        };
        let turn = about(&axis, angle);
        r = if c.is_ascii_lowercase() {
            r * turn
        } else {
            turn * r
        };
    }
    Some(r)
}

/// MJCF `xyaxes = "x1 x2 x3 y1 y2 y3"`: the frame's x axis, and its y axis made orthogonal to
/// x (MuJoCo's compiler does the same); z = x × y. `None` when x is zero or y parallel to x.
pub fn xyaxes(x: Vector3<f64>, y: Vector3<f64>) -> Option<Matrix3<f64>> {
    let xn = x.norm();
    if !(xn > 0.0 && xn.is_finite()) {
        return None;
    }
    let x = x / xn;
    let given = y.norm();
    let y = y - x * x.dot(&y);
    let yn = y.norm();
    // Parallel to x up to roundoff: no frame.
    if !(yn > 1e-12 * given && yn.is_finite()) {
        return None;
    }
    let y = y / yn;
    Some(Matrix3::from_columns(&[x, y, x.cross(&y)]))
}

/// MJCF `zaxis = "z1 z2 z3"`: the smallest rotation taking the parent's z axis to it. `None`
/// when it is zero.
pub fn zaxis(z: Vector3<f64>) -> Option<Matrix3<f64>> {
    let n = z.norm();
    if !(n > 0.0 && n.is_finite()) {
        return None;
    }
    let z = z / n;
    Some(
        UnitQuaternion::rotation_between(&Vector3::z(), &z)
            // Antiparallel: half a turn about x, as MuJoCo does.
            .unwrap_or_else(|| {
                UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
            })
            .to_rotation_matrix()
            .into_inner(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use std::f64::consts::FRAC_PI_2;

    // Hand-derived: a quarter turn about z takes x to y; about y takes z to x; about x takes y
    // to z.
    #[test]
    fn rpy_turns_about_the_fixed_axes_roll_first() {
        let r = rpy(0.0, 0.0, FRAC_PI_2);
        assert_relative_eq!(r * Vector3::x(), Vector3::y(), epsilon = 1e-15);
        // Roll a quarter about x (y → z), then yaw a quarter about the fixed z (x → y): the
        // body's y axis ends on world z, its x axis on world y.
        let r = rpy(FRAC_PI_2, 0.0, FRAC_PI_2);
        assert_relative_eq!(r * Vector3::y(), Vector3::z(), epsilon = 1e-15);
        assert_relative_eq!(r * Vector3::x(), Vector3::y(), epsilon = 1e-15);
    }

    #[test]
    fn quaternions_are_normalised_and_zero_is_refused() {
        let h = FRAC_PI_2 / 2.0;
        // cos(45°), sin(45°) about z, scaled by 3: still a quarter turn about z.
        let r = quat(3.0 * h.cos(), 0.0, 0.0, 3.0 * h.sin()).unwrap();
        assert_relative_eq!(r * Vector3::x(), Vector3::y(), epsilon = 1e-15);
        assert!(quat(0.0, 0.0, 0.0, 0.0).is_none());
    }

    #[test]
    fn euler_sequences_rotating_and_fixed() {
        let a = [FRAC_PI_2, FRAC_PI_2, 0.0];
        // Rotating axes "xyz": Rx(90) then about the new y: R = Rx Ry.
        let r = euler(a, "xyz").unwrap();
        assert_relative_eq!(
            r,
            about(&Vector3::x(), FRAC_PI_2) * about(&Vector3::y(), FRAC_PI_2),
            epsilon = 1e-15
        );
        // Fixed axes "XYZ": R = Ry Rx.
        let r = euler(a, "XYZ").unwrap();
        assert_relative_eq!(
            r,
            about(&Vector3::y(), FRAC_PI_2) * about(&Vector3::x(), FRAC_PI_2),
            epsilon = 1e-15
        );
        assert!(euler(a, "xyw").is_none());
        assert!(euler(a, "xy").is_none());
    }

    #[test]
    fn axes_frames() {
        // x along world y, y (not yet orthogonal) towards world -x: z is world z.
        let r = xyaxes(Vector3::new(0.0, 2.0, 0.0), Vector3::new(-1.0, 1.0, 0.0)).unwrap();
        assert_relative_eq!(r * Vector3::z(), Vector3::z(), epsilon = 1e-15);
        assert_relative_eq!(r * Vector3::x(), Vector3::y(), epsilon = 1e-15);
        assert!(xyaxes(Vector3::x(), Vector3::x() * 2.0).is_none());
        let r = zaxis(Vector3::new(1.0, 0.0, 0.0)).unwrap();
        assert_relative_eq!(r * Vector3::z(), Vector3::x(), epsilon = 1e-15);
        let r = zaxis(Vector3::new(0.0, 0.0, -1.0)).unwrap();
        assert_relative_eq!(r * Vector3::z(), -Vector3::z(), epsilon = 1e-15);
        assert!(zaxis(Vector3::zeros()).is_none());
        assert!(axis_angle(Vector3::zeros(), 1.0).is_none());
    }
}
