//! Speech action plugins (Table 1.1): `speech1` "Let me through" asks a
//! person in the way to step aside (the person is the influenced object),
//! `speech2` "Please remove the chair" asks a person near a chair to move
//! it (the chair is the influenced object, one match per chair the
//! affordance's `near` condition admits).
//!
//! Both are executed where the knowledge says (eq. 2.3: facing the person
//! at the record's appropriate distance from the person's outline, towards
//! each reachable node) with the effect the record declares; what is their
//! own is the veto: each refuses a record meant for the other, so a
//! `speech1` record that names a chair binds nothing rather than doing
//! `speech2`'s job. Registered with inventory under `speech1` and `speech2`.

use actgraph_knowledge::{ActionPlugin, Influenced, MatchContext, Trigger, register_action};

/// The names this crate registers.
pub const NAMES: &[&str] = &["speech1", "speech2"];

/// `speech1`: "Let me through". The person addressed steps aside.
#[derive(Debug, Default, Clone, Copy)]
pub struct LetMeThrough;

/// `speech2`: "Please remove the chair". The person addressed moves a chair
/// near them.
#[derive(Debug, Default, Clone, Copy)]
pub struct PleaseRemove;

impl ActionPlugin for LetMeThrough {
    /// The addressed person is the one who moves: the record's influenced
    /// object must be the target.
    fn allows(&self, ctx: &MatchContext<'_>) -> bool {
        ctx.action.influences_target()
    }
}

impl ActionPlugin for PleaseRemove {
    /// The person addressed is never the object removed: the record must
    /// influence an object near them.
    fn allows(&self, ctx: &MatchContext<'_>) -> bool {
        matches!(ctx.action.trigger, Trigger::Affordance { influenced: Influenced::Near(_) })
    }
}

register_action!("speech1", "ask a person in the way to step aside (\"Let me through\")", LetMeThrough);
register_action!(
    "speech2",
    "ask a person to remove an object near them (\"Please remove the chair\")",
    PleaseRemove
);

#[cfg(test)]
mod tests {
    use super::*;
    use actgraph_knowledge::{ActionRegistry, Knowledge, ProhibitionSettings, load_knowledge};
    use actgraph_scene::scene_graph::{SceneGraphSettings, WorldModel};
    use actgraph_scene::{KnowledgeSource, Scene, parse_scene_str};
    use std::path::Path;

    fn scene() -> Scene {
        let json = serde_json::json!({
            "name": "t", "bounds": {"min": [-3.0, -3.0], "max": [3.0, 3.0]},
            "objects": [
                {"id": "person1", "label": "person", "pose": [0.0, 0.0, 0.0], "shape": {"circle": 0.2}},
                {"id": "chair1", "label": "chair", "pose": [1.0, 0.0, 0.0], "shape": {"circle": 0.25}}
            ],
            "robot": {"name": "hsr", "pose": [-2.0, -2.0, 0.0], "footprint": {"circle": 0.2}, "subsystems": []},
            "task": {"goal": {"position": [2.0, 2.0]}}
        });
        let subs = actgraph_scene::SubsystemRegistry::empty();
        let opts = actgraph_scene::LoadOptions { subsystems: &subs, check_positions: false };
        parse_scene_str(&json.to_string(), false, Path::new("t.json"), &opts).unwrap()
    }

    /// Knowledge where both records apply to both plugins' targets.
    fn knowledge(plugin1: &str, plugin2: &str) -> Knowledge {
        let v = serde_json::json!({"actions": [
            {"label": "a", "plugin": plugin1, "target": "person", "appropriate_distance": 0.3,
             "influenced": "target", "effect": "removed", "cost": 0.3},
            {"label": "b", "plugin": plugin2, "target": "person", "appropriate_distance": 0.3,
             "influenced": "chair", "effect": "removed", "cost": 0.3}],
          "affordances": [
            {"action": "a", "object_set": {"label": "person"}},
            {"action": "b", "object_set": {"label": "person", "near": {"label": "chair", "range": [0.5, 2.0]}}}]});
        load_knowledge(&KnowledgeSource::Inline(v), Path::new("t.json")).unwrap()
    }

    #[test]
    fn both_are_registered() {
        let reg = ActionRegistry::from_inventory().unwrap();
        for n in NAMES {
            assert!(reg.get(n).is_ok(), "{n}");
        }
    }

    #[test]
    fn speech1_removes_the_person_and_speech2_the_chair_and_each_refuses_the_other_record() {
        let s = scene();
        let w = WorldModel::from_scene(&s, &SceneGraphSettings::default()).unwrap().initial_state();
        let reg = ActionRegistry::from_inventory().unwrap();
        let name = |id| w.model().name(id).to_string();
        let k = knowledge("speech1", "speech2");
        let a = k.associate(&w, &[], &reg, &ProhibitionSettings::default()).unwrap();
        let removed: Vec<Vec<String>> = a
            .allowed
            .iter()
            .map(|m| k.change(&w, m, &reg).unwrap().delete.into_iter().map(name).collect())
            .collect();
        assert_eq!(removed, [vec!["person1".to_string()], vec!["chair1".to_string()]]);
        assert!(a.vetoed.is_empty());
        // swapped: each plugin gets the record meant for the other one
        let k = knowledge("speech2", "speech1");
        let a = k.associate(&w, &[], &reg, &ProhibitionSettings::default()).unwrap();
        assert!(a.allowed.is_empty());
        assert_eq!(a.vetoed.len(), 2);
    }
}
