//! The model as an OpenSeesPy script, so that a result can be checked in a well-known FE code
//! (`screwkit export FILE --opensees`; contract: structure.md, "Exports"). Pure text generation:
//! nothing here runs OpenSees, reads a file or prints.
//!
//! What the script holds, like for like with this crate's model:
//! - **Nodes**: tag = node index + 1, at the analysed configuration.
//! - **Elements**: every element is an `ElasticTimoshenkoBeam` with `-cMass` and the mass per
//!   length ρA, because it is the one elastic 3D frame element of OpenSees whose consistent mass
//!   has the rotary inertia ours has (`elasticBeamColumn -cMass` leaves it out, which shifts
//!   frequencies by about (r/L)²). Its stiffness is Przemieniecki's with Φ = 12EI/(G·Av·L²) and
//!   its mass Friedman & Kosmatka's, as in [`crate::element`]; an Euler–Bernoulli element (or a
//!   generic section without a shear coefficient) gets infinite shear areas, Φ = 0 exactly. Each
//!   element has its own `geomTransf Linear` whose vecxz is our local z axis, so OpenSees's local
//!   y = vecxz × x and z = x × y are ours.
//! - **Links**: a link without releases is `rigidLink beam` (equalDOF of all six freedoms when
//!   its nodes coincide); a joint releasing world freedoms (a revolute about a world axis: that
//!   rotation; a spherical: the three rotations) is `equalDOF` on the freedoms it holds. OpenSees
//!   ties world freedoms only, so a release along any other direction, or between nodes that do
//!   not coincide, cannot be written exactly and is refused ([`OpenSeesError`]).
//!   OpenSees's `Transformation` handler does not follow chains of constraints (a constrained
//!   node retaining another, as at the TSDAM ring's hubs, where four latched joints meet: its
//!   results were wrong by a factor 10 in frequency), so a constraint retained by a node that a
//!   full coincident tie makes move as another is written against that chain's root instead.
//! - **Supports** `fix`; **loads** one `Plain` pattern per case: nodal `load`s and self-weight as
//!   `eleLoad -beamUniform` of ρA·a in local axes (OpenSees's fixed-end forces wL/2, wL²/12 are
//!   our consistent loads); each case solved from rest (`reset` between cases).
//! - **Modes**: `eigen` (ARPACK) for the same number of modes.
//!
//! Known difference: our torsional inertia uses the polar moment Iy + Iz, OpenSees's ρJ/A·… uses
//! the torsion constant J; they are equal for tubes and solid circles, not for a generic section
//! with J ≠ Iy + Iz (the script says so in its header when that happens).
//!
//! The script prints one JSON object: per case the six displacements of every anchor and node,
//! the eigenvalues and frequencies, and its own timings.

use crate::element::BeamTheory;
use crate::error::StructureError;
use crate::model::{ElementId, Model, NodeId};
use std::fmt::Write as _;

/// Names for the script's comments and output.
#[derive(Debug, Clone, Default)]
pub struct Labels {
    /// What the model is (a title).
    pub title: String,
    /// The anchors reported in the output, each at a node.
    pub anchors: Vec<(String, NodeId)>,
    /// What each link stands for (`joint B`, `rigid body L1`), by link index; may be empty.
    pub links: Vec<String>,
}

/// Why a model cannot be written as an OpenSeesPy script.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OpenSeesError {
    #[error(
        "{what} (node {master} → node {slave}) releases the motion {motion:?} (translation; rotation), which is not along world axes: OpenSees's equalDOF ties world freedoms only"
    )]
    /// A link releases a motion that is not along one world freedom.
    Unaligned {
        /// What the link stands for (from [`Labels::links`], else `link k`).
        what: String,
        /// The master node's index.
        master: usize,
        /// The slave node's index.
        slave: usize,
        /// The released motion (translation; rotation), world axes.
        motion: [f64; 6],
    },
    #[error(
        "{what} releases motions between nodes {master} and {slave}, {distance:e} m apart: an OpenSees release needs coincident nodes"
    )]
    /// A link with releases joins nodes that are not coincident.
    Offset {
        /// What the link stands for (from [`Labels::links`], else `link k`).
        what: String,
        /// The master node's index.
        master: usize,
        /// The slave node's index.
        slave: usize,
        /// Their distance (m).
        distance: f64,
    },
    /// The model itself is invalid.
    #[error(transparent)]
    Structure(#[from] StructureError),
}

/// A number as a Python literal that reads back to the same f64 (Rust's Debug is the shortest
/// round-trip form: `3.0`, `0.1`, `1e-7`).
fn num(x: f64) -> String {
    if x.is_infinite() {
        if x > 0.0 { "INF" } else { "-INF" }.to_string()
    } else {
        format!("{x:?}")
    }
}

/// A relative tolerance on unit released motions: a world freedom is released when its unit
/// vector lies in their span to this (squared) accuracy. Roundoff in the joint screws carried
/// to the node (v + ω × p) is ~1e-16 of the model's size, far below it.
const ALIGNED: f64 = 1e-9;

/// The world freedoms (ux uy uz rx ry rz) a link releases, when its released motions span
/// exactly a set of them; `None` when they span some other subspace.
pub fn released_world_freedoms(released: &[[f64; 6]]) -> Option<[bool; 6]> {
    // Orthonormal basis of the span (modified Gram–Schmidt; add_link checked independence).
    let mut basis: Vec<[f64; 6]> = Vec::new();
    for r in released {
        let mut v = *r;
        for q in &basis {
            let d: f64 = (0..6).map(|i| v[i] * q[i]).sum();
            (0..6).for_each(|i| v[i] -= d * q[i]);
        }
        let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if n == 0.0 || !n.is_finite() {
            return None;
        }
        basis.push(v.map(|x| x / n));
    }
    // e_i lies in the span iff its projection has unit length.
    let out: [bool; 6] =
        std::array::from_fn(|i| basis.iter().map(|q| q[i] * q[i]).sum::<f64>() > 1.0 - ALIGNED);
    (out.iter().filter(|b| **b).count() == basis.len()).then_some(out)
}

fn label(labels: &Labels, link: usize) -> String {
    labels
        .links
        .get(link)
        .cloned()
        .unwrap_or_else(|| format!("link {link}"))
}

/// A Python string literal.
fn py_str(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            c if (c as u32) < 0x20 => out.push_str(&format!("\\x{:02x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// A comment line's text: no line breaks.
fn comment(s: &str) -> String {
    s.replace(['\n', '\r'], " ")
}

/// The OpenSeesPy script of `model` with `modes` lowest modes (0: none).
pub fn script(model: &Model, labels: &Labels, modes: usize) -> Result<String, OpenSeesError> {
    let tag = |n: NodeId| n.0 + 1;
    let size = model
        .nodes
        .iter()
        .flat_map(|p| p.iter())
        .fold(1.0f64, |a, x| a.max(x.abs()));
    let mut s = String::new();
    let w = &mut s;
    let generic_torsion = model.elements.iter().any(|e| {
        matches!(e.section, crate::section::Section::Generic { .. })
            && (e.section.torsion_constant() - e.section.polar_moment()).abs()
                > 1e-12 * e.section.polar_moment()
    });
    writeln!(
        w,
        "#!/usr/bin/env python3\n\"\"\"OpenSeesPy model of {}, written by `screwkit export --opensees`.",
        comment(&labels.title).replace('\\', "/").replace('"', "'")
    )
    .ok();
    writeln!(
        w,
        "\nThe same 3D frame that `screwkit structure` analyses: {} nodes, {} elements \
         (ElasticTimoshenkoBeam, consistent mass),\n{} links (equalDOF / rigidLink), {} supports, \
         {} load cases, {modes} modes.\nRun it with python3 (pip install openseespy; on Debian also \
         apt-get install libblas3 liblapack3):\nit prints one JSON object: per case the displacements \
         ux uy uz rx ry rz of every anchor and node,\nthe eigenvalues (rad²/s²) and frequencies (Hz), \
         and its timings (s). SI units, world axes.",
        model.nodes.len(),
        model.elements.len(),
        model.links.len(),
        model.supports.len(),
        model.cases.len()
    )
    .ok();
    if generic_torsion {
        writeln!(
            w,
            "\nNote: some generic sections have J != Iy + Iz; OpenSees's torsional inertia uses J, \
             screwkit's the polar moment Iy + Iz,\nso torsional modes differ slightly."
        )
        .ok();
    }
    writeln!(
        w,
        "\"\"\"\n\nimport json\nimport math\nimport sys\nimport time\n"
    )
    .ok();
    writeln!(
        w,
        "try:\n    import openseespy.opensees as ops\nexcept ImportError as e:\n    \
         sys.exit(f\"this script needs OpenSeesPy ({{e}}): pip install openseespy; on Debian also \
         apt-get install libblas3 liblapack3\")\n"
    )
    .ok();
    writeln!(w, "TITLE = {}", py_str(&labels.title)).ok();
    writeln!(w, "MODES = {modes}").ok();
    writeln!(
        w,
        "INF = float(\"inf\")  # shear area of an element rigid in shear: Φ = 0, Euler–Bernoulli\n"
    )
    .ok();

    writeln!(
        w,
        "# tag, x, y, z (m); tag = screwkit's node index + 1\nNODES = ["
    )
    .ok();
    for (i, p) in model.nodes.iter().enumerate() {
        writeln!(
            w,
            "    ({}, {}, {}, {}),",
            i + 1,
            num(p.x),
            num(p.y),
            num(p.z)
        )
        .ok();
    }
    writeln!(w, "]\n").ok();

    writeln!(w, "# node, fixed ux uy uz rx ry rz (1: fixed)\nFIXES = [").ok();
    for (n, f) in &model.supports {
        let flags: Vec<String> = f.iter().map(|b| u8::from(*b).to_string()).collect();
        writeln!(w, "    ({}, {}),", tag(*n), flags.join(", ")).ok();
    }
    writeln!(w, "]\n").ok();

    // OpenSees's Transformation handler does not follow a chain of constraints (a constrained
    // node that is the retained node of another). A link that ties all six freedoms of two
    // coincident nodes makes its slave move exactly as its master (same point, same six
    // freedoms), so every constraint retained by such a slave (equalDOF or rigidLink) is written
    // against the root of its chain of full ties instead: the same constraint, without the chain.
    let coincident_link = |l: &crate::model::Link| {
        (model.nodes[l.slave.0] - model.nodes[l.master.0]).norm() <= 1e-12 * size
    };
    let mut tied_to: Vec<Option<NodeId>> = vec![None; model.nodes.len()];
    for l in &model.links {
        if l.released.is_empty() && coincident_link(l) {
            tied_to[l.slave.0] = Some(l.master);
        }
    }
    let root = |mut n: NodeId| {
        // Links form no cycle (the freedom map refuses one), so the chain ends.
        for _ in 0..model.nodes.len() {
            match tied_to[n.0] {
                Some(m) => n = m,
                None => break,
            }
        }
        n
    };
    let (mut equal, mut rigid) = (Vec::new(), Vec::new());
    for (k, l) in model.links.iter().enumerate() {
        let what = label(labels, k);
        let distance = (model.nodes[l.slave.0] - model.nodes[l.master.0]).norm();
        let coincident = distance <= 1e-12 * size;
        let (m, sl) = (tag(root(l.master)), tag(l.slave));
        if l.released.is_empty() && !coincident {
            rigid.push(format!("    ({m}, {sl}),  # {}", comment(&what)));
            continue;
        }
        if !coincident {
            return Err(OpenSeesError::Offset {
                what,
                master: l.master.0,
                slave: l.slave.0,
                distance,
            });
        }
        let free = released_world_freedoms(&l.released).ok_or_else(|| {
            let motion = *l
                .released
                .iter()
                .find(|r| released_world_freedoms(&[**r]).is_none())
                .unwrap_or(&l.released[0]);
            OpenSeesError::Unaligned {
                what: what.clone(),
                master: l.master.0,
                slave: l.slave.0,
                motion,
            }
        })?;
        let held: Vec<String> = (0..6)
            .filter(|d| !free[*d])
            .map(|d| (d + 1).to_string())
            .collect();
        let freed: Vec<&str> = (0..6)
            .filter(|d| free[*d])
            .map(|d| crate::DOF_NAMES[d])
            .collect();
        let note = if freed.is_empty() {
            String::new()
        } else {
            format!(", releases {}", freed.join(" "))
        };
        if held.is_empty() {
            continue; // releases everything: the nodes are independent
        }
        equal.push(format!(
            "    ({m}, {sl}, ({},)),  # {}{note}",
            held.join(", "),
            comment(&what)
        ));
    }
    writeln!(
        w,
        "# retained node, constrained node, world freedoms tied (1-6: ux uy uz rx ry rz)\nEQUAL_DOFS = ["
    )
    .ok();
    equal.iter().for_each(|l| writeln!(w, "{l}").unwrap());
    writeln!(
        w,
        "]\n\n# retained node, constrained node: the constrained node follows the retained one's \
         rigid motion\nRIGID_LINKS = ["
    )
    .ok();
    rigid.iter().for_each(|l| writeln!(w, "{l}").unwrap());
    writeln!(w, "]\n").ok();

    writeln!(
        w,
        "# tag, node i, node j, E, G, A, J, Iy, Iz, Avy, Avz (Pa, m², m⁴), vecxz (our local z), \
         mass per length ρA (kg/m)\nELEMENTS = ["
    )
    .ok();
    let mut frames = Vec::with_capacity(model.elements.len());
    for (i, e) in model.elements.iter().enumerate() {
        let f = model.frame(ElementId(i))?;
        let sec = &e.section;
        let shear = match (e.theory, sec.shear_coefficient(e.material.nu)) {
            (BeamTheory::Timoshenko, Some(kappa)) => kappa * sec.area(),
            _ => f64::INFINITY,
        };
        let z = f.rotation.row(2);
        let row = [
            e.material.e,
            e.material.shear_modulus(),
            sec.area(),
            sec.torsion_constant(),
            sec.iy(),
            sec.iz(),
            shear,
            shear,
            z[0],
            z[1],
            z[2],
            e.material.rho * sec.area(),
        ];
        let row: Vec<String> = row.iter().map(|x| num(*x)).collect();
        writeln!(
            w,
            "    ({}, {}, {}, {}),",
            i + 1,
            tag(e.nodes[0]),
            tag(e.nodes[1]),
            row.join(", ")
        )
        .ok();
        frames.push(f);
    }
    writeln!(w, "]\n").ok();

    writeln!(
        w,
        "# per case: nodal loads (node, Fx Fy Fz in N, Mx My Mz in N m, world) and self-weight as \
         uniform element loads\n# (element, wy wz wx in N/m, local axes: ρA times the acceleration)\nCASES = ["
    )
    .ok();
    for c in &model.cases {
        writeln!(w, "    {{\"case\": {}, \"nodal\": [", py_str(&c.name)).ok();
        for l in &c.nodal {
            let v = [
                l.force.x, l.force.y, l.force.z, l.moment.x, l.moment.y, l.moment.z,
            ];
            let v: Vec<String> = v.iter().map(|x| num(*x)).collect();
            writeln!(w, "        ({}, {}),", tag(l.node), v.join(", ")).ok();
        }
        writeln!(w, "    ], \"uniform\": [").ok();
        if let Some(a) = c.acceleration.filter(|a| a.norm() > 0.0) {
            for (i, (e, f)) in model.elements.iter().zip(&frames).enumerate() {
                let q = f.rotation * (a * (e.material.rho * e.section.area()));
                writeln!(
                    w,
                    "        ({}, {}, {}, {}),",
                    i + 1,
                    num(q.y),
                    num(q.z),
                    num(q.x)
                )
                .ok();
            }
        }
        writeln!(w, "    ]}},").ok();
    }
    writeln!(w, "]\n").ok();

    writeln!(w, "# anchor id: node\nANCHORS = {{").ok();
    for (id, n) in &labels.anchors {
        writeln!(w, "    {}: {},", py_str(id), tag(*n)).ok();
    }
    writeln!(w, "}}\n").ok();
    w.push_str(DRIVER);
    Ok(s)
}

/// The part of the script that builds and analyses the model from the tables above.
const DRIVER: &str = r#"
def fail(what):
    sys.exit(f"{TITLE}: OpenSees {what} failed (see its messages above)")


def build():
    ops.wipe()
    ops.model("basic", "-ndm", 3, "-ndf", 6)
    for tag, x, y, z in NODES:
        ops.node(tag, x, y, z)
    for node, *fixed in FIXES:
        ops.fix(node, *fixed)
    for retained, constrained, dofs in EQUAL_DOFS:
        ops.equalDOF(retained, constrained, *dofs)
    for retained, constrained in RIGID_LINKS:
        ops.rigidLink("beam", retained, constrained)
    for tag, i, j, e, g, a, jx, iy, iz, avy, avz, vx, vy, vz, mass in ELEMENTS:
        ops.geomTransf("Linear", tag, vx, vy, vz)
        ops.element("ElasticTimoshenkoBeam", tag, i, j, e, g, a, jx, iy, iz, avy, avz, tag,
                    "-mass", mass, "-cMass")


def analysis_setup(system):
    ops.constraints("Transformation")  # exact multi-point constraints, no penalty
    ops.numberer("RCM")
    ops.system(system)


def static(number, case):
    ops.timeSeries("Constant", number)
    ops.pattern("Plain", number, number)
    for node, *values in case["nodal"]:
        ops.load(node, *values)
    for element, wy, wz, wx in case["uniform"]:
        ops.eleLoad("-ele", element, "-type", "-beamUniform", wy, wz, wx)
    analysis_setup("UmfPack")
    ops.integrator("LoadControl", 1.0)
    ops.algorithm("Linear")
    ops.analysis("Static")
    if ops.analyze(1) != 0:
        fail(f"static analysis of case {case['case']!r}")
    nodes = {tag: ops.nodeDisp(tag) for tag, *_ in NODES}
    ops.remove("loadPattern", number)
    ops.wipeAnalysis()
    ops.reset()
    return {"case": case["case"],
            "anchors": {a: {"displacement": nodes[n][:3], "rotation": nodes[n][3:]}
                        for a, n in ANCHORS.items()},
            "nodes": {str(t): d for t, d in nodes.items()}}


def modal():
    analysis_setup("BandGen")
    values = ops.eigen(MODES)
    if not isinstance(values, list) or len(values) != MODES:
        fail("eigen")
    ops.wipeAnalysis()
    return [{"eigenvalue": v, "frequency": math.sqrt(max(v, 0.0)) / (2.0 * math.pi)} for v in values]


def main():
    t0 = time.perf_counter()
    build()
    t1 = time.perf_counter()
    cases = [static(k + 1, c) for k, c in enumerate(CASES)]
    t2 = time.perf_counter()
    modes = modal() if MODES > 0 else []
    t3 = time.perf_counter()
    print(json.dumps({"mechanism": TITLE, "opensees": ops.version(), "nodes": len(NODES),
                      "elements": len(ELEMENTS), "cases": cases, "modes": modes,
                      "time_s": {"build": t1 - t0, "static": t2 - t1, "modal": t3 - t2,
                                 "total": t3 - t0}}))


if __name__ == "__main__":
    main()
"#;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn released_freedoms_are_recognised_only_along_world_axes() {
        let ry = [0.0, 0.0, 0.0, 0.0, 1.0, 0.0];
        assert_eq!(
            released_world_freedoms(&[ry]),
            Some([false, false, false, false, true, false])
        );
        // A spherical's three rotations given in a rotated basis still span rx ry rz.
        let (c, s) = (0.6f64, 0.8f64);
        let rot = [
            [0.0, 0.0, 0.0, c, s, 0.0],
            [0.0, 0.0, 0.0, -s, c, 0.0],
            [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
        ];
        assert_eq!(
            released_world_freedoms(&rot),
            Some([false, false, false, true, true, true])
        );
        // A rotation about (0.6, 0.8, 0) alone is not a set of world freedoms; nor a screw.
        assert_eq!(released_world_freedoms(&rot[..1]), None);
        assert_eq!(
            released_world_freedoms(&[[0.0, 0.0, 0.01, 0.0, 0.0, 1.0]]),
            None
        );
    }

    #[test]
    fn numbers_read_back_exactly() {
        for x in [0.1, 1e-7, 71.7e9, -2.5e-300, 3.0, 1.0 / 3.0] {
            assert_eq!(num(x).parse::<f64>().unwrap(), x);
        }
        assert_eq!(num(f64::INFINITY), "INF");
    }
}
