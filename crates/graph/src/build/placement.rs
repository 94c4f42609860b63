//! Where each copy of a module sits: the placement `p ↦ R (p − c) + c + t` parsed once from a
//! `[[module]]` table, then made per copy as expression trees (for the expanded mechanism) or
//! as numbers (for the symmetry check of a cyclic module, which must not build trees for
//! every copy).

use super::{Builder, Locals, nonzero};
use crate::error::{ErrorKind, GraphError, Result, Span};
use crate::expr::{BinOp, Expr, Func};
use crate::model::Vec3Expr;
use crate::raw::RawModule;
use std::sync::Arc;

/// Where one copy of a module sits: p ↦ R (p − c) + c + t, all symbolic. The entries are
/// shared (`Arc`) by every joint, point and body of the copy: each placed coordinate holds only
/// its own sums and products, not a copy of R's trees (which name the copy's angle several
/// times: most of the expanded mechanism's nodes before they were shared).
#[derive(Clone)]
pub(super) struct Placement {
    pub(super) rotation: Option<[[Arc<Expr>; 3]; 3]>,
    pub(super) center: [Arc<Expr>; 3],
    pub(super) translation: Option<[Arc<Expr>; 3]>,
}

impl Placement {
    pub(super) fn identity() -> Self {
        Self {
            rotation: None,
            center: shared(zero3()),
            translation: None,
        }
    }

    pub(super) fn vector(&self, v: Vec3Expr) -> Vec3Expr {
        match &self.rotation {
            None => v,
            Some(r) => mat_vec(r, v),
        }
    }

    pub(super) fn point(&self, p: Vec3Expr) -> Vec3Expr {
        let rotated = match &self.rotation {
            None => p,
            Some(r) => {
                let rel = sub3(p, &self.center);
                add3(mat_vec(r, rel), &self.center)
            }
        };
        match &self.translation {
            None => rotated,
            Some(t) => add3(rotated, t),
        }
    }
}

pub(super) fn zero3() -> Vec3Expr {
    [Expr::number(0.0), Expr::number(0.0), Expr::number(0.0)]
}

fn shared(v: Vec3Expr) -> [Arc<Expr>; 3] {
    v.map(Arc::new)
}

// The sums and products below build the same trees as `Expr::add` etc. of copies of their
// operands (`Expr::shared_binary`), so the placed coordinates evaluate and print as before.
fn add3(a: Vec3Expr, b: &[Arc<Expr>; 3]) -> Vec3Expr {
    let a = shared(a);
    std::array::from_fn(|i| Expr::shared_binary(BinOp::Add, &a[i], &b[i]))
}

fn sub3(a: Vec3Expr, b: &[Arc<Expr>; 3]) -> Vec3Expr {
    let a = shared(a);
    std::array::from_fn(|i| Expr::shared_binary(BinOp::Sub, &a[i], &b[i]))
}

fn mat_vec(r: &[[Arc<Expr>; 3]; 3], v: Vec3Expr) -> Vec3Expr {
    let v = shared(v);
    std::array::from_fn(|i| {
        let mut acc = Expr::number(0.0);
        for (rij, vj) in r[i].iter().zip(&v) {
            acc = Expr::add(acc, Expr::shared_binary(BinOp::Mul, rij, vj));
        }
        acc
    })
}

/// Rodrigues' formula, symbolically: R = cos θ I + sin θ [u]× + (1 − cos θ) u uᵀ for unit u.
fn rotation_matrix(axis: &Vec3Expr, angle: &Expr) -> [[Expr; 3]; 3] {
    let u = crate::equations::normalize(axis);
    let c = Expr::call(Func::Cos, vec![angle.clone()]);
    let s = Expr::call(Func::Sin, vec![angle.clone()]);
    let one_minus_c = Expr::sub(Expr::number(1.0), c.clone());
    // [u]× rows: (0, −u3, u2), (u3, 0, −u1), (−u2, u1, 0)
    let cross = |i: usize, j: usize| -> Expr {
        match (i, j) {
            (0, 1) => Expr::neg(u[2].clone()),
            (0, 2) => u[1].clone(),
            (1, 0) => u[2].clone(),
            (1, 2) => Expr::neg(u[0].clone()),
            (2, 0) => Expr::neg(u[1].clone()),
            (2, 1) => u[0].clone(),
            _ => Expr::number(0.0),
        }
    };
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let diag = if i == j { c.clone() } else { Expr::number(0.0) };
            let outer = Expr::mul(one_minus_c.clone(), Expr::mul(u[i].clone(), u[j].clone()));
            Expr::add(Expr::add(diag, Expr::mul(s.clone(), cross(i, j))), outer)
        })
    })
}

/// A module's placement fields, parsed (not yet evaluated for a copy).
pub(super) struct PlacementExprs {
    pub(super) axis: Option<Vec3Expr>,
    pub(super) angle: Option<Expr>,
    pub(super) at: Option<Vec3Expr>,
    pub(super) translate: Option<Vec3Expr>,
    axis_span: Span,
}

/// One copy's placement in numbers: rotation by `angle` about `axis` (unit) through `center`,
/// then `translation`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct NumericPlacement {
    pub(super) axis: Option<[f64; 3]>,
    pub(super) angle: f64,
    pub(super) center: [f64; 3],
    pub(super) translation: [f64; 3],
}

impl PlacementExprs {
    /// Parse `rotate_axis`, `rotate_angle`, `rotate_at` and `translate` of a module.
    pub(super) fn parse(b: &Builder, raw: &RawModule, module_id: &str, span: Span) -> Result<Self> {
        let axis = raw
            .rotate_axis
            .as_ref()
            .map(|v| b.expr3(v, "rotate_axis"))
            .transpose()?;
        let angle = raw.rotate_angle.as_ref().map(|a| b.expr(a)).transpose()?;
        let at = raw
            .rotate_at
            .as_ref()
            .map(|v| b.expr3(v, "rotate_at"))
            .transpose()?;
        let translate = raw
            .translate
            .as_ref()
            .map(|v| b.expr3(v, "translate"))
            .transpose()?;
        if angle.is_some() != axis.is_some() {
            return Err(GraphError::new(
                ErrorKind::BadModule,
                format!("module `{module_id}`: `rotate_angle` and `rotate_axis` go together"),
            )
            .at(span, "this module")
            .help("give both (e.g. rotate_axis = [0, 0, 1], rotate_angle = \"(k-1)*360deg/N\") or neither"));
        }
        let axis_span = raw.rotate_axis.as_ref().map(|v| v.span()).unwrap_or(0..0);
        Ok(Self {
            axis,
            angle,
            at,
            translate,
            axis_span,
        })
    }

    /// Copy k's placement in numbers, every field checked to evaluate.
    pub(super) fn numeric(
        &self,
        b: &Builder,
        module_id: &str,
        k: usize,
        n: usize,
    ) -> Result<NumericPlacement> {
        let locals = Some(Locals { k, n });
        let (axis, angle) = match (&self.axis, &self.angle) {
            (Some(axis), Some(angle)) => {
                let a = b.eval3(axis, locals)?;
                let angle = b.eval(angle, locals)?;
                if !nonzero(&a) {
                    return Err(GraphError::new(
                        ErrorKind::BadAxis,
                        format!("module `{module_id}`: rotate_axis is zero"),
                    )
                    .at(self.axis_span.clone(), "zero axis")
                    .help("give a nonzero direction, e.g. [0, 0, 1]"));
                }
                let len = super::norm(&a);
                (Some(a.map(|x| x / len)), angle)
            }
            _ => (None, 0.0),
        };
        let center = match &self.at {
            Some(c) => b.eval3(c, locals)?,
            None => [0.0; 3],
        };
        let translation = match &self.translate {
            Some(t) => b.eval3(t, locals)?,
            None => [0.0; 3],
        };
        Ok(NumericPlacement {
            axis,
            angle,
            center,
            translation,
        })
    }

    /// Copy k's placement as expression trees (the copy's `k` and `N` substituted), after
    /// checking that it evaluates.
    pub(super) fn of(&self, b: &Builder, module_id: &str, k: usize, n: usize) -> Result<Placement> {
        self.numeric(b, module_id, k, n)?;
        let locals = Locals { k, n };
        let rotation = match (&self.axis, &self.angle) {
            (Some(axis), Some(angle)) => {
                let axis = axis.clone().map(|e| locals.substitute(&e));
                let r = rotation_matrix(&axis, &locals.substitute(angle));
                Some(r.map(|row| row.map(Arc::new)))
            }
            _ => None,
        };
        let center = match &self.at {
            Some(c) => c.clone().map(|e| locals.substitute(&e)),
            None => zero3(),
        };
        let translation = self
            .translate
            .as_ref()
            .map(|t| shared(t.clone().map(|e| locals.substitute(&e))));
        Ok(Placement {
            rotation,
            center: shared(center),
            translation,
        })
    }

    /// Whether any placement field names the copy number `k`.
    pub(super) fn depends_on_k(&self) -> bool {
        let fields = self.axis.iter().chain(&self.at).chain(&self.translate);
        fields.flatten().chain(&self.angle).any(names_k)
    }
}

/// Whether an expression names the copy number `k`.
pub(super) fn names_k(e: &Expr) -> bool {
    e.variables().iter().any(|(name, _)| name == "k")
}
