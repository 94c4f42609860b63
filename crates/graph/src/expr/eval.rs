//! Evaluation, generic over the scalar type.

use nalgebra::{ComplexField, RealField};
use screwkit_screw::Scalar;

use rustc_hash::FxHashMap;
use std::marker::PhantomData;
use std::sync::Arc;

use super::{BinOp, Expr, ExprKind, Func, Span};

/// Why an expression has no value. Every variant carries the span of the offending
/// sub-expression; [`EvalError::help`] says what to do about it.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EvalError {
    /// A variable the lookup does not know.
    #[error("unknown variable `{name}`")]
    UnknownVariable {
        /// Its name.
        name: String,
        /// The reference.
        span: Span,
    },
    /// A divisor whose value is exactly 0, or a quotient that is not finite.
    #[error("division by zero")]
    DivisionByZero {
        /// The divisor.
        span: Span,
    },
    /// A function (or `^`) applied outside its domain: `sqrt` of a negative number, `asin` or
    /// `acos` outside [-1, 1], `atan2(0, 0)`, `0^` a negative power, a negative base to a
    /// non-integer power, or a call with the wrong number of arguments.
    #[error("`{func}` is undefined here: {detail}")]
    Domain {
        /// The function name, or `^`.
        func: String,
        /// What is out of the domain, with the offending value.
        detail: String,
        /// The call (or power).
        span: Span,
    },
    /// A value overflowed to infinity or became NaN (including a variable's value).
    #[error("the value is not a finite number")]
    NonFinite {
        /// The first sub-expression whose value is not finite.
        span: Span,
    },
}

impl EvalError {
    /// The span of the offending sub-expression.
    pub fn span(&self) -> Span {
        match self {
            EvalError::UnknownVariable { span, .. }
            | EvalError::DivisionByZero { span }
            | EvalError::Domain { span, .. }
            | EvalError::NonFinite { span } => span.clone(),
        }
    }

    /// How to fix it.
    pub fn help(&self) -> String {
        match self {
            EvalError::UnknownVariable { name, .. } => format!(
                "every name must be a parameter (or `k`/`N` inside a repeated module): \
                 define `{name}` or fix its spelling"
            ),
            EvalError::DivisionByZero { .. } => {
                "this divisor is 0 (or so close to 0 that the quotient overflows)".to_owned()
            }
            EvalError::Domain { func, .. } => match func.as_str() {
                "sqrt" => "`sqrt` needs an argument ≥ 0".to_owned(),
                "asin" | "acos" => format!("`{func}` needs an argument in [-1, 1]"),
                "atan2" => "`atan2(y, x)` needs a point other than the origin".to_owned(),
                "^" => {
                    "`x^y` needs x > 0, or y ≥ 0 when x = 0, or an integer y when x < 0".to_owned()
                }
                _ => format!("check the arguments of `{func}`"),
            },
            EvalError::NonFinite { .. } => {
                "a value overflowed or is NaN: check the magnitudes of the parameters".to_owned()
            }
        }
    }
}

pub(super) fn eval<T: Scalar>(e: &Expr, vars: &dyn Fn(&str) -> Option<T>) -> Result<T, EvalError> {
    node(e, vars, &mut None).map(|(v, _)| v)
}

/// The value of each shared node, and whether it is free of variables, by address.
type Memo<T> = FxHashMap<*const Expr, (T, bool)>;

/// Evaluations of many expressions with the same variables, where the trees share
/// sub-expressions (a repeated module's copies hold one tree for what does not depend on `k`,
/// and a body's placement is in every joint and point on it): each shared node is evaluated
/// once. The values are those of [`Expr::eval`] bit for bit (the same operations on the same
/// operands); only the repeats are skipped.
///
/// A node counts as shared when its `Arc` has other owners; the memo is keyed by address, which
/// is sound because it borrows every tree it has seen for its lifetime `'e`.
pub struct SharedEval<'e, T> {
    vars: &'e dyn Fn(&str) -> Option<T>,
    memo: Memo<T>,
    _trees: PhantomData<&'e Expr>,
}

impl<'e, T: Scalar> SharedEval<'e, T> {
    /// An evaluator looking variables up with `vars`.
    pub fn new(vars: &'e dyn Fn(&str) -> Option<T>) -> Self {
        Self {
            vars,
            memo: Memo::default(),
            _trees: PhantomData,
        }
    }

    /// The value of `e`, as [`Expr::eval`] gives it.
    pub fn eval(&mut self, e: &'e Expr) -> Result<T, EvalError> {
        node(e, self.vars, &mut Some(&mut self.memo)).map(|(v, _)| v)
    }

    /// Whether the value of `e` is held (the tests' check that sharing is used).
    #[cfg(test)]
    pub(super) fn remembers(&self, e: &Arc<Expr>) -> bool {
        self.memo.contains_key(&Arc::as_ptr(e))
    }
}

/// A child's value: from the memo when it is shared and already evaluated.
fn child<T: Scalar>(
    c: &Arc<Expr>,
    vars: &dyn Fn(&str) -> Option<T>,
    memo: &mut Option<&mut Memo<T>>,
) -> Result<(T, bool), EvalError> {
    let Some(m) = memo.as_deref() else {
        return node(c, vars, memo);
    };
    if Arc::strong_count(c) == 1 {
        return node(c, vars, memo);
    }
    let key = Arc::as_ptr(c);
    if let Some(v) = m.get(&key) {
        return Ok(*v);
    }
    let v = node(c, vars, memo)?;
    if let Some(m) = memo.as_deref_mut() {
        m.insert(key, v);
    }
    Ok(v)
}

fn finite<T: Scalar>(v: T, span: &Span) -> Result<T, EvalError> {
    if v.value().is_finite() {
        Ok(v)
    } else {
        Err(EvalError::NonFinite { span: span.clone() })
    }
}

fn domain<T>(func: &str, detail: String, span: &Span) -> Result<T, EvalError> {
    Err(EvalError::Domain {
        func: func.to_owned(),
        detail,
        span: span.clone(),
    })
}

/// The value of `e`, and whether it is free of variables (so has no derivative part).
fn node<T: Scalar>(
    e: &Expr,
    vars: &dyn Fn(&str) -> Option<T>,
    memo: &mut Option<&mut Memo<T>>,
) -> Result<(T, bool), EvalError> {
    let span = &e.span;
    let (v, constant) = match &e.kind {
        ExprKind::Number(x) => (T::cst(*x), true),
        ExprKind::Pi => (T::pi(), true),
        ExprKind::Var(name) => match vars(name) {
            Some(v) => (v, false),
            None => {
                return Err(EvalError::UnknownVariable {
                    name: name.clone(),
                    span: span.clone(),
                });
            }
        },
        ExprKind::Deg(x) => {
            let (x, c) = child(x, vars, memo)?;
            (x * T::cst(std::f64::consts::PI / 180.0), c)
        }
        ExprKind::Neg(x) => {
            let (x, c) = child(x, vars, memo)?;
            (-x, c)
        }
        ExprKind::Binary { op, lhs, rhs } => {
            let (a, ca) = child(lhs, vars, memo)?;
            let (b, cb) = child(rhs, vars, memo)?;
            let v = match op {
                BinOp::Add => a + b,
                BinOp::Sub => a - b,
                BinOp::Mul => a * b,
                BinOp::Div => {
                    let zero = Err(EvalError::DivisionByZero {
                        span: rhs.span.clone(),
                    });
                    if b.value() == 0.0 {
                        return zero;
                    }
                    let q = divide(a, b);
                    if !q.value().is_finite() {
                        return zero;
                    }
                    q
                }
                BinOp::Pow => pow(a, b, cb, span)?,
            };
            (v, ca && cb)
        }
        ExprKind::Call { func, args } => {
            // Built-in functions take one or two arguments: no allocation for those (a tree
            // built with more still gets `call`'s arity error, after its arguments' own).
            let (mut small, mut more) = ([T::zero(); 2], Vec::new());
            let vals: &mut [T] = if args.len() <= small.len() {
                &mut small[..args.len()]
            } else {
                more.resize(args.len(), T::zero());
                &mut more
            };
            let mut constant = true;
            for (a, slot) in args.iter().zip(vals.iter_mut()) {
                let (v, c) = node(a, vars, memo)?;
                *slot = v;
                constant &= c;
            }
            (call(*func, vals, span)?, constant)
        }
    };
    Ok((finite(v, span)?, constant))
}

/// The largest integer exponent evaluated with `powi`. num-dual's `powi` multiplies
/// `n (n − 1)` in `i32` for second derivatives (`Dual2`, `HyperDual`), which overflows beyond
/// this; larger exponents take the `powf` path, whose value differs only by rounding.
const MAX_POWI: i32 = 46_340;

/// `b^e`; `e_const` says `e` is free of variables.
///
/// The value never depends on `e_const`, so substituting numbers for variables (or folding)
/// cannot change it: an integer-valued exponent up to [`MAX_POWI`] always goes through `powi`.
/// In every scalar type the value is the one `f64` computes, so that all of them take the same
/// branches (see [`with_f64_value`]).
fn pow<T: Scalar>(b: T, e: T, e_const: bool, span: &Span) -> Result<T, EvalError> {
    let (bv, ev) = (b.value(), e.value());
    let integer = ev.fract() == 0.0;
    let zero_to_negative = || domain("^", format!("0 raised to the negative power {ev}"), span);
    if integer && ev.abs() <= f64::from(MAX_POWI) {
        if bv == 0.0 && ev < 0.0 {
            return zero_to_negative();
        }
        // In range and integral, so the cast is exact.
        let n = ev as i32;
        // num-dual computes `b^n` as `b^(n−3)·b·b·b` (to share `b^(n−3)` with the
        // derivatives), which for a negative n overflows or underflows before the result does:
        // `(2.1e-307)^-1` is 4.8e306 but was infinite in dual numbers, `(1e100)^-3` was 0. As a
        // power of 1/b every intermediate lies between 1 and the result.
        let p = if n < 0 { b.recip().powi(-n) } else { b.powi(n) };
        let p = with_power_value(p, b, T::cst(ev), bv.powi(n));
        if e_const || bv == 0.0 {
            return Ok(p);
        }
        // b^e = b^n · exp((e − n) ln|b|): the second factor is exactly 1 in value and carries
        // the derivatives with respect to the exponent.
        let shift = (e - T::cst(ev)) * ComplexField::ln(ComplexField::abs(b));
        return Ok(p * ComplexField::exp(shift));
    }
    if bv > 0.0 {
        // Dual numbers compute this as exp(e ln b), which rounds differently from `f64::powf`.
        Ok(with_power_value(b.powf(e), b, e, bv.powf(ev)))
    } else if bv == 0.0 {
        if ev > 0.0 {
            Ok(T::zero())
        } else {
            zero_to_negative()
        }
    } else if integer {
        // A huge even or odd integer.
        let odd = (ev / 2.0).fract() != 0.0;
        let m = with_power_value((-b).powf(e), -b, e, (-bv).powf(ev));
        Ok(if odd { -m } else { m })
    } else {
        domain(
            "^",
            format!("negative base {bv} raised to the non-integer power {ev}"),
            span,
        )
    }
}

/// `x` with its value replaced by `value` (what `f64` computes for it) and its derivative parts
/// kept. Branch decisions look at values, so a dual number whose value differed from `f64`'s
/// by rounding could take another branch (`1 / (2^0.5 - sqrt(2))` divides by zero in `f64`,
/// and did not in dual numbers); with the same value it cannot. The two differ by a few ulps,
/// so the shift is exact, and an `f64` (or any `x` already right) is returned unchanged.
fn with_f64_value<T: Scalar>(x: T, value: f64) -> T {
    if x.value() == value {
        x
    } else {
        x + T::cst(value - x.value())
    }
}

/// A power `x = b^e` (b ≠ 0) with the value `value` that `f64` computes. When num-dual's own
/// power overflowed where `f64`'s did not (its intermediate products pass the result, or its
/// exp(e ln b) rounds past `f64::MAX`), it is rebuilt as `value · exp(e ln|b| − that value)`:
/// the exponential is exactly 1 in value, carries the derivatives, and cannot overflow.
fn with_power_value<T: Scalar>(x: T, b: T, e: T, value: f64) -> T {
    if x.value().is_finite() || !value.is_finite() {
        return with_f64_value(x, value);
    }
    let l = e * ComplexField::ln(ComplexField::abs(b));
    T::cst(value) * ComplexField::exp(l - T::cst(l.value()))
}

/// `a / b` (b ≠ 0) with `f64`'s value. Dual numbers divide as `a · (1/b)`, which rounds
/// differently and, for a subnormal `b`, overflows even where `a / b` does not (`0 / 1e-310`
/// was NaN); such a `b` is scaled first by 2^64, exactly.
fn divide<T: Scalar>(a: T, b: T) -> T {
    let q = if b.value().abs() < f64::MIN_POSITIVE {
        let s = T::cst(2f64.powi(64));
        (a * s) / (b * s)
    } else {
        a / b
    };
    with_f64_value(q, a.value() / b.value())
}

fn call<T: Scalar>(func: Func, args: &[T], span: &Span) -> Result<T, EvalError> {
    let name = func.name();
    let x = match (func.arity(), args) {
        (1, [x]) => *x,
        (2, [y, x]) => {
            if y.value() == 0.0 && x.value() == 0.0 {
                return domain(name, "atan2(0, 0) is undefined".to_owned(), span);
            }
            // `y + 0` turns −0 into +0: `atan2(−0, −1)` would be −π instead of π, making the
            // value depend on the sign of a zero, which simplification does not preserve.
            return Ok(RealField::atan2(*y + T::zero(), *x));
        }
        (n, _) => {
            return domain(
                name,
                format!("it takes {n} argument(s), got {}", args.len()),
                span,
            );
        }
    };
    let xv = x.value();
    Ok(match func {
        Func::Sin => ComplexField::sin(x),
        Func::Cos => ComplexField::cos(x),
        // Dual numbers compute tan as sin / cos, which rounds differently.
        Func::Tan => with_f64_value(ComplexField::tan(x), xv.tan()),
        Func::Atan => ComplexField::atan(x),
        Func::Asin | Func::Acos => {
            if !(-1.0..=1.0).contains(&xv) {
                return domain(name, format!("argument {xv} is outside [-1, 1]"), span);
            }
            if func == Func::Asin {
                ComplexField::asin(x)
            } else {
                ComplexField::acos(x)
            }
        }
        Func::Sqrt => {
            if xv < 0.0 {
                return domain(name, format!("argument {xv} is negative"), span);
            }
            ComplexField::sqrt(x)
        }
        Func::Abs => ComplexField::abs(x),
        // Arity 2, handled above.
        Func::Atan2 => return domain(name, "it takes 2 arguments, got 1".to_owned(), span),
    })
}

#[cfg(test)]
mod tests {
    use super::super::parse;
    use super::*;
    use num_dual::{Dual2_64, Dual64, HyperDual64};
    use std::f64::consts::PI;

    fn ev(src: &str) -> f64 {
        let e = parse(src).unwrap_or_else(|e| panic!("{src}: {e}"));
        e.eval::<f64>(&vars)
            .unwrap_or_else(|e| panic!("{src}: {e}"))
    }

    fn vars(name: &str) -> Option<f64> {
        match name {
            "x" => Some(0.3),
            "y" => Some(-1.7),
            "N" => Some(5.0),
            "zero" => Some(0.0),
            "big" => Some(1e200),
            "nan" => Some(f64::NAN),
            _ => None,
        }
    }

    fn eerr(src: &str) -> EvalError {
        let e = parse(src).unwrap_or_else(|e| panic!("{src}: {e}"));
        match e.eval::<f64>(&vars) {
            Ok(v) => panic!("{src} evaluated to {v}"),
            Err(err) => err,
        }
    }

    /// Asserts the error's span covers exactly `at` in `src`, and it has help.
    fn at(src: &str, err: &EvalError, at: &str) {
        assert_eq!(&src[err.span()], at, "{src}: {err:?}");
        assert!(!err.help().is_empty());
    }

    #[test]
    fn precedence_table() {
        assert_eq!(ev("2^3^2"), 512.0);
        assert_eq!(ev("(2^3)^2"), 64.0);
        assert_eq!(ev("-2^2"), -4.0);
        assert_eq!(ev("(-2)^2"), 4.0);
        assert_eq!(ev("8/4/2"), 1.0);
        assert_eq!(ev("1-2-3"), -4.0);
        assert_eq!(ev("1+2*3"), 7.0);
        assert_eq!(ev("2*3^2"), 18.0);
        assert_eq!(ev("2^-1"), 0.5);
        assert_eq!(ev("-3*-2"), 6.0);
        assert_eq!(ev("2^-2^2"), 0.0625);
        assert_eq!(ev("10 - 2 - -3"), 11.0);
        assert_eq!(ev("+4 / +2"), 2.0);
        assert_eq!(ev("(-2)^3"), -8.0);
        assert_eq!(ev("1.5e1 / .5"), 30.0);
    }

    #[test]
    fn every_function_matches_std() {
        let x: f64 = 0.3;
        assert_eq!(ev("sin(x)"), x.sin());
        assert_eq!(ev("cos(x)"), x.cos());
        assert_eq!(ev("tan(x)"), x.tan());
        assert_eq!(ev("asin(x)"), x.asin());
        assert_eq!(ev("acos(x)"), x.acos());
        assert_eq!(ev("atan(x)"), x.atan());
        assert_eq!(ev("atan2(y, x)"), (-1.7f64).atan2(x));
        assert_eq!(ev("atan2(-1, -1)"), -0.75 * PI);
        // The sign of a zero `y` does not matter: the branch cut is on the positive side.
        assert_eq!(ev("atan2(0, -1)"), PI);
        assert_eq!(ev("atan2(-0, -1)"), PI);
        assert_eq!(ev("atan2(-tan(0), -1)"), PI);
        assert_eq!(ev("sqrt(x)"), x.sqrt());
        assert_eq!(ev("sqrt(16)"), 4.0);
        assert_eq!(ev("abs(y)"), 1.7);
        assert_eq!(ev("abs(2)"), 2.0);
        assert_eq!(ev("pi"), PI);
        assert_eq!(ev("asin(1)"), PI / 2.0);
        assert_eq!(ev("acos(-1)"), PI);
        assert_eq!(ev("x^0.5"), x.powf(0.5));
        assert_eq!(ev("0^0"), 1.0);
        assert_eq!(ev("0^x"), 0.0);
    }

    #[test]
    fn deg_values() {
        assert_eq!(ev("80 deg"), 80f64.to_radians());
        assert_eq!(ev("80deg"), 80f64.to_radians());
        assert_eq!(ev("180 deg"), PI);
        assert_eq!(ev("-12.54 deg"), -(12.54f64.to_radians()));
        assert!((ev("(x+y) deg") - (0.3f64 - 1.7).to_radians()).abs() < 1e-16);
        assert!((ev("360 deg/N") - 2.0 * PI / 5.0).abs() < 1e-15);
        assert_eq!(ev("90 deg^2"), (PI / 2.0).powi(2));
    }

    #[test]
    fn errors_and_spans() {
        let src = "2 * foo + x";
        let e = eerr(src);
        assert!(matches!(&e, EvalError::UnknownVariable { name, .. } if name == "foo"));
        at(src, &e, "foo");

        let src = "1 + x / (zero * 2)";
        let e = eerr(src);
        assert!(matches!(e, EvalError::DivisionByZero { .. }));
        at(src, &e, "zero * 2");
        let src = "1 / 1e-300 / 1e-300";
        let e = eerr(src);
        assert!(matches!(e, EvalError::DivisionByZero { .. }), "{e:?}");
        at(src, &e, "1e-300");
        assert_eq!(e.span(), 13..19);

        for (src, func, bad) in [
            ("1 + sqrt(y)", "sqrt", "sqrt(y)"),
            ("asin(2) * 3", "asin", "asin(2)"),
            ("acos(-1.5)", "acos", "acos(-1.5)"),
            ("atan2(0, zero)", "atan2", "atan2(0, zero)"),
            ("x + zero^-1", "^", "zero^-1"),
            ("0^y", "^", "0^y"),
            ("y^x", "^", "y^x"),
            ("(-8)^(1/3)", "^", "(-8)^(1/3)"),
        ] {
            let e = eerr(src);
            assert!(
                matches!(&e, EvalError::Domain { func: f, .. } if f == func),
                "{src}: {e:?}"
            );
            at(src, &e, bad);
        }

        let src = "1 + big * big";
        let e = eerr(src);
        assert!(matches!(e, EvalError::NonFinite { .. }));
        at(src, &e, "big * big");
        let src = "2 * nan";
        at(src, &eerr(src), "nan");
        let src = "10^400";
        assert!(matches!(eerr(src), EvalError::NonFinite { .. }));
        let src = "x + 1e300 * 1e300 deg";
        at(src, &eerr(src), "1e300 * 1e300 deg");
    }

    #[test]
    fn wrong_arity_from_constructor_is_domain() {
        let e = Expr::call(Func::Atan2, vec![Expr::number(1.0)]);
        assert!(matches!(
            e.eval::<f64>(&|_| None),
            Err(EvalError::Domain { .. })
        ));
        let e = Expr::call(Func::Sin, vec![]);
        assert!(matches!(
            e.eval::<f64>(&|_| None),
            Err(EvalError::Domain { .. })
        ));
    }

    #[test]
    fn negative_base_integer_powers() {
        assert_eq!(ev("y^2"), 1.7f64.powi(2));
        assert_eq!(ev("y^3"), -(1.7f64.powi(3)));
        assert_eq!(ev("(-2)^-2"), 0.25);
        // Integer-valued but variable exponent: N = 5.
        assert!((ev("(-2)^N") + 32.0).abs() < 1e-12);
        assert!((ev("(-2)^(N+1)") - 64.0).abs() < 1e-12);
    }

    #[test]
    fn dual_derivative_matches_closed_form() {
        // d/dx [sin(x) x² + 3° x] = cos(x) x² + 2x sin(x) + 3π/180.
        let e = parse("sin(x)*x^2 + 3 deg * x").unwrap();
        for x0 in [-1.3, 0.0, 0.4, 2.0] {
            let v = e
                .eval(&|n: &str| (n == "x").then(|| Dual64::new(x0, 1.0)))
                .unwrap();
            let f = x0.sin() * x0 * x0 + 3.0 * PI / 180.0 * x0;
            let df = x0.cos() * x0 * x0 + 2.0 * x0 * x0.sin() + 3.0 * PI / 180.0;
            assert!((v.re - f).abs() < 1e-14, "{x0}");
            assert!((v.eps - df).abs() < 1e-14, "{x0}: {} vs {df}", v.eps);
        }
    }

    #[test]
    fn dual_derivatives_of_each_function() {
        let x0 = 0.35;
        let d = |src: &str| {
            parse(src)
                .unwrap()
                .eval(&|n: &str| (n == "x").then(|| Dual64::new(x0, 1.0)))
                .unwrap()
                .eps
        };
        let close = |a: f64, b: f64| assert!((a - b).abs() < 1e-13, "{a} vs {b}");
        close(d("sin(x)"), x0.cos());
        close(d("cos(x)"), -x0.sin());
        close(d("tan(x)"), 1.0 / (x0.cos() * x0.cos()));
        close(d("asin(x)"), 1.0 / (1.0 - x0 * x0).sqrt());
        close(d("acos(x)"), -1.0 / (1.0 - x0 * x0).sqrt());
        close(d("atan(x)"), 1.0 / (1.0 + x0 * x0));
        close(d("atan2(x, 2)"), 2.0 / (4.0 + x0 * x0));
        close(d("sqrt(x)"), 0.5 / x0.sqrt());
        close(d("abs(-x)"), 1.0);
        close(d("x deg"), PI / 180.0);
        close(d("1 / x"), -1.0 / (x0 * x0));
        close(d("2^x"), 2f64.powf(x0) * 2f64.ln());
        close(d("x^x"), x0.powf(x0) * (x0.ln() + 1.0));
        close(d("x^-3"), -3.0 * x0.powi(-4));
        close(d("(-x)^3"), -3.0 * x0 * x0);
    }

    #[test]
    fn dual_derivatives_through_variable_integer_exponents() {
        // f = b^n with b = 2, n = 3 both variables: ∂f/∂b = n b^(n−1) = 12, ∂f/∂n = b^n ln b.
        let e = parse("b^n").unwrap();
        let at = |db: f64, dn: f64| {
            e.eval(&|v: &str| match v {
                "b" => Some(Dual64::new(2.0, db)),
                "n" => Some(Dual64::new(3.0, dn)),
                _ => None,
            })
            .unwrap()
        };
        assert_eq!(at(1.0, 0.0).re, 8.0);
        assert!((at(1.0, 0.0).eps - 12.0).abs() < 1e-13);
        assert!((at(0.0, 1.0).eps - 8.0 * 2f64.ln()).abs() < 1e-13);
        // A negative base: (-2)^n = -8 at n = 3, ∂/∂b = 3·4 = 12.
        let e = parse("(-b)^n").unwrap();
        let v = e
            .eval(&|v: &str| match v {
                "b" => Some(Dual64::new(2.0, -1.0)),
                "n" => Some(Dual64::new(3.0, 0.0)),
                _ => None,
            })
            .unwrap();
        assert_eq!(v.re, -8.0);
        assert!((v.eps - 12.0).abs() < 1e-13);
        // f64 values agree exactly with the constant-exponent path.
        let var = parse("x^n")
            .unwrap()
            .eval::<f64>(&|v| Some(if v == "n" { 7.0 } else { 0.3 }));
        let cst = parse("x^7").unwrap().eval::<f64>(&|_| Some(0.3)).unwrap();
        assert_eq!(var.unwrap(), cst);
        assert!((cst - 0.0002187).abs() < 1e-18);
    }

    #[test]
    fn second_derivatives() {
        // d²/dx² x³ = 6x; d²/dx² sin(x) = -sin(x).
        let x0 = 0.8;
        let e = parse("x^3 + sin(x)").unwrap();
        let v = e
            .eval(&|n: &str| (n == "x").then(|| Dual2_64::new(x0, 1.0, 0.0)))
            .unwrap();
        assert!((v.v2 - (6.0 * x0 - x0.sin())).abs() < 1e-13);
        // ∂²/∂x∂y (x y²) = 2y.
        let e = parse("x * y^2").unwrap();
        let v = e
            .eval(&|n: &str| match n {
                "x" => Some(HyperDual64::new(0.5, 1.0, 0.0, 0.0)),
                "y" => Some(HyperDual64::new(-1.5, 0.0, 1.0, 0.0)),
                _ => None,
            })
            .unwrap();
        assert!((v.eps1eps2 - 2.0 * -1.5).abs() < 1e-14);
    }

    #[test]
    fn dual_takes_same_branches_as_f64() {
        let e = parse("sqrt(x - 1)").unwrap();
        let r = e.eval(&|_: &str| Some(Dual64::new(0.5, 1.0)));
        assert!(matches!(r, Err(EvalError::Domain { .. })));
        let e = parse("1 / (x - 0.5)").unwrap();
        let r = e.eval(&|_: &str| Some(Dual64::new(0.5, 1.0)));
        assert!(matches!(r, Err(EvalError::DivisionByZero { .. })));
    }

    /// `src` at x = `x0` in f64, and the values of `Dual64`, `Dual2_64` and `HyperDual64`
    /// (which must all equal it exactly, or all be errors).
    fn every_scalar(src: &str, x0: f64) -> Result<f64, EvalError> {
        let e = parse(src).unwrap_or_else(|err| panic!("{src}: {err}"));
        let var = |n: &str| n == "x";
        let f = e.eval::<f64>(&|n| var(n).then_some(x0));
        let d1 = e
            .eval(&|n| var(n).then(|| Dual64::new(x0, 1.0)))
            .map(|d| d.re);
        let d2 = e
            .eval(&|n| var(n).then(|| Dual2_64::new(x0, 1.0, 0.0)))
            .map(|d| d.re);
        let h = e
            .eval(&|n| var(n).then(|| HyperDual64::new(x0, 1.0, 1.0, 0.0)))
            .map(|d| d.re);
        for (name, v) in [("Dual64", &d1), ("Dual2_64", &d2), ("HyperDual64", &h)] {
            match (&f, v) {
                (Ok(a), Ok(b)) => assert_eq!(a.to_bits(), b.to_bits(), "{src}: {name}"),
                (Err(_), Err(_)) => {}
                _ => panic!("{src}: f64 {f:?} but {name} {v:?}"),
            }
        }
        f
    }

    /// Fuzzing (fuzz/regressions/expr/dual-power-overflows-early) found `21e-308^-1` finite in
    /// f64 but infinite in dual numbers: num-dual computes `b^n` as `b^(n−3)·b·b·b`. Dual
    /// numbers also rounded `powf` differently, and their second derivatives of `powi`
    /// multiplied `n (n − 1)` in i32 (a panic with overflow checks).
    #[test]
    fn powers_have_the_f64_value_in_every_scalar_type() {
        assert_eq!(every_scalar("21e-308^-1", 0.0), Ok(1.0 / 21e-308));
        assert_eq!(every_scalar("1e100^-3", 0.0), Ok(1e100f64.powi(-3)));
        assert_eq!(every_scalar("x^-2", 1e-154), Ok(1e-154f64.powi(-2)));
        assert!((every_scalar("x^-3", 0.35).unwrap() - 0.35f64.powi(-3)).abs() < 1e-14);
        for (src, x0) in [
            ("x^0.5", 2.0),
            ("2^x", 0.3),
            ("x^x", 1.7),
            ("x^50000", 1.00001),
            ("x^-46341", 1.00001),
            ("(-x)^46341", 1.00001),
            ("(-x)^-46342", 1.00001),
            ("x^46340", 1.00001),
            ("x^1e300", 1.0),
        ] {
            every_scalar(src, x0).unwrap_or_else(|err| panic!("{src}: {err}"));
        }
        // A difference that a division by it would see: f64 divides by zero, so must duals.
        let r = every_scalar("1 / (2^0.5 - sqrt(2))", 0.0);
        assert!(matches!(r, Err(EvalError::DivisionByZero { .. })), "{r:?}");
        // Quotients and tangents, which dual numbers round their own way, and a power past
        // which num-dual's exp(e ln b) overflows.
        for (src, x0) in [
            ("x / 3", 0.7),
            ("0 / x", 1e-310),
            ("x / 1e-310", 1e-310),
            ("tan(x)", 0.7),
            ("tan(x)", std::f64::consts::FRAC_PI_2),
            ("1 / (tan(x) - tan(0.7))", 0.7),
        ] {
            let _ = every_scalar(src, x0);
        }
        // f64 says 1.7976931348622794e308; num-dual's exp(e ln 3) overflowed.
        let top = 3f64.powf(646.0720676571724);
        assert!(top.is_finite());
        assert_eq!(every_scalar("3^646.0720676571724", 0.0), Ok(top));
        assert_eq!(every_scalar("x^646.0720676571724", 3.0), Ok(top));
        let d = parse("x^646.0720676571724")
            .unwrap()
            .eval(&|_: &str| Some(Dual64::new(3.0, 1e-300)))
            .unwrap();
        let expected = top * 1e-300 / 3.0 * 646.0720676571724;
        assert!((d.eps / expected - 1.0).abs() < 1e-12, "{d:?}");
        assert_eq!(every_scalar("0 / x", 1e-310), Ok(0.0));
        assert_eq!(every_scalar("x / 1e-310", 1e-310), Ok(1.0));
        // The derivatives are still those of the power.
        let d = parse("x^-3")
            .unwrap()
            .eval(&|_: &str| Some(Dual64::new(1e-50, 1.0)))
            .unwrap();
        assert_eq!(d.re, 1e-50f64.powi(-3));
        assert!((d.eps / -3e200 - 1.0).abs() < 1e-12, "{d:?}");
        let d = parse("x^50000")
            .unwrap()
            .eval(&|_: &str| Some(Dual2_64::new(1.00001, 1.0, 0.0)))
            .unwrap();
        let v = 1.00001f64.powf(50000.0);
        assert!(
            (d.v1 / (50000.0 * v / 1.00001) - 1.0).abs() < 1e-12,
            "{d:?}"
        );
        assert!((d.v2 / (50000.0 * 49999.0 * v / 1.00001 / 1.00001) - 1.0).abs() < 1e-12);
    }
}
