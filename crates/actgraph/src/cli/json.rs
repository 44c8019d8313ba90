//! The `--json` reports of `plan`, `graph`, `field` and `approach` as
//! text, for front ends other than the command line (the Python package's
//! `.to_json()`): the same report types and the same formatting as the
//! command line's standard output, so the text is byte for byte what
//! `actgraph COMMAND SCENE --json` prints (the `timing_ms` values are
//! measured anew, of course).

use crate::cli::commands::{field, plan};
use crate::cli::report::{GraphCounts, GraphReport, PlanReport, Timing, ms};
use crate::{Built, Error, Planned, Session};
use actgraph_builder::Method;
use actgraph_hri::field::Field;
use actgraph_hri::{ApproachReport, HriSetup, ObstaclePotential};
use actgraph_scene::SceneError;

/// A report as the command line prints it: pretty JSON and a newline.
pub(crate) fn pretty<T: serde::Serialize>(report: &T) -> String {
    format!("{}\n", serde_json::to_string_pretty(report).expect("reports serialise"))
}

/// Why a planned session has no plan (`reason` of the `plan` report), or
/// `None` when it has one.
pub fn no_plan_reason(session: &Session<'_>, planned: &Planned) -> Option<String> {
    planned.best.is_none().then(|| plan::why_no_plan(planned.built.states.as_ref(), &session.states()))
}

/// The `plan --json` report of a planned session.
pub fn plan_report(session: &Session<'_>, planned: &Planned, method: Method) -> String {
    plan_report_with(session, planned, method, None)
}

/// The `plan --json` report with the `--refine` section of its best
/// strategy (`docs/formats.md`, "The refinement section").
pub fn plan_report_with(
    session: &Session<'_>,
    planned: &Planned,
    method: Method,
    refinement: Option<&crate::refine::PlanRefinement>,
) -> String {
    let built = &planned.built;
    let report = PlanReport {
        scene: &session.scene().name,
        method: method.name(),
        graph: GraphCounts::of(&built.graph).with_states(built.states.as_ref()),
        strategies: &planned.strategies,
        best: planned.best,
        warnings: &planned.warnings,
        timing_ms: Timing { build: ms(built.build_time), plan: Some(ms(planned.plan_time)) },
        reason: no_plan_reason(session, planned),
        refinement,
    };
    pretty(&report)
}

/// One line of `plan --queries`: the compact JSON report of a query
/// planned on a prepared map, ending in a newline.
pub fn query_report(scene: &actgraph_scene::Scene, method: Method, planned: &Planned) -> String {
    let reason = planned.best.is_none().then(|| "no strategy reaches the goal".to_string());
    let report = PlanReport {
        scene: &scene.name,
        method: method.name(),
        graph: GraphCounts::of(&planned.built.graph),
        strategies: &planned.strategies,
        best: planned.best,
        warnings: &planned.warnings,
        timing_ms: Timing { build: ms(planned.built.build_time), plan: Some(ms(planned.plan_time)) },
        reason,
        refinement: None,
    };
    let mut line = serde_json::to_string(&report).expect("reports serialise");
    line.push('\n');
    line
}

/// One query of `plan --queries` from its JSON text (`{"start": [x, y] or
/// [x, y, yaw], "goal": [x, y], "changes": [...]}`, `docs/cli.md`): the
/// start, the goal and the changes, or the field and what is wrong with it.
pub fn parse_query(
    text: &str,
    scene: &actgraph_scene::Scene,
) -> Result<(actgraph_geometry::Pose2, actgraph_geometry::Point, Vec<crate::Change>), (String, String)> {
    super::commands::prepared::parse_query(text, 1, scene).map(|q| (q.start, q.goal, q.changes))
}

/// The `graph --json` report of a built graph.
pub fn graph_report(session: &Session<'_>, built: &Built, method: Method) -> String {
    let mut report = GraphReport::new(
        &session.scene().name,
        method.name(),
        &built.graph,
        built.world.has_virtual_bounds(),
        Timing { build: ms(built.build_time), plan: None },
    );
    report.graph = report.graph.with_states(built.states.as_ref());
    report.wdag = built.states.as_ref();
    pretty(&report)
}

/// The potential field of a session's scene with its `field --json` report.
#[derive(Debug)]
pub struct FieldResult {
    /// The HRI setup it was computed on (grid, people, models).
    pub setup: HriSetup,
    /// The field.
    pub field: Field,
    /// The obstacle potential (clearance per cell).
    pub obstacles: ObstaclePotential,
    /// The `field --json` report.
    pub json: String,
}

/// Computes the potential field as `actgraph field` does; a scene without
/// people is bad input (`objects`), as on the command line.
pub fn field_report(session: &Session<'_>) -> Result<FieldResult, Error> {
    let setup = session.hri()?;
    let scene = session.scene();
    if setup.people.is_empty() {
        let m = "no object labelled 'person' (the field needs people)";
        return Err(SceneError::new(&scene.source, "objects", m).into());
    }
    let run = field::compute(scene, &setup);
    let json = pretty(&run.report);
    Ok(FieldResult { setup, field: run.field, obstacles: run.po, json })
}

/// The `approach --json` report of a run.
pub fn approach_report(report: &ApproachReport) -> String {
    pretty(report)
}
