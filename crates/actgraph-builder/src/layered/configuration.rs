//! The obstacle configuration of a world state and its movement graph:
//! which initial obstacles are switched off, which obstacles are added
//! (objects at a new place or in a new shape, keep-out discs), and how the
//! movement graph is made from the BFS parent's (reused, patched, built).

use super::BuildInput;
use crate::movement::{MovementGraph, build_movement_graph, patch_movement_graph_change};
use actgraph_geometry::{Aabb, Disc, Obstacle, ObstacleKind, ObstacleSet, PlacedShape};
use actgraph_scene::scene_graph::WorldState;
use std::collections::BTreeMap;

/// What makes two world states' obstacle sets equal: the initial obstacles
/// switched off and the added obstacles, by name and exact geometry.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) struct Signature {
    /// Initial obstacles switched off, sorted.
    removed: Vec<String>,
    /// Added obstacles: name and the bits of the placed shape.
    extra: Vec<(String, Vec<u64>)>,
}

/// How a configuration's movement graph was made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Made {
    /// From scratch.
    Built,
    /// The parent's graph with a local graph merged in.
    Patched,
    /// The parent's graph as it is (the change touched no obstacle).
    Reused,
}

impl Made {
    /// The word reports use.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Made::Built => "built",
            Made::Patched => "patched",
            Made::Reused => "reused",
        }
    }
}

/// One distinct obstacle configuration with its movement graph.
#[derive(Debug, Clone)]
pub(crate) struct Configuration {
    pub(crate) signature: Signature,
    pub(crate) set: ObstacleSet,
    pub(crate) movement: MovementGraph,
}

/// The configuration of a state before its movement graph is made.
#[derive(Debug, Clone)]
pub(crate) struct Pending {
    pub(crate) signature: Signature,
    pub(crate) set: ObstacleSet,
}

fn shape_bits(s: &PlacedShape) -> Vec<u64> {
    match s {
        PlacedShape::Circle { center, radius } => {
            vec![center.x.to_bits(), center.y.to_bits(), radius.to_bits()]
        }
        PlacedShape::Polygon { vertices } => {
            vertices.iter().flat_map(|v| [v.x.to_bits(), v.y.to_bits()]).collect()
        }
    }
}

/// The obstacle configuration of `state` with the keep-out `discs` of its
/// prohibitions: the signature and the obstacle set.
pub(crate) fn configuration_of(input: &BuildInput<'_>, state: &WorldState, discs: &[Disc]) -> Pending {
    let model = state.model();
    let replaced = state.replaced_obstacles();
    let mut removed: Vec<String> = state.non_obstacles().into_iter().map(String::from).collect();
    removed.extend(replaced.iter().map(|(id, _)| model.name(*id).to_string()));
    removed.sort();
    removed.dedup();
    let mut extras: Vec<Obstacle> = discs
        .iter()
        .enumerate()
        .map(|(i, d)| Obstacle::new(format!("keep_out[{i}]"), ObstacleKind::Object, d.to_shape()))
        .collect();
    extras.extend(replaced.into_iter().map(|(id, s)| Obstacle::new(model.name(id), ObstacleKind::Object, s)));
    let extra = extras.iter().map(|o| (o.name.clone(), shape_bits(&o.shape))).collect();
    let names: Vec<&str> = removed.iter().map(String::as_str).collect();
    let set = if names.is_empty() && extras.is_empty() {
        input.world.initial().clone()
    } else {
        input.world.without(&names).with_extra(extras)
    };
    Pending { signature: Signature { removed, extra }, set }
}

/// The obstacles of a configuration by name: `None` for an initial
/// obstacle in place, the shape bits for an added one.
fn present(sig: &Signature, set: &ObstacleSet) -> BTreeMap<String, Option<Vec<u64>>> {
    let mut out: BTreeMap<String, Option<Vec<u64>>> = set
        .obstacles()
        .filter(|o| sig.removed.binary_search(&o.name).is_err())
        .map(|o| (o.name.clone(), None))
        .collect();
    for (name, bits) in &sig.extra {
        out.insert(name.clone(), Some(bits.clone()));
    }
    out
}

/// The boxes that lose obstacles and the boxes that gain obstacles from
/// `parent` to `child`, in name order.
fn difference(parent: &Configuration, child: &Pending) -> (Vec<Aabb>, Vec<Aabb>) {
    let (before, after) = (present(&parent.signature, &parent.set), present(&child.signature, &child.set));
    // one enabled obstacle per name: a replaced object's initial obstacle is switched off
    let aabb = |set: &ObstacleSet, name: &str| set.obstacles().find(|o| o.name == name).map(|o| o.aabb);
    let mut freed = Vec::new();
    let mut occupied = Vec::new();
    for (name, b) in &before {
        if after.get(name) != Some(b) {
            freed.extend(aabb(&parent.set, name));
        }
    }
    for (name, a) in &after {
        if before.get(name) != Some(a) {
            occupied.extend(aabb(&child.set, name));
        }
    }
    (freed, occupied)
}

/// The movement graph of a new configuration: the parent's when no
/// obstacle changed, patched from it when the change is local, else built.
pub(crate) fn movement_for(
    input: &BuildInput<'_>,
    child: &Pending,
    parent: Option<&Configuration>,
) -> (MovementGraph, Made) {
    let fp = &input.scene.robot.footprint;
    let build = || (build_movement_graph(&child.set, fp, input.settings), Made::Built);
    let Some(p) = parent else { return build() };
    let (freed, occupied) = difference(p, child);
    if freed.is_empty() && occupied.is_empty() {
        return (p.movement.clone(), Made::Reused);
    }
    match patch_movement_graph_change(&p.movement, &child.set, &freed, &occupied, fp, input.settings) {
        Some(mg) => (mg, Made::Patched),
        None => build(),
    }
}
