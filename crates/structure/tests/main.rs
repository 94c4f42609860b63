//! The integration tests of screwkit-structure, as one test binary: each file of `tests/` is a
//! module here. One binary links once instead of once a file, and the files' tests run side by side
//! (`cargo test -p screwkit-structure --test integration FILE::` runs one file). The last test
//! fails when a file is not listed below: such a file would compile into nothing and never run.

mod buckling;
mod elements;
mod equilibrium;
mod identity;
mod mass;
mod mechanism;
mod modal;
mod parallelism;
mod reactions;
mod sections;
mod statics;

screwkit_test_support::every_test_file_is_a_module!();
