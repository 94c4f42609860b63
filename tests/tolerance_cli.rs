//! `screwkit tolerance` end to end: the JSON document (docs/tolerance.md) and the text, the
//! Monte Carlo reproducible by its seed whatever --jobs is, and the refusals with exit 2. The
//! numbers themselves are checked against the closed form in crates/api/tests/tolerance.rs.

use crate::common;

use common::{json_of, run, stdout_of};

const ARGS: [&str; 8] = [
    "tolerance",
    "graphs/four-bar.toml",
    "--set",
    "O2=90deg",
    "--sigma",
    "a=0.1mm",
    "--sigma",
    "c=0.05mm",
];

#[test]
fn json_has_the_first_order_and_the_monte_carlo() {
    let mut args = ARGS.to_vec();
    args.extend(["--samples", "300", "--seed", "5", "--jobs", "1", "--json"]);
    let v = json_of(&args);
    assert_eq!(v["params"][0]["name"], "a");
    assert!((v["params"][0]["sigma"].as_f64().unwrap() - 1e-4).abs() < 1e-18);
    assert!((v["params"][1]["sigma"].as_f64().unwrap() - 5e-5).abs() < 1e-18);
    assert!((v["inputs"]["O2"].as_f64().unwrap() - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    let p = &v["first_order"][0];
    assert_eq!(p["point"], "P");
    // The rms distance is √trace Σ.
    let cov = &p["covariance"];
    let trace: f64 = (0..3).map(|i| cov[i][i].as_f64().unwrap()).sum();
    assert!((p["rms_distance"].as_f64().unwrap() - trace.sqrt()).abs() < 1e-15);
    assert_eq!(p["contributions"].as_array().unwrap().len(), 2);
    let mc = &v["monte_carlo"];
    assert_eq!(mc["samples"], 300);
    assert_eq!(mc["failed"], 0);
    // The same seed on two threads: the same samples, so the same statistics to the last bit.
    let mut two = ARGS.to_vec();
    two.extend(["--samples", "300", "--seed", "5", "--jobs", "2", "--json"]);
    assert_eq!(json_of(&two)["monte_carlo"], *mc);
}

#[test]
fn first_order_only_by_default_and_the_text_names_each_param() {
    let v = json_of(&[&ARGS[..], &["--json"]].concat());
    assert!(v["monte_carlo"].is_null());
    let text = stdout_of(&ARGS);
    for s in ["point P: nominal", "1σ of a", "1σ of c", "first order:"] {
        assert!(text.contains(s), "missing `{s}` in\n{text}");
    }
}

#[test]
fn refusals_exit_2_with_help() {
    run(&["tolerance", "graphs/four-bar.toml", "--sigma", "zz=1mm"])
        .input_error(&["no param `zz`", "the params of this file are"]);
    run(&["tolerance", "graphs/four-bar.toml", "--sigma", "a=0"]).input_error(&["positive"]);
    run(&[
        "tolerance",
        "graphs/four-bar.toml",
        "--sigma",
        "a=1mm",
        "--point",
        "Q",
    ])
    .input_error(&["no point `Q`", "the points of this file are: P"]);
    // --sigma is required: clap's usage error, also exit 2.
    let r = run(&["tolerance", "graphs/four-bar.toml"]);
    assert_eq!(r.status, Some(2), "{}", r.describe());
}
