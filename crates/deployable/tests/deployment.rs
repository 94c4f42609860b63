//! The TSDAM deployment against independent truths: the closed-form lattice
//! (`screwkit_deployable::lattice`, tested against plane trigonometry on its own) evaluated at
//! φ(t) of the drive profile (written out here, not the library's), differentiated exactly in
//! time with num-dual; the ring's placement (apothem r(φ)); the knee's closed form; the ring's
//! symmetry; and the lock, where the exact 80° sample must be refused as singular.

use num_dual::{Dual2_64, DualNum};
use screwkit_deployable::deployment::{
    Deployment, DeploymentSpec, LOCK_BISECTION_DEG, STAT_NODES, adjacent_units, deploy_ring,
    deploy_unit, joint_from_scissor, knee_closed_form, knee_series, node_stats, scissor_from_joint,
};
use screwkit_deployable::stats::{Frame, NODE_STATS_HEADER, Stat, node_stats_csv};
use screwkit_deployable::{Node, TsdamDimensions};

/// Table 3: stowed scissor angle, the lock, and the deployment time.
const STOWED_DEG: f64 = 12.54;
const LOCK_DEG: f64 = 80.0;
const T: f64 = 53.0;

fn spec(steps: usize, profile: &str) -> DeploymentSpec {
    DeploymentSpec {
        steps,
        profile: profile.into(),
        ..DeploymentSpec::default()
    }
}

fn dual_dims() -> TsdamDimensions<Dual2_64> {
    TsdamDimensions::<Dual2_64>::new(
        5.09.into(),
        80f64.to_radians().into(),
        50f64.to_radians().into(),
    )
    .unwrap()
}

/// The profile s(u) of the two drives these tests use, written out from the textbook:
/// the quintic 10u³ − 15u⁴ + 6u⁵ (rest to rest) and the constant rate u.
fn s_of(profile: &str, u: Dual2_64) -> Dual2_64 {
    match profile {
        "quintic" => u.powi(3) * 10.0 - u.powi(4) * 15.0 + u.powi(5) * 6.0,
        "constant" => u,
        other => panic!("no closed form written here for `{other}`"),
    }
}

/// Time of sample `i`: the samples are evenly spaced over the duration.
fn t_of(spec: &DeploymentSpec, i: usize) -> f64 {
    spec.duration * i as f64 / spec.steps as f64
}

/// φ(t) (half the scissor angle, rad) with its exact time derivatives at sample `i`: the
/// scissor angle goes from `from` to `to` along s(t/T) (num-dual in t).
fn phi_of(spec: &DeploymentSpec, i: usize) -> Dual2_64 {
    let d = spec.duration;
    let tau = Dual2_64::new(t_of(spec, i) / d, 1.0 / d, 0.0);
    let s = s_of(&spec.profile, tau);
    let (from, to) = (spec.from_scissor_deg, spec.to_scissor_deg);
    (s * (to - from) + from) * 0.5f64.to_radians()
}

/// How far the drive is from its end at time t, degrees, without cancellation: both profiles
/// are antisymmetric about τ = ½, 1 − s(τ) = s(1 − τ).
fn degrees_short_of_the_end(spec: &DeploymentSpec, t: f64) -> f64 {
    let u = (spec.duration - t) / spec.duration;
    (spec.to_scissor_deg - spec.from_scissor_deg) * s_of(&spec.profile, Dual2_64::from(u)).re
}

fn close(got: f64, want: f64, tol: f64, what: &str) {
    assert!(
        (got - want).abs() <= tol,
        "{what}: got {got:.15e}, want {want:.15e} (|diff| {:.2e} > {tol:.1e})",
        (got - want).abs()
    );
}

/// The closest solvable instant lies this close to the lock, degrees. The bisection brackets
/// the edge of what the position solver accepts to [`LOCK_BISECTION_DEG`]; that edge, where
/// the passive Jacobian's conditioning runs out, is within a few brackets of the dead centre
/// (measured 2.7e-10° for the 12-unit ring, 1.4e-9° for the unit, 1.6e-9° for the unit under a
/// constant rate).
const LOCK_APPROACH_DEG: f64 = 10.0 * LOCK_BISECTION_DEG;

/// What is right at the lock (tsdam-model.md: the chords are straight at φ = 40°, "the fully
/// deployed configuration is singular"): the passive joints' Jacobian loses rank there (the
/// two knee flutters replace the deployment freedom, rank 19 of the unit's 20 passive
/// columns), and the knees' angular acceleration grows without bound (like 1/√(T − t) even
/// under the quintic, see the knee test). So the exact 80° sample has no finite kinematics: it
/// must be refused by the position solve, which names the singular passive Jacobian, not
/// stepped over; every sample before it is kept, and the closest solvable instant is found by
/// bisection, within [`LOCK_APPROACH_DEG`] of the lock.
fn assert_refused_at_the_lock(dep: &Deployment) {
    let spec = &dep.spec;
    assert_eq!(spec.to_scissor_deg, LOCK_DEG);
    let why = dep
        .failure
        .as_deref()
        .expect("the exact lock sample must be refused, not solved through");
    let lock = dep.closest_to_lock.expect("the closest solvable instant");
    assert_eq!(
        dep.times.len(),
        spec.steps,
        "every sample before the lock: {why}"
    );
    let sample = format!(
        "sample {} at t = {:.6} s (scissor {LOCK_DEG:.6}°) cannot be solved",
        spec.steps, spec.duration
    );
    assert!(why.contains(&sample), "{why}");
    // The ring's solve stops as a "singular configuration", the unit's as a "workspace
    // boundary" (the same rank loss, seen as a stall): both name the passive Jacobian.
    let cause = why
        .split_once("cannot be solved: ")
        .map(|(_, c)| c)
        .unwrap();
    assert!(
        cause.starts_with("the position solve stopped at O"),
        "{why}"
    );
    assert!(cause.contains("the passive joints' Jacobian"), "{why}");
    assert!(cause.contains("singular"), "{why}");
    assert_eq!(
        (lock.failed_t, lock.failed_scissor_deg),
        (spec.duration, LOCK_DEG)
    );
    let last = dep.times[spec.steps - 1];
    assert!(lock.t > last && lock.t < spec.duration, "{lock:?}");
    assert!(
        lock.gap_deg > 0.0 && lock.gap_deg < LOCK_APPROACH_DEG,
        "{lock:?}"
    );
    // The reported gap is the drive's distance from the lock at the reported instant (the
    // angles near 80° carry roundoff ~1e-14°).
    close(
        lock.gap_deg,
        degrees_short_of_the_end(spec, lock.t),
        1e-13,
        "gap at the closest instant",
    );
    close(
        lock.scissor_deg + lock.gap_deg,
        LOCK_DEG,
        1e-13,
        "closest angle",
    );
}

/// The bar a node's point is on (`L3`, `L3#7`): its number.
fn bar_number(bar_name: &str) -> usize {
    let name = bar_name.split_once('#').map_or(bar_name, |(n, _)| n);
    name.trim_start_matches('L').parse().unwrap()
}

/// Every node of every unit, in its unit's frame, at every solved sample, against the
/// closed-form lattice at φ(t): positions to 1e-9 of a, speeds (~0.1 m/s) and accelerations
/// (~0.01 m/s²) to 1e-10 absolute; the bars' angular motion (about the unit's Y only) against
/// ±φ̇ (lattice bars) and the knee's closed form (chord halves). Also the scissor angle the
/// engine's own node positions make (A–O–C of unit 1) against 2φ.
fn assert_unit_frame_follows_the_lattice(dep: &Deployment) {
    let spec = &dep.spec;
    let dims = dual_dims();
    let paper = TsdamDimensions::from_paper();
    let a = paper.a();
    assert_eq!(dep.unit_frame.len(), dep.times.len());
    for (i, sample) in dep.unit_frame.iter().enumerate() {
        let phi = phi_of(spec, i);
        close(dep.times[i], t_of(spec, i), 0.0, "time");
        close(
            dep.measured_scissor_deg[i],
            2.0 * phi.re.to_degrees(),
            1e-9,
            "measured scissor",
        );
        for (n, id) in dep.nodes.iter().enumerate() {
            let node = Node::from_name(&id.node).unwrap();
            let truth = dims.node_position(node, phi).unwrap();
            let got = &sample[n];
            for c in 0..3 {
                let what = format!("t = {} s, {}#{} [{c}]", dep.times[i], id.node, id.unit);
                close(
                    got.position[c],
                    truth[c].re,
                    1e-9 * a,
                    &format!("{what} position"),
                );
                close(
                    got.velocity[c],
                    truth[c].v1,
                    1e-10,
                    &format!("{what} velocity"),
                );
                close(
                    got.acceleration[c],
                    truth[c].v2,
                    1e-10,
                    &format!("{what} acceleration"),
                );
            }
            // Angular velocity of the node's bar: L1 and the bars parallel to it (along the
            // lattice's i direction: L7, L10, L11, L14) turn at +φ̇ about Y, L2 and its
            // parallels (j direction: L8, L9, L12, L13) at −φ̇, the knee half L3 at −β̇.
            let w = got.angular_velocity;
            let e = got.angular_acceleration;
            close(w[0].abs() + w[2].abs(), 0.0, 1e-12, "in-plane rotation");
            let bar = bar_number(&id.bar_name);
            let (want_w, want_e) = match bar {
                1 | 7 | 10 | 11 | 14 => (phi.v1, phi.v2),
                2 | 8 | 9 | 12 | 13 => (-phi.v1, -phi.v2),
                3 | 5 => {
                    let (b1, b2) = knee_closed_form(&paper, phi.re, phi.v1, phi.v2).unwrap();
                    // L5 (bottom, H) mirrors L3 (top, B) in Z: the same rate, opposite sense.
                    if bar == 3 { (-b1, -b2) } else { (b1, b2) }
                }
                _ => unreachable!("no node point on L{bar}"),
            };
            close(w[1], want_w, 1e-10, &format!("{} ω_y (L{bar})", id.node));
            close(e[1], want_e, 1e-10, &format!("{} α_y (L{bar})", id.node));
        }
    }
}

#[test]
fn scissor_joint_map_is_the_reference_offset() {
    assert_eq!(joint_from_scissor(50.0), 0.0);
    close(joint_from_scissor(80.0), -30f64.to_radians(), 1e-15, "lock");
    close(
        scissor_from_joint(joint_from_scissor(12.54)),
        12.54,
        1e-12,
        "round trip",
    );
}

#[test]
fn unit_nodes_follow_the_closed_form_lattice_along_the_whole_deployment() {
    let spec = spec(100, "quintic");
    let dep = deploy_unit(&spec).unwrap();
    // Every sample up to the lock; the lock itself is refused (see the test below).
    assert_eq!(dep.times.len(), spec.steps, "{:?}", dep.failure);
    assert_unit_frame_follows_the_lattice(&dep);
}

#[test]
fn the_exact_lock_sample_is_refused_as_singular_not_bent() {
    // The paper's sampling: 106 steps of 0.5 s.
    let spec = spec(106, "quintic");
    let dep = deploy_unit(&spec).unwrap();
    assert_refused_at_the_lock(&dep);
    // Every closure residual at roundoff, no NaN in any statistic.
    assert!(
        dep.residuals.iter().all(|r| *r < 1e-12),
        "{:?}",
        dep.residuals
    );
    for st in node_stats(&dep, Frame::Unit, &[1]) {
        for s in [st.v, st.w, st.a, st.e] {
            assert!(s.max.is_finite() && s.min.is_finite() && s.avg.is_finite());
        }
    }
    // The paper's intermediate state at 26 s is a sample (dt = 0.5 s), and the scissor angle
    // the engine's node positions make there is the quintic's: 12.54° + 67.46°·s(26/53) =
    // 45.08° (the report's Table 3 row).
    let i = dep.nearest(26.0).unwrap();
    assert_eq!((i, dep.times[i]), (52, 26.0));
    let tau: f64 = 26.0 / T;
    let s = 10.0 * tau.powi(3) - 15.0 * tau.powi(4) + 6.0 * tau.powi(5);
    let want = STOWED_DEG + (LOCK_DEG - STOWED_DEG) * s;
    close(dep.scissor_deg[i], want, 1e-12, "driven scissor at 26 s");
    close(
        dep.measured_scissor_deg[i],
        want,
        1e-9,
        "measured scissor at 26 s",
    );
    close(want, 45.08, 0.005, "the 45.08° the report quotes");
}

#[test]
fn constant_rate_knees_blow_up_like_the_closed_form_and_quintic_knees_do_not() {
    let dims = TsdamDimensions::from_paper();
    let lock = dims.lock_half_angle();
    // The engine's knee (node B's bar L3, unit frame) against the closed form, constant drive,
    // every solved sample.
    let spec_c = spec(60, "constant");
    let dep = deploy_unit(&spec_c).unwrap();
    // Arriving at the lock with φ̇ ≠ 0 the knee rate itself is infinite: refused the same way.
    assert_refused_at_the_lock(&dep);
    let b = dep.node_index(1, Node::B).unwrap();
    let mut last = 0.0;
    for (i, sample) in dep.unit_frame.iter().enumerate() {
        let phi = phi_of(&spec_c, i);
        let (rate, _) = knee_closed_form(&dims, phi.re, phi.v1, phi.v2).unwrap();
        let got = sample[b].angular_velocity[1];
        close(got, -rate, 1e-9 * rate.abs().max(1e-3), "knee rate");
        // 1/√(sin(φd − φ) sin(φd + φ)) law: the rate times the root over cos φ is φ̇.
        let root = ((lock - phi.re).sin() * (lock + phi.re).sin()).sqrt();
        close(
            got.abs() * root / phi.re.cos(),
            phi.v1,
            1e-9 * phi.v1,
            "rate·√R/cos φ",
        );
        last = got.abs();
    }
    let mid = dep.unit_frame[30][b].angular_speed();
    // One step (1/60 of the travel) short of the lock the knee already turns 4.35× faster
    // than at mid-deployment: cos φ/√R grows from 1.18 to 5.1.
    assert!(last > 4.0 * mid, "constant drive: last {last} vs mid {mid}");
    // Asymptotics in the closed form, T − t → 0 (ε in s).
    let travel = 67.46f64.to_radians() / 2.0;
    let t_end = 53.0;
    let phid = lock;
    let mut prev_c: Option<f64> = None;
    for eps in [1e-3, 1e-5, 1e-7] {
        // Constant: φ̇ = travel/T, φd − φ = φ̇ ε: β̇ √(φd − φ) → cos φd φ̇ / √(sin 2φd).
        let rate = travel / t_end;
        let phi = phid - rate * eps;
        let (bc, _) = knee_closed_form(&dims, phi, rate, 0.0).unwrap();
        let limit = phid.cos() * rate / (2.0 * phid).sin().sqrt();
        close(
            bc.abs() * (phid - phi).sqrt(),
            limit,
            1e-3 * limit,
            "constant law",
        );
        if let Some(p) = prev_c {
            // 100× closer: 10× faster.
            close(bc.abs() / p, 10.0, 1e-3 * 10.0, "1/√ growth");
        }
        prev_c = Some(bc.abs());
    }
    // Quintic: φd − φ ≈ 10 travel (ε/T)³, φ̇ ∝ ε²: β̇ → 0 like √ε, β̈ → ∞ like 1/√ε (to 1 %:
    // the next terms are O(ε/T) relative, 0.6 % at ε = 0.1 s). (ε only
    // down to 1e-3 s: closer, φd − φ falls below the resolution of φ near 0.7 rad.)
    let mut prev_q: Option<(f64, f64)> = None;
    for eps in [1e-1, 1e-2, 1e-3] {
        // The quintic is antisymmetric about τ = ½: 1 − s(1 − u) = s(u), ṡ(1 − u) = ṡ(u),
        // s̈(1 − u) = −s̈(u); evaluated at u it keeps 1 − s free of cancellation.
        let p = s_of("quintic", Dual2_64::new(eps / t_end, 1.0 / t_end, 0.0));
        let phi_q = phid - travel * p.re;
        let (bq, aq) = knee_closed_form(&dims, phi_q, travel * p.v1, -travel * p.v2).unwrap();
        if let Some((r0, a0)) = prev_q {
            close(r0 / bq.abs(), 10f64.sqrt(), 3e-2, "quintic rate ~ √ε");
            close(aq.abs() / a0, 10f64.sqrt(), 3e-2, "quintic accel ~ 1/√ε");
        }
        prev_q = Some((bq.abs(), aq.abs()));
    }
    // The plotting series (closed form) against the engine's knee, sample by sample; neither
    // has a value at the lock itself.
    let c = knee_series(&spec(53, "constant")).unwrap();
    let q = knee_series(&spec(53, "quintic")).unwrap();
    for (series, profile) in [(&c, "constant"), (&q, "quintic")] {
        let dep = deploy_unit(&spec(53, profile)).unwrap();
        assert_refused_at_the_lock(&dep);
        assert_eq!(series.angular_speed.len(), 54);
        assert_eq!(series.angular_speed.last(), Some(&None));
        let b = dep.node_index(1, Node::B).unwrap();
        for (i, sample) in dep.unit_frame.iter().enumerate() {
            let want = sample[b].angular_speed();
            let got = series.angular_speed[i].unwrap();
            close(
                got,
                want,
                1e-9 * want.max(1e-3),
                &format!("{profile} knee series"),
            );
        }
    }
    let c_pen = c.angular_speed[52].unwrap();
    let q_pen = q.angular_speed[52].unwrap();
    // One second before the lock: 0.082 rad/s (constant) vs 0.014 rad/s (quintic).
    assert!(c_pen > 5.0 * q_pen, "{c_pen} vs {q_pen}");
}

#[test]
fn ring_units_move_like_the_unit_file_and_the_ring_frame_is_the_apothem() {
    let units = 3;
    let mut s = spec(12, "quintic");
    s.to_scissor_deg = 79.0;
    let ring = deploy_ring(units, &s).unwrap();
    let unit = deploy_unit(&s).unwrap();
    assert!(ring.failure.is_none() && unit.failure.is_none());
    assert_eq!(ring.times.len(), unit.times.len());
    let dims = dual_dims();
    let o1 = ring.node_index(1, Node::O).unwrap();
    for i in 0..ring.times.len() {
        // (a) Each unit in its own frame moves exactly as the single unit does: the hubs force
        // one φ on every unit (closed form: the edge heights a cos φ must agree).
        for u in 1..=units {
            for node in Node::ALL {
                let got = &ring.unit_frame[i][ring.node_index(u, node).unwrap()];
                let want = &unit.unit_frame[i][unit.node_index(1, node).unwrap()];
                for c in 0..3 {
                    let w = format!("unit {u} {} t={}", node.name(), ring.times[i]);
                    close(got.position[c], want.position[c], 1e-9, &w);
                    close(got.velocity[c], want.velocity[c], 1e-10, &w);
                    close(got.acceleration[c], want.acceleration[c], 1e-10, &w);
                    close(got.angular_velocity[c], want.angular_velocity[c], 1e-10, &w);
                }
            }
        }
        // (b) In the ring frame O#1 sits on +X at the apothem r(φ) = (3a sin φ / 2)/tan(π/N),
        // at the height of the hubs' centroid, and moves radially at ṙ.
        let phi = phi_of(&s, i);
        let r = dims.ring_radius(units, phi).unwrap();
        let o = &ring.ring_frame[i][o1];
        close(o.position[0], r.re, 1e-9, "O#1 radius");
        close(
            o.position[1].abs() + o.position[2].abs(),
            0.0,
            1e-9,
            "O#1 on X",
        );
        close(o.velocity[0], r.v1, 1e-10, "ṙ");
        close(o.acceleration[0], r.v2, 1e-10, "r̈");
    }
    // (c) Adjacent units: identical up to roundoff in both frames.
    for frame in [Frame::Unit, Frame::Ring] {
        let adj = adjacent_units(&ring, frame);
        assert!(adj.rmse_velocity < 1e-12, "{adj:?}");
        assert!(adj.rmse_acceleration < 1e-12, "{adj:?}");
        let st = node_stats(&ring, frame, &[1, 2]);
        assert_eq!(st.len(), 2 * STAT_NODES.len());
    }
    // The single unit has no ring frame and no neighbour.
    assert!(node_stats(&unit, Frame::Ring, &[1]).is_empty());
    assert!(adjacent_units(&unit, Frame::Unit).mse_velocity.is_nan());
}

#[test]
fn stats_csv_and_cycle() {
    let st = Stat::of(&[0.0, 1.0, 3.0], &[0.0, 2.0, 2.0]);
    assert_eq!((st.max, st.min), (2.0, 0.0));
    close(st.avg, (1.0 + 4.0) / 3.0, 1e-15, "trapezoid");
    let dep = deploy_unit(&spec(20, "quintic")).unwrap();
    let stats = node_stats(&dep, Frame::Unit, &[1]);
    let csv = node_stats_csv(&stats);
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some(NODE_STATS_HEADER));
    assert_eq!(
        NODE_STATS_HEADER,
        "frame,unit,node,v_max,v_min,v_avg,w_max,w_min,w_avg,a_max,a_min,a_avg,e_max,e_min,e_avg"
    );
    assert_eq!(lines.count(), STAT_NODES.len());
    assert!(csv.contains("\nunit,1,A,"));
    // The symmetric cycle: back to the start at twice the turning time, same statistics.
    let cyc = dep.cycle();
    let n = dep.times.len();
    assert_eq!(cyc.times.len(), 2 * n - 1);
    close(
        *cyc.times.last().unwrap(),
        2.0 * dep.times[n - 1],
        1e-12,
        "cycle end",
    );
    let a = dep.node_index(1, Node::A).unwrap();
    // (The turning sample itself appears once; short of the lock the quintic's rate there
    // is ~1e-9 of its peak, the velocity reversal a negligible jump.)
    for i in 0..n - 1 {
        let fwd = &dep.unit_frame[i][a];
        let back = &cyc.unit_frame[2 * n - 2 - i][a];
        for c in 0..3 {
            close(fwd.position[c], back.position[c], 0.0, "cycle position");
            close(-fwd.velocity[c], back.velocity[c], 0.0, "cycle velocity");
            close(
                fwd.acceleration[c],
                back.acceleration[c],
                0.0,
                "cycle accel",
            );
        }
    }
    let sc = node_stats(&cyc, Frame::Unit, &[1]);
    for (x, y) in stats.iter().zip(&sc) {
        close(x.v.max, y.v.max, 0.0, "cycle max");
        close(x.v.avg, y.v.avg, 1e-12, "cycle avg");
    }
}

/// The paper's ring: 12 units at the paper's sampling (106 steps, every 0.5 s), the deployment
/// the report is built from (about 5 s in the test profile). Every node of every unit against
/// the closed-form lattice, every unit's O in the ring frame against the apothem, the lock
/// refused as for the single unit, the units identical, and the scissor angle at 26 s.
#[test]
fn twelve_unit_ring_at_the_papers_sampling_follows_the_closed_form() {
    let units = 12;
    let spec = DeploymentSpec::default();
    assert_eq!(
        (
            spec.from_scissor_deg,
            spec.to_scissor_deg,
            spec.duration,
            spec.steps,
            spec.profile.as_str()
        ),
        (STOWED_DEG, LOCK_DEG, T, 106, "quintic"),
        "the paper's deployment (Table 3) at 0.5 s"
    );
    let dep = deploy_ring(units, &spec).unwrap();
    assert_eq!(dep.nodes.len(), 17 * units);
    assert_refused_at_the_lock(&dep);
    assert!(
        dep.residuals.iter().all(|r| *r < 1e-12),
        "{:?}",
        dep.residuals
    );
    // (a) Each unit in its own frame: the lattice.
    assert_unit_frame_follows_the_lattice(&dep);
    // (b) Ring frame: unit k's O sits at the apothem r(φ) in the direction (k − 1)·2π/N from
    // X (towards O#1), at the hubs' height, and moves radially at ṙ, r̈.
    let dims = dual_dims();
    for i in 0..dep.times.len() {
        let r = dims.ring_radius(units, phi_of(&spec, i)).unwrap();
        for k in 1..=units {
            let o = &dep.ring_frame[i][dep.node_index(k, Node::O).unwrap()];
            let turn = (k - 1) as f64 * std::f64::consts::TAU / units as f64;
            let dir = [turn.cos(), turn.sin(), 0.0];
            for (c, d) in dir.iter().enumerate() {
                let what = format!("O#{k} [{c}] at t = {} s", dep.times[i]);
                close(o.position[c], r.re * d, 1e-9, &format!("{what}: r"));
                close(o.velocity[c], r.v1 * d, 1e-10, &format!("{what}: ṙ"));
                close(o.acceleration[c], r.v2 * d, 1e-10, &format!("{what}: r̈"));
            }
        }
    }
    // (c) Identical units: the Sec. 8.2 comparison of units 1 and 2 vanishes to roundoff in
    // both frames (measured ~2e-14 m/s and ~1e-13 m/s², against peaks of 0.37 m/s and
    // 0.023 m/s²), and every unit's statistics are unit 1's to the tolerance of the lattice
    // check above (1e-10 absolute: half a second from the lock the knees' accelerations carry
    // ~1e-12 of the solve's conditioning).
    for frame in [Frame::Unit, Frame::Ring] {
        let adj = adjacent_units(&dep, frame);
        assert!(adj.rmse_velocity < 1e-12, "{frame}: {adj:?}");
        assert!(adj.rmse_acceleration < 1e-12, "{frame}: {adj:?}");
        let all: Vec<usize> = (1..=units).collect();
        let st = node_stats(&dep, frame, &all);
        assert_eq!(st.len(), units * STAT_NODES.len());
        let (first, rest) = st.split_at(STAT_NODES.len());
        for (n, other) in rest.iter().enumerate() {
            let one = &first[n % STAT_NODES.len()];
            assert_eq!(one.node, other.node);
            for (x, y, what) in [
                (one.v, other.v, "v"),
                (one.w, other.w, "ω"),
                (one.a, other.a, "a"),
                (one.e, other.e, "α"),
            ] {
                let what = format!("{frame} {}#{} {what}", other.node, other.unit);
                close(y.max, x.max, 1e-10, &format!("{what} max"));
                close(y.avg, x.avg, 1e-10, &format!("{what} avg"));
                close(y.min, x.min, 1e-10, &format!("{what} min"));
            }
        }
    }
    // (d) The paper's intermediate state at 26 s: the quintic's 45.3°, measured from unit 1's
    // solved nodes.
    let i = dep.nearest(26.0).unwrap();
    assert_eq!(dep.times[i], 26.0);
    let tau: f64 = 26.0 / T;
    let s = 10.0 * tau.powi(3) - 15.0 * tau.powi(4) + 6.0 * tau.powi(5);
    close(
        dep.measured_scissor_deg[i],
        STOWED_DEG + (LOCK_DEG - STOWED_DEG) * s,
        1e-9,
        "scissor at 26 s",
    );
}
