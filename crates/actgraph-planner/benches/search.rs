//! Criterion benchmarks of planning and of the bare graph search.
//!
//! * `plan/*`: `plan_strategies` (any-angle search, shortening, the steps)
//!   on a graph built beforehand with `actgraph_planner::build`
//!   (`Method::Geometric`): the default 6 m room (target < 0.5 ms), the same
//!   with the graph-only search (`any_angle: false`), and the peer's ten
//!   generated rooms (`../shared/peers/python/scenes`, skipped with a note
//!   when the folder is absent).
//! * `grid100/*`: one search from a corner of a 100 x 100 grid graph with
//!   diagonals (10 000 nodes, 39 402 undirected edges, built in code as an
//!   `ActionGraph`): `SearchGraph::dijkstra` (every node settled; target
//!   < 0.2 ms), `petgraph::algo::dijkstra` to the far corner and
//!   `petgraph::algo::astar` with the Euclidean heuristic on the same graph,
//!   and the CSR conversion `SearchGraph::new`.
//!
//! `cargo bench -p actgraph-planner` (add a filter such as `-- grid100`).

use actgraph_builder::{ActionGraph, Edge, EdgeKind, Layer, Method, MovementSettings, NodeKind};
use actgraph_geometry::Point;
use actgraph_planner::{Built, PlanSettings, SearchGraph, build, plan_strategies};
use actgraph_scene::{LoadOptions, Scene, SubsystemRegistry, load_scene};
use criterion::{Criterion, criterion_group, criterion_main};
use petgraph::graph::{NodeIndex, UnGraph};
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Duration;

use actgraph_plugin_manipulator as _;
use actgraph_plugin_mobile_base as _;
use actgraph_plugin_speaker as _;

/// Side of the grid graph.
const GRID: usize = 100;
/// Spacing of the grid graph, metres.
const STEP: f64 = 0.1;

fn workspace() -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    std::fs::canonicalize(&p).unwrap_or(p)
}

fn peer_scenes() -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/peers/python/scenes");
    std::fs::canonicalize(&p).unwrap_or(p)
}

fn load(path: &Path, reg: &SubsystemRegistry) -> Option<Scene> {
    load_scene(path, &LoadOptions { subsystems: reg, check_positions: true })
        .map_err(|e| eprintln!("note: skipping {}: {e}", path.display()))
        .ok()
}

/// The peer's rooms sorted by (L, N).
fn rooms() -> Vec<PathBuf> {
    let dir = peer_scenes();
    if !dir.is_dir() {
        eprintln!("note: {} is absent; the peer's scaling rooms are skipped", dir.display());
        return Vec::new();
    }
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    v.retain(|p| p.extension().is_some_and(|x| x == "json"));
    let key = |p: &PathBuf| {
        let stem = p.file_stem().unwrap_or_default().to_string_lossy().into_owned();
        let num = |tag: &str| {
            stem.split('-')
                .find_map(|part| part.strip_prefix(tag).and_then(|n| n.parse::<u32>().ok()))
                .unwrap_or(u32::MAX)
        };
        (num("L"), num("n"), stem.clone())
    };
    v.sort_by_key(key);
    v
}

fn stem(p: &Path) -> String {
    p.file_stem().unwrap_or_default().to_string_lossy().into_owned()
}

fn built(scene: &Scene) -> Built {
    build(scene, Method::Geometric, &MovementSettings::default()).expect("geometric builds every scene")
}

fn bench_plan(c: &mut Criterion) {
    let _ = (
        actgraph_plugin_mobile_base::CAPABILITIES,
        actgraph_plugin_speaker::CAPABILITIES,
        actgraph_plugin_manipulator::CAPABILITIES,
    );
    let reg = SubsystemRegistry::from_inventory().expect("the subsystem plugins are linked");
    let mut group = c.benchmark_group("plan");
    group.sample_size(20).warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(2));
    let default = workspace().join("fixtures/scenes/default.json");
    let mut scenes: Vec<(String, PathBuf)> = vec![("default".into(), default)];
    scenes.extend(rooms().into_iter().map(|p| (stem(&p), p)));
    for (i, (name, path)) in scenes.iter().enumerate() {
        let Some(scene) = load(path, &reg) else { continue };
        let b = built(&scene);
        let sets = [b.world.initial()];
        let fp = &scene.robot.footprint;
        let settings = PlanSettings::default();
        let s = plan_strategies(&b.graph, &sets, fp, &settings);
        eprintln!(
            "{name}: {} nodes, {} edges, cost {:?}",
            b.graph.nodes.len(),
            b.graph.edges.len(),
            s.first().and_then(|s| s.cost)
        );
        group.bench_function(name.as_str(), |bch| {
            bch.iter(|| plan_strategies(black_box(&b.graph), &sets, fp, &settings))
        });
        if i == 0 {
            let graph_only = PlanSettings { any_angle: false, ..PlanSettings::default() };
            group.bench_function(format!("{name}-graph-only"), |bch| {
                bch.iter(|| plan_strategies(black_box(&b.graph), &sets, fp, &graph_only))
            });
        }
    }
    group.finish();
}

/// Node index of grid cell `(i, j)`.
fn cell(i: usize, j: usize) -> usize {
    j * GRID + i
}

/// The 100 x 100 grid with diagonals as a one-layer `ActionGraph`
/// (start = node 0, goal = the far corner).
fn grid_action_graph() -> ActionGraph {
    let mut g = ActionGraph::default();
    for j in 0..GRID {
        for i in 0..GRID {
            g.add_node(Point::new(i as f64 * STEP, j as f64 * STEP), 0, NodeKind::Gvd);
        }
    }
    let edge = |g: &mut ActionGraph, a: usize, b: usize| {
        let cost = (g.nodes[b].position - g.nodes[a].position).norm();
        g.edges.push(Edge {
            from: a as u32,
            to: b as u32,
            cost,
            kind: EdgeKind::Gvd,
            action: "movement".into(),
            target: None,
            undirected: true,
        });
    };
    for j in 0..GRID {
        for i in 0..GRID {
            if i + 1 < GRID {
                edge(&mut g, cell(i, j), cell(i + 1, j));
            }
            if j + 1 < GRID {
                edge(&mut g, cell(i, j), cell(i, j + 1));
            }
            if i + 1 < GRID && j + 1 < GRID {
                edge(&mut g, cell(i, j), cell(i + 1, j + 1));
                edge(&mut g, cell(i + 1, j), cell(i, j + 1));
            }
        }
    }
    g.start = 0;
    g.layers.push(Layer {
        index: 0,
        removed: Vec::new(),
        goal: Some(cell(GRID - 1, GRID - 1) as u32),
        movement: Default::default(),
    });
    g
}

/// The same graph as a petgraph `UnGraph` (node weight = position).
fn grid_petgraph(g: &ActionGraph) -> UnGraph<Point, f64> {
    let mut pg = UnGraph::with_capacity(g.nodes.len(), g.edges.len());
    for n in &g.nodes {
        pg.add_node(n.position);
    }
    for e in &g.edges {
        pg.add_edge(NodeIndex::new(e.from as usize), NodeIndex::new(e.to as usize), e.cost);
    }
    pg
}

fn bench_grid(c: &mut Criterion) {
    let g = grid_action_graph();
    let sg = SearchGraph::new(&g);
    let pg = grid_petgraph(&g);
    let (start, goal) = (0u32, cell(GRID - 1, GRID - 1) as u32);
    let goal_ix = NodeIndex::new(goal as usize);
    let goal_pos = g.nodes[goal as usize].position;
    // the three searches agree on the far corner
    let ours = sg.dijkstra(start).cost(goal);
    let theirs = petgraph::algo::dijkstra(&pg, NodeIndex::new(0), Some(goal_ix), |e| *e.weight())[&goal_ix];
    let (astar, _) = petgraph::algo::astar(
        &pg,
        NodeIndex::new(0),
        |n| n == goal_ix,
        |e| *e.weight(),
        |n| (pg[n] - goal_pos).norm(),
    )
    .expect("the grid is connected");
    assert!((ours - theirs).abs() < 1e-9 && (ours - astar).abs() < 1e-9, "{ours} {theirs} {astar}");
    eprintln!(
        "grid100: {} nodes, {} undirected edges, far-corner cost {ours:.4} m",
        g.nodes.len(),
        g.edges.len()
    );

    let mut group = c.benchmark_group("grid100");
    group.sample_size(20).warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(2));
    group.bench_function("searchgraph_dijkstra", |b| b.iter(|| sg.dijkstra(black_box(start))));
    group.bench_function("petgraph_dijkstra", |b| {
        b.iter(|| petgraph::algo::dijkstra(&pg, black_box(NodeIndex::new(0)), Some(goal_ix), |e| *e.weight()))
    });
    group.bench_function("petgraph_astar", |b| {
        b.iter(|| {
            petgraph::algo::astar(
                &pg,
                black_box(NodeIndex::new(0)),
                |n| n == goal_ix,
                |e| *e.weight(),
                |n| (pg[n] - goal_pos).norm(),
            )
        })
    });
    group.bench_function("searchgraph_new", |b| b.iter(|| SearchGraph::new(black_box(&g))));
    group.finish();
}

criterion_group!(benches, bench_grid, bench_plan);
criterion_main!(benches);
