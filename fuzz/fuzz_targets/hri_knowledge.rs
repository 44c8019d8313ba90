//! HRI knowledge JSON through `HriKnowledge::parse` (see `src/lib.rs`).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    actgraph_fuzz::hri_knowledge(data);
});
