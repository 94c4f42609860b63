//! The TSDAM deployment dynamics checked against what must hold whatever the numbers: the
//! inertial torque of one profile scales as 1/T² between strokes, gravity adds a torque that
//! does not depend on the stroke and is dV/dq of the potential (differenced over separately
//! solved configurations), the drive's work is the energy gained, the mount carries the weight
//! at rest, and the ring's mass is that of the paper's bar lengths (eqs. 1–4) as tubes.
//!
//! The compliant hinge forces (from the stiffness of the ring's bars) against what holds
//! whatever the split: every bar's balance with its Newton–Euler wrench, the mount's
//! determinate resultant, no work on the released freedoms, the drive's torque on the input;
//! and against what the split must depend on: stiffness ratios (not the modulus), a bar's
//! section, and, in space, 1/T² at equal fractions. The report's sampling of the hinge forces
//! is checked against every sample.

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

// ---- compliant hinge forces: the ring's wrenches from the stiffness of its [structure] ----

use nalgebra::Vector3;
use screwkit_graph::{Mechanism, Source, Topology};
use screwkit_kinematics::MotionState;
use screwkit_kinematics::dynamics::{DriveState, Reactions};
use screwkit_structure::reactions::{
    CompliantReactions, compliant_reactions, compliant_reactions_of_cases,
};

/// The study's ring with `extra` lines appended to its `[structure]` table (a material, a
/// section), held by the study's mount.
fn ring_with(extra: &str) -> Mechanism {
    let sp = spec();
    let text = format!(
        "{}\n[structure]\n{extra}\n",
        screwkit_deployable::deployment::RING_GRAPH
    );
    let ov = screwkit_graph::ParamOverride::parse(&format!("units={}", sp.units)).unwrap();
    let mut m = screwkit_graph::load(&Source::new("ring+structure.toml", &text), &[ov])
        .unwrap_or_else(|e| panic!("{e:?}"));
    m.ground = m.body_index(&sp.mount).unwrap();
    m
}

/// Samples of the 10 s stroke at 40 steps (the lock excluded), with the study's masses (from
/// the default section: a stiffer or softer `[structure]` below changes the stiffness only).
struct Motion {
    m: Mechanism,
    k: Kinematics,
    space: InverseDynamics,
    ground: InverseDynamics,
    states: Vec<MotionState>,
}

fn motion(duration: f64) -> Motion {
    let sp = spec();
    let m = ring_with_structure(&sp).unwrap();
    let bodies = screwkit_structure::mass::member_mass(&m).unwrap();
    let with = |g: f64| {
        InverseDynamics::with_mass(
            &m,
            MassModel {
                bodies: bodies.clone(),
                gravity: Vector3::new(0.0, 0.0, -g),
            },
        )
        .unwrap()
    };
    let (space, ground) = (with(0.0), with(sp.gravity));
    let mut k = Kinematics::new(&m, &Topology::new(&m)).unwrap();
    k.set_inputs(&["O#1".into()]).unwrap();
    let traj = Trajectory::new(
        &k,
        TrajectorySpec {
            input: "O#1".into(),
            from: joint_from_scissor(sp.from_scissor_deg),
            to: joint_from_scissor(sp.to_scissor_deg),
            duration,
            steps: sp.steps,
            profile: Profile::Quintic,
        },
    )
    .unwrap();
    let states = (traj.samples().take(sp.steps))
        .map(|s| s.unwrap().state)
        .collect();
    Motion {
        m,
        k,
        space,
        ground,
        states,
    }
}

/// Σ |f| L + |m| of the bodies' wrenches (about the origin): the scale of the balance.
fn load_scale(k: &Kinematics, d: &DriveState) -> f64 {
    let l = k.model.length_scale;
    d.wrenches.iter().map(|w| w.f.norm() * l + w.m.norm()).sum()
}

/// The largest miss of a body's balance, relative to [`load_scale`]: Σ of its hinges' wrenches
/// (on the second body, moments carried to the origin) against the wrench it needs from
/// Newton–Euler ([`DriveState::wrenches`], inertia and weight, which the frame solve never
/// sees as such).
fn balance_miss(m: &Mechanism, k: &Kinematics, d: &DriveState, c: &CompliantReactions) -> f64 {
    let l = k.model.length_scale;
    let mut worst = 0.0f64;
    for b in m.body_ids().filter(|&b| b != m.ground) {
        let (mut f, mut mo) = (Vector3::zeros(), Vector3::zeros());
        for (j, joint) in m.joints.iter().enumerate() {
            let sign = match joint.bodies {
                [_, x] if x == b => 1.0,
                [x, _] if x == b => -1.0,
                _ => continue,
            };
            let r = &c.joints[j];
            f += r.force * sign;
            mo += (r.moment + r.point.cross(&r.force)) * sign;
        }
        let w = &d.wrenches[b];
        worst = worst.max((f - w.f).norm() * l + (mo - w.m).norm());
    }
    worst / load_scale(k, d)
}

/// The largest difference of two sets of hinge wrenches, relative to the largest |f| L + |m|.
fn split_difference(k: &Kinematics, a: &CompliantReactions, b: &CompliantReactions) -> f64 {
    let l = k.model.length_scale;
    let size = |c: &CompliantReactions| {
        (c.joints.iter())
            .map(|j| j.force.norm() * l + j.moment.norm())
            .fold(0.0, f64::max)
    };
    let diff = (a.joints.iter().zip(&b.joints))
        .map(|(x, y)| (x.force - y.force).norm() * l + (x.moment - y.moment).norm())
        .fold(0.0, f64::max);
    diff / size(a).max(size(b))
}

fn cases_at(
    mo: &Motion,
    m: &Mechanism,
    i: usize,
) -> (Vec<DriveState>, Reactions, Vec<CompliantReactions>) {
    let s = &mo.states[i];
    let drives = vec![
        mo.space.at(&mo.k, s).unwrap(),
        mo.ground.at(&mo.k, s).unwrap(),
    ];
    let refs: Vec<&DriveState> = drives.iter().collect();
    let rigid = mo.ground.reactions_of_cases(&mo.k, s, &refs).unwrap();
    let c = compliant_reactions_of_cases(m, &mo.k, &mo.ground, s, &refs, &rigid[0]).unwrap();
    (drives, rigid.into_iter().next().unwrap(), c)
}

/// The static solve leaves ‖f − K u‖/‖f‖ up to 3e-7 on the ring (its stiffness's smallest
/// relative eigenvalue is ~2e-10: 6.6 m bars and rigid hubs); the balance read from the
/// element forces inherits that. Measured: 2e-8 of the load at worst (near the lock).
const BALANCE_TOL: f64 = 1e-6;

#[test]
fn compliant_hinge_forces_balance_every_bar_and_the_mount_along_the_deployment() {
    let mo = motion(10.0);
    for i in [1usize, 12, 25, 39] {
        let (drives, rigid, c) = cases_at(&mo, &mo.m, i);
        for (case, (d, ci)) in ["space", "1 g"].iter().zip(drives.iter().zip(&c)) {
            let miss = balance_miss(&mo.m, &mo.k, d, ci);
            assert!(
                miss <= BALANCE_TOL,
                "sample {i}, {case}: off balance {miss:e}"
            );
            assert!(
                ci.release_residual <= BALANCE_TOL,
                "{:e}",
                ci.release_residual
            );
            // The mount's resultant is determinate: Σ of every moving bar's wrench (Newton–
            // Euler), whatever splits it among the hub's four hinges.
            let need: Vector3<f64> = (d.wrenches.iter().enumerate())
                .filter(|(b, _)| *b != mo.m.ground.index())
                .map(|(_, w)| w.f)
                .sum();
            let mut held = Vector3::zeros();
            for (j, joint) in mo.m.joints.iter().enumerate() {
                if joint.bodies[0] == mo.m.ground {
                    held += ci.joints[j].force;
                } else if joint.bodies[1] == mo.m.ground {
                    held -= ci.joints[j].force;
                }
            }
            let scale = d.wrenches.iter().map(|w| w.f.norm()).sum::<f64>();
            assert!(
                (held - need).norm() <= BALANCE_TOL * scale,
                "sample {i}, {case}: mount {held:?} against Σ W_b {need:?}"
            );
            // The drive's hinge works on the input with the drive torque, no other hinge on its
            // own freedom.
            let poses: Vec<_> = mo.states[i].bodies.iter().map(|b| b.pose).collect();
            let screws = screwkit_kinematics::model::world_screws(
                &mo.k.model,
                &mo.k.geometry,
                &poses,
                &mo.states[i].q,
            );
            for (f, fr) in mo.k.model.freedoms.iter().enumerate() {
                let r = &ci.joints[fr.joint];
                let p = screws[f].v.dot(&r.force)
                    + screws[f].w.dot(&(r.moment + r.point.cross(&r.force)));
                let want = if mo.k.inputs[0].index() == f {
                    d.tau[0]
                } else {
                    0.0
                };
                assert!(
                    (p - want).abs() <= BALANCE_TOL * load_scale(&mo.k, d),
                    "sample {i}, {case}: {} works {p} (want {want})",
                    fr.label
                );
            }
        }
        // Where the rigid-body equations leave the split open, the stiffness chooses another
        // one than the minimum norm: measured 0.79 to 1.02 of the largest hinge wrench apart.
        let mut as_compliant = c[1].clone();
        for (cj, rj) in as_compliant.joints.iter_mut().zip(&rigid.joints) {
            (cj.force, cj.moment) = (rj.force, rj.moment);
        }
        let apart = split_difference(&mo.k, &c[1], &as_compliant);
        assert!(
            apart > 1e-2,
            "sample {i}: compliant = minimum norm to {apart:e}"
        );
    }
}

#[test]
fn one_factorisation_for_several_cases_gives_each_case_alone() {
    let mo = motion(10.0);
    let (drives, rigid, c) = cases_at(&mo, &mo.m, 25);
    for (d, ci) in drives.iter().zip(&c) {
        let alone =
            compliant_reactions(&mo.m, &mo.k, &mo.ground, &mo.states[25], d, &rigid).unwrap();
        let diff = split_difference(&mo.k, ci, &alone);
        assert!(diff <= 1e-12, "{diff:e}");
    }
}

#[test]
fn the_compliant_split_follows_stiffness_ratios_not_the_modulus() {
    // Doubling E (ν kept, so G doubles too) halves every displacement and leaves every
    // stiffness ratio, so every hinge wrench: the split depends on ratios only. A stiffer bar
    // (one scissor bar of unit 7, the far side of the ring from the mount, made a 60 mm solid
    // rod) draws load to itself and changes the split; both stay balanced. The masses are the
    // study's in all three (only the stiffness changes).
    let mo = motion(10.0);
    let stiff = ring_with("material = { E = 143.4e9, nu = 0.33, rho = 2810 }");
    let rod = ring_with(
        "[[structure.section]]\nbodies = [\"L1#7\"]\nsection = { solid = { diameter = \"60 mm\" } }",
    );
    for i in [12usize, 30] {
        let (drives, _, base) = cases_at(&mo, &mo.m, i);
        let (_, _, doubled) = cases_at(&mo, &stiff, i);
        let (_, _, rodded) = cases_at(&mo, &rod, i);
        for c in 0..2 {
            // The two solves' roundoff, at the stiffness's conditioning: measured 7e-8.
            let same = split_difference(&mo.k, &base[c], &doubled[c]);
            assert!(
                same <= 1e-6,
                "sample {i}, case {c}: 2E moves the split by {same:e}"
            );
            let moved = split_difference(&mo.k, &base[c], &rodded[c]);
            assert!(
                moved >= 1e-3,
                "sample {i}, case {c}: a rod moves it by {moved:e}"
            );
            let miss = balance_miss(&rod, &mo.k, &drives[c], &rodded[c]);
            assert!(miss <= BALANCE_TOL, "{miss:e}");
        }
    }
}

/// Each stroke's compliant wrenches are their own static solves, to the solve's residual (up
/// to 3e-7 of the load on the ring): measured 3e-8 of the peak between the 2 s and 53 s strokes.
const SCALING_TOL: f64 = 1e-6;

#[test]
fn in_space_the_compliant_hinge_forces_scale_as_the_inverse_square_of_the_stroke() {
    // Inertial wrenches ∝ 1/T² at equal fractions, the stiffness the same (the configuration
    // is): every compliant hinge force scales so, sample by sample and peak by peak. In 1 g
    // the weight's share does not scale.
    let d = study();
    let base = &d.strokes[0];
    let peak = base
        .space
        .largest_compliant_force
        .iter()
        .fold(0.0, |a: f64, &b| a.max(b));
    assert!(peak > 1.0, "{peak}");
    for s in &d.strokes[1..] {
        let r = (s.duration / base.duration).powi(2);
        assert_eq!(s.reaction_samples, base.reaction_samples);
        for (a, b) in s
            .space
            .largest_compliant_force
            .iter()
            .zip(&base.space.largest_compliant_force)
        {
            assert!(
                (a * r - b).abs() <= SCALING_TOL * peak,
                "{} s: {a}·r = {} vs {b}, relative {:e}",
                s.duration,
                a * r,
                (a * r - b).abs() / peak
            );
        }
        for (h, hb) in s
            .space
            .compliant_hinges
            .iter()
            .zip(&base.space.compliant_hinges)
        {
            assert!(
                (h.force * r - hb.force).abs() <= SCALING_TOL * peak,
                "{}",
                h.joint
            );
        }
        let (g, gb) = (
            &s.ground.largest_compliant_force,
            &base.ground.largest_compliant_force,
        );
        let differs = g
            .iter()
            .zip(gb)
            .any(|(a, b)| (a * r - b).abs() > 1e-3 * b.abs());
        assert!(differs, "{} s: the 1 g forces scale too", s.duration);
    }
    assert!(d.compliant.residual < 1e-6 && d.compliant.release_residual < 1e-6);
}

#[test]
fn the_reports_sampling_catches_the_peak_hinge_forces_of_every_sample() {
    // The report's study (100 steps) with hinge forces at every sample; the report's own
    // sampling (every `reaction_every`-th and the last) is a subset of these, with the same
    // numbers (the same configurations, solved the same way). Its peaks may only be lower;
    // this bounds by how much, for both methods, every stroke and both cases.
    let report = DynamicsSpec::default();
    let dense = deployment_dynamics(&DynamicsSpec {
        reaction_every: 1,
        ..report.clone()
    })
    .unwrap();
    let n = dense.strokes[0].times.len();
    let mut coarse: Vec<usize> = (0..n).step_by(report.reaction_every).collect();
    if coarse.last() != Some(&(n - 1)) {
        coarse.push(n - 1);
    }
    let max_over = |v: &[f64], ix: &[usize]| ix.iter().map(|&i| v[i]).fold(0.0, f64::max);
    let all: Vec<usize> = (0..n).collect();
    for s in &dense.strokes {
        for (name, c) in [("space", &s.space), ("1 g", &s.ground)] {
            for (method, v) in [
                ("minimum-norm", &c.largest_force),
                ("compliant", &c.largest_compliant_force),
            ] {
                let (sampled, every) = (max_over(v, &coarse), max_over(v, &all));
                // Measured: every peak but one is at a sample the report keeps (the space ones
                // at sample 15, early in the acceleration; the 1 g ones of the slower strokes
                // at the last solved sample); the 53 s 1 g minimum-norm one is at sample 97,
                // 0.07 % above the report's.
                assert!(
                    sampled >= 0.98 * every,
                    "{} s, {name}, {method}: sampled peak {sampled} N, every sample {every} N",
                    s.duration
                );
            }
        }
    }
}
