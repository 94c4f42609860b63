//! Section and material properties against independent sources: a quadrature of the annulus
//! (second method, not the closed forms the code uses), Cowper's (1966) published limits.

use screwkit_structure::{Material, Section, StructureError};
use std::f64::consts::PI;

/// ∫ dA and ∫ y² dA over an annulus by the midpoint rule in polar coordinates.
fn annulus_quadrature(ro: f64, ri: f64) -> (f64, f64) {
    let (nr, nt) = (400, 720);
    let (mut a, mut iy) = (0.0, 0.0);
    for i in 0..nr {
        let r = ri + (ro - ri) * (i as f64 + 0.5) / nr as f64;
        let dr = (ro - ri) / nr as f64;
        for k in 0..nt {
            let t = 2.0 * PI * (k as f64 + 0.5) / nt as f64;
            let da = r * dr * 2.0 * PI / nt as f64;
            a += da;
            iy += (r * t.sin()).powi(2) * da;
        }
    }
    (a, iy)
}

#[test]
fn tube_and_solid_properties_match_a_quadrature() {
    // Midpoint rule: relative error O(1/nr²) ≈ 1e-6 here; tolerance 1e-5.
    let tube = Section::tube(0.040, 0.002).unwrap();
    let (a, i) = annulus_quadrature(0.020, 0.018);
    assert!((tube.area() - a).abs() / a < 1e-5, "{} vs {a}", tube.area());
    assert!((tube.iy() - i).abs() / i < 1e-5, "{} vs {i}", tube.iy());
    assert!((tube.iz() - i).abs() / i < 1e-5);
    // Circle: J equals the polar moment ∫ r² dA = 2 Iy.
    assert!((tube.torsion_constant() - 2.0 * i).abs() / i < 1e-5);
    assert_eq!(tube.outer_fibre(), Some(0.020));
    let solid = Section::solid(0.030).unwrap();
    let (a, i) = annulus_quadrature(0.015, 0.0);
    assert!((solid.area() - a).abs() / a < 1e-5);
    assert!((solid.iy() - i).abs() / i < 1e-5);
}

#[test]
fn cowper_shear_coefficients() {
    // Cowper (1966, J. Appl. Mech. 33, 335), Table 1: solid circle 6(1+ν)/(7+6ν), 0.886 at
    // ν = 0.3; thin-walled round tube 2(1+ν)/(4+3ν), the m → 1 limit of the hollow circle.
    let nu = 0.3;
    let solid = Section::solid(0.02).unwrap().shear_coefficient(nu).unwrap();
    assert!((solid - 6.0 * 1.3 / 8.8).abs() < 1e-15);
    assert!((solid - 0.886).abs() < 5e-4);
    let thin = Section::tube(1.0, 1e-5)
        .unwrap()
        .shear_coefficient(nu)
        .unwrap();
    let limit = 2.0 * 1.3 / (4.0 + 3.0 * 0.3);
    assert!((thin - limit).abs() / limit < 1e-6, "{thin} vs {limit}");
    // A thick tube lies between the two.
    let thick = Section::tube(0.04, 0.01)
        .unwrap()
        .shear_coefficient(nu)
        .unwrap();
    assert!(limit < thick && thick < solid);
}

#[test]
fn nonsense_sections_and_materials_are_refused_with_the_reason() {
    let msg = |e: StructureError| e.to_string();
    let e = msg(Section::tube(0.04, 0.02).unwrap_err());
    assert!(e.contains("not thinner than the outer radius"), "{e}");
    let e = msg(Section::tube(-0.04, 0.002).unwrap_err());
    assert!(e.contains("outer diameter must be a positive"), "{e}");
    let e = msg(Section::solid(0.0).unwrap_err());
    assert!(e.contains("diameter must be a positive"), "{e}");
    let e = msg(Section::generic(1e-4, 1e-8, 1e-8, 3e-8).unwrap_err());
    assert!(e.contains("exceeds the polar moment"), "{e}");
    // An area given in mm² with I in m⁴.
    let e = msg(Section::generic(100.0, 1e-8, 1e-8, 1e-8).unwrap_err());
    assert!(e.contains("check the units"), "{e}");
    assert!(Section::generic(1e-4, 1e-8, 1e-8, 1.5e-8).is_ok());
    let e = msg(Material::new(70e9, 0.5, 2700.0).unwrap_err());
    assert!(e.contains("Poisson"), "{e}");
    let e = msg(Material::named("steel").unwrap_err());
    assert!(e.contains("al7075-t6"), "{e}");
}

#[test]
fn al7075_t6_is_built_in() {
    let m = Material::named("al7075-t6").unwrap();
    assert_eq!((m.e, m.nu, m.rho), (71.7e9, 0.33, 2810.0));
    // G = E / 2(1 + ν)
    assert!((m.shear_modulus() - 71.7e9 / 2.66).abs() < 1.0);
}
