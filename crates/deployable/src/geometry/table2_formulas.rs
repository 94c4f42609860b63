//! Table 2 (b): the paper's printed values, and which formulas regenerate them.

use super::*;

/// Table 2 as printed: `(quantity, [12, 18, 24])`.
pub const TABLE2_PRINTED: [(&str, [f64; 3]); 10] = [
    ("stretched_length", [6.470, 4.34, 3.26]),
    ("deployed_height", [5.09, 3.436, 2.581]),
    ("stowed_height", [11.010, 7.386, 5.548]),
    ("deployed_diameter", [25.0, 25.0, 25.0]),
    ("stowed_diameter", [3.246, 2.176, 1.634]),
    ("deployed_volume", [2400.584, 724.61, 307.109]),
    ("stowed_volume", [86.979, 26.211, 11.114]),
    ("storage_ratio_diameter", [7.702, 11.5, 15.3]),
    ("storage_ratio_height", [0.465, 0.465, 0.465]),
    ("storage_ratio_volume", [27.6, 27.6, 27.6]),
];

/// The printed Table 2 value of `quantity` for `units`.
pub fn table2_printed(quantity: &str, units: usize) -> Option<f64> {
    let col = [12, 18, 24].iter().position(|&n| n == units)?;
    TABLE2_PRINTED
        .iter()
        .find(|(q, _)| *q == quantity)
        .map(|(_, v)| v[col])
}

/// Half a unit in the last printed digit of `x` as printed in `text`.
pub fn printed_half_ulp(text: &str) -> f64 {
    let decimals = text.split_once('.').map_or(0, |(_, d)| d.len());
    0.5 * 10f64.powi(-(decimals as i32))
}

/// A candidate formula for a printed Table 2 number: no free parameters, only the paper's own
/// numbers (25 m, N, the printed or text values) and geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct FormulaRow {
    /// The Table 2 row (as [`Table2Column::quantity`] names it).
    pub quantity: &'static str,
    /// Units of the ring.
    pub units: usize,
    /// As printed.
    pub paper: f64,
    /// The printed text of the number (for its precision).
    pub paper_text: String,
    /// The formula, in words.
    pub formula: String,
    /// Its value; `None` when no formula reproducing the number was found.
    pub value: Option<f64>,
    /// `value` rounds to the printed number (within half a unit of its last printed digit).
    pub reproduces: bool,
}

fn printed_text(quantity: &str, units: usize) -> String {
    // The number as the paper prints it (trailing zeros matter for the precision).
    let t = match (quantity, units) {
        ("stretched_length", 12) => "6.470",
        ("stretched_length", 18) => "4.34",
        ("stretched_length", 24) => "3.26",
        ("deployed_height", 12) => "5.09",
        ("deployed_height", 18) => "3.436",
        ("deployed_height", 24) => "2.581",
        ("stowed_height", 12) => "11.010",
        ("stowed_height", 18) => "7.386",
        ("stowed_height", 24) => "5.548",
        ("deployed_diameter", _) => "25",
        ("stowed_diameter", 12) => "3.246",
        ("stowed_diameter", 18) => "2.176",
        ("stowed_diameter", 24) => "1.634",
        ("deployed_volume", 12) => "2400.584",
        ("deployed_volume", 18) => "724.61",
        ("deployed_volume", 24) => "307.109",
        ("stowed_volume", 12) => "86.979",
        ("stowed_volume", 18) => "26.211",
        ("stowed_volume", 24) => "11.114",
        ("storage_ratio_diameter", 12) => "7.702",
        ("storage_ratio_diameter", 18) => "11.5",
        ("storage_ratio_diameter", 24) => "15.3",
        ("storage_ratio_height", _) => "0.465",
        ("storage_ratio_volume", _) => "27.6",
        _ => "",
    };
    t.to_string()
}

/// The text's 12-unit deployed height (Sec. 4: "a larger deployed height (5.122m)").
pub const TEXT_HEIGHT_12: f64 = 5.122;

/// Table 2 (b): for every printed number, the parameter-free formula that regenerates it, or
/// `None` where none was found. Searched: 25 sin(π/N); the unit geometry (eqs. 1–6, knee to
/// knee); scaling the 12-unit column by the printed stretched lengths or heights; cylinder
/// and regular-polygon prisms; the ratios of the printed numbers.
pub fn table2_formulas() -> Vec<FormulaRow> {
    let p = |q: &str, n: usize| table2_printed(q, n).unwrap_or(f64::NAN);
    let mut rows = Vec::new();
    let mut push = |quantity: &'static str, units: usize, formula: String, value: Option<f64>| {
        let paper = p(quantity, units);
        let paper_text = printed_text(quantity, units);
        let reproduces = value
            .is_some_and(|v| (v - paper).abs() <= printed_half_ulp(&paper_text) * (1.0 + 1e-9));
        rows.push(FormulaRow {
            quantity,
            units,
            paper,
            paper_text,
            formula,
            value,
            reproduces,
        });
    };
    for n in [12usize, 18, 24] {
        let nf = n as f64;
        push(
            "stretched_length",
            n,
            format!("25·sin(π/{n}): the side of a {n}-gon inscribed in the 25 m aperture"),
            Some(PAPER_APERTURE * (PI / nf).sin()),
        );
    }
    push(
        "deployed_height",
        12,
        "the design input 5.09 m (Sec. 4; the text's 5.122 m differs)".into(),
        Some(5.09),
    );
    for n in [18usize, 24] {
        push(
            "deployed_height",
            n,
            format!(
                "5.122 × {} / 6.47: the text's 12-unit height scaled by the printed stretched lengths",
                p("stretched_length", n)
            ),
            Some(TEXT_HEIGHT_12 * p("stretched_length", n) / 6.47),
        );
    }
    push(
        "stowed_height",
        12,
        "none found: 11.010/5.122 = 2.1496 exceeds the unit's largest possible stowed/deployed height (a + L3)/(a cos 40°) = 2.1445".into(),
        None,
    );
    for n in [18usize, 24] {
        push(
            "stowed_height",
            n,
            format!(
                "11.010 × {} / 5.122: the 12-unit stowed height scaled by the printed deployed heights",
                p("deployed_height", n)
            ),
            Some(11.010 * p("deployed_height", n) / TEXT_HEIGHT_12),
        );
    }
    for n in [12usize, 18, 24] {
        push(
            "deployed_diameter",
            n,
            "the design input (Sec. 4)".into(),
            Some(PAPER_APERTURE),
        );
    }
    push(
        "stowed_diameter",
        12,
        "none found (25/7.702; ≈ 39/N but 3.246·12 = 38.95, 2.176·18 = 39.17, 1.634·24 = 39.22)"
            .into(),
        None,
    );
    for n in [18usize, 24] {
        push(
            "stowed_diameter",
            n,
            format!(
                "nearest: 3.246 × {} / 5.122 (scaled with the height), not at printed precision",
                p("deployed_height", n)
            ),
            Some(3.246 * p("deployed_height", n) / TEXT_HEIGHT_12),
        );
    }
    // Volumes: a regular 12-gon prism inscribed in the diameter, (12/8)·sin 30°·D²·h = 0.75 D² h.
    let prism12 = |d: f64, h: f64| 12.0 / 8.0 * (PI / 6.0).sin() * d * d * h;
    push(
        "deployed_volume",
        12,
        "nearest: 12-gon prism inscribed in 25 m × 5.122 m = 0.75·25²·5.122 (a 25 m cylinder × 5.122 gives 2514.2)".into(),
        Some(prism12(PAPER_APERTURE, TEXT_HEIGHT_12)),
    );
    for n in [18usize, 24] {
        push(
            "deployed_volume",
            n,
            format!(
                "nearest: 2400.584 × ({} / 5.122)³ — as if the whole antenna, aperture too, scaled with the height (contradicts the fixed 25 m)",
                p("deployed_height", n)
            ),
            Some(2400.584 * (p("deployed_height", n) / TEXT_HEIGHT_12).powi(3)),
        );
    }
    for n in [12usize, 18, 24] {
        push(
            "stowed_volume",
            n,
            format!(
                "nearest: 12-gon prism 0.75 × {}² × {} (a cylinder π/4·D²·h gives {:.3})",
                p("stowed_diameter", n),
                p("stowed_height", n),
                PI / 4.0 * p("stowed_diameter", n).powi(2) * p("stowed_height", n)
            ),
            Some(prism12(p("stowed_diameter", n), p("stowed_height", n))),
        );
    }
    for n in [12usize, 18, 24] {
        push(
            "storage_ratio_diameter",
            n,
            format!("25 / {} (printed diameters)", p("stowed_diameter", n)),
            Some(PAPER_APERTURE / p("stowed_diameter", n)),
        );
    }
    for n in [12usize, 18, 24] {
        let h = if n == 12 {
            TEXT_HEIGHT_12
        } else {
            p("deployed_height", n)
        };
        push(
            "storage_ratio_height",
            n,
            format!(
                "{h} / {} (deployed/stowed; for 12 units only with the text's 5.122, 5.09/11.010 = 0.4623)",
                p("stowed_height", n)
            ),
            Some(h / p("stowed_height", n)),
        );
    }
    for n in [12usize, 18, 24] {
        push(
            "storage_ratio_volume",
            n,
            format!(
                "{} / {} (printed volumes)",
                p("deployed_volume", n),
                p("stowed_volume", n)
            ),
            Some(p("deployed_volume", n) / p("stowed_volume", n)),
        );
    }
    rows
}

/// The formula row for `quantity`, `units`.
pub fn table2_formula(quantity: &str, units: usize) -> Option<FormulaRow> {
    table2_formulas()
        .into_iter()
        .find(|r| r.quantity == quantity && r.units == units)
}
