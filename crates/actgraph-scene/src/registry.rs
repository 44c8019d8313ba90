//! What every plugin registry shares: registrations collected by unique
//! name, kept sorted, and the message for an unknown name that lists the
//! known ones. [`crate::SubsystemRegistry`] and the reliability-model
//! registry of `actgraph-hri` wrap it.

use std::collections::BTreeMap;
use std::fmt;

/// A plugin registration record with a unique name.
pub trait Registration: Sync + 'static {
    /// The name scene and knowledge files use.
    fn name(&self) -> &'static str;
}

/// Registrations by name.
pub struct NamedRegistry<R: 'static> {
    entries: BTreeMap<&'static str, &'static R>,
}

impl<R: 'static> fmt::Debug for NamedRegistry<R> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_list().entries(self.entries.keys()).finish()
    }
}

impl<R: Registration> NamedRegistry<R> {
    /// Collects registrations; a name registered twice is returned as the error.
    pub fn new(regs: impl IntoIterator<Item = &'static R>) -> Result<Self, &'static str> {
        let mut entries = BTreeMap::new();
        for r in regs {
            if entries.insert(r.name(), r).is_some() {
                return Err(r.name());
            }
        }
        Ok(Self { entries })
    }

    /// Names in sorted order.
    pub fn names(&self) -> Vec<&'static str> {
        self.entries.keys().copied().collect()
    }

    /// The registration of `name`.
    pub fn get(&self, name: &str) -> Option<&'static R> {
        self.entries.get(name).copied()
    }

    /// `unknown WHAT 'NAME', known: a, b` (or, with nothing registered,
    /// `none (no PLUGIN plugin is linked)`).
    pub fn unknown(&self, what: &str, name: &str, plugin: &str) -> String {
        let known = if self.entries.is_empty() {
            format!("none (no {plugin} plugin is linked)")
        } else {
            self.names().join(", ")
        };
        format!("unknown {what} '{name}', known: {known}")
    }
}
