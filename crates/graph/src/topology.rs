//! The mechanism as a multigraph, its spanning tree and a short cycle basis.
//!
//! Bodies are vertices and joints edges of a petgraph multigraph (parallel joints between the
//! same two bodies are legal). A breadth-first spanning tree from the ground places the bodies;
//! one loop per chord (a joint outside the tree) closes the shortest path between the chord's
//! bodies through the tree and the earlier chords (see [`Topology::new`]), so loops stay local
//! in chains and rings of modules instead of running back to the ground. Each loop is
//! oriented: it runs from its body nearest the ground to the chord's first body, across the
//! chord, and back. Petgraph has no cycle basis for multigraphs, so it is built here.

use crate::ids::{BodyId, JointId};
use crate::model::Mechanism;
use petgraph::graph::{NodeIndex, UnGraph};
use petgraph::visit::EdgeRef;
use std::collections::VecDeque;

/// One joint as traversed by a loop: `sign` is +1 when the loop passes from the joint's
/// `bodies[0]` to `bodies[1]` (its positive sense), −1 against it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LoopTerm {
    /// The joint.
    pub joint: JointId,
    /// +1 along the joint's positive sense, −1 against it.
    pub sign: i8,
}

/// An independent loop of the cycle basis, closed by one chord.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Loop {
    /// The joint outside the spanning tree that closes this loop.
    pub chord: JointId,
    /// The body where the loop's two branches meet: the loop's body nearest the ground (for a
    /// loop through the tree alone, the lowest common ancestor of the chord's bodies).
    pub base: BodyId,
    /// The joints in loop order; the product of their exponentials in this order is the
    /// identity in every assembled configuration.
    pub terms: Vec<LoopTerm>,
    /// `terms[..split]` is the first branch (base down to the chord, and the chord); the rest,
    /// reversed and with signs flipped, is the second branch from the base.
    pub split: usize,
}

impl Loop {
    /// The two-branch form `first = second`: both branches run from the base body to the body
    /// where they meet, each term signed in its branch's direction.
    pub fn branches(&self) -> (Vec<LoopTerm>, Vec<LoopTerm>) {
        let first = self.terms[..self.split].to_vec();
        let second = self.terms[self.split..]
            .iter()
            .rev()
            .map(|t| LoopTerm {
                joint: t.joint,
                sign: -t.sign,
            })
            .collect();
        (first, second)
    }
}

/// The multigraph, its spanning tree and the loops.
#[derive(Debug, Clone)]
pub struct Topology {
    /// Node weight: body; edge weight: joint. Node and edge indices equal the ids' indices.
    pub graph: UnGraph<BodyId, JointId>,
    /// For each body, the tree joint to its parent and the parent (`None` for the ground).
    pub parent: Vec<Option<(JointId, BodyId)>>,
    /// For each body its depth in the spanning tree (0 for the ground).
    pub depth: Vec<usize>,
    /// Joints in the spanning tree, in the order they were reached.
    pub tree: Vec<JointId>,
    /// The cycle basis: one loop per chord, independent (see [`Topology::new`]).
    pub loops: Vec<Loop>,
}

fn multigraph(m: &Mechanism) -> UnGraph<usize, usize> {
    let mut g = UnGraph::with_capacity(m.bodies.len(), m.joints.len());
    for b in 0..m.bodies.len() {
        g.add_node(b);
    }
    for (i, j) in m.joints.iter().enumerate() {
        let [a, b] = j.bodies.map(BodyId::index);
        g.add_edge(NodeIndex::new(a), NodeIndex::new(b), i);
    }
    g
}

/// A breadth-first spanning tree: each body's (tree joint, parent), depths, which bodies were
/// reached, and the tree joints in the order they were taken.
struct SpanningTree {
    parent: Vec<Option<(usize, usize)>>,
    depth: Vec<usize>,
    seen: Vec<bool>,
    tree: Vec<usize>,
    /// Bodies in the order the search reached them (ground first).
    order: Vec<usize>,
}

/// Breadth-first search from the ground; edges are taken in joint order so that the tree (and
/// so the loops and their printout) do not depend on petgraph's adjacency order.
fn bfs(m: &Mechanism, g: &UnGraph<usize, usize>) -> SpanningTree {
    let n = m.bodies.len();
    let mut parent = vec![None; n];
    let mut depth = vec![0; n];
    let mut seen = vec![false; n];
    let mut tree = Vec::new();
    let mut queue = VecDeque::new();
    if n > 0 {
        seen[m.ground.index()] = true;
        queue.push_back(m.ground.index());
    }
    let mut edges: Vec<(usize, usize)> = Vec::new();
    let mut order = Vec::with_capacity(n);
    while let Some(b) = queue.pop_front() {
        order.push(b);
        edges.clear();
        edges.extend(g.edges(NodeIndex::new(b)).map(|e| {
            let other = if e.source().index() == b {
                e.target().index()
            } else {
                e.source().index()
            };
            (*e.weight(), other)
        }));
        edges.sort_unstable();
        for &(joint, other) in &edges {
            if !seen[other] {
                seen[other] = true;
                parent[other] = Some((joint, b));
                depth[other] = depth[b] + 1;
                tree.push(joint);
                queue.push_back(other);
            }
        }
    }
    SpanningTree {
        parent,
        depth,
        seen,
        tree,
        order,
    }
}

/// The first body (in body order) that the ground cannot reach, if any.
pub fn unreachable_body(m: &Mechanism) -> Option<BodyId> {
    unreachable_bodies(m).first().copied()
}

/// Every body that the ground cannot reach.
pub fn unreachable_bodies(m: &Mechanism) -> Vec<BodyId> {
    let g = multigraph(m);
    let seen = bfs(m, &g).seen;
    m.body_ids().filter(|b| !seen[b.index()]).collect()
}

/// The most joint occurrences that the loops of a file may hold in all (the sum of the loop
/// lengths; 16 bytes each, and as much again in every structure built from them). The short
/// cycle basis below keeps this sum proportional to the file for chains, ladders and rings of
/// modules; [`crate::load`] refuses files beyond it.
pub const MAX_LOOP_TERMS: usize = 5_000_000;

/// The number of joint occurrences in the loops of a connected mechanism, counted only up to a
/// little past `cap` (so the time is bounded by the graph's size plus `cap`).
pub fn loop_terms_up_to(m: &Mechanism, cap: usize) -> usize {
    let g = multigraph(m);
    let tree = bfs(m, &g);
    match short_loops(m, &tree, cap) {
        Ok(loops) => loops.iter().map(|l| l.terms.len()).sum(),
        Err(total) => total,
    }
}

/// A cycle basis of short loops, one per chord.
///
/// Chords are taken in the order the breadth-first search reached their later body; each
/// closes the shortest path between its bodies through the tree and the chords taken before
/// it. Every loop holds its own chord and only earlier ones, so the loops are independent and
/// span the cycle space exactly as the fundamental loops do; but where a fundamental loop
/// would run back to the ground (the rungs of a ladder, the cells of a lazy-tongs chain, the
/// units of a ring) this one stays local, so the loop-closure matrix is sparse with a number
/// of entries proportional to the mechanism. The search is cut off after a budget of edges
/// proportional to the tree path, which is then used: the cost is never far above the
/// fundamental basis'. `Err(total)` when the loops would hold more than `cap` terms.
fn short_loops(m: &Mechanism, tree: &SpanningTree, cap: usize) -> Result<Vec<Loop>, usize> {
    let n = m.bodies.len();
    let mut adjacency: Vec<Vec<(usize, usize)>> = vec![Vec::new(); n];
    for (j, joint) in m.joints.iter().enumerate() {
        let [a, b] = joint.bodies.map(BodyId::index);
        adjacency[a].push((j, b));
        if a != b {
            adjacency[b].push((j, a));
        }
    }
    let mut available = vec![false; m.joints.len()];
    for &j in &tree.tree {
        available[j] = true;
    }
    let mut order_of = vec![usize::MAX; n];
    for (i, &b) in tree.order.iter().enumerate() {
        order_of[b] = i;
    }
    let mut chords: Vec<usize> = (0..m.joints.len())
        .filter(|&j| {
            let [a, b] = m.joints[j].bodies.map(BodyId::index);
            !available[j] && tree.seen[a] && tree.seen[b]
        })
        .collect();
    chords.sort_by_key(|&j| {
        let [a, b] = m.joints[j].bodies.map(BodyId::index);
        (order_of[a].max(order_of[b]), j)
    });
    let mut stamp = vec![0u32; n];
    let mut came_from = vec![(usize::MAX, usize::MAX); n];
    let mut generation = 0u32;
    let mut queue = VecDeque::new();
    let mut loops = Vec::with_capacity(chords.len());
    let mut total = 0usize;
    for c in chords {
        let [a, b] = m.joints[c].bodies.map(BodyId::index);
        // The cycle as (joint, body it is left from), starting with the chord a → b.
        let mut cycle = vec![(c, a)];
        if a != b {
            let tree_path = tree_path_len(tree, a, b);
            let budget = 64 + 32 * tree_path;
            generation += 1;
            queue.clear();
            stamp[b] = generation;
            queue.push_back(b);
            let mut examined = 0usize;
            let mut found = false;
            'search: while let Some(x) = queue.pop_front() {
                for &(j, y) in &adjacency[x] {
                    examined += 1;
                    if examined > budget {
                        break 'search;
                    }
                    if !available[j] || stamp[y] == generation {
                        continue;
                    }
                    stamp[y] = generation;
                    came_from[y] = (j, x);
                    if y == a {
                        found = true;
                        break 'search;
                    }
                    queue.push_back(y);
                }
            }
            if found {
                // Walk back from a to b, then reverse into b → … → a.
                let mut path = Vec::new();
                let mut at = a;
                while at != b {
                    let (j, from) = came_from[at];
                    path.push((j, from));
                    at = from;
                }
                path.reverse();
                cycle.extend(path);
            } else {
                cycle.extend(tree_path_from(tree, b, a));
            }
        }
        // Start at the body nearest the ground, so the two branches read from there.
        let start = (0..cycle.len())
            .min_by_key(|&i| {
                let body = cycle[i].1;
                (tree.depth[body], order_of[body])
            })
            .unwrap_or(0);
        cycle.rotate_left(start);
        let base = cycle[0].1;
        let split = (cycle.len() - start) % cycle.len() + 1;
        let terms: Vec<LoopTerm> = cycle
            .iter()
            .map(|&(j, from)| LoopTerm {
                joint: JointId::new(j),
                sign: sign_along(m, j, from),
            })
            .collect();
        total += terms.len();
        if total > cap {
            return Err(total);
        }
        available[c] = true;
        loops.push(Loop {
            chord: JointId::new(c),
            base: BodyId::new(base),
            terms,
            split,
        });
    }
    Ok(loops)
}

/// Length of the tree path between two bodies (through their lowest common ancestor).
fn tree_path_len(tree: &SpanningTree, mut x: usize, mut y: usize) -> usize {
    let mut len = 0;
    while x != y {
        if tree.depth[x] >= tree.depth[y] {
            x = tree.parent[x].map_or(x, |(_, p)| p);
        } else {
            y = tree.parent[y].map_or(y, |(_, p)| p);
        }
        len += 1;
    }
    len
}

/// The tree path from `from` to `to` as (joint, body it is left from).
fn tree_path_from(tree: &SpanningTree, from: usize, to: usize) -> Vec<(usize, usize)> {
    let (mut x, mut y) = (from, to);
    let mut up_from_x = Vec::new();
    let mut up_from_y = Vec::new();
    while x != y {
        if tree.depth[x] >= tree.depth[y] {
            let (j, p) = tree.parent[x].expect("a non-ground body has a tree parent");
            up_from_x.push((j, x));
            x = p;
        } else {
            let (j, p) = tree.parent[y].expect("a non-ground body has a tree parent");
            up_from_y.push((j, p));
            y = p;
        }
    }
    up_from_y.reverse();
    up_from_x.extend(up_from_y);
    up_from_x
}

impl Topology {
    /// The graph, spanning tree and short cycle basis of a (connected) mechanism.
    pub fn new(m: &Mechanism) -> Self {
        let graph = multigraph(m);
        let tree = bfs(m, &graph);
        let loops = short_loops(m, &tree, usize::MAX).unwrap_or_default();
        let SpanningTree {
            parent,
            depth,
            tree,
            ..
        } = tree;
        Self {
            graph: graph.map(|_, &b| BodyId::new(b), |_, &j| JointId::new(j)),
            parent: parent
                .into_iter()
                .map(|p| p.map(|(j, b)| (JointId::new(j), BodyId::new(b))))
                .collect(),
            depth,
            tree: tree.into_iter().map(JointId::new).collect(),
            loops,
        }
    }
}

/// +1 when traversing joint `j` starting from body `from` follows its bodies[0] → bodies[1].
fn sign_along(m: &Mechanism, j: usize, from: usize) -> i8 {
    if m.joints[j].bodies[0].index() == from {
        1
    } else {
        -1
    }
}
