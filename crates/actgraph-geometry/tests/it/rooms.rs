//! Random rooms for the properties: discs, turned boxes, convex and
//! star-shaped (possibly non-convex) polygons, optional bounds, optional
//! occupancy grid (possibly turned).

use crate::brute;
use actgraph_geometry::{
    Aabb, CellState, GridClearance, Obstacle, ObstacleKind, ObstacleSet, OccupancyGrid, PlacedShape, Point,
    Pose2, Shape,
};
use proptest::prelude::*;
use std::f64::consts::{PI, TAU};
use std::sync::Arc;

/// A random obstacle shape placed somewhere in `[0, size]^2`.
pub(crate) fn arb_shape(size: f64) -> impl Strategy<Value = PlacedShape> {
    let pose = (0.0..size, 0.0..size, -PI..PI).prop_map(|(x, y, t)| Pose2::new(x, y, t));
    let disc = (0.03..0.8f64).prop_map(Shape::Circle);
    let rect = (0.05..1.5f64, 0.05..1.5f64).prop_map(|(a, b)| Shape::Box([a, b]));
    // star-shaped about the origin: a simple polygon; equal radii: convex
    let star = (3usize..9, any::<bool>(), any::<bool>()).prop_flat_map(|(n, convex, clockwise)| {
        (prop::collection::vec((0.0..0.7f64, 0.1..0.9f64), n), Just(convex), Just(clockwise))
    });
    let poly = star.prop_map(|(pts, convex, clockwise)| {
        let n = pts.len();
        let r0 = pts[0].1;
        let mut ring: Vec<[f64; 2]> = pts
            .iter()
            .enumerate()
            .map(|(k, &(jitter, r))| {
                let a = TAU * (k as f64 + jitter) / n as f64;
                let r = if convex { r0 } else { r };
                [r * a.cos(), r * a.sin()]
            })
            .collect();
        if clockwise {
            ring.reverse();
        }
        Shape::Polygon(ring)
    });
    (prop_oneof![disc, rect, poly], pose)
        .prop_filter("valid shape", |(s, _)| s.validate().is_ok())
        .prop_map(|(s, pose)| s.placed(&pose))
}

/// A random occupancy grid around `[0, size]^2`, turned when `turned`.
pub(crate) fn arb_grid(size: f64, turned: bool) -> impl Strategy<Value = OccupancyGrid> {
    (4usize..40, 4usize..40, 0.05..0.3f64, 0.0..0.35f64).prop_flat_map(move |(w, h, res, density)| {
        let yaw = if turned { (-PI..PI).boxed() } else { Just(0.0).boxed() };
        (
            prop::collection::vec(0.0..1.0f64, w * h),
            -1.0..(0.5 * size),
            -1.0..(0.5 * size),
            yaw,
            prop::collection::vec(any::<bool>(), w * h),
        )
            .prop_map(move |(u, ox, oy, yaw, unknown)| {
                let cells = u
                    .iter()
                    .zip(&unknown)
                    .map(|(&u, &k)| match (u < density, k) {
                        (false, _) => CellState::Free,
                        (true, false) => CellState::Occupied,
                        (true, true) => CellState::Unknown,
                    })
                    .collect();
                OccupancyGrid::new(w, h, res, Pose2::new(ox, oy, yaw), cells).expect("valid grid")
            })
    })
}

/// A random room.
#[derive(Debug, Clone)]
pub(crate) struct Room {
    /// Side of the square the obstacles are placed in.
    pub(crate) size: f64,
    /// Obstacle shapes.
    pub(crate) shapes: Vec<PlacedShape>,
    /// The wall, if any.
    pub(crate) bounds: Option<Aabb>,
    /// The map, if any.
    pub(crate) grid: Option<OccupancyGrid>,
}

/// A random room of side 4-10 m with up to 12 obstacles; `grid` says
/// whether it gets an occupancy grid (`Some(turned)`) or not (`None`).
pub(crate) fn arb_room(grid: Option<bool>) -> impl Strategy<Value = Room> {
    (4.0..10.0f64, any::<bool>()).prop_flat_map(move |(size, with_bounds)| {
        let g = match grid {
            None => Just(None).boxed(),
            Some(turned) => arb_grid(size, turned).prop_map(Some).boxed(),
        };
        (prop::collection::vec(arb_shape(size), 0..=12), g).prop_map(move |(shapes, grid)| Room {
            size,
            shapes,
            bounds: with_bounds.then(|| Aabb::new(Point::new(0.0, 0.0), Point::new(size, size))),
            grid,
        })
    })
}

impl Room {
    /// The crate's obstacle set of the room.
    pub(crate) fn set(&self) -> ObstacleSet {
        let obstacles = self
            .shapes
            .iter()
            .enumerate()
            .map(|(i, s)| Obstacle::new(format!("o{i}"), ObstacleKind::Object, s.clone()))
            .collect();
        let grid = self.grid.clone().map(|g| Arc::new(GridClearance::new(g)));
        ObstacleSet::new(obstacles, self.bounds, grid, 1.0)
    }

    /// The brief's brute force: the minimum of `PlacedShape::distance_to_point`
    /// over every obstacle, the bounds and (independently) the grid.
    pub(crate) fn brute_clearance(&self, p: &Point) -> f64 {
        let mut best = self.bounds.map_or(f64::INFINITY, |b| brute::bounds_distance(&b, p));
        if let Some(g) = &self.grid {
            best = best.min(brute::GridRef { grid: g }.point_distance(p));
        }
        self.shapes.iter().map(|s| s.distance_to_point(p)).fold(best, f64::min)
    }

    /// Exact distance from the segment `ab` to everything in the room,
    /// independent of the crate.
    pub(crate) fn segment_clearance(&self, a: &Point, b: &Point) -> f64 {
        // distance to the wall of a convex room is concave along a segment
        let mut best = self
            .bounds
            .map_or(f64::INFINITY, |bd| brute::bounds_distance(&bd, a).min(brute::bounds_distance(&bd, b)));
        if let Some(g) = &self.grid {
            best = best.min(brute::GridRef { grid: g }.segment_distance(a, b));
        }
        self.shapes.iter().map(|s| brute::segment_shape_distance(s, a, b)).fold(best, f64::min)
    }

    /// Whether the convex polygon meets an obstacle, the wall or a blocked
    /// cell (touching counts), independent of the crate.
    pub(crate) fn convex_meets(&self, poly: &[Point]) -> bool {
        if let Some(b) = &self.bounds
            && poly.iter().any(|p| p.x <= b.min.x || p.x >= b.max.x || p.y <= b.min.y || p.y >= b.max.y)
        {
            return true;
        }
        if let Some(g) = &self.grid
            && (brute::GridRef { grid: g }).convex_meets(poly)
        {
            return true;
        }
        self.shapes.iter().any(|s| brute::convex_meets_shape(poly, s))
    }
}

/// A random query point in the room or up to 1 m around it (fractions of the side).
pub(crate) fn arb_fraction() -> impl Strategy<Value = (f64, f64)> {
    (-0.15..1.15f64, -0.15..1.15f64)
}

/// The point of the room at the given fractions of its side.
pub(crate) fn at(room: &Room, f: (f64, f64)) -> Point {
    Point::new(f.0 * room.size, f.1 * room.size)
}
