//! The goal-directed world-state search gives the breadth-first search's
//! answers wherever the breadth-first search finishes: on every Chapter 3
//! fixture and on random tasks of at most three objects, the best plan
//! costs the same (within 1e-6) in the action graph's own metric (paths
//! along its edges), or at most `weight` times as much with a weight; after
//! the any-angle search and shortening, which run on the chosen states'
//! graph, the same in nearly every task and never more than 5 % dearer
//! (`docs/wdag.md`, "Same answers"); and a budget that stops it says which.

use actgraph::builder::{StateSearch, StopReason};
use actgraph::{Method, Planned, Planner, Scene};
use actgraph_scene::{LoadOptions, parse_scene_str};
use proptest::prelude::*;
use std::path::Path;

fn root() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn planner(search: StateSearch, weight: f64) -> Planner {
    let mut p = Planner::builtin().expect("plugins");
    p.states.search = search;
    p.states.weight = weight;
    p
}

/// The planner that reports paths along the graph's edges (no any-angle
/// search, no shortening): the metric both searches optimise.
fn along_edges(mut p: Planner) -> Planner {
    p.planning.any_angle = false;
    p.planning.shorten = false;
    p
}

fn best_cost(p: &Planned) -> Option<f64> {
    p.best.map(|b| p.strategies[b - 1].cost.expect("a feasible strategy has a cost"))
}

fn plan(planner: &Planner, scene: Scene) -> Planned {
    planner.session(scene).expect("a valid scene").plan(Method::Full).expect("plans")
}

fn load(planner: &Planner, path: &Path) -> Scene {
    planner.load(path).expect("loads").scene().clone()
}

/// Both searches on one scene: the costs, and the goal-directed report.
fn both(scene: &Scene, weight: f64, edges: bool) -> (Option<f64>, Option<f64>, Planned) {
    let metric = |p: Planner| if edges { along_edges(p) } else { p };
    let bfs = plan(&metric(planner(StateSearch::BreadthFirst, 1.0)), scene.clone());
    let lazy = plan(&metric(planner(StateSearch::GoalDirected, weight)), scene.clone());
    (best_cost(&bfs), best_cost(&lazy), lazy)
}

#[test]
fn every_chapter_3_fixture_gets_the_breadth_first_optimum() {
    let p = planner(StateSearch::GoalDirected, 1.0);
    let mut n = 0;
    for entry in std::fs::read_dir(root().join("fixtures/scenes")).expect("fixtures") {
        let path = entry.expect("an entry").path();
        let name = path.file_name().unwrap_or_default().to_string_lossy().into_owned();
        if !(name.starts_with("wdag-") || name.starts_with("household-")) {
            continue;
        }
        let scene = load(&p, &path);
        // where the breadth-first search does not finish (ten items: 255 879
        // states), there is nothing to compare with
        let mut bounded = planner(StateSearch::BreadthFirst, 1.0);
        bounded.states.max_world_states = 2_000;
        let finished = bounded
            .session(scene.clone())
            .and_then(|s| s.plan(Method::Full))
            .is_ok_and(|p| p.built.states.as_ref().is_some_and(|s| !s.bound_hit));
        if !finished {
            continue;
        }
        let (bfs, lazy, report) = both(&scene, 1.0, false);
        let search = report.built.states.as_ref().and_then(|s| s.search.clone()).expect("a search report");
        assert!(search.stopped_by.is_none(), "{name}: {search:?}");
        match (bfs, lazy) {
            (Some(a), Some(b)) => {
                assert!((a - b).abs() <= 1e-6, "{name}: breadth-first {a}, goal-directed {b}")
            }
            (a, b) => {
                assert_eq!(a.is_some(), b.is_some(), "{name}: breadth-first {a:?}, goal-directed {b:?}")
            }
        }
        n += 1;
    }
    assert!(n >= 8, "{n} Chapter 3 and household fixtures compared");
}

/// A 9 x 6 m room with three tables, up to three bottles on them, a chair
/// and a person; the goal puts each bottle on a table.
fn task(bottles: &[(usize, usize)], chair: [f64; 2], person: [f64; 2], holding: bool) -> Scene {
    let tables = [[1.5, 4.8], [7.5, 4.8], [7.5, 1.2]];
    let mut objects = Vec::new();
    for (t, [x, y]) in tables.iter().enumerate() {
        objects.push(format!(
            r#"{{"id": "table{}", "label": "table", "pose": [{x}, {y}, 0.0], "shape": {{"box": [1.2, 0.6]}}}}"#,
            t + 1
        ));
    }
    let mut relations = Vec::new();
    let mut goal = Vec::new();
    for (i, &(from, to)) in bottles.iter().enumerate() {
        let [x, y] = tables[from];
        let held = holding && i == 0;
        objects.push(format!(
            r#"{{"id": "bottle{}", "label": "bottle", "pose": [{}, {}, 0.0], "shape": {{"circle": 0.04}}}}"#,
            i + 1,
            x - 0.3 + 0.3 * i as f64,
            y - 0.15
        ));
        if !held {
            relations.push(format!(r#"["bottle{}", "on", "table{}"]"#, i + 1, from + 1));
        }
        goal.push(format!(r#"["bottle{}", "on", "table{}"]"#, i + 1, to + 1));
    }
    objects.push(format!(
        r#"{{"id": "chair1", "label": "chair", "pose": [{}, {}, 0.0], "shape": {{"circle": 0.25}}}}"#,
        chair[0], chair[1]
    ));
    objects.push(format!(
        r#"{{"id": "person1", "label": "person", "pose": [{}, {}, 0.0], "shape": {{"circle": 0.25}}}}"#,
        person[0], person[1]
    ));
    let holding = if holding { r#""bottle1""# } else { "null" };
    let text = format!(
        r#"{{"name": "random-task", "bounds": {{"min": [0.0, 0.0], "max": [9.0, 6.0]}},
            "objects": [{}], "relations": [{}],
            "robot": {{"name": "hsr", "pose": [4.5, 3.0, 0.0], "footprint": {{"circle": 0.22}},
                      "subsystems": ["mobile_base", "speaker", "manipulator"], "holding": {holding}}},
            "knowledge": "fixtures/knowledge/wdag.json",
            "task": {{"goal": {{"relations": [{}]}}}}}}"#,
        objects.join(","),
        relations.join(","),
        goal.join(",")
    );
    let planner = Planner::builtin().expect("plugins");
    let opts = LoadOptions { subsystems: &planner.plugins().subsystems, check_positions: true };
    parse_scene_str(&text, false, &root().join("task.json"), &opts).expect("a valid random task")
}

proptest! {
    // a fixed seed: the same random tasks on every run (CI compares like with like)
    #![proptest_config(ProptestConfig {
        cases: 24,
        rng_seed: proptest::test_runner::RngSeed::Fixed(15),
        ..ProptestConfig::default()
    })]

    #[test]
    fn random_tasks_of_up_to_three_objects_get_the_breadth_first_optimum(
        moves in proptest::collection::vec((0usize..3, 0usize..3), 1..=3),
        cx in 2.5f64..6.5, cy in 1.0f64..5.0, px in 2.5f64..6.5, py in 1.0f64..5.0,
        holding in any::<bool>(),
    ) {
        prop_assume!((cx - px).hypot(cy - py) > 0.8);
        prop_assume!((cx - 4.5).hypot(cy - 3.0) > 0.7 && (px - 4.5).hypot(py - 3.0) > 0.7);
        let scene = task(&moves, [cx, cy], [px, py], holding);
        let (bfs, lazy, _) = both(&scene, 1.0, true);
        match (bfs, lazy) {
            (Some(a), Some(b)) => prop_assert!((a - b).abs() <= 1e-6, "breadth-first {}, goal-directed {}", a, b),
            (a, b) => prop_assert_eq!(a.is_some(), b.is_some()),
        }
        let (bfs, lazy, _) = both(&scene, 1.0, false);
        if let (Some(a), Some(b)) = (bfs, lazy) {
            prop_assert!(b <= a * 1.05 + 1e-6, "shortened: breadth-first {}, goal-directed {}", a, b);
        }
    }

    #[test]
    fn a_weight_costs_at_most_that_factor(
        moves in proptest::collection::vec((0usize..3, 0usize..3), 1..=2),
    ) {
        let scene = task(&moves, [4.5, 1.0], [2.5, 2.0], false);
        let (bfs, lazy, report) = both(&scene, 1.5, true);
        if let (Some(a), Some(b)) = (bfs, lazy) {
            prop_assert!(b <= 1.5 * a + 1e-6, "breadth-first {}, weighted {}", a, b);
            prop_assert!(b >= a - 1e-6, "weighted {} below the optimum {}", b, a);
            // the reported lower bound is one: never above the optimum
            let search = report.built.states.as_ref().and_then(|s| s.search.clone()).expect("a report");
            let lb = search.lower_bound.expect("a bound");
            prop_assert!(lb <= a + 1e-6, "lower bound {} above the optimum {}", lb, a);
        }
    }
}

#[test]
fn a_budget_that_stops_the_search_says_which_and_anytime_keeps_the_best_so_far() {
    let scene = task(&[(0, 1), (0, 2), (1, 2)], [4.5, 1.0], [2.5, 2.0], false);
    let mut p = planner(StateSearch::GoalDirected, 1.0);
    p.states.max_world_states = 3;
    let stopped = plan(&p, scene.clone());
    let search = stopped.built.states.as_ref().and_then(|s| s.search.clone()).expect("a report");
    assert_eq!(search.stopped_by, Some(StopReason::MaxWorldStates));
    assert_eq!(stopped.best, None);
    assert!(search.lower_bound.is_some_and(|lb| lb > 0.0));
    assert!(StopReason::MaxWorldStates.explain(&p.states).contains("--max-world-states"));

    // with anytime, a budget large enough to have met a goal, but smaller
    // than the whole search, returns the best plan so far with a proven
    // bound. Without a goal position a goal state's terminal costs nothing
    // more than its pair, so A* takes it at once and the search ends there:
    // the window is the way on to a goal position (far from the tables)
    let with_goal_position = |mut scene: Scene| {
        scene.task.goal.position = Some(actgraph::geometry::Point::new(8.5, 0.5));
        scene
    };
    let tasks = [
        with_goal_position(task(&[(0, 1), (0, 2), (1, 2)], [4.5, 1.0], [2.5, 2.0], false)),
        with_goal_position(task(&[(0, 2), (2, 0)], [4.5, 1.0], [2.5, 2.0], true)),
    ];
    let mut checked = 0;
    for scene in tasks {
        // the search's own metric (paths along the graph's edges), in which
        // its costs and bounds are stated
        let full = plan(&planner(StateSearch::GoalDirected, 1.0), scene.clone());
        let report = full.built.states.as_ref().and_then(|s| s.search.clone()).expect("a report");
        let optimum = report.cost.expect("the task has a plan");
        p.states.anytime = true;
        for budget in 1..report.states_expanded {
            p.states.max_world_states = budget;
            let anytime = plan(&p, scene.clone());
            let search = anytime.built.states.as_ref().and_then(|s| s.search.clone()).expect("a report");
            if search.stopped_by.is_none() {
                // the search finished within the budget: the optimum itself
                assert!(search.cost.is_some_and(|c| (c - optimum).abs() <= 1e-6), "budget {budget}");
                break;
            }
            if anytime.best.is_none() {
                continue;
            }
            let (c, lb) = (search.cost.expect("a cost"), search.lower_bound.expect("a bound"));
            assert!(c >= optimum - 1e-6, "budget {budget}: {c} below the optimum {optimum}");
            assert!(lb <= c + 1e-9, "budget {budget}: lower bound {lb} above the cost {c}");
            assert!(lb <= optimum + 1e-6, "budget {budget}: lower bound {lb} above the optimum {optimum}");
            checked += 1;
        }
    }
    assert!(checked > 0, "no budget stop returned an anytime plan on any of the tasks");
}
