//! The NAMO-like comparison (Com. 2.1): plan the shortest path as if every
//! object the robot can remove *by acting on it directly* were gone, and
//! remove the first of them that path runs into. One state change, chosen
//! before planning; indirect removals (asking a person to move a chair)
//! are not considered.

use super::BuildInput;
use crate::movement::{build_movement_graph, link_candidates};
use actgraph_geometry::{Obstacle, ObstacleKind, ObstacleSet, Point};
use petgraph::graph::UnGraph;

/// The object NAMO removes, if the shortest path through the directly
/// removable objects (`movable`: the targets of the initial state's
/// matches that remove their own target) meets one.
pub(crate) fn namo_choice(input: &BuildInput<'_>, mut movable: Vec<&str>) -> Option<String> {
    let goal = input.scene.task.goal.position?;
    movable.sort_unstable();
    movable.dedup();
    if movable.is_empty() {
        return None;
    }
    let set = input.world.without(&movable);
    let path = shortest_polyline(input, &set, input.scene.robot.pose.position(), goal)?;
    let footprint = &input.scene.robot.footprint;
    let alone: Vec<(&str, ObstacleSet)> = movable
        .iter()
        .filter_map(|id| input.scene.object(id))
        .map(|o| {
            let obstacle = Obstacle::new(o.id.clone(), ObstacleKind::Object, o.shape.placed(&o.pose));
            (o.id.as_str(), ObstacleSet::new(vec![obstacle], None, None, 1.0))
        })
        .collect();
    for w in path.windows(2) {
        let hit = alone.iter().filter(|(_, s)| !s.sweep_free(&w[0], &w[1], footprint)).min_by(|a, b| {
            let da = (input.scene.object(a.0).expect("scene object").pose.position() - w[0]).norm();
            let db = (input.scene.object(b.0).expect("scene object").pose.position() - w[0]).norm();
            da.total_cmp(&db)
        });
        if let Some((id, _)) = hit {
            return Some((*id).to_string());
        }
    }
    None
}

/// The shortest movement-graph path from `a` to `b` in `set`, as points.
fn shortest_polyline(input: &BuildInput<'_>, set: &ObstacleSet, a: Point, b: Point) -> Option<Vec<Point>> {
    let mg = build_movement_graph(set, &input.scene.robot.footprint, input.settings);
    let footprint = &input.scene.robot.footprint;
    let n = mg.points.len();
    let mut pts = mg.points.clone();
    pts.push(a);
    pts.push(b);
    let mut g: UnGraph<(), f64, u32> = UnGraph::with_capacity(n + 2, mg.edges.len() + 40);
    for _ in 0..n + 2 {
        g.add_node(());
    }
    for &(u, v, _) in &mg.edges {
        g.add_edge(u.into(), v.into(), (pts[u as usize] - pts[v as usize]).norm());
    }
    for (k, p) in [(n, a), (n + 1, b)] {
        for (i, len) in link_candidates(set, footprint, &mg.points, &p, input.settings.link_k) {
            g.add_edge((k as u32).into(), i.into(), len);
        }
    }
    if set.sweep_free(&a, &b, footprint) {
        g.add_edge((n as u32).into(), ((n + 1) as u32).into(), (b - a).norm());
    }
    let target = petgraph::graph::NodeIndex::<u32>::new(n + 1);
    let (_, nodes) = petgraph::algo::astar(
        &g,
        petgraph::graph::NodeIndex::new(n),
        |v| v == target,
        |e| *e.weight(),
        |v| (pts[v.index()] - b).norm(),
    )?;
    Some(nodes.into_iter().map(|v| pts[v.index()]).collect())
}
