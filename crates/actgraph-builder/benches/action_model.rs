//! Build and plan with action models (issue 10): the Exp. 2 hand-over
//! fixtures (`fixtures/scenes/exp2-handover-{p4,p5}.json`), from the parsed
//! scene to the strategies, with each use of the model (Com. 1 `ignore`,
//! Com. 2 `best`, Pro. `candidates`). Target: < 20 ms. Numbers in
//! `docs/performance.md`, "Action models".

use actgraph_builder::{
    ActionModelSettings, BuildInput, Method, ModelUse, MovementSettings, StateSettings, build_action_graph,
};
use actgraph_knowledge::{ActionRegistry, load_knowledge};
use actgraph_planner::{PlanSettings, plan_strategies};
use actgraph_scene::{LoadOptions, SubsystemRegistry, WorldGeometry, WorldGeometrySettings, load_scene};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::Path;

use actgraph_plugin_manipulator as _;
use actgraph_plugin_mobile_base as _;
use actgraph_plugin_speaker as _;
use actgraph_plugin_wdag_actions as _;

fn bench(c: &mut Criterion) {
    let _ = (
        actgraph_plugin_mobile_base::CAPABILITIES,
        actgraph_plugin_speaker::CAPABILITIES,
        actgraph_plugin_manipulator::CAPABILITIES,
        actgraph_plugin_wdag_actions::NAMES,
    );
    let reg = SubsystemRegistry::from_inventory().expect("subsystems");
    let plugins = ActionRegistry::from_inventory().expect("plugins");
    let options = LoadOptions { subsystems: &reg, check_positions: true };
    let mut group = c.benchmark_group("action_model_build_plan");
    group.sample_size(20);
    for who in ["p4", "p5"] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join(format!("../../fixtures/scenes/exp2-handover-{who}.json"));
        let scene = load_scene(&path, &options).expect("scene loads");
        let source = scene.knowledge.clone().expect("knowledge");
        let knowledge = load_knowledge(&source, &scene.source).expect("knowledge loads");
        let states = StateSettings::default();
        for use_model in [ModelUse::Ignore, ModelUse::Best, ModelUse::Candidates] {
            let settings = MovementSettings {
                action_models: ActionModelSettings { use_model, ..Default::default() },
                ..Default::default()
            };
            let id = BenchmarkId::new(who, use_model.name());
            group.bench_with_input(id, &settings, |b, settings| {
                b.iter(|| {
                    let world = WorldGeometry::new(&scene, &WorldGeometrySettings::default());
                    let input = BuildInput {
                        scene: &scene,
                        world: &world,
                        knowledge: &knowledge,
                        plugins: &plugins,
                        capabilities: Vec::new(),
                        settings,
                        states: &states,
                    };
                    let built = build_action_graph(&input, Method::Full).expect("builds");
                    let sets: Vec<_> = built.obstacles.iter().collect();
                    let s = plan_strategies(
                        &built.graph,
                        &sets,
                        &scene.robot.footprint,
                        &PlanSettings::default(),
                    );
                    black_box(s.len())
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
