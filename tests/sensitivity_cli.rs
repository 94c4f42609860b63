//! End-to-end: `screwkit solve --sensitivity PARAM`. The JSON object carries the exact
//! derivatives; they agree with central differences of the binary's own output under
//! `--param PARAM=p±h`; an unknown param is a usage error (exit 2) whose help lists the params.

use crate::common;

use common::{json_of, run};
use serde_json::Value;

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn vec3(v: &Value) -> [f64; 3] {
    let a = v.as_array().unwrap_or_else(|| panic!("not an array: {v}"));
    assert_eq!(a.len(), 3, "{v}");
    [num(&a[0]), num(&a[1]), num(&a[2])]
}

const BASE: [&str; 7] = [
    "solve",
    "graphs/four-bar.toml",
    "--set",
    "O2=90deg",
    "--rate",
    "O2=1",
    "--json",
];

#[test]
fn solve_json_has_the_sensitivities_object() {
    let mut args = BASE.to_vec();
    args.extend(["--sensitivity", "b"]);
    let v = json_of(&args);
    // The solve's own fields are still there.
    assert!(v["points"]["P"]["velocity"].is_array());
    let b = &v["sensitivities"]["b"];
    assert!(b.is_object(), "{v}");
    for id in ["O2", "A", "B", "O4"] {
        for key in ["q", "qd", "qdd"] {
            num(&b["joints"][id][key]);
        }
    }
    // The input is held: its derivatives are zero.
    for key in ["q", "qd", "qdd"] {
        assert_eq!(num(&b["joints"]["O2"][key]), 0.0);
    }
    let p = &b["points"]["P"];
    for key in ["position", "velocity", "acceleration"] {
        vec3(&p[key]);
    }
    let speed = num(&p["speed"]);
    // d|v|/db = v·(dv/db)/|v| from the same output.
    let vel = vec3(&v["points"]["P"]["velocity"]);
    let dv = vec3(&p["velocity"]);
    let norm = vel.iter().map(|x| x * x).sum::<f64>().sqrt();
    let expect = vel.iter().zip(&dv).map(|(a, b)| a * b).sum::<f64>() / norm;
    assert!((speed - expect).abs() < 1e-14, "{speed} vs {expect}");
}

#[test]
fn solve_sensitivities_agree_with_differences_of_the_cli_itself() {
    // h = 1e-4 relative: the CLI's Newton tolerance (1e-12) bounds the roundoff of the
    // differences at ~1e-12/h ≈ 1e-7 relative; truncation is ~h² ≈ 1e-8. Tolerance 1e-5.
    let b0 = 0.12;
    let h = 1e-4 * b0;
    let mut args = BASE.to_vec();
    args.extend(["--accel", "O2=-0.5", "--sensitivity", "b"]);
    let exact = json_of(&args);
    let at = |b: f64| {
        let set = format!("b={b:.17e}");
        let mut args = BASE.to_vec();
        args.extend(["--accel", "O2=-0.5", "--param", &set]);
        json_of(&args)
    };
    let (plus, minus) = (at(b0 + h), at(b0 - h));
    let mut worst = 0.0f64;
    for key in ["position", "velocity", "acceleration"] {
        let d = vec3(&exact["sensitivities"]["b"]["points"]["P"][key]);
        let (a, m) = (
            vec3(&plus["points"]["P"][key]),
            vec3(&minus["points"]["P"][key]),
        );
        let scale = d.iter().fold(0.0f64, |s, x| s.max(x.abs()));
        for i in 0..3 {
            let fd = (a[i] - m[i]) / (2.0 * h);
            let err = (d[i] - fd).abs() / scale;
            assert!(err < 1e-5, "d{key}[{i}]/db: {} vs {fd} ({err:.1e})", d[i]);
            worst = worst.max(err);
        }
    }
    for id in ["A", "B", "O4"] {
        for key in ["q", "qd", "qdd"] {
            let d = num(&exact["sensitivities"]["b"]["joints"][id][key]);
            let fd = (num(&plus["joints"][id][key]) - num(&minus["joints"][id][key])) / (2.0 * h);
            let err = (d - fd).abs() / d.abs().max(1e-3);
            assert!(err < 1e-5, "d{key}_{id}/db: {d} vs {fd} ({err:.1e})");
            worst = worst.max(err);
        }
    }
    println!("CLI d/db against CLI differences: worst relative error {worst:.1e}");
}

#[test]
fn several_params_and_the_text_table() {
    let mut args = BASE.to_vec();
    args.extend([
        "--sensitivity",
        "a",
        "--sensitivity",
        "d",
        "--sensitivity",
        "a",
    ]);
    let v = json_of(&args);
    let keys: Vec<&String> = v["sensitivities"].as_object().unwrap().keys().collect();
    assert_eq!(keys, ["a", "d"]);
    let r = run(&[
        "solve",
        "graphs/four-bar.toml",
        "--set",
        "O2=90deg",
        "--rate",
        "O2=1",
        "--sensitivity",
        "c",
    ]);
    let text = &r.success().stdout;
    assert!(text.contains("sensitivity to c"), "{text}");
    assert!(text.contains("dq/dc") && text.contains("d|v|/dc"), "{text}");
}

#[test]
fn an_unknown_param_exits_2_listing_the_params() {
    let mut args = BASE.to_vec();
    args.extend(["--sensitivity", "nosuch"]);
    run(&args).input_error(&[
        "no param `nosuch`",
        "help: the params of this file are: d, a, b, c, theta",
    ]);
}
