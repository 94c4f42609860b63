//! Comparing committed output with fresh output: text exactly, numbers at a stated tolerance.
//!
//! Byte equality is too strict for numerical output that must be reproduced on another
//! machine: faer picks SIMD kernels at run time and libm differs between platforms, so the last
//! bits of a result move, and with them the last printed digits. Anything coarser than a stated
//! relative tolerance is a real change and must fail. So both texts are cut into the same
//! sequence of tokens — numbers and the text between them — the text must be identical, and each
//! pair of numbers must agree to [`Tolerance`].

/// When two numbers count as the same result.
#[derive(Debug, Clone, Copy)]
pub struct Tolerance {
    /// |a − b| ≤ rel · max(|a|, |b|).
    pub rel: f64,
    /// Numbers both at most this large in magnitude are roundoff measures (closure residuals,
    /// differences between identical units, their mean squares): on another machine they are
    /// other roundoff, so any two of them agree.
    pub noise: f64,
}

impl Tolerance {
    /// For the reports: 1e-12 relative (last-bit changes of f64 results, ~1e-16, pass by four
    /// orders; a change at 1e-9 fails by three); below 1e-10 in SI units every number the TSDAM
    /// report prints is a roundoff measure (residuals ~1e-14, adjacent-unit differences ~1e-12,
    /// their MSE ~1e-28) — no physical quantity of it is that small but an exact zero.
    pub const REPORT: Tolerance = Tolerance {
        rel: 1e-12,
        noise: 1e-10,
    };

    pub fn agree(&self, a: f64, b: f64) -> bool {
        let m = a.abs().max(b.abs());
        a == b || m <= self.noise || (a - b).abs() <= self.rel * m
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Token<'a> {
    Text(&'a str),
    Number(&'a str, f64),
}

/// Cut a text into numbers (`-1.5e-3`, `42`, `.5`) and the text between them. A `-` counts as
/// a sign only where it does not follow a letter, digit or `_` (so `x-1` stays text `x-` and
/// number `1` on both sides alike); an exponent only where digits follow it (`1em` is `1`, `em`).
fn tokens(s: &str) -> Vec<Token<'_>> {
    let b = s.as_bytes();
    let mut out = Vec::new();
    let (mut i, mut text_start) = (0, 0);
    while i < b.len() {
        let sign = (b[i] == b'-' || b[i] == b'+')
            && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_'));
        let j = if sign { i + 1 } else { i };
        let starts = j < b.len()
            && (b[j].is_ascii_digit()
                || (b[j] == b'.' && j + 1 < b.len() && b[j + 1].is_ascii_digit()));
        // A digit inside a word (`L1`, `x2`, `#1f77b4`) still starts a number: both sides cut
        // the word the same way, and the digits are compared as numbers.
        if !starts {
            i += 1;
            continue;
        }
        let mut k = j;
        while k < b.len() && b[k].is_ascii_digit() {
            k += 1;
        }
        if k < b.len() && b[k] == b'.' && k + 1 < b.len() && b[k + 1].is_ascii_digit() {
            k += 1;
            while k < b.len() && b[k].is_ascii_digit() {
                k += 1;
            }
        }
        if k < b.len() && (b[k] == b'e' || b[k] == b'E') {
            let mut e = k + 1;
            if e < b.len() && (b[e] == b'-' || b[e] == b'+') {
                e += 1;
            }
            if e < b.len() && b[e].is_ascii_digit() {
                while e < b.len() && b[e].is_ascii_digit() {
                    e += 1;
                }
                k = e;
            }
        }
        if text_start < i {
            out.push(Token::Text(&s[text_start..i]));
        }
        let lit = &s[i..k];
        out.push(Token::Number(lit, lit.parse().unwrap_or(f64::NAN)));
        i = k;
        text_start = k;
    }
    if text_start < b.len() {
        out.push(Token::Text(&s[text_start..]));
    }
    out
}

/// The first place where `fresh` differs from `committed`: its line (1-based, in `committed`),
/// both pieces, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct Mismatch {
    pub line: usize,
    pub committed: String,
    pub fresh: String,
    pub why: String,
}

impl std::fmt::Display for Mismatch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "line {}: committed `{}`, fresh `{}`: {}",
            self.line, self.committed, self.fresh, self.why
        )
    }
}

/// Compare two texts: identical apart from numbers that agree to `tol`.
pub fn compare(committed: &str, fresh: &str, tol: Tolerance) -> Result<usize, Mismatch> {
    let (a, b) = (tokens(committed), tokens(fresh));
    let mut line = 1;
    let mut numbers = 0;
    for (x, y) in a.iter().zip(&b) {
        let mismatch = |why: String| {
            let show = |t: &Token| match t {
                Token::Text(s) | Token::Number(s, _) => s.chars().take(80).collect(),
            };
            Mismatch {
                line,
                committed: show(x),
                fresh: show(y),
                why,
            }
        };
        match (x, y) {
            (Token::Text(s), Token::Text(t)) if s == t => line += s.matches('\n').count(),
            (Token::Number(_, u), Token::Number(_, v)) => {
                if !tol.agree(*u, *v) {
                    return Err(mismatch(format!(
                        "relative difference {:.1e} exceeds {:.0e}",
                        (u - v).abs() / u.abs().max(v.abs()),
                        tol.rel
                    )));
                }
                numbers += 1;
            }
            _ => return Err(mismatch("the text differs".into())),
        }
    }
    if a.len() != b.len() {
        return Err(Mismatch {
            line,
            committed: format!("{} tokens", a.len()),
            fresh: format!("{} tokens", b.len()),
            why: "one text ends early".into(),
        });
    }
    Ok(numbers)
}
