//! `actgraph` with the `open_door` plugin: the whole command line, one more action.

use actgraph::{Plugins, cli};
use actgraph_example_open_door::OpenDoor;

fn main() {
    let plugins = Plugins::builtin().and_then(|p| p.with_action("open_door", "open a closed door", OpenDoor));
    cli::main_with(plugins)
}
