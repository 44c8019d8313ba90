//! Scene JSON end to end: parse, build, plan, field (see `src/lib.rs`).
#![no_main]
use std::sync::OnceLock;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    static PLANNER: OnceLock<actgraph::Planner> = OnceLock::new();
    let _ = actgraph_fuzz::end_to_end(data, PLANNER.get_or_init(actgraph_fuzz::planner));
});
