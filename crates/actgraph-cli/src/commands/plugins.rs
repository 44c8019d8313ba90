//! `actgraph plugins`: lists the linked plugins (subsystems, actions,
//! reliability models).

use crate::context::subsystems;
use crate::exit::CliError;

pub(crate) fn run() -> Result<i32, CliError> {
    use std::fmt::Write as _;
    let reg = subsystems()?;
    let mut o = String::from("subsystems:\n");
    for name in reg.names() {
        let s = reg.create(name).map_err(CliError::Other)?;
        let _ = writeln!(o, "  {name:<14} {} [{}]", s.description(), s.capabilities().join(", "));
    }
    let actions = actgraph_knowledge::ActionRegistry::from_inventory()
        .map_err(|e| CliError::Other(format!("plugin registry: {e}")))?;
    o.push_str("actions:\n");
    for name in actions.names() {
        let _ = writeln!(o, "  {name:<14} {}", actions.description(name).unwrap_or_default());
    }
    let models = actgraph_hri::ModelRegistry::from_inventory()
        .map_err(|e| CliError::Other(format!("plugin registry: {e}")))?;
    o.push_str("reliability models:\n");
    for name in models.names() {
        let _ = writeln!(o, "  {name:<14} {}", models.description(name).unwrap_or_default());
    }
    crate::output::emit(&o);
    Ok(0)
}
