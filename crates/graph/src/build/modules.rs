//! `[[module]]` tables: the count, and the expansion into qualified copies (`id#k`) of the
//! module's joints, points, link joints and bodies.

use super::placement::PlacementExprs;
use super::{Builder, MAX_GRAPH_ELEMENTS, MAX_MODULE_COPIES};
use crate::error::{ErrorKind, GraphError, Result, Span};
use crate::expr::Expr;
use crate::raw::RawModule;
use serde_spanned::Spanned;
use std::collections::HashSet;

/// Module-local variables: the copy number `k` (1-based, as in qualified ids) and the count `N`.
#[derive(Clone, Copy)]
pub(super) struct Locals {
    pub(super) k: usize,
    pub(super) n: usize,
}

impl Locals {
    pub(super) fn lookup(&self, name: &str) -> Option<f64> {
        match name {
            "k" => Some(self.k as f64),
            "N" => Some(self.n as f64),
            _ => None,
        }
    }

    pub(super) fn substitute(&self, e: &Expr) -> Expr {
        e.substitute(&|name: &str| self.lookup(name).map(Expr::number))
    }
}

/// How body names of a joint table map to bodies of the mechanism.
pub(super) struct Naming<'a> {
    /// `None` at top level; `Some` inside a module copy.
    pub(super) copy: Option<CopyNaming<'a>>,
}

pub(super) struct CopyNaming<'a> {
    pub(super) k: usize,
    pub(super) n: usize,
    pub(super) shared: &'a HashSet<String>,
    /// In `[[module.link]]` tables `next:` names a body of copy k+1.
    pub(super) link: bool,
}

impl Naming<'_> {
    pub(super) fn id(&self, id: &str) -> String {
        match &self.copy {
            None => id.to_string(),
            Some(c) => format!("{id}#{}", c.k),
        }
    }

    pub(super) fn body(&self, name: &Spanned<String>) -> Result<String> {
        let raw = name.get_ref().as_str();
        let Some(c) = &self.copy else {
            return Ok(raw.to_string());
        };
        if let Some(rest) = raw.strip_prefix("next:") {
            if !c.link {
                return Err(GraphError::new(
                    ErrorKind::BadModule,
                    format!("`{raw}`: `next:` bodies belong in `[[module.link]]` joints"),
                )
                .at(name.span(), "`next:` outside a link joint")
                .help("move this joint to a `[[module.link]]` table, or drop the `next:` prefix"));
            }
            if c.shared.contains(rest) {
                return Err(GraphError::new(
                    ErrorKind::BadModule,
                    format!("`{raw}`: `{rest}` is shared by all copies, it has no `next` copy"),
                )
                .at(name.span(), "shared body")
                .help(format!("write `{rest}` without the `next:` prefix")));
            }
            return Ok(format!("{rest}#{}", c.k % c.n + 1));
        }
        if c.shared.contains(raw) {
            Ok(raw.to_string())
        } else {
            Ok(format!("{raw}#{}", c.k))
        }
    }
}

impl Builder<'_> {
    /// A module copy's tree of an expression as written: `k` and `N` substituted, simplified.
    /// One that names neither is the same tree in every copy: it is simplified once and the
    /// copies share its nodes (the memo checks that the expression is the one it stored).
    pub(super) fn in_copy(&self, e: &Expr, locals: Locals) -> Expr {
        let names_locals = e
            .variables()
            .iter()
            .any(|(name, _)| name == "k" || name == "N");
        if e.span.is_empty() || names_locals {
            return locals.substitute(e);
        }
        let key = (e.span.start, e.span.end);
        let mut memo = self.copy_trees.borrow_mut();
        if let Some((written, in_copy)) = memo.get(&key)
            && written == e
        {
            return in_copy.clone();
        }
        let in_copy = locals.substitute(e);
        memo.insert(key, (e.clone(), in_copy.clone()));
        in_copy
    }

    /// A module's id (for messages) and its number of copies, checked against
    /// [`MAX_MODULE_COPIES`].
    pub(super) fn module_count<'m>(
        &self,
        m: &'m Spanned<RawModule>,
    ) -> Result<(&'m str, usize, Span)> {
        let span = m.span();
        let raw = m.get_ref();
        let module_id = raw.id.as_ref().map_or("module", |s| s.get_ref().as_str());
        let count_raw = raw.count.as_ref().ok_or_else(|| {
            GraphError::new(
                ErrorKind::MissingField,
                format!("module `{module_id}` has no `count`"),
            )
            .at(span.clone(), "this module")
            .help("say how many copies: `count = 12` or `count = \"units\"` (a param)")
        })?;
        let count_expr = self.expr(count_raw)?;
        let count = self.eval(&count_expr, None)?;
        if !(count >= 1.0 && count.fract() == 0.0 && count <= MAX_MODULE_COPIES as f64) {
            return Err(GraphError::new(
                ErrorKind::BadModule,
                format!("module `{module_id}`: count must be a whole number from 1 to {MAX_MODULE_COPIES}, got {count}"),
            )
            .at(count_raw.span(), "not a valid count")
            .help("use a positive whole number (or a param holding one)"));
        }
        Ok((module_id, count as usize, count_raw.span()))
    }

    pub(super) fn expand_module(&mut self, m: &Spanned<RawModule>) -> Result<()> {
        let span = m.span();
        let raw = m.get_ref();
        let (module_id, n, count_span) = self.module_count(m)?;
        // Checked before anything is expanded, so a file over the limit costs nothing.
        let per_copy = 1 + raw.joint.len() + raw.point.len() + raw.link.len();
        let total = self.joints.len() + self.points.len() + self.copies;
        if n.saturating_mul(per_copy).saturating_add(total) > MAX_GRAPH_ELEMENTS {
            return Err(GraphError::new(
                ErrorKind::TooLarge,
                format!(
                    "the graph is too large: module `{module_id}` would make {n} copies of {} joints and points, {} elements with the {total} before it, above the limit of {MAX_GRAPH_ELEMENTS} joints, points and copies in all",
                    per_copy - 1,
                    n.saturating_mul(per_copy).saturating_add(total)
                ),
            )
            .at(count_span, "too many copies")
            .help("analyse fewer copies (a smaller `count`, e.g. `--param n=…`); `screwkit mobility` of a cyclically symmetric ring needs no expansion (\"Cyclic symmetry\" in docs/graph-format.md); see \"Limits\" there"));
        }
        self.copies += n;
        // The copies' joints and points in one allocation each (joints are ~700 bytes: growing
        // by doubling would hold up to twice that, and three times while it moves).
        self.joints.reserve(n * (raw.joint.len() + raw.link.len()));
        self.points.reserve(n * raw.point.len());
        let cyclic = raw.cyclic.as_ref().is_some_and(|c| *c.get_ref());
        let shared: HashSet<String> = raw.shared.iter().map(|s| s.get_ref().clone()).collect();

        let placement = PlacementExprs::parse(self, raw, module_id, span)?;
        let mut placements = Vec::with_capacity(n);
        for k in 1..=n {
            placements.push(placement.of(self, module_id, k, n)?);
        }
        // Copy k's ids: its own (`link: false`) or the link joints' between k and k + 1.
        let copy_naming = |k: usize, link: bool| Naming {
            copy: Some(CopyNaming {
                k,
                n,
                shared: &shared,
                link,
            }),
        };
        for k in 1..=n {
            let locals = Locals { k, n };
            let naming = copy_naming(k, false);
            for j in &raw.joint {
                self.add_joint(j, &naming, Some(locals), &placements[k - 1], None)?;
            }
            for p in &raw.point {
                self.add_point(p, &naming, Some(locals), &placements[k - 1])?;
            }
        }
        let links = if cyclic { n } else { n - 1 };
        for k in 1..=links {
            let locals = Locals { k, n };
            let naming = copy_naming(k, true);
            let next = &placements[k % n];
            for j in &raw.link {
                self.add_joint(j, &naming, Some(locals), &placements[k - 1], Some(next))?;
            }
        }
        // Mass properties last: every body of every copy exists by now.
        for k in 1..=n {
            let locals = Locals { k, n };
            let naming = copy_naming(k, false);
            for t in &raw.body {
                let b = self.body_mass(t, Some((&naming, locals, &placements[k - 1])))?;
                self.module_bodies.push(b);
            }
        }
        Ok(())
    }
}
