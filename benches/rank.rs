//! The rank decision at small and medium sizes: the sparse shift-invert path against the dense
//! SVD, one thread each, in one run.
//!
//! Groups (`rank/<path>/<family>/<size>`):
//! - `rank/fast`: [`Mobility::at_reference`] — what `screwkit mobility` decides with: the dense
//!   SVD below `FAST_RANK_ENTRIES`, the sparse shift-invert iteration from there (the dense SVD
//!   again where the iteration is not sure);
//! - `rank/sparse`: [`Mobility::sparse_at_reference`], the iteration alone, whatever it decides;
//! - `rank/dense`: [`Mobility::dense_at_reference`], every singular value (`--spectrum`), up to
//!   the dense limit ([`MAX_DENSE_ENTRIES`]: the 200-unit ring and the 1,000-cell tongs are above
//!   it).
//!
//! Each times the whole decision from the loaded mechanism (joint screws from the params, the
//! matrix or the sparse structure, the factorisation, the iteration), on `Par::Seq` as the CLI
//! runs it. Families: `tsdam-ring` (`graphs/tsdam-ring.toml`, 25N joints, 6(9N + 1) × 25N) at
//! N = 4, 12, 20, 48, 200, and `scissor-chain` (`graphs/lazy-tongs.toml`, 3n + 1 joints,
//! 6n × (3n + 1)) at n = 100, 1000.
//!
//! Run: `cargo bench --bench rank` (about two minutes), or one group, e.g.
//! `cargo bench --bench rank -- 'rank/fast/tsdam-ring/20$'`. Results:
//! `benches/README.md`, "Small and medium ranks".

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use screwkit_graph::{Mechanism, ParamOverride, Source, Topology, load};
use screwkit_kinematics::{DEFAULT_RANK_TOLERANCE, MAX_DENSE_ENTRIES, Mobility, Par};
use std::hint::black_box;
use std::time::Duration;

const CASES: &[(&str, &str, &str, &[usize])] = &[
    (
        "tsdam-ring",
        "tsdam-ring.toml",
        "units",
        &[4, 12, 20, 48, 200],
    ),
    ("scissor-chain", "lazy-tongs.toml", "n", &[100, 1000]),
];

fn mechanism(file: &str, param: &str, size: usize) -> Mechanism {
    let path = format!("{}/graphs/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).expect("graph file");
    let over = ParamOverride::parse(&format!("{param}={size}")).expect("param");
    load(&Source::new(file, text), &[over]).expect("loads")
}

type Decide =
    fn(&Mechanism, &Topology, f64, Par) -> Result<Mobility, screwkit_kinematics::KinematicsError>;

fn bench_rank(c: &mut Criterion) {
    let paths: [(&str, Decide); 3] = [
        ("fast", Mobility::at_reference),
        ("sparse", Mobility::sparse_at_reference),
        ("dense", Mobility::dense_at_reference),
    ];
    for (path, decide) in paths {
        let mut g = c.benchmark_group(format!("rank/{path}"));
        g.sample_size(10);
        g.warm_up_time(Duration::from_millis(300));
        g.measurement_time(Duration::from_secs(2));
        for &(family, file, param, sizes) in CASES {
            for &n in sizes {
                let m = mechanism(file, param, n);
                let t = Topology::new(&m);
                if path == "dense" && 6 * t.loops.len() * m.freedoms() > MAX_DENSE_ENTRIES {
                    continue;
                }
                g.bench_with_input(BenchmarkId::new(family, n), &n, |b, _| {
                    b.iter(|| {
                        black_box(decide(&m, &t, DEFAULT_RANK_TOLERANCE, Par::Seq).expect("rank"))
                    })
                });
            }
        }
        g.finish();
    }
}

criterion_group!(benches, bench_rank);
criterion_main!(benches);
