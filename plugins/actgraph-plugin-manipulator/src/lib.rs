//! The `manipulator` subsystem: arm and gripper that grasp, carry, place and push objects.
//!
//! Registered with inventory under the name `manipulator`; a binary that wants
//! it must link this crate (`use actgraph_plugin_manipulator as _;`).

use actgraph_scene::{Subsystem, SubsystemRegistration};

/// The arm and gripper that grasp, carry, place and push objects.
#[derive(Debug, Default, Clone, Copy)]
pub struct Manipulator;

/// The capabilities knowledge affordances can require of this subsystem.
pub const CAPABILITIES: &[&str] = &["grasp", "carry", "place", "push"];

impl Subsystem for Manipulator {
    fn capabilities(&self) -> &'static [&'static str] {
        CAPABILITIES
    }
}

actgraph_scene::inventory::submit! {
    SubsystemRegistration::new("manipulator", "arm and gripper that grasp, carry, place and push objects", || Box::new(Manipulator))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn registered_under_its_name() {
        let reg = actgraph_scene::SubsystemRegistry::from_inventory().unwrap();
        let s = reg.create("manipulator").unwrap();
        assert_eq!(s.capabilities(), CAPABILITIES);
    }
}
