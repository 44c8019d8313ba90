//! Robot subsystems as plugins: the [`Subsystem`] trait, the inventory
//! registration record and the registry built from it.
//!
//! A plugin crate registers a subsystem with
//! ```text
//! actgraph_scene::inventory::submit! {
//!     actgraph_scene::SubsystemRegistration::new("speaker", "loudspeaker for speech", || Box::new(Speaker))
//! }
//! ```
//! and a binary must link the plugin crate (reference it, e.g.
//! `use actgraph_plugin_speaker as _;`), or its registration is dropped by
//! the linker.

use crate::registry::NamedRegistry;
use std::fmt;

/// A part of the robot that makes some actions possible (mobile base,
/// speaker, manipulator, ...). Knowledge affordances name the capabilities
/// a subsystem offers.
pub trait Subsystem: Send + Sync + fmt::Debug {
    /// The registered name (`mobile_base`).
    fn name(&self) -> &'static str;
    /// What it is, for listings.
    fn description(&self) -> &'static str;
    /// The capabilities it offers (`locomotion`, `speech`, `grasp`, `push`).
    fn capabilities(&self) -> &'static [&'static str];
}

/// What a plugin submits to inventory: a name and a constructor.
pub struct SubsystemRegistration {
    /// The name scene files use in `robot.subsystems`.
    pub name: &'static str,
    /// One line about it.
    pub description: &'static str,
    /// Makes a fresh instance.
    pub construct: fn() -> Box<dyn Subsystem>,
}

impl SubsystemRegistration {
    /// A registration record (const, for `inventory::submit!`).
    pub const fn new(
        name: &'static str,
        description: &'static str,
        construct: fn() -> Box<dyn Subsystem>,
    ) -> Self {
        Self { name, description, construct }
    }
}

inventory::collect!(SubsystemRegistration);

/// Why the registry could not be built.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum RegistryError {
    /// Two plugins registered the same name.
    #[error("subsystem '{0}' is registered twice")]
    Duplicate(String),
}

impl crate::registry::Registration for SubsystemRegistration {
    fn name(&self) -> &'static str {
        self.name
    }
}

/// The known subsystems by name.
#[derive(Debug)]
pub struct SubsystemRegistry {
    entries: NamedRegistry<SubsystemRegistration>,
}

impl fmt::Debug for SubsystemRegistration {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("SubsystemRegistration").field("name", &self.name).finish()
    }
}

impl SubsystemRegistry {
    /// Collects every linked registration; duplicate names are an error.
    pub fn from_inventory() -> Result<Self, RegistryError> {
        Self::from_registrations(inventory::iter::<SubsystemRegistration>)
    }

    /// Builds a registry from explicit registrations (used by tests).
    pub fn from_registrations(
        regs: impl IntoIterator<Item = &'static SubsystemRegistration>,
    ) -> Result<Self, RegistryError> {
        let entries = NamedRegistry::new(regs).map_err(|n| RegistryError::Duplicate(n.to_string()))?;
        Ok(Self { entries })
    }

    /// Names in sorted order.
    pub fn names(&self) -> Vec<&'static str> {
        self.entries.names()
    }

    /// A new instance of the named subsystem, or a message listing the known names.
    pub fn create(&self, name: &str) -> Result<Box<dyn Subsystem>, String> {
        match self.entries.get(name) {
            Some(r) => Ok((r.construct)()),
            None => Err(self.entries.unknown("subsystem", name, "subsystem")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug)]
    struct Dummy;
    impl Subsystem for Dummy {
        fn name(&self) -> &'static str {
            "dummy"
        }
        fn description(&self) -> &'static str {
            "test"
        }
        fn capabilities(&self) -> &'static [&'static str] {
            &["nothing"]
        }
    }

    static A: SubsystemRegistration = SubsystemRegistration::new("dummy", "a", || Box::new(Dummy));
    static B: SubsystemRegistration = SubsystemRegistration::new("dummy", "b", || Box::new(Dummy));

    #[test]
    fn duplicates_are_rejected() {
        assert_eq!(
            SubsystemRegistry::from_registrations([&A, &B]).unwrap_err(),
            RegistryError::Duplicate("dummy".into())
        );
    }

    #[test]
    fn unknown_names_list_the_known_ones() {
        let r = SubsystemRegistry::from_registrations([&A]).unwrap();
        let e = r.create("laser").unwrap_err();
        assert!(e.contains("unknown subsystem 'laser'") && e.contains("dummy"), "{e}");
        assert_eq!(r.create("dummy").unwrap().capabilities(), &["nothing"]);
    }
}
