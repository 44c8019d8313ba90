//! Assembling the action graph of a scene.

use crate::graph::{ActionGraph, Layer, NodeKind};
use crate::movement::{build_movement_graph, link_candidates};
use crate::settings::MovementSettings;
use actgraph_geometry::ObstacleSet;
use actgraph_scene::{Scene, WorldGeometry};

/// The movement-only action graph (Com. 1.1, `--method geometric`): one
/// layer, the start linked into it, and the goal (if any) linked too.
pub fn build_geometric(scene: &Scene, world: &WorldGeometry, settings: &MovementSettings) -> ActionGraph {
    let set: &ObstacleSet = world.initial();
    let footprint = &scene.robot.footprint;
    let mg = build_movement_graph(set, footprint, settings);
    let mut g = ActionGraph::default();
    let base = g.add_movement_layer(0, &mg);
    let start = g.add_node(scene.robot.pose.position(), 0, NodeKind::Start);
    g.start = start;
    let start_pos = scene.robot.pose.position();
    for (i, _) in link_candidates(set, footprint, &mg.points, &start_pos, settings.link_k) {
        g.add_link(start, base + i);
    }
    let mut goal_node = None;
    if let Some(goal) = scene.task.goal.position {
        let gn = g.add_node(goal, 0, NodeKind::Goal);
        for (i, _) in link_candidates(set, footprint, &mg.points, &goal, settings.link_k) {
            g.add_link(gn, base + i);
        }
        if set.sweep_free(&start_pos, &goal, footprint) {
            g.add_link(start, gn);
        }
        goal_node = Some(gn);
    }
    g.layers.push(Layer { index: 0, removed: Vec::new(), goal: goal_node, movement: mg.stats });
    g
}
