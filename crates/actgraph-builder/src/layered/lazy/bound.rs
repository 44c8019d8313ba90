//! The lower bound of the goal-directed search: from a world state and a
//! robot position, what the rest of any plan must still cost at least.
//!
//! Two parts, both read from the knowledge records (`docs/wdag.md`, "The
//! lower bound"):
//!
//! * **actions**: every goal relation that does not hold yet needs an
//!   *achiever* (an action whose effect pattern adds a relation of that
//!   predicate between objects of those labels) still to be executed; and
//!   a precondition of every achiever that names the goal's own objects
//!   (`item held hand` for `place item on table`) and does not hold yet
//!   needs an achiever of its own before. These *needed atoms* are
//!   distinct, and when every action adds at most one relation of a
//!   needed predicate, distinct atoms need distinct executions: the bound
//!   is the sum of their cheapest achievers' costs (else their maximum);
//! * **movement**: the robot must still come within reach of each needed
//!   atom's achiever target (its execution positions lie within the
//!   appropriate distance of the target's outline) and end at the goal
//!   position: the straight line to the farthest of these regions.
//!
//! A region is used only where the target cannot have moved before the
//! achiever runs: targets whose label no action ever picks up (held from
//! the environment), and objects in the environment whose every pick-up is
//! executed at the object itself. Plugins that do not follow their record
//! ([`ActionPlugin::follows_record`]) switch the action part off (their
//! effect is unknown).
//!
//! [`ActionPlugin::follows_record`]: actgraph_knowledge::ActionPlugin::follows_record

use super::super::BuildInput;
use actgraph_geometry::{PlacedShape, Point};
use actgraph_knowledge::{ActionKind, KnowledgeError};
use actgraph_knowledge::{ActionRegistry, DeclaredEffect, Knowledge, Placement, PoseRequest, Trigger};
use actgraph_scene::Relation;
use actgraph_scene::scene_graph::{Location, ObjectId, Predicate, WorldModel, WorldState};
use std::collections::BTreeSet;
use std::sync::Arc;

/// One side of a needed atom: a given object, or any object of a label.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
enum Side {
    Object(ObjectId),
    Label(String),
}

/// A relation that must still be made true.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
struct Atom {
    subject: Side,
    predicate: Predicate,
    object: Side,
}

/// An action record that can add atoms (its effect pattern's relations).
#[derive(Debug, Clone)]
struct Adder {
    /// Index into the knowledge's actions.
    action: usize,
    cost: f64,
    appropriate_distance: f64,
    /// Role index of the target.
    target: usize,
    /// Role labels.
    labels: Vec<String>,
    /// Where each role's object must be before.
    at: Vec<Option<Location>>,
    /// Added relations `(subject role, predicate, object role)`.
    adds: Vec<(usize, Predicate, usize)>,
    /// Non-geometric precondition relations `(subject role, predicate, object role)`.
    pre: Vec<(usize, Predicate, usize)>,
    /// Named states the effect puts roles into `(role, state)`.
    sets: Vec<(usize, String)>,
}

/// One goal relation, resolved.
#[derive(Debug, Clone)]
struct Goal {
    subject: ObjectId,
    predicate: Predicate,
    /// The object, or every gripper for `x held robot`.
    objects: Vec<ObjectId>,
    /// The relation as written (for `holds_relation`).
    relation: Relation,
}

/// The lower bound of one world state, before the robot's position.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct StateBound {
    /// Cost of the actions still needed (metre-equivalents).
    pub(crate) actions: f64,
    /// Regions the robot must still reach.
    pub(crate) regions: Vec<Region>,
    /// False when some goal relation can never hold from this state.
    pub(crate) reachable: bool,
    /// Items still to be carried: the region where each is picked up, the
    /// region where it is put down, and the least way between them.
    pub(crate) chains: Vec<(Region, Region, f64)>,
    /// With one hand, per item still to be carried: the least way to its
    /// pick-up region from another item's put-down region.
    pub(crate) back: Vec<f64>,
    /// Items in hand: the region where each is put down.
    pub(crate) open: Vec<Region>,
    /// How many items the robot can hold at once (0: no carrying structure).
    pub(crate) capacity: usize,
}

/// Where an action can be executed: within `radius` of one of `points`
/// (the plugin's candidate poses with radius 0, or the target's centre
/// with its reach).
#[derive(Debug, Clone)]
pub(crate) struct Region {
    /// Index in the bound's region cache (equal regions, equal ids).
    pub(crate) id: u32,
    pub(crate) points: Arc<[Point]>,
    pub(crate) radius: f64,
}

impl PartialEq for Region {
    fn eq(&self, other: &Self) -> bool {
        self.id == other.id
    }
}

/// A region's cache key: the action, the target, the bits of its pose.
type RegionKey = (usize, u32, [u64; 3]);

/// The straight-line gap between two regions.
fn gap(a: &Region, b: &Region) -> f64 {
    a.points.iter().map(|x| into(x, b)).fold(f64::INFINITY, f64::min) - a.radius
}

/// The straight-line distance from `p` into a region.
fn into(p: &Point, r: &Region) -> f64 {
    r.points.iter().map(|x| ((x - p).norm() - r.radius).max(0.0)).fold(f64::INFINITY, f64::min)
}

impl StateBound {
    /// The bound at robot position `p`: the actions, plus the larger of
    /// the farthest region and the carrying bound.
    pub(crate) fn at(&self, p: &Point, goal: Option<&Point>) -> f64 {
        let mut far = goal.map_or(0.0, |g| (g - p).norm());
        for r in &self.regions {
            far = far.max(into(p, r));
        }
        self.actions + far.max(self.carrying(p))
    }

    /// The carrying bound (`docs/wdag.md`): every item still to be carried
    /// is carried at least the gap between its two regions, items in hand
    /// at least into their put-down region, at most `capacity` at a time;
    /// with one hand, the robot also goes from each put-down to the next
    /// pick-up.
    fn carrying(&self, p: &Point) -> f64 {
        if self.capacity == 0 || (self.chains.is_empty() && self.open.is_empty()) {
            return 0.0;
        }
        let carried: f64 =
            self.chains.iter().map(|c| c.2).sum::<f64>() + self.open.iter().map(|r| into(p, r)).sum::<f64>();
        if self.capacity > 1 {
            return carried / self.capacity as f64;
        }
        if self.chains.is_empty() {
            return carried;
        }
        // every pick-up but the first follows a put-down; without an item in
        // hand the first comes from here
        let back: f64 = self.back.iter().sum();
        if self.open.is_empty() {
            let first = self.chains.iter().map(|(pick, _, _)| into(p, pick)).fold(f64::INFINITY, f64::min);
            let skipped = self.back.iter().copied().fold(0.0, f64::max);
            carried + back - skipped + first
        } else {
            carried + back
        }
    }
}

/// What the bound is computed from.
pub(crate) struct LowerBound {
    goals: Arc<[Goal]>,
    /// The goal's object states `(object, state)`.
    goal_states: Vec<(ObjectId, String)>,
    adders: Vec<Adder>,
    /// Whether the action costs may be summed (see the module docs).
    sum: bool,
    /// Whether the action part is used at all.
    actions_known: bool,
    /// Labels whose objects some action picks up from the environment at
    /// another role than the target (their regions cannot be trusted).
    moved_elsewhere: BTreeSet<String>,
    /// Labels some action picks up from the environment at all.
    picked: BTreeSet<String>,
    /// The holder label and how many holders the robot has, when every
    /// pick-up needs its holder free (one item per holder).
    capacity: Option<(String, usize)>,
    /// The movement graph of the most open world, for the carrying bound.
    relaxed: Option<Relaxed>,
    knowledge: Knowledge,
    plugins: ActionRegistry,
    /// Regions by (action, target, target pose bits).
    regions: std::cell::RefCell<std::collections::HashMap<RegionKey, Option<Region>>>,
    /// The least ways between regions, by ids.
    ways: std::collections::HashMap<(u32, u32), f64>,
    model: Arc<WorldModel>,
}

fn label_ok(model: &WorldModel, id: ObjectId, label: &str) -> bool {
    actgraph_knowledge::label_matches(model.label(id), label)
}

impl LowerBound {
    /// The bound for `scene`'s goal relations under `knowledge`.
    pub(crate) fn new(input: &BuildInput<'_>, model: &Arc<WorldModel>) -> Result<Self, KnowledgeError> {
        let (scene, knowledge, plugins) = (input.scene, input.knowledge, input.plugins);
        let mut adders = Vec::new();
        let mut actions_known = true;
        for (i, a) in knowledge.actions.iter().enumerate() {
            if a.kind == ActionKind::Prohibition {
                continue;
            }
            let plugin = knowledge.plugin_of(a, plugins)?;
            if !plugin.follows_record() || matches!(a.effect, DeclaredEffect::ByPlugin) {
                actions_known = false;
            }
            let (Trigger::Pattern(w), DeclaredEffect::Pattern(effect)) = (&a.trigger, &a.effect) else {
                if a.changes_state() && !matches!(a.effect, DeclaredEffect::RemoveInfluenced) {
                    actions_known = false;
                }
                continue;
            };
            let Some(target) = w.target else { continue };
            let rel =
                |r: &actgraph_scene::scene_graph::PatternRelation| (r.subject, r.predicate.clone(), r.object);
            adders.push(Adder {
                action: i,
                cost: a.cost,
                appropriate_distance: a.appropriate_distance,
                target,
                labels: w.roles.iter().map(|r| r.label.clone()).collect(),
                at: w.roles.iter().map(|r| r.at).collect(),
                adds: effect.pattern.relations.iter().map(rel).collect(),
                pre: w
                    .precondition
                    .relations()
                    .iter()
                    .filter(|r| !r.predicate.is_geometric() && r.predicate != Predicate::Free)
                    .map(rel)
                    .collect(),
                sets: effect.pattern.states.clone(),
            });
        }
        let mut goals = Vec::new();
        for r in &scene.task.goal.relations {
            let (Some(s), Some(o)) = (model.find(&r.subject), model.find(&r.object)) else { continue };
            let predicate = Predicate::parse(&r.predicate);
            let objects = if predicate == Predicate::Held && o == model.robot() {
                let mut v = model.grippers().to_vec();
                v.push(o);
                v
            } else {
                vec![o]
            };
            goals.push(Goal { subject: s, predicate, objects, relation: r.clone() });
        }
        let mut moved_elsewhere = BTreeSet::new();
        let mut picked = BTreeSet::new();
        for a in &adders {
            for (s, p, _) in &a.adds {
                let from_environment = a.at[*s] != Some(Location::Robot);
                if *p == Predicate::Held && from_environment {
                    picked.insert(a.labels[*s].clone());
                    if *s != a.target {
                        moved_elsewhere.insert(a.labels[*s].clone());
                    }
                }
            }
        }
        let goal_states: Vec<(ObjectId, String)> = scene
            .task
            .goal
            .states
            .iter()
            .filter_map(|g| model.find(&g.object).map(|id| (id, g.state.clone())))
            .collect();
        // summing is safe when no action makes two needed atoms true: two
        // relations of needed predicates, or a needed relation and a goal
        // state, or two goal states
        let mut needed: BTreeSet<Predicate> = goals.iter().map(|g| g.predicate.clone()).collect();
        for a in &adders {
            if a.adds.iter().any(|(_, p, _)| needed.contains(p)) {
                needed.extend(a.pre.iter().map(|(_, p, _)| p.clone()));
            }
        }
        let states_needed = usize::from(!goal_states.is_empty());
        let sum = adders.iter().all(|a| {
            a.adds.iter().filter(|(_, p, _)| needed.contains(p)).count() + states_needed * a.sets.len() <= 1
        });
        let capacity = carrying_capacity(knowledge, model);
        let relaxed = capacity.as_ref().map(|_| Relaxed::new(input, knowledge, model));
        Ok(Self {
            goals: goals.into(),
            goal_states,
            adders,
            sum,
            actions_known,
            moved_elsewhere,
            picked,
            capacity,
            relaxed,
            knowledge: knowledge.clone(),
            plugins: plugins.clone(),
            regions: Default::default(),
            ways: Default::default(),
            model: model.clone(),
        })
    }

    /// Whether the bound sums action costs (else it takes their maximum).
    pub(crate) fn sums(&self) -> bool {
        self.sum
    }

    /// Whether the action part is in use (every plugin follows its record).
    pub(crate) fn uses_actions(&self) -> bool {
        self.actions_known
    }

    /// Whether `side` can be an object of role label `label`.
    fn side_ok(&self, side: &Side, label: &str) -> bool {
        match side {
            Side::Object(id) => label_ok(&self.model, *id, label),
            Side::Label(l) => actgraph_knowledge::label_matches(l, label),
        }
    }

    /// The adders of `atom` with the roles it binds: `(adder, subject role, object role)`.
    fn adders_of<'a>(&'a self, atom: &'a Atom) -> impl Iterator<Item = (&'a Adder, usize, usize)> + 'a {
        self.adders.iter().flat_map(move |a| {
            a.adds
                .iter()
                .filter(move |(s, p, o)| {
                    *p == atom.predicate
                        && self.side_ok(&atom.subject, &a.labels[*s])
                        && self.side_ok(&atom.object, &a.labels[*o])
                })
                .map(move |(s, _, o)| (a, *s, *o))
        })
    }

    /// Whether `atom` holds in `w`.
    fn holds(&self, w: &WorldState, atom: &Atom) -> bool {
        match (&atom.subject, &atom.object) {
            (Side::Object(s), Side::Object(o)) => w.holds(*s, &atom.predicate, *o),
            (Side::Object(s), Side::Label(l)) => w
                .relations_of(*s)
                .iter()
                .any(|t| t.predicate == atom.predicate && label_ok(&self.model, t.object, l)),
            (Side::Label(l), Side::Object(o)) => w.relations().iter().any(|t| {
                t.predicate == atom.predicate && t.object == *o && label_ok(&self.model, t.subject, l)
            }),
            (Side::Label(a), Side::Label(b)) => w.relations().iter().any(|t| {
                t.predicate == atom.predicate
                    && label_ok(&self.model, t.subject, a)
                    && label_ok(&self.model, t.object, b)
            }),
        }
    }

    /// The region within which `adder` is executed when its target role is
    /// bound to `target`, if it can be trusted in `w`.
    fn region(&self, w: &WorldState, adder: &Adder, target: ObjectId) -> Option<Region> {
        let label = self.model.label(target);
        let movable = self.picked.iter().any(|l| actgraph_knowledge::label_matches(label, l));
        if movable && (w.location(target) != Location::Environment || self.moved_elsewhere.contains(label)) {
            return None;
        }
        let pose = w.pose(target)?;
        let key = (adder.action, target.0, [pose.x.to_bits(), pose.y.to_bits(), pose.yaw.to_bits()]);
        if let Some(r) = self.regions.borrow().get(&key) {
            return r.clone();
        }
        let shape = w.placed_shape(target)?;
        let action = &self.knowledge.actions[adder.action];
        let mut region: Option<(Arc<[Point]>, f64)> = None;
        // an action with an action model may stand anywhere its field
        // reaches (`crate::action_model`): the disc below, grown to that reach
        let model_reach = action.action_model.as_ref().map(|m| m.group_radius + m.range.d[1]);
        let declared = !self.model.object(target).execution_poses.is_empty();
        if (action.placement != Placement::TowardReachable || declared)
            && model_reach.is_none()
            && let Ok(plugin) = self.knowledge.plugin_of(action, &self.plugins)
        {
            // the candidates themselves (the poses evenly spaced, or the
            // target's declared execution poses): the builder keeps a subset of them, unmoved;
            // a pose the footprint does not fit in the most open world fits in none
            let req = PoseRequest { action, state: w, target, pose, shape: &shape, toward: &[] };
            let fits = |c: &actgraph_knowledge::ExecutionPose| {
                self.relaxed.as_ref().is_none_or(|r| r.set.pose_free(&c.pose, &r.footprint))
            };
            let points: Vec<Point> =
                plugin.execution_poses(&req).iter().filter(|c| fits(c)).map(|c| c.pose.position()).collect();
            if !points.is_empty() {
                region = Some((points.into(), 1e-6));
            }
        }
        let (points, radius) = region.unwrap_or_else(|| {
            let c = pose.position();
            let outline = match shape.as_ref() {
                PlacedShape::Circle { center, radius } => (center - c).norm() + radius,
                PlacedShape::Polygon { vertices } => {
                    vertices.iter().map(|v| (v - c).norm()).fold(0.0, f64::max)
                }
            };
            let reach = adder.appropriate_distance.max(model_reach.unwrap_or(0.0));
            (vec![c].into(), outline + reach + 1e-6)
        });
        let mut cache = self.regions.borrow_mut();
        let r = Region { id: cache.len() as u32, points, radius };
        cache.insert(key, Some(r.clone()));
        Some(r)
    }

    /// The bound of world state `w` (without the robot's position).
    pub(crate) fn of_state(&mut self, w: &WorldState) -> StateBound {
        let mut out = StateBound {
            actions: 0.0,
            regions: Vec::new(),
            reachable: true,
            chains: Vec::new(),
            back: Vec::new(),
            open: Vec::new(),
            capacity: 0,
        };
        if !self.actions_known {
            return out;
        }
        // needed atoms with the cheapest cost and the region of their achievers
        let mut needed: Vec<(Atom, f64, Option<Region>)> = Vec::new();
        let goals = Arc::clone(&self.goals);
        for g in goals.iter() {
            if w.holds_relation(&g.relation) {
                continue;
            }
            let object = match g.objects.as_slice() {
                [one] => Side::Object(*one),
                more => Side::Label(self.model.label(more[0]).to_string()),
            };
            let atom = Atom { subject: Side::Object(g.subject), predicate: g.predicate.clone(), object };
            let mut cost = f64::INFINITY;
            let mut required: Option<BTreeSet<Atom>> = None;
            let mut regions: Vec<Option<Region>> = Vec::new();
            for (a, s, o) in self.adders_of(&atom) {
                // the precondition atoms of this achiever that name the goal's objects
                let bind = |role: usize| -> Option<Side> {
                    if role == s {
                        Some(atom.subject.clone())
                    } else if role == o {
                        Some(atom.object.clone())
                    } else {
                        None
                    }
                };
                let mut pre = BTreeSet::new();
                for (ps, pp, po) in &a.pre {
                    let (bs, bo) = (bind(*ps), bind(*po));
                    if bs.is_none() && bo.is_none() {
                        continue;
                    }
                    let p = Atom {
                        subject: bs.unwrap_or_else(|| Side::Label(a.labels[*ps].clone())),
                        predicate: pp.clone(),
                        object: bo.unwrap_or_else(|| Side::Label(a.labels[*po].clone())),
                    };
                    if !self.holds(w, &p) {
                        pre.insert(p);
                    }
                }
                cost = cost.min(a.cost);
                required = Some(match required {
                    None => pre,
                    Some(r) => r.intersection(&pre).cloned().collect(),
                });
                let target = match bind(a.target) {
                    Some(Side::Object(t)) => Some(t),
                    _ => None,
                };
                regions.push(target.and_then(|t| self.region(w, a, t)));
            }
            if !cost.is_finite() {
                out.reachable = false;
                return out;
            }
            let put_down = union_region(&regions);
            let required = required.unwrap_or_default();
            if let (Some((hand, k)), Some(put)) = (self.capacity.clone(), put_down.clone()) {
                let in_hand = w
                    .relations_of(g.subject)
                    .iter()
                    .any(|t| t.predicate == Predicate::Held && label_ok(&self.model, t.object, &hand));
                if in_hand {
                    out.open.push(put.clone());
                    out.capacity = k;
                }
                let carry = required.iter().find(|p| {
                    p.predicate == Predicate::Held
                        && p.subject == Side::Object(g.subject)
                        && p.object == Side::Label(hand.clone())
                });
                let pick = carry.and_then(|p| self.pick_region(w, p));
                if let Some(pick) = pick {
                    let way = self.way(&pick, &put);
                    out.chains.push((pick, put.clone(), way));
                    out.capacity = k;
                }
            }
            needed.push((atom, cost, put_down));
            for p in required {
                let mut c = f64::INFINITY;
                let mut rs = Vec::new();
                for (a, s, _) in self.adders_of(&p) {
                    c = c.min(a.cost);
                    let t = if a.target == s {
                        match &p.subject {
                            Side::Object(id) => Some(*id),
                            Side::Label(_) => None,
                        }
                    } else {
                        None
                    };
                    rs.push(t.and_then(|t| self.region(w, a, t)));
                }
                if !c.is_finite() {
                    out.reachable = false;
                    return out;
                }
                needed.push((p, c, union_region(&rs)));
            }
        }
        // every goal state not yet held needs an execution of an action that
        // puts an object of that label into that state
        let mut state_parts: Vec<(f64, Option<Region>)> = Vec::new();
        for (id, name) in &self.goal_states {
            if !w.is_present(*id) {
                out.reachable = false;
                return out;
            }
            if w.is_in_state(*id, name) {
                continue;
            }
            let mut cost = f64::INFINITY;
            let mut regions = Vec::new();
            for a in &self.adders {
                for (r, n) in &a.sets {
                    if n == name && label_ok(&self.model, *id, &a.labels[*r]) {
                        cost = cost.min(a.cost);
                        regions.push(if a.target == *r { self.region(w, a, *id) } else { None });
                    }
                }
            }
            if !cost.is_finite() {
                out.reachable = false;
                return out;
            }
            state_parts.push((cost, union_region(&regions)));
        }
        if out.capacity == 1 && !out.chains.is_empty() {
            // for each item, the least way to its pick-up from another item's put-down
            let chains = out.chains.clone();
            for (i, (pick, _, _)) in chains.iter().enumerate() {
                let mut b = f64::INFINITY;
                for (j, (_, put, _)) in chains.iter().enumerate() {
                    if i != j {
                        b = b.min(self.way(put, pick));
                    }
                }
                for put in &out.open {
                    b = b.min(self.way(put, pick));
                }
                out.back.push(if b.is_finite() { b } else { 0.0 });
            }
        }
        // an atom that one relation could satisfy together with an earlier one is counted once
        let mut kept: Vec<(Atom, f64, Option<Region>)> = Vec::new();
        for (atom, c, r) in needed {
            if let Some(k) = kept.iter_mut().find(|k| self.unifiable(&k.0, &atom)) {
                k.1 = k.1.max(c);
                continue;
            }
            kept.push((atom, c, r));
        }
        let costs = kept.iter().map(|k| k.1).chain(state_parts.iter().map(|s| s.0));
        out.actions = if self.sum { costs.sum() } else { costs.fold(0.0, f64::max) };
        out.regions =
            kept.into_iter().filter_map(|k| k.2).chain(state_parts.into_iter().filter_map(|s| s.1)).collect();
        out
    }

    /// The least way between two regions: over the relaxed movement graph
    /// (every object an action could remove or move taken out, no keep-out
    /// zones), never less than the straight gap.
    fn way(&mut self, a: &Region, b: &Region) -> f64 {
        if let Some(&d) = self.ways.get(&(a.id, b.id)) {
            return d;
        }
        let straight = gap(a, b).max(0.0);
        let d = match &mut self.relaxed {
            None => straight,
            Some(r) => {
                let points = &r.points;
                let from_b = r.from.entry(b.id).or_insert_with(|| {
                    r.adjacency.dijkstra(points.iter().enumerate().map(|(i, q)| (i as u32, into(q, b))))
                });
                let graph = points
                    .iter()
                    .zip(from_b.iter())
                    .map(|(q, d)| d + into(q, a))
                    .fold(f64::INFINITY, f64::min);
                if graph.is_finite() { straight.max(graph) } else { straight }
            }
        };
        self.ways.insert((a.id, b.id), d);
        d
    }

    /// The region of the achievers of `p` targeted at its subject.
    fn pick_region(&self, w: &WorldState, p: &Atom) -> Option<Region> {
        let Side::Object(id) = p.subject else { return None };
        let rs: Vec<Option<Region>> = self
            .adders_of(p)
            .map(|(a, s, _)| if a.target == s { self.region(w, a, id) } else { None })
            .collect();
        union_region(&rs)
    }

    /// Whether one relation could satisfy both atoms.
    fn unifiable(&self, a: &Atom, b: &Atom) -> bool {
        let side = |x: &Side, y: &Side| match (x, y) {
            (Side::Object(p), Side::Object(q)) => p == q,
            (Side::Object(p), Side::Label(l)) | (Side::Label(l), Side::Object(p)) => {
                label_ok(&self.model, *p, l)
            }
            (Side::Label(_), Side::Label(_)) => true,
        };
        a.predicate == b.predicate && side(&a.subject, &b.subject) && side(&a.object, &b.object)
    }
}

/// The one region every achiever shares, when each has one (several
/// achievers: the robot reaches one of them; only a single region, or
/// none, is a valid bound here).
fn union_region(regions: &[Option<Region>]) -> Option<Region> {
    match regions {
        [Some(r)] => Some(r.clone()),
        [first @ Some(_), rest @ ..] if rest.iter().all(|r| r == first) => first.clone(),
        _ => None,
    }
}

/// The holder label and the number of holders when every action that
/// picks something up from the environment needs its holder `free` (so a
/// holder holds one item at a time) and all name the same holder label.
fn carrying_capacity(knowledge: &Knowledge, model: &WorldModel) -> Option<(String, usize)> {
    let mut label: Option<String> = None;
    for a in &knowledge.actions {
        let (Trigger::Pattern(w), DeclaredEffect::Pattern(effect)) = (&a.trigger, &a.effect) else {
            continue;
        };
        for r in &effect.pattern.relations {
            if r.predicate != Predicate::Held || w.roles[r.subject].at == Some(Location::Robot) {
                continue;
            }
            let needs_free = w
                .precondition
                .relations()
                .iter()
                .any(|q| q.predicate == Predicate::Free && q.subject == r.object && q.object == r.object);
            let holder = &w.roles[r.object].label;
            if !needs_free || label.as_ref().is_some_and(|l| l != holder) {
                return None;
            }
            label = Some(holder.clone());
        }
    }
    let label = label?;
    let k = model.ids().filter(|&id| label_ok(model, id, &label)).count();
    (k > 0).then_some((label, k))
}

/// The movement graph of the most open world the actions can make: the
/// initial obstacles without every object that some action deletes, picks
/// up or puts into another named state (a door opened), or that a plugin
/// changes its own way; no keep-out zones.
struct Relaxed {
    set: actgraph_geometry::ObstacleSet,
    footprint: actgraph_geometry::Footprint,
    points: Vec<Point>,
    adjacency: super::Adjacency,
    /// Distances from a region (by its id) to every node.
    from: std::collections::HashMap<u32, Vec<f64>>,
}

impl Relaxed {
    fn new(input: &BuildInput<'_>, knowledge: &Knowledge, model: &WorldModel) -> Self {
        let mut labels: BTreeSet<String> = BTreeSet::new();
        for a in &knowledge.actions {
            let Trigger::Pattern(w) = &a.trigger else { continue };
            match &a.effect {
                DeclaredEffect::Pattern(e) => {
                    labels.extend(e.pattern.delete.iter().map(|&r| w.roles[r].label.clone()));
                    labels.extend(e.pattern.states.iter().map(|(r, _)| w.roles[*r].label.clone()));
                    for r in &e.pattern.relations {
                        if r.predicate == Predicate::Held {
                            labels.insert(w.roles[r.subject].label.clone());
                        }
                    }
                }
                DeclaredEffect::ByPlugin => labels.extend(w.roles.iter().map(|r| r.label.clone())),
                _ => {}
            }
            if input.plugins.get(&a.plugin).is_ok_and(|p| !p.follows_record()) {
                labels.extend(w.roles.iter().map(|r| r.label.clone()));
            }
        }
        let names: Vec<&str> = model
            .ids()
            .filter(|&id| labels.iter().any(|l| label_ok(model, id, l)))
            .map(|id| model.name(id))
            .collect();
        let set = input.world.without(&names);
        let mg = crate::movement::build_movement_graph(&set, &input.scene.robot.footprint, input.settings);
        let adjacency = super::Adjacency::new(&mg.points, &mg.edges);
        let footprint = input.scene.robot.footprint.clone();
        Self { set, footprint, points: mg.points, adjacency, from: std::collections::HashMap::new() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn region(id: u32, x: f64, y: f64) -> Region {
        Region { id, points: vec![Point::new(x, y)].into(), radius: 0.0 }
    }

    /// Two items: A from (0, 0) to (4, 0), B from (0, 3) to (4, 3).
    fn two_items(capacity: usize) -> StateBound {
        let (pick_a, put_a, pick_b, put_b) =
            (region(0, 0.0, 0.0), region(1, 4.0, 0.0), region(2, 0.0, 3.0), region(3, 4.0, 3.0));
        StateBound {
            actions: 1.2,
            regions: vec![put_a.clone(), put_b.clone()],
            reachable: true,
            // with one hand: to each pick-up from the other item's put-down
            back: vec![gap(&put_b, &pick_a), gap(&put_a, &pick_b)],
            chains: vec![(pick_a, put_a, 4.0), (pick_b, put_b, 4.0)],
            open: Vec::new(),
            capacity,
        }
    }

    #[test]
    fn one_hand_carries_each_item_and_walks_back_between_them() {
        let b = two_items(1);
        // from A's pick-up: carry A 4, walk to B 5, carry B 4 = 13 m, the
        // shortest drive there is; plus the four actions' 1.2
        assert!((b.at(&Point::new(0.0, 0.0), None) - (1.2 + 13.0)).abs() < 1e-9);
        // from further away the first walk to a pick-up is added (2 m to A)
        assert!((b.at(&Point::new(-2.0, 0.0), None) - (1.2 + 15.0)).abs() < 1e-9);
    }

    #[test]
    fn two_hands_carry_two_items_at_once() {
        let b = two_items(2);
        // the carried stretches shared by two hands are (4 + 4) / 2 = 4 m;
        // the farthest put-down region (B's, 5 m) is the larger part; the
        // real drive (A, up to B 3, across 4, down 3 = 10 m) is not less
        let at = b.at(&Point::new(0.0, 0.0), None);
        assert!((at - (1.2 + 5.0)).abs() < 1e-9, "{at}");
        assert!((b.carrying(&Point::new(0.0, 0.0)) - 4.0).abs() < 1e-9);
        assert!(at <= 1.2 + 10.0);
        assert!(at < two_items(1).at(&Point::new(0.0, 0.0), None), "two hands bound below one");
    }

    #[test]
    fn an_item_in_hand_is_carried_into_its_put_down_region() {
        let mut b = two_items(1);
        b.chains.clear();
        b.back.clear();
        b.open = vec![region(1, 4.0, 0.0)];
        b.regions = vec![region(1, 4.0, 0.0)];
        assert!((b.at(&Point::new(1.0, 0.0), None) - (1.2 + 3.0)).abs() < 1e-9);
        // a goal position farther than the put-down is the larger part
        assert!((b.at(&Point::new(1.0, 0.0), Some(&Point::new(1.0, -6.0))) - (1.2 + 6.0)).abs() < 1e-9);
    }

    #[test]
    fn without_a_carrying_structure_only_the_farthest_region_counts() {
        let mut b = two_items(0);
        b.actions = 0.5;
        // the farthest put-down region from (0, 0) is B's at 5 m
        assert!((b.at(&Point::new(0.0, 0.0), None) - (0.5 + 5.0)).abs() < 1e-9);
    }

    #[test]
    fn a_region_with_a_radius_is_reached_at_its_edge() {
        let r = Region { id: 9, points: vec![Point::new(3.0, 4.0)].into(), radius: 1.0 };
        assert!((into(&Point::new(0.0, 0.0), &r) - 4.0).abs() < 1e-12);
        assert_eq!(into(&Point::new(3.0, 4.5), &r), 0.0, "inside the region");
        assert!((gap(&region(0, 0.0, 0.0), &r) - 4.0).abs() < 1e-12);
    }
}
