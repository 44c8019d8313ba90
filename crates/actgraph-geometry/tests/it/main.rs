//! Integration tests of actgraph-geometry: the obstacle set's clearance,
//! capsule and swept-footprint queries and the grid clearance against brute
//! force written independently of the crate, and the polygon predicates.
//!
//! Every property runs a few dozen random cases (proptest) so the suite
//! stays fast in the test profile.

mod brute;
mod clearance;
mod grid;
mod polygon;
mod rooms;
mod sweep;
