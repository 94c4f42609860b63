//! Fuzz target: the graph-file loader (and the loop equations of what loads). The harness is
//! shared with the stable replay test `tests/fuzz_corpus.rs`, so whatever this target finds,
//! CI replays.
#![no_main]

#[path = "../harness.rs"]
#[allow(dead_code, reason = "each target uses one harness of the shared file")]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::graph(data));
