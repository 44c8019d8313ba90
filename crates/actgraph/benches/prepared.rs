//! Criterion benchmarks of prepared maps (issue 14): the movement graph of
//! a real ROS map built once, then one query (link start and goal, search,
//! shorten) per iteration.
//!
//! * `prepared/<map>/prepare`: `Planner::prepare` (the one-time build);
//! * `prepared/<map>/query`: `PreparedMap::plan` over 32 fixed start/goal
//!   pairs (movement-graph nodes picked by a fixed LCG), one pair per
//!   iteration in turn;
//! * `prepared/small_house/person_in_corridor`: the small house's own query
//!   with one person (a 0.25 m disc) added on the middle of its best path's
//!   longest step: the graph patched locally, linked and searched.
//!
//! Maps: `/work/shared/data/maps` (`../shared/data/maps` beside the
//! checkout): the AWS small house, the AWS bookstore, the ServiceSim office
//! and Willow Garage; a missing map is skipped with a note. The scenes are
//! the maps alone with a 0.22 m disc robot, as `cargo xtask peer` uses them.
//!
//! `cargo bench -p actgraph --bench prepared`.

use actgraph::geometry::Shape;
use actgraph::scene::{LoadOptions, parse_scene_str};
use actgraph::{Change, Planner, Point, Pose2, PreparedMap};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// `(name, map yaml)` of the benchmarked maps.
const MAPS: [(&str, &str); 4] = [
    ("small_house", "aws_small_house/map.yaml"),
    ("bookstore", "aws_bookstore/map.yaml"),
    ("servicesim_office", "servicesim_office/map.yaml"),
    ("willow_garage", "willow_garage/willow-2010-02-18-0.10.yaml"),
];

fn data_dir() -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/maps");
    std::fs::canonicalize(&p).unwrap_or(p)
}

/// The map as a movement-only scene (its start and goal are not checked:
/// the queries bring their own).
fn prepare(planner: &Planner, yaml: &Path) -> PreparedMap {
    let text = format!(
        r#"{{"name": "map", "occupancy": {:?}, "objects": [],
            "robot": {{"name": "disc", "pose": [0, 0, 0], "footprint": {{"circle": 0.22}}, "subsystems": ["mobile_base"]}},
            "task": {{"goal": {{"position": [0, 0]}}}}}}"#,
        yaml.display().to_string()
    );
    let options = LoadOptions { subsystems: &planner.plugins().subsystems, check_positions: false };
    let scene =
        parse_scene_str(&text, false, &data_dir().join("scene.json"), &options).expect("the map loads");
    planner.prepare(&scene).expect("prepares")
}

/// 32 start/goal pairs of movement-graph nodes (a fixed LCG), far apart.
pub fn queries(p: &PreparedMap) -> Vec<(Pose2, Point)> {
    let pts = &p.movement_graph().points;
    let mut x: u64 = 0x2545_f491_4f6c_dd1d;
    let mut next = || {
        x = x.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        pts[(x >> 33) as usize % pts.len()]
    };
    let mut out = Vec::new();
    while out.len() < 32 {
        let (a, b) = (next(), next());
        if (a - b).norm() > 2.0 {
            out.push((Pose2::new(a.x, a.y, 0.0), b));
        }
    }
    out
}

fn benches(c: &mut Criterion) {
    let planner = Planner::builtin().expect("plugins");
    let mut g = c.benchmark_group("prepared");
    g.measurement_time(Duration::from_secs(3)).warm_up_time(Duration::from_millis(500)).sample_size(20);
    for (name, rel) in MAPS {
        let yaml = data_dir().join(rel);
        if !yaml.is_file() {
            eprintln!("note: {} is absent; {name} is skipped", yaml.display());
            continue;
        }
        let prepared = prepare(&planner, &yaml);
        g.bench_function(format!("{name}/prepare"), |b| b.iter(|| black_box(prepare(&planner, &yaml))));
        let qs = queries(&prepared);
        let mut i = 0;
        g.bench_function(format!("{name}/query"), |b| {
            b.iter(|| {
                let (s, t) = qs[i % qs.len()];
                i += 1;
                black_box(prepared.plan(s, t, &[]).expect("plans"))
            })
        });
        if name == "small_house" {
            let (s, t) = qs[0];
            let before = prepared.plan(s, t, &[]).expect("plans");
            let step = before.strategies[0]
                .steps
                .iter()
                .filter(|s| s.from.is_some())
                .max_by(|a, b| a.cost.total_cmp(&b.cost))
                .expect("a movement step");
            let (a, b) = (step.from.expect("from"), step.to.expect("to"));
            let mid = Pose2::new(0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.0);
            let person = [Change::Add {
                id: "visitor".into(),
                label: "person".into(),
                pose: mid,
                shape: Shape::Circle(0.25),
            }];
            g.bench_function(format!("{name}/person_in_corridor"), |b| {
                b.iter(|| black_box(prepared.plan(s, t, &person).expect("plans")))
            });
        }
    }
    g.finish();
}

criterion_group!(prepared, benches);
criterion_main!(prepared);
