//! A study's result as a tree of values addressed by dotted paths (`fb.joints.A.q`,
//! `sim.points.P.velocity.0`), and its shape: the same tree with types for values, known
//! before anything is computed so that a claim naming a path the result does not have is
//! refused with the claim's span before any study runs.

use std::sync::Arc;

/// A value at a leaf of a result, or of an expression.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A number (SI).
    Num(f64),
    /// A vector in the ground frame (a position, a velocity): three components.
    Vector(Vec<f64>),
    /// A list of numbers of no fixed length (the singular values): indexed, nothing else.
    List(Vec<f64>),
    /// Values at the sample times `t` of one simulate study; items are numbers or vectors.
    Series {
        /// The sample times (s), shared by the study's series.
        t: Arc<[f64]>,
        /// One item per sample time.
        items: Vec<Value>,
    },
}

/// The type of a value. Series remember their study: two series combine only when they
/// share the time base.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Type {
    /// A number.
    Num,
    /// A three-component vector.
    Vector,
    /// A list of numbers.
    List,
    /// A series of one study's samples.
    Series {
        /// The study whose time base it has.
        study: String,
        /// The type of each item.
        item: Box<Type>,
    },
}

impl Type {
    /// `a number`, `a series of vectors`, …, for messages.
    pub fn describe(&self) -> String {
        match self {
            Type::Num => "a number".to_string(),
            Type::Vector => "a vector".to_string(),
            Type::List => "a list".to_string(),
            Type::Series { item, .. } => format!(
                "a series of {}",
                match **item {
                    Type::Vector => "vectors",
                    _ => "numbers",
                }
            ),
        }
    }
}

/// A result tree. `Null` is a field the task leaves without a value in this case (the
/// finite mobility of a mechanism too large for the dense analysis).
#[derive(Debug, Clone, PartialEq)]
pub enum Node {
    /// Named children, in the task's order.
    Map(Vec<(String, Node)>),
    /// A value.
    Leaf(Value),
    /// No value here in this case; the text says why.
    Null(String),
}

/// The shape of a result tree.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Shape {
    /// Named children.
    Map(Vec<(String, Shape)>),
    /// A value of this type.
    Leaf(Type),
}

impl Node {
    /// A number leaf.
    pub fn num(x: f64) -> Node {
        Node::Leaf(Value::Num(x))
    }

    /// A vector leaf.
    pub fn vector(v: &[f64]) -> Node {
        Node::Leaf(Value::Vector(v.to_vec()))
    }

    /// The shape of this tree; `study` names the series. A `Null` has the type `null_as`
    /// gives for its path (the type the value has when it exists).
    pub fn shape(&self, study: &str) -> Shape {
        match self {
            Node::Map(m) => {
                Shape::Map(m.iter().map(|(k, n)| (k.clone(), n.shape(study))).collect())
            }
            Node::Leaf(v) => Shape::Leaf(type_of(v, study)),
            Node::Null(_) => Shape::Leaf(Type::Num),
        }
    }
}

fn type_of(v: &Value, study: &str) -> Type {
    match v {
        Value::Num(_) => Type::Num,
        Value::Vector(_) => Type::Vector,
        Value::List(_) => Type::List,
        Value::Series { items, .. } => Type::Series {
            study: study.to_string(),
            item: Box::new(items.first().map_or(Type::Num, |i| type_of(i, study))),
        },
    }
}

/// One step of a resolved path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Step {
    /// A map's key (it may hold dots).
    Key(String),
    /// A vector's or a list's component, from 0.
    Component(usize),
}

/// Why a path does not resolve: the prefix that did, what is there instead.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PathError {
    /// What does not resolve.
    pub message: String,
    /// The paths there are instead.
    pub help: String,
}

/// Resolve `segments` (the path after the study id) in `shape`. Keys may hold dots (a
/// multi-freedom joint `S.2`): at a map the longest run of segments that is a key wins.
pub fn resolve(shape: &Shape, segments: &[&str]) -> Result<(Vec<Step>, Type), PathError> {
    let mut steps = Vec::new();
    let mut at = shape;
    let mut done: Vec<&str> = Vec::new();
    let mut i = 0;
    while i < segments.len() {
        match at {
            Shape::Map(entries) => {
                let found = (i + 1..=segments.len()).rev().find_map(|j| {
                    let key = segments[i..j].join(".");
                    entries
                        .iter()
                        .find(|(k, _)| *k == key)
                        .map(|(k, s)| (j, k.clone(), s))
                });
                let Some((j, key, next)) = found else {
                    let keys: Vec<&str> = entries.iter().map(|(k, _)| k.as_str()).collect();
                    let here = if done.is_empty() {
                        "the result".to_string()
                    } else {
                        format!("`{}`", done.join("."))
                    };
                    return Err(PathError {
                        message: format!("{here} has no `{}`", segments[i]),
                        help: format!("{here} has: {}", list(&keys)),
                    });
                };
                steps.push(Step::Key(key));
                done.extend(&segments[i..j]);
                at = next;
                i = j;
            }
            Shape::Leaf(t) => {
                let rest = segments[i..].join(".");
                let component = segments[i]
                    .parse::<usize>()
                    .ok()
                    .filter(|_| i + 1 == segments.len());
                let item_vector = matches!(t, Type::Series { item, .. } if **item == Type::Vector);
                return match (component, t) {
                    (Some(c), Type::Vector) if c < 3 => {
                        steps.push(Step::Component(c));
                        Ok((steps, Type::Num))
                    }
                    (Some(c), Type::List) => {
                        steps.push(Step::Component(c));
                        Ok((steps, Type::Num))
                    }
                    (Some(c), Type::Series { study, .. }) if item_vector => {
                        steps.push(Step::Component(c));
                        Ok((
                            steps,
                            Type::Series {
                                study: study.clone(),
                                item: Box::new(Type::Num),
                            },
                        ))
                    }
                    _ => Err(PathError {
                        message: format!(
                            "`{}` is {} and has no `{rest}`",
                            done.join("."),
                            t.describe()
                        ),
                        help: "a vector's components are `.0`, `.1`, `.2` (x, y, z), a list's `.0`, `.1`, …; a number has no parts".to_string(),
                    }),
                };
            }
        }
    }
    match at {
        Shape::Leaf(t) => Ok((steps, t.clone())),
        Shape::Map(entries) => {
            let keys: Vec<&str> = entries.iter().map(|(k, _)| k.as_str()).collect();
            Err(PathError {
                message: format!("`{}` is a table, not a value", done.join(".")),
                help: format!("continue the path with one of: {}", list(&keys)),
            })
        }
    }
}

/// The value at a resolved path.
pub fn get(node: &Node, steps: &[Step]) -> Result<Value, String> {
    let mut at = node;
    for (n, step) in steps.iter().enumerate() {
        match (step, at) {
            (Step::Key(k), Node::Map(m)) => {
                at = m
                    .iter()
                    .find(|(key, _)| key == k)
                    .map(|(_, v)| v)
                    .ok_or_else(|| format!("the result has no `{k}`"))?;
            }
            (Step::Component(c), Node::Leaf(v)) if n + 1 == steps.len() => {
                return component(v, *c);
            }
            (_, Node::Null(why)) => return Err(why.clone()),
            _ => return Err("the result does not have this path".to_string()),
        }
    }
    match at {
        Node::Leaf(v) => Ok(v.clone()),
        Node::Null(why) => Err(why.clone()),
        Node::Map(_) => Err("the path names a table".to_string()),
    }
}

fn component(v: &Value, c: usize) -> Result<Value, String> {
    match v {
        Value::Vector(x) | Value::List(x) => x
            .get(c)
            .map(|x| Value::Num(*x))
            .ok_or_else(|| format!("the vector has {} components, not {}", x.len(), c + 1)),
        Value::Series { t, items } => Ok(Value::Series {
            t: t.clone(),
            items: items
                .iter()
                .map(|i| component(i, c))
                .collect::<Result<_, _>>()?,
        }),
        Value::Num(_) => Err("a number has no components".to_string()),
    }
}

fn list(keys: &[&str]) -> String {
    const MAX: usize = 16;
    let mut s = keys
        .iter()
        .take(MAX)
        .copied()
        .collect::<Vec<_>>()
        .join(", ");
    if keys.len() > MAX {
        s.push_str(&format!(", … ({} in all)", keys.len()));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn joints() -> Shape {
        let q = Shape::Map(vec![("q".into(), Shape::Leaf(Type::Num))]);
        Shape::Map(vec![(
            "joints".into(),
            Shape::Map(vec![
                ("S.1".into(), q.clone()),
                ("S.2".into(), q.clone()),
                ("S".into(), q),
            ]),
        )])
    }

    #[test]
    fn a_key_with_a_dot_is_found_as_one_segment_run() {
        // `joints.S.2.q`: the freedom `S.2` of a multi-freedom joint, not `S` then `2`.
        let (steps, t) = resolve(&joints(), &["joints", "S", "2", "q"]).unwrap();
        assert_eq!(t, Type::Num);
        assert_eq!(steps[1], Step::Key("S.2".into()));
        let (steps, _) = resolve(&joints(), &["joints", "S", "q"]).unwrap();
        assert_eq!(steps[1], Step::Key("S".into()));
        let e = resolve(&joints(), &["joints", "T", "q"]).unwrap_err();
        assert_eq!(e.message, "`joints` has no `T`");
        assert_eq!(e.help, "`joints` has: S.1, S.2, S");
    }
}
