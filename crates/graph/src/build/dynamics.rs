//! `[[body]]` and `[dynamics]`: every value parsed as an expression, evaluated with the params
//! and checked against what a real mass distribution can have, each error at the value it is
//! about (see [`crate::dynamics`]).

use super::{Builder, Locals, Naming, Placement, list, required_in};
use crate::dynamics::{BodyMass, DynamicsSpec, inertia_tensor};
use crate::error::{ErrorKind, GraphError, Result, Span};
use crate::expr::Expr;
use crate::raw::{RawBody, RawDynamics, SVec};
use serde_spanned::Spanned;
use std::collections::HashMap;

/// Relative slack (of the inertia's trace) for the semi-definiteness and triangle tests: a
/// thin rod or a flat plate sits on the boundary, and its numbers are written rounded.
const INERTIA_SLACK: f64 = 1e-9;

fn bad(span: Span, message: impl Into<String>, label: &str, help: impl Into<String>) -> GraphError {
    GraphError::new(ErrorKind::BadValue, message)
        .at(span, label)
        .help(help)
}

const INERTIA_HELP: &str = "write `inertia = [Ixx, Iyy, Izz, Ixy, Ixz, Iyz]` in kg m² about the \
    centre of mass, world axes at the reference configuration, with the products Ixy = ∫ x y dm \
    (not their negatives); a uniform rod of mass m and length l along x has \
    [0, m*l^2/12, m*l^2/12, 0, 0, 0]";

/// A module copy's naming, variables and placement, for a `[[module.body]]` table.
pub(super) type CopyOf<'n, 'a> = (&'n Naming<'a>, Locals, &'n Placement);

impl Builder<'_> {
    pub(super) fn dynamics(
        &self,
        bodies: &[Spanned<RawBody>],
        module_bodies: Vec<BodyMass>,
        table: Option<&Spanned<RawDynamics>>,
    ) -> Result<DynamicsSpec> {
        let mut spec = DynamicsSpec::default();
        let mut seen: HashMap<crate::ids::BodyId, Span> = HashMap::new();
        let top = (bodies.iter())
            .map(|t| self.body_mass(t, None))
            .collect::<Result<Vec<_>>>()?;
        for b in top.into_iter().chain(module_bodies) {
            if let Some(first) = seen.get(&b.body) {
                let (line, _) = self.src.line_col(first.start);
                return Err(GraphError::new(
                    ErrorKind::DuplicateId,
                    format!("body `{}` has a second [[body]] table", self.bodies[b.body]),
                )
                .at(b.span.clone(), "given again here")
                .help(format!(
                    "give each body's mass properties once (a `[[module.body]]` table gives \
                     them for every copy); the first table is on line {line}"
                )));
            }
            seen.insert(b.body, b.span.clone());
            spec.bodies.push(b);
        }
        if let Some(t) = table
            && let Some(g) = &t.get_ref().gravity
        {
            let e = self.expr3(g, "gravity")?;
            self.eval3(&e, None)?;
            spec.gravity = Some(e);
        }
        Ok(spec)
    }

    /// A `[[body]]` table, or with `copy` a `[[module.body]]` table for one copy: its id names
    /// the copy's body, `k` and `N` are the copy's, and the centre of mass and the inertia are
    /// placed with the copy's transform (c ↦ R (c − c₀) + c₀ + t, I ↦ R I Rᵀ).
    pub(super) fn body_mass(
        &self,
        table: &Spanned<RawBody>,
        copy: Option<CopyOf<'_, '_>>,
    ) -> Result<BodyMass> {
        let span = table.span();
        let raw = table.get_ref();
        let what = if copy.is_some() {
            "[[module.body]]"
        } else {
            "[[body]]"
        };
        let id = required_in(&raw.id, "id", &span, what, "id = \"crank\"")?;
        let locals = copy.map(|c| c.1);
        let name = match copy {
            None => id.get_ref().clone(),
            Some((naming, _, _)) => {
                if let Some(c) = &naming.copy
                    && c.shared.contains(id.get_ref())
                {
                    return Err(GraphError::new(
                        ErrorKind::BadModule,
                        format!(
                            "{what} `{}`: a shared body is one body for every copy",
                            id.get_ref()
                        ),
                    )
                    .at(id.span(), "shared body")
                    .help(
                        "give a shared body's mass properties once, in a top-level [[body]] table",
                    ));
                }
                naming.body(id)?
            }
        };
        let ctx = format!("{what} `{name}`");
        let Some(&body) = self.body_index.get(&name) else {
            return Err(GraphError::new(
                ErrorKind::UnknownBody,
                format!("{ctx}: no joint names a body `{name}`"),
            )
            .at(id.span(), "unknown body")
            .help(format!(
                "mass properties belong to bodies that joints name; the bodies here are: {}",
                list(&self.bodies)
            )));
        };
        let local = |e: Expr| match locals {
            Some(l) => self.in_copy(&e, l),
            None => e,
        };
        let mass_raw = required_in(&raw.mass, "mass", &span, &ctx, "mass = 0.5")?;
        let mass = self.expr(mass_raw)?;
        let m = self.eval(&mass, locals)?;
        if !(m.is_finite() && m >= 0.0) {
            return Err(bad(
                mass_raw.span(),
                format!("{ctx}: the mass must be zero or positive, got {m}"),
                "negative mass",
                "give the mass in kg (`mass = 0.5`, or an expression of the params)",
            ));
        }
        let com_raw = required_in(&raw.com, "com", &span, &ctx, "com = [x, y, z]")?;
        let com = self.expr3(com_raw, "com")?;
        self.eval3(&com, locals)?;
        let inertia = match &raw.inertia {
            Some(v) => self.inertia(v, &ctx, locals)?,
            None => std::array::from_fn(|_| Expr::number(0.0)),
        };
        let (mass, com, inertia) = (local(mass), com.map(local), inertia.map(local));
        let (com, inertia) = match copy {
            None => (com, inertia),
            Some((_, _, placement)) => (placement.point(com), rotated(placement, inertia)),
        };
        Ok(BodyMass {
            body,
            mass,
            com,
            inertia,
            span: id.span(),
        })
    }

    /// Six expressions whose values form a physical inertia tensor.
    fn inertia(&self, v: &SVec, ctx: &str, locals: Option<Locals>) -> Result<[Expr; 6]> {
        let items = v.get_ref();
        if items.len() != 6 {
            return Err(bad(
                v.span(),
                format!("{ctx}: `inertia` needs six values, got {}", items.len()),
                "expected [Ixx, Iyy, Izz, Ixy, Ixz, Iyz]",
                INERTIA_HELP,
            ));
        }
        let mut exprs = Vec::with_capacity(6);
        let mut values = [0.0; 6];
        for (k, n) in items.iter().enumerate() {
            let e = self.expr(n)?;
            values[k] = self.eval(&e, locals)?;
            exprs.push(e);
        }
        if let Some(why) = inertia_problem(&values) {
            return Err(bad(
                v.span(),
                format!("{ctx}: {why}"),
                "not the inertia of any mass distribution",
                INERTIA_HELP,
            ));
        }
        Ok(exprs.try_into().expect("six expressions"))
    }
}

/// `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]` of R I Rᵀ, symbolically (the check of the unrotated
/// values holds for it: rotation keeps the principal moments).
fn rotated(placement: &Placement, i: [Expr; 6]) -> [Expr; 6] {
    let Some(r) = &placement.rotation else {
        return i;
    };
    let [xx, yy, zz, xy, xz, yz] = i;
    let neg = Expr::neg;
    let t = [
        [xx, neg(xy.clone()), neg(xz.clone())],
        [neg(xy), yy, neg(yz.clone())],
        [neg(xz), neg(yz), zz],
    ];
    let entry = |a: usize, b: usize| {
        let mut acc = Expr::number(0.0);
        for (k, row) in t.iter().enumerate() {
            for (l, tkl) in row.iter().enumerate() {
                let term = Expr::mul(
                    Expr::clone(&r[a][k]),
                    Expr::mul(tkl.clone(), Expr::clone(&r[b][l])),
                );
                acc = Expr::add(acc, term);
            }
        }
        acc
    };
    [
        entry(0, 0),
        entry(1, 1),
        entry(2, 2),
        neg(entry(0, 1)),
        neg(entry(0, 2)),
        neg(entry(1, 2)),
    ]
}

/// Why six values are not the inertia of a real mass distribution about its centre of mass,
/// or `None`: the principal moments must be ≥ 0 (positive semi-definite) and each at most the
/// sum of the other two (the triangle inequality; equality for a flat plate or a thin rod).
pub fn inertia_problem(i: &[f64; 6]) -> Option<String> {
    if let Some(v) = i.iter().find(|v| !v.is_finite()) {
        return Some(format!(
            "the inertia holds a value that is not finite ({v})"
        ));
    }
    let tensor = inertia_tensor(i);
    let scale = i[0].abs() + i[1].abs() + i[2].abs() + i[3].abs() + i[4].abs() + i[5].abs();
    let slack = INERTIA_SLACK * scale;
    let mut p: Vec<f64> = tensor.symmetric_eigenvalues().iter().copied().collect();
    p.sort_by(f64::total_cmp);
    if p[0] < -slack {
        return Some(format!(
            "the inertia tensor is not positive semi-definite (principal moments {:.6e}, \
             {:.6e}, {:.6e}); check the signs of the products Ixy, Ixz, Iyz (written as ∫ x y dm)",
            p[0], p[1], p[2]
        ));
    }
    if p[2] > p[0] + p[1] + slack {
        return Some(format!(
            "the principal moments {:.6e}, {:.6e}, {:.6e} violate the triangle inequality \
             (the largest exceeds the sum of the other two, which no mass distribution does)",
            p[0], p[1], p[2]
        ));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::inertia_problem;

    #[test]
    fn real_inertias_pass_and_impossible_ones_do_not() {
        // A unit cube of 1 kg: 1/6 about every axis.
        assert_eq!(
            inertia_problem(&[1. / 6., 1. / 6., 1. / 6., 0., 0., 0.]),
            None
        );
        // A thin rod along x: on the boundary of the triangle inequality.
        assert_eq!(inertia_problem(&[0., 1., 1., 0., 0., 0.]), None);
        // A flat plate in the xy-plane: Izz = Ixx + Iyy.
        assert_eq!(inertia_problem(&[1., 2., 3., 0., 0., 0.]), None);
        // A point mass at a rotated offset: products allowed.
        let (x, y) = (0.3f64, 0.4f64);
        assert_eq!(
            inertia_problem(&[y * y, x * x, x * x + y * y, x * y, 0., 0.]),
            None
        );
        assert!(
            inertia_problem(&[1., 1., 3., 0., 0., 0.])
                .unwrap()
                .contains("triangle")
        );
        assert!(
            inertia_problem(&[-1., 1., 1., 0., 0., 0.])
                .unwrap()
                .contains("semi-definite")
        );
        // The negated product of the point mass above: not a distribution of mass.
        assert!(
            inertia_problem(&[1., 1., 1., 2., 0., 0.])
                .unwrap()
                .contains("semi-definite")
        );
    }
}
