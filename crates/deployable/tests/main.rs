//! The integration tests of screwkit-deployable, as one test binary: each file of `tests/` is a
//! module here. One binary links once instead of once a file, and the files' tests run side by side
//! (`cargo test -p screwkit-deployable --test integration FILE::` runs one file). The last test
//! fails when a file is not listed below: such a file would compile into nothing and never run.

mod committed_report;
mod deployment;
mod dynamics;
mod geometry;
mod graph_files;
mod lattice;
mod measure;
mod structure_study;
mod view;

screwkit_test_support::every_test_file_is_a_module!();
