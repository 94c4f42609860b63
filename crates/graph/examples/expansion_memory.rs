//! Heap bytes of the general path's first stages: `load` (parse and expand every module copy)
//! and `Topology::new` (the short cycle basis), counted by a global allocator. For measuring
//! the element limit (`MAX_GRAPH_ELEMENTS`, "Limits" in docs/graph-format.md):
//!
//! `cargo run --release -p screwkit-graph --example expansion_memory -- graphs/tsdam-ring.toml units=4000`

use screwkit_graph::{ParamOverride, Source, Topology, load};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The system allocator, counting the bytes live now and at most.
struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let live = LIVE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(live, Ordering::Relaxed);
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

fn megabytes(bytes: usize) -> f64 {
    bytes as f64 / 1e6
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .ok_or("usage: expansion_memory FILE [NAME=VALUE …]")?;
    let overrides = args
        .map(|a| ParamOverride::parse(&a))
        .collect::<Result<Vec<_>, _>>()?;
    let source = Source::new(path.clone(), std::fs::read_to_string(&path)?);
    let start = std::time::Instant::now();
    let base = LIVE.load(Ordering::Relaxed);
    PEAK.store(base, Ordering::Relaxed);
    let mechanism = load(&source, &overrides)?;
    let loaded = LIVE.load(Ordering::Relaxed) - base;
    let load_peak = PEAK.load(Ordering::Relaxed) - base;
    let load_time = start.elapsed();
    if std::env::var_os("PEEK").is_some() {
        peek(&mechanism);
    }
    let joints = mechanism.joints.len();
    let per_joint = |bytes: usize| bytes as f64 / joints as f64;
    println!(
        "{joints} joints, {} points, {} bodies",
        mechanism.points.len(),
        mechanism.bodies.len()
    );
    println!(
        "load: {:.1} MB kept ({:.0} B/joint), {:.1} MB peak ({:.0} B/joint), {:.2} s",
        megabytes(loaded),
        per_joint(loaded),
        megabytes(load_peak),
        per_joint(load_peak),
        load_time.as_secs_f64()
    );
    let start = std::time::Instant::now();
    PEAK.store(LIVE.load(Ordering::Relaxed), Ordering::Relaxed);
    let before = LIVE.load(Ordering::Relaxed);
    let topology = Topology::new(&mechanism);
    let kept = LIVE.load(Ordering::Relaxed) - before;
    let peak = PEAK.load(Ordering::Relaxed) - before;
    println!(
        "topology: {} loops, {:.1} MB kept ({:.0} B/joint), {:.1} MB peak above the mechanism, {:.2} s",
        topology.loops.len(),
        megabytes(kept),
        per_joint(kept),
        megabytes(peak),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

/// With `PEEK` set: one joint's trees, the sizes of the types, and the trees' nodes.
fn peek(m: &screwkit_graph::Mechanism) {
    let j = &m.joints[m.joints.len() / 2];
    println!("{}: at {} | {} | {}", j.id, j.at[0], j.at[1], j.at[2]);
    if let Some(a) = &j.axis {
        println!("axis {} | {} | {}", a[0], a[1], a[2]);
    }
    println!(
        "Expr {} B, Joint {} B, Point {} B",
        std::mem::size_of::<screwkit_graph::expr::Expr>(),
        std::mem::size_of::<screwkit_graph::Joint>(),
        std::mem::size_of::<screwkit_graph::Point>()
    );
    let mut joint_nodes = 0;
    for j in &m.joints {
        let exprs =
            j.at.iter()
                .chain(j.axis.iter().flatten())
                .chain(j.axes.iter().flatten().flatten())
                .chain(j.pitch.iter());
        joint_nodes += exprs.map(nodes).sum::<usize>();
    }
    let point_nodes: usize = m.points.iter().flat_map(|p| p.at.iter()).map(nodes).sum();
    println!("nodes: joints {joint_nodes}, points {point_nodes}");
}

/// Nodes of a tree, counting every shared subtree at each of its uses.
fn nodes(e: &screwkit_graph::expr::Expr) -> usize {
    use screwkit_graph::expr::ExprKind;
    1 + match &e.kind {
        ExprKind::Number(_) | ExprKind::Pi | ExprKind::Var(_) => 0,
        ExprKind::Deg(x) | ExprKind::Neg(x) => nodes(x),
        ExprKind::Binary { lhs, rhs, .. } => nodes(lhs) + nodes(rhs),
        ExprKind::Call { args, .. } => args.iter().map(nodes).sum(),
    }
}
