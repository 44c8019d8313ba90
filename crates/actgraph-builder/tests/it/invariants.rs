//! Invariants of the movement graph and the planner's paths on random
//! rooms (discs, boxes and convex polygons in 4-10 m bounds, disc and box
//! footprints), and on rasterised occupancy versions of some of them:
//!
//! * every node's clearance is at least the footprint's circumscribed radius;
//! * every edge passes `ObstacleSet::sweep_free` and costs its length;
//! * a found path starts at the start, ends at the goal, sums its step
//!   costs, is no shorter than the straight line, every step sweeps free
//!   as reported (micrometres; its ends need not be graph nodes: the
//!   planner pulls paths taut off them) and the footprint fits at every bend;
//! * **connectivity**: two free points that a conservative flood fill of
//!   free configuration space connects are connected by the planner, and
//!   points the planner connects are connected by a permissive flood fill.

use crate::common::{FloodFill, Fp, RoomSpec, arb_room, rasterised, two_free_points};
use crate::pipeline::plan_scene;
use actgraph_builder::{Method, MovementSettings, build_geometric};
use actgraph_geometry::{Point, Pose2};
use actgraph_scene::{Scene, WorldGeometry, WorldGeometrySettings};
use proptest::prelude::*;

/// Node clearance and edge sweeps of the geometric graph of `scene`.
fn check_graph(scene: &Scene) -> Result<(), TestCaseError> {
    let world = WorldGeometry::new(scene, &WorldGeometrySettings::default());
    let set = world.initial();
    let fp = &scene.robot.footprint;
    let r = fp.radius();
    let g = build_geometric(scene, &world, &MovementSettings::default());
    prop_assert!(g.nodes.len() >= 2, "no start or goal node");
    for (i, n) in g.nodes.iter().enumerate() {
        let c = set.clearance(&n.position, r + 1.0);
        prop_assert!(
            c >= r - 1e-9,
            "node {} ({:?}) at {:?}: clearance {} < radius {}",
            i,
            n.kind,
            n.position,
            c,
            r
        );
    }
    for e in &g.edges {
        let (a, b) = (g.nodes[e.from as usize].position, g.nodes[e.to as usize].position);
        prop_assert!(set.sweep_free(&a, &b, fp), "{:?} edge {:?}-{:?} does not sweep free", e.kind, a, b);
        prop_assert!((e.cost - (b - a).norm()).abs() <= 1e-9, "edge cost {} is not its length", e.cost);
    }
    Ok(())
}

/// Plans `scene` and checks the path; returns its cost when feasible.
pub(crate) fn check_plan(scene: &Scene) -> Result<Option<f64>, TestCaseError> {
    let planned = plan_scene(scene, Method::Geometric, &Default::default(), &Default::default())
        .map_err(|e| TestCaseError::fail(e.to_string()))?;
    let s = &planned.strategies[0];
    prop_assert_eq!(s.id, 1);
    prop_assert_eq!(planned.best == Some(1), s.feasible);
    if !s.feasible {
        prop_assert!(s.cost.is_none() && s.steps.is_empty());
        return Ok(None);
    }
    let cost = s.cost.expect("a feasible strategy has a cost");
    let start = scene.robot.pose.position();
    let goal = scene.task.goal.position.expect("random rooms have a goal");
    prop_assert!(
        cost >= (goal - start).norm() - 1e-6,
        "cost {} below the straight line {}",
        cost,
        (goal - start).norm()
    );
    let set = planned.built.world.initial();
    let g = &planned.built.graph;
    // a graph node where the report rounds one, else the reported point
    let exact = |p: [f64; 2]| -> Point {
        let q = Point::new(p[0], p[1]);
        g.nodes.iter().map(|n| n.position).find(|n| (n - q).norm() < 2e-6).unwrap_or(q)
    };
    let fp = &scene.robot.footprint;
    let mut at = start;
    let mut sum = 0.0;
    for step in &s.steps {
        prop_assert_eq!(&step.action, "movement");
        let (a, b) = (exact(step.from.expect("movement from")), exact(step.to.expect("movement to")));
        prop_assert!((a - at).norm() < 2e-6, "steps do not chain at {:?}", at);
        prop_assert!(set.sweep_free(&a, &b, fp), "step {:?}-{:?} does not sweep free", a, b);
        prop_assert!(
            set.footprint_collision(&b, fp).is_none(),
            "the footprint does not fit at the bend {:?}: {:?}",
            b,
            set.footprint_collision(&b, fp)
        );
        prop_assert!((step.cost - (b - a).norm()).abs() < 2e-6);
        sum += step.cost;
        at = b;
    }
    prop_assert!((at - goal).norm() < 2e-6, "the path ends at {:?}, not the goal {:?}", at, goal);
    prop_assert!((sum - cost).abs() < 1e-5, "steps sum to {} but the cost is {}", sum, cost);
    Ok(Some(cost))
}

/// The connectivity property between two free points of the scene's
/// free space (picked from `probes`); returns (flood fill connects, planner connects).
fn check_connectivity(scene: &Scene, fp: Fp, probes: &[(f64, f64)]) -> Result<(bool, bool), TestCaseError> {
    let world = WorldGeometry::new(scene, &WorldGeometrySettings::default());
    let set = world.initial();
    let r = scene.robot.footprint.radius();
    let Some((p, q)) = two_free_points(set, probes, r + 0.15) else {
        return Err(TestCaseError::reject("fewer than two free probe points"));
    };
    let conservative = FloodFill::new(set, r + 0.1).connects(&p, &q);
    let mut s = scene.clone();
    s.robot.pose = Pose2::new(p.x, p.y, 0.0);
    s.task.goal.position = Some(q);
    let found = check_plan(&s)?.is_some();
    if conservative {
        prop_assert!(
            found,
            "the flood fill connects {:?} and {:?} (radius {}) but the planner finds no path",
            p,
            q,
            r
        );
    }
    if found {
        // every point of a found path keeps the footprint's inner radius, so
        // its cell centres keep that minus half a cell diagonal
        let permissive = fp.inner_radius() - FloodFill::CELL * std::f64::consts::FRAC_1_SQRT_2 - 1e-9;
        prop_assert!(
            FloodFill::new(set, permissive).connects(&p, &q),
            "the planner connects {:?} and {:?} through space a permissive flood fill does not",
            p,
            q
        );
    }
    Ok((conservative, found))
}

/// Both properties on one random room.
fn check_room(room: &RoomSpec, probes: &[(f64, f64)]) -> Result<(), TestCaseError> {
    check_scene(&room.scene(), room.footprint, probes)
}

/// Graph, path and connectivity invariants of one scene (cases whose start
/// or goal collide are rejected).
fn check_scene(scene: &Scene, footprint: Fp, probes: &[(f64, f64)]) -> Result<(), TestCaseError> {
    let world = WorldGeometry::new(scene, &WorldGeometrySettings::default());
    let set = world.initial();
    let fp = &scene.robot.footprint;
    prop_assume!(set.footprint_collision(&scene.robot.pose.position(), fp).is_none());
    prop_assume!(set.footprint_collision(&scene.task.goal.position.unwrap(), fp).is_none());
    check_graph(scene)?;
    check_plan(scene)?;
    check_connectivity(scene, footprint, probes)?;
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 40, max_global_rejects: 4000, ..ProptestConfig::default() })]

    /// Graph, path and connectivity invariants on random rooms.
    #[test]
    fn random_rooms_keep_graph_and_path_invariants(
        room in arb_room(),
        probes in prop::collection::vec((0.02..0.98f64, 0.02..0.98f64), 40),
    ) {
        check_room(&room, &probes)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, max_global_rejects: 600, ..ProptestConfig::default() })]

    /// The same invariants on rasterised occupancy versions (0.05-0.1 m
    /// cells, axis-aligned or turned) of random rooms.
    #[test]
    fn rasterised_rooms_keep_graph_and_path_invariants(
        room in arb_room(),
        res in 0.05..0.1f64,
        yaw in prop_oneof![Just(0.0), -3.2..3.2f64],
        probes in prop::collection::vec((0.02..0.98f64, 0.02..0.98f64), 40),
    ) {
        check_scene(&rasterised(&room.scene(), res, yaw), room.footprint, &probes)?;
    }
}
