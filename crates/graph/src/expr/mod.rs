//! The expression engine: any number in a mechanism graph file may be a formula of named
//! parameters, such as `"360 deg / N"` or `"sqrt(L1^2 + L2^2)"`.
//!
//! This is a small hand-written precedence-climbing parser rather than a crate: evalexpr, meval,
//! fasteval and exmex were checked, and none keeps a span-carrying tree that can both be
//! evaluated generically over [`Scalar`] (so `num-dual` numbers give exact design
//! sensitivities through the very same code as `f64`) and manipulated symbolically
//! (substitution of a repeated module's index `k`, simplification, printing as text, LaTeX or
//! MathML). [`parse`] builds an [`Expr`] whose every node carries the byte [`Span`] of its
//! source text, so parse and evaluation errors point at the offending sub-expression.
//!
//! # Grammar
//!
//! ```text
//! expr    := term (('+' | '-') term)*           left-associative
//! term    := unary (('*' | '/') unary)*         left-associative
//! unary   := ('-' | '+') unary | power          so `-x^2` is `-(x^2)`
//! power   := postfix ('^' unary)?               right-associative, `2^-1` allowed
//! postfix := primary ('deg' | 'mm' | 'cm' | 'm')?  `deg` multiplies by pi/180; the length
//!                                               units give metres (`40 mm` is 40 * 0.001)
//! primary := number | 'pi' | name | func '(' expr (',' expr)* ')' | '(' expr ')'
//! ```
//!
//! Because `deg` binds tightest, `360 deg / N` is `(360°) / N` and `2^3 deg` is `2^(3°)`.
//! Units bind the same way (`40 mm / 2` is 20 mm). A unit is a unit only right after a value:
//! a param named `m` stays a name wherever it starts an operand (`2 * m`), so no file that
//! parsed before parses differently (juxtaposition `2 m` was an error).
//!
//! # Depth
//!
//! Every tree walk here recurses. [`parse`] refuses sources whose resulting tree nests deeper
//! than [`MAX_DEPTH`], or whose parentheses, signs, powers and calls nest deeper than
//! [`MAX_NESTING`] (twice as deep, so that printed text, with its readability parentheses,
//! always parses again), so a parsed tree can always be walked, cloned and dropped without
//! overflowing the stack. Trees built with the constructors
//! ([`Expr::add`] and friends) are not checked: keep them to a few thousand levels.

mod eval;
mod parse;
mod print;
mod simplify;

#[cfg(test)]
mod proptests;

use screwkit_screw::Scalar;
use std::sync::Arc;

pub use eval::{EvalError, SharedEval};
pub use parse::{MAX_DEPTH, MAX_NESTING, ParseError, parse};

/// Byte offsets into the expression source string.
pub type Span = std::ops::Range<usize>;

/// An expression tree node together with the source text it was parsed from.
///
/// Nodes synthesised by the constructors ([`Expr::number`], [`Expr::add`], ...) have the
/// empty span `0..0`; [`Expr::simplify`] and [`Expr::substitute`] keep the span of the node they
/// rewrite.
#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    /// What the node is.
    pub kind: ExprKind,
    /// Byte range of the node in the source (without any grouping parentheses around it).
    pub span: Span,
}

/// The kinds of expression node.
#[derive(Clone, Debug, PartialEq)]
pub enum ExprKind {
    /// A literal number. Parsed numbers are finite and non-negative (a leading `-` is a
    /// [`ExprKind::Neg`]); simplification may produce negative ones.
    Number(f64),
    /// The constant π, written `pi`.
    Pi,
    /// A named variable: a parameter, or `k`/`N` inside a repeated module.
    Var(String),
    /// The unit suffix `deg`: the operand times π/180.
    Deg(Arc<Expr>),
    /// Unary minus.
    Neg(Arc<Expr>),
    /// A binary operation.
    Binary {
        /// The operator.
        op: BinOp,
        /// Left operand.
        lhs: Arc<Expr>,
        /// Right operand.
        rhs: Arc<Expr>,
    },
    /// A call of a built-in function.
    Call {
        /// The function.
        func: Func,
        /// Its arguments; parsed calls always have [`Func::arity`] of them.
        args: Vec<Expr>,
    },
}

/// Binary operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BinOp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
    /// `^`, right-associative.
    Pow,
}

impl BinOp {
    /// The operator as written in source text.
    pub fn symbol(self) -> &'static str {
        match self {
            BinOp::Add => "+",
            BinOp::Sub => "-",
            BinOp::Mul => "*",
            BinOp::Div => "/",
            BinOp::Pow => "^",
        }
    }
}

/// Built-in functions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Func {
    /// `sin(x)`, x in radians.
    Sin,
    /// `cos(x)`
    Cos,
    /// `tan(x)`
    Tan,
    /// `asin(x)`, x in [-1, 1].
    Asin,
    /// `acos(x)`, x in [-1, 1].
    Acos,
    /// `atan(x)`
    Atan,
    /// `atan2(y, x)`, the angle of the point (x, y); undefined at (0, 0).
    Atan2,
    /// `sqrt(x)`, x ≥ 0.
    Sqrt,
    /// `abs(x)`
    Abs,
}

impl Func {
    /// Every function, in the order the help texts list them.
    pub const ALL: [Func; 9] = [
        Func::Sin,
        Func::Cos,
        Func::Tan,
        Func::Asin,
        Func::Acos,
        Func::Atan,
        Func::Atan2,
        Func::Sqrt,
        Func::Abs,
    ];

    /// The name as written in source text.
    pub fn name(self) -> &'static str {
        match self {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Asin => "asin",
            Func::Acos => "acos",
            Func::Atan => "atan",
            Func::Atan2 => "atan2",
            Func::Sqrt => "sqrt",
            Func::Abs => "abs",
        }
    }

    /// The function called `name`, if any.
    pub fn from_name(name: &str) -> Option<Func> {
        Func::ALL.into_iter().find(|f| f.name() == name)
    }

    /// How many arguments it takes.
    pub fn arity(self) -> usize {
        match self {
            Func::Atan2 => 2,
            _ => 1,
        }
    }
}

impl std::fmt::Display for Func {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl Expr {
    /// A node of `kind` with `span`.
    pub fn new(kind: ExprKind, span: Span) -> Expr {
        Expr { kind, span }
    }

    /// Evaluates the expression in the scalar type `T`, looking variables up with `vars`.
    ///
    /// Branch decisions (zero divisors, domains, integer exponents) look at [`Scalar::value`],
    /// and every node's value is exactly the one `f64` computes (dual numbers round quotients,
    /// tangents and powers their own way; those values are corrected), so `f64` and dual
    /// numbers take the same branches and give the same value or the same error. No NaN or
    /// infinity is ever returned: every node's value is checked and the first offending
    /// sub-expression is reported.
    ///
    /// `x^y` with `y` integer-valued, |y| ≤ 46340, uses `powi` (so `(-2)^3 = -8`); otherwise a
    /// positive base uses `powf`, a negative base needs an
    /// integer-valued exponent (its derivative with respect to the exponent is then that of
    /// `±|x|^y`), and a zero base gives 0 for `y > 0`, 1 for `y = 0`.
    pub fn eval<T: Scalar>(&self, vars: &dyn Fn(&str) -> Option<T>) -> Result<T, EvalError> {
        eval::eval(self, vars)
    }

    /// Every variable reference, in source order (repeats included), with its span.
    pub fn variables(&self) -> Vec<(String, Span)> {
        let mut out = Vec::new();
        self.collect_variables(&mut out);
        out
    }

    fn collect_variables(&self, out: &mut Vec<(String, Span)>) {
        match &self.kind {
            ExprKind::Number(_) | ExprKind::Pi => {}
            ExprKind::Var(name) => out.push((name.clone(), self.span.clone())),
            ExprKind::Deg(x) | ExprKind::Neg(x) => x.collect_variables(out),
            ExprKind::Binary { lhs, rhs, .. } => {
                lhs.collect_variables(out);
                rhs.collect_variables(out);
            }
            ExprKind::Call { args, .. } => args.iter().for_each(|a| a.collect_variables(out)),
        }
    }

    /// A literal number (span `0..0`). It should be finite: a non-finite number evaluates to
    /// [`EvalError::NonFinite`] and does not print as something that re-parses.
    pub fn number(x: f64) -> Expr {
        Expr::new(ExprKind::Number(x), 0..0)
    }

    /// The constant π (span `0..0`).
    pub fn pi() -> Expr {
        Expr::new(ExprKind::Pi, 0..0)
    }

    /// A variable reference (span `0..0`). `name` should be an identifier that is neither a
    /// function name nor `pi`/`deg`, or the printed text will not re-parse to it.
    pub fn var(name: &str) -> Expr {
        Expr::new(ExprKind::Var(name.to_owned()), 0..0)
    }

    /// `a deg`, i.e. `a` times π/180 (kept as its own node; span `0..0`).
    pub fn deg(a: Expr) -> Expr {
        Expr::new(ExprKind::Deg(Arc::new(a)), 0..0)
    }
}

/// The simplifying constructors. They are associated functions named after the operations
/// (`Expr::add(a, b)`), not the `std::ops` traits: they simplify, which operator overloading
/// would hide.
#[expect(
    clippy::should_implement_trait,
    reason = "simplifying constructors, deliberately not operator overloads"
)]
impl Expr {
    /// `a + b`, simplified (see [`Expr::simplify`] for the rules).
    pub fn add(a: Expr, b: Expr) -> Expr {
        simplify::binary(BinOp::Add, a, b, 0..0)
    }

    /// `a - b`, simplified.
    pub fn sub(a: Expr, b: Expr) -> Expr {
        simplify::binary(BinOp::Sub, a, b, 0..0)
    }

    /// `a * b`, simplified.
    pub fn mul(a: Expr, b: Expr) -> Expr {
        simplify::binary(BinOp::Mul, a, b, 0..0)
    }

    /// `a / b`, simplified (a zero divisor is kept, for evaluation to report).
    pub fn div(a: Expr, b: Expr) -> Expr {
        simplify::binary(BinOp::Div, a, b, 0..0)
    }

    /// `a ^ b`, simplified.
    pub fn pow(a: Expr, b: Expr) -> Expr {
        simplify::binary(BinOp::Pow, a, b, 0..0)
    }

    /// `-a`, simplified.
    pub fn neg(a: Expr) -> Expr {
        simplify::neg(a, 0..0)
    }

    /// `a op b`, simplified: the same tree as `Expr::add` etc. of copies of `a` and `b`, but
    /// holding `a` and `b` themselves where the rules keep them (so trees used in many places,
    /// such as a module copy's rotation, are stored once).
    pub fn shared_binary(op: BinOp, a: &Arc<Expr>, b: &Arc<Expr>) -> Expr {
        simplify::shared_binary(op, a, b, 0..0)
    }
}

impl Expr {
    /// `sqrt(a)`.
    pub fn sqrt(a: Expr) -> Expr {
        Expr::call(Func::Sqrt, vec![a])
    }

    /// `func(args...)`. Calls are never folded, even on numbers. `args` should have
    /// [`Func::arity`] elements; a call with the wrong number evaluates to
    /// [`EvalError::Domain`].
    pub fn call(func: Func, args: Vec<Expr>) -> Expr {
        Expr::new(ExprKind::Call { func, args }, 0..0)
    }

    /// Applies the constructors' simplification rules bottom-up, keeping spans.
    ///
    /// The rules: operations whose operands are all literal numbers are folded (only when
    /// evaluation succeeds; `pi`, `deg` and calls stay symbolic so printing stays readable);
    /// `0*x`, `x*0` → `0`; `1*x`, `x*1`, `x/1`, `x+0`, `0+x`, `x-0`, `x^1` → `x`; `x^0` → `1`;
    /// `0-x` → `-x`; `--x` → `x`; `(-1)*x`, `x*(-1)`, `x/(-1)` → `-x`;
    /// `x*(-y)`, `(-x)*y` → `-(x*y)`, likewise for `/`; `x-(-y)` → `x+y`, `x+(-y)` → `x-y`
    /// (also for negative literals); `-(literal)` → negative literal.
    ///
    /// All rules are exact in floating point, so a tree that evaluates still evaluates to the
    /// same value, except that `0*x` and `x^0` drop `x` and with it any error `x` had.
    pub fn simplify(&self) -> Expr {
        simplify::simplify(self)
    }

    /// Replaces each variable for which `f` returns `Some`, then simplifies.
    ///
    /// Every node of a replacement takes the span of the variable reference it replaces, so
    /// that errors in the result still point into this expression's source.
    pub fn substitute(&self, f: &dyn Fn(&str) -> Option<Expr>) -> Expr {
        simplify::substitute(self, f).simplify()
    }

    /// The value, if the tree has no variables and evaluates (in `f64`) without error.
    pub fn as_number(&self) -> Option<f64> {
        self.eval::<f64>(&|_| None).ok()
    }

    /// Source text with minimal parentheses; [`parse`] gives back the same tree (up to spans
    /// and negative literals, which re-parse as negations). Numbers print in the shortest form
    /// that round-trips (`3`, `0.1`, `1e-7`), `deg` as `80 deg`.
    pub fn to_text(&self) -> String {
        print::text(self)
    }

    /// LaTeX math-mode source: `\sin\left(x\right)`, `\frac{a}{b}`, `x^{2}`, `a \cdot b`,
    /// `80^{\circ}`, `L_{1}`, `\theta`, `\mathit{half\_w}`.
    pub fn to_latex(&self) -> String {
        print::latex(self)
    }

    /// A presentation-MathML fragment (no `<math>` wrapper) that is a single element.
    pub fn to_mathml(&self) -> String {
        print::mathml(self)
    }
}

impl std::fmt::Display for Expr {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.to_text())
    }
}
