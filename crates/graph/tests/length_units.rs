//! Length units in expressions (`40 mm`, `2.5 cm`, `0.3 m`): each value against its definition
//! in metres, and the promise that no expression valid before reads differently.

use screwkit_graph::expr::parse;

fn ev(src: &str, vars: &dyn Fn(&str) -> Option<f64>) -> f64 {
    parse(src)
        .unwrap_or_else(|e| panic!("{src}: {e:?}"))
        .eval::<f64>(vars)
        .unwrap_or_else(|e| panic!("{src}: {e}"))
}

fn none(_: &str) -> Option<f64> {
    None
}

/// Relative agreement to 1e-15 (one multiplication by the factor rounds once).
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-15 * b.abs().max(1e-300)
}

#[test]
fn units_give_metres() {
    for (src, metres) in [
        ("40 mm", 0.040),
        ("40mm", 0.040),
        ("2.5 cm", 0.025),
        ("0.3 m", 0.3),
        ("3m", 3.0),
        ("-4 mm", -0.004),
        ("(1 + 2) cm", 0.03),
        ("40 mm / 2", 0.020),
        ("2 mm^2", 4e-6),
        ("1e3 mm", 1.0),
    ] {
        assert!(close(ev(src, &none), metres), "{src} = {}", ev(src, &none));
    }
}

#[test]
fn units_apply_to_params() {
    let vars = |n: &str| match n {
        "d" => Some(40.0),
        "m" => Some(7.0),
        "mm" => Some(11.0),
        _ => None,
    };
    assert!(close(ev("d mm", &vars), 0.040));
    assert!(close(ev("sqrt(d) cm", &vars), 40f64.sqrt() * 0.01));
    // A param named like a unit stays a name where an operand starts.
    assert_eq!(ev("m", &vars), 7.0);
    assert_eq!(ev("2 * m", &vars), 14.0);
    assert_eq!(ev("mm + 1", &vars), 12.0);
    assert!(close(ev("m mm", &vars), 0.007));
}

#[test]
fn printed_text_reads_back_to_the_same_value() {
    for src in ["40 mm", "2.5 cm / 3", "(x + 1) mm", "7 m"] {
        let vars = |n: &str| (n == "x").then_some(0.3);
        let e = parse(src).unwrap();
        let again = parse(&e.to_text()).unwrap();
        assert_eq!(
            e.eval::<f64>(&vars).unwrap(),
            again.eval::<f64>(&vars).unwrap(),
            "{src} printed as {}",
            e.to_text()
        );
    }
}

#[test]
fn two_units_are_refused_at_the_second() {
    for (src, at) in [("40 mm mm", 6..8), ("40 mm deg", 6..9), ("90 deg m", 7..8)] {
        let e = parse(src).expect_err(src);
        assert_eq!(e.span, at, "{src}: {}", e.message);
        assert!(e.message.contains("second unit"), "{src}: {}", e.message);
    }
}
