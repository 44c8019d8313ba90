//! `actgraph plan`: builds the graph, plans every strategy, prints them.

use super::common::write_figure;
use crate::cli::context::{Input, load};
use crate::cli::exit::CliError;
use crate::cli::report::ms;
use actgraph_builder::Method;
use actgraph_planner::{PlanSettings, Strategy};
use std::path::Path;

/// The prepared-map flags of `plan`.
pub(crate) struct Prepared<'a> {
    /// `--queries FILE.jsonl`.
    pub(crate) queries: Option<&'a Path>,
    /// `--graph FILE`.
    pub(crate) graph: Option<&'a Path>,
}

#[allow(clippy::too_many_arguments)]
pub(crate) fn run(
    planner: &crate::Planner,
    input: &Input<'_>,
    method: Method,
    json: bool,
    svg: Option<(&Path, actgraph_render::Layout)>,
    shorten: bool,
    prepared: &Prepared<'_>,
    refine: bool,
) -> Result<i32, CliError> {
    let mut planner = planner.clone();
    planner.planning = PlanSettings { shorten, ..planner.planning.clone() };
    let session = load(&planner, input)?;
    let scene = session.scene();
    if scene.task.goal.is_empty() {
        return Err(CliError::BadInput(format!(
            "{}: task.goal: plan needs a goal position, goal relations or goal states",
            input.path.display()
        )));
    }
    if let Some(queries) = prepared.queries {
        if svg.is_some() {
            return Err(CliError::BadInput(
                "--svg: not with --queries (one figure per query is not drawn)".into(),
            ));
        }
        if refine {
            return Err(CliError::BadInput(
                "--refine: not with --queries (refine one plan at a time)".into(),
            ));
        }
        return super::prepared::batch(&session, method, queries, prepared.graph);
    }
    let planned = match prepared.graph {
        Some(file) => super::prepared::plan_scene(&super::prepared::prepare(&session, method, Some(file))?)?,
        None => session.plan(method)?,
    };
    let (built, strategies, best, plan_time) =
        (&planned.built, &planned.strategies, planned.best, planned.plan_time);

    if let Some((svg_path, layout)) = svg {
        let chosen = best.map(|b| &strategies[b - 1]);
        let opts = actgraph_render::FigureOptions { layout, ..Default::default() };
        let fig = actgraph_render::plan_svg_with_candidates(
            scene,
            &built.world,
            &built.graph,
            strategies,
            best,
            &model_candidates(&built.graph, chosen),
            &opts,
        );
        write_figure(svg_path, fig.as_bytes())?;
    }
    let reason = crate::cli::json::no_plan_reason(&session, &planned);
    let refinement = match (refine, best, session.knowledge()) {
        (true, Some(b), Some(knowledge)) => Some(
            crate::refine::refine_strategy(
                &planned,
                scene,
                knowledge,
                &strategies[b - 1],
                &actgraph_builder::RefineSettings::default(),
                &crate::refine::knowledge_models(scene),
            )
            .map_err(|e| CliError::Other(format!("{}: {e}", input.path.display())))?,
        ),
        _ => None,
    };
    if json {
        crate::cli::output::emit(&crate::cli::json::plan_report_with(
            &session,
            &planned,
            method,
            refinement.as_ref(),
        ));
    } else {
        let mut text = text_report(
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
        );
        if let Some(r) = &refinement {
            text.push_str(&refinement_text(r));
        }
        crate::cli::output::emit(&text);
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
                            let r =
                                st.reliability.map(|r| format!(", reliability {r:.2}")).unwrap_or_default();
                            let _ = writeln!(
                                o,
                                "  -> {} to {} at ({:.2}, {:.2})  [{:.2}{r}]",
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

/// The `--refine` table: each action step's position, the plan's cost and
/// the model's reliability before and after.
fn refinement_text(r: &crate::refine::PlanRefinement) -> String {
    use std::fmt::Write as _;
    let mut o = String::new();
    let _ = writeln!(o, "refinement of strategy {}: cost {:.2} -> {:.2}", r.strategy, r.cost[0], r.cost[1]);
    let _ = writeln!(
        o,
        "  {:>4}  {:<13} {:<9} {:>14} {:>14} {:>14} {:>12}  outcome",
        "step", "action", "target", "before", "after", "cost", "reliability"
    );
    for s in &r.steps {
        let (b, a) = (&s.refinement.before, &s.refinement.after);
        let rel = match (b.reliability, a.reliability) {
            (Some(x), Some(y)) => format!("{x:.2} -> {y:.2}"),
            _ => "-".to_string(),
        };
        let outcome = s.refinement.kept.map_or("refined".to_string(), |k| format!("kept: {k}"));
        let _ = writeln!(
            o,
            "  {:>4}  {:<13} {:<9} {:>14} {:>14} {:>14} {:>12}  {outcome}",
            s.step,
            s.action,
            s.target,
            format!("({:.2}, {:.2})", b.position[0], b.position[1]),
            format!("({:.2}, {:.2})", a.position[0], a.position[1]),
            format!("{:.2} -> {:.2}", b.cost, a.cost),
            rel
        );
    }
    o
}

/// The execution positions the action models put into the graph (every
/// action edge with a reliability, once per layer and position), each with
/// its reliability; the ones the best strategy acts from are `chosen`.
fn model_candidates(
    g: &actgraph_builder::ActionGraph,
    best: Option<&Strategy>,
) -> Vec<actgraph_render::Candidate> {
    use crate::refine::same;
    let mut out: Vec<actgraph_render::Candidate> = Vec::new();
    for e in &g.edges {
        let (Some(r), Some(node)) = (&e.reliability, g.nodes.get(e.from as usize)) else { continue };
        let position = [node.position.x, node.position.y];
        let chosen = best.is_some_and(|s| {
            s.steps.iter().any(|st| {
                st.kind == actgraph_planner::StepKind::Action
                    && st.layer == node.layer
                    && st.action == e.action
                    && st.at.is_some_and(|at| same(&at, &position))
            })
        });
        match out.iter_mut().find(|c| c.layer == node.layer && same(&c.position, &position)) {
            Some(c) => {
                c.reliability = c.reliability.max(r.value);
                c.chosen |= chosen;
            }
            None => out.push(actgraph_render::Candidate {
                layer: node.layer,
                position,
                reliability: r.value,
                chosen,
            }),
        }
    }
    out
}

fn describe_changes(s: &Strategy) -> String {
    if s.state_changes.is_empty() { String::new() } else { format!(" ({})", s.state_changes.join(", ")) }
}

/// Why there is no plan: the budget that stopped the search (and how to
/// raise it), the goal part the goal-directed search never reached and
/// its cause, the bound of the breadth-first search, or no way to the goal.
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
        Some(i) if i.why_no_goal.is_some() => {
            format!("no strategy reaches the goal: {}", i.why_no_goal.as_deref().expect("checked"))
        }
        Some(i) if i.bound_hit => format!(
            "no strategy reaches the goal within the {} world states built breadth-first (max_world_states); \
             raise it with --max-world-states N, or use --search goal-directed",
            i.max_world_states
        ),
        _ => "no strategy reaches the goal".to_string(),
    }
}
