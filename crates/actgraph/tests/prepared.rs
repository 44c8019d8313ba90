//! Prepared maps (issue 14): a query on a prepared map gives exactly the
//! fresh plan of the same scene with that start and goal (every fixture,
//! random queries on a few maps); saved graphs round-trip and stale or
//! foreign files are refused; object changes give swept-free plans.

use actgraph::geometry::{ObstacleSet, Shape};
use actgraph::{Change, Error, Method, Planned, Planner, Point, Pose2, PreparedMap, Scene, Strategy};
use proptest::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/scenes").join(name)
}

fn planner() -> &'static Planner {
    static P: OnceLock<Planner> = OnceLock::new();
    P.get_or_init(|| Planner::builtin().expect("plugins"))
}

/// Strategies equal: the same steps, costs and positions, within 1e-9.
fn same(a: &[Strategy], b: &[Strategy], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: strategy count");
    for (x, y) in a.iter().zip(b) {
        assert_eq!((x.id, x.feasible, x.layer), (y.id, y.feasible, y.layer), "{what}");
        match (x.cost, y.cost) {
            (Some(c), Some(d)) => assert!((c - d).abs() <= 1e-9, "{what}: cost {c} vs {d}"),
            (c, d) => assert_eq!(c, d, "{what}"),
        }
        assert_eq!(x.steps.len(), y.steps.len(), "{what}: steps");
        for (s, t) in x.steps.iter().zip(&y.steps) {
            assert_eq!((&s.action, &s.target, s.layer), (&t.action, &t.target, t.layer), "{what}");
            for (p, q) in [(s.from, t.from), (s.to, t.to), (s.at, t.at)] {
                match (p, q) {
                    (Some(p), Some(q)) => {
                        assert!(
                            (p[0] - q[0]).abs() <= 1e-9 && (p[1] - q[1]).abs() <= 1e-9,
                            "{what}: {p:?} {q:?}"
                        )
                    }
                    (p, q) => assert_eq!(p, q, "{what}"),
                }
            }
            assert!((s.cost - t.cost).abs() <= 1e-9, "{what}");
        }
    }
}

/// The same graph node for node and edge for edge, and the same plan.
fn identical(fresh: &Planned, prepared: &Planned, what: &str) {
    assert_eq!(fresh.built.graph, prepared.built.graph, "{what}: graph");
    same(&fresh.strategies, &prepared.strategies, what);
    assert_eq!(fresh.best, prepared.best, "{what}: best");
}

#[test]
fn a_query_of_the_scene_s_own_start_and_goal_is_the_fresh_plan_on_every_fixture() {
    let mut checked = 0;
    let mut names: Vec<PathBuf> = std::fs::read_dir(fixture(""))
        .expect("fixtures")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json" || x == "yaml"))
        .collect();
    names.sort();
    for path in names {
        let what = path.display().to_string();
        let session = planner().load(&path).unwrap_or_else(|e| panic!("{what}: {e}"));
        let scene = session.scene().clone();
        let Some(goal) = scene.task.goal.position else { continue };
        let (fresh, prepared) = if scene.knowledge.is_none() {
            (session.plan(Method::Full).expect("plans"), planner().prepare(&scene).expect("prepares"))
        } else {
            // knowledge: only the movement graph prepares, and the full method is refused
            let e = planner().prepare(&scene).expect_err("knowledge scenes do not prepare");
            assert!(e.to_string().contains("movement-only"), "{what}: {e}");
            assert!(session.prepare(Method::Full).is_err());
            (
                session.plan(Method::Geometric).expect("plans"),
                session.prepare(Method::Geometric).expect("prepares"),
            )
        };
        let planned = prepared.plan(scene.robot.pose, goal, &[]).expect("the scene's own query");
        identical(&fresh, &planned, &what);
        // and the builder's one-shot build, which does not go through the prepared map
        let world = actgraph::scene::WorldGeometry::new(&scene, &planner().geometry);
        let one_shot = actgraph::builder::build_geometric(&scene, &world, &planner().movement);
        assert_eq!(one_shot, planned.built.graph, "{what}: one-shot build");
        // the saved graph gives the same again, swapped in or loaded without a build
        let bytes = prepared.to_saved_bytes();
        let loaded = prepared.clone().with_saved(&bytes, Path::new("g.bin")).expect("loads");
        identical(&fresh, &loaded.plan(scene.robot.pose, goal, &[]).expect("plans"), &what);
        let method = if scene.knowledge.is_none() { Method::Full } else { Method::Geometric };
        let direct = session.prepare_saved(method, &bytes, Path::new("g.bin")).expect("loads");
        assert_eq!(direct.movement_graph().points, prepared.movement_graph().points, "{what}");
        identical(&fresh, &direct.plan(scene.robot.pose, goal, &[]).expect("plans"), &what);
        if scene.knowledge.is_some() {
            let e = session.prepare_saved(Method::Full, &bytes, Path::new("g.bin")).expect_err("refused");
            assert!(e.to_string().contains("movement-only"), "{what}: {e}");
        }
        checked += 1;
    }
    assert!(checked >= 15, "only {checked} fixtures with a goal position");
}

/// The scene with another start and goal, as a fresh session would plan it.
fn fresh_plan(scene: &Scene, start: Pose2, goal: Point) -> Result<Planned, Error> {
    let mut s = scene.clone();
    s.robot.pose = start;
    s.task.goal.position = Some(goal);
    planner().session(s)?.plan(Method::Geometric)
}

struct Map {
    prepared: PreparedMap,
}

fn map(name: &str) -> &'static Map {
    static MAPS: OnceLock<Vec<(String, Map)>> = OnceLock::new();
    let maps = MAPS.get_or_init(|| {
        ["small-house.json", "turtlebot3-world.json", "narrow-door.yaml", "hri-1.1.json"]
            .iter()
            .map(|n| {
                let session = planner().load(&fixture(n)).expect("loads");
                let prepared = session.prepare(Method::Geometric).expect("prepares");
                (n.to_string(), Map { prepared })
            })
            .collect()
    });
    &maps.iter().find(|(n, _)| n == name).expect("a known map").1
}

/// A point of the extent at fractions `(u, v)`.
fn at(set: &ObstacleSet, u: f64, v: f64) -> Point {
    let e = set.extent();
    Point::new(e.min.x + u * e.width(), e.min.y + v * e.height())
}

fn free(set: &ObstacleSet, scene: &Scene, p: &Point) -> bool {
    set.footprint_collision(p, &scene.robot.footprint).is_none()
}

/// Every movement step of every feasible strategy is swept free in `set`.
fn swept_free(planned: &Planned, set: &ObstacleSet, scene: &Scene) {
    for s in planned.strategies.iter().filter(|s| s.feasible) {
        for st in &s.steps {
            if let (Some(a), Some(b)) = (st.from, st.to) {
                let (a, b) = (Point::new(a[0], a[1]), Point::new(b[0], b[1]));
                // the report rounds to micrometres: check a disc with the radius 2e-6
                // smaller (another footprint, such as a box through a door, as it is)
                let own = &scene.robot.footprint;
                let fp = if own.is_circle() {
                    actgraph::geometry::Footprint::circle(own.radius() - 2e-6).unwrap()
                } else {
                    own.clone()
                };
                assert!(set.sweep_free(&a, &b, &fp), "step {a:?} -> {b:?} collides");
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 40, ..ProptestConfig::default() })]

    #[test]
    fn random_queries_are_the_fresh_plans(
        which in 0usize..4, i in 0usize..100_000, j in 0usize..100_000,
        d in prop::array::uniform4(-0.1..0.1f64), yaw in -3.0..3.0f64,
    ) {
        let name = ["small-house.json", "turtlebot3-world.json", "narrow-door.yaml", "hri-1.1.json"][which];
        let m = map(name);
        let scene = m.prepared.scene();
        let set = m.prepared.plan(scene.robot.pose, scene.task.goal.position.unwrap_or(scene.robot.pose.position()), &[])
            .expect("own query").built.obstacles[0].clone();
        // near movement-graph nodes, so most queries are free (the others must be refused alike)
        let pts = &m.prepared.movement_graph().points;
        let (a, b) = (pts[i % pts.len()], pts[j % pts.len()]);
        let (s, g) = (Point::new(a.x + d[0], a.y + d[1]), Point::new(b.x + d[2], b.y + d[3]));
        let start = Pose2::new(s.x, s.y, yaw);
        let prepared = m.prepared.plan(start, g, &[]);
        let fresh = if free(&set, scene, &s) && free(&set, scene, &g) { Some(fresh_plan(scene, start, g)) } else { None };
        match (prepared, fresh) {
            (Ok(p), Some(Ok(f))) => identical(&f, &p, name),
            // a start or goal that is not free is bad input either way
            (Err(Error::BadInput(e)), None) => prop_assert!(e.field.starts_with("query."), "{e}"),
            (Err(Error::BadInput(e)), Some(Err(_))) => prop_assert!(e.field.starts_with("query"), "{e}"),
            (p, f) => prop_assert!(false, "{name}: prepared {:?} vs fresh {:?}", p.map(|p| p.best), f.map(|f| f.map(|f| f.best))),
        }
    }

    #[test]
    fn a_person_added_anywhere_gives_a_swept_free_plan(
        u in 0.0..1.0f64, v in 0.0..1.0f64, r in 0.15..0.4f64,
    ) {
        let m = map("small-house.json");
        let scene = m.prepared.scene();
        let goal = scene.task.goal.position.expect("goal");
        let set = m.prepared.plan(scene.robot.pose, goal, &[]).expect("own query").built.obstacles[0].clone();
        let p = at(&set, u, v);
        let add = Change::Add { id: "visitor".into(), label: "person".into(), pose: Pose2::new(p.x, p.y, 0.0), shape: Shape::Circle(r) };
        match m.prepared.plan(scene.robot.pose, goal, &[add]) {
            Ok(planned) => {
                let changed = &planned.built.obstacles[0];
                prop_assert!(changed.obstacles().any(|o| o.name == "visitor"));
                swept_free(&planned, changed, scene);
            }
            // the person stands on the start or the goal
            Err(Error::BadInput(e)) => prop_assert!(e.field == "query.start" || e.field == "query.goal", "{e}"),
            Err(e) => prop_assert!(false, "{e}"),
        }
    }
}

#[test]
fn a_person_in_the_small_house_corridor_is_avoided_about_as_well_as_by_a_fresh_build() {
    let m = map("small-house.json");
    let scene = m.prepared.scene();
    let goal = scene.task.goal.position.expect("goal");
    let before = m.prepared.plan(scene.robot.pose, goal, &[]).expect("plans");
    let cost = before.strategies[0].cost.expect("feasible");
    // a person on the middle of the best path's longest movement step
    let step = before.strategies[0]
        .steps
        .iter()
        .filter(|s| s.from.is_some())
        .max_by(|a, b| a.cost.total_cmp(&b.cost))
        .expect("a movement step");
    let (a, b) = (step.from.unwrap(), step.to.unwrap());
    let mid = Pose2::new(0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.0);
    let person =
        Change::Add { id: "visitor".into(), label: "person".into(), pose: mid, shape: Shape::Circle(0.25) };
    let after = m.prepared.plan(scene.robot.pose, goal, std::slice::from_ref(&person)).expect("plans");
    let changed = after.built.obstacles[0].clone();
    swept_free(&after, &changed, scene);
    // the fresh build of the changed scene: the patched plan is as good within 5 %
    let mut s = scene.clone();
    s.objects.push(actgraph::scene::Object::new("visitor", "person", mid, Shape::Circle(0.25)));
    let fresh = planner().session(s).expect("session").plan(Method::Geometric).expect("plans");
    let (c_patch, c_fresh) =
        (after.strategies[0].cost.expect("feasible"), fresh.strategies[0].cost.expect("feasible"));
    assert!(c_patch >= cost - 1e-9, "a person in the way cannot shorten the path");
    assert!(c_patch <= c_fresh * 1.05, "patched {c_patch} vs fresh {c_fresh}");
}

/// The scene with `changes` applied to its objects, as a fresh session plans it.
fn fresh_with(scene: &Scene, f: impl FnOnce(&mut Vec<actgraph::scene::Object>)) -> Planned {
    let mut s = scene.clone();
    f(&mut s.objects);
    planner().session(s).expect("session").plan(Method::Geometric).expect("plans")
}

#[test]
fn a_removed_or_moved_chair_is_planned_within_5_percent_of_a_fresh_build() {
    let m = map("narrow-door.yaml");
    let scene = m.prepared.scene();
    let goal = scene.task.goal.position.expect("goal");
    let cost = |p: &Planned| p.strategies[0].cost.expect("feasible");
    // removed: the patched graph keeps every prior node and edge, so the plan is as good
    let removed =
        m.prepared.plan(scene.robot.pose, goal, &[Change::Remove { id: "chair1".into() }]).expect("plans");
    assert!(removed.built.obstacles[0].obstacles().all(|o| o.name != "chair1"));
    swept_free(&removed, &removed.built.obstacles[0], scene);
    let fresh = fresh_with(scene, |o| o.retain(|o| o.id != "chair1"));
    assert!(cost(&removed) <= cost(&fresh) * 1.05, "removed: {} vs fresh {}", cost(&removed), cost(&fresh));
    // moved onto the straight way to the door
    let to = Pose2::new(2.2, 1.2, 0.0);
    let moved = m
        .prepared
        .plan(scene.robot.pose, goal, &[Change::Move { id: "chair1".into(), pose: to }])
        .expect("plans");
    swept_free(&moved, &moved.built.obstacles[0], scene);
    let fresh = fresh_with(scene, |o| o.iter_mut().filter(|o| o.id == "chair1").for_each(|o| o.pose = to));
    assert!(cost(&moved) <= cost(&fresh) * 1.05, "moved: {} vs fresh {}", cost(&moved), cost(&fresh));
    // the patched graph grew from the prepared one (not rebuilt)
    let stats = moved.built.graph.layers[0].movement;
    assert!(stats.reused_nodes > 0, "{stats:?}");
}

#[test]
fn a_query_after_a_changed_one_is_the_fresh_plan_again() {
    let m = map("small-house.json");
    let scene = m.prepared.scene();
    let goal = scene.task.goal.position.expect("goal");
    let first = m.prepared.plan(scene.robot.pose, goal, &[]).expect("plans");
    let p = first.strategies[0].steps[0].to.expect("a movement step");
    let person = Change::Add {
        id: "visitor".into(),
        label: "person".into(),
        pose: Pose2::new(p[0], p[1], 0.0),
        shape: Shape::Circle(0.2),
    };
    // the person may stand on the start or goal (refused); either way the map is untouched
    let _ = m.prepared.plan(scene.robot.pose, goal, &[person]);
    let again = m.prepared.plan(scene.robot.pose, goal, &[]).expect("plans");
    identical(&first, &again, "after a changed query");
    let fresh = planner().session(scene.clone()).expect("session").plan(Method::Geometric).expect("plans");
    identical(&fresh, &again, "fresh");
}

/// A query without changes copies the prepared graph and appends its own
/// start and goal: the prepared nodes and edges come first, unchanged.
#[test]
fn a_query_without_changes_is_the_prepared_graph_with_its_start_and_goal_appended() {
    let m = map("turtlebot3-world.json");
    let scene = m.prepared.scene();
    let goal = scene.task.goal.position.expect("goal");
    let planned = m.prepared.plan(scene.robot.pose, goal, &[]).expect("plans");
    let g = &planned.built.graph;
    let mg = m.prepared.movement_graph();
    assert_eq!(g.nodes.len(), mg.points.len() + 2);
    assert!(g.nodes.iter().zip(&mg.points).all(|(n, p)| n.position == *p));
    assert_eq!(g.start as usize, mg.points.len());
    assert!(g.edges[..mg.edges.len()].iter().zip(&mg.edges).all(|(e, m)| (e.from, e.to) == (m.0, m.1)));
    assert!(g.edges[mg.edges.len()..].iter().all(|e| e.kind == actgraph::builder::EdgeKind::Link));
    assert_eq!(g.layers[0].movement, mg.stats);
}
