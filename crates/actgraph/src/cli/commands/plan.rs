//! `actgraph plan`: builds the graph, plans every strategy, prints them.

use super::common::write_figure;
use crate::cli::context::{Input, load};
use crate::cli::exit::CliError;
use crate::cli::report::{GraphCounts, PlanReport, Timing, ms};
use actgraph_builder::Method;
use actgraph_planner::{PlanSettings, Strategy};
use std::path::Path;

pub(crate) fn run(
    planner: &crate::Planner,
    input: &Input<'_>,
    method: Method,
    json: bool,
    svg: Option<&Path>,
    shorten: bool,
) -> Result<i32, CliError> {
    let mut planner = planner.clone();
    planner.planning = PlanSettings { shorten, ..planner.planning.clone() };
    let session = load(&planner, input)?;
    let scene = session.scene();
    if scene.task.goal.position.is_none() && scene.task.goal.relations.is_empty() {
        return Err(CliError::BadInput(format!(
            "{}: task.goal: plan needs a goal position or goal relations",
            input.path.display()
        )));
    }
    let planned = session.plan(method)?;
    let (built, strategies, best, plan_time) =
        (&planned.built, &planned.strategies, planned.best, planned.plan_time);

    if let Some(svg_path) = svg {
        let fig = actgraph_render::plan_svg(
            scene,
            &built.world,
            &built.graph,
            strategies,
            best,
            &Default::default(),
        );
        write_figure(svg_path, fig.as_bytes())?;
    }
    let reason = best.is_none().then(|| "no strategy reaches the goal".to_string());
    if json {
        let report = PlanReport {
            scene: &scene.name,
            method: method.name(),
            graph: GraphCounts::of(&built.graph).with_states(built.states.as_ref()),
            strategies,
            best,
            warnings: &planned.warnings,
            timing_ms: Timing { build: ms(built.build_time), plan: Some(ms(plan_time)) },
            reason: reason.clone(),
        };
        crate::cli::output::emit_json(&report);
    } else {
        crate::cli::output::emit(&text_report(
            &scene.name,
            method,
            &built.graph,
            strategies,
            best,
            ms(built.build_time),
            ms(plan_time),
            scene,
            &planned.warnings,
        ));
    }
    if best.is_none() {
        eprintln!("actgraph: {}: no path: no strategy reaches the goal", input.path.display());
        return Ok(3);
    }
    Ok(0)
}

#[allow(clippy::too_many_arguments)]
fn text_report(
    name: &str,
    method: Method,
    g: &actgraph_builder::ActionGraph,
    strategies: &[Strategy],
    best: Option<usize>,
    build_ms: f64,
    plan_ms: f64,
    scene: &actgraph_scene::Scene,
    warnings: &[String],
) -> String {
    use std::fmt::Write as _;
    let mut o = String::new();
    let _ = writeln!(
        o,
        "scene {name}, method {}: {} layer(s), {} nodes, {} edges (build {build_ms:.1} ms, plan {plan_ms:.2} ms)",
        method.name(),
        g.layers.len(),
        g.nodes.len(),
        g.edges.len()
    );
    for w in warnings {
        let _ = writeln!(o, "warning: {w}");
    }
    let start = scene.robot.pose.position();
    for s in strategies {
        let mark = if Some(s.id) == best { "  <- best" } else { "" };
        match s.cost {
            None => {
                let _ = writeln!(o, "strategy {}: N/A (infeasible){}", s.id, describe_changes(s));
            }
            Some(c) => {
                let _ = writeln!(o, "strategy {}: cost {c:.2}{}{mark}", s.id, describe_changes(s));
                let _ = writeln!(o, "  Start ({:.2}, {:.2})", start.x, start.y);
                for st in &s.steps {
                    match (&st.to, &st.at) {
                        (Some(to), _) => {
                            let _ = writeln!(
                                o,
                                "  -> movement to ({:.2}, {:.2})  [{:.2}]",
                                to[0], to[1], st.cost
                            );
                        }
                        (None, Some(at)) => {
                            let _ = writeln!(
                                o,
                                "  -> {} to {} at ({:.2}, {:.2})  [{:.2}]",
                                st.action,
                                st.target.as_deref().unwrap_or("-"),
                                at[0],
                                at[1],
                                st.cost
                            );
                        }
                        _ => {
                            let _ = writeln!(o, "  -> {}  [{:.2}]", st.action, st.cost);
                        }
                    }
                }
                if let Some(goal) = scene.task.goal.position {
                    let _ = writeln!(o, "  Goal ({:.2}, {:.2})", goal.x, goal.y);
                }
            }
        }
    }
    match best {
        Some(b) => {
            let _ = writeln!(o, "best: strategy {b}");
        }
        None => {
            let _ = writeln!(o, "best: none (no strategy reaches the goal)");
        }
    }
    o
}

fn describe_changes(s: &Strategy) -> String {
    if s.state_changes.is_empty() { String::new() } else { format!(" ({})", s.state_changes.join(", ")) }
}
