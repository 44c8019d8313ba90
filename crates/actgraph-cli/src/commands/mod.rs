//! One module per subcommand.

mod approach;
pub(crate) mod common;
mod field;
mod fit_model;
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
        Command::Field { scene, json, png } => field::run(scene, *json, png.as_deref()),
        Command::Approach { scene, json, svg, png, seed } => {
            approach::run(scene, *json, svg.as_deref(), png.as_deref(), *seed)
        }
        Command::FitModel { measurements, model, params, json, png } => {
            fit_model::run(measurements, model, params.as_deref(), *json, png.as_deref())
        }
    }
}
