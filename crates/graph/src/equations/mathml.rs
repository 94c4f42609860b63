//! The loop-closure equations in MathML (presentation MathML Core: no `mfenced`, no scripts), for
//! HTML reports, and the escaping of user text for MathML, HTML and SVG.

use super::*;

/// Escape user text (ids, names) for MathML/HTML/SVG element content or attribute values:
/// `& < > " '` become references, and control characters other than tab, line feed and
/// carriage return — which XML 1.0 forbids even as references, so that one of them makes a
/// standalone SVG file unreadable — become U+FFFD (see [`replace_controls`]).
pub fn mathml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in replace_controls(s).chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(c),
        }
    }
    out
}

/// `s` with every control character but tab, line feed and carriage return replaced by the
/// replacement character U+FFFD: what XML (SVG, MathML) and HTML text may hold. For text that
/// another writer escapes (plotters' SVG backend, tera's templates).
pub fn replace_controls(s: &str) -> std::borrow::Cow<'_, str> {
    let bad = |c: char| c.is_control() && !matches!(c, '\t' | '\n' | '\r');
    if s.chars().any(bad) {
        std::borrow::Cow::Owned(
            s.chars()
                .map(|c| if bad(c) { '\u{FFFD}' } else { c })
                .collect(),
        )
    } else {
        std::borrow::Cow::Borrowed(s)
    }
}

/// A freedom label as a MathML subscript: `<mtext>O2</mtext>`.
fn mathml_label(label: &str) -> String {
    format!("<mtext>{}</mtext>", mathml_escape(label))
}

/// One freedom's screw written out in MathML: `$_label = (ω; v)`, with the definitions of
/// the unit axes it uses.
#[derive(Debug, Clone, PartialEq)]
pub struct ScrewMathml {
    /// The freedom label (`O2`, `S.2`).
    pub label: String,
    /// The joint's index in [`Mechanism::joints`].
    pub joint: JointId,
    /// A `<math>` element: `$_label = (ω_x, ω_y, ω_z; v_x, v_y, v_z)`.
    pub screw: String,
    /// `<math>` elements defining the unit axes the screw is written with (symbolic axes only;
    /// listed with the joint's first freedom).
    pub unit_axes: Vec<String>,
}

impl LoopClosure<'_> {
    fn mathml_sum(&self, terms: &[LoopTerm]) -> String {
        if terms.is_empty() {
            return "<mn>0</mn>".to_string();
        }
        let mut out = String::new();
        for (i, t) in terms.iter().enumerate() {
            let labels = freedom_labels(self.mechanism, t.joint);
            let mut body = labels
                .iter()
                .map(|l| {
                    let l = mathml_label(l);
                    format!(
                        "<msub><mi>ω</mi>{l}</msub><mo>&#x2062;</mo>\
                         <msub><mi mathvariant=\"normal\">$</mi>{l}</msub>"
                    )
                })
                .collect::<Vec<_>>()
                .join("<mo>+</mo>");
            if labels.len() > 1 {
                body = format!("<mrow><mo>(</mo>{body}<mo>)</mo></mrow>");
            }
            match (i == 0, t.sign > 0) {
                (true, true) => out.push_str(&body),
                (true, false) => out.push_str(&format!("<mo>−</mo>{body}")),
                (false, true) => out.push_str(&format!("<mo>+</mo>{body}")),
                (false, false) => out.push_str(&format!("<mo>−</mo>{body}")),
            }
        }
        format!("<mrow>{out}</mrow>")
    }

    /// Loop `index` (0-based) as `Σ ±ω_i $_i = 0`: a `<math display="block">` element.
    pub fn loop_sum_mathml(&self, index: usize) -> String {
        let l = &self.topology.loops[index];
        format!(
            "<math display=\"block\"><mrow>{}<mo>=</mo><mn>0</mn></mrow></math>",
            self.mathml_sum(&l.terms)
        )
    }

    /// Loop `index` (0-based) in the two-branch form `first = second`: a `<math
    /// display="block">` element.
    pub fn loop_branches_mathml(&self, index: usize) -> String {
        let (left, right) = self.topology.loops[index].branches();
        format!(
            "<math display=\"block\"><mrow>{}<mo>=</mo>{}</mrow></math>",
            self.mathml_sum(&left),
            self.mathml_sum(&right)
        )
    }

    /// Every freedom's unit screw as MathML, in freedom order.
    pub fn screws_mathml(&self) -> Vec<ScrewMathml> {
        let m = self.mechanism;
        let mut out = Vec::with_capacity(m.freedoms());
        for j in m.joint_ids() {
            let named = joint_screws_named(m, j);
            // Unit-axis symbols print as `<mi>u_ID.x</mi>`; write them as u with a subscript.
            let pretty = |s: String| -> String {
                let mut s = s;
                for (name, _) in &named.unit_axes {
                    let sub = name.strip_prefix("u_").unwrap_or(name);
                    for c in ["x", "y", "z"] {
                        // As the expression printer writes the symbol.
                        let raw = format!("<mi>{}.{c}</mi>", mathml_escape(name));
                        let nice = format!(
                            "<msub><mi>u</mi><mrow>{}<mo>,</mo><mi>{c}</mi></mrow></msub>",
                            mathml_label(sub)
                        );
                        s = s.replace(&raw, &nice);
                    }
                }
                s
            };
            let axes: Vec<String> = named
                .unit_axes
                .iter()
                .map(|(name, a)| {
                    let sub = name.strip_prefix("u_").unwrap_or(name);
                    let c: Vec<String> = a.iter().map(|e| e.to_mathml()).collect();
                    let v = format!(
                        "<mrow><mo>(</mo>{}<mo>,</mo>{}<mo>,</mo>{}<mo>)</mo></mrow>",
                        c[0], c[1], c[2]
                    );
                    format!(
                        "<math display=\"block\"><mrow><msub><mi>u</mi>{}</msub><mo>=</mo>\
                         <mfrac>{v}<mrow><mo>‖</mo>{v}<mo>‖</mo></mrow></mfrac></mrow></math>",
                        mathml_label(sub)
                    )
                })
                .collect();
            for (f, (label, s)) in freedom_labels(m, j)
                .into_iter()
                .zip(&named.screws)
                .enumerate()
            {
                let c: Vec<String> = s.iter().map(|e| pretty(e.to_mathml())).collect();
                let screw = format!(
                    "<math display=\"block\"><mrow><msub><mi mathvariant=\"normal\">$</mi>{}</msub>\
                     <mo>=</mo><mrow><mo>(</mo>{}<mo>,</mo>{}<mo>,</mo>{}<mo>;</mo>{}<mo>,</mo>{}\
                     <mo>,</mo>{}<mo>)</mo></mrow></mrow></math>",
                    mathml_label(&label),
                    c[0],
                    c[1],
                    c[2],
                    c[3],
                    c[4],
                    c[5]
                );
                out.push(ScrewMathml {
                    label,
                    joint: j,
                    screw,
                    unit_axes: if f == 0 { axes.clone() } else { Vec::new() },
                });
            }
        }
        out
    }

    /// All loops in the two-branch form, then every screw, as one `<math display="block">`
    /// element holding an `<mtable>` (the MathML counterpart of [`LoopClosure::to_latex`]).
    pub fn to_mathml(&self) -> String {
        let inner = |math: &str| -> String {
            math.trim_start_matches("<math display=\"block\">")
                .trim_end_matches("</math>")
                .to_string()
        };
        let mut rows = String::new();
        for i in 0..self.topology.loops.len() {
            rows.push_str(&format!(
                "<mtr><mtd><mtext>Loop {}:</mtext></mtd><mtd>{}</mtd></mtr>",
                i + 1,
                inner(&self.loop_branches_mathml(i))
            ));
        }
        for s in self.screws_mathml() {
            rows.push_str(&format!(
                "<mtr><mtd></mtd><mtd>{}</mtd></mtr>",
                inner(&s.screw)
            ));
            for a in &s.unit_axes {
                rows.push_str(&format!(
                    "<mtr><mtd><mtext>where</mtext></mtd><mtd>{}</mtd></mtr>",
                    inner(a)
                ));
            }
        }
        format!("<math display=\"block\"><mtable columnalign=\"right left\">{rows}</mtable></math>")
    }
}
