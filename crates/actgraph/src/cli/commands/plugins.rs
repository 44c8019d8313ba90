//! `actgraph plugins`: lists the plugins (subsystems, actions,
//! reliability models).

use crate::Plugins;
use crate::cli::exit::CliError;

pub(crate) fn run(plugins: &Plugins) -> Result<i32, CliError> {
    use std::fmt::Write as _;
    let reg = &plugins.subsystems;
    let mut o = String::from("subsystems:\n");
    for e in reg.entries() {
        let _ = writeln!(o, "  {:<14} {} [{}]", e.name, e.description, e.item.capabilities().join(", "));
    }
    o.push_str("actions:\n");
    for e in plugins.actions.entries() {
        let _ = writeln!(o, "  {:<14} {}", e.name, e.description);
    }
    o.push_str("reliability models:\n");
    for e in plugins.models.entries() {
        let _ = writeln!(o, "  {:<14} {}", e.name, e.description);
    }
    crate::cli::output::emit(&o);
    Ok(0)
}
