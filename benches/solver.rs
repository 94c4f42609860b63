//! The loop solver as the mechanism grows: mobility, one position solve, velocity plus
//! acceleration, and a 1,000-step trajectory.
//!
//! Families (both from `graphs/`, sized by a param):
//! - `tsdam-ring`: the TSDAM ring of `graphs/tsdam-ring.toml`, `units` = N (25N joints,
//!   9N + 1 loops, one of them round the ring), at N = 12, 20, 24, 48, 96, 200 (20 and 200
//!   are the 500- and 5,000-joint sizes of the peer comparison in `benches/peers/`);
//! - `scissor-chain`: the lazy tongs of `graphs/lazy-tongs.toml`, `n` = cells (3n + 1 joints,
//!   n loops), from 10 to 10,000 cells.
//!
//! Tasks (the same as the peers'):
//! - `mobility`: the rank decision at the reference ([`Mobility::at_reference`]) — load and
//!   topology excluded — on one thread (`Par::Seq`) as `screwkit mobility` runs it (on 2 cores
//!   the pool's threads cost more than they give at these sizes: 8.1 ms on `Par::rayon(0)`
//!   against 4.8 ms on one thread at 500 joints, before issue 15's second round);
//! - `position`: one Newton corrector from the reference with the input moved by 0.01 (rad or
//!   m; `Family::step`), to a conditioned residual of 1e-12; the sparse structure (symbolic
//!   analysis) is built once outside the loop, as every solve after the first reuses it;
//!   on one thread, as `screwkit solve` (the other groups use every thread of the pool);
//! - `motion`: velocity and acceleration at a solved configuration (evaluate the loops, factor,
//!   two solves), on one thread as `screwkit motion`;
//! - `trajectory1000`: the input follows the quintic profile from 0 to `TRAVEL` over 1 s, 1,001
//!   samples, each with position (continuation from the previous sample), velocity and
//!   acceleration of every joint, body and point ([`Trajectory::run`], what `screwkit
//!   simulate` computes before writing CSV), up to 200 ring units and 1,000 chain cells;
//! - `trajectory10`: 10 steps with the same average input increment, at every size: the cost
//!   per step up to 50,000 joints (the first steps, from rest, are path following's);
//! - `step`: 10 interior time steps of the ring's 1,000-step motion at 500, 5,000 and 50,000
//!   joints ([`Kinematics::time_step_in`] in one workspace): the step's own cost per joint;
//! - `dynamics`: `trajectory10` on the ring up to 48 units, `kinematics` alone and
//!   `with-dynamics` (each sample's drive force and energies, [`InverseDynamics::at`], what
//!   `screwkit simulate --dynamics` adds): the ratio is the cost of the inverse dynamics.
//!
//! Run: `cargo bench --bench solver` (all; about 15 minutes on 2 cores), or a part, e.g.
//! `cargo bench --bench solver -- 'trajectory1000/tsdam-ring/(20|200)$'`.
//! `SCREWKIT_BENCH_MAX_JOINTS` (default 60 000) skips larger sizes.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use screwkit_graph::{ParamOverride, Source, Topology, load};
use screwkit_kinematics::SparseStructure;
use screwkit_kinematics::engine;
use screwkit_kinematics::{
    DEFAULT_RANK_TOLERANCE, Earlier, InverseDynamics, Kinematics, MassModel, MassProperties,
    Mobility, Par, Profile, StepFrom, Trajectory, TrajectorySpec,
};
use std::hint::black_box;
use std::time::Duration;

struct Family {
    name: &'static str,
    file: &'static str,
    param: &'static str,
    sizes: &'static [usize],
    /// Joints for a size (closed form from the file's header).
    joints: fn(usize) -> usize,
    /// The input's increment for `position` and its travel for `trajectory1000`.
    step: f64,
    travel: f64,
    /// Largest size for `trajectory1000` (10 samples of it must fit in minutes).
    trajectory_max: usize,
    /// Largest size for `motion` and `trajectory10`: the 10 000-cell lazy tongs are too
    /// ill-conditioned for the normal equations (relative residual 1e-5) and their sparse QR
    /// is above `QR_MEMORY`; the solver says so and stops (see benches/README.md).
    motion_max: usize,
}

const FAMILIES: &[Family] = &[
    Family {
        name: "tsdam-ring",
        file: "tsdam-ring.toml",
        param: "units",
        sizes: &[4, 12, 20, 24, 48, 96, 200, 2000],
        joints: |n| 25 * n,
        step: 0.01,
        travel: 0.3,
        trajectory_max: 200,
        motion_max: usize::MAX,
    },
    Family {
        name: "scissor-chain",
        file: "lazy-tongs.toml",
        param: "n",
        sizes: &[10, 100, 1000, 10_000],
        joints: |n| 3 * n + 1,
        // The slider S, in metres: 0.01 m opens the 30° cells to about 44°.
        step: 0.001,
        travel: 0.01,
        trajectory_max: 1000,
        motion_max: 1000,
    },
];

fn max_joints() -> usize {
    std::env::var("SCREWKIT_BENCH_MAX_JOINTS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(60_000)
}

fn mechanism(f: &Family, size: usize) -> (screwkit_graph::Mechanism, Kinematics) {
    let path = format!("{}/graphs/{}", env!("CARGO_MANIFEST_DIR"), f.file);
    let text = std::fs::read_to_string(&path).expect("graph file");
    let over = ParamOverride::parse(&format!("{}={size}", f.param)).expect("param");
    let m = load(&Source::new(f.file, text), &[over]).expect("loads");
    let mut k = Kinematics::new(&m, &Topology::new(&m)).expect("model");
    // faer's default: every thread of the rayon pool (the CLI passes one).
    k.options.par = screwkit_kinematics::Par::rayon(0);
    (m, k)
}

/// The options `screwkit solve` and `screwkit motion` solve with: one thread
/// ([`SolverOptions::par`](screwkit_kinematics::SolverOptions::par)'s default). At 500 and
/// 5,000 joints `Par::rayon(0)` takes the same CPU time for one solve within the noise
/// (benches/README.md has the figures).
fn as_the_cli(mut k: Kinematics) -> Kinematics {
    k.options.par = Par::Seq;
    k
}

/// Sample counts and times that keep the whole run in minutes: big sizes get 10 samples.
fn configure<'a>(
    c: &'a mut Criterion,
    group: &str,
) -> criterion::BenchmarkGroup<'a, criterion::measurement::WallTime> {
    let mut g = c.benchmark_group(group);
    g.sample_size(10);
    g.warm_up_time(Duration::from_millis(500));
    g.measurement_time(Duration::from_secs(3));
    g
}

fn bench_mobility(c: &mut Criterion) {
    let mut g = configure(c, "mobility");
    for f in FAMILIES {
        for &n in f.sizes.iter().filter(|&&n| (f.joints)(n) <= max_joints()) {
            let (m, _) = mechanism(f, n);
            let t = Topology::new(&m);
            g.bench_with_input(BenchmarkId::new(f.name, n), &n, |b, _| {
                b.iter(|| {
                    black_box(
                        Mobility::at_reference(&m, &t, DEFAULT_RANK_TOLERANCE, Par::Seq).unwrap(),
                    )
                })
            });
        }
    }
    g.finish();
}

fn bench_position(c: &mut Criterion) {
    let mut g = configure(c, "position");
    for f in FAMILIES {
        for &n in f.sizes.iter().filter(|&&n| (f.joints)(n) <= max_joints()) {
            let k = as_the_cli(mechanism(f, n).1);
            let passive: Vec<usize> = (0..k.model.freedom_count())
                .filter(|&x| !k.inputs.contains(&screwkit_graph::FreedomId::new(x)))
                .collect();
            let st = SparseStructure::new(&k.model, &passive)
                .expect("sparse structure")
                .with_par(k.options.par);
            let mut q = k.reference();
            q[k.inputs[0]] = f.step;
            g.bench_with_input(BenchmarkId::new(f.name, n), &n, |b, _| {
                b.iter(|| {
                    let c = engine::newton(&st, &k.model, &k.geometry, q.clone(), &k.options)
                        .map_err(|(_, e)| e)
                        .expect("converges");
                    black_box(c.q)
                })
            });
        }
    }
    g.finish();
}

fn bench_motion(c: &mut Criterion) {
    let mut g = configure(c, "motion");
    for f in FAMILIES {
        for &n in f
            .sizes
            .iter()
            .filter(|&&n| (f.joints)(n) <= max_joints() && n <= f.motion_max)
        {
            let k = as_the_cli(mechanism(f, n).1);
            let q = k.position(&k.reference(), &[f.step]).expect("solves").q;
            g.bench_with_input(BenchmarkId::new(f.name, n), &n, |b, _| {
                b.iter(|| black_box(k.motion(&q, &[1.0], &[0.5]).expect("motion")))
            });
        }
    }
    g.finish();
}

/// A quintic motion of `steps` steps whose travel is `steps`/1000 of the family's: the same
/// average input increment per step as the 1,000-step run.
fn run_trajectory(c: &mut Criterion, group: &str, steps: usize, limit: fn(&Family) -> usize) {
    let mut g = configure(c, group);
    for f in FAMILIES {
        for &n in f
            .sizes
            .iter()
            .filter(|&&n| (f.joints)(n) <= max_joints() && n <= limit(f))
        {
            let (_, k) = mechanism(f, n);
            let spec = TrajectorySpec {
                input: k.model.freedoms[k.inputs[0]].label.clone(),
                from: 0.0,
                to: f.travel * steps as f64 / 1000.0,
                duration: steps as f64 / 1000.0,
                steps,
                profile: Profile::Quintic,
            };
            let traj = Trajectory::new(&k, spec).expect("valid trajectory");
            g.bench_with_input(BenchmarkId::new(f.name, n), &n, |b, _| {
                b.iter(|| black_box(traj.run(|_| {}).expect("runs").len()))
            });
        }
    }
    g.finish();
}

fn bench_trajectory(c: &mut Criterion) {
    run_trajectory(c, "trajectory1000", 1000, |f| f.trajectory_max);
}

fn bench_trajectory_steps(c: &mut Criterion) {
    run_trajectory(c, "trajectory10", 10, |f| f.motion_max);
}

/// Interior samples of the 1,000-step motion at which `step` starts, and how many it takes.
const STEP_FROM: usize = 100;
const STEP_COUNT: usize = 10;

/// `step`: 10 consecutive time steps in the middle of the ring's 1,000-step motion
/// ([`Kinematics::time_step_in`] from sample 100's state, one workspace), without the
/// approach and the steps from rest that path following takes: the cost per step that
/// `trajectory1000` is made of, at 500, 5,000 and 50,000 joints (the flat-cost claim of
/// benches/README.md divides it by the joints).
fn bench_step(c: &mut Criterion) {
    let mut g = configure(c, "step");
    let f = &FAMILIES[0];
    for &n in [20, 200, 2000]
        .iter()
        .filter(|&&n| (f.joints)(n) <= max_joints())
    {
        let (_, k) = mechanism(f, n);
        let spec = TrajectorySpec {
            input: k.model.freedoms[k.inputs[0]].label.clone(),
            from: 0.0,
            to: f.travel,
            duration: 1.0,
            steps: 1000,
            profile: Profile::Quintic,
        };
        let traj = Trajectory::new(&k, spec).expect("valid trajectory");
        let mut samples = traj.samples().skip(STEP_FROM - 1);
        let before = samples.next().expect("a sample").expect("the motion runs");
        let start = samples.next().expect("a sample").expect("the motion runs");
        let k = traj.kinematics();
        let mut workspace = k.step_workspace();
        g.bench_with_input(BenchmarkId::new(f.name, n), &n, |b, _| {
            b.iter(|| {
                let (mut q, mut qd, mut qdd, mut t) = (
                    start.state.q.clone(),
                    start.state.qd.clone(),
                    start.state.qdd.clone(),
                    start.t,
                );
                let mut earlier = (before.state.qdd.clone(), before.t);
                for i in STEP_FROM + 1..=STEP_FROM + STEP_COUNT {
                    let (_, input) = traj.input_at(i);
                    let from = StepFrom {
                        q: &q,
                        qd: &qd,
                        qdd: &qdd,
                        dt: traj.time(i) - t,
                        earlier: Some(Earlier {
                            qdd: &earlier.0,
                            dt: t - earlier.1,
                        }),
                    };
                    let (_, s) = k
                        .time_step_in(&mut workspace, from, &[input[0]], &[input[1]], &[input[2]])
                        .expect("steps");
                    earlier = (std::mem::replace(&mut qdd, s.qdd), t);
                    (q, qd, t) = (s.q, s.qd, traj.time(i));
                }
                black_box(q)
            })
        });
    }
    g.finish();
}

/// Every body 1 kg at its first anchor with a small spherical inertia, gravity along −z: the
/// cost of the inverse dynamics does not depend on the numbers.
fn unit_masses(m: &screwkit_graph::Mechanism) -> InverseDynamics {
    let at = m
        .joint_positions::<f64>(&m.param_values_f64())
        .expect("points");
    let mut mass = MassModel::massless(m.bodies.len());
    for (j, joint) in m.joints.iter().enumerate() {
        let b = joint.bodies[1];
        if mass.bodies[b].is_massless() {
            mass.bodies[b] = MassProperties {
                mass: 1.0,
                com: at[j],
                inertia: nalgebra::Matrix3::identity() * 1e-3,
            };
        }
    }
    mass.gravity = nalgebra::Vector3::new(0.0, 0.0, -9.81);
    InverseDynamics::with_mass(m, mass).expect("mass model")
}

/// `trajectory10` with and without the inverse dynamics of every sample (drive force, energies):
/// what `simulate --dynamics` adds to `simulate`.
fn bench_dynamics(c: &mut Criterion) {
    let mut g = configure(c, "dynamics");
    let f = &FAMILIES[0];
    for &n in f.sizes.iter().filter(|&&n| n <= 48) {
        let (m, k) = mechanism(f, n);
        let inv = unit_masses(&m);
        let spec = TrajectorySpec {
            input: k.model.freedoms[k.inputs[0]].label.clone(),
            from: 0.0,
            to: f.travel / 100.0,
            duration: 0.01,
            steps: 10,
            profile: Profile::Quintic,
        };
        let traj = Trajectory::new(&k, spec).expect("valid trajectory");
        g.bench_with_input(BenchmarkId::new("kinematics", n), &n, |b, _| {
            b.iter(|| black_box(traj.run(|_| {}).expect("runs").len()))
        });
        g.bench_with_input(BenchmarkId::new("with-dynamics", n), &n, |b, _| {
            b.iter(|| {
                let mut tau = 0.0;
                traj.run(|s| tau += inv.at(traj.kinematics(), &s.state).expect("dynamics").tau[0])
                    .expect("runs");
                black_box(tau)
            })
        });
    }
    g.finish();
}

criterion_group!(
    benches,
    bench_dynamics,
    bench_mobility,
    bench_position,
    bench_motion,
    bench_trajectory_steps,
    bench_step,
    bench_trajectory
);
criterion_main!(benches);
