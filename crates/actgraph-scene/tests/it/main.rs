//! Integration tests of actgraph-scene.

mod load;
mod ros_map;
mod scene_graph;
