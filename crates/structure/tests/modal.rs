//! Natural frequencies against Euler–Bernoulli closed forms and the convergence order of the
//! consistent-mass element.

use nalgebra::Vector3;
use screwkit_structure::{
    BeamTheory, Element, Material, ModalOptions, Model, NodeId, Section, modal,
};
use std::f64::consts::PI;

fn al() -> Material {
    Material::named("al7075-t6").unwrap()
}

fn el(s: Section) -> Element {
    Element {
        nodes: [NodeId(0), NodeId(0)],
        section: s,
        material: al(),
        theory: BeamTheory::EulerBernoulli,
        reference: None,
    }
}

/// A simply supported beam along x of `n` elements, bending in x–y only (uz held at every
/// node), torsion held at the left end, axial held at the left end.
fn simply_supported(l: f64, n: usize, s: Section) -> Model {
    let mut m = Model::new();
    let a = m.add_node(Vector3::zeros());
    let b = m.add_node(Vector3::new(l, 0.0, 0.0));
    let nodes = m.add_member(a, b, n, &el(s)).unwrap();
    for nd in &nodes {
        m.support(*nd, [false, false, true, false, false, false])
            .unwrap();
    }
    m.support(a, [true, true, false, true, false, false])
        .unwrap();
    m.support(b, [false, true, false, false, false, false])
        .unwrap();
    m
}

/// ωn = (nπ/L)² √(EI/ρA), the Euler–Bernoulli simply supported beam (e.g. Blevins, *Formulas
/// for Natural Frequency and Mode Shape*, Table 8-1), in Hz.
fn ss_exact(l: f64, k: usize, s: &Section) -> f64 {
    let m = al();
    (k as f64 * PI / l).powi(2) * (m.e * s.iz() / (m.rho * s.area())).sqrt() / (2.0 * PI)
}

#[test]
fn simply_supported_beam_frequencies() {
    // Slender (L/r = 4000): rotary inertia, which the element includes and the closed form
    // does not, lowers ωn by ½(nπr/L)² ≤ 3e-6 for n ≤ 3. With 40 elements the discretisation
    // error of mode 3 is ≈ (3π/40)⁴/1440 ≈ 2e-6; measured −3e-7, −8e-7, −6e-7. Tolerance 5e-6.
    let (l, s) = (10.0, Section::solid(0.010).unwrap());
    let m = simply_supported(l, 40, s);
    let opts = ModalOptions {
        modes: 4,
        ..Default::default()
    };
    let sol = modal(&m, &opts).unwrap();
    for k in 1..=3 {
        let f = sol.modes[k - 1].frequency;
        let exact = ss_exact(l, k, &s);
        eprintln!(
            "mode {k}: {f} Hz, closed form {exact} Hz, relative error {:.2e}",
            (f - exact) / exact
        );
        assert!((f - exact).abs() / exact < 5e-6, "mode {k}: {f} vs {exact}");
        assert!(
            sol.modes[k - 1].residual < 1e-8,
            "residual {}",
            sol.modes[k - 1].residual
        );
    }
    assert!(sol.iterations > 1 && sol.iterations < opts.max_iterations);
    // The first mode shape is sin(πx/L): compare node deflections up to scale.
    let shape = &sol.modes[0].shape;
    // Nodes 0 and 1 are the ends, node i + 1 the interior one at x = i·h.
    let mid = shape[20 + 1][1];
    for i in 1..40 {
        let x = i as f64 * l / 40.0;
        let expected = mid * (PI * x / l).sin();
        assert!(
            (shape[i + 1][1] - expected).abs() < 1e-4 * mid.abs(),
            "node {i}"
        );
    }
}

#[test]
fn modes_are_mass_normalised() {
    // φᵀ M φ = 1 means ½ ω² φᵀMφ = ½ φᵀKφ = ω²/2: check through the mode's Rayleigh
    // quotient — the strain energy of the mode computed from the element stiffnesses alone.
    let (l, s) = (2.0, Section::tube(0.03, 0.002).unwrap());
    let m = simply_supported(l, 10, s);
    let sol = modal(&m, &ModalOptions::default()).unwrap();
    for mode in &sol.modes {
        let mut energy = 0.0;
        for (i, e) in m.elements.iter().enumerate() {
            let f = m.frame(screwkit_structure::ElementId(i)).unwrap();
            let u =
                nalgebra::SVector::<f64, 12>::from_fn(|k, _| mode.shape[e.nodes[k / 6].0][k % 6]);
            energy += (u.transpose() * f.global_stiffness() * u)[0];
        }
        assert!(
            (energy - mode.eigenvalue).abs() < 1e-8 * mode.eigenvalue,
            "{energy} vs {}",
            mode.eigenvalue
        );
    }
}

#[test]
fn first_frequency_converges_at_fourth_order() {
    // Cubic Hermite elements with consistent mass: the eigenvalue error falls like h⁴
    // (Strang & Fix, *An Analysis of the FEM*, §6.3: error h^{2(k+1−m)} with k = 3, m = 2).
    // Observed order from three meshes without the exact value (which would have to include
    // rotary inertia): p = log2((f4 − f8)/(f8 − f16)). Band [3.8, 4.2].
    let (l, s) = (3.0, Section::solid(0.02).unwrap());
    let f: Vec<f64> = [4, 8, 16]
        .iter()
        .map(|&n| {
            let m = simply_supported(l, n, s);
            let opts = ModalOptions {
                modes: 1,
                tolerance: 1e-13,
                ..Default::default()
            };
            modal(&m, &opts).unwrap().modes[0].frequency
        })
        .collect();
    let p = ((f[0] - f[1]) / (f[1] - f[2])).log2();
    eprintln!("first frequency with 4, 8, 16 elements: {f:?}; observed order {p:.3}");
    assert!(
        (3.8..=4.2).contains(&p),
        "observed order {p}, frequencies {f:?}"
    );
    // Consistent mass overestimates (Rayleigh–Ritz bound): the sequence falls to the limit.
    assert!(f[0] > f[1] && f[1] > f[2]);
    // And against Euler–Bernoulli: the coarsest error is ≈ (π/4)⁴/1440 ≈ 2.6e-4.
    let exact = ss_exact(l, 1, &s);
    let e4 = (f[0] - exact) / exact;
    eprintln!("relative error with 4 elements {e4:.3e}");
    assert!(e4 > 1e-4 && e4 < 5e-4, "error with 4 elements {e4}");
}

#[test]
fn a_free_beam_has_six_rigid_modes_then_its_first_flexural_one() {
    // A negative shift admits a free structure: six zero frequencies, then the free-free
    // beam's first bending pair at ω = (4.7300/L)² √(EI/ρA) (Blevins Table 8-1, β1L = 4.73004),
    // two of them for a circular section (bending in both planes).
    let (l, s) = (4.0, Section::solid(0.01).unwrap());
    let mut m = Model::new();
    let a = m.add_node(Vector3::zeros());
    let b = m.add_node(Vector3::new(0.0, l, 0.0));
    m.add_member(a, b, 30, &el(s)).unwrap();
    let opts = ModalOptions {
        modes: 8,
        shift: -1.0,
        ..Default::default()
    };
    let sol = modal(&m, &opts).unwrap();
    let mat = al();
    let exact = (4.73004 / l).powi(2) * (mat.e * s.iy() / (mat.rho * s.area())).sqrt() / (2.0 * PI);
    for mode in &sol.modes[..6] {
        assert!(
            mode.frequency < 1e-5 * exact,
            "rigid mode at {} Hz",
            mode.frequency
        );
    }
    for mode in &sol.modes[6..8] {
        assert!(
            (mode.frequency - exact).abs() / exact < 1e-4,
            "{} vs {exact}",
            mode.frequency
        );
    }
}

#[test]
fn timoshenko_simply_supported_beam_frequencies() {
    // A stubby beam (L/d = 10): shear and rotary inertia lower the frequencies by 1–5 %.
    // For a simply supported Timoshenko beam w = W sin kx, ψ = Ψ cos kx (k = nπ/L) satisfy the
    // end conditions exactly, and the equations ρA ẅ = κGA(w'' − ψ'), ρI ψ̈ = EIψ'' + κGA(w' − ψ)
    // give det[[κGAk² − ρAω², −κGAk], [−κGAk, EIk² + κGA − ρIω²]] = 0, a quadratic in ω²
    // whose lower root is the flexural frequency (Timoshenko 1921; Han, Benaroya & Wei 1999,
    // J. Sound Vib. 225, 935, §6).
    // The element's static shape functions are not the dynamic ones, and with Φ ∝ 1/h² its
    // frequencies converge at second order here (measured errors of mode 1 with 20/40/80
    // elements: 1.9e-5, 4.6e-6, 1.2e-6; mode 2: 2.8e-4, 6.9e-5, 1.7e-5): order band [1.8, 2.2],
    // 80-element errors below 3e-5.
    let (l, d) = (1.0, 0.1);
    let s = Section::solid(d).unwrap();
    let mat = al();
    let (ei, ga) = (
        mat.e * s.iz(),
        s.shear_coefficient(mat.nu).unwrap() * mat.shear_modulus() * s.area(),
    );
    let (ra, ri) = (mat.rho * s.area(), mat.rho * s.iz());
    let exact: Vec<f64> = (1..=2)
        .map(|n| {
            let k = n as f64 * PI / l;
            // (ga k² − ra x)(ei k² + ga − ri x) − (ga k)² = 0 with x = ω²
            let qa = ra * ri;
            let qb = -(ga * k * k * ri + ra * (ei * k * k + ga));
            let qc = ga * k * k * (ei * k * k + ga) - (ga * k).powi(2);
            let x = (-qb - (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa);
            x.sqrt() / (2.0 * PI)
        })
        .collect();
    for (n, f) in exact.iter().enumerate() {
        assert!(
            *f < 0.99 * ss_exact(l, n + 1, &s),
            "shear and rotary inertia matter here"
        );
    }
    let mut errors = Vec::new();
    for nel in [20usize, 40, 80] {
        let mut m = simply_supported(l, nel, s);
        for e in m.elements.iter_mut() {
            e.theory = BeamTheory::Timoshenko;
        }
        let sol = modal(
            &m,
            &ModalOptions {
                modes: 4,
                ..Default::default()
            },
        )
        .unwrap();
        // Bending modes move uy; the torsion mode (774 Hz) between them does not.
        let bending: Vec<f64> = sol
            .modes
            .iter()
            .filter(|md| md.shape.iter().any(|u| u[1].abs() > 1e-6))
            .map(|md| md.frequency)
            .collect();
        let err: Vec<f64> = (0..2).map(|i| (bending[i] - exact[i]) / exact[i]).collect();
        eprintln!(
            "Timoshenko, {nel} elements: bending {:?} Hz vs {exact:?}: errors {:.2e} {:.2e}",
            &bending[..2],
            err[0],
            err[1]
        );
        errors.push(err);
    }
    let order = (errors[1][0] / errors[2][0]).log2();
    eprintln!("observed order of mode 1: {order:.3}");
    assert!((1.8..=2.2).contains(&order), "order {order}");
    assert!(errors[2].iter().all(|e| e.abs() < 3e-5), "{:?}", errors[2]);
}
