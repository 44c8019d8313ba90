//! Benchmarks: one field over 10 x 10 m at 5 cm (40 000 cells) with 5
//! people on one core, and a whole simulated approach.

use actgraph_geometry::{Aabb, Obstacle, ObstacleKind, ObstacleSet, PlacedShape, Point};
use actgraph_hri::field::{FieldGrid, FieldKernel, FieldPerson, ObstaclePotential, evaluate_into};
use actgraph_hri::settings::ObstacleSettings;
use actgraph_hri::{HriSetup, ModelRegistry, run_approach};
use actgraph_plugin_expression_reliability as _;
use actgraph_plugin_image_reliability as _;
use actgraph_plugin_voice_reliability as _;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::Path;

fn field_10x10(c: &mut Criterion) {
    let reg = ModelRegistry::from_inventory().unwrap();
    let image = reg.create("image", &serde_json::json!({})).unwrap();
    let voice = reg.create("voice", &serde_json::json!({})).unwrap();
    let b = Aabb::new(Point::new(0.0, 0.0), Point::new(10.0, 10.0));
    let people: Vec<FieldPerson> = (0..5)
        .map(|i| FieldPerson {
            id: format!("person{i}"),
            position: Point::new(1.5 + 1.7 * i as f64, 3.0 + 0.9 * (i % 3) as f64),
            facing: 0.4 * i as f64 - 1.2,
            held: 0.1 * i as f64,
        })
        .collect();
    let mut obs: Vec<Obstacle> = people
        .iter()
        .map(|p| {
            Obstacle::new(
                p.id.clone(),
                ObstacleKind::Object,
                PlacedShape::Circle { center: p.position, radius: 0.3 },
            )
        })
        .collect();
    obs.push(Obstacle::new(
        "table",
        ObstacleKind::Object,
        PlacedShape::Polygon {
            vertices: vec![
                Point::new(4.0, 6.0),
                Point::new(5.2, 6.0),
                Point::new(5.2, 6.6),
                Point::new(4.0, 6.6),
            ],
        },
    ));
    let set = ObstacleSet::new(obs, Some(b), None, 1.0);
    let grid = FieldGrid::over(&b, 0.05);
    let s = ObstacleSettings::default();
    let po = ObstaclePotential::compute(&set, true, &grid, &s);
    let kernel = FieldKernel::new(image.as_ref(), voice.as_ref(), grid.diagonal() * 2.0);
    let mut buf = Vec::new();
    c.bench_function("field 10x10 m @5cm, 5 people (potential)", |bch| {
        bch.iter(|| {
            let f = evaluate_into(&po, &kernel, black_box(&people), 0.9, std::mem::take(&mut buf));
            let k = f.min_index;
            buf = f.values;
            k
        })
    });
    c.bench_function("field 10x10 m @5cm, 5 people (obstacle potential)", |bch| {
        bch.iter(|| ObstaclePotential::compute(black_box(&set), true, &grid, &s))
    });
}

fn approach(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/scenes/hri-3.2.json");
    let _ = actgraph_plugin_mobile_base::CAPABILITIES;
    let _ = actgraph_plugin_speaker::CAPABILITIES;
    let subs = actgraph_scene::SubsystemRegistry::from_inventory().unwrap();
    let scene = actgraph_scene::load_scene(
        &root,
        &actgraph_scene::LoadOptions { subsystems: &subs, check_positions: true },
    )
    .unwrap();
    let mut setup = HriSetup::new(&scene, &ModelRegistry::from_inventory().unwrap()).unwrap();
    // A 30 s run: no early stop.
    setup.knowledge.approach.max_duration = 30.0;
    setup.knowledge.approach.stop_fraction = 1.0;
    setup.knowledge.approach.goal_tolerance = 1e-9;
    let mut g = c.benchmark_group("approach");
    g.sample_size(10);
    g.bench_function("30 s approach, 3 people (hri-3.2)", |bch| {
        bch.iter(|| {
            run_approach(&scene.name, &setup, scene.robot.pose, &scene.robot.footprint, Some(1)).duration_s
        })
    });
    g.finish();
}

criterion_group!(benches, field_10x10, approach);
criterion_main!(benches);
