//! The clock: a warm-up, then repeats within a time budget, and the figures of the runs.
//!
//! Owns the policy (one untimed warm-up; up to `repeats` timed runs; no new run once the
//! runs so far, the warm-up included, have taken the budget; a warm-up that alone exceeds the
//! budget is the one run, marked cold) and min / median / mean / max. Not: what a run does
//! ([`super::tasks`]).

use std::time::Instant;

/// How a task is timed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Policy {
    /// Timed runs after the warm-up, at most (≥ 1).
    pub repeats: usize,
    /// Seconds after which no new run starts (per configuration and task).
    pub budget_s: f64,
}

/// The wall times of a task's runs (s), in the order they ran.
#[derive(Debug, Clone, PartialEq)]
pub struct Runs {
    /// Each timed run's wall time (s); never empty.
    pub times: Vec<f64>,
    /// The warm-up alone took the budget, so it is the one run (first-run costs included).
    pub cold: bool,
}

impl Runs {
    /// The fastest run (s): the least disturbed by other work on the machine.
    pub fn min(&self) -> f64 {
        self.times.iter().copied().fold(f64::INFINITY, f64::min)
    }

    /// The slowest run (s).
    pub fn max(&self) -> f64 {
        self.times.iter().copied().fold(0.0, f64::max)
    }

    /// The mean (s).
    pub fn mean(&self) -> f64 {
        self.times.iter().sum::<f64>() / self.times.len() as f64
    }

    /// The median (s; the mean of the two middle runs of an even count).
    pub fn median(&self) -> f64 {
        let mut t = self.times.clone();
        t.sort_by(f64::total_cmp);
        let n = t.len();
        if n % 2 == 1 {
            t[n / 2]
        } else {
            0.5 * (t[n / 2 - 1] + t[n / 2])
        }
    }

    /// The same runs with every time divided by `by` (a run of `by` steps, per step).
    pub fn per(&self, by: usize) -> Runs {
        Runs {
            times: self.times.iter().map(|t| t / by.max(1) as f64).collect(),
            cold: self.cold,
        }
    }
}

/// Time `run` under `policy`: the runs, and what the last run returned. A failing run stops
/// the timing with its error.
pub fn measure<T, E>(
    policy: Policy,
    mut run: impl FnMut() -> Result<T, E>,
) -> Result<(Runs, T), E> {
    let clock = Instant::now();
    let mut last = run()?;
    let warm = clock.elapsed().as_secs_f64();
    if warm >= policy.budget_s {
        return Ok((
            Runs {
                times: vec![warm],
                cold: true,
            },
            last,
        ));
    }
    let mut times = Vec::with_capacity(policy.repeats);
    while times.len() < policy.repeats.max(1)
        && (times.is_empty() || clock.elapsed().as_secs_f64() < policy.budget_s)
    {
        let t = Instant::now();
        last = run()?;
        times.push(t.elapsed().as_secs_f64());
    }
    Ok((Runs { times, cold: false }, last))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figures_of_odd_and_even_counts() {
        let r = Runs {
            times: vec![3.0, 1.0, 2.0],
            cold: false,
        };
        assert_eq!(
            (r.min(), r.median(), r.mean(), r.max()),
            (1.0, 2.0, 2.0, 3.0)
        );
        let r = Runs {
            times: vec![4.0, 1.0, 2.0, 3.0],
            cold: false,
        };
        assert_eq!(r.median(), 2.5);
        assert_eq!(r.per(2).times, [2.0, 0.5, 1.0, 1.5]);
    }

    #[test]
    fn repeats_a_warm_up_and_stops_at_the_budget() {
        let mut calls = 0;
        let (runs, last) = measure::<_, ()>(
            Policy {
                repeats: 4,
                budget_s: 1e9,
            },
            || {
                calls += 1;
                Ok(calls)
            },
        )
        .unwrap();
        assert_eq!((runs.times.len(), calls, last, runs.cold), (4, 5, 5, false));
        // A budget the warm-up exceeds: the warm-up is the one run.
        let (runs, _) = measure::<_, ()>(
            Policy {
                repeats: 4,
                budget_s: 0.0,
            },
            || Ok(()),
        )
        .unwrap();
        assert_eq!((runs.times.len(), runs.cold), (1, true));
        // An error stops it.
        let mut n = 0;
        let e = measure(
            Policy {
                repeats: 4,
                budget_s: 1e9,
            },
            || {
                n += 1;
                if n == 2 { Err("second") } else { Ok(()) }
            },
        );
        assert_eq!(e.unwrap_err(), "second");
    }
}
