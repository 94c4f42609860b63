//! The integration tests of screwkit-graph, as one test binary: each file of `tests/` is a module
//! here. One binary links once instead of once a file, and the files' tests run side by side
//! (`cargo test -p screwkit-graph --test integration FILE::` runs one file). The last test fails
//! when a file is not listed below: such a file would compile into nothing and never run.

mod encoding;
mod errors;
mod expansion;
mod length_units;
mod mass;
mod module_mass;
mod modules;
mod shared_eval;
mod symbolic_screws;
mod topology;
mod when;

screwkit_test_support::every_test_file_is_a_module!();
