//! Fuzz target: the MJCF reader, and the graph loader on what it accepts. The harness is shared
//! with the stable replay test `tests/fuzz_corpus.rs`.
#![no_main]

#[path = "../harness.rs"]
#[allow(dead_code, reason = "each target uses one harness of the shared file")]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::mjcf(data));
