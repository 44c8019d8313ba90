//! Saved movement graphs (issue 14, item 2): `actgraph graph SCENE --save
//! FILE` writes a prepared map's movement graph, `actgraph plan SCENE
//! --graph FILE` reuses it instead of building. The format is
//! `docs/formats.md` ("Saved movement graphs"): CBOR (RFC 8949) of
//! [`SavedGraph`], versioned, with a hash of everything the graph depends
//! on (the map's cells, the obstacles and bounds, the footprint and the
//! movement settings), so a stale or foreign file is refused with the reason.

use crate::prepared::PreparedMap;
use crate::session::Error;
use actgraph_builder::movement::{GvdStats, MoveEdgeKind, MoveNodeKind, MovementStats};
use actgraph_builder::{MapGvd, MovementGraph, MovementSettings};
use actgraph_geometry::grid::CellState;
use actgraph_geometry::{Footprint, ObstacleKind, ObstacleSet, PlacedShape, Point};
use actgraph_scene::SceneError;
use serde::{Deserialize, Serialize};
use std::hash::Hasher;
use std::path::Path;

/// The `format` field of every saved graph.
pub const SAVED_FORMAT: &str = "actgraph-movement-graph";

/// The version this build writes and reads.
pub const SAVED_VERSION: u32 = 2;

/// The file's content (field names as in `docs/formats.md`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SavedGraph {
    /// Always [`SAVED_FORMAT`].
    pub format: String,
    /// [`SAVED_VERSION`] when written by this build.
    pub version: u32,
    /// `fnv1a64:` and 16 hex digits: [`map_hash`] of the scene it was built for.
    pub hash: String,
    /// The scene's name (for people; not checked).
    pub scene: String,
    /// Node positions `[x, y]`, metres.
    pub points: Vec<[f64; 2]>,
    /// Node clearances (lower bounds), metres.
    pub clearance: Vec<f64>,
    /// Node kinds: 0 GVD vertex, 1 corner node.
    pub kinds: Vec<u8>,
    /// Undirected edges `[a, b, kind]` with `a < b`; kind 0 GVD piece, 1 shortcut.
    pub edges: Vec<[u32; 3]>,
    /// The build's counts: sites, voronoi vertices, valid vertices, gvd
    /// edges (of the GVD), gvd nodes, corner nodes, gvd edges, delaunay
    /// candidates, shortcut edges, reused nodes, and how the GVD was found
    /// (0 boundary samples, 1 the map's ridge; since version 2).
    pub stats: [u64; 11],
}

/// The hash a saved graph carries: FNV-1a (64 bit) over a canonical byte
/// stream of what the movement graph depends on: a tag with the format
/// version, the movement settings (their JSON), the footprint (circumradius
/// and hull), the set's bounds and extent, every enabled obstacle (name,
/// kind, shape) in order, and the map (size, resolution, origin, every
/// cell's state). Floats enter as their IEEE-754 bits, little-endian.
pub fn map_hash(set: &ObstacleSet, footprint: &Footprint, settings: &MovementSettings) -> String {
    let mut h = fnv::FnvHasher::default();
    let mut bytes = |b: &[u8]| h.write(b);
    let f = |v: f64| v.to_bits().to_le_bytes();
    let n = |v: usize| (v as u64).to_le_bytes();
    bytes(format!("{SAVED_FORMAT} {SAVED_VERSION}").as_bytes());
    let json = serde_json::to_string(settings).expect("settings serialise");
    bytes(&n(json.len()));
    bytes(json.as_bytes());
    bytes(&f(footprint.radius()));
    bytes(&n(footprint.local_hull().len()));
    for p in footprint.local_hull() {
        bytes(&f(p.x));
        bytes(&f(p.y));
    }
    let boxes = [set.bounds(), Some(set.extent())];
    for b in boxes {
        match b {
            None => bytes(&[0]),
            Some(b) => {
                bytes(&[1]);
                for v in [b.min.x, b.min.y, b.max.x, b.max.y] {
                    bytes(&f(v));
                }
            }
        }
    }
    for o in set.obstacles() {
        bytes(&n(o.name.len()));
        bytes(o.name.as_bytes());
        bytes(&[matches!(o.kind, ObstacleKind::Object) as u8]);
        let point = |bytes: &mut dyn FnMut(&[u8]), p: &Point| {
            bytes(&f(p.x));
            bytes(&f(p.y));
        };
        match &o.shape {
            PlacedShape::Circle { center, radius } => {
                bytes(&[0]);
                point(&mut bytes, center);
                bytes(&f(*radius));
            }
            PlacedShape::Polygon { vertices } => {
                bytes(&[1]);
                bytes(&n(vertices.len()));
                for v in vertices {
                    point(&mut bytes, v);
                }
            }
        }
    }
    match set.grid() {
        None => bytes(&[0]),
        Some(g) => {
            let g = g.grid();
            bytes(&[1]);
            bytes(&n(g.width()));
            bytes(&n(g.height()));
            bytes(&f(g.resolution()));
            let o = g.origin();
            for v in [o.x, o.y, o.yaw] {
                bytes(&f(v));
            }
            let mut row = Vec::with_capacity(g.width());
            for iy in 0..g.height() {
                row.clear();
                row.extend((0..g.width()).map(|ix| match g.cell(ix, iy) {
                    CellState::Free => 0u8,
                    CellState::Occupied => 1,
                    CellState::Unknown => 2,
                }));
                bytes(&row);
            }
        }
    }
    format!("fnv1a64:{:016x}", h.finish())
}

impl PreparedMap {
    /// The hash of this map (see [`map_hash`]).
    pub fn hash(&self) -> String {
        map_hash(self.world.initial(), &self.scene.robot.footprint, &self.settings)
    }

    /// The saved-graph file of this map (CBOR bytes, `docs/formats.md`).
    pub fn to_saved_bytes(&self) -> Vec<u8> {
        let g = &self.movement;
        let s = &g.stats;
        let saved = SavedGraph {
            format: SAVED_FORMAT.into(),
            version: SAVED_VERSION,
            hash: self.hash(),
            scene: self.scene.name.clone(),
            points: g.points.iter().map(|p| [p.x, p.y]).collect(),
            clearance: g.clearance.clone(),
            kinds: g.kinds.iter().map(|k| matches!(k, MoveNodeKind::Corner) as u8).collect(),
            edges: g
                .edges
                .iter()
                .map(|&(a, b, k)| [a, b, matches!(k, MoveEdgeKind::Shortcut) as u32])
                .collect(),
            stats: [
                s.gvd.sites,
                s.gvd.voronoi_vertices,
                s.gvd.valid_vertices,
                s.gvd.gvd_edges,
                s.gvd_nodes,
                s.corner_nodes,
                s.gvd_edges,
                s.delaunay_candidates,
                s.shortcut_edges,
                s.reused_nodes,
                usize::from(s.gvd.construction == MapGvd::Ridge),
            ]
            .map(|v| v as u64),
        };
        let mut out = Vec::new();
        ciborium::into_writer(&saved, &mut out).expect("writing to a Vec cannot fail");
        out
    }

    /// This prepared map with its movement graph replaced by the one saved
    /// in `bytes` (read from `file`), after checking that the file is a
    /// saved graph of this version and that its hash is this map's. A
    /// foreign, corrupt, other-version or stale file is bad input naming
    /// `file` and the reason. (The command line's `plan --graph` loads the
    /// file without building a graph first, [`crate::Session::prepare_saved`].)
    pub fn with_saved(self, bytes: &[u8], file: &Path) -> Result<PreparedMap, Error> {
        let movement = decode_saved(bytes, file, &self.hash(), &self.scene.source)?;
        Ok(self.with_movement(movement))
    }
}

/// The movement graph saved in `bytes` (read from `file`), after checking
/// that the file is a saved graph of this version whose hash is `hash`
/// (that of the scene `scene_file`). A foreign, corrupt, other-version or
/// stale file is bad input naming `file` and the reason.
pub(crate) fn decode_saved(
    bytes: &[u8],
    file: &Path,
    hash: &str,
    scene_file: &Path,
) -> Result<MovementGraph, Error> {
    let bad = |field: &str, m: String| -> Error { SceneError::new(file, field, m).into() };
    let foreign = || {
        bad(
            "",
            format!(
                "not a saved actgraph graph (expected CBOR with format \"{SAVED_FORMAT}\", written by `actgraph graph --save`)"
            ),
        )
    };
    let value: ciborium::Value = ciborium::from_reader(bytes).map_err(|_| foreign())?;
    let header = value.as_map().ok_or_else(foreign)?;
    let get = |k: &str| header.iter().find(|(key, _)| key.as_text() == Some(k)).map(|(_, v)| v);
    if get("format").and_then(|v| v.as_text()) != Some(SAVED_FORMAT) {
        return Err(foreign());
    }
    let version = get("version").and_then(|v| v.as_integer()).and_then(|i| u32::try_from(i).ok());
    if version != Some(SAVED_VERSION) {
        let v = version.map_or("none".to_string(), |v| v.to_string());
        return Err(bad(
            "version",
            format!("saved-graph version {v}, this actgraph reads version {SAVED_VERSION}: save it again"),
        ));
    }
    let saved: SavedGraph = value.deserialized().map_err(|e| bad("", format!("corrupt saved graph: {e}")))?;
    if saved.hash != hash {
        return Err(bad(
            "hash",
            format!(
                "stale: it was saved for another map, objects, footprint or settings (file {}, scene {} gives {hash}); save it again",
                saved.hash,
                scene_file.display()
            ),
        ));
    }
    graph_of(&saved).map_err(|m| bad("", format!("corrupt saved graph: {m}")))
}

/// The movement graph of a saved file, its structure checked.
fn graph_of(s: &SavedGraph) -> Result<MovementGraph, String> {
    let n = s.points.len();
    if s.clearance.len() != n || s.kinds.len() != n {
        return Err(format!("{n} points but {} clearances and {} kinds", s.clearance.len(), s.kinds.len()));
    }
    if s.points.iter().flatten().chain(&s.clearance).any(|v| !v.is_finite()) {
        return Err("a point or clearance is not a finite number".into());
    }
    let kinds = s
        .kinds
        .iter()
        .map(|k| match k {
            0 => Ok(MoveNodeKind::Gvd),
            1 => Ok(MoveNodeKind::Corner),
            k => Err(format!("node kind {k} (0 or 1)")),
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut edges = Vec::with_capacity(s.edges.len());
    for (i, &[a, b, k]) in s.edges.iter().enumerate() {
        if a >= b || b as usize >= n {
            return Err(format!("edge {i} [{a}, {b}] (needs a < b < {n})"));
        }
        let kind = match k {
            0 => MoveEdgeKind::Gvd,
            1 => MoveEdgeKind::Shortcut,
            k => return Err(format!("edge {i} has kind {k} (0 or 1)")),
        };
        edges.push((a, b, kind));
    }
    let t = s.stats.map(|v| v as usize);
    let stats = MovementStats {
        gvd: GvdStats {
            construction: if t[10] == 1 { MapGvd::Ridge } else { MapGvd::Samples },
            sites: t[0],
            voronoi_vertices: t[1],
            valid_vertices: t[2],
            gvd_edges: t[3],
        },
        gvd_nodes: t[4],
        corner_nodes: t[5],
        gvd_edges: t[6],
        delaunay_candidates: t[7],
        shortcut_edges: t[8],
        reused_nodes: t[9],
    };
    Ok(MovementGraph {
        points: s.points.iter().map(|p| Point::new(p[0], p[1])).collect(),
        clearance: s.clearance.clone(),
        kinds,
        edges,
        stats,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use actgraph_geometry::{Aabb, Obstacle};

    fn room(chair_x: f64) -> ObstacleSet {
        let chair = Obstacle::new(
            "chair",
            ObstacleKind::Object,
            PlacedShape::Circle { center: Point::new(chair_x, 1.0), radius: 0.25 },
        );
        ObstacleSet::new(vec![chair], Some(Aabb::new(Point::new(0.0, 0.0), Point::new(4.0, 2.0))), None, 1.0)
    }

    fn saved(edges: Vec<[u32; 3]>) -> SavedGraph {
        SavedGraph {
            format: SAVED_FORMAT.into(),
            version: SAVED_VERSION,
            hash: String::new(),
            scene: "t".into(),
            points: vec![[0.5, 0.5], [1.5, 0.5], [2.5, 0.5]],
            clearance: vec![0.3; 3],
            kinds: vec![0, 1, 0],
            edges,
            stats: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 1],
        }
    }

    #[test]
    fn the_hash_follows_the_obstacles_the_footprint_and_the_settings() {
        let fp = Footprint::circle(0.2).unwrap();
        let s = MovementSettings::default();
        let h = map_hash(&room(2.0), &fp, &s);
        assert!(h.starts_with("fnv1a64:") && h.len() == 8 + 16, "{h}");
        assert_eq!(h, map_hash(&room(2.0), &fp, &s), "stable");
        assert_ne!(h, map_hash(&room(2.0 + 1e-9), &fp, &s), "a moved chair");
        assert_ne!(h, map_hash(&room(2.0).without(&["chair"]), &fp, &s), "a removed chair");
        assert_ne!(h, map_hash(&room(2.0), &Footprint::circle(0.21).unwrap(), &s), "another footprint");
        let other = MovementSettings { link_k: 11, ..MovementSettings::default() };
        assert_ne!(h, map_hash(&room(2.0), &fp, &other), "another setting");
    }

    #[test]
    fn a_saved_graph_is_read_back_exactly_and_bad_structure_is_refused() {
        let g = graph_of(&saved(vec![[0, 1, 0], [1, 2, 1]])).expect("valid");
        assert_eq!(g.points[1], Point::new(1.5, 0.5));
        assert_eq!(g.kinds, vec![MoveNodeKind::Gvd, MoveNodeKind::Corner, MoveNodeKind::Gvd]);
        assert_eq!(g.edges, vec![(0, 1, MoveEdgeKind::Gvd), (1, 2, MoveEdgeKind::Shortcut)]);
        assert_eq!((g.stats.gvd.sites, g.stats.reused_nodes), (1, 10));
        assert!(graph_of(&saved(vec![[0, 3, 0]])).unwrap_err().contains("edge 0"));
        assert!(graph_of(&saved(vec![[1, 1, 0]])).unwrap_err().contains("a < b"));
        assert!(graph_of(&saved(vec![[0, 1, 7]])).unwrap_err().contains("kind 7"));
        let mut s = saved(Vec::new());
        s.clearance.pop();
        assert!(graph_of(&s).is_err());
        s = saved(Vec::new());
        s.points[0][0] = f64::NAN;
        assert!(graph_of(&s).unwrap_err().contains("finite"));
    }
}
