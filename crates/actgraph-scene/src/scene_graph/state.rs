//! A world state as a scene graph: sorted relation triples over interned
//! ids, the deleted objects and per-object pose overrides on top of the
//! shared [`WorldModel`]. Derived states come from [`WorldState::apply`].

use super::geometry::shape_gap;
use super::model::{ObjectKind, WorldModel};
use super::options::{DistanceRule, SceneGraphSettings};
use super::relation::{ObjectId, Predicate, Triple};
use crate::{Goal, GoalState, Relation};
use actgraph_geometry::pose::normalize_angle;
use actgraph_geometry::{PlacedShape, Pose2, Shape};
use std::borrow::Cow;
use std::fmt;
use std::hash::{Hash, Hasher};
use std::sync::Arc;

/// Where an object is (the diagonal of the dissertation's matrix format).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Location {
    /// At the robot (`p^o = p^R`, eq. 3.2): the robot, its subsystems and
    /// whatever a subsystem holds.
    Robot,
    /// In the environment (eq. 3.3).
    Environment,
}

/// A symbolic change of a world state: what [`WorldState::apply`] turns
/// into a new state. Usually made by
/// [`EffectPattern::change`](super::EffectPattern::change).
///
/// `around` / `beside` triples in `add` / `remove` are ignored (they are
/// recomputed from geometry), and so are `free` triples of grippers
/// (`free` follows from `held`). Robot parts in `delete`, `moves` and
/// `states` are ignored.
///
/// The four kinds of effect an action can have are all here: an object
/// removed (`delete`), moved to a pose (`moves`: pushed aside, parked),
/// put into another state with another shape (`states`: a door `closed`
/// -> `open`), and relations changed (`add` / `remove`: `on`, `held`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StateChange {
    /// Relations that hold afterwards.
    pub add: Vec<Triple>,
    /// Relations that no longer hold.
    pub remove: Vec<Triple>,
    /// Objects that leave the world state (marked removed).
    pub delete: Vec<ObjectId>,
    /// Environment objects that stand somewhere else afterwards, with
    /// their new pose in the map frame.
    pub moves: Vec<(ObjectId, Pose2)>,
    /// Environment objects that are in another named state afterwards,
    /// with the shape they have in it. Setting an object back to the state
    /// it starts in gives its initial shape back (open, then closed, is
    /// `W_0` again).
    pub states: Vec<(ObjectId, ObjectState)>,
}

/// A named state of an object with the shape it has in that state (in the
/// object's frame, like the scene's `shape`): a door's `open` leaf.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectState {
    /// The state's name (`open`).
    pub name: String,
    /// The object's shape in that state. In a [`StateChange`], None means
    /// the shape the object declares for the state (its scene shape when
    /// it declares none); in a [`WorldState`] it is always set.
    pub shape: Option<Shape>,
}

impl ObjectState {
    /// A state by name, with the shape the object declares for it.
    pub fn named(name: impl Into<String>) -> Self {
        ObjectState { name: name.into(), shape: None }
    }

    /// A state with a shape of its own (a plugin's computed door leaf).
    pub fn with_shape(name: impl Into<String>, shape: Shape) -> Self {
        ObjectState { name: name.into(), shape: Some(shape) }
    }
}

impl StateChange {
    /// Whether the change does nothing.
    pub fn is_empty(&self) -> bool {
        self.add.is_empty()
            && self.remove.is_empty()
            && self.delete.is_empty()
            && self.moves.is_empty()
            && self.states.is_empty()
    }

    /// The change that removes these objects and does nothing else.
    pub fn removing(objects: impl IntoIterator<Item = ObjectId>) -> Self {
        StateChange { delete: objects.into_iter().collect(), ..StateChange::default() }
    }
}

/// The canonical form of a world state: what world-state equality compares
/// (the rule is in `docs/wdag.md`):
///
/// * every relation except `around` / `beside`, sorted;
/// * the deleted objects, sorted;
/// * for each present environment object that is in the environment and
///   supported by nothing (no `on`, `in`, `held`), its pose rounded to the
///   model's `pose_grid` / `yaw_grid` cells (heading 0 for circles);
/// * the named states of objects that are not in their initial shape.
///
/// The robot's pose is not part of a world state (it is the node of the
/// layer), nor are the poses of supported or carried objects (their
/// relation says where they are). Keys compare states of one model.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct StateKey {
    /// Symbolic relations, sorted.
    pub relations: Vec<Triple>,
    /// Deleted objects, sorted.
    pub deleted: Vec<ObjectId>,
    /// Rounded poses `[x cell, y cell, yaw cell]` of the free-standing objects, by id.
    pub poses: Vec<(ObjectId, [i64; 3])>,
    /// Named object states (`door1 open`), by id.
    pub states: Vec<(ObjectId, String)>,
}

/// One world state `W` and its scene graph `G^s` (eqs. 3.1–3.5).
///
/// Small: the relation triples (sorted, unique), the deleted objects, the
/// pose overrides of objects that moved and the state overrides of objects
/// whose shape changed; everything else is shared
/// through the [`WorldModel`]. Equality and `Hash` follow the
/// [`StateKey`] of the documented rule; [`WorldState::fingerprint`] is a
/// stable 64-bit hash of it (FNV-1a over a fixed encoding, the same on
/// every run and platform).
#[derive(Clone)]
pub struct WorldState {
    model: Arc<WorldModel>,
    relations: Vec<Triple>,
    deleted: Vec<ObjectId>,
    poses: Vec<(ObjectId, Pose2)>,
    states: Vec<(ObjectId, ObjectState)>,
    fingerprint: u64,
}

/// The triples of `rel` (sorted) whose subject is `id`.
fn subject_range(rel: &[Triple], id: ObjectId) -> &[Triple] {
    let lo = rel.partition_point(|t| t.subject < id);
    let hi = lo + rel[lo..].partition_point(|t| t.subject <= id);
    &rel[lo..hi]
}

/// Whether `id` is at the robot in the (sorted) relations: a robot part,
/// or held by something at the robot.
pub(crate) fn at_robot(model: &WorldModel, rel: &[Triple], id: ObjectId) -> bool {
    let mut cur = id;
    for _ in 0..=model.len() {
        if model.object(cur).is_robot_part() {
            return true;
        }
        match subject_range(rel, cur).iter().find(|t| t.predicate == Predicate::Held) {
            Some(t) if t.object != cur => cur = t.object,
            _ => return false,
        }
    }
    false
}

/// The first `on` / `in` / `held` triple of `id`.
fn support_in(rel: &[Triple], id: ObjectId) -> Option<&Triple> {
    subject_range(rel, id).iter().find(|t| t.predicate.is_support())
}

/// `around` / `beside` triples (both directions) between each object of
/// `changed` and each object of `all` (both sorted), by the options' rule.
pub(crate) fn geometric_relations<'a>(
    options: &SceneGraphSettings,
    changed: &[ObjectId],
    all: &[ObjectId],
    shape_of: &dyn Fn(ObjectId) -> (Cow<'a, PlacedShape>, Pose2),
) -> Vec<Triple> {
    let geo: Vec<(ObjectId, Cow<'a, PlacedShape>, Pose2, actgraph_geometry::Aabb)> = all
        .iter()
        .map(|&id| {
            let (s, p) = shape_of(id);
            let b = s.aabb();
            (id, s, p, b)
        })
        .collect();
    let reach = options.reach();
    let mut out = Vec::new();
    for &a in changed {
        let Ok(ia) = geo.binary_search_by(|g| g.0.cmp(&a)) else { continue };
        let (_, sa, pa, ba) = &geo[ia];
        for (b, sb, pb, bb) in &geo {
            // each unordered pair once: skip b in `changed` below a
            if *b == a || (*b < a && changed.binary_search(b).is_ok()) {
                continue;
            }
            let d = match options.distance {
                DistanceRule::Centre => (pa.position() - pb.position()).norm(),
                DistanceRule::Boundary => {
                    let gx = (ba.min.x - bb.max.x).max(bb.min.x - ba.max.x).max(0.0);
                    let gy = (ba.min.y - bb.max.y).max(bb.min.y - ba.max.y).max(0.0);
                    if gx.hypot(gy) >= reach {
                        continue;
                    }
                    shape_gap(sa, sb)
                }
            };
            for (band, p) in [(options.beside, Predicate::Beside), (options.around, Predicate::Around)] {
                if band.contains(d) {
                    out.push(Triple::new(a, p.clone(), *b));
                    out.push(Triple::new(*b, p, a));
                }
            }
        }
    }
    out
}

/// FNV-1a, 64 bit, over an explicit little-endian encoding.
struct Fnv(u64);

impl Fnv {
    fn new() -> Self {
        Fnv(0xcbf2_9ce4_8422_2325)
    }
    fn bytes(&mut self, b: &[u8]) {
        for &x in b {
            self.0 ^= u64::from(x);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }
    fn u32(&mut self, v: u32) {
        self.bytes(&v.to_le_bytes());
    }
    fn i64(&mut self, v: i64) {
        self.bytes(&v.to_le_bytes());
    }
    fn predicate(&mut self, p: &Predicate) {
        let tag: u8 = match p {
            Predicate::Around => 0,
            Predicate::Beside => 1,
            Predicate::In => 2,
            Predicate::On => 3,
            Predicate::Held => 4,
            Predicate::Free => 5,
            Predicate::Other(_) => 6,
        };
        self.bytes(&[tag]);
        if let Predicate::Other(s) = p {
            self.bytes(s.as_bytes());
            self.bytes(&[0xff]);
        }
    }
}

impl WorldState {
    /// A state from its parts (sorted and deduplicated here).
    pub(crate) fn from_parts(
        model: Arc<WorldModel>,
        mut relations: Vec<Triple>,
        mut deleted: Vec<ObjectId>,
        mut poses: Vec<(ObjectId, Pose2)>,
        mut states: Vec<(ObjectId, ObjectState)>,
    ) -> Self {
        relations.sort();
        relations.dedup();
        deleted.sort();
        deleted.dedup();
        poses.sort_by_key(|p| p.0);
        poses.dedup_by_key(|p| p.0);
        states.sort_by_key(|p| p.0);
        states.dedup_by_key(|p| p.0);
        let mut s = WorldState { model, relations, deleted, poses, states, fingerprint: 0 };
        s.fingerprint = s.compute_fingerprint();
        s
    }

    /// The shared model.
    pub fn model(&self) -> &Arc<WorldModel> {
        &self.model
    }

    /// Every relation (the edges of `G^s`), sorted, unique; `around` /
    /// `beside` appear in both directions.
    pub fn relations(&self) -> &[Triple] {
        &self.relations
    }

    /// The relations whose subject is `id`.
    pub fn relations_of(&self, id: ObjectId) -> &[Triple] {
        subject_range(&self.relations, id)
    }

    /// Whether `subject predicate object` holds.
    pub fn holds(&self, subject: ObjectId, predicate: &Predicate, object: ObjectId) -> bool {
        self.relations_of(subject).iter().any(|t| &t.predicate == predicate && t.object == object)
    }

    /// Whether a relation written with id strings holds (`bottle1 on
    /// table1`; `robot` or the robot's name in `x held robot` means any
    /// gripper or the robot). Unknown ids do not hold.
    pub fn holds_relation(&self, r: &Relation) -> bool {
        let (Some(s), Some(o)) = (self.model.find(&r.subject), self.model.find(&r.object)) else {
            return false;
        };
        let p = Predicate::parse(&r.predicate);
        if p == Predicate::Held && o == self.model.robot() {
            return self.holds(s, &p, o) || self.model.grippers().iter().any(|&g| self.holds(s, &p, g));
        }
        self.holds(s, &p, o)
    }

    /// Whether every relation of a goal holds (`task.goal.relations`).
    pub fn satisfies(&self, goal: &[Relation]) -> bool {
        goal.iter().all(|r| self.holds_relation(r))
    }

    /// Whether an object state of a goal holds (`fridge closed`); unknown
    /// ids do not.
    pub fn holds_goal_state(&self, g: &GoalState) -> bool {
        self.model.find(&g.object).is_some_and(|id| self.is_present(id) && self.is_in_state(id, &g.state))
    }

    /// Whether the symbolic part of a goal holds: every relation and every
    /// object state (the position is the layer's, not the state's).
    pub fn satisfies_goal(&self, goal: &Goal) -> bool {
        self.satisfies(&goal.relations) && goal.states.iter().all(|g| self.holds_goal_state(g))
    }

    /// The deleted objects, sorted.
    pub fn deleted(&self) -> &[ObjectId] {
        &self.deleted
    }

    /// Whether `id` is marked deleted.
    pub fn is_deleted(&self, id: ObjectId) -> bool {
        self.deleted.binary_search(&id).is_ok()
    }

    /// Whether `id` is part of the state (not deleted).
    pub fn is_present(&self, id: ObjectId) -> bool {
        !self.is_deleted(id)
    }

    /// Where a present object is (a deleted one is reported as in the
    /// environment).
    pub fn location(&self, id: ObjectId) -> Location {
        if at_robot(&self.model, &self.relations, id) { Location::Robot } else { Location::Environment }
    }

    /// What `id` stands on / is in / is held by (its first `on`, `in` or
    /// `held` relation).
    pub fn support(&self, id: ObjectId) -> Option<(&Predicate, ObjectId)> {
        support_in(&self.relations, id).map(|t| (&t.predicate, t.object))
    }

    /// The object a gripper (or any holder) holds.
    pub fn held_by(&self, holder: ObjectId) -> Option<ObjectId> {
        self.relations
            .iter()
            .find(|t| t.predicate == Predicate::Held && t.object == holder)
            .map(|t| t.subject)
    }

    /// The object the robot holds (in its first gripper, or by the robot
    /// itself when it has no gripper).
    pub fn holding(&self) -> Option<ObjectId> {
        self.model.grippers().iter().chain([&self.model.robot()]).find_map(|&g| self.held_by(g))
    }

    /// The pose of a present environment object in the environment; None
    /// for deleted objects, objects at the robot and robot parts.
    pub fn pose(&self, id: ObjectId) -> Option<Pose2> {
        let o = self.model.object(id);
        if o.is_robot_part() || self.is_deleted(id) || self.location(id) == Location::Robot {
            return None;
        }
        Some(self.raw_pose(id))
    }

    /// The pose override or the initial pose of an environment object.
    fn raw_pose(&self, id: ObjectId) -> Pose2 {
        pose_in(&self.model, &self.poses, id)
    }

    /// The shape of a present environment object placed at its pose; None
    /// where [`WorldState::pose`] is None.
    pub fn placed_shape(&self, id: ObjectId) -> Option<Cow<'_, PlacedShape>> {
        self.pose(id)?;
        Some(placed_in(&self.model, &self.poses, &self.states, id))
    }

    /// The named state of an object that is not in the state it starts in
    /// (`open` for an opened door, with its shape); None in its initial
    /// state. [`WorldState::state_name`] gives the name in either case.
    pub fn object_state(&self, id: ObjectId) -> Option<&ObjectState> {
        self.states.binary_search_by_key(&id, |s| s.0).ok().map(|i| &self.states[i].1)
    }

    /// The named state an object is in (`closed`): the state it was put
    /// into, else the one it starts in; None for objects without states.
    pub fn state_name(&self, id: ObjectId) -> Option<&str> {
        self.object_state(id).map(|s| s.name.as_str()).or_else(|| self.model.object(id).initial_state_name())
    }

    /// Whether `id` is in the named state `name`.
    pub fn is_in_state(&self, id: ObjectId, name: &str) -> bool {
        self.state_name(id) == Some(name)
    }

    /// Whether an environment object blocks the base in its present named
    /// state (objects without states, and states the scene does not
    /// declare, do).
    pub fn blocks_in_state(&self, id: ObjectId) -> bool {
        self.declared_state(id).is_none_or(|d| d.obstacle)
    }

    /// Whether what is `in` this object is out of reach in its present
    /// named state (a closed fridge).
    pub fn hides_contents(&self, id: ObjectId) -> bool {
        self.declared_state(id).is_some_and(|d| d.hides_contents)
    }

    /// The declaration of the named state `id` is in now (None: no named
    /// state, or one the scene does not declare).
    pub fn declared_state(&self, id: ObjectId) -> Option<&crate::DeclaredState> {
        self.state_name(id).and_then(|n| self.model.object(id).declared_state(n))
    }

    /// The container that hides `id` from the robot's reach: the nearest
    /// object it is (directly or through other containers) `in` whose
    /// state hides its contents; None when the robot can reach it.
    pub fn hidden_by(&self, id: ObjectId) -> Option<ObjectId> {
        let mut cur = id;
        for _ in 0..self.model.len() {
            let (p, up) = self.support(cur)?;
            if *p == Predicate::In && self.hides_contents(up) {
                return Some(up);
            }
            if !p.is_support() || up == cur {
                return None;
            }
            cur = up;
        }
        None
    }

    /// The shape of an environment object in this state (in its own
    /// frame): its state's shape, else its initial shape.
    pub fn shape(&self, id: ObjectId) -> Option<&Shape> {
        self.object_state(id).and_then(|s| s.shape.as_ref()).or(self.model.object(id).shape.as_ref())
    }

    /// Present environment objects that are in the environment, by id.
    pub fn environment_objects(&self) -> Vec<ObjectId> {
        self.model
            .ids()
            .filter(|&id| {
                self.model.object(id).kind == ObjectKind::Environment
                    && self.is_present(id)
                    && self.location(id) == Location::Environment
            })
            .collect()
    }

    /// Ids of scene objects that are not obstacles for the base in this
    /// state: deleted, at the robot, standing on / in / held by something,
    /// or in a named state that does not block (an open door). Pass them to
    /// [`WorldGeometry::without`](crate::WorldGeometry::without).
    pub fn non_obstacles(&self) -> Vec<&str> {
        self.model
            .ids()
            .filter(|&id| self.model.object(id).kind == ObjectKind::Environment)
            .filter(|&id| {
                self.is_deleted(id)
                    || self.location(id) == Location::Robot
                    || self.support(id).is_some()
                    || !self.blocks_in_state(id)
            })
            .map(|id| self.model.name(id))
            .collect()
    }

    /// Free-standing environment objects whose pose differs from the
    /// initial one (obstacles that moved), with the new pose. Empty for
    /// the shipped knowledge (a pushed object is deleted, not moved).
    pub fn moved(&self) -> Vec<(ObjectId, Pose2)> {
        self.poses.iter().filter(|(id, _)| self.is_free_standing(*id)).copied().collect()
    }

    /// Whether a present environment object stands in the environment on
    /// its own (an obstacle for the base).
    fn is_free_standing(&self, id: ObjectId) -> bool {
        self.is_present(id) && self.location(id) == Location::Environment && self.support(id).is_none()
    }

    /// Free-standing environment objects whose obstacle differs from the
    /// initial one: moved, or in another state with another shape (a door
    /// closed that started open); by id, each with its placed shape in this
    /// state. Objects whose present state does not block are not here
    /// (they are [`WorldState::non_obstacles`]). A builder switches these
    /// objects off in the initial geometry and adds the placed shapes.
    pub fn replaced_obstacles(&self) -> Vec<(ObjectId, PlacedShape)> {
        let mut ids: Vec<ObjectId> =
            self.poses.iter().map(|p| p.0).chain(self.states.iter().map(|s| s.0)).collect();
        ids.sort_unstable();
        ids.dedup();
        ids.into_iter()
            .filter(|&id| self.is_free_standing(id) && self.blocks_in_state(id))
            .map(|id| (id, placed_in(&self.model, &self.poses, &self.states, id).into_owned()))
            .collect()
    }

    /// The rounded pose cell of an environment object at `pose`.
    fn cell(&self, id: ObjectId, pose: &Pose2) -> [i64; 3] {
        let o = self.model.options();
        let yaw = match self.model.object(id).shape {
            Some(Shape::Circle(_)) | None => 0,
            Some(_) => {
                let turns = (std::f64::consts::TAU / o.yaw_grid).round().max(1.0) as i64;
                ((normalize_angle(pose.yaw) / o.yaw_grid).round() as i64).rem_euclid(turns)
            }
        };
        [(pose.x / o.pose_grid).round() as i64, (pose.y / o.pose_grid).round() as i64, yaw]
    }

    /// The canonical form compared by world-state equality.
    pub fn key(&self) -> StateKey {
        let relations = self.relations.iter().filter(|t| !t.predicate.is_geometric()).cloned().collect();
        let poses = self
            .model
            .ids()
            .filter(|&id| {
                self.model.object(id).kind == ObjectKind::Environment
                    && self.is_present(id)
                    && self.support(id).is_none()
            })
            .map(|id| (id, self.cell(id, &self.raw_pose(id))))
            .collect();
        let states = self.states.iter().map(|(id, s)| (*id, s.name.clone())).collect();
        StateKey { relations, deleted: self.deleted.clone(), poses, states }
    }

    /// A stable 64-bit hash of [`WorldState::key`].
    pub fn fingerprint(&self) -> u64 {
        self.fingerprint
    }

    fn compute_fingerprint(&self) -> u64 {
        let k = self.key();
        let mut h = Fnv::new();
        for t in &k.relations {
            h.u32(t.subject.0);
            h.predicate(&t.predicate);
            h.u32(t.object.0);
        }
        h.bytes(&[0xfe]);
        for d in &k.deleted {
            h.u32(d.0);
        }
        h.bytes(&[0xfe]);
        for (id, c) in &k.poses {
            h.u32(id.0);
            for v in c {
                h.i64(*v);
            }
        }
        if !k.states.is_empty() {
            h.bytes(&[0xfe]);
            for (id, name) in &k.states {
                h.u32(id.0);
                h.bytes(name.as_bytes());
                h.bytes(&[0xff]);
            }
        }
        h.0
    }

    /// The canonical form as text, one fact per line, sorted: `a pred b`
    /// for symbolic relations, `x removed`, `x at (cx, cy, cyaw)` for the
    /// rounded cells, `x is open` for objects not in the state they start
    /// in. Equal states have equal text.
    pub fn canonical_text(&self) -> String {
        let k = self.key();
        let m = &self.model;
        let mut out = String::new();
        for t in &k.relations {
            out.push_str(&format!("{} {} {}\n", m.name(t.subject), t.predicate, m.name(t.object)));
        }
        for d in &k.deleted {
            out.push_str(&format!("{} removed\n", m.name(*d)));
        }
        for (id, c) in &k.poses {
            out.push_str(&format!("{} at ({}, {}, {})\n", m.name(*id), c[0], c[1], c[2]));
        }
        for (id, name) in &k.states {
            out.push_str(&format!("{} is {name}\n", m.name(*id)));
        }
        out
    }

    /// What changed from `before` to this state, for reports: `person1
    /// removed`, `chair1 moved to [1.5, 2.0, 0.0]`, `door1 open`,
    /// `-bottle1 on table1`, `+bottle1 held manipulator` (removals first,
    /// then moves and object states, then removed and added relations;
    /// geometric relations and relations of removed objects left out; a
    /// moved pose to millimetres).
    pub fn changes_from(&self, before: &WorldState) -> Vec<String> {
        let m = &self.model;
        let mut out: Vec<String> = self
            .deleted
            .iter()
            .filter(|d| !before.is_deleted(**d))
            .map(|d| format!("{} removed", m.name(*d)))
            .collect();
        let mm = |v: f64| (v * 1000.0).round() / 1000.0;
        for (id, p) in self.moved() {
            if before.is_free_standing(id) && before.raw_pose(id) == p {
                continue;
            }
            out.push(format!("{} moved to [{}, {}, {}]", m.name(id), mm(p.x), mm(p.y), mm(p.yaw)));
        }
        let mut stated: Vec<ObjectId> = self.states.iter().chain(&before.states).map(|s| s.0).collect();
        stated.sort_unstable();
        stated.dedup();
        for id in stated {
            if self.is_present(id)
                && let Some(now) = self.state_name(id)
                && before.state_name(id) != Some(now)
            {
                out.push(format!("{} {now}", m.name(id)));
            }
        }
        let text = |t: &Triple| format!("{} {} {}", m.name(t.subject), t.predicate, m.name(t.object));
        let symbolic = |t: &&Triple| !t.predicate.is_geometric();
        for t in before.relations.iter().filter(symbolic) {
            if self.relations.binary_search(t).is_err()
                && !self.is_deleted(t.subject)
                && !self.is_deleted(t.object)
            {
                out.push(format!("-{}", text(t)));
            }
        }
        for t in self.relations.iter().filter(symbolic) {
            if before.relations.binary_search(t).is_err() {
                out.push(format!("+{}", text(t)));
            }
        }
        out
    }

    /// The predicted world state after a symbolic change
    /// (PredictWorldState): relations removed and added, objects deleted,
    /// then what follows from it, without rebuilding the rest:
    ///
    /// * objects standing on / in / held by a deleted object are deleted
    ///   too (a person who steps aside takes what they hold), and every
    ///   relation of a deleted object goes;
    /// * each gripper is `free` exactly when it holds nothing;
    /// * an object that leaves the robot or changes its support takes the
    ///   pose of its new support (its initial pose when that is the
    ///   support it had in `W_0`, so a bottle put back is where it was);
    /// * `around` / `beside` are recomputed for the objects whose place
    ///   changed only.
    pub fn apply(&self, change: &StateChange) -> WorldState {
        let m = &*self.model;
        let mut rel = self.relations.clone();
        if !change.remove.is_empty() {
            rel.retain(|t| t.predicate.is_geometric() || !change.remove.contains(t));
        }
        let is_gripper = |id: ObjectId| m.grippers().contains(&id);
        for t in &change.add {
            let derived =
                t.predicate.is_geometric() || (t.predicate == Predicate::Free && is_gripper(t.subject));
            if !derived {
                rel.push(t.clone());
            }
        }
        rel.sort();
        rel.dedup();

        // deletion, cascading to what stands on / in / is held by the deleted
        let mut deleted = self.deleted.clone();
        let mut queue: Vec<ObjectId> =
            change.delete.iter().copied().filter(|&d| !m.object(d).is_robot_part()).collect();
        while let Some(d) = queue.pop() {
            if let Err(i) = deleted.binary_search(&d) {
                deleted.insert(i, d);
                queue.extend(
                    rel.iter()
                        .filter(|t| {
                            t.object == d && t.predicate.is_support() && !m.object(t.subject).is_robot_part()
                        })
                        .map(|t| t.subject),
                );
            }
        }
        let gone = |id: &ObjectId| deleted.binary_search(id).is_ok();
        rel.retain(|t| !gone(&t.subject) && !gone(&t.object));

        // free follows held
        rel.retain(|t| !(t.predicate == Predicate::Free && is_gripper(t.subject)));
        for &g in m.grippers() {
            if !rel.iter().any(|t| t.predicate == Predicate::Held && t.object == g) {
                rel.push(Triple::new(g, Predicate::Free, g));
            }
        }
        rel.sort();
        rel.dedup();

        // places: explicit moves and object states, then location and support
        let mut poses = self.poses.clone();
        poses.retain(|(id, _)| !gone(id));
        let mut states = self.states.clone();
        states.retain(|(id, _)| !gone(id));
        let mut changed: Vec<ObjectId> = Vec::new();
        let is_env = |id: ObjectId| m.object(id).kind == ObjectKind::Environment && !gone(&id);
        for &(id, pose) in change.moves.iter().filter(|(id, _)| is_env(*id)) {
            let initial = m.object(id).pose;
            set_pose(&mut poses, id, (initial != Some(pose)).then_some(pose));
            changed.push(id);
        }
        for (id, st) in change.states.iter().filter(|(id, _)| is_env(*id)) {
            let o = m.object(*id);
            let at = states.binary_search_by_key(id, |s| s.0);
            if o.initial_state_name() == Some(st.name.as_str()) {
                // back in the state it starts in: its initial shape, no override
                if let Ok(i) = at {
                    states.remove(i);
                }
            } else {
                let shape = st.shape.clone().or_else(|| {
                    o.declared_state(&st.name).map(|d| d.shape.clone()).or_else(|| o.shape.clone())
                });
                let resolved = ObjectState { name: st.name.clone(), shape };
                match at {
                    Ok(i) => states[i].1 = resolved,
                    Err(i) => states.insert(i, (*id, resolved)),
                }
            }
            changed.push(*id);
        }
        for id in m.ids().filter(|&id| m.object(id).kind == ObjectKind::Environment && !gone(&id)) {
            let (old_robot, new_robot) = (self.location(id) == Location::Robot, at_robot(m, &rel, id));
            let old_sup = support_in(&self.relations, id).map(|t| t.object);
            let new_sup = support_in(&rel, id).map(|t| t.object);
            if old_robot == new_robot && old_sup == new_sup {
                continue;
            }
            if !changed.contains(&id) {
                changed.push(id);
            }
            if new_robot {
                set_pose(&mut poses, id, None);
                continue;
            }
            let Some(s) = new_sup.filter(|&s| !m.object(s).is_robot_part() && !at_robot(m, &rel, s)) else {
                continue;
            };
            if m.initial_support(id) == Some(s) {
                set_pose(&mut poses, id, None);
            } else {
                let at = pose_in(m, &poses, s);
                let yaw = m.object(id).pose.map_or(0.0, |p| p.yaw);
                set_pose(&mut poses, id, Some(Pose2::new(at.x, at.y, yaw)));
            }
        }

        // around / beside for the objects whose place changed
        changed.sort_unstable();
        changed.dedup();
        if !changed.is_empty() {
            rel.retain(|t| {
                !(t.predicate.is_geometric()
                    && (changed.binary_search(&t.subject).is_ok()
                        || changed.binary_search(&t.object).is_ok()))
            });
            let at_env: Vec<ObjectId> = m
                .ids()
                .filter(|&id| {
                    m.object(id).kind == ObjectKind::Environment && !gone(&id) && !at_robot(m, &rel, id)
                })
                .collect();
            let moved: Vec<ObjectId> =
                changed.iter().copied().filter(|c| at_env.binary_search(c).is_ok()).collect();
            let shape_of = |id: ObjectId| (placed_in(m, &poses, &states, id), pose_in(m, &poses, id));
            rel.extend(geometric_relations(m.options(), &moved, &at_env, &shape_of));
        }
        WorldState::from_parts(self.model.clone(), rel, deleted, poses, states)
    }
}

/// The pose of an environment object: its override or its initial pose.
fn pose_in(model: &WorldModel, poses: &[(ObjectId, Pose2)], id: ObjectId) -> Pose2 {
    match poses.binary_search_by_key(&id, |p| p.0) {
        Ok(i) => poses[i].1,
        Err(_) => model.object(id).pose.unwrap_or_else(Pose2::identity),
    }
}

/// The placed shape of an environment object at its current pose, in its
/// current state.
fn placed_in<'a>(
    model: &'a WorldModel,
    poses: &[(ObjectId, Pose2)],
    states: &[(ObjectId, ObjectState)],
    id: ObjectId,
) -> Cow<'a, PlacedShape> {
    let o = model.object(id);
    let state = states.binary_search_by_key(&id, |s| s.0).ok().and_then(|i| states[i].1.shape.as_ref());
    let pose = poses.binary_search_by_key(&id, |p| p.0).ok().map(|i| poses[i].1);
    match (state, pose) {
        (None, None) => Cow::Borrowed(o.placed.as_ref().expect("environment objects have shapes")),
        (shape, pose) => {
            let shape = shape.or(o.shape.as_ref()).expect("environment objects have shapes");
            Cow::Owned(shape.placed(&pose.unwrap_or_else(|| pose_in(model, poses, id))))
        }
    }
}

fn set_pose(poses: &mut Vec<(ObjectId, Pose2)>, id: ObjectId, pose: Option<Pose2>) {
    match (poses.binary_search_by_key(&id, |p| p.0), pose) {
        (Ok(i), Some(p)) => poses[i].1 = p,
        (Ok(i), None) => {
            poses.remove(i);
        }
        (Err(i), Some(p)) => poses.insert(i, (id, p)),
        (Err(_), None) => {}
    }
}

impl PartialEq for WorldState {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.model, &other.model)
            && self.fingerprint == other.fingerprint
            && self.key() == other.key()
    }
}

impl Eq for WorldState {}

impl Hash for WorldState {
    fn hash<H: Hasher>(&self, state: &mut H) {
        state.write_u64(self.fingerprint);
    }
}

impl fmt::Debug for WorldState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("WorldState")
            .field("fingerprint", &format_args!("{:016x}", self.fingerprint))
            .field("relations", &self.relations.len())
            .field("deleted", &self.deleted.len())
            .field("moved", &self.poses.len())
            .finish()
    }
}

impl fmt::Display for WorldState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.canonical_text())
    }
}
