//! Assembling the movement-only action graph of a scene, and linking the
//! start and goal into a layer (shared with the action layers).
//!
//! The movement-only graph is made in two steps so that a map can be
//! prepared once and queried many times (the facade's `PreparedMap`):
//! [`geometric_base`] is the query-independent part (the movement graph as
//! layer 0), [`link_geometric`] adds one query's start and goal. A fresh
//! [`build_geometric`] is exactly these two steps, so a prepared map's
//! answer to the scene's own start and goal is the fresh one by construction.

use crate::graph::{ActionGraph, Layer, NodeId, NodeKind};
use crate::movement::{
    MovementGraph, NearestNodes, build_movement_graph, link_candidates, link_candidates_near,
};
use crate::settings::MovementSettings;
use actgraph_geometry::{Footprint, ObstacleSet, Point};
use actgraph_scene::{Scene, WorldGeometry};

/// The movement-only action graph (Com. 1.1, `--method geometric`): one
/// layer, the start linked into it, and the goal (if any) linked too.
pub fn build_geometric(scene: &Scene, world: &WorldGeometry, settings: &MovementSettings) -> ActionGraph {
    let set: &ObstacleSet = world.initial();
    let mg = build_movement_graph(set, &scene.robot.footprint, settings);
    let mut g = geometric_base(&mg);
    let start = scene.robot.pose.position();
    link_geometric(&mut g, &mg, set, &scene.robot.footprint, start, scene.task.goal.position, settings);
    g
}

/// The query-independent part of the movement-only action graph: the
/// movement graph `mg` as the nodes and edges of layer 0, without a start,
/// a goal or the layer record (see [`link_geometric`]).
pub fn geometric_base(mg: &MovementGraph) -> ActionGraph {
    let mut g = ActionGraph::default();
    g.add_movement_layer(0, mg);
    g
}

/// Completes a [`geometric_base`] of `mg` for one query: appends the start
/// node (linked to the visible nodes among the nearest), the goal node (if
/// any, linked the same way, and directly to the start when that sweep is
/// free) and the layer record. `set` is the obstacle set `mg` was built for.
pub fn link_geometric(
    g: &mut ActionGraph,
    mg: &MovementGraph,
    set: &ObstacleSet,
    footprint: &Footprint,
    start: Point,
    goal: Option<Point>,
    settings: &MovementSettings,
) {
    link_geometric_near(g, mg, None, set, footprint, start, goal, settings);
}

/// [`link_geometric`] with the nearest nodes of the start and goal taken
/// from `near`, an index of `mg`'s points built once for many queries (a
/// prepared map's), instead of ordering every node per query: the same
/// links ([`link_candidates_near`]).
#[allow(clippy::too_many_arguments)]
pub fn link_geometric_near(
    g: &mut ActionGraph,
    mg: &MovementGraph,
    near: Option<&NearestNodes>,
    set: &ObstacleSet,
    footprint: &Footprint,
    start: Point,
    goal: Option<Point>,
    settings: &MovementSettings,
) {
    let ends = Ends { mg, near, set, footprint, settings };
    let goal = ends.link(g, 0, 0, start, goal);
    g.layers.push(Layer {
        index: 0,
        removed: Vec::new(),
        goal,
        movement: mg.stats,
        actions: Vec::new(),
        replaced: Vec::new(),
    });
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
    let start = scene.robot.pose.position();
    let ends = Ends { mg, near: None, set, footprint: &scene.robot.footprint, settings };
    ends.link(g, layer, base, start, scene.task.goal.position)
}

/// What linking a start and goal to a movement graph reads.
struct Ends<'a> {
    mg: &'a MovementGraph,
    /// An index of `mg`'s points, when there is one.
    near: Option<&'a NearestNodes>,
    set: &'a ObstacleSet,
    footprint: &'a Footprint,
    settings: &'a MovementSettings,
}

impl Ends<'_> {
    /// The nodes `p` links to ([`link_candidates`], or
    /// [`link_candidates_near`] with an index).
    fn candidates(&self, p: &Point) -> Vec<(u32, f64)> {
        let (points, k) = (&self.mg.points, self.settings.link_k);
        match self.near {
            Some(near) => link_candidates_near(self.set, self.footprint, points, near, p, k),
            None => link_candidates(self.set, self.footprint, points, p, k),
        }
    }

    /// Adds the start node (in layer 0) and the goal node with their links
    /// (see [`link_start_and_goal`]); the movement graph's node `i` is
    /// `base + i` of `g`.
    fn link(
        &self,
        g: &mut ActionGraph,
        layer: u32,
        base: NodeId,
        start_pos: Point,
        goal: Option<Point>,
    ) -> Option<NodeId> {
        let start = (layer == 0).then(|| {
            let s = g.add_node(start_pos, 0, NodeKind::Start);
            g.start = s;
            for (i, _) in self.candidates(&start_pos) {
                g.add_link(s, base + i);
            }
            s
        });
        let goal = goal?;
        let gn = g.add_node(goal, layer, NodeKind::Goal);
        for (i, _) in self.candidates(&goal) {
            g.add_link(gn, base + i);
        }
        if let Some(s) = start
            && self.set.sweep_free(&start_pos, &goal, self.footprint)
        {
            g.add_link(s, gn);
        }
        Some(gn)
    }
}
