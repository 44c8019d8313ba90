//! Criterion benchmarks of planning and of the bare graph search.
//!
//! * `plan/*`: `plan_strategies` (any-angle search, shortening, the steps)
//!   on a graph built beforehand with `actgraph_planner::build`
//!   (`Method::Geometric`): the default 6 m room (target < 0.5 ms), the same
//!   with the graph-only search (`any_angle: false`), and the peer's ten
//!   generated rooms (`../shared/peers/python/scenes`, skipped with a note
//!   when the folder is absent).
//! * `grid100/*`: a 100 x 100 grid graph with diagonals (10 000 nodes,
//!   39 402 undirected edges, built in code as an `ActionGraph`):
//!   `SearchGraph::dijkstra` from a corner (every node settled) and
//!   `dijkstra_into` (the same into a kept `SearchScratch`); the goal query
//!   `shortest_path` (A*, stops at the goal; issue 3's target < 0.2 ms) to
//!   the far corner with a kept scratch and with a new one each time, to a
//!   point off the diagonal, and over 64 fixed random pairs (one pair per
//!   iteration, in turn); `petgraph::algo::dijkstra` to the far corner and
//!   `petgraph::algo::astar` with the Euclidean heuristic; the CSR
//!   conversion `SearchGraph::new`.
//! * `layers10k/*`: an action-graph-like graph of 10 000 nodes: 2 500 random
//!   points in a 10 x 10 m room, Delaunay edges (cost = length) minus those
//!   through 15 round obstacles or across a wall at x = 5 m, copied into 4
//!   layers; the wall has one door that is always open and three gaps, each
//!   closed by an object that the action of layer k (zero-length jumps from
//!   4 positions in front of gap k into layer k + 1, cost 2) removes, plus
//!   self-loop actions in place. Full `dijkstra` from the start, the goal
//!   query to the last layer's goal, `shortest_paths_to` every layer's goal
//!   (what one search per plan needs), the same as one goal query per goal,
//!   and 64 fixed random pairs.
//!
//! Every query's cost is checked against the full Dijkstra before anything
//! is timed.
//!
//! `cargo bench -p actgraph-planner` (add a filter such as `-- grid100`).

use actgraph_builder::{ActionGraph, Edge, EdgeKind, MovementSettings, NodeKind};
use actgraph_geometry::Point;
use actgraph_planner::search::SearchScratch;
use actgraph_planner::{PlanSettings, SearchGraph, plan_strategies};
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

/// The movement graph of a scene with its geometry.
struct Built {
    world: actgraph_scene::WorldGeometry,
    graph: actgraph_builder::ActionGraph,
}

fn built(scene: &Scene) -> Built {
    let world = actgraph_scene::WorldGeometry::new(scene, &Default::default());
    let graph = actgraph_builder::build_geometric(scene, &world, &MovementSettings::default());
    Built { world, graph }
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
/// (start = node 0, goal = the far corner); edge cost = length.
fn grid_action_graph() -> ActionGraph {
    let mut g = ActionGraph::default();
    for j in 0..GRID {
        for i in 0..GRID {
            g.add_node(Point::new(i as f64 * STEP, j as f64 * STEP), 0, NodeKind::Gvd);
        }
    }
    for j in 0..GRID {
        for i in 0..GRID {
            let c = |i, j| cell(i, j) as u32;
            if i + 1 < GRID {
                g.add_link(c(i, j), c(i + 1, j));
            }
            if j + 1 < GRID {
                g.add_link(c(i, j), c(i, j + 1));
            }
            if i + 1 < GRID && j + 1 < GRID {
                g.add_link(c(i, j), c(i + 1, j + 1));
                g.add_link(c(i + 1, j), c(i, j + 1));
            }
        }
    }
    g.start = 0;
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

/// SplitMix64: fixed, seeded numbers for the generated graphs and pairs.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`.
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// Distance from `p` to the segment `a`-`b`.
fn segment_distance(p: Point, a: Point, b: Point) -> f64 {
    let ab = b - a;
    let t = ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
    (p - (a + ab * t)).norm()
}

/// Points per layer of the layered graph.
const LAYER_POINTS: usize = 2500;
/// Layers of the layered graph.
const LAYERS: usize = 4;
/// Centres (y at x = 5 m) of the wall gaps that objects 0, 1, 2 close.
const GAPS: [f64; 3] = [5.0, 7.0, 9.0];

/// The action-graph-like layered graph (see the file's documentation) and
/// the goal node of each layer.
fn layered_action_graph() -> (ActionGraph, Vec<u32>) {
    let mut rng = Rng(0x5eed_0003);
    let size = 10.0;
    let mut pts: Vec<Point> =
        (0..LAYER_POINTS - 2).map(|_| Point::new(rng.unit() * size, rng.unit() * size)).collect();
    let (start_pos, goal_pos) = (Point::new(0.3, 9.7), Point::new(9.7, 9.7));
    pts.push(start_pos);
    pts.push(goal_pos);
    let discs: Vec<(Point, f64)> = (0..15)
        .map(|_| (Point::new(0.5 + rng.unit() * 9.0, 0.5 + rng.unit() * 9.0), 0.2 + rng.unit() * 0.3))
        .filter(|(c, r)| (c - start_pos).norm() > r + 0.5 && (c - goal_pos).norm() > r + 0.5)
        .collect();
    let tri = actgraph_geometry::delaunay::triangulate(&pts);
    let mut g = ActionGraph::default();
    for layer in 0..LAYERS as u32 {
        for p in &pts {
            g.add_node(*p, layer, NodeKind::Gvd);
        }
    }
    for layer in 0..LAYERS {
        let base = (layer * LAYER_POINTS) as u32;
        for &[i, j] in &tri.edges {
            let (a, b) = (pts[i as usize], pts[j as usize]);
            if discs.iter().any(|(c, r)| segment_distance(*c, a, b) < *r) {
                continue;
            }
            if (a.x < 5.0) != (b.x < 5.0) {
                // crosses the wall: only through the door or a gap whose object is gone
                let y = a.y + (b.y - a.y) * (5.0 - a.x) / (b.x - a.x);
                let door = (0.3..1.1).contains(&y);
                let gap = GAPS.iter().take(layer).any(|&c| (y - c).abs() < 0.4);
                if !door && !gap {
                    continue;
                }
            }
            g.add_link(base + i, base + j);
        }
        // actions: remove the object of gap `layer` from 4 positions in front of it
        if let Some(&gap_y) = GAPS.get(layer) {
            let front = Point::new(4.6, gap_y);
            let mut near: Vec<u32> = (0..LAYER_POINTS as u32).collect();
            near.sort_by(|&p, &q| {
                (pts[p as usize] - front).norm().total_cmp(&(pts[q as usize] - front).norm())
            });
            for &p in &near[..4] {
                g.edges.push(Edge {
                    from: base + p,
                    to: base + LAYER_POINTS as u32 + p,
                    cost: 2.0,
                    kind: EdgeKind::Action,
                    action: "remove_object".into(),
                    target: Some(format!("object{layer}")),
                    undirected: false,
                    reliability: None,
                    objects: None,
                });
            }
        }
        // actions in place (say something): self-loops
        for _ in 0..8 {
            let p = base + rng.below(LAYER_POINTS) as u32;
            g.edges.push(Edge {
                from: p,
                to: p,
                cost: 1.0,
                kind: EdgeKind::Action,
                action: "speech".into(),
                target: Some("person1".into()),
                undirected: false,
                reliability: None,
                objects: None,
            });
        }
    }
    g.start = (LAYER_POINTS - 2) as u32;
    let goals = (0..LAYERS).map(|l| (l * LAYER_POINTS + LAYER_POINTS - 1) as u32).collect();
    (g, goals)
}

/// 64 fixed random (source, goal) pairs: sources in layer 0 (`per_layer`
/// nodes), goals anywhere in the graph.
fn random_pairs(n: usize, per_layer: usize, seed: u64) -> Vec<(u32, u32)> {
    let mut rng = Rng(seed);
    (0..64).map(|_| (rng.below(per_layer) as u32, rng.below(n) as u32)).collect()
}

/// Checks every timed query against the full Dijkstra (before timing) and
/// returns the mean number of nodes the random pairs' queries expand.
fn check_queries(sg: &SearchGraph, queries: &[(u32, u32)]) -> f64 {
    let mut scratch = SearchScratch::new();
    let mut expanded = 0;
    for &(s, t) in queries {
        let full = sg.dijkstra(s).cost(t);
        let fast = sg.shortest_path(s, t, &mut scratch).unwrap_or(f64::INFINITY);
        assert!(
            full == fast || (full - fast).abs() <= 1e-9 * full,
            "goal query {s} -> {t}: {fast} against the full Dijkstra's {full}"
        );
        expanded += scratch.expanded();
    }
    expanded as f64 / queries.len() as f64
}

fn bench_grid(c: &mut Criterion) {
    let g = grid_action_graph();
    let sg = SearchGraph::new(&g);
    let pg = grid_petgraph(&g);
    let (start, goal) = (0u32, cell(GRID - 1, GRID - 1) as u32);
    let off_diagonal = cell(GRID - 1, GRID / 2) as u32;
    let goal_ix = NodeIndex::new(goal as usize);
    let goal_pos = g.nodes[goal as usize].position;
    // the searches agree on the far corner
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
    let pairs = random_pairs(g.nodes.len(), g.nodes.len(), 0x9a1d);
    let mean = check_queries(&sg, &pairs);
    let mut scratch = SearchScratch::new();
    let mut expanded = |t: u32| {
        check_queries(&sg, &[(start, t)]);
        sg.shortest_path(start, t, &mut scratch);
        scratch.expanded()
    };
    eprintln!(
        "grid100: {} nodes, {} undirected edges, far-corner cost {ours:.4} m, heuristic weight {}; \
         nodes expanded by the goal query: far corner {}, off the diagonal {}, random pairs {mean:.0} on average",
        g.nodes.len(),
        g.edges.len(),
        sg.heuristic_weight(),
        expanded(goal),
        expanded(off_diagonal),
    );

    let mut group = c.benchmark_group("grid100");
    group.sample_size(20).warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(2));
    group.bench_function("searchgraph_dijkstra", |b| b.iter(|| sg.dijkstra(black_box(start))));
    let mut scratch = SearchScratch::new();
    group.bench_function("dijkstra_into", |b| b.iter(|| sg.dijkstra_into(black_box(start), &mut scratch)));
    group.bench_function("shortest_path", |b| {
        b.iter(|| sg.shortest_path(black_box(start), black_box(goal), &mut scratch))
    });
    group.bench_function("shortest_path_new_scratch", |b| {
        b.iter(|| sg.shortest_path(black_box(start), black_box(goal), &mut SearchScratch::new()))
    });
    group.bench_function("shortest_path_off_diagonal", |b| {
        b.iter(|| sg.shortest_path(black_box(start), black_box(off_diagonal), &mut scratch))
    });
    bench_random_pairs(&mut group, &sg, &pairs, &mut scratch);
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

/// `shortest_path_random64`: one goal query per iteration, over `pairs` in turn.
fn bench_random_pairs(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    sg: &SearchGraph,
    pairs: &[(u32, u32)],
    scratch: &mut SearchScratch,
) {
    let mut k = 0;
    group.bench_function("shortest_path_random64", |b| {
        b.iter(|| {
            k = (k + 1) % pairs.len();
            let (s, t) = pairs[k];
            sg.shortest_path(black_box(s), black_box(t), scratch)
        })
    });
}

fn bench_layers(c: &mut Criterion) {
    let (g, goals) = layered_action_graph();
    let sg = SearchGraph::new(&g);
    let start = g.start;
    let last = *goals.last().expect("four layers");
    let full = sg.dijkstra(start);
    let costs: Vec<f64> = goals.iter().map(|&t| full.cost(t)).collect();
    assert!(costs.iter().all(|c| c.is_finite()), "every layer's goal is reachable: {costs:?}");
    let mut scratch = SearchScratch::new();
    assert_eq!(sg.shortest_paths_to(start, &goals, &mut scratch), goals.len());
    for (&t, &c) in goals.iter().zip(&costs) {
        assert_eq!(scratch.cost(t), Some(c), "multi-goal query, goal {t}");
    }
    let all_goals = scratch.expanded();
    let per_goal: Vec<usize> = goals
        .iter()
        .map(|&t| {
            sg.shortest_path(start, t, &mut scratch);
            scratch.expanded()
        })
        .collect();
    let pairs = random_pairs(g.nodes.len(), LAYER_POINTS, 0x1a7e);
    let mean = check_queries(&sg, &pairs);
    check_queries(&sg, &[(start, last)]);
    sg.shortest_path(start, last, &mut scratch);
    let actions = scratch
        .edges_to(&g, last)
        .expect("the last goal is reachable")
        .iter()
        .filter(|(e, _, _)| g.edges[*e as usize].kind == EdgeKind::Action)
        .count();
    eprintln!(
        "layers10k: {} nodes, {} edges, heuristic weight {}; goal costs per layer {costs:.3?}; \
         nodes expanded: goal query {} ({actions} actions on its path), every layer's goal {all_goals} \
         (one query per goal: {per_goal:?}), random pairs {mean:.0} on average",
        g.nodes.len(),
        g.edges.len(),
        sg.heuristic_weight(),
        scratch.expanded(),
    );

    let mut group = c.benchmark_group("layers10k");
    group.sample_size(20).warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(2));
    group.bench_function("searchgraph_dijkstra", |b| b.iter(|| sg.dijkstra(black_box(start))));
    group.bench_function("dijkstra_into", |b| b.iter(|| sg.dijkstra_into(black_box(start), &mut scratch)));
    group.bench_function("shortest_path", |b| {
        b.iter(|| sg.shortest_path(black_box(start), black_box(last), &mut scratch))
    });
    group.bench_function("shortest_paths_to_every_goal", |b| {
        b.iter(|| sg.shortest_paths_to(black_box(start), black_box(&goals), &mut scratch))
    });
    group.bench_function("one_query_per_goal", |b| {
        b.iter(|| {
            goals
                .iter()
                .map(|&t| sg.shortest_path(black_box(start), t, &mut scratch).unwrap_or(0.0))
                .sum::<f64>()
        })
    });
    bench_random_pairs(&mut group, &sg, &pairs, &mut scratch);
    group.finish();
}

criterion_group!(benches, bench_grid, bench_layers, bench_plan);
criterion_main!(benches);
