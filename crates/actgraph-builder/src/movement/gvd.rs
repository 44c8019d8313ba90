//! The generalized Voronoi diagram (GVD) of an obstacle set, from the
//! Voronoi diagram of boundary samples (Fig. 2.3 b), restricted to the
//! vertices where the footprint fits (Fig. 2.3 c).
//!
//! A Voronoi edge of the samples is part of the GVD when the two samples it
//! separates lie far apart (on different obstacles, or on opposite sides of
//! free space); edges between neighbouring samples of one boundary run
//! straight towards that boundary and are dropped. Because the samples lie
//! on obstacle boundaries, a vertex's circumradius bounds its true clearance
//! from above, so vertices with a circumradius below the footprint radius
//! are rejected without a query; and every boundary point lies within half
//! a sample spacing of a sample, so the circumradius minus that bounds the
//! clearance from below: vertices far from obstacles are accepted without a
//! query too. Only the ones in between get an exact clearance query.
//!
//! A map whose cells are the only obstacles (no objects, polygons or
//! bounds) takes its GVD from the ridge of its distance transform instead
//! ([`GridClearance::ridge`], `MovementSettings::map_gvd`): the same
//! separation rule on the nearest blocked cells of neighbouring free cells,
//! read off the feature transform in one pass, with the same validity test
//! on the ridge's points (their clearance bounds in place of the
//! circumradius and its slack).

use super::MovementSettings;
use crate::settings::MapGvd;
use actgraph_geometry::delaunay::voronoi;
use actgraph_geometry::sampling::boundary_sites;
use actgraph_geometry::{GridClearance, ObstacleSet, Point};
use std::collections::HashMap;

/// Counts of the GVD construction, reported in `graph --json`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct GvdStats {
    /// How the GVD was found: `samples` (the Voronoi diagram of boundary
    /// samples) or `ridge` (a map's distance transform).
    pub construction: MapGvd,
    /// Boundary samples (for the ridge: the map's boundary cells).
    pub sites: usize,
    /// Voronoi vertices of the samples (for the ridge: its crossings and
    /// junctions).
    pub voronoi_vertices: usize,
    /// Vertices kept (clearance at least the footprint radius, on the GVD).
    pub valid_vertices: usize,
    /// GVD edges between kept vertices.
    pub gvd_edges: usize,
}

/// The GVD restricted to valid vertices.
#[derive(Debug, Clone, Default)]
pub struct Gvd {
    /// Vertex positions.
    pub points: Vec<Point>,
    /// A lower bound of each vertex's clearance (exact when the vertex is
    /// within a sample spacing of the footprint radius), always >= the radius.
    pub clearance: Vec<f64>,
    /// Undirected edges.
    pub edges: Vec<[u32; 2]>,
    /// Counts.
    pub stats: GvdStats,
}

/// The separation (metres) beyond which two nearest obstacle points make a
/// GVD edge, for `set` and a footprint of circumscribed radius `radius`.
fn site_separation(set: &ObstacleSet, radius: f64, settings: &MovementSettings) -> f64 {
    let mut spacing = settings.sample_spacing;
    if let Some(g) = set.grid() {
        spacing = spacing.max(1.5 * g.grid().resolution());
    }
    (settings.gvd_site_separation * spacing).min(1.2 * radius)
}

/// The map of `set` when its GVD is to come from the map's ridge: the
/// setting asks for it and the map's cells are the set's only obstacles.
fn ridge_map<'a>(set: &'a ObstacleSet, settings: &MovementSettings) -> Option<&'a GridClearance> {
    let grid = set.grid()?;
    (settings.map_gvd == MapGvd::Ridge && set.bounds().is_none() && set.obstacles().next().is_none())
        .then_some(grid)
}

/// Builds the GVD of `set` for a footprint of circumscribed radius `radius`.
pub fn generalized_voronoi(set: &ObstacleSet, radius: f64, settings: &MovementSettings) -> Gvd {
    if let Some(gvd) = ridge_map(set, settings).and_then(|grid| ridge_gvd(set, grid, radius, settings)) {
        return gvd;
    }
    let sites = boundary_sites(set, settings.sample_spacing);
    let vor = voronoi(&sites);
    let separation = site_separation(set, radius, settings);
    // every boundary point lies within `slack` of a sample, so a vertex's
    // clearance is at least its circumradius minus `slack`
    let slack = match set.grid() {
        Some(g) => {
            (0.5 * settings.sample_spacing).max(g.grid().resolution() * std::f64::consts::FRAC_1_SQRT_2)
        }
        None => 0.5 * settings.sample_spacing,
    };
    let sep2 = separation * separation;
    let extent = set.extent();

    // the vertices of the edges between far-apart samples, the only ones
    // whose validity matters, then their clearances (on both cores for
    // large diagrams; a pure function of the vertex, so the same on any
    // number of threads): c < 0 = invalid
    let far: Vec<&actgraph_geometry::delaunay::VoronoiEdge> = vor
        .edges
        .iter()
        .filter(|e| (sites[e.sites[0] as usize] - sites[e.sites[1] as usize]).norm_squared() > sep2)
        .collect();
    let mut needed = vec![false; vor.vertices.len()];
    for e in &far {
        needed[e.a as usize] = true;
        needed[e.b as usize] = true;
    }
    let needed: Vec<u32> = (0..vor.vertices.len() as u32).filter(|&v| needed[v as usize]).collect();
    let valid_clearance = |&v: &u32| -> f64 {
        let p = vor.vertices[v as usize];
        let rho = vor.radii[v as usize];
        if rho < radius || !extent.contains(&p) {
            -1.0
        } else if rho - slack >= radius && set.clearance(&p, radius) >= radius {
            rho - slack
        } else {
            let c = set.clearance(&p, rho + 1e-9);
            if c >= radius { c } else { -1.0 }
        }
    };
    let mut clearance: Vec<f64> = vec![-1.0; vor.vertices.len()];
    let parallel = needed.len() >= super::PARALLEL_VERTICES;
    for (&v, c) in needed.iter().zip(super::map_in_order(&needed, parallel, valid_clearance)) {
        clearance[v as usize] = c;
    }
    let valid = |v: usize| clearance[v] >= 0.0;

    // merge coincident vertices (co-circular samples give repeated centres)
    let mut rep: Vec<u32> = vec![u32::MAX; vor.vertices.len()];
    let mut by_cell: HashMap<(i64, i64), u32> = HashMap::new();
    let mut points = Vec::new();
    let mut point_clearance = Vec::new();
    let mut edges = Vec::new();
    let key = |p: &Point| ((p.x * 1e7).round() as i64, (p.y * 1e7).round() as i64);

    for e in &far {
        let (a, b) = (e.a as usize, e.b as usize);
        if !valid(a) || !valid(b) {
            continue;
        }
        let mut id = |v: usize| -> u32 {
            if rep[v] == u32::MAX {
                let k = key(&vor.vertices[v]);
                rep[v] = *by_cell.entry(k).or_insert_with(|| {
                    points.push(vor.vertices[v]);
                    point_clearance.push(clearance[v]);
                    (points.len() - 1) as u32
                });
            }
            rep[v]
        };
        let (ia, ib) = (id(a), id(b));
        if ia != ib {
            edges.push([ia.min(ib), ia.max(ib)]);
        }
    }
    edges.sort_unstable();
    edges.dedup();
    let stats = GvdStats {
        construction: MapGvd::Samples,
        sites: sites.len(),
        voronoi_vertices: vor.vertices.len(),
        valid_vertices: points.len(),
        gvd_edges: edges.len(),
    };
    Gvd { points, clearance: point_clearance, edges, stats }
}

/// The GVD of a map from the ridge of its distance transform, restricted
/// to the points where the footprint fits (`None` for a map too large for
/// the feature transform).
fn ridge_gvd(
    set: &ObstacleSet,
    grid: &GridClearance,
    radius: f64,
    settings: &MovementSettings,
) -> Option<Gvd> {
    let ridge = grid.ridge(site_separation(set, radius, settings))?;
    let extent = set.extent();
    // c < 0 = invalid; decided by the bounds where they suffice
    let valid_clearance = |&i: &u32| -> f64 {
        let (p, [lower, upper]) = (ridge.points[i as usize], ridge.clearance[i as usize]);
        if upper < radius || !extent.contains(&p) {
            -1.0
        } else if lower >= radius {
            lower
        } else {
            let c = set.clearance(&p, upper + 1e-9);
            if c >= radius { c } else { -1.0 }
        }
    };
    let ids: Vec<u32> = (0..ridge.points.len() as u32).collect();
    let clearance = super::map_in_order(&ids, ids.len() >= super::PARALLEL_VERTICES, valid_clearance);
    let mut new_id = vec![u32::MAX; ridge.points.len()];
    let mut points = Vec::new();
    let mut point_clearance = Vec::new();
    for (i, &c) in clearance.iter().enumerate() {
        if c >= 0.0 {
            new_id[i] = points.len() as u32;
            points.push(ridge.points[i]);
            point_clearance.push(c);
        }
    }
    let mut edges: Vec<[u32; 2]> = ridge
        .edges
        .iter()
        .map(|&[a, b]| (new_id[a as usize], new_id[b as usize]))
        .filter(|&(a, b)| a != u32::MAX && b != u32::MAX && a != b)
        .map(|(a, b)| [a.min(b), a.max(b)])
        .collect();
    edges.sort_unstable();
    edges.dedup();
    let stats = GvdStats {
        construction: MapGvd::Ridge,
        sites: grid.site_count(),
        voronoi_vertices: ridge.points.len(),
        valid_vertices: points.len(),
        gvd_edges: edges.len(),
    };
    Some(Gvd { points, clearance: point_clearance, edges, stats })
}
