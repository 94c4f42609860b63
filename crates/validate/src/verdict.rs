//! The verdict rule: a printed number, its tolerance, ours, and the verdict with its reason.
//!
//! - `reproduced`: ours lies within the tolerance of the printed value;
//! - `inconsistent`: it does not, or a `[[check]]` naming the claim failed (the paper's own
//!   numbers disagree);
//! - `not-reproducible`: the claim `needs` what the paper does not give.
//!
//! The reason is generated, never typed: ours, the printed value, the deviation, the
//! tolerance, what failed, then the note.

use crate::paper::ReadingKind;
use crate::relation::{Op, Relation};
use crate::units::Unit;
use serde::Serialize;
use std::fmt;

mod checks;
pub use checks::*;

/// The three verdicts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Verdict {
    /// Ours lies within the tolerance of the printed value.
    Reproduced,
    /// It does not, or a check naming the claim failed.
    Inconsistent,
    /// The claim needs what the paper does not give.
    NotReproducible,
}

impl Verdict {
    /// As in `audit.csv`.
    pub fn word(self) -> &'static str {
        match self {
            Verdict::Reproduced => "reproduced",
            Verdict::Inconsistent => "inconsistent",
            Verdict::NotReproducible => "not-reproducible",
        }
    }
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.word())
    }
}

/// A number exactly as the paper prints it.
#[derive(Debug, Clone, PartialEq)]
pub struct Printed {
    /// As printed.
    pub text: String,
    /// Its value, in the printed unit.
    pub value: f64,
    /// Half a unit in its last printed digit, in the printed unit: what rounding to the
    /// printed digits may have hidden.
    pub half_unit: f64,
    /// Significant digits as printed (`0.01048` has 4, `360` has 3).
    pub significant: usize,
}

impl Printed {
    /// A decimal number as printed: optional sign, digits with an optional point, optional
    /// exponent (`-82.9`, `0.01048`, `360`, `1.5e-3`). Anything else is refused with why.
    pub fn parse(text: &str) -> Result<Printed, String> {
        let t = text.trim();
        let (mantissa, exponent) = match t.find(['e', 'E']) {
            Some(i) => {
                let e = &t[i + 1..];
                let exp: i32 = e
                    .parse()
                    .map_err(|_| format!("`{t}`: the exponent `{e}` is not a whole number"))?;
                (&t[..i], exp)
            }
            None => (t, 0),
        };
        let digits = mantissa.trim_start_matches(['-', '+']);
        let (int, frac) = digits.split_once('.').unwrap_or((digits, ""));
        let ok = |s: &str| s.bytes().all(|b| b.is_ascii_digit());
        if mantissa.len() - digits.len() > 1 || !ok(int) || !ok(frac) || int.len() + frac.len() == 0
        {
            return Err(format!(
                "`{text}` is not a number as printed (digits, an optional point and exponent)"
            ));
        }
        let value: f64 = t.parse().map_err(|_| format!("`{text}` is not a number"))?;
        let all = format!("{int}{frac}");
        let significant = all.trim_start_matches('0').len().max(1);
        // 10^(exponent - decimals) / 2, computed from an exact power of ten.
        let place = exponent - frac.len() as i32;
        let half_unit = 0.5 * 10f64.powi(place);
        Ok(Printed {
            text: t.to_string(),
            value,
            half_unit,
            significant,
        })
    }
}

/// How close ours must be to the printed value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Tolerance {
    /// Half a unit in the last printed digit (the default).
    Printed,
    /// Equal: counts such as a mobility.
    Exact,
    /// `{ rel = r }`: |ours − paper| ≤ r·|paper|.
    Relative(f64),
    /// `{ abs = a }`: |ours − paper| ≤ a, in the printed unit.
    Absolute(f64),
}

impl Tolerance {
    /// The allowed |ours − paper|, in the printed unit.
    pub fn bound(self, paper: &Printed) -> f64 {
        match self {
            Tolerance::Printed => paper.half_unit,
            Tolerance::Exact => 0.0,
            Tolerance::Relative(r) => r * paper.value.abs(),
            Tolerance::Absolute(a) => a,
        }
    }

    /// `±0.05 deg (half a unit in the last printed digit)`.
    pub fn describe(self, paper: &Printed, unit: Unit) -> String {
        let b = self.bound(paper);
        match self {
            Tolerance::Printed => format!(
                "±{} (half a unit in the last printed digit)",
                with_unit(&short(b), unit)
            ),
            Tolerance::Exact => "exact".to_string(),
            Tolerance::Relative(r) => format!(
                "±{} % (relative: ±{})",
                short(100.0 * r),
                with_unit(&short(b), unit)
            ),
            Tolerance::Absolute(_) => format!("±{} (absolute)", with_unit(&short(b), unit)),
        }
    }
}

/// Decimal strings are not exact binary numbers: a bound is widened by this relative amount
/// so that `15.35` against `15.3 ± 0.05` is decided by the digits, not by their binary
/// representation.
const REPRESENTATION_SLACK: f64 = 1e-12;

fn within(dev: f64, bound: f64, paper: f64) -> bool {
    dev.abs() <= bound + REPRESENTATION_SLACK * (paper.abs() + bound)
}

/// What a claim brings to the rule.
#[derive(Debug, Clone)]
pub struct ClaimInput<'a> {
    /// The printed number.
    pub paper: &'a Printed,
    /// Its unit.
    pub unit: Unit,
    /// Its tolerance.
    pub tolerance: Tolerance,
    /// Ours in SI, when the claim has `ours`.
    pub ours: Option<f64>,
    /// The readings of an ambiguous paper, each with its value in SI.
    pub readings: Vec<ReadingInput<'a>>,
    /// A statement and its decided relation.
    pub statement: Option<StatementInput<'a>>,
    /// What the paper omits, when the claim has `needs`.
    pub needs: Option<&'a str>,
    /// The claim's note, appended to the reason.
    pub note: Option<&'a str>,
    /// The reasons of the failed checks that name this claim.
    pub failed_checks: Vec<String>,
}

/// A reading and its value (SI).
#[derive(Debug, Clone)]
pub struct ReadingInput<'a> {
    /// The reading's name.
    pub name: &'a str,
    /// What the reading claims of the value.
    pub kind: ReadingKind,
    /// Its value.
    pub value: f64,
    /// A [`ReadingKind::Holds`] reading: whether its relation holds, and why.
    pub decided: Option<Decided>,
    /// The reading's own tolerance, if it has one.
    pub tolerance: Option<Tolerance>,
    /// Shown, not judged.
    pub informative: bool,
}

/// A relation decided: over our values exactly, or over printed numbers within their
/// tolerances ([`check_relation`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Decided {
    /// Whether the relation holds.
    pub holds: bool,
    /// The values compared and the outcome, for the reason.
    pub detail: String,
}

impl Decided {
    /// `lhs OP rhs` over exact values (SI), up to representation.
    pub fn exact(text: &str, op: Op, l: f64, r: f64) -> Decided {
        let holds = op.holds(l, r, REPRESENTATION_SLACK * (l.abs() + r.abs()));
        Decided {
            holds,
            detail: format!(
                "`{text}` is {} {} {} (SI): {}",
                sig(l, 5),
                op.text(),
                sig(r, 5),
                if holds { "holds" } else { "does not hold" }
            ),
        }
    }
}

/// A statement: its text, and (with `holds`) its decided relation.
#[derive(Debug, Clone)]
pub struct StatementInput<'a> {
    /// The statement as the paper makes it.
    pub text: &'a str,
    /// Its relation decided, when it has one.
    pub holds: Option<Decided>,
}

/// A claim's verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Judgement {
    /// The verdict.
    pub verdict: Verdict,
    /// Ours in the printed unit, as text, or `-` without ours.
    pub ours: String,
    /// ours − paper in the printed unit.
    pub deviation: Option<f64>,
    /// Why, generated: ours, the printed value, the deviation, the tolerance, what failed, the note.
    pub reason: String,
}

/// How one judged reading came out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Outcome {
    /// Ours within the tolerance.
    Agrees,
    /// A bound the printed value respects: consistent, not reproduced.
    Respects,
    /// Ours outside the tolerance, or a bound violated beyond it.
    Contradicts,
}

fn value_part(o: f64, c: &ClaimInput, tolerance: Tolerance) -> (String, f64, bool, String) {
    let paper = c.paper;
    let unit = c.unit;
    let dev = o - paper.value;
    let bound = tolerance.bound(paper);
    let ok = if tolerance == Tolerance::Exact {
        dev == 0.0
    } else {
        within(dev, bound, paper.value)
    };
    let text = ours_text(o, paper);
    let mut dev_text = format!("deviation {}", with_unit(&signed(dev), unit));
    if paper.value != 0.0 && dev != 0.0 {
        dev_text.push_str(&format!(" ({} %)", signed(100.0 * dev / paper.value.abs())));
    }
    (text, dev, ok, dev_text)
}

/// Apply the rule: a failed check makes a claim inconsistent whatever else holds (the paper
/// contradicts itself); a statement is decided by its relation; with readings, every judged
/// reading must agree for `reproduced` and contradict for `inconsistent` (a verdict that
/// depends on how the paper is read is `not-reproducible`); otherwise `needs` makes it
/// not-reproducible; otherwise the tolerance decides.
pub fn judge(c: &ClaimInput) -> Judgement {
    let unit = c.unit;
    let paper = c.paper;
    let mut parts = Vec::new();
    let mut deviation = None;
    let mut agrees = None;
    let mut outcomes: Vec<Outcome> = Vec::new();
    let mut ours = "-".to_string();
    if let Some(st) = &c.statement {
        parts.push(format!("the paper states: {}", st.text));
        if let Some(d) = &st.holds {
            agrees = Some(d.holds);
            ours = if d.holds { "holds" } else { "does not hold" }.to_string();
            parts.push(d.detail.clone());
        }
    } else if let Some(si) = c.ours {
        let (text, dev, ok, dev_text) = value_part(unit.from_si(si), c, c.tolerance);
        deviation = Some(dev);
        agrees = Some(ok);
        parts.push(format!("ours {}", with_unit(&text, unit)));
        parts.push(format!("printed {}", with_unit(&paper.text, unit)));
        parts.push(dev_text);
        parts.push(format!(
            "tolerance {}: {}",
            c.tolerance.describe(paper, unit),
            if ok { "within" } else { "outside" }
        ));
        ours = text;
    } else {
        parts.push(format!("printed {}", with_unit(&paper.text, unit)));
    }
    if c.statement.is_none() && c.readings.iter().any(|r| r.tolerance.is_none()) {
        parts.push(format!("tolerance {}", c.tolerance.describe(paper, unit)));
    }
    for r in &c.readings {
        let x = unit.from_si(r.value);
        let tolerance = r.tolerance.unwrap_or(c.tolerance);
        let (outcome, text) = match r.kind {
            ReadingKind::Holds(_) => {
                let d = r.decided.clone().unwrap_or(Decided {
                    holds: false,
                    detail: "not decided".into(),
                });
                if ours == "-" {
                    ours = if d.holds { "holds" } else { "does not hold" }.to_string();
                }
                (
                    if d.holds {
                        Outcome::Agrees
                    } else {
                        Outcome::Contradicts
                    },
                    d.detail,
                )
            }
            ReadingKind::Value => {
                let (text, dev, ok, dev_text) = value_part(x, c, tolerance);
                if ours == "-" {
                    ours = text.clone();
                    deviation = Some(dev);
                }
                (
                    if ok {
                        Outcome::Agrees
                    } else {
                        Outcome::Contradicts
                    },
                    format!(
                        "ours {}, {dev_text}: {}",
                        with_unit(&text, unit),
                        if ok { "within" } else { "outside" }
                    ),
                )
            }
            ReadingKind::AtLeast | ReadingKind::AtMost => {
                let t = tolerance.bound(paper);
                let slack = REPRESENTATION_SLACK * (paper.value.abs() + t + x.abs());
                let (ok, word) = if r.kind == ReadingKind::AtLeast {
                    (paper.value + t + slack >= x, "at least")
                } else {
                    (paper.value - t - slack <= x, "at most")
                };
                (
                    if ok {
                        Outcome::Respects
                    } else {
                        Outcome::Contradicts
                    },
                    format!(
                        "the printed value must be {word} {}: {}",
                        with_unit(&sig(x, 5), unit),
                        if ok { "it is" } else { "it is not" }
                    ),
                )
            }
        };
        if r.informative {
            parts.push(format!("{} (shown, not judged): {text}", r.name));
        } else {
            parts.push(format!("{}: {text}", r.name));
            outcomes.push(outcome);
        }
    }
    let verdict = if !c.failed_checks.is_empty() {
        parts.extend(c.failed_checks.iter().cloned());
        Verdict::Inconsistent
    } else if !outcomes.is_empty() {
        if outcomes.iter().all(|o| *o == Outcome::Contradicts) {
            Verdict::Inconsistent
        } else if c.needs.is_none() && outcomes.iter().all(|o| *o == Outcome::Agrees) {
            Verdict::Reproduced
        } else {
            if outcomes.contains(&Outcome::Contradicts) {
                parts.push("the verdict depends on how the paper is read".to_string());
            }
            Verdict::NotReproducible
        }
    } else if c.needs.is_some() {
        Verdict::NotReproducible
    } else if agrees == Some(true) {
        Verdict::Reproduced
    } else {
        Verdict::Inconsistent
    };
    if let Some(needs) = c.needs {
        parts.push(format!("not reproducible without {needs}"));
    }
    if let Some(note) = c.note.filter(|n| !n.trim().is_empty()) {
        parts.push(note.trim().to_string());
    }
    Judgement {
        verdict,
        ours,
        deviation,
        reason: parts.join("; "),
    }
}

/// `x unit`, or `x` for a pure number.
fn with_unit(x: &str, unit: Unit) -> String {
    if unit.name == "-" {
        x.to_string()
    } else {
        format!("{x} {}", unit.name)
    }
}

/// Ours to two more significant digits than printed (at least 4), an integer as an integer
/// when the paper prints an integer.
pub fn ours_text(x: f64, paper: &Printed) -> String {
    let integer_printed = !paper.text.contains(['.', 'e', 'E']);
    if integer_printed && x.fract() == 0.0 && x.abs() < 1e15 {
        return format!("{}", x as i64);
    }
    sig(x, (paper.significant + 2).max(4))
}

/// `x` to `n` significant digits: plain between 1e-4 and 1e7, else with an exponent.
pub fn sig(x: f64, n: usize) -> String {
    if x == 0.0 {
        return "0".to_string();
    }
    if !x.is_finite() {
        return format!("{x}");
    }
    let a = x.abs();
    if !(1e-4..1e7).contains(&a) {
        return format!("{:.*e}", n.saturating_sub(1), x);
    }
    // The magnitude after rounding to n digits (0.99999 to 4 digits is 1.000, not 0.9999).
    let e = format!("{:.*e}", n.saturating_sub(1), x);
    let magnitude: i32 = e
        .split_once('e')
        .and_then(|(_, m)| m.parse().ok())
        .unwrap_or(0);
    let decimals = (n as i32 - 1 - magnitude).max(0) as usize;
    format!("{x:.decimals$}")
}

/// Three significant digits without trailing zeros (`0.05`, `5e-6`).
fn short(x: f64) -> String {
    let s = sig(x, 3);
    match s.split_once('e') {
        Some((m, e)) if m.contains('.') => {
            format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
        }
        Some(_) => s,
        None if s.contains('.') => s.trim_end_matches('0').trim_end_matches('.').to_string(),
        None => s,
    }
}

/// A deviation: sign always, three significant digits.
fn signed(x: f64) -> String {
    let s = sig(x, 3);
    if x > 0.0 { format!("+{s}") } else { s }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::unit;

    fn rel_eq(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * b.abs()
    }

    #[test]
    fn printed_digits_set_half_a_unit_in_the_last_place() {
        // Hand-computed: the last digit of 0.01048 is the 1e-5 place, half of it 5e-6.
        assert!(rel_eq(Printed::parse("0.01048").unwrap().half_unit, 5e-6));
        assert!(rel_eq(Printed::parse("15.3").unwrap().half_unit, 0.05));
        assert!(rel_eq(Printed::parse("360").unwrap().half_unit, 0.5));
        assert!(rel_eq(Printed::parse("-82.9").unwrap().half_unit, 0.05));
        assert!(rel_eq(Printed::parse("1.5e-3").unwrap().half_unit, 5e-5));
        assert!(rel_eq(Printed::parse("2E3").unwrap().half_unit, 500.0));
        assert_eq!(Printed::parse("0.01048").unwrap().significant, 4);
        assert_eq!(Printed::parse("360").unwrap().significant, 3);
        assert_eq!(Printed::parse("-82.9").unwrap().value, -82.9);
        for bad in ["", "1,5", "abc", "1.2.3", "--1", "1e", "≈3", ".", "1e0.5"] {
            assert!(Printed::parse(bad).is_err(), "{bad}");
        }
    }

    fn claim<'a>(
        paper: &'a Printed,
        unit: &str,
        tol: Tolerance,
        ours: Option<f64>,
    ) -> ClaimInput<'a> {
        ClaimInput {
            paper,
            unit: crate::units::unit(unit).unwrap(),
            tolerance: tol,
            ours,
            readings: Vec::new(),
            statement: None,
            needs: None,
            note: None,
            failed_checks: Vec::new(),
        }
    }

    #[test]
    fn ours_in_si_is_compared_in_the_printed_unit() {
        // 15.3 mm printed: 0.01534 m is 15.34 mm, inside ±0.05 mm; 0.01536 m is outside.
        let p = Printed::parse("15.3").unwrap();
        let j = judge(&claim(&p, "mm", Tolerance::Printed, Some(0.01534)));
        assert_eq!(j.verdict, Verdict::Reproduced, "{}", j.reason);
        assert!(rel_eq(j.deviation.unwrap(), 0.04));
        let j = judge(&claim(&p, "mm", Tolerance::Printed, Some(0.01536)));
        assert_eq!(j.verdict, Verdict::Inconsistent, "{}", j.reason);
        // -82.9 deg printed: ours -1.4469 rad = -82.9013 deg (0.0013 off: within ±0.05);
        // -1.4460 rad = -82.8497 deg (0.0503 off: outside).
        let p = Printed::parse("-82.9").unwrap();
        let j = judge(&claim(&p, "deg", Tolerance::Printed, Some(-1.4469)));
        assert_eq!(j.verdict, Verdict::Reproduced, "{}", j.reason);
        let j = judge(&claim(&p, "deg", Tolerance::Printed, Some(-1.4460)));
        assert_eq!(j.verdict, Verdict::Inconsistent, "{}", j.reason);
    }

    #[test]
    fn relative_absolute_and_exact_tolerances() {
        let p = Printed::parse("200").unwrap();
        // rel 0.05 of 200 is 10: 209.9 in, 210.1 out.
        let t = Tolerance::Relative(0.05);
        assert_eq!(
            judge(&claim(&p, "-", t, Some(209.9))).verdict,
            Verdict::Reproduced
        );
        assert_eq!(
            judge(&claim(&p, "-", t, Some(210.1))).verdict,
            Verdict::Inconsistent
        );
        // abs 0.005 mm is 5e-6 m: 200.004 mm in, 200.006 mm out.
        let t = Tolerance::Absolute(0.005);
        assert_eq!(
            judge(&claim(&p, "mm", t, Some(0.200004))).verdict,
            Verdict::Reproduced
        );
        assert_eq!(
            judge(&claim(&p, "mm", t, Some(0.200006))).verdict,
            Verdict::Inconsistent
        );
        // exact: a count.
        let one = Printed::parse("1").unwrap();
        let j = judge(&claim(&one, "-", Tolerance::Exact, Some(1.0)));
        assert_eq!((j.verdict, j.ours.as_str()), (Verdict::Reproduced, "1"));
        assert!(
            j.reason
                .starts_with("ours 1; printed 1; deviation 0; tolerance exact"),
            "{}",
            j.reason
        );
        let j = judge(&claim(&one, "-", Tolerance::Exact, Some(1.0 + 1e-15)));
        assert_eq!(j.verdict, Verdict::Inconsistent);
        let j = judge(&claim(&one, "-", Tolerance::Exact, Some(2.0)));
        assert_eq!(j.verdict, Verdict::Inconsistent);
    }

    #[test]
    fn needs_is_not_reproducible_and_says_what_is_missing() {
        let p = Printed::parse("0.01048").unwrap();
        let mut c = claim(&p, "mm", Tolerance::Printed, None);
        c.needs = Some("the bars' cross-sections");
        c.note = Some("Table 5");
        let j = judge(&c);
        assert_eq!(j.verdict, Verdict::NotReproducible);
        assert_eq!(j.ours, "-");
        assert_eq!(
            j.reason,
            "printed 0.01048 mm; not reproducible without the bars' cross-sections; Table 5"
        );
    }

    #[test]
    fn a_failed_check_makes_its_claims_inconsistent() {
        // 0.01048 mm (±5e-6 mm) and 0.0125 mm (±5e-5 mm) have no common value: the check fails.
        let a = Printed::parse("0.01048").unwrap();
        let b = Printed::parse("0.0125").unwrap();
        let mm = unit("mm").unwrap();
        let members = [
            CheckMember {
                id: "t4",
                paper: &a,
                unit: mm,
                tolerance: Tolerance::Printed,
            },
            CheckMember {
                id: "t5",
                paper: &b,
                unit: mm,
                tolerance: Tolerance::Printed,
            },
        ];
        let out = check(&members);
        assert!(!out.agree, "{}", out.detail);
        // 0.01048 mm and 0.0105 mm (±5e-5 mm: 0.01045..0.01055) overlap: it holds.
        let c = Printed::parse("0.0105").unwrap();
        let ok = check(&[
            members[0].clone(),
            CheckMember {
                id: "t6",
                paper: &c,
                unit: mm,
                tolerance: Tolerance::Printed,
            },
        ]);
        assert!(ok.agree, "{}", ok.detail);
        // Units convert before the intervals meet: 10.48 µm is 0.01048 mm.
        let d = Printed::parse("1.048e-5").unwrap();
        let m = unit("m").unwrap();
        let ok = check(&[
            members[0].clone(),
            CheckMember {
                id: "si",
                paper: &d,
                unit: m,
                tolerance: Tolerance::Printed,
            },
        ]);
        assert!(ok.agree, "{}", ok.detail);
        // A claim that would be reproduced is inconsistent when its check failed, and even a
        // `needs` claim is: the paper's own numbers disagree.
        let mut cl = claim(&a, "mm", Tolerance::Printed, Some(0.01048e-3));
        assert_eq!(judge(&cl).verdict, Verdict::Reproduced);
        cl.failed_checks = vec![format!("check `t4.vs.t5` failed: {}", out.detail)];
        let j = judge(&cl);
        assert_eq!(j.verdict, Verdict::Inconsistent);
        assert!(j.reason.contains("check `t4.vs.t5` failed"), "{}", j.reason);
        cl.ours = None;
        cl.needs = Some("the load case");
        assert_eq!(judge(&cl).verdict, Verdict::Inconsistent);
    }

    #[test]
    fn ours_is_printed_to_two_more_digits_than_the_paper() {
        let p = |t: &str| Printed::parse(t).unwrap();
        assert_eq!(ours_text(65.16592, &p("65.17")), "65.1659");
        assert_eq!(ours_text(1.0 - 1e-16, &p("1")), "1.000");
        assert_eq!(ours_text(2.0, &p("2")), "2");
        assert_eq!(ours_text(1.048123e-5, &p("1.048e-5")), "1.04812e-5");
        assert_eq!(sig(0.99999, 4), "1.000");
        assert_eq!(sig(-0.012, 3), "-0.0120");
    }

    #[test]
    fn the_reason_reads_ours_printed_deviation_tolerance_then_the_note() {
        let p = Printed::parse("15.3").unwrap();
        let mut c = claim(&p, "deg", Tolerance::Printed, Some(15.312f64.to_radians()));
        c.note = Some("read off Fig. 3");
        let j = judge(&c);
        assert_eq!(
            j.reason,
            "ours 15.312 deg; printed 15.3 deg; deviation +0.0120 deg (+0.0784 %); tolerance ±0.05 deg (half a unit in the last printed digit): within; read off Fig. 3"
        );
    }
}
