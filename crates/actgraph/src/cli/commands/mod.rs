//! One module per subcommand.

mod approach;
pub(crate) mod common;
mod export;
mod field;
mod fit_model;
mod graph;
mod plan;
mod plugins;

use crate::cli::args::{Cli, Command};
use crate::cli::context::Input;
use crate::cli::exit::CliError;

/// Runs the parsed command; returns the exit code on success paths.
pub(crate) fn run(cli: &Cli, planner: &crate::Planner) -> Result<i32, CliError> {
    match &cli.command {
        Command::Plan { scene, method, json, svg, no_shorten, limit } => {
            let scene = Input { path: scene, limits: limit };
            plan::run(planner, &scene, (*method).into(), *json, svg.as_deref(), !*no_shorten)
        }
        Command::Graph { scene, method, json, svg, limit } => graph::run(
            planner,
            &Input { path: scene, limits: limit },
            (*method).into(),
            *json,
            svg.as_deref(),
        ),
        Command::Plugins => plugins::run(planner.plugins()),
        Command::Field { scene, json, png, limit } => {
            field::run(planner, &Input { path: scene, limits: limit }, *json, png.as_deref())
        }
        Command::Approach { scene, json, svg, png, mcap, seed, limit } => {
            let scene = Input { path: scene, limits: limit };
            let out = approach::Outputs { svg: svg.as_deref(), png: png.as_deref(), mcap: mcap.as_deref() };
            approach::run(planner, &scene, *json, &out, *seed)
        }
        Command::Export { scene, format, output, plan, method, limit } => {
            let req = export::Request { format: *format, output, plan: *plan, method: (*method).into() };
            export::run(planner, &Input { path: scene, limits: limit }, &req)
        }
        Command::FitModel { measurements, model, params, json, png } => {
            fit_model::run(planner, measurements, model, params.as_deref(), *json, png.as_deref())
        }
    }
}
