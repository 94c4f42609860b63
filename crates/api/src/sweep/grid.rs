//! The grid of a sweep: `NAME=FROM..TO[:COUNT|/STEP]` and `NAME=V1,V2,…` parsed, checked against
//! the file, and multiplied out into configurations in sweep order.
//!
//! Owns the syntax of a varied param, its values, the checks against the file (a param of it,
//! not also fixed, whole numbers where no count or step is given) and the limit on the number of
//! configurations. Not: running them ([`super::run`]).

use crate::Error;
use crate::simulate::number;
use screwkit_graph::{Mechanism, ParamOverride, Source};
use screwkit_kinematics::trajectory::short;

/// The most configurations one sweep computes.
pub const MAX_CONFIGURATIONS: usize = 100_000;

const VARY_HELP: &str = "write it as NAME=FROM..TO (whole numbers by 1, e.g. `units=6..48`), \
     NAME=FROM..TO:COUNT (`a=1.0..2.0:11`), NAME=FROM..TO/STEP (`phi=10deg..40deg/5deg`) or \
     NAME=V1,V2,… (`units=12,18,24`); see `screwkit sweep --help`";

/// How a range is stepped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stepping {
    /// Whole numbers, by 1.
    Unit,
    /// This many evenly spaced values, both ends included.
    Count(usize),
    /// By this (positive) step, from FROM towards TO.
    Step(f64),
}

/// One `--vary`, as written (checked for syntax only).
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// `FROM..TO`, whole numbers, COUNT values or by STEP.
    Range {
        /// The first value.
        from: f64,
        /// The last value, or the bound a step does not pass.
        to: f64,
        /// Whole numbers, a count of values, or a step.
        by: Stepping,
    },
    /// `V1,V2,…`: the listed values.
    List(Vec<f64>),
}

#[derive(Debug, Clone, PartialEq)]
/// One `--vary NAME=…`, parsed.
pub struct Vary {
    /// The `--vary` text, for messages.
    pub text: String,
    /// The param's name.
    pub name: String,
    /// Its values, as written.
    pub values: Values,
}

fn vary_error(text: &str, why: impl std::fmt::Display) -> Error {
    Error::input(format!("`--vary {text}`: {why}"), VARY_HELP)
}

/// A number or an expression of numbers (`25deg`, `pi/4`, `-1e-3`), finite.
fn number_value(text: &str) -> Result<f64, String> {
    let t = text.trim();
    if t.is_empty() {
        return Err("a value is missing".to_string());
    }
    let expr = screwkit_graph::expr::parse(t).map_err(|e| format!("`{t}`: {}", e.message))?;
    let v = expr
        .eval::<f64>(&|_| None)
        .map_err(|e| format!("`{t}`: {e} (values are numbers, not params)"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("`{t}` is {v}, not a finite number"))
    }
}

/// The byte offsets of `sep` outside parentheses.
fn top_level(text: &str, sep: char) -> Vec<usize> {
    let mut depth = 0i32;
    let mut out = Vec::new();
    for (i, c) in text.char_indices() {
        match c {
            '(' => depth += 1,
            ')' => depth -= 1,
            c if c == sep && depth == 0 => out.push(i),
            _ => {}
        }
    }
    out
}

/// Parse `NAME=FROM..TO[:COUNT|/STEP]` or `NAME=V1,V2,…` (syntax and numbers only; whether the
/// file has the param and whether it counts by whole numbers is checked against the file).
pub fn parse_vary(text: &str) -> Result<Vary, Error> {
    let bad = |why: &str| vary_error(text, why);
    let (name, spec) = text
        .split_once('=')
        .map(|(n, s)| (n.trim(), s.trim()))
        .filter(|(n, s)| !n.is_empty() && !s.is_empty())
        .ok_or_else(|| bad("not of the form NAME=RANGE"))?;
    if name.contains(|c: char| c.is_whitespace() || "=.,:/()".contains(c)) {
        return Err(bad(&format!("`{name}` is not a param name")));
    }
    let value = |t: &str| number_value(t).map_err(|why| bad(&why));
    let values = if let Some((from, rest)) = spec.split_once("..") {
        let (to, by) = if let Some((to, count)) = rest.rsplit_once(':') {
            let c = count.trim();
            let n: usize = c.parse().ok().filter(|&n| n >= 1).ok_or_else(|| {
                bad(&format!(
                    "the count `{c}` after `:` is not a whole number of values (1 or more)"
                ))
            })?;
            (to, Stepping::Count(n))
        } else if let Some(&i) = top_level(rest, '/').last() {
            let step = value(&rest[i + 1..])?;
            if step <= 0.0 {
                return Err(bad(&format!(
                    "the step after `/` is {step}; it must be positive (a TO below FROM counts down)"
                )));
            }
            (&rest[..i], Stepping::Step(step))
        } else {
            (rest, Stepping::Unit)
        };
        let (from, to) = (value(from)?, value(to)?);
        if let Stepping::Count(1) = by
            && from != to
        {
            return Err(bad(
                "a count of 1 gives FROM alone; give 2 or more values from FROM to TO",
            ));
        }
        Values::Range { from, to, by }
    } else {
        let items = split_at(spec, &top_level(spec, ','));
        Values::List(items.into_iter().map(value).collect::<Result<_, _>>()?)
    };
    Ok(Vary {
        text: text.to_string(),
        name: name.to_string(),
        values,
    })
}

fn split_at<'a>(text: &'a str, at: &[usize]) -> Vec<&'a str> {
    let mut out = Vec::with_capacity(at.len() + 1);
    let mut start = 0;
    for &i in at {
        out.push(&text[start..i]);
        start = i + 1;
    }
    out.push(&text[start..]);
    out
}

/// Whether `x` is a whole number that JSON and messages may write without a fraction.
pub fn is_whole(x: f64) -> bool {
    x.fract() == 0.0 && x.abs() < 9.0e15
}

/// How many values a `--vary` gives (as a float: a tiny step can ask for more than fits).
pub fn value_count(v: &Vary) -> f64 {
    match &v.values {
        Values::List(items) => items.len() as f64,
        Values::Range { from, to, by } => match by {
            Stepping::Unit => (to - from).abs() + 1.0,
            Stepping::Count(n) => *n as f64,
            Stepping::Step(s) => steps_in((to - from).abs(), *s) + 1.0,
        },
    }
}

/// Whole steps of `step` in `span`, forgiving the rounding of a span that is a multiple of it
/// (`0..1/0.1` has 10 steps, not 9).
fn steps_in(span: f64, step: f64) -> f64 {
    let r = span / step;
    (r * (1.0 + 1e-12) + 1e-12).floor()
}

/// The values of a `--vary`, in sweep order (call only once [`value_count`] is bounded).
pub fn values(v: &Vary) -> Vec<f64> {
    match &v.values {
        Values::List(items) => items.clone(),
        &Values::Range { from, to, by } => {
            let dir = if to < from { -1.0 } else { 1.0 };
            let n = value_count(v) as usize;
            match by {
                Stepping::Unit => (0..n).map(|i| from + dir * i as f64).collect(),
                Stepping::Count(1) => vec![from],
                Stepping::Count(c) => (0..c)
                    .map(|i| {
                        if i + 1 == c {
                            to
                        } else {
                            from + (to - from) * i as f64 / (c - 1) as f64
                        }
                    })
                    .collect(),
                Stepping::Step(s) => (0..n)
                    .map(|i| {
                        let x = from + dir * s * i as f64;
                        // The last value lands on TO but for rounding: make it TO.
                        if (x - to).abs() <= 1e-9 * s { to } else { x }
                    })
                    .collect(),
            }
        }
    }
}

/// One varied param with its values.
#[derive(Debug, Clone)]
pub struct Axis {
    /// The param's name.
    pub name: String,
    /// Its values, in sweep order.
    pub values: Vec<f64>,
}

/// Check the `--vary`s against the file (each a param of it, not also fixed by `--param`, not
/// varied twice, whole numbers where no count or step is given) and bound the product.
pub fn axes(
    varies: &[Vary],
    base: &Mechanism,
    fixed: &[ParamOverride],
    source: &Source,
) -> Result<Vec<Axis>, Error> {
    let mut out: Vec<Axis> = Vec::new();
    let mut total = 1.0f64;
    for v in varies {
        let Some(param) = base.param(&v.name) else {
            return Err(Error::input(
                format!(
                    "{}: `--vary {}`: the file has no param `{}`",
                    source.name, v.text, v.name
                ),
                format!(
                    "the params of this file are: {}",
                    screwkit_kinematics::param_names(base)
                ),
            ));
        };
        if out.iter().any(|a| a.name == v.name) {
            return Err(vary_error(
                &v.text,
                format!("`{}` is varied twice; give one --vary per param", v.name),
            ));
        }
        if fixed.iter().any(|p| p.name == v.name) {
            return Err(vary_error(
                &v.text,
                format!("`{}` is also fixed by --param; drop one of them", v.name),
            ));
        }
        if let Values::Range {
            from,
            to,
            by: Stepping::Unit,
        } = v.values
            && !(is_whole(from) && is_whole(to) && is_whole(param.value))
        {
            let why = if is_whole(param.value) {
                format!(
                    "{} and {} are not both whole numbers",
                    number(from),
                    number(to)
                )
            } else {
                format!(
                    "`{}` is {} in the file, not a whole number",
                    v.name,
                    short(param.value)
                )
            };
            return Err(Error::input(
                format!(
                    "`--vary {}`: {why}, so there is no step of 1 to take",
                    v.text
                ),
                format!(
                    "give the number of values or the step: `{0}={1}..{2}:11` or `{0}={1}..{2}/0.1`",
                    v.name,
                    short(from),
                    short(to)
                ),
            ));
        }
        let count = value_count(v);
        total *= count;
        if total > MAX_CONFIGURATIONS as f64 {
            let sizes: Vec<String> = varies
                .iter()
                .map(|v| format!("{}: {} values", v.name, short(value_count(v))))
                .collect();
            return Err(Error::input(
                format!(
                    "the sweep asks for {} configurations ({}), more than the limit of {MAX_CONFIGURATIONS}",
                    short(varies.iter().map(value_count).product::<f64>()),
                    sizes.join(" × ")
                ),
                "sweep fewer values: a larger /STEP, a smaller :COUNT, or fewer --vary",
            ));
        }
        out.push(Axis {
            name: v.name.clone(),
            values: values(v),
        });
    }
    Ok(out)
}

/// Every configuration of the cartesian product, the first axis changing slowest.
pub fn configurations(axes: &[Axis]) -> Vec<Vec<f64>> {
    let mut out: Vec<Vec<f64>> = vec![Vec::new()];
    for axis in axes {
        out = out
            .iter()
            .flat_map(|c| {
                axis.values.iter().map(move |&v| {
                    let mut next = c.clone();
                    next.push(v);
                    next
                })
            })
            .collect();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parsed(text: &str) -> Vary {
        parse_vary(text).unwrap_or_else(|_| panic!("`{text}` parses"))
    }

    fn vals(text: &str) -> Vec<f64> {
        values(&parsed(text))
    }

    #[test]
    fn ranges_lists_counts_and_steps() {
        assert_eq!(vals("units=6..9"), [6.0, 7.0, 8.0, 9.0]);
        assert_eq!(vals("units=9..6"), [9.0, 8.0, 7.0, 6.0]);
        assert_eq!(vals("units=12..12"), [12.0]);
        assert_eq!(vals("a=1..2:3"), [1.0, 1.5, 2.0]);
        assert_eq!(vals("a=1.0..2.0:11").len(), 11);
        assert_eq!(vals("a=1.0..2.0:11")[10], 2.0);
        assert_eq!(vals("a=0..1/0.1").len(), 11);
        assert_eq!(vals("a=0..1/0.1")[10], 1.0);
        assert_eq!(vals("a=0..1/0.3").len(), 4);
        assert_eq!(
            vals("units=48..6/6"),
            [48.0, 42.0, 36.0, 30.0, 24.0, 18.0, 12.0, 6.0]
        );
        assert_eq!(vals("units=12,18,24"), [12.0, 18.0, 24.0]);
        assert_eq!(vals("x=-1..1:3"), [-1.0, 0.0, 1.0]);
        let d = vals("phi=0deg..90deg:3");
        assert!((d[1] - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
        // Parentheses keep a `/` and a `,` inside an expression.
        assert_eq!(vals("a=0..(1/2):2"), [0.0, 0.5]);
        assert_eq!(vals("a=0..(1/2)/(1/4)"), [0.0, 0.25, 0.5]);
        assert_eq!(vals("a=atan2(0, 1),1"), [0.0, 1.0]);
    }

    #[test]
    fn bad_syntax_is_refused() {
        for bad in [
            "units",
            "units=",
            "=6..9",
            "units=6..",
            "units=..9",
            "units=6..9:0",
            "units=6..9:x",
            "units=6..9:2.5",
            "a=0..1/0",
            "a=0..1/-1",
            "a=0..1:1",
            "a=x..2:3",
            "a=1,,2",
            "a b=1..2",
        ] {
            assert!(parse_vary(bad).is_err(), "`{bad}` should be refused");
        }
    }

    #[test]
    fn the_product_puts_the_first_axis_outermost() {
        let axes = [
            Axis {
                name: "a".into(),
                values: vec![1.0, 2.0],
            },
            Axis {
                name: "b".into(),
                values: vec![10.0, 20.0, 30.0],
            },
        ];
        let c = configurations(&axes);
        assert_eq!(c.len(), 6);
        assert_eq!(c[0], [1.0, 10.0]);
        assert_eq!(c[1], [1.0, 20.0]);
        assert_eq!(c[3], [2.0, 10.0]);
        assert_eq!(c[5], [2.0, 30.0]);
    }

    #[test]
    fn counts_do_not_overflow() {
        assert!(value_count(&parsed("a=0..1/1e-300")) > MAX_CONFIGURATIONS as f64);
        assert_eq!(steps_in(1.0, 0.1), 10.0);
        assert_eq!(steps_in(0.3, 0.1), 3.0);
    }
}
