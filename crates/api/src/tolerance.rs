//! `tolerance`: how manufacturing errors in the design params scatter the named points.
//!
//! Each param given a standard deviation σ_k is an independent normal error of its value. At a
//! configuration solved with the inputs held (the same configuration `solve --set` gives), a
//! point's position moves by s_k = ∂x/∂p_k per unit error: the exact design sensitivity (dual
//! numbers, crates/kinematics/src/sensitivity.rs), with the params whose expressions use p_k
//! following it. To first order the position's covariance is
//!
//!   Σ = Σ_k σ_k² s_k s_kᵀ,
//!
//! and a Monte Carlo beside it re-solves N designs with every p_k drawn from N(p_k, σ_k²) (the
//! geometry re-evaluated from the file's expressions, the position corrected by Newton from the
//! nominal configuration with the inputs at the same values) and gives the sample mean and
//! covariance. For small σ the two agree within the sampling error; where they do not, the
//! response is nonlinear over ±σ (or the mechanism cannot follow the error at all, a failed
//! sample).
//!
//! Sample `i` of seed `S` is drawn from its own generator (xoshiro256++ seeded from S and i), so
//! a run split across threads or Dask workers gives exactly the samples of a run in one piece.
//!
//! Owns: the σ given as `NAME=VALUE` (a length or angle with its unit), the covariance, the
//! samples and their statistics, the JSON. Not: the sensitivities and the position solver
//! (crates/kinematics), the distribution across machines (the Python package's Dask client).

use crate::Error;
use crate::load::kinematics_error;
use nalgebra::{Matrix3, Vector3};
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use rand_distr::{Distribution, StandardNormal};
use screwkit_graph::{Mechanism, Source};
use screwkit_kinematics::model::{Geometry, body_poses};
use screwkit_kinematics::{Kinematics, KinematicsError, Sensitivity};
use serde::Serialize;

/// One param's standard deviation, from `NAME=VALUE` (`L1=0.1 mm`, `alpha=0.05 deg`).
pub fn sigma(text: &str) -> Result<(String, f64), Error> {
    let (name, value) = crate::solve::assignment(text, "--sigma")?;
    if !(value.is_finite() && value > 0.0) {
        return Err(Error::input(
            format!("`--sigma {text}`: a standard deviation must be positive and finite"),
            "write it as `--sigma L1=0.1mm`: the param's name and one standard deviation of its \
             manufacturing error",
        ));
    }
    Ok((name, value))
}

/// One toleranced param.
#[derive(Debug, Clone, Serialize)]
pub struct ToleratedParam {
    /// As named in the file.
    pub name: String,
    /// Its nominal value (SI units).
    pub value: f64,
    /// The standard deviation of its error (SI units).
    pub sigma: f64,
    /// The params that follow it through their expressions (itself first).
    pub dependents: Vec<String>,
}

/// The first-order scatter of one point.
#[derive(Debug, Clone, Serialize)]
pub struct PointTolerance {
    /// The point's id.
    pub point: String,
    /// Its nominal position (m, ground frame).
    pub position: [f64; 3],
    /// Σ = Σ_k σ_k² s_k s_kᵀ (m²).
    pub covariance: [[f64; 3]; 3],
    /// √Σ_xx, √Σ_yy, √Σ_zz (m).
    pub std: [f64; 3],
    /// √trace Σ: the root-mean-square distance from the nominal position (m).
    pub rms_distance: f64,
    /// σ_k s_k of each param, in the order of [`Tolerance::params`]: the one-σ displacement it
    /// alone causes (m).
    pub contributions: Vec<[f64; 3]>,
}

/// What a tolerance analysis is asked, as the command line writes it (the Python package
/// passes the same texts).
#[derive(Debug, Clone, Default)]
pub struct Request {
    /// `NAME=SIGMA` per toleranced param.
    pub sigma: Vec<String>,
    /// `J=V` per input.
    pub set: Vec<String>,
    /// The inputs (default: the file's `[input]`, else the joints `set` names).
    pub input: Vec<String>,
    /// The points (default: all).
    pub points: Vec<String>,
}

impl Request {
    /// The analysis of `m` (read from `source`) this asks for.
    pub fn analyse(&self, m: &Mechanism, source: &Source) -> Result<Tolerance, Error> {
        let sigmas = self
            .sigma
            .iter()
            .map(|s| sigma(s))
            .collect::<Result<Vec<_>, _>>()?;
        let sets = self
            .set
            .iter()
            .map(|s| crate::solve::assignment(s, "--set"))
            .collect::<Result<Vec<_>, _>>()?;
        let topology = screwkit_graph::Topology::new(m);
        let mut k = Kinematics::new(m, &topology).map_err(|e| kinematics_error(e, source))?;
        crate::solve::choose_inputs(&mut k, &self.input, &sets, source)?;
        let targets = crate::solve::per_input(&k, &sets, "--set", source)?;
        Tolerance::new(m, k, &targets, &sigmas, &self.points, source)
    }
}

/// A tolerance analysis at one configuration: the nominal solve and the sensitivities.
pub struct Tolerance {
    kinematics: Kinematics,
    mechanism: Mechanism,
    nominal: Vec<f64>,
    targets: Vec<f64>,
    point_index: Vec<usize>,
    /// The toleranced params, in the order given.
    pub params: Vec<ToleratedParam>,
    /// The first-order scatter of each asked point, in the order asked.
    pub points: Vec<PointTolerance>,
    /// The closure residual of the nominal solve.
    pub residual: f64,
}

impl Tolerance {
    /// Solve `m` (with `k`'s inputs) at `targets`, one value per input, and the first-order
    /// scatter of `points` (every point of the file when empty) under the errors `sigmas`.
    pub fn new(
        m: &Mechanism,
        k: Kinematics,
        targets: &[f64],
        sigmas: &[(String, f64)],
        points: &[String],
        source: &Source,
    ) -> Result<Self, Error> {
        if sigmas.is_empty() {
            return Err(Error::input(
                format!("{}: no param has a tolerance", source.name),
                "give each toleranced param's standard deviation, e.g. `--sigma L1=0.1mm` \
                 (repeat for several)",
            ));
        }
        let point_index = point_indices(&k, points, source)?;
        let config = k
            .position(&k.reference(), targets)
            .map_err(|e| kinematics_error(e, source))?;
        let zeros = vec![0.0; k.inputs.len()];
        let state = k
            .motion(&config.q, &zeros, &zeros)
            .map_err(|e| kinematics_error(e, source))?;
        let mut params = Vec::with_capacity(sigmas.len());
        let mut sensitivities: Vec<Sensitivity> = Vec::with_capacity(sigmas.len());
        for (name, sigma) in sigmas {
            let Some(p) = m.param(name) else {
                return Err(Error::input(
                    format!(
                        "{}: `--sigma {name}=…`: the file has no param `{name}`",
                        source.name
                    ),
                    format!(
                        "the params of this file are: {}",
                        screwkit_kinematics::param_names(m)
                    ),
                ));
            };
            if params.iter().any(|q: &ToleratedParam| q.name == *name) {
                return Err(Error::input(
                    format!("{}: `--sigma {name}=…` is given twice", source.name),
                    "give each param one standard deviation",
                ));
            }
            let s = k
                .sensitivity(m, &state, name)
                .map_err(|e| crate::solve::sensitivity_error(e, source))?;
            params.push(ToleratedParam {
                name: name.clone(),
                value: p.value,
                sigma: *sigma,
                dependents: s.dependents.clone(),
            });
            sensitivities.push(s);
        }
        check_independent(&params, source)?;
        let first = first_order(&k, &state.points, &point_index, &params, &sensitivities);
        Ok(Self {
            kinematics: k,
            mechanism: m.clone(),
            nominal: config.q,
            targets: targets.to_vec(),
            point_index,
            params,
            points: first,
            residual: config.residual,
        })
    }

    /// Sample `index` of the Monte Carlo with `seed`: the positions of the asked points (in
    /// order) for one design drawn at random, or why that design could not be solved.
    pub fn sample(&self, seed: u64, index: u64) -> Result<Vec<[f64; 3]>, String> {
        let mut rng = sample_rng(seed, index);
        let drawn: Vec<(usize, f64)> = self
            .params
            .iter()
            .map(|p| {
                let z: f64 = StandardNormal.sample(&mut rng);
                let i = self.param_position(&p.name);
                (i, p.value + p.sigma * z)
            })
            .collect();
        let values = self
            .mechanism
            .param_values::<f64>(&|param| {
                drawn
                    .iter()
                    .find_map(|&(i, v)| (self.mechanism.params[i].name == param.name).then_some(v))
            })
            .map_err(|e| e.message.clone())?;
        let geometry = Geometry::new(&self.mechanism, &values).map_err(|e| e.to_string())?;
        let mut k = self.kinematics.clone();
        k.geometry = geometry;
        let config = k
            .position(&self.nominal, &self.targets)
            .map_err(|e: KinematicsError| e.to_string())?;
        let poses = body_poses(&k.model, &k.geometry, &config.q);
        Ok(self
            .point_index
            .iter()
            .map(|&i| {
                let x = poses[k.model.point_body[i]].transform_point(&k.geometry.points[i]);
                [x.x, x.y, x.z]
            })
            .collect())
    }

    /// Samples `start..end` of the Monte Carlo with `seed`, on `workers` threads (each sample
    /// the same whatever the split).
    pub fn samples(
        &self,
        seed: u64,
        range: std::ops::Range<u64>,
        workers: usize,
    ) -> Vec<Result<Vec<[f64; 3]>, String>> {
        let indices: Vec<u64> = range.collect();
        let workers = workers.clamp(1, indices.len().max(1));
        let chunk = indices.len().div_ceil(workers).max(1);
        std::thread::scope(|scope| {
            let handles: Vec<_> = indices
                .chunks(chunk)
                .map(|part| {
                    let handle = scope.spawn(move || {
                        part.iter()
                            .map(|&i| self.sample(seed, i))
                            .collect::<Vec<_>>()
                    });
                    (part.len(), handle)
                })
                .collect();
            handles
                .into_iter()
                .flat_map(|(n, h)| {
                    // A worker that panicked leaves its samples failed, never missing.
                    h.join().unwrap_or_else(|_| {
                        vec![Err("internal error: a worker thread panicked".to_string()); n]
                    })
                })
                .collect()
        })
    }

    /// The ids of the asked points, in order.
    pub fn point_ids(&self) -> Vec<String> {
        self.points.iter().map(|p| p.point.clone()).collect()
    }

    /// The statistics of `results` (samples `0..results.len()` of `seed`, in order).
    pub fn statistics(&self, seed: u64, results: &[Result<Vec<[f64; 3]>, String>]) -> MonteCarlo {
        statistics(&self.point_ids(), &self.points, seed, results)
    }

    /// The Monte Carlo of `screwkit tolerance --samples N`: designs `0..samples` of `seed` on
    /// `workers` threads (every core when `None`), in blocks of 64 per worker, `progress`
    /// told the designs done after each block, and their statistics.
    pub fn monte_carlo(
        &self,
        seed: u64,
        samples: u64,
        workers: Option<usize>,
        mut progress: impl FnMut(u64),
    ) -> MonteCarlo {
        let workers = workers.unwrap_or_else(|| {
            std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
        });
        let block = 64 * workers as u64;
        let mut results = Vec::with_capacity(samples as usize);
        let mut start = 0;
        while start < samples {
            let end = (start + block).min(samples);
            results.extend(self.samples(seed, start..end, workers));
            progress(end);
            start = end;
        }
        self.statistics(seed, &results)
    }

    /// The text `screwkit tolerance` prints, headed by `file` (as the user named it): each
    /// param's σ, each point's first-order scatter and the move of each param's 1σ (mm), and
    /// the Monte Carlo beside them when run.
    pub fn to_text(&self, file: &str, mc: Option<&MonteCarlo>) -> String {
        text(file, self, mc)
    }

    fn param_position(&self, name: &str) -> usize {
        self.mechanism
            .params
            .iter()
            .position(|p| p.name == name)
            .expect("checked in Tolerance::new")
    }
}

/// The statistics of a Monte Carlo run.
#[derive(Debug, Clone, Serialize)]
pub struct MonteCarlo {
    /// Designs drawn.
    pub samples: u64,
    /// The seed.
    pub seed: u64,
    /// Designs that could not be solved (their errors are listed, at most 10).
    pub failed: u64,
    /// The first failures' messages.
    pub failures: Vec<String>,
    /// Per asked point, in order: mean and sample covariance (divisor n − 1).
    pub points: Vec<PointSample>,
}

/// The Monte Carlo statistics of one point.
#[derive(Debug, Clone, Serialize)]
pub struct PointSample {
    /// The point's id.
    pub point: String,
    /// The sample mean of its position (m).
    pub mean: [f64; 3],
    /// The sample covariance (m², divisor n − 1).
    pub covariance: [[f64; 3]; 3],
    /// Standard deviations along x, y, z (m).
    pub std: [f64; 3],
    /// Root-mean-square distance from the nominal position (m).
    pub rms_distance: f64,
}

/// Mean and sample covariance of each point over the successful samples.
pub fn statistics(
    point_ids: &[String],
    nominal: &[PointTolerance],
    seed: u64,
    results: &[Result<Vec<[f64; 3]>, String>],
) -> MonteCarlo {
    let ok: Vec<&Vec<[f64; 3]>> = results.iter().filter_map(|r| r.as_ref().ok()).collect();
    let failures: Vec<String> = results
        .iter()
        .filter_map(|r| r.as_ref().err().cloned())
        .take(10)
        .collect();
    let n = ok.len() as f64;
    let points = point_ids
        .iter()
        .enumerate()
        .map(|(i, id)| {
            let xs: Vec<Vector3<f64>> = ok.iter().map(|s| Vector3::from(s[i])).collect();
            let mean = xs.iter().fold(Vector3::zeros(), |a, x| a + x) / n.max(1.0);
            let cov = xs.iter().fold(Matrix3::zeros(), |a, x| {
                a + (x - mean) * (x - mean).transpose()
            }) / (n - 1.0).max(1.0);
            let nominal_x = Vector3::from(nominal[i].position);
            let msd = xs
                .iter()
                .map(|x| (x - nominal_x).norm_squared())
                .sum::<f64>()
                / n.max(1.0);
            PointSample {
                point: id.clone(),
                mean: mean.into(),
                covariance: matrix(&cov),
                std: [cov[(0, 0)].sqrt(), cov[(1, 1)].sqrt(), cov[(2, 2)].sqrt()],
                rms_distance: msd.sqrt(),
            }
        })
        .collect();
    MonteCarlo {
        samples: results.len() as u64,
        seed,
        failed: (results.len() - ok.len()) as u64,
        failures,
        points,
    }
}

/// What `screwkit tolerance --json` prints (docs/tolerance.md): the solved inputs, the closure
/// residual, the toleranced params, the first-order scatter and the Monte Carlo beside it.
#[derive(Debug, Serialize)]
pub struct ToleranceDocument<'a> {
    inputs: serde_json::Map<String, serde_json::Value>,
    residual: f64,
    params: &'a [ToleratedParam],
    first_order: &'a [PointTolerance],
    monte_carlo: Option<&'a MonteCarlo>,
}

impl<'a> ToleranceDocument<'a> {
    /// The document of a first-order analysis and, if run, its Monte Carlo.
    pub fn new(t: &'a Tolerance, monte_carlo: Option<&'a MonteCarlo>) -> Self {
        let k = &t.kinematics;
        ToleranceDocument {
            inputs: k
                .inputs
                .iter()
                .zip(&t.targets)
                .map(|(&f, &v)| (k.model.freedoms[f].label.clone(), serde_json::json!(v)))
                .collect(),
            residual: t.residual,
            params: &t.params,
            first_order: &t.points,
            monte_carlo,
        }
    }
}

/// The JSON value of [`ToleranceDocument`].
pub fn tolerance_json(t: &Tolerance, monte_carlo: Option<&MonteCarlo>) -> serde_json::Value {
    serde_json::to_value(ToleranceDocument::new(t, monte_carlo))
        .expect("a tolerance document serialises")
}

/// A σ'd param may not follow another σ'd one: the first-order and the sampled model would
/// then disagree about whether it follows (a sample pins both).
fn check_independent(params: &[ToleratedParam], source: &Source) -> Result<(), Error> {
    for a in params {
        for b in params {
            if a.name != b.name && a.dependents.contains(&b.name) {
                return Err(Error::input(
                    format!(
                        "{}: `{}` follows `{}` through its expression, and both have a tolerance",
                        source.name, b.name, a.name
                    ),
                    format!(
                        "the errors are independent: give σ to `{}` (and `{}` follows it), or to \
                         params that do not depend on each other",
                        a.name, b.name
                    ),
                ));
            }
        }
    }
    Ok(())
}

fn point_indices(k: &Kinematics, points: &[String], source: &Source) -> Result<Vec<usize>, Error> {
    let ids = &k.model.point_ids;
    if ids.is_empty() {
        return Err(Error::input(
            format!("{}: the file names no points", source.name),
            "add a [[point]] table (id, body, at) for each position whose scatter you want",
        ));
    }
    if points.is_empty() {
        return Ok((0..ids.len()).collect());
    }
    points
        .iter()
        .map(|p| {
            ids.iter().position(|id| id == p).ok_or_else(|| {
                Error::input(
                    format!(
                        "{}: `--point {p}`: the file has no point `{p}`",
                        source.name
                    ),
                    format!("the points of this file are: {}", ids.join(", ")),
                )
            })
        })
        .collect()
}

fn first_order(
    k: &Kinematics,
    positions: &[screwkit_kinematics::PointMotion],
    point_index: &[usize],
    params: &[ToleratedParam],
    sensitivities: &[Sensitivity],
) -> Vec<PointTolerance> {
    point_index
        .iter()
        .map(|&i| {
            let contributions: Vec<Vector3<f64>> = params
                .iter()
                .zip(sensitivities)
                .map(|(p, s)| s.points[i].position * p.sigma)
                .collect();
            let cov = contributions
                .iter()
                .fold(Matrix3::zeros(), |a, c| a + c * c.transpose());
            PointTolerance {
                point: k.model.point_ids[i].clone(),
                position: positions[i].position.into(),
                covariance: matrix(&cov),
                std: [cov[(0, 0)].sqrt(), cov[(1, 1)].sqrt(), cov[(2, 2)].sqrt()],
                rms_distance: cov.trace().sqrt(),
                contributions: contributions.iter().map(|c| (*c).into()).collect(),
            }
        })
        .collect()
}

fn matrix(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
    [
        [m[(0, 0)], m[(0, 1)], m[(0, 2)]],
        [m[(1, 0)], m[(1, 1)], m[(1, 2)]],
        [m[(2, 0)], m[(2, 1)], m[(2, 2)]],
    ]
}

/// The generator of sample `index`: its own stream, so samples do not depend on the split.
fn sample_rng(seed: u64, index: u64) -> Xoshiro256PlusPlus {
    // SplitMix64 of (seed, index): distinct, well-mixed seeds for neighbouring indices.
    let mut z = seed ^ index.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    Xoshiro256PlusPlus::seed_from_u64(z ^ (z >> 31))
}

fn text(file: &str, t: &Tolerance, mc: Option<&MonteCarlo>) -> String {
    use std::fmt::Write;
    let mm = |x: f64| x * 1e3;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{file}: first-order scatter (closure residual {:.1e})",
        t.residual
    );
    for p in &t.params {
        let follow = if p.dependents.len() > 1 {
            format!(" (followed by {})", p.dependents[1..].join(", "))
        } else {
            String::new()
        };
        let _ = writeln!(
            s,
            "  σ({}) = {:.4e} about {:.6}{follow}",
            p.name, p.sigma, p.value
        );
    }
    for (i, p) in t.points.iter().enumerate() {
        let _ = writeln!(
            s,
            "point {}: nominal ({:.6}, {:.6}, {:.6}) m",
            p.point, p.position[0], p.position[1], p.position[2]
        );
        s.push_str(&scatter_line("first order", &p.std, p.rms_distance));
        for (param, c) in t.params.iter().zip(&p.contributions) {
            let _ = writeln!(
                s,
                "    1σ of {:<10} moves it ({:+.4}, {:+.4}, {:+.4}) mm",
                param.name,
                mm(c[0]),
                mm(c[1]),
                mm(c[2])
            );
        }
        if let Some(mc) = mc {
            let q = &mc.points[i];
            s.push_str(&scatter_line("monte carlo", &q.std, q.rms_distance));
        }
    }
    if let Some(mc) = mc {
        let n = mc.samples - mc.failed;
        let _ = writeln!(
            s,
            "monte carlo: {} designs (seed {}), {} solved, {} failed; a standard deviation's \
             sampling error is about {:.1} %",
            mc.samples,
            mc.seed,
            n,
            mc.failed,
            100.0 / (2.0 * (n.max(2) - 1) as f64).sqrt()
        );
        for f in &mc.failures {
            let _ = writeln!(s, "  failed: {f}");
        }
    }
    s
}

/// `  LABEL:  std x … y … z … mm, rms distance … mm`.
fn scatter_line(label: &str, std: &[f64; 3], rms: f64) -> String {
    format!(
        "  {:<13} std x {:.4} y {:.4} z {:.4} mm, rms distance {:.4} mm\n",
        format!("{label}:"),
        std[0] * 1e3,
        std[1] * 1e3,
        std[2] * 1e3,
        rms * 1e3
    )
}
