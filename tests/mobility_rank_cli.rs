//! `screwkit mobility` at a medium size, where the rank is decided by the sparse iteration:
//! the same counts as the dense SVD (`--spectrum`), the finite mobility and self-stress still
//! analysed, and `--spectrum` listing every singular value (refused above the dense limit).

use crate::common::{json_of, run};

const RING: [&str; 5] = [
    "mobility",
    "graphs/tsdam-ring.toml",
    "--param",
    "units=12",
    "--json",
];

#[test]
fn a_medium_ring_is_decided_sparse_with_the_dense_counts_and_analyses() {
    let fast = json_of(&RING);
    let mut with_spectrum = RING.to_vec();
    with_spectrum.push("--spectrum");
    let dense = json_of(&with_spectrum);
    assert_eq!(fast["method"], "sparse shift-invert");
    assert_eq!(dense["method"], "dense SVD");
    // The file's header: 300 freedoms, 109 loops, rank 299, mobility 1, 355 redundant.
    for field in [
        "rank",
        "mobility",
        "redundant_constraints",
        "singular",
        "finite_mobility",
        "idle_freedoms",
        "self_stress",
    ] {
        assert_eq!(fast[field], dense[field], "{field}");
    }
    assert_eq!(fast["mobility"], 1);
    assert_eq!(fast["finite_mobility"], 1);
    assert_eq!(fast["self_stress"]["states"], 355);
    assert!(fast["rank_warning"].is_null());
    let (k, d) = (
        fast["smallest_kept_sigma"].as_f64().unwrap(),
        dense["smallest_kept_sigma"].as_f64().unwrap(),
    );
    assert!(
        (k - d).abs() <= 1e-5 * d,
        "smallest kept {k:e}, dense {d:e}"
    );
    assert!(fast["largest_dropped_sigma"].as_f64().unwrap() <= 1e-12);
    // Every singular value with --spectrum (min(654, 300)), a few without.
    assert_eq!(dense["singular_values"].as_array().unwrap().len(), 300);
    assert!(fast["singular_values"].as_array().unwrap().len() < 300);
}

#[test]
fn the_text_spectrum_lists_every_value_and_is_refused_above_the_dense_limit() {
    let r = run(&["mobility", "graphs/bennett.toml", "--spectrum"]);
    r.success();
    let line = r
        .stdout
        .lines()
        .find(|l| l.contains("singular values / largest (dense SVD, 4)"))
        .unwrap_or_else(|| panic!("{}", r.describe()));
    let values = line
        .split("): ")
        .nth(1)
        .unwrap()
        .split(" (kept")
        .next()
        .unwrap();
    assert_eq!(values.split(", ").count(), 4, "{line}");
    assert!(line.ends_with("(kept: the first 3)"), "{line}");
    // 6000 × 3001 entries: above what the dense SVD takes.
    let big = run(&[
        "mobility",
        "graphs/lazy-tongs.toml",
        "--param",
        "n=1000",
        "--spectrum",
    ]);
    // As every dense analysis beyond its limit: a computation refused, exit 1, saying why.
    assert_eq!(big.status, Some(1), "{}", big.describe());
    assert!(big.stdout.is_empty());
    assert!(
        big.stderr.contains("too large for the dense solver"),
        "{}",
        big.describe()
    );
}
