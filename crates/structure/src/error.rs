//! Errors of the structure crate; each says what is wrong and, where it helps, how to fix it.

use crate::model::{ElementId, LinkId, NodeId};

/// A freedom of the reduced problem, named for the user: a node's own dof or a link's freedom.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Freedom {
    /// Dof `dof` (0..6: ux uy uz rx ry rz, world axes) of an independent node.
    Node { node: NodeId, dof: usize },
    /// Released freedom `index` of a link (a joint's relative motion).
    Link { link: LinkId, index: usize },
}

impl std::fmt::Display for Freedom {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Freedom::Node { node, dof } => write!(f, "node {} {}", node.0, crate::DOF_NAMES[*dof]),
            Freedom::Link { link, index } => write!(f, "link {} freedom {index}", link.0),
        }
    }
}

/// One remaining motion of a mechanism: the freedoms that move in it, largest first, with
/// their share of the (Jacobi-scaled, unit) null vector.
#[derive(Debug, Clone, PartialEq)]
pub struct Motion {
    pub freedoms: Vec<(Freedom, f64)>,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StructureError {
    #[error("section: {0}")]
    Section(String),
    #[error("material: {0}")]
    Material(String),
    #[error("element {element}: {reason}")]
    Element { element: usize, reason: String },
    #[error("model: {0}")]
    Model(String),
    #[error("load case `{case}`: {reason}")]
    Load { case: String, reason: String },
    #[error("{}", mechanism_message(*.count, .motions))]
    Mechanism { count: usize, motions: Vec<Motion> },
    #[error("the mass matrix is not positive definite on the free freedoms ({0})")]
    Mass(String),
    #[error(
        "modal iteration did not converge in {iterations} iterations: largest relative eigenvalue change {change:.2e} above the tolerance {tolerance:.1e}"
    )]
    NotConverged {
        iterations: usize,
        change: f64,
        tolerance: f64,
    },
    #[error("{what} has {size} rows or columns, above the dense limit {limit}")]
    TooLarge {
        what: &'static str,
        size: usize,
        limit: usize,
    },
    #[error("the linear algebra failed: {0}")]
    Numerical(String),
}

impl StructureError {
    pub(crate) fn element(element: ElementId, reason: impl Into<String>) -> Self {
        StructureError::Element {
            element: element.0,
            reason: reason.into(),
        }
    }
}

fn mechanism_message(count: usize, motions: &[Motion]) -> String {
    let mut s = format!(
        "the structure is a mechanism: its stiffness is singular with {count} independent motion{} left",
        if count == 1 { "" } else { "s" }
    );
    for (i, m) in motions.iter().enumerate() {
        let names: Vec<String> = m
            .freedoms
            .iter()
            .take(6)
            .map(|(f, _)| f.to_string())
            .collect();
        let more = m.freedoms.len().saturating_sub(6);
        s.push_str(&format!("\n  motion {}: {}", i + 1, names.join(", ")));
        if more > 0 {
            s.push_str(&format!(" and {more} more"));
        }
    }
    s.push_str(
        "\n  fix it by supporting these freedoms or locking (latching) the joints that move",
    );
    s
}
