//! The `speaker` subsystem: loudspeaker for speech actions.
//!
//! Registered with inventory under the name `speaker`; a binary that wants
//! it must link this crate (`use actgraph_plugin_speaker as _;`).

use actgraph_scene::{Subsystem, SubsystemRegistration};

/// The loudspeaker for speech actions.
#[derive(Debug, Default, Clone, Copy)]
pub struct Speaker;

/// The capabilities knowledge affordances can require of this subsystem.
pub const CAPABILITIES: &[&str] = &["speech"];

impl Subsystem for Speaker {
    fn capabilities(&self) -> &'static [&'static str] {
        CAPABILITIES
    }
}

actgraph_scene::inventory::submit! {
    SubsystemRegistration::new("speaker", "loudspeaker for speech actions", || Box::new(Speaker))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn registered_under_its_name() {
        let reg = actgraph_scene::SubsystemRegistry::from_inventory().unwrap();
        let s = reg.create("speaker").unwrap();
        assert_eq!(s.capabilities(), CAPABILITIES);
    }
}
