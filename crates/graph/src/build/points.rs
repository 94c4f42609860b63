//! `[[point]]` tables and the `[input]` table.

use super::{Builder, Locals, Naming, Placement, list, required_in};
use crate::error::{ErrorKind, GraphError, Result};
use crate::ids::JointId;
use crate::model::{JointKind, Point};
use crate::raw::{RawFile, RawPoint};
use serde_spanned::Spanned;
use std::collections::HashSet;

impl Builder<'_> {
    pub(super) fn add_point(
        &mut self,
        table: &Spanned<RawPoint>,
        naming: &Naming,
        locals: Option<Locals>,
        placement: &Placement,
    ) -> Result<()> {
        let span = table.span();
        let p: &RawPoint = table.get_ref();
        if !self.present(&p.when, locals)? {
            return Ok(());
        }
        let id_raw = required_in(&p.id, "id", &span, "point", "id = \"P\"")?;
        let id = naming.id(id_raw.get_ref());
        let ctx = format!("point `{id}`");
        if let Some(first) = self.point_ids.get(&id) {
            let (line, _) = self.src.line_col(first.start);
            return Err(GraphError::new(
                ErrorKind::DuplicateId,
                format!("duplicate point id `{id}`"),
            )
            .at(id_raw.span(), "used again here")
            .help(format!(
                "point ids must be unique; `{id}` is first defined on line {line}: rename one"
            )));
        }
        let body_raw = required_in(&p.body, "body", &span, &ctx, "body = \"coupler\"")?;
        let body_name = naming.body(body_raw)?;
        let at_raw = required_in(&p.at, "at", &span, &ctx, "at = [x, y, z]")?;
        let at = self.expr3(at_raw, "at")?;
        self.check_point(&at, locals)?;
        let at = match locals {
            Some(l) => at.map(|e| self.in_copy(&e, l)),
            None => at,
        };
        let at = placement.point(at);
        // Bodies must already exist: modules are expanded before top-level points, and a
        // module's points come after its own joints, so only a real typo lands here.
        let Some(&body) = self.body_index.get(&body_name) else {
            return Err(GraphError::new(
                ErrorKind::UnknownBody,
                format!("{ctx} is on body `{body_name}`, which no joint names"),
            )
            .at(body_raw.span(), "unknown body")
            .help(format!(
                "bodies exist when a joint names them; the bodies here are: {}",
                list(&self.bodies)
            )));
        };
        self.point_ids.insert(id.clone(), id_raw.span());
        self.points.push(Point {
            id,
            body,
            at,
            span: id_raw.span(),
        });
        Ok(())
    }

    pub(super) fn resolve_inputs(&self, raw: &RawFile) -> Result<Vec<JointId>> {
        let Some(input) = &raw.input else {
            return Ok(Vec::new());
        };
        let mut seen = HashSet::new();
        let mut out = Vec::new();
        for name in input.get_ref().joints.get_ref() {
            let Some(i) = self.joints.iter().position(|j| &j.id == name.get_ref()) else {
                return Err(GraphError::new(
                    ErrorKind::UnknownJoint,
                    format!("input `{}` is not a joint", name.get_ref()),
                )
                .at(name.span(), "no such joint")
                .help(format!(
                    "inputs name joints by id; the joints are: {}",
                    list(&self.joints.iter().map(|j| j.id.clone()).collect::<Vec<_>>())
                )));
            };
            if self.joints[i].kind == JointKind::Fixed {
                return Err(GraphError::new(
                    ErrorKind::BadValue,
                    format!(
                        "input `{}` is a fixed joint: it has no freedom to drive",
                        name.get_ref()
                    ),
                )
                .at(name.span(), "a weld")
                .help("drive a joint that moves, or make this one revolute or prismatic"));
            }
            if !seen.insert(i) {
                return Err(GraphError::new(
                    ErrorKind::DuplicateId,
                    format!("input `{}` is listed twice", name.get_ref()),
                )
                .at(name.span(), "listed again")
                .help("list each input joint once"));
            }
            out.push(JointId::new(i));
        }
        Ok(out)
    }
}
