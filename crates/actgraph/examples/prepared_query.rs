//! Queries on a prepared real ROS map, for instruction counts: `valgrind
//! --tool=callgrind` of this binary shows where a prepared query's time
//! goes (`docs/performance.md`).
//!
//! `cargo run --release -p actgraph --example prepared_query -- MAP [QUERIES] [person]`:
//! `MAP` a name of `xtask/grid-astar/queries.json` (`aws_small_house`),
//! `QUERIES` how many of the bench's 32 start/goal pairs (movement-graph
//! nodes picked by a fixed LCG, as `benches/prepared.rs`) to plan after
//! preparing (default 32), or `side-by-side:N` for the map's own queries of
//! that file (those of `cargo xtask peer --grid-astar`), each N times; with `person`, each query also adds a 0.25 m
//! person on the middle of that query's longest movement step (the graph
//! patched locally). It prints the path lengths' sum, so a change meant to
//! keep the plans can be checked at a glance, and the mean time per query
//! of the fastest of five rounds over them. The query phase is the
//! function `queries` (`#[inline(never)]`), the preparation `prepare`.

use actgraph::geometry::Shape;
use actgraph::scene::{LoadOptions, parse_scene_str};
use actgraph::{Change, Planner, Point, Pose2, PreparedMap};
use std::path::{Path, PathBuf};

fn workspace() -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    std::fs::canonicalize(&p).unwrap_or(p)
}

#[inline(never)]
fn prepare(planner: &Planner, name: &str) -> PreparedMap {
    let root = workspace();
    let text = std::fs::read_to_string(root.join("xtask/grid-astar/queries.json")).expect("the query file");
    let file: serde_json::Value = serde_json::from_str(&text).expect("the query file parses");
    let maps = file["maps"].as_array().expect("maps");
    let m = maps.iter().find(|m| m["name"] == name).unwrap_or_else(|| panic!("no map {name}"));
    let map = root.join(m["map"].as_str().expect("map"));
    let scene = serde_json::json!({
        "name": name, "occupancy": map, "objects": [],
        "robot": {"name": "disc", "pose": [0, 0, 0], "footprint": {"circle": m["radius"]},
                  "subsystems": ["mobile_base"]},
        "task": {"goal": {"position": [0, 0]}},
    });
    let options = LoadOptions { subsystems: &planner.plugins().subsystems, check_positions: false };
    let scene = parse_scene_str(&scene.to_string(), false, &map, &options).expect("the map loads");
    planner.prepare(&scene).expect("prepares")
}

/// The bench's start/goal pairs (`benches/prepared.rs`).
fn pairs(p: &PreparedMap, n: usize) -> Vec<(Pose2, Point)> {
    let pts = &p.movement_graph().points;
    let mut x: u64 = 0x2545_f491_4f6c_dd1d;
    let mut next = || {
        x = x.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        pts[(x >> 33) as usize % pts.len()]
    };
    let mut out = Vec::new();
    while out.len() < n {
        let (a, b) = (next(), next());
        if (a - b).norm() > 2.0 {
            out.push((Pose2::new(a.x, a.y, 0.0), b));
        }
    }
    out
}

/// The person of a query: on the middle of its plan's longest movement step.
fn person(p: &PreparedMap, s: Pose2, t: Point) -> Option<Change> {
    let planned = p.plan(s, t, &[]).ok()?;
    let step = planned.strategies[0]
        .steps
        .iter()
        .filter(|s| s.from.is_some())
        .max_by(|a, b| a.cost.total_cmp(&b.cost))?;
    let (a, b) = (step.from?, step.to?);
    let mid = Pose2::new(0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.0);
    Some(Change::Add { id: "visitor".into(), label: "person".into(), pose: mid, shape: Shape::Circle(0.25) })
}

#[inline(never)]
fn queries(p: &PreparedMap, qs: &[(Pose2, Point, Vec<Change>)]) -> (f64, usize) {
    let (mut total, mut found) = (0.0, 0);
    for (s, t, changes) in qs {
        if let Ok(planned) = p.plan(*s, *t, changes)
            && let Some(c) = planned.strategies[0].cost
        {
            total += c;
            found += 1;
        }
    }
    (total, found)
}

/// The map's own start/goal pairs of `xtask/grid-astar/queries.json` (the
/// side by side's), each `n` times.
fn side_by_side_pairs(name: &str, n: usize) -> Vec<(Pose2, Point)> {
    let text =
        std::fs::read_to_string(workspace().join("xtask/grid-astar/queries.json")).expect("the query file");
    let file: serde_json::Value = serde_json::from_str(&text).expect("the query file parses");
    let maps = file["maps"].as_array().expect("maps");
    let m = maps.iter().find(|m| m["name"] == name).unwrap_or_else(|| panic!("no map {name}"));
    let xy = |v: &serde_json::Value| (v[0].as_f64().expect("x"), v[1].as_f64().expect("y"));
    let mut out = Vec::new();
    for q in m["queries"].as_array().expect("queries") {
        let ((sx, sy), (gx, gy)) = (xy(&q["start"]), xy(&q["goal"]));
        out.extend(std::iter::repeat_n((Pose2::new(sx, sy, 0.0), Point::new(gx, gy)), n));
    }
    out
}

fn main() {
    let mut args = std::env::args().skip(1);
    let name = args.next().expect("usage: prepared_query MAP [QUERIES | side-by-side:N] [person]");
    let count = args.next().unwrap_or_else(|| "32".into());
    let with_person = args.next().is_some_and(|a| a == "person");
    let planner = Planner::builtin().expect("plugins");
    let p = prepare(&planner, &name);
    let chosen = match count.strip_prefix("side-by-side:") {
        Some(n) => side_by_side_pairs(&name, n.parse().expect("side-by-side:N takes a number")),
        None => pairs(&p, count.parse().expect("QUERIES is a number")),
    };
    let qs: Vec<(Pose2, Point, Vec<Change>)> = chosen
        .into_iter()
        .map(|(s, t)| {
            let changes = if with_person { person(&p, s, t).into_iter().collect() } else { Vec::new() };
            (s, t, changes)
        })
        .collect();
    // the fastest of five rounds over the queries, for a quick time
    let mut fastest = std::time::Duration::MAX;
    let (mut total, mut found) = (0.0, 0);
    for _ in 0..5 {
        let t0 = std::time::Instant::now();
        (total, found) = queries(&p, &qs);
        fastest = fastest.min(t0.elapsed());
    }
    let mg = p.movement_graph();
    println!(
        "{name}: {} nodes {} edges; {found} of {} queries planned, lengths sum {total:.6} m; \
         {:.1} µs per query (fastest of 5 rounds)",
        mg.points.len(),
        mg.edges.len(),
        qs.len(),
        fastest.as_secs_f64() * 1e6 / qs.len().max(1) as f64
    );
}
