//! Scene JSON through `parse_scene_str` (see `src/lib.rs`).
#![no_main]
use std::sync::OnceLock;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    static REGISTRY: OnceLock<actgraph_scene::SubsystemRegistry> = OnceLock::new();
    actgraph_fuzz::scene(data, false, REGISTRY.get_or_init(actgraph_fuzz::subsystems));
});
