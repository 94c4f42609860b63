//! `screwkit mobility` of a ring above the dense limit: the cyclic Fourier-block decision
//! against the general path (`--symmetry off`) on the TSDAM rings of `graphs/`, and the ring
//! whose symmetry is broken, which must take the general path and say why.

use crate::common;

use common::{TempDir, field, graph, run, uint};
use screwkit_test_support::read_graph;

/// 40 units: 6·361 × 1000 entries, above the 1e6 of the dense rank decision.
const UNITS: &str = "units=40";

#[test]
fn a_large_symmetric_ring_is_decided_by_its_fourier_blocks_as_the_general_path_decides() {
    for (file, mobility) in [
        ("tsdam-ring.toml", 1),
        ("tsdam-ring-spherical.toml", 38),
        ("tsdam-ring-post.toml", 0),
    ] {
        let args = ["mobility", &graph(file), "--param", UNITS, "--json"];
        let cyclic = run(&args).success().json();
        let general = run(&[&args[..], &["--symmetry", "off"]].concat())
            .success()
            .json();
        assert_eq!(field(&cyclic, "method"), "cyclic Fourier blocks", "{file}");
        assert_eq!(field(&general, "method"), "sparse shift-invert", "{file}");
        for key in [
            "bodies",
            "joints",
            "freedoms",
            "loops",
            "rank",
            "mobility",
            "redundant_constraints",
        ] {
            assert_eq!(uint(&cyclic, key), uint(&general, key), "{file}: {key}");
        }
        assert_eq!(uint(&cyclic, "mobility"), mobility, "{file}");
        assert!(field(&cyclic, "rank_warning").is_null(), "{file}: {cyclic}");
        assert!(field(&cyclic, "finite_mobility").is_null(), "{file}");
        let blocks = field(&cyclic, "cyclic");
        assert_eq!(uint(blocks, "copies"), 40, "{file}");
        assert_eq!(uint(blocks, "blocks_computed"), 21, "{file}");
        assert_eq!(uint(blocks, "nullity"), mobility + 6, "{file}");
        assert!(general.get("cyclic").is_none(), "{file}: {general}");
    }
}

#[test]
fn the_text_says_which_method_decided_and_the_blocks() {
    let r = run(&["mobility", &graph("tsdam-ring.toml"), "--param", UNITS]);
    r.success();
    for want in [
        "(cyclic Fourier blocks)",
        "mobility (first order): 1",
        "cyclic symmetry of module `unit`: 40 Fourier blocks of",
    ] {
        assert!(r.stdout.contains(want), "{want}\n{}", r.describe());
    }
    assert!(!r.stdout.contains("WARNING"), "{}", r.describe());
}

#[test]
fn a_ring_with_one_unit_perturbed_takes_the_general_path_and_says_why() {
    let text = read_graph("tsdam-ring.toml");
    let at = "at = [\"r\", 0, 0]\naxis = [-1, 0, 0]";
    assert!(text.contains(at), "joint O of tsdam-ring.toml changed");
    let perturbed = text.replacen(
        at,
        "at = [\"r\", 0, \"1e-3*(abs(k-6.5) + abs(k-7.5) - 2*abs(k-7))\"]\naxis = [-1, 0, 0]",
        1,
    );
    let dir = TempDir::new("cyclic");
    let file = dir.write("perturbed.toml", &perturbed);
    let auto = run(&["mobility", &file, "--param", UNITS, "--json"]);
    auto.success();
    assert!(
        auto.stderr
            .contains("not cyclically symmetric (module `unit`: joint `O` of copy 7"),
        "{}",
        auto.describe()
    );
    let off = run(&[
        "mobility",
        &file,
        "--param",
        UNITS,
        "--json",
        "--symmetry",
        "off",
    ]);
    let (a, o) = (auto.json(), off.success().json());
    assert_eq!(field(&a, "method"), "sparse shift-invert");
    assert_eq!(uint(&a, "rank"), uint(&o, "rank"));
    assert_eq!(uint(&a, "mobility"), uint(&o, "mobility"));
}
