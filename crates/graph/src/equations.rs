//! Symbolic loop-closure equations: per loop of the cycle basis, the signed sum of joint twists
//! `Σ ±ω_i $_i = 0` (the paper's two-branch form `… = …` too), with every joint's screw
//! coordinates as expressions of the params — numbers where the geometry is numeric.
//!
//! Rendered as text, LaTeX and JSON here; numerical use of the same loops is in the
//! kinematics crate.

use crate::expr::{Expr, Func};
use crate::ids::JointId;
use crate::model::{JointKind, Mechanism, Vec3Expr};
use crate::topology::{LoopTerm, Topology};
use serde::Serialize;
use serde_json::Value;

mod mathml;
pub use mathml::*;

/// One freedom's unit screw `$ = (ω; v)` as six expressions.
pub type ScrewExpr = [Expr; 6];

/// `v / |v|`, numerically when `v` is a constant, symbolically otherwise.
pub fn normalize(v: &Vec3Expr) -> Vec3Expr {
    if let (Some(x), Some(y), Some(z)) = (v[0].as_number(), v[1].as_number(), v[2].as_number()) {
        let n = (x * x + y * y + z * z).sqrt();
        if n > 0.0 && n.is_finite() {
            return [
                Expr::number(x / n),
                Expr::number(y / n),
                Expr::number(z / n),
            ];
        }
        return v.clone();
    }
    let sq = |e: &Expr| Expr::mul(e.clone(), e.clone());
    let n = Expr::call(
        Func::Sqrt,
        vec![Expr::add(Expr::add(sq(&v[0]), sq(&v[1])), sq(&v[2]))],
    );
    std::array::from_fn(|i| Expr::div(v[i].clone(), n.clone()))
}

fn cross(a: &Vec3Expr, b: &Vec3Expr) -> Vec3Expr {
    let m = |x: &Expr, y: &Expr| Expr::mul(x.clone(), y.clone());
    [
        Expr::sub(m(&a[1], &b[2]), m(&a[2], &b[1])),
        Expr::sub(m(&a[2], &b[0]), m(&a[0], &b[2])),
        Expr::sub(m(&a[0], &b[1]), m(&a[1], &b[0])),
    ]
}

/// A joint axis as it appears in screw coordinates: the numeric unit vector, or — when the axis
/// is an expression — the symbols `u.x, u.y, u.z` of a unit axis defined once beside the screw
/// (writing |a| into every coordinate would bury the geometry).
struct UnitAxis {
    coords: Vec3Expr,
    /// `(name, definition)` when symbolic.
    definition: Option<(String, Vec3Expr)>,
}

fn unit_axis(axis: &Vec3Expr, name: &str) -> UnitAxis {
    if axis.iter().all(|e| e.as_number().is_some()) {
        return UnitAxis {
            coords: normalize(axis),
            definition: None,
        };
    }
    UnitAxis {
        coords: [
            Expr::var(&format!("{name}.x")),
            Expr::var(&format!("{name}.y")),
            Expr::var(&format!("{name}.z")),
        ],
        definition: Some((name.to_string(), axis.clone())),
    }
}

fn revolute(p: &Vec3Expr, w: &Vec3Expr) -> ScrewExpr {
    let v = cross(p, w);
    [
        w[0].clone(),
        w[1].clone(),
        w[2].clone(),
        v[0].clone(),
        v[1].clone(),
        v[2].clone(),
    ]
}

fn prismatic(d: &Vec3Expr) -> ScrewExpr {
    let z = || Expr::number(0.0);
    [z(), z(), z(), d[0].clone(), d[1].clone(), d[2].clone()]
}

/// A joint's symbolic screws and the unit axes they are written with.
pub struct JointScrews {
    /// One screw per freedom, in the order of [`Mechanism::joint_twists`].
    pub screws: Vec<ScrewExpr>,
    /// `(name, axis as written)`: `name` = that axis normalised.
    pub unit_axes: Vec<(String, Vec3Expr)>,
}

/// The unit screws of a joint's freedoms, symbolically, in the order of
/// [`Mechanism::joint_twists`]; expression axes appear as named unit axes.
pub fn joint_screws_named(m: &Mechanism, joint: JointId) -> JointScrews {
    let j = &m.joints[joint];
    let default_axis = [Expr::number(0.0), Expr::number(0.0), Expr::number(1.0)];
    let mut unit_axes = Vec::new();
    let mut unit = |a: &Vec3Expr, name: &str| {
        let u = unit_axis(a, name);
        if let Some(d) = u.definition {
            unit_axes.push(d);
        }
        u.coords
    };
    let axis = j.axis.as_ref().unwrap_or(&default_axis);
    let name = format!("u_{}", j.id);
    let screws = match j.kind {
        JointKind::Revolute => vec![revolute(&j.at, &unit(axis, &name))],
        JointKind::Prismatic => vec![prismatic(&unit(axis, &name))],
        JointKind::Helical => {
            let w = unit(axis, &name);
            let mut s = revolute(&j.at, &w);
            let h = j.pitch.clone().unwrap_or_else(|| Expr::number(0.0));
            for i in 0..3 {
                s[3 + i] = Expr::add(s[3 + i].clone(), Expr::mul(h.clone(), s[i].clone()));
            }
            vec![s]
        }
        JointKind::Cylindrical => {
            let w = unit(axis, &name);
            vec![revolute(&j.at, &w), prismatic(&w)]
        }
        JointKind::Universal => match &j.axes {
            Some([a, b]) => {
                let (wa, wb) = (unit(a, &format!("{name}.1")), unit(b, &format!("{name}.2")));
                vec![revolute(&j.at, &wa), revolute(&j.at, &wb)]
            }
            None => Vec::new(),
        },
        // A weld contributes no screw: its bodies move as one.
        JointKind::Fixed => Vec::new(),
        JointKind::Spherical => (0..3)
            .map(|i| {
                let e: Vec3Expr =
                    std::array::from_fn(|k| Expr::number(if k == i { 1.0 } else { 0.0 }));
                revolute(&j.at, &e)
            })
            .collect(),
    };
    JointScrews { screws, unit_axes }
}

/// The unit screws of a joint's freedoms, fully expanded in the params (unit axes written out).
pub fn joint_screws(m: &Mechanism, joint: JointId) -> Vec<ScrewExpr> {
    let named = joint_screws_named(m, joint);
    let defs: Vec<(String, Vec3Expr)> = named
        .unit_axes
        .iter()
        .map(|(n, a)| (n.clone(), normalize(a)))
        .collect();
    let lookup = |var: &str| -> Option<Expr> {
        let (name, comp) = var.rsplit_once('.')?;
        let (_, u) = defs.iter().find(|(n, _)| n == name)?;
        let i = match comp {
            "x" => 0,
            "y" => 1,
            "z" => 2,
            _ => return None,
        };
        Some(u[i].clone())
    };
    named
        .screws
        .into_iter()
        .map(|s| s.map(|e| e.substitute(&lookup)))
        .collect()
}

fn axis_text(name: &str, a: &Vec3Expr) -> String {
    let c: Vec<String> = a.iter().map(|e| e.to_text()).collect();
    format!(
        "{name} = ({0}, {1}, {2}) / |({0}, {1}, {2})|",
        c[0], c[1], c[2]
    )
}

/// Freedom labels: the joint id, or `id.1`, `id.2`, … for multi-freedom joints.
pub fn freedom_labels(m: &Mechanism, joint: JointId) -> Vec<String> {
    let j = &m.joints[joint];
    let n = j.kind.freedoms();
    if n == 1 {
        vec![j.id.clone()]
    } else {
        (1..=n).map(|i| format!("{}.{i}", j.id)).collect()
    }
}

/// The symbolic loop-closure equations of a mechanism.
pub struct LoopClosure<'m> {
    /// The mechanism whose loops these are.
    pub mechanism: &'m Mechanism,
    /// Its topology: the loops, each closed by one chord.
    pub topology: &'m Topology,
}

impl<'m> LoopClosure<'m> {
    /// The equations of `mechanism`'s loops in `topology` (built from the same mechanism).
    pub fn new(mechanism: &'m Mechanism, topology: &'m Topology) -> Self {
        Self {
            mechanism,
            topology,
        }
    }

    fn term_text(&self, t: &LoopTerm, first: bool) -> String {
        let labels = freedom_labels(self.mechanism, t.joint);
        let body = labels
            .iter()
            .map(|l| format!("w_{l} $_{l}"))
            .collect::<Vec<_>>()
            .join(" + ");
        let body = if labels.len() > 1 {
            format!("({body})")
        } else {
            body
        };
        match (first, t.sign > 0) {
            (true, true) => body,
            (true, false) => format!("-{body}"),
            (false, true) => format!(" + {body}"),
            (false, false) => format!(" - {body}"),
        }
    }

    /// The terms that carry a rate: a `fixed` joint (a weld) has none and writes nothing.
    fn moving<'t>(&self, terms: &'t [LoopTerm]) -> Vec<&'t LoopTerm> {
        terms
            .iter()
            .filter(|t| self.mechanism.joints[t.joint].kind.freedoms() > 0)
            .collect()
    }

    fn sum_text(&self, terms: &[LoopTerm]) -> String {
        let terms = self.moving(terms);
        if terms.is_empty() {
            return "0".to_string();
        }
        terms
            .iter()
            .enumerate()
            .map(|(i, t)| self.term_text(t, i == 0))
            .collect()
    }

    /// Plain-text equations, then every joint's screw coordinates.
    pub fn to_text(&self) -> String {
        let m = self.mechanism;
        let mut out = format!(
            "{}: {} loop-closure equation{} (bodies {}, joints {}, ground `{}`)\n",
            m.name,
            self.topology.loops.len(),
            if self.topology.loops.len() == 1 {
                ""
            } else {
                "s"
            },
            m.bodies.len(),
            m.joints.len(),
            m.bodies[m.ground]
        );
        out.push_str("w_i is the rate of joint i, $_i its unit screw (w; v) in the world frame at the reference configuration.\n\n");
        for (i, l) in self.topology.loops.iter().enumerate() {
            let (left, right) = l.branches();
            out.push_str(&format!(
                "Loop {} (closed by `{}`, from body `{}`):\n  {} = 0\n  {} = {}\n",
                i + 1,
                m.joints[l.chord].id,
                m.bodies[l.base],
                self.sum_text(&l.terms),
                self.sum_text(&left),
                self.sum_text(&right)
            ));
        }
        out.push_str("\nScrews:\n");
        let width = m
            .joint_ids()
            .flat_map(|j| freedom_labels(m, j))
            .map(|l| l.chars().count())
            .max()
            .unwrap_or(0);
        for j in m.joint_ids() {
            let named = joint_screws_named(m, j);
            for (label, s) in freedom_labels(m, j).iter().zip(&named.screws) {
                let c: Vec<String> = s.iter().map(|e| e.to_text()).collect();
                out.push_str(&format!(
                    "  $_{label:<width$} = ({}, {}, {}; {}, {}, {})\n",
                    c[0], c[1], c[2], c[3], c[4], c[5]
                ));
            }
            for (name, a) in &named.unit_axes {
                out.push_str(&format!(
                    "  {:<width$}   where {}\n",
                    "",
                    axis_text(name, a)
                ));
            }
        }
        out
    }

    fn latex_label(label: &str) -> String {
        format!("\\mathrm{{{}}}", latex_escape(label))
    }

    fn latex_sum(&self, terms: &[LoopTerm]) -> String {
        let terms = self.moving(terms);
        if terms.is_empty() {
            return "0".to_string();
        }
        let mut out = String::new();
        for (i, t) in terms.iter().enumerate() {
            let labels = freedom_labels(self.mechanism, t.joint);
            let body = labels
                .iter()
                .map(|l| {
                    let l = Self::latex_label(l);
                    format!("\\omega_{{{l}}}\\,\\$_{{{l}}}")
                })
                .collect::<Vec<_>>()
                .join(" + ");
            let body = if labels.len() > 1 {
                format!("\\left({body}\\right)")
            } else {
                body
            };
            match (i == 0, t.sign > 0) {
                (true, true) => out.push_str(&body),
                (true, false) => out.push_str(&format!("-{body}")),
                (false, true) => out.push_str(&format!(" + {body}")),
                (false, false) => out.push_str(&format!(" - {body}")),
            }
        }
        out
    }

    /// A LaTeX `align*` block of the two-branch equations and the screw coordinates.
    pub fn to_latex(&self) -> String {
        let m = self.mechanism;
        let mut out = format!(
            "% {}: loop-closure equations generated by screwkit\n",
            latex_escape(&m.name)
        );
        out.push_str("\\begin{align*}\n");
        let n = self.topology.loops.len();
        for (i, l) in self.topology.loops.iter().enumerate() {
            let (left, right) = l.branches();
            out.push_str(&format!(
                "  &\\text{{Loop {}:}} & {} &= {}{}\n",
                i + 1,
                self.latex_sum(&left),
                self.latex_sum(&right),
                if i + 1 < n { " \\\\" } else { "" }
            ));
        }
        out.push_str("\\end{align*}\n\\begin{align*}\n");
        let rows: Vec<String> = m
            .joint_ids()
            .flat_map(|j| {
                let named = joint_screws_named(m, j);
                let mut rows: Vec<String> = freedom_labels(m, j)
                    .into_iter()
                    .zip(named.screws)
                    .map(|(label, s)| {
                        let c: Vec<String> = s.iter().map(|e| e.to_latex()).collect();
                        format!(
                            "  \\$_{{{}}} &= \\left({}, {}, {};\\ {}, {}, {}\\right)",
                            Self::latex_label(&label),
                            c[0],
                            c[1],
                            c[2],
                            c[3],
                            c[4],
                            c[5]
                        )
                    })
                    .collect::<Vec<_>>();
                for (name, a) in &named.unit_axes {
                    let c: Vec<String> = a.iter().map(|e| e.to_latex()).collect();
                    let v = format!("\\left({}, {}, {}\\right)", c[0], c[1], c[2]);
                    rows.push(format!(
                        "  & \\text{{where }} {} = {v} / \\left\\lVert {v} \\right\\rVert",
                        Self::latex_label(name)
                    ));
                }
                rows
            })
            .collect();
        out.push_str(&rows.join(" \\\\\n"));
        out.push_str("\n\\end{align*}\n");
        out
    }

    /// JSON: `{"mechanism", "loops": [{"loop", "chord", "base", "terms": [{"joint", "sign"}],
    /// "left", "right"}], "screws": [{"joint", "kind", "freedoms": [{"label", "symbolic",
    /// "value"}]}]}`; `value` is the screw evaluated at the file's params.
    pub fn to_json(&self) -> Value {
        serde_json::to_value(self.document())
            .expect("a loop-equations document has string keys and serialisable values")
    }

    /// The typed document [`Self::to_json`] writes.
    pub fn document(&self) -> EquationsDocument<'m> {
        let m = self.mechanism;
        let term = |t: &LoopTerm| TermDocument {
            joint: &m.joints[t.joint].id,
            sign: t.sign,
        };
        let loops = self
            .topology
            .loops
            .iter()
            .enumerate()
            .map(|(i, l)| {
                let (left, right) = l.branches();
                LoopDocument {
                    r#loop: i + 1,
                    chord: &m.joints[l.chord].id,
                    base: &m.bodies[l.base],
                    terms: l.terms.iter().map(term).collect(),
                    left: left.iter().map(term).collect(),
                    right: right.iter().map(term).collect(),
                }
            })
            .collect();
        let values = m.param_values_f64();
        let numeric = m.joint_twists::<f64>(&values).ok();
        let screws = m
            .joint_ids()
            .map(|j| {
                let freedoms = freedom_labels(m, j)
                    .into_iter()
                    .zip(joint_screws(m, j))
                    .enumerate()
                    .map(|(f, (label, s))| FreedomDocument {
                        label,
                        symbolic: s.iter().map(|e| e.to_text()).collect(),
                        value: numeric.as_ref().map(|n| {
                            let t = &n[j.index()][f];
                            [t.w.x, t.w.y, t.w.z, t.v.x, t.v.y, t.v.z]
                        }),
                    })
                    .collect();
                let joint = &m.joints[j];
                ScrewDocument {
                    joint: &joint.id,
                    kind: joint.kind.name(),
                    bodies: [&m.bodies[joint.bodies[0]], &m.bodies[joint.bodies[1]]],
                    freedoms,
                }
            })
            .collect();
        EquationsDocument {
            mechanism: &m.name,
            loops,
            screws,
        }
    }
}

/// What `screwkit loops --format json` prints: the loops of the cycle basis and every joint's
/// screws, symbolic and evaluated.
#[derive(Debug, Clone, Serialize)]
pub struct EquationsDocument<'a> {
    mechanism: &'a str,
    loops: Vec<LoopDocument<'a>>,
    screws: Vec<ScrewDocument<'a>>,
}

/// One loop: numbered from 1, its chord, its base body, and its signed terms (all, and the
/// two branches from the base to the chord).
#[derive(Debug, Clone, Serialize)]
struct LoopDocument<'a> {
    #[serde(rename = "loop")]
    r#loop: usize,
    chord: &'a str,
    base: &'a str,
    terms: Vec<TermDocument<'a>>,
    left: Vec<TermDocument<'a>>,
    right: Vec<TermDocument<'a>>,
}

/// A joint's signed term in a loop.
#[derive(Debug, Clone, Serialize)]
struct TermDocument<'a> {
    joint: &'a str,
    sign: i8,
}

/// A joint's screws, one per freedom.
#[derive(Debug, Clone, Serialize)]
struct ScrewDocument<'a> {
    joint: &'a str,
    kind: &'static str,
    bodies: [&'a str; 2],
    freedoms: Vec<FreedomDocument>,
}

/// One freedom's screw: symbolic `[ωx, ωy, ωz, vx, vy, vz]`, and its value at the file's
/// params (null when the geometry does not evaluate).
#[derive(Debug, Clone, Serialize)]
struct FreedomDocument {
    label: String,
    symbolic: Vec<String>,
    value: Option<[f64; 6]>,
}

/// Escape user text for LaTeX, in text or in math mode (ids and names may hold `_`, `#`, `&`,
/// `\`, …). The ten special characters become commands valid in both modes (`\text{…}`
/// needs amsmath, which `align*` needs anyway); line breaks and other control characters
/// become spaces, so that user text can neither end a `%` comment nor a paragraph inside
/// math.
pub fn latex_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '\\' => out.push_str("\\text{\\textbackslash}"),
            '{' | '}' | '#' | '$' | '%' | '&' | '_' => {
                out.push('\\');
                out.push(c);
            }
            '^' => out.push_str("\\text{\\textasciicircum}"),
            '~' => out.push_str("\\text{\\textasciitilde}"),
            c if c.is_control() => out.push(' '),
            _ => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Characters LaTeX treats specially, outside a control sequence: none may come through
    /// user text unescaped.
    fn unescaped_specials(latex: &str) -> Vec<char> {
        let mut out = Vec::new();
        let mut chars = latex.chars();
        while let Some(c) = chars.next() {
            match c {
                // A control symbol (`\#`) or the first letter of a control word (`\text`).
                '\\' => {
                    chars.next();
                }
                '#' | '$' | '%' | '&' | '_' | '^' | '~' => out.push(c),
                _ => {}
            }
        }
        out
    }

    #[test]
    fn latex_escape_leaves_no_special_character_and_no_line_break() {
        let hostile =
            "<script>alert(1)</script> & \"q\" 'a' \\ { } $ % # _ ^ ~ ,\n\r\u{1}\u{1b}[31m";
        let e = latex_escape(hostile);
        assert_eq!(unescaped_specials(&e), Vec::<char>::new(), "{e}");
        assert!(!e.contains(['\n', '\r', '\u{1}', '\u{1b}']), "{e}");
        // Braces balance, so the text cannot close the group it is put in.
        let (mut depth, mut chars) = (0i32, e.chars());
        while let Some(c) = chars.next() {
            match c {
                '\\' => {
                    chars.next();
                }
                '{' => depth += 1,
                '}' => {
                    depth -= 1;
                    assert!(depth >= 0, "{e}");
                }
                _ => {}
            }
        }
        assert_eq!(depth, 0, "{e}");
        // Math-mode safe: no text accent (`\^{}`) nor a text-only symbol outside `\text`.
        assert!(!e.contains("\\^") && !e.contains("\\~"), "{e}");
        assert!(e.contains("\\text{\\textbackslash}"), "{e}");
        assert_eq!(latex_escape("C#1_a"), "C\\#1\\_a");
    }

    #[test]
    fn mathml_escape_is_well_formed_xml_text() {
        let e = mathml_escape("<b>&\"'\u{0}\u{1}\u{1b}\u{7f}\u{9b}\t\n");
        assert_eq!(
            e,
            "&lt;b&gt;&amp;&quot;&#39;\u{FFFD}\u{FFFD}\u{FFFD}\u{FFFD}\u{FFFD}\t\n"
        );
        assert!(matches!(
            replace_controls("plain O2#1"),
            std::borrow::Cow::Borrowed(_)
        ));
    }
}
