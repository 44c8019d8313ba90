//! Criterion benchmarks of the goal-directed world-state search (issue 15's
//! targets: four items < 20 ms, ten items over three surfaces < 500 ms with
//! 2n actions), each `Session::plan` with `Method::Full`, scene and
//! knowledge loaded once:
//!
//! * `household/set-table-4`: four items from the counter to the table
//!   (the set-table fixture without `fork1`), optimal (weight 1);
//! * `household/set-table-5`: the fixture's five items, weight 1;
//! * `household/clear-table-10`: ten items into two bins, weight 1.5;
//! * `household/blocked-door`, `household/hands-full`: weight 1;
//! * `wdag/c-push-chair/goal-directed` and `/breadth-first`: the Chapter 3
//!   fixture both ways;
//! * `house/snacks-on-table` (target < 100 ms), `house/bread-from-pantry`,
//!   `house/breakfast`, `house/locked-door-way-round`: the generated
//!   pyrobosim house (`fixtures/generate/house.py`), weight 1.
//!
//! `cargo bench -p actgraph --bench world_states`.

use actgraph::builder::StateSearch;
use actgraph::{Method, Planner};
use actgraph_scene::{LoadOptions, parse_scene_str};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Duration;

fn fixture(stem: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../fixtures/scenes/{stem}.json"))
}

fn planner(search: StateSearch, weight: f64) -> Planner {
    let mut p = Planner::builtin().expect("plugins");
    p.states.search = search;
    p.states.weight = weight;
    p
}

/// The set-table fixture without `fork1`: four items.
fn four_items(p: &Planner) -> actgraph::Scene {
    let path = fixture("household-set-table");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).expect("fixture")).expect("json");
    v["objects"].as_array_mut().expect("objects").retain(|o| o["id"] != "fork1");
    v["relations"].as_array_mut().expect("relations").retain(|r| r[0] != "fork1");
    v["task"]["goal"]["relations"].as_array_mut().expect("goal").retain(|r| r[0] != "fork1");
    let opts = LoadOptions { subsystems: &p.plugins().subsystems, check_positions: true };
    parse_scene_str(&v.to_string(), false, &path, &opts).expect("four items")
}

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("household");
    g.measurement_time(Duration::from_secs(3)).warm_up_time(Duration::from_millis(500)).sample_size(20);
    let optimal = planner(StateSearch::GoalDirected, 1.0);
    let s = optimal.session(four_items(&optimal)).expect("session");
    g.bench_function("set-table-4", |b| b.iter(|| black_box(s.plan(Method::Full).expect("plans"))));
    for stem in ["household-set-table", "household-blocked-door", "household-hands-full"] {
        let s = optimal.load(&fixture(stem)).expect("fixture");
        let name = stem.trim_start_matches("household-").replace("set-table", "set-table-5");
        g.bench_function(name, |b| b.iter(|| black_box(s.plan(Method::Full).expect("plans"))));
    }
    let weighted = planner(StateSearch::GoalDirected, 1.5);
    let s = weighted.load(&fixture("household-clear-table")).expect("fixture");
    g.bench_function("clear-table-10", |b| b.iter(|| black_box(s.plan(Method::Full).expect("plans"))));
    g.finish();

    let mut g = c.benchmark_group("wdag");
    g.measurement_time(Duration::from_secs(2)).warm_up_time(Duration::from_millis(300)).sample_size(30);
    for search in [StateSearch::GoalDirected, StateSearch::BreadthFirst] {
        let p = planner(search, 1.0);
        let s = p.load(&fixture("wdag-c-push-chair")).expect("fixture");
        g.bench_function(format!("c-push-chair/{}", search.name()), |b| {
            b.iter(|| black_box(s.plan(Method::Full).expect("plans")))
        });
    }
    g.finish();
}

fn house(c: &mut Criterion) {
    let mut g = c.benchmark_group("house");
    g.measurement_time(Duration::from_secs(3)).warm_up_time(Duration::from_millis(500)).sample_size(10);
    let optimal = planner(StateSearch::GoalDirected, 1.0);
    for stem in
        ["house-snacks-on-table", "house-bread-from-pantry", "house-breakfast", "house-locked-door-way-round"]
    {
        let s = optimal.load(&fixture(stem)).expect("fixture");
        g.bench_function(stem.trim_start_matches("house-"), |b| {
            b.iter(|| black_box(s.plan(Method::Full).expect("plans")))
        });
    }
    g.finish();
}

criterion_group!(world_states, benches, house);
criterion_main!(world_states);
