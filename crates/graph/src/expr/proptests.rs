//! Property tests: printing round-trips, simplification preserves values, parsing never panics.
//! A fixed seed makes every run the same cases ([`config`]); properties that can only judge
//! some cases count them and fail below a stated floor ([`check`]).

use proptest::prelude::*;
use proptest::sample::select;
use proptest::test_runner::{
    FileFailurePersistence, RngAlgorithm, RngSeed, TestCaseError, TestRunner,
};
use std::sync::atomic::{AtomicUsize, Ordering};

use super::{BinOp, Expr, ExprKind, Func, parse};
use std::sync::Arc;

fn vars(name: &str) -> Option<f64> {
    match name {
        "x" => Some(0.7),
        "y" => Some(-1.3),
        "k" => Some(3.0),
        "L1" => Some(2.5),
        "theta" => Some(0.25),
        _ => None,
    }
}

fn raw(kind: ExprKind) -> Expr {
    Expr::new(kind, 0..0)
}

fn leaf() -> impl Strategy<Value = Expr> {
    prop_oneof![
        select(vec![0.0, 1.0, -1.0, 2.0, 0.5, 3.0, -0.0, 180.0, 1e-7, 1e20]).prop_map(Expr::number),
        (-1e3..1e3f64).prop_map(Expr::number),
        any::<f64>()
            .prop_filter("finite", |x| x.is_finite())
            .prop_map(Expr::number),
        Just(Expr::pi()),
        select(vec!["x", "y", "k", "L1", "theta"]).prop_map(Expr::var),
    ]
}

/// Arbitrary trees, built without simplification so every shape occurs.
fn tree() -> impl Strategy<Value = Expr> {
    let ops = vec![BinOp::Add, BinOp::Sub, BinOp::Mul, BinOp::Div, BinOp::Pow];
    let unary_funcs: Vec<Func> = Func::ALL.into_iter().filter(|f| f.arity() == 1).collect();
    leaf().prop_recursive(6, 48, 2, move |inner| {
        prop_oneof![
            inner.clone().prop_map(|e| raw(ExprKind::Neg(Arc::new(e)))),
            inner.clone().prop_map(|e| raw(ExprKind::Deg(Arc::new(e)))),
            (select(ops.clone()), inner.clone(), inner.clone()).prop_map(|(op, a, b)| raw(
                ExprKind::Binary {
                    op,
                    lhs: Arc::new(a),
                    rhs: Arc::new(b),
                }
            )),
            (select(unary_funcs.clone()), inner.clone()).prop_map(|(func, a)| raw(
                ExprKind::Call {
                    func,
                    args: vec![a],
                }
            )),
            (inner.clone(), inner).prop_map(|(y, x)| raw(ExprKind::Call {
                func: Func::Atan2,
                args: vec![y, x],
            })),
        ]
    })
}

/// Spans dropped and negative literals written as negations, as the parser would build them.
fn normal(e: &Expr) -> Expr {
    let kind = match &e.kind {
        ExprKind::Number(x) if x.is_sign_negative() => ExprKind::Neg(Arc::new(Expr::number(-x))),
        ExprKind::Number(_) | ExprKind::Pi | ExprKind::Var(_) => e.kind.clone(),
        ExprKind::Deg(x) => ExprKind::Deg(Arc::new(normal(x))),
        ExprKind::Neg(x) => ExprKind::Neg(Arc::new(normal(x))),
        ExprKind::Binary { op, lhs, rhs } => ExprKind::Binary {
            op: *op,
            lhs: Arc::new(normal(lhs)),
            rhs: Arc::new(normal(rhs)),
        },
        ExprKind::Call { func, args } => ExprKind::Call {
            func: *func,
            args: args.iter().map(normal).collect(),
        },
    };
    raw(kind)
}

/// Equal to relative 1e-12, or both errors.
fn same<E>(a: &Result<f64, E>, b: &Result<f64, E>) -> bool {
    match (a, b) {
        (Ok(a), Ok(b)) => (a - b).abs() <= 1e-12 * a.abs().max(b.abs()),
        (Err(_), Err(_)) => true,
        _ => false,
    }
}

/// The RNG seed of every property here: CI runs are deterministic. `PROPTEST_RNG_SEED=<u64>`
/// explores other cases; a failing case is persisted next to this file
/// (`proptests.proptest-regressions`, committed) and replayed first on every run.
const SEED: u64 = 0x5c12_e0e7;

fn config(cases: u32) -> ProptestConfig {
    let mut c = ProptestConfig::with_cases(cases);
    if std::env::var_os("PROPTEST_RNG_SEED").is_none() {
        c.rng_seed = RngSeed::Fixed(SEED);
    }
    // The seed means these cases only with this generator.
    c.rng_algorithm = RngAlgorithm::ChaCha;
    c.failure_persistence = Some(Box::new(FileFailurePersistence::WithSource(
        "proptest-regressions",
    )));
    c.source_file = Some(file!());
    c
}

/// Runs `property` on `cases` generated cases. It returns whether the case exercised the
/// property (`Ok(false)`: an expression without a value, a string that does not parse).
/// Fails on a failing case, and when fewer than `floor` of the cases were exercised: a
/// property judged on no case at all would pass empty.
fn check<S>(
    what: &str,
    cases: u32,
    floor: f64,
    strategy: S,
    property: impl Fn(S::Value) -> Result<bool, TestCaseError>,
) where
    S: Strategy,
    S::Value: std::fmt::Debug,
{
    let (run, exercised) = (AtomicUsize::new(0), AtomicUsize::new(0));
    let mut runner = TestRunner::new(config(cases));
    let result = runner.run(&strategy, |value| {
        run.fetch_add(1, Ordering::Relaxed);
        if property(value)? {
            exercised.fetch_add(1, Ordering::Relaxed);
        }
        Ok(())
    });
    if let Err(e) = result {
        panic!("{what}: {e}");
    }
    let (run, exercised) = (run.into_inner(), exercised.into_inner());
    assert!(
        exercised as f64 >= floor * run as f64,
        "{what}: exercised on {exercised} of {run} cases, below the floor {floor}"
    );
}

proptest! {
    #![proptest_config(config(2000))]

    #[test]
    fn text_round_trips(e in tree()) {
        let text = e.to_text();
        let back = parse(&text).map_err(|err| TestCaseError::fail(format!("{text}: {err}")))?;
        prop_assert_eq!(normal(&back), normal(&e), "{}", text);
        let (a, b) = (e.eval::<f64>(&vars), back.eval::<f64>(&vars));
        prop_assert!(same(&a, &b), "{}: {:?} vs {:?}", text, a, b);
        // The other printers never panic and MathML is one balanced element.
        let _ = e.to_latex();
        let m = e.to_mathml();
        prop_assert!(m.starts_with('<') && m.ends_with('>'));
        prop_assert_eq!(m.matches("<mrow>").count(), m.matches("</mrow>").count());
    }

    #[test]
    fn parse_never_panics(src in any::<String>()) {
        let _ = parse(&src);
    }
}

/// Simplification keeps the value of every tree that has one ([`VALUED_FLOOR`] of them), and
/// the simplified tree re-parses to itself and is idempotent for every tree.
#[test]
fn simplify_preserves_value() {
    check("simplify", 2000, VALUED_FLOOR, tree(), |e| {
        let s = e.simplify();
        // The simplified tree prints and re-parses to itself too.
        let back = parse(&s.to_text()).map_err(|err| TestCaseError::fail(format!("{s}: {err}")))?;
        prop_assert_eq!(normal(&back), normal(&s));
        prop_assert_eq!(normal(&s.simplify()), normal(&s), "not idempotent: {}", s);
        let a = e.eval::<f64>(&vars);
        if a.is_err() {
            return Ok(false);
        }
        let b = s.eval::<f64>(&vars);
        prop_assert!(same(&a, &b), "{} → {}: {:?} vs {:?}", e, s, a, b);
        Ok(true)
    });
}

/// Substituting every variable by its value leaves a tree without variables, and a constant
/// of the same value wherever the tree has one ([`VALUED_FLOOR`] of them).
#[test]
fn substitute_preserves_value() {
    check("substitute", 2000, VALUED_FLOOR, tree(), |e| {
        let s = e.substitute(&|v| vars(v).map(Expr::number));
        prop_assert!(s.variables().is_empty());
        let a = e.eval::<f64>(&vars);
        if a.is_err() {
            return Ok(false);
        }
        prop_assert!(same(&a, &s.eval::<f64>(&|_| None)), "{} → {}", e, s);
        prop_assert!(
            same(&a.clone().map_err(|_| ()), &s.as_number().ok_or(())),
            "{} → {}",
            e,
            s
        );
        Ok(true)
    });
}

/// Strings near the grammar: random runs of its characters (which rarely parse), and printed
/// trees with one character replaced, inserted or deleted (which often still do).
fn near_expression() -> impl Strategy<Value = String> {
    let grammar = "0123456789xyk.,+-*/^() deg";
    let edit = (
        tree(),
        any::<prop::sample::Index>(),
        0..3usize,
        select(grammar.chars().collect::<Vec<_>>()),
    )
        .prop_map(|(e, at, how, c)| {
            let mut chars: Vec<char> = e.to_text().chars().collect();
            let i = at.index(chars.len() + 1);
            match how {
                0 if i < chars.len() => chars[i] = c,
                1 if i < chars.len() => {
                    chars.remove(i);
                }
                _ => chars.insert(i, c),
            }
            chars.into_iter().collect()
        });
    prop_oneof![
        "[0-9a-z_+*/^(),. eE-]{0,40}",
        "[0-9xy+*/^()., deg-]{0,60}",
        edit,
    ]
}

/// Whatever parses among near-expressions ([`PARSED_FLOOR`] of them) prints to text that
/// parses to the same value, with every variable's span on its name; nothing panics.
#[test]
fn parse_never_panics_on_near_expressions() {
    check(
        "near expressions",
        2000,
        PARSED_FLOOR,
        near_expression(),
        |src: String| {
            let Ok(e) = parse(&src) else {
                return Ok(false);
            };
            let text = e.to_text();
            let back = parse(&text)
                .map_err(|err| TestCaseError::fail(format!("{src} → {text}: {err}")))?;
            prop_assert!(
                same(&e.eval::<f64>(&vars), &back.eval::<f64>(&vars)),
                "{} → {}",
                src,
                text
            );
            for (name, span) in e.variables() {
                prop_assert_eq!(&src[span], name.as_str());
            }
            Ok(true)
        },
    );
}

/// Share of random trees that must have a value. The rest fail by domain (a root or logarithm
/// of a negative, a division by zero, an overflow from the 1e20 leaves): measured 1586 of 2000
/// with this seed, 1601–1633 with three others (p ≈ 0.8, σ ≈ 0.009), so 0.7 is far below any
/// run's spread and still judges 1400 trees.
const VALUED_FLOOR: f64 = 0.7;

/// Share of near-expressions that must parse: the random runs of grammar characters almost
/// never do, the edited printed trees about half the time. Measured 355 of 2000 with this
/// seed, 362–380 with three others (p ≈ 0.18, σ ≈ 0.009): 0.12 is about seven σ below.
const PARSED_FLOOR: f64 = 0.12;

/// One [`super::SharedEval`] over several trees that share a sub-tree (as a repeated module's
/// copies and a body's placement share theirs) gives each tree's [`Expr::eval`] bit for bit,
/// errors included, and evaluates the shared sub-tree once: the memo holds it after the first
/// tree.
#[test]
fn shared_evaluation_is_plain_evaluation() {
    let strategy = (
        tree(),
        tree(),
        select(vec![BinOp::Add, BinOp::Mul, BinOp::Pow, BinOp::Div]),
    );
    check("shared", 2000, VALUED_FLOOR, strategy, |(a, b, op)| {
        let shared = Arc::new(a);
        let other = Arc::new(b);
        let trees = [
            raw(ExprKind::Binary {
                op,
                lhs: shared.clone(),
                rhs: other.clone(),
            }),
            raw(ExprKind::Neg(shared.clone())),
            raw(ExprKind::Binary {
                op: BinOp::Pow,
                lhs: other.clone(),
                rhs: shared.clone(),
            }),
            raw(ExprKind::Deg(shared.clone())),
        ];
        let plain: Vec<_> = trees.iter().map(|e| e.eval::<f64>(&vars)).collect();
        let mut memo = super::SharedEval::new(&vars);
        for (e, want) in trees.iter().zip(&plain) {
            let got = memo.eval(e);
            prop_assert_eq!(
                got.clone().map(f64::to_bits),
                want.clone().map(f64::to_bits),
                "{}: {:?} vs {:?}",
                e,
                got,
                want
            );
        }
        let valued = shared.eval::<f64>(&vars).is_ok();
        if valued {
            prop_assert!(memo.remembers(&shared), "{} was not remembered", shared);
        }
        Ok(valued)
    });
}
