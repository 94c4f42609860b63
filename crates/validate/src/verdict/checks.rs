//! The `[[check]]` rules: whether the paper's own numbers agree with each other (the claims a
//! check names, and a relation between them).

use super::*;

/// One claim named by a `[[check]]`.
#[derive(Debug, Clone)]
pub struct CheckMember<'a> {
    /// The claim's id.
    pub id: &'a str,
    /// Its printed number.
    pub paper: &'a Printed,
    /// Its unit.
    pub unit: Unit,
    /// Its tolerance.
    pub tolerance: Tolerance,
}

/// Whether printed numbers that should be one quantity agree: they do when some value lies
/// within every claim's tolerance of its printed value (in SI). `detail` says why not.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckOutcome {
    /// Whether one value lies within every member's tolerance.
    pub agree: bool,
    /// The intervals, and why they do not meet.
    pub detail: String,
}

/// Judge a `[[check]]`: whether its members' printed numbers can be one value ([`CheckOutcome`]).
pub fn check(members: &[CheckMember]) -> CheckOutcome {
    let intervals: Vec<(f64, f64, f64)> = members
        .iter()
        .map(|m| {
            let p = m.unit.si(m.paper.value);
            let t = m.unit.si(m.tolerance.bound(m.paper));
            let slack = REPRESENTATION_SLACK * (p.abs() + t);
            (p - t - slack, p + t + slack, p)
        })
        .collect();
    let lo = intervals
        .iter()
        .map(|i| i.0)
        .fold(f64::NEG_INFINITY, f64::max);
    let hi = intervals.iter().map(|i| i.1).fold(f64::INFINITY, f64::min);
    let agree = lo <= hi;
    let listed: Vec<String> = members
        .iter()
        .map(|m| {
            format!(
                "{} ({}, {})",
                with_unit(&m.paper.text, m.unit),
                m.id,
                m.tolerance.describe(m.paper, m.unit)
            )
        })
        .collect();
    let detail = if agree {
        format!("printed {} agree", listed.join(" and "))
    } else {
        format!(
            "printed {} disagree: no value lies within both tolerances",
            listed.join(" and ")
        )
    };
    CheckOutcome { agree, detail }
}

/// Whether a relation over printed numbers can hold: it does when some choice of values,
/// each within its claim's tolerance of the printed value (in SI), satisfies it. The
/// expression is evaluated at every corner of that box (exact for relations monotone in each
/// value, such as sums, products of positive numbers and quotients).
/// `constants` are study values the relation names beside the printed numbers (exact).
pub fn check_relation(
    rel: &Relation,
    members: &[CheckMember],
    constants: &[(String, f64)],
) -> CheckOutcome {
    let n = members.len().min(12);
    let value = |m: &CheckMember, side: f64| {
        let p = m.unit.si(m.paper.value);
        let t = m.unit.si(m.tolerance.bound(m.paper));
        p + side * (t + REPRESENTATION_SLACK * (p.abs() + t))
    };
    let eval = |pick: &dyn Fn(usize) -> f64| -> Option<(f64, f64)> {
        let lookup = |name: &str| {
            members
                .iter()
                .position(|m| m.id == name)
                .map(pick)
                .or_else(|| constants.iter().find(|(n, _)| n == name).map(|(_, x)| *x))
                .map(crate::tree::Value::Num)
        };
        let l = crate::expr::evaluate(&rel.lhs, &lookup).ok()?;
        let r = crate::expr::evaluate(&rel.rhs, &lookup).ok()?;
        Some((l, r))
    };
    let centre = eval(&|i| value(&members[i], 0.0));
    // lhs − rhs over the corners: a relation holds for some value in the box when the
    // difference can take the sign it needs (for `==`, both: the box is connected, so the
    // difference passes through 0 in between).
    let (mut dmin, mut dmax) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut scale = 0.0f64;
    for corner in 0..(1usize << n) {
        let pick = |i: usize| {
            let side = if i < n && corner & (1 << i) != 0 {
                1.0
            } else {
                -1.0
            };
            value(&members[i], side)
        };
        if let Some((l, r)) = eval(&pick) {
            dmin = dmin.min(l - r);
            dmax = dmax.max(l - r);
            scale = scale.max(l.abs()).max(r.abs());
        }
    }
    let slack = REPRESENTATION_SLACK * scale;
    let agree = dmin.is_finite()
        && match rel.op {
            Op::Le | Op::Lt => dmin <= slack,
            Op::Ge | Op::Gt => dmax >= -slack,
            Op::Eq => dmin <= slack && dmax >= -slack,
        };
    let mut listed: Vec<String> = members
        .iter()
        .map(|m| format!("{} = {}", m.id, with_unit(&m.paper.text, m.unit)))
        .collect();
    listed.extend(
        constants
            .iter()
            .map(|(n, x)| format!("ours {n} = {} (SI)", sig(*x, 5))),
    );
    let sides = centre.map_or(String::new(), |(l, r)| {
        format!(" ({} {} {} in SI)", sig(l, 5), rel.op.text(), sig(r, 5))
    });
    let detail = if agree {
        format!("printed {}: `{}` holds{sides}", listed.join(", "), rel.text)
    } else {
        format!(
            "printed {}: `{}` fails{sides}, for every value within the printed tolerances",
            listed.join(", "),
            rel.text
        )
    };
    CheckOutcome { agree, detail }
}
