//! Property tests over random mechanisms: random spanning trees plus chords (single loops and
//! multi-loop graphs) with random joint kinds and random geometry, written out as graph-file
//! TOML text and run through the whole pipeline.
//!
//! - nothing panics: load → topology → mobility → finite mobility → a small solve (errors are
//!   fine, panics are not);
//! - the mobility (and rank) is invariant under a rigid motion of the whole file, under
//!   renaming and reordering of joints and bodies, under swapping a joint's two bodies with its
//!   axis reversed, and under a change of the ground body;
//! - solve → re-solve from the result returns the same configuration (to 1e-10).
//!
//! On swapping a joint's bodies: the joint's rate is the motion of `bodies[1]` relative to
//! `bodies[0]` about `+axis`, so with the bodies swapped the same physical joint has its axis
//! reversed. A helical joint's unit screw is (ω; p × ω + h ω); reversing ω with the same pitch h
//! gives exactly −(ω; p × ω + h ω), the same screw line run backwards, while negating h too would
//! make a screw of the other hand. So the pitch stays as written: handedness belongs to the
//! screw, not to the direction its axis is written in. A universal joint's first axis is on
//! `bodies[0]`'s side, so swapping its bodies swaps its two axes as well.
//!
//! Rank decisions are numerical: the invariance properties are checked only where the
//! original decision is trusted (no [`Mobility::rank_warning`] and a gap above 1e6), which
//! random geometry gives with overwhelming probability. Every property counts the cases it
//! could judge and fails below a stated floor (see [`check`]), so none can pass empty.

use nalgebra::{Rotation3, Unit, Vector3};
use proptest::prelude::*;
use proptest::sample::select;
use proptest::test_runner::{
    FileFailurePersistence, RngAlgorithm, RngSeed, TestCaseError, TestRunner,
};
use screwkit_graph::{Source, Topology, load};
use screwkit_kinematics::{DEFAULT_RANK_TOLERANCE, Kinematics, Mobility};
use std::sync::atomic::{AtomicUsize, Ordering};

const KINDS: [&str; 6] = [
    "revolute",
    "prismatic",
    "helical",
    "cylindrical",
    "universal",
    "spherical",
];

#[derive(Debug, Clone)]
struct JointSpec {
    id: String,
    kind: &'static str,
    bodies: [usize; 2],
    at: Vector3<f64>,
    axis: Vector3<f64>,
    /// Second axis of a universal joint.
    axis2: Vector3<f64>,
    pitch: f64,
}

#[derive(Debug, Clone)]
struct Spec {
    name: String,
    bodies: Vec<String>,
    ground: usize,
    joints: Vec<JointSpec>,
}

fn num(x: f64) -> String {
    // `{:?}` round-trips an f64 exactly and is valid TOML (`0.1`, `-2.5e-7`, `3.0`).
    format!("{x:?}")
}

fn vec3(v: &Vector3<f64>) -> String {
    format!("[{}, {}, {}]", num(v.x), num(v.y), num(v.z))
}

impl Spec {
    fn toml(&self) -> String {
        let mut out = format!(
            "name = \"{}\"\nground = \"{}\"\n",
            self.name, self.bodies[self.ground]
        );
        for j in &self.joints {
            out.push_str(&format!(
                "\n[[joint]]\nid = \"{}\"\nkind = \"{}\"\nbodies = [\"{}\", \"{}\"]\nat = {}\n",
                j.id,
                j.kind,
                self.bodies[j.bodies[0]],
                self.bodies[j.bodies[1]],
                vec3(&j.at)
            ));
            match j.kind {
                "spherical" => {}
                "universal" => {
                    out.push_str(&format!("axes = [{}, {}]\n", vec3(&j.axis), vec3(&j.axis2)))
                }
                _ => out.push_str(&format!("axis = {}\n", vec3(&j.axis))),
            }
            if j.kind == "helical" {
                out.push_str(&format!("pitch = {}\n", num(j.pitch)));
            }
        }
        out
    }

    fn freedoms(&self) -> usize {
        self.joints
            .iter()
            .map(|j| match j.kind {
                "cylindrical" | "universal" => 2,
                "spherical" => 3,
                _ => 1,
            })
            .sum()
    }

    /// Every point and direction moved by x ↦ R x + t (directions by R only).
    fn moved(&self, r: &Rotation3<f64>, t: &Vector3<f64>) -> Self {
        let mut s = self.clone();
        for j in &mut s.joints {
            j.at = r * j.at + t;
            j.axis = r * j.axis;
            j.axis2 = r * j.axis2;
        }
        s
    }

    /// Joints listed in the order `perm`, bodies and joints renamed (and so bodies renumbered
    /// by first mention, as the loader does).
    fn renamed_and_reordered(&self, perm: &[usize]) -> Self {
        let mut s = self.clone();
        s.joints = perm.iter().map(|&i| self.joints[i].clone()).collect();
        for (k, j) in s.joints.iter_mut().enumerate() {
            j.id = format!("renamed-{k}");
        }
        s.bodies = self
            .bodies
            .iter()
            .enumerate()
            .map(|(i, b)| format!("{b}-body{}", 7 * i + 3))
            .collect();
        s
    }

    /// Joint `i` with its bodies swapped and its axis reversed (pitch kept; a universal joint's
    /// axes swapped, each reversed).
    fn swapped(&self, i: usize) -> Self {
        let mut s = self.clone();
        let j = &mut s.joints[i];
        j.bodies.swap(0, 1);
        if j.kind == "universal" {
            std::mem::swap(&mut j.axis, &mut j.axis2);
            j.axis2 = -j.axis2;
        }
        j.axis = -j.axis;
        s
    }

    fn with_ground(&self, ground: usize) -> Self {
        let mut s = self.clone();
        s.ground = ground;
        s
    }
}

fn coord() -> impl Strategy<Value = f64> {
    -1.0..1.0f64
}

fn point() -> impl Strategy<Value = Vector3<f64>> {
    (coord(), coord(), coord()).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

/// A direction well away from zero.
fn direction() -> impl Strategy<Value = Vector3<f64>> {
    point().prop_map(|v| {
        if v.norm() < 0.2 {
            Vector3::new(0.3, -0.5, 0.8)
        } else {
            v
        }
    })
}

fn joint(kinds: &'static [&'static str]) -> impl Strategy<Value = JointSpec> {
    (
        select(kinds),
        point(),
        direction(),
        direction(),
        -0.3..0.3f64,
    )
        .prop_map(|(kind, at, axis, other, pitch)| {
            // A universal joint's second axis: perpendicular-ish to the first, never parallel.
            let mut axis2 = axis.cross(&other);
            if axis2.norm() < 0.1 * axis.norm() {
                axis2 = axis.cross(&Vector3::new(axis.y + 1.0, -axis.x, axis.z + 0.5));
            }
            JointSpec {
                id: String::new(),
                kind,
                bodies: [0, 0],
                at,
                axis,
                axis2,
                pitch,
            }
        })
}

/// A connected graph on `2..=max_bodies` bodies: a random spanning tree (body i joined to an
/// earlier body) plus `0..=max_chords` chords between random distinct bodies.
fn mechanism(
    max_bodies: usize,
    max_chords: usize,
    kinds: &'static [&'static str],
) -> impl Strategy<Value = Spec> {
    (2..=max_bodies)
        .prop_flat_map(move |n| {
            (
                Just(n),
                proptest::collection::vec(any::<prop::sample::Index>(), n - 1),
                proptest::collection::vec(
                    (any::<prop::sample::Index>(), any::<prop::sample::Index>()),
                    1..=max_chords.max(1),
                ),
                proptest::collection::vec(joint(kinds), n - 1 + max_chords.max(1)),
                any::<bool>(),
                0..n,
            )
        })
        .prop_map(|(n, parents, chords, joints, flip, ground)| {
            let mut pairs: Vec<[usize; 2]> = (1..n).map(|i| [parents[i - 1].index(i), i]).collect();
            for (a, b) in chords {
                let a = a.index(n);
                let b = (a + 1 + b.index(n - 1)) % n;
                pairs.push([a, b]);
            }
            let joints = pairs
                .into_iter()
                .zip(joints)
                .enumerate()
                .map(|(k, (mut bodies, mut j))| {
                    if flip && k % 2 == 1 {
                        bodies.swap(0, 1);
                    }
                    j.bodies = bodies;
                    j.id = format!("J{k}");
                    j
                })
                .collect();
            Spec {
                name: "random mechanism".to_string(),
                bodies: (0..n).map(|i| format!("B{i}")).collect(),
                ground,
                joints,
            }
        })
}

/// A single loop of 1–3-freedom joints with 7 freedoms in all: generically mobility 1, so one
/// input fixes it.
fn seven_freedom_loop() -> impl Strategy<Value = Spec> {
    const SOLVE_KINDS: [&str; 4] = ["revolute", "helical", "revolute", "universal"];
    proptest::collection::vec(joint(&SOLVE_KINDS), 7).prop_map(|mut pool| {
        let mut joints = Vec::new();
        let mut freedoms = 0;
        for mut j in pool.drain(..) {
            let f = if j.kind == "universal" { 2 } else { 1 };
            if freedoms + f > 7 {
                j.kind = "revolute";
            }
            freedoms += if j.kind == "universal" { 2 } else { 1 };
            joints.push(j);
            if freedoms == 7 {
                break;
            }
        }
        let n = joints.len();
        for (k, j) in joints.iter_mut().enumerate() {
            j.bodies = [k, (k + 1) % n];
            j.id = format!("J{k}");
        }
        Spec {
            name: "random 7-freedom loop".to_string(),
            bodies: (0..n).map(|i| format!("B{i}")).collect(),
            ground: 0,
            joints,
        }
    })
}

fn mobility_of(spec: &Spec) -> Mobility {
    let text = spec.toml();
    let m = load(&Source::new("random.toml", text.clone()), &[])
        .unwrap_or_else(|e| panic!("a generated file is valid: {e}\n{text}"));
    let t = Topology::new(&m);
    Mobility::at_reference(
        &m,
        &t,
        DEFAULT_RANK_TOLERANCE,
        screwkit_kinematics::Par::Seq,
    )
    .unwrap_or_else(|e| panic!("mobility of a generated file: {e}\n{text}"))
}

/// Whether a rank decision is clear enough that roundoff cannot move it.
fn trusted(m: &Mobility) -> bool {
    m.rank_warning().is_none() && m.gap() > 1e6
}

fn rotation() -> impl Strategy<Value = Rotation3<f64>> {
    (direction(), -std::f64::consts::PI..std::f64::consts::PI)
        .prop_map(|(axis, angle)| Rotation3::from_axis_angle(&Unit::new_normalize(axis), angle))
}

fn same_mobility(a: &Mobility, b: &Mobility, what: &str, spec: &Spec) -> Result<(), TestCaseError> {
    prop_assert_eq!(
        (a.rank, a.mobility, a.freedoms, a.loops),
        (b.rank, b.mobility, b.freedoms, b.loops),
        "{} changed the mobility of\n{}",
        what,
        spec.toml()
    );
    Ok(())
}

/// The RNG seed of every property here: CI runs are deterministic. `PROPTEST_RNG_SEED=<u64>`
/// explores other cases; a failing case is persisted next to this file
/// (`properties.proptest-regressions`, committed) and replayed first on every run.
const SEED: u64 = 0x5c12_e0c1;

fn config(cases: u32) -> ProptestConfig {
    let mut c = ProptestConfig::with_cases(cases);
    if std::env::var_os("PROPTEST_RNG_SEED").is_none() {
        c.rng_seed = RngSeed::Fixed(SEED);
    }
    // The seed means these cases only with this generator.
    c.rng_algorithm = RngAlgorithm::ChaCha;
    c.failure_persistence = Some(Box::new(FileFailurePersistence::WithSource(
        "proptest-regressions",
    )));
    c.source_file = Some(file!());
    c
}

/// Runs `property` on `cases` generated cases. It returns whether the case exercised the
/// property (`Ok(false)`: a case it legitimately cannot judge, such as an untrusted rank
/// decision or a named solver failure). Fails on a failing case, and when fewer than `floor`
/// of the cases were exercised: a property judged on no case at all would pass empty.
fn check<S>(
    what: &str,
    cases: u32,
    floor: f64,
    strategy: S,
    property: impl Fn(S::Value) -> Result<bool, TestCaseError>,
) where
    S: Strategy,
    S::Value: std::fmt::Debug,
{
    let (run, exercised) = (AtomicUsize::new(0), AtomicUsize::new(0));
    let mut runner = TestRunner::new(config(cases));
    let result = runner.run(&strategy, |value| {
        run.fetch_add(1, Ordering::Relaxed);
        if property(value)? {
            exercised.fetch_add(1, Ordering::Relaxed);
        }
        Ok(())
    });
    if let Err(e) = result {
        panic!("{what}: {e}");
    }
    let (run, exercised) = (run.into_inner(), exercised.into_inner());
    assert!(
        exercised as f64 >= floor * run as f64,
        "{what}: exercised on {exercised} of {run} cases, below the floor {floor}"
    );
}

/// Load → topology → mobility → finite mobility → a small solve never panics. Errors are
/// fine; but at least 35% of the cases must get as far as a solved configuration and its
/// motion, or the solve half of the property is not being tested. About 45% of random 2–6-body
/// graphs with chords are rigid (mobility 0: nothing to drive) and nearly every mobile one
/// solves: measured 52 of 96 with this seed, 43–58 with five others (mean 0.54, σ ≈ 0.05), so
/// 0.35 is about four σ below the mean.
#[test]
fn random_mechanisms_never_panic() {
    let strategy = (
        mechanism(6, 3, &KINDS),
        -0.3..0.3f64,
        any::<prop::sample::Index>(),
    );
    check(
        "never panic",
        96,
        0.35,
        strategy,
        |(spec, target, input)| {
            let text = spec.toml();
            let m =
                load(&Source::new("random.toml", text), &[]).expect("generated files are valid");
            let t = Topology::new(&m);
            let mob = Mobility::at_reference(
                &m,
                &t,
                DEFAULT_RANK_TOLERANCE,
                screwkit_kinematics::Par::Seq,
            );
            prop_assert!(mob.is_ok());
            let mob = mob.unwrap();
            prop_assert_eq!(mob.freedoms, spec.freedoms());
            prop_assert_eq!(mob.mobility + mob.rank, mob.freedoms);
            let _ = mob.rank_warning();
            let _ = screwkit_kinematics::singular::at_reference(&m, &t, DEFAULT_RANK_TOLERANCE);
            let Ok(mut k) = Kinematics::new(&m, &t) else {
                return Ok(false);
            };
            // Drive the freedoms in turn from a random one until one moves the mechanism:
            // a random single freedom is often locked (a rigid part of the graph), and each
            // refusal is one more error path that must not panic.
            let n = k.model.freedom_count();
            let first = input.index(n);
            for f in (0..n).map(|i| (first + i) % n) {
                let label = k.model.freedoms[f].label.clone();
                if k.set_inputs(&[label]).is_err() {
                    continue;
                }
                let Ok(c) = k.position(&k.reference(), &[target]) else {
                    continue;
                };
                prop_assert!(c.q.iter().all(|x| x.is_finite()));
                let _ = k.motion(&c.q, &[1.0], &[0.0]);
                return Ok(true);
            }
            Ok(false)
        },
    );
}

/// Invariance properties are judged where the original rank decision is trusted; random
/// geometry gives that with overwhelming probability (96 of 96 with this seed and with five
/// others), so at least 90% of the cases must be judged.
const TRUSTED_FLOOR: f64 = 0.9;

/// A rigid motion of the whole file (every `at`, axis) leaves the mobility unchanged.
#[test]
fn mobility_is_invariant_under_rigid_motion() {
    let strategy = (
        mechanism(6, 3, &KINDS),
        rotation(),
        (-10.0..10.0f64, -10.0..10.0f64, -10.0..10.0f64),
    );
    check(
        "rigid motion",
        96,
        TRUSTED_FLOOR,
        strategy,
        |(spec, r, t)| {
            let before = mobility_of(&spec);
            if !trusted(&before) {
                return Ok(false);
            }
            let moved = spec.moved(&r, &Vector3::new(t.0, t.1, t.2));
            same_mobility(&before, &mobility_of(&moved), "a rigid motion", &spec)?;
            Ok(true)
        },
    );
}

/// Renaming and reordering joints and bodies leaves the mobility unchanged.
#[test]
fn mobility_is_invariant_under_renaming_and_reordering() {
    let strategy = (
        mechanism(6, 3, &KINDS),
        proptest::collection::vec(any::<u32>(), 16),
    );
    check("renaming", 96, TRUSTED_FLOOR, strategy, |(spec, seed)| {
        let before = mobility_of(&spec);
        if !trusted(&before) {
            return Ok(false);
        }
        let mut perm: Vec<usize> = (0..spec.joints.len()).collect();
        perm.sort_by_key(|&i| seed[i % seed.len()].wrapping_mul(i as u32 + 1));
        let other = spec.renamed_and_reordered(&perm);
        same_mobility(
            &before,
            &mobility_of(&other),
            "renaming and reordering",
            &spec,
        )?;
        Ok(true)
    });
}

/// Swapping a joint's two bodies with its axis reversed (pitch kept) leaves the mobility
/// unchanged.
#[test]
fn mobility_is_invariant_under_swapped_bodies() {
    let strategy = (mechanism(6, 3, &KINDS), any::<prop::sample::Index>());
    check(
        "swapped bodies",
        96,
        TRUSTED_FLOOR,
        strategy,
        |(spec, which)| {
            let before = mobility_of(&spec);
            if !trusted(&before) {
                return Ok(false);
            }
            let swapped = spec.swapped(which.index(spec.joints.len()));
            same_mobility(
                &before,
                &mobility_of(&swapped),
                "swapping a joint's bodies",
                &spec,
            )?;
            Ok(true)
        },
    );
}

/// Any body may be the ground: the cycle space, and so the rank, is the same.
#[test]
fn mobility_is_invariant_under_a_change_of_ground() {
    let strategy = (mechanism(6, 3, &KINDS), any::<prop::sample::Index>());
    check(
        "change of ground",
        96,
        TRUSTED_FLOOR,
        strategy,
        |(spec, ground)| {
            let before = mobility_of(&spec);
            if !trusted(&before) {
                return Ok(false);
            }
            let other = spec.with_ground(ground.index(spec.bodies.len()));
            same_mobility(&before, &mobility_of(&other), "changing the ground", &spec)?;
            Ok(true)
        },
    );
}

/// Solving, then solving again from the result to the same targets, returns the same
/// configuration. Random geometry may put a singularity or the workspace boundary within 0.25
/// of the reference (the loop's input near a turning point: "workspace boundary"): a named
/// solver failure is not a property violation, but at least 60% of the loops must solve, or
/// the property would be judged on too few. Measured 77 of 96 with this seed and 73–80 with
/// five others (mean 0.8, σ ≈ 0.04): 0.6 is about four σ below.
#[test]
fn re_solving_from_a_solution_returns_it() {
    let strategy = (seven_freedom_loop(), -0.25..0.25f64);
    check("re-solve", 96, 0.6, strategy, |(spec, target)| {
        let text = spec.toml();
        let m = load(&Source::new("loop.toml", text.clone()), &[]).expect("valid");
        let t = Topology::new(&m);
        let mut k = Kinematics::new(&m, &t).expect("model");
        let first = k.model.freedoms[0].label.clone();
        k.set_inputs(&[first]).expect("an input");
        let Ok(c) = k.position(&k.reference(), &[target]) else {
            return Ok(false);
        };
        prop_assert!(c.residual < 1e-9, "residual {} of\n{}", c.residual, text);
        prop_assert!((c.q[0] - target).abs() < 1e-12);
        let again = k
            .position(&c.q, &[target])
            .expect("re-solve from a solution");
        let d =
            c.q.iter()
                .zip(&again.q)
                .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
        prop_assert!(d <= 1e-10, "re-solve moved by {d:e}\n{text}");
        Ok(true)
    });
}

/// The helical pitch stays with the screw: reversing the axis with the pitch kept gives the
/// negated unit screw (same line, same hand), while negating the pitch too gives another screw.
#[test]
fn a_reversed_helical_axis_keeps_its_pitch() {
    let base = |axis: &str, pitch: &str| {
        format!(
            "name = \"h\"\nground = \"a\"\n[[joint]]\nid = \"H\"\nkind = \"helical\"\n\
             bodies = [\"a\", \"b\"]\nat = [0.1, 0.2, 0.3]\naxis = {axis}\npitch = {pitch}\n"
        )
    };
    let twist = |text: String| {
        let m = load(&Source::new("h.toml", text), &[]).unwrap();
        m.joint_twists::<f64>(&m.param_values_f64()).unwrap()[0][0]
    };
    let forward = twist(base("[0, 0, 1]", "0.05"));
    let reversed = twist(base("[0, 0, -1]", "0.05"));
    let other_hand = twist(base("[0, 0, -1]", "-0.05"));
    assert!((forward.w + reversed.w).norm() < 1e-15);
    assert!((forward.v + reversed.v).norm() < 1e-15);
    assert!((forward.v + other_hand.v).norm() > 0.05);
}
