//! The TSDAM deployment dynamics checked against what must hold whatever the numbers: the
//! inertial torque of one profile scales as 1/T² between strokes, gravity adds a torque that
//! does not depend on the stroke and is dV/dq of the potential (differenced over separately
//! solved configurations), the drive's work is the energy gained, the mount carries the weight
//! at rest, and the ring's mass is that of the paper's bar lengths (eqs. 1–4) as tubes.

use screwkit_deployable::deployment::joint_from_scissor;
use screwkit_deployable::dynamics::{
    DeploymentDynamics, DynamicsSpec, deployment_dynamics, ring_with_structure,
};
use screwkit_kinematics::trajectory::{Profile, Trajectory, TrajectorySpec};
use screwkit_kinematics::{InverseDynamics, Kinematics, MassModel};
use std::sync::OnceLock;

/// A coarser study than the report's (the identities hold at any sampling).
fn spec() -> DynamicsSpec {
    DynamicsSpec {
        steps: 40,
        reaction_every: 20,
        ..DynamicsSpec::default()
    }
}

fn study() -> &'static DeploymentDynamics {
    static S: OnceLock<DeploymentDynamics> = OnceLock::new();
    S.get_or_init(|| deployment_dynamics(&spec()).unwrap_or_else(|e| panic!("{e}")))
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |a, b| a.max(b.abs()))
}

#[test]
fn in_space_the_torque_and_kinetic_energy_scale_as_the_inverse_square_of_the_stroke() {
    // No gravity: τ = M(q) q̈ + (q̇ terms), both ∝ 1/T² at equal fractions of one profile.
    let d = study();
    let base = &d.strokes[0];
    let t0 = base.duration;
    let scale = max_abs(&base.space.tau);
    assert!(scale > 1.0, "the 53 s stroke needs a torque: {scale}");
    for s in &d.strokes[1..] {
        assert_eq!(s.times.len(), base.times.len());
        let r = (s.duration / t0).powi(2);
        for k in 0..s.times.len() {
            assert!((s.fraction[k] - base.fraction[k]).abs() < 1e-12);
            let (a, b) = (s.space.tau[k] * r, base.space.tau[k]);
            assert!(
                (a - b).abs() <= 1e-9 * scale,
                "{} s stroke, sample {k}: τ·(T/53 s)² = {a}, 53 s: {b}",
                s.duration
            );
            let (a, b) = (s.space.kinetic[k] * r, base.space.kinetic[k]);
            assert!((a - b).abs() <= 1e-9 * max_abs(&base.space.kinetic));
        }
    }
}

#[test]
fn gravity_adds_a_stroke_independent_torque_that_is_dv_dq() {
    let d = study();
    let diff = |s: usize| -> Vec<f64> {
        let st = &d.strokes[s];
        (st.ground.tau.iter().zip(&st.space.tau))
            .map(|(g, s)| g - s)
            .collect()
    };
    let base = diff(0);
    let scale = max_abs(&base);
    for s in 1..d.strokes.len() {
        for (k, (a, b)) in diff(s).iter().zip(&base).enumerate() {
            assert!(
                (a - b).abs() <= 1e-8 * scale,
                "{} s stroke, sample {k}: 1 g − space = {a}, 53 s: {b}",
                d.strokes[s].duration
            );
        }
    }

    // dV/dq by central differences of the potential over configurations solved on their own
    // (the potential is −Σ m g·c, the torque a virtual-power sum: two routes).
    let sp = spec();
    let m = ring_with_structure(&sp).unwrap();
    let mass = MassModel {
        bodies: screwkit_structure::mass::member_mass(&m).unwrap(),
        gravity: nalgebra::Vector3::new(0.0, 0.0, -sp.gravity),
    };
    let inv = InverseDynamics::with_mass(&m, mass).unwrap();
    let mut k = Kinematics::new(&m, &screwkit_graph::Topology::new(&m)).unwrap();
    k.set_inputs(&["O#1".into()]).unwrap();
    let stroke = &d.strokes[0];
    let traj = Trajectory::new(
        &k,
        TrajectorySpec {
            input: "O#1".into(),
            from: joint_from_scissor(sp.from_scissor_deg),
            to: joint_from_scissor(sp.to_scissor_deg),
            duration: stroke.duration,
            steps: sp.steps,
            profile: Profile::Quintic,
        },
    )
    .unwrap();
    let kt = traj.kinematics();
    let input = kt.inputs[0];
    let samples: Vec<_> = traj.samples().take(sp.steps).map(|s| s.unwrap()).collect();
    for i in [4usize, 12, 20, 28, 36] {
        let tau = stroke.fraction[i];
        // O(h²) differences: measured 2e-8 of the torque scale.
        let h = 1e-4;
        let side = |dt: f64| {
            let s = traj
                .solve_at_fraction(tau + dt, &samples[i].state.q)
                .unwrap();
            let v = inv.at(kt, &s.state).unwrap().potential;
            (s.state.q[input], v)
        };
        let ((qm, vm), (qp, vp)) = (side(-h), side(h));
        let dvdq = (vp - vm) / (qp - qm);
        assert!(
            (dvdq - base[i]).abs() <= 1e-6 * scale,
            "sample {i}: dV/dq = {dvdq}, τ(1 g) − τ(space) = {}",
            base[i]
        );
    }
}

#[test]
fn the_drive_work_is_the_energy_gained() {
    // ∫ τ q̇ dt (trapezoid, O(Δt²)) against ΔT + ΔV from the states; the tolerance is the
    // trapezoid's at 40 steps (measured 3e-5 to 7e-5 of the energy scale).
    let d = study();
    for s in &d.strokes {
        for (name, c) in [("space", &s.space), ("1 g", &s.ground)] {
            let n = c.work.len() - 1;
            let gained = c.kinetic[n] + c.potential[n] - c.kinetic[0] - c.potential[0];
            let size = max_abs(&c.kinetic).max(max_abs(&c.potential)) + max_abs(&c.work);
            assert!(
                (c.work[n] - gained).abs() <= 5e-4 * size,
                "{} s, {name}: work {} against ΔT + ΔV = {gained}",
                s.duration,
                c.work[n]
            );
        }
        // Rest at t = 0: no kinetic energy, and in space no work before the first sample.
        assert_eq!(s.space.kinetic[0], 0.0);
    }
}

#[test]
fn the_mount_carries_the_weight_at_rest_and_the_axis_stays_vertical() {
    let d = study();
    // The paper's bar lengths (eqs. 1–4): L1 = L2 = h/sin 50°, L3…L6 = (h/2) tan 40°,
    // L7…L10 = L1/2, L11…L14 = L7/2, 14 bars per unit, as 40 × 2 mm tubes of 2810 kg/m³.
    let h = 5.09f64;
    let l1 = h / 50f64.to_radians().sin();
    let l3 = h / 2.0 * 40f64.to_radians().tan();
    let per_unit = 2.0 * l1 + 4.0 * l3 + 4.0 * (l1 / 2.0) + 4.0 * (l1 / 4.0);
    let area = std::f64::consts::PI / 4.0 * (0.040f64.powi(2) - 0.036f64.powi(2));
    let mass = 2810.0 * area * per_unit * d.spec.units as f64;
    assert!(
        (d.total_mass - mass).abs() <= 1e-9 * mass,
        "member masses {} kg, the paper's bars {mass} kg",
        d.total_mass
    );
    let weight = mass * d.spec.gravity;
    for s in &d.strokes {
        // The quintic starts at rest (q̇ = q̈ = 0): the mount holds the weight and nothing else.
        let f = s.ground.mount_force[0];
        assert!(
            f[0].abs() + f[1].abs() + (f[2] - weight).abs() <= 1e-9 * weight,
            "{f:?} against {weight} N up"
        );
        assert!(s.space.mount_force[0].iter().all(|x| x.abs() <= 1e-9));
    }
    assert!(d.axis_tilt < 1e-9, "axis tilt {} rad", d.axis_tilt);
    assert!(d.configuration_spread <= 1e-9);
    assert!(d.self_stress_min > 0, "the ring is overconstrained");
}
