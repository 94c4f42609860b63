//! The integration tests of screwkit-kinematics, as one test binary: each file of `tests/` is a
//! module here. One binary links once instead of once a file, and the files' tests run side by side
//! (`cargo test -p screwkit-kinematics --test integration FILE::` runs one file). The last test
//! fails when a file is not listed below: such a file would compile into nothing and never run.

mod acceleration;
mod branch_follow;
mod branches;
mod closed_forms;
mod consistency;
mod cyclic;
mod dynamics;
mod examples;
mod four_bar;
mod frames;
mod near_singular;
mod parallelism;
mod properties;
mod rank_paths;
mod self_stress;
mod sensitivity;
mod singular;
mod sparse;
mod step;
mod trajectory;
mod tsdam_lock;
mod view_frames;

screwkit_test_support::every_test_file_is_a_module!();
