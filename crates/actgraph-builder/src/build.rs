//! Assembling the movement-only action graph of a scene, and linking the
//! start and goal into a layer (shared with the action layers).

use crate::graph::{ActionGraph, Layer, NodeId, NodeKind};
use crate::movement::{MovementGraph, build_movement_graph, link_candidates};
use crate::settings::MovementSettings;
use actgraph_geometry::ObstacleSet;
use actgraph_scene::{Scene, WorldGeometry};

/// The movement-only action graph (Com. 1.1, `--method geometric`): one
/// layer, the start linked into it, and the goal (if any) linked too.
pub fn build_geometric(scene: &Scene, world: &WorldGeometry, settings: &MovementSettings) -> ActionGraph {
    let set: &ObstacleSet = world.initial();
    let mg = build_movement_graph(set, &scene.robot.footprint, settings);
    let mut g = ActionGraph::default();
    let base = g.add_movement_layer(0, &mg);
    let goal = link_start_and_goal(&mut g, 0, base, &mg, set, scene, settings);
    g.layers.push(Layer {
        index: 0,
        removed: Vec::new(),
        goal,
        movement: mg.stats,
        actions: Vec::new(),
        replaced: Vec::new(),
    });
    g
}

/// Adds the goal node of `layer` (linked to the visible nodes among the
/// nearest) and, in layer 0, the start node (set as [`ActionGraph::start`])
/// with its links and a direct start-goal link when that is free. Returns
/// the goal node, if the scene has a goal position.
pub(crate) fn link_start_and_goal(
    g: &mut ActionGraph,
    layer: u32,
    base: NodeId,
    mg: &MovementGraph,
    set: &ObstacleSet,
    scene: &Scene,
    settings: &MovementSettings,
) -> Option<NodeId> {
    let footprint = &scene.robot.footprint;
    let start_pos = scene.robot.pose.position();
    let start = (layer == 0).then(|| {
        let s = g.add_node(start_pos, 0, NodeKind::Start);
        g.start = s;
        for (i, _) in link_candidates(set, footprint, &mg.points, &start_pos, settings.link_k) {
            g.add_link(s, base + i);
        }
        s
    });
    let goal = scene.task.goal.position?;
    let gn = g.add_node(goal, layer, NodeKind::Goal);
    for (i, _) in link_candidates(set, footprint, &mg.points, &goal, settings.link_k) {
        g.add_link(gn, base + i);
    }
    if let Some(s) = start
        && set.sweep_free(&start_pos, &goal, footprint)
    {
        g.add_link(s, gn);
    }
    Some(gn)
}
