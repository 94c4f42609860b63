//! Relations `LHS OP RHS` between expressions (`<=`, `>=`, `<`, `>`, `==`): a statement's
//! `holds` (over study values: "the 24-unit ring stows smaller") and a `[[check]]`'s
//! `holds` (over the paper's own printed numbers, named by claim id: "an average lies
//! between its minimum and its maximum").

use crate::expr::{self, Expr, ExprError, Span};

/// A comparison.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Op {
    /// `<=`
    Le,
    /// `>=`
    Ge,
    /// `<`
    Lt,
    /// `>`
    Gt,
    /// `==`
    Eq,
}

impl Op {
    /// The operator as written.
    pub fn text(self) -> &'static str {
        match self {
            Op::Le => "<=",
            Op::Ge => ">=",
            Op::Lt => "<",
            Op::Gt => ">",
            Op::Eq => "==",
        }
    }

    /// Whether `lhs OP rhs` holds, `slack` allowed on the side the comparison is strict
    /// about (equality: |lhs − rhs| ≤ slack).
    pub fn holds(self, lhs: f64, rhs: f64, slack: f64) -> bool {
        match self {
            Op::Le | Op::Lt => lhs <= rhs + slack,
            Op::Ge | Op::Gt => lhs + slack >= rhs,
            Op::Eq => (lhs - rhs).abs() <= slack,
        }
    }
}

/// A parsed relation; spans are offsets into its text.
#[derive(Debug, Clone, PartialEq)]
pub struct Relation {
    /// The relation as written.
    pub text: String,
    /// The left side.
    pub lhs: Expr,
    /// The comparison.
    pub op: Op,
    /// The right side.
    pub rhs: Expr,
}

/// Parse `LHS OP RHS`: exactly one comparison, outside backticks.
pub fn parse(text: &str) -> Result<Relation, ExprError> {
    let bytes = text.as_bytes();
    let mut found: Option<(usize, usize, Op)> = None;
    let mut quoted = false;
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        if c == b'`' {
            quoted = !quoted;
        } else if !quoted && matches!(c, b'<' | b'>' | b'=') {
            let two = bytes.get(i + 1) == Some(&b'=');
            let (op, len) = match (c, two) {
                (b'<', true) => (Op::Le, 2),
                (b'>', true) => (Op::Ge, 2),
                (b'=', true) => (Op::Eq, 2),
                (b'<', false) => (Op::Lt, 1),
                (b'>', false) => (Op::Gt, 1),
                _ => {
                    return Err(ExprError::new(
                        "a single `=` is not a comparison",
                        i..i + 1,
                        "write `==` for equality, or `<=`, `>=`, `<`, `>`",
                    ));
                }
            };
            if found.is_some() {
                return Err(ExprError::new(
                    "a second comparison",
                    i..i + len,
                    "a relation compares two expressions once: `a <= b` (write `a <= b` and `b <= c` as two)",
                ));
            }
            found = Some((i, len, op));
            i += len;
            continue;
        }
        i += 1;
    }
    let Some((at, len, op)) = found else {
        return Err(ExprError::new(
            "no comparison",
            0..text.len(),
            "write a relation: `a <= b`, `a >= b`, `a < b`, `a > b` or `a == b`",
        ));
    };
    let shift = |e: ExprError, by: usize| ExprError {
        span: e.span.start + by..e.span.end + by,
        ..e
    };
    let lhs = expr::parse(&text[..at])?;
    let rhs = expr::parse(&text[at + len..]).map_err(|e| shift(e, at + len))?;
    let rhs = offset(rhs, at + len);
    Ok(Relation {
        text: text.to_string(),
        lhs,
        op,
        rhs,
    })
}

/// The expression with every span moved by `by` (the right-hand side is parsed on its own).
fn offset(mut e: Expr, by: usize) -> Expr {
    fn walk(e: &mut Expr, by: usize) {
        e.span = e.span.start + by..e.span.end + by;
        match &mut e.kind {
            expr::Kind::Number(_) | expr::Kind::Pi | expr::Kind::Name(_) => {}
            expr::Kind::Neg(x) | expr::Kind::Deg(x) => walk(x, by),
            expr::Kind::Binary { lhs, rhs, .. } => {
                walk(lhs, by);
                walk(rhs, by);
            }
            expr::Kind::Call { args, .. } => args.iter_mut().for_each(|a| walk(a, by)),
        }
    }
    walk(&mut e, by);
    e
}

impl Relation {
    /// Every name with its span in the relation's text, in source order, once each.
    pub fn names(&self) -> Vec<(&str, Span)> {
        let mut out: Vec<(&str, Span)> = Vec::new();
        for (n, s) in self.lhs.names().into_iter().chain(self.rhs.names()) {
            if !out.iter().any(|(m, _)| *m == n) {
                out.push((n, s));
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_comparison_splits_the_text_with_spans_into_the_whole() {
        let r = parse("a.x * 53 >= 2 * b.y").unwrap();
        assert_eq!(r.op, Op::Ge);
        let names = r.names();
        assert_eq!(names.len(), 2);
        assert_eq!(&r.text[names[0].1.clone()], "a.x");
        assert_eq!(&r.text[names[1].1.clone()], "b.y");
    }

    #[test]
    fn relations_without_or_with_two_comparisons_are_refused_where_they_go_wrong() {
        assert_eq!(parse("a + b").unwrap_err().message, "no comparison");
        let e = parse("a <= b <= c").unwrap_err();
        assert_eq!(e.message, "a second comparison");
        assert_eq!(e.span, 7..9);
        assert!(parse("a = b").unwrap_err().help.contains("=="));
        // An error in the right-hand side points into the whole text.
        let e = parse("a <= (b").unwrap_err();
        assert!(e.span.start >= 5, "{e:?}");
    }

    #[test]
    fn comparison_with_slack_is_decided_on_the_side_it_is_strict_about() {
        assert!(Op::Le.holds(1.0, 1.0, 0.0));
        assert!(Op::Le.holds(1.05, 1.0, 0.1));
        assert!(!Op::Le.holds(1.2, 1.0, 0.1));
        assert!(Op::Ge.holds(0.95, 1.0, 0.1));
        assert!(!Op::Ge.holds(0.8, 1.0, 0.1));
        assert!(Op::Eq.holds(1.0, 1.05, 0.1));
        assert!(!Op::Eq.holds(1.0, 1.2, 0.1));
    }
}
