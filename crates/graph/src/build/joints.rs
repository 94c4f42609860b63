//! `[[joint]]` tables (top level and in modules): ids, kinds, bodies and geometry, checked.

use super::placement::zero3;
use super::{Builder, Locals, Naming, Placement, missing, nonzero, norm, required_in};
use crate::error::{ErrorKind, GraphError, Result, Span};
use crate::expr::Expr;
use crate::ids::BodyId;
use crate::model::{Joint, JointKind, Vec3Expr};
use crate::raw::{RawJoint, SNum};
use serde_spanned::Spanned;

/// A joint's `at`, `axis`, `axes` and `pitch`.
type JointGeometry = (
    Vec3Expr,
    Option<Vec3Expr>,
    Option<[Vec3Expr; 2]>,
    Option<Expr>,
);

impl Builder<'_> {
    pub(super) fn body(&mut self, name: String, span: Span) -> BodyId {
        if let Some(&i) = self.body_index.get(&name) {
            return i;
        }
        let i = BodyId::new(self.bodies.len());
        self.body_index.insert(name.clone(), i);
        self.bodies.push(name);
        self.body_span.push(span);
        i
    }

    pub(super) fn add_joint(
        &mut self,
        table: &Spanned<RawJoint>,
        naming: &Naming,
        locals: Option<Locals>,
        this: &Placement,
        next: Option<&Placement>,
    ) -> Result<()> {
        let span = table.span();
        let j = table.get_ref();
        if !self.present(&j.when, locals)? {
            return Ok(());
        }
        let id_raw = required_in(&j.id, "id", &span, "joint", "id = \"J1\"")?;
        if id_raw.get_ref().trim().is_empty() {
            return Err(
                GraphError::new(ErrorKind::MissingField, "a joint id must not be empty")
                    .at(id_raw.span(), "empty id")
                    .help("give the joint a name, e.g. `id = \"J1\"`"),
            );
        }
        let id = naming.id(id_raw.get_ref());
        if let Some(first) = self.joint_ids.get(&id) {
            let (line, _) = self.src.line_col(first.start);
            return Err(GraphError::new(
                ErrorKind::DuplicateId,
                format!("duplicate joint id `{id}`"),
            )
            .at(id_raw.span(), "used again here")
            .help(format!(
                "joint ids must be unique; `{id}` is first defined on line {line}: rename one"
            )));
        }

        let kind_raw = required_in(
            &j.kind,
            "kind",
            &span,
            &format!("joint `{id}`"),
            "kind = \"revolute\"",
        )?;
        let kind = JointKind::from_name(kind_raw.get_ref()).ok_or_else(|| {
            GraphError::new(
                ErrorKind::UnknownKind,
                format!("joint `{id}`: unknown kind `{}`", kind_raw.get_ref()),
            )
            .at(kind_raw.span(), "unknown joint kind")
            .help(format!(
                "the kinds are: {}",
                JointKind::ALL.map(|k| k.name()).join(", ")
            ))
        })?;

        let bodies_raw = required_in(
            &j.bodies,
            "bodies",
            &span,
            &format!("joint `{id}`"),
            "bodies = [\"frame\", \"crank\"]",
        )?;
        if bodies_raw.get_ref().len() != 2 {
            return Err(GraphError::new(
                ErrorKind::BadValue,
                format!(
                    "joint `{id}`: `bodies` needs exactly two bodies, got {}",
                    bodies_raw.get_ref().len()
                ),
            )
            .at(bodies_raw.span(), "expected [body_a, body_b]")
            .help("a joint joins two bodies: `bodies = [\"a\", \"b\"]`"));
        }
        let names = [
            naming.body(&bodies_raw.get_ref()[0])?,
            naming.body(&bodies_raw.get_ref()[1])?,
        ];
        for (name, raw) in names.iter().zip(bodies_raw.get_ref()) {
            if name.trim().is_empty() || name.ends_with('#') {
                return Err(GraphError::new(
                    ErrorKind::BadValue,
                    format!("joint `{id}`: empty body name"),
                )
                .at(raw.span(), "empty name")
                .help("name the body"));
            }
        }
        if names[0] == names[1] {
            return Err(GraphError::new(
                ErrorKind::SameBodies,
                format!("joint `{id}` joins body `{}` to itself", names[0]),
            )
            .at(bodies_raw.span(), "the same body twice")
            .help("a joint joins two different bodies; name the second body it connects"));
        }

        if let Some(p) = &j.placement
            && next.is_none()
        {
            return Err(GraphError::new(
                ErrorKind::UnknownField,
                format!("joint `{id}`: `placement` is only for `[[module.link]]` joints"),
            )
            .at(p.span(), "not a link joint")
            .help("remove `placement`"));
        }
        let placement = match j.placement.as_ref().map(|p| p.get_ref().as_str()) {
            None | Some("this") => this,
            Some("next") => next.unwrap_or(this),
            Some(other) => {
                let p = j
                    .placement
                    .as_ref()
                    .map(|p| p.span())
                    .unwrap_or(span.clone());
                return Err(GraphError::new(ErrorKind::BadValue, format!("joint `{id}`: unknown placement `{other}`"))
                    .at(p, "expected \"this\" or \"next\"")
                    .help("`placement = \"next\"` gives the geometry in copy k+1's placement; the default is copy k's"));
            }
        };

        let (at, axis, axes, pitch) = self.joint_geometry(j, kind, &span, &id, locals)?;

        // Substitute module locals and place the copy.
        let sub = |e: Expr| match locals {
            Some(l) => self.in_copy(&e, l),
            None => e,
        };
        let at = placement.point(at.map(sub));
        let axis = axis.map(|a| placement.vector(a.map(sub)));
        let axes = axes.map(|[a, b]| [placement.vector(a.map(sub)), placement.vector(b.map(sub))]);
        let pitch = pitch.map(sub);

        let b0 = self.body(names[0].clone(), id_raw.span());
        let b1 = self.body(names[1].clone(), id_raw.span());
        self.joint_ids.insert(id.clone(), id_raw.span());
        self.joints.push(Joint {
            id,
            kind,
            bodies: [b0, b1],
            at,
            axis,
            axes,
            pitch,
            span: id_raw.span(),
        });
        Ok(())
    }

    /// A joint's `at`, `axis`, `axes` and `pitch` as written (before the copy's locals and
    /// placement), each checked to evaluate, with the fields its kind does not take refused.
    fn joint_geometry(
        &self,
        j: &RawJoint,
        kind: JointKind,
        span: &Span,
        id: &str,
        locals: Option<Locals>,
    ) -> Result<JointGeometry> {
        let span = span.clone();
        let ctx = format!("joint `{id}`");
        let forbid = |present: bool, field: &str, why: &str| -> Result<()> {
            if present {
                Err(GraphError::new(
                    ErrorKind::UnknownField,
                    format!("{ctx}: a {} joint has no `{field}`", kind.name()),
                )
                .at(span.clone(), format!("`{field}` not allowed here"))
                .help(why.to_string()))
            } else {
                Ok(())
            }
        };
        forbid(
            j.pitch.is_some() && kind != JointKind::Helical,
            "pitch",
            "only helical joints have a pitch: remove it or make the joint helical",
        )?;
        forbid(
            j.axis.is_some()
                && matches!(
                    kind,
                    JointKind::Universal | JointKind::Spherical | JointKind::Fixed
                ),
            "axis",
            "universal joints take `axes = [[..], [..]]`; spherical joints take only their centre `at`, fixed ones only where they join (`at`)",
        )?;
        forbid(
            j.axes.is_some() && kind != JointKind::Universal,
            "axes",
            "only universal joints take two axes; others take `axis = [x, y, z]`",
        )?;

        let at = match &j.at {
            Some(v) => self.expr3(v, "at")?,
            None if kind == JointKind::Prismatic => zero3(),
            None => {
                return Err(missing(
                    &span,
                    &ctx,
                    "at",
                    "at = [x, y, z]  # a point on the axis",
                ));
            }
        };
        self.check_point(&at, locals)?;
        let axis = match (&j.axis, kind) {
            (Some(v), _) => {
                let a = self.expr3(v, "axis")?;
                self.check_axis(&a, locals, v.span(), id)?;
                Some(a)
            }
            (None, JointKind::Universal | JointKind::Spherical | JointKind::Fixed) => None,
            (None, _) => return Err(missing(&span, &ctx, "axis", "axis = [0, 0, 1]")),
        };
        let axes = match (&j.axes, kind) {
            (Some(v), _) => {
                if v.get_ref().len() != 2 {
                    return Err(GraphError::new(
                        ErrorKind::BadValue,
                        format!("{ctx}: `axes` needs two axes, got {}", v.get_ref().len()),
                    )
                    .at(v.span(), "expected [[x, y, z], [x, y, z]]")
                    .help("a universal joint has two axes, the first on body_a's side"));
                }
                let a0 = self.expr3(&v.get_ref()[0], "axes[0]")?;
                let a1 = self.expr3(&v.get_ref()[1], "axes[1]")?;
                self.check_axis(&a0, locals, v.get_ref()[0].span(), id)?;
                self.check_axis(&a1, locals, v.get_ref()[1].span(), id)?;
                let (u, w) = (self.eval3(&a0, locals)?, self.eval3(&a1, locals)?);
                let cross = [
                    u[1] * w[2] - u[2] * w[1],
                    u[2] * w[0] - u[0] * w[2],
                    u[0] * w[1] - u[1] * w[0],
                ];
                if norm(&cross) <= 1e-9 * norm(&u) * norm(&w) {
                    return Err(GraphError::new(
                        ErrorKind::BadAxis,
                        format!("{ctx}: the two axes of a universal joint are parallel"),
                    )
                    .at(v.span(), "parallel axes")
                    .help("a universal joint's axes must cross at an angle (usually 90°)"));
                }
                Some([a0, a1])
            }
            (None, JointKind::Universal) => {
                return Err(missing(
                    &span,
                    &ctx,
                    "axes",
                    "axes = [[0, 0, 1], [1, 0, 0]]",
                ));
            }
            (None, _) => None,
        };
        let pitch = match (&j.pitch, kind) {
            (Some(p), _) => {
                let e = self.expr(p)?;
                self.eval(&e, locals)?;
                Some(e)
            }
            (None, JointKind::Helical) => {
                return Err(missing(
                    &span,
                    &ctx,
                    "pitch",
                    "pitch = 0.005  # metres per radian",
                ));
            }
            (None, _) => None,
        };
        Ok((at, axis, axes, pitch))
    }

    /// Whether a joint or point with this `when` exists: the expression is evaluated with the
    /// params (and the copy's `k`, `N`); zero leaves the table out, anything else keeps it.
    pub(super) fn present(&self, when: &Option<SNum>, locals: Option<Locals>) -> Result<bool> {
        let Some(w) = when else { return Ok(true) };
        let e = self.expr(w)?;
        let v = self.eval(&e, locals)?;
        if !v.is_finite() {
            return Err(GraphError::new(
                ErrorKind::BadValue,
                format!("`when` must be a finite number, got {v}"),
            )
            .at(w.span(), "not finite")
            .help("write an expression of the params that is 0 (leave out) or nonzero (keep), e.g. `when = \"upper_links\"`"));
        }
        Ok(v != 0.0)
    }

    pub(super) fn check_point(&self, p: &Vec3Expr, locals: Option<Locals>) -> Result<()> {
        self.eval3(p, locals).map(|_| ())
    }

    pub(super) fn check_axis(
        &self,
        a: &Vec3Expr,
        locals: Option<Locals>,
        span: Span,
        id: &str,
    ) -> Result<()> {
        let v = self.eval3(a, locals)?;
        if !nonzero(&v) {
            return Err(GraphError::new(
                ErrorKind::BadAxis,
                format!("joint `{id}`: the axis is zero"),
            )
            .at(span, "zero axis")
            .help("give the axis direction, e.g. [0, 0, 1]; its length does not matter"));
        }
        Ok(())
    }
}
