//! The TSDAM graph files against independent reasoning.
//!
//! Geometry: every bar's length between its end joints equals the paper's eqs. 1–4 (written out
//! here from 5.09 m, 50° and 40°), and every joint and point sits where the closed-form lattice
//! (`screwkit_deployable::lattice`, itself tested against plane trigonometry) puts it, in the
//! unit's or the ring's placement. Mobility: the counts each file's header derives by hand
//! (pantograph lattice + chords, universal-joint hubs, ball joints, posts), checked against the
//! engine's rank, with the deployment mode identified in the null space.

use nalgebra::{DMatrix, Rotation3, Vector3};
use screwkit_deployable::{BARS, Node, TsdamDimensions};
use screwkit_graph::{Mechanism, Topology};
use screwkit_kinematics::{ConstraintMatrix, DEFAULT_RANK_TOLERANCE, Mobility};
use screwkit_test_support::load_graph;
use std::collections::{BTreeMap, BTreeSet};

const REF_PHI_DEG: f64 = 25.0;

fn mobility(m: &Mechanism) -> Mobility {
    Mobility::at_reference(
        m,
        &Topology::new(m),
        DEFAULT_RANK_TOLERANCE,
        screwkit_kinematics::Par::Seq,
    )
    .unwrap()
}

/// The paper's lengths, straight from eqs. 1–4: L1 = 5.09/sin 50°, L3 = 2.545·tan 40°.
fn paper_length(link: usize) -> f64 {
    let l1 = 5.09 / 50f64.to_radians().sin();
    match link {
        1 | 2 => l1,
        3..=6 => 2.545 * 40f64.to_radians().tan(),
        7..=10 => l1 / 2.0,
        11..=14 => l1 / 4.0,
        _ => unreachable!(),
    }
}

/// Where unit `k` (1-based) of a ring of `n` puts a point of the unit frame: unit 1 is the unit
/// turned by Rz(90°) and moved out to x = r (local X -> world y, local Z -> world z), unit k is
/// unit 1 turned by (k-1)·2π/n about z. `n = 0` means the single unit (identity).
fn place(local: Vector3<f64>, k: usize, n: usize, r: f64) -> Vector3<f64> {
    if n == 0 {
        return local;
    }
    let unit1 = Vector3::new(r - local.y, local.x, local.z);
    let turn = (k - 1) as f64 * std::f64::consts::TAU / n as f64;
    Rotation3::from_axis_angle(&Vector3::z_axis(), turn) * unit1
}

/// Splits `L8#3` into (8, 3); `None` for non-bars (hubs, posts). Without a copy suffix, unit 1.
fn bar_of(body: &str) -> Option<(usize, usize)> {
    let (name, copy) = match body.split_once('#') {
        Some((name, k)) => (name, k.parse().ok()?),
        None => (body, 1),
    };
    let link: usize = name.strip_prefix('L')?.parse().ok()?;
    (1..=14).contains(&link).then_some((link, copy))
}

/// Checks (a) and (b) for one file: every joint on a bar sits at one of that bar's nodes (in
/// the closed form, placed), every node of every bar carries a joint of that bar, every bar's
/// end-to-end length is the paper's, and every named point is at its node on a bar through it.
/// Returns how many bars were checked.
fn check_geometry(m: &Mechanism, n_units: usize) -> usize {
    let params = m.param_values_f64();
    let phi = m.param("phi").unwrap().value;
    assert!((phi - REF_PHI_DEG.to_radians()).abs() < 1e-15);
    let dims = TsdamDimensions::from_paper();
    let r = if n_units == 0 {
        0.0
    } else {
        dims.ring_radius(n_units, phi).unwrap()
    };
    let units = n_units.max(1);
    let node_at =
        |node: Node, k: usize| place(dims.node_position(node, phi).unwrap(), k, n_units, r);
    let scale = 1e-12 * (r + dims.diagonal);

    // (unit, link) -> node -> joint positions found there
    let mut found: BTreeMap<(usize, usize), BTreeMap<&'static str, Vector3<f64>>> = BTreeMap::new();
    let joints = m.joint_positions::<f64>(&params).unwrap();
    for (j, p) in m.joints.iter().zip(&joints) {
        for &b in &j.bodies {
            let Some((link, k)) = bar_of(&m.bodies[b]) else {
                continue;
            };
            let nodes = BARS[link - 1].1;
            let node = nodes
                .iter()
                .find(|&&nd| (node_at(nd, k) - p).norm() <= scale)
                .unwrap_or_else(|| {
                    panic!("joint {} on L{link}#{k} is at no node of that bar", j.id)
                });
            found.entry((k, link)).or_default().insert(node.name(), *p);
        }
    }
    let mut bars = 0;
    for k in 1..=units {
        for (link, nodes) in BARS {
            let at = &found[&(k, link)];
            let want: BTreeSet<&str> = nodes.iter().map(|n| n.name()).collect();
            let got: BTreeSet<&str> = at.keys().copied().collect();
            assert_eq!(got, want, "nodes jointed on L{link}#{k}");
            let ends = (at[nodes[0].name()], at[nodes[nodes.len() - 1].name()]);
            let len = (ends.1 - ends.0).norm();
            let want = paper_length(link);
            assert!(
                (len - want).abs() <= 1e-12 * want,
                "L{link}#{k}: {len} vs the paper's {want}"
            );
            bars += 1;
        }
    }
    let points = m.point_positions::<f64>(&params).unwrap();
    for (pt, p) in m.points.iter().zip(&points) {
        let (name, k) = match pt.id.split_once('#') {
            Some((name, k)) => (name, k.parse().unwrap()),
            None => (pt.id.as_str(), 1),
        };
        let node = Node::from_name(name).unwrap();
        assert!((node_at(node, k) - p).norm() <= scale, "point {}", pt.id);
        let (link, kb) = bar_of(&m.bodies[pt.body]).unwrap();
        assert_eq!(kb, k);
        assert!(
            BARS[link - 1].1.contains(&node),
            "point {} is not on a bar through it",
            pt.id
        );
    }
    assert_eq!(
        m.points.len(),
        17 * units,
        "every node letter named once per unit"
    );
    bars
}

/// Unit null vectors of the reference constraint matrix: the right singular vectors of the
/// singular values the engine drops.
fn null_space(m: &Mechanism) -> (Vec<Vec<f64>>, Vec<usize>) {
    let c = ConstraintMatrix::reference(m, &Topology::new(m)).unwrap();
    let (rows, cols) = (c.matrix.nrows(), c.matrix.ncols());
    let a = DMatrix::from_fn(rows, cols, |i, j| c.matrix[(i, j)]);
    let svd = a.svd(false, true);
    let v_t = svd.v_t.unwrap();
    let largest = svd.singular_values.max();
    let null = (0..svd.singular_values.len())
        .filter(|&i| svd.singular_values[i] <= DEFAULT_RANK_TOLERANCE * largest)
        .map(|i| v_t.row(i).iter().copied().collect())
        .collect();
    (null, c.offsets)
}

// ------------------------------------------------------------------ (a), (b): geometry

#[test]
fn unit_lengths_and_nodes() {
    let m = load_graph("tsdam-unit.toml", &[]);
    assert_eq!(check_geometry(&m, 0), 14);
    assert_eq!(m.bodies[m.ground], "L1");
    assert_eq!(m.inputs, vec![m.joint_index("O").unwrap()]);
}

#[test]
fn ring_lengths_and_nodes() {
    for n in [12, 18, 24] {
        let units = format!("units={n}");
        for file in [
            "tsdam-ring.toml",
            "tsdam-ring-spherical.toml",
            "tsdam-ring-post.toml",
        ] {
            let m = load_graph(file, &[&units]);
            assert_eq!(check_geometry(&m, n), 14 * n, "{file}");
        }
    }
}

#[test]
fn ring_hubs_join_the_shared_nodes() {
    // Every hub joint of hubT#k is at Q#k = E#(k+1) and of hubB#k at Q2#k = E2#(k+1); each hub
    // carries two joints about unit k's normal and two about unit k+1's.
    let n = 12;
    let m = load_graph("tsdam-ring.toml", &[]);
    let params = m.param_values_f64();
    let dims = TsdamDimensions::from_paper();
    let phi = REF_PHI_DEG.to_radians();
    let r = dims.ring_radius(n, phi).unwrap();
    let twists = m.joint_twists::<f64>(&params).unwrap();
    let joints = m.joint_positions::<f64>(&params).unwrap();
    for k in 1..=n {
        let next = k % n + 1;
        for (hub, node, next_node) in [("hubT", Node::Q, Node::E), ("hubB", Node::Q2, Node::E2)] {
            let q = place(dims.node_position(node, phi).unwrap(), k, n, r);
            let e = place(dims.node_position(next_node, phi).unwrap(), next, n, r);
            assert!((q - e).norm() < 1e-12 * r, "{hub}#{k}: the shared node");
            let normal = |u: usize| {
                place(Vector3::new(0.0, 1.0, 0.0), u, n, 0.0) - place(Vector3::zeros(), u, n, 0.0)
            };
            let hub_body = m.body_index(&format!("{hub}#{k}")).unwrap();
            let mut own = 0;
            let mut theirs = 0;
            for (i, j) in m
                .joints
                .iter()
                .enumerate()
                .filter(|(_, j)| j.bodies.contains(&hub_body))
            {
                assert!((joints[i] - q).norm() < 1e-12 * r, "{}", j.id);
                let w = twists[i][0].w;
                if w.cross(&normal(k)).norm() < 1e-12 {
                    own += 1;
                } else if w.cross(&normal(next)).norm() < 1e-12 {
                    theirs += 1;
                }
            }
            assert_eq!((own, theirs), (2, 2), "{hub}#{k}");
        }
    }
}

// ------------------------------------------------------------------ (d): mobility

#[test]
fn unit_mobility_is_one_with_the_papers_eight_loops() {
    // Closed form (file header): two parallelograms (L1 L2 L7 L8, L1 L2 L9 L10) give the one
    // freedom; L11..L14 each close a further parallelogram (4 redundant planar constraints);
    // each kneed chord is a dyad (planar count 0). 21 revolutes - 14 bars + 1 = 8 loops (the
    // paper's I-VIII), all screws planar: rank 21 - 1 = 20, redundant 6*8 - 20 = 28,
    // Gruebler-Kutzbach 6(14 - 1 - 21) + 21 = -27.
    let m = load_graph("tsdam-unit.toml", &[]);
    let mob = mobility(&m);
    assert_eq!((mob.bodies, mob.joints, mob.freedoms), (14, 21, 21));
    assert_eq!(mob.loops, 8);
    assert_eq!(
        (mob.rank, mob.mobility, mob.redundant_constraints),
        (20, 1, 28)
    );
    assert_eq!(mob.gruebler_kutzbach, -27);
    assert!(mob.gap() > 1e10, "rank decision margin {}", mob.gap());
    // The freedom is the scissor angle: the input O moves.
    let (null, offsets) = null_space(&m);
    assert_eq!(null.len(), 1);
    let o = offsets[m.joint_index("O").unwrap()];
    assert!(null[0][o].abs() > 1e-3);
}

#[test]
fn unit_locks_at_full_deployment() {
    // phi = 40°: both chords straight. A straight dyad admits no first-order change of its
    // span, so the lattice (and the input O) is locked, while each knee gains a transverse
    // flutter: two freedoms, neither of them moving O.
    let m = load_graph("tsdam-unit.toml", &["phi=40deg"]);
    let mob = mobility(&m);
    assert_eq!((mob.rank, mob.mobility), (19, 2));
    let (null, offsets) = null_space(&m);
    assert_eq!(null.len(), 2);
    let o = offsets[m.joint_index("O").unwrap()];
    let (b, h) = (
        offsets[m.joint_index("B").unwrap()],
        offsets[m.joint_index("H").unwrap()],
    );
    for v in &null {
        assert!(v[o].abs() < 1e-9, "O moves at the lock: {}", v[o]);
    }
    // ... and the knees do.
    assert!(null.iter().any(|v| v[b].abs() > 1e-3) && null.iter().any(|v| v[h].abs() > 1e-3));
}

#[test]
fn ring_mobility_is_one_for_12_18_24_units() {
    // Closed form (tsdam-ring.toml header): the hubs are universal-joint crosses that force one
    // common phi (equal edge heights a cos phi) and make each junction rigid (no rotation about
    // the vertical shared edge, n_k x n_(k+1)); the regular N-gon closes for every W(phi).
    // bodies 16N, joints = freedoms 25N, loops 9N + 1, rank 25N - 1, mobility 1,
    // redundant 6(9N + 1) - (25N - 1) = 29N + 7, Gruebler-Kutzbach -29N - 6.
    for n in [12usize, 18, 24] {
        let m = load_graph("tsdam-ring.toml", &[&format!("units={n}")]);
        let mob = mobility(&m);
        assert_eq!((mob.bodies, mob.freedoms), (16 * n, 25 * n), "N = {n}");
        assert_eq!(mob.loops, 9 * n + 1, "N = {n}");
        assert_eq!(mob.rank, 25 * n - 1, "N = {n}");
        assert_eq!(mob.mobility, 1, "N = {n}");
        assert_eq!(mob.redundant_constraints, 29 * n + 7, "N = {n}");
        assert_eq!(mob.gruebler_kutzbach, -29 * n as i64 - 6, "N = {n}");
        assert!(mob.gap() > 1e10, "N = {n}: margin {}", mob.gap());
    }
}

#[test]
fn ring_freedom_is_the_symmetric_deployment() {
    // The one freedom moves every unit's scissor O#k at the same rate (every unit has the same
    // phi, and the units are congruent): it is the deployment, not a hub spin.
    let n = 12;
    let m = load_graph("tsdam-ring.toml", &[]);
    let (null, offsets) = null_space(&m);
    assert_eq!(null.len(), 1);
    let v = &null[0];
    let rates: Vec<f64> = (1..=n)
        .map(|k| v[offsets[m.joint_index(&format!("O#{k}")).unwrap()]])
        .collect();
    assert!(rates[0].abs() > 1e-3, "O#1 rate {}", rates[0]);
    for (k, r) in rates.iter().enumerate() {
        assert!(
            (r - rates[0]).abs() < 1e-9,
            "O#{} rate {r} vs {}",
            k + 1,
            rates[0]
        );
    }
}

#[test]
fn ring_locks_at_full_deployment() {
    // At phi = 40° every unit locks as the single unit does: 2N knee flutters, no deployment.
    let m = load_graph("tsdam-ring.toml", &["phi=40deg"]);
    let mob = mobility(&m);
    assert_eq!((mob.rank, mob.mobility), (23 * 12, 24));
}

// ------------------------------------------------------------------ (e): alternatives

#[test]
fn spherical_nodes_let_the_ring_polygon_flex() {
    // Two balls on each shared edge still force one common phi, but leave the neighbours free
    // to turn about the line through them (the vertical edge): for a given phi the ring is a
    // closed chain of N rigid panels on N parallel hinges, a planar N-bar loop with N - 3
    // freedoms. Mobility 1 + (N - 3) = N - 2; no idle spins (each ball joins bars that
    // revolutes already hold). bodies 14N, joints 23N, freedoms 27N, loops 9N + 1,
    // rank 26N + 2, redundant 28N + 4.
    for n in [12usize, 18, 24] {
        let m = load_graph("tsdam-ring-spherical.toml", &[&format!("units={n}")]);
        let mob = mobility(&m);
        assert_eq!(
            (mob.bodies, mob.joints, mob.freedoms),
            (14 * n, 23 * n, 27 * n)
        );
        assert_eq!(mob.loops, 9 * n + 1);
        assert_eq!(mob.rank, 26 * n + 2, "N = {n}");
        assert_eq!(mob.mobility, n - 2, "N = {n}");
        assert_eq!(mob.redundant_constraints, 28 * n + 4, "N = {n}");
        assert!(mob.gap() > 1e8, "N = {n}: margin {}", mob.gap());
    }
}

#[test]
fn rigid_posts_lock_the_ring() {
    // A post of fixed length holds the edge height a cos phi, which the lattice must change at
    // the rate -a sin phi: phi is locked, every unit is a rigid frame and every post is pinned
    // to it at two points on parallel axes. Rigid: rank = freedoms = 25N, loops 10N + 1,
    // redundant 6(10N + 1) - 25N = 35N + 6.
    for n in [12usize, 18, 24] {
        let m = load_graph("tsdam-ring-post.toml", &[&format!("units={n}")]);
        let mob = mobility(&m);
        assert_eq!((mob.bodies, mob.freedoms), (15 * n, 25 * n));
        assert_eq!(mob.loops, 10 * n + 1);
        assert_eq!((mob.rank, mob.mobility), (25 * n, 0), "N = {n}");
        assert_eq!(mob.redundant_constraints, 35 * n + 6, "N = {n}");
        assert_eq!(mob.largest_dropped_sigma, None);
    }
}
