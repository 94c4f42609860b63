//! The harness every end-to-end test shares (`mod common;` in each `tests/*.rs`): run the built
//! `screwkit` binary from the package root and check how it ended, temporary directories, and
//! readers of what it writes. The example graph files themselves are found through
//! `screwkit-test-support`, as by the crates' own tests.

// Each test binary includes this module and uses a part of it.
#![allow(dead_code)]

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};

/// What a panic or a backtrace leaves on the output; a run must never show any of them (the
/// runs set `RUST_BACKTRACE=1`, so a panic cannot hide its backtrace either).
pub const PANIC_SIGNS: [&str; 3] = ["panicked", "RUST_BACKTRACE", "stack backtrace"];

/// The package root: the binary runs from here, so `graphs/…` arguments are relative to it.
pub fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The example `name` as a command-line argument (relative to [`root`]).
pub fn graph(name: &str) -> String {
    format!("graphs/{name}")
}

/// The binary, ready to run from the package root: no colour, backtraces on, no stdin.
pub fn screwkit() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_screwkit"));
    c.current_dir(root())
        .env("NO_COLOR", "1")
        .env_remove("CLICOLOR_FORCE")
        .env_remove("FORCE_COLOR")
        .env("RUST_BACKTRACE", "1")
        .stdin(Stdio::null());
    c
}

/// The outcome of one run of the binary.
pub struct Run {
    pub args: Vec<String>,
    pub status: Option<i32>,
    pub stdout: String,
    pub stderr: String,
}

/// Run the binary with `args`; whatever its exit status, it must not panic, print a backtrace,
/// die by a signal or write anything but UTF-8 on stdout.
#[track_caller]
pub fn run<S: AsRef<str>>(args: &[S]) -> Run {
    let args: Vec<String> = args.iter().map(|a| a.as_ref().to_string()).collect();
    let out = screwkit()
        .args(&args)
        .output()
        .expect("the screwkit binary runs");
    let r = Run {
        args,
        status: out.status.code(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    };
    for bad in PANIC_SIGNS {
        assert!(
            !r.stdout.contains(bad) && !r.stderr.contains(bad),
            "output contains `{bad}`\n{}",
            r.describe()
        );
    }
    assert!(r.status.is_some(), "killed by a signal\n{}", r.describe());
    assert!(
        std::str::from_utf8(&out.stdout).is_ok(),
        "stdout is not UTF-8\n{}",
        r.describe()
    );
    r
}

/// stdout of a run that must succeed (exit status 0, some output).
#[track_caller]
pub fn stdout_of<S: AsRef<str>>(args: &[S]) -> String {
    run(args).success().stdout.clone()
}

/// stdout, as JSON, of a run that must succeed.
#[track_caller]
pub fn json_of<S: AsRef<str>>(args: &[S]) -> Value {
    run(args).success().json()
}

impl Run {
    pub fn describe(&self) -> String {
        format!(
            "screwkit {}\nstatus: {:?}\n--- stdout\n{}\n--- stderr\n{}",
            self.args.join(" "),
            self.status,
            self.stdout,
            self.stderr
        )
    }

    /// Exit status `code`.
    #[track_caller]
    pub fn status(&self, code: i32) -> &Self {
        assert_eq!(
            self.status,
            Some(code),
            "expected exit status {code}\n{}",
            self.describe()
        );
        self
    }

    /// Exit status 0 and something on stdout.
    #[track_caller]
    pub fn success(&self) -> &Self {
        self.status(0);
        assert!(!self.stdout.is_empty(), "no output\n{}", self.describe());
        self
    }

    /// stdout as JSON (whatever the exit status: a sweep writes its rows even when some fail).
    #[track_caller]
    pub fn json(&self) -> Value {
        serde_json::from_str(&self.stdout)
            .unwrap_or_else(|e| panic!("stdout is not JSON ({e})\n{}", self.describe()))
    }

    /// stderr with the report's frame removed and whitespace collapsed, so that a message
    /// wrapped over two lines still matches (see [`flatten`]).
    pub fn flat_stderr(&self) -> String {
        flatten(&self.stderr)
    }

    /// Exit status `code`, every fragment in stderr (wrapped or not), nothing on stdout.
    #[track_caller]
    pub fn fails(&self, code: i32, fragments: &[&str]) -> &Self {
        self.status(code);
        let flat = self.flat_stderr();
        for f in fragments {
            assert!(
                flat.contains(&flatten(f)),
                "stderr lacks `{f}`\n{}",
                self.describe()
            );
        }
        assert!(
            self.stdout.is_empty(),
            "an error prints nothing on stdout\n{}",
            self.describe()
        );
        self
    }

    /// An input error of screwkit's own (exit status 2): every fragment, and a `help:` line.
    #[track_caller]
    pub fn input_error(&self, fragments: &[&str]) -> &Self {
        self.fails(2, fragments);
        assert!(
            self.has_line_starting("help:"),
            "stderr has no help line\n{}",
            self.describe()
        );
        self
    }

    /// A usage error (exit status 2), screwkit's (`help:`) or clap's (`For more information`).
    #[track_caller]
    pub fn usage_error(&self, fragments: &[&str]) -> &Self {
        self.fails(2, fragments);
        assert!(
            self.has_line_starting("help:") || self.has_line_starting("For more information"),
            "stderr has no help line\n{}",
            self.describe()
        );
        self
    }

    fn has_line_starting(&self, prefix: &str) -> bool {
        self.stderr
            .lines()
            .any(|l| l.trim_start().starts_with(prefix))
    }
}

/// `text` without miette's frame (`│`, `×`, `·` at line starts), its lines joined and its
/// whitespace collapsed.
pub fn flatten(text: &str) -> String {
    let mut out = String::new();
    for line in text
        .lines()
        .map(|l| l.trim().trim_start_matches(['│', '×', '·']).trim())
        .filter(|l| !l.is_empty())
    {
        // A word broken at a hyphen by the wrapping continues on the next line.
        if !out.is_empty() && !out.ends_with('-') {
            out.push(' ');
        }
        out.push_str(line);
    }
    out.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// A fresh, empty directory under the system temp dir, removed when dropped. Its name holds
/// the test binary's name, the process id, the tag and a counter, so that no two tests (nor
/// two test binaries running at once) share one.
pub struct TempDir(PathBuf);

impl TempDir {
    pub fn new(tag: &str) -> Self {
        static NEXT: AtomicUsize = AtomicUsize::new(0);
        let n = NEXT.fetch_add(1, Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!(
            "screwkit-{}-{}-{tag}-{n}",
            env!("CARGO_CRATE_NAME"),
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("create a temp dir");
        TempDir(dir)
    }

    /// A path inside the directory (nothing is created there).
    pub fn join(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }

    /// [`TempDir::join`] as a command-line argument.
    pub fn path(&self, name: &str) -> String {
        self.join(name).display().to_string()
    }

    /// Write the file `name` with `text`; returns its path as an argument.
    pub fn write(&self, name: &str, text: &str) -> String {
        self.write_bytes(name, text.as_bytes())
    }

    /// [`TempDir::write`] for contents that need not be text.
    pub fn write_bytes(&self, name: &str, bytes: &[u8]) -> String {
        std::fs::write(self.join(name), bytes).expect("write a temp file");
        self.path(name)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The files (not directories) in `dir`, sorted; none when `dir` does not exist.
pub fn files_in(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut files: Vec<PathBuf> = entries
        .map(|e| e.expect("readable directory entry").path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    files
}

#[track_caller]
pub fn field<'v>(v: &'v Value, key: &str) -> &'v Value {
    v.get(key)
        .unwrap_or_else(|| panic!("no field `{key}` in {v}"))
}

#[track_caller]
pub fn uint(v: &Value, key: &str) -> u64 {
    field(v, key)
        .as_u64()
        .unwrap_or_else(|| panic!("`{key}` is not an unsigned integer in {v}"))
}

#[track_caller]
pub fn int(v: &Value, key: &str) -> i64 {
    field(v, key)
        .as_i64()
        .unwrap_or_else(|| panic!("`{key}` is not an integer in {v}"))
}

#[track_caller]
pub fn num(v: &Value, key: &str) -> f64 {
    field(v, key)
        .as_f64()
        .unwrap_or_else(|| panic!("`{key}` is not a number in {v}"))
}

/// An RFC 4180 reader: records of fields; quoted fields may hold commas, doubled quotes and
/// line breaks. Panics on a malformed quote or a missing final line break, so that a wrongly
/// escaped field fails the test rather than being read some lenient way.
pub fn read_csv(text: &str) -> Vec<Vec<String>> {
    let mut records = Vec::new();
    let mut record = Vec::new();
    let mut field = String::new();
    let mut chars = text.chars().peekable();
    let mut at_start = true;
    while let Some(c) = chars.next() {
        match c {
            '"' if at_start => {
                loop {
                    match chars.next() {
                        Some('"') if chars.peek() == Some(&'"') => {
                            chars.next();
                            field.push('"');
                        }
                        Some('"') => break,
                        Some(c) => field.push(c),
                        None => panic!("unterminated quoted field in\n{text}"),
                    }
                }
                match chars.peek() {
                    Some(',') | Some('\n') | None => {}
                    Some(c) => panic!("`{c}` after a closing quote in\n{text}"),
                }
                at_start = false;
            }
            '"' => panic!("a quote inside an unquoted field in\n{text}"),
            ',' => {
                record.push(std::mem::take(&mut field));
                at_start = true;
            }
            '\n' => {
                record.push(std::mem::take(&mut field));
                records.push(std::mem::take(&mut record));
                at_start = true;
            }
            c => {
                field.push(c);
                at_start = false;
            }
        }
    }
    assert!(
        field.is_empty() && record.is_empty(),
        "the CSV does not end with a line break:\n{text}"
    );
    records
}
