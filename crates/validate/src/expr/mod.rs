//! The `ours` expressions: the graph files' expression language (numbers, `+ - * / ^`, the
//! functions `sin cos tan asin acos atan atan2 sqrt abs`, `pi`, the postfix `deg` and length
//! units `mm cm m`) over the values of studies, named `STUDY.PATH`, plus `norm(v)` and, over
//! the series of a simulate study, `max`, `min`, `mean` (the time average, trapezoids over
//! `t`), `first`, `last`.
//!
//! The graph crate's parser cannot be reused: its names are identifiers without dots and its
//! functions a closed set, and both are fuzzed and printed back as text, so widening them would
//! change what graph files accept. The grammar here is the same (same precedence, `-x^2` is
//! `-(x^2)`, `2^-1`, `360 deg / N` is `(360°)/N`), and every arithmetic operation and function
//! on numbers is evaluated by the graph crate's own evaluator, so both give the same value or
//! the same error (division by zero, `acos` outside [-1, 1], …).
//!
//! A name is a dotted path: `fb.joints.A.q`, `sim.points.tip#5.velocity.0`. A path segment
//! that a name cannot spell (a `-` in an id) is written in backticks: `` `fb.points.x-1.position` ``.

mod eval;
mod parse;

pub use eval::{check, evaluate};
pub use parse::parse;

use screwkit_graph::expr::{BinOp, Func};

/// Byte offsets into the expression string.
pub type Span = std::ops::Range<usize>;

/// A parsed expression node.
#[derive(Debug, Clone, PartialEq)]
pub struct Expr {
    /// What it is.
    pub kind: Kind,
    /// Where it is in the expression string.
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
/// The kinds of expression node.
pub enum Kind {
    /// A number literal.
    Number(f64),
    /// `pi`.
    Pi,
    /// A dotted name, as written (without backticks).
    Name(String),
    /// `-x`.
    Neg(Box<Expr>),
    /// The operand times π/180.
    Deg(Box<Expr>),
    /// `lhs op rhs`.
    Binary {
        /// The operator.
        op: BinOp,
        /// The left operand.
        lhs: Box<Expr>,
        /// The right operand.
        rhs: Box<Expr>,
    },
    /// `func(args…)`.
    Call {
        /// The function.
        func: Function,
        /// Its arguments.
        args: Vec<Expr>,
    },
}

/// The functions: the graph language's and the ones over vectors and series.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Function {
    /// A function of the graph language, on numbers.
    Graph(Func),
    /// `norm(v)`: a vector's length.
    Norm,
    /// `max(series)` or `max(a, b, …)`.
    Max,
    /// `min(series)` or `min(a, b, …)`.
    Min,
    /// `mean(series)`: the time average (trapezoids over `t`).
    Mean,
    /// `first(series)`: the first sample.
    First,
    /// `last(series)`: the last sample.
    Last,
}

impl Function {
    /// The function called `name`, if any.
    pub fn from_name(name: &str) -> Option<Function> {
        Some(match name {
            "norm" => Function::Norm,
            "max" => Function::Max,
            "min" => Function::Min,
            "mean" => Function::Mean,
            "first" => Function::First,
            "last" => Function::Last,
            _ => Function::Graph(Func::from_name(name)?),
        })
    }

    /// Its name as written.
    pub fn name(self) -> &'static str {
        match self {
            Function::Graph(f) => f.name(),
            Function::Norm => "norm",
            Function::Max => "max",
            Function::Min => "min",
            Function::Mean => "mean",
            Function::First => "first",
            Function::Last => "last",
        }
    }

    /// Allowed argument counts.
    pub fn arity(self) -> std::ops::RangeInclusive<usize> {
        match self {
            Function::Graph(f) => f.arity()..=f.arity(),
            // One series, or two or more numbers.
            Function::Max | Function::Min => 1..=usize::MAX,
            _ => 1..=1,
        }
    }
}

/// Functions, for hints.
pub const FUNCTIONS: &str =
    "sin cos tan asin acos atan atan2 sqrt abs norm max min mean first last";

/// Why an expression is wrong or has no value; `span` is in the expression string.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct ExprError {
    /// What is wrong.
    pub message: String,
    /// Where.
    pub span: Span,
    /// How to fix it.
    pub help: String,
}

impl ExprError {
    /// An error at `span` with its help.
    pub fn new(message: impl Into<String>, span: Span, help: impl Into<String>) -> Self {
        Self {
            message: message.into(),
            span,
            help: help.into(),
        }
    }
}

impl Expr {
    /// Every name with its span, in source order.
    pub fn names(&self) -> Vec<(&str, Span)> {
        let mut out = Vec::new();
        self.collect(&mut out);
        out
    }

    fn collect<'a>(&'a self, out: &mut Vec<(&'a str, Span)>) {
        match &self.kind {
            Kind::Number(_) | Kind::Pi => {}
            Kind::Name(n) => out.push((n, self.span.clone())),
            Kind::Neg(x) | Kind::Deg(x) => x.collect(out),
            Kind::Binary { lhs, rhs, .. } => {
                lhs.collect(out);
                rhs.collect(out);
            }
            Kind::Call { args, .. } => args.iter().for_each(|a| a.collect(out)),
        }
    }
}
