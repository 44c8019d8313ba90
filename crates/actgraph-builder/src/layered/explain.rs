//! Why the goal-directed search found no plan: the goal part that holds in
//! no world state the robot reached, and the cause behind it, worked out
//! backwards over the knowledge (`docs/wdag.md`, "Why there is no plan").
//!
//! For the first goal part (relation or named state) that never held:
//!
//! * no action of the knowledge makes it at all;
//! * the object is in a container whose state hides it and that no
//!   sequence of state changes opens (a locked fridge, a pantry nothing
//!   opens);
//! * the object is in a state that no sequence of actions turns into the
//!   goal's (a locked door);
//! * an action that makes it matched, but had no free execution position
//!   within its appropriate distance of its target, or had positions the
//!   robot never reached (naming the blocking objects that nothing
//!   unlocks);
//! * otherwise the precondition of its actions that never held, explained
//!   the same way, one level down.
//!
//! It only reads the knowledge, the initial state and what the search
//! recorded; it knows nothing of the search's order or bound.

use super::BuildInput;
use actgraph_knowledge::wdag::WdagAction;
use actgraph_knowledge::{Action, Trigger};
use actgraph_scene::scene_graph::{ObjectId, Predicate, StateRule, WorldModel, WorldState};
use std::collections::{BTreeSet, VecDeque};

/// What the search saw, for the explanation.
pub(crate) struct Explored<'a> {
    /// The world states the robot reached (`W_0` first).
    pub(crate) reached: &'a [WorldState],
    /// `(action, target)` matches that had no free execution position.
    pub(crate) no_position: &'a BTreeSet<(usize, ObjectId)>,
    /// `(action, target)` matches whose execution positions the robot never reached.
    pub(crate) out_of_reach: &'a BTreeSet<(usize, ObjectId)>,
}

/// How deep the explanation follows preconditions.
const MAX_DEPTH: usize = 3;

/// The reason, one sentence naming the goal part and its cause.
pub(crate) fn why_no_plan(input: &BuildInput<'_>, model: &WorldModel, ex: &Explored<'_>) -> String {
    let goal = &input.scene.task.goal;
    let why = Why { input, model, ex, w0: &ex.reached[0], seen: Default::default() };
    for r in &goal.relations {
        let (Some(a), Some(b)) = (model.find(&r.subject), model.find(&r.object)) else { continue };
        let p = Predicate::parse(&r.predicate);
        if !ex.reached.iter().any(|w| w.holds(a, &p, b)) {
            return format!("{r}: {}", why.relation(a, &p, Side::Object(b), 0));
        }
    }
    for g in &goal.states {
        let Some(x) = model.find(&g.object) else { continue };
        if !ex.reached.iter().any(|w| w.is_in_state(x, &g.state)) {
            return format!("{g}: {}", why.state(x, &g.state));
        }
    }
    if ex.reached.iter().any(|w| w.satisfies_goal(goal)) {
        return "the goal position cannot be reached from the execution positions of any world state that \
                satisfies the goal"
            .to_string();
    }
    "every goal part holds in some world state the robot reaches, but none holds them all together"
        .to_string()
}

/// One side of a relation to explain: an object, or any object of a label.
#[derive(Clone)]
enum Side {
    Object(ObjectId),
    Label(String),
}

struct Why<'a> {
    input: &'a BuildInput<'a>,
    model: &'a WorldModel,
    ex: &'a Explored<'a>,
    w0: &'a WorldState,
    /// The goal parts and preconditions already being explained (no circles).
    seen: std::cell::RefCell<BTreeSet<String>>,
}

impl Why<'_> {
    fn name(&self, id: ObjectId) -> &str {
        self.model.name(id)
    }

    fn records(&self) -> impl Iterator<Item = (usize, &Action, &WdagAction)> {
        self.input.knowledge.actions.iter().enumerate().filter_map(|(i, a)| match &a.trigger {
            Trigger::Pattern(w) => Some((i, a, w.as_ref())),
            _ => None,
        })
    }

    /// Actions whose effect adds `subject p object` between objects of these labels.
    fn achievers(&self, subject: &str, p: &Predicate, object: Option<&str>) -> Vec<usize> {
        self.records()
            .filter(|(_, _, w)| {
                let roles = w.precondition.roles();
                let Some(e) = &w.effect else { return false };
                e.pattern.relations.iter().any(|r| {
                    r.predicate == *p
                        && roles[r.subject].label == subject
                        && object.is_none_or(|o| roles[r.object].label == o)
                        && !w.precondition.relations().contains(r)
                })
            })
            .map(|(i, _, _)| i)
            .collect()
    }

    fn relation(&self, a: ObjectId, p: &Predicate, b: Side, depth: usize) -> String {
        let key = format!("{} {} {}", a.0, p.as_str(), self.side_name(&b));
        self.seen.borrow_mut().insert(key);
        let la = self.model.label(a).to_string();
        let lb = match &b {
            Side::Object(b) => Some(self.model.label(*b).to_string()),
            Side::Label(l) => Some(l.clone()),
        };
        let achievers = self.achievers(&la, p, lb.as_deref());
        if achievers.is_empty() {
            return format!(
                "no action of the knowledge makes a {la} {} a {}",
                p.as_str(),
                lb.as_deref().unwrap_or("thing")
            );
        }
        for x in [Some(a), if let Side::Object(b) = b { Some(b) } else { None }].into_iter().flatten() {
            if let Some(c) = self.w0.hidden_by(x)
                && let Some(reason) = self.never_opens(x, c)
            {
                return reason;
            }
        }
        let about: Vec<ObjectId> = match b {
            Side::Object(b) => vec![a, b],
            Side::Label(_) => vec![a],
        };
        if let Some(reason) = self.geometry(&achievers, &about) {
            return reason;
        }
        if depth < MAX_DEPTH
            && let Some(reason) = self.required_state(&achievers, &about, depth)
        {
            return reason;
        }
        if depth < MAX_DEPTH
            && let Some(reason) = self.precondition(&achievers, a, depth)
        {
            return reason;
        }
        format!(
            "none of the actions that make it ({}) can be executed in a world state the robot reaches",
            self.labels(&achievers)
        )
    }

    fn state(&self, x: ObjectId, s: &str) -> String {
        self.state_at(x, s, 0)
    }

    fn state_at(&self, x: ObjectId, s: &str, depth: usize) -> String {
        let label = self.model.label(x);
        let now = self.w0.state_name(x).unwrap_or("in no named state").to_string();
        let reachable = self.states_reachable(x);
        if !reachable.contains(s) {
            let leaves = self.changers(x).iter().any(|(_, from, _)| from.admits_state_name(Some(&now)));
            return if !leaves && now.contains("locked") {
                format!("{} is {now} and nothing unlocks it", self.name(x))
            } else if !leaves {
                format!("{} is {now} and no action changes a {label} from {now}", self.name(x))
            } else {
                format!("no sequence of actions turns {} from {now} into {s}", self.name(x))
            };
        }
        let setters: Vec<usize> =
            self.changers(x).into_iter().filter(|(_, _, to)| to == s).map(|(i, _, _)| i).collect();
        if let Some(reason) = self.geometry(&setters, &[x]) {
            return reason;
        }
        if depth < MAX_DEPTH
            && let Some(reason) = self.required_state(&setters, &[x], depth)
        {
            return reason;
        }
        format!(
            "none of the actions that make it ({}) can be executed in a world state the robot reaches",
            self.labels(&setters)
        )
    }

    /// Actions that put an object of `x`'s label into a named state it
    /// declares: `(action, the states it starts from, the state it makes)`.
    fn changers(&self, x: ObjectId) -> Vec<(usize, &StateRule, String)> {
        let label = self.model.label(x);
        let info = self.model.object(x);
        let mut out = Vec::new();
        for (i, _, w) in self.records() {
            let Some(e) = &w.effect else { continue };
            for (role, to) in &e.pattern.states {
                let spec = &w.precondition.roles()[*role];
                if spec.label == label && info.declared_state(to).is_some() {
                    out.push((i, &spec.states, to.to_string()));
                }
            }
        }
        out
    }

    /// The named states `x` can be brought into by state changes alone
    /// (other preconditions left out), its present one included.
    fn states_reachable(&self, x: ObjectId) -> BTreeSet<String> {
        let changers = self.changers(x);
        let mut seen = BTreeSet::new();
        let mut todo = VecDeque::new();
        let start = self.w0.state_name(x).unwrap_or_default().to_string();
        seen.insert(start.clone());
        todo.push_back(start);
        while let Some(s) = todo.pop_front() {
            for (_, from, to) in &changers {
                if from.admits_state_name(Some(&s)) && seen.insert(to.clone()) {
                    todo.push_back(to.clone());
                }
            }
        }
        seen
    }

    /// Why `x` stays hidden in container `c`, or None when some sequence
    /// of state changes opens `c`.
    fn never_opens(&self, x: ObjectId, c: ObjectId) -> Option<String> {
        let info = self.model.object(c);
        let opens =
            self.states_reachable(c).iter().any(|s| info.declared_state(s).is_none_or(|d| !d.hides_contents));
        if opens {
            return None;
        }
        let now = self.w0.state_name(c).unwrap_or_default();
        let (xn, cn) = (self.name(x), self.name(c));
        Some(if now.contains("locked") {
            format!("{xn} is in {cn}, which is {now} and nothing unlocks it")
        } else {
            format!("{xn} is in the {now} {cn}, and no action opens it")
        })
    }

    /// A geometric cause among these actions' matches at or about the
    /// objects `about` (the first is the one the reason names).
    fn geometry(&self, actions: &[usize], about: &[ObjectId]) -> Option<String> {
        let k = self.input.knowledge;
        let relevant = |&(i, t): &(usize, ObjectId)| {
            actions.contains(&i) && about.iter().any(|&a| t == a || self.related(a, t))
        };
        let subject = about[0];
        if let Some(&(i, t)) = self.ex.no_position.iter().find(|m| relevant(m))
            && !self.ex.out_of_reach.iter().any(|&(j, _)| actions.contains(&j))
        {
            let a = &k.actions[i];
            return Some(format!(
                "{} ({}): no free execution position within {} m of {}",
                self.name(subject),
                a.label,
                a.appropriate_distance,
                self.name(t)
            ));
        }
        let &(i, t) = self.ex.out_of_reach.iter().find(|m| relevant(m))?;
        let blockers = self.locked_blockers();
        let past = if blockers.is_empty() {
            String::new()
        } else {
            let names: Vec<&str> = blockers.iter().map(|&b| self.name(b)).collect();
            let states: BTreeSet<&str> = blockers.iter().filter_map(|&b| self.w0.state_name(b)).collect();
            let states: Vec<&str> = states.into_iter().collect();
            format!(
                "; the way is blocked by {}, which {} {} and nothing {} {}",
                names.join(", "),
                if names.len() == 1 { "is" } else { "are" },
                states.join(" or "),
                if states.iter().any(|s| s.contains("locked")) { "unlocks" } else { "opens" },
                if names.len() == 1 { "it" } else { "them" },
            )
        };
        Some(format!(
            "{} ({}): the robot reaches no execution position of {}{past}",
            self.name(subject),
            k.actions[i].label,
            self.name(t)
        ))
    }

    /// Environment objects that could let the base pass in some state but
    /// block it now and in every state they can be brought into (a locked door).
    fn locked_blockers(&self) -> Vec<ObjectId> {
        self.model
            .ids()
            .filter(|&id| self.w0.is_present(id) && !self.model.object(id).states.is_empty())
            .filter(|&id| self.w0.blocks_in_state(id))
            .filter(|&id| {
                // a door, not a wall: some declared state lets the base pass,
                // but none the object can be brought into does
                let info = self.model.object(id);
                info.states.iter().any(|d| !d.obstacle)
                    && self
                        .states_reachable(id)
                        .iter()
                        .all(|s| info.declared_state(s).is_none_or(|d| d.obstacle))
            })
            .collect()
    }

    /// Whether `a` and `t` are linked by a relation in `W_0`, directly or
    /// through the object `a` rests on or is in.
    fn related(&self, a: ObjectId, t: ObjectId) -> bool {
        let linked = |x: ObjectId| self.w0.relations_of(x).iter().any(|r| r.touches(t));
        linked(a) || self.w0.support(a).is_some_and(|(_, up)| up == t || linked(up))
    }

    /// The first precondition relation of the achievers that names the
    /// goal's subject and held in no reached state, explained.
    fn precondition(&self, achievers: &[usize], a: ObjectId, depth: usize) -> Option<String> {
        let la = self.model.label(a);
        for (i, action, w) in self.records() {
            if !achievers.contains(&i) {
                continue;
            }
            let roles = w.precondition.roles();
            for r in w.precondition.relations() {
                if r.predicate.is_geometric() || roles[r.subject].label != la || r.subject == r.object {
                    continue;
                }
                let lo = &roles[r.object].label;
                let holds_somewhere = self.ex.reached.iter().any(|w| {
                    self.model.with_label(lo).iter().any(|&o| w.is_present(o) && w.holds(a, &r.predicate, o))
                });
                let key = format!("{} {} a {lo}", a.0, r.predicate.as_str());
                if !holds_somewhere && !self.seen.borrow().contains(&key) {
                    let inner = self.relation(a, &r.predicate, Side::Label(lo.clone()), depth + 1);
                    return Some(format!(
                        "{} needs {} {} a {lo} first, and {inner}",
                        action.label,
                        self.name(a),
                        r.predicate.as_str()
                    ));
                }
            }
        }
        None
    }

    /// The first state a role of the achievers must be in (`container
    /// open`) that an object related to `about` was in no reached state,
    /// explained.
    fn required_state(&self, achievers: &[usize], about: &[ObjectId], depth: usize) -> Option<String> {
        for (i, action, w) in self.records() {
            if !achievers.contains(&i) {
                continue;
            }
            for spec in w.precondition.roles() {
                if spec.states.any_of.is_empty() {
                    continue;
                }
                let candidates =
                    self.model.with_label(&spec.label).iter().copied().filter(|&o| {
                        about.iter().any(|&a| o == a || self.related(a, o) || self.related(o, a))
                    });
                for o in candidates {
                    let ever = self
                        .ex
                        .reached
                        .iter()
                        .any(|w| spec.states.any_of.iter().any(|s| w.is_in_state(o, s)));
                    let key = format!("{} state", o.0);
                    if !ever && self.seen.borrow_mut().insert(key) {
                        let want = &spec.states.any_of[0];
                        let inner = self.state_at(o, want, depth + 1);
                        return Some(format!(
                            "{} needs {} {} first, and {inner}",
                            action.label,
                            self.name(o),
                            spec.states.any_of.join(" or ")
                        ));
                    }
                }
            }
        }
        None
    }

    fn side_name(&self, b: &Side) -> String {
        match b {
            Side::Object(b) => self.name(*b).to_string(),
            Side::Label(l) => format!("a {l}"),
        }
    }

    fn labels(&self, actions: &[usize]) -> String {
        let labels: Vec<&str> =
            actions.iter().map(|&i| self.input.knowledge.actions[i].label.as_str()).collect();
        labels.join(", ")
    }
}
