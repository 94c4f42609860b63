//! A test that must run alone in its own process.

/// Run the ignored test `name` (its full path in the binary) of the running test binary alone in
/// a child process with the environment variable `flag` set, and fail with the child's output
/// unless it passed. For a check that changes process-wide state (faer's global parallelism)
/// while the binary's other tests run side by side; the ignored test returns at once unless
/// `flag` is set.
pub fn run_ignored_test_alone(name: &str, flag: &str) {
    let exe = std::env::current_exe().expect("the test binary");
    let out = std::process::Command::new(exe)
        .args([name, "--exact", "--ignored", "--test-threads=1"])
        .env(flag, "1")
        .output()
        .expect("the test binary runs");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success() && text.contains("1 passed"),
        "the child running `{name}` failed:\n{text}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
