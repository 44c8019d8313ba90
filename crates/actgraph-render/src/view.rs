//! What every panel of a figure shows: the map-frame area (the working
//! extent, the known part of a map, and everything drawn) and its scale.

use crate::canvas::Transform;
use crate::options::FigureOptions;
use actgraph_builder::ActionGraph;
use actgraph_geometry::{Aabb, CellState, OccupancyGrid, Point};
use actgraph_scene::{Scene, WorldGeometry};

/// The map-frame area every panel shows and its pixel size.
#[derive(Debug, Clone, Copy)]
pub(crate) struct View {
    /// The map-frame area.
    pub(crate) area: Aabb,
    /// Pixels per metre.
    pub(crate) ppm: f64,
    /// Width of the map area in pixels.
    pub(crate) width: f64,
    /// Height of the map area in pixels.
    pub(crate) height: f64,
}

impl View {
    /// The panel-local transform (the map area's top-left corner is 0, 0).
    pub(crate) fn transform(&self) -> Transform {
        Transform::new(&self.area, self.ppm, 0.0, 0.0)
    }
}

fn include(b: &mut Option<Aabb>, p: &Point) {
    if !(p.x.is_finite() && p.y.is_finite()) {
        return;
    }
    match b {
        Some(b) => b.include(p),
        None => *b = Some(Aabb::new(*p, *p)),
    }
}

/// The map-frame box of the map's known (free or occupied) cells.
fn known_area(g: &OccupancyGrid) -> Option<Aabb> {
    let mut b = None;
    let res = g.resolution();
    for iy in 0..g.height() {
        for ix in 0..g.width() {
            if g.cell(ix, iy) == CellState::Unknown {
                continue;
            }
            for (dx, dy) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)] {
                let local = Point::new((ix as f64 + dx) * res, (iy as f64 + dy) * res);
                include(&mut b, &g.origin().transform_point(&local));
            }
        }
    }
    b
}

/// The working extent (the known part of a map) plus everything drawn (objects, start, goal, nodes),
/// with a small margin.
pub(crate) fn view(scene: &Scene, world: &WorldGeometry, graph: &ActionGraph, opts: &FigureOptions) -> View {
    let mut ext = world.initial().extent();
    if let Some(known) = world.initial().grid().and_then(|g| known_area(g.grid())) {
        // Maps often have wide unknown margins: show the known part only.
        let k = known.inflated(0.5);
        let lo = Point::new(ext.min.x.max(k.min.x), ext.min.y.max(k.min.y));
        let hi = Point::new(ext.max.x.min(k.max.x), ext.max.y.min(k.max.y));
        if lo.x < hi.x && lo.y < hi.y {
            ext = Aabb::new(lo, hi);
        }
    }
    let mut b = None;
    include(&mut b, &ext.min);
    include(&mut b, &ext.max);
    for o in &scene.objects {
        let a = o.shape.placed(&o.pose).aabb();
        include(&mut b, &a.min);
        include(&mut b, &a.max);
    }
    let r = scene.robot.footprint.radius();
    let s = scene.robot.pose.position();
    include(&mut b, &Point::new(s.x - r, s.y - r));
    include(&mut b, &Point::new(s.x + r, s.y + r));
    if let Some(g) = scene.task.goal.position {
        include(&mut b, &g);
    }
    for n in &graph.nodes {
        include(&mut b, &n.position);
    }
    let mut area = b.unwrap_or(Aabb::new(Point::new(-1.0, -1.0), Point::new(1.0, 1.0))).inflated(0.25);
    if area.width() < 1.0 || area.height() < 1.0 {
        area = area.inflated(0.5);
    }
    let ppm = opts.effective_ppm(area.width(), area.height());
    View { area, ppm, width: area.width() * ppm, height: area.height() * ppm }
}
