//! One integration-test binary per crate: `tests/main.rs` declares each file of `tests/` as a
//! module (`autotests = false` in the crate's manifest). A file it does not declare compiles into
//! nothing and its tests never run, so every `main.rs` checks itself: it ends with
//! [`every_test_file_is_a_module!`](crate::every_test_file_is_a_module), a test over
//! [`unlisted_test_files`].

use std::path::Path;

/// The `*.rs` files directly in `tests_dir` (other than `main.rs`) that `main_rs`, the text of
/// `tests/main.rs`, does not declare as `mod NAME;`. Sorted; empty when all are listed.
pub fn unlisted_test_files(tests_dir: impl AsRef<Path>, main_rs: &str) -> Vec<String> {
    let declared: Vec<&str> = main_rs
        .lines()
        .filter_map(|l| l.trim().strip_prefix("mod ")?.strip_suffix(';'))
        .collect();
    let dir = tests_dir.as_ref();
    let mut missing: Vec<String> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| {
            let name = e.ok()?.file_name().into_string().ok()?;
            let stem = name.strip_suffix(".rs")?.to_string();
            (stem != "main" && !declared.contains(&stem.as_str())).then_some(stem)
        })
        .collect();
    missing.sort();
    missing
}

/// The test that a crate's `tests/main.rs` declares every file of its `tests/` folder: write
/// `screwkit_test_support::every_test_file_is_a_module!();` at the end of `main.rs`.
#[macro_export]
macro_rules! every_test_file_is_a_module {
    () => {
        #[test]
        fn every_test_file_is_a_module_of_this_binary() {
            let missing = $crate::unlisted_test_files(
                concat!(env!("CARGO_MANIFEST_DIR"), "/tests"),
                include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/main.rs")),
            );
            assert!(
                missing.is_empty(),
                "tests/main.rs does not list {missing:?}: add `mod NAME;` for each, or the file never runs"
            );
        }
    };
}

#[cfg(test)]
mod tests {
    use super::unlisted_test_files;

    #[test]
    fn a_file_not_declared_is_reported() {
        let dir = std::env::temp_dir().join(format!("sk-binary-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for f in ["main.rs", "a.rs", "b.rs", "notes.txt"] {
            std::fs::write(dir.join(f), "").unwrap();
        }
        assert_eq!(
            unlisted_test_files(&dir, "mod a;\nmod b;\n"),
            Vec::<String>::new()
        );
        assert_eq!(unlisted_test_files(&dir, "mod a;\n// mod b;\n"), vec!["b"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
