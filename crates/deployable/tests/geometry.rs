//! Table 1, eqs. 1–6 and Table 2 against independent truths: hand arithmetic of eqs. 1–4,
//! plane trigonometry of the ring, and the ring file solved by the kinematics engine.

use screwkit_deployable::geometry::{
    Scaling, TABLE1_PRINTED, deployed_phi, measure_closed_form, measure_points, paper_equations,
    ring_file_at, solve_ring, stowed_phi, table2_column, table2_formula, table2_formulas,
};
use std::f64::consts::PI;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn table1_from_eqs_1_to_4_by_hand() {
    // sin 50° = 0.766044443118978, tan 40° = 0.839099631177280 (tables).
    let l1 = 5.09 / 0.766_044_443_118_978; // 6.644523...
    let l3 = 2.545 * 0.839_099_631_177_280; // 2.135509...
    let e = paper_equations();
    assert!(close(l1, 6.644_523_1, 1e-7), "{l1}");
    assert!(close(l3, 2.135_508_6, 1e-7), "{l3}");
    for (i, want) in [l1, l1, l3, l3, l3, l3].iter().enumerate() {
        assert!(close(e.links[i], *want, 1e-12), "L{}", i + 1);
    }
    for i in 6..10 {
        assert!(close(e.links[i], l1 / 2.0, 1e-12));
    }
    for i in 10..14 {
        assert!(close(e.links[i], l1 / 4.0, 1e-12));
    }
    // Table 1 rounds every length to 1 cm correctly.
    for (got, printed) in e.links.iter().zip(TABLE1_PRINTED) {
        assert!(close(*got, printed, 0.005), "{got} vs {printed}");
    }
    // Eqs. 3–4 print 3.323 and 1.662: halvings of the rounded 6.645 and 3.323, not of L1.
    assert!(close(e.eq3_l7, 3.3223, 1e-4) && !close(e.eq3_l7, 3.323, 0.0005));
    assert!(close(e.eq3_l7_from_rounded, 3.3225, 1e-12));
    assert!(close(e.eq4_l11, 1.6611, 1e-4) && !close(e.eq4_l11, 1.662, 0.0005));
    // Eq. 5 with the paper's W = 5.09, L = 3.32: cos θ = 5.09²/(2·3.32²) − 1 = 0.175265...
    let cos_theta = 5.09f64.powi(2) / (2.0 * 3.32f64.powi(2)) - 1.0;
    assert!(close(
        e.eq5_theta1_deg_rounded,
        cos_theta.acos().to_degrees(),
        1e-12
    ));
    assert!(close(e.eq5_theta1_deg_rounded, 79.906, 0.001));
    assert!(close(e.eq5_theta1_deg_exact, 80.0, 1e-9));
    assert!(close(e.eq5_w, 5.09, 1e-12));
    // Eq. 6 at 12.54°: the stowed chord-end height 2a cos 6.27°.
    assert!(close(
        e.eq6_h,
        2.0 * e.eq3_l7 * 6.27f64.to_radians().cos(),
        1e-12
    ));
}

#[test]
fn closed_form_ring_by_plane_trigonometry() {
    // N-gon of side W = 3a sin φ: across the vertices W/sin(π/N).
    let a = 5.09 / 50f64.to_radians().sin() / 2.0;
    for n in [12usize, 18, 24] {
        for phi in [deployed_phi(), stowed_phi()] {
            let m = measure_closed_form(n, phi).unwrap();
            let w = 3.0 * a * phi.sin();
            let d = w / (PI / n as f64).sin();
            assert!(close(m.stretched_length, w, 1e-12));
            assert!(close(m.hub_diameter, d, 1e-10), "{n}: {}", m.hub_diameter);
            assert!(close(m.bounding_diameter, d, 1e-10), "hubs are outermost");
            assert!(close(m.height_between_chords, 2.0 * a * phi.cos(), 1e-12));
        }
        let dep = measure_closed_form(n, deployed_phi()).unwrap();
        assert!(
            close(dep.overall_height, 5.09, 1e-9),
            "straight chords at the lock"
        );
        assert!(close(dep.bounding_height, 5.09, 1e-9));
    }
    // 12 Table-1 units: 24.75 m across the hubs, not 25.
    let d12 = measure_closed_form(12, deployed_phi())
        .unwrap()
        .hub_diameter;
    assert!(close(d12, 24.753, 0.001), "{d12}");
}

#[test]
fn solved_stowed_ring_matches_closed_form_12_18_24() {
    // The ring file, driven by the kinematics engine from φ = 25° to the stowed 6.27° (the 24-unit
    // ring, 600 freedoms, solves in well under a second with the sparse solver, test profile).
    let dir = screwkit_test_support::graphs_dir();
    let a = 5.09 / 50f64.to_radians().sin() / 2.0;
    for n in [12usize, 18, 24] {
        let solved = solve_ring(&dir, n, stowed_phi()).unwrap();
        assert!(solved.residual < 1e-9, "{n}: residual {}", solved.residual);
        let ours = measure_points(&solved.points, n).unwrap();
        let closed = measure_closed_form(n, stowed_phi()).unwrap();
        assert!(
            ours.max_relative_difference(&closed) < 1e-9,
            "{n}: {ours:?} vs {closed:?}"
        );
        // Plane trigonometry: across the hubs W/sin(π/N), W = 3a sin 6.27°.
        let d = 3.0 * a * stowed_phi().sin() / (PI / n as f64).sin();
        assert!(
            close(ours.hub_diameter, d, 1e-9 * d),
            "{n}: {}",
            ours.hub_diameter
        );
    }
    // The stowed diameter across the hubs, 4.206 m for 12 Table-1 units.
    let twelve = solve_ring(&dir, 12, stowed_phi()).unwrap();
    let d12 = measure_points(&twelve.points, 12).unwrap().hub_diameter;
    assert!(close(d12, 4.206, 0.001), "{d12}");
}

#[test]
fn ring_file_at_the_lock_closes_and_matches_closed_form() {
    // The lock cannot be reached by driving O (a dead centre); the file placed at φ = 40°
    // must still close its loops and agree with the closed form.
    let dir = screwkit_test_support::graphs_dir();
    let (points, residual) = ring_file_at(&dir, 12, deployed_phi()).unwrap();
    assert!(residual < 1e-9, "{residual}");
    let ours = measure_points(&points, 12).unwrap();
    let closed = measure_closed_form(12, deployed_phi()).unwrap();
    assert!(ours.max_relative_difference(&closed) < 1e-9);
}

#[test]
fn aperture_scaling_gives_25m_and_keeps_ratios() {
    for n in [12, 18, 24] {
        let t1 = table2_column(n, Scaling::Table1).unwrap();
        let s = table2_column(n, Scaling::Aperture25).unwrap();
        assert!(close(s.deployed.bounding_diameter, 25.0, 1e-9));
        // Rescaled stretched length = side of the N-gon inscribed in 25 m.
        assert!(close(
            s.deployed.stretched_length,
            25.0 * (PI / n as f64).sin(),
            1e-9
        ));
        assert!(close(
            s.storage_ratio_volume(),
            t1.storage_ratio_volume(),
            1e-9
        ));
        // Stowed over deployed diameter is sin 6.27°/sin 40° for every N.
        let want = 40f64.to_radians().sin() / 6.27f64.to_radians().sin();
        assert!(close(t1.storage_ratio_diameter(), want, 1e-9));
    }
}

#[test]
fn table2_formulas_regenerate_what_they_claim() {
    let f = |q, n| table2_formula(q, n).unwrap();
    for n in [12, 18, 24] {
        assert!(f("stretched_length", n).reproduces);
        assert!(f("storage_ratio_diameter", n).reproduces);
        assert!(f("storage_ratio_volume", n).reproduces);
        assert!(f("storage_ratio_height", n).reproduces);
    }
    assert!(f("deployed_height", 18).reproduces && f("deployed_height", 24).reproduces);
    assert!(f("stowed_height", 18).reproduces && f("stowed_height", 24).reproduces);
    assert!(f("stowed_height", 12).value.is_none());
    assert!(f("stowed_diameter", 12).value.is_none());
    assert!(!f("deployed_volume", 12).reproduces);
    assert_eq!(table2_formulas().len(), 30);
}

#[test]
fn table2_columns_by_plane_trigonometry() {
    // Table 2 (a) both ways from the unit's shape alone: a = L1/2 with L1 = 5.09/sin 50°,
    // L3 = 2.545 tan 40°. Deployed (φ = 40°, chords straight): knee to knee 2a cos 40° = 5.09.
    // Stowed (φ = 6.27°, knees folded outward): B = a cos φ + √(L3² − a² sin² φ) above O, H
    // below. Across the hubs (outermost) W/sin(π/N), W = 3a sin φ; volumes those of the
    // bounding cylinder π (D/2)² h; ratios deployed over stowed.
    let a = 5.09 / 50f64.to_radians().sin() / 2.0;
    let l3 = 2.545 * 40f64.to_radians().tan();
    let (pd, ps) = (40f64.to_radians(), 6.27f64.to_radians());
    let h_dep = 2.0 * a * pd.cos();
    assert!(close(h_dep, 5.09, 1e-12));
    let h_sto = 2.0 * (a * ps.cos() + (l3 * l3 - (a * ps.sin()).powi(2)).sqrt());
    let rel = |got: f64, want: f64| (got - want).abs() <= 1e-12 * want.abs();
    for n in [12usize, 18, 24] {
        let across = |phi: f64| 3.0 * a * phi.sin() / (PI / n as f64).sin();
        let (d_dep, d_sto) = (across(pd), across(ps));
        for scaling in [Scaling::Table1, Scaling::Aperture25] {
            let c = table2_column(n, scaling).unwrap();
            let k = match scaling {
                Scaling::Table1 => 1.0,
                Scaling::Aperture25 => 25.0 / d_dep,
            };
            let what = format!("N = {n}, {scaling}");
            assert!(rel(c.scale, k), "{what}: scale {}", c.scale);
            let volume = |d: f64, h: f64| PI * (k * d / 2.0).powi(2) * k * h;
            for (got, want, q) in [
                (
                    c.deployed.stretched_length,
                    k * 3.0 * a * pd.sin(),
                    "stretched length",
                ),
                (c.deployed.overall_height, k * h_dep, "deployed height"),
                (c.stowed.overall_height, k * h_sto, "stowed height"),
                (
                    c.stowed.height_between_chords,
                    k * 2.0 * a * ps.cos(),
                    "stowed chords",
                ),
                (c.deployed.bounding_diameter, k * d_dep, "deployed diameter"),
                (c.stowed.bounding_diameter, k * d_sto, "stowed diameter"),
                (c.deployed_volume(), volume(d_dep, h_dep), "deployed volume"),
                (c.stowed_volume(), volume(d_sto, h_sto), "stowed volume"),
                (
                    c.storage_ratio_diameter(),
                    d_dep / d_sto,
                    "ratio of diameters",
                ),
                (c.storage_ratio_height(), h_dep / h_sto, "ratio of heights"),
                (
                    c.storage_ratio_height_between_chords(),
                    pd.cos() / ps.cos(),
                    "ratio of chord heights",
                ),
                (
                    c.storage_ratio_volume(),
                    (d_dep / d_sto).powi(2) * h_dep / h_sto,
                    "ratio of volumes",
                ),
            ] {
                assert!(rel(got, want), "{what}: {q} {got} vs {want}");
            }
        }
    }
}
