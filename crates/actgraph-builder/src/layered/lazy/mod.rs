//! The goal-directed, lazy search over world states (issue 15): A\* over
//! *(world state, robot position)* pairs, ordered by the cost so far plus
//! the admissible [`bound::LowerBound`], that builds a state's layer (its
//! association, obstacle configuration, movement graph, execution
//! positions) only when the search first expands that state.
//!
//! The robot is at the start in `W_0` and, after an action, at the
//! execution position it was taken from. Expanding a pair runs one
//! Dijkstra over the state's movement graph from the robot's position
//! (cached per configuration and position: most states share a
//! configuration, because objects carried or lying on tables are no
//! obstacles), and relaxes, for every execution position of every
//! state-changing match, the pair *(predicted state, that position)* at
//! `path + action cost`. A goal state adds a terminal at the cost of the
//! way to the goal position (0 without one). The first terminal taken
//! from the queue ends the search: optimal in the search's metric (the
//! movement graph's edge lengths and the links, as in the action graph)
//! with weight 1, at most `weight` times the optimum with a larger one.
//! Pairs reached again at a lower cost are re-opened, so optimality needs
//! only the bound's admissibility (`docs/wdag.md`).
//!
//! What it returns is the sequence of world states of the best plan;
//! [`super::expand`] then builds the action graph of exactly those states
//! (with the configurations made here), and the planner plans on it as on
//! any action graph.

pub(crate) mod bound;

use super::configuration::{Configuration, Made, configuration_of, movement_for};
use super::placement::PlacementCache;
use super::positions::links_of;
use super::{BuildError, BuildInput, Policy, SearchReport, StopReason};
use crate::movement::link_candidates;
use actgraph_geometry::{Disc, Point, Pose2};
use actgraph_knowledge::ProhibitionSettings;
use actgraph_scene::scene_graph::{ObjectId, StateSet, WorldModel, WorldState};
use bound::{LowerBound, StateBound};
use std::cmp::Reverse;
use std::collections::{BTreeMap, BTreeSet, BinaryHeap, HashMap};
use std::sync::Arc;
use std::time::Instant;

/// What the search found.
pub(crate) struct Found {
    /// The world states of the plan, `W_0` first (None: no plan).
    pub(crate) path: Option<Vec<WorldState>>,
    /// The world states of the other plans within the margin.
    pub(crate) alternatives: Vec<Vec<WorldState>>,
    /// The numbers for the report.
    pub(crate) report: SearchReport,
    /// The obstacle configurations made, with how each was made.
    pub(crate) configs: Vec<(Configuration, Made)>,
    /// The world model the states belong to.
    pub(crate) model: Arc<WorldModel>,
}

/// One state-changing match of an expanded state.
struct Successor {
    to: u32,
    /// The match's action (index into the knowledge's actions) and target.
    action: usize,
    target: ObjectId,
    cost: f64,
    /// Execution positions (nodes of the state's layer graph), each with
    /// the reliability term of its action's cost (0 without an action model).
    positions: Vec<(Pose2, f64)>,
}

/// What is known about an expanded world state.
struct Expanded {
    config: usize,
    successors: Vec<Successor>,
    /// The layer's own nodes beyond the movement graph, by position: the
    /// execution nodes (the first match to place a position there makes the
    /// node, as in the action graph), the start (in `W_0`), the goal.
    node_at: HashMap<[u64; 2], u32>,
    /// The index of the first of the layer's own nodes (after the movement graph's).
    first_own: u32,
    /// The start node (`W_0` only) and the goal-position node.
    start: Option<u32>,
    goal_node: Option<u32>,
    /// The layer's own nodes' edges, as linked in the action graph (with
    /// the configuration's movement graph: what a path inside the layer
    /// may pass through).
    graph: OwnEdges,
    goal: bool,
}

/// One search pair.
struct Pair {
    state: u32,
    pose: Pose2,
    g: f64,
    h: f64,
    depth: u32,
    parent: u32,
    /// The `g` it was last expanded at (infinite: never).
    expanded_at: f64,
    is_start: bool,
}

const NONE: u32 = u32::MAX;

/// At most this many of the states expanded within the margin go into the
/// graph beside the plans' own states (each is a layer the planner
/// searches; tasks with many interchangeable items have hundreds).
const MAX_MARGIN_STATES: usize = 64;

/// The exact bits of a position.
fn bits2(p: &Point) -> [u64; 2] {
    [p.x.to_bits(), p.y.to_bits()]
}

/// A heap key: costs are >= 0, so their bits order like them; among equal
/// `f` the deeper pair (larger `g`) first, then the older.
fn key(f: f64, g: f64, terminal: bool, id: u32) -> Reverse<(u64, u64, bool, u32)> {
    Reverse((f.max(0.0).to_bits(), u64::MAX - g.max(0.0).to_bits(), !terminal, id))
}

/// Adjacency of a configuration's movement graph (CSR), for Dijkstra.
struct Adjacency {
    start: Vec<u32>,
    to: Vec<(u32, f64)>,
}

impl Adjacency {
    /// The movement graph's edges, each its length.
    fn new(points: &[Point], edges: &[(u32, u32, crate::movement::MoveEdgeKind)]) -> Self {
        Self::undirected(points, edges.iter().map(|&(a, b, _)| (a, b)))
    }

    /// Undirected edges between `points`, each its length.
    fn undirected(points: &[Point], edges: impl Iterator<Item = (u32, u32)> + Clone) -> Self {
        let n = points.len();
        let mut deg = vec![0u32; n + 1];
        for (a, b) in edges.clone() {
            deg[a as usize] += 1;
            deg[b as usize] += 1;
        }
        let mut start = vec![0u32; n + 1];
        for i in 0..n {
            start[i + 1] = start[i] + deg[i];
        }
        let mut fill = start.clone();
        let mut to = vec![(0u32, 0.0); start[n] as usize];
        for (a, b) in edges {
            let len = (points[b as usize] - points[a as usize]).norm();
            to[fill[a as usize] as usize] = (b, len);
            fill[a as usize] += 1;
            to[fill[b as usize] as usize] = (a, len);
            fill[b as usize] += 1;
        }
        Self { start, to }
    }

    /// Its arcs out of node `v`.
    fn out(&self, v: u32) -> &[Arc64] {
        &self.to[self.start[v as usize] as usize..self.start[v as usize + 1] as usize]
    }

    /// Distances from the seeds `(node, cost)` to every node.
    fn dijkstra(&self, seeds: impl IntoIterator<Item = (u32, f64)>) -> Vec<f64> {
        dijkstra(self.start.len() - 1, seeds, |v, visit| self.out(v).iter().for_each(|&(u, l)| visit(u, l)))
    }
}

/// An edge to a node with its length.
type Arc64 = (u32, f64);

/// Distances from the seeds `(node, cost)` to each of `n` nodes; `arcs(v,
/// visit)` calls `visit(u, length)` for every arc out of `v`.
fn dijkstra(
    n: usize,
    seeds: impl IntoIterator<Item = (u32, f64)>,
    arcs: impl Fn(u32, &mut dyn FnMut(u32, f64)),
) -> Vec<f64> {
    let mut dist = vec![f64::INFINITY; n];
    let mut heap = BinaryHeap::new();
    for (v, c) in seeds {
        if c < dist[v as usize] {
            dist[v as usize] = c;
            heap.push(Reverse((c.to_bits(), v)));
        }
    }
    while let Some(Reverse((bits, v))) = heap.pop() {
        let d = f64::from_bits(bits);
        if d > dist[v as usize] {
            continue;
        }
        arcs(v, &mut |u, len| {
            let nd = d + len;
            if nd < dist[u as usize] {
                dist[u as usize] = nd;
                heap.push(Reverse((nd.to_bits(), u)));
            }
        });
    }
    dist
}

/// A layer's own nodes (execution nodes, start, goal) and their links:
/// node `first + i` is own node `i`; movement nodes come before.
struct OwnEdges {
    first: u32,
    /// Per own node: its neighbours (movement or own nodes) and lengths.
    own: Vec<Vec<(u32, f64)>>,
    /// Per movement node with links to own nodes: those, with lengths.
    into: HashMap<u32, Vec<(u32, f64)>>,
}

impl OwnEdges {
    /// Distances from the seeds over the movement graph `base` and these edges.
    fn dijkstra(&self, base: &Adjacency, seeds: impl IntoIterator<Item = (u32, f64)>) -> Vec<f64> {
        let n = self.first as usize + self.own.len();
        dijkstra(n, seeds, |v, visit| {
            let arcs: (&[Arc64], &[Arc64]) = if v < self.first {
                (base.out(v), self.into.get(&v).map_or(&[][..], Vec::as_slice))
            } else {
                (&self.own[(v - self.first) as usize], &[])
            };
            arcs.0.iter().chain(arcs.1).for_each(|&(u, l)| visit(u, l));
        })
    }
}

/// The state of one search.
struct Search<'a, 'i> {
    input: &'a BuildInput<'i>,
    policy: Policy,
    bound: LowerBound,
    states: StateSet,
    bounds: Vec<Option<StateBound>>,
    expanded: Vec<Option<Expanded>>,
    configs: Vec<(Configuration, Made)>,
    config_by_signature: BTreeMap<super::configuration::Signature, usize>,
    /// The movement graph of each configuration as adjacency lists.
    adjacency: Vec<Adjacency>,
    placements: PlacementCache,
    distances: HashMap<(u32, [u64; 2], bool), Arc<Vec<f64>>>,
    pairs: Vec<Pair>,
    pair_of: HashMap<(u32, [u64; 2]), u32>,
    goal_cost: Vec<f64>,
    heap: BinaryHeap<Reverse<(u64, u64, bool, u32)>>,
    states_expanded: usize,
    pairs_expanded: usize,
    /// Matches that had no free execution position, `(action, target)`.
    no_position: BTreeSet<(usize, ObjectId)>,
}

/// Runs the search (see the module documentation).
pub(crate) fn search(input: &BuildInput<'_>, policy: Policy) -> Result<Found, BuildError> {
    let t0 = Instant::now();
    let model: Arc<WorldModel> = WorldModel::from_scene(input.scene, &input.states.scene_graph)?;
    let bound = LowerBound::new(input, &model)?;
    let w0 = model.initial_state();
    let weight = input.states.weight.max(1.0);
    let mut s = Search {
        input,
        policy,
        bound,
        states: StateSet::new(),
        bounds: Vec::new(),
        expanded: Vec::new(),
        configs: Vec::new(),
        config_by_signature: BTreeMap::new(),
        adjacency: Vec::new(),
        placements: PlacementCache::default(),
        distances: HashMap::new(),
        pairs: Vec::new(),
        pair_of: HashMap::new(),
        goal_cost: Vec::new(),
        heap: BinaryHeap::new(),
        states_expanded: 0,
        pairs_expanded: 0,
        no_position: BTreeSet::new(),
    };
    s.states.insert(w0);
    s.bounds.push(None);
    s.expanded.push(None);
    let start = input.scene.robot.pose;
    let h0 = s.h(0, &start.position());
    let mut stopped: Option<StopReason> = None;
    let mut best: Option<(f64, u32)> = None;
    if let Some(h0) = h0 {
        s.pairs.push(Pair {
            state: 0,
            pose: start,
            g: 0.0,
            h: h0,
            depth: 0,
            parent: NONE,
            expanded_at: f64::INFINITY,
            is_start: true,
        });
        s.goal_cost.push(f64::INFINITY);
        s.heap.push(key(weight * h0, 0.0, false, 0));
    }
    let budget = input.states.time_budget_ms.map(std::time::Duration::from_millis);
    let max_states = input.states.max_world_states.max(1);
    let mut done: Option<u32> = None;
    // after the best plan, the plans within the margin of it (weight 1 only)
    let margin = if weight == 1.0 { input.states.alternatives_margin.max(0.0) } else { 0.0 };
    let mut limit: Option<f64> = None;
    let mut alternatives: Vec<u32> = Vec::new();
    let mut pops = 0usize;
    while let Some(Reverse((f_bits, _, not_terminal, id))) = s.heap.pop() {
        pops += 1;
        if limit.is_some_and(|l| f64::from_bits(f_bits) > l) {
            break;
        }
        if pops.is_multiple_of(32)
            && let Some(b) = budget
            && t0.elapsed() >= b
        {
            if done.is_none() {
                stopped = Some(StopReason::TimeBudget);
                s.heap.push(key(f64::from_bits(f_bits), 0.0, !not_terminal, id));
            }
            break;
        }
        if !not_terminal {
            // current when its cost is the pair's present way to the goal
            let p = &s.pairs[id as usize];
            if (p.g + s.goal_cost[id as usize]).to_bits() != f_bits {
                continue;
            }
            if done.is_some() {
                alternatives.push(id);
                continue;
            }
            done = Some(id);
            if margin > 0.0 {
                limit = Some(f64::from_bits(f_bits) * (1.0 + margin) + 1e-9);
                continue;
            }
            break;
        }
        let p = &s.pairs[id as usize];
        if p.g >= p.expanded_at {
            continue;
        }
        let state = p.state as usize;
        if s.expanded[state].is_none() {
            if s.states_expanded >= max_states {
                if done.is_none() {
                    stopped = Some(StopReason::MaxWorldStates);
                    s.heap.push(key(f64::from_bits(f_bits), 0.0, false, id));
                }
                break;
            }
            let e = s.expand_state(state)?;
            s.expanded[state] = Some(e);
            s.states_expanded += 1;
        }
        s.expand_pair(id, weight, &mut best, limit)?;
    }
    let lower_bound = match (done, stopped) {
        // with weight 1 the plan found is the optimum; with a larger weight
        // it is not, and the least unweighted g + h still open bounds it
        (Some(_), _) if weight > 1.0 => Some(s.open_lower_bound(best.map(|b| b.0))),
        (Some(_), _) => best.map(|b| b.0),
        (None, Some(_)) => Some(s.open_lower_bound(best.map(|b| b.0))),
        (None, None) => None,
    };
    let chosen = match (done, stopped) {
        (Some(id), _) => Some(id),
        (None, Some(_)) if input.states.anytime => best.map(|b| b.1),
        _ => None,
    };
    let path = chosen.map(|id| s.states_of(id));
    let mut alternatives: Vec<Vec<WorldState>> = alternatives.iter().map(|&id| s.states_of(id)).collect();
    // and every state the search expanded within the margin: a plan that
    // reaches one of their pairs by a dearer way is not kept as a chain,
    // but its states are in the graph, for the shortening to choose from
    if let Some(l) = limit {
        let mut within: Vec<u32> = s
            .pairs
            .iter()
            .filter(|p| p.expanded_at.is_finite() && p.expanded_at + p.h <= l)
            .map(|p| p.state)
            .collect();
        within.sort_unstable();
        within.dedup();
        within.truncate(MAX_MARGIN_STATES);
        alternatives.push(
            within.iter().map(|&j| s.states.get(j as usize).expect("a generated state").clone()).collect(),
        );
    }
    let report = SearchReport {
        search: "goal-directed",
        weight,
        states_expanded: s.states_expanded,
        states_generated: s.states.len(),
        pairs_expanded: s.pairs_expanded,
        layers_built: s.configs.len(),
        cost: chosen.and(best.map(|b| b.0)),
        alternatives: alternatives.len(),
        lower_bound,
        stopped_by: stopped,
        bound_sums_actions: s.bound.sums(),
        bound_uses_actions: s.bound.uses_actions(),
        why_no_plan: (done.is_none() && stopped.is_none()).then(|| s.why_no_plan(&model)),
        time_ms: t0.elapsed().as_secs_f64() * 1e3,
    };
    Ok(Found { path, alternatives, report, configs: s.configs, model })
}

impl Search<'_, '_> {
    /// Why the search ended without a plan (see [`super::explain`]).
    /// Read off the search's own records once it is over: a match was
    /// reached when the robot got to one of its positions, i.e. a pair
    /// stands there in the state it leads to, or the bound found that
    /// state a dead end when the robot got there (no pair is made then).
    fn why_no_plan(&self, model: &WorldModel) -> String {
        let dead_end = |to: u32| self.bounds[to as usize].as_ref().is_some_and(|b| !b.reachable);
        let mut reached_states: BTreeSet<u32> = self.pairs.iter().map(|p| p.state).collect();
        reached_states.insert(0);
        let mut reached_matches = BTreeSet::new();
        for succ in self.expanded.iter().flatten().flat_map(|e| &e.successors) {
            let there =
                |(pose, _): &(Pose2, f64)| self.pair_of.contains_key(&(succ.to, bits2(&pose.position())));
            if succ.positions.iter().any(there) || dead_end(succ.to) {
                reached_matches.insert((succ.action, succ.target));
                reached_states.insert(succ.to);
            }
        }
        let out_of_reach: BTreeSet<(usize, ObjectId)> = self
            .expanded
            .iter()
            .flatten()
            .flat_map(|e| &e.successors)
            .map(|succ| (succ.action, succ.target))
            .filter(|m| !reached_matches.contains(m))
            .collect();
        let reached: Vec<WorldState> = reached_states
            .iter()
            .map(|&j| self.states.get(j as usize).expect("a generated state").clone())
            .collect();
        let explored = super::explain::Explored {
            reached: &reached,
            no_position: &self.no_position,
            out_of_reach: &out_of_reach,
        };
        super::explain::why_no_plan(self.input, model, &explored)
    }

    /// The lower bound at `(state, p)`; None when the goal cannot be reached.
    fn h(&mut self, state: usize, p: &Point) -> Option<f64> {
        if self.bounds[state].is_none() {
            let w = self.states.get(state).expect("a generated state");
            self.bounds[state] = Some(self.bound.of_state(w));
        }
        let b = self.bounds[state].as_ref().expect("just computed");
        b.reachable.then(|| b.at(p, self.input.scene.task.goal.position.as_ref()))
    }

    /// The smallest `g + h` over the open pairs and the incumbent: what
    /// any plan still costs at least when the search stops early.
    fn open_lower_bound(&self, incumbent: Option<f64>) -> f64 {
        let mut lb = incumbent.unwrap_or(f64::INFINITY);
        for Reverse((_, _, not_terminal, id)) in &self.heap {
            let p = &self.pairs[*id as usize];
            let f = if *not_terminal { p.g + p.h } else { p.g + self.goal_cost[*id as usize] };
            if *not_terminal && p.g >= p.expanded_at {
                continue;
            }
            lb = lb.min(f);
        }
        lb
    }

    /// The world states along the parents of pair `id`, `W_0` first.
    fn states_of(&self, id: u32) -> Vec<WorldState> {
        let mut chain = Vec::new();
        let mut cur = id;
        while cur != NONE {
            let s = self.pairs[cur as usize].state;
            if chain.last() != Some(&s) {
                chain.push(s);
            }
            cur = self.pairs[cur as usize].parent;
        }
        chain.reverse();
        chain.iter().map(|&s| self.states.get(s as usize).expect("a generated state").clone()).collect()
    }

    /// The configuration of a state with its keep-out discs: found by
    /// signature or made (patched from the initial configuration).
    fn configuration(&mut self, w: &WorldState, discs: &[Disc]) -> usize {
        let pending = configuration_of(self.input, w, discs);
        if let Some(&c) = self.config_by_signature.get(&pending.signature) {
            return c;
        }
        let (movement, how) = movement_for(self.input, &pending, self.configs.first().map(|c| &c.0));
        let c = self.configs.len();
        self.config_by_signature.insert(pending.signature.clone(), c);
        self.adjacency.push(Adjacency::new(&movement.points, &movement.edges));
        self.configs.push((Configuration { signature: pending.signature, set: pending.set, movement }, how));
        c
    }

    /// Builds the layer of state `j`: association, configuration, the
    /// execution positions of its matches and the states they lead to.
    fn expand_state(&mut self, j: usize) -> Result<Expanded, BuildError> {
        let input = self.input;
        let k = input.knowledge;
        let w = self.states.get(j).expect("a generated state").clone();
        let options = ProhibitionSettings { keep_out: input.states.keep_out };
        let assoc = k.associate(&w, &input.capabilities, input.plugins, &options)?;
        let mut discs = Vec::new();
        for p in &assoc.prohibitions {
            discs.extend(k.plugin_of(&k.actions[p.by], input.plugins)?.keep_out_discs(p));
        }
        let ci = self.configuration(&w, &discs);
        let mut successors = Vec::new();
        let mut own: Vec<(Point, Vec<u32>)> = Vec::new();
        let mut node_at: HashMap<[u64; 2], u32> = HashMap::new();
        for m in &assoc.allowed {
            let action = k.action_of(m);
            let plugin = k.plugin_of(action, input.plugins)?;
            let (Some(pose), Some(shape)) = (w.pose(m.target), w.placed_shape(m.target)) else { continue };
            let config = (ci, &self.configs[ci].0);
            let placed =
                self.placements.get(input, config, plugin, &w, m, (pose, &shape), self.policy.feasibility);
            let n_movement = self.configs[ci].0.movement.points.len() as u32;
            for p in &placed.kept {
                let at = bits2(&p.pose.position());
                if let std::collections::hash_map::Entry::Vacant(v) = node_at.entry(at) {
                    v.insert(n_movement + own.len() as u32);
                    own.push((p.pose.position(), p.links.clone()));
                }
            }
            if placed.kept.is_empty() {
                self.no_position.insert((m.action, m.target));
                continue;
            }
            let change = k.change(&w, m, input.plugins)?;
            if change.is_empty() {
                continue;
            }
            let next = w.apply(&change);
            if next == w {
                continue;
            }
            let to = match self.states.find(&next) {
                Some(i) => i,
                None => {
                    let (i, _) = self.states.insert(next);
                    self.bounds.push(None);
                    self.expanded.push(None);
                    i
                }
            };
            let positions = placed.kept.iter().map(|p| (p.pose, p.penalty)).collect();
            successors.push(Successor {
                to: to as u32,
                action: m.action,
                target: m.target,
                cost: action.cost,
                positions,
            });
        }
        // the start (W_0) and the goal position, linked as the action graph links them
        let config = &self.configs[ci].0;
        let (set, mg, fp, k_links) =
            (&config.set, &config.movement, &input.scene.robot.footprint, input.settings.link_k);
        let n_movement = mg.points.len() as u32;
        let start_pos = input.scene.robot.pose.position();
        let mut extra_edges: Vec<(u32, u32)> = Vec::new();
        let start = (j == 0).then(|| {
            let s = n_movement + own.len() as u32;
            let links = link_candidates(set, fp, &mg.points, &start_pos, k_links)
                .into_iter()
                .map(|(i, _)| i)
                .collect();
            own.push((start_pos, links));
            s
        });
        let goal_node = input.scene.task.goal.position.map(|goal| {
            let g = n_movement + own.len() as u32;
            let links =
                link_candidates(set, fp, &mg.points, &goal, k_links).into_iter().map(|(i, _)| i).collect();
            own.push((goal, links));
            if let Some(s) = start
                && set.sweep_free(&start_pos, &goal, fp)
            {
                extra_edges.push((s, g));
            }
            g
        });
        for (i, (_, links)) in own.iter().enumerate() {
            extra_edges.extend(links.iter().map(|&l| (n_movement + i as u32, l)));
        }
        let position =
            |v: u32| if v < n_movement { mg.points[v as usize] } else { own[(v - n_movement) as usize].0 };
        let mut graph =
            OwnEdges { first: n_movement, own: vec![Vec::new(); own.len()], into: HashMap::new() };
        for &(a, b) in &extra_edges {
            let len = (position(a) - position(b)).norm();
            for (x, y) in [(a, b), (b, a)] {
                if x >= n_movement {
                    graph.own[(x - n_movement) as usize].push((y, len));
                } else {
                    graph.into.entry(x).or_default().push((y, len));
                }
            }
        }
        Ok(Expanded {
            config: ci,
            successors,
            first_own: n_movement,
            node_at,
            start,
            goal_node,
            graph,
            goal: w.satisfies_goal(&input.scene.task.goal),
        })
    }

    /// The distances from pair `id`'s position to the layer's own nodes
    /// (execution nodes, start, goal; index minus `first_own`) over its
    /// state's layer graph (None: the robot cannot be there).
    fn distances_of(&mut self, id: u32) -> Option<Arc<Vec<f64>>> {
        let p = &self.pairs[id as usize];
        let e = self.expanded[p.state as usize].as_ref().expect("an expanded state");
        let pos = p.pose.position();
        let cache_key = (p.state, bits2(&pos), p.is_start);
        if let Some(d) = self.distances.get(&cache_key) {
            return Some(d.clone());
        }
        let input = self.input;
        let config = &self.configs[e.config].0;
        let (set, mg, fp) = (&config.set, &config.movement, &input.scene.robot.footprint);
        let seeds: Vec<(u32, f64)> = if p.is_start {
            vec![(e.start.expect("W_0 has the start"), 0.0)]
        } else if let Some(&n) = e.node_at.get(&bits2(&pos)) {
            vec![(n, 0.0)]
        } else {
            // an arrival node of its own: one-way links out of it
            if !set.pose_free(&p.pose, fp) {
                return None;
            }
            links_of(set, fp, &mg.points, &p.pose, None, input.settings)
                .into_iter()
                .map(|l| (l, (mg.points[l as usize] - pos).norm()))
                .collect()
        };
        // only the distances to the layer's own nodes are ever read: keep those
        let mut all = e.graph.dijkstra(&self.adjacency[e.config], seeds);
        let d = Arc::new(all.split_off(e.first_own as usize));
        self.distances.insert(cache_key, d.clone());
        Some(d)
    }

    /// The cost from pair `id` to the goal position in its state (0 without
    /// one), or None when it cannot be reached.
    fn to_goal(&self, id: u32, dist: &[f64]) -> Option<f64> {
        let p = &self.pairs[id as usize];
        let e = self.expanded[p.state as usize].as_ref().expect("an expanded state");
        match e.goal_node {
            None => Some(0.0),
            Some(g) => {
                let d = dist[(g - e.first_own) as usize];
                d.is_finite().then_some(d)
            }
        }
    }

    /// Expands pair `id`: its terminal when its state is a goal, and a
    /// pair per execution position of every state-changing match.
    fn expand_pair(
        &mut self,
        id: u32,
        weight: f64,
        best: &mut Option<(f64, u32)>,
        limit: Option<f64>,
    ) -> Result<(), BuildError> {
        self.pairs_expanded += 1;
        let g = self.pairs[id as usize].g;
        self.pairs[id as usize].expanded_at = g;
        let Some(dist) = self.distances_of(id) else { return Ok(()) };
        let p = &self.pairs[id as usize];
        let (state, depth) = (p.state as usize, p.depth);
        let e = self.expanded[state].as_ref().expect("an expanded state");
        if e.goal
            && let Some(c) = self.to_goal(id, &dist)
            && (best.is_none_or(|b| g + c < b.0) || limit.is_some_and(|l| g + c <= l))
        {
            if best.is_none_or(|b| g + c < b.0) {
                *best = Some((g + c, id));
            }
            self.goal_cost[id as usize] = c;
            self.heap.push(key(g + c, g, true, id));
        }
        if self.policy.max_depth.is_some_and(|d| depth >= d) {
            return Ok(());
        }
        let mut relax: Vec<(u32, Pose2, f64)> = Vec::new();
        for succ in &e.successors {
            for (pose, penalty) in &succ.positions {
                let node = e.node_at[&bits2(&pose.position())];
                let d = dist[(node - e.first_own) as usize];
                if d.is_finite() {
                    relax.push((succ.to, *pose, g + d + succ.cost + penalty));
                }
            }
        }
        for (to, pose, g2) in relax {
            let k = (to, bits2(&pose.position()));
            let child = match self.pair_of.get(&k) {
                Some(&c) => {
                    if g2 >= self.pairs[c as usize].g {
                        continue;
                    }
                    c
                }
                None => {
                    let Some(h) = self.h(to as usize, &pose.position()) else { continue };
                    let c = self.pairs.len() as u32;
                    self.pairs.push(Pair {
                        state: to,
                        pose,
                        g: f64::INFINITY,
                        h,
                        depth: depth + 1,
                        parent: NONE,
                        expanded_at: f64::INFINITY,
                        is_start: false,
                    });
                    self.goal_cost.push(f64::INFINITY);
                    self.pair_of.insert(k, c);
                    c
                }
            };
            let q = &mut self.pairs[child as usize];
            q.g = g2;
            q.parent = id;
            q.depth = depth + 1;
            q.expanded_at = f64::INFINITY;
            let f = g2 + weight * q.h;
            self.heap.push(key(f, g2, false, child));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_heap_takes_the_least_f_then_the_deeper_pair_then_a_terminal() {
        let mut heap = BinaryHeap::new();
        heap.push(key(5.0, 1.0, false, 0));
        heap.push(key(4.0, 1.0, false, 1));
        heap.push(key(4.0, 3.0, false, 2));
        heap.push(key(4.0, 3.0, true, 3));
        let order: Vec<u32> = std::iter::from_fn(|| heap.pop().map(|Reverse(k)| k.3)).collect();
        // f 4 first; among them g 3 before g 1; a terminal before a pair of equal f and g
        assert_eq!(order, [3, 2, 1, 0]);
    }

    #[test]
    fn dijkstra_on_the_adjacency_gives_path_lengths() {
        // a unit square 0-1-2-3 with a diagonal 0-2, and an island 4
        let points = [
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(1.0, 1.0),
            Point::new(0.0, 1.0),
            Point::new(5.0, 5.0),
        ];
        let adj = Adjacency::undirected(&points, [(0, 1), (1, 2), (2, 3), (3, 0), (0, 2)].into_iter());
        let d = adj.dijkstra([(0, 0.0)]);
        assert_eq!(d[0], 0.0);
        assert!((d[1] - 1.0).abs() < 1e-12 && (d[3] - 1.0).abs() < 1e-12);
        assert!((d[2] - 2f64.sqrt()).abs() < 1e-12, "the diagonal");
        assert!(d[4].is_infinite(), "the island is not reached");
        // a seed with a cost starts there at that cost
        let d = adj.dijkstra([(2, 0.5)]);
        assert!((d[0] - (0.5 + 2f64.sqrt())).abs() < 1e-12);
    }
}
