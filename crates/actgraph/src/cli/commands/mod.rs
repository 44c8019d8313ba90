//! One module per subcommand.

mod approach;
pub(crate) mod common;
mod export;
pub(crate) mod field;
mod figures;
mod fit_model;
mod graph;
mod model_field;
pub(crate) mod plan;
mod plugins;
pub(crate) mod prepared;

use crate::cli::args::{Cli, Command, SearchArgs};
use crate::cli::context::Input;
use crate::cli::exit::CliError;

/// Runs the parsed command; returns the exit code on success paths.
pub(crate) fn run(cli: &Cli, planner: &crate::Planner) -> Result<i32, CliError> {
    match &cli.command {
        Command::Plan {
            scene,
            method,
            json,
            svg,
            layout,
            no_shorten,
            queries,
            graph,
            refine,
            limit,
            search,
        } => {
            let (planner, limits) = with_search(planner, limit, search)?;
            let scene = Input { path: scene, limits: &limits };
            let prepared = plan::Prepared { queries: queries.as_deref(), graph: graph.as_deref() };
            let svg = svg.as_deref().map(|f| (f, (*layout).into()));
            plan::run(&planner, &scene, (*method).into(), *json, svg, !*no_shorten, &prepared, *refine)
        }
        Command::Graph { scene, method, json, svg, save, limit, search } => {
            let (planner, limits) = with_search(planner, limit, search)?;
            graph::run(
                &planner,
                &Input { path: scene, limits: &limits },
                (*method).into(),
                *json,
                svg.as_deref(),
                save.as_deref(),
            )
        }
        Command::Plugins => plugins::run(planner.plugins()),
        Command::Field { scene, json, png, action, target, limit } => {
            let input = Input { path: scene, limits: limit };
            match action {
                Some(action) => {
                    let which = (action.as_str(), target.as_deref());
                    model_field::run(planner, &input, which, *json, png.as_deref())
                }
                None => field::run(planner, &input, *json, png.as_deref()),
            }
        }
        Command::Approach { scene, json, svg, png, mcap, seed, limit } => {
            let scene = Input { path: scene, limits: limit };
            let out = approach::Outputs { svg: svg.as_deref(), png: png.as_deref(), mcap: mcap.as_deref() };
            approach::run(planner, &scene, *json, &out, *seed)
        }
        Command::Export { scene, format, output, plan, method, limit, search } => {
            let (planner, limits) = with_search(planner, limit, search)?;
            let req = export::Request { format: *format, output, plan: *plan, method: (*method).into() };
            export::run(&planner, &Input { path: scene, limits: &limits }, &req)
        }
        Command::FitModel { measurements, model, params, json, png } => {
            fit_model::run(planner, measurements, model, params.as_deref(), *json, png.as_deref())
        }
    }
}

/// The planner with the world-state search flags applied, and the
/// `--limit` assignments with `--max-world-states` added last (it wins).
fn with_search(
    planner: &crate::Planner,
    limits: &[String],
    args: &SearchArgs,
) -> Result<(crate::Planner, Vec<String>), CliError> {
    if !(args.weight.is_finite() && (1.0..=100.0).contains(&args.weight)) {
        return Err(CliError::BadInput(format!(
            "--weight: must be a number in [1, 100], got {}",
            args.weight
        )));
    }
    let mut planner = planner.clone();
    planner.states.search = args.search.into();
    planner.states.weight = args.weight;
    planner.states.time_budget_ms = args.time_budget_ms;
    planner.states.anytime = args.anytime;
    let mut limits = limits.to_vec();
    if let Some(n) = args.max_world_states {
        limits.push(format!("max_world_states={n}"));
    }
    Ok((planner, limits))
}
