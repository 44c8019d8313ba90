//! The breadth-first expansion over world states, level by level: the
//! association and obstacle configuration of every new state of a level,
//! their movement graphs (in parallel), then each state's layer, and at the
//! end the heads of the action edges, the self-loops and the arrivals.

use super::configuration::{Configuration, Made, Pending, configuration_of, movement_for};
use super::placement::PlacementCache;
use super::positions::{Feasibility, links_of};
use super::{ActionBuild, BuildError, BuildInput, NodeSharing, Policy, StateInfo, StatesInfo, namo};
use crate::build::link_start_and_goal;
use crate::graph::{
    ActionGraph, EdgeReliability, Layer, LayerAction, NodeId, NodeKind, ReplacedObject, RoleObjects,
};
use actgraph_geometry::{Disc, Pose2};
use actgraph_knowledge::{Action, Association, Match, ProhibitionSettings, Trigger};
use actgraph_scene::scene_graph::{ObjectId, StateSet, WorldModel, WorldState};
use rayon::prelude::*;
use std::collections::BTreeMap;

/// The exact bits of a position, for sharing nodes by position.
fn bits2(p: &Pose2) -> [u64; 2] {
    [p.x.to_bits(), p.y.to_bits()]
}

/// The exact bits of a pose.
fn bits3(p: &Pose2) -> [u64; 3] {
    [p.x.to_bits(), p.y.to_bits(), p.yaw.to_bits()]
}

/// An action edge waiting for its head in another layer.
#[derive(Debug, Clone)]
struct PendingEdge {
    from: NodeId,
    pose: Pose2,
    to: u32,
    label: String,
    target: String,
    objects: RoleObjects,
    cost: f64,
    reliability: Option<EdgeReliability>,
}

/// A self-loop action edge (drawn, never changes the state).
#[derive(Debug, Clone)]
struct SelfLoop {
    node: NodeId,
    label: String,
    target: String,
    objects: RoleObjects,
    cost: f64,
    reliability: Option<EdgeReliability>,
}

/// A state of the search with what was found about it before its layer is added.
struct Discovered {
    state: WorldState,
    parent: Option<u32>,
    depth: u32,
}

/// The state of the whole build.
struct Build<'a, 'i> {
    input: &'a BuildInput<'i>,
    policy: Policy,
    g: ActionGraph,
    states: StateSet,
    found: Vec<Discovered>,
    configs: Vec<Configuration>,
    made: Vec<&'static str>,
    config_by_signature: BTreeMap<super::configuration::Signature, usize>,
    config_of: Vec<usize>,
    bases: Vec<NodeId>,
    at_position: BTreeMap<(u32, [u64; 2]), NodeId>,
    placements: PlacementCache,
    pending: Vec<PendingEdge>,
    loops: Vec<SelfLoop>,
    info: Vec<StateInfo>,
    bound_hit: bool,
    unexpanded: usize,
    namo_choice: Option<String>,
    /// The states the graph may hold (None: every state within the bounds).
    allowed: Option<StateSet>,
}

/// What the goal-directed search hands over: the states the graph may
/// hold (those of the best plan) and the configurations it made, so that
/// every layer has the movement graph the search measured.
pub(crate) struct Seed {
    /// The world states the graph may hold; a match leading elsewhere gets
    /// no action edge.
    pub(crate) allowed: StateSet,
    /// Obstacle configurations already made, with how.
    pub(crate) configs: Vec<(Configuration, Made)>,
    /// The world model the allowed states belong to.
    pub(crate) model: std::sync::Arc<WorldModel>,
}

/// Builds the graph (see the module documentation of [`super`]); with a
/// [`Seed`], only the seed's states and with its configurations.
pub(crate) fn build(
    input: &BuildInput<'_>,
    policy: Policy,
    seed: Option<Seed>,
) -> Result<ActionBuild, BuildError> {
    let model = match &seed {
        Some(s) => s.model.clone(),
        None => WorldModel::from_scene(input.scene, &input.states.scene_graph)?,
    };
    let w0 = model.initial_state();
    let mut b = Build {
        input,
        policy,
        g: ActionGraph::default(),
        states: StateSet::new(),
        found: Vec::new(),
        configs: Vec::new(),
        made: Vec::new(),
        config_by_signature: BTreeMap::new(),
        config_of: Vec::new(),
        bases: Vec::new(),
        at_position: BTreeMap::new(),
        placements: PlacementCache::default(),
        pending: Vec::new(),
        loops: Vec::new(),
        info: Vec::new(),
        bound_hit: false,
        unexpanded: 0,
        namo_choice: None,
        allowed: None,
    };
    if let Some(seed) = seed {
        for (config, how) in seed.configs {
            b.config_by_signature.insert(config.signature.clone(), b.configs.len());
            b.made.push(how.name());
            b.configs.push(config);
        }
        b.allowed = Some(seed.allowed);
    }
    b.states.insert(w0.clone());
    b.found.push(Discovered { state: w0.clone(), parent: None, depth: 0 });
    let mut level_start = 0;
    while level_start < b.found.len() {
        let level_end = b.found.len();
        b.check_level_size(level_end - level_start)?;
        let associations = b.associate_level(level_start, level_end)?;
        b.configure_level(level_start, &associations);
        for (j, (assoc, discs)) in (level_start..level_end).zip(associations) {
            b.add_layer(j, &w0, &assoc, discs)?;
            b.check_node_limit()?;
        }
        level_start = level_end;
    }
    b.finish()
}

impl Build<'_, '_> {
    /// Whether the matches of a state at `depth` may lead into other states.
    fn expands(&self, depth: u32) -> bool {
        self.policy.max_depth.is_none_or(|d| depth < d)
    }

    /// Whether a state at `depth` gets its actions: every state that
    /// expands, the initial one, and (drawn as self-loops) the others when
    /// [`crate::MovementSettings::posterior_actions`] asks for them. Chapter
    /// 3 knowledge always associates, for its prohibitions' keep-out zones.
    fn associates(&self, depth: u32) -> bool {
        self.expands(depth)
            || depth == 0
            || self.input.settings.posterior_actions
            || self.input.knowledge.kind == actgraph_knowledge::KnowledgeKind::Relational
    }

    /// The association and keep-out discs of every state of a level.
    fn associate_level(&self, from: usize, to: usize) -> Result<Vec<(Association, Vec<Disc>)>, BuildError> {
        let k = self.input.knowledge;
        let options = ProhibitionSettings { keep_out: self.input.states.keep_out };
        (from..to)
            .map(|j| {
                let d = &self.found[j];
                if !self.associates(d.depth) {
                    return Ok((Association::default(), Vec::new()));
                }
                let assoc = k.associate(&d.state, &self.input.capabilities, self.input.plugins, &options)?;
                let mut discs = Vec::new();
                for p in &assoc.prohibitions {
                    discs.extend(k.plugin_of(&k.actions[p.by], self.input.plugins)?.keep_out_discs(p));
                }
                Ok((assoc, discs))
            })
            .collect()
    }

    /// The obstacle configurations of a level's states, with the movement
    /// graphs of the new ones made in parallel.
    fn configure_level(&mut self, from: usize, associations: &[(Association, Vec<Disc>)]) {
        let mut new: Vec<(Pending, Option<usize>)> = Vec::new();
        let mut index_of_new: BTreeMap<super::configuration::Signature, usize> = BTreeMap::new();
        let mut chosen: Vec<(bool, usize)> = Vec::new();
        for (i, (_, discs)) in associations.iter().enumerate() {
            let j = from + i;
            let pending = configuration_of(self.input, &self.found[j].state, discs);
            if let Some(&c) = self.config_by_signature.get(&pending.signature) {
                chosen.push((false, c));
            } else if let Some(&n) = index_of_new.get(&pending.signature) {
                chosen.push((true, n));
            } else {
                // patched from the initial configuration, so that a
                // configuration's movement graph depends on its obstacles
                // alone, not on the order the states were found in
                let parent = (!self.configs.is_empty()).then_some(0);
                index_of_new.insert(pending.signature.clone(), new.len());
                chosen.push((true, new.len()));
                new.push((pending, parent));
            }
        }
        let configs = &self.configs;
        let input = self.input;
        let make = |(pending, parent): &(Pending, Option<usize>)| {
            movement_for(input, pending, parent.map(|p| &configs[p]))
        };
        // a single configuration (the initial one, a lone successor) is made
        // on this thread: handing it to the pool would only add the hand-over
        let made: Vec<_> =
            if new.len() > 1 { new.par_iter().map(make).collect() } else { new.iter().map(make).collect() };
        let first = self.configs.len();
        for ((pending, _), (movement, how)) in new.into_iter().zip(made) {
            self.config_by_signature.insert(pending.signature.clone(), self.configs.len());
            self.made.push(Made::name(how));
            self.configs.push(Configuration { signature: pending.signature, set: pending.set, movement });
        }
        for (is_new, c) in chosen {
            self.config_of.push(if is_new { first + c } else { c });
        }
    }

    /// Appends the layer of state `j`: movement graph, start and goal, the
    /// execution nodes of its matches; records its action edges.
    fn add_layer(
        &mut self,
        j: usize,
        w0: &WorldState,
        assoc: &Association,
        discs: Vec<Disc>,
    ) -> Result<(), BuildError> {
        let input = self.input;
        let scene = input.scene;
        let layer = j as u32;
        let w = self.found[j].state.clone();
        let depth = self.found[j].depth;
        let ci = self.config_of[j];
        let base = self.g.add_movement_layer(layer, &self.configs[ci].movement);
        self.bases.push(base);
        let satisfies = w.satisfies_goal(&scene.task.goal);
        let config = &self.configs[ci];
        let linked = link_start_and_goal(
            &mut self.g,
            layer,
            base,
            &config.movement,
            &config.set,
            scene,
            input.settings,
        );
        let goal = match scene.task.goal.position {
            Some(_) => linked.filter(|_| satisfies),
            None if !scene.task.goal.is_symbolic() => None,
            None if satisfies || j == 0 => {
                Some(self.g.add_node(scene.robot.pose.position(), layer, NodeKind::Goal))
            }
            None => None,
        };
        if j == 0 && self.policy.namo {
            self.namo_choice = self.namo_of(&w, assoc)?;
        }
        let mut summaries = Vec::new();
        for m in &assoc.allowed {
            summaries.extend(self.add_match(j, depth, &w, m)?);
        }
        let model = w.model();
        let text = |m: &Match| format!("{} {}", input.knowledge.action_of(m).label, model.name(m.target));
        self.g.layers.push(Layer {
            index: layer,
            removed: w.deleted().iter().map(|d| model.name(*d).to_string()).collect(),
            goal,
            movement: self.configs[ci].movement.stats,
            actions: summaries,
            replaced: w
                .replaced_obstacles()
                .into_iter()
                .map(|(id, shape)| ReplacedObject {
                    id: model.name(id).to_string(),
                    state: w.object_state(id).map(|s| s.name.clone()),
                    shape,
                })
                .collect(),
        });
        self.info.push(StateInfo {
            layer,
            parent: self.found[j].parent,
            changes: w.changes_from(w0),
            satisfies_goal: satisfies,
            prohibited: assoc.prohibited.iter().map(text).collect(),
            vetoed: assoc.vetoed.iter().map(text).collect(),
            keep_out: discs.iter().map(|d| [d.center.x, d.center.y, d.radius]).collect(),
            movement_graph: ci,
        });
        Ok(())
    }

    /// The object NAMO removes, from the initial state's matches that
    /// remove their own target.
    fn namo_of(&self, w: &WorldState, assoc: &Association) -> Result<Option<String>, BuildError> {
        let k = self.input.knowledge;
        let mut movable = Vec::new();
        for m in &assoc.allowed {
            if m.influenced == Some(m.target) && !k.change(w, m, self.input.plugins)?.delete.is_empty() {
                movable.push(w.model().name(m.target));
            }
        }
        Ok(namo::namo_choice(self.input, movable))
    }

    /// Places one match of layer `j`, decides where its edges lead and
    /// adds its execution nodes; returns its summary (None when its target
    /// is not in the environment, e.g. held).
    fn add_match(
        &mut self,
        j: usize,
        depth: u32,
        w: &WorldState,
        m: &Match,
    ) -> Result<Option<LayerAction>, BuildError> {
        let input = self.input;
        let k = input.knowledge;
        let action = k.action_of(m);
        let plugin = k.plugin_of(action, input.plugins)?;
        let model = w.model();
        let target = model.name(m.target).to_string();
        let layer = j as u32;
        let mut summary = LayerAction {
            action: action.label.clone(),
            target: target.clone(),
            influenced: m.influenced.map(|i| model.name(i).to_string()),
            positions: 0,
            rejected: 0,
            colliding: 0,
            leads_to: layer,
        };
        let (Some(pose), Some(shape)) = (w.pose(m.target), w.placed_shape(m.target)) else { return Ok(None) };
        let ci = self.config_of[j];
        let placed = self
            .placements
            .get(input, (ci, &self.configs[ci]), plugin, w, m, (pose, &shape), self.policy.feasibility)
            .clone();
        summary.positions = placed.kept.len();
        summary.rejected = placed.rejected;
        summary.colliding = placed.colliding();
        if placed.kept.is_empty() {
            return Ok(Some(summary));
        }
        let to = self.lead(j, depth, w, m)?;
        summary.leads_to = to.unwrap_or(j) as u32;
        let objects = role_objects(action, m, model);
        let base = self.bases[j];
        for p in &placed.kept {
            let node = match self.policy.nodes {
                NodeSharing::PerMatch => None,
                NodeSharing::ByPosition => self.at_position.get(&(layer, bits2(&p.pose))).copied(),
            };
            let n = node.unwrap_or_else(|| {
                let n = self.g.add_node(p.pose.position(), layer, NodeKind::ActionPosition);
                self.g.nodes[n as usize].collides = !p.free;
                for l in &p.links {
                    self.g.add_link(n, base + l);
                }
                if self.policy.nodes == NodeSharing::ByPosition {
                    self.at_position.insert((layer, bits2(&p.pose)), n);
                }
                n
            });
            // the node exists even when the bound keeps its edge out, so
            // that a layer's nodes do not depend on which states are built
            let Some(to) = to else { continue };
            let (label, target, cost) = (action.label.clone(), target.clone(), action.cost + p.penalty);
            let reliability = p.reliability.map(|value| EdgeReliability { value, cost: p.penalty });
            let objects = objects.clone();
            if to == j {
                self.loops.push(SelfLoop { node: n, label, target, objects, cost, reliability });
            } else {
                let pose = p.pose;
                self.pending.push(PendingEdge {
                    from: n,
                    pose,
                    to: to as u32,
                    label,
                    target,
                    objects,
                    cost,
                    reliability,
                });
            }
        }
        Ok(Some(summary))
    }

    /// The layer a match of layer `j` leads into: its own when the
    /// prediction is `W_j` or the match is not expanded, the layer of the
    /// predicted state (new ones are discovered here), or None when the
    /// bound on world states keeps it out.
    fn lead(&mut self, j: usize, depth: u32, w: &WorldState, m: &Match) -> Result<Option<usize>, BuildError> {
        let k = self.input.knowledge;
        let change = k.change(w, m, self.input.plugins)?;
        if change.is_empty() {
            return Ok(Some(j));
        }
        // NAMO expands only the removal of the object it chose (none: nothing)
        if self.policy.namo {
            let chosen = self.namo_choice.as_deref();
            if chosen.is_none_or(|c| change.delete.iter().map(|&d| w.model().name(d)).ne([c])) {
                return Ok(Some(j));
            }
        }
        let next = w.apply(&change);
        if next == *w {
            return Ok(Some(j));
        }
        if !self.expands(depth) {
            self.bound_hit = true;
            self.unexpanded += 1;
            return Ok(Some(j));
        }
        if let Some(i) = self.states.find(&next) {
            return Ok(Some(i));
        }
        if self.allowed.as_ref().is_some_and(|a| a.find(&next).is_none()) {
            return Ok(None);
        }
        if self.states.len() >= self.input.states.max_world_states.max(1) {
            self.bound_hit = true;
            self.unexpanded += 1;
            return Ok(None);
        }
        let (i, _) = self.states.insert(next.clone());
        self.found.push(Discovered { state: next, parent: Some(j as u32), depth: depth + 1 });
        Ok(Some(i))
    }

    /// An error before a level's movement graphs are made when its layers,
    /// each about as large as the initial one, would take the graph past
    /// the node limit (so a scene far too large fails fast, without first
    /// making hundreds of movement graphs).
    fn check_level_size(&self, layers: usize) -> Result<(), BuildError> {
        let Some(first) = self.configs.first() else { return Ok(()) };
        let (cap, per_layer) = (self.input.states.max_graph_nodes, first.movement.points.len());
        let predicted = self.g.nodes.len().saturating_add(layers.saturating_mul(per_layer));
        if predicted <= cap {
            return Ok(());
        }
        Err(BuildError::Limit(actgraph_scene::limits::exceeded_message(
            "max_graph_nodes",
            cap,
            predicted,
            "graph nodes (predicted from the first layer's size)",
        )))
    }

    /// An error when the graph has more nodes than the limit allows.
    fn check_node_limit(&self) -> Result<(), BuildError> {
        let (n, cap) = (self.g.nodes.len(), self.input.states.max_graph_nodes);
        if n <= cap {
            return Ok(());
        }
        Err(BuildError::Limit(actgraph_scene::limits::exceeded_message(
            "max_graph_nodes",
            cap,
            n,
            "graph nodes",
        )))
    }

    /// The heads of the action edges, the self-loops, the arrivals into
    /// relation-only goals, and the report.
    fn finish(mut self) -> Result<ActionBuild, BuildError> {
        let input = self.input;
        let fp = &input.scene.robot.footprint;
        let n_states = self.found.len();
        let mut entries: Vec<Vec<NodeId>> = vec![Vec::new(); n_states];
        entries[0].push(self.g.start);
        let mut dropped = 0usize;
        let mut arrival_links: BTreeMap<(usize, [u64; 3]), Option<Vec<u32>>> = BTreeMap::new();
        for e in std::mem::take(&mut self.pending) {
            let k = e.to as usize;
            let ci = self.config_of[k];
            let config = &self.configs[ci];
            let shared = match self.policy.nodes {
                NodeSharing::ByPosition => self.at_position.get(&(e.to, bits2(&e.pose))).copied(),
                NodeSharing::PerMatch => None,
            };
            let head = match shared {
                Some(n) => n,
                None => {
                    let free = config.set.pose_free(&e.pose, fp);
                    if !free && self.policy.feasibility == Feasibility::Checked {
                        dropped += 1;
                        continue;
                    }
                    let links = arrival_links
                        .entry((ci, bits3(&e.pose)))
                        .or_insert_with(|| {
                            Some(links_of(
                                &config.set,
                                fp,
                                &config.movement.points,
                                &e.pose,
                                None,
                                input.settings,
                            ))
                        })
                        .clone()
                        .unwrap_or_default();
                    let n = self.g.add_node(e.pose.position(), e.to, NodeKind::ActionPosition);
                    self.g.nodes[n as usize].collides = !free;
                    for l in links {
                        self.g.add_exit_link(n, self.bases[k] + l);
                    }
                    if self.policy.nodes == NodeSharing::ByPosition {
                        self.at_position.insert((e.to, bits2(&e.pose)), n);
                    }
                    n
                }
            };
            if !entries[k].contains(&head) {
                entries[k].push(head);
            }
            self.g.add_model_action(e.from, head, &e.label, &e.target, e.cost, e.reliability).objects =
                Some(e.objects);
        }
        self.check_node_limit()?;
        for l in std::mem::take(&mut self.loops) {
            self.g.add_model_action(l.node, l.node, &l.label, &l.target, l.cost, l.reliability).objects =
                Some(l.objects);
        }
        let goal_layers: Vec<u32> = self.info.iter().filter(|s| s.satisfies_goal).map(|s| s.layer).collect();
        if input.scene.task.goal.position.is_none() {
            for &k in &goal_layers {
                let Some(gn) = self.g.layers[k as usize].goal else { continue };
                let from: Vec<NodeId> =
                    if k == 0 { entries[0][..1].to_vec() } else { entries[k as usize].clone() };
                if let Some(&first) = from.first() {
                    self.g.nodes[gn as usize].position = self.g.nodes[first as usize].position;
                }
                for e in from {
                    self.g.add_arrival(e, gn);
                }
            }
        }
        let obstacles = self.config_of.iter().map(|&c| self.configs[c].set.clone()).collect();
        let info = StatesInfo {
            world_states: n_states,
            max_world_states: input.states.max_world_states.max(1),
            bound_hit: self.bound_hit,
            unexpanded: self.unexpanded,
            goal_layers,
            movement_graphs: self.made.iter().map(|s| s.to_string()).collect(),
            dropped_arrivals: dropped,
            states: self.info,
            search: None,
            why_no_goal: None,
        };
        let world_states = self.found.into_iter().map(|d| d.state).collect();
        Ok(ActionBuild { graph: self.g, obstacles, world_states, info })
    }
}

/// The objects a match binds, by role name: a Chapter 3 record's roles, or
/// a Chapter 2 action's `target` and `influenced` object.
fn role_objects(action: &Action, m: &Match, model: &WorldModel) -> RoleObjects {
    let pair = |role: &str, id: ObjectId| (Box::<str>::from(role), Box::<str>::from(model.name(id)));
    match &action.trigger {
        Trigger::Pattern(w) => {
            w.roles.iter().zip(&m.binding.objects).map(|(r, &o)| pair(&r.name, o)).collect()
        }
        Trigger::Affordance { .. } => std::iter::once(pair("target", m.target))
            .chain(m.influenced.filter(|&i| i != m.target).map(|i| pair("influenced", i)))
            .collect(),
    }
}
