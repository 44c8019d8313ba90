//! Execution positions of one layer (Fig. 2.4): the nodes adjacent to each
//! target in the Delaunay triangulation of the movement nodes and the
//! targets, the plugin's poses towards them (eq. 2.3), the footprint check,
//! and the links into the layer's movement graph.

use crate::movement::link_candidates;
use crate::settings::MovementSettings;
use actgraph_geometry::delaunay::triangulate;
use actgraph_geometry::{Footprint, ObstacleSet, Point, Pose2};
use std::collections::BTreeMap;

/// For each target position (by index into `targets`), the indices of the
/// movement nodes adjacent to it in the Delaunay triangulation of
/// `nodes ∪ targets`, in ascending order.
pub(crate) fn delaunay_neighbours(nodes: &[Point], targets: &[Point]) -> Vec<Vec<u32>> {
    let mut out = vec![Vec::new(); targets.len()];
    if nodes.is_empty() || targets.is_empty() {
        return out;
    }
    let n = nodes.len() as u32;
    let mut all = nodes.to_vec();
    all.extend_from_slice(targets);
    let tri = triangulate(&all);
    let mut adj: BTreeMap<u32, Vec<u32>> = BTreeMap::new();
    for [a, b] in tri.edges {
        match (a < n, b < n) {
            (true, false) => adj.entry(b - n).or_default().push(a),
            (false, true) => adj.entry(a - n).or_default().push(b),
            _ => {}
        }
    }
    for (t, mut v) in adj {
        v.sort_unstable();
        v.dedup();
        out[t as usize] = v;
    }
    if all.len() < 3 {
        // no triangulation: every node neighbours every target
        for v in &mut out {
            *v = (0..n).collect();
        }
    }
    out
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
