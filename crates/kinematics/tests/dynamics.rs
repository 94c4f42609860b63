//! Inverse dynamics against computations that share nothing with it: a pendulum's closed form,
//! Lagrange's equations for the slider-crank and the four-bar (kinetic energy of uniform bars
//! written from their end points, differentiated numerically in the crank angle), the energy
//! balance d(T + V)/dt = Σ τ q̇ by time differences along simulated motions, and the num-dual
//! path (derivatives of τ in a mass param; body motion by differentiating poses, without Lie
//! brackets) against the f64 one. Every expected value is computed here from the file's params.

use nalgebra::{Matrix3, Vector2, Vector3};
use num_dual::{Dual2_64, Dual64};
use screwkit_graph::{Mechanism, Source, load};
use screwkit_kinematics::dynamics::{InverseDynamics, MassModel, virtual_power};
use screwkit_kinematics::model::{body_poses, world_screws};
use screwkit_kinematics::motion::body_twists;
use screwkit_kinematics::{Kinematics, MotionState, Profile, Trajectory, TrajectorySpec};
use screwkit_screw::{Transform, Twist};
use screwkit_test_support::{kinematics_of, load_graph, read_graph};

fn param(m: &Mechanism, name: &str) -> f64 {
    m.param(name)
        .unwrap_or_else(|| panic!("param {name}"))
        .value
}

/// The state at input value `q`, rate `qd`, acceleration `qdd`, continued from the reference.
pub(crate) fn state_at(k: &Kinematics, q: f64, qd: f64, qdd: f64) -> MotionState {
    let c = k.position(&k.reference(), &[q]).expect("assembles");
    k.motion(&c.q, &[qd], &[qdd]).expect("moves")
}

fn assert_close(got: f64, want: f64, scale: f64, tol: f64, what: &str) {
    let err = (got - want).abs() / scale.max(f64::MIN_POSITIVE);
    assert!(
        err <= tol,
        "{what}: got {got}, want {want} (relative error {err:.2e} > {tol:.0e})"
    );
}

#[test]
fn pendulum_torque_energies_and_pivot_reaction_are_the_closed_form() {
    let m = load_graph("pendulum.toml", &[]);
    let k = kinematics_of(&m);
    let inv = InverseDynamics::new(&m).unwrap();
    let (l, mass, w, g) = (
        param(&m, "l"),
        param(&m, "m"),
        param(&m, "w"),
        param(&m, "g"),
    );
    let lc = l / 2.0;
    let izz = mass * (l * l + w * w) / 12.0;
    for (th, rate, acc) in [
        (0.3, 1.5, -2.0),
        (2.0, -0.7, 4.0),
        (-1.1, 0.0, 0.0),
        (3.0, 2.0, 1.0),
    ] {
        let s = state_at(&k, th, rate, acc);
        let d = inv.at(&k, &s).unwrap();
        let tau = (izz + mass * lc * lc) * acc + mass * g * lc * th.sin();
        let scale = (izz + mass * lc * lc) * acc.abs() + mass * g * lc;
        assert_close(d.tau[0], tau, scale, 1e-12, "tau");
        let kinetic = 0.5 * (izz + mass * lc * lc) * rate * rate;
        assert_close(d.kinetic, kinetic, kinetic.max(1.0), 1e-12, "kinetic");
        assert_close(
            d.potential,
            -mass * g * lc * th.cos(),
            mass * g * lc,
            1e-12,
            "potential",
        );
        assert_close(
            d.power,
            tau * rate,
            scale * (1.0 + rate.abs()),
            1e-12,
            "power",
        );

        // The pivot carries the rod: f = m (c̈ − g), and about the pivot the drive torque alone.
        let r = inv.reactions(&k, &s, &d).unwrap();
        assert_eq!(r.states, 0);
        let pivot = &r.joints[0];
        assert!(pivot.determinate, "an open chain is determinate");
        let (sn, cs) = th.sin_cos();
        let cdd = Vector2::new(cs, sn) * (lc * acc) + Vector2::new(-sn, cs) * (lc * rate * rate);
        let f = Vector3::new(mass * cdd.x, mass * (cdd.y + g), 0.0);
        let fscale = mass * (g + lc * (acc.abs() + rate * rate));
        assert!(
            (pivot.force - f).norm() <= 1e-12 * fscale,
            "{} vs {f}",
            pivot.force
        );
        let moment = Vector3::new(0.0, 0.0, tau);
        assert!(
            (pivot.moment - moment).norm() <= 1e-12 * scale,
            "{} vs {moment}",
            pivot.moment
        );
    }
}

/// A uniform thin bar between end points with velocities v1, v2 has T = m/6 (v1² + v1·v2 + v2²);
/// with end points p_i(φ), T = ½ M(φ) φ̇² where M adds m/3 (p1'² + p1'·p2' + p2'²) per bar and
/// m p'² per point mass. τ = M φ̈ + ½ M'(φ) φ̇² + V'(φ) (Lagrange, one coordinate).
type Bar = (f64, Box<dyn Fn(f64) -> [Vector2<f64>; 2]>);
type PointMass = (f64, Box<dyn Fn(f64) -> Vector2<f64>>);

struct Lagrange {
    /// Bars as (mass, end points of φ), point masses as bars with both ends at the point.
    parts: Vec<Bar>,
    point_masses: Vec<PointMass>,
    g: f64,
}

/// d/dx by the five-point stencil.
fn derivative<V>(f: impl Fn(f64) -> V, x: f64, h: f64) -> V
where
    V: std::ops::Sub<Output = V> + std::ops::Mul<f64, Output = V> + std::ops::Add<Output = V>,
{
    (f(x - 2.0 * h) - f(x + 2.0 * h) + (f(x + h) - f(x - h)) * 8.0) * (1.0 / (12.0 * h))
}

impl Lagrange {
    fn mass_matrix(&self, phi: f64) -> f64 {
        let h = 1e-3;
        let mut total = 0.0;
        for (m, ends) in &self.parts {
            let d1 = derivative(|x| ends(x)[0], phi, h);
            let d2 = derivative(|x| ends(x)[1], phi, h);
            total += m / 3.0 * (d1.dot(&d1) + d1.dot(&d2) + d2.dot(&d2));
        }
        for (m, p) in &self.point_masses {
            let d = derivative(p, phi, h);
            total += m * d.dot(&d);
        }
        total
    }

    fn potential(&self, phi: f64) -> f64 {
        let bars: f64 = (self.parts.iter())
            .map(|(m, ends)| {
                let e = ends(phi);
                m * self.g * (e[0].y + e[1].y) / 2.0
            })
            .sum();
        let points: f64 = (self.point_masses.iter())
            .map(|(m, p)| m * self.g * p(phi).y)
            .sum();
        bars + points
    }

    fn tau(&self, phi: f64, rate: f64, acc: f64) -> (f64, f64) {
        let h = 1e-3;
        let m = self.mass_matrix(phi);
        let dm = derivative(|x| self.mass_matrix(x), phi, h);
        let dv = derivative(|x| self.potential(x), phi, h);
        let tau = m * acc + 0.5 * dm * rate * rate + dv;
        let scale = (m * acc).abs() + (0.5 * dm * rate * rate).abs() + dv.abs();
        (tau, scale)
    }
}

fn check_lagrange(file: &str, theta: f64, lagrange: &Lagrange) {
    let m = load_graph(file, &[]);
    let k = kinematics_of(&m);
    let inv = InverseDynamics::new(&m).unwrap();
    for (q, rate, acc) in [
        (0.0, 3.0, 0.0),
        (0.7, -2.0, 5.0),
        (2.5, 10.0, -40.0),
        (-1.9, 0.5, 1.0),
    ] {
        let s = state_at(&k, q, rate, acc);
        let d = inv.at(&k, &s).unwrap();
        let (tau, scale) = lagrange.tau(theta + q, rate, acc);
        assert_close(
            d.tau[0],
            tau,
            scale,
            1e-8,
            &format!("{file}: tau at q = {q}"),
        );
        let kinetic = 0.5 * lagrange.mass_matrix(theta + q) * rate * rate;
        assert_close(
            d.kinetic,
            kinetic,
            kinetic,
            1e-9,
            &format!("{file}: kinetic"),
        );
        let v = lagrange.potential(theta + q);
        assert_close(
            d.potential,
            v,
            v.abs(),
            1e-12,
            &format!("{file}: potential"),
        );
    }
}

#[test]
fn slider_crank_torque_follows_lagrange() {
    let m = load_graph("slider-crank.toml", &[]);
    let (r, l, e) = (param(&m, "r"), param(&m, "l"), param(&m, "e"));
    let a = move |phi: f64| Vector2::new(r * phi.cos(), r * phi.sin());
    let b = move |phi: f64| {
        let p = a(phi);
        Vector2::new(p.x + (l * l - (e - p.y).powi(2)).sqrt(), e)
    };
    let lagrange = Lagrange {
        parts: vec![
            (
                param(&m, "m_crank"),
                Box::new(move |x| [Vector2::zeros(), a(x)]),
            ),
            (param(&m, "m_rod"), Box::new(move |x| [a(x), b(x)])),
        ],
        point_masses: vec![(param(&m, "m_slider"), Box::new(b))],
        g: 9.80665,
    };
    check_lagrange("slider-crank.toml", param(&m, "theta"), &lagrange);
}

#[test]
fn four_bar_torque_follows_lagrange() {
    let m = load_graph("four-bar.toml", &[]);
    let (a, b, c, d) = (
        param(&m, "a"),
        param(&m, "b"),
        param(&m, "c"),
        param(&m, "d"),
    );
    let pa = move |phi: f64| Vector2::new(a * phi.cos(), a * phi.sin());
    // The open assembly, as the file builds it: B on the circle of radius b about A at the
    // angle +γ from the diagonal A → O4.
    let pb = move |phi: f64| {
        let p = pa(phi);
        let diag = Vector2::new(d, 0.0) - p;
        let e = diag.norm();
        let dir = diag.y.atan2(diag.x);
        let gamma = ((b * b + e * e - c * c) / (2.0 * b * e)).acos();
        p + Vector2::new((dir + gamma).cos(), (dir + gamma).sin()) * b
    };
    let o4 = Vector2::new(d, 0.0);
    let lagrange = Lagrange {
        parts: vec![
            (
                param(&m, "m_crank"),
                Box::new(move |x| [Vector2::zeros(), pa(x)]),
            ),
            (param(&m, "m_coupler"), Box::new(move |x| [pa(x), pb(x)])),
            (param(&m, "m_rocker"), Box::new(move |x| [pb(x), o4])),
        ],
        point_masses: vec![],
        g: 9.80665,
    };
    check_lagrange("four-bar.toml", param(&m, "theta"), &lagrange);
}

/// A file's text with `[[body]]` tables for every moving body: a mass, a centre of mass off the
/// body's joints, and a full inertia tensor with products (I = tr(Σ) 1 − Σ, Σ = A Aᵀ), and
/// gravity along an oblique axis.
pub(crate) fn with_masses(name: &str) -> Mechanism {
    let plain = load_graph(name, &[]);
    let at = plain
        .joint_positions::<f64>(&plain.param_values_f64())
        .unwrap();
    let mut text = read_graph(name);
    for (b, body) in plain.body_ids().zip(&plain.bodies) {
        if b == plain.ground {
            continue;
        }
        let on: Vec<&Vector3<f64>> = (plain.joints.iter().zip(&at))
            .filter(|(j, _)| j.bodies.contains(&b))
            .map(|(_, p)| p)
            .collect();
        let k = b.index() as f64;
        let com = on.iter().copied().sum::<Vector3<f64>>() / on.len() as f64
            + Vector3::new(0.01 * k, -0.02, 0.005 * k);
        let s = 0.05 + 0.01 * k;
        let a = Matrix3::new(s, 0.01, 0.0, 0.02, 0.8 * s, 0.01, -0.01, 0.03, 0.6 * s);
        let sigma = a * a.transpose() * (0.3 + 0.1 * k);
        let i = Matrix3::identity() * sigma.trace() - sigma;
        text.push_str(&format!(
            "\n[[body]]\nid = \"{body}\"\nmass = {}\ncom = [{}, {}, {}]\ninertia = [{}, {}, {}, {}, {}, {}]\n",
            0.3 + 0.1 * k,
            com.x,
            com.y,
            com.z,
            i[(0, 0)],
            i[(1, 1)],
            i[(2, 2)],
            -i[(0, 1)],
            -i[(0, 2)],
            -i[(1, 2)],
        ));
    }
    text.push_str("\n[dynamics]\ngravity = [1.5, -9.0, 2.0]\n");
    load(&Source::new(format!("graphs/{name}"), text), &[]).unwrap_or_else(|e| panic!("{e:?}"))
}

/// d(T + V)/dt by the five-point stencil in time against Σ τ q̇ at every inner sample.
fn energy_balance(m: &Mechanism, input: &str, to: f64, profile: Profile) {
    let k = kinematics_of(m);
    let inv = InverseDynamics::new(m).unwrap();
    let spec = TrajectorySpec {
        input: input.to_string(),
        from: 0.1,
        to,
        duration: 1.0,
        steps: 400,
        profile,
    };
    let traj = Trajectory::new(&k, spec).unwrap();
    let samples = traj
        .run(|_| {})
        .unwrap_or_else(|e| panic!("{}: {e}", m.name));
    let drive: Vec<_> = (samples.iter())
        .map(|s| inv.at(traj.kinematics(), &s.state).unwrap())
        .collect();
    let energy: Vec<f64> = drive.iter().map(|d| d.kinetic + d.potential).collect();
    let dt = samples[1].t - samples[0].t;
    let peak = drive.iter().fold(0.0f64, |a, d| a.max(d.power.abs()));
    assert!(peak > 0.0, "{}: the motion does work", m.name);
    let mut worst = 0.0f64;
    for i in 2..samples.len() - 2 {
        let de =
            (energy[i - 2] - energy[i + 2] + 8.0 * (energy[i + 1] - energy[i - 1])) / (12.0 * dt);
        worst = worst.max((de - drive[i].power).abs() / peak);
    }
    eprintln!(
        "{} ({profile}): energy balance to {worst:.2e} of the peak power",
        m.name
    );
    assert!(
        worst < 1e-6,
        "{} ({profile}): d(T+V)/dt differs from the power by {worst:.2e} of the peak power {peak:.3e}",
        m.name
    );
}

#[test]
fn energy_balance_holds_along_simulated_motions() {
    energy_balance(
        &load_graph("pendulum.toml", &[]),
        "O",
        2.5,
        Profile::Quintic,
    );
    energy_balance(
        &load_graph("four-bar.toml", &[]),
        "O2",
        4.0,
        Profile::Cycloidal,
    );
    energy_balance(
        &load_graph("slider-crank.toml", &[]),
        "O",
        5.0,
        Profile::Quintic,
    );
    // Spatial, overconstrained and with full inertia tensors and oblique gravity.
    energy_balance(&with_masses("bennett.toml"), "J1", 1.0, Profile::Quintic);
    energy_balance(
        &with_masses("spherical-four-bar.toml"),
        "O1",
        2.0,
        Profile::Cycloidal,
    );
    energy_balance(&with_masses("sarrus.toml"), "A1", 0.4, Profile::Quintic);
}

#[test]
fn the_drive_force_is_differentiable_in_a_mass_param_with_dual_numbers() {
    // τ in Dual64 with the crank's mass seeded: its derivative is the crank's own share of τ,
    // checked by central differences of the f64 τ over files with the mass changed.
    let m = load_graph("slider-crank.toml", &[]);
    let k = kinematics_of(&m);
    let s = state_at(&k, 0.9, 4.0, -7.0);
    let name = "m_crank";
    let value = param(&m, name);
    let params = m
        .param_values::<Dual64>(&|p| (p.name == name).then(|| Dual64::new(value, 1.0)))
        .unwrap();
    let mass = MassModel::<Dual64>::from_tables(&m, &params).unwrap();
    let lift = |t: &Twist<f64>| t.map(Dual64::from);
    let poses: Vec<Transform<Dual64>> = s.bodies.iter().map(|b| b.pose.map(Dual64::from)).collect();
    let twists: Vec<Twist<Dual64>> = s.bodies.iter().map(|b| lift(&b.twist)).collect();
    let accels: Vec<Twist<Dual64>> = s.bodies.iter().map(|b| lift(&b.acceleration)).collect();
    let wrenches = mass.wrenches(&poses, &twists, &accels);
    let f64_poses: Vec<Transform<f64>> = s.bodies.iter().map(|b| b.pose).collect();
    let screws = world_screws(&k.model, &k.geometry, &f64_poses, &s.q);
    let u = &k.velocity_basis(&s.q).unwrap()[0];
    let unit: Vec<Twist<Dual64>> = body_twists(&k.model, &screws, u).iter().map(lift).collect();
    let tau = virtual_power(&unit, &wrenches);

    let f64_tau = |mass: f64| {
        let m = load_graph("slider-crank.toml", &[&format!("{name}={mass}")]);
        InverseDynamics::new(&m).unwrap().at(&k, &s).unwrap().tau[0]
    };
    assert_close(tau.re, f64_tau(value), tau.re.abs(), 1e-14, "real part");
    let h = 1e-4;
    let fd = (f64_tau(value + h) - f64_tau(value - h)) / (2.0 * h);
    assert!(
        tau.eps.abs() > 1e-3,
        "the crank's mass matters: {}",
        tau.eps
    );
    assert_close(tau.eps, fd, tau.eps.abs(), 1e-8, "dτ/dm_crank");
}

#[test]
fn drive_forces_from_differentiated_poses_agree_with_the_lie_bracket_motion() {
    // Body twists and accelerations by num-dual: poses E_b(q + t q̇ + t²/2 q̈) in Dual2, the
    // spatial twist from Ė E⁻¹ and its derivative; no screw, bracket or tree recursion of the
    // motion module. The same wrenches paired with the same unit twists must give the same τ.
    for (name, q, qd, qdd) in [
        ("four-bar.toml", 1.1, 3.0, -2.0),
        ("slider-crank.toml", -0.4, 6.0, 9.0),
    ] {
        let m = load_graph(name, &[]);
        let k = kinematics_of(&m);
        let inv = InverseDynamics::new(&m).unwrap();
        let s = state_at(&k, q, qd, qdd);
        let expected = inv.at(&k, &s).unwrap();
        let geo2 = screwkit_kinematics::model::Geometry::<Dual2_64> {
            screws: k
                .geometry
                .screws
                .iter()
                .map(|t| t.map(Dual2_64::from))
                .collect(),
            points: vec![],
        };
        let q2: Vec<Dual2_64> = (0..s.q.len())
            .map(|i| Dual2_64::new(s.q[i], s.qd[i], s.qdd[i]))
            .collect();
        let poses2 = body_poses(&k.model, &geo2, &q2);
        let (mut poses, mut twists, mut accels) = (vec![], vec![], vec![]);
        for g in &poses2 {
            let r = g.rotation.map(|x| x.re);
            let (rd, rdd) = (g.rotation.map(|x| x.v1), g.rotation.map(|x| x.v2));
            let p = g.translation.map(|x| x.re);
            let (pd, pdd) = (g.translation.map(|x| x.v1), g.translation.map(|x| x.v2));
            let vee = |w: Matrix3<f64>| Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
            let w = vee(rd * r.transpose());
            let alpha = vee(rdd * r.transpose() + rd * rd.transpose());
            twists.push(Twist::new(w, pd - w.cross(&p)));
            accels.push(Twist::new(alpha, pdd - alpha.cross(&p) - w.cross(&pd)));
            poses.push(Transform::new(r, p));
        }
        let wrenches = inv.mass.wrenches(&poses, &twists, &accels);
        let screws = world_screws(&k.model, &k.geometry, &poses, &s.q);
        let u = &k.velocity_basis(&s.q).unwrap()[0];
        let tau = virtual_power(&body_twists(&k.model, &screws, u), &wrenches);
        assert_close(tau, expected.tau[0], expected.tau[0].abs(), 1e-10, name);
    }
}

/// f'' by the five-point stencil.
fn second_derivative<V>(f: impl Fn(f64) -> V, x: f64, h: f64) -> V
where
    V: std::ops::Sub<Output = V> + std::ops::Mul<f64, Output = V> + std::ops::Add<Output = V>,
{
    ((f(x + h) + f(x - h)) * 16.0 - (f(x + 2.0 * h) + f(x - 2.0 * h)) - f(x) * 30.0)
        * (1.0 / (12.0 * h * h))
}

#[test]
fn slider_crank_joint_forces_follow_newton_euler_by_hand() {
    // Planar Newton–Euler of crank (1), rod (2) and slider (3), unknowns
    // x = [F_O (2), F_A (2), F_B (2), N_S, τ]: F_O on the crank from the frame, F_A on the rod
    // from the crank, F_B on the slider from the rod, N_S the slide's normal force on the
    // slider. The slider is a point mass at B, so it has no moment equation.
    let m = load_graph("slider-crank.toml", &[]);
    let k = kinematics_of(&m);
    let inv = InverseDynamics::new(&m).unwrap();
    let (r, l, e, theta) = (
        param(&m, "r"),
        param(&m, "l"),
        param(&m, "e"),
        param(&m, "theta"),
    );
    let (m1, m2, m3) = (
        param(&m, "m_crank"),
        param(&m, "m_rod"),
        param(&m, "m_slider"),
    );
    let (i1, i2) = (m1 * r * r / 12.0, m2 * l * l / 12.0);
    let g = Vector2::new(0.0, -9.80665);
    let a = move |phi: f64| Vector2::new(r * phi.cos(), r * phi.sin());
    let b = move |phi: f64| {
        let p = a(phi);
        Vector2::new(p.x + (l * l - (e - p.y).powi(2)).sqrt(), e)
    };
    let c1 = move |phi: f64| a(phi) / 2.0;
    let c2 = move |phi: f64| (a(phi) + b(phi)) / 2.0;
    let psi = move |phi: f64| {
        let d = b(phi) - a(phi);
        d.y.atan2(d.x)
    };
    for (q, rate, acc) in [(0.3, 5.0, -3.0), (1.7, -8.0, 20.0), (-2.6, 1.0, 0.0)] {
        let phi = theta + q;
        let h = 1e-3;
        // Accelerations by the chain rule: ẍ = x'' φ̇² + x' φ̈.
        let accel = |f: &dyn Fn(f64) -> Vector2<f64>| {
            second_derivative(f, phi, h) * (rate * rate) + derivative(f, phi, h) * acc
        };
        let (a1, a2, a3) = (accel(&c1), accel(&c2), accel(&b));
        let alpha2 = second_derivative(psi, phi, h) * rate * rate + derivative(psi, phi, h) * acc;
        let (pa, pb, g1, g2) = (a(phi), b(phi), c1(phi), c2(phi));
        let mut sys = nalgebra::SMatrix::<f64, 8, 8>::zeros();
        let mut rhs = nalgebra::SVector::<f64, 8>::zeros();
        // Crank: F_O − F_A = m1 (a1 − g); τ + (O − c1) × F_O − (A − c1) × F_A = I1 φ̈.
        let rhs1 = (a1 - g) * m1;
        for d in 0..2 {
            sys[(d, d)] = 1.0;
            sys[(d, 2 + d)] = -1.0;
            rhs[d] = rhs1[d];
        }
        let (o1, q1) = (-g1, pa - g1);
        sys[(2, 0)] = -o1.y;
        sys[(2, 1)] = o1.x;
        sys[(2, 2)] = q1.y;
        sys[(2, 3)] = -q1.x;
        sys[(2, 7)] = 1.0;
        rhs[2] = i1 * acc;
        // Rod: F_A − F_B = m2 (a2 − g); (A − c2) × F_A − (B − c2) × F_B = I2 ψ̈.
        let rhs2 = (a2 - g) * m2;
        for d in 0..2 {
            sys[(3 + d, 2 + d)] = 1.0;
            sys[(3 + d, 4 + d)] = -1.0;
            rhs[3 + d] = rhs2[d];
        }
        let (qa, qb) = (pa - g2, pb - g2);
        sys[(5, 2)] = -qa.y;
        sys[(5, 3)] = qa.x;
        sys[(5, 4)] = qb.y;
        sys[(5, 5)] = -qb.x;
        rhs[5] = i2 * alpha2;
        // Slider: F_B + (0, N_S) = m3 (a3 − g).
        let rhs3 = (a3 - g) * m3;
        sys[(6, 4)] = 1.0;
        rhs[6] = rhs3.x;
        sys[(7, 5)] = 1.0;
        sys[(7, 6)] = 1.0;
        rhs[7] = rhs3.y;
        let x = sys.lu().solve(&rhs).expect("a regular configuration");

        let s = state_at(&k, q, rate, acc);
        let d = inv.at(&k, &s).unwrap();
        let react = inv.reactions(&k, &s, &d).unwrap();
        assert_eq!(
            react.states, 3,
            "a planar loop taken spatially: 3 redundant constraints"
        );
        let scale = x.amax();
        assert_close(d.tau[0], x[7], scale, 1e-7, "tau");
        let by = |id: &str| react.joints.iter().find(|j| j.joint == id).unwrap();
        for (id, fx, fy) in [
            ("O", x[0], x[1]),
            ("A", x[2], x[3]),
            ("B", x[4], x[5]),
            ("S", 0.0, x[6]),
        ] {
            let j = by(id);
            assert_close(j.force.x, fx, scale, 1e-7, &format!("{id} fx"));
            assert_close(j.force.y, fy, scale, 1e-7, &format!("{id} fy"));
            // Out of the plane only self-stress could act, and the least-norm solution has none.
            let out = Vector3::new(j.force.z, j.moment.x, j.moment.y).norm();
            assert!(out <= 1e-9 * scale, "{id}: out-of-plane {out:e}");
            assert!(
                !j.determinate,
                "{id}: the out-of-plane components are not fixed"
            );
        }
        // About the joint's own point: no revolute transmits a moment about its axis (but the
        // driven one, its drive torque); the slide's moment balances nothing (a point slider).
        assert_close(by("O").moment.z, x[7], scale, 1e-7, "O mz = tau");
        for id in ["A", "B", "S"] {
            assert!(
                by(id).moment.z.abs() <= 1e-9 * scale,
                "{id} mz {}",
                by(id).moment.z
            );
        }
    }
}

#[test]
fn bennett_reactions_balance_every_body_and_are_flagged_indeterminate() {
    let m = with_masses("bennett.toml");
    let k = kinematics_of(&m);
    let inv = InverseDynamics::new(&m).unwrap();
    let s = state_at(&k, 0.6, 2.0, -3.0);
    let d = inv.at(&k, &s).unwrap();
    let r = inv.reactions(&k, &s, &d).unwrap();
    assert_eq!(r.states, 3, "Bennett: 6 − rank 3 states of self-stress");
    assert!(r.joints.iter().all(|j| !j.determinate));
    assert!(
        r.smallest_kept.unwrap() > 1e3 * r.largest_dropped.unwrap(),
        "a clear gap"
    );
    // Every moving body in equilibrium under its joints' wrenches (moments to the origin).
    let scale = d
        .wrenches
        .iter()
        .map(|w| w.f.norm() + w.m.norm())
        .sum::<f64>();
    for b in m.body_ids() {
        if b == m.ground {
            continue;
        }
        let mut net = screwkit_screw::Wrench::<f64>::zero();
        for (j, joint) in m.joints.iter().enumerate() {
            let rj = &r.joints[j];
            let w = screwkit_screw::Wrench::new(rj.force, rj.moment + rj.point.cross(&rj.force));
            if joint.bodies[1] == b {
                net += w;
            } else if joint.bodies[0] == b {
                net -= w;
            }
        }
        let miss = (net - d.wrenches[b]).to_vector().norm();
        assert!(
            miss <= 1e-10 * scale,
            "body {}: off balance by {miss:e}",
            m.bodies[b]
        );
    }
    // No revolute transmits a moment about its axis, but the driven one its drive torque.
    let poses: Vec<Transform<f64>> = s.bodies.iter().map(|b| b.pose).collect();
    let screws = world_screws(&k.model, &k.geometry, &poses, &s.q);
    for (j, rj) in r.joints.iter().enumerate() {
        let w = screwkit_screw::Wrench::new(rj.force, rj.moment + rj.point.cross(&rj.force));
        let along = screws[j].pairing(&w);
        let want = if j == k.inputs[0].index() {
            d.tau[0]
        } else {
            0.0
        };
        assert_close(
            along,
            want,
            scale,
            1e-10,
            &format!("joint {} along its axis", rj.joint),
        );
    }
}

#[test]
fn an_unbalanced_rotor_loads_its_bearing_with_the_gyroscopic_moment() {
    // A rotor on a revolute about z through its centre of mass, with products of inertia Pxz,
    // Pyz (dynamically unbalanced), no gravity. At θ = 0 the bearing's moment about the centre is
    // I α + ω × I ω = θ̈ (−Pxz, −Pyz, Izz) + θ̇² (Pyz, −Pxz, 0), and its force is zero (textbook
    // rotor balancing; e.g. Meriam & Kraige, "Dynamics", §7/7). The drive torque is Izz θ̈.
    let (izz, pxz, pyz) = (0.3, 0.04, -0.07);
    let text = format!(
        "name = \"rotor\"\nground = \"frame\"\n[[joint]]\nid = \"R\"\nkind = \"revolute\"\n\
         bodies = [\"frame\", \"rotor\"]\nat = [0, 0, 0]\naxis = [0, 0, 1]\n[input]\n\
         joints = [\"R\"]\n[[body]]\nid = \"rotor\"\nmass = 2\ncom = [0, 0, 0]\n\
         inertia = [0.2, 0.2, {izz}, 0, {pxz}, {pyz}]\n"
    );
    let m = load(&Source::new("rotor.toml", text), &[]).unwrap();
    let k = kinematics_of(&m);
    let inv = InverseDynamics::new(&m).unwrap();
    for (rate, acc) in [(10.0, 0.0), (-4.0, 3.0), (0.0, 5.0)] {
        let s = k.motion(&[0.0], &[rate], &[acc]).unwrap();
        let d = inv.at(&k, &s).unwrap();
        assert_close(d.tau[0], izz * acc, izz * acc.abs() + 1.0, 1e-14, "tau");
        let r = inv.reactions(&k, &s, &d).unwrap();
        let bearing = &r.joints[0];
        let want =
            Vector3::new(-pxz, -pyz, izz) * acc + Vector3::new(pyz, -pxz, 0.0) * (rate * rate);
        assert!(
            (bearing.moment - want).norm() <= 1e-12 * (1.0 + want.norm()),
            "{} vs {want}",
            bearing.moment
        );
        assert!(bearing.force.norm() <= 1e-12, "{}", bearing.force);
    }
}

/// One body's `[[body]]`-style fields: mass, com, `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]`.
fn body_fields(mass: f64, com: Vector3<f64>, i: &Matrix3<f64>) -> String {
    format!(
        "mass = {mass}\ncom = [{}, {}, {}]\ninertia = [{}, {}, {}, {}, {}, {}]\n",
        com.x,
        com.y,
        com.z,
        i[(0, 0)],
        i[(1, 1)],
        i[(2, 2)],
        -i[(0, 1)],
        -i[(0, 2)],
        -i[(1, 2)],
    )
}

#[test]
fn module_bodies_drive_the_ring_as_per_copy_tables_written_out_by_hand() {
    let units = 6;
    let over = [format!("units={units}")];
    let plain = load_graph("tsdam-ring.toml", &[over[0].as_str()]);
    let at = plain
        .joint_positions::<f64>(&plain.param_values_f64())
        .unwrap();
    let base = read_graph("tsdam-ring.toml");
    let (mut module, mut copies) = (String::new(), String::new());
    for (n, body) in ["L2", "L3", "L7", "L11", "hubT"].iter().enumerate() {
        // Unit 1's body: a centre of mass off its joints, a full inertia tensor.
        let own = format!("{body}#1");
        let b = plain.body_index(&own).unwrap();
        let on: Vec<&Vector3<f64>> = (plain.joints.iter().zip(&at))
            .filter(|(j, _)| j.bodies.contains(&b))
            .map(|(_, p)| p)
            .collect();
        let k = n as f64;
        let com = on.iter().copied().sum::<Vector3<f64>>() / on.len() as f64
            + Vector3::new(0.01, -0.02 * k, 0.03);
        let a = Matrix3::new(0.3, 0.05, 0.0, 0.02, 0.2 + 0.1 * k, 0.04, -0.03, 0.01, 0.25);
        let sigma = a * a.transpose();
        let i = Matrix3::identity() * sigma.trace() - sigma;
        let mass = 2.0 + k;
        module.push_str(&format!(
            "\n[[module.body]]\nid = \"{body}\"\n{}",
            body_fields(mass, com, &i)
        ));
        // Copy c is unit 1 turned by (c − 1) 360°/N about z (the module's placement).
        for c in 1..=units {
            let r = nalgebra::Rotation3::from_axis_angle(
                &Vector3::z_axis(),
                (c - 1) as f64 * std::f64::consts::TAU / units as f64,
            );
            let turned = r.matrix() * i * r.matrix().transpose();
            copies.push_str(&format!(
                "\n[[body]]\nid = \"{body}#{c}\"\n{}",
                body_fields(mass, r * com, &turned)
            ));
        }
    }
    let gravity = "\n[dynamics]\ngravity = [0.5, -2.0, -9.80665]\n";
    let with = |extra: &str| {
        let text = format!("{base}{gravity}{extra}");
        load(
            &Source::new("tsdam-ring+mass.toml", text),
            &screwkit_test_support::graphs::overrides(&[over[0].as_str()]),
        )
        .unwrap_or_else(|e| panic!("{e}"))
    };
    let (by_module, by_copy) = (with(&module), with(&copies));
    let k = kinematics_of(&by_module);
    let s = state_at(&k, 0.2, 0.05, -0.01);
    let tau = |m: &Mechanism| InverseDynamics::new(m).unwrap().at(&k, &s).unwrap();
    let (a, b) = (tau(&by_module), tau(&by_copy));
    assert!(a.tau[0].abs() > 1e-3, "a torque to compare: {}", a.tau[0]);
    assert_close(a.tau[0], b.tau[0], b.tau[0].abs(), 1e-12, "tau");
    assert_close(a.kinetic, b.kinetic, b.kinetic, 1e-12, "kinetic");
    assert_close(
        a.potential,
        b.potential,
        b.potential.abs(),
        1e-12,
        "potential",
    );
}
