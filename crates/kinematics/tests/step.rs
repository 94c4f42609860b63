//! The time step of a driven motion (a Taylor-predicted chord step on one factorisation)
//! against the reference it replaces: path following with full Newton from the previous
//! configuration (`Kinematics::position_and_motion`), at every sample of a motion, on the
//! graphs. The two are different iterations towards the same solution of the same
//! equations, so configuration, rates and accelerations agree to the solver's accuracy:
//! 1e-9 relative to each vector's largest entry (or 1, whichever is larger).

use screwkit_kinematics::{
    Earlier, Engine, Kinematics, Profile, Sample, StepFrom, Trajectory, TrajectorySpec,
};
use screwkit_test_support::{graph_files, kinematics, load_graph};

fn rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

/// Every sample k ≥ 1 of the motion: the chord step from sample k − 1's state is taken
/// (not handed back) and agrees with path following from sample k − 1's configuration.
fn compare(k: &Kinematics, input: &str, to: f64, steps: usize, profile: Profile) {
    let spec = TrajectorySpec {
        input: input.to_string(),
        from: 0.0,
        to,
        duration: 1.0,
        steps,
        profile,
    };
    let traj = Trajectory::new(k, spec).unwrap();
    let samples = traj.run(|_| {}).unwrap();
    let kin = traj.kinematics();
    let name = &kin.model.name;
    let mut taken = 0;
    for (i, pair) in samples.windows(2).enumerate() {
        let (prev, s) = (&pair[0], &pair[1]);
        let from = StepFrom {
            q: &prev.state.q,
            qd: &prev.state.qd,
            qdd: &prev.state.qdd,
            dt: s.t - prev.t,
            earlier: earlier(&samples, i),
        };
        let (targets, rates, accels) = ([s.input[0]], [s.input[1]], [s.input[2]]);
        let (reference_config, reference) = kin
            .position_and_motion(&prev.state.q, &targets, &rates, &accels)
            .unwrap();
        let Some((config, state)) = kin.chord_step(from, &targets, &rates, &accels) else {
            // At rest at either end the step moves O(h³) (the profiles start and stop with
            // zero acceleration), as much as the predictor's error: the branch test hands it
            // back to path following. Everywhere else the chord step must be taken.
            assert!(
                prev.input[1] == 0.0 || s.input[1] == 0.0,
                "{name}: sample {} handed back",
                s.index
            );
            continue;
        };
        taken += 1;
        let at = format!("{name}: sample {}", s.index);
        // The run keeps one workspace (and the factorisation of each step's end) across its
        // steps; the answer is the fresh workspace's, bit for bit.
        assert_eq!(s.state.q, state.q, "{at}: the run's q");
        assert_eq!(s.state.qd, state.qd, "{at}: the run's qd");
        assert_eq!(s.state.qdd, state.qdd, "{at}: the run's qdd");
        assert!(config.sparse, "{at}");
        for (what, a, b) in [
            ("q", &state.q, &reference.q),
            ("qd", &state.qd, &reference.qd),
            ("qdd", &state.qdd, &reference.qdd),
            ("q of the run", &s.state.q, &reference.q),
            ("qdd of the run", &s.state.qdd, &reference.qdd),
        ] {
            let d = rel(a, b);
            assert!(d < 1e-9, "{at}: {what} differs by {d:e}");
        }
        for (p, r) in state.points.iter().zip(&reference.points) {
            let d = (p.acceleration - r.acceleration).norm() / r.acceleration.norm().max(1.0);
            assert!(d < 1e-9, "{at}: a point's acceleration differs by {d:e}");
        }
        assert!(
            config.residual < 1e-12,
            "{at}: residual {:e}",
            config.residual
        );
        assert!(reference_config.residual < 1e-12);
        // The second-order predictor alone (no earlier sample) converges to the same state.
        let second_order = StepFrom {
            earlier: None,
            ..from
        };
        if let Some((config, state)) = kin.chord_step(second_order, &targets, &rates, &accels) {
            for (what, a, b) in [
                ("q", &state.q, &reference.q),
                ("qd", &state.qd, &reference.qd),
                ("qdd", &state.qdd, &reference.qdd),
            ] {
                let d = rel(a, b);
                assert!(d < 1e-9, "{at}, second order: {what} differs by {d:e}");
            }
            assert!(config.residual < 1e-12, "{at}, second order");
        }
    }
    // The comparison exercised the fast path: all but the two steps from and to rest.
    assert!(
        taken + 3 >= samples.len(),
        "{name}: {taken} chord steps taken"
    );
}

/// The sample before `samples[i]` (the previous one of step i → i + 1), as the predictor's
/// third-order term: what the run passes from its third sample on.
fn earlier(samples: &[Sample], i: usize) -> Option<Earlier<'_>> {
    let j = i.checked_sub(1)?;
    Some(Earlier {
        qdd: &samples[j].state.qdd,
        dt: samples[i].t - samples[j].t,
    })
}

fn sparse(file: &str, params: &[&str]) -> Kinematics {
    let mut k = kinematics(file, params);
    k.engine = Engine::Sparse;
    k
}

#[test]
fn the_tsdam_ring_steps_as_path_following_does() {
    // 100 joints: the sparse solver by default, with the long loop round the ring segmented.
    compare(
        &kinematics("tsdam-ring.toml", &["units=4"]),
        "O#1",
        0.3,
        40,
        Profile::Quintic,
    );
}

#[test]
fn the_lazy_tongs_step_as_path_following_does() {
    compare(
        &kinematics("lazy-tongs.toml", &["n=30"]),
        "S",
        0.02,
        30,
        Profile::Cycloidal,
    );
}

#[test]
fn small_loops_step_as_path_following_does_on_the_sparse_solver() {
    compare(
        &sparse("four-bar.toml", &[]),
        "O2",
        1.0,
        40,
        Profile::Quintic,
    );
    compare(
        &sparse("slider-crank.toml", &[]),
        "O",
        1.0,
        40,
        Profile::Trapezoid,
    );
    // Spatial and overconstrained: the rows are dependent, the rates least squares.
    compare(
        &sparse("bennett.toml", &[]),
        "J1",
        0.5,
        40,
        Profile::Quintic,
    );
}

#[test]
fn a_step_longer_than_one_continuation_step_is_handed_back() {
    let k = sparse("four-bar.toml", &[]);
    let q = k.reference();
    let zeros = vec![0.0; q.len()];
    let from = StepFrom {
        q: &q,
        qd: &zeros,
        qdd: &zeros,
        dt: 0.01,
        earlier: None,
    };
    let beyond = 2.0 * k.options.max_step;
    assert!(k.chord_step(from, &[beyond], &[0.0], &[0.0]).is_none());
    // …and time_step then follows the path: the same answer as path following.
    let (c, _) = k.time_step(from, &[beyond], &[0.0], &[0.0]).unwrap();
    let (r, _) = k
        .position_and_motion(&q, &[beyond], &[0.0], &[0.0])
        .unwrap();
    assert!(rel(&c.q, &r.q) < 1e-12);
}

/// Every graph in `graphs/` that a motion can drive along its first input (on the sparse
/// solver, which the step needs): at every sample where the chord step is taken it agrees with
/// path following from the previous sample to 1e-9 in q, q̇, q̈ and every point's and body's
/// motion, and the run (one workspace across its steps) returns the fresh step's numbers
/// exactly. A graph whose motion stops (a singular configuration on the way) is compared on
/// the samples before it.
#[test]
fn every_graph_steps_as_path_following_does() {
    let mut graphs_stepped = 0;
    for file in graph_files() {
        let m = load_graph(&file, &[]);
        let Ok(mut k) = Kinematics::new(&m, &screwkit_graph::Topology::new(&m)) else {
            continue;
        };
        let Some(&input) = k.inputs.first() else {
            continue;
        };
        k.engine = Engine::Sparse;
        let spec = TrajectorySpec {
            input: k.model.freedoms[input].label.clone(),
            from: 0.0,
            to: 0.2,
            duration: 1.0,
            steps: 40,
            profile: Profile::Cycloidal,
        };
        let Ok(traj) = Trajectory::new(&k, spec) else {
            continue;
        };
        let samples = match traj.run(|_| {}) {
            Ok(s) => s,
            Err(e) => e.samples,
        };
        let kin = traj.kinematics();
        let mut taken = 0;
        for (i, pair) in samples.windows(2).enumerate() {
            let (prev, s) = (&pair[0], &pair[1]);
            let from = StepFrom {
                q: &prev.state.q,
                qd: &prev.state.qd,
                qdd: &prev.state.qdd,
                dt: s.t - prev.t,
                earlier: earlier(&samples, i),
            };
            let (targets, rates, accels) = ([s.input[0]], [s.input[1]], [s.input[2]]);
            let Some((_, state)) = kin.chord_step(from, &targets, &rates, &accels) else {
                continue;
            };
            let at = format!("{file}: sample {}", s.index);
            assert_eq!(s.state.q, state.q, "{at}: the run's q");
            assert_eq!(s.state.qdd, state.qdd, "{at}: the run's qdd");
            let Ok((_, reference)) =
                kin.position_and_motion(&prev.state.q, &targets, &rates, &accels)
            else {
                panic!("{at}: the chord step was taken where path following fails");
            };
            taken += 1;
            for (what, a, b) in [
                ("q", &state.q, &reference.q),
                ("qd", &state.qd, &reference.qd),
                ("qdd", &state.qdd, &reference.qdd),
            ] {
                let d = rel(a, b);
                assert!(d < 1e-9, "{at}: {what} differs by {d:e}");
            }
            for (p, r) in state.points.iter().zip(&reference.points) {
                for (what, a, b) in [
                    ("position", p.position, r.position),
                    ("velocity", p.velocity, r.velocity),
                    ("acceleration", p.acceleration, r.acceleration),
                ] {
                    let d = (a - b).norm() / b.norm().max(1.0);
                    assert!(d < 1e-9, "{at}: a point's {what} differs by {d:e}");
                }
            }
            for (p, r) in state.bodies.iter().zip(&reference.bodies) {
                let pose = (p.pose.rotation - r.pose.rotation).abs().max()
                    + (p.pose.translation - r.pose.translation).abs().max();
                let twist = (p.twist - r.twist).to_vector().abs().max()
                    / r.twist.to_vector().abs().max().max(1.0);
                let accel = (p.acceleration - r.acceleration).to_vector().abs().max()
                    / r.acceleration.to_vector().abs().max().max(1.0);
                assert!(
                    pose.max(twist).max(accel) < 1e-9,
                    "{at}: a body's pose, twist or acceleration differs ({pose:e}, {twist:e}, {accel:e})"
                );
            }
        }
        if taken > 0 {
            graphs_stepped += 1;
        }
    }
    // 12 of the 24 take chord steps: the others start at a singular configuration, have more
    // inputs than one drives, no loop (the pendulum), or an idle spin (the RSSR's coupler,
    // handed back by the pivot test: path following's dense fallback sets its rate to zero).
    assert!(graphs_stepped >= 12, "{graphs_stepped} graphs stepped");
}

/// Counts this thread's allocations (other tests of the binary run on other threads).
struct Counting;

thread_local! {
    static ALLOCATIONS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

// SAFETY: every call is forwarded to the system allocator unchanged; the counter is a
// const-initialised thread-local, which allocates nothing.
unsafe impl std::alloc::GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: std::alloc::Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { std::alloc::System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: std::alloc::Layout) {
        unsafe { std::alloc::System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: std::alloc::Layout, size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { std::alloc::System.realloc(ptr, layout, size) }
    }
}

#[global_allocator]
static COUNTING: Counting = Counting;

/// An interior step in a warm workspace allocates only what it returns: the configuration's
/// q, and the state's q, q̇, q̈, bodies and points (six vectors); every buffer of the
/// evaluations, the factorisation and the solves is the workspace's.
#[test]
fn an_interior_step_allocates_only_its_output() {
    let k = kinematics("tsdam-ring.toml", &["units=4"]);
    let spec = TrajectorySpec {
        input: "O#1".to_string(),
        from: 0.0,
        to: 0.3,
        duration: 1.0,
        steps: 100,
        profile: Profile::Quintic,
    };
    let traj = Trajectory::new(&k, spec).unwrap();
    let samples: Vec<_> = traj.samples().take(52).map(Result::unwrap).collect();
    let kin = traj.kinematics();
    let mut ws = kin.step_workspace().expect("the ring is solved sparse");
    let mut counts = Vec::new();
    for i in 48..51 {
        let (prev, s) = (&samples[i], &samples[i + 1]);
        let from = StepFrom {
            q: &prev.state.q,
            qd: &prev.state.qd,
            qdd: &prev.state.qdd,
            dt: s.t - prev.t,
            earlier: earlier(&samples, i),
        };
        let (targets, rates, accels) = ([s.input[0]], [s.input[1]], [s.input[2]]);
        let before = ALLOCATIONS.with(|c| c.get());
        let stepped = kin.chord_step_in(&mut ws, from, &targets, &rates, &accels);
        counts.push(ALLOCATIONS.with(|c| c.get()) - before);
        let (_, state) = stepped.expect("an interior step is a chord step");
        assert_eq!(state.q, s.state.q);
    }
    // The first step makes the factorisation at its start (its buffers exist already); the
    // others reuse the previous step's. None allocates beyond its output.
    assert!(
        counts.iter().all(|&c| c <= 6),
        "allocations per step: {counts:?}"
    );
}
