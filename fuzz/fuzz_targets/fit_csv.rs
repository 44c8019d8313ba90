//! fit-model CSV through `fit::parse_csv` (see `src/lib.rs`).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    actgraph_fuzz::fit_csv(data);
});
