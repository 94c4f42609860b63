//! The step control of [`follow`], against hand-built correctors: a path on which every
//! prediction is accepted as closed, so that only the rule under test can refuse a step.

use super::*;

/// Two freedoms, the input x and a passive y. Every prediction "closes" as it is (the corrector
/// agrees exactly, in `iterations` Newton iterations); the tangent is (1, slope) with the slope
/// jumping from `before` to `after` at x = `turn_at`. Optionally the first step's corrector fails.
struct Kinked {
    before: f64,
    after: f64,
    turn_at: f64,
    iterations: usize,
    fail_first_step: bool,
    corrections: usize,
}

impl Kinked {
    fn new(before: f64, after: f64) -> Self {
        Self {
            before,
            after,
            turn_at: 0.5,
            iterations: 1,
            fail_first_step: false,
            corrections: 0,
        }
    }
}

impl Corrector for Kinked {
    type Fail = ();
    type TangentError = ();
    fn correct(&mut self, q: Vec<f64>) -> Result<(Vec<f64>, usize), (Vec<f64>, ())> {
        self.corrections += 1;
        // Call 1 closes the start; call 2 is the first step's.
        if self.fail_first_step && self.corrections == 2 {
            return Err((q, ()));
        }
        Ok((q, self.iterations))
    }
    fn tangent(&mut self, q: &[f64]) -> Result<Vec<f64>, ()> {
        let slope = if q[0] < self.turn_at {
            self.before
        } else {
            self.after
        };
        Ok(vec![1.0, slope])
    }
}

fn options(max_step: f64) -> SolverOptions {
    SolverOptions {
        max_step,
        min_step: 1e-3,
        ..SolverOptions::default()
    }
}

/// The predictor's tangent turning back (t_new · t < 0: the slope −10 becoming +10, a turn of
/// 169°), or turning by a right angle exactly (−1 to +1: t_new · t = 0, no sign to trust),
/// refuses the step even though the corrector agrees with the prediction: the step is halved
/// until it no longer crosses the kink, and then below the smallest step, where following stops
/// at the last configuration before the kink.
#[test]
fn a_tangent_that_turns_back_refuses_the_step() {
    for slope in [10.0, 1.0] {
        let mut c = Kinked::new(-slope, slope);
        match follow(
            &mut c,
            &[0.0, 0.0],
            &[screwkit_graph::FreedomId::new(0)],
            &[1.0],
            &options(10.0),
        ) {
            Err(Stopped::Step(q, None)) => {
                assert!(
                    q[0] < 0.5 && q[0] > 0.5 - 2e-3,
                    "slope ±{slope}: stopped at x = {}, the kink is at 0.5 and the smallest step 1e-3",
                    q[0]
                );
                // It followed the slope before the kink: y = −slope · x.
                assert!((q[1] + slope * q[0]).abs() < 1e-12);
            }
            Err(Stopped::Step(q, Some(()))) => panic!("the corrector never fails here (at {q:?})"),
            Err(_) => panic!("the start and its tangent are regular"),
            Ok((q, _, steps)) => {
                panic!("slope ±{slope}: crossed the turn to {q:?} in {steps} steps")
            }
        }
    }
}

/// A tangent that turns but not back (−10 to −1, 39°) passes: the path is followed to its end.
#[test]
fn a_tangent_that_turns_less_than_a_right_angle_passes() {
    let mut c = Kinked::new(-10.0, -1.0);
    let (q, _, _) = follow(
        &mut c,
        &[0.0, 0.0],
        &[screwkit_graph::FreedomId::new(0)],
        &[1.0],
        &options(10.0),
    )
    .unwrap_or_else(|_| panic!("a turn of 39° is no reversal"));
    assert_eq!(q[0], 1.0, "the last step lands on the target exactly");
}

/// After a refused step the step grows back by 1.5× per step whose corrector converged easily
/// (at most three Newton iterations), up to the largest step; a corrector that needed more
/// keeps the smaller step. Largest step 0.4 over a drive of 1, the first step refused:
/// easy: 0.2, 0.3, 0.4, then the rest (0.1), four steps; hard: five steps of 0.2.
#[test]
fn the_step_grows_back_only_after_easy_corrections() {
    for (iterations, want) in [(1, 4), (3, 4), (4, 5), (5, 5)] {
        let mut c = Kinked::new(1.0, 1.0);
        c.iterations = iterations;
        c.fail_first_step = true;
        let (q, its, steps) = follow(
            &mut c,
            &[0.0, 0.0],
            &[screwkit_graph::FreedomId::new(0)],
            &[1.0],
            &options(0.4),
        )
        .unwrap_or_else(|_| panic!("a straight path"));
        assert_eq!(q[0], 1.0);
        assert_eq!(its, iterations);
        assert_eq!(
            steps, want,
            "{iterations} Newton iterations a step: {steps} steps"
        );
    }
}
