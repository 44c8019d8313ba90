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

use super::MovementSettings;
use actgraph_geometry::delaunay::voronoi;
use actgraph_geometry::sampling::boundary_sites;
use actgraph_geometry::{ObstacleSet, Point};
use std::collections::HashMap;

/// Counts of the GVD construction, reported in `graph --json`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct GvdStats {
    /// Boundary samples.
    pub sites: usize,
    /// Voronoi vertices of the samples.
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

/// Builds the GVD of `set` for a footprint of circumscribed radius `radius`.
pub fn generalized_voronoi(set: &ObstacleSet, radius: f64, settings: &MovementSettings) -> Gvd {
    let sites = boundary_sites(set, settings.sample_spacing);
    let vor = voronoi(&sites);
    let mut spacing = settings.sample_spacing;
    if let Some(g) = set.grid() {
        spacing = spacing.max(1.5 * g.grid().resolution());
    }
    let separation = (settings.gvd_site_separation * spacing).min(1.2 * radius);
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
        sites: sites.len(),
        voronoi_vertices: vor.vertices.len(),
        valid_vertices: points.len(),
        gvd_edges: edges.len(),
    };
    Gvd { points, clearance: point_clearance, edges, stats }
}
