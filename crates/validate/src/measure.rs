//! Measurement plugins: quantities no generic task expresses — a paper's own frames, its
//! closed-form formulas, statistics over its own deployment — computed by code that lives with
//! the mechanism (`crates/deployable` for the TSDAM), named, and reached from `paper.toml`
//! as a study:
//!
//! ```toml
//! [[study]]
//! id = "dep"
//! task = "measure"
//! measurement = "tsdam.deployment"
//! options = { units = 12, steps = 106 }
//! ```
//!
//! A plugin answers in the same result trees as the generic tasks, so claims address it by
//! paths (`dep.unit.u1.A.v.max`) and its shape is known before it runs: a path it does not
//! have is refused at the claim before anything is computed.

use crate::tree::{Node, Shape};

/// A study's `options`, in the order written: each a name and its value as text (TOML
/// numbers are written back as their digits).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Options(pub Vec<(String, String)>);

impl Options {
    /// The value of `name`, if given.
    pub fn get(&self, name: &str) -> Option<&str> {
        self.0
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }

    /// `name` as a whole number, `default` when absent.
    pub fn count(&self, name: &str, default: usize) -> Result<usize, String> {
        match self.get(name) {
            None => Ok(default),
            Some(v) => v
                .trim()
                .parse()
                .map_err(|_| format!("option `{name}` = `{v}` is not a whole number")),
        }
    }

    /// Names not in `known`: a plugin refuses them rather than ignore a misspelling.
    pub fn unknown(&self, known: &[&str]) -> Result<(), String> {
        match self.0.iter().find(|(k, _)| !known.contains(&k.as_str())) {
            None => Ok(()),
            Some((k, _)) => Err(format!(
                "unknown option `{k}`; the options are: {}",
                if known.is_empty() {
                    "none".to_string()
                } else {
                    known.join(", ")
                }
            )),
        }
    }
}

/// A named measurement.
pub trait Measurement: Send + Sync {
    /// The name `paper.toml` gives in `measurement = "…"` (`tsdam.deployment`).
    fn name(&self) -> &'static str;
    /// One line for error hints and the report's study table.
    fn describe(&self) -> &'static str;
    /// The result's shape for these options, before anything is computed; an `Err` is a bad
    /// option (reported at the study's `options`).
    fn shape(&self, options: &Options) -> Result<Shape, String>;
    /// Compute. An `Err` is a computation that failed (the study's id is added).
    fn run(&self, options: &Options) -> Result<Node, String>;
}

/// The measurements a run may use, found by name.
#[derive(Default)]
pub struct Measurements<'a>(pub Vec<&'a dyn Measurement>);

impl<'a> Measurements<'a> {
    /// No measurement (a run of the generic tasks only).
    pub fn none() -> Self {
        Self(Vec::new())
    }

    /// The measurement called `name`, if the run has it.
    pub fn find(&self, name: &str) -> Option<&'a dyn Measurement> {
        self.0.iter().copied().find(|m| m.name() == name)
    }

    /// Their names, for hints.
    pub fn names(&self) -> String {
        if self.0.is_empty() {
            "none in this build".to_string()
        } else {
            self.0
                .iter()
                .map(|m| m.name())
                .collect::<Vec<_>>()
                .join(", ")
        }
    }
}
