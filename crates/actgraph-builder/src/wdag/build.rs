//! Algorithm 4: the breadth-first loop over world states and the layers.

use super::{ARRIVAL, WdagBuild, WdagInfo, WdagInput, WdagState};
use crate::actions::positions::links_of;
use crate::build::link_start_and_goal;
use crate::graph::{ActionGraph, Edge, EdgeKind, Layer, LayerAction, NodeId, NodeKind};
use crate::movement::{MovementGraph, build_movement_graph, patch_movement_graph};
use actgraph_geometry::{Aabb, Obstacle, ObstacleKind, ObstacleSet, PlacedShape, Point, Pose2};
use actgraph_knowledge::wdag::ProhibitionOptions;
use actgraph_scene::scene_graph::{SceneGraphOptions, StateSet, WorldModel};
use std::collections::BTreeMap;

/// What makes two world states' obstacle sets equal: the objects switched
/// off and the extra obstacles (keep-out discs, moved objects) by bits.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
struct Signature {
    removed: Vec<String>,
    extra: Vec<(String, [u64; 3])>,
}

/// One distinct obstacle configuration with its movement graph.
struct Geo {
    sig: Signature,
    set: ObstacleSet,
    mg: MovementGraph,
}

fn bits2(p: &Point) -> [u64; 2] {
    [p.x.to_bits(), p.y.to_bits()]
}

fn bits3(p: &Pose2) -> [u64; 3] {
    [p.x.to_bits(), p.y.to_bits(), p.yaw.to_bits()]
}

/// Execution poses kept for one (configuration, action, target, target pose),
/// with their links (indices into the configuration's movement graph), and
/// the number of candidates dropped.
type Placed = (Vec<(Pose2, Vec<u32>)>, usize);

/// An action edge waiting for its head: (tail, pose, head layer, label, target, cost).
type Pending = (NodeId, Pose2, u32, String, String, f64);

/// Builds the WDAG (see the module documentation). Fails when a record's
/// label names no linked plugin or the scene graph cannot be made.
pub fn build_wdag(input: &WdagInput<'_>) -> Result<WdagBuild, String> {
    let scene = input.scene;
    let fp = &scene.robot.footprint;
    let settings = input.settings;
    let model = WorldModel::from_scene(scene, &SceneGraphOptions::default()).map_err(|e| e.to_string())?;
    let w0 = model.initial_state();
    let goal_relations = &scene.task.goal.relations;
    let goal_position = scene.task.goal.position;
    let popts = ProhibitionOptions { keep_out: input.wdag.keep_out };
    let max = input.wdag.max_world_states.max(1);
    let plugin_of = |label: &str| {
        input
            .plugins
            .get(label)
            .map_err(|e| format!("WDAG action '{label}' of {}: {e}", input.knowledge.file.display()))
    };

    let mut states = StateSet::new();
    states.insert(w0.clone());
    let mut parent: Vec<Option<u32>> = vec![None];
    let mut g = ActionGraph::default();
    let mut geos: Vec<Geo> = Vec::new();
    let mut how: Vec<String> = Vec::new();
    let mut geo_by_sig: BTreeMap<Signature, usize> = BTreeMap::new();
    let mut geo_of: Vec<usize> = Vec::new();
    let mut bases: Vec<NodeId> = Vec::new();
    let mut at_pos: BTreeMap<(u32, [u64; 2]), NodeId> = BTreeMap::new();
    let mut placed: BTreeMap<(usize, usize, u32, [u64; 3]), Placed> = BTreeMap::new();
    let mut pending: Vec<Pending> = Vec::new();
    let mut info_states: Vec<WdagState> = Vec::new();
    let (mut bound_hit, mut unexpanded) = (false, 0usize);

    let mut j = 0usize;
    while j < states.len() {
        let w = states.get(j).expect("j < len").clone();
        let layer = j as u32;
        let assoc = input.knowledge.associate(&w, &popts);
        let mut discs: Vec<[f64; 3]> = Vec::new();
        for p in &assoc.prohibitions {
            for (c, r) in plugin_of(&input.knowledge.actions[p.by].label)?.keep_out_discs(p) {
                discs.push([c.x, c.y, r]);
            }
        }
        // the obstacle configuration of W_j
        let moved = w.moved();
        let mut removed: Vec<String> = w.non_obstacles().into_iter().map(String::from).collect();
        removed.extend(moved.iter().map(|(id, _)| model.name(*id).to_string()));
        removed.sort();
        removed.dedup();
        let mut extra: Vec<(String, [u64; 3])> =
            discs.iter().enumerate().map(|(i, d)| (format!("keep_out[{i}]"), d.map(f64::to_bits))).collect();
        extra.extend(moved.iter().map(|(id, p)| (model.name(*id).to_string(), bits3(p))));
        let sig = Signature { removed, extra };
        let gi = match geo_by_sig.get(&sig) {
            Some(&i) => i,
            None => {
                let names: Vec<&str> = sig.removed.iter().map(String::as_str).collect();
                let mut extras: Vec<Obstacle> = discs
                    .iter()
                    .enumerate()
                    .map(|(i, d)| {
                        let shape = PlacedShape::Circle { center: Point::new(d[0], d[1]), radius: d[2] };
                        Obstacle::new(format!("keep_out[{i}]"), ObstacleKind::Object, shape)
                    })
                    .collect();
                for (id, _) in &moved {
                    if let Some(s) = w.placed_shape(*id) {
                        extras.push(Obstacle::new(model.name(*id), ObstacleKind::Object, s.into_owned()));
                    }
                }
                let set = input.world.without(&names).with_extra(extras);
                let (mg, made) =
                    movement_for(input, &set, &sig, parent[j].map(|p| &geos[geo_of[p as usize]]));
                how.push(made.to_string());
                geos.push(Geo { sig: sig.clone(), set, mg });
                geo_by_sig.insert(sig, geos.len() - 1);
                geos.len() - 1
            }
        };
        geo_of.push(gi);
        let geo = &geos[gi];
        let base = g.add_movement_layer(layer, &geo.mg);
        bases.push(base);
        let satisfies = w.satisfies(goal_relations);
        let linked_goal = link_start_and_goal(&mut g, layer, base, &geo.mg, &geo.set, scene, settings);
        let goal = match goal_position {
            Some(_) => linked_goal.filter(|_| satisfies),
            None if satisfies || j == 0 => {
                Some(g.add_node(scene.robot.pose.position(), layer, NodeKind::Goal))
            }
            None => None,
        };

        let mut summaries: Vec<LayerAction> = Vec::new();
        let mut vetoed = Vec::new();
        for m in &assoc.allowed {
            let a = input.knowledge.action_of(m);
            let plugin = plugin_of(&a.label)?;
            let target = model.name(m.target).to_string();
            if !plugin.wdag_allows(a, m, &w) {
                vetoed.push(format!("{} {target}", a.label));
                continue;
            }
            let (Some(pose), Some(shape)) = (w.pose(m.target), w.placed_shape(m.target)) else { continue };
            let (cands, rejected) = placed
                .entry((gi, m.action, m.target.0, bits3(&pose)))
                .or_insert_with(|| {
                    let mut kept = Vec::new();
                    let mut rejected = 0;
                    for p in plugin.wdag_execution_poses(a, &pose, &shape) {
                        let links = if geo.set.pose_free(&p, fp) {
                            links_of(&geo.set, fp, &geo.mg.points, &p, None, settings)
                        } else {
                            Vec::new()
                        };
                        if links.is_empty() {
                            rejected += 1;
                        } else {
                            kept.push((p, links));
                        }
                    }
                    (kept, rejected)
                })
                .clone();
            let mut summary = LayerAction {
                action: a.label.clone(),
                target: target.clone(),
                influenced: None,
                positions: cands.len(),
                rejected,
                colliding: 0,
                leads_to: layer,
            };
            if cands.is_empty() {
                summaries.push(summary);
                continue;
            }
            let new = input.knowledge.predict(&w, m);
            let to = if new == w {
                j
            } else if let Some(k) = states.find(&new) {
                k
            } else if states.len() < max {
                parent.push(Some(layer));
                states.insert(new).0
            } else {
                bound_hit = true;
                unexpanded += 1;
                summaries.push(summary);
                continue;
            };
            summary.leads_to = to as u32;
            for (p, links) in cands {
                let n = *at_pos.entry((layer, bits2(&p.position()))).or_insert_with(|| {
                    let n = g.add_node(p.position(), layer, NodeKind::ActionPosition);
                    for l in &links {
                        g.add_link(n, base + l);
                    }
                    n
                });
                if to == j {
                    g.add_action(n, n, &a.label, &target, a.cost);
                } else {
                    pending.push((n, p, to as u32, a.label.clone(), target.clone(), a.cost));
                }
            }
            summaries.push(summary);
        }
        let prohibited: Vec<String> = assoc
            .prohibited
            .iter()
            .map(|m| format!("{} {}", input.knowledge.action_of(m).label, model.name(m.target)))
            .collect();
        g.layers.push(Layer {
            index: layer,
            removed: w.deleted().iter().map(|d| model.name(*d).to_string()).collect(),
            goal,
            movement: geo.mg.stats,
            actions: summaries,
        });
        info_states.push(WdagState {
            layer,
            parent: parent[j],
            changes: w.changes_from(&w0),
            satisfies_goal: satisfies,
            prohibited,
            vetoed,
            keep_out: discs,
            movement_graph: gi,
        });
        j += 1;
    }

    // the heads of the action edges: the same position in the predicted state's layer
    let mut entries: Vec<Vec<NodeId>> = vec![Vec::new(); states.len()];
    entries[0].push(g.start);
    let mut dropped = 0usize;
    // links of an arrival pose per obstacle configuration (None: the footprint does not fit)
    let mut arrival_links: BTreeMap<(usize, [u64; 3]), Option<Vec<u32>>> = BTreeMap::new();
    for (from, pose, to, label, target, cost) in pending {
        let k = to as usize;
        let geo = &geos[geo_of[k]];
        let key = (to, bits2(&pose.position()));
        let node = match at_pos.get(&key) {
            Some(&n) => n,
            None => {
                let links = arrival_links.entry((geo_of[k], bits3(&pose))).or_insert_with(|| {
                    geo.set
                        .pose_free(&pose, fp)
                        .then(|| links_of(&geo.set, fp, &geo.mg.points, &pose, None, settings))
                });
                let Some(links) = links else {
                    dropped += 1;
                    continue;
                };
                let n = g.add_node(pose.position(), to, NodeKind::ActionPosition);
                for l in links.iter() {
                    g.add_link(n, bases[k] + l);
                }
                at_pos.insert(key, n);
                n
            }
        };
        if !entries[k].contains(&node) {
            entries[k].push(node);
        }
        g.add_action(from, node, &label, &target, cost);
    }
    // relation-only goals: zero-cost arrivals from the entry nodes
    let mut goal_layers = Vec::new();
    for (k, s) in info_states.iter().enumerate() {
        if !s.satisfies_goal {
            continue;
        }
        goal_layers.push(k as u32);
        let Some(gn) = g.layers[k].goal else { continue };
        if goal_position.is_some() {
            continue;
        }
        let from: &[NodeId] = if k == 0 { &entries[0][..1] } else { &entries[k] };
        if let Some(&first) = from.first() {
            g.nodes[gn as usize].position = g.nodes[first as usize].position;
        }
        for &e in from {
            g.edges.push(Edge {
                from: e,
                to: gn,
                cost: 0.0,
                kind: EdgeKind::Action,
                action: ARRIVAL.to_string(),
                target: None,
                undirected: false,
            });
        }
    }
    let obstacles = geo_of.iter().map(|&gi| geos[gi].set.clone()).collect();
    let info = WdagInfo {
        world_states: states.len(),
        max_world_states: max,
        bound_hit,
        unexpanded,
        goal_layers,
        movement_graphs: how,
        dropped_arrivals: dropped,
        states: info_states,
    };
    Ok(WdagBuild { graph: g, obstacles, world_states: states.states().to_vec(), info })
}

/// The movement graph of a new obstacle configuration: the parent's when
/// the objects switched off were no obstacles there, patched from it when
/// objects only disappeared, else built. Returns how it was made.
fn movement_for(
    input: &WdagInput<'_>,
    set: &ObstacleSet,
    sig: &Signature,
    parent: Option<&Geo>,
) -> (MovementGraph, &'static str) {
    let fp = &input.scene.robot.footprint;
    let build = || (build_movement_graph(set, fp, input.settings), "built");
    let Some(p) = parent else { return build() };
    if p.sig.extra != sig.extra || !p.sig.removed.iter().all(|r| sig.removed.binary_search(r).is_ok()) {
        return build();
    }
    let freed: Vec<Aabb> = sig
        .removed
        .iter()
        .filter(|r| p.sig.removed.binary_search(r).is_err())
        .filter_map(|r| p.set.obstacles().find(|o| o.name == *r))
        .map(|o| o.aabb)
        .collect();
    if freed.is_empty() {
        return (p.mg.clone(), "reused");
    }
    match patch_movement_graph(&p.mg, set, &freed, fp, input.settings) {
        Some(mg) => (mg, "patched"),
        None => build(),
    }
}
