//! Association of WDAG actions with a world state (subgraph matching,
//! Fig. 3.3), PredictWorldState and the don't-disturb prohibition.

use super::action::{ActionKind, WdagAction, WdagKnowledge};
use actgraph_geometry::{Disc, PlacedShape, Point};
use actgraph_scene::scene_graph::{Binding, ObjectId, WorldState};

/// One association: an action whose precondition matched, with its roles
/// bound to objects.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ActionMatch {
    /// Index of the action in [`WdagKnowledge::actions`].
    pub action: usize,
    /// The object of each role, in role order.
    pub binding: Binding,
    /// The object bound to the action's target role (where it is executed).
    pub target: ObjectId,
}

/// Settings of prohibitions that override the knowledge file.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ProhibitionSettings {
    /// Keep-out distance for every prohibition, metres from the protected
    /// object's boundary (None: the record's `keep_out`, else the file's,
    /// else [`DEFAULT_KEEP_OUT`](super::DEFAULT_KEEP_OUT)).
    pub keep_out: Option<f64>,
}

/// An object the robot must not act on, with the zone its path must stay
/// out of.
#[derive(Debug, Clone, PartialEq)]
pub struct Prohibition {
    /// The protected object.
    pub object: ObjectId,
    /// Index of the prohibition record that protects it (the first one,
    /// when several do).
    pub by: usize,
    /// The object's shape at its pose in the state.
    pub shape: PlacedShape,
    /// Keep-out distance from the shape's boundary, metres (the largest
    /// of the records that protect it).
    pub keep_out: f64,
}

impl Prohibition {
    /// Whether the point lies in the keep-out zone: closer than `keep_out`
    /// to the object's shape (or inside it).
    pub fn zone_contains(&self, p: &Point) -> bool {
        self.shape.distance_to_point(p) < self.keep_out
    }

    /// A disc that covers the zone: centre of the shape and its
    /// circumscribed radius plus `keep_out` (for builders that want a
    /// circle; exact for circular objects).
    pub fn zone_disc(&self) -> Disc {
        self.shape.enclosing_disc(self.keep_out)
    }
}

/// The actions associated with a world state, split by the prohibitions.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Association {
    /// Matches of executable actions that bind no protected object, in
    /// file order of the actions, then in binding order.
    pub allowed: Vec<ActionMatch>,
    /// Matches that bind a protected object (their action edges must not
    /// be built).
    pub prohibited: Vec<ActionMatch>,
    /// The protected objects and their keep-out zones, by object id.
    pub prohibitions: Vec<Prohibition>,
}

impl Association {
    /// Whether the object is protected by a prohibition.
    pub fn protects(&self, id: ObjectId) -> bool {
        self.prohibitions.iter().any(|p| p.object == id)
    }

    /// Whether the point lies in any keep-out zone.
    pub fn in_keep_out(&self, p: &Point) -> bool {
        self.prohibitions.iter().any(|z| z.zone_contains(p))
    }
}

impl WdagKnowledge {
    /// Every match of every executable action (kind `action`) in the
    /// state, prohibited ones included: file order of the actions, then
    /// the binding order of [`Pattern::matches`](actgraph_scene::scene_graph::Pattern::matches).
    pub fn matches(&self, state: &WorldState) -> Vec<ActionMatch> {
        let mut out = Vec::new();
        for (i, a) in self.actions.iter().enumerate().filter(|(_, a)| a.kind == ActionKind::Action) {
            out.extend(action_matches(i, a, state));
        }
        out
    }

    /// The objects protected by prohibition records (`dont_disturb`) in
    /// the state: the target of every match of a prohibition's
    /// precondition, with its keep-out zone; sorted by object id, one
    /// entry per object. Objects at the robot cannot be protected.
    pub fn prohibitions(&self, state: &WorldState, options: &ProhibitionSettings) -> Vec<Prohibition> {
        let mut out: Vec<Prohibition> = Vec::new();
        for (i, a) in self.actions.iter().enumerate().filter(|(_, a)| a.kind == ActionKind::Prohibition) {
            let keep_out = options.keep_out.or(a.keep_out).unwrap_or(self.keep_out);
            protect(&mut out, i, a, keep_out, state);
        }
        out.sort_by_key(|p| p.object);
        out
    }

    /// Association (step 2 of Fig. 3.1): the matches of every executable
    /// action, split into allowed ones and those that bind an object a
    /// prohibition protects, with the prohibitions themselves.
    pub fn associate(&self, state: &WorldState, options: &ProhibitionSettings) -> Association {
        let prohibitions = self.prohibitions(state, options);
        let (prohibited, allowed) =
            self.matches(state).into_iter().partition(|m| binds_protected(&m.binding, &prohibitions));
        Association { allowed, prohibited, prohibitions }
    }

    /// PredictWorldState: the state after executing a match (the same
    /// state for an action without effect).
    pub fn predict(&self, state: &WorldState, m: &ActionMatch) -> WorldState {
        self.actions[m.action].predict(state, &m.binding)
    }

    /// The record of a match.
    pub fn action_of(&self, m: &ActionMatch) -> &WdagAction {
        &self.actions[m.action]
    }
}

/// Adds the objects the prohibition record `a` (index `by`) protects in
/// `state` to `out`, with `keep_out`; an object protected twice keeps the
/// first record and the larger distance. Objects at the robot cannot be
/// protected.
pub(crate) fn protect(
    out: &mut Vec<Prohibition>,
    by: usize,
    a: &WdagAction,
    keep_out: f64,
    state: &WorldState,
) {
    for m in action_matches(by, a, state) {
        let Some(shape) = state.placed_shape(m.target) else { continue };
        match out.iter_mut().find(|p| p.object == m.target) {
            Some(p) => p.keep_out = p.keep_out.max(keep_out),
            None => out.push(Prohibition { object: m.target, by, shape: shape.into_owned(), keep_out }),
        }
    }
}

/// Whether a binding names an object some prohibition protects.
pub(crate) fn binds_protected(binding: &Binding, prohibitions: &[Prohibition]) -> bool {
    binding.objects.iter().any(|o| prohibitions.iter().any(|p| p.object == *o))
}

pub(crate) fn action_matches(i: usize, a: &WdagAction, state: &WorldState) -> Vec<ActionMatch> {
    let Some(t) = a.target else { return Vec::new() };
    a.matches(state).into_iter().map(|b| ActionMatch { action: i, target: b.get(t), binding: b }).collect()
}
