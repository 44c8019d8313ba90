//! `actgraph field SCENE --action LABEL [--target ID]`: the field of one
//! action model (Section 4.6, issue 10) around its target person or group,
//! with the candidate execution positions the action graph would get, as
//! text, JSON and a PNG heat map of the expected reliability.

use super::field::{GridOut, r};
use crate::cli::context::{Input, load};
use crate::cli::exit::CliError;
use actgraph_builder::action_model::{group_members, model_field};
use actgraph_geometry::Pose2;
use actgraph_hri::action_field::{ActionCandidate, ActionField};
use actgraph_knowledge::{Action, ActionModel, Knowledge, ModelForm};
use actgraph_scene::WorldGeometry;
use actgraph_scene::scene_graph::{ObjectId, WorldModel};
use serde::Serialize;
use std::path::Path;
use std::time::Instant;

/// The label of the people an action model's field is drawn around by
/// default (Chapter 4's models are about people).
const PERSON: &str = "person";

/// One evaluated action-model field.
struct ModelFieldRun {
    action: String,
    model: String,
    target: String,
    people: Vec<(String, Pose2)>,
    field: ActionField,
    candidates: Vec<ActionCandidate>,
    robot: [f64; 3],
    robot_radius: f64,
    field_ms: f64,
}

#[derive(Serialize)]
struct CandidateOut {
    position: [f64; 2],
    yaw: f64,
    reliability: f64,
    potential: f64,
}

#[derive(Serialize)]
struct PersonOut {
    id: String,
    pose: [f64; 3],
}

#[derive(Serialize)]
struct Report {
    scene: String,
    action: String,
    target: String,
    people: Vec<PersonOut>,
    model: String,
    grid: GridOut,
    /// The best candidate (the field's minimum where the footprint fits).
    best: Option<CandidateOut>,
    candidates: Vec<CandidateOut>,
    timing_ms: f64,
}

fn bad(input: &Input<'_>, flag: &str, message: String) -> CliError {
    CliError::BadInput(format!("{}: {flag}: {message}", input.path.display()))
}

/// The knowledge's action record `label`, which must carry an action model.
fn model_action<'k>(
    input: &Input<'_>,
    knowledge: Option<&'k Knowledge>,
    label: &str,
) -> Result<&'k Action, CliError> {
    let Some(k) = knowledge else {
        return Err(bad(input, "--action", "the scene has no knowledge, so no action models".into()));
    };
    let with_model: Vec<&str> =
        k.actions.iter().filter(|a| a.action_model.is_some()).map(|a| a.label.as_str()).collect();
    let known = if with_model.is_empty() {
        format!("{} has no action with an action_model", k.file.display())
    } else {
        format!("actions with an action_model: {}", with_model.join(", "))
    };
    let Some(action) = k.actions.iter().find(|a| a.label == label) else {
        return Err(bad(input, "--action", format!("no action '{label}' in the knowledge ({known})")));
    };
    if action.action_model.is_none() {
        return Err(bad(input, "--action", format!("action '{label}' has no action_model ({known})")));
    }
    Ok(action)
}

/// The target: the named object, or else the one person the task's goal
/// relations name, or else the scene's only person.
fn target_of(input: &Input<'_>, model: &WorldModel, named: Option<&str>) -> Result<ObjectId, CliError> {
    if let Some(name) = named {
        return model
            .find(name)
            .ok_or_else(|| bad(input, "--target", format!("no object '{name}' in the scene")));
    }
    match model.with_label(PERSON) {
        [one] => Ok(*one),
        [] => Err(bad(input, "--target", format!("no object labelled '{PERSON}': name the target"))),
        many => {
            let names: Vec<&str> = many.iter().map(|&o| model.name(o)).collect();
            Err(bad(
                input,
                "--target",
                format!("{} people ({}): name the target", many.len(), names.join(", ")),
            ))
        }
    }
}

/// Evaluates the field of `action`'s model around `target` in the scene's
/// initial state.
fn compute(
    planner: &crate::Planner,
    input: &Input<'_>,
    action: &str,
    target: Option<&str>,
) -> Result<(String, ModelFieldRun), CliError> {
    let session = load(planner, input)?;
    let scene = session.scene();
    let record = model_action(input, session.knowledge(), action)?;
    let Some(model) = record.action_model.as_ref() else {
        return Err(bad(input, "--action", format!("action '{action}' has no action_model")));
    };
    let world_model = WorldModel::from_scene(scene, &planner.states.scene_graph)
        .map_err(|e| CliError::BadInput(e.to_string()))?;
    let target_id = target_of(input, &world_model, target.or_else(|| goal_person(scene, &world_model)))?;
    let state = world_model.initial_state();
    let members = group_members(&state, target_id, model);
    if members.is_empty() {
        return Err(bad(
            input,
            "--target",
            format!("'{}' has no pose in the scene", world_model.name(target_id)),
        ));
    }
    let poses: Vec<Pose2> = members.iter().map(|(_, p)| *p).collect();
    let names: Vec<String> = members.iter().map(|(o, _)| world_model.name(*o).to_string()).collect();
    let geometry = WorldGeometry::new(scene, &planner.geometry);
    let walls = !geometry.has_virtual_bounds();
    let settings = &planner.movement.action_models;
    let t0 = Instant::now();
    let Some(field) = model_field(model, &poses, (geometry.initial(), walls), &settings.field) else {
        return Err(bad(input, "--action", format!("action '{action}': its model could not be evaluated")));
    };
    let robot_radius = scene.robot.footprint.radius();
    let mut candidates = field.candidates(&settings.field, robot_radius);
    if settings.use_model == actgraph_builder::ModelUse::Best {
        candidates.truncate(1);
    }
    for c in &mut candidates {
        if let Some(exact) = model.group_reliability(&c.pose.position(), &poses) {
            c.reliability = exact;
        }
    }
    let field_ms = t0.elapsed().as_secs_f64() * 1e3;
    let people = names.into_iter().zip(poses).collect();
    Ok((
        scene.name.clone(),
        ModelFieldRun {
            action: action.to_string(),
            model: describe(model),
            target: world_model.name(target_id).to_string(),
            people,
            field,
            candidates,
            robot: [scene.robot.pose.x, scene.robot.pose.y, scene.robot.pose.yaw],
            robot_radius,
            field_ms,
        },
    ))
}

/// The one person the task's goal relations name, if exactly one.
fn goal_person<'s>(scene: &'s actgraph_scene::Scene, model: &WorldModel) -> Option<&'s str> {
    let mut named: Vec<&str> = scene
        .task
        .goal
        .relations
        .iter()
        .flat_map(|t| [t.subject.as_str(), t.object.as_str()])
        .filter(|n| model.find(n).is_some_and(|o| model.label(o) == PERSON))
        .collect();
    named.sort_unstable();
    named.dedup();
    (named.len() == 1).then(|| named[0])
}

/// The model as one line: its expression or registered name, and its range.
fn describe(model: &ActionModel) -> String {
    let form = match &model.form {
        ModelForm::Expression(e) => e.source().to_string(),
        ModelForm::Registered { model, .. } => format!("registered '{model}'"),
    };
    let [d0, d1] = model.range.d;
    format!("{form}, d {d0}..{d1} m")
}

fn candidate_out(c: &ActionCandidate) -> CandidateOut {
    CandidateOut {
        position: [r(c.pose.x, 4), r(c.pose.y, 4)],
        yaw: r(c.pose.yaw, 4),
        reliability: r(c.reliability, 4),
        potential: r(c.potential, 4),
    }
}

/// Runs `field --action`.
pub(crate) fn run(
    planner: &crate::Planner,
    input: &Input<'_>,
    (action, target): (&str, Option<&str>),
    json: bool,
    png: Option<&Path>,
) -> Result<i32, CliError> {
    let (scene, run) = compute(planner, input, action, target)?;
    let knowledge_model = run.model.clone();
    if let Some(file) = png {
        let svg = super::figures::model_field_svg(
            &scene,
            &run.action,
            &knowledge_model,
            &run.field,
            &run.people,
            &run.candidates,
            run.robot,
            run.robot_radius,
        );
        super::figures::write(file, &svg, true)?;
    }
    let g = &run.field.grid;
    let report = Report {
        scene: scene.clone(),
        action: run.action.clone(),
        target: run.target.clone(),
        people: run
            .people
            .iter()
            .map(|(id, p)| PersonOut { id: id.clone(), pose: [r(p.x, 4), r(p.y, 4), r(p.yaw, 4)] })
            .collect(),
        model: knowledge_model,
        grid: GridOut::of(g),
        best: run.candidates.first().map(candidate_out),
        candidates: run.candidates.iter().map(candidate_out).collect(),
        timing_ms: r(run.field_ms, 3),
    };
    if json {
        crate::cli::output::emit_json(&report);
    } else {
        use std::fmt::Write as _;
        let mut o = String::new();
        let ids: Vec<&str> = report.people.iter().map(|p| p.id.as_str()).collect();
        let _ = writeln!(
            o,
            "scene {}: action {} around {} ({}); model {}; grid {} x {} cells at {} m",
            report.scene,
            report.action,
            report.target,
            ids.join(", "),
            report.model,
            g.width,
            g.height,
            g.resolution
        );
        if report.candidates.is_empty() {
            let _ = writeln!(
                o,
                "no candidate position: no cell where the footprint fits has a reliability above the threshold"
            );
        }
        for (i, c) in report.candidates.iter().enumerate() {
            let _ = writeln!(
                o,
                "  candidate {}: ({:.3}, {:.3}) facing {:.1} deg, reliability {:.3}, potential {:.3}",
                i + 1,
                c.position[0],
                c.position[1],
                c.yaw.to_degrees(),
                c.reliability,
                c.potential
            );
        }
        let _ = writeln!(o, "timing: field {:.3} ms", report.timing_ms);
        crate::cli::output::emit(&o);
    }
    Ok(0)
}
