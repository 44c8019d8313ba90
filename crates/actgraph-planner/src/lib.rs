//! Planning over the layered action graph: one Dijkstra search from the
//! start gives the cheapest way into every layer's goal (the strategies);
//! the best strategy is the cheapest feasible one. Movement runs inside a
//! layer can be shortened by line-of-sight checks (string pulling) and then
//! pulled taut against the obstacles, off the graph's nodes. A graph that
//! many queries extend by their own start and goal (a prepared map's) has
//! its search rows and node buckets built once ([`PreparedGraph`]).
//!
//! Depends on geometry, scene and builder; must not depend on hri,
//! rendering or the command line.

pub mod any_angle;
mod exit_bound;
pub mod prepared;
pub mod search;
pub mod shorten;
pub mod strategy;
pub mod taut;

pub use prepared::PreparedGraph;
pub use search::{SearchGraph, ShortestPaths};
pub use strategy::{
    PlanSettings, Step, StepKind, Strategy, best_strategy, plan_strategies, plan_strategies_prepared,
};
