//! `actgraph export`: the graph, the plan or the knowledge in the formats
//! of the robot's stack (`docs/ecosystem.md`): a Nav2 route graph, a
//! Foxglove MCAP recording, a PDDL domain and problem. Every file is
//! written atomically, after everything was computed.

use super::common::write_file;
use crate::cli::args::ExportFormat;
use crate::cli::context::{Input, load};
use crate::cli::exit::CliError;
use crate::{Planned, Session};
use actgraph_builder::Method;
use actgraph_export::recording::{PlanScene, RecordingSettings, plan_recording};
use actgraph_export::{ExportError, nav2, pddl};
use std::collections::BTreeMap;
use std::path::Path;

/// What the export command was asked.
pub(crate) struct Request<'a> {
    pub(crate) format: ExportFormat,
    pub(crate) output: &'a Path,
    pub(crate) plan: bool,
    pub(crate) method: Method,
}

/// An export error as the command line reports it: bad input names the
/// scene file and the field (exit 2), no route is exit 3.
pub(crate) fn export_error(scene: &Path, e: ExportError) -> CliError {
    match e {
        ExportError::BadInput { field, message } => {
            CliError::BadInput(format!("{}: {field}: {message}", scene.display()))
        }
        ExportError::NoRoute(m) => CliError::NoPlan(format!("{}: no path: {m}", scene.display())),
        ExportError::Mcap(m) => CliError::Other(format!("{}: mcap: {m}", scene.display())),
    }
}

/// Nanoseconds since the Unix epoch, now (the recordings' time base).
pub(crate) fn now_ns() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos().min(u64::MAX as u128) as u64)
}

fn has_goal(session: &Session<'_>) -> bool {
    !session.scene().task.goal.is_empty()
}

fn best_of(planned: &Planned) -> Option<&actgraph_planner::Strategy> {
    planned.best.and_then(|b| planned.strategies.iter().find(|s| s.id == b))
}

pub(crate) fn run(planner: &crate::Planner, input: &Input<'_>, req: &Request<'_>) -> Result<i32, CliError> {
    let session = load(planner, input)?;
    let scene = session.scene();
    let path = input.path;
    match req.format {
        ExportFormat::Nav2Route => {
            let text = if req.plan {
                if !has_goal(&session) {
                    return Err(CliError::BadInput(format!(
                        "{}: task.goal: --plan needs a goal position, goal relations or goal states",
                        path.display()
                    )));
                }
                let planned = session.plan(req.method)?;
                let best = best_of(&planned).ok_or_else(|| {
                    CliError::NoPlan(format!("{}: no path: no strategy reaches the goal", path.display()))
                })?;
                let start = scene.robot.pose.position();
                nav2::route_of_strategy(&planned.built.graph, best, [start.x, start.y], &scene.name)
                    .map_err(|e| export_error(path, e))?
            } else if has_goal(&session) {
                // the graph plan searched, with the best plan's sight lines
                let planned = session.plan(req.method)?;
                nav2::route_graph_with(&planned.built.graph, &scene.name, best_of(&planned))
            } else {
                nav2::route_graph(&session.build(req.method)?.graph, &scene.name)
            };
            write_file(req.output, text.as_bytes())?;
        }
        ExportFormat::Mcap => {
            let planned = if has_goal(&session) {
                session.plan(req.method)?
            } else {
                let built = session.build(req.method)?;
                Planned {
                    built,
                    strategies: vec![],
                    best: None,
                    warnings: vec![],
                    plan_time: Default::default(),
                }
            };
            let field = match &scene.hri {
                None => None,
                Some(_) => {
                    let setup = session.hri()?;
                    (!setup.people.is_empty()).then(|| {
                        actgraph_hri::field::evaluate_parallel(
                            &setup.obstacle_potential(),
                            &setup.kernel(),
                            &setup.people,
                            setup.w_s,
                        )
                    })
                }
            };
            let labels: BTreeMap<String, String> =
                scene.objects.iter().map(|o| (o.id.clone(), o.label.clone())).collect();
            let p = scene.robot.pose;
            let s = PlanScene {
                name: &scene.name,
                graph: &planned.built.graph,
                obstacles: &planned.built.obstacles,
                labels: &labels,
                start: [p.x, p.y, p.yaw],
                best: best_of(&planned),
                field: field.as_ref(),
            };
            let bytes = plan_recording(&s, &RecordingSettings::default(), now_ns())
                .and_then(|r| r.finish())
                .map_err(|e| export_error(path, e))?;
            write_file(req.output, &bytes)?;
        }
        ExportFormat::Pddl => {
            let Some(knowledge) = session.knowledge() else {
                return Err(CliError::BadInput(format!(
                    "{}: knowledge: the PDDL export needs Chapter 3 (WDAG) knowledge; the scene has none",
                    path.display()
                )));
            };
            if knowledge.kind != actgraph_knowledge::KnowledgeKind::Relational {
                return Err(export_error(
                    path,
                    ExportError::BadInput {
                        field: "knowledge".into(),
                        message: "the PDDL export needs Chapter 3 (WDAG) knowledge, not Chapter 2".into(),
                    },
                ));
            }
            // the initial layer: W_0 and its obstacles with the keep-out zones
            let built = session.build(Method::PriorOnly)?;
            let (Some(w0), Some(obstacles)) = (built.world_states.first(), built.obstacles.first()) else {
                return Err(CliError::Other(format!("{}: the build gave no initial layer", path.display())));
            };
            let out = pddl::pddl(&pddl::PddlInput {
                scene,
                knowledge,
                initial: w0,
                obstacles,
                regions: &Default::default(),
            })
            .map_err(|e| export_error(path, e))?;
            let dir = req.output;
            std::fs::create_dir_all(dir)
                .map_err(|e| CliError::Other(format!("{}: cannot create the folder: {e}", dir.display())))?;
            write_file(&dir.join("domain.pddl"), out.domain.as_bytes())?;
            write_file(&dir.join("problem.pddl"), out.problem.as_bytes())?;
        }
    }
    Ok(0)
}
