//! Regression tests named after the bugs they pin (`issue_<name>`).

use crate::common::{Fp, Obj, RoomSpec};
use crate::invariants::check_plan;
use actgraph_builder::MovementSettings;
use actgraph_builder::movement::corner_nodes;
use actgraph_geometry::{Aabb, Footprint, Obstacle, ObstacleKind, ObstacleSet, Point, Pose2, Shape};

/// The nodes around a disc sat on a ring at the footprint radius plus the
/// 2 cm margin, `corner_spacing` apart; the chord between two neighbours
/// dips `ring (1 - cos(pi / n))` inside the ring, more than the margin for
/// rings below about 0.77 m (every chair), so neighbouring ring nodes could
/// not be joined and a path could not wrap a disc through them (a random
/// room came out 13 % above the exact shortest path). The chord between
/// neighbours must sweep free.
#[test]
fn issue_disc_ring_chords_collide() {
    let settings = MovementSettings::default();
    for (disc, r) in [(0.22, 0.25), (0.3, 0.25), (0.41, 0.29), (0.1, 0.15), (0.6, 0.3), (0.05, 0.2)] {
        let centre = Point::new(5.0, 5.0);
        let o = Obstacle::new(
            "chair",
            ObstacleKind::Object,
            Shape::Circle(disc).placed(&Pose2::new(5.0, 5.0, 0.0)),
        );
        let bounds = Aabb::new(Point::new(0.0, 0.0), Point::new(10.0, 10.0));
        let set = ObstacleSet::new(vec![o], Some(bounds), None, 1.0);
        let fp = Footprint::circle(r).unwrap();
        let mut ring: Vec<Point> = corner_nodes(&set, r, &settings).into_iter().map(|(p, _)| p).collect();
        assert!(ring.len() >= 6, "disc {disc}, robot {r}: {} ring nodes", ring.len());
        let angle = |p: &Point| (p.y - centre.y).atan2(p.x - centre.x);
        ring.sort_by(|a, b| angle(a).total_cmp(&angle(b)));
        let n = ring.len();
        for i in 0..n {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            assert!(
                set.sweep_free(&a, &b, &fp),
                "disc {disc}, robot {r}: neighbouring ring nodes {a:?} and {b:?} cannot be joined"
            );
        }
    }
}

/// End to end: the way around one disc is within 0.2 % of the closed form
/// (tangents plus the arc of the grown disc): it was 90 % above before the
/// ring fix, within 3 % over ring nodes `corner_spacing` apart, and the
/// planner now pulls the path taut round the arc.
#[test]
fn issue_disc_ring_chords_collide_path_around_a_disc() {
    for (disc, r, d) in [(0.3, 0.25, 1.5), (0.25, 0.2, 1.0), (0.45, 0.28, 2.0)] {
        let room = RoomSpec {
            size: 10.0,
            objects: vec![Obj::Disc(5.0, 5.0, disc)],
            walls: Vec::new(),
            bounded: true,
            footprint: Fp::Disc(r),
            start: [5.0 - d, 5.0],
            goal: [5.0 + d, 5.0],
        };
        let cost = check_plan(&room.scene()).unwrap().expect("a way around");
        let rr: f64 = disc + r;
        let exact = 2.0 * (d * d - rr * rr).sqrt() + rr * (std::f64::consts::PI - 2.0 * (rr / d).acos());
        // 3 % over graph nodes alone; pulled taut the path follows the arc
        assert!(cost <= 1.002 * exact, "disc {disc}, robot {r}: {cost} vs the exact {exact}");
    }
}

/// `generalized_voronoi` accepted a Voronoi vertex without a clearance
/// query when its circumradius minus half a sample spacing reached the
/// footprint radius; that lower bound holds only in free space, so the
/// vertices inside a large box or disc (circumradius about half its size)
/// became graph nodes with clearance 0.
#[test]
fn issue_gvd_vertex_inside_obstacle() {
    let settings = MovementSettings::default();
    let bounds = Aabb::new(Point::new(0.0, 0.0), Point::new(4.0, 4.0));
    let cases = [
        (Shape::Box([1.4445, 0.9867]).placed(&Pose2::new(0.0, 0.605, 0.0)), 0.15),
        (Shape::Box([1.4, 1.0]).placed(&Pose2::new(2.0, 2.0, 0.3)), 0.2),
        (Shape::Circle(0.6).placed(&Pose2::new(2.0, 2.0, 0.0)), 0.25),
    ];
    for (shape, r) in cases {
        let o = Obstacle::new("big", ObstacleKind::Object, shape.clone());
        let set = ObstacleSet::new(vec![o], Some(bounds), None, 1.0);
        let fp = Footprint::circle(r).unwrap();
        let g = actgraph_builder::build_movement_graph(&set, &fp, &settings);
        for p in &g.points {
            let c = set.clearance(p, 10.0);
            assert!(c >= r - 1e-9, "{shape:?}, robot {r}: node {p:?} has clearance {c}");
        }
    }
}

/// `corner_nodes` puts three nodes at a convex polygon corner: on the two
/// moved edges and at their intersection. A path that wraps a corner
/// between those directions follows the moved edges to their intersection
/// instead of the arc of the grown corner, `(2 tan(t/2) - t) (r + margin)`
/// longer for a turn `t` (12 cm for a right angle at r = 0.25 m). On this
/// random room the path wraps two corners of a small table and ends 6.6 %
/// above the exact shortest path (the brief allowed 5 %, issue 11 asks 1 %,
/// checked by `compare`); the planner's path was the best over its nodes,
/// so the node set was what was missing.
#[test]
fn issue_polygon_corner_nodes_too_coarse() {
    let json = r#"{"name": "corner-wrap", "bounds": {"min": [0.0, 0.0], "max": [4.9867, 4.9867]},
      "objects": [
        {"id": "table0", "label": "table", "pose": [1.9998, 1.4133, -2.2346], "shape": {"box": [0.9165, 0.4570]}},
        {"id": "table1", "label": "table", "pose": [0.3983, 2.3219, -0.7552], "shape": {"box": [1.1244, 0.9407]}},
        {"id": "table2", "label": "table", "pose": [1.1142, 2.1628, -2.2715], "shape": {"box": [0.7518, 0.5766]}},
        {"id": "chair3", "label": "chair", "pose": [4.5845, 3.3321, 0.0], "shape": {"circle": 0.3625}},
        {"id": "table4", "label": "table", "pose": [3.8503, 0.5386, -1.5769], "shape": {"box": [0.4914, 0.3036]}},
        {"id": "table5", "label": "table", "pose": [3.9209, 2.5639, 1.7924], "shape": {"box": [0.7482, 0.6036]}},
        {"id": "cabinet6", "label": "cabinet", "pose": [1.0207, 1.7577, 2.7872], "shape": {"polygon":
          [[0.5117, 0.2088], [-0.0315, 0.5518], [-0.5474, -0.0762], [0.5180, -0.1927]]}}],
      "robot": {"pose": [0.3053, 0.7364, 0.0], "footprint": {"circle": 0.2499}, "subsystems": ["mobile_base"]},
      "task": {"goal": {"position": [2.3483, 2.2084]}}}"#;
    let opts = actgraph_scene::LoadOptions { subsystems: crate::common::registry(), check_positions: true };
    let scene =
        actgraph_scene::parse_scene_str(json, false, std::path::Path::new("<corner-wrap>"), &opts).unwrap();
    let reference = crate::exact_reference::reference_cost(&scene).expect("solvable");
    let cost = check_plan(&scene).unwrap().expect("solvable");
    println!(
        "corner wrap: planner {cost:.4} m, exact {reference:.4} m, excess {:+.2} %",
        100.0 * (cost / reference - 1.0)
    );
    assert!(crate::exact_reference::compare(&scene).is_ok(), "planner {cost} vs exact {reference}");
}
