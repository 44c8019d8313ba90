//! Scene-subgraph patterns over roles bound by label, their matches in a
//! world state (action association, Fig. 3.3) and effect patterns that
//! replace the matched part (PredictWorldState).

use super::relation::{ObjectId, Predicate, Triple};
use super::state::{Location, ObjectState, StateChange, WorldState};

/// One role of a pattern: an object of the given label, optionally at the
/// robot or in the environment, optionally in (or not in) named states.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RoleSpec {
    /// The label the bound object must have (exact match; subsystems have
    /// their name as label, the robot has `robot`).
    pub label: String,
    /// Where the bound object must be (None: anywhere).
    pub at: Option<Location>,
    /// The named states the bound object must (not) be in.
    pub states: StateRule,
}

impl RoleSpec {
    /// A role by label and location, with no state condition.
    pub fn new(label: impl Into<String>, at: Option<Location>) -> Self {
        RoleSpec { label: label.into(), at, states: StateRule::default() }
    }
}

/// What a role asks of its object's named state.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct StateRule {
    /// The object must be in one of these states (empty: no condition).
    pub any_of: Vec<String>,
    /// The object must be in none of these states (a locked door).
    pub none_of: Vec<String>,
    /// States the object must declare (those the action's effect puts it
    /// in: a table cannot be opened).
    pub declares: Vec<String>,
}

impl StateRule {
    /// Whether the rule asks nothing.
    pub fn is_empty(&self) -> bool {
        self.any_of.is_empty() && self.none_of.is_empty() && self.declares.is_empty()
    }

    /// Whether object `id` meets the rule in `state`.
    pub fn admits(&self, state: &WorldState, id: ObjectId) -> bool {
        if self.is_empty() {
            return true;
        }
        let o = state.model().object(id);
        self.admits_state_name(state.state_name(id))
            && self.declares.iter().all(|d| o.declared_state(d).is_some())
    }

    /// Whether an object in the named state `now` (None: an object without
    /// states) meets the `any_of` and `none_of` parts of the rule.
    pub fn admits_state_name(&self, now: Option<&str>) -> bool {
        (self.any_of.is_empty() || now.is_some_and(|n| self.any_of.iter().any(|a| a == n)))
            && now.is_none_or(|n| !self.none_of.iter().any(|a| a == n))
    }
}

/// A relation between two roles of a pattern (`subject` = `object` for
/// a self-relation such as `free`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PatternRelation {
    /// Index of the subject role.
    pub subject: usize,
    /// The relation.
    pub predicate: Predicate,
    /// Index of the object role.
    pub object: usize,
}

/// An assignment of objects to the roles of a pattern: `objects[i]` is
/// bound to role `i`. Distinct roles are bound to distinct objects.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Binding {
    /// The object of each role, in role order.
    pub objects: Vec<ObjectId>,
}

impl Binding {
    /// The object bound to role `i`.
    pub fn get(&self, role: usize) -> ObjectId {
        self.objects[role]
    }

    /// The triple of a pattern relation under this binding.
    pub fn triple(&self, r: &PatternRelation) -> Triple {
        Triple::new(self.objects[r.subject], r.predicate.clone(), self.objects[r.object])
    }
}

/// Why a pattern cannot be built.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PatternError {
    /// A relation names a role index that does not exist.
    #[error("relation {relation} names role {role}, but the pattern has {roles} roles")]
    RoleOutOfRange {
        /// Index of the relation.
        relation: usize,
        /// The bad role index.
        role: usize,
        /// Number of roles.
        roles: usize,
    },
}

/// A scene-subgraph pattern `G^s_pre`: roles (nodes, bound by label) and
/// the relations that must hold between the bound objects.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Pattern {
    roles: Vec<RoleSpec>,
    relations: Vec<PatternRelation>,
    /// For each relation, the larger of its role indices: it is checked as
    /// soon as that role is bound.
    check_at: Vec<usize>,
}

impl Pattern {
    /// A pattern; every relation must name existing roles.
    pub fn new(roles: Vec<RoleSpec>, relations: Vec<PatternRelation>) -> Result<Pattern, PatternError> {
        for (i, r) in relations.iter().enumerate() {
            for role in [r.subject, r.object] {
                if role >= roles.len() {
                    return Err(PatternError::RoleOutOfRange { relation: i, role, roles: roles.len() });
                }
            }
        }
        let check_at = relations.iter().map(|r| r.subject.max(r.object)).collect();
        Ok(Pattern { roles, relations, check_at })
    }

    /// The roles.
    pub fn roles(&self) -> &[RoleSpec] {
        &self.roles
    }

    /// The relations.
    pub fn relations(&self) -> &[PatternRelation] {
        &self.relations
    }

    /// Every match of the pattern in the state (subgraph matching): each
    /// role bound to a distinct present object with the role's label (and
    /// location and named state, when given), such that every relation
    /// holds. Deleted objects never match, nor do objects out of reach
    /// inside a closed container ([`WorldState::hidden_by`]). The order is
    /// deterministic: lexicographic in
    /// the bound ids, role by role (ids are sorted by id string). A pattern
    /// without roles matches once, with the empty binding.
    pub fn matches(&self, state: &WorldState) -> Vec<Binding> {
        let model = state.model();
        let candidates: Vec<Vec<ObjectId>> = self
            .roles
            .iter()
            .map(|r| {
                model
                    .with_label(&r.label)
                    .iter()
                    .copied()
                    .filter(|&id| {
                        state.is_present(id)
                            && r.at.is_none_or(|at| state.location(id) == at)
                            && r.states.admits(state, id)
                            && state.hidden_by(id).is_none()
                    })
                    .collect()
            })
            .collect();
        let mut out = Vec::new();
        if candidates.iter().any(Vec::is_empty) {
            return out;
        }
        let mut current: Vec<ObjectId> = Vec::with_capacity(self.roles.len());
        self.extend(state, &candidates, &mut current, &mut out);
        out
    }

    /// Whether the pattern has at least one match.
    pub fn has_match(&self, state: &WorldState) -> bool {
        !self.matches(state).is_empty()
    }

    fn extend(
        &self,
        state: &WorldState,
        candidates: &[Vec<ObjectId>],
        current: &mut Vec<ObjectId>,
        out: &mut Vec<Binding>,
    ) {
        let k = current.len();
        if k == self.roles.len() {
            out.push(Binding { objects: current.clone() });
            return;
        }
        for &c in &candidates[k] {
            if current.contains(&c) {
                continue;
            }
            current.push(c);
            let ok = self
                .relations
                .iter()
                .zip(&self.check_at)
                .filter(|(_, at)| **at == k)
                .all(|(r, _)| state.holds(current[r.subject], &r.predicate, current[r.object]));
            if ok {
                self.extend(state, candidates, current, out);
            }
            current.pop();
        }
    }
}

/// An effect pattern `G^s_eff` over the roles of a precondition pattern:
/// the relations that hold between the bound objects afterwards, and the
/// roles whose objects are deleted. It *replaces* the matched part:
/// relations of the precondition that the effect does not repeat are
/// removed, relations of the effect that the precondition did not have are
/// added; relations of the bound objects that the precondition does not
/// mention are kept. `around` / `beside` of the precondition are
/// conditions only (they follow the geometry), and `free` follows `held`.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct EffectPattern {
    /// Relations between roles after the action.
    pub relations: Vec<PatternRelation>,
    /// Roles whose objects leave the world state.
    pub delete: Vec<usize>,
    /// Roles whose objects are in another named state afterwards (`door`
    /// → `open`), with the shape the object declares for it.
    pub states: Vec<(usize, String)>,
}

impl EffectPattern {
    /// The symbolic change of applying this effect to a match of `pre`.
    pub fn change(&self, pre: &Pattern, binding: &Binding) -> StateChange {
        let before: Vec<Triple> = pre
            .relations()
            .iter()
            .filter(|r| !r.predicate.is_geometric())
            .map(|r| binding.triple(r))
            .collect();
        let after: Vec<Triple> = self.relations.iter().map(|r| binding.triple(r)).collect();
        StateChange {
            remove: before.iter().filter(|t| !after.contains(t)).cloned().collect(),
            add: after.iter().filter(|t| !before.contains(t)).cloned().collect(),
            delete: self.delete.iter().map(|&r| binding.get(r)).collect(),
            states: self
                .states
                .iter()
                .map(|(r, n)| (binding.get(*r), ObjectState::named(n.clone())))
                .collect(),
            ..StateChange::default()
        }
    }

    /// PredictWorldState for one match: the state after the effect.
    pub fn apply(&self, pre: &Pattern, binding: &Binding, state: &WorldState) -> WorldState {
        state.apply(&self.change(pre, binding))
    }
}
