//! Reading XML values with their places: the document, attributes with their byte spans, and
//! numbers and vectors parsed from attribute text the way URDF and MJCF write them
//! (whitespace-separated decimal numbers).

use crate::error::{ImportError, ImportErrorKind as Kind, Result, Span};
use nalgebra::Vector3;
use roxmltree::{Document, Node, ParsingOptions};

/// Nodes a document may have. Far above any real model (a humanoid has a few thousand), and it
/// bounds the memory a hostile file can make the parser take.
pub const MAX_NODES: u32 = 5_000_000;

/// Parse the text. DTDs are refused: neither format uses one, and entity expansion is the one
/// way a small XML file becomes a large one.
pub fn parse(text: &str) -> Result<Document<'_>> {
    let options = ParsingOptions {
        allow_dtd: false,
        nodes_limit: MAX_NODES,
        ..ParsingOptions::default()
    };
    Document::parse_with_options(text, options).map_err(|e| {
        let pos = e.pos();
        let at = offset_of(text, pos.row as usize, pos.col as usize);
        let end = next_char_end(text, at);
        ImportError::new(Kind::Xml, format!("not well-formed XML: {e}"))
            .at(at..end, "here")
            .help(match e {
                roxmltree::Error::DtdDetected => {
                    "remove the <!DOCTYPE …> declaration: URDF and MJCF files have none"
                }
                roxmltree::Error::NodesLimitReached => {
                    "the file has more than 5 000 000 XML nodes; split the model"
                }
                _ => "correct the XML (an editor with XML checking shows the first error)",
            })
    })
}

/// The byte offset of a 1-based row and column (in characters), clamped to the text.
fn offset_of(text: &str, row: usize, col: usize) -> usize {
    let mut offset = 0;
    for (i, line) in text.split_inclusive('\n').enumerate() {
        if i + 1 == row {
            let within = line
                .char_indices()
                .nth(col.saturating_sub(1))
                .map_or(line.len(), |(b, _)| b);
            return offset + within;
        }
        offset += line.len();
    }
    text.len()
}

fn next_char_end(text: &str, at: usize) -> usize {
    text.get(at..)
        .and_then(|rest| rest.chars().next())
        .map_or(at, |c| at + c.len_utf8())
}

/// An element's name in its start tag (`<joint`), the place errors about the whole element
/// point at: the element itself may span hundreds of lines.
pub fn tag_span(node: Node) -> Span {
    let start = node.range().start;
    let name = node.tag_name().name();
    start..(start + 1 + name.len()).min(node.range().end)
}

/// An attribute's text and the byte span of its value (between the quotes).
#[derive(Debug, Clone)]
pub struct Attr<'a> {
    pub value: &'a str,
    pub span: Span,
}

/// The attribute `name` of `node`, if it has one.
pub fn attr<'a>(node: Node<'a, '_>, name: &str) -> Option<Attr<'a>> {
    node.attribute_node(name).map(|a| Attr {
        value: a.value(),
        span: a.range_value(),
    })
}

/// The attribute `name` of `node`, or an error naming what it is for.
pub fn required<'a>(node: Node<'a, '_>, name: &str, what: &str) -> Result<Attr<'a>> {
    attr(node, name).ok_or_else(|| {
        ImportError::new(
            Kind::Missing,
            format!("<{}> has no `{name}` attribute", node.tag_name().name()),
        )
        .at(tag_span(node), format!("needs `{name}`"))
        .help(format!("add {name}=\"…\": {what}"))
    })
}

/// The first child element named `name`.
pub fn child<'a, 'i>(node: Node<'a, 'i>, name: &str) -> Option<Node<'a, 'i>> {
    node.children()
        .find(|c| c.is_element() && c.tag_name().name() == name)
}

/// Exactly `N` finite numbers.
pub fn numbers<const N: usize>(a: &Attr, what: &str) -> Result<[f64; N]> {
    let mut out = [0.0; N];
    let mut count = 0;
    for word in a.value.split_ascii_whitespace() {
        let x: f64 = word.parse().map_err(|_| {
            ImportError::new(Kind::BadValue, format!("{what}: `{word}` is not a number"))
                .at(a.span.clone(), "not a number")
                .help("write decimal numbers separated by spaces, e.g. \"0 0.1 0\"")
        })?;
        if !x.is_finite() {
            return Err(ImportError::new(
                Kind::BadValue,
                format!("{what}: `{word}` is not a finite number"),
            )
            .at(a.span.clone(), "not finite")
            .help("every coordinate must be a finite number"));
        }
        if count < N {
            out[count] = x;
        }
        count += 1;
    }
    if count != N {
        return Err(ImportError::new(
            Kind::BadValue,
            format!("{what} needs {N} numbers, got {count}"),
        )
        .at(a.span.clone(), format!("{count} numbers"))
        .help(format!("write {N} numbers separated by spaces")));
    }
    Ok(out)
}

pub fn vector3(a: &Attr, what: &str) -> Result<Vector3<f64>> {
    let [x, y, z] = numbers::<3>(a, what)?;
    Ok(Vector3::new(x, y, z))
}

/// A direction: three numbers, not all zero, normalised.
pub fn direction(a: &Attr, what: &str) -> Result<Vector3<f64>> {
    let v = vector3(a, what)?;
    let n = v.norm();
    if n > 0.0 && n.is_finite() {
        Ok(v / n)
    } else {
        Err(
            ImportError::new(Kind::BadAxis, format!("{what} is zero or too large"))
                .at(a.span.clone(), "no direction")
                .help("give a non-zero direction of moderate size, e.g. \"0 0 1\""),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_and_columns_become_byte_offsets() {
        let text = "ab\ncdé\nx";
        assert_eq!(offset_of(text, 1, 1), 0);
        assert_eq!(offset_of(text, 2, 1), 3);
        assert_eq!(offset_of(text, 2, 4), 7);
        assert_eq!(offset_of(text, 3, 1), 8);
        assert_eq!(offset_of(text, 9, 1), text.len());
    }

    #[test]
    fn the_syntax_error_is_located() {
        let text = "<robot>\n  <link name=\"a\">\n</robot>";
        let e = parse(text).unwrap_err();
        assert_eq!(e.kind, Kind::Xml);
        let span = e.span.unwrap();
        // roxmltree reports the mismatched close tag on line 3.
        assert_eq!(text[..span.start].matches('\n').count(), 2);
    }

    #[test]
    fn numbers_are_counted_and_finite() {
        let a = |v: &'static str| Attr {
            value: v,
            span: 0..v.len(),
        };
        assert_eq!(
            numbers::<3>(&a(" 1  2\t3 "), "xyz").unwrap(),
            [1.0, 2.0, 3.0]
        );
        assert!(
            numbers::<3>(&a("1 2"), "xyz")
                .unwrap_err()
                .message
                .contains("got 2")
        );
        assert!(numbers::<3>(&a("1 2 3 4"), "xyz").is_err());
        assert_eq!(
            numbers::<1>(&a("inf"), "x").unwrap_err().kind,
            Kind::BadValue
        );
        assert_eq!(
            numbers::<1>(&a("1,5"), "x").unwrap_err().kind,
            Kind::BadValue
        );
        assert_eq!(
            direction(&a("0 0 0"), "axis").unwrap_err().kind,
            Kind::BadAxis
        );
        assert_eq!(direction(&a("0 0 2"), "axis").unwrap(), Vector3::z());
    }
}
