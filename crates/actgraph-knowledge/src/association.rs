//! `AssociateActionsWithEnvState` (Algorithm 2, line 1): the subsystem-level
//! affordance applied to the objects present in a world state, bound to
//! concrete objects by the action plugins.

use crate::affordance::label_matches;
use crate::load::Knowledge;
use crate::plugin::{ActionRegistry, Binding, Candidate};
use actgraph_scene::Object;

/// Every binding the robot's capabilities afford on `objects`, in the order
/// of the affordance table, then of the objects; repeats are dropped.
/// Fails only when a record names a plugin that is not linked (which
/// [`Knowledge::check_plugins`] reports at load time).
pub fn associate(
    knowledge: &Knowledge,
    capabilities: &[&str],
    objects: &[&Object],
    plugins: &ActionRegistry,
) -> Result<Vec<Binding>, String> {
    let mut out: Vec<Binding> = Vec::new();
    for aff in knowledge.effective_affordances().iter() {
        if !aff.offered_to(capabilities.iter().copied()) {
            continue;
        }
        let Some(record) = knowledge.action(&aff.action) else { continue };
        let plugin = plugins.get(record.plugin_name())?;
        for target in objects.iter().filter(|o| label_matches(&o.label, &aff.object_set.label)) {
            let near = match &aff.object_set.near {
                None => Vec::new(),
                Some(cond) => {
                    let tp = target.pose.position();
                    let mut near: Vec<(f64, &Object)> = objects
                        .iter()
                        .filter(|o| o.id != target.id && label_matches(&o.label, &cond.label))
                        .map(|o| ((o.pose.position() - tp).norm(), *o))
                        .filter(|(d, _)| cond.holds(*d))
                        .collect();
                    if near.is_empty() {
                        continue;
                    }
                    near.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.id.cmp(&b.1.id)));
                    near.into_iter().map(|(_, o)| o).collect()
                }
            };
            for b in plugin.bind(&Candidate { record, target, near }) {
                if !out.contains(&b) {
                    out.push(b);
                }
            }
        }
    }
    Ok(out)
}
