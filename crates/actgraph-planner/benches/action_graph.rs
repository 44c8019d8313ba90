//! Criterion benchmarks of the layered action graph (issue 3's target:
//! scenario 3.3, all six layers, built and planned in < 10 ms).
//!
//! * `astron/<scene>/build+plan`: `plan_scene` with `Method::Full` (what
//!   `actgraph plan` times as `build` + `plan`) for every ASTRON fixture.
//! * `astron/exp3-3.3/build` and `/plan`: the two halves of scenario 3.3.
//! * `astron/exp3-3.3/<method>`: scenario 3.3 with every other method.
//!
//! `cargo bench -p actgraph-planner --bench action_graph`.

use actgraph_builder::{Method, MovementSettings};
use actgraph_planner::{PlanSettings, build, plan_scene, plan_strategies};
use actgraph_scene::{LoadOptions, Scene, SubsystemRegistry, load_scene};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use actgraph_plugin_manipulation_actions as _;
use actgraph_plugin_manipulator as _;
use actgraph_plugin_mobile_base as _;
use actgraph_plugin_speaker as _;
use actgraph_plugin_speech_actions as _;

const SCENES: [&str; 6] = [
    "astron-env1-robot3",
    "astron-env1-robot4",
    "astron-exp3-3.1",
    "astron-exp3-3.2",
    "astron-exp3-3.3",
    "astron-exp3-3.4",
];

fn scene(stem: &str) -> Scene {
    // keep the plugin crates linked
    let _ = (
        actgraph_plugin_speech_actions::NAMES,
        actgraph_plugin_manipulation_actions::NAMES,
        actgraph_plugin_manipulator::CAPABILITIES,
        actgraph_plugin_mobile_base::CAPABILITIES,
        actgraph_plugin_speaker::CAPABILITIES,
    );
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../fixtures/scenes/{stem}.json"));
    let registry = SubsystemRegistry::from_inventory().expect("registry");
    load_scene(&path, &LoadOptions { subsystems: &registry, check_positions: true }).expect("fixture loads")
}

fn benches(c: &mut Criterion) {
    let (movement, planning) = (MovementSettings::default(), PlanSettings::default());
    let mut g = c.benchmark_group("astron");
    g.measurement_time(Duration::from_secs(3)).warm_up_time(Duration::from_millis(500)).sample_size(40);
    for stem in SCENES {
        let s = scene(stem);
        let name = stem.trim_start_matches("astron-");
        g.bench_function(format!("{name}/build+plan"), |b| {
            b.iter(|| black_box(plan_scene(&s, Method::Full, &movement, &planning).expect("plans")))
        });
    }
    let s = scene("astron-exp3-3.3");
    g.bench_function("exp3-3.3/build", |b| {
        b.iter(|| black_box(build(&s, Method::Full, &movement).expect("builds")))
    });
    let built = build(&s, Method::Full, &movement).expect("builds");
    let sets: Vec<_> = built.obstacles.iter().collect();
    g.bench_function("exp3-3.3/plan", |b| {
        b.iter(|| black_box(plan_strategies(&built.graph, &sets, &s.robot.footprint, &planning)))
    });
    for m in [Method::Geometric, Method::Association, Method::Namo, Method::PriorOnly] {
        g.bench_function(format!("exp3-3.3/{}", m.name()), |b| {
            b.iter(|| black_box(plan_scene(&s, m, &movement, &planning).expect("plans")))
        });
    }
    g.finish();
}

criterion_group!(action_graph, benches);
criterion_main!(action_graph);
