//! MJCF `<default>` classes, for the attributes the reader uses: an element's own attribute,
//! else its class's default, else that class's parent's, up to the root class `main`.
//!
//! An element's class is its `class` attribute, else the `childclass` of the nearest enclosing
//! body or frame that has one, else `main` — MuJoCo's rule.

use crate::error::{ImportError, ImportErrorKind as Kind, Result};
use crate::xml::{Attr, attr, tag_span};
use roxmltree::Node;
use std::collections::HashMap;

/// The root class's name.
pub const MAIN: &str = "main";

/// One default class: its parent class and its element defaults by tag (`joint`, `site`).
#[derive(Debug)]
struct Class<'a, 'i> {
    parent: Option<String>,
    elements: HashMap<&'a str, Node<'a, 'i>>,
}

#[derive(Debug, Default)]
pub struct Defaults<'a, 'i> {
    classes: HashMap<String, Class<'a, 'i>>,
}

impl<'a, 'i> Defaults<'a, 'i> {
    /// The classes of every `<default>` under `mujoco`, nested ones inheriting from the one they
    /// are in. Iterative: nesting depth is the file's to choose.
    pub fn read(mujoco: Node<'a, 'i>) -> Result<Self> {
        let mut d = Defaults::default();
        let mut stack: Vec<(Node<'a, 'i>, Option<String>)> = mujoco
            .children()
            .filter(|c| c.is_element() && c.tag_name().name() == "default")
            .map(|c| (c, None))
            .collect();
        stack.reverse();
        while let Some((node, parent)) = stack.pop() {
            let name = match (attr(node, "class"), &parent) {
                (Some(a), _) => a.value.to_string(),
                // The top-level <default> is `main` when it has no class.
                (None, None) => MAIN.to_string(),
                (None, Some(_)) => {
                    return Err(ImportError::new(
                        Kind::Missing,
                        "a nested <default> has no `class`",
                    )
                    .at(tag_span(node), "needs class=\"…\"")
                    .help("name every nested default class: <default class=\"NAME\">"));
                }
            };
            if d.classes.contains_key(&name) {
                return Err(ImportError::new(
                    Kind::DuplicateName,
                    format!("default class `{name}` is defined twice"),
                )
                .at(tag_span(node), "again")
                .help("class names are unique: rename one"));
            }
            let mut elements = HashMap::new();
            for c in node.children().filter(|c| c.is_element()) {
                if c.tag_name().name() == "default" {
                    stack.push((c, Some(name.clone())));
                } else {
                    elements.insert(c.tag_name().name(), c);
                }
            }
            d.classes.insert(name, Class { parent, elements });
        }
        Ok(d)
    }

    /// Check that `class` exists (a `class` or `childclass` attribute names one).
    pub fn check(&self, class: &Attr) -> Result<()> {
        if self.classes.contains_key(class.value) || class.value == MAIN {
            Ok(())
        } else {
            let mut names: Vec<&String> = self.classes.keys().collect();
            names.sort();
            Err(ImportError::new(
                Kind::UnknownName,
                format!("no default class is named `{}`", class.value),
            )
            .at(class.span.clone(), "no such class")
            .help(format!(
                "the classes are: {}",
                names
                    .iter()
                    .map(|n| format!("`{n}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )))
        }
    }

    /// The attribute `name` of `node` (a `joint` or `site`), from the element or its class chain.
    pub fn get(&self, node: Node<'a, 'i>, class: &str, name: &str) -> Option<Attr<'a>> {
        if let Some(a) = attr(node, name) {
            return Some(a);
        }
        let tag = node.tag_name().name();
        let mut c = Some(class.to_string());
        // A chain longer than the number of classes would be a cycle, which nesting cannot make;
        // the bound only keeps the loop finite by construction.
        for _ in 0..=self.classes.len() {
            let Some(name_c) = c else { break };
            let Some(class) = self.classes.get(&name_c) else {
                break;
            };
            if let Some(a) = class.elements.get(tag).and_then(|e| attr(*e, name)) {
                return Some(a);
            }
            c = class.parent.clone();
        }
        None
    }
}
