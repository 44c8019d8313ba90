//! Criterion benchmarks of the layered action graph (issue 3's target:
//! scenario 3.3, all six layers, built and planned in < 10 ms).
//!
//! * `astron/<scene>/build+plan`: `Session::plan` with `Method::Full` (what
//!   `actgraph plan` times as `build` + `plan`) for every ASTRON fixture;
//!   the session has loaded the scene and its knowledge once.
//! * `astron/exp3-3.3/build` and `/plan`: the two halves of scenario 3.3.
//! * `astron/exp3-3.3/<method>`: scenario 3.3 with every other method.
//!
//! `cargo bench -p actgraph --bench action_graph`.

use actgraph::planner::plan_strategies;
use actgraph::{Method, Planner, Session};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

const SCENES: [&str; 6] = [
    "astron-env1-robot3",
    "astron-env1-robot4",
    "astron-exp3-3.1",
    "astron-exp3-3.2",
    "astron-exp3-3.3",
    "astron-exp3-3.4",
];

fn session<'p>(planner: &'p Planner, stem: &str) -> Session<'p> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../fixtures/scenes/{stem}.json"));
    planner.load(&path).expect("fixture loads")
}

fn benches(c: &mut Criterion) {
    let planner = Planner::builtin().expect("plugins");
    let mut g = c.benchmark_group("astron");
    g.measurement_time(Duration::from_secs(3)).warm_up_time(Duration::from_millis(500)).sample_size(40);
    for stem in SCENES {
        let s = session(&planner, stem);
        let name = stem.trim_start_matches("astron-");
        g.bench_function(format!("{name}/build+plan"), |b| {
            b.iter(|| black_box(s.plan(Method::Full).expect("plans")))
        });
    }
    let s = session(&planner, "astron-exp3-3.3");
    g.bench_function("exp3-3.3/build", |b| b.iter(|| black_box(s.build(Method::Full).expect("builds"))));
    let built = s.build(Method::Full).expect("builds");
    let sets: Vec<_> = built.obstacles.iter().collect();
    let footprint = &s.scene().robot.footprint;
    g.bench_function("exp3-3.3/plan", |b| {
        b.iter(|| black_box(plan_strategies(&built.graph, &sets, footprint, &planner.planning)))
    });
    for m in [Method::Geometric, Method::Association, Method::Namo, Method::PriorOnly] {
        g.bench_function(format!("exp3-3.3/{}", m.name()), |b| {
            b.iter(|| black_box(s.plan(m).expect("plans")))
        });
    }
    g.finish();
}

criterion_group!(action_graph, benches);
criterion_main!(action_graph);
