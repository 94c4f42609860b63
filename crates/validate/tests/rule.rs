//! The verdict rule's extensions, by hand-computed cases: readings of an ambiguous paper
//! (values and bounds, judged or shown), statements decided by a relation, and checks that
//! are relations between printed numbers.

use screwkit_validate::paper::ReadingKind;
use screwkit_validate::relation;
use screwkit_validate::verdict::{
    CheckMember, ClaimInput, Decided, Printed, ReadingInput, StatementInput, Tolerance, Verdict,
    check_relation, judge,
};

fn unit(name: &str) -> screwkit_validate::units::Unit {
    screwkit_validate::units::unit(name).unwrap()
}

fn with_readings<'a>(
    paper: &'a Printed,
    unit_name: &str,
    readings: Vec<ReadingInput<'a>>,
    needs: Option<&'a str>,
) -> ClaimInput<'a> {
    ClaimInput {
        paper,
        unit: unit(unit_name),
        tolerance: Tolerance::Printed,
        ours: None,
        readings,
        statement: None,
        needs,
        note: None,
        failed_checks: Vec::new(),
    }
}

fn value(name: &str, si: f64) -> ReadingInput<'_> {
    ReadingInput {
        name,
        kind: ReadingKind::Value,
        value: si,
        decided: None,
        tolerance: None,
        informative: false,
    }
}

#[test]
fn readings_reproduce_only_together_and_contradict_only_together() {
    // Printed 180 mm/s: ±0.5 mm/s.
    let p = Printed::parse("180").unwrap();
    // 0.1803 m/s = 180.3 mm/s is within, 0.1811 = 181.1 outside.
    let both_in = judge(&with_readings(
        &p,
        "mm/s",
        vec![value("unit frame", 0.1803), value("ring frame", 0.1797)],
        None,
    ));
    assert_eq!(both_in.verdict, Verdict::Reproduced, "{}", both_in.reason);
    // The first value reading is the `ours` column, in the printed unit.
    assert_eq!(both_in.ours, "180.30");

    let split = judge(&with_readings(
        &p,
        "mm/s",
        vec![value("unit frame", 0.1803), value("ring frame", 0.1811)],
        None,
    ));
    assert_eq!(split.verdict, Verdict::NotReproducible);
    assert!(
        split.reason.contains("depends on how the paper is read"),
        "{}",
        split.reason
    );
    assert!(
        split.reason.contains("unit frame: ours 180.30 mm/s"),
        "{}",
        split.reason
    );

    let both_out = judge(&with_readings(
        &p,
        "mm/s",
        vec![value("unit frame", 0.037), value("ring frame", 0.193)],
        None,
    ));
    assert_eq!(
        both_out.verdict,
        Verdict::Inconsistent,
        "{}",
        both_out.reason
    );
}

#[test]
fn bounds_are_respected_or_violated_beyond_the_printed_tolerance() {
    // A printed maximum of 90 mm/s (±0.5) must be at least the average 89.6 mm/s: respected
    // (89.6 ≤ 90.5) — consistent but not reproduced; at least 90.6: violated.
    let p = Printed::parse("90").unwrap();
    let bound = |si: f64| ReadingInput {
        name: "any profile",
        kind: ReadingKind::AtLeast,
        value: si,
        decided: None,
        tolerance: None,
        informative: false,
    };
    let ok = judge(&with_readings(
        &p,
        "mm/s",
        vec![bound(0.0904)],
        Some("the drive profile"),
    ));
    assert_eq!(ok.verdict, Verdict::NotReproducible, "{}", ok.reason);
    assert!(
        ok.reason.contains("must be at least 90.400 mm/s: it is"),
        "{}",
        ok.reason
    );
    let bad = judge(&with_readings(
        &p,
        "mm/s",
        vec![bound(0.0906)],
        Some("the drive profile"),
    ));
    assert_eq!(bad.verdict, Verdict::Inconsistent, "{}", bad.reason);
    assert!(bad.reason.contains("it is not"), "{}", bad.reason);
    // At most: 90 − 0.5 = 89.5 ≤ 89.6 respects; ≤ 89.4 violates.
    let at_most = |si: f64| ReadingInput {
        name: "r",
        kind: ReadingKind::AtMost,
        value: si,
        decided: None,
        tolerance: None,
        informative: false,
    };
    assert_eq!(
        judge(&with_readings(&p, "mm/s", vec![at_most(0.0896)], None)).verdict,
        Verdict::NotReproducible
    );
    assert_eq!(
        judge(&with_readings(&p, "mm/s", vec![at_most(0.0894)], None)).verdict,
        Verdict::Inconsistent
    );
}

#[test]
fn informative_readings_are_shown_and_never_decide() {
    let p = Printed::parse("360").unwrap();
    let shown = ReadingInput {
        name: "our quintic drive",
        kind: ReadingKind::Value,
        value: 0.0691,
        decided: None,
        tolerance: None,
        informative: true,
    };
    let j = judge(&with_readings(
        &p,
        "mm/s",
        vec![shown],
        Some("the drive profile"),
    ));
    assert_eq!(j.verdict, Verdict::NotReproducible);
    assert!(
        j.reason
            .contains("our quintic drive (shown, not judged): ours 69.100 mm/s"),
        "{}",
        j.reason
    );
    assert_eq!(j.ours, "69.100");
}

#[test]
fn a_statement_is_decided_by_its_relation_over_our_values() {
    let p = Printed {
        text: "24 units stow smaller".into(),
        value: f64::NAN,
        half_unit: 0.0,
        significant: 0,
    };
    let mk = |l: f64, r: f64| ClaimInput {
        paper: &p,
        unit: unit("-"),
        tolerance: Tolerance::Printed,
        ours: None,
        readings: Vec::new(),
        statement: Some(StatementInput {
            text: "24 units stow smaller",
            holds: Some(Decided::exact("v24 < v12", relation::Op::Lt, l, r)),
        }),
        needs: None,
        note: None,
        failed_checks: Vec::new(),
    };
    assert_eq!(judge(&mk(78.0, 154.8)).verdict, Verdict::Reproduced);
    let no = judge(&mk(160.0, 154.8));
    assert_eq!(no.verdict, Verdict::Inconsistent);
    assert!(no.reason.contains("does not hold"), "{}", no.reason);
}

#[test]
fn a_relation_check_fails_only_when_no_value_within_the_tolerances_satisfies_it() {
    let avg = Printed::parse("0.5").unwrap();
    let max = Printed::parse("0.3075").unwrap();
    let m = |id: &'static str, p: &'static Printed| CheckMember {
        id,
        paper: p,
        unit: unit("rad/s^2"),
        tolerance: Tolerance::Printed,
    };
    let avg: &'static Printed = Box::leak(Box::new(avg));
    let max: &'static Printed = Box::leak(Box::new(max));
    let rel = relation::parse("b.e_avg <= b.e_max").unwrap();
    let out = check_relation(&rel, &[m("b.e_avg", avg), m("b.e_max", max)], &[]);
    assert!(!out.agree, "{}", out.detail);
    assert!(out.detail.contains("fails"), "{}", out.detail);
    // 0.30 (±0.005) <= 0.3075 (±0.00005) holds; 0.31 (±0.005) <= 0.3075 holds at the corner
    // 0.305 <= 0.30755; 0.32 (±0.005) does not.
    for (text, holds) in [("0.30", true), ("0.31", true), ("0.32", false)] {
        let a: &'static Printed = Box::leak(Box::new(Printed::parse(text).unwrap()));
        let out = check_relation(&rel, &[m("b.e_avg", a), m("b.e_max", max)], &[]);
        assert_eq!(out.agree, holds, "{text}: {}", out.detail);
    }
    // Products and quotients: rest to rest, a_avg·T ≥ 2·v_max. 50·53 = 2650 ≥ 720 holds;
    // 13·53 = 689 < 720 fails (13.5·53.5 = 722 ≥ 719 would hold: 13 ± 0.5 and 53 ± 0.5).
    let t: &'static Printed = Box::leak(Box::new(Printed::parse("53").unwrap()));
    let v: &'static Printed = Box::leak(Box::new(Printed::parse("360").unwrap()));
    let rel = relation::parse("a * t >= 2 * v").unwrap();
    let mm = |id: &'static str, p: &'static Printed, u: &str| CheckMember {
        id,
        paper: p,
        unit: unit(u),
        tolerance: Tolerance::Printed,
    };
    for (text, holds) in [("50", true), ("13", true), ("12", false)] {
        let a: &'static Printed = Box::leak(Box::new(Printed::parse(text).unwrap()));
        let out = check_relation(
            &rel,
            &[mm("a", a, "mm/s^2"), mm("t", t, "s"), mm("v", v, "mm/s")],
            &[],
        );
        assert_eq!(out.agree, holds, "{text}: {}", out.detail);
    }
}
