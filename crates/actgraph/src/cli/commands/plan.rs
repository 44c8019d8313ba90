//! `actgraph plan`: builds the graph, plans every strategy, prints them.

use super::common::write_figure;
use crate::cli::context::{Input, load};
use crate::cli::exit::CliError;
use crate::cli::report::ms;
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
    let reason = crate::cli::json::no_plan_reason(&session, &planned);
    if json {
        crate::cli::output::emit(&crate::cli::json::plan_report(&session, &planned, method));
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
            reason.as_deref(),
        ));
    }
    if let Some(reason) = &reason {
        eprintln!("actgraph: {}: no path: {reason}", input.path.display());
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
    reason: Option<&str>,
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
            let _ = writeln!(o, "best: none ({})", reason.unwrap_or("no strategy reaches the goal"));
        }
    }
    o
}

fn describe_changes(s: &Strategy) -> String {
    if s.state_changes.is_empty() { String::new() } else { format!(" ({})", s.state_changes.join(", ")) }
}

/// Why there is no plan: the budget that stopped the search (and how to
/// raise it), the bound of the breadth-first search, or no way to the goal.
pub(crate) fn why_no_plan(
    info: Option<&actgraph_builder::StatesInfo>,
    states: &actgraph_builder::StateSettings,
) -> String {
    match info {
        Some(i) if i.search.as_ref().is_some_and(|s| s.stopped_by.is_some()) => {
            let search = i.search.as_ref().expect("checked");
            let stop = search.stopped_by.expect("checked");
            let bound = search
                .lower_bound
                .map(|b| format!("; every plan costs at least {b:.3} along the graph's edges"))
                .unwrap_or_default();
            format!("{}{bound}", stop.explain(states))
        }
        Some(i) if i.bound_hit => format!(
            "no strategy reaches the goal within the {} world states built breadth-first (max_world_states); \
             raise it with --max-world-states N, or use --search goal-directed",
            i.max_world_states
        ),
        _ => "no strategy reaches the goal".to_string(),
    }
}
