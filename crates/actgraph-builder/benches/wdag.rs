//! Build time of the world-state-dependent action graph (Algorithm 4):
//! a room of 10 x 8 m with three tables, three bottles on them, a chair
//! and a person (448 reachable world states), built with bounds of
//! 1 .. 448 world states, breadth first (`StateSearch::BreadthFirst`; the
//! goal-directed search has its own bench, `crates/actgraph/benches/world_states.rs`).
//! Tables in `docs/wdag.md`.

use actgraph_builder::{
    BuildInput, Method, MovementSettings, StateSearch, StateSettings, build_action_graph,
};
use actgraph_knowledge::{ActionRegistry, load_knowledge};
use actgraph_scene::{
    KnowledgeSource, LoadOptions, Scene, SubsystemRegistry, WorldGeometry, WorldGeometrySettings,
    parse_scene_str,
};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::Path;

use actgraph_plugin_manipulator as _;
use actgraph_plugin_mobile_base as _;
use actgraph_plugin_speaker as _;
use actgraph_plugin_wdag_actions as _;

fn knowledge_path() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/knowledge/wdag.json")
}

fn scene() -> Scene {
    let _ = (
        actgraph_plugin_mobile_base::CAPABILITIES,
        actgraph_plugin_speaker::CAPABILITIES,
        actgraph_plugin_manipulator::CAPABILITIES,
        actgraph_plugin_wdag_actions::NAMES,
    );
    let text = format!(
        r#"{{"name": "wdag-bench", "bounds": {{"min": [0.0, 0.0], "max": [10.0, 8.0]}},
            "objects": [
              {{"id": "table1", "label": "table", "pose": [2.0, 6.0, 0.0], "shape": {{"box": [1.2, 0.6]}}}},
              {{"id": "table2", "label": "table", "pose": [5.0, 6.0, 0.0], "shape": {{"box": [1.2, 0.6]}}}},
              {{"id": "table3", "label": "table", "pose": [8.0, 6.0, 0.0], "shape": {{"box": [1.2, 0.6]}}}},
              {{"id": "bottle1", "label": "bottle", "pose": [2.0, 5.75, 0.0], "shape": {{"circle": 0.04}}}},
              {{"id": "bottle2", "label": "bottle", "pose": [5.0, 5.75, 0.0], "shape": {{"circle": 0.04}}}},
              {{"id": "bottle3", "label": "bottle", "pose": [8.0, 5.75, 0.0], "shape": {{"circle": 0.04}}}},
              {{"id": "chair1", "label": "chair", "pose": [5.0, 3.0, 0.0], "shape": {{"circle": 0.25}}}},
              {{"id": "person1", "label": "person", "pose": [8.0, 2.5, 0.0], "shape": {{"circle": 0.25}}}}],
            "relations": [["bottle1", "on", "table1"], ["bottle2", "on", "table2"], ["bottle3", "on", "table3"]],
            "robot": {{"pose": [1.0, 1.0, 0.0], "footprint": {{"circle": 0.22}},
                       "subsystems": ["mobile_base", "speaker", "manipulator"]}},
            "knowledge": {:?},
            "task": {{"goal": {{"relations": [["bottle1", "on", "table3"]]}}}}}}"#,
        knowledge_path().display().to_string()
    );
    let reg = SubsystemRegistry::from_inventory().expect("subsystems");
    parse_scene_str(
        &text,
        false,
        Path::new("wdag-bench.json"),
        &LoadOptions { subsystems: &reg, check_positions: true },
    )
    .expect("scene loads")
}

fn bench(c: &mut Criterion) {
    let scene = scene();
    let knowledge =
        load_knowledge(&KnowledgeSource::File(knowledge_path()), &scene.source).expect("knowledge");
    let plugins = ActionRegistry::from_inventory().expect("plugins");
    let settings = MovementSettings::default();
    let mut group = c.benchmark_group("wdag_build");
    group.sample_size(20);
    for max in [1usize, 8, 16, 32, 64, 128, 256, 448] {
        let states =
            StateSettings { max_world_states: max, search: StateSearch::BreadthFirst, ..Default::default() };
        group.bench_with_input(BenchmarkId::new("world_states", max), &states, |b, states| {
            b.iter(|| {
                // the geometry is part of the build, as in the pipeline
                let world = WorldGeometry::new(&scene, &WorldGeometrySettings::default());
                let input = BuildInput {
                    scene: &scene,
                    world: &world,
                    knowledge: &knowledge,
                    plugins: &plugins,
                    capabilities: Vec::new(),
                    settings: &settings,
                    states,
                };
                black_box(build_action_graph(&input, Method::Full).expect("builds").info.world_states)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
