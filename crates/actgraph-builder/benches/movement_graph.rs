//! Criterion benchmarks of the movement-graph build (`--method geometric`).
//!
//! Each benchmark times `build_geometric` (what `actgraph graph` builds)
//! (the planner is a dev-dependency only; the library keeps the layer
//! rule). Its span is the one of the Python peer's `timing_ms.build`: from
//! the parsed scene (map decoded) to the finished graph, that is
//! `WorldGeometry::new` followed by `build_geometric`.
//!
//! Scenes: the fixtures (`default.json`, `narrow-door.yaml`, the real ROS
//! maps `small-house.json` and `turtlebot3-world.json`), the peer's ten
//! generated scaling rooms (`room-L5-n5` ... `room-L40-n320`, read from
//! `../shared/peers/python/scenes`) and the peer's two occupancy examples.
//! Peer scenes are skipped with a printed note when the folder is absent.
//! The throughput column is in boundary samples (Voronoi sites) per second,
//! which is what the growth check of `docs/performance.md` uses.
//!
//! `cargo bench -p actgraph-builder` (add a filter such as `-- L40` to run a few).

use actgraph_builder::MovementSettings;
use actgraph_scene::{LoadOptions, Scene, SubsystemRegistry, load_scene, parse_scene_str};
use criterion::{Criterion, SamplingMode, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Duration;

use actgraph_plugin_manipulator as _;
use actgraph_plugin_mobile_base as _;
use actgraph_plugin_speaker as _;

/// The workspace root (two folders above this crate).
fn workspace() -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    std::fs::canonicalize(&p).unwrap_or(p)
}

/// The Python peer's folder beside the project.
fn peer_dir() -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/peers/python");
    std::fs::canonicalize(&p).unwrap_or(p)
}

/// Loads a scene. A scene whose `knowledge` file cannot be found (the
/// peer's occupancy example names one it does not ship) is loaded without
/// its knowledge: the geometric build does not read it.
fn load(path: &Path, reg: &SubsystemRegistry) -> Option<Scene> {
    let opts = LoadOptions { subsystems: reg, check_positions: true };
    match load_scene(path, &opts) {
        Ok(s) => Some(s),
        Err(e) if e.field.starts_with("knowledge") && path.extension().is_some_and(|x| x == "json") => {
            let text = std::fs::read_to_string(path).ok()?;
            let mut v: serde_json::Value = serde_json::from_str(&text).ok()?;
            v.as_object_mut()?.remove("knowledge");
            eprintln!("note: {}: {}; benchmarked without its knowledge", path.display(), e.message);
            parse_scene_str(&v.to_string(), false, path, &opts)
                .map_err(|e| eprintln!("note: skipping {}: {e}", path.display()))
                .ok()
        }
        Err(e) => {
            eprintln!("note: skipping {}: {e}", path.display());
            None
        }
    }
}

/// The benchmarked scenes in order: (benchmark name, path).
fn scene_paths() -> Vec<(String, PathBuf)> {
    let mut out = Vec::new();
    let fixtures = workspace().join("fixtures/scenes");
    for f in ["default.json", "narrow-door.yaml", "small-house.json", "turtlebot3-world.json"] {
        let p = fixtures.join(f);
        out.push((Path::new(f).file_stem().unwrap().to_string_lossy().into_owned(), p));
    }
    let scenes = peer_dir().join("scenes");
    if scenes.is_dir() {
        let mut rooms: Vec<PathBuf> = std::fs::read_dir(&scenes)
            .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect())
            .unwrap_or_default();
        rooms.retain(|p| p.extension().is_some_and(|x| x == "json"));
        // by room size, then object count: room-L5-n5 ... room-L40-n320
        rooms.sort_by_key(|p| room_key(p));
        for p in rooms {
            out.push((p.file_stem().unwrap().to_string_lossy().into_owned(), p));
        }
    } else {
        eprintln!("note: {} is absent; the peer's scaling rooms are skipped", scenes.display());
    }
    let occ = peer_dir().join("examples/occupancy");
    if occ.is_dir() {
        let mut maps: Vec<PathBuf> = std::fs::read_dir(&occ)
            .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect())
            .unwrap_or_default();
        maps.retain(|p| p.extension().is_some_and(|x| x == "json"));
        maps.sort();
        for p in maps {
            out.push((p.file_stem().unwrap().to_string_lossy().into_owned(), p));
        }
    } else {
        eprintln!("note: {} is absent; the peer's occupancy examples are skipped", occ.display());
    }
    out
}

/// Sort key `(L, N)` of `room-L{L}-n{N}.json`; other names sort last.
fn room_key(p: &Path) -> (u32, u32, String) {
    let stem = p.file_stem().unwrap_or_default().to_string_lossy().into_owned();
    let num = |tag: &str| {
        stem.split('-')
            .find_map(|part| part.strip_prefix(tag).and_then(|n| n.parse().ok()))
            .unwrap_or(u32::MAX)
    };
    (num("L"), num("n"), stem.clone())
}

/// The movement graph of a scene, as `actgraph graph --method geometric` builds it.
struct Built {
    graph: actgraph_builder::ActionGraph,
}

fn build(scene: &Scene, settings: &MovementSettings) -> Built {
    let world = actgraph_scene::WorldGeometry::new(scene, &Default::default());
    Built { graph: actgraph_builder::build_geometric(scene, &world, settings) }
}

fn bench_build(c: &mut Criterion) {
    let _ = (
        actgraph_plugin_mobile_base::CAPABILITIES,
        actgraph_plugin_speaker::CAPABILITIES,
        actgraph_plugin_manipulator::CAPABILITIES,
    );
    let reg = SubsystemRegistry::from_inventory().expect("the subsystem plugins are linked");
    let settings = MovementSettings::default();
    let mut group = c.benchmark_group("build");
    group
        .sample_size(10)
        .sampling_mode(SamplingMode::Flat)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    for (name, path) in scene_paths() {
        let Some(scene) = load(&path, &reg) else { continue };
        let built = build(&scene, &settings);
        let g = &built.graph;
        let m = &g.layers[0].movement;
        eprintln!(
            "{name}: {} sites, {} nodes, {} edges (gvd {}, corner {}, shortcuts {})",
            m.gvd.sites,
            g.nodes.len(),
            g.edges.len(),
            m.gvd_nodes,
            m.corner_nodes,
            m.shortcut_edges
        );
        group.throughput(Throughput::Elements(m.gvd.sites as u64));
        group.bench_function(name.as_str(), |b| b.iter(|| build(black_box(&scene), &settings)));
    }
    group.finish();
}

criterion_group!(benches, bench_build);
criterion_main!(benches);
