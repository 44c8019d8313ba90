//! Integration tests of actgraph-builder: invariants of the movement graph
//! and of the planner's paths on random rooms (plain and rasterised), an
//! exact shortest-path reference for the disc robot to judge path costs,
//! and regression tests named after the bugs they pin.

mod actions;
mod common;
mod effects;
mod exact_reference;
mod invariants;
mod pipeline;
mod reference;
mod regressions;
mod ridge;
mod wdag;
