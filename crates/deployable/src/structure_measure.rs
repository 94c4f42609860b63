//! `tsdam.structure`: the structural study of the latched ring (see [`crate::structure_study`])
//! as a measurement of `papers/tsdam/paper.toml`, and the study's full results, kept for the
//! report to draw.
//!
//! Paths (SI: m, kg, Hz, Pa): `rings.N.LINKS.{max_deformation, max_deformation_lateral, mass,
//! floor, max_von_mises, scale, frequency.0..5}` for N = 12, 18, 24 and LINKS = none, lower,
//! both; `section.{outer,wall}.K.{outer, wall, max_deformation, first_frequency, mass}` (K
//! from 0) and `section.{slope_outer, slope_wall, law_slope_outer, law_slope_wall,
//! frequency_slope_outer}`; `deployment.K.{phi, max_deformation, first_frequency}`;
//! `convergence.K.{elements, max_deformation, first_frequency}` and
//! `convergence.{order_frequency, deformation_spread}`; Table 5's layout,
//! `{table5, floor, supported, floor_supported}.deformation_ROW.N` and `table5_mass.mass_ROW.N`
//! with ROW = without_links, lower_links, entire (the CSV rows); `trend.LINKS.{grows_with_units, least_units}`
//! and `links_stiffen.N` (1 when none > lower > both).

use crate::structure_study::{
    FREQUENCY_FLOOR, Links, RingCase, RingResult, SectionPoint, StructureStudyError, analyse_ring,
    bending_law, log_slope, refinement_order,
};
use screwkit_validate::tree::Node as Tree;
use screwkit_validate::{Measurement, Options, tree::Shape};
use std::sync::{Arc, Mutex};

/// The ring sizes of Table 5.
pub const UNITS: [usize; 3] = [12, 18, 24];
/// Outer diameters (m) of the scaling at the file's 2 mm wall, and walls (m) at 50 mm.
pub const OUTERS: [f64; 5] = [0.030, 0.040, 0.050, 0.060, 0.080];
/// Walls (m) of the wall scaling, at the 50 mm outer diameter.
pub const WALLS: [f64; 4] = [0.001, 0.002, 0.003, 0.004];
/// Half scissor angles (deg) at which the 12-unit ring is latched along the deployment.
pub const DEPLOYMENT_PHI: [f64; 6] = [15.0, 20.0, 25.0, 30.0, 35.0, 40.0];
/// Elements per member of the refinement (each twice the last).
pub const REFINEMENT: [usize; 5] = [1, 2, 4, 8, 16];
/// Table 5's rows (`papers/tsdam/table5-*.csv`) and the links each is of.
pub const TABLE5_ROWS: [(&str, Links); 3] = [
    ("without_links", Links::None),
    ("lower_links", Links::Lower),
    ("entire", Links::Both),
];
/// Frequencies per ring.
pub const MODES: usize = 6;

/// Everything the study computed.
#[derive(Debug, Clone, PartialEq)]
pub struct StructureStudy {
    /// Every N × links, N major; the 12-unit rings keep their drawings.
    pub rings: Vec<RingResult>,
    /// The 12-unit ring at each of [`OUTERS`] (2 mm wall).
    pub outer: Vec<SectionPoint>,
    /// The 12-unit ring at each of [`WALLS`] (50 mm outer diameter).
    pub wall: Vec<SectionPoint>,
    /// The 12-unit ring with both links latched at [`DEPLOYMENT_PHI`].
    pub deployment: Vec<RingResult>,
    /// The 12-unit ring with both links at [`REFINEMENT`] elements per member.
    pub convergence: Vec<RingResult>,
}

impl StructureStudy {
    /// The ring of `units` units with `links`, if the study analysed it.
    pub fn ring(&self, units: usize, links: Links) -> Option<&RingResult> {
        self.rings
            .iter()
            .find(|r| r.case.units == units && r.case.links == links)
    }
}

fn point(r: &RingResult, outer: f64, wall: f64) -> SectionPoint {
    SectionPoint {
        outer,
        wall,
        max_deformation: r.max_deformation,
        first_frequency: r.frequencies.first().copied().unwrap_or(f64::NAN),
        mass: r.mass,
    }
}

/// Run the whole study (tens of analyses: seconds in a release build).
pub fn structure_study(
    progress: &mut dyn FnMut(&str),
) -> Result<StructureStudy, StructureStudyError> {
    let mut rings = Vec::new();
    for n in UNITS {
        progress(&format!(
            "structure: the {n}-unit ring, three link variants"
        ));
        for links in Links::ALL {
            let case = RingCase {
                floor: true,
                ..RingCase::deployed(n, links)
            };
            rings.push(analyse_ring(&case, n == 12)?);
        }
    }
    progress("structure: section scaling, deployment angles, element refinement");
    let base = RingCase {
        modes: 1,
        ..RingCase::deployed(12, Links::Both)
    };
    let mut outer = Vec::new();
    for d in OUTERS {
        let case = RingCase {
            tube: Some((d, 0.002)),
            ..base.clone()
        };
        outer.push(point(&analyse_ring(&case, false)?, d, 0.002));
    }
    let mut wall = Vec::new();
    for t in WALLS {
        let case = RingCase {
            tube: Some((0.050, t)),
            ..base.clone()
        };
        wall.push(point(&analyse_ring(&case, false)?, 0.050, t));
    }
    let mut deployment = Vec::new();
    for phi in DEPLOYMENT_PHI {
        let case = RingCase {
            phi_deg: phi,
            modes: 3,
            ..base.clone()
        };
        deployment.push(analyse_ring(&case, false)?);
    }
    let mut convergence = Vec::new();
    for e in REFINEMENT {
        let case = RingCase {
            elements: Some(e),
            modes: 3,
            ..base.clone()
        };
        convergence.push(analyse_ring(&case, false)?);
    }
    Ok(StructureStudy {
        rings,
        outer,
        wall,
        deployment,
        convergence,
    })
}

fn map(entries: Vec<(String, Tree)>) -> Tree {
    Tree::Map(entries)
}

fn entry(k: &str, v: Tree) -> (String, Tree) {
    (k.to_string(), v)
}

fn list(items: Vec<Tree>) -> Tree {
    map(items
        .into_iter()
        .enumerate()
        .map(|(i, t)| (i.to_string(), t))
        .collect())
}

/// The result tree; NaN everywhere without a study (its shape, before a run).
pub fn study_tree(s: Option<&StructureStudy>) -> Tree {
    let nan = f64::NAN;
    let rings = map(UNITS
        .iter()
        .map(|&n| {
            let per = Links::ALL
                .iter()
                .map(|&l| {
                    let r = s.and_then(|s| s.ring(n, l));
                    let f = |g: fn(&RingResult) -> f64| Tree::num(r.map_or(nan, g));
                    let freq = list(
                        (0..MODES)
                            .map(|i| {
                                Tree::num(
                                    r.and_then(|r| r.frequencies.get(i).copied()).unwrap_or(nan),
                                )
                            })
                            .collect(),
                    );
                    entry(
                        l.name(),
                        map(vec![
                            entry("max_deformation", f(|r| r.max_deformation)),
                            entry("max_deformation_lateral", f(|r| r.max_deformation_lateral)),
                            entry("mass", f(|r| r.mass)),
                            entry("floor", f(|r| r.floor.unwrap_or(f64::NAN))),
                            entry("max_von_mises", f(|r| r.max_von_mises)),
                            entry("scale", f(|r| r.scale)),
                            entry("frequency", freq),
                        ]),
                    )
                })
                .collect();
            entry(&n.to_string(), map(per))
        })
        .collect());
    let points = |pts: Option<&Vec<SectionPoint>>, count: usize| {
        list(
            (0..count)
                .map(|i| {
                    let p = pts.and_then(|p| p.get(i));
                    let f = |g: fn(&SectionPoint) -> f64| Tree::num(p.map_or(nan, g));
                    map(vec![
                        entry("outer", f(|p| p.outer)),
                        entry("wall", f(|p| p.wall)),
                        entry("max_deformation", f(|p| p.max_deformation)),
                        entry("first_frequency", f(|p| p.first_frequency)),
                        entry("mass", f(|p| p.mass)),
                    ])
                })
                .collect(),
        )
    };
    let slope = |pts: Option<&Vec<SectionPoint>>,
                 x: fn(&SectionPoint) -> f64,
                 y: fn(&SectionPoint) -> f64| {
        Tree::num(pts.map_or(nan, |p| {
            log_slope(&p.iter().map(|p| (x(p), y(p))).collect::<Vec<_>>())
        }))
    };
    let outer = s.map(|s| &s.outer);
    let wall = s.map(|s| &s.wall);
    let section = map(vec![
        entry("outer", points(outer, OUTERS.len())),
        entry("wall", points(wall, WALLS.len())),
        entry(
            "slope_outer",
            slope(outer, |p| p.outer, |p| p.max_deformation),
        ),
        entry("slope_wall", slope(wall, |p| p.wall, |p| p.max_deformation)),
        entry(
            "law_slope_outer",
            slope(outer, |p| p.outer, |p| bending_law(p.outer, p.wall)),
        ),
        entry(
            "law_slope_wall",
            slope(wall, |p| p.wall, |p| bending_law(p.outer, p.wall)),
        ),
        entry(
            "frequency_slope_outer",
            slope(outer, |p| p.outer, |p| p.first_frequency),
        ),
    ]);
    let first = |r: &RingResult| r.frequencies.first().copied().unwrap_or(f64::NAN);
    let deployment = list(
        (0..crate::structure_measure::DEPLOYMENT_PHI.len())
            .map(|i| {
                let r = s.and_then(|s| s.deployment.get(i));
                map(vec![
                    entry(
                        "phi",
                        Tree::num(r.map_or(nan, |r| r.case.phi_deg.to_radians())),
                    ),
                    entry(
                        "max_deformation",
                        Tree::num(r.map_or(nan, |r| r.max_deformation)),
                    ),
                    entry("first_frequency", Tree::num(r.map_or(nan, first))),
                ])
            })
            .collect(),
    );
    let conv = s.map(|s| &s.convergence);
    let order = conv
        .and_then(|c| {
            let f: Vec<f64> = c.iter().map(first).collect();
            refinement_order(&f, FREQUENCY_FLOOR)
        })
        .unwrap_or(nan);
    let spread = conv.map_or(nan, |c| {
        let d: Vec<f64> = c.iter().map(|r| r.max_deformation).collect();
        let hi = d.iter().cloned().fold(f64::MIN, f64::max);
        let lo = d.iter().cloned().fold(f64::MAX, f64::min);
        (hi - lo) / hi
    });
    let convergence = map(vec![
        (
            "steps".to_string(),
            list(
                (0..REFINEMENT.len())
                    .map(|i| {
                        let r = conv.and_then(|c| c.get(i));
                        map(vec![
                            entry("elements", Tree::num(REFINEMENT[i] as f64)),
                            entry(
                                "max_deformation",
                                Tree::num(r.map_or(nan, |r| r.max_deformation)),
                            ),
                            entry("first_frequency", Tree::num(r.map_or(nan, first))),
                        ])
                    })
                    .collect(),
            ),
        ),
        entry("order_frequency", Tree::num(order)),
        entry("deformation_spread", Tree::num(spread)),
    ]);
    // Table 5 as printed: rows by quantity, columns by N (deformations in m, masses in kg).
    let by_row = |prefix: &str, g: fn(&RingResult) -> f64| {
        map(TABLE5_ROWS
            .iter()
            .map(|(row, links)| {
                entry(
                    &format!("{prefix}{row}"),
                    map(UNITS
                        .iter()
                        .map(|&n| {
                            let r = s.and_then(|s| s.ring(n, *links));
                            entry(&n.to_string(), Tree::num(r.map_or(nan, g)))
                        })
                        .collect()),
                )
            })
            .collect())
    };
    let flag = |b: Option<bool>| Tree::num(b.map_or(nan, |b| if b { 1.0 } else { 0.0 }));
    let d = |n: usize, l: Links| s.and_then(|s| s.ring(n, l)).map(|r| r.max_deformation);
    let trend = map(Links::ALL
        .iter()
        .map(|&l| {
            let grows = match (d(12, l), d(18, l), d(24, l)) {
                (Some(a), Some(b), Some(c)) => Some(a < b && b < c),
                _ => None,
            };
            let least = match (d(12, l), d(18, l), d(24, l)) {
                (Some(a), Some(b), Some(c)) => {
                    let m = a.min(b).min(c);
                    Tree::num(if m == a {
                        12.0
                    } else if m == b {
                        18.0
                    } else {
                        24.0
                    })
                }
                _ => Tree::num(nan),
            };
            entry(
                l.name(),
                map(vec![
                    entry("grows_with_units", flag(grows)),
                    entry("least_units", least),
                ]),
            )
        })
        .collect());
    let links_help = map(UNITS
        .iter()
        .map(|&n| {
            let v = match (d(n, Links::None), d(n, Links::Lower), d(n, Links::Both)) {
                (Some(a), Some(b), Some(c)) => Some(a > b && b > c),
                _ => None,
            };
            entry(&n.to_string(), flag(v))
        })
        .collect());
    map(vec![
        entry("table5", by_row("deformation_", |r| r.max_deformation)),
        entry("table5_mass", by_row("mass_", |r| r.mass)),
        entry(
            "floor",
            by_row("deformation_", |r| r.floor.unwrap_or(f64::NAN)),
        ),
        entry(
            "supported",
            by_row("deformation_", |r| r.supported.map_or(f64::NAN, |x| x.0)),
        ),
        entry(
            "floor_supported",
            by_row("deformation_", |r| r.supported.map_or(f64::NAN, |x| x.1)),
        ),
        entry("trend", trend),
        entry("links_stiffen", links_help),
        entry("rings", rings),
        entry("section", section),
        entry("deployment", deployment),
        entry("convergence", convergence),
    ])
}

/// The plugin; keeps the last study for the report.
#[derive(Default)]
pub struct StructureMeasure {
    last: Mutex<Option<Arc<StructureStudy>>>,
}

impl StructureMeasure {
    /// The study of the last run, if any.
    pub fn study(&self) -> Option<Arc<StructureStudy>> {
        self.last.lock().ok().and_then(|l| l.clone())
    }
}

impl Measurement for StructureMeasure {
    fn name(&self) -> &'static str {
        "tsdam.structure"
    }
    fn describe(&self) -> &'static str {
        "the latched TSDAM ring as a 7075-T6 frame (graphs/tsdam-ring-latched.toml): 12/18/24 units × no/lower/both horizontal links, section scaling, deployment angles, element refinement; no options"
    }
    fn shape(&self, options: &Options) -> Result<Shape, String> {
        options.unknown(&[])?;
        Ok(study_tree(None).shape("structure"))
    }
    fn run(&self, options: &Options) -> Result<Tree, String> {
        options.unknown(&[])?;
        let study = Arc::new(structure_study(&mut |_| {}).map_err(|e| e.to_string())?);
        let tree = study_tree(Some(&study));
        if let Ok(mut last) = self.last.lock() {
            *last = Some(study);
        }
        Ok(tree)
    }
}
