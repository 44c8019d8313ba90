//! Refining a planned strategy's execution positions (`plan --refine`):
//! each action step's position goes through the Clarabel program of
//! [`actgraph_builder::refine`], in the order of the plan, and replaces the
//! planned one only when it still joins the plan's movement. Each step
//! reports its position, the plan's cost and the model's reliability before
//! and after (`docs/formats.md`, "The refinement section").

use crate::Planned;
use actgraph_builder::refine::{
    Kept, Leg, RefineError, RefineProblem, RefineSettings, ReliabilityAt, StepInput, StepRefinement,
    refine_step,
};
use actgraph_geometry::{PlacedShape, Point};
use actgraph_knowledge::{Action, Knowledge};
use actgraph_planner::{StepKind, Strategy};
use actgraph_scene::{Object, Scene};
use serde::Serialize;

/// Where a step's reliability model comes from: given the step's action
/// record, its target object and the target's shape in the step's layer,
/// the model (`r(position, heading)`), or None for an action without one.
/// [`no_models`] is the hook that gives none.
pub type ModelFor<'m> = dyn Fn(&Action, &Object, &PlacedShape) -> Option<Box<dyn ReliabilityAt + 'm>> + 'm;

/// The hook for plans whose actions have no reliability model.
pub fn no_models<'m>(_: &Action, _: &Object, _: &PlacedShape) -> Option<Box<dyn ReliabilityAt + 'm>> {
    None
}

/// The hook for plans whose actions carry an action model (`docs/hri.md`,
/// "Action models in the action graph"): the step's model over its target
/// and, with the model's `group_radius`, every person of the target's label
/// within that radius in `scene` (the mean, as in the graph's edge cost).
/// The heading does not enter: the models are functions of `d` and `theta`
/// seen from the person.
pub fn knowledge_models<'s>(
    scene: &'s Scene,
) -> impl Fn(&Action, &Object, &PlacedShape) -> Option<Box<dyn ReliabilityAt + 's>> + 's {
    move |action, object, shape| {
        let model = action.action_model.clone().filter(|m| m.is_resolved())?;
        let centre = shape.center();
        let mut people = vec![actgraph_geometry::Pose2::new(centre.x, centre.y, object.pose.yaw)];
        if model.group_radius > 0.0 {
            for o in &scene.objects {
                if o.id != object.id
                    && o.label == object.label
                    && (o.pose.position() - object.pose.position()).norm() <= model.group_radius
                {
                    people.push(o.pose);
                }
            }
        }
        let r = move |p: Point, _heading: f64| model.group_reliability(&p, &people).unwrap_or(0.0);
        Some(Box::new(r) as Box<dyn ReliabilityAt>)
    }
}

/// One refined action step.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RefinedStep {
    /// Index of the step in the strategy's `steps` (from 0).
    pub step: usize,
    /// The action label.
    pub action: String,
    /// The target object.
    pub target: String,
    /// The layer the action is executed in.
    pub layer: u32,
    /// Before, after, and whether (and why not) it was refined.
    #[serde(flatten)]
    pub refinement: StepRefinement,
}

/// The refinement of one strategy.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanRefinement {
    /// The strategy's id.
    pub strategy: usize,
    /// The strategy's cost before and after (every refined position in place).
    pub cost: [f64; 2],
    /// Every action step with a target, in the plan's order.
    pub steps: Vec<RefinedStep>,
}

/// Whether two plan positions are the same (within 1 µm).
pub(crate) fn same(a: &[f64; 2], b: &[f64; 2]) -> bool {
    (a[0] - b[0]).abs() < 1e-6 && (a[1] - b[1]).abs() < 1e-6
}

fn pt(p: &[f64; 2]) -> Point {
    Point::new(p[0], p[1])
}

/// Refines the action steps of `strategy` (see the module docs); `model_for`
/// gives each step's reliability model. `Err` only when Clarabel refuses a
/// program's set-up.
pub fn refine_strategy(
    planned: &Planned,
    scene: &Scene,
    knowledge: &Knowledge,
    strategy: &Strategy,
    settings: &RefineSettings,
    model_for: &ModelFor<'_>,
) -> Result<PlanRefinement, RefineError> {
    let before = strategy.cost.unwrap_or(0.0);
    let mut cost = before;
    let steps = &strategy.steps;
    let sets = &planned.built.obstacles;
    let fp = &scene.robot.footprint;
    let mut out = Vec::new();
    // where the movement into the next step starts, when a refined step moved it
    let mut moved: Option<([f64; 2], Point)> = None;
    for (i, st) in steps.iter().enumerate() {
        let (StepKind::Action, Some(at), Some(target)) = (st.kind, st.at, st.target.as_deref()) else {
            continue;
        };
        let (Some(object), Some(record)) = (scene.object(target), knowledge.action(&st.action)) else {
            continue;
        };
        let set = &sets[st.layer as usize];
        // the target as it is in the step's layer (an object may have been moved)
        let shape = set
            .obstacles()
            .find(|o| o.name == target)
            .map_or_else(|| object.shape.placed(&object.pose), |o| o.shape.clone());
        let centre = shape.center();
        let c = pt(&at);
        let u = c - centre;
        let appropriate_distance = if u.norm() > 1e-9 {
            shape.ray_to_offset(&(u / u.norm()), record.appropriate_distance)
        } else {
            record.appropriate_distance
        };
        let model = model_for(record, object, &shape);
        let problem = RefineProblem {
            candidate: c,
            target: centre,
            facing: object.label.eq_ignore_ascii_case("person").then_some(object.pose.yaw),
            appropriate_distance,
            obstacles: set,
            footprint: fp,
            model: model.as_deref(),
        };
        let prev = i.checked_sub(1).map(|k| &steps[k]);
        let next = steps.get(i + 1);
        let shared = prev.is_some_and(|s| s.kind == StepKind::Action)
            || next.is_some_and(|s| s.kind == StepKind::Action);
        let arrive =
            prev.and_then(|s| s.from.zip(s.to)).filter(|(_, to)| same(to, &at)).map(|(from, _)| Leg {
                point: match moved {
                    Some((orig, new)) if same(&orig, &from) => new,
                    _ => pt(&from),
                },
                obstacles: &sets[prev.map_or(0, |s| s.layer) as usize],
            });
        let leave = next
            .and_then(|s| s.from.zip(s.to))
            .filter(|(from, _)| same(from, &at))
            .map(|(_, to)| Leg { point: pt(&to), obstacles: &sets[next.map_or(0, |s| s.layer) as usize] });
        let input = StepInput { problem, arrive, leave, cost };
        let r = if shared {
            StepRefinement::kept_as_planned(&input, Kept::SharedPosition)
        } else {
            refine_step(&input, settings)?
        };
        moved = None;
        if r.kept.is_none() {
            cost = r.after.cost;
            if r.leave_straight {
                moved = Some((at, pt(&r.after.position)));
            }
        }
        out.push(RefinedStep {
            step: i,
            action: st.action.clone(),
            target: target.to_string(),
            layer: st.layer,
            refinement: r,
        });
    }
    Ok(PlanRefinement { strategy: strategy.id, cost: [before, cost], steps: out })
}
