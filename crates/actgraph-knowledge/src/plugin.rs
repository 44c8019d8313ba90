//! Action plugins: the [`ActionPlugin`] trait, the inventory registration
//! record and the registry built from it.
//!
//! The knowledge says *what* an action is (target label, appropriate
//! distance, influenced object, effect, cost); the plugin says how it binds
//! to concrete objects, where it can be executed and what it changes. The
//! builder asks the plugin named by each record ([`ActionKnowledge::plugin_name`])
//! and has no special case for any action. A plugin crate registers with
//! ```text
//! actgraph_knowledge::inventory::submit! {
//!     actgraph_knowledge::ActionRegistration::new("speech1", "ask a person to step aside", || Box::new(LetMeThrough))
//! }
//! ```
//! and a binary must link the plugin crate (`use actgraph_plugin_speech_actions as _;`).
//!
//! The world-state-dependent action graph (Chapter 3) asks the plugin named
//! by each WDAG record's label through three more methods, each with a
//! default so Chapter 2 plugins need not know about them:
//! [`ActionPlugin::wdag_execution_poses`] (the `N^p` poses around the
//! target), [`ActionPlugin::wdag_allows`] (a veto on a match) and
//! [`ActionPlugin::keep_out_discs`] (the zone of a prohibition).

use crate::record::ActionKnowledge;
use crate::wdag::{ActionMatch, Prohibition, WdagAction};
use actgraph_geometry::{PlacedShape, Point, Pose2};
use actgraph_scene::Object;
use actgraph_scene::registry::{NamedRegistry, Registration};
use actgraph_scene::scene_graph::WorldState;
use serde::Serialize;
use std::fmt;

/// What association hands a plugin: an action record, an object of its
/// object set, and the objects satisfying the affordance's `near` condition.
#[derive(Debug, Clone)]
pub struct Candidate<'a> {
    /// The action record.
    pub record: &'a ActionKnowledge,
    /// The target object `o^t`.
    pub target: &'a Object,
    /// Objects that satisfy the affordance's spatial condition (empty
    /// without one), nearest first.
    pub near: Vec<&'a Object>,
}

/// An action bound to concrete objects of a world state.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct Binding {
    /// The action label.
    pub action: String,
    /// The target object's id.
    pub target: String,
    /// The influenced object's id, when the action changes the world.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub influenced: Option<String>,
}

/// An action implementation.
pub trait ActionPlugin: Send + Sync + fmt::Debug {
    /// The registered name (knowledge records name it in `plugin`, or by label).
    fn name(&self) -> &'static str;
    /// One line about it, for listings.
    fn description(&self) -> &'static str;
    /// The bindings of one association candidate (none when the action
    /// cannot apply to it).
    fn bind(&self, candidate: &Candidate<'_>) -> Vec<Binding>;
    /// Execution poses for `target`, one per reachable node position in
    /// `toward` (the builder checks them for collisions and reachability).
    fn execution_poses(&self, record: &ActionKnowledge, target: &Object, toward: &[Point]) -> Vec<Pose2>;
    /// Ids of the objects that leave the world when the binding is executed.
    fn removes(&self, record: &ActionKnowledge, binding: &Binding) -> Vec<String>;

    /// WDAG: the candidate execution poses of `action` around its target
    /// placed at `pose` with shape `shape` (the builder checks them for the
    /// footprint and reachability). Default: [`evenly_spaced_poses`], `N^p`
    /// poses at `d^a` from the target's outline, facing it.
    fn wdag_execution_poses(&self, action: &WdagAction, pose: &Pose2, shape: &PlacedShape) -> Vec<Pose2> {
        evenly_spaced_poses(pose, shape, action.appropriate_distance.unwrap_or(0.0), action.action_positions)
    }

    /// WDAG: whether a match of `action` in `state` may be executed (a
    /// plugin's veto, e.g. an object too large for the arm). Default: yes.
    fn wdag_allows(&self, action: &WdagAction, m: &ActionMatch, state: &WorldState) -> bool {
        let _ = (action, m, state);
        true
    }

    /// WDAG prohibitions: the discs `(centre, radius)` the robot's footprint
    /// must stay out of around a protected object. Default: one disc
    /// covering the keep-out zone ([`Prohibition::zone_disc`]).
    fn keep_out_discs(&self, prohibition: &Prohibition) -> Vec<(Point, f64)> {
        vec![prohibition.zone_disc()]
    }
}

/// `n` poses around a target evenly spaced in angle, starting at the
/// target's heading (`pose.yaw`, then `+ 2 pi k / n`): on each ray from the
/// target's centre, the point whose distance to the target's **outline** is
/// `distance` (for a disc: centre + radius + `distance`; for a box at the
/// four face centres when `n = 4`), facing the target's centre. Measured
/// from the outline, not the centre, because `d^a` of Table 3.1 (0.5 m) is
/// smaller than half a table. For a convex shape the distance grows along
/// the ray, so the point is found by bisection (to 1e-9 m).
pub fn evenly_spaced_poses(pose: &Pose2, shape: &PlacedShape, distance: f64, n: u32) -> Vec<Pose2> {
    let c = shape.center();
    let reach = match shape {
        PlacedShape::Circle { radius, .. } => *radius,
        PlacedShape::Polygon { vertices } => vertices.iter().map(|v| (v - c).norm()).fold(0.0, f64::max),
    };
    let distance = distance.max(0.0);
    (0..n.max(1))
        .map(|k| {
            let a = pose.yaw + std::f64::consts::TAU * f64::from(k) / f64::from(n.max(1));
            let dir = actgraph_geometry::Vector::new(a.cos(), a.sin());
            let t = match shape {
                PlacedShape::Circle { radius, .. } => radius + distance,
                PlacedShape::Polygon { .. } => {
                    let (mut lo, mut hi) = (0.0, reach + distance + 1e-6);
                    while hi - lo > 1e-9 {
                        let mid = 0.5 * (lo + hi);
                        if shape.distance_to_point(&(c + dir * mid)) < distance {
                            lo = mid;
                        } else {
                            hi = mid;
                        }
                    }
                    hi
                }
            };
            let p = c + dir * t;
            Pose2::new(p.x, p.y, (-dir.y).atan2(-dir.x))
        })
        .collect()
}

/// The binding the record describes: the influenced object is the target
/// itself, or each `near` object whose label is the record's `influenced`
/// (one binding per such object); no influenced object without an effect.
pub fn bind_by_record(c: &Candidate<'_>) -> Vec<Binding> {
    let binding = |influenced: Option<String>| Binding {
        action: c.record.label.clone(),
        target: c.target.id.clone(),
        influenced,
    };
    if !c.record.changes_state() {
        return vec![binding(None)];
    }
    if c.record.influences_target() {
        return vec![binding(Some(c.target.id.clone()))];
    }
    c.near
        .iter()
        .filter(|o| crate::affordance::label_matches(&o.label, &c.record.influenced) && o.id != c.target.id)
        .map(|o| binding(Some(o.id.clone())))
        .collect()
}

/// Eq. 2.3: `p^a = p^o + d^a (p^r - p^o) / |p^r - p^o|` for each reachable
/// position `p^r`, facing the target. Positions closer than 1 cm to an
/// earlier one are dropped; `p^r` at the target's centre gives none.
pub fn positions_eq_2_3(distance: f64, target: &Point, toward: &[Point]) -> Vec<Pose2> {
    let mut out: Vec<Pose2> = Vec::with_capacity(toward.len());
    for p in toward {
        let d = p - target;
        let n = d.norm();
        if n < 1e-9 {
            continue;
        }
        let q = target + d * (distance / n);
        if out.iter().any(|o| (o.position() - q).norm() < 0.01) {
            continue;
        }
        let yaw = (-d.y).atan2(-d.x);
        out.push(Pose2::new(q.x, q.y, yaw));
    }
    out
}

/// The objects the record's effect removes: the binding's influenced object
/// when the effect is `removed`.
pub fn removed_by_record(record: &ActionKnowledge, binding: &Binding) -> Vec<String> {
    match (record.effect, &binding.influenced) {
        (crate::Effect::Removed, Some(id)) => vec![id.clone()],
        _ => Vec::new(),
    }
}

/// What a plugin submits to inventory: a name and a constructor.
pub struct ActionRegistration {
    /// The name knowledge records use (`plugin`, or the label).
    pub name: &'static str,
    /// One line about it.
    pub description: &'static str,
    /// Makes a fresh instance.
    pub construct: fn() -> Box<dyn ActionPlugin>,
}

impl ActionRegistration {
    /// A registration record (const, for `inventory::submit!`).
    pub const fn new(
        name: &'static str,
        description: &'static str,
        construct: fn() -> Box<dyn ActionPlugin>,
    ) -> Self {
        Self { name, description, construct }
    }
}

impl fmt::Debug for ActionRegistration {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("ActionRegistration").field("name", &self.name).finish()
    }
}

impl Registration for ActionRegistration {
    fn name(&self) -> &'static str {
        self.name
    }
}

inventory::collect!(ActionRegistration);

/// The linked action plugins by name, each instantiated once.
#[derive(Debug)]
pub struct ActionRegistry {
    entries: NamedRegistry<ActionRegistration>,
    plugins: std::collections::BTreeMap<&'static str, Box<dyn ActionPlugin>>,
}

impl ActionRegistry {
    /// Collects every linked registration; a name registered twice is returned as the error.
    pub fn from_inventory() -> Result<Self, String> {
        Self::from_registrations(inventory::iter::<ActionRegistration>)
    }

    /// Builds a registry from explicit registrations (used by tests).
    pub fn from_registrations(
        regs: impl IntoIterator<Item = &'static ActionRegistration>,
    ) -> Result<Self, String> {
        let entries =
            NamedRegistry::new(regs).map_err(|n| format!("action plugin '{n}' is registered twice"))?;
        let plugins =
            entries.names().into_iter().map(|n| (n, (entries.get(n).expect("listed").construct)())).collect();
        Ok(Self { entries, plugins })
    }

    /// Names in sorted order.
    pub fn names(&self) -> Vec<&'static str> {
        self.entries.names()
    }

    /// One line about a plugin.
    pub fn description(&self, name: &str) -> Option<&'static str> {
        self.entries.get(name).map(|r| r.description)
    }

    /// The plugin named `name`, or a message listing the known names.
    pub fn get(&self, name: &str) -> Result<&dyn ActionPlugin, String> {
        self.plugins
            .get(name)
            .map(|b| b.as_ref())
            .ok_or_else(|| self.entries.unknown("action", name, "action"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use actgraph_geometry::Shape;

    fn object(id: &str, label: &str, x: f64, y: f64) -> Object {
        Object { id: id.into(), label: label.into(), pose: Pose2::new(x, y, 0.0), shape: Shape::Circle(0.2) }
    }

    fn record(influenced: &str, effect: crate::Effect) -> ActionKnowledge {
        ActionKnowledge {
            label: "speech2".into(),
            description: String::new(),
            plugin: None,
            requires: vec![],
            target: "person".into(),
            appropriate_distance: 0.5,
            influenced: influenced.into(),
            effect,
            cost: 0.3,
        }
    }

    #[test]
    fn eq_2_3_puts_positions_on_the_line_to_the_reachable_node() {
        let t = Point::new(1.0, 1.0);
        let ps =
            positions_eq_2_3(0.5, &t, &[Point::new(3.0, 1.0), Point::new(1.0, -2.0), Point::new(1.0, 1.0)]);
        assert_eq!(ps.len(), 2);
        assert!((ps[0].position() - Point::new(1.5, 1.0)).norm() < 1e-12);
        assert!((ps[1].position() - Point::new(1.0, 0.5)).norm() < 1e-12);
        // facing the target
        assert!((ps[0].yaw.abs() - std::f64::consts::PI).abs() < 1e-12);
        assert!((ps[1].yaw - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    }

    #[test]
    fn evenly_spaced_poses_keep_the_distance_from_the_outline() {
        let pose = Pose2::new(1.0, 2.0, 0.0);
        let table = Shape::Box([1.2, 0.6]).placed(&pose);
        let ps = evenly_spaced_poses(&pose, &table, 0.5, 4);
        let want = [(2.1, 2.0), (1.0, 2.8), (-0.1, 2.0), (1.0, 1.2)];
        for (p, w) in ps.iter().zip(want) {
            assert!((p.position() - Point::new(w.0, w.1)).norm() < 1e-6, "{p:?} vs {w:?}");
            // facing the centre
            let to_c = pose.position() - p.position();
            let facing = actgraph_geometry::Vector::new(p.yaw.cos(), p.yaw.sin());
            assert!((facing.dot(&to_c) - to_c.norm()).abs() < 1e-9);
        }
        for p in evenly_spaced_poses(&pose, &table, 0.5, 7) {
            assert!((table.distance_to_point(&p.position()) - 0.5).abs() < 1e-6);
        }
        let disc = Shape::Circle(0.3).placed(&pose);
        let ps = evenly_spaced_poses(&pose, &disc, 0.4, 3);
        assert_eq!(ps.len(), 3);
        assert!(ps.iter().all(|p| ((p.position() - pose.position()).norm() - 0.7).abs() < 1e-12));
    }

    #[test]
    fn binding_by_record_follows_the_influenced_label() {
        let person = object("p1", "person", 0.0, 0.0);
        let (c1, c2, t1) = (
            object("c1", "chair", 1.0, 0.0),
            object("c2", "Chair", 0.0, 1.5),
            object("t1", "table", 1.0, 1.0),
        );
        let r = record("chair", crate::Effect::Removed);
        let c = Candidate { record: &r, target: &person, near: vec![&c1, &c2, &t1] };
        let b = bind_by_record(&c);
        assert_eq!(b.iter().map(|b| b.influenced.clone().unwrap()).collect::<Vec<_>>(), ["c1", "c2"]);
        assert_eq!(removed_by_record(&r, &b[0]), ["c1"]);
        let r = record("target", crate::Effect::Removed);
        let b = bind_by_record(&Candidate { record: &r, target: &person, near: vec![] });
        assert_eq!(b[0].influenced.as_deref(), Some("p1"));
        let r = record("target", crate::Effect::None);
        let b = bind_by_record(&Candidate { record: &r, target: &person, near: vec![] });
        assert_eq!(b[0].influenced, None);
        assert!(removed_by_record(&r, &b[0]).is_empty());
    }
}
