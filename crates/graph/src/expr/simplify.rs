//! Simplifying constructors, bottom-up simplification and substitution.
//!
//! Every rule is exact in IEEE arithmetic (sign changes, adding zero, multiplying by one), so
//! simplification never changes the value of a tree that evaluates, except that `0*x` and
//! `x^0` drop `x`, and with it any evaluation error of `x`.

use super::{BinOp, Expr, ExprKind, Span};
use std::sync::Arc;

fn number(x: f64, span: Span) -> Expr {
    Expr::new(ExprKind::Number(x), span)
}

fn lit(e: &Expr) -> Option<f64> {
    match e.kind {
        ExprKind::Number(x) => Some(x),
        _ => None,
    }
}

fn is(e: &Expr, x: f64) -> bool {
    lit(e) == Some(x)
}

fn raw_binary(op: BinOp, a: Expr, b: Expr, span: Span) -> Expr {
    Expr::new(
        ExprKind::Binary {
            op,
            lhs: Arc::new(a),
            rhs: Arc::new(b),
        },
        span,
    )
}

/// `-e`, with `e`'s outer negation or literal sign absorbed.
pub(super) fn neg(e: Expr, span: Span) -> Expr {
    match e.kind {
        ExprKind::Neg(x) => Arc::unwrap_or_clone(x),
        ExprKind::Number(x) => number(-x, span),
        kind => Expr::new(ExprKind::Neg(Arc::new(Expr::new(kind, e.span))), span),
    }
}

/// Splits `-x` into `x`; anything else is returned as is.
fn strip_neg(e: Expr) -> Result<Expr, Expr> {
    match e.kind {
        ExprKind::Neg(x) => Ok(Arc::unwrap_or_clone(x)),
        kind => Err(Expr::new(kind, e.span)),
    }
}

/// `a op b` with the simplification rules of [`Expr::simplify`].
pub(super) fn binary(op: BinOp, a: Expr, b: Expr, span: Span) -> Expr {
    // Constant folding: evaluate exactly as `eval` would; a failing or non-finite operation is
    // kept for evaluation to report.
    if let (Some(_), Some(_)) = (lit(&a), lit(&b)) {
        let e = raw_binary(op, a, b, span.clone());
        return match e.eval::<f64>(&|_| None) {
            Ok(v) => number(v, span),
            Err(_) => e,
        };
    }
    match op {
        BinOp::Add => {
            if is(&a, 0.0) {
                return b;
            }
            if is(&b, 0.0) {
                return a;
            }
            match lit(&b) {
                Some(x) if x < 0.0 => binary(BinOp::Sub, a, number(-x, b.span), span),
                _ => match strip_neg(b) {
                    Ok(y) => binary(BinOp::Sub, a, y, span),
                    Err(b) => raw_binary(op, a, b, span),
                },
            }
        }
        BinOp::Sub => {
            if is(&b, 0.0) {
                return a;
            }
            if is(&a, 0.0) {
                return neg(b, span);
            }
            match lit(&b) {
                Some(x) if x < 0.0 => binary(BinOp::Add, a, number(-x, b.span), span),
                _ => match strip_neg(b) {
                    Ok(y) => binary(BinOp::Add, a, y, span),
                    Err(b) => raw_binary(op, a, b, span),
                },
            }
        }
        BinOp::Mul | BinOp::Div => {
            if op == BinOp::Mul && (is(&a, 0.0) || is(&b, 0.0)) {
                return number(0.0, span);
            }
            if op == BinOp::Mul && is(&a, 1.0) {
                return b;
            }
            if is(&b, 1.0) {
                return a;
            }
            if op == BinOp::Mul && is(&a, -1.0) {
                return neg(b, span);
            }
            if is(&b, -1.0) {
                return neg(a, span);
            }
            match strip_neg(a) {
                Ok(x) => neg(binary(op, x, b, span.clone()), span),
                Err(a) => match strip_neg(b) {
                    Ok(y) => neg(binary(op, a, y, span.clone()), span),
                    Err(b) => raw_binary(op, a, b, span),
                },
            }
        }
        BinOp::Pow => {
            if is(&b, 1.0) {
                return a;
            }
            if is(&b, 0.0) {
                return number(1.0, span);
            }
            raw_binary(op, a, b, span)
        }
    }
}

/// `a op b` as [`binary`] of copies of `a` and `b` gives it, sharing the operands when no rule
/// rewrites them: every rule needs a literal or a negation as an operand, so without one
/// [`binary`] returns the plain node.
pub(super) fn shared_binary(op: BinOp, a: &Arc<Expr>, b: &Arc<Expr>, span: Span) -> Expr {
    let rewritable = |e: &Expr| matches!(e.kind, ExprKind::Number(_) | ExprKind::Neg(_));
    if rewritable(a) || rewritable(b) {
        return binary(op, Expr::clone(a), Expr::clone(b), span);
    }
    Expr::new(
        ExprKind::Binary {
            op,
            lhs: Arc::clone(a),
            rhs: Arc::clone(b),
        },
        span,
    )
}

/// Simplifies bottom-up, keeping the spans of the nodes it rewrites.
pub(super) fn simplify(e: &Expr) -> Expr {
    let span = e.span.clone();
    match &e.kind {
        ExprKind::Number(_) | ExprKind::Pi | ExprKind::Var(_) => e.clone(),
        ExprKind::Deg(x) => Expr::new(ExprKind::Deg(Arc::new(simplify(x))), span),
        ExprKind::Neg(x) => neg(simplify(x), span),
        ExprKind::Binary { op, lhs, rhs } => binary(*op, simplify(lhs), simplify(rhs), span),
        ExprKind::Call { func, args } => Expr::new(
            ExprKind::Call {
                func: *func,
                args: args.iter().map(simplify).collect(),
            },
            span,
        ),
    }
}

/// Gives every node of `e` the span `span`.
fn respan(e: &mut Expr, span: &Span) {
    e.span = span.clone();
    match &mut e.kind {
        ExprKind::Number(_) | ExprKind::Pi | ExprKind::Var(_) => {}
        ExprKind::Deg(x) | ExprKind::Neg(x) => respan(Arc::make_mut(x), span),
        ExprKind::Binary { lhs, rhs, .. } => {
            respan(Arc::make_mut(lhs), span);
            respan(Arc::make_mut(rhs), span);
        }
        ExprKind::Call { args, .. } => args.iter_mut().for_each(|a| respan(a, span)),
    }
}

/// Replaces variables, without simplifying.
pub(super) fn substitute(e: &Expr, f: &dyn Fn(&str) -> Option<Expr>) -> Expr {
    let span = e.span.clone();
    let sub = |x: &Expr| Arc::new(substitute(x, f));
    let kind = match &e.kind {
        ExprKind::Var(name) => {
            return match f(name) {
                Some(mut r) => {
                    respan(&mut r, &span);
                    r
                }
                None => e.clone(),
            };
        }
        ExprKind::Number(_) | ExprKind::Pi => return e.clone(),
        ExprKind::Deg(x) => ExprKind::Deg(sub(x)),
        ExprKind::Neg(x) => ExprKind::Neg(sub(x)),
        ExprKind::Binary { op, lhs, rhs } => ExprKind::Binary {
            op: *op,
            lhs: sub(lhs),
            rhs: sub(rhs),
        },
        ExprKind::Call { func, args } => ExprKind::Call {
            func: *func,
            args: args.iter().map(|a| substitute(a, f)).collect(),
        },
    };
    Expr::new(kind, span)
}

#[cfg(test)]
mod tests {
    use super::super::{Func, parse};
    use super::*;

    fn x() -> Expr {
        Expr::var("x")
    }
    fn y() -> Expr {
        Expr::var("y")
    }
    fn n(v: f64) -> Expr {
        Expr::number(v)
    }
    fn neg_(e: Expr) -> Expr {
        Expr::new(ExprKind::Neg(Arc::new(e)), 0..0)
    }
    fn bin(op: BinOp, a: Expr, b: Expr) -> Expr {
        raw_binary(op, a, b, 0..0)
    }

    /// Simplified text of `src`.
    fn simp(src: &str) -> String {
        parse(src).unwrap().simplify().to_text()
    }

    #[test]
    fn constructor_rules() {
        use BinOp::*;
        assert_eq!(Expr::mul(n(0.0), x()), n(0.0));
        assert_eq!(Expr::mul(x(), n(0.0)), n(0.0));
        assert_eq!(Expr::mul(n(1.0), x()), x());
        assert_eq!(Expr::mul(x(), n(1.0)), x());
        assert_eq!(Expr::add(x(), n(0.0)), x());
        assert_eq!(Expr::add(n(0.0), x()), x());
        assert_eq!(Expr::sub(x(), n(0.0)), x());
        assert_eq!(Expr::sub(n(0.0), x()), neg_(x()));
        assert_eq!(Expr::neg(Expr::neg(x())), x());
        assert_eq!(Expr::neg(neg_(x())), x());
        assert_eq!(Expr::div(x(), n(1.0)), x());
        assert_eq!(Expr::div(x(), n(-1.0)), neg_(x()));
        assert_eq!(Expr::mul(n(-1.0), x()), neg_(x()));
        assert_eq!(Expr::mul(x(), n(-1.0)), neg_(x()));
        assert_eq!(Expr::mul(x(), neg_(y())), neg_(bin(Mul, x(), y())));
        assert_eq!(Expr::mul(neg_(x()), y()), neg_(bin(Mul, x(), y())));
        assert_eq!(Expr::mul(neg_(x()), neg_(y())), bin(Mul, x(), y()));
        assert_eq!(Expr::div(neg_(x()), y()), neg_(bin(Div, x(), y())));
        assert_eq!(Expr::div(x(), neg_(y())), neg_(bin(Div, x(), y())));
        assert_eq!(Expr::sub(x(), neg_(y())), bin(Add, x(), y()));
        assert_eq!(Expr::add(x(), neg_(y())), bin(Sub, x(), y()));
        assert_eq!(Expr::add(x(), n(-3.0)), bin(Sub, x(), n(3.0)));
        assert_eq!(Expr::sub(x(), n(-3.0)), bin(Add, x(), n(3.0)));
        assert_eq!(Expr::pow(x(), n(1.0)), x());
        assert_eq!(Expr::pow(x(), n(0.0)), n(1.0));
        assert_eq!(Expr::neg(n(2.5)), n(-2.5));
        // Folding numbers only.
        assert_eq!(Expr::add(n(2.0), n(3.0)), n(5.0));
        assert_eq!(Expr::sub(n(2.0), n(3.0)), n(-1.0));
        assert_eq!(Expr::mul(n(2.0), n(3.0)), n(6.0));
        assert_eq!(Expr::div(n(3.0), n(4.0)), n(0.75));
        assert_eq!(Expr::pow(n(2.0), n(10.0)), n(1024.0));
        assert_eq!(Expr::pow(n(-2.0), n(3.0)), n(-8.0));
        // Not folded: errors, pi, deg, calls.
        assert_eq!(Expr::div(n(1.0), n(0.0)), bin(Div, n(1.0), n(0.0)));
        assert_eq!(Expr::pow(n(0.0), n(-1.0)), bin(Pow, n(0.0), n(-1.0)));
        assert_eq!(Expr::mul(n(2.0), Expr::pi()), bin(Mul, n(2.0), Expr::pi()));
        assert_eq!(
            Expr::mul(n(2.0), Expr::deg(n(80.0))),
            bin(Mul, n(2.0), Expr::deg(n(80.0)))
        );
        let s = Expr::sqrt(n(4.0));
        assert_eq!(
            s.kind,
            ExprKind::Call {
                func: Func::Sqrt,
                args: vec![n(4.0)]
            }
        );
        // Untouched.
        assert_eq!(Expr::add(x(), y()), bin(Add, x(), y()));
        assert_eq!(Expr::div(n(0.0), x()), bin(Div, n(0.0), x()));
        assert_eq!(Expr::mul(n(2.0), x()), bin(Mul, n(2.0), x()));
    }

    #[test]
    fn simplify_parsed_trees() {
        assert_eq!(simp("0*x + 1*y"), "y");
        assert_eq!(simp("x*1 - 0"), "x");
        assert_eq!(simp("0 - x"), "-x");
        assert_eq!(simp("--x"), "x");
        assert_eq!(simp("-(-(x))"), "x");
        assert_eq!(simp("x / 1 + 0"), "x");
        assert_eq!(simp("(-1)*x"), "-x");
        assert_eq!(simp("-1*x"), "-x");
        assert_eq!(simp("x*(-y)"), "-(x * y)");
        assert_eq!(simp("x*(2-3)"), "-x");
        assert_eq!(simp("2*3 + x"), "6 + x");
        assert_eq!(simp("-3"), "-3");
        assert_eq!(simp("x - -3"), "x + 3");
        assert_eq!(simp("2 * pi"), "2 * pi");
        assert_eq!(simp("80 deg"), "80 deg");
        assert_eq!(simp("(1+1) deg"), "2 deg");
        assert_eq!(simp("sin(0*x)"), "sin(0)");
        assert_eq!(simp("x^(3-2)"), "x");
        assert_eq!(simp("1/0"), "1 / 0");
    }

    #[test]
    fn simplify_keeps_spans() {
        let src = "x*1 + y";
        let e = parse(src).unwrap().simplify();
        assert_eq!(e.span, 0..7);
        let ExprKind::Binary { lhs, .. } = &e.kind else {
            panic!()
        };
        assert_eq!(&src[lhs.span.clone()], "x");
        let src = "2*3 + y";
        let ExprKind::Binary { lhs, .. } = parse(src).unwrap().simplify().kind else {
            panic!()
        };
        assert_eq!(&src[lhs.span.clone()], "2*3");
    }

    #[test]
    fn simplify_preserves_value() {
        let vars = |n: &str| match n {
            "x" => Some(0.7),
            "y" => Some(-2.25),
            "k" => Some(3.0),
            _ => None,
        };
        for src in [
            "0*x + 1*y - (0 - x)",
            "x*(-y) / (-1) + --x",
            "(2*3 - 6) * sin(x) + 2^3 * x^1 - y^0",
            "x - -3 + (y + -2.5) * -1",
            "-(x * -(y / -k)) deg",
            "atan2(0 - y, x / 1) + sqrt(1*x)",
            // `-tan(0)` is −0 and `-0 + 0` is +0: atan2 must not care (found by proptest).
            "-atan2(-tan(0) + 0 * pi, -1)",
            "atan2(0 - 0 * x, -1)",
        ] {
            let e = parse(src).unwrap();
            let a = e.eval::<f64>(&vars).unwrap();
            let b = e.simplify().eval::<f64>(&vars).unwrap();
            assert!(
                (a - b).abs() <= 1e-12 * a.abs().max(1.0),
                "{src}: {a} vs {b}"
            );
        }
    }

    #[test]
    fn substitute_then_simplify() {
        let e = parse("k * 360 deg / N + 0 * k").unwrap();
        let s = e.substitute(&|v| match v {
            "k" => Some(Expr::number(0.0)),
            _ => None,
        });
        assert_eq!(s.to_text(), "0 / N");
        let s = parse("theta + (k - 1) * step")
            .unwrap()
            .substitute(&|v| match v {
                "k" => Some(Expr::number(1.0)),
                _ => None,
            });
        assert_eq!(s.to_text(), "theta");
        let s = parse("a - k").unwrap().substitute(&|v| match v {
            "k" => Some(Expr::number(-2.0)),
            _ => None,
        });
        assert_eq!(s.to_text(), "a + 2");
        // Replacement nodes point at the replaced reference.
        let src = "1 + 2 / k";
        let s = parse(src).unwrap().substitute(&|v| match v {
            "k" => Some(parse("x - x").unwrap()),
            _ => None,
        });
        let err = s.eval::<f64>(&|_| Some(1.0)).unwrap_err();
        assert_eq!(&src[err.span()], "k");
        // Unmatched variables stay.
        let s = parse("a * b").unwrap().substitute(&|_| None);
        assert_eq!(s.variables().len(), 2);
    }
}
