//! The layered action graph `G*` (Algorithms 1-3): the prior action
//! possibility graph of the initial state, one posterior action possibility
//! graph per distinct predicted state after a state-changing action, and
//! the action edges that join them.
//!
//! Geometry is shared, not rebuilt: every layer's obstacle set is the
//! initial set with objects switched off ([`WorldGeometry::without`]), so
//! the broad phase, the polygons and a map's distance transform are built
//! once. A posterior layer's movement graph is the prior one completed by a
//! local graph around the removed objects ([`patch_movement_graph`]; a full
//! build only when the change covers much of the room), and the posterior
//! layers are built in parallel. One level of state change is expanded, as
//! in ASTRON; the actions of posterior layers are placed only with
//! [`MovementSettings::posterior_actions`], as self-loops (drawn, never
//! expanded).

mod layer;
mod namo;
pub(crate) mod positions;

use crate::build::build_geometric;
use crate::graph::{ActionGraph, NodeKind};
use crate::method::Method;
use crate::movement::patch_movement_graph;
use crate::settings::MovementSettings;
use actgraph_geometry::{Aabb, ObstacleSet};
use actgraph_knowledge::{ActionRegistry, Knowledge};
use actgraph_scene::{Scene, WorldGeometry};
use layer::{add_layer, movement_of};
use positions::{Feasibility, links_of};
use rayon::prelude::*;

/// Everything the action graph is built from.
#[derive(Debug, Clone)]
pub struct ActionInput<'a> {
    /// The scene (objects, robot, goal).
    pub scene: &'a Scene,
    /// Its obstacle geometry.
    pub world: &'a WorldGeometry,
    /// The prior knowledge.
    pub knowledge: &'a Knowledge,
    /// The linked action plugins.
    pub plugins: &'a ActionRegistry,
    /// Capabilities of the robot's subsystems.
    pub capabilities: Vec<&'a str>,
    /// Movement-graph settings.
    pub settings: &'a MovementSettings,
}

/// A built action graph with the obstacle set of every layer.
#[derive(Debug, Clone)]
pub struct ActionBuild {
    /// The graph.
    pub graph: ActionGraph,
    /// `obstacles[k]` is the obstacle set of layer `k`.
    pub obstacles: Vec<ObstacleSet>,
}

/// Builds `G*` for `method` (see [`Method`]): `geometric` has movement only;
/// `prior-only` has the actions of the initial state as self-loops;
/// `namo` expands only the removal NAMO chooses; `full` expands every
/// state-changing action that has an execution position; `association`
/// does the same with execution positions that are not checked for the
/// footprint (they are marked [`crate::Node::collides`]). Fails only when a
/// knowledge record names a plugin that is not linked.
pub fn build_action_graph(input: &ActionInput<'_>, method: Method) -> Result<ActionBuild, String> {
    let set0 = input.world.initial().clone();
    if method == Method::Geometric {
        let graph = build_geometric(input.scene, input.world, input.settings);
        return Ok(ActionBuild { graph, obstacles: vec![set0] });
    }
    let feasibility =
        if method == Method::Association { Feasibility::Unchecked } else { Feasibility::Checked };
    let mut g = ActionGraph::default();
    let mg0 = movement_of(input, &set0);
    let prior = add_layer(&mut g, input, 0, &[], &set0, mg0, Some(feasibility))?;
    let namo = (method == Method::Namo).then(|| namo::namo_choice(input, &prior.actions)).flatten();
    // the distinct predicted states, in order of first appearance
    let mut states: Vec<Vec<String>> = Vec::new();
    let mut leads: Vec<(usize, u32)> = Vec::new();
    for (i, a) in prior.actions.iter().enumerate() {
        let expanded = match method {
            Method::Full | Method::Association => !a.removes.is_empty(),
            Method::Namo => namo.as_ref().is_some_and(|m| a.removes == [m.clone()]),
            Method::PriorOnly | Method::Geometric => false,
        };
        if !expanded || a.nodes.is_empty() {
            continue;
        }
        let mut removed = a.removes.clone();
        removed.sort_unstable();
        removed.dedup();
        let k = states.iter().position(|s| *s == removed).unwrap_or_else(|| {
            states.push(removed);
            states.len() - 1
        });
        leads.push((i, k as u32 + 1));
    }
    let sets: Vec<ObstacleSet> = states
        .iter()
        .map(|r| input.world.without(&r.iter().map(String::as_str).collect::<Vec<_>>()))
        .collect();
    let footprint = &input.scene.robot.footprint;
    let movements: Vec<_> = states
        .par_iter()
        .zip(&sets)
        .map(|(removed, set)| {
            let freed: Vec<Aabb> = removed
                .iter()
                .filter_map(|id| input.scene.object(id))
                .map(|o| o.shape.placed(&o.pose).aabb())
                .collect();
            patch_movement_graph(&prior.movement, set, &freed, footprint, input.settings)
                .unwrap_or_else(|| movement_of(input, set))
        })
        .collect();
    let mut layers = vec![prior];
    let actions = if input.settings.posterior_actions { Some(feasibility) } else { None };
    for (k, (removed, mg)) in states.iter().zip(movements).enumerate() {
        layers.push(add_layer(&mut g, input, k as u32 + 1, removed, &sets[k], mg, actions)?);
    }
    let mut obstacles = vec![set0];
    obstacles.extend(sets);
    let mut expanded = vec![false; layers[0].actions.len()];
    for &(ai, to) in &leads {
        expanded[ai] = true;
        let (set, target) = (&obstacles[to as usize], &layers[to as usize]);
        let a = &layers[0].actions[ai];
        for &(node, pose) in &a.nodes {
            let copy = g.add_node(pose.position(), to, NodeKind::ActionPosition);
            // free by construction unless `association` left it unchecked
            g.nodes[copy as usize].collides = !set.pose_free(&pose, footprint);
            for l in links_of(set, footprint, &target.movement.points, &pose, None, input.settings) {
                g.add_link(copy, target.base + l);
            }
            g.add_action(node, copy, &a.binding.action, &a.binding.target, a.cost);
        }
        g.layers[0].actions[a.summary].leads_to = to;
    }
    for (li, layer) in layers.iter().enumerate() {
        for (ai, a) in layer.actions.iter().enumerate() {
            if li == 0 && expanded[ai] {
                continue;
            }
            for &(node, _) in &a.nodes {
                g.add_action(node, node, &a.binding.action, &a.binding.target, a.cost);
            }
        }
    }
    Ok(ActionBuild { graph: g, obstacles })
}
