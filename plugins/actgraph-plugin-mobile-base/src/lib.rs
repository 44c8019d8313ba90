//! The `mobile_base` subsystem: mobile base that moves the robot in the plane.
//!
//! Registered with inventory under the name `mobile_base`; a binary that wants
//! it must link this crate (`use actgraph_plugin_mobile_base as _;`).

use actgraph_scene::{Subsystem, SubsystemRegistration};

/// The mobile base that moves the robot in the plane.
#[derive(Debug, Default, Clone, Copy)]
pub struct MobileBase;

/// The capabilities knowledge affordances can require of this subsystem.
pub const CAPABILITIES: &[&str] = &["locomotion"];

impl Subsystem for MobileBase {
    fn capabilities(&self) -> &'static [&'static str] {
        CAPABILITIES
    }
}

actgraph_scene::inventory::submit! {
    SubsystemRegistration::new("mobile_base", "mobile base that moves the robot in the plane", || Box::new(MobileBase))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn registered_under_its_name() {
        let reg = actgraph_scene::SubsystemRegistry::from_inventory().unwrap();
        let s = reg.create("mobile_base").unwrap();
        assert_eq!(s.capabilities(), CAPABILITIES);
    }
}
