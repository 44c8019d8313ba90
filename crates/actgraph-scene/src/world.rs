//! The obstacle geometry of a scene in a world state: which objects are
//! obstacles for the base, the bounds wall, the map, and virtual bounds.

use crate::Scene;
use actgraph_geometry::{Aabb, GridClearance, Obstacle, ObstacleKind, ObstacleSet, PlacedShape, Point};
use std::sync::Arc;

/// Settings for turning a scene into obstacles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorldGeometrySettings {
    /// Virtual bounds margin: a scene with neither bounds nor a map is
    /// closed by the box around its obstacles, start and goal grown by
    /// `max(min_margin, footprint_factor * footprint radius)`.
    pub min_margin: f64,
    /// See `min_margin`.
    pub footprint_factor: f64,
}

impl Default for WorldGeometrySettings {
    fn default() -> Self {
        Self { min_margin: 1.0, footprint_factor: 4.0 }
    }
}

/// The obstacle set of the scene's initial world state, from which the sets
/// of later world states are derived by removing objects.
#[derive(Debug, Clone)]
pub struct WorldGeometry {
    base: ObstacleSet,
    virtual_bounds: bool,
}

impl WorldGeometry {
    /// Obstacles of the initial state: every object except those carried,
    /// standing on / in another or in a state that does not block (see
    /// [`Scene::not_blocking_initially`]), every
    /// plain polygon, the bounds (or virtual bounds) and the map.
    pub fn new(scene: &Scene, options: &WorldGeometrySettings) -> Self {
        let skip = scene.not_blocking_initially();
        let mut obstacles: Vec<Obstacle> = scene
            .objects
            .iter()
            .filter(|o| !skip.contains(&o.id.as_str()))
            .map(|o| Obstacle::new(o.id.clone(), ObstacleKind::Object, o.shape.placed(&o.pose)))
            .collect();
        for (i, poly) in scene.obstacles.iter().enumerate() {
            obstacles.push(Obstacle::new(
                format!("obstacles[{i}]"),
                ObstacleKind::Polygon,
                PlacedShape::Polygon { vertices: poly.clone() },
            ));
        }
        let grid = scene.occupancy.as_ref().map(|(_, g)| Arc::new(GridClearance::new(g.as_ref().clone())));
        let mut bounds = scene.bounds;
        let mut virtual_bounds = false;
        if bounds.is_none() && grid.is_none() {
            let r = scene.robot.footprint.radius();
            let margin = options.min_margin.max(options.footprint_factor * r);
            let mut b = obstacles
                .iter()
                .map(|o| o.aabb)
                .reduce(|a, b| a.union(&b))
                .unwrap_or_else(|| Aabb::new(scene.robot.pose.position(), scene.robot.pose.position()));
            b.include(&scene.robot.pose.position());
            if let Some(g) = scene.task.goal.position {
                b.include(&g);
            }
            bounds = Some(b.inflated(margin));
            virtual_bounds = true;
        }
        let base = ObstacleSet::new(obstacles, bounds, grid, 1.0);
        Self { base, virtual_bounds }
    }

    /// The obstacle set of the initial state.
    pub fn initial(&self) -> &ObstacleSet {
        &self.base
    }

    /// The obstacle set with the given objects removed (a posterior state).
    pub fn without(&self, removed: &[&str]) -> ObstacleSet {
        self.base.without(removed)
    }

    /// Whether the bounds are virtual (the scene had neither bounds nor a map).
    pub fn has_virtual_bounds(&self) -> bool {
        self.virtual_bounds
    }

    /// The robot start position.
    pub fn start(scene: &Scene) -> Point {
        scene.robot.pose.position()
    }
}
