//! `actgraph plugins`: lists the linked plugins.

use crate::context::subsystems;
use crate::exit::CliError;

pub(crate) fn run() -> Result<i32, CliError> {
    use std::fmt::Write as _;
    let reg = subsystems()?;
    let mut o = String::from("subsystems:\n");
    for name in reg.names() {
        let s = reg.create(name).map_err(CliError::Other)?;
        let _ = writeln!(o, "  {name:<12} {} [{}]", s.description(), s.capabilities().join(", "));
    }
    crate::output::emit(&o);
    Ok(0)
}
