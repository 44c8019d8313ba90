//! Shared helpers: the subsystem registry, random rooms written as scene
//! JSON, fixture scenes, rasterised occupancy versions and a conservative
//! flood fill of free configuration space.

use actgraph_geometry::{CellState, ObstacleSet, OccupancyGrid, Point, Pose2};
use actgraph_scene::{LoadOptions, Scene, SubsystemRegistry, load_scene, parse_scene_str};
use proptest::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

// the plugin crates must be referenced or their registrations are dropped
use actgraph_plugin_manipulation_actions as _;
use actgraph_plugin_manipulator as _;
use actgraph_plugin_mobile_base as _;
use actgraph_plugin_speaker as _;
use actgraph_plugin_speech_actions as _;

/// The registry of every linked subsystem plugin.
pub(crate) fn registry() -> &'static SubsystemRegistry {
    static REG: OnceLock<SubsystemRegistry> = OnceLock::new();
    REG.get_or_init(|| {
        assert_eq!(actgraph_plugin_mobile_base::CAPABILITIES, &["locomotion"]);
        assert!(!actgraph_plugin_speaker::CAPABILITIES.is_empty());
        assert!(!actgraph_plugin_manipulator::CAPABILITIES.is_empty());
        assert!(
            !actgraph_plugin_speech_actions::NAMES.is_empty()
                && !actgraph_plugin_manipulation_actions::NAMES.is_empty()
        );
        SubsystemRegistry::from_inventory().expect("no duplicate plugins")
    })
}

/// Loads `fixtures/scenes/<name>` (start and goal checked).
pub(crate) fn fixture(name: &str) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/scenes").join(name);
    load_scene(&path, &LoadOptions { subsystems: registry(), check_positions: true })
        .unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// One object of a random room.
#[derive(Debug, Clone)]
pub(crate) enum Obj {
    /// A disc: centre and radius.
    Disc(f64, f64, f64),
    /// A box: centre, sizes, yaw.
    Box(f64, f64, f64, f64, f64),
    /// A polygon (convex or star-shaped): centre, yaw, vertices in its frame.
    Polygon(f64, f64, f64, Vec<[f64; 2]>),
}

/// The robot footprint of a random room.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Fp {
    /// A disc of this radius.
    Disc(f64),
    /// A box of these sizes.
    Box(f64, f64),
}

impl Fp {
    /// Radius of the largest disc about the origin inside the footprint.
    pub(crate) fn inner_radius(self) -> f64 {
        match self {
            Fp::Disc(r) => r,
            Fp::Box(a, b) => 0.5 * a.min(b),
        }
    }
}

/// A random square room `[0, size]^2` written as a scene.
#[derive(Debug, Clone)]
pub(crate) struct RoomSpec {
    /// Side in metres.
    pub(crate) size: f64,
    /// Objects.
    pub(crate) objects: Vec<Obj>,
    /// Plain polygon obstacles (map frame): the partition walls.
    pub(crate) walls: Vec<Vec<[f64; 2]>>,
    /// Whether the scene has its bounds (else they are virtual).
    pub(crate) bounded: bool,
    /// Footprint.
    pub(crate) footprint: Fp,
    /// Start position.
    pub(crate) start: [f64; 2],
    /// Goal position.
    pub(crate) goal: [f64; 2],
}

fn pair(p: [f64; 2]) -> String {
    format!("[{:?}, {:?}]", p[0], p[1])
}

impl RoomSpec {
    /// The room as scene JSON (`robot.subsystems` = `["mobile_base"]`).
    pub(crate) fn json(&self) -> String {
        let mut objs = String::new();
        for (i, o) in self.objects.iter().enumerate() {
            if i > 0 {
                objs.push_str(",\n    ");
            }
            let (label, pose, shape) = match o {
                Obj::Disc(x, y, r) => ("chair", [*x, *y, 0.0], format!("{{\"circle\": {r:?}}}")),
                Obj::Box(x, y, a, b, t) => ("table", [*x, *y, *t], format!("{{\"box\": [{a:?}, {b:?}]}}")),
                Obj::Polygon(x, y, t, pts) => {
                    let ring: Vec<String> = pts.iter().map(|p| pair(*p)).collect();
                    ("cabinet", [*x, *y, *t], format!("{{\"polygon\": [{}]}}", ring.join(", ")))
                }
            };
            write!(
                objs,
                "{{\"id\": \"{label}{i}\", \"label\": \"{label}\", \"pose\": [{:?}, {:?}, {:?}], \"shape\": {shape}}}",
                pose[0], pose[1], pose[2]
            )
            .unwrap();
        }
        let fp = match self.footprint {
            Fp::Disc(r) => format!("{{\"circle\": {r:?}}}"),
            Fp::Box(a, b) => format!("{{\"box\": [{a:?}, {b:?}]}}"),
        };
        let walls: Vec<String> = self
            .walls
            .iter()
            .map(|w| {
                format!("{{\"polygon\": [{}]}}", w.iter().map(|p| pair(*p)).collect::<Vec<_>>().join(", "))
            })
            .collect();
        let bounds = if self.bounded {
            format!("\n  \"bounds\": {{\"min\": [0.0, 0.0], \"max\": [{s:?}, {s:?}]}},", s = self.size)
        } else {
            String::new()
        };
        format!(
            r#"{{
  "name": "random-room",{bounds}
  "obstacles": [{walls}],
  "objects": [
    {objs}
  ],
  "robot": {{"pose": [{sx:?}, {sy:?}, 0.0], "footprint": {fp}, "subsystems": ["mobile_base"]}},
  "task": {{"goal": {{"position": {goal}}}}}
}}"#,
            walls = walls.join(", "),
            sx = self.start[0],
            sy = self.start[1],
            goal = pair(self.goal),
        )
    }

    /// The parsed scene (start and goal not checked: the tests skip colliding ones).
    pub(crate) fn scene(&self) -> Scene {
        let text = self.json();
        parse_scene_str(
            &text,
            false,
            Path::new("<random-room>"),
            &LoadOptions { subsystems: registry(), check_positions: false },
        )
        .unwrap_or_else(|e| panic!("{e}\n{text}"))
    }
}

/// A random object in `[0, size]^2`.
pub(crate) fn arb_obj(size: f64) -> impl Strategy<Value = Obj> {
    let pos = (0.0..size, 0.0..size);
    prop_oneof![
        3 => (pos.clone(), 0.1..0.6f64).prop_map(|((x, y), r)| Obj::Disc(x, y, r)),
        3 => (pos.clone(), 0.2..1.6f64, 0.2..1.0f64, -3.2..3.2f64)
            .prop_map(|((x, y), a, b, t)| Obj::Box(x, y, a, b, t)),
        1 => (pos, -3.2..3.2f64, 0.2..0.7f64, prop::collection::vec((0.0..0.8f64, 0.3..1.0f64), 3..9), any::<bool>())
            .prop_map(|((x, y), t, r, jit, convex)| {
                let n = jit.len();
                let pts = jit
                    .iter()
                    .enumerate()
                    .map(|(k, &(j, f))| {
                        let a = std::f64::consts::TAU * (k as f64 + j) / n as f64;
                        let rr = if convex { r } else { r * f };
                        [rr * a.cos(), rr * a.sin()]
                    })
                    .collect();
                Obj::Polygon(x, y, t, pts)
            }),
    ]
}

/// A wall across the room with one door: `(vertical, position, thickness,
/// door centre, door width)`, positions as fractions of the side.
pub(crate) type Partition = (bool, f64, f64, f64, f64);

/// The two rectangles (map-frame polygons) of a partition wall across `[0, size]^2`.
pub(crate) fn partition_polygons(
    size: f64,
    (vertical, at, thick, door, width): Partition,
) -> Vec<Vec<[f64; 2]>> {
    let (c, d) = (at * size, door * size);
    let (lo, hi) = ((d - 0.5 * width).max(0.0), (d + 0.5 * width).min(size));
    let mut out = Vec::new();
    // each piece reaches 0.1 m beyond the wall so no slit is left there
    for (a, b) in [(-0.1, lo), (hi, size + 0.1)] {
        if b - a > 0.05 {
            let (u0, u1, v0, v1) = (a, b, c - 0.5 * thick, c + 0.5 * thick);
            let ring = [[u0, v0], [u1, v0], [u1, v1], [u0, v1]];
            out.push(ring.iter().map(|&[u, v]| if vertical { [v, u] } else { [u, v] }).collect());
        }
    }
    out
}

/// A random room: side 4-10 m, 0-12 objects (discs, turned boxes, convex
/// and star-shaped polygons), mostly disc footprints of 0.15-0.3 m and a
/// few boxes; start and goal anywhere inside. Half of the rooms get one or
/// two walls (plain `obstacles` polygons) across them with a door from a
/// little narrower to a little wider than the robot, so that both connected
/// and separated free points, and tight passages, occur; a few rooms have
/// no bounds (virtual bounds around the obstacles).
pub(crate) fn arb_room() -> impl Strategy<Value = RoomSpec> {
    let fp = prop_oneof![
        4 => (0.15..0.3f64).prop_map(Fp::Disc),
        1 => (0.25..0.55f64, 0.25..0.45f64).prop_map(|(a, b)| Fp::Box(a, b)),
    ];
    (4.0..10.0f64, fp).prop_flat_map(|(size, footprint)| {
        let r = match footprint {
            Fp::Disc(r) => r,
            Fp::Box(a, b) => 0.5 * a.hypot(b),
        };
        let partition =
            (any::<bool>(), 0.25..0.75f64, 0.05..0.3f64, 0.1..0.9f64, (2.0 * r - 0.3)..(2.0 * r + 0.4));
        (
            prop::collection::vec(arb_obj(size), 0..=12),
            prop_oneof![Just(Vec::new()), prop::collection::vec(partition, 1..=2)],
            prop::bool::weighted(0.85),
            (0.05..0.95f64, 0.05..0.95f64),
            (0.05..0.95f64, 0.05..0.95f64),
        )
            .prop_map(move |(objects, partitions, bounded, s, g)| RoomSpec {
                size,
                objects,
                walls: partitions.into_iter().flat_map(|w| partition_polygons(size, w)).collect(),
                bounded,
                footprint,
                start: [s.0 * size, s.1 * size],
                goal: [g.0 * size, g.1 * size],
            })
    })
}

/// The first two of `candidates` (fractions of the extent) whose clearance
/// is at least `min_clearance`.
pub(crate) fn two_free_points(
    set: &ObstacleSet,
    candidates: &[(f64, f64)],
    min_clearance: f64,
) -> Option<(Point, Point)> {
    let e = set.extent();
    let mut it = candidates
        .iter()
        .map(|&(u, v)| Point::new(e.min.x + u * e.width(), e.min.y + v * e.height()))
        .filter(|p| set.clearance(p, min_clearance + 1.0) >= min_clearance);
    Some((it.next()?, it.next()?))
}

/// A flood fill of 0.05 m cells over the set's extent: a cell is free when
/// its centre has clearance at least `threshold`; cells are 8-connected.
pub(crate) struct FloodFill {
    origin: Point,
    cell: f64,
    nx: usize,
    ny: usize,
    free: Vec<bool>,
}

impl FloodFill {
    /// Cell side.
    pub(crate) const CELL: f64 = 0.05;

    /// Classifies every cell of the extent.
    pub(crate) fn new(set: &ObstacleSet, threshold: f64) -> Self {
        let e = set.extent();
        let cell = Self::CELL;
        let nx = (e.width() / cell).ceil() as usize;
        let ny = (e.height() / cell).ceil() as usize;
        let mut free = vec![false; nx * ny];
        for iy in 0..ny {
            for ix in 0..nx {
                let c = Point::new(e.min.x + (ix as f64 + 0.5) * cell, e.min.y + (iy as f64 + 0.5) * cell);
                free[iy * nx + ix] = set.clearance(&c, threshold + 0.01) >= threshold;
            }
        }
        Self { origin: e.min, cell, nx, ny, free }
    }

    fn cell_of(&self, p: &Point) -> Option<usize> {
        let ix = ((p.x - self.origin.x) / self.cell).floor();
        let iy = ((p.y - self.origin.y) / self.cell).floor();
        if ix < 0.0 || iy < 0.0 || ix >= self.nx as f64 || iy >= self.ny as f64 {
            return None;
        }
        Some(iy as usize * self.nx + ix as usize)
    }

    /// Whether the cells of `a` and `b` are free and 8-connected through free cells.
    pub(crate) fn connects(&self, a: &Point, b: &Point) -> bool {
        let (Some(ca), Some(cb)) = (self.cell_of(a), self.cell_of(b)) else {
            return false;
        };
        if !self.free[ca] || !self.free[cb] {
            return false;
        }
        let mut seen = vec![false; self.free.len()];
        let mut stack = vec![ca];
        seen[ca] = true;
        while let Some(c) = stack.pop() {
            if c == cb {
                return true;
            }
            let (x, y) = ((c % self.nx) as i64, (c / self.nx) as i64);
            for dy in -1..=1i64 {
                for dx in -1..=1i64 {
                    let (u, v) = (x + dx, y + dy);
                    if u < 0 || v < 0 || u >= self.nx as i64 || v >= self.ny as i64 {
                        continue;
                    }
                    let k = v as usize * self.nx + u as usize;
                    if self.free[k] && !seen[k] {
                        seen[k] = true;
                        stack.push(k);
                    }
                }
            }
        }
        false
    }
}

/// The scene with its objects and polygons replaced by an occupancy grid
/// of `res` cells (a cell is occupied when its square may touch an
/// obstacle or the room's wall), turned by `yaw` about the room's centre.
/// The bounds are dropped: the map's outside is the wall.
pub(crate) fn rasterised(scene: &Scene, res: f64, yaw: f64) -> Scene {
    let world = actgraph_scene::WorldGeometry::new(scene, &Default::default());
    let set = world.initial();
    let e = set.extent();
    let c = Point::new(0.5 * (e.min.x + e.max.x), 0.5 * (e.min.y + e.max.y));
    // a grid whose turned frame covers the extent
    let half = 0.5 * e.width().hypot(e.height()) + res;
    let n = (2.0 * half / res).ceil() as usize;
    let (s, co) = yaw.sin_cos();
    let origin = Pose2::new(c.x - (co * half - s * half), c.y - (s * half + co * half), yaw);
    let mut cells = Vec::with_capacity(n * n);
    let probe = OccupancyGrid::new(n, n, res, origin, vec![CellState::Free; n * n]).expect("grid");
    for iy in 0..n as i64 {
        for ix in 0..n as i64 {
            let centre = probe.cell_center(ix, iy);
            let occupied = set.clearance(&centre, res) < res * std::f64::consts::FRAC_1_SQRT_2 + 1e-9;
            cells.push(if occupied { CellState::Occupied } else { CellState::Free });
        }
    }
    let grid = OccupancyGrid::new(n, n, res, origin, cells).expect("grid");
    let mut out = scene.clone();
    out.objects.clear();
    out.obstacles.clear();
    out.bounds = None;
    out.occupancy = Some((PathBuf::from("<rasterised>"), Arc::new(grid)));
    out
}
