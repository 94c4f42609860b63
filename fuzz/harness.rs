//! The fuzz harnesses, one function per cargo-fuzz target (`fuzz/fuzz_targets/*.rs`).
//!
//! Plain Rust that depends only on the screwkit crates (and num-dual, the dual numbers the
//! kinematics evaluates expressions in), so that `tests/fuzz_corpus.rs` can `#[path]`-include
//! this very file and replay the committed corpus and regressions on stable, without nightly
//! or libFuzzer. Each harness takes arbitrary bytes and panics only when a property the docs
//! promise is broken; an input the code rightly refuses is fine as long as the refusal is a
//! clean `Err` with a message (docs/graph-format.md: "never a panic").

use num_dual::{Dual2_64, Dual64, HyperDual64};
use screwkit_graph::expr::{self, Expr, ExprKind};
use screwkit_graph::{GraphError, LoopClosure, Mechanism, ParamOverride, Source, Topology};
use screwkit_interop::{Format, ImportError, Imported, InFile};
use screwkit_kinematics::{DEFAULT_RANK_TOLERANCE, Mobility};

/// The mobility harness skips mechanisms with more joints than this, so that no input takes
/// more than about 3 s in the fuzz build (0.1 s in a release build): the rank and, above all,
/// the finite-mobility probes grow fast with the size (the TSDAM ring of two units, 50
/// joints, takes 2.3 s instrumented). Every committed example but the TSDAM rings is within
/// it (the TSDAM unit has 21 joints); the rings are the kinematics crate's own tests' business.
pub const MAX_MOBILITY_JOINTS: usize = 60;

/// The same bound on freedoms (spherical joints have three each), for the same reason.
pub const MAX_MOBILITY_FREEDOMS: usize = 90;

/// The finite-mobility step runs only up to this first-order mobility: it probes every
/// first-order direction, so its cost grows with their number much faster than with the size
/// (a ring of 30 revolute joints, first-order mobility 27, takes 13 s instrumented and 0.2 s in
/// release; 10 joints, mobility 7, take 0.8 s). Above it the rank is still checked.
pub const MAX_FINITE_MOBILITY: usize = 8;

/// The graph harness builds the topology and prints the loop equations only up to this many
/// joints: printing is linear in the loop terms, which grow like the square of a chain's
/// length, and the loader itself is what that harness is for.
pub const MAX_LOOPS_JOINTS: usize = 300;

/// Lines of the form `#param NAME=VALUE` in a fuzz input are `--param` overrides. A `#` starts
/// a TOML comment, so the input stays one TOML file while the fuzzer also explores the
/// command-line override path the CLI feeds to the loader.
const OVERRIDE_PREFIX: &str = "#param ";

/// (a) The graph-file loader, on any text, with the `--param` overrides the text names.
pub fn graph(data: &[u8]) {
    let Some(source) = source(data) else { return };
    let overrides = match overrides(&source.text) {
        Ok(o) => o,
        Err(e) => return check_graph_error(&e, None),
    };
    match screwkit_graph::load(&source, &overrides) {
        Err(e) => check_graph_error(&e, Some(&source)),
        Ok(m) => {
            check_mechanism(&m);
            if m.joints.len() <= MAX_LOOPS_JOINTS {
                let topology = Topology::new(&m);
                check_topology(&m, &topology);
                // What `screwkit loops` prints in each format.
                let closure = LoopClosure::new(&m, &topology);
                assert!(!closure.to_text().is_empty());
                assert!(!closure.to_latex().is_empty());
                let _ = closure.to_json().to_string();
                let mathml = closure.to_mathml();
                assert_eq!(
                    mathml.matches("<mrow>").count(),
                    mathml.matches("</mrow>").count(),
                    "unbalanced MathML: {mathml}"
                );
            }
        }
    }
}

/// (b) The expression engine: parse, evaluate in `f64` and in dual numbers, simplify,
/// substitute, print as text, LaTeX and MathML, and re-parse the printed text.
pub fn expr(data: &[u8]) {
    let Ok(src) = std::str::from_utf8(data) else {
        return;
    };
    let e = match expr::parse(src) {
        Ok(e) => e,
        Err(err) => {
            assert!(!err.message.is_empty(), "{src:?}: empty message");
            check_span(src, &err.span, &err.message);
            return;
        }
    };
    for (name, span) in e.variables() {
        assert_eq!(&src[span], name, "{src:?}: variable span");
    }

    let value = e.eval::<f64>(&f64_var);
    if let Err(err) = &value {
        check_span(src, &err.span(), &err.to_string());
        assert!(!err.help().is_empty(), "{src:?}: {err} has no help");
    }
    // The kinematics evaluates the same trees in dual numbers for design sensitivities (and
    // the API in any num-dual type): every scalar type must take f64's branches and so give
    // f64's value, or its error, exactly.
    let duals = [
        e.eval::<Dual64>(&|v| f64_var(v).map(|x| Dual64::new(x, 1.0)))
            .map(|d| d.re),
        e.eval::<Dual2_64>(&|v| f64_var(v).map(|x| Dual2_64::new(x, 1.0, 0.0)))
            .map(|d| d.re),
        e.eval::<HyperDual64>(&|v| f64_var(v).map(|x| HyperDual64::new(x, 1.0, 1.0, 0.0)))
            .map(|d| d.re),
    ];
    for (dual, name) in duals.iter().zip(["Dual64", "Dual2_64", "HyperDual64"]) {
        assert_eq!(dual, &value, "{src:?}: f64 {value:?} but {name} {dual:?}");
    }

    // Text round trip: the printed text parses back to the same tree (spans aside).
    let text = e.to_text();
    let back =
        expr::parse(&text).unwrap_or_else(|err| panic!("{src:?} printed as {text:?}: {err}"));
    assert_eq!(
        normal(&back),
        normal(&e),
        "{src:?} printed as {text:?} re-parses to another tree"
    );
    check_latex(src, &e.to_latex());
    check_mathml(src, &e.to_mathml());

    // Simplification keeps the value of whatever evaluates, prints and re-parses to itself,
    // and is idempotent.
    let s = e.simplify();
    if value.is_ok() {
        let sv = s.eval::<f64>(&f64_var);
        assert!(
            agree(&value, &sv),
            "{src:?} simplified to {s}: {value:?} vs {sv:?}"
        );
    }
    let s_text = s.to_text();
    let s_back = expr::parse(&s_text)
        .unwrap_or_else(|err| panic!("{src:?} simplified and printed as {s_text:?}: {err}"));
    assert_eq!(normal(&s_back), normal(&s), "{src:?} → {s_text:?}");
    assert_eq!(
        normal(&s.simplify()),
        normal(&s),
        "{src:?}: simplify not idempotent"
    );
    check_latex(src, &s.to_latex());
    check_mathml(src, &s.to_mathml());

    // Substituting every variable's value leaves a constant of the same value.
    let c = e.substitute(&|v| f64_var(v).map(Expr::number));
    assert!(
        c.variables().iter().all(|(v, _)| f64_var(v).is_none()),
        "{src:?}: substitution left variables in {c}"
    );
    if value.is_ok() {
        let cv = c.eval::<f64>(&f64_var);
        assert!(agree(&value, &cv), "{src:?} → {c}: {value:?} vs {cv:?}");
    }
}

/// (c) What `screwkit mobility FILE` computes (crates/cli/commands.rs `mobility()`): load,
/// topology, the rank of the loop-closure screw matrix, then the finite-mobility analysis, and
/// the text the CLI prints from them.
pub fn mobility(data: &[u8]) {
    let Some(source) = source(data) else { return };
    let Ok(overrides) = overrides(&source.text) else {
        return;
    };
    // Refusals are the graph harness's business; here only what loads goes on.
    let Ok(m) = screwkit_graph::load(&source, &overrides) else {
        return;
    };
    if m.joints.len() > MAX_MOBILITY_JOINTS || m.freedoms() > MAX_MOBILITY_FREEDOMS {
        return;
    }
    let topology = Topology::new(&m);
    let tolerance = DEFAULT_RANK_TOLERANCE;
    let mob = match Mobility::at_reference(&m, &topology, tolerance, screwkit_kinematics::Par::Seq)
    {
        Ok(mob) => mob,
        // The CLI prints the error and exits 1 (or 2): a message is all it needs.
        Err(e) => return assert!(!e.to_string().is_empty(), "empty kinematics error"),
    };
    assert_eq!(
        (mob.joints, mob.freedoms, mob.loops),
        (m.joints.len(), m.freedoms(), topology.loops.len())
    );
    assert!(
        mob.rank <= mob.freedoms.min(6 * mob.loops),
        "rank {} of a {}×{} matrix",
        mob.rank,
        6 * mob.loops,
        mob.freedoms
    );
    assert_eq!(mob.mobility, mob.freedoms - mob.rank);
    // "never a NaN in the output" (docs/graph-format.md, Limits).
    let numbers = mob
        .singular_values
        .iter()
        .chain(&mob.smallest_kept_sigma)
        .chain(&mob.largest_dropped_sigma)
        .chain([&mob.length_scale]);
    for x in numbers {
        assert!(x.is_finite(), "non-finite number in the mobility: {mob:?}");
    }
    let _ = (mob.gap(), mob.rank_warning());
    // The CLI runs the finite-mobility step only within the dense limit (within the bounds
    // above it always is); the harness also bounds its cost.
    if !mob.within_dense_limit() || mob.mobility > MAX_FINITE_MOBILITY {
        return;
    }

    let finite = match screwkit_kinematics::singular::at_reference(&m, &topology, tolerance) {
        Ok(f) => f,
        Err(e) => return assert!(!e.to_string().is_empty(), "empty kinematics error"),
    };
    assert!(
        finite.idle_freedoms <= finite.finite,
        "{} idle freedoms but finite mobility {}",
        finite.idle_freedoms,
        finite.finite
    );
    assert!(!finite.summary().is_empty());
}

/// In a `urdf` fuzz input, the line that separates the URDF from its closure file (a TOML
/// comment line, so the closure half stays TOML; without it the input is a URDF alone).
pub const CLOSURES_SEPARATOR: &str = "\n#closures\n";

/// (d) The URDF reader, with the closure file after [`CLOSURES_SEPARATOR`]: a refusal is
/// located inside the file it names, and whatever the reader accepts the graph loader loads.
pub fn urdf(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let (model, closures) = match text.split_once(CLOSURES_SEPARATOR) {
        Some((m, c)) => (m, Some(Source::new("fuzz.closures.toml", c))),
        None => (text, None),
    };
    let model = Source::new("fuzz.urdf", model);
    let result = screwkit_interop::import(Format::Urdf, &model, closures.as_ref());
    check_import(result, &model, closures.as_ref());
}

/// (e) The MJCF reader, on any text, with the URDF harness's properties.
pub fn mjcf(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let model = Source::new("fuzz.xml", text);
    let result = screwkit_interop::import(Format::Mjcf, &model, None);
    check_import(result, &model, None);
}

fn check_import(result: Result<Imported, ImportError>, model: &Source, closures: Option<&Source>) {
    match result {
        Err(e) => {
            assert!(
                !e.message.is_empty(),
                "import error without a message: {e:?}"
            );
            assert!(!e.help.is_empty(), "import error without a hint: {e:?}");
            if let Some(span) = &e.span {
                let file = match e.file {
                    InFile::Model => model,
                    InFile::Closures => closures.expect("a closure error has a closure file"),
                };
                check_span(&file.text, span, &e.message);
            }
        }
        Ok(imported) => {
            let graph = Source::new("imported.toml", imported.toml);
            match screwkit_graph::load(&graph, &[]) {
                Ok(m) => check_mechanism(&m),
                Err(e) => panic!("an accepted import does not load: {e:?}\n{}", graph.text),
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Shared pieces

/// The CLI reads a graph file with `read_to_string`, which refuses non-UTF-8 before the loader
/// sees it, so only UTF-8 inputs are graph files.
fn source(data: &[u8]) -> Option<Source> {
    let text = std::str::from_utf8(data).ok()?;
    Some(Source::new("fuzz.toml", text))
}

fn overrides(text: &str) -> Result<Vec<ParamOverride>, GraphError> {
    text.lines()
        .filter_map(|l| l.strip_prefix(OVERRIDE_PREFIX))
        .map(ParamOverride::parse)
        .collect()
}

/// A refusal the CLI can print: a message, a hint, and a span (if any) that lies inside the
/// file on character boundaries, so that the diagnostic underlines real text.
fn check_graph_error(e: &GraphError, source: Option<&Source>) {
    assert!(!e.message.is_empty(), "error without a message: {e:?}");
    assert!(!e.help.is_empty(), "error without a hint: {e:?}");
    if let (Some(src), Some(span)) = (source, &e.span) {
        check_span(&src.text, span, &e.message);
        let _ = src.location(span.start);
    }
}

fn check_span(text: &str, span: &std::ops::Range<usize>, message: &str) {
    assert!(
        span.start <= span.end
            && span.end <= text.len()
            && text.is_char_boundary(span.start)
            && text.is_char_boundary(span.end),
        "span {span:?} of `{message}` is not a range of the {} bytes of {text:?}",
        text.len()
    );
}

fn check_mechanism(m: &Mechanism) {
    let bodies = m.bodies.len();
    assert!(
        m.ground.index() < bodies,
        "ground {} of {bodies} bodies",
        m.ground
    );
    assert!(!m.joints.is_empty(), "a mechanism without joints loaded");
    for j in &m.joints {
        let [a, b] = j.bodies.map(|b| b.index());
        assert!(a < bodies && b < bodies && a != b, "joint `{}`", j.id);
    }
    for &i in &m.inputs {
        assert!(
            i.index() < m.joints.len(),
            "input {i} of {} joints",
            m.joints.len()
        );
    }
    for p in &m.points {
        assert!(
            p.body.index() < bodies,
            "point `{}` on body {}",
            p.id,
            p.body
        );
    }
}

fn check_topology(m: &Mechanism, t: &Topology) {
    // A connected graph (the loader refuses others) has joints − bodies + 1 independent loops.
    assert_eq!(t.loops.len() + m.bodies.len(), m.joints.len() + 1);
    for l in &t.loops {
        assert!(
            l.terms
                .iter()
                .all(|term| term.joint.index() < m.joints.len())
        );
    }
}

fn check_latex(src: &str, latex: &str) {
    assert_eq!(
        latex.matches('{').count(),
        latex.matches('}').count(),
        "{src:?}: unbalanced braces in {latex}"
    );
    assert_eq!(
        latex.matches("\\left").count(),
        latex.matches("\\right").count(),
        "{src:?}: unbalanced \\left/\\right in {latex}"
    );
}

/// One element, with balanced `<mrow>`s (what the reports embed).
fn check_mathml(src: &str, mathml: &str) {
    assert!(
        mathml.starts_with('<') && mathml.ends_with('>'),
        "{src:?}: {mathml}"
    );
    assert_eq!(
        mathml.matches("<mrow>").count(),
        mathml.matches("</mrow>").count(),
        "{src:?}: unbalanced MathML {mathml}"
    );
}

/// Values for the variables an input names: a few fixed ones, names starting with `U` unknown
/// (to reach that error), and every other name one of a handful of values chosen by its bytes,
/// zeros and signs included, so that divisions by zero and domain errors are reachable.
fn f64_var(name: &str) -> Option<f64> {
    const VALUES: [f64; 8] = [0.0, 1.0, -1.0, 0.5, 2.0, -2.5, 1e-3, 1e3];
    match name {
        _ if name.starts_with('U') => None,
        "x" => Some(0.7),
        "y" => Some(-1.3),
        "k" => Some(3.0),
        "N" => Some(12.0),
        _ => {
            let h = name
                .bytes()
                .fold(0usize, |h, b| h.wrapping_mul(31).wrapping_add(b.into()));
            Some(VALUES[h % VALUES.len()])
        }
    }
}

/// Both errors, or values equal to a relative 1e-12, as the crate's proptests compare the
/// values of rewritten trees.
fn agree<E>(a: &Result<f64, E>, b: &Result<f64, E>) -> bool {
    match (a, b) {
        (Ok(a), Ok(b)) => (a - b).abs() <= 1e-12 * a.abs().max(b.abs()),
        (Err(_), Err(_)) => true,
        _ => false,
    }
}

/// The tree with spans dropped and negative literals written as negations, which is how the
/// parser reads their printed text.
fn normal(e: &Expr) -> Expr {
    let kind = match &e.kind {
        ExprKind::Number(x) if x.is_sign_negative() => {
            ExprKind::Neg(std::sync::Arc::new(Expr::number(-x)))
        }
        ExprKind::Number(_) | ExprKind::Pi | ExprKind::Var(_) => e.kind.clone(),
        ExprKind::Deg(x) => ExprKind::Deg(std::sync::Arc::new(normal(x))),
        ExprKind::Neg(x) => ExprKind::Neg(std::sync::Arc::new(normal(x))),
        ExprKind::Binary { op, lhs, rhs } => ExprKind::Binary {
            op: *op,
            lhs: std::sync::Arc::new(normal(lhs)),
            rhs: std::sync::Arc::new(normal(rhs)),
        },
        ExprKind::Call { func, args } => ExprKind::Call {
            func: *func,
            args: args.iter().map(normal).collect(),
        },
    };
    Expr::new(kind, 0..0)
}
