//! The integration tests of the command line (`screwkit` run as a process), as one test binary:
//! each file of `tests/` is a module here. One binary links once instead of once a file, and the
//! files' tests run side by side (`cargo test --test integration FILE::` runs one file). The last
//! test fails when a file is not listed below: such a file would compile into nothing and never
//! run.

mod bench_cli;
mod branch_cli;
mod cli;
mod cli_exit;
mod common;
mod cyclic_cli;
mod dynamics_cli;
mod escaping_cli;
mod export_cli;
mod export_opensees;
mod fuzz_corpus;
mod graph_errors_cli;
#[path = "../fuzz/harness.rs"]
mod harness;
mod import_cli;
mod mobility_rank_cli;
mod numeric_diff;
mod report_cli;
mod report_diff;
mod sensitivity_cli;
mod simulate_cli;
mod solve_conditioning_cli;
mod structure_cli;
mod sweep_cli;
mod tolerance_cli;
mod tsdam_report;
mod validate_cli;

screwkit_test_support::every_test_file_is_a_module!();
