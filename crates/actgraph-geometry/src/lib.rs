//! Geometry vocabulary of actgraph: poses, shapes, robot footprints, obstacle
//! sets with clearance and swept-footprint collision queries, boundary
//! sampling and Delaunay triangulation.
//!
//! Everything in the workspace speaks the types of this crate: [`Point`],
//! [`Vector`] (nalgebra 0.34, `f64`), [`Pose2`], [`Shape`], [`Footprint`].
//! Collision queries go through parry2d (the `f64` build, 0.25 line, which
//! uses the same nalgebra 0.34 types, so no conversion of points is needed);
//! the only module that builds parry shapes is [`parry_bridge`].
//! Delaunay triangulations go through delaunator, in [`delaunay`].
//!
//! This crate must not depend on any other actgraph crate and knows nothing of
//! scene files, labels, knowledge or actions.

pub mod aabb;
pub mod broadphase;
pub mod delaunay;
pub mod distance;
pub mod error;
pub mod footprint;
pub mod grid;
pub mod obstacles;
pub mod parry_bridge;
pub mod pose;
pub mod sampling;
pub mod shape;

pub use nalgebra as na;

/// A point in the map frame (metres).
pub type Point = na::Point2<f64>;
/// A displacement in the map frame (metres).
pub type Vector = na::Vector2<f64>;

pub use aabb::Aabb;
pub use error::GeometryError;
pub use footprint::Footprint;
pub use grid::{CellState, GridClearance, OccupancyGrid, Ridge};
pub use obstacles::{Obstacle, ObstacleId, ObstacleKind, ObstacleSet};
pub use pose::Pose2;
pub use shape::{Disc, PlacedShape, Shape};
