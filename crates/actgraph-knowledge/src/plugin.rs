//! Action plugins: the [`ActionPlugin`] trait, the inventory registration
//! record and the registry built from it.
//!
//! The knowledge says *what* an action is (which objects it applies to,
//! its appropriate distance, effect and cost); a plugin overrides only
//! what is its own. Every method has a default that follows the record:
//!
//! * [`ActionPlugin::allows`]: a veto on a match (the arm lifts only small
//!   objects); default: yes;
//! * [`ActionPlugin::execution_poses`]: where the robot stands; default:
//!   the record's [`Placement`] (eq. 2.3, or `N^p` poses), at the
//!   appropriate distance from the target's outline;
//! * [`ActionPlugin::effect`]: the world-state change; default: the one
//!   the record declares (removal, the effect pattern). Override it to move
//!   an object (push aside, park) or to change its state and shape (a door
//!   that opens);
//! * [`ActionPlugin::keep_out_discs`]: the zone of a prohibition; default:
//!   one disc about the protected object.
//!
//! The name and the description are declared once, in the registration:
//! ```text
//! actgraph_knowledge::register_action!("open_door", "open a closed door", OpenDoor);
//! ```
//! A binary links the plugin crate by naming it, or adds the plugin to its
//! `Plugins` set by hand (`docs/writing-a-plugin.md`).

use crate::model::{Action, DeclaredEffect, Match, Placement, Trigger};
use crate::wdag::Prohibition;
use actgraph_geometry::{Disc, PlacedShape, Point, Pose2};
use actgraph_scene::registry::{Registration, Registry, RegistryError};
use actgraph_scene::scene_graph::{Location, ObjectId, Predicate, StateChange, WorldState};
use std::borrow::Cow;
use std::fmt;
use std::ops::Deref;
use std::sync::Arc;

/// A match of an action in a world state, as a plugin sees it.
#[derive(Debug, Clone, Copy)]
pub struct MatchContext<'a> {
    /// The action (lowered knowledge record).
    pub action: &'a Action,
    /// The world state the action would be executed in.
    pub state: &'a WorldState,
    /// The match: target, influenced object, role binding.
    pub m: &'a Match,
}

impl MatchContext<'_> {
    /// The target's id.
    pub fn target(&self) -> ObjectId {
        self.m.target
    }

    /// The target's name (its scene id).
    pub fn target_name(&self) -> &str {
        self.state.model().name(self.m.target)
    }

    /// The target's shape placed in the map frame (None when it is at the
    /// robot or removed).
    pub fn target_shape(&self) -> Option<Cow<'_, PlacedShape>> {
        self.state.placed_shape(self.m.target)
    }

    /// The target's pose (None when it is at the robot or removed).
    pub fn target_pose(&self) -> Option<Pose2> {
        self.state.pose(self.m.target)
    }

    /// Whether the target's circumscribed radius is at most `r` (objects
    /// without a placed shape pass).
    pub fn target_within(&self, r: f64) -> bool {
        self.object_within(self.m.target, r)
    }

    /// Whether an object's circumscribed radius is at most `r` (objects
    /// without a placed shape pass).
    pub fn object_within(&self, id: ObjectId, r: f64) -> bool {
        self.state.placed_shape(id).is_none_or(|s| s.circumradius() <= r)
    }

    /// The object the match picks up from the environment: the one bound
    /// to a role the declared effect makes `held` (an item taken from a
    /// shelf the action is executed at); None for other actions.
    pub fn picked_up(&self) -> Option<ObjectId> {
        let (Trigger::Pattern(w), DeclaredEffect::Pattern(e)) = (&self.action.trigger, &self.action.effect)
        else {
            return None;
        };
        e.pattern
            .relations
            .iter()
            .find(|r| r.predicate == Predicate::Held && w.roles[r.subject].at != Some(Location::Robot))
            .map(|r| self.m.binding.get(r.subject))
    }
}

/// What the builder asks a plugin for: the execution poses of one match.
#[derive(Debug, Clone, Copy)]
pub struct PoseRequest<'a> {
    /// The action.
    pub action: &'a Action,
    /// The world state.
    pub state: &'a WorldState,
    /// The target's id.
    pub target: ObjectId,
    /// The target's pose.
    pub pose: Pose2,
    /// The target's shape placed at its pose.
    pub shape: &'a PlacedShape,
    /// Positions of the movement nodes next to the target (its Delaunay
    /// neighbours among the layer's nodes), for placements that aim at
    /// reachable nodes; empty for [`Placement::Around`].
    pub toward: &'a [Point],
}

/// One candidate execution pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExecutionPose {
    /// Where the robot stands, facing the target.
    pub pose: Pose2,
    /// The index into [`PoseRequest::toward`] of the node the pose was
    /// aimed at (eq. 2.3), if any: the builder links the pose to that node
    /// first and may slide a blocked pose round the target.
    pub via: Option<usize>,
}

/// An action implementation. Every method has a default that follows the
/// knowledge record; a plugin overrides only what is its own.
pub trait ActionPlugin: Send + Sync + fmt::Debug {
    /// Whether a match may be executed (a veto). Default: yes.
    fn allows(&self, ctx: &MatchContext<'_>) -> bool {
        let _ = ctx;
        true
    }

    /// Candidate execution poses of a match; the builder checks them for
    /// the footprint and reachability. Default: [`default_execution_poses`].
    fn execution_poses(&self, req: &PoseRequest<'_>) -> Vec<ExecutionPose> {
        default_execution_poses(req)
    }

    /// The world-state change of executing a match. `declared` is what the
    /// knowledge says (removal of the influenced object, the effect
    /// pattern); the default returns it unchanged.
    fn effect(&self, ctx: &MatchContext<'_>, declared: StateChange) -> StateChange {
        let _ = ctx;
        declared
    }

    /// Whether the plugin does what its record says and nothing more: its
    /// [`ActionPlugin::effect`] returns the declared change unchanged and
    /// its [`ActionPlugin::execution_poses`] lie within the record's
    /// `appropriate_distance` of the target's outline. The goal-directed
    /// world-state search reads its lower bound from the records of the
    /// plugins that say yes (`docs/wdag.md`, "The lower bound"); a plugin
    /// that overrides either method with something else must say no, or
    /// the search may miss the cheapest plan. Default: yes.
    fn follows_record(&self) -> bool {
        true
    }

    /// For a prohibition: the discs the robot's footprint must stay out of
    /// around the protected object. Default: one disc covering the
    /// keep-out zone ([`Prohibition::zone_disc`]).
    fn keep_out_discs(&self, prohibition: &Prohibition) -> Vec<Disc> {
        vec![prohibition.zone_disc()]
    }
}

/// The execution poses of a match by default: the target's own
/// `execution_poses` when the scene gives them (where the world says the
/// robot stands at it: pyrobosim's nav poses), else the record's
/// placement: eq. 2.3 towards each reachable node ([`pose_toward`]), or
/// `N^p` poses evenly spaced around the target ([`evenly_spaced_poses`]);
/// at the appropriate distance from the target's outline, facing its
/// centre.
pub fn default_execution_poses(req: &PoseRequest<'_>) -> Vec<ExecutionPose> {
    let declared = &req.state.model().object(req.target).execution_poses;
    if !declared.is_empty() {
        return declared.iter().map(|&pose| ExecutionPose { pose, via: None }).collect();
    }
    let d = req.action.appropriate_distance;
    match req.action.placement {
        Placement::TowardReachable => req
            .toward
            .iter()
            .enumerate()
            .filter_map(|(i, p)| {
                pose_toward(req.shape, d, p).map(|pose| ExecutionPose { pose, via: Some(i) })
            })
            .collect(),
        Placement::Around(n) => evenly_spaced_poses(&req.pose, req.shape, d, n)
            .into_iter()
            .map(|pose| ExecutionPose { pose, via: None })
            .collect(),
    }
}

/// Eq. 2.3 with the distance measured from the outline: the point on the
/// ray from the target's centre `p^o` towards the reachable position `p^r`
/// whose distance to the target's outline is `distance`, facing the
/// target: `p^a = p^o + t (p^r - p^o) / |p^r - p^o|` with `t` from
/// [`PlacedShape::ray_to_offset`] (`radius + distance` for a disc). None
/// when `p^r` is the centre.
pub fn pose_toward(shape: &PlacedShape, distance: f64, toward: &Point) -> Option<Pose2> {
    let c = shape.center();
    let d = toward - c;
    let n = d.norm();
    if n < 1e-9 {
        return None;
    }
    let t = shape.ray_to_offset(&(d / n), distance);
    let q = c + d * (t / n);
    Some(Pose2::new(q.x, q.y, (-d.y).atan2(-d.x)))
}

/// `n` poses around a target evenly spaced in angle, starting at the
/// target's heading (`pose.yaw`, then `+ 2 pi k / n`): on each ray from the
/// target's centre, the point whose distance to the target's **outline** is
/// `distance` (for a disc: centre + radius + `distance`; for a box at the
/// four face centres when `n = 4`), facing the target's centre.
pub fn evenly_spaced_poses(pose: &Pose2, shape: &PlacedShape, distance: f64, n: u32) -> Vec<Pose2> {
    let c = shape.center();
    (0..n.max(1))
        .map(|k| {
            let a = pose.yaw + std::f64::consts::TAU * f64::from(k) / f64::from(n.max(1));
            let dir = actgraph_geometry::Vector::new(a.cos(), a.sin());
            let p = c + dir * shape.ray_to_offset(&dir, distance);
            Pose2::new(p.x, p.y, (-dir.y).atan2(-dir.x))
        })
        .collect()
}

/// What a plugin submits to inventory: its name, description and constructor.
pub struct ActionRegistration {
    /// The name knowledge records use (`plugin`, or the label).
    pub name: &'static str,
    /// One line about it.
    pub description: &'static str,
    /// Makes the instance the registry keeps.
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
    type Item = Arc<dyn ActionPlugin>;
    fn name(&self) -> &'static str {
        self.name
    }
    fn description(&self) -> &'static str {
        self.description
    }
    fn item(&self) -> Arc<dyn ActionPlugin> {
        Arc::from((self.construct)())
    }
}

inventory::collect!(ActionRegistration);

/// Registers an action plugin with inventory, declaring its name and
/// description once: `register_action!("speech1", "ask a person to step
/// aside", LetMeThrough);` (the type must implement `Default`).
#[macro_export]
macro_rules! register_action {
    ($name:expr, $description:expr, $plugin:ty) => {
        $crate::inventory::submit! {
            $crate::ActionRegistration::new($name, $description, || {
                ::std::boxed::Box::new(<$plugin as ::std::default::Default>::default())
            })
        }
    };
}

/// The action plugins by name, each instantiated once ([`Registry`] of
/// `Arc<dyn ActionPlugin>`).
#[derive(Debug, Clone)]
pub struct ActionRegistry(Registry<Arc<dyn ActionPlugin>>);

impl Deref for ActionRegistry {
    type Target = Registry<Arc<dyn ActionPlugin>>;
    fn deref(&self) -> &Self::Target {
        &self.0
    }
}

impl ActionRegistry {
    /// An empty registry.
    pub fn empty() -> Self {
        Self(Registry::new("action"))
    }

    /// Every linked registration; a name registered twice is an error.
    pub fn from_inventory() -> Result<Self, RegistryError> {
        Self::from_registrations(inventory::iter::<ActionRegistration>)
    }

    /// A registry of explicit registrations (used by tests).
    pub fn from_registrations(
        regs: impl IntoIterator<Item = &'static ActionRegistration>,
    ) -> Result<Self, RegistryError> {
        Registry::collect("action", regs).map(Self)
    }

    /// Adds a plugin under `name`; a name already registered is an error.
    pub fn with(
        mut self,
        name: &'static str,
        description: &'static str,
        plugin: impl ActionPlugin + 'static,
    ) -> Result<Self, RegistryError> {
        self.0.insert(name, description, Arc::new(plugin))?;
        Ok(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use actgraph_geometry::Shape;

    #[test]
    fn eq_2_3_puts_positions_on_the_line_to_the_reachable_node_from_the_outline() {
        let disc = Shape::Circle(0.2).placed(&Pose2::new(1.0, 1.0, 0.0));
        let p = pose_toward(&disc, 0.3, &Point::new(3.0, 1.0)).unwrap();
        assert!((p.position() - Point::new(1.5, 1.0)).norm() < 1e-12);
        assert!((p.yaw.abs() - std::f64::consts::PI).abs() < 1e-12, "facing the target");
        let p = pose_toward(&disc, 0.3, &Point::new(1.0, -2.0)).unwrap();
        assert!((p.position() - Point::new(1.0, 0.5)).norm() < 1e-12);
        assert!((p.yaw - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert!(pose_toward(&disc, 0.3, &Point::new(1.0, 1.0)).is_none());
        let table = Shape::Box([1.2, 0.6]).placed(&Pose2::new(0.0, 0.0, 0.0));
        let p = pose_toward(&table, 0.5, &Point::new(0.0, 3.0)).unwrap();
        assert!((p.position() - Point::new(0.0, 0.8)).norm() < 1e-6, "{p:?}");
    }

    #[test]
    fn evenly_spaced_poses_keep_the_distance_from_the_outline() {
        let pose = Pose2::new(1.0, 2.0, 0.0);
        let table = Shape::Box([1.2, 0.6]).placed(&pose);
        let ps = evenly_spaced_poses(&pose, &table, 0.5, 4);
        let want = [(2.1, 2.0), (1.0, 2.8), (-0.1, 2.0), (1.0, 1.2)];
        for (p, w) in ps.iter().zip(want) {
            assert!((p.position() - Point::new(w.0, w.1)).norm() < 1e-6, "{p:?} vs {w:?}");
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

    #[derive(Debug, Default)]
    struct Wave;
    impl ActionPlugin for Wave {}

    #[test]
    fn a_plugin_with_only_defaults_registers_by_hand() {
        let r = ActionRegistry::empty().with("wave", "wave at a person", Wave).unwrap();
        assert_eq!(r.names(), ["wave"]);
        assert_eq!(r.description("wave"), Some("wave at a person"));
        let e = r.clone().with("wave", "again", Wave).unwrap_err();
        assert!(matches!(e, RegistryError::Duplicate { kind: "action", .. }));
        assert!(r.get("dance").unwrap_err().to_string().starts_with("unknown action 'dance', known: wave"));
    }
}
