//! Expressions as written in the file: parsed with spans that point into the file (through
//! TOML's quotes and escapes), and evaluated with the params and a copy's `k`, `N`.

use super::{Builder, Locals, list};
use std::sync::Arc;

use crate::error::{ErrorKind, GraphError, Result, Span};
use crate::expr::{self, Expr};
use crate::model::Vec3Expr;
use crate::raw::{RawNumber, SNum, SVec};

impl Builder<'_> {
    /// Parse a written number into an expression whose spans are byte ranges of the file.
    pub(super) fn expr(&self, n: &SNum) -> Result<Expr> {
        let span = n.span();
        match n.get_ref() {
            RawNumber::Int(i) => Ok(with_span(Expr::number(*i as f64), span)),
            RawNumber::Float(x) if x.is_finite() => Ok(with_span(Expr::number(*x), span)),
            RawNumber::Float(_) => Err(GraphError::new(
                ErrorKind::BadValue,
                "a number here must be finite (not inf or nan)",
            )
            .at(span, "not finite")
            .help("write a finite number")),
            RawNumber::Expr(text) => {
                // The span covers the quotes (and any escapes); map each offset of the text to
                // where that character is written.
                let token = self.src.text.get(span.clone()).unwrap_or("");
                let offsets = StringOffsets::new(token, text, span.start);
                let mut e = expr::parse(text).map_err(|err| {
                    let at = offsets.span(err.span.start..err.span.end.max(err.span.start));
                    GraphError::new(
                        ErrorKind::ExpressionSyntax,
                        format!("expression `{text}`: {}", err.message),
                    )
                    .at(at, err.message.clone())
                    .help(err.help.clone())
                })?;
                map_spans(&mut e, &offsets);
                Ok(e)
            }
        }
    }

    pub(super) fn expr3(&self, v: &SVec, what: &str) -> Result<Vec3Expr> {
        let items = v.get_ref();
        if items.len() != 3 {
            return Err(GraphError::new(
                ErrorKind::BadValue,
                format!("`{what}` needs three coordinates, got {}", items.len()),
            )
            .at(v.span(), "expected [x, y, z]")
            .help(format!(
                "write `{what} = [x, y, z]` (numbers or expression strings)"
            )));
        }
        Ok([
            self.expr(&items[0])?,
            self.expr(&items[1])?,
            self.expr(&items[2])?,
        ])
    }

    /// Evaluate in f64 with the params (and module locals), turning every failure into an
    /// error at the offending sub-expression.
    pub(super) fn eval(&self, e: &Expr, locals: Option<Locals>) -> Result<f64> {
        let values: Vec<f64> = self.params.iter().map(|p| p.value).collect();
        let lookup = |name: &str| -> Option<f64> {
            locals
                .and_then(|l| l.lookup(name))
                .or_else(|| self.param_index.get(name).map(|&i| values[i]))
        };
        e.eval(&lookup)
            .map_err(|err| self.eval_error(e, err, locals.is_some()))
    }

    pub(super) fn eval_error(&self, e: &Expr, err: expr::EvalError, in_module: bool) -> GraphError {
        let span = err.span();
        let span = if span.is_empty() {
            e.span.clone()
        } else {
            span
        };
        let (kind, help) = match &err {
            expr::EvalError::UnknownVariable { name, .. } => (
                ErrorKind::UnknownParameter,
                format!(
                    "`{name}` is not a param{}; declare it in [params] (params so far: {})",
                    if in_module { " nor a module variable (k, N)" } else { "" },
                    list(&self.params.iter().map(|p| p.name.clone()).collect::<Vec<_>>())
                ),
            ),
            expr::EvalError::DivisionByZero { .. } => (
                ErrorKind::DivisionByZero,
                "the divisor evaluates to zero with these params: change the expression or the params"
                    .to_string(),
            ),
            _ => (
                ErrorKind::ExpressionDomain,
                "the expression cannot be evaluated with these params: check its arguments"
                    .to_string(),
            ),
        };
        GraphError::new(kind, format!("expression `{e}`: {err}"))
            .at(span, err.to_string())
            .help(help)
    }

    pub(super) fn eval3(&self, v: &Vec3Expr, locals: Option<Locals>) -> Result<[f64; 3]> {
        Ok([
            self.eval(&v[0], locals)?,
            self.eval(&v[1], locals)?,
            self.eval(&v[2], locals)?,
        ])
    }
}

pub(super) fn with_span(mut e: Expr, span: Span) -> Expr {
    e.span = span;
    e
}

pub(super) fn map_spans(e: &mut Expr, offsets: &StringOffsets) {
    use crate::expr::ExprKind;
    e.span = offsets.span(e.span.clone());
    match &mut e.kind {
        ExprKind::Number(_) | ExprKind::Pi | ExprKind::Var(_) => {}
        ExprKind::Deg(a) | ExprKind::Neg(a) => map_spans(Arc::make_mut(a), offsets),
        ExprKind::Binary { lhs, rhs, .. } => {
            map_spans(Arc::make_mut(lhs), offsets);
            map_spans(Arc::make_mut(rhs), offsets);
        }
        ExprKind::Call { args, .. } => args.iter_mut().for_each(|a| map_spans(a, offsets)),
    }
}

/// Where in the file each byte of a TOML string's value is written. An expression's spans are
/// offsets into the value; the file has quotes around it and may spell characters as escapes
/// (`"\t"`, `"\u00e9"`) or continue lines with a backslash, so a constant shift would
/// underline the wrong text, or cut a character in two.
pub(super) struct StringOffsets {
    /// For each byte offset of the value (and its end), the file offset of the character.
    file: Vec<usize>,
    /// The whole string token, for values this does not decode exactly.
    token: Span,
}

impl StringOffsets {
    /// `token` is the string as written at file offset `start`, `value` what it means.
    pub(super) fn new(token: &str, value: &str, start: usize) -> Self {
        let file = decode_offsets(token, value)
            .map(|rel| rel.into_iter().map(|o| start + o).collect())
            .unwrap_or_default();
        StringOffsets {
            file,
            token: start..start + token.len(),
        }
    }

    /// The file span of a span of the value. A value this cannot map character by character
    /// (a spelling of TOML it does not know) gets the whole string underlined: coarse, but
    /// inside the file and on character boundaries.
    pub(super) fn span(&self, s: Span) -> Span {
        match (self.file.get(s.start), self.file.get(s.end)) {
            (Some(&a), Some(&b)) => a..b.max(a),
            _ => self.token.clone(),
        }
    }
}

/// Decodes a TOML string token (basic, literal, and their multi-line forms) recording, for each
/// byte of the result, the offset in `token` of the character it comes from; `None` unless the
/// result is exactly `value` (what the TOML parser read), so a mistake here cannot misplace a
/// span, only coarsen it.
fn decode_offsets(token: &str, value: &str) -> Option<Vec<usize>> {
    let (delim, basic) = if token.starts_with("\"\"\"") {
        (3, true)
    } else if token.starts_with("'''") {
        (3, false)
    } else if token.starts_with('"') {
        (1, true)
    } else if token.starts_with('\'') {
        (1, false)
    } else {
        return None;
    };
    let end = token.len().checked_sub(delim)?;
    let mut i = delim;
    // A newline right after the opening delimiter of a multi-line string is not part of it.
    if delim == 3 {
        if token[i..].starts_with("\r\n") {
            i += 2;
        } else if token[i..].starts_with('\n') {
            i += 1;
        }
    }
    let mut decoded = String::with_capacity(value.len());
    let mut offsets = Vec::with_capacity(value.len() + 1);
    while i < end {
        let c = token.get(i..)?.chars().next()?;
        if !(basic && c == '\\') {
            offsets.extend(i..i + c.len_utf8());
            decoded.push(c);
            i += c.len_utf8();
            continue;
        }
        let rest = token.get(i + 1..end)?;
        let hex = |n: usize| -> Option<char> {
            let digits = rest.get(1..1 + n)?;
            char::from_u32(u32::from_str_radix(digits, 16).ok()?)
        };
        let (c, len) = match rest.chars().next()? {
            'b' => ('\u{8}', 2),
            't' => ('\t', 2),
            'n' => ('\n', 2),
            'f' => ('\u{c}', 2),
            'r' => ('\r', 2),
            'e' => ('\u{1b}', 2),
            '"' => ('"', 2),
            '\\' => ('\\', 2),
            'x' => (hex(2)?, 4),
            'u' => (hex(4)?, 6),
            'U' => (hex(8)?, 10),
            // A line-ending backslash: it and all whitespace and newlines after it vanish.
            ' ' | '\t' | '\r' | '\n' if delim == 3 => {
                let kept = rest.trim_start_matches([' ', '\t', '\r', '\n']).len();
                i += 1 + rest.len() - kept;
                continue;
            }
            _ => return None,
        };
        offsets.extend(std::iter::repeat_n(i, c.len_utf8()));
        decoded.push(c);
        i += len;
    }
    offsets.push(i);
    (decoded == value).then_some(offsets)
}
