//! Lexer and precedence-climbing parser, the graph language's grammar with dotted names:
//!
//! ```text
//! expr    := term (('+' | '-') term)*
//! term    := unary (('*' | '/') unary)*
//! unary   := ('-' | '+') unary | power
//! power   := postfix ('^' unary)?
//! postfix := primary ('deg' | 'mm' | 'cm' | 'm')?
//! primary := number | 'pi' | name | func '(' expr (',' expr)* ')' | '(' expr ')'
//! ```

use super::{Expr, ExprError, FUNCTIONS, Function, Kind, Span};
use screwkit_graph::expr::BinOp;

/// The graph language's length units, postfix like `deg`: metres per unit.
const LENGTH_UNITS: [(&str, f64); 3] = [("mm", 1e-3), ("cm", 1e-2), ("m", 1.0)];

/// Deeper nesting is refused rather than risking the stack.
const MAX_NESTING: usize = 200;

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Num(f64),
    Name(String),
    Op(char),
    End,
}

struct Parser<'a> {
    src: &'a str,
    pos: usize,
    peeked: Option<(Tok, Span)>,
    depth: usize,
}

/// Parse an `ours` expression.
pub fn parse(src: &str) -> Result<Expr, ExprError> {
    if src.trim().is_empty() {
        return Err(ExprError::new(
            "empty expression",
            0..src.len(),
            "write a path into a study's result, e.g. `fb.joints.A.q`",
        ));
    }
    let mut p = Parser {
        src,
        pos: 0,
        peeked: None,
        depth: 0,
    };
    let e = p.expr()?;
    let (t, span) = p.next()?;
    match t {
        Tok::End => Ok(e),
        Tok::Op(')') => Err(ExprError::new(
            "unexpected `)`",
            span,
            "remove it or add a matching `(`",
        )),
        _ => Err(ExprError::new(
            format!("expected an operator before `{}`", &src[span.clone()]),
            span,
            "insert an operator such as `*`: write `2 * x`, not `2 x`",
        )),
    }
}

fn name_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_' || c == '#'
}

impl Parser<'_> {
    fn lex(&mut self) -> Result<(Tok, Span), ExprError> {
        let rest = &self.src[self.pos..];
        let skipped = rest.len() - rest.trim_start().len();
        self.pos += skipped;
        let start = self.pos;
        let Some(c) = self.src[start..].chars().next() else {
            return Ok((Tok::End, start..start));
        };
        if c.is_ascii_digit() || c == '.' {
            return self.number(start);
        }
        if c.is_ascii_alphabetic() || c == '_' {
            let b = self.src.as_bytes();
            let mut end = start;
            loop {
                while end < b.len() && name_char(b[end] as char) {
                    end += 1;
                }
                // A dot continues the name only when a segment follows it.
                if end + 1 < b.len() && b[end] == b'.' && name_char(b[end + 1] as char) {
                    end += 1;
                } else {
                    break;
                }
            }
            self.pos = end;
            return Ok((Tok::Name(self.src[start..end].to_string()), start..end));
        }
        if c == '`' {
            let Some(len) = self.src[start + 1..].find('`') else {
                return Err(ExprError::new(
                    "unclosed `` ` ``",
                    start..self.src.len(),
                    "close the quoted name with a second backtick",
                ));
            };
            let name = &self.src[start + 1..start + 1 + len];
            self.pos = start + len + 2;
            if name.trim().is_empty() {
                return Err(ExprError::new(
                    "empty quoted name",
                    start..self.pos,
                    "write a path between the backticks",
                ));
            }
            return Ok((Tok::Name(name.to_string()), start..self.pos));
        }
        if "+-*/^(),".contains(c) {
            self.pos += 1;
            return Ok((Tok::Op(c), start..start + 1));
        }
        Err(ExprError::new(
            format!("unexpected character `{c}`"),
            start..start + c.len_utf8(),
            "expressions are made of numbers, names (STUDY.PATH), `+ - * / ^`, parentheses and commas",
        ))
    }

    fn number(&mut self, start: usize) -> Result<(Tok, Span), ExprError> {
        let b = self.src.as_bytes();
        let digits = |mut i: usize| {
            while i < b.len() && b[i].is_ascii_digit() {
                i += 1;
            }
            i
        };
        let mut end = digits(start);
        if end < b.len() && b[end] == b'.' {
            end = digits(end + 1);
        }
        if end < b.len() && (b[end] == b'e' || b[end] == b'E') {
            let mut e = end + 1;
            if e < b.len() && (b[e] == b'+' || b[e] == b'-') {
                e += 1;
            }
            let after = digits(e);
            if after > e {
                end = after;
            }
        }
        let text = &self.src[start..end];
        self.pos = end;
        match text.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok((Tok::Num(x), start..end)),
            _ => Err(ExprError::new(
                format!("malformed number `{text}`"),
                start..end,
                "write numbers as `0.5`, `.5` or `1e-3`",
            )),
        }
    }

    fn next(&mut self) -> Result<(Tok, Span), ExprError> {
        match self.peeked.take() {
            Some(t) => Ok(t),
            None => self.lex(),
        }
    }

    fn peek(&mut self) -> Result<&Tok, ExprError> {
        if self.peeked.is_none() {
            self.peeked = Some(self.lex()?);
        }
        Ok(&self.peeked.as_ref().expect("just peeked").0)
    }

    fn nest(&mut self, span: &Span) -> Result<(), ExprError> {
        self.depth += 1;
        if self.depth > MAX_NESTING {
            return Err(ExprError::new(
                format!("the expression nests deeper than {MAX_NESTING} levels"),
                span.clone(),
                "split it into simpler parts",
            ));
        }
        Ok(())
    }

    fn expr(&mut self) -> Result<Expr, ExprError> {
        let mut lhs = self.term()?;
        while let Tok::Op(c @ ('+' | '-')) = *self.peek()? {
            self.next()?;
            let rhs = self.term()?;
            let op = if c == '+' { BinOp::Add } else { BinOp::Sub };
            lhs = binary(op, lhs, rhs);
        }
        Ok(lhs)
    }

    fn term(&mut self) -> Result<Expr, ExprError> {
        let mut lhs = self.unary()?;
        while let Tok::Op(c @ ('*' | '/')) = *self.peek()? {
            self.next()?;
            let rhs = self.unary()?;
            let op = if c == '*' { BinOp::Mul } else { BinOp::Div };
            lhs = binary(op, lhs, rhs);
        }
        Ok(lhs)
    }

    fn unary(&mut self) -> Result<Expr, ExprError> {
        if let Tok::Op(c @ ('+' | '-')) = *self.peek()? {
            let (_, span) = self.next()?;
            self.nest(&span)?;
            let x = self.unary()?;
            self.depth -= 1;
            let whole = span.start..x.span.end;
            return Ok(if c == '-' {
                Expr {
                    kind: Kind::Neg(Box::new(x)),
                    span: whole,
                }
            } else {
                x
            });
        }
        self.power()
    }

    fn power(&mut self) -> Result<Expr, ExprError> {
        let base = self.postfix()?;
        if *self.peek()? == Tok::Op('^') {
            let (_, span) = self.next()?;
            self.nest(&span)?;
            let exponent = self.unary()?;
            self.depth -= 1;
            return Ok(binary(BinOp::Pow, base, exponent));
        }
        Ok(base)
    }

    fn postfix(&mut self) -> Result<Expr, ExprError> {
        let x = self.primary()?;
        let unit = match self.peek()? {
            Tok::Name(n) => LENGTH_UNITS.iter().find(|(u, _)| u == n).map(|(_, f)| *f),
            _ => None,
        };
        if matches!(self.peek()?, Tok::Name(n) if n == "deg") {
            let (_, span) = self.next()?;
            let whole = x.span.start..span.end;
            return Ok(Expr {
                kind: Kind::Deg(Box::new(x)),
                span: whole,
            });
        }
        if let Some(factor) = unit {
            // As in the graph language: a plain product, so `40 mm` is 40 * 0.001.
            let (_, span) = self.next()?;
            let n = Expr {
                kind: Kind::Number(factor),
                span: span.clone(),
            };
            return Ok(binary(BinOp::Mul, x, n));
        }
        Ok(x)
    }

    fn primary(&mut self) -> Result<Expr, ExprError> {
        let (t, span) = self.next()?;
        match t {
            Tok::Num(x) => Ok(Expr {
                kind: Kind::Number(x),
                span,
            }),
            Tok::Name(n) if n == "pi" => Ok(Expr {
                kind: Kind::Pi,
                span,
            }),
            Tok::Name(n) if n == "deg" => Err(ExprError::new(
                "`deg` follows a number or a parenthesis",
                span,
                "write `90 deg`, not `deg 90`",
            )),
            Tok::Name(n) if *self.peek()? == Tok::Op('(') => self.call(&n, span),
            Tok::Name(n) => Ok(Expr {
                kind: Kind::Name(n),
                span,
            }),
            Tok::Op('(') => {
                self.nest(&span)?;
                let e = self.expr()?;
                self.depth -= 1;
                self.expect(')', span.start)?;
                Ok(e)
            }
            Tok::End => Err(ExprError::new(
                "the expression ends too soon",
                span,
                "complete it: a number, a path or a parenthesised expression is missing",
            )),
            Tok::Op(c) => Err(ExprError::new(
                format!("unexpected `{c}`"),
                span,
                "a number, a path, a function call or `(` belongs here",
            )),
        }
    }

    fn call(&mut self, name: &str, span: Span) -> Result<Expr, ExprError> {
        let Some(func) = Function::from_name(name) else {
            return Err(ExprError::new(
                format!("unknown function `{name}`"),
                span,
                format!("the functions are {FUNCTIONS}"),
            ));
        };
        self.next()?; // (
        self.nest(&span)?;
        let mut args = vec![self.expr()?];
        while *self.peek()? == Tok::Op(',') {
            self.next()?;
            args.push(self.expr()?);
        }
        self.depth -= 1;
        let end = self.expect(')', span.start)?;
        let whole = span.start..end;
        if !func.arity().contains(&args.len()) {
            return Err(ExprError::new(
                format!(
                    "`{name}` takes {} argument(s), not {}",
                    arity_text(func),
                    args.len()
                ),
                whole,
                "max and min take one series or several numbers; atan2 takes y, x; the others one argument",
            ));
        }
        Ok(Expr {
            kind: Kind::Call { func, args },
            span: whole,
        })
    }

    fn expect(&mut self, c: char, open: usize) -> Result<usize, ExprError> {
        let (t, span) = self.next()?;
        if t == Tok::Op(c) {
            Ok(span.end)
        } else {
            Err(ExprError::new(
                format!("expected `{c}`"),
                open..span.end.max(open + 1),
                "close the parenthesis opened here",
            ))
        }
    }
}

fn arity_text(f: Function) -> String {
    let r = f.arity();
    if r.start() == r.end() {
        r.start().to_string()
    } else {
        format!("{} or more", r.start())
    }
}

fn binary(op: BinOp, lhs: Expr, rhs: Expr) -> Expr {
    let span = lhs.span.start..rhs.span.end;
    Expr {
        kind: Kind::Binary {
            op,
            lhs: Box::new(lhs),
            rhs: Box::new(rhs),
        },
        span,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dotted_names_parse_as_one_name() {
        let e = parse("max(norm(sim.points.tip#5.velocity)) * 1e3").unwrap();
        let names: Vec<_> = e
            .names()
            .into_iter()
            .map(|(n, s)| (n.to_string(), s))
            .collect();
        assert_eq!(
            names,
            vec![("sim.points.tip#5.velocity".to_string(), 9..34)]
        );
        let e = parse("fb.points.P.position.0 - `fb.points.x-1.position.0`").unwrap();
        let names: Vec<_> = e.names().into_iter().map(|(n, _)| n.to_string()).collect();
        assert_eq!(
            names,
            ["fb.points.P.position.0", "fb.points.x-1.position.0"]
        );
    }

    #[test]
    fn precedence_is_the_graph_languages() {
        // -2^2 = -(2^2); 360 deg / 4 = (360°)/4; 2^-1.
        let v = |s: &str| crate::expr::evaluate(&parse(s).unwrap(), &|_: &str| None).unwrap();
        assert_eq!(v("-2^2"), -4.0);
        assert!((v("360 deg / 4") - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert_eq!(v("2^-1"), 0.5);
        assert_eq!(v("1 + 2 * 3"), 7.0);
        assert_eq!(v("max(1, 3, 2) - min(4, 5)"), -1.0);
        // Length units bind like deg: 40 mm / 2 is 20 mm; 2.5 cm; 3 m.
        assert!((v("40 mm / 2") - 0.02).abs() < 1e-17);
        assert!((v("2.5 cm") - 0.025).abs() < 1e-17);
        assert_eq!(v("3 m + 1"), 4.0);
    }

    #[test]
    fn errors_point_at_the_offending_text() {
        let cases = [
            ("fb.joints.A.q +", 15..15, "ends too soon"),
            ("foo(fb.x)", 0..3, "unknown function `foo`"),
            ("2 fb.x", 2..6, "expected an operator"),
            ("(1 + 2", 0..6, "expected `)`"),
            ("fb.x $ 2", 5..6, "unexpected character"),
            ("norm(a.b, c.d)", 0..14, "takes 1 argument"),
        ];
        for (src, span, msg) in cases {
            let e = parse(src).unwrap_err();
            assert_eq!(e.span, span, "{src}: {e:?}");
            assert!(e.message.contains(msg), "{src}: {e:?}");
        }
    }
}
