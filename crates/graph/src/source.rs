//! The text of a graph file and the mapping from byte offsets to lines and columns.

use crate::error::{ErrorKind, GraphError};

/// A graph file's name (as the user gave it) and its text.
#[derive(Debug, Clone)]
pub struct Source {
    /// The file's name as the user gave it (for messages).
    pub name: String,
    /// The file's text.
    pub text: String,
}

impl Source {
    /// A source named `name` with text `text`.
    pub fn new(name: impl Into<String>, text: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            text: text.into(),
        }
    }

    /// 1-based line and column (in characters) of a byte offset; offsets past the end map to the
    /// end of the text.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let before = &self.text[..floor_char_boundary(&self.text, offset)];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let column = before[line_start..].chars().count() + 1;
        (line, column)
    }

    /// `file:line:column` of a byte offset, the prefix every diagnostic starts with.
    pub fn location(&self, offset: usize) -> String {
        let (line, column) = self.line_col(offset);
        format!("{}:{line}:{column}", self.name)
    }

    /// A graph file as read from disk. Bytes that are not UTF-8 are refused at the first bad
    /// one, located like every other error: line 1 + the line feeds before it, column 1 + the
    /// characters (not bytes) between the line's start and it, the convention of
    /// [`Source::line_col`].
    pub fn from_bytes(name: impl Into<String>, bytes: Vec<u8>) -> Result<Source, Box<NotUtf8>> {
        let name = name.into();
        match String::from_utf8(bytes) {
            Ok(text) => Ok(Source { name, text }),
            Err(e) => {
                let error = not_utf8(e.as_bytes(), e.utf8_error());
                // The lossy text keeps the valid prefix byte for byte, so the error's offset has
                // the same line and column in it as in the file, and it lands on the first U+FFFD.
                let text = String::from_utf8_lossy(e.as_bytes()).into_owned();
                Err(Box::new(NotUtf8 {
                    error,
                    source: Source { name, text },
                }))
            }
        }
    }
}

/// A graph file that is not UTF-8: the error, with its span in `source`, the file as text with
/// each bad sequence replaced by U+FFFD (for showing the line; the span underlines the first).
#[derive(Debug, Clone)]
pub struct NotUtf8 {
    /// The error, spanning the first bad byte sequence.
    pub error: GraphError,
    /// The file as text, each bad sequence replaced by U+FFFD.
    pub source: Source,
}

impl std::fmt::Display for NotUtf8 {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let at = self.error.span.as_ref().map_or(0, |s| s.start);
        write!(f, "{}: {}", self.source.location(at), self.error)
    }
}

impl std::error::Error for NotUtf8 {}

fn not_utf8(bytes: &[u8], e: std::str::Utf8Error) -> GraphError {
    let start = e.valid_up_to();
    let end = e.error_len().map_or(bytes.len(), |n| start + n);
    let hex = bytes[start..end]
        .iter()
        .map(|b| format!("0x{b:02X}"))
        .collect::<Vec<_>>()
        .join(" ");
    let message = match e.error_len() {
        Some(1) => format!("the file is not UTF-8 text: byte {hex} is not part of a character"),
        Some(_) => format!("the file is not UTF-8 text: bytes {hex} are not a character"),
        None => format!("the file is not UTF-8 text: it ends inside a character ({hex})"),
    };
    // UTF-16 starts with a byte-order mark that cannot occur in UTF-8 (editors on Windows write it).
    let help = if bytes.starts_with(&[0xFF, 0xFE]) || bytes.starts_with(&[0xFE, 0xFF]) {
        "the file starts with a UTF-16 byte-order mark: save it as UTF-8 \
         (e.g. `iconv -f UTF-16 -t UTF-8`)"
    } else {
        "graph files are UTF-8 text: save the file as UTF-8 (from Latin-1, for instance, \
         with `iconv -f LATIN1 -t UTF-8`)"
    };
    // U+FFFD, which stands for the bad bytes in the lossy text, is three bytes long.
    GraphError::new(ErrorKind::Encoding, message)
        .at(start..start + '\u{FFFD}'.len_utf8(), "not UTF-8")
        .help(help)
}

fn floor_char_boundary(s: &str, mut i: usize) -> usize {
    while i > 0 && !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_and_columns_are_one_based() {
        let s = Source::new("f.toml", "ab\ncdé\nx");
        assert_eq!(s.line_col(0), (1, 1));
        assert_eq!(s.line_col(3), (2, 1));
        assert_eq!(s.line_col(5), (2, 3));
        // 'é' is two bytes: the offset after it is column 4 of line 2.
        assert_eq!(s.line_col(7), (2, 4));
        assert_eq!(s.line_col(8), (3, 1));
        assert_eq!(s.line_col(1000), (3, 2));
        assert_eq!(s.location(3), "f.toml:2:1");
    }
}
