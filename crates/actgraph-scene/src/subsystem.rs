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

use crate::registry::{Registration, Registry, RegistryError};
use std::fmt;
use std::ops::Deref;
use std::sync::Arc;

/// A robot subsystem: what it can do, as capability names the knowledge's
/// affordances require. Its name and description are declared once, in
/// its [`SubsystemRegistration`].
pub trait Subsystem: Send + Sync + fmt::Debug {
    /// The capabilities it offers (`speech`, `grasp`, `locomotion`).
    fn capabilities(&self) -> &'static [&'static str];
}

/// What a plugin submits to inventory: a name, a description and a constructor.
pub struct SubsystemRegistration {
    /// The name scene files use in `robot.subsystems`.
    pub name: &'static str,
    /// One line about it.
    pub description: &'static str,
    /// Makes the instance the registry keeps.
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

impl Registration for SubsystemRegistration {
    type Item = Arc<dyn Subsystem>;
    fn name(&self) -> &'static str {
        self.name
    }
    fn description(&self) -> &'static str {
        self.description
    }
    fn item(&self) -> Arc<dyn Subsystem> {
        Arc::from((self.construct)())
    }
}

impl fmt::Debug for SubsystemRegistration {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("SubsystemRegistration").field("name", &self.name).finish()
    }
}

/// The subsystem plugins by name ([`Registry`] of `Arc<dyn Subsystem>`).
#[derive(Debug, Clone)]
pub struct SubsystemRegistry(Registry<Arc<dyn Subsystem>>);

impl Deref for SubsystemRegistry {
    type Target = Registry<Arc<dyn Subsystem>>;
    fn deref(&self) -> &Self::Target {
        &self.0
    }
}

impl SubsystemRegistry {
    /// An empty registry.
    pub fn empty() -> Self {
        Self(Registry::new("subsystem"))
    }

    /// Every linked registration; a name registered twice is an error.
    pub fn from_inventory() -> Result<Self, RegistryError> {
        Self::from_registrations(inventory::iter::<SubsystemRegistration>)
    }

    /// A registry of explicit registrations (used by tests).
    pub fn from_registrations(
        regs: impl IntoIterator<Item = &'static SubsystemRegistration>,
    ) -> Result<Self, RegistryError> {
        Registry::collect("subsystem", regs).map(Self)
    }

    /// Adds a subsystem under `name`; a name already registered is an error.
    pub fn with(
        mut self,
        name: &'static str,
        description: &'static str,
        subsystem: impl Subsystem + 'static,
    ) -> Result<Self, RegistryError> {
        self.0.insert(name, description, Arc::new(subsystem))?;
        Ok(self)
    }

    /// The subsystem named `name`, or an error listing the known names.
    pub fn create(&self, name: &str) -> Result<Arc<dyn Subsystem>, RegistryError> {
        self.get(name).cloned()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug)]
    struct Dummy;
    impl Subsystem for Dummy {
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
            RegistryError::Duplicate { kind: "subsystem", name: "dummy".into() }
        );
    }

    #[test]
    fn unknown_names_list_the_known_ones() {
        let r = SubsystemRegistry::from_registrations([&A]).unwrap();
        let e = r.create("laser").unwrap_err().to_string();
        assert!(e.contains("unknown subsystem 'laser'") && e.contains("dummy"), "{e}");
        assert_eq!(r.create("dummy").unwrap().capabilities(), &["nothing"]);
    }
}
