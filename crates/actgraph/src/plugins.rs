//! [`Plugins`]: the subsystem, action and reliability-model plugins a
//! planner uses, built once.

use actgraph_hri::{ModelRegistry, model::ModelConstructor};
use actgraph_knowledge::{ActionPlugin, ActionRegistry};
use actgraph_scene::{RegistryError, Subsystem, SubsystemRegistry};

/// Every plugin a [`crate::Planner`] may use, by kind.
///
/// `Plugins::builtin()` holds the built-in plugins (this crate links them)
/// and every other plugin crate the binary links that registers itself with
/// `inventory`; `.with_action(...)`, `.with_subsystem(...)` and
/// `.with_model(...)` add one's own by hand:
///
/// ```
/// # use actgraph::{ActionPlugin, Plugins};
/// #[derive(Debug)]
/// struct Wave;
/// impl ActionPlugin for Wave {}
/// let plugins = Plugins::builtin()?.with_action("wave", "wave at a person", Wave)?;
/// assert!(plugins.actions.contains("wave") && plugins.actions.contains("speech1"));
/// # Ok::<(), actgraph::RegistryError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Plugins {
    /// Robot subsystems (`robot.subsystems` of a scene).
    pub subsystems: SubsystemRegistry,
    /// Actions (knowledge records name them).
    pub actions: ActionRegistry,
    /// Sensor reliability models (HRI knowledge names them).
    pub models: ModelRegistry,
}

impl Plugins {
    /// The built-in plugins and every other linked plugin crate's registrations.
    pub fn builtin() -> Result<Self, RegistryError> {
        link_builtin();
        Ok(Self {
            subsystems: SubsystemRegistry::from_inventory()?,
            actions: ActionRegistry::from_inventory()?,
            models: ModelRegistry::from_inventory()?,
        })
    }

    /// No plugin at all (add them by hand).
    pub fn empty() -> Self {
        Self {
            subsystems: SubsystemRegistry::empty(),
            actions: ActionRegistry::empty(),
            models: ModelRegistry::empty(),
        }
    }

    /// Adds an action plugin under `name`; a name already registered is an error.
    pub fn with_action(
        mut self,
        name: &'static str,
        description: &'static str,
        plugin: impl ActionPlugin + 'static,
    ) -> Result<Self, RegistryError> {
        self.actions = self.actions.with(name, description, plugin)?;
        Ok(self)
    }

    /// Adds a subsystem plugin under `name`.
    pub fn with_subsystem(
        mut self,
        name: &'static str,
        description: &'static str,
        subsystem: impl Subsystem + 'static,
    ) -> Result<Self, RegistryError> {
        self.subsystems = self.subsystems.with(name, description, subsystem)?;
        Ok(self)
    }

    /// Adds a reliability-model constructor under `name`.
    pub fn with_model(
        mut self,
        name: &'static str,
        description: &'static str,
        construct: ModelConstructor,
    ) -> Result<Self, RegistryError> {
        self.models = self.models.with(name, description, construct)?;
        Ok(self)
    }
}

/// Names one item of every built-in plugin crate, so the linker keeps
/// their `inventory` registrations.
fn link_builtin() {
    let _ = (
        actgraph_plugin_mobile_base::CAPABILITIES,
        actgraph_plugin_speaker::CAPABILITIES,
        actgraph_plugin_manipulator::CAPABILITIES,
        actgraph_plugin_speech_actions::NAMES,
        actgraph_plugin_manipulation_actions::NAMES,
        actgraph_plugin_wdag_actions::NAMES,
        actgraph_plugin_image_reliability::NAME,
        actgraph_plugin_voice_reliability::NAME,
        actgraph_plugin_expression_reliability::NAME,
    );
}
