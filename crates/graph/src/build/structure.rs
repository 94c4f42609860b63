//! `[structure]`: every value evaluated with the params and every name checked, each error at
//! the value it is about (see [`crate::structure`]).

use super::{Builder, list, missing, required_in};
use crate::error::{ErrorKind, GraphError, Result, Span};
use crate::ids::{BodyId, JointId};
use crate::raw::{SNum, SStr, SVec};
use crate::raw_structure::{
    RawLoad, RawMember, RawSection, RawStructure, RawSupport, SectionField, StrOr,
};
use crate::structure::{
    Anchor, At, BeamSpec, FIX_NAMES, LoadSpec, MaterialSpec, MemberSpec, SectionSpec,
    StructureSpec, SupportSpec,
};
use serde_spanned::Spanned;

fn bad(span: Span, message: impl Into<String>, label: &str, help: impl Into<String>) -> GraphError {
    GraphError::new(ErrorKind::BadValue, message)
        .at(span, label)
        .help(help)
}

impl Builder<'_> {
    fn number(&self, n: &SNum) -> Result<f64> {
        let e = self.expr(n)?;
        self.eval(&e, None)
    }

    /// A positive finite size (m, m², m⁴ …).
    fn positive(&self, n: &SNum, what: &str) -> Result<f64> {
        let v = self.number(n)?;
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(bad(
                n.span(),
                format!("{what} must be positive, got {v}"),
                "not positive",
                "sizes are lengths in metres or with a unit: `\"40 mm\"`, `\"2.5 cm\"`, `0.04`",
            ))
        }
    }

    fn vector(&self, v: &SVec, what: &str) -> Result<[f64; 3]> {
        let e = self.expr3(v, what)?;
        self.eval3(&e, None)
    }

    pub(super) fn structure(&self, table: &Spanned<RawStructure>) -> Result<StructureSpec> {
        let raw = table.get_ref();
        let mut spec = StructureSpec {
            span: Some(table.span()),
            ..StructureSpec::default()
        };
        if let Some(m) = &raw.material {
            spec.material = At {
                value: self.material(m)?,
                span: Some(m.span()),
            };
        }
        if let Some(s) = &raw.section {
            match s.get_ref() {
                SectionField::Default(sec) => spec.section = self.section(sec, s.span())?,
                SectionField::PerBody(entries) => {
                    let mut default_seen = false;
                    for entry in entries {
                        let e = entry.get_ref();
                        let sec_raw = required_in(
                            &e.section,
                            "section",
                            &entry.span(),
                            "[[structure.section]]",
                            "section = { solid = { diameter = \"20 mm\" } }",
                        )?;
                        let sec = self.section(sec_raw.get_ref(), sec_raw.span())?;
                        match &e.bodies {
                            None if default_seen => {
                                return Err(bad(
                                    entry.span().start..entry.span().start,
                                    "a second [[structure.section]] without `bodies`",
                                    "the default section is given twice",
                                    "give the default once; the others name their `bodies`",
                                ));
                            }
                            None => {
                                default_seen = true;
                                spec.section = sec;
                            }
                            Some(bodies) => {
                                for b in bodies.get_ref() {
                                    let body = self.structure_body(b)?;
                                    if spec.body_sections.iter().any(|(x, _)| *x == body) {
                                        return Err(bad(
                                            b.span(),
                                            format!("body `{}` has a section already", b.get_ref()),
                                            "named again",
                                            "name each body in one [[structure.section]]",
                                        ));
                                    }
                                    spec.body_sections.push((body, sec.clone()));
                                }
                            }
                        }
                    }
                }
            }
        }
        if let Some(b) = &raw.beam {
            spec.beam = match b.get_ref().as_str() {
                "timoshenko" => BeamSpec::Timoshenko,
                "euler-bernoulli" => BeamSpec::EulerBernoulli,
                other => {
                    return Err(bad(
                        b.span(),
                        format!("unknown beam theory `{other}`"),
                        "unknown beam",
                        "write `beam = \"timoshenko\"` (default, with shear) or `\"euler-bernoulli\"`",
                    ));
                }
            };
        }
        if let Some(n) = &raw.elements {
            let v = self.number(n)?;
            if !(v.fract() == 0.0 && (1.0..=10_000.0).contains(&v)) {
                return Err(bad(
                    n.span(),
                    format!("`elements` must be a whole number from 1 to 10000, got {v}"),
                    "not a count",
                    "the number of equal elements each member is split into, e.g. `elements = 8`",
                ));
            }
            spec.elements = v as usize;
        }
        if let Some(l) = &raw.latched {
            spec.latched = self.latched(l)?;
        }
        if let Some(b) = &raw.mount {
            spec.mount = Some(self.structure_body(b)?);
        }
        for m in &raw.member {
            spec.members.push(self.member(m)?);
        }
        for s in &raw.support {
            spec.supports.push(self.support(s)?);
        }
        for l in &raw.load {
            spec.loads.push(self.load(l)?);
        }
        Ok(spec)
    }

    fn material(
        &self,
        m: &Spanned<StrOr<crate::raw_structure::RawMaterial>>,
    ) -> Result<MaterialSpec> {
        match m.get_ref() {
            StrOr::Str(name) => Ok(MaterialSpec::Named(name.clone())),
            StrOr::Other(t) => {
                let span = m.span();
                let e = required_in(&t.e, "E", &span, "the material", "E = 71.7e9")?;
                let nu = required_in(&t.nu, "nu", &span, "the material", "nu = 0.33")?;
                let rho = required_in(&t.rho, "rho", &span, "the material", "rho = 2810")?;
                let e = self.positive(e, "Young's modulus E (Pa)")?;
                let nu_v = self.number(nu)?;
                if !(nu_v > -1.0 && nu_v < 0.5) {
                    return Err(bad(
                        nu.span(),
                        format!("Poisson's ratio must lie in (-1, 0.5), got {nu_v}"),
                        "out of range",
                        "an isotropic elastic material has -1 < nu < 0.5 (metals about 0.3)",
                    ));
                }
                let rho = self.positive(rho, "density rho (kg/m3)")?;
                Ok(MaterialSpec::Values { e, nu: nu_v, rho })
            }
        }
    }

    fn section(&self, s: &RawSection, span: Span) -> Result<At<SectionSpec>> {
        let given = [s.tube.is_some(), s.solid.is_some(), s.generic.is_some()];
        if given.iter().filter(|g| **g).count() != 1 {
            return Err(bad(
                span,
                "a section is exactly one of `tube`, `solid` or `generic`",
                "one kind of section",
                "e.g. `section = { tube = { outer = \"40 mm\", wall = \"2 mm\" } }`, \
                 `{ solid = { diameter = \"20 mm\" } }` or `{ generic = { A = 1e-4, Iy = 1e-8, Iz = 1e-8, J = 2e-8 } }`",
            ));
        }
        let value = if let Some(t) = &s.tube {
            let ts = t.span();
            let t = t.get_ref();
            let outer_raw = required_in(&t.outer, "outer", &ts, "the tube", "outer = \"40 mm\"")?;
            let wall_raw = required_in(&t.wall, "wall", &ts, "the tube", "wall = \"2 mm\"")?;
            let outer = self.positive(outer_raw, "the tube's outer diameter")?;
            let wall = self.positive(wall_raw, "the tube's wall")?;
            if wall >= outer / 2.0 {
                return Err(bad(
                    wall_raw.span(),
                    format!(
                        "the tube's wall {wall} m is not thinner than its outer radius {} m",
                        outer / 2.0
                    ),
                    "wall ≥ radius",
                    "the wall must be thinner than half the outer diameter; for a bar use `solid = { diameter = … }`",
                ));
            }
            SectionSpec::Tube { outer, wall }
        } else if let Some(d) = &s.solid {
            let ds = d.span();
            let raw = required_in(
                &d.get_ref().diameter,
                "diameter",
                &ds,
                "the solid section",
                "diameter = \"20 mm\"",
            )?;
            SectionSpec::Solid {
                diameter: self.positive(raw, "the solid section's diameter")?,
            }
        } else {
            let g = s.generic.as_ref().expect("one kind");
            let gs = g.span();
            let g = g.get_ref();
            let field = |f: &Option<SNum>, name: &str, example: &str| -> Result<f64> {
                let raw = required_in(f, name, &gs, "the generic section", example)?;
                self.positive(raw, &format!("the section's {name}"))
            };
            let area = field(&g.area, "A", "A = 1.2e-4")?;
            let iy = field(&g.iy, "Iy", "Iy = 2.1e-8")?;
            let iz = field(&g.iz, "Iz", "Iz = 2.1e-8")?;
            let j = field(&g.j, "J", "J = 4.2e-8")?;
            let optional = |f: &Option<SNum>, name: &str| -> Result<Option<f64>> {
                f.as_ref()
                    .map(|raw| self.positive(raw, &format!("the section's {name}")))
                    .transpose()
            };
            let shear_coefficient = optional(&g.shear_coefficient, "shear_coefficient")?;
            if let (Some(k), Some(raw)) = (shear_coefficient, &g.shear_coefficient)
                && k > 1.0
            {
                return Err(bad(
                    raw.span(),
                    format!("a shear coefficient is at most 1, got {k}"),
                    "above 1",
                    "κ = As/A: 5/6 for a rectangle, about 0.5 for a thin tube",
                ));
            }
            SectionSpec::Generic {
                area,
                iy,
                iz,
                j,
                shear_coefficient,
                outer_fibre: optional(&g.outer_fibre, "outer_fibre")?,
            }
        };
        Ok(At {
            value,
            span: Some(span),
        })
    }

    fn structure_body(&self, b: &SStr) -> Result<BodyId> {
        self.body_index.get(b.get_ref()).copied().ok_or_else(|| {
            GraphError::new(
                ErrorKind::UnknownBody,
                format!("`{}` is not a body of this mechanism", b.get_ref()),
            )
            .at(b.span(), "unknown body")
            .help(format!("the bodies are: {}", list(&self.bodies)))
        })
    }

    fn structure_joint(&self, j: &SStr) -> Result<JointId> {
        self.joints
            .iter()
            .position(|x| &x.id == j.get_ref())
            .map(JointId::new)
            .ok_or_else(|| {
                GraphError::new(
                    ErrorKind::UnknownJoint,
                    format!("`{}` is not a joint of this mechanism", j.get_ref()),
                )
                .at(j.span(), "unknown joint")
                .help(format!(
                    "the joints are: {}",
                    list(&self.joints.iter().map(|j| j.id.clone()).collect::<Vec<_>>())
                ))
            })
    }

    /// A joint id or a point id.
    fn anchor(&self, a: &SStr) -> Result<Anchor> {
        let joint = self.joints.iter().position(|x| &x.id == a.get_ref());
        let point = self.points.iter().position(|x| &x.id == a.get_ref());
        match (joint, point) {
            (Some(_), Some(_)) => Err(bad(
                a.span(),
                format!("`{}` is both a joint and a point", a.get_ref()),
                "ambiguous anchor",
                "rename the point: anchors are named by joint or point ids",
            )),
            (Some(j), None) => Ok(Anchor::Joint(JointId::new(j))),
            (None, Some(p)) => Ok(Anchor::Point(p)),
            (None, None) => {
                let mut names: Vec<String> = self.joints.iter().map(|j| j.id.clone()).collect();
                names.extend(self.points.iter().map(|p| p.id.clone()));
                Err(GraphError::new(
                    ErrorKind::UnknownJoint,
                    format!(
                        "`{}` is no anchor: neither a joint nor a point",
                        a.get_ref()
                    ),
                )
                .at(a.span(), "unknown anchor")
                .help(format!(
                    "anchors are the joints' and the [[point]]s' ids: {}",
                    list(&names)
                )))
            }
        }
    }

    fn on_body(&self, a: Anchor, body: BodyId) -> bool {
        match a {
            Anchor::Joint(j) => self.joints[j].bodies.contains(&body),
            Anchor::Point(p) => self.points[p].body == body,
        }
    }

    fn latched(&self, l: &Spanned<StrOr<Vec<SStr>>>) -> Result<Vec<JointId>> {
        match l.get_ref() {
            StrOr::Str(s) if s == "all" => Ok((0..self.joints.len()).map(JointId::new).collect()),
            StrOr::Str(s) => Err(bad(
                l.span(),
                format!("`latched = \"{s}\"`: a list of joint ids or \"all\""),
                "not a list",
                "write `latched = [\"J1\", \"J3\"]` or `latched = \"all\"`",
            )),
            StrOr::Other(ids) => {
                let mut out = Vec::new();
                for id in ids {
                    let j = self.structure_joint(id)?;
                    if out.contains(&j) {
                        return Err(bad(
                            id.span(),
                            format!("joint `{}` is latched twice", id.get_ref()),
                            "listed again",
                            "list each latched joint once",
                        ));
                    }
                    out.push(j);
                }
                Ok(out)
            }
        }
    }

    fn member(&self, m: &Spanned<RawMember>) -> Result<MemberSpec> {
        let span = m.span();
        let raw: &RawMember = m.get_ref();
        let what = "[[structure.member]]";
        let body_raw = required_in(&raw.body, "body", &span, what, "body = \"L1\"")?;
        let body = self.structure_body(body_raw)?;
        let between = required_in(
            &raw.between,
            "between",
            &span,
            what,
            "between = [\"A\", \"B\"]",
        )?;
        let ends = between.get_ref();
        if ends.len() != 2 {
            return Err(bad(
                between.span(),
                format!("a member is between two anchors, {} given", ends.len()),
                "two anchors",
                "write `between = [\"A\", \"B\"]` with joint or point ids on the body",
            ));
        }
        let mut anchors = [Anchor::Joint(JointId::new(0)); 2];
        for (i, e) in ends.iter().enumerate() {
            let a = self.anchor(e)?;
            if !self.on_body(a, body) {
                return Err(bad(
                    e.span(),
                    format!(
                        "`{}` is not an anchor of body `{}`",
                        e.get_ref(),
                        body_raw.get_ref()
                    ),
                    "not on this body",
                    "a member joins anchors of its own body: the joints that touch it and its [[point]]s",
                ));
            }
            anchors[i] = a;
        }
        if anchors[0] == anchors[1] {
            return Err(bad(
                between.span(),
                "a member joins two different anchors",
                "the same anchor twice",
                "name the member's two ends",
            ));
        }
        let section = raw
            .section
            .as_ref()
            .map(|s| self.section(s.get_ref(), s.span()))
            .transpose()?;
        Ok(MemberSpec {
            body,
            between: anchors,
            section,
            span,
        })
    }

    fn support(&self, s: &Spanned<RawSupport>) -> Result<SupportSpec> {
        let span = s.span();
        let raw: &RawSupport = s.get_ref();
        let what = "[[structure.support]]";
        let at_raw = required_in(&raw.at, "at", &span, what, "at = \"P\"")?;
        let at = self.anchor(at_raw)?;
        let fix_raw = required_in(&raw.fix, "fix", &span, what, "fix = [\"x\", \"y\", \"z\"]")?;
        let help = "`fix` lists any of x y z rx ry rz (translations and rotations in world axes), or is \"all\"";
        let mut fix = [false; 6];
        match fix_raw.get_ref() {
            StrOr::Str(s) if s == "all" => fix = [true; 6],
            StrOr::Str(s) => {
                return Err(bad(
                    fix_raw.span(),
                    format!("bad `fix = \"{s}\"`"),
                    "not a fix",
                    help,
                ));
            }
            StrOr::Other(names) => {
                if names.is_empty() {
                    return Err(bad(
                        fix_raw.span(),
                        "a support fixes nothing",
                        "empty",
                        help,
                    ));
                }
                for n in names {
                    let Some(d) = FIX_NAMES.iter().position(|f| f == n.get_ref()) else {
                        return Err(bad(
                            n.span(),
                            format!("`{}` is not a freedom", n.get_ref()),
                            "unknown freedom",
                            help,
                        ));
                    };
                    fix[d] = true;
                }
            }
        }
        Ok(SupportSpec { at, fix, span })
    }

    fn load(&self, l: &Spanned<RawLoad>) -> Result<LoadSpec> {
        let span = l.span();
        let raw: &RawLoad = l.get_ref();
        let what = "[[structure.load]]";
        let case = required_in(&raw.case, "case", &span, what, "case = \"tip\"")?;
        if case.get_ref().trim().is_empty() {
            return Err(bad(
                case.span(),
                "a load case needs a name",
                "empty",
                "e.g. `case = \"tip\"`",
            ));
        }
        let at = raw.at.as_ref().map(|a| self.anchor(a)).transpose()?;
        let force = raw
            .force
            .as_ref()
            .map(|v| self.vector(v, "force"))
            .transpose()?;
        let moment = raw
            .moment
            .as_ref()
            .map(|v| self.vector(v, "moment"))
            .transpose()?;
        let acceleration = raw
            .acceleration
            .as_ref()
            .map(|v| self.vector(v, "acceleration"))
            .transpose()?;
        let nodal = force.is_some() || moment.is_some();
        if nodal && at.is_none() {
            return Err(missing(
                &span,
                what,
                "at",
                "at = \"P\" (the anchor the force acts at)",
            ));
        }
        if !nodal && acceleration.is_none() {
            return Err(bad(
                span.start..span.start,
                "a load with neither a force, a moment nor an acceleration",
                "empty load",
                "give `force = [fx, fy, fz]` (N) and/or `moment` (N m) at an anchor, or `acceleration = [0, 0, -9.80665]` for self-weight",
            ));
        }
        if at.is_some() && !nodal {
            return Err(bad(
                raw.at.as_ref().expect("some").span(),
                "`at` without a force or moment",
                "nothing acts here",
                "add `force = [fx, fy, fz]` or `moment = [mx, my, mz]`, or drop `at` for an acceleration",
            ));
        }
        Ok(LoadSpec {
            case: case.get_ref().clone(),
            at,
            force: force.unwrap_or([0.0; 3]),
            moment: moment.unwrap_or([0.0; 3]),
            acceleration,
            span,
        })
    }
}
