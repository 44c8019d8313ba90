//! The obstacle set of one world state: placed shapes, the room's bounds and
//! an optional occupancy grid, with clearance and swept-footprint queries.

use std::sync::Arc;

use crate::broadphase::UniformGrid;
use crate::parry_bridge::ParryShape;
use crate::{Aabb, Footprint, GridClearance, PlacedShape, Point};

/// Index of an obstacle in its [`ObstacleSet`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ObstacleId(pub usize);

/// Where an obstacle comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ObstacleKind {
    /// A scene object (table, chair, person ...).
    Object,
    /// A plain polygon without semantics.
    Polygon,
}

/// One obstacle: a named placed shape.
#[derive(Debug, Clone)]
pub struct Obstacle {
    /// The object id, or `obstacles[i]` for plain polygons.
    pub name: String,
    /// Object or plain polygon.
    pub kind: ObstacleKind,
    /// The shape in the map frame.
    pub shape: PlacedShape,
    /// Its bounding box.
    pub aabb: Aabb,
    parry: ParryShape,
}

impl Obstacle {
    /// A named obstacle.
    pub fn new(name: impl Into<String>, kind: ObstacleKind, shape: PlacedShape) -> Self {
        let aabb = shape.aabb();
        let parry = ParryShape::from_placed(&shape);
        Self { name: name.into(), kind, shape, aabb, parry }
    }
}

/// What a footprint collides with (for messages).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Collision {
    /// Outside or touching the room's bounds.
    Bounds,
    /// In or near an occupied / unknown map cell, or outside the map.
    Map,
    /// Overlapping a named obstacle.
    Obstacle(String),
}

impl std::fmt::Display for Collision {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Collision::Bounds => write!(f, "the room bounds"),
            Collision::Map => write!(f, "an occupied or unknown map cell"),
            Collision::Obstacle(n) => write!(f, "obstacle '{n}'"),
        }
    }
}

/// Obstacles of one world state with a broad phase.
#[derive(Debug, Clone)]
pub struct ObstacleSet {
    obstacles: Vec<Obstacle>,
    enabled: Vec<bool>,
    bounds: Option<Aabb>,
    grid: Option<Arc<GridClearance>>,
    /// Shared by the copies of a set (`without` only disables obstacles, so
    /// it keeps the same boxes): copying a set, as every prepared-map query
    /// does, does not copy the buckets.
    broad: Arc<UniformGrid>,
    extent: Aabb,
}

impl ObstacleSet {
    /// Builds the set. `bounds` is a wall around the free interior; `grid`
    /// adds a map whose blocked cells and outside are obstacles. The working
    /// extent is the bounds (intersected with the map), else the map extent,
    /// else the obstacles' box grown by `margin`.
    pub fn new(
        obstacles: Vec<Obstacle>,
        bounds: Option<Aabb>,
        grid: Option<Arc<GridClearance>>,
        margin: f64,
    ) -> Self {
        let grid_extent = grid.as_ref().map(|g| g.grid().extent());
        let extent = match (bounds, grid_extent) {
            (Some(b), Some(g)) => Aabb::new(
                Point::new(b.min.x.max(g.min.x), b.min.y.max(g.min.y)),
                Point::new(b.max.x.min(g.max.x), b.max.y.min(g.max.y)),
            ),
            (Some(b), None) => b,
            (None, Some(g)) => g,
            (None, None) => obstacles
                .iter()
                .map(|o| o.aabb)
                .reduce(|a, b| a.union(&b))
                .unwrap_or(Aabb::new(Point::new(-1.0, -1.0), Point::new(1.0, 1.0)))
                .inflated(margin),
        };
        let boxes: Vec<Aabb> = obstacles.iter().map(|o| o.aabb).collect();
        let cell = (extent.width().max(extent.height()) / 64.0).max(0.5);
        let broad = Arc::new(UniformGrid::new(&extent, cell, &boxes));
        let enabled = vec![true; obstacles.len()];
        Self { obstacles, enabled, bounds, grid, broad, extent }
    }

    /// The same set with the named obstacles removed (they stay in the list,
    /// disabled, so ids are stable across world states).
    pub fn without(&self, names: &[&str]) -> Self {
        let mut s = self.clone();
        for (i, o) in s.obstacles.iter().enumerate() {
            if names.contains(&o.name.as_str()) {
                s.enabled[i] = false;
            }
        }
        s
    }

    /// The same set with `extra` obstacles appended (enabled), e.g. the
    /// keep-out zone of a prohibition as a disc. The existing obstacles
    /// keep their ids and enabled flags; the broad phase is rebuilt over
    /// the same extent (extras outside it are still found, the grid clamps).
    pub fn with_extra(&self, extra: Vec<Obstacle>) -> Self {
        if extra.is_empty() {
            return self.clone();
        }
        let mut obstacles = self.obstacles.clone();
        let mut enabled = self.enabled.clone();
        enabled.extend(std::iter::repeat_n(true, extra.len()));
        obstacles.extend(extra);
        let boxes: Vec<Aabb> = obstacles.iter().map(|o| o.aabb).collect();
        let cell = (self.extent.width().max(self.extent.height()) / 64.0).max(0.5);
        let broad = Arc::new(UniformGrid::new(&self.extent, cell, &boxes));
        Self { obstacles, enabled, bounds: self.bounds, grid: self.grid.clone(), broad, extent: self.extent }
    }

    /// The part of the set inside `window`: the enabled obstacles that
    /// reach into it, the map, and the window (cut to the bounds) as the
    /// wall. Inside the window every clearance of the result is at most the
    /// set's (the window wall is nearer than anything outside it), so what
    /// is free in the result is free in the set: local graphs are built on it.
    pub fn windowed(&self, window: &Aabb) -> Self {
        let inside = self
            .obstacles
            .iter()
            .zip(&self.enabled)
            .filter(|(o, e)| **e && o.aabb.intersects(window))
            .map(|(o, _)| o.clone())
            .collect();
        let wall = match self.bounds {
            Some(b) => Aabb::new(
                Point::new(b.min.x.max(window.min.x), b.min.y.max(window.min.y)),
                Point::new(b.max.x.min(window.max.x), b.max.y.min(window.max.y)),
            ),
            None => *window,
        };
        Self::new(inside, Some(wall), self.grid.clone(), 0.0)
    }

    /// The area the robot may occupy at most.
    pub fn extent(&self) -> Aabb {
        self.extent
    }

    /// The bounds wall, if any.
    pub fn bounds(&self) -> Option<Aabb> {
        self.bounds
    }

    /// The occupancy grid, if any.
    pub fn grid(&self) -> Option<&GridClearance> {
        self.grid.as_deref()
    }

    /// The enabled obstacles.
    pub fn obstacles(&self) -> impl Iterator<Item = &Obstacle> {
        self.obstacles.iter().zip(&self.enabled).filter(|(_, e)| **e).map(|(o, _)| o)
    }

    fn candidates(&self, region: &Aabb, out: &mut Vec<u32>) {
        self.broad.query(region, out);
        out.retain(|&i| self.enabled[i as usize] && self.obstacles[i as usize].aabb.intersects(region));
    }

    fn bounds_clearance(&self, p: &Point) -> f64 {
        match &self.bounds {
            None => f64::INFINITY,
            Some(b) => {
                if !b.contains(p) {
                    0.0
                } else {
                    (p.x - b.min.x).min(b.max.x - p.x).min(p.y - b.min.y).min(b.max.y - p.y)
                }
            }
        }
    }

    /// Distance from `p` to the nearest obstacle, wall or blocked cell (0
    /// inside one), capped at `cap`.
    pub fn clearance(&self, p: &Point, cap: f64) -> f64 {
        let mut best = cap.min(self.bounds_clearance(p));
        if best <= 0.0 {
            return 0.0;
        }
        if let Some(g) = &self.grid {
            best = best.min(g.clearance(p, best));
        }
        self.obstacle_clearance(p, best)
    }

    /// [`Self::clearance`] against the enabled obstacles alone, without the
    /// bounds and the map: the same value for a point known to be at least
    /// `cap` from both, at the cost of the obstacles near it only. A patch
    /// re-measures a prior node's recorded clearance (a lower bound in a
    /// set with the same bounds and map) this way, without scanning the
    /// map's cells around it.
    pub fn obstacle_clearance(&self, p: &Point, cap: f64) -> f64 {
        let mut best = cap;
        if best <= 0.0 {
            return 0.0;
        }
        let region = Aabb::new(Point::new(p.x - best, p.y - best), Point::new(p.x + best, p.y + best));
        self.broad.visit(&region, |i| {
            let o = &self.obstacles[i as usize];
            if self.enabled[i as usize] && o.aabb.distance_to_point(p) < best {
                best = best.min(o.shape.distance_to_point(p));
            }
            best > 0.0
        });
        best
    }

    /// What the disc of radius `r` at `p` touches or overlaps, if anything.
    pub fn disc_collision(&self, p: &Point, r: f64) -> Option<Collision> {
        if self.bounds_clearance(p) < r {
            return Some(Collision::Bounds);
        }
        if let Some(g) = &self.grid
            && g.clearance(p, r) < r
        {
            return Some(Collision::Map);
        }
        let mut cands = Vec::new();
        self.candidates(&Aabb::new(p - crate::Vector::new(r, r), p + crate::Vector::new(r, r)), &mut cands);
        cands
            .iter()
            .map(|&i| &self.obstacles[i as usize])
            .find(|o| o.shape.distance_to_point(p) < r)
            .map(|o| Collision::Obstacle(o.name.clone()))
    }

    /// What the footprint placed at `p` (any heading: its circumscribed disc)
    /// collides with, if anything.
    pub fn footprint_collision(&self, p: &Point, footprint: &Footprint) -> Option<Collision> {
        self.disc_collision(p, footprint.radius())
    }

    /// Whether the capsule of radius `r` around `ab` is free: every point
    /// of the segment keeps a distance of at least `r` from every obstacle
    /// (touching at exactly `r` counts as free).
    pub fn capsule_free(&self, a: &Point, b: &Point, r: f64) -> bool {
        if self.bounds_clearance(a) < r || self.bounds_clearance(b) < r {
            return false;
        }
        if let Some(g) = &self.grid
            && !g.capsule_free(a, b, r)
        {
            return false;
        }
        let region = Aabb::from_points([a, b]).expect("two points").inflated(r);
        self.broad.visit(&region, |i| {
            let o = &self.obstacles[i as usize];
            !(self.enabled[i as usize] && o.aabb.intersects(&region) && capsule_hits_shape(a, b, r, &o.shape))
        })
    }

    /// Whether the footprint can translate from `a` to `b` facing the
    /// direction of travel without touching anything (see [`Footprint`]).
    pub fn sweep_free(&self, a: &Point, b: &Point, footprint: &Footprint) -> bool {
        if footprint.is_circle() {
            return self.capsule_free(a, b, footprint.radius());
        }
        self.hull_free(&footprint.swept_hull(a, b))
    }

    /// Whether the footprint placed at `pose` (not turning: its own shape at
    /// that heading, not the circumscribed disc) touches nothing. For a disc
    /// it is [`Self::footprint_collision`] being `None`.
    pub fn pose_free(&self, pose: &crate::Pose2, footprint: &Footprint) -> bool {
        if footprint.is_circle() {
            return self.footprint_collision(&pose.position(), footprint).is_none();
        }
        self.hull_free(&footprint.hull_at(pose))
    }

    /// Whether a convex polygon touches no wall, map cell or obstacle.
    fn hull_free(&self, hull: &[Point]) -> bool {
        if let Some(bd) = &self.bounds {
            let inner = bd.inflated(-1e-12);
            if !hull.iter().all(|p| inner.contains(p)) {
                return false;
            }
        }
        if let Some(g) = &self.grid
            && !g.convex_free(hull)
        {
            return false;
        }
        let region = Aabb::from_points(hull.iter()).expect("hull has points");
        let mut cands = Vec::new();
        self.candidates(&region, &mut cands);
        cands.iter().all(|&i| !self.obstacles[i as usize].parry.hits_convex(hull))
    }
}

/// Closed-form capsule test against a disc or polygon: the hot path of
/// graph building (several times faster than parry's general GJK query,
/// which [`ParryShape::hits_capsule`] runs and the tests compare against).
fn capsule_hits_shape(a: &Point, b: &Point, r: f64, shape: &PlacedShape) -> bool {
    use crate::distance::{distance_point_segment, distance_segment_segment, point_in_polygon};
    match shape {
        PlacedShape::Circle { center, radius } => distance_point_segment(center, a, b) < r + radius,
        PlacedShape::Polygon { vertices } => {
            if point_in_polygon(a, vertices) {
                return true;
            }
            let n = vertices.len();
            (0..n).any(|i| distance_segment_segment(a, b, &vertices[i], &vertices[(i + 1) % n]) < r)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Pose2, Shape};

    fn room() -> ObstacleSet {
        let table = Obstacle::new(
            "table1",
            ObstacleKind::Object,
            Shape::Box([1.2, 0.6]).placed(&Pose2::new(0.0, 3.0, 0.0)),
        );
        let chair = Obstacle::new(
            "chair1",
            ObstacleKind::Object,
            Shape::Circle(0.25).placed(&Pose2::new(1.0, 2.0, 0.0)),
        );
        let bounds = Aabb::new(Point::new(-2.0, 0.0), Point::new(2.0, 6.0));
        ObstacleSet::new(vec![table, chair], Some(bounds), None, 1.0)
    }

    #[test]
    fn clearance_against_walls_and_objects() {
        let s = room();
        assert!((s.clearance(&Point::new(-1.5, 0.5), 10.0) - 0.5).abs() < 1e-12);
        assert_eq!(s.clearance(&Point::new(0.0, 3.0), 10.0), 0.0);
        assert!((s.clearance(&Point::new(1.0, 1.5), 10.0) - 0.25).abs() < 1e-12);
        assert_eq!(s.clearance(&Point::new(5.0, 3.0), 10.0), 0.0);
    }

    #[test]
    fn obstacle_clearance_is_the_clearance_away_from_walls() {
        let s = room();
        for p in [Point::new(-1.0, 1.2), Point::new(0.5, 2.2), Point::new(1.2, 4.0), Point::new(0.0, 3.0)] {
            let cap = s.clearance(&p, 10.0);
            assert_eq!(s.obstacle_clearance(&p, cap), s.clearance(&p, cap), "at {p:?}");
        }
        // near a wall the obstacles alone are farther than the wall
        let p = Point::new(-1.9, 0.1);
        assert!(s.obstacle_clearance(&p, 10.0) > s.clearance(&p, 10.0));
    }

    #[test]
    fn disc_collision_names_the_obstacle() {
        let s = room();
        assert_eq!(s.disc_collision(&Point::new(1.0, 2.1), 0.2), Some(Collision::Obstacle("chair1".into())));
        assert_eq!(s.disc_collision(&Point::new(-1.9, 1.0), 0.2), Some(Collision::Bounds));
        assert_eq!(s.disc_collision(&Point::new(-1.0, 1.0), 0.2), None);
        let removed = s.without(&["chair1"]);
        assert_eq!(removed.disc_collision(&Point::new(1.0, 2.1), 0.2), None);
    }

    #[test]
    fn closed_form_capsule_agrees_with_parry() {
        let shapes = [
            Shape::Box([1.2, 0.6]).placed(&Pose2::new(0.3, 0.2, 0.4)),
            Shape::Circle(0.3).placed(&Pose2::new(-0.2, 0.1, 0.0)),
            Shape::Polygon(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.5, 0.3], [0.0, 1.0]])
                .placed(&Pose2::new(0.1, -0.4, 0.2)),
        ];
        let mut k = 0u64;
        for shape in &shapes {
            let parry = ParryShape::from_placed(shape);
            for i in 0..400 {
                k = k.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                let f = |s: u64| ((s >> 11) as f64 / (1u64 << 53) as f64) * 4.0 - 2.0;
                let a = Point::new(f(k), f(k.rotate_left(13)));
                let b = Point::new(f(k.rotate_left(29)), f(k.rotate_left(41)));
                let r = 0.05 + 0.002 * i as f64;
                let ours = capsule_hits_shape(&a, &b, r, shape);
                // skip near-tangent cases where the two may round differently
                let d = shape.distance_to_point(&a).min(shape.distance_to_point(&b));
                if (d - r).abs() < 1e-6 {
                    continue;
                }
                assert_eq!(ours, parry.hits_capsule(&a, &b, r), "{a:?} {b:?} {r}");
            }
        }
    }

    #[test]
    fn capsule_and_box_sweeps() {
        let s = room();
        assert!(!s.capsule_free(&Point::new(-1.5, 3.0), &Point::new(1.5, 3.0), 0.2));
        assert!(s.capsule_free(&Point::new(-1.5, 1.0), &Point::new(1.5, 1.0), 0.2));
        let fp = Footprint::new(Shape::Box([0.45, 0.38])).unwrap();
        assert!(s.sweep_free(&Point::new(-1.5, 1.0), &Point::new(1.5, 1.0), &fp));
        assert!(!s.sweep_free(&Point::new(-1.5, 3.0), &Point::new(1.5, 3.0), &fp));
    }

    #[test]
    fn extra_obstacles_block_and_keep_the_others() {
        let s = room().without(&["chair1"]);
        let p = Point::new(-1.5, 1.0);
        assert!(s.disc_collision(&p, 0.2).is_none());
        let zone =
            Obstacle::new("zone", ObstacleKind::Object, PlacedShape::Circle { center: p, radius: 0.5 });
        let z = s.with_extra(vec![zone]);
        assert_eq!(z.disc_collision(&p, 0.2), Some(Collision::Obstacle("zone".into())));
        // the disabled chair stays disabled, the table is still there
        assert_eq!(z.obstacles().count(), s.obstacles().count() + 1);
        assert!(z.disc_collision(&Point::new(0.0, 3.0), 0.1).is_some());
    }
}
