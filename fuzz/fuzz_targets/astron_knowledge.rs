//! Knowledge JSON through the Astron reader (see `src/lib.rs`).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    actgraph_fuzz::knowledge(data, actgraph_fuzz::Knowledge::Astron);
});
