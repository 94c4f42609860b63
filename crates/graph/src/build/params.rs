//! `[params]`: parsed, overridden from the command line, ordered so each follows those it
//! uses, and evaluated.

use super::{Builder, ParamOverride, list};
use crate::error::{ErrorKind, GraphError, Result, Span};
use crate::expr::{self, Expr};
use crate::model::Param;
use crate::raw::{self};
use std::collections::HashMap;

impl Builder<'_> {
    pub(super) fn resolve_params(
        &mut self,
        raw: &raw::RawParams,
        overrides: &[ParamOverride],
    ) -> Result<()> {
        let mut parsed: Vec<(String, Expr, Option<Span>, bool)> = Vec::new();
        for (name, value) in &raw.0 {
            if name == "k" || name == "N" {
                return Err(GraphError::new(
                    ErrorKind::BadValue,
                    format!(
                        "param `{name}` is reserved: inside modules it is the copy number or count"
                    ),
                )
                .at(value.span(), "reserved name")
                .help("rename the param"));
            }
            parsed.push((name.clone(), self.expr(value)?, Some(value.span()), false));
        }
        for o in overrides {
            let Some(slot) = parsed.iter_mut().find(|p| p.0 == o.name) else {
                return Err(GraphError::new(
                    ErrorKind::BadOverride,
                    format!("`--param {}`: the file has no param `{}`", o.name, o.name),
                )
                .help(format!(
                    "the params of this file are: {}",
                    list(&raw.0.iter().map(|p| p.0.clone()).collect::<Vec<_>>())
                )));
            };
            let e = expr::parse(&o.value).map_err(|err| {
                GraphError::new(
                    ErrorKind::BadOverride,
                    format!("`--param {}={}`: {}", o.name, o.value, err),
                )
                .help("the value is a number or an expression, e.g. `18`, `25deg`, `2*pi/3`")
            })?;
            slot.1 = e;
            slot.2 = None;
            slot.3 = true;
        }

        // Order params so that each follows those it uses (files may use later ones too).
        let names: HashMap<&str, usize> = parsed
            .iter()
            .enumerate()
            .map(|(i, p)| (p.0.as_str(), i))
            .collect();
        let mut state = vec![0u8; parsed.len()]; // 0 new, 1 on stack, 2 done
        let mut order = Vec::with_capacity(parsed.len());
        for start in 0..parsed.len() {
            visit_param(start, &parsed, &names, &mut state, &mut order)?;
        }
        for i in order {
            let (name, e, span, overridden) = parsed[i].clone();
            let value = self.eval(&e, None).map_err(|err| {
                // An override's spans are offsets into the command-line value, not the file:
                // say so instead of underlining whatever the file has there.
                match overrides
                    .iter()
                    .rev()
                    .find(|o| overridden && o.name == name)
                {
                    Some(o) => GraphError::new(
                        ErrorKind::BadOverride,
                        format!("`--param {}={}`: {}", o.name, o.value, err.message),
                    )
                    .help(err.help),
                    None => err,
                }
            })?;
            self.param_index.insert(name.clone(), self.params.len());
            self.params.push(Param {
                name,
                expr: e,
                value,
                overridden,
                span,
            });
        }
        Ok(())
    }
}

fn visit_param(
    i: usize,
    parsed: &[(String, Expr, Option<Span>, bool)],
    names: &HashMap<&str, usize>,
    state: &mut [u8],
    order: &mut Vec<usize>,
) -> Result<()> {
    match state[i] {
        2 => return Ok(()),
        1 => {
            let (name, e, span, _) = &parsed[i];
            let mut err = GraphError::new(
                ErrorKind::UnknownParameter,
                format!("param `{name}` depends on itself (through `{e}`)"),
            )
            .help("params may not refer to each other in a circle: give one of them a value");
            if let Some(s) = span {
                err = err.at(s.clone(), "circular definition");
            }
            return Err(err);
        }
        _ => {}
    }
    state[i] = 1;
    let (name, e, span, _) = &parsed[i];
    for (var, var_span) in e.variables() {
        match names.get(var.as_str()) {
            Some(&dep) => visit_param(dep, parsed, names, state, order)?,
            None => {
                let mut err = GraphError::new(
                    ErrorKind::UnknownParameter,
                    format!("param `{name}` uses `{var}`, which is not a param"),
                )
                .help(format!(
                    "declare `{var}` in [params]; the params are: {}",
                    list(&parsed.iter().map(|p| p.0.clone()).collect::<Vec<_>>())
                ));
                if span.is_some() {
                    err = err.at(var_span, "unknown parameter");
                }
                return Err(err);
            }
        }
    }
    state[i] = 2;
    order.push(i);
    Ok(())
}
