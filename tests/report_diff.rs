//! The comparator the committed-report check uses (`numeric_diff`): last-bit changes of the
//! numbers pass, a change at 1e-9 fails, and so does any change of the text around them.

use crate::numeric_diff;

use numeric_diff::{Tolerance, compare};

fn committed_stats() -> String {
    let p = concat!(env!("CARGO_MANIFEST_DIR"), "/reports/tsdam/node-stats.csv");
    std::fs::read_to_string(p).unwrap()
}

/// Every full-precision number of node-stats.csv replaced by `f(value)`, printed as the report
/// prints it (`{:e}`, the shortest text that reads back the same f64).
fn perturbed(text: &str, f: impl Fn(f64) -> f64) -> String {
    text.lines()
        .map(|line| {
            line.split(',')
                .map(|cell| match cell.parse::<f64>() {
                    Ok(x) if cell.contains('e') => format!("{:e}", f(x)),
                    _ => cell.to_string(),
                })
                .collect::<Vec<_>>()
                .join(",")
        })
        .map(|line| line + "\n")
        .collect()
}

fn next_ulp(x: f64) -> f64 {
    if x == 0.0 {
        f64::from_bits(1)
    } else {
        f64::from_bits(x.to_bits() + 1)
    }
}

#[test]
fn last_bit_changes_pass() {
    let committed = committed_stats();
    let fresh = perturbed(&committed, |x| next_ulp(next_ulp(x)));
    assert_ne!(committed, fresh, "the perturbation must change the bytes");
    let numbers = compare(&committed, &fresh, Tolerance::REPORT).unwrap();
    // Every numeric cell (12 statistics and the unit of 408 rows), and the digits of E2, Q2.
    assert_eq!(numbers, 408 * 13 + 2 * 24);
    // Roundoff measures move entirely between machines: any two below the noise floor agree.
    assert!(compare("residual 3.9e-15", "residual -1.2e-14", Tolerance::REPORT).is_ok());
}

#[test]
fn a_change_at_1e_9_fails_with_its_place() {
    let committed = committed_stats();
    let fresh = perturbed(&committed, |x| x * (1.0 + 1e-9));
    let err = compare(&committed, &fresh, Tolerance::REPORT).unwrap_err();
    assert_eq!(err.line, 2, "the first data row: {err}");
    assert!(err.why.contains("relative difference 1.0e-9"), "{err}");
    // One number alone, deep in the file.
    let mut lines: Vec<String> = committed.lines().map(String::from).collect();
    let mut cells: Vec<String> = lines[300].split(',').map(String::from).collect();
    // w_avg: never zero.
    let x: f64 = cells[8].parse().unwrap();
    assert!(x > 0.0);
    cells[8] = format!("{:e}", x * (1.0 - 1e-9));
    lines[300] = cells.join(",");
    let err = compare(&committed, &(lines.join("\n") + "\n"), Tolerance::REPORT).unwrap_err();
    assert_eq!(err.line, 301, "{err}");
}

#[test]
fn text_and_structure_must_match_exactly() {
    let t = Tolerance::REPORT;
    assert!(compare("v_max,1.5", "v_min,1.5", t).is_err());
    assert!(compare("a,1.5\n", "a,1.5\nb,2\n", t).is_err());
    assert!(compare("a,1.5", "a,1.5,", t).is_err());
    assert!(compare("<td>1</td>", "<td> 1</td>", t).is_err());
    // The same number printed differently is the same number.
    assert!(compare("x=0.5", "x=5e-1", t).is_ok());
    // Words with digits are cut alike on both sides; their digits are compared as numbers.
    assert!(compare("A#1 L12 #1f77b4", "A#1 L12 #1f77b4", t).is_ok());
    assert!(compare("L12", "L13", t).is_err());
    // A sign is part of a number only where no word precedes it.
    assert!(compare("x-1", "x-1", t).is_ok());
    assert!(compare("= -1", "= 1", t).is_err());
    let err = compare("a\nb\nc 2.0", "a\nb\nc 2.1", t).unwrap_err();
    assert_eq!(err.line, 3);
}
