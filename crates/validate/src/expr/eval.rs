//! Types (checked before any study runs) and values of `ours` expressions. Arithmetic on
//! numbers goes through the graph crate's evaluator, so its rules (division by zero, domains,
//! integer powers of negative bases) are the graph files' rules; vectors and series apply
//! them per component and per sample.

use super::{Expr, ExprError, Function, Kind, Span};
use crate::tree::{Type, Value};
use screwkit_graph::expr::{BinOp, Expr as GraphExpr, ExprKind as GraphKind, Func};
use std::f64::consts::PI;

/// The type of `e`, names typed by `lookup` (which reports unknown names itself).
pub fn check(
    e: &Expr,
    lookup: &dyn Fn(&str, &Span) -> Result<Type, ExprError>,
) -> Result<Type, ExprError> {
    let t = |x: &Expr| check(x, lookup);
    match &e.kind {
        Kind::Number(_) | Kind::Pi => Ok(Type::Num),
        Kind::Name(n) => lookup(n, &e.span),
        Kind::Neg(x) => {
            let tx = t(x)?;
            if tx == Type::List {
                return Err(list_error(&x.span));
            }
            Ok(tx)
        }
        Kind::Deg(x) => numbers(t(x)?, &x.span, "`deg`"),
        Kind::Binary { op, lhs, rhs } => binary_type(*op, t(lhs)?, t(rhs)?, &e.span),
        Kind::Call { func, args } => {
            let types = args.iter().map(t).collect::<Result<Vec<_>, _>>()?;
            call_type(*func, &types, args, &e.span)
        }
    }
}

fn list_error(span: &Span) -> ExprError {
    ExprError::new(
        "a list is only indexed",
        span.clone(),
        "take one of its entries: `.0`, `.1`, …",
    )
}

/// `t` when it is a number or a series of numbers.
fn numbers(t: Type, span: &Span, what: &str) -> Result<Type, ExprError> {
    match &t {
        Type::Num => Ok(t),
        Type::Series { item, .. } if **item == Type::Num => Ok(t),
        other => Err(ExprError::new(
            format!("{what} takes numbers, and this is {}", other.describe()),
            span.clone(),
            "use norm(v) for a vector's length or `.0`, `.1`, `.2` for its components",
        )),
    }
}

fn binary_type(op: BinOp, a: Type, b: Type, span: &Span) -> Result<Type, ExprError> {
    let bad = |why: String| {
        ExprError::new(
            why,
            span.clone(),
            "vectors add to vectors and scale by numbers; use norm(v) or a component `.0`",
        )
    };
    match (a, b) {
        (
            Type::Series {
                study: s1,
                item: i1,
            },
            Type::Series {
                study: s2,
                item: i2,
            },
        ) => {
            if s1 != s2 {
                return Err(ExprError::new(
                    format!("series of the studies `{s1}` and `{s2}` have different sample times"),
                    span.clone(),
                    "combine series of one study, or reduce each to a number first (max, mean, last, …)",
                ));
            }
            let item = binary_type(op, *i1, *i2, span)?;
            Ok(Type::Series {
                study: s1,
                item: Box::new(item),
            })
        }
        (Type::Series { study, item }, other) => Ok(Type::Series {
            study,
            item: Box::new(binary_type(op, *item, other, span)?),
        }),
        (other, Type::Series { study, item }) => Ok(Type::Series {
            study,
            item: Box::new(binary_type(op, other, *item, span)?),
        }),
        (Type::Num, Type::Num) => Ok(Type::Num),
        (Type::Vector, Type::Vector) if matches!(op, BinOp::Add | BinOp::Sub) => Ok(Type::Vector),
        (Type::Vector, Type::Num) if matches!(op, BinOp::Mul | BinOp::Div) => Ok(Type::Vector),
        (Type::Num, Type::Vector) if op == BinOp::Mul => Ok(Type::Vector),
        (Type::List, _) | (_, Type::List) => Err(list_error(span)),
        (a, b) => Err(bad(format!(
            "`{}` is not defined between {} and {}",
            op.symbol(),
            a.describe(),
            b.describe()
        ))),
    }
}

fn call_type(f: Function, types: &[Type], args: &[Expr], span: &Span) -> Result<Type, ExprError> {
    let series_only = |what: &str| {
        ExprError::new(
            format!(
                "`{}` takes a series, and this is {}",
                f.name(),
                types[0].describe()
            ),
            args[0].span.clone(),
            format!(
                "{what} is over the samples of a simulate study, e.g. `max(norm(sim.points.P.velocity))`"
            ),
        )
    };
    match f {
        Function::Graph(g) => {
            let mut out = numbers(types[0].clone(), &args[0].span, &format!("`{}`", g.name()))?;
            for (t, a) in types.iter().zip(args).skip(1) {
                let t = numbers(t.clone(), &a.span, &format!("`{}`", g.name()))?;
                out = binary_type(BinOp::Add, out, t, span)?;
            }
            Ok(out)
        }
        Function::Norm => match &types[0] {
            Type::Vector => Ok(Type::Num),
            Type::Series { study, item } if **item == Type::Vector => Ok(Type::Series {
                study: study.clone(),
                item: Box::new(Type::Num),
            }),
            other => Err(ExprError::new(
                format!("`norm` takes a vector, and this is {}", other.describe()),
                args[0].span.clone(),
                "use abs(x) for a number's size",
            )),
        },
        Function::Max | Function::Min if types.len() > 1 => {
            for (t, a) in types.iter().zip(args) {
                if *t != Type::Num {
                    return Err(ExprError::new(
                        format!(
                            "`{}` of several arguments takes numbers, and this is {}",
                            f.name(),
                            t.describe()
                        ),
                        a.span.clone(),
                        "reduce a series first: max(max(a), max(b))",
                    ));
                }
            }
            Ok(Type::Num)
        }
        Function::Max | Function::Min => match &types[0] {
            Type::Series { item, .. } if **item == Type::Num => Ok(Type::Num),
            Type::Series { .. } => Err(ExprError::new(
                format!("`{}` of vectors is not defined", f.name()),
                args[0].span.clone(),
                "take their lengths or a component first: max(norm(v)), max(v.0)",
            )),
            _ => Err(series_only("the extreme")),
        },
        Function::Mean | Function::First | Function::Last => match &types[0] {
            Type::Series { item, .. } => Ok((**item).clone()),
            _ => Err(series_only("it")),
        },
    }
}

/// The number `e` stands for, names valued by `lookup`.
pub fn evaluate(e: &Expr, lookup: &dyn Fn(&str) -> Option<Value>) -> Result<f64, ExprError> {
    match value(e, lookup)? {
        Value::Num(x) => Ok(x),
        other => Err(ExprError::new(
            format!("the expression is {}, not a number", type_name(&other)),
            e.span.clone(),
            "reduce it to a number: norm(v), a component `.0`, or max/min/mean/first/last of a series",
        )),
    }
}

fn type_name(v: &Value) -> &'static str {
    match v {
        Value::Num(_) => "a number",
        Value::Vector(_) => "a vector",
        Value::List(_) => "a list",
        Value::Series { .. } => "a series",
    }
}

fn graph_error(e: screwkit_graph::expr::EvalError) -> ExprError {
    ExprError::new(e.to_string(), e.span(), e.help())
}

fn number(x: f64, span: &Span) -> GraphExpr {
    GraphExpr::new(GraphKind::Number(x), span.clone())
}

fn run(g: GraphExpr) -> Result<f64, ExprError> {
    g.eval::<f64>(&|_| None).map_err(graph_error)
}

/// `a op b` on numbers, by the graph evaluator.
fn scalar(op: BinOp, a: f64, b: f64, sa: &Span, sb: &Span) -> Result<f64, ExprError> {
    run(GraphExpr::new(
        GraphKind::Binary {
            op,
            lhs: std::sync::Arc::new(number(a, sa)),
            rhs: std::sync::Arc::new(number(b, sb)),
        },
        sa.start..sb.end,
    ))
}

fn value(e: &Expr, lookup: &dyn Fn(&str) -> Option<Value>) -> Result<Value, ExprError> {
    let v = |x: &Expr| value(x, lookup);
    match &e.kind {
        Kind::Number(x) => Ok(Value::Num(*x)),
        Kind::Pi => Ok(Value::Num(PI)),
        Kind::Name(n) => lookup(n).ok_or_else(|| {
            ExprError::new(
                format!("unknown name `{n}`"),
                e.span.clone(),
                "names are STUDY.PATH",
            )
        }),
        Kind::Neg(x) => map(v(x)?, &|y| match y {
            Value::Num(a) => Ok(Value::Num(-a)),
            Value::Vector(c) => Ok(Value::Vector(c.iter().map(|a| -a).collect())),
            _ => Err(list_error(&x.span)),
        }),
        Kind::Deg(x) => map(v(x)?, &|y| match y {
            Value::Num(a) => run(GraphExpr::new(
                GraphKind::Deg(std::sync::Arc::new(number(a, &x.span))),
                e.span.clone(),
            ))
            .map(Value::Num),
            _ => Err(kind_error("`deg`", &x.span)),
        }),
        Kind::Binary { op, lhs, rhs } => combine(v(lhs)?, v(rhs)?, &|a, b| {
            arith(*op, a, b, &lhs.span, &rhs.span)
        }),
        Kind::Call { func, args } => {
            let vals = args.iter().map(v).collect::<Result<Vec<_>, _>>()?;
            call(*func, vals, args, &e.span)
        }
    }
}

fn kind_error(what: &str, span: &Span) -> ExprError {
    ExprError::new(format!("{what} takes numbers"), span.clone(), "")
}

/// `f` per sample of a series, or on the value itself.
fn map(x: Value, f: &dyn Fn(Value) -> Result<Value, ExprError>) -> Result<Value, ExprError> {
    match x {
        Value::Series { t, items } => Ok(Value::Series {
            t,
            items: items.into_iter().map(f).collect::<Result<_, _>>()?,
        }),
        other => f(other),
    }
}

/// `f` per sample where either side is a series (both: sample by sample).
fn combine(
    a: Value,
    b: Value,
    f: &dyn Fn(Value, Value) -> Result<Value, ExprError>,
) -> Result<Value, ExprError> {
    match (a, b) {
        (Value::Series { t, items: x }, Value::Series { items: y, .. }) => Ok(Value::Series {
            t,
            items: x
                .into_iter()
                .zip(y)
                .map(|(p, q)| f(p, q))
                .collect::<Result<_, _>>()?,
        }),
        (Value::Series { t, items }, b) => Ok(Value::Series {
            t,
            items: items
                .into_iter()
                .map(|p| f(p, b.clone()))
                .collect::<Result<_, _>>()?,
        }),
        (a, Value::Series { t, items }) => Ok(Value::Series {
            t,
            items: items
                .into_iter()
                .map(|q| f(a.clone(), q))
                .collect::<Result<_, _>>()?,
        }),
        (a, b) => f(a, b),
    }
}

fn arith(op: BinOp, a: Value, b: Value, sa: &Span, sb: &Span) -> Result<Value, ExprError> {
    let s = |x: f64, y: f64| scalar(op, x, y, sa, sb);
    match (a, b) {
        (Value::Num(x), Value::Num(y)) => s(x, y).map(Value::Num),
        (Value::Vector(x), Value::Vector(y)) if x.len() == y.len() => Ok(Value::Vector(
            x.iter()
                .zip(&y)
                .map(|(p, q)| s(*p, *q))
                .collect::<Result<_, _>>()?,
        )),
        (Value::Vector(x), Value::Num(y)) => Ok(Value::Vector(
            x.iter().map(|p| s(*p, y)).collect::<Result<_, _>>()?,
        )),
        (Value::Num(x), Value::Vector(y)) => Ok(Value::Vector(
            y.iter().map(|q| s(x, *q)).collect::<Result<_, _>>()?,
        )),
        _ => Err(ExprError::new(
            format!("`{}` is not defined between these values", op.symbol()),
            sa.start..sb.end,
            "vectors add to vectors and scale by numbers",
        )),
    }
}

fn call(f: Function, mut vals: Vec<Value>, args: &[Expr], span: &Span) -> Result<Value, ExprError> {
    let a0 = &args[0].span;
    match f {
        Function::Graph(g) if g == Func::Atan2 => {
            let x = vals.pop().expect("two arguments");
            let y = vals.pop().expect("two arguments");
            combine(y, x, &|y, x| match (y, x) {
                (Value::Num(y), Value::Num(x)) => run(GraphExpr::new(
                    GraphKind::Call {
                        func: g,
                        args: vec![number(y, a0), number(x, &args[1].span)],
                    },
                    span.clone(),
                ))
                .map(Value::Num),
                _ => Err(kind_error("`atan2`", span)),
            })
        }
        Function::Graph(g) => map(vals.remove(0), &|x| match x {
            Value::Num(x) => run(GraphExpr::new(
                GraphKind::Call {
                    func: g,
                    args: vec![number(x, a0)],
                },
                span.clone(),
            ))
            .map(Value::Num),
            _ => Err(kind_error(&format!("`{}`", g.name()), a0)),
        }),
        Function::Norm => map(vals.remove(0), &|x| match x {
            Value::Vector(c) => Ok(Value::Num(c.iter().map(|a| a * a).sum::<f64>().sqrt())),
            _ => Err(kind_error("`norm`", a0)),
        }),
        Function::Max | Function::Min if vals.len() > 1 => {
            let nums = vals
                .iter()
                .map(|v| match v {
                    Value::Num(x) => Ok(*x),
                    _ => Err(kind_error(&format!("`{}`", f.name()), span)),
                })
                .collect::<Result<Vec<_>, _>>()?;
            Ok(Value::Num(extreme(f, &nums)))
        }
        Function::Max | Function::Min => {
            let nums = series_numbers(&vals[0], a0)?;
            Ok(Value::Num(extreme(f, &nums)))
        }
        Function::First | Function::Last => match vals.remove(0) {
            Value::Series { items, .. } => {
                let pick = if f == Function::First {
                    items.first()
                } else {
                    items.last()
                };
                pick.cloned().ok_or_else(|| empty(a0))
            }
            _ => Err(kind_error("a series function", a0)),
        },
        Function::Mean => match vals.remove(0) {
            Value::Series { t, items } => mean(&t, &items).ok_or_else(|| empty(a0)),
            _ => Err(kind_error("`mean`", a0)),
        },
    }
}

fn empty(span: &Span) -> ExprError {
    ExprError::new("the series has no samples", span.clone(), "")
}

fn series_numbers(v: &Value, span: &Span) -> Result<Vec<f64>, ExprError> {
    match v {
        Value::Series { items, .. } => items
            .iter()
            .map(|i| match i {
                Value::Num(x) => Ok(*x),
                _ => Err(kind_error("max and min", span)),
            })
            .collect(),
        _ => Err(kind_error("a series function", span)),
    }
}

fn extreme(f: Function, xs: &[f64]) -> f64 {
    let pick = if f == Function::Max {
        f64::max
    } else {
        f64::min
    };
    xs.iter().copied().reduce(pick).unwrap_or(f64::NAN)
}

/// The time average (1/(t_N − t_0)) ∫ v dt by trapezoids; one sample is its own mean.
fn mean(t: &[f64], items: &[Value]) -> Option<Value> {
    let comps = |v: &Value| match v {
        Value::Num(x) => vec![*x],
        Value::Vector(c) | Value::List(c) => c.clone(),
        Value::Series { .. } => Vec::new(),
    };
    let first = items.first()?;
    let mut sum = vec![0.0; comps(first).len()];
    let span = t.last()? - t.first()?;
    if items.len() == 1 || span <= 0.0 {
        return Some(first.clone());
    }
    for k in 0..items.len() - 1 {
        let (a, b) = (comps(&items[k]), comps(&items[k + 1]));
        let dt = t[k + 1] - t[k];
        for (s, (x, y)) in sum.iter_mut().zip(a.iter().zip(&b)) {
            *s += 0.5 * dt * (x + y);
        }
    }
    let avg: Vec<f64> = sum.iter().map(|s| s / span).collect();
    Some(match first {
        Value::Num(_) => Value::Num(avg[0]),
        _ => Value::Vector(avg),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::parse;
    use std::sync::Arc;

    fn series(t: &[f64], v: &[f64]) -> Value {
        Value::Series {
            t: Arc::from(t),
            items: v.iter().map(|x| Value::Num(*x)).collect(),
        }
    }

    #[test]
    fn mean_is_the_trapezoid_time_average() {
        // Samples of v = t^2 at t = 0, 1, 3 (uneven): trapezoids (0+1)/2*1 + (1+9)/2*2 = 10.5,
        // over 3 s: 3.5. An average over samples would say 10/3.
        let s = series(&[0.0, 1.0, 3.0], &[0.0, 1.0, 9.0]);
        let look = |n: &str| (n == "sim.x").then(|| s.clone());
        let v = |src: &str| evaluate(&parse(src).unwrap(), &look).unwrap();
        assert!((v("mean(sim.x)") - 3.5).abs() < 1e-15);
        assert_eq!(v("max(sim.x)"), 9.0);
        assert_eq!(v("min(sim.x - 1)"), -1.0);
        assert_eq!(v("first(sim.x)"), 0.0);
        assert_eq!(v("last(2 * sim.x)"), 18.0);
    }

    #[test]
    fn norms_of_vectors_and_series_of_vectors() {
        let p = Value::Series {
            t: Arc::from(&[0.0, 1.0][..]),
            items: vec![
                Value::Vector(vec![3.0, 4.0, 0.0]),
                Value::Vector(vec![0.0, 0.0, -2.0]),
            ],
        };
        let look = |n: &str| match n {
            "s.v" => Some(Value::Vector(vec![1.0, 2.0, 2.0])),
            "sim.p" => Some(p.clone()),
            _ => None,
        };
        let v = |src: &str| evaluate(&parse(src).unwrap(), &look).unwrap();
        assert_eq!(v("norm(s.v)"), 3.0);
        assert_eq!(v("norm(2 * s.v - s.v)"), 3.0);
        assert_eq!(v("max(norm(sim.p))"), 5.0);
        assert_eq!(v("min(norm(sim.p))"), 2.0);
        // A vector where a number belongs is refused.
        assert!(evaluate(&parse("s.v").unwrap(), &look).is_err());
    }

    #[test]
    fn number_rules_are_the_graph_evaluators() {
        let none = |_: &str| None;
        let e = evaluate(&parse("1 / (2 - 2)").unwrap(), &none).unwrap_err();
        assert_eq!(
            (e.message.as_str(), e.span.clone()),
            ("division by zero", 5..10)
        );
        let e = evaluate(&parse("acos(1.5)").unwrap(), &none).unwrap_err();
        assert!(e.message.contains("acos"), "{e:?}");
        assert_eq!(evaluate(&parse("(-2)^3").unwrap(), &none).unwrap(), -8.0);
    }

    #[test]
    fn types_are_checked_before_anything_runs() {
        let look = |n: &str, s: &Span| -> Result<Type, ExprError> {
            match n {
                "fb.q" => Ok(Type::Num),
                "fb.p" => Ok(Type::Vector),
                "sim.q" => Ok(Type::Series {
                    study: "sim".into(),
                    item: Box::new(Type::Num),
                }),
                "sim.p" => Ok(Type::Series {
                    study: "sim".into(),
                    item: Box::new(Type::Vector),
                }),
                "other.q" => Ok(Type::Series {
                    study: "other".into(),
                    item: Box::new(Type::Num),
                }),
                _ => Err(ExprError::new("unknown", s.clone(), "")),
            }
        };
        let t = |src: &str| check(&parse(src).unwrap(), &look);
        assert_eq!(t("max(norm(sim.p)) + fb.q").unwrap(), Type::Num);
        assert_eq!(t("mean(sim.p)").unwrap(), Type::Vector);
        assert_eq!(t("sim.q * 2").unwrap().describe(), "a series of numbers");
        let e = t("max(fb.q)").unwrap_err();
        assert!(e.message.contains("takes a series"), "{e:?}");
        assert_eq!(e.span, 4..8);
        assert!(
            t("sim.q + other.q")
                .unwrap_err()
                .message
                .contains("different sample times")
        );
        assert!(
            t("norm(fb.q)")
                .unwrap_err()
                .message
                .contains("takes a vector")
        );
        assert!(t("fb.p * fb.p").is_err());
        assert!(t("max(sim.p)").is_err());
        assert!(t("sin(fb.p)").is_err());
    }
}
