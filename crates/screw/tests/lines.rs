//! Lines in Plücker coordinates against elementary geometry (each expected value is worked
//! out by hand in the comment beside it), rigid transforms of points, scaled wrenches, and the
//! real part of the dual scalars: each test here kills mutants that survived the rest of the
//! suite (docs/testing.md).

use nalgebra::Matrix3;
use nalgebra::Vector3;
use num_dual::{Dual2_64, HyperDual64};
use screwkit_screw::{Line, Scalar, Transform, Wrench};

fn v(x: f64, y: f64, z: f64) -> Vector3<f64> {
    Vector3::new(x, y, z)
}

fn close(a: &Vector3<f64>, b: &Vector3<f64>) -> bool {
    (a - b).norm() <= 1e-14 * (1.0 + b.norm())
}

#[test]
fn line_through_two_points_runs_from_the_first_towards_the_second() {
    // From (1, 2, 0) to (1, 2, 5): direction +z, moment p × d = (1, 2, 0) × (0, 0, 1) = (2, −1, 0).
    let l = Line::through_points(&v(1.0, 2.0, 0.0), &v(1.0, 2.0, 5.0));
    assert!(close(&l.direction, &v(0.0, 0.0, 1.0)));
    assert!(close(&l.moment, &v(2.0, -1.0, 0.0)));
    // Its point closest to the origin is (1, 2, 0).
    assert!(close(&l.point_closest_to_origin(), &v(1.0, 2.0, 0.0)));
}

#[test]
fn distance_from_a_point_to_a_line() {
    // The line x = 1, y = 2 (along z): the point (4, 6, 9) is √(3² + 4²) = 5 from it, whatever
    // its z; a point on the line is at 0.
    let l = Line::through(&v(1.0, 2.0, -3.0), &v(0.0, 0.0, 2.0));
    assert!((l.distance_to(&v(4.0, 6.0, 9.0)) - 5.0).abs() < 1e-14);
    assert!(l.distance_to(&v(1.0, 2.0, 7.0)).abs() < 1e-14);
    // Off-axis direction: the line through the origin along (1, 1, 0)/√2; the point (1, 0, 0)
    // is at 1/√2 from it.
    let d = Line::through(&v(0.0, 0.0, 0.0), &v(1.0, 1.0, 0.0));
    assert!((d.distance_to(&v(1.0, 0.0, 0.0)) - 0.5f64.sqrt()).abs() < 1e-15);
}

#[test]
fn reciprocal_product_of_two_lines_is_minus_distance_times_sine() {
    // Line 1: the x axis. Line 2: through (0, 0, 2) along y: distance 2, angle 90°.
    // d1·m2 + m1·d2 with m2 = (0, 0, 2) × (0, 1, 0) = (−2, 0, 0): d1·m2 = −2, m1 = 0: −2.
    let x_axis = Line::through(&v(0.0, 0.0, 0.0), &v(1.0, 0.0, 0.0));
    let skew = Line::through(&v(0.0, 0.0, 2.0), &v(0.0, 1.0, 0.0));
    assert!((x_axis.reciprocal_product(&skew) + 2.0).abs() < 1e-14);
    // Symmetric in its arguments, and both terms count: with line 1 moved to (0, 0, −1) along
    // x (m1 = (0, −1, 0)), the distance is 3 and m1·d2 = −1 adds to d1·m2 = −2: −3.
    let lower = Line::through(&v(0.0, 0.0, -1.0), &v(1.0, 0.0, 0.0));
    assert!((lower.reciprocal_product(&skew) + 3.0).abs() < 1e-14);
    assert!((skew.reciprocal_product(&lower) + 3.0).abs() < 1e-14);
    // Intersecting lines are coplanar: zero.
    let through_origin = Line::through(&v(0.0, 0.0, 0.0), &v(0.0, 1.0, 1.0));
    assert!(x_axis.reciprocal_product(&through_origin).abs() < 1e-15);
}

#[test]
fn twists_and_wrenches_on_a_line_carry_the_pitch_along_it() {
    // The line through (0, 1, 0) along z: m = (0, 1, 0) × (0, 0, 1) = (1, 0, 0).
    let l = Line::through(&v(0.0, 1.0, 0.0), &v(0.0, 0.0, 1.0));
    // A unit force along it: f = z, moment about the origin r × f = (1, 0, 0); a pitch h adds
    // the couple h·z.
    let w = l.wrench(0.5);
    assert!(close(&w.f, &v(0.0, 0.0, 1.0)));
    assert!(close(&w.m, &v(1.0, 0.0, 0.5)));
    // The unit twist: ω = z, v = −ω × r + h ω = (1, 0, 0) + h z.
    let t = l.twist(-2.0);
    assert!(close(&t.w, &v(0.0, 0.0, 1.0)));
    assert!(close(&t.v, &v(1.0, 0.0, -2.0)));
}

#[test]
fn the_value_of_a_dual_scalar_is_its_real_part() {
    assert_eq!(Dual2_64::new(1.25, 3.0, 7.0).value(), 1.25);
    assert_eq!(HyperDual64::new(-0.5, 2.0, 3.0, 4.0).value(), -0.5);
    assert_eq!(2.5f64.value(), 2.5);
}

#[test]
fn a_transform_rotates_then_translates_a_point() {
    // Rz(90°) maps (1, 0, 0) to (0, 1, 0); then + (10, 20, 30).
    let rz = Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
    let g = Transform::new(rz, v(10.0, 20.0, 30.0));
    assert!(close(
        &g.transform_point(&v(1.0, 0.0, 0.0)),
        &v(10.0, 21.0, 30.0)
    ));
    // A free vector is only rotated.
    assert!(close(
        &g.transform_vector(&v(1.0, 0.0, 0.0)),
        &v(0.0, 1.0, 0.0)
    ));
}

#[test]
fn scaling_a_wrench_scales_force_and_moment() {
    let w = Wrench::new(v(1.0, -2.0, 4.0), v(0.5, 0.0, -3.0)).scale(2.0);
    assert!(close(&w.f, &v(2.0, -4.0, 8.0)));
    assert!(close(&w.m, &v(1.0, 0.0, -6.0)));
}
