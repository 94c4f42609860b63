//! Compliant joint wrenches of moving overconstrained mechanisms against computations that share
//! nothing with the frame solver: a rigid coupler on three parallel links of different axial
//! stiffness (the split from two equations of statics and Hooke's law, written out here), the
//! rigid-body reactions where they are determinate, and every body's equilibrium on Bennett's
//! linkage in motion.

use nalgebra::{Matrix2, Vector2, Vector3};
use screwkit_graph::{Mechanism, Source, load};
use screwkit_kinematics::dynamics::InverseDynamics;
use screwkit_kinematics::{Kinematics, MotionState};
use screwkit_structure::reactions::{CompliantReactions, compliant_reactions};
use screwkit_test_support::{kinematics_of, read_graph};
use std::f64::consts::PI;

const E: f64 = 70e9;
const L: f64 = 1.0;
/// The links' x positions, unevenly spaced.
const X: [f64; 3] = [0.0, 0.4, 1.0];

/// A coupler on three parallel vertical links of length L (the planar double parallelogram:
/// one redundant constraint in the plane, six out of it), made rigid by its fourth anchor Q off
/// the line of its pins; a bob hangs from Q on a revolute, a second input. Links massless, solid
/// sections of diameters `d`; coupler mass `mc` at `xc`, the bob `mb` at `xb`.
fn triple_parallelogram(d: [f64; 3], mc: f64, xc: f64, mb: f64, xb: f64) -> Mechanism {
    let mut t = String::from("name = \"triple parallelogram\"\nground = \"frame\"\n");
    for (i, x) in X.iter().enumerate() {
        let n = i + 1;
        t.push_str(&format!(
            "\n[[joint]]\nid = \"A{n}\"\nkind = \"revolute\"\nbodies = [\"frame\", \"l{n}\"]\n\
             at = [{x}, 0, 0]\naxis = [0, 0, 1]\n\
             \n[[joint]]\nid = \"C{n}\"\nkind = \"revolute\"\nbodies = [\"l{n}\", \"coupler\"]\n\
             at = [{x}, {L}, 0]\naxis = [0, 0, 1]\n"
        ));
    }
    t.push_str(&format!(
        "\n[[joint]]\nid = \"Q\"\nkind = \"revolute\"\nbodies = [\"coupler\", \"bob\"]\n\
         at = [0.5, {}, 0]\naxis = [0, 0, 1]\n\
         \n[input]\njoints = [\"A1\", \"Q\"]\n\
         \n[[body]]\nid = \"coupler\"\nmass = {mc}\ncom = [{xc}, {}, 0]\ninertia = [0.1, 0.2, 0.3, 0, 0, 0]\n\
         \n[[body]]\nid = \"bob\"\nmass = {mb}\ncom = [{xb}, {}, 0]\ninertia = [0.01, 0.01, 0.01, 0, 0, 0]\n\
         \n[dynamics]\ngravity = [0, -9.80665, 0]\n\
         \n[structure]\nmaterial = {{ E = {E}, nu = 0.3, rho = 2700 }}\nelements = 2\n",
        L + 0.2,
        L + 0.1,
        L - 0.3,
    ));
    for (i, di) in d.iter().enumerate() {
        t.push_str(&format!(
            "\n[[structure.section]]\nbodies = [\"l{}\"]\nsection = {{ solid = {{ diameter = {di} }} }}\n",
            i + 1
        ));
    }
    t.push_str("\n[[structure.section]]\nsection = { solid = { diameter = 0.05 } }\n");
    load(&Source::new("triple-parallelogram.toml", t), &[]).unwrap_or_else(|e| panic!("{e}"))
}

struct Solved {
    k: Kinematics,
    inv: InverseDynamics,
    state: MotionState,
    rigid: screwkit_kinematics::dynamics::Reactions,
    drive: screwkit_kinematics::dynamics::DriveState,
    compliant: CompliantReactions,
}

fn solve(m: &Mechanism, input: &[f64], rate: &[f64], acc: &[f64]) -> Solved {
    let k = kinematics_of(m);
    let c = k.position(&k.reference(), input).expect("assembles");
    let state = k.motion(&c.q, rate, acc).expect("moves");
    let inv = InverseDynamics::new(m).unwrap();
    let drive = inv.at(&k, &state).unwrap();
    let rigid = inv.reactions(&k, &state, &drive).unwrap();
    let compliant = compliant_reactions(m, &k, &inv, &state, &drive, &rigid).unwrap();
    Solved {
        k,
        inv,
        state,
        rigid,
        drive,
        compliant,
    }
}

/// Rigid coupler on axial springs k_i = E A_i / L (the links' top pins free to turn, the
/// bottom of link 1 held, which no vertical load bends): the coupler sinks by d and turns by
/// θ, pin i by d + θ x_i, and Σ N_i = P, Σ N_i x_i = P x̄ give the compressions N_i.
fn spring_split(d: [f64; 3], p: f64, xbar: f64) -> [f64; 3] {
    let k: Vec<f64> = d.iter().map(|di| E * PI * di * di / 4.0 / L).collect();
    let (s0, s1, s2) = (
        k.iter().sum::<f64>(),
        (0..3).map(|i| k[i] * X[i]).sum::<f64>(),
        (0..3).map(|i| k[i] * X[i] * X[i]).sum::<f64>(),
    );
    let sol = Matrix2::new(s0, s1, s1, s2)
        .lu()
        .solve(&Vector2::new(p, p * xbar))
        .unwrap();
    std::array::from_fn(|i| k[i] * (sol[0] + sol[1] * X[i]))
}

fn by<'a>(
    c: &'a CompliantReactions,
    id: &str,
) -> &'a screwkit_structure::reactions::CompliantReaction {
    c.joints.iter().find(|j| j.joint == id).unwrap()
}

#[test]
fn parallel_links_share_the_weight_in_proportion_to_their_axial_stiffness() {
    let g = 9.80665;
    for (d, mc, xc, mb, xb) in [
        // Identical links (the spacing is uneven, so not a third each), then two unequal sets
        // with a bob off the coupler's centre of mass.
        ([0.02, 0.02, 0.02], 50.0, 0.5, 0.0, 0.5),
        ([0.01, 0.03, 0.02], 50.0, 0.3, 5.0, 0.8),
        ([0.03, 0.015, 0.01], 20.0, 0.9, 8.0, 0.1),
    ] {
        let m = triple_parallelogram(d, mc, xc, mb, xb);
        let s = solve(&m, &[0.0, 0.0], &[0.0, 0.0], &[0.0, 0.0]);
        assert_eq!(s.rigid.states, 7, "1 in the plane, 6 out of it");
        let p = (mc + mb) * g;
        let xbar = (mc * xc + mb * xb) / (mc + mb);
        let want = spring_split(d, p, xbar);
        for (i, n) in want.iter().enumerate() {
            for id in [format!("A{}", i + 1), format!("C{}", i + 1)] {
                let r = by(&s.compliant, &id);
                let err = (r.force - Vector3::new(0.0, *n, 0.0)).norm() / p;
                // Hooke's axial law is exact for the frame elements: roundoff only.
                assert!(
                    err < 1e-9,
                    "{id}: {:?} vs N = {n} (relative {err:.1e})",
                    r.force
                );
            }
        }
        // The minimum-norm rigid solution is a different member of the family (unless the
        // stiffness happens to be the metric it minimises).
        if d[0] != d[1] {
            let rigid: f64 = (0..3)
                .map(|i| {
                    (s.rigid.joints[m.joint_index(&format!("C{}", i + 1)).unwrap()]
                        .force
                        .y
                        - want[i])
                        .abs()
                })
                .fold(0.0, f64::max);
            assert!(
                rigid > 1e-3 * p,
                "minimum norm off the compliant split by {rigid:e}"
            );
        }
    }
}

#[test]
fn determinate_joints_are_the_rigid_body_ones_and_every_body_balances() {
    let m = triple_parallelogram([0.01, 0.03, 0.02], 30.0, 0.3, 6.0, 0.8);
    // Moving: inertia, Coriolis and weight all load the joints.
    let s = solve(&m, &[0.3, -0.4], &[1.5, 2.0], &[-3.0, 4.0]);
    let q = m.joint_index("Q").unwrap();
    assert!(
        s.rigid.joints[q].determinate,
        "the bob's pivot is a tree joint"
    );
    let scale = s
        .drive
        .wrenches
        .iter()
        .map(|w| w.f.norm() * L + w.m.norm())
        .sum::<f64>();
    for (rj, cj) in s.rigid.joints.iter().zip(&s.compliant.joints) {
        if rj.determinate {
            let diff = (rj.force - cj.force).norm() * L + (rj.moment - cj.moment).norm();
            assert!(
                diff < 1e-9 * scale,
                "{}: compliant differs by {diff:e}",
                rj.joint
            );
        }
    }
    check_balance(&m, &s, 1e-9);
}

/// Every moving body in equilibrium: Σ wrenches of its joints (signed: on the second body) is
/// the wrench it needs, to `tol` of the total; and no joint's wrench works on its freedoms but
/// the inputs' (their drive forces).
fn check_balance(m: &Mechanism, s: &Solved, tol: f64) {
    let scale = s
        .drive
        .wrenches
        .iter()
        .map(|w| w.f.norm() * s.k.model.length_scale + w.m.norm())
        .sum::<f64>();
    for b in m.body_ids() {
        if b == m.ground {
            continue;
        }
        let (mut f, mut mo) = (Vector3::zeros(), Vector3::zeros());
        for (j, joint) in m.joints.iter().enumerate() {
            let r = &s.compliant.joints[j];
            let sign = if joint.bodies[1] == b {
                1.0
            } else if joint.bodies[0] == b {
                -1.0
            } else {
                continue;
            };
            f += r.force * sign;
            mo += (r.moment + r.point.cross(&r.force)) * sign;
        }
        let w = &s.drive.wrenches[b];
        let miss = (f - w.f).norm() * s.k.model.length_scale + (mo - w.m).norm();
        assert!(
            miss <= tol * scale,
            "body {}: off balance by {miss:e} of {scale:e}",
            m.bodies[b]
        );
    }
    let poses: Vec<_> = s.state.bodies.iter().map(|b| b.pose).collect();
    let screws =
        screwkit_kinematics::model::world_screws(&s.k.model, &s.k.geometry, &poses, &s.state.q);
    for (f, fr) in s.k.model.freedoms.iter().enumerate() {
        let r = &s.compliant.joints[fr.joint];
        let w = screws[f].v.dot(&r.force) + screws[f].w.dot(&(r.moment + r.point.cross(&r.force)));
        let want =
            s.k.inputs
                .iter()
                .position(|&i| i.index() == f)
                .map_or(0.0, |i| s.drive.tau[i]);
        assert!(
            (w - want).abs() <= tol * scale,
            "{} along its freedom: {w} vs {want}",
            fr.label
        );
    }
    assert!(
        s.compliant.release_residual < tol,
        "release residual {:e}",
        s.compliant.release_residual
    );
    let _ = &s.inv;
}

#[test]
fn bennett_in_motion_balances_with_its_members_stiffness() {
    // Bennett's links as members with their own mass (no [[body]] tables), an oblique gravity.
    let text = read_graph("bennett.toml")
        + "\n[dynamics]\ngravity = [1.5, -9.0, 2.0]\n\
           \n[structure]\nsection = { tube = { outer = \"30 mm\", wall = \"2 mm\" } }\n";
    let m = load(&Source::new("bennett+structure.toml", text), &[]).unwrap();
    let mass = screwkit_structure::mass::member_mass(&m).unwrap();
    let k = kinematics_of(&m);
    let c = k.position(&k.reference(), &[0.6]).unwrap();
    let state = k.motion(&c.q, &[2.0], &[-3.0]).unwrap();
    let mut model = screwkit_kinematics::MassModel::from_tables(&m, &m.param_values_f64()).unwrap();
    model.bodies = mass;
    let inv = InverseDynamics::with_mass(&m, model).unwrap();
    let drive = inv.at(&k, &state).unwrap();
    let rigid = inv.reactions(&k, &state, &drive).unwrap();
    assert_eq!(rigid.states, 3);
    let compliant = compliant_reactions(&m, &k, &inv, &state, &drive, &rigid).unwrap();
    let s = Solved {
        k,
        inv,
        state,
        rigid,
        drive,
        compliant,
    };
    check_balance(&m, &s, 1e-9);
    // The two solutions differ by a state of self-stress, visibly.
    let diff = (s.rigid.joints.iter().zip(&s.compliant.joints))
        .map(|(r, c)| (r.force - c.force).norm())
        .fold(0.0, f64::max);
    assert!(diff > 1e-6, "{diff:e}");
}
