//! `GetActionPossibilityGraph(K, O_i)` (Algorithm 2) for one world state:
//! the movement graph, the goal (and in layer 0 the start), the actions
//! associated with the state and their execution positions.

use super::ActionInput;
use super::positions::{Feasibility, delaunay_neighbours, links_of, nearest_free_on_arc};
use crate::build::link_start_and_goal;
use crate::graph::{ActionGraph, Layer, LayerAction, NodeId, NodeKind};
use crate::movement::{MovementGraph, build_movement_graph};
use actgraph_geometry::{ObstacleSet, Pose2};
use actgraph_knowledge::{Binding, associate};
use actgraph_scene::Object;

/// An associated action of a layer and where it can be executed.
#[derive(Debug, Clone)]
pub(crate) struct Executable {
    /// The binding.
    pub binding: Binding,
    /// Objects its effect removes (empty: it does not change the world).
    pub removes: Vec<String>,
    /// Its cost.
    pub cost: f64,
    /// Execution nodes of the layer with their poses.
    pub nodes: Vec<(NodeId, Pose2)>,
    /// Index into the layer's [`Layer::actions`].
    pub summary: usize,
}

/// A built layer.
#[derive(Debug)]
pub(crate) struct BuiltLayer {
    /// The layer's first node id.
    pub base: NodeId,
    /// Its movement graph.
    pub movement: MovementGraph,
    /// Its associated actions.
    pub actions: Vec<Executable>,
}

/// Builds the movement graph of `set` (may run in parallel with others).
pub(crate) fn movement_of(input: &ActionInput<'_>, set: &ObstacleSet) -> MovementGraph {
    build_movement_graph(set, &input.scene.robot.footprint, input.settings)
}

/// The objects of the world state without `removed`.
pub(crate) fn present<'a>(input: &ActionInput<'a>, removed: &[String]) -> Vec<&'a Object> {
    input.scene.objects.iter().filter(|o| !removed.contains(&o.id)).collect()
}

/// Appends layer `index` (world state = initial minus `removed`) to `g`,
/// with its actions when `actions` says how their positions are checked.
pub(crate) fn add_layer(
    g: &mut ActionGraph,
    input: &ActionInput<'_>,
    index: u32,
    removed: &[String],
    set: &ObstacleSet,
    mg: MovementGraph,
    actions: Option<Feasibility>,
) -> Result<BuiltLayer, String> {
    let base = g.add_movement_layer(index, &mg);
    let goal = link_start_and_goal(g, index, base, &mg, set, input.scene, input.settings);
    let Some(feasibility) = actions else {
        g.layers.push(Layer {
            index,
            removed: removed.to_vec(),
            goal,
            movement: mg.stats,
            actions: Vec::new(),
        });
        return Ok(BuiltLayer { base, movement: mg, actions: Vec::new() });
    };
    let objects = present(input, removed);
    let bindings = associate(input.knowledge, &input.capabilities, &objects, input.plugins)?;
    let mut targets: Vec<&Object> = Vec::new();
    for b in &bindings {
        if !targets.iter().any(|t| t.id == b.target) {
            targets.push(objects.iter().find(|o| o.id == b.target).expect("bound to a present object"));
        }
    }
    let target_points: Vec<_> = targets.iter().map(|t| t.pose.position()).collect();
    let neighbours = delaunay_neighbours(&mg.points, &target_points);
    let footprint = &input.scene.robot.footprint;
    let spacing = input.settings.action_position_spacing.max(0.01);
    let mut summaries = Vec::new();
    let mut actions = Vec::new();
    for b in bindings {
        let record = input.knowledge.action(&b.action).expect("associated actions have records");
        let plugin = input.plugins.get(record.plugin_name())?;
        let ti = targets.iter().position(|t| t.id == b.target).expect("collected above");
        let mut summary = LayerAction {
            action: b.action.clone(),
            target: b.target.clone(),
            influenced: b.influenced.clone(),
            positions: 0,
            rejected: 0,
            colliding: 0,
            leads_to: index,
        };
        let mut nodes: Vec<(NodeId, Pose2)> = Vec::new();
        for &r in &neighbours[ti] {
            for pose in plugin.execution_poses(record, targets[ti], &[mg.points[r as usize]]) {
                let (pose, free) = match feasibility {
                    Feasibility::Checked => {
                        let slid = nearest_free_on_arc(
                            set,
                            footprint,
                            &target_points[ti],
                            &pose,
                            spacing,
                            input.settings.position_slide,
                        );
                        match slid {
                            Some(q) => (q, true),
                            None => (pose, false),
                        }
                    }
                    Feasibility::Unchecked => (pose, set.pose_free(&pose, footprint)),
                };
                let p = pose.position();
                if nodes.iter().any(|(n, _)| (g.nodes[*n as usize].position - p).norm() < spacing) {
                    continue;
                }
                let links = match feasibility {
                    Feasibility::Checked if !free => {
                        summary.rejected += 1;
                        continue;
                    }
                    Feasibility::Checked => {
                        links_of(set, footprint, &mg.points, &pose, Some(r), input.settings)
                    }
                    Feasibility::Unchecked => vec![r],
                };
                if links.is_empty() {
                    summary.rejected += 1;
                    continue;
                }
                let n = g.add_node(p, index, NodeKind::ActionPosition);
                g.nodes[n as usize].collides = !free;
                summary.colliding += usize::from(!free);
                for l in links {
                    g.add_link(n, base + l);
                }
                nodes.push((n, pose));
            }
        }
        summary.positions = nodes.len();
        let removes = plugin.removes(record, &b);
        actions.push(Executable { binding: b, removes, cost: record.cost, nodes, summary: summaries.len() });
        summaries.push(summary);
    }
    g.layers.push(Layer { index, removed: removed.to_vec(), goal, movement: mg.stats, actions: summaries });
    Ok(BuiltLayer { base, movement: mg, actions })
}
