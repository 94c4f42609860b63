//! The TSDAM page's section 9, the structural analysis (the paper's Tables 4–5 by a frame
//! model): the ring's deformation and mode shapes drawn, frequency against N, stiffness along
//! the deployment, the section scaling and the element refinement. Rendered from
//! [`StructureStudy`] (computed by `screwkit_deployable::structure_measure`); nothing is
//! computed here beyond picking, projecting and formatting.

use super::*;
use screwkit_deployable::structure_measure::{StructureStudy, UNITS};
use screwkit_deployable::structure_study::{Links, RingDrawing, RingResult, bending_law};

/// What the template shows.
#[derive(Serialize)]
pub(super) struct StructureView {
    pub(super) intro: Vec<String>,
    pub(super) figures: Vec<Figure>,
    pub(super) rings: DataTable,
    pub(super) convergence: DataTable,
    pub(super) notes: Vec<String>,
}

fn links_text(l: Links) -> &'static str {
    match l {
        Links::None => "without links",
        Links::Lower => "lower links",
        Links::Both => "both links",
    }
}

/// An oblique view of the ring: x to the right, y receding, z up (screen y down).
fn project(p: [f64; 3]) -> (f64, f64) {
    let (c, s) = (0.5f64, 0.35f64);
    (p[0] + c * p[1], -(p[2] + s * p[1]))
}

/// The undeformed frame in grey and the frame displaced by `scale` × `shape`.
fn ring_svg(d: &RingDrawing, shape: &[[f64; 3]], scale: f64, title: &str) -> String {
    let moved: Vec<[f64; 3]> = d
        .nodes
        .iter()
        .zip(shape)
        .map(|(p, u)| {
            [
                p[0] + scale * u[0],
                p[1] + scale * u[1],
                p[2] + scale * u[2],
            ]
        })
        .collect();
    let pts: Vec<(f64, f64)> = d.nodes.iter().chain(&moved).map(|p| project(*p)).collect();
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for (x, y) in &pts {
        x0 = x0.min(*x);
        x1 = x1.max(*x);
        y0 = y0.min(*y);
        y1 = y1.max(*y);
    }
    let (w, h, pad) = (720.0, 420.0, 16.0);
    let k = ((w - 2.0 * pad) / (x1 - x0)).min((h - 2.0 * pad) / (y1 - y0));
    let at = |p: (f64, f64)| (pad + (p.0 - x0) * k, pad + (p.1 - y0) * k);
    let mut svg = Svg::new(w, h, title);
    for e in &d.elements {
        let (a, b) = (project(d.nodes[e[0]]), project(d.nodes[e[1]]));
        svg.line(at(a), at(b), "#b8b8b8", 0.8, None, 1.0);
    }
    let umax = shape
        .iter()
        .map(|u| (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt())
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    for e in &d.elements {
        let mag = |i: usize| {
            let u = shape[i];
            (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt() / umax
        };
        let t = 0.5 * (mag(e[0]) + mag(e[1]));
        // Blue (still) to red (the largest motion).
        let colour = format!(
            "rgb({},{},{})",
            (40.0 + 200.0 * t) as u8,
            60,
            (220.0 - 180.0 * t) as u8
        );
        let (a, b) = (project(moved[e[0]]), project(moved[e[1]]));
        svg.line(at(a), at(b), &colour, 1.4, None, 1.0);
    }
    svg.finish()
}

fn first(r: &RingResult) -> f64 {
    r.frequencies.first().copied().unwrap_or(f64::NAN)
}

/// The section, its figures into `files`.
pub(super) fn structure_view(
    s: &StructureStudy,
    files: &mut ReportFiles,
) -> Result<StructureView, TsdamError> {
    let mut figures = Vec::new();
    let both12 = s.ring(12, Links::Both);
    if let Some(r) = both12
        && let Some(d) = &r.drawing
    {
        let scale = 1.0 / r.max_deformation.max(f64::MIN_POSITIVE);
        files.insert(
            "structure-deformation.svg",
            ring_svg(
                d,
                &d.displacement,
                scale,
                "The 12-unit ring's self-weight deformation",
            ),
        );
        figures.push(figure(
            "structure-deformation.svg",
            "The 12-unit ring under 1 g along its axis, deformation drawn on the ring".into(),
            format!(
                "The 12-unit 25 m ring with both links under its own weight (1 g down the axis), held at three bottom hubs 120° apart: the undeformed frame grey, the deformed one drawn with the largest translation ({} mm, near {}) scaled to 1 m, coloured blue (still) to red (largest).",
                sig(r.max_deformation * 1e3, 4),
                r.max_deformation_at
            ),
        ));
        for (i, shape) in d.modes.iter().take(3).enumerate() {
            let name = format!("structure-mode-{}.svg", i + 1);
            let umax = shape
                .iter()
                .map(|u| (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt())
                .fold(0.0, f64::max)
                .max(f64::MIN_POSITIVE);
            files.insert(
                &name,
                ring_svg(d, shape, 1.5 / umax, &format!("Mode {}", i + 1)),
            );
            figures.push(figure(
                &name,
                format!("Mode {} of the 12-unit ring", i + 1),
                format!(
                    "Mode {} of the 12-unit ring with both links, {} Hz: the mode shape drawn with its largest translation at 1.5 m on the undeformed frame (grey).",
                    i + 1,
                    sig(r.frequencies.get(i).copied().unwrap_or(f64::NAN), 4)
                ),
            ));
        }
    }

    // Frequency against N.
    let mut c = LineChart::new(
        "First natural frequency against the number of units (25 m rings)",
        "units N",
        "first natural frequency (Hz)",
    );
    for (i, l) in Links::ALL.iter().enumerate() {
        let pts: Vec<(f64, f64)> = UNITS
            .iter()
            .filter_map(|&n| s.ring(n, *l).map(|r| (n as f64, first(r))))
            .collect();
        c.series.push(Series::new(links_text(*l), pts).styled(i, i));
    }
    files.insert("structure-frequency-n.svg", c.to_svg()?);
    figures.push(figure(
        "structure-frequency-n.svg",
        "First natural frequency against N, by links".into(),
        "The lowest natural frequency of the latched 25 m ring, held at three bottom hubs, for 12, 18 and 24 units without, with the lower and with both horizontal links (ours: the paper gives no frequencies).".into(),
    ));

    // Stiffness along the deployment.
    let mut c = LineChart::new(
        "Stiffness along the deployment (12 units, both links, latched at each angle)",
        "scissor angle 2φ (deg)",
        "first natural frequency (Hz)",
    );
    let pts: Vec<(f64, f64)> = s
        .deployment
        .iter()
        .map(|r| (2.0 * r.case.phi_deg, first(r)))
        .collect();
    c.series
        .push(Series::new("first frequency", pts).styled(0, 0));
    files.insert("structure-deployment.svg", c.to_svg()?);
    let mut c2 = LineChart::new(
        "Self-weight deformation along the deployment (12 units, both links)",
        "scissor angle 2φ (deg)",
        "largest translation under 1 g (mm)",
    );
    let pts: Vec<(f64, f64)> = s
        .deployment
        .iter()
        .map(|r| (2.0 * r.case.phi_deg, r.max_deformation * 1e3))
        .collect();
    c2.series
        .push(Series::new("1 g, axis vertical", pts).styled(1, 0));
    files.insert("structure-deployment-deformation.svg", c2.to_svg()?);
    figures.push(figure(
        "structure-deployment.svg",
        "First natural frequency against the scissor angle".into(),
        "The 12-unit ring with both links, every pin bonded at the angle reached, from partly deployed to the 80° lock: the first natural frequency. Below the lock the chords are bent at their knees (two members each).".into(),
    ));
    figures.push(figure(
        "structure-deployment-deformation.svg",
        "Self-weight deformation against the scissor angle".into(),
        "The same rings under 1 g down the axis: the largest translation.".into(),
    ));

    // Section scaling.
    let mut c = LineChart::new(
        "Deformation against the tube (12 units, both links)",
        "tube outer diameter D (mm), wall 2 mm",
        "largest translation under 1 g (mm)",
    );
    c.series.push(
        Series::new(
            "ours",
            s.outer
                .iter()
                .map(|p| (p.outer * 1e3, p.max_deformation * 1e3))
                .collect(),
        )
        .styled(0, 0),
    );
    if let Some(p0) = s.outer.iter().find(|p| (p.outer - 0.05).abs() < 1e-12) {
        let law0 = bending_law(p0.outer, p0.wall);
        c.series.push(
            Series::new(
                "bending law A/I, through 50 mm",
                s.outer
                    .iter()
                    .map(|p| {
                        (
                            p.outer * 1e3,
                            p0.max_deformation * 1e3 * bending_law(p.outer, p.wall) / law0,
                        )
                    })
                    .collect(),
            )
            .styled(1, 1),
        );
    }
    files.insert("structure-section.svg", c.to_svg()?);
    figures.push(figure(
        "structure-section.svg",
        "Deformation against the tube diameter, with the beam-theory law".into(),
        "Every bar the same 7075-T6 tube of 2 mm wall, D from 30 to 80 mm: the self-weight deformation against the beam-theory law of a bending-dominated frame under its own weight, δ ∝ A/I = 16/(D² + d²), drawn through the 50 mm point.".into(),
    ));

    let rings = rings_table(s);
    let convergence = convergence_table(s);
    let slope = |pts: &[(f64, f64)]| screwkit_deployable::structure_study::log_slope(pts);
    let d_slope = slope(
        &s.outer
            .iter()
            .map(|p| (p.outer, p.max_deformation))
            .collect::<Vec<_>>(),
    );
    let law_slope = slope(
        &s.outer
            .iter()
            .map(|p| (p.outer, bending_law(p.outer, p.wall)))
            .collect::<Vec<_>>(),
    );
    let t_slope = slope(
        &s.wall
            .iter()
            .map(|p| (p.wall, p.max_deformation))
            .collect::<Vec<_>>(),
    );
    let f_slope = slope(
        &s.outer
            .iter()
            .map(|p| (p.outer, p.first_frequency))
            .collect::<Vec<_>>(),
    );
    let mass12 = both12.map_or(f64::NAN, |r| r.mass);
    let intro = vec![
        "Tables 4 and 5 come from SolidWorks runs whose sections, supports and loads the paper does not give. This section is our frame model of the same mechanism: graphs/tsdam-ring-latched.toml, latched at the angle reached, as a 3D frame of Timoshenko beams (crates/structure, checked against closed forms and OpenSees). Every number here rests on choices of ours, stated; what carries over to any such choice is the trend across N and links, and the order of magnitude of a 25 m aluminium truss under its own weight.".to_string(),
        format!(
            "Model: every pin bonded (SolidWorks bonds an assembly by default; pinned, the ring without links is the deploying mechanism and carries nothing); every bar a 7075-T6 tube 50 × 2 mm (D/t = 25, L/D ≈ 133 on the 6.6 m scissor bars: the paper gives no section); the horizontal links of Table 5 are the chords, the top L34 and the bottom L56 of every unit (Sec. 3: \"four horizontal links ... at the top and bottom\"); rings of 12, 18 and 24 units scaled to 25 m across the hubs as in Table 2; held at three bottom hubs 120° apart (a ground-test fixture), or at every bottom hub; self-weight at 1 g with the ring axis vertical. Bar mass of the 12-unit ring with both links {} kg (hubs, hinges and mesh not modelled).",
            sig(mass12, 4)
        ),
    ];
    let notes = vec![
        format!(
            "Section scaling: at 2 mm wall the deformation goes as D^{} against the bending law's D^{} (A/I), and hardly depends on the wall at 50 mm (t^{}): the ring carries its weight in bending, and the weight grows with the section as fast as the stiffness does. The first frequency goes as D^{} (bending: √(I/A) ∝ D). The paper's 0.01 mm cannot come from a thicker tube: the weight grows with it.",
            sig(d_slope, 3),
            sig(law_slope, 3),
            sig(t_slope, 2),
            sig(f_slope, 3)
        ),
        "The floor: the same frame with its members made rigid in bending (the tube's area and shear area kept) is the least deformation any uniform section can give under its own weight, since the weight (∝ A) then meets only axial and shear stiffness (∝ A): it is ∝ ρ g L²/E, about 0.2 mm for L = 25 m of 7075-T6. The audit's readings of the deformation claims are bounds by this floor, for both supports.".to_string(),
        "Table 4: a tetrahedral solid mesh of slender tubes changes its answer 4× over nine meshes (0.0592 → 0.0148); frame elements with consistent loads are exact at the nodes for uniformly loaded prismatic members, so our self-weight deformation does not change with the elements a member (spread in the table) and the frequencies converge fast (the observed order from the last three refinements in the table).".to_string(),
    ];
    Ok(StructureView {
        intro,
        figures,
        rings,
        convergence,
        notes,
    })
}

fn rings_table(s: &StructureStudy) -> DataTable {
    let mut rows = Vec::new();
    for n in UNITS {
        for l in Links::ALL {
            let Some(r) = s.ring(n, l) else { continue };
            let f = |i: usize| r.frequencies.get(i).map_or("—".into(), |x| sig(*x, 4));
            rows.push(vec![
                cell(n.to_string()),
                cell(links_text(l)),
                num(sig(r.mass, 4)),
                num(sig(r.max_deformation * 1e3, 4)),
                num(sig(r.floor.unwrap_or(f64::NAN) * 1e3, 3)),
                num(r.supported.map_or("—".into(), |x| sig(x.0 * 1e3, 4))),
                num(r.supported.map_or("—".into(), |x| sig(x.1 * 1e3, 3))),
                num(sig(r.max_deformation_lateral * 1e3, 4)),
                num(sig(r.max_von_mises / 1e6, 3)),
                num(format!("{}, {}, {}", f(0), f(1), f(2))),
                num(r.dofs.to_string()),
            ]);
        }
    }
    DataTable {
        caption: "Table 5 by our frame (ours: tubes 50 × 2 mm, 7075-T6, every pin bonded, 1 g). Deformation is the largest node translation; the floor is the bending-rigid frame's (no uniform section goes below it)".into(),
        head: vec![
            cell("units"),
            cell("links"),
            num("bar mass (kg)"),
            num("max deformation, 3 hubs held (mm)"),
            num("floor, 3 hubs (mm)"),
            num("max deformation, every bottom hub held (mm)"),
            num("floor, every bottom hub (mm)"),
            num("1 g in the ring's plane, 3 hubs (mm)"),
            num("max von Mises (MPa)"),
            num("first frequencies (Hz)"),
            num("freedoms"),
        ],
        rows,
    }
}

fn convergence_table(s: &StructureStudy) -> DataTable {
    let mut rows = Vec::new();
    let mut prev: Option<&RingResult> = None;
    for r in &s.convergence {
        let change = prev.map_or("—".into(), |p| {
            sci((first(r) - first(p)).abs() / first(r), 2)
        });
        rows.push(vec![
            cell(r.case.elements.map_or("file".into(), |e| e.to_string())),
            num(r.elements.to_string()),
            num(sig(r.max_deformation * 1e3, 8)),
            num(r
                .frequencies
                .iter()
                .map(|f| sig(*f, 8))
                .collect::<Vec<_>>()
                .join(", ")),
            num(change),
        ]);
        prev = Some(r);
    }
    let f: Vec<f64> = s.convergence.iter().map(first).collect();
    use screwkit_deployable::structure_study::{FREQUENCY_FLOOR, refinement_order};
    let order = refinement_order(&f, FREQUENCY_FLOOR);
    DataTable {
        caption: format!(
            "Table 4's question for our model: element refinement of the 12-unit ring with both links (elements per member doubling). Observed order of the first frequency from the finest three levels whose changes are above the eigen-solution's floor ({:.0e} of f1): {}",
            FREQUENCY_FLOOR,
            order.map_or("at the floor".into(), |p| sig(p, 3))
        ),
        head: vec![
            cell("elements a member"),
            num("elements"),
            num("max deformation (mm)"),
            num("first frequencies (Hz)"),
            num("|Δ f1| / f1 from the previous"),
        ],
        rows,
    }
}
