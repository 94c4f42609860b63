//! Precedence-climbing parser (its lexer in `lex`).

use super::{BinOp, Expr, ExprKind, Func, Span};
use std::sync::Arc;

mod lex;
use lex::{Lexer, Tok, Token};

/// The deepest tree [`parse`] builds. Deeper input is an error, never a stack overflow.
pub const MAX_DEPTH: usize = 200;

/// The deepest textual nesting [`parse`] reads: parentheses, prefix signs, `^` and calls, each
/// one level of the parser's recursion. Twice [`MAX_DEPTH`] because the printers add
/// parentheses for readability (`-(-x)`, `2^(-x)`, `a * (-b)`), up to two levels per tree node
/// on any path, and [`Expr::to_text`](super::Expr::to_text) of every tree [`parse`] builds must
/// parse again. Still far below what overflows a 2 MB thread stack.
pub const MAX_NESTING: usize = 2 * MAX_DEPTH;

/// Why a source string is not an expression.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct ParseError {
    /// What is wrong, e.g. "unexpected `)`".
    pub message: String,
    /// The offending bytes of the source (empty at the end of input).
    pub span: Span,
    /// How to fix it.
    pub help: String,
}

fn err<T>(
    message: impl Into<String>,
    span: Span,
    help: impl Into<String>,
) -> Result<T, ParseError> {
    Err(ParseError {
        message: message.into(),
        span,
        help: help.into(),
    })
}

const FUNCTIONS_HELP: &str = "functions are sin cos tan asin acos atan atan2 sqrt abs";

/// Parses an expression.
///
/// Whitespace may appear anywhere between tokens. See the [module docs](super) for the grammar.
pub fn parse(src: &str) -> Result<Expr, ParseError> {
    if src.trim().is_empty() {
        return err(
            "empty expression",
            0..src.len(),
            "write a number, a parameter name or a formula such as `2 * L1`",
        );
    }
    let mut p = Parser {
        lex: Lexer::new(src),
        peeked: None,
        depth: 0,
    };
    let e = p.expr()?.e;
    let t = p.next()?;
    match t.tok {
        Tok::End => Ok(e),
        Tok::RParen => err("unexpected `)`", t.span, "remove it or add a matching `(`"),
        Tok::Comma => err(
            "unexpected `,`",
            t.span,
            "commas only separate function arguments, as in `atan2(y, x)`",
        ),
        _ => {
            let text = &src[t.span.clone()];
            err(
                format!("expected an operator before `{text}`"),
                t.span,
                "insert an operator such as `*`: write `2 * x`, not `2 x`",
            )
        }
    }
}

struct Parser<'a> {
    lex: Lexer<'a>,
    peeked: Option<Token>,
    /// Current recursion depth of `expr`/`unary`, at most [`MAX_NESTING`].
    depth: usize,
}

/// A parsed sub-expression, the depth of its tree, and its span including any grouping
/// parentheses (which the node's own span excludes).
struct Parsed {
    e: Expr,
    depth: usize,
    outer: Span,
}

impl Parsed {
    fn leaf(e: Expr) -> Parsed {
        let outer = e.span.clone();
        Parsed { e, depth: 1, outer }
    }
}

fn too_deep<T>(span: Span, limit: usize) -> Result<T, ParseError> {
    err(
        format!("expression nested more than {limit} levels deep"),
        span,
        "split it into intermediate parameters",
    )
}

/// A node whose children have depths `child_depth`, checked against [`MAX_DEPTH`].
fn node(kind: ExprKind, span: Span, child_depth: usize, at: Span) -> Result<Parsed, ParseError> {
    let depth = child_depth + 1;
    if depth > MAX_DEPTH {
        return too_deep(at, MAX_DEPTH);
    }
    Ok(Parsed {
        e: Expr::new(kind, span.clone()),
        depth,
        outer: span,
    })
}

impl<'a> Parser<'a> {
    fn peek(&mut self) -> Result<&Token, ParseError> {
        if self.peeked.is_none() {
            self.peeked = Some(self.lex.next_token()?);
        }
        match &self.peeked {
            Some(t) => Ok(t),
            // Unreachable: filled just above.
            None => err("internal parser error", 0..0, ""),
        }
    }

    fn next(&mut self) -> Result<Token, ParseError> {
        match self.peeked.take() {
            Some(t) => Ok(t),
            None => self.lex.next_token(),
        }
    }

    fn text(&self, span: &Span) -> &'a str {
        &self.lex.src[span.clone()]
    }

    /// Runs `inner` one nesting level deeper: the recursion guard.
    fn nested<T>(
        &mut self,
        at: Span,
        inner: impl FnOnce(&mut Self) -> Result<T, ParseError>,
    ) -> Result<T, ParseError> {
        if self.depth >= MAX_NESTING {
            return too_deep(at, MAX_NESTING);
        }
        self.depth += 1;
        let out = inner(self);
        self.depth -= 1;
        out
    }

    fn expr(&mut self) -> Result<Parsed, ParseError> {
        let mut lhs = self.term()?;
        loop {
            let op = match self.peek()?.tok {
                Tok::Plus => BinOp::Add,
                Tok::Minus => BinOp::Sub,
                _ => break,
            };
            let op_span = self.next()?.span;
            let rhs = self.term()?;
            lhs = binary(op, lhs, rhs, op_span)?;
        }
        Ok(lhs)
    }

    fn term(&mut self) -> Result<Parsed, ParseError> {
        let mut lhs = self.unary()?;
        loop {
            let op = match self.peek()?.tok {
                Tok::Star => BinOp::Mul,
                Tok::Slash => BinOp::Div,
                _ => break,
            };
            let op_span = self.next()?.span;
            let rhs = self.unary()?;
            lhs = binary(op, lhs, rhs, op_span)?;
        }
        Ok(lhs)
    }

    fn unary(&mut self) -> Result<Parsed, ParseError> {
        match self.peek()?.tok {
            Tok::Minus => {
                let op = self.next()?.span;
                let x = self.nested(op.clone(), Self::unary)?;
                let span = op.start..x.outer.end;
                node(ExprKind::Neg(Arc::new(x.e)), span, x.depth, op)
            }
            Tok::Plus => {
                let op = self.next()?.span;
                self.nested(op, Self::unary)
            }
            _ => self.power(),
        }
    }

    fn power(&mut self) -> Result<Parsed, ParseError> {
        let base = self.postfix()?;
        if self.peek()?.tok != Tok::Caret {
            return Ok(base);
        }
        let op_span = self.next()?.span;
        let exp = self.nested(op_span.clone(), Self::unary)?;
        binary(BinOp::Pow, base, exp, op_span)
    }

    fn is_deg(&mut self) -> Result<Option<Span>, ParseError> {
        let t = self.peek()?.clone();
        Ok((t.tok == Tok::Ident && self.text(&t.span) == "deg").then_some(t.span))
    }

    /// A length unit after a value: its factor to metres.
    fn length_unit(&mut self) -> Result<Option<(Span, f64)>, ParseError> {
        let t = self.peek()?.clone();
        if t.tok != Tok::Ident {
            return Ok(None);
        }
        Ok(match self.text(&t.span) {
            "m" => Some((t.span, 1.0)),
            "cm" => Some((t.span, 1e-2)),
            "mm" => Some((t.span, 1e-3)),
            _ => None,
        })
    }

    fn postfix(&mut self) -> Result<Parsed, ParseError> {
        let x = self.primary()?;
        if let Some((unit, factor)) = self.length_unit()? {
            self.next()?;
            if self.is_deg()?.is_some() || self.length_unit()?.is_some() {
                let again = self.next()?.span;
                return err(
                    "a second unit after a value",
                    again,
                    "write one unit: `40 mm`, `80 deg`",
                );
            }
            // `x mm` is x * 0.001 (metres): a plain product, so every evaluator, printer and
            // sensitivity treats it like any other; `x m` is x itself.
            if factor == 1.0 {
                return Ok(Parsed {
                    outer: x.outer.start..unit.end,
                    ..x
                });
            }
            let rhs = Parsed::leaf(Expr::new(ExprKind::Number(factor), unit.clone()));
            let mut p = binary(BinOp::Mul, x, rhs, unit.clone())?;
            p.e.span = p.outer.clone();
            return Ok(p);
        }
        let Some(deg) = self.is_deg()? else {
            return Ok(x);
        };
        self.next()?;
        if let Some(again) = self.is_deg()? {
            return err("`deg` applied twice", again, "write `deg` once: `80 deg`");
        }
        if let Some((again, _)) = self.length_unit()? {
            return err(
                "a second unit after a value",
                again,
                "write one unit: `40 mm`, `80 deg`",
            );
        }
        let span = x.outer.start..deg.end;
        node(ExprKind::Deg(Arc::new(x.e)), span, x.depth, deg)
    }

    fn primary(&mut self) -> Result<Parsed, ParseError> {
        let t = self.next()?;
        match t.tok {
            Tok::Num(x) => Ok(Parsed::leaf(Expr::new(ExprKind::Number(x), t.span))),
            Tok::Ident => self.ident(t.span),
            Tok::LParen => {
                let inner = self.nested(t.span.clone(), Self::expr)?;
                let close = self.close(&t.span, "")?;
                Ok(Parsed {
                    outer: t.span.start..close.end,
                    ..inner
                })
            }
            Tok::RParen => err("unexpected `)`", t.span, "remove it or add a matching `(`"),
            Tok::End => err(
                "unexpected end of expression",
                t.span,
                "an operand is missing at the end",
            ),
            Tok::Comma => err(
                "unexpected `,`",
                t.span,
                "an argument is missing: write `atan2(y, x)`",
            ),
            Tok::Star | Tok::Slash | Tok::Caret | Tok::Plus | Tok::Minus => {
                let text = self.text(&t.span);
                err(
                    format!("unexpected `{text}`"),
                    t.span,
                    format!("`{text}` needs an operand on each side"),
                )
            }
        }
    }

    /// Consumes the `)` that closes the `(` at `open`; `what` names the call, if any.
    fn close(&mut self, open: &Span, what: &str) -> Result<Span, ParseError> {
        let t = self.next()?;
        match t.tok {
            Tok::RParen => Ok(t.span),
            Tok::End => err(
                format!("unclosed `(`{what}"),
                open.clone(),
                "add a matching `)`",
            ),
            _ => {
                let text = self.text(&t.span);
                err(
                    format!("expected an operator or `)`, found `{text}`"),
                    t.span,
                    "insert an operator such as `*`, or close the parenthesis",
                )
            }
        }
    }

    fn ident(&mut self, span: Span) -> Result<Parsed, ParseError> {
        let name = self.text(&span);
        let next_is_paren = self.peek()?.tok == Tok::LParen;
        match name {
            "deg" => err(
                "`deg` must follow a value",
                span,
                "write it after a number, name, call or parenthesised group, as in `80 deg`",
            ),
            "pi" if next_is_paren => err(
                "`pi` is a constant, not a function",
                span,
                "write `pi * (...)` to multiply",
            ),
            "pi" => Ok(Parsed::leaf(Expr::new(ExprKind::Pi, span))),
            _ => match Func::from_name(name) {
                Some(func) if next_is_paren => self.nested(span.clone(), |p| p.call(func, span)),
                Some(func) => err(
                    format!("`{name}` is a function"),
                    span,
                    format!("call it with parentheses: `{}`", usage(func)),
                ),
                None if next_is_paren => {
                    err(format!("unknown function `{name}`"), span, FUNCTIONS_HELP)
                }
                None => Ok(Parsed::leaf(Expr::new(
                    ExprKind::Var(name.to_owned()),
                    span,
                ))),
            },
        }
    }

    fn call(&mut self, func: Func, name: Span) -> Result<Parsed, ParseError> {
        let open = self.next()?.span;
        let mut args = Vec::new();
        let mut depth = 0;
        let close = if self.peek()?.tok == Tok::RParen {
            self.next()?.span
        } else {
            loop {
                let a = self.expr()?;
                depth = depth.max(a.depth);
                args.push(a.e);
                if self.peek()?.tok == Tok::Comma {
                    self.next()?;
                    continue;
                }
                break self.close(&open, &format!(" of `{func}`"))?;
            }
        };
        let span = name.start..close.end;
        if args.len() != func.arity() {
            let n = func.arity();
            return err(
                format!(
                    "`{func}` takes {n} argument{}, got {}",
                    if n == 1 { "" } else { "s" },
                    args.len()
                ),
                span,
                format!("call it as `{}`", usage(func)),
            );
        }
        node(ExprKind::Call { func, args }, span, depth, name)
    }
}

fn usage(func: Func) -> String {
    match func {
        Func::Atan2 => "atan2(y, x)".to_owned(),
        f => format!("{f}(x)"),
    }
}

fn binary(op: BinOp, lhs: Parsed, rhs: Parsed, op_span: Span) -> Result<Parsed, ParseError> {
    let span = lhs.outer.start..rhs.outer.end;
    let depth = lhs.depth.max(rhs.depth);
    let kind = ExprKind::Binary {
        op,
        lhs: Arc::new(lhs.e),
        rhs: Arc::new(rhs.e),
    };
    node(kind, span, depth, op_span)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn num(x: f64) -> ExprKind {
        ExprKind::Number(x)
    }

    /// The tree with all spans dropped, as a compact string, to compare structures.
    fn shape(e: &Expr) -> String {
        match &e.kind {
            ExprKind::Number(x) => format!("{x}"),
            ExprKind::Pi => "pi".into(),
            ExprKind::Var(v) => v.clone(),
            ExprKind::Deg(x) => format!("deg({})", shape(x)),
            ExprKind::Neg(x) => format!("neg({})", shape(x)),
            ExprKind::Binary { op, lhs, rhs } => {
                format!("({} {} {})", shape(lhs), op.symbol(), shape(rhs))
            }
            ExprKind::Call { func, args } => {
                let a: Vec<_> = args.iter().map(shape).collect();
                format!("{func}[{}]", a.join(","))
            }
        }
    }

    fn sh(src: &str) -> String {
        shape(&parse(src).unwrap_or_else(|e| panic!("{src}: {e}")))
    }

    fn perr(src: &str) -> ParseError {
        match parse(src) {
            Ok(e) => panic!("{src} parsed as {e:?}"),
            Err(e) => e,
        }
    }

    /// Asserts the error message contains `msg` and the span covers exactly `at`, found as the
    /// `nth` occurrence in the source.
    fn assert_err(src: &str, msg: &str, at: &str) {
        let e = perr(src);
        assert!(
            e.message.contains(msg),
            "{src}: message {:?} lacks {msg:?}",
            e.message
        );
        assert_eq!(&src[e.span.clone()], at, "{src}: span {:?}", e.span);
        assert!(!e.help.is_empty() || at.is_empty(), "{src}: no help");
    }

    #[test]
    fn numbers() {
        for (src, x) in [
            ("1", 1.0),
            ("2.5", 2.5),
            (".5", 0.5),
            ("3.", 3.0),
            ("1e-3", 1e-3),
            ("6.02E23", 6.02e23),
            ("1.5e+2", 150.0),
            ("007", 7.0),
        ] {
            assert_eq!(parse(src).unwrap().kind, num(x), "{src}");
        }
    }

    #[test]
    fn precedence_and_associativity_shapes() {
        assert_eq!(sh("2^3^2"), "(2 ^ (3 ^ 2))");
        assert_eq!(sh("-2^2"), "neg((2 ^ 2))");
        assert_eq!(sh("8/4/2"), "((8 / 4) / 2)");
        assert_eq!(sh("1-2-3"), "((1 - 2) - 3)");
        assert_eq!(sh("1+2*3"), "(1 + (2 * 3))");
        assert_eq!(sh("2^-1"), "(2 ^ neg(1))");
        assert_eq!(sh("-x*y"), "(neg(x) * y)");
        assert_eq!(sh("a*-b"), "(a * neg(b))");
        assert_eq!(sh("+x"), "x");
        assert_eq!(sh("--x"), "neg(neg(x))");
        assert_eq!(sh("(1+2)*3"), "((1 + 2) * 3)");
        assert_eq!(sh("2^3 deg"), "(2 ^ deg(3))");
        assert_eq!(sh("2 deg^2"), "(deg(2) ^ 2)");
    }

    #[test]
    fn deg_forms() {
        assert_eq!(sh("80 deg"), "deg(80)");
        assert_eq!(sh("80deg"), "deg(80)");
        assert_eq!(sh("(a+b) deg"), "deg((a + b))");
        assert_eq!(sh("-12.54 deg"), "neg(deg(12.54))");
        assert_eq!(sh("360 deg/N"), "(deg(360) / N)");
        assert_eq!(sh("x deg"), "deg(x)");
        assert_eq!(sh("sin(x) deg"), "deg(sin[x])");
        assert_eq!(sh("pi deg"), "deg(pi)");
        assert_eq!(sh("1e2deg"), "deg(100)");
        assert_eq!(sh("degx"), "degx");
    }

    #[test]
    fn functions_and_names() {
        assert_eq!(sh("atan2(y, x)"), "atan2[y,x]");
        assert_eq!(sh(" sqrt ( L1 ^ 2 ) "), "sqrt[(L1 ^ 2)]");
        assert_eq!(sh("half_w * _a9"), "(half_w * _a9)");
        assert_eq!(sh("pi"), "pi");
        for f in Func::ALL {
            let src = if f == Func::Atan2 {
                "atan2(1, 2)".to_owned()
            } else {
                format!("{f}(1)")
            };
            let ExprKind::Call { func, args } = parse(&src).unwrap().kind else {
                panic!("{src}")
            };
            assert_eq!((func, args.len()), (f, f.arity()));
        }
    }

    #[test]
    fn spans() {
        let e = parse("a + sin(b) * 3 deg").unwrap();
        assert_eq!(e.span, 0..18);
        let ExprKind::Binary { rhs, .. } = &e.kind else {
            panic!()
        };
        assert_eq!(rhs.span, 4..18);
        let ExprKind::Binary {
            lhs: call,
            rhs: deg,
            ..
        } = &rhs.kind
        else {
            panic!()
        };
        assert_eq!(call.span, 4..10);
        assert_eq!(deg.span, 13..18);
        let n = parse("  -x").unwrap();
        assert_eq!(n.span, 2..4);
        assert_eq!(parse("(x)").unwrap().span, 1..2);
    }

    #[test]
    fn variables_in_source_order() {
        let e = parse("b * a + atan2(c, b) - k deg").unwrap();
        let names: Vec<_> = e.variables();
        let expect = [
            ("b", 0..1),
            ("a", 4..5),
            ("c", 14..15),
            ("b", 17..18),
            ("k", 22..23),
        ];
        assert_eq!(names.len(), expect.len());
        for ((n, s), (en, es)) in names.iter().zip(expect) {
            assert_eq!((n.as_str(), s.clone()), (en, es));
        }
    }

    #[test]
    fn error_kinds_and_spans() {
        assert_err("(1 + 2))", "unexpected `)`", ")");
        assert_eq!(perr("1)").help, "remove it or add a matching `(`");
        assert_err("sine(x)", "unknown function `sine`", "sine");
        assert_eq!(perr("sine(x)").help, FUNCTIONS_HELP);
        assert_err(
            "1 + atan2(y)",
            "`atan2` takes 2 arguments, got 1",
            "atan2(y)",
        );
        assert_err("sin(1, 2)", "`sin` takes 1 argument, got 2", "sin(1, 2)");
        assert_err("sqrt()", "`sqrt` takes 1 argument, got 0", "sqrt()");
        assert_err("", "empty expression", "");
        assert_err("   ", "empty expression", "   ");
        assert_err("2 x", "expected an operator before `x`", "x");
        assert_err("2x", "expected an operator before `x`", "x");
        assert_err("1 + ", "unexpected end", "");
        assert_err("1 + * 2", "unexpected `*`", "*");
        assert_err("* 2", "unexpected `*`", "*");
        assert_err("(1 + 2", "unclosed `(`", "(");
        assert_err("sin(1 + 2", "unclosed `(` of `sin`", "(");
        assert_err("(1 2)", "expected an operator or `)`, found `2`", "2");
        assert_err("1, 2", "unexpected `,`", ",");
        assert_err("atan2(1,)", "unexpected `)`", ")");
        assert_err("1 + 2 # c", "unexpected character `#`", "#");
        assert_err("a × b", "unexpected character `×`", "×");
        assert_err("1e", "malformed number `1e`", "1e");
        assert_err("2 * 1e+ ", "malformed number `1e+`", "1e+");
        assert_err("1 + .", "a lone `.`", ".");
        assert_err("1e400", "too large", "1e400");
        assert_err("sin + 1", "`sin` is a function", "sin");
        assert_err("pi(2)", "`pi` is a constant", "pi");
        assert_err("deg", "`deg` must follow a value", "deg");
        assert_err("2 * deg", "`deg` must follow a value", "deg");
        assert_err("80 deg deg", "`deg` applied twice", "deg");
        assert_eq!(perr("80 deg deg").span, 7..10);
        assert_err("1.2.3", "expected an operator before `.3`", ".3");
    }

    #[test]
    fn nesting_limit_is_an_error_not_an_overflow() {
        let start = std::time::Instant::now();
        let deep = "(".repeat(100_000) + "1" + &")".repeat(100_000);
        let e = perr(&deep);
        assert!(e.message.contains("nested"), "{}", e.message);
        let open_only = "(".repeat(100_000);
        assert!(perr(&open_only).message.contains("nested"));
        let minus = "-".repeat(100_000) + "1";
        assert!(perr(&minus).message.contains("nested"));
        let pow = "2^".repeat(100_000) + "1";
        assert!(perr(&pow).message.contains("nested"));
        let sins = "sin(".repeat(100_000);
        assert!(perr(&sins).message.contains("nested"));
        // A flat but long chain builds a deep tree: refused too, at the operator.
        let sum = vec!["1"; 100_000].join("+");
        let e = perr(&sum);
        assert!(e.message.contains("nested"));
        assert_eq!(&sum[e.span.clone()], "+");
        assert!(start.elapsed().as_secs_f64() < 2.0, "{:?}", start.elapsed());
        // Within the limit is fine.
        let ok = "(".repeat(MAX_DEPTH - 1) + "1" + &")".repeat(MAX_DEPTH - 1);
        assert!(parse(&ok).is_ok());
        assert!(parse(&vec!["1"; MAX_DEPTH].join("+")).is_ok());
    }

    /// Fuzzing (fuzz/regressions/expr/printed-negations-nest-deeper-than-parsed) found parsed
    /// expressions whose printed text did not parse: `a - ---…-b` with 102 signs prints as
    /// `a - (-(-(…)))`, two levels of nesting per sign, and the nesting limit was the tree's.
    #[test]
    fn printed_text_of_the_deepest_trees_parses_again() {
        for src in [
            "-".repeat(MAX_DEPTH - 1) + "x",
            "a - ".to_owned() + &"-".repeat(MAX_DEPTH - 2) + "b",
            "2^-".repeat(MAX_DEPTH / 2 - 1) + "x",
            "a * -".repeat(MAX_DEPTH / 2 - 1) + "b",
            "(-".repeat(MAX_DEPTH / 2 - 1) + "x deg" + &")".repeat(MAX_DEPTH / 2 - 1),
        ] {
            let e = parse(&src).unwrap_or_else(|err| panic!("{src}: {err}"));
            let text = e.to_text();
            let back = parse(&text).unwrap_or_else(|err| panic!("{src} → {text}: {err}"));
            assert_eq!(shape(&back), shape(&e), "{src} → {text}");
        }
        // The textual limit is twice the tree's, and beyond it is an error at the bracket.
        let ok = "(".repeat(MAX_NESTING - 1) + "1" + &")".repeat(MAX_NESTING - 1);
        assert!(parse(&ok).is_ok());
        let deep = "(".repeat(MAX_NESTING + 1) + "1" + &")".repeat(MAX_NESTING + 1);
        let e = perr(&deep);
        assert_eq!(
            e.message,
            format!("expression nested more than {MAX_NESTING} levels deep")
        );
        assert_eq!(e.span, MAX_NESTING..MAX_NESTING + 1);
        // The tree's limit still reads as the tree's.
        let e = perr(&("-".repeat(MAX_DEPTH) + "x"));
        assert_eq!(
            e.message,
            format!("expression nested more than {MAX_DEPTH} levels deep")
        );
    }
}
