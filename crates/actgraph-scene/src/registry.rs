//! The one shape every plugin registry has: [`Registry`], plugins by unique
//! name with a one-line description, kept sorted, with one error type
//! ([`RegistryError`]) whose message for an unknown name lists the known
//! ones and says how a plugin gets linked.
//!
//! The subsystem ([`crate::SubsystemRegistry`]), action
//! (`actgraph_knowledge::ActionRegistry`) and reliability-model
//! (`actgraph_hri::ModelRegistry`) registries are this type with their own
//! item. A registry is filled from the `inventory` registrations a binary
//! links ([`Registry::collect`]) and from plugins added by hand
//! ([`Registry::insert`], [`Registry::with`]).

use std::collections::BTreeMap;
use std::fmt;

/// A plugin registration record that a plugin crate submits to `inventory`:
/// the name and description are declared here, once.
pub trait Registration: Sync + 'static {
    /// What the registry keeps for it (an instance or a constructor).
    type Item;
    /// The name scene and knowledge files use.
    fn name(&self) -> &'static str;
    /// One line about it, for listings.
    fn description(&self) -> &'static str;
    /// The registry's item for this registration.
    fn item(&self) -> Self::Item;
}

/// One registered plugin.
#[derive(Clone)]
pub struct Entry<T> {
    /// Its unique name.
    pub name: &'static str,
    /// One line about it.
    pub description: &'static str,
    /// The plugin (an instance or a constructor).
    pub item: T,
}

/// Why a registry could not be built or has no plugin of a name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum RegistryError {
    /// Two plugins have the same name.
    #[error("{kind} plugin '{name}' is registered twice")]
    Duplicate {
        /// What kind of plugin (`action`, `subsystem`, `reliability model`).
        kind: &'static str,
        /// The name.
        name: String,
    },
    /// No plugin of this name is registered.
    #[error("unknown {kind} '{name}', known: {}{}", known_list(.known, .kind), LINK_HINT)]
    Unknown {
        /// What kind of plugin.
        kind: &'static str,
        /// The name asked for.
        name: String,
        /// The names that are registered, sorted.
        known: Vec<&'static str>,
    },
}

/// Said after the known names of an unknown plugin.
const LINK_HINT: &str = " (a plugin is known when its crate is linked into the binary and registered, \
     e.g. `Plugins::builtin().with_action(...)`; see docs/writing-a-plugin.md)";

fn known_list(known: &[&'static str], kind: &str) -> String {
    if known.is_empty() { format!("none (no {kind} plugin is linked)") } else { known.join(", ") }
}

/// Plugins of one kind by unique name.
#[derive(Clone)]
pub struct Registry<T> {
    kind: &'static str,
    entries: BTreeMap<&'static str, Entry<T>>,
}

impl<T> fmt::Debug for Registry<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Registry").field("kind", &self.kind).field("names", &self.names()).finish()
    }
}

impl<T> Registry<T> {
    /// An empty registry of plugins of `kind` (`action`, used in messages).
    pub fn new(kind: &'static str) -> Self {
        Self { kind, entries: BTreeMap::new() }
    }

    /// A registry of every registration given (usually
    /// `inventory::iter::<R>`); a name given twice is an error.
    pub fn collect<R: Registration<Item = T>>(
        kind: &'static str,
        regs: impl IntoIterator<Item = &'static R>,
    ) -> Result<Self, RegistryError> {
        let mut out = Self::new(kind);
        for r in regs {
            out.insert(r.name(), r.description(), r.item())?;
        }
        Ok(out)
    }

    /// Adds a plugin; a name already registered is an error.
    pub fn insert(
        &mut self,
        name: &'static str,
        description: &'static str,
        item: T,
    ) -> Result<(), RegistryError> {
        if self.entries.contains_key(name) {
            return Err(RegistryError::Duplicate { kind: self.kind, name: name.to_string() });
        }
        self.entries.insert(name, Entry { name, description, item });
        Ok(())
    }

    /// [`Registry::insert`] by value, for chaining.
    pub fn with(
        mut self,
        name: &'static str,
        description: &'static str,
        item: T,
    ) -> Result<Self, RegistryError> {
        self.insert(name, description, item)?;
        Ok(self)
    }

    /// What kind of plugin the registry holds.
    pub fn kind(&self) -> &'static str {
        self.kind
    }

    /// Names in sorted order.
    pub fn names(&self) -> Vec<&'static str> {
        self.entries.keys().copied().collect()
    }

    /// Every entry, sorted by name.
    pub fn entries(&self) -> impl Iterator<Item = &Entry<T>> {
        self.entries.values()
    }

    /// Whether a plugin of this name is registered.
    pub fn contains(&self, name: &str) -> bool {
        self.entries.contains_key(name)
    }

    /// The one-line description of a plugin.
    pub fn description(&self, name: &str) -> Option<&'static str> {
        self.entries.get(name).map(|e| e.description)
    }

    /// The plugin of this name, or [`RegistryError::Unknown`] listing the
    /// known names.
    pub fn get(&self, name: &str) -> Result<&T, RegistryError> {
        self.entries.get(name).map(|e| &e.item).ok_or_else(|| RegistryError::Unknown {
            kind: self.kind,
            name: name.to_string(),
            known: self.names(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_sorted_and_unknown_ones_list_the_known() {
        let r = Registry::new("widget").with("b", "second", 2).unwrap().with("a", "first", 1).unwrap();
        assert_eq!(r.names(), ["a", "b"]);
        assert_eq!(*r.get("b").unwrap(), 2);
        assert_eq!(r.description("a"), Some("first"));
        let e = r.clone().with("a", "again", 3).unwrap_err();
        assert_eq!(e.to_string(), "widget plugin 'a' is registered twice");
        let e = r.get("c").unwrap_err().to_string();
        assert!(e.starts_with("unknown widget 'c', known: a, b (a plugin is known when"), "{e}");
        let empty: Registry<u8> = Registry::new("widget");
        assert!(empty.get("x").unwrap_err().to_string().contains("none (no widget plugin is linked)"));
    }
}
