//! Strategies: the cheapest way from the start into each layer's goal.

use crate::any_angle::{Link, any_angle_search};
use crate::prepared::PreparedGraph;
use crate::search::SearchGraph;
use crate::shorten::{NodeBuckets, ShortenContext, shorten_run};
use crate::taut::pull_taut;
use actgraph_builder::{ActionGraph, EdgeKind, MOVEMENT, NodeId};
use actgraph_geometry::{Footprint, ObstacleSet, Point};
use serde::Serialize;
use std::collections::BTreeMap;

/// Planner settings.
#[derive(Debug, Clone, PartialEq, serde::Deserialize, Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlanSettings {
    /// Shorten movement runs by line of sight (see [`crate::shorten`]).
    pub shorten: bool,
    /// Rounds of bend relaxation after string pulling.
    pub relax_rounds: usize,
    /// Search any-angle (Lazy Theta*, see [`crate::any_angle`]) instead of
    /// along graph edges only.
    pub any_angle: bool,
    /// Pull shortened runs taut against the obstacles, bending off the
    /// graph's nodes where the shortest path does (see [`crate::taut`]);
    /// only with `shorten`.
    pub taut: bool,
}

impl Default for PlanSettings {
    fn default() -> Self {
        Self { shorten: true, relax_rounds: 4, any_angle: true, taut: true }
    }
}

/// What a step is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StepKind {
    /// Movement of the base inside one layer (`from` -> `to`).
    Movement,
    /// An action executed `at` a position, on `target`.
    Action,
}

/// One step of a plan.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Step {
    /// Movement or action (not in the JSON report: `action` says it).
    #[serde(skip)]
    pub kind: StepKind,
    /// `movement` or the action label.
    pub action: String,
    /// Movement: where it starts.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub from: Option<[f64; 2]>,
    /// Movement: where it ends.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub to: Option<[f64; 2]>,
    /// Action: where it is executed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub at: Option<[f64; 2]>,
    /// Action: its target object.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target: Option<String>,
    /// Cost of the step.
    pub cost: f64,
    /// Layer the step starts in.
    pub layer: u32,
    /// Action with an action model: the expected reliability at its
    /// execution position (absent for movement and actions without a model).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reliability: Option<f64>,
    /// Action with an action model: the part of `cost` for its
    /// reliability, `lambda (1 - r)` (`docs/hri.md`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reliability_cost: Option<f64>,
    /// Action: the objects bound to its roles, role name to object id
    /// (empty for movement).
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub objects: BTreeMap<String, String>,
}

/// One strategy: the cheapest way into one goal layer.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Strategy {
    /// 1-based id (1 = the initial layer alone).
    pub id: usize,
    /// Whether the goal is reachable.
    pub feasible: bool,
    /// Sum of the step costs, or None when infeasible.
    pub cost: Option<f64>,
    /// What changed in the world on the way (`person1 removed`).
    pub state_changes: Vec<String>,
    /// The steps, chaining from the start to the goal.
    pub steps: Vec<Step>,
    /// The goal layer.
    pub layer: u32,
    /// Whether the footprint fits at every node of the plan (false only
    /// with `--method association`, whose execution positions are unchecked).
    pub collision_free: bool,
}

fn xy(p: &Point) -> [f64; 2] {
    [round6(p.x), round6(p.y)]
}

/// Rounds to micrometres so the JSON output is stable and readable.
pub fn round6(v: f64) -> f64 {
    (v * 1e6).round() / 1e6
}

/// Plans every strategy with one search from the start. `layer_sets[k]` is
/// the obstacle set of layer `k` (for shortening).
pub fn plan_strategies(
    g: &ActionGraph,
    layer_sets: &[&ObstacleSet],
    footprint: &Footprint,
    settings: &PlanSettings,
) -> Vec<Strategy> {
    plan_on(g, SearchGraph::new(g), |layer| NodeBuckets::new(g, layer), layer_sets, footprint, settings)
}

/// [`plan_strategies`] on `g`, a graph that `prepared` was made from with
/// nodes and edges appended (one query's start and goal, linked): the
/// prepared search graph and node buckets are extended by the appended
/// part instead of built again, and the strategies are the same as
/// [`plan_strategies`]`(g, ...)` gives.
pub fn plan_strategies_prepared(
    prepared: &PreparedGraph,
    g: &ActionGraph,
    layer_sets: &[&ObstacleSet],
    footprint: &Footprint,
    settings: &PlanSettings,
) -> Vec<Strategy> {
    let sg = prepared.extended_search(g);
    plan_on(g, sg, |layer| prepared.extended_buckets(g, layer), layer_sets, footprint, settings)
}

/// The planning of [`plan_strategies`] with its search graph given and its
/// node buckets made by `bucket` (each layer's when first needed).
fn plan_on(
    g: &ActionGraph,
    sg: SearchGraph,
    bucket: impl Fn(u32) -> NodeBuckets,
    layer_sets: &[&ObstacleSet],
    footprint: &Footprint,
    settings: &PlanSettings,
) -> Vec<Strategy> {
    // one search for every goal layer; a single goal gets A*
    let goals: Vec<u32> = g.layers.iter().filter_map(|l| l.goal).collect();
    let target = match goals.as_slice() {
        [one] => Some((*one, g.nodes[*one as usize].position)),
        _ => None,
    };
    let tree = settings.any_angle.then(|| any_angle_search(g, &sg, g.start, target, layer_sets, footprint));
    let sp = (!settings.any_angle).then(|| sg.dijkstra(g.start));
    // node buckets per layer, built the first time a run of that layer is shortened
    let buckets: Vec<std::cell::OnceCell<NodeBuckets>> =
        (0..layer_sets.len()).map(|_| Default::default()).collect();
    let mut out = Vec::new();
    for (k, layer) in g.layers.iter().enumerate() {
        let id = k + 1;
        let infeasible = Strategy {
            id,
            feasible: false,
            cost: None,
            state_changes: layer.removed.iter().map(|r| format!("{r} removed")).collect(),
            steps: Vec::new(),
            layer: layer.index,
            collision_free: true,
        };
        let Some(goal) = layer.goal else {
            out.push(infeasible);
            continue;
        };
        let path: Option<Vec<(u32, NodeId, NodeId)>> = match (&tree, &sp) {
            (Some(t), _) => t.chain_to(goal).map(|c| {
                c.into_iter()
                    .map(|(u, v, l)| match l {
                        Link::Action(e) => (e, u, v),
                        _ => (u32::MAX, u, v),
                    })
                    .collect()
            }),
            (None, Some(sp)) => sp.edges_to(g, goal),
            (None, None) => None,
        };
        let Some(path) = path else {
            out.push(infeasible);
            continue;
        };
        let collision_free =
            !path.iter().any(|&(_, u, v)| g.nodes[u as usize].collides || g.nodes[v as usize].collides);
        let mut steps = Vec::new();
        let mut run: Vec<NodeId> = Vec::new();
        let mut run_layer = 0;
        let flush = |run: &mut Vec<NodeId>, layer: u32, steps: &mut Vec<Step>| {
            if run.len() < 2 {
                run.clear();
                return;
            }
            let pos = |n: &NodeId| g.nodes[*n as usize].position;
            let kept: Vec<Point> = if settings.shorten {
                let buckets = buckets[layer as usize].get_or_init(|| bucket(layer));
                let obstacles = layer_sets[layer as usize];
                let ctx = ShortenContext { graph: g, obstacles, footprint, buckets };
                let mut kept: Vec<Point> =
                    shorten_run(run, &ctx, settings.relax_rounds).iter().map(pos).collect();
                if settings.taut {
                    pull_taut(&mut kept, obstacles, footprint);
                }
                kept
            } else {
                run.iter().map(pos).collect()
            };
            for w in kept.windows(2) {
                let (a, b) = (w[0], w[1]);
                steps.push(Step {
                    kind: StepKind::Movement,
                    action: MOVEMENT.into(),
                    from: Some(xy(&a)),
                    to: Some(xy(&b)),
                    at: None,
                    target: None,
                    cost: round6((b - a).norm()),
                    layer,
                    reliability: None,
                    reliability_cost: None,
                    objects: BTreeMap::new(),
                });
            }
            run.clear();
        };
        for (e, u, v) in path {
            let pu = g.nodes[u as usize].position;
            if e != u32::MAX && g.edges[e as usize].kind == EdgeKind::Arrival {
                // into a relation-only goal node: no step of the plan
                flush(&mut run, run_layer, &mut steps);
            } else if e != u32::MAX && g.edges[e as usize].kind == EdgeKind::Action {
                let edge = &g.edges[e as usize];
                flush(&mut run, run_layer, &mut steps);
                steps.push(Step {
                    kind: StepKind::Action,
                    action: edge.action.to_string(),
                    from: None,
                    to: None,
                    at: Some(xy(&pu)),
                    target: edge.target.clone(),
                    cost: round6(edge.cost),
                    layer: g.nodes[u as usize].layer,
                    reliability: edge.reliability.map(|r| round6(r.value)),
                    reliability_cost: edge.reliability.map(|r| round6(r.cost)),
                    objects: edge
                        .objects
                        .iter()
                        .flat_map(|o| o.iter())
                        .map(|(r, id)| (r.to_string(), id.to_string()))
                        .collect(),
                });
            } else {
                let l = g.nodes[u as usize].layer;
                if run.is_empty() || l != run_layer {
                    flush(&mut run, run_layer, &mut steps);
                    run.push(u);
                    run_layer = l;
                }
                run.push(v);
            }
        }
        flush(&mut run, run_layer, &mut steps);
        let cost = round6(steps.iter().map(|s| s.cost).sum());
        out.push(Strategy { id, feasible: true, cost: Some(cost), steps, collision_free, ..infeasible });
    }
    out
}

/// The id of the cheapest feasible strategy (the first of equals).
pub fn best_strategy(strategies: &[Strategy]) -> Option<usize> {
    strategies
        .iter()
        .filter(|s| s.feasible)
        .min_by(|a, b| {
            a.cost.unwrap_or(f64::INFINITY).total_cmp(&b.cost.unwrap_or(f64::INFINITY)).then(a.id.cmp(&b.id))
        })
        .map(|s| s.id)
}
