//! The one action model every knowledge kind is lowered into.
//!
//! An action's effect is a transition from one world state to a predicted
//! one ([`StateChange`]: objects removed, moved, put into another state with
//! another shape, relations changed). Chapter 2 knowledge (affordance table
//! and records, [`AffordanceKnowledge`]) and Chapter 3 knowledge (roles,
//! precondition and effect patterns, [`WdagKnowledge`]) are both lowered
//! into a [`Knowledge`]: a list of [`Action`]s that are associated with a
//! [`WorldState`] ([`Knowledge::associate`]) and whose matches predict the
//! next state ([`Knowledge::predict`]). The builder sees only this model.
//!
//! What differs between the two kinds is how an action finds its objects
//! ([`Trigger`]) and where it is executed by default ([`Placement`]); the
//! knowledge's [`KnowledgeKind`] is kept for the builder's defaults that
//! reproduce each chapter (one expansion level and one execution node per
//! action and position in Chapter 2; expansion up to a bound with execution
//! nodes shared by position in Chapter 3).

use crate::action_model::ActionModel;
use crate::affordance::{Affordance, label_matches};
use crate::error::KnowledgeError;
use crate::load::AffordanceKnowledge;
use crate::plugin::{ActionRegistry, MatchContext};
use crate::record::{Effect, TARGET};
use crate::wdag::associate::{action_matches, binds_protected, protect};
use crate::wdag::{
    ActionEffect, ActionKind as WdagKind, ActionMatch, Prohibition, ProhibitionSettings, WdagAction,
    WdagKnowledge, is_wdag_knowledge, parse_wdag_knowledge, read_knowledge_value,
};
use actgraph_scene::scene_graph::{Binding, ObjectId, StateChange, WorldState};
use actgraph_scene::{KnowledgeSource, SceneError};
use std::path::{Path, PathBuf};

/// Which chapter's format the knowledge was written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KnowledgeKind {
    /// Chapter 2 (ASTRON): the affordance table and action records.
    Affordance,
    /// Chapter 3 (WDAG): roles, precondition and effect patterns, prohibitions.
    Relational,
}

/// Whether a record is executed or only protects objects.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ActionKind {
    /// An action the robot executes at execution positions around its target.
    Action,
    /// A prohibition (`dont_disturb`): its matches name objects the robot
    /// must not act on and must keep away from; it is never executed.
    Prohibition,
}

/// Where an action is executed by default (a plugin may choose otherwise).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Placement {
    /// Eq. 2.3: on the line from the target towards each reachable movement
    /// node, at the appropriate distance from the target's outline.
    TowardReachable,
    /// `N^p` poses evenly spaced in angle around the target, at the
    /// appropriate distance from its outline (Chapter 3).
    Around(u32),
}

/// Which object a Chapter 2 action changes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Influenced {
    /// The target itself.
    Target,
    /// An object of this label that satisfies the affordance's `near` condition.
    Near(String),
}

/// How an action finds its matches in a world state.
#[derive(Debug, Clone, PartialEq)]
pub enum Trigger {
    /// Chapter 2: the rows of the affordance table that name the action
    /// ([`Knowledge::affordances`]), with the record's influenced object.
    Affordance {
        /// Which object the effect changes.
        influenced: Influenced,
    },
    /// Chapter 3: roles bound by subgraph matching of the precondition.
    Pattern(Box<WdagAction>),
}

/// What the knowledge says executing an action does (a plugin's
/// [`ActionPlugin::effect`](crate::ActionPlugin::effect) may refine it).
#[derive(Debug, Clone, PartialEq)]
pub enum DeclaredEffect {
    /// Nothing changes.
    None,
    /// The influenced object leaves the world (Chapter 2's `removed`).
    RemoveInfluenced,
    /// The influenced object changes as the action's plugin computes
    /// (Chapter 2's `changed`): the declared change is empty and the
    /// plugin's [`ActionPlugin::effect`](crate::ActionPlugin::effect) makes it.
    ByPlugin,
    /// The effect pattern replaces the matched part of the scene graph (Chapter 3).
    Pattern(ActionEffect),
}

/// One action of the unified model.
#[derive(Debug, Clone, PartialEq)]
pub struct Action {
    /// The label used in plans (`speech1`, `pick_up`).
    pub label: String,
    /// What the action is, for people.
    pub description: String,
    /// The action plugin that executes it.
    pub plugin: String,
    /// Executed, or a prohibition.
    pub kind: ActionKind,
    /// How it finds its objects.
    pub trigger: Trigger,
    /// What executing it does.
    pub effect: DeclaredEffect,
    /// The appropriate distance `d^a`, metres from the target's **outline**.
    pub appropriate_distance: f64,
    /// Where it is executed by default.
    pub placement: Placement,
    /// Cost in metre-equivalents.
    pub cost: f64,
    /// For a prohibition: keep-out distance from the protected object's boundary.
    pub keep_out: Option<f64>,
    /// The action model (Fig. 4.12): the expected reliability at a
    /// position; its execution positions then come from the field of its
    /// target person or group (`docs/hri.md`, "Action models in the action graph").
    pub action_model: Option<crate::action_model::ActionModel>,
    /// Where the record is, for messages (`actions[2]`).
    pub field: String,
}

impl Action {
    /// Whether executing the action may change the world state.
    pub fn changes_state(&self) -> bool {
        !matches!(self.effect, DeclaredEffect::None)
    }

    /// Whether the influenced object is the target itself (Chapter 2), or
    /// the action changes only its target (Chapter 3: deletes nothing
    /// else). Plugins use it to refuse records meant for another plugin.
    pub fn influences_target(&self) -> bool {
        matches!(self.trigger, Trigger::Affordance { influenced: Influenced::Target })
    }
}

/// One association: an action whose conditions hold for these objects.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Match {
    /// Index of the action in [`Knowledge::actions`].
    pub action: usize,
    /// The object the action is executed at.
    pub target: ObjectId,
    /// The object a Chapter 2 action changes (None for Chapter 3 matches
    /// and actions without effect).
    pub influenced: Option<ObjectId>,
    /// The objects bound to the roles (Chapter 2: the target, then the
    /// influenced object when it is another one).
    pub binding: Binding,
}

/// The actions associated with a world state.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Association {
    /// Matches that may be executed, in knowledge order.
    pub allowed: Vec<Match>,
    /// Matches that bind an object a prohibition protects.
    pub prohibited: Vec<Match>,
    /// Matches their plugin refused ([`ActionPlugin::allows`](crate::ActionPlugin::allows)).
    pub vetoed: Vec<Match>,
    /// The protected objects with their keep-out zones, by object id.
    pub prohibitions: Vec<Prohibition>,
}

/// Validated knowledge of any kind, lowered into the one action model.
#[derive(Debug, Clone, PartialEq)]
pub struct Knowledge {
    /// Which format it came from.
    pub kind: KnowledgeKind,
    /// Free text naming the source.
    pub description: String,
    /// The file it was read from (the scene file for inline knowledge).
    pub file: PathBuf,
    /// `knowledge.` for inline knowledge, empty for a file (prefix of fields in messages).
    pub prefix: String,
    /// The actions and prohibitions, in file order (movement is not one).
    pub actions: Vec<Action>,
    /// Chapter 2's affordance table with the index of each row's action,
    /// in table order (the order of association).
    pub affordances: Vec<(Affordance, usize)>,
    /// Cost of movement per metre.
    pub movement_cost: f64,
    /// Default keep-out distance of prohibitions, metres.
    pub keep_out: f64,
}

impl Knowledge {
    /// The action with this label.
    pub fn action(&self, label: &str) -> Option<&Action> {
        self.actions.iter().find(|a| a.label == label)
    }

    /// The action of a match.
    pub fn action_of(&self, m: &Match) -> &Action {
        &self.actions[m.action]
    }

    /// An error about a field of the knowledge file.
    pub fn error(&self, field: impl AsRef<str>, message: impl Into<String>) -> SceneError {
        SceneError::new(&self.file, format!("{}{}", self.prefix, field.as_ref()), message)
    }

    /// Checks that the plugin of every action is registered; the error
    /// names the record's field and lists the known plugins.
    pub fn check_plugins(&self, plugins: &ActionRegistry) -> Result<(), SceneError> {
        for a in &self.actions {
            if let Err(e) = plugins.get(&a.plugin) {
                let field = if a.plugin == a.label { "label" } else { "plugin" };
                return Err(self.error(format!("{}.{field}", a.field), e.to_string()));
            }
        }
        Ok(())
    }

    /// Association: every match of every action in `state` for a robot
    /// with these capabilities, split into allowed, prohibited and vetoed
    /// matches, with the prohibitions. Chapter 2 rows come in table order,
    /// then targets in scene order, then influenced objects nearest first;
    /// Chapter 3 matches in file order, then binding order.
    pub fn associate(
        &self,
        state: &WorldState,
        capabilities: &[&str],
        plugins: &ActionRegistry,
        options: &ProhibitionSettings,
    ) -> Result<Association, KnowledgeError> {
        let mut out = Association::default();
        let mut candidates = self.affordance_matches(state, capabilities);
        let (allowed, prohibited, prohibitions) = self.pattern_association(state, options);
        candidates.extend(allowed);
        out.prohibited = prohibited;
        out.prohibitions = prohibitions;
        for m in candidates {
            let action = &self.actions[m.action];
            let plugin = self.plugin_of(action, plugins)?;
            let ctx = MatchContext { action, state, m: &m };
            if plugin.allows(&ctx) { out.allowed.push(m) } else { out.vetoed.push(m) }
        }
        Ok(out)
    }

    /// The plugin of an action, or an error naming the record.
    pub fn plugin_of<'p>(
        &self,
        action: &Action,
        plugins: &'p ActionRegistry,
    ) -> Result<&'p dyn crate::ActionPlugin, KnowledgeError> {
        plugins.get(&action.plugin).map(|p| p.as_ref()).map_err(|source| KnowledgeError::Plugin {
            file: self.file.clone(),
            field: format!("{}{}", self.prefix, action.field),
            source,
        })
    }

    /// The change the knowledge declares for a match (before the plugin's
    /// [`ActionPlugin::effect`](crate::ActionPlugin::effect)).
    pub fn declared_change(&self, m: &Match) -> StateChange {
        let a = &self.actions[m.action];
        match (&a.effect, &a.trigger) {
            (DeclaredEffect::None, _) => StateChange::default(),
            (DeclaredEffect::RemoveInfluenced, _) => StateChange::removing(m.influenced),
            (DeclaredEffect::ByPlugin, _) => StateChange::default(),
            (DeclaredEffect::Pattern(e), Trigger::Pattern(w)) => {
                e.pattern.change(&w.precondition, &m.binding)
            }
            (DeclaredEffect::Pattern(_), Trigger::Affordance { .. }) => StateChange::default(),
        }
    }

    /// The change executing a match makes: the declared one as the
    /// action's plugin refines it.
    pub fn change(
        &self,
        state: &WorldState,
        m: &Match,
        plugins: &ActionRegistry,
    ) -> Result<StateChange, KnowledgeError> {
        let action = &self.actions[m.action];
        let plugin = self.plugin_of(action, plugins)?;
        Ok(plugin.effect(&MatchContext { action, state, m }, self.declared_change(m)))
    }

    /// PredictWorldState: the state after executing a match (the same
    /// state when the change is empty).
    pub fn predict(
        &self,
        state: &WorldState,
        m: &Match,
        plugins: &ActionRegistry,
    ) -> Result<WorldState, KnowledgeError> {
        let change = self.change(state, m, plugins)?;
        Ok(if change.is_empty() { state.clone() } else { state.apply(&change) })
    }

    /// Chapter 2 association: the affordance rows the capabilities offer,
    /// applied to the present objects.
    fn affordance_matches(&self, state: &WorldState, capabilities: &[&str]) -> Vec<Match> {
        let mut out: Vec<Match> = Vec::new();
        if self.affordances.is_empty() {
            return out;
        }
        let model = state.model();
        let objects: Vec<ObjectId> =
            model.scene_order().iter().copied().filter(|&id| state.pose(id).is_some()).collect();
        for (aff, ai) in &self.affordances {
            if !aff.offered_to(capabilities.iter().copied()) {
                continue;
            }
            let a = &self.actions[*ai];
            let Trigger::Affordance { influenced } = &a.trigger else { continue };
            for &target in objects.iter().filter(|&&o| label_matches(model.label(o), &aff.object_set.label)) {
                let near: Vec<ObjectId> = match &aff.object_set.near {
                    None => Vec::new(),
                    Some(cond) => {
                        let tp = state.pose(target).expect("present").position();
                        let mut near: Vec<(f64, ObjectId)> = objects
                            .iter()
                            .filter(|&&o| o != target && label_matches(model.label(o), &cond.label))
                            .map(|&o| ((state.pose(o).expect("present").position() - tp).norm(), o))
                            .filter(|(d, _)| cond.holds(*d))
                            .collect();
                        if near.is_empty() {
                            continue;
                        }
                        near.sort_by(|x, y| x.0.total_cmp(&y.0).then(model.name(x.1).cmp(model.name(y.1))));
                        near.into_iter().map(|(_, o)| o).collect()
                    }
                };
                let influenced: Vec<Option<ObjectId>> = match (&a.effect, influenced) {
                    (DeclaredEffect::None, _) => vec![None],
                    (_, Influenced::Target) => vec![Some(target)],
                    (_, Influenced::Near(label)) => near
                        .iter()
                        .filter(|&&o| label_matches(model.label(o), label) && o != target)
                        .map(|&o| Some(o))
                        .collect(),
                };
                for i in influenced {
                    let mut objects = vec![target];
                    objects.extend(i.filter(|&o| o != target));
                    let m = Match { action: *ai, target, influenced: i, binding: Binding { objects } };
                    if !out.contains(&m) {
                        out.push(m);
                    }
                }
            }
        }
        out
    }

    /// Chapter 3 association: subgraph matches of the pattern actions,
    /// split by the prohibitions.
    fn pattern_association(
        &self,
        state: &WorldState,
        options: &ProhibitionSettings,
    ) -> (Vec<Match>, Vec<Match>, Vec<Prohibition>) {
        let mut matches = Vec::new();
        let mut prohibitions: Vec<Prohibition> = Vec::new();
        for (i, a) in self.actions.iter().enumerate() {
            let Trigger::Pattern(w) = &a.trigger else { continue };
            match a.kind {
                ActionKind::Action => matches.extend(action_matches(i, w, state)),
                ActionKind::Prohibition => {
                    let keep_out = options.keep_out.or(a.keep_out).unwrap_or(self.keep_out);
                    protect(&mut prohibitions, i, w, keep_out, state);
                }
            }
        }
        prohibitions.sort_by_key(|p| p.object);
        let to_match = |m: ActionMatch| Match {
            action: m.action,
            target: m.target,
            influenced: None,
            binding: m.binding,
        };
        let (prohibited, allowed): (Vec<_>, Vec<_>) =
            matches.into_iter().partition(|m| binds_protected(&m.binding, &prohibitions));
        (
            allowed.into_iter().map(to_match).collect(),
            prohibited.into_iter().map(to_match).collect(),
            prohibitions,
        )
    }
}

impl AffordanceKnowledge {
    /// Lowers Chapter 2 knowledge into the one action model: each record's
    /// `removed` effect removes its influenced object; it is executed by
    /// eq. 2.3 at `appropriate_distance` from the target's outline.
    pub fn lower(&self) -> Knowledge {
        let actions = self
            .actions
            .iter()
            .enumerate()
            .map(|(i, r)| Action {
                label: r.label.clone(),
                description: r.description.clone(),
                plugin: r.plugin_name().to_string(),
                kind: ActionKind::Action,
                trigger: Trigger::Affordance {
                    influenced: if r.influenced == TARGET {
                        Influenced::Target
                    } else {
                        Influenced::Near(r.influenced.clone())
                    },
                },
                effect: match r.effect {
                    Effect::None => DeclaredEffect::None,
                    Effect::Removed => DeclaredEffect::RemoveInfluenced,
                    Effect::Changed => DeclaredEffect::ByPlugin,
                },
                appropriate_distance: r.appropriate_distance,
                placement: Placement::TowardReachable,
                cost: r.cost,
                keep_out: None,
                // checked when the knowledge was read (`validate`)
                action_model: r.action_model.as_ref().and_then(|v| ActionModel::from_value(v).ok()),
                field: format!("actions[{i}]"),
            })
            .collect();
        let affordances = self
            .effective_affordances()
            .iter()
            .filter_map(|a| self.actions.iter().position(|r| r.label == a.action).map(|i| (a.clone(), i)))
            .collect();
        Knowledge {
            kind: KnowledgeKind::Affordance,
            description: self.description.clone(),
            file: self.origin.file.clone(),
            prefix: self.origin.prefix.clone(),
            actions,
            affordances,
            movement_cost: 1.0,
            keep_out: crate::wdag::DEFAULT_KEEP_OUT,
        }
    }
}

impl WdagKnowledge {
    /// Lowers Chapter 3 knowledge into the one action model: the movement
    /// record becomes the cost per metre; every other record keeps its
    /// roles, patterns and `N^p` poses.
    pub fn lower(&self, prefix: &str) -> Knowledge {
        let actions = self
            .actions
            .iter()
            .enumerate()
            .filter(|(_, a)| a.kind != WdagKind::Movement)
            .map(|(i, a)| Action {
                label: a.label.clone(),
                description: a.description.clone(),
                plugin: a.plugin.clone(),
                kind: if a.kind == WdagKind::Prohibition {
                    ActionKind::Prohibition
                } else {
                    ActionKind::Action
                },
                trigger: Trigger::Pattern(Box::new(a.clone())),
                effect: match &a.effect {
                    Some(e) => DeclaredEffect::Pattern(e.clone()),
                    None => DeclaredEffect::None,
                },
                appropriate_distance: a.appropriate_distance.unwrap_or(0.0),
                placement: Placement::Around(a.action_positions),
                cost: a.cost,
                keep_out: a.keep_out,
                action_model: a.action_model.clone(),
                field: format!("actions[{i}]"),
            })
            .collect();
        Knowledge {
            kind: KnowledgeKind::Relational,
            description: self.description.clone(),
            file: self.file.clone(),
            prefix: prefix.to_string(),
            actions,
            affordances: Vec::new(),
            movement_cost: self.movement_cost(),
            keep_out: self.keep_out,
        }
    }
}

/// Loads and validates the knowledge a scene names (a file or an inline
/// object), whichever chapter's format it is in, and lowers it into the one
/// action model. Errors name the knowledge file (or the scene file with
/// field `knowledge.*` for inline knowledge) and the field.
///
/// A file is read and parsed once; its format is told by its shape
/// ([`is_wdag_knowledge`](crate::wdag::is_wdag_knowledge)).
pub fn load_knowledge(source: &KnowledgeSource, scene: &Path) -> Result<Knowledge, SceneError> {
    match source {
        KnowledgeSource::Inline(v) => lower_value(v, scene, "knowledge."),
        KnowledgeSource::File(p) => lower_value(&read_knowledge_value(p)?, p, ""),
    }
}

/// Parses either format from a value and lowers it.
fn lower_value(value: &serde_json::Value, file: &Path, prefix: &str) -> Result<Knowledge, SceneError> {
    if is_wdag_knowledge(value) {
        return Ok(parse_wdag_knowledge(value, file, prefix)?.lower(prefix));
    }
    Ok(AffordanceKnowledge::from_value(value, file, prefix)?.lower())
}
