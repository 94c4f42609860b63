//! Printing as source text, LaTeX and presentation MathML.
//!
//! Parentheses follow precedence and associativity: a left-associative operator's right
//! operand of equal precedence is parenthesised (`a - (b - c)`, `a + (b + c)`), so the text
//! re-parses to the same tree and so the same floating-point value. A negation (or negative
//! literal) is parenthesised as a right operand (`x * (-y)`) for readability.

use std::fmt::Write;

use super::{BinOp, Expr, ExprKind, Func};

const SUM: u8 = 1;
const PRODUCT: u8 = 2;
const NEG: u8 = 3;
const POWER: u8 = 4;
const POSTFIX: u8 = 5;
const ATOM: u8 = 6;

/// Source text, or two-dimensional layout (LaTeX, MathML), where a fraction is an atom.
#[derive(Clone, Copy, PartialEq)]
enum Style {
    Text,
    TwoD,
}

fn prec(e: &Expr, style: Style) -> u8 {
    match &e.kind {
        ExprKind::Number(x) if x.is_sign_negative() => NEG,
        // `1.5 \times 10^{7}` is a product.
        ExprKind::Number(x) if style == Style::TwoD && number_text(*x).contains('e') => PRODUCT,
        ExprKind::Number(_) | ExprKind::Pi | ExprKind::Var(_) | ExprKind::Call { .. } => ATOM,
        ExprKind::Deg(_) => POSTFIX,
        ExprKind::Neg(_) => NEG,
        ExprKind::Binary { op, .. } => match op {
            BinOp::Add | BinOp::Sub => SUM,
            BinOp::Mul => PRODUCT,
            BinOp::Div if style == Style::TwoD => ATOM,
            BinOp::Div => PRODUCT,
            BinOp::Pow => POWER,
        },
    }
}

fn is_div(e: &Expr) -> bool {
    matches!(e.kind, ExprKind::Binary { op: BinOp::Div, .. })
}

fn parens_lhs(op: BinOp, child: &Expr, style: Style) -> bool {
    let p = prec(child, style);
    match op {
        BinOp::Add | BinOp::Sub => p < SUM,
        BinOp::Mul => p < PRODUCT,
        BinOp::Div => style == Style::Text && p < PRODUCT,
        // A fraction as a base reads badly without parentheses.
        BinOp::Pow => p <= POSTFIX || (style == Style::TwoD && is_div(child)),
    }
}

fn parens_rhs(op: BinOp, child: &Expr, style: Style) -> bool {
    let p = prec(child, style);
    match op {
        BinOp::Add | BinOp::Sub => p <= SUM || p == NEG,
        BinOp::Mul => p <= PRODUCT || p == NEG,
        BinOp::Div => style == Style::Text && (p <= PRODUCT || p == NEG),
        BinOp::Pow => style == Style::Text && (p < POWER || p == POSTFIX),
    }
}

fn parens_neg(child: &Expr, style: Style) -> bool {
    prec(child, style) <= NEG
}

fn parens_deg(child: &Expr, style: Style) -> bool {
    prec(child, style) < ATOM
}

/// The shortest text that parses back to `x`: `3`, `0.25`, `1e-7`, `6.02e23`.
fn number_text(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 || !x.is_finite() || (1e-5..1e16).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

// ---------------------------------------------------------------------------------------------
// Text

pub(super) fn text(e: &Expr) -> String {
    let mut out = String::new();
    text_into(e, &mut out);
    out
}

fn text_wrapped(e: &Expr, parens: bool, out: &mut String) {
    if parens {
        out.push('(');
        text_into(e, out);
        out.push(')');
    } else {
        text_into(e, out);
    }
}

fn text_into(e: &Expr, out: &mut String) {
    let s = Style::Text;
    match &e.kind {
        ExprKind::Number(x) => out.push_str(&number_text(*x)),
        ExprKind::Pi => out.push_str("pi"),
        ExprKind::Var(name) => out.push_str(name),
        ExprKind::Deg(x) => {
            text_wrapped(x, parens_deg(x, s), out);
            out.push_str(" deg");
        }
        ExprKind::Neg(x) => {
            out.push('-');
            text_wrapped(x, parens_neg(x, s), out);
        }
        ExprKind::Binary { op, lhs, rhs } => {
            text_wrapped(lhs, parens_lhs(*op, lhs, s), out);
            match op {
                BinOp::Pow => out.push('^'),
                _ => {
                    out.push(' ');
                    out.push_str(op.symbol());
                    out.push(' ');
                }
            }
            text_wrapped(rhs, parens_rhs(*op, rhs, s), out);
        }
        ExprKind::Call { func, args } => {
            out.push_str(func.name());
            out.push('(');
            for (i, a) in args.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                text_into(a, out);
            }
            out.push(')');
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Identifiers

/// Greek letter names and their characters.
const GREEK: [(&str, char); 37] = [
    ("alpha", 'α'),
    ("beta", 'β'),
    ("gamma", 'γ'),
    ("delta", 'δ'),
    ("epsilon", 'ϵ'),
    ("varepsilon", 'ε'),
    ("zeta", 'ζ'),
    ("eta", 'η'),
    ("theta", 'θ'),
    ("vartheta", 'ϑ'),
    ("iota", 'ι'),
    ("kappa", 'κ'),
    ("lambda", 'λ'),
    ("mu", 'μ'),
    ("nu", 'ν'),
    ("xi", 'ξ'),
    ("pi", 'π'),
    ("rho", 'ρ'),
    ("sigma", 'σ'),
    ("tau", 'τ'),
    ("upsilon", 'υ'),
    ("phi", 'ϕ'),
    ("varphi", 'φ'),
    ("chi", 'χ'),
    ("psi", 'ψ'),
    ("omega", 'ω'),
    ("Gamma", 'Γ'),
    ("Delta", 'Δ'),
    ("Theta", 'Θ'),
    ("Lambda", 'Λ'),
    ("Xi", 'Ξ'),
    ("Pi", 'Π'),
    ("Sigma", 'Σ'),
    ("Upsilon", 'Υ'),
    ("Phi", 'Φ'),
    ("Psi", 'Ψ'),
    ("Omega", 'Ω'),
];

fn greek(name: &str) -> Option<char> {
    GREEK.iter().find(|(n, _)| *n == name).map(|&(_, c)| c)
}

fn is_letter(s: &str) -> bool {
    s.len() == 1 && s.bytes().all(|b| b.is_ascii_alphabetic())
}

fn is_digits(s: &str) -> bool {
    !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit())
}

/// Splits a name into base and subscript: `L1` → (`L`, `1`), `theta12` → (`theta`, `12`),
/// `x_max` → (`x`, `max`), `theta_k` → (`theta`, `k`). Names like `half_w`, whose base is
/// neither one letter nor a Greek letter, are not split.
fn split_ident(name: &str) -> (&str, Option<&str>) {
    let base = name.trim_end_matches(|c: char| c.is_ascii_digit());
    if !base.is_empty() && base.len() < name.len() && base.bytes().all(|b| b.is_ascii_alphabetic())
    {
        return (base, Some(&name[base.len()..]));
    }
    if let Some((base, sub)) = name.split_once('_')
        && (is_letter(base) || greek(base).is_some())
        && !sub.is_empty()
        && sub.bytes().all(|b| b.is_ascii_alphanumeric())
    {
        return (base, Some(sub));
    }
    (name, None)
}

fn latex_name(s: &str) -> String {
    if is_letter(s) || is_digits(s) {
        s.to_owned()
    } else if greek(s).is_some() {
        format!("\\{s}")
    } else {
        // Parsed names are letters, digits and `_`; internal symbols (the unit axis `u_ID.x` of
        // a joint) carry a joint id, which may hold anything.
        format!("\\mathit{{{}}}", crate::equations::latex_escape(s))
    }
}

fn latex_ident(name: &str) -> String {
    match split_ident(name) {
        (base, Some(sub)) => format!("{}_{{{}}}", latex_name(base), latex_name(sub)),
        (base, None) => latex_name(base),
    }
}

fn escape(s: &str) -> String {
    crate::equations::mathml_escape(s)
}

fn mathml_name(s: &str) -> String {
    if is_digits(s) {
        format!("<mn>{s}</mn>")
    } else if let Some(c) = greek(s) {
        format!("<mi>{c}</mi>")
    } else {
        format!("<mi>{}</mi>", escape(s))
    }
}

fn mathml_ident(name: &str) -> String {
    match split_ident(name) {
        (base, Some(sub)) => format!("<msub>{}{}</msub>", mathml_name(base), mathml_name(sub)),
        (base, None) => mathml_name(base),
    }
}

// ---------------------------------------------------------------------------------------------
// LaTeX

pub(super) fn latex(e: &Expr) -> String {
    let mut out = String::new();
    latex_into(e, &mut out);
    out
}

fn latex_number(x: f64) -> String {
    if x.is_nan() {
        return "\\mathrm{NaN}".to_owned();
    }
    if x.is_infinite() {
        return if x > 0.0 { "\\infty" } else { "-\\infty" }.to_owned();
    }
    let s = number_text(x);
    match s.split_once('e') {
        Some(("1", exp)) => format!("10^{{{exp}}}"),
        Some(("-1", exp)) => format!("-10^{{{exp}}}"),
        Some((m, exp)) => format!("{m} \\times 10^{{{exp}}}"),
        None => s,
    }
}

fn latex_wrapped(e: &Expr, parens: bool, out: &mut String) {
    if parens {
        out.push_str("\\left(");
        latex_into(e, out);
        out.push_str("\\right)");
    } else {
        latex_into(e, out);
    }
}

fn latex_into(e: &Expr, out: &mut String) {
    let s = Style::TwoD;
    match &e.kind {
        ExprKind::Number(x) => out.push_str(&latex_number(*x)),
        ExprKind::Pi => out.push_str("\\pi"),
        ExprKind::Var(name) => out.push_str(&latex_ident(name)),
        ExprKind::Deg(x) => {
            latex_wrapped(x, parens_deg(x, s), out);
            out.push_str("^{\\circ}");
        }
        ExprKind::Neg(x) => {
            out.push('-');
            latex_wrapped(x, parens_neg(x, s), out);
        }
        ExprKind::Binary {
            op: BinOp::Div,
            lhs,
            rhs,
        } => {
            out.push_str("\\frac{");
            latex_into(lhs, out);
            out.push_str("}{");
            latex_into(rhs, out);
            out.push('}');
        }
        ExprKind::Binary {
            op: BinOp::Pow,
            lhs,
            rhs,
        } => {
            latex_wrapped(lhs, parens_lhs(BinOp::Pow, lhs, s), out);
            out.push_str("^{");
            latex_into(rhs, out);
            out.push('}');
        }
        ExprKind::Binary { op, lhs, rhs } => {
            latex_wrapped(lhs, parens_lhs(*op, lhs, s), out);
            out.push_str(match op {
                BinOp::Add => " + ",
                BinOp::Sub => " - ",
                _ => " \\cdot ",
            });
            latex_wrapped(rhs, parens_rhs(*op, rhs, s), out);
        }
        ExprKind::Call { func, args } => {
            let (open, close) = match func {
                Func::Sqrt => ("\\sqrt{", "}"),
                Func::Abs => ("\\left|", "\\right|"),
                _ => ("\\left(", "\\right)"),
            };
            out.push_str(match func {
                Func::Sin => "\\sin",
                Func::Cos => "\\cos",
                Func::Tan => "\\tan",
                Func::Asin => "\\arcsin",
                Func::Acos => "\\arccos",
                Func::Atan => "\\arctan",
                Func::Atan2 => "\\operatorname{atan2}",
                Func::Sqrt | Func::Abs => "",
            });
            out.push_str(open);
            for (i, a) in args.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                latex_into(a, out);
            }
            out.push_str(close);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// MathML

pub(super) fn mathml(e: &Expr) -> String {
    let mut out = String::new();
    mathml_into(e, &mut out);
    out
}

fn mathml_number(x: f64, out: &mut String) {
    if x.is_sign_negative() && !x.is_nan() {
        out.push_str("<mrow><mo>−</mo>");
        mathml_number(-x, out);
        out.push_str("</mrow>");
        return;
    }
    if x.is_infinite() {
        out.push_str("<mi>∞</mi>");
        return;
    }
    let s = number_text(x);
    match s.split_once('e') {
        Some((m, exp)) => {
            out.push_str("<mrow>");
            if m != "1" {
                let _ = write!(out, "<mn>{m}</mn><mo>×</mo>");
            }
            out.push_str("<msup><mn>10</mn>");
            match exp.strip_prefix('-') {
                Some(e) => {
                    let _ = write!(out, "<mrow><mo>−</mo><mn>{e}</mn></mrow>");
                }
                None => {
                    let _ = write!(out, "<mn>{exp}</mn>");
                }
            }
            out.push_str("</msup></mrow>");
        }
        None => {
            let _ = write!(out, "<mn>{}</mn>", escape(&s));
        }
    }
}

fn mathml_wrapped(e: &Expr, parens: bool, out: &mut String) {
    if parens {
        out.push_str("<mrow><mo>(</mo>");
        mathml_into(e, out);
        out.push_str("<mo>)</mo></mrow>");
    } else {
        mathml_into(e, out);
    }
}

fn mathml_into(e: &Expr, out: &mut String) {
    let s = Style::TwoD;
    match &e.kind {
        ExprKind::Number(x) => mathml_number(*x, out),
        ExprKind::Pi => out.push_str("<mi>π</mi>"),
        ExprKind::Var(name) => out.push_str(&mathml_ident(name)),
        ExprKind::Deg(x) => {
            out.push_str("<mrow>");
            mathml_wrapped(x, parens_deg(x, s), out);
            out.push_str("<mo>°</mo></mrow>");
        }
        ExprKind::Neg(x) => {
            out.push_str("<mrow><mo>−</mo>");
            mathml_wrapped(x, parens_neg(x, s), out);
            out.push_str("</mrow>");
        }
        ExprKind::Binary {
            op: BinOp::Div,
            lhs,
            rhs,
        } => {
            out.push_str("<mfrac>");
            mathml_into(lhs, out);
            mathml_into(rhs, out);
            out.push_str("</mfrac>");
        }
        ExprKind::Binary {
            op: BinOp::Pow,
            lhs,
            rhs,
        } => {
            out.push_str("<msup>");
            mathml_wrapped(lhs, parens_lhs(BinOp::Pow, lhs, s), out);
            mathml_into(rhs, out);
            out.push_str("</msup>");
        }
        ExprKind::Binary { op, lhs, rhs } => {
            out.push_str("<mrow>");
            mathml_wrapped(lhs, parens_lhs(*op, lhs, s), out);
            out.push_str(match op {
                BinOp::Add => "<mo>+</mo>",
                BinOp::Sub => "<mo>−</mo>",
                _ => "<mo>⋅</mo>",
            });
            mathml_wrapped(rhs, parens_rhs(*op, rhs, s), out);
            out.push_str("</mrow>");
        }
        ExprKind::Call {
            func: Func::Sqrt,
            args,
        } => {
            out.push_str("<msqrt>");
            args.iter().for_each(|a| mathml_into(a, out));
            out.push_str("</msqrt>");
        }
        ExprKind::Call {
            func: Func::Abs,
            args,
        } => {
            out.push_str("<mrow><mo>|</mo>");
            args.iter().for_each(|a| mathml_into(a, out));
            out.push_str("<mo>|</mo></mrow>");
        }
        ExprKind::Call { func, args } => {
            let _ = write!(
                out,
                "<mrow><mi>{}</mi><mo>&#x2061;</mo><mrow><mo>(</mo>",
                func.name()
            );
            for (i, a) in args.iter().enumerate() {
                if i > 0 {
                    out.push_str("<mo>,</mo>");
                }
                mathml_into(a, out);
            }
            out.push_str("<mo>)</mo></mrow></mrow>");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::parse;
    use super::*;

    fn t(src: &str) -> String {
        parse(src).unwrap().to_text()
    }
    fn l(src: &str) -> String {
        parse(src).unwrap().to_latex()
    }
    fn m(src: &str) -> String {
        parse(src).unwrap().to_mathml()
    }

    #[test]
    fn text_minimal_parentheses() {
        for (src, want) in [
            ("((a)) + ((b))", "a + b"),
            ("(a + b) + c", "a + b + c"),
            ("a + (b + c)", "a + (b + c)"),
            ("a - (b - c)", "a - (b - c)"),
            ("a - (b + c)", "a - (b + c)"),
            ("(a * b) + c", "a * b + c"),
            ("a * (b + c)", "a * (b + c)"),
            ("a / (b * c)", "a / (b * c)"),
            ("(a / b) * c", "a / b * c"),
            ("2^3^2", "2^3^2"),
            ("(2^3)^2", "(2^3)^2"),
            ("-2^2", "-2^2"),
            ("(-2)^2", "(-2)^2"),
            ("2^-1", "2^(-1)"),
            ("2^(a*b)", "2^(a * b)"),
            ("-(a*b)", "-(a * b)"),
            ("-a * b", "-a * b"),
            ("a * -b", "a * (-b)"),
            ("a - -b", "a - (-b)"),
            ("--a", "-(-a)"),
            ("80deg", "80 deg"),
            ("(a+b)  deg", "(a + b) deg"),
            ("-12.54 deg", "-12.54 deg"),
            ("360 deg/N", "360 deg / N"),
            ("(2 deg)^2", "(2 deg)^2"),
            ("2^(3 deg)", "2^(3 deg)"),
            ("atan2( y,x )", "atan2(y, x)"),
            ("sin(x)^2", "sin(x)^2"),
            ("2.50", "2.5"),
            ("3.", "3"),
            ("1e-3", "0.001"),
            ("6.02E23", "6.02e23"),
            ("1e-7", "1e-7"),
            ("PI * pi", "PI * pi"),
        ] {
            assert_eq!(t(src), want, "{src}");
        }
        // Negative literals from simplification.
        let n3 = Expr::number(-3.0);
        assert_eq!(n3.to_text(), "-3");
        assert_eq!(Expr::pow(n3.clone(), Expr::var("x")).to_text(), "(-3)^x");
        assert_eq!(Expr::deg(n3.clone()).to_text(), "(-3) deg");
        assert_eq!(Expr::mul(Expr::var("x"), n3.clone()).to_text(), "x * (-3)");
        assert_eq!(
            Expr::new(ExprKind::Neg(std::sync::Arc::new(n3)), 0..0).to_text(),
            "-(-3)"
        );
        assert_eq!(format!("{}", parse("a+b").unwrap()), "a + b");
    }

    #[test]
    fn latex() {
        for (src, want) in [
            ("sin(x)", "\\sin\\left(x\\right)"),
            ("a / b", "\\frac{a}{b}"),
            ("pi", "\\pi"),
            ("sqrt(x)", "\\sqrt{x}"),
            ("x^2", "x^{2}"),
            ("a * b", "a \\cdot b"),
            ("80 deg", "80^{\\circ}"),
            ("L1", "L_{1}"),
            ("theta", "\\theta"),
            ("theta12 + Omega", "\\theta_{12} + \\Omega"),
            ("half_w", "\\mathit{half\\_w}"),
            ("x_max", "x_{\\mathit{max}}"),
            ("phi_k", "\\phi_{k}"),
            ("len", "\\mathit{len}"),
            ("abs(x)", "\\left|x\\right|"),
            ("atan2(y, x)", "\\operatorname{atan2}\\left(y, x\\right)"),
            (
                "asin(x) + acos(x) + atan(x)",
                "\\arcsin\\left(x\\right) + \\arccos\\left(x\\right) + \\arctan\\left(x\\right)",
            ),
            ("(a + b) * c", "\\left(a + b\\right) \\cdot c"),
            ("(a + b) / c", "\\frac{a + b}{c}"),
            ("(a / b)^2", "\\left(\\frac{a}{b}\\right)^{2}"),
            ("(2 deg)^2", "\\left(2^{\\circ}\\right)^{2}"),
            ("(a + b) deg", "\\left(a + b\\right)^{\\circ}"),
            ("-x^2", "-x^{2}"),
            ("(-x)^2", "\\left(-x\\right)^{2}"),
            ("2^(a+b)", "2^{a + b}"),
            ("1.5e-7 * x", "1.5 \\times 10^{-7} \\cdot x"),
            ("x * 1e20", "x \\cdot \\left(10^{20}\\right)"),
        ] {
            assert_eq!(l(src), want, "{src}");
        }
    }

    #[test]
    fn mathml() {
        assert_eq!(m("x"), "<mi>x</mi>");
        assert_eq!(m("2.5"), "<mn>2.5</mn>");
        assert_eq!(m("pi"), "<mi>π</mi>");
        assert_eq!(m("theta"), "<mi>θ</mi>");
        assert_eq!(m("L1"), "<msub><mi>L</mi><mn>1</mn></msub>");
        assert_eq!(m("a + b"), "<mrow><mi>a</mi><mo>+</mo><mi>b</mi></mrow>");
        assert_eq!(m("a / b"), "<mfrac><mi>a</mi><mi>b</mi></mfrac>");
        assert_eq!(m("sqrt(x)"), "<msqrt><mi>x</mi></msqrt>");
        assert_eq!(m("x^2"), "<msup><mi>x</mi><mn>2</mn></msup>");
        assert_eq!(
            m("(a + b)^2"),
            "<msup><mrow><mo>(</mo><mrow><mi>a</mi><mo>+</mo><mi>b</mi></mrow><mo>)</mo></mrow>\
             <mn>2</mn></msup>"
        );
        assert_eq!(m("-x"), "<mrow><mo>−</mo><mi>x</mi></mrow>");
        assert_eq!(m("80 deg"), "<mrow><mn>80</mn><mo>°</mo></mrow>");
        assert_eq!(
            m("sin(x)"),
            "<mrow><mi>sin</mi><mo>&#x2061;</mo><mrow><mo>(</mo><mi>x</mi><mo>)</mo></mrow></mrow>"
        );
        assert_eq!(
            m("atan2(y, x)"),
            "<mrow><mi>atan2</mi><mo>&#x2061;</mo><mrow><mo>(</mo><mi>y</mi><mo>,</mo><mi>x</mi>\
             <mo>)</mo></mrow></mrow>"
        );
        assert_eq!(
            m("1e-7"),
            "<mrow><msup><mn>10</mn><mrow><mo>−</mo><mn>7</mn></mrow></msup></mrow>"
        );
        assert_eq!(escape("a<b&c>"), "a&lt;b&amp;c&gt;");
        assert_eq!(Expr::var("a<b").to_mathml(), "<mi>a&lt;b</mi>");
        assert_eq!(
            Expr::var("u_A\"'\u{1}.x").to_mathml(),
            "<mi>u_A&quot;&#39;\u{FFFD}.x</mi>"
        );
    }

    #[test]
    fn internal_symbols_with_joint_ids_are_escaped_in_latex() {
        // The unit axis of a joint whose id holds LaTeX's special characters.
        let s = Expr::var("u_A\\}{$%#_^~&.x").to_latex();
        assert_eq!(
            s,
            "\\mathit{u\\_A\\text{\\textbackslash}\\}\\{\\$\\%\\#\\_\\text{\\textasciicircum}\\text{\\textasciitilde}\\&.x}"
        );
    }

    #[test]
    fn mathml_is_balanced() {
        let src = "-(a*b)^2 / sqrt(abs(L1 - 3 deg)) + atan2(theta, -1.5e-9) * pi";
        let s = m(src);
        for tag in ["mrow", "mfrac", "msup", "msqrt", "msub", "mi", "mn", "mo"] {
            let open = s.matches(&format!("<{tag}>")).count();
            let close = s.matches(&format!("</{tag}>")).count();
            assert_eq!(open, close, "{tag} in {s}");
        }
    }
}
