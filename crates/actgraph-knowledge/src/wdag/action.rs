//! The validated WDAG action knowledge (Table 3.1): what both file formats
//! are turned into.

use actgraph_scene::scene_graph::{
    Binding, EffectPattern, Location, Pattern, PatternRelation, Predicate, StateChange, WorldState,
};
use serde::Deserialize;
use std::path::PathBuf;

/// The keep-out distance of a prohibition when neither the action nor the
/// file gives one, metres from the protected object's boundary (the upper
/// end of the `beside` band: the robot does not come beside the object).
pub const DEFAULT_KEEP_OUT: f64 = 1.0;

/// The number of action positions `N^p` when an action gives none.
pub const DEFAULT_ACTION_POSITIONS: u32 = 4;

/// The largest number of action positions `N^p` a record may ask for (one
/// every 5.6 degrees; 10^9 asked a fuzz run for more than 23 GB).
pub const MAX_ACTION_POSITIONS: u32 = 64;

/// What kind of record an action is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ActionKind {
    /// An action the robot executes at action positions around its target
    /// (`pick_up`, `speech`, ...). The default.
    #[default]
    Action,
    /// Movement of the mobile base: no pattern; `cost` is per metre.
    Movement,
    /// A prohibition (`dont_disturb`): its matches name objects the robot
    /// must not act on and must keep away from; it is never executed.
    Prohibition,
}

/// Which file format a record came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SourceFormat {
    /// The project's own format (`docs/wdag.md`).
    Wdag,
    /// The dissertation's matrix format (Fig. 4.12).
    Matrix,
}

/// A role of an action: a named slot bound to one object of the given
/// label by matching.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Role {
    /// The role's name in the record (`item`, `table`; in the matrix
    /// format the related object's label).
    pub name: String,
    /// The label the bound object must have.
    pub label: String,
    /// Where the bound object must be before the action (None: anywhere).
    pub at: Option<Location>,
}

/// The effect of an action: the effect pattern `G^s_eff` and where the
/// roles' objects are afterwards (checked against the relations when the
/// knowledge is loaded; the prediction derives locations from `held`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ActionEffect {
    /// Relations after the action and the deleted roles.
    pub pattern: EffectPattern,
    /// Stated locations after the action, by role index.
    pub at: Vec<(usize, Location)>,
}

/// One validated action record.
#[derive(Debug, Clone, PartialEq)]
pub struct WdagAction {
    /// The label `l^a`, unique in the file, used in plans.
    pub label: String,
    /// What the action is, for people.
    pub description: String,
    /// The action plugin that executes it (the record's `plugin`, by
    /// default its label).
    pub plugin: String,
    /// Action, movement or prohibition.
    pub kind: ActionKind,
    /// The roles, in record order (the binding order of matches).
    pub roles: Vec<Role>,
    /// The role whose object the action is executed at (action positions
    /// are placed around it); for a prohibition the protected object. None
    /// for movement.
    pub target: Option<usize>,
    /// The precondition pattern `G^s_pre` over the roles.
    pub precondition: Pattern,
    /// The effect; None for actions that do not change the world state
    /// (and for movement and prohibitions).
    pub effect: Option<ActionEffect>,
    /// The appropriate distance `d^a` in metres (None for movement and
    /// prohibitions).
    pub appropriate_distance: Option<f64>,
    /// The number of action positions `N^p` (≥ 1).
    pub action_positions: u32,
    /// Cost in metre-equivalents (movement: per metre).
    pub cost: f64,
    /// For a prohibition: keep-out distance from the protected object's
    /// boundary, when the record gives one.
    pub keep_out: Option<f64>,
    /// The action model (Fig. 4.12), checked over its valid range.
    pub action_model: Option<crate::action_model::ActionModel>,
    /// The format the record was read from.
    pub format: SourceFormat,
}

impl WdagAction {
    /// The index of the role with this name.
    pub fn role(&self, name: &str) -> Option<usize> {
        self.roles.iter().position(|r| r.name == name)
    }

    /// Whether the record has an effect, i.e. executing it may lead into
    /// another layer. (Whether it does for a match: compare the predicted
    /// state with the current one; equal means a self-loop.)
    pub fn changes_state(&self) -> bool {
        self.effect.is_some()
    }

    /// All matches of the precondition in `state` (empty for movement),
    /// in the deterministic order of [`Pattern::matches`].
    pub fn matches(&self, state: &WorldState) -> Vec<Binding> {
        match self.kind {
            ActionKind::Movement => Vec::new(),
            ActionKind::Action | ActionKind::Prohibition => self.precondition.matches(state),
        }
    }

    /// The symbolic change of executing the action on a match (empty
    /// without an effect).
    pub fn change(&self, binding: &Binding) -> StateChange {
        match &self.effect {
            Some(e) => e.pattern.change(&self.precondition, binding),
            None => StateChange::default(),
        }
    }

    /// PredictWorldState: the world state after executing the action on a
    /// match of its precondition in `state`.
    pub fn predict(&self, state: &WorldState, binding: &Binding) -> WorldState {
        match &self.effect {
            Some(_) => state.apply(&self.change(binding)),
            None => state.clone(),
        }
    }
}

/// Checks that the stated locations after an effect follow from its
/// relations: an object held (in the effect) by something is where its
/// holder is; an object held before and not held in the effect is
/// released into the environment; otherwise it stays where it was.
/// Returns the first role whose stated location contradicts that.
pub(crate) fn check_effect_locations(
    roles: &[Role],
    pre: &[PatternRelation],
    effect: &ActionEffect,
) -> Result<(), (usize, String)> {
    let stated = |i: usize| effect.at.iter().find(|(r, _)| *r == i).map(|(_, l)| *l);
    let after = |i: usize| stated(i).or(roles[i].at);
    for &(i, at) in &effect.at {
        if effect.pattern.delete.contains(&i) {
            continue;
        }
        let held_after =
            effect.pattern.relations.iter().find(|r| r.subject == i && r.predicate == Predicate::Held);
        let held_before = pre.iter().any(|r| r.subject == i && r.predicate == Predicate::Held);
        let (expected, why) = match held_after {
            Some(r) => (after(r.object), format!("it is held by '{}'", roles[r.object].name)),
            None if held_before => (Some(Location::Environment), "the effect releases it".to_string()),
            None => (roles[i].at, "nothing in the effect moves it".to_string()),
        };
        if let Some(e) = expected
            && e != at
        {
            let name = |l: Location| match l {
                Location::Robot => "at the robot",
                Location::Environment => "in the environment",
            };
            return Err((
                i,
                format!(
                    "says '{}' is {} after the action, but {why}, so it is {}",
                    roles[i].name,
                    name(at),
                    name(e)
                ),
            ));
        }
    }
    Ok(())
}

/// A validated WDAG knowledge file.
#[derive(Debug, Clone, PartialEq)]
pub struct WdagKnowledge {
    /// Free text naming the source.
    pub description: String,
    /// Default keep-out distance of prohibitions (metres from the
    /// protected object's boundary).
    pub keep_out: f64,
    /// The records, in file order (the order of associations).
    pub actions: Vec<WdagAction>,
    /// The file it was read from (the scene file for inline knowledge).
    pub file: PathBuf,
}

impl WdagKnowledge {
    /// The record with this label.
    pub fn action(&self, label: &str) -> Option<&WdagAction> {
        self.actions.iter().find(|a| a.label == label)
    }

    /// The movement record, if the file has one.
    pub fn movement(&self) -> Option<&WdagAction> {
        self.actions.iter().find(|a| a.kind == ActionKind::Movement)
    }

    /// Cost of movement per metre (1.0 without a movement record).
    pub fn movement_cost(&self) -> f64 {
        self.movement().map_or(1.0, |m| m.cost)
    }
}
