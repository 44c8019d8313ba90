//! Integration tests of the planner: search correctness against petgraph,
//! any-angle search against plain Dijkstra, strategies over hand-built
//! layered graphs.

mod layered;
mod search;
