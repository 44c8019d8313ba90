//! Execution positions of one layer (Fig. 2.4): the nodes adjacent to each
//! target in the Delaunay triangulation of the movement nodes and the
//! targets, the plugin's poses towards them (eq. 2.3), the footprint check,
//! and the links into the layer's movement graph.

use crate::movement::link_candidates;
use crate::settings::MovementSettings;
use actgraph_geometry::delaunay::triangulate;
use actgraph_geometry::{Footprint, ObstacleSet, Point, Pose2};

/// For each target position (by index into `targets`), the indices of the
/// movement nodes adjacent to it in the Delaunay triangulation of
/// `nodes ∪ {target}`, in ascending order.
///
/// Each target is triangulated with the nodes on its own: were all targets
/// inserted at once, a target between another one and the graph (a person
/// in front of a chair) would take its place as the Delaunay neighbour and
/// hide the nodes on that side.
pub(crate) fn delaunay_neighbours(nodes: &[Point], targets: &[Point]) -> Vec<Vec<u32>> {
    let n = nodes.len() as u32;
    if n < 2 {
        // no triangulation: every node neighbours every target
        return vec![(0..n).collect(); targets.len()];
    }
    let mut all = nodes.to_vec();
    all.push(Point::origin());
    targets
        .iter()
        .map(|t| {
            all[n as usize] = *t;
            let tri = triangulate(&all);
            let mut v: Vec<u32> = tri
                .edges
                .iter()
                .filter_map(|&[a, b]| match (a == n, b == n) {
                    (true, false) => Some(b),
                    (false, true) => Some(a),
                    _ => None,
                })
                .collect();
            if v.is_empty() {
                // collinear nodes and target: every node is a neighbour
                v = (0..n).collect();
            }
            v.sort_unstable();
            v.dedup();
            v
        })
        .collect()
}

/// The nearest free pose on the circle about `target` through `pose`: the
/// pose itself when the footprint fits there, otherwise the pose turned
/// about the target by the smallest multiple of `step` (metres of arc, each
/// way alternately) up to `max_arc` at which it fits. The turned pose keeps
/// its distance to the target and faces it. None when none fits.
pub(crate) fn nearest_free_on_arc(
    set: &ObstacleSet,
    footprint: &Footprint,
    target: &Point,
    pose: &Pose2,
    step: f64,
    max_arc: f64,
) -> Option<Pose2> {
    if set.pose_free(pose, footprint) {
        return Some(*pose);
    }
    let p = pose.position();
    let radius = (p - target).norm();
    if radius < 1e-9 || step <= 0.0 {
        return None;
    }
    let bearing = (p.y - target.y).atan2(p.x - target.x);
    let dtheta = step / radius;
    let steps = ((max_arc / step).floor() as usize).min((std::f64::consts::PI / dtheta) as usize);
    (1..=steps).flat_map(|k| [k as f64 * dtheta, -(k as f64) * dtheta]).find_map(|turn| {
        let a = bearing + turn;
        let q = Pose2::new(target.x + radius * a.cos(), target.y + radius * a.sin(), pose.yaw + turn);
        set.pose_free(&q, footprint).then_some(q)
    })
}

/// How the links of an execution position are found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Feasibility {
    /// Check the footprint at the pose and every link's sweep (Pro.).
    Checked,
    /// Keep every position and link it to its reachable node unchecked
    /// (Com. 1.2, `association`).
    Unchecked,
}

/// The links of an execution pose that was reached along the ray from
/// `approach` (its reachable node): where the robot can turn in place
/// (circumscribed disc free) every visible node among the nearest; where
/// it cannot, only the approach node, driving in and backing out along the
/// ray. Empty when nothing is reachable. Indices into `nodes`.
pub(crate) fn links_of(
    set: &ObstacleSet,
    footprint: &Footprint,
    nodes: &[Point],
    pose: &Pose2,
    approach: Option<u32>,
    settings: &MovementSettings,
) -> Vec<u32> {
    let p = pose.position();
    let can_turn = set.footprint_collision(&p, footprint).is_none();
    let mut out: Vec<u32> = Vec::new();
    if can_turn {
        out =
            link_candidates(set, footprint, nodes, &p, settings.link_k).into_iter().map(|(i, _)| i).collect();
    }
    if let Some(a) = approach
        && !out.contains(&a)
        && set.sweep_free(&p, &nodes[a as usize], footprint)
    {
        out.push(a);
    }
    if !can_turn && approach.is_none() {
        // a copy in a posterior layer that cannot turn: nodes straight behind it
        let back = Point::new(p.x - pose.yaw.cos(), p.y - pose.yaw.sin()) - p;
        out = link_candidates(set, footprint, nodes, &p, settings.link_k)
            .into_iter()
            .filter(|&(i, len)| len > 1e-9 && (nodes[i as usize] - p).dot(&back) / len > 0.999)
            .map(|(i, _)| i)
            .collect();
    }
    out.sort_unstable();
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use actgraph_geometry::{Aabb, Obstacle, ObstacleKind, PlacedShape};

    #[test]
    fn neighbours_surround_the_target() {
        let nodes = [
            Point::new(0.0, 0.0),
            Point::new(2.0, 0.0),
            Point::new(2.0, 2.0),
            Point::new(0.0, 2.0),
            Point::new(5.0, 5.0),
        ];
        let nb = delaunay_neighbours(&nodes, &[Point::new(1.0, 1.0)]);
        assert_eq!(nb[0], vec![0, 1, 2, 3]);
    }

    fn square_room(obstacles: Vec<Obstacle>) -> ObstacleSet {
        ObstacleSet::new(obstacles, Some(Aabb::new(Point::new(-3.0, -3.0), Point::new(3.0, 3.0))), None, 1.0)
    }

    #[test]
    fn a_blocked_pose_slides_round_its_target_to_the_nearest_free_one() {
        // a person disc right where eq. 2.3 puts the pose, 1 m south of the target
        let person = Obstacle::new(
            "person",
            ObstacleKind::Object,
            PlacedShape::Circle { center: Point::new(0.0, -1.0), radius: 0.2 },
        );
        let set = square_room(vec![person]);
        let fp = Footprint::new(actgraph_geometry::Shape::Circle(0.2)).unwrap();
        let target = Point::origin();
        let pose = Pose2::new(0.0, -1.0, std::f64::consts::FRAC_PI_2);
        let q = nearest_free_on_arc(&set, &fp, &target, &pose, 0.05, 1.0).expect("free beside the person");
        let qp = q.position();
        assert!(((qp - target).norm() - 1.0).abs() < 1e-9, "keeps the distance");
        assert!(set.pose_free(&q, &fp));
        // the first free pose: the discs just clear each other (0.4 m), to within one step
        let gap = (qp - Point::new(0.0, -1.0)).norm();
        assert!((0.4..0.46).contains(&gap), "nearest: {gap}");
        // still faces the target
        let facing = Point::new(q.yaw.cos(), q.yaw.sin()).coords.dot(&(target - qp).normalize());
        assert!(facing > 1.0 - 1e-9);
        // no slide allowed: rejected; a free pose is kept as it is
        assert!(nearest_free_on_arc(&set, &fp, &target, &pose, 0.05, 0.0).is_none());
        let free = Pose2::new(1.0, 0.0, std::f64::consts::PI);
        assert_eq!(nearest_free_on_arc(&set, &fp, &target, &free, 0.05, 1.0), Some(free));
    }

    #[test]
    fn a_pose_that_cannot_turn_links_only_along_its_ray() {
        // a box robot facing a wall 0.3 m ahead: its circumscribed disc (0.32) touches the wall
        let set = ObstacleSet::new(
            vec![Obstacle::new(
                "wall",
                ObstacleKind::Object,
                PlacedShape::Polygon {
                    vertices: vec![
                        Point::new(1.0, -2.0),
                        Point::new(1.2, -2.0),
                        Point::new(1.2, 2.0),
                        Point::new(1.0, 2.0),
                    ],
                },
            )],
            Some(Aabb::new(Point::new(-3.0, -3.0), Point::new(3.0, 3.0))),
            None,
            1.0,
        );
        let fp = Footprint::new(actgraph_geometry::Shape::Box([0.48, 0.425])).unwrap();
        let pose = Pose2::new(0.7, 0.0, 0.0);
        assert!(set.pose_free(&pose, &fp) && set.footprint_collision(&pose.position(), &fp).is_some());
        let nodes = [Point::new(-0.5, 0.0), Point::new(0.2, 1.0)];
        let links = links_of(&set, &fp, &nodes, &pose, Some(0), &MovementSettings::default());
        assert_eq!(links, vec![0]);
        let links = links_of(&set, &fp, &nodes, &pose, None, &MovementSettings::default());
        assert_eq!(links, vec![0]);
    }
}
