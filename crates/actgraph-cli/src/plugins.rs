//! Links every built-in plugin into the binary. A plugin crate that no code
//! references is dropped by the linker and registers nothing, so each one
//! is named here.

use actgraph_plugin_expression_reliability as _;
use actgraph_plugin_image_reliability as _;
use actgraph_plugin_manipulation_actions as _;
use actgraph_plugin_manipulator as _;
use actgraph_plugin_mobile_base as _;
use actgraph_plugin_speaker as _;
use actgraph_plugin_speech_actions as _;
use actgraph_plugin_voice_reliability as _;
use actgraph_plugin_wdag_actions as _;

/// Makes sure the plugin crates above are linked (their registrations are
/// reached through one public item each).
pub(crate) fn link_builtin_plugins() {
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
