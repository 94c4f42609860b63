//! A graph file that is not UTF-8 is refused at its first bad byte, located like every other
//! error (`Source::line_col`: line 1 + the line feeds before it, column 1 + the characters, not
//! bytes, from the line's start). The expected places are counted by hand in each case, with
//! multi-byte characters before the bad byte so that a column counted in bytes would differ.

use screwkit_graph::{ErrorKind, NotUtf8, Source, load};

/// A valid file: what the cases break.
const GOOD: &str = r#"name = "two bodies, one hinge"
ground = "frame"

[[joint]]
id = "J1"
kind = "revolute"
bodies = ["frame", "link"]
at = [0, 0, 0]
axis = [0, 0, 1]
"#;

/// The error for `bytes`, with its `(line, column)`; panics when the bytes are accepted.
#[track_caller]
fn refused(bytes: Vec<u8>) -> (Box<NotUtf8>, (usize, usize)) {
    let e = Source::from_bytes("bad.toml", bytes).expect_err("not UTF-8, so refused");
    assert_eq!(e.error.kind, ErrorKind::Encoding, "{e:?}");
    let span = e.error.span.clone().expect("the error has a place");
    // The span is in the lossy text and underlines the replacement of the bad bytes.
    assert_eq!(&e.source.text[span.clone()], "\u{FFFD}", "{e:?}");
    assert!(!e.error.help.is_empty() && !e.error.label.is_empty());
    let at = e.source.line_col(span.start);
    (e, at)
}

fn with(prefix: &[u8], bad: &[u8], suffix: &[u8]) -> Vec<u8> {
    [prefix, bad, suffix].concat()
}

#[test]
fn valid_utf8_is_read_as_it_is() {
    let text = format!("# Grübler–Kutzbach: “Ω”\n{GOOD}");
    let s = Source::from_bytes("good.toml", text.clone().into_bytes()).unwrap();
    assert_eq!(
        (s.name.as_str(), s.text.as_str()),
        ("good.toml", text.as_str())
    );
    load(&s, &[]).expect("a valid file loads");
}

#[test]
fn bad_first_byte_is_line_1_column_1() {
    let (e, at) = refused(with(b"", &[0xFF], GOOD.as_bytes()));
    assert_eq!(at, (1, 1));
    assert_eq!(e.to_string().split(": ").next(), Some("bad.toml:1:1"));
    assert!(e.error.message.contains("byte 0xFF"), "{}", e.error.message);
    // Only the bad byte is replaced: the rest of the file is shown as it is.
    assert_eq!(e.source.text, format!("\u{FFFD}{GOOD}"));
}

#[test]
fn bad_byte_after_multibyte_characters_counts_characters() {
    // Line 3 is "# Grübler–Kutzbach: " (20 characters, 23 bytes: ü is 2, – is 3) and then é
    // in Latin-1 (0xE9, which in UTF-8 would start a 3-byte character; 'r' cannot continue it).
    let prefix = format!("{GOOD}\n# Grübler–Kutzbach: ");
    let (e, at) = refused(with(prefix.as_bytes(), &[0xE9], b"r\nx = 1\n"));
    assert_eq!(at, (11, 21), "GOOD is 9 lines, then a blank one");
    assert_eq!(e.to_string().split(": ").next(), Some("bad.toml:11:21"));
    assert!(e.error.message.contains("0xE9"), "{}", e.error.message);
    assert!(e.error.help.contains("UTF-8"), "{}", e.error.help);
}

#[test]
fn bad_bytes_inside_a_line_of_wide_characters() {
    // A 4-byte character cut after 3 bytes, then a quote: "name = "Kurbelschwinge “Ω” für " is
    // 31 characters and 37 bytes (“ and ” are 3 bytes each, Ω and ü 2).
    let prefix = "name = \"Kurbelschwinge “Ω” für ";
    let (e, at) = refused(with(prefix.as_bytes(), &[0xF0, 0x9F, 0x98], b"\"\n"));
    assert_eq!(at, (1, 32));
    assert!(
        e.error.message.contains("0xF0 0x9F 0x98"),
        "{}",
        e.error.message
    );
}

#[test]
fn lone_continuation_and_overlong_bytes_are_bad() {
    let (e, at) = refused(with(b"name = \"a\"\nground = \"", &[0x80], b"\"\n"));
    assert_eq!(at, (2, 11));
    assert!(e.error.message.contains("byte 0x80"), "{}", e.error.message);
    // 0xC0 0xAF would be '/' written in two bytes, which UTF-8 forbids.
    let (_, at) = refused(with(b"# x\n#", &[0xC0, 0xAF], b"\n"));
    assert_eq!(at, (2, 2));
}

#[test]
fn a_multibyte_character_cut_short_at_the_end_of_the_file() {
    // The first two of the three bytes of € (0xE2 0x82 0xAC) end the file, on line 11 after
    // "# price: 5 " (11 characters).
    let prefix = format!("{GOOD}\n# price: 5 ");
    let (e, at) = refused(with(prefix.as_bytes(), &[0xE2, 0x82], b""));
    assert_eq!(at, (11, 12));
    assert!(
        e.error
            .message
            .contains("ends inside a character (0xE2 0x82)"),
        "{}",
        e.error.message
    );
}

#[test]
fn a_utf16_file_is_named_as_such() {
    for (bom, unit) in [
        ([0xFF, 0xFE], u16::to_le_bytes as fn(u16) -> [u8; 2]),
        ([0xFE, 0xFF], u16::to_be_bytes),
    ] {
        let mut bytes = bom.to_vec();
        bytes.extend(GOOD.encode_utf16().flat_map(unit));
        let (e, at) = refused(bytes);
        // Either mark's first byte can never occur in UTF-8.
        assert_eq!(at, (1, 1), "{bom:02X?}");
        assert!(e.error.help.contains("UTF-16"), "{}", e.error.help);
    }
    // A file that merely contains those bytes later is not called UTF-16.
    let (e, _) = refused(with(b"# ", &[0xFF, 0xFE], b"\n"));
    assert!(!e.error.help.contains("UTF-16"), "{}", e.error.help);
}
