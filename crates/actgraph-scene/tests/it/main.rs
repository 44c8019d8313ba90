//! Integration tests of actgraph-scene.

mod ros_map;
