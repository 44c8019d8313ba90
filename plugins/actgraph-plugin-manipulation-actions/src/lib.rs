//! The `manipulation` action plugin (Table 1.1, "remove object"): the robot
//! moves the target out of the way with its own arm. The target must be
//! small enough for the arm ([`MAX_LIFT_RADIUS`]: a chair is, a table is
//! not) and the record must influence the target itself; that veto is the
//! plugin's own, everything else (eq. 2.3 execution poses at the record's
//! distance from the target's outline, the declared removal) follows the
//! knowledge. Registered with inventory under `manipulation`.

use actgraph_knowledge::{ActionPlugin, MatchContext, register_action};

/// The names this crate registers.
pub const NAMES: &[&str] = &["manipulation"];

/// Largest circumscribed radius (metres) of an object the arm can move
/// (an HSR carries objects up to about a chair's size).
pub const MAX_LIFT_RADIUS: f64 = 0.5;

/// `manipulation`: remove the target object with the robot's arm.
#[derive(Debug, Default, Clone, Copy)]
pub struct RemoveObject;

impl ActionPlugin for RemoveObject {
    /// Objects the arm can lift, and records whose influenced object is the target.
    fn allows(&self, ctx: &MatchContext<'_>) -> bool {
        ctx.action.influences_target() && ctx.target_within(MAX_LIFT_RADIUS)
    }
}

register_action!("manipulation", "remove an object from the way with the arm", RemoveObject);

#[cfg(test)]
mod tests {
    use actgraph_knowledge::{ActionRegistry, ProhibitionSettings, load_knowledge};
    use actgraph_scene::scene_graph::{SceneGraphSettings, WorldModel};
    use actgraph_scene::{KnowledgeSource, LoadOptions, SubsystemRegistry, parse_scene_str};
    use std::path::Path;

    #[test]
    fn lifts_chairs_but_not_tables() {
        let json = serde_json::json!({
            "name": "t", "bounds": {"min": [-3.0, -3.0], "max": [3.0, 3.0]},
            "objects": [
                {"id": "c", "label": "chair", "pose": [0.0, 0.0, 0.0], "shape": {"circle": 0.25}},
                {"id": "t", "label": "chair", "pose": [2.0, 0.0, 0.0], "shape": {"box": [1.2, 0.8]}}
            ],
            "robot": {"name": "hsr", "pose": [-2.0, -2.0, 0.0], "footprint": {"circle": 0.2}, "subsystems": []},
            "task": {"goal": {"position": [2.0, 2.0]}}
        });
        let subs = SubsystemRegistry::empty();
        let opts = LoadOptions { subsystems: &subs, check_positions: false };
        let scene = parse_scene_str(&json.to_string(), false, Path::new("t.json"), &opts).unwrap();
        let w = WorldModel::from_scene(&scene, &SceneGraphSettings::default()).unwrap().initial_state();
        let k = load_knowledge(
            &KnowledgeSource::Inline(
                serde_json::json!({"actions": [{"label": "manipulation", "target": "chair",
                "appropriate_distance": 0.35, "effect": "removed", "cost": 0.3}]}),
            ),
            Path::new("t.json"),
        )
        .unwrap();
        let reg = ActionRegistry::from_inventory().unwrap();
        let a = k.associate(&w, &[], &reg, &ProhibitionSettings::default()).unwrap();
        let names = |ms: &[actgraph_knowledge::Match]| {
            ms.iter().map(|m| w.model().name(m.target).to_string()).collect::<Vec<_>>()
        };
        assert_eq!(names(&a.allowed), ["c"]);
        assert_eq!(names(&a.vetoed), ["t"]);
        let change = k.change(&w, &a.allowed[0], &reg).unwrap();
        assert_eq!(change.delete.iter().map(|&id| w.model().name(id)).collect::<Vec<_>>(), ["c"]);
    }
}
