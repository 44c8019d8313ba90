//! One module per subcommand.

mod common;
mod graph;
mod plan;
mod plugins;

use crate::cli::{Cli, Command};
use crate::exit::CliError;

/// Runs the parsed command; returns the exit code on success paths.
pub(crate) fn run(cli: &Cli) -> Result<i32, CliError> {
    match &cli.command {
        Command::Plan { scene, method, json, svg, no_shorten } => {
            plan::run(scene, (*method).into(), *json, svg.as_deref(), !*no_shorten)
        }
        Command::Graph { scene, method, json, svg } => {
            graph::run(scene, (*method).into(), *json, svg.as_deref())
        }
        Command::Plugins => plugins::run(),
    }
}
