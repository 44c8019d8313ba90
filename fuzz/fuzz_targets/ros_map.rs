//! A ROS map (YAML, `\0\0`, image bytes) through `load_ros_map` (see `src/lib.rs`).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let dir = std::env::temp_dir().join(format!("actgraph-fuzz-ros-map-{}", std::process::id()));
    actgraph_fuzz::ros_map(data, &dir);
});
