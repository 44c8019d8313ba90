//! Refining one action step of a plan: the position from
//! [`refine_position`], then whether it still joins the plan's movement,
//! and the plan's cost with it.
//!
//! The movement into the step starts at `arrive` (in the layer of the
//! step), the movement out of it ends at `leave` (in the layer after the
//! action, which may differ). A refined position `p'` joins the plan when
//! each leg is a swept-footprint-free straight link: `arrive -> p'` (or
//! `arrive -> candidate -> p'`, through the execution node the plan used),
//! and `p' -> leave` (or `p' -> candidate -> leave`), each in its own
//! layer's obstacles. The plan's cost after is its cost before minus the
//! old legs plus the new ones.

use super::{Kept, RefineError, RefineProblem, RefineSettings, refine_position};
use actgraph_geometry::{Footprint, ObstacleSet, Point};
use serde::Serialize;

/// One end of a movement leg beside an action step.
#[derive(Debug, Clone, Copy)]
pub struct Leg<'a> {
    /// The other end of the leg (where the movement into the step starts,
    /// or where the movement out of it ends).
    pub point: Point,
    /// The obstacles of the layer the leg is in.
    pub obstacles: &'a ObstacleSet,
}

/// One action step of a plan to refine.
#[derive(Debug, Clone, Copy)]
pub struct StepInput<'a> {
    /// The position and its target.
    pub problem: RefineProblem<'a>,
    /// The movement into the step; None when the plan starts at the position.
    pub arrive: Option<Leg<'a>>,
    /// The movement out of the step; None when the plan ends with it.
    pub leave: Option<Leg<'a>>,
    /// The plan's cost with the position as it is.
    pub cost: f64,
}

/// A position of a step, before or after.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PositionReport {
    /// Where the action is executed.
    pub position: [f64; 2],
    /// The plan's cost with the step here.
    pub cost: f64,
    /// The action model's reliability here (null without a model).
    pub reliability: Option<f64>,
    /// Distance to the nearest obstacle.
    pub clearance: f64,
    /// Distance to the target's centre.
    pub distance: f64,
    /// Angle off the target's facing, degrees (targets with a facing only).
    pub facing_angle_deg: Option<f64>,
}

/// What refining one step did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepRefinement {
    /// The step as planned.
    pub before: PositionReport,
    /// The step after refinement (equal to `before` when kept).
    pub after: PositionReport,
    /// None when refined, or why the position was kept.
    pub kept: Option<Kept>,
    /// Whether the field-of-view constraint held.
    pub field_of_view: bool,
    /// How many SCP iterates were accepted.
    pub iterations: usize,
    /// Whether the movement out of the refined position is a straight link
    /// to the leg's end (false: it goes back through the planned position,
    /// or the step was kept).
    #[serde(skip)]
    pub leave_straight: bool,
}

impl StepRefinement {
    /// The step kept as planned, for `reason`, without running the program.
    pub fn kept_as_planned(input: &StepInput<'_>, reason: Kept) -> Self {
        let p = &input.problem;
        let report = PositionReport {
            position: xy(&p.candidate),
            cost: round6(input.cost),
            reliability: p
                .model
                .map(|m| round6(m.reliability_at(p.candidate, heading(&p.candidate, &p.target)))),
            clearance: round6(p.obstacles.clearance(&p.candidate, 10.0)),
            distance: round6((p.candidate - p.target).norm()),
            facing_angle_deg: p.facing.map(|f| round6(super::facing_angle(&p.target, f, &p.candidate))),
        };
        Self {
            before: report.clone(),
            after: report,
            kept: Some(reason),
            field_of_view: false,
            iterations: 0,
            leave_straight: false,
        }
    }
}

fn heading(p: &Point, t: &Point) -> f64 {
    super::heading_to(p, t)
}

fn round6(v: f64) -> f64 {
    (v * 1e6).round() / 1e6
}

fn xy(p: &Point) -> [f64; 2] {
    [round6(p.x), round6(p.y)]
}

/// The length of a leg between `end` and `p`, and whether it is
/// straight: straight, or through `via` (the position the plan used, whose
/// link to `end` is known free); None when neither is free.
fn leg_length(set: &ObstacleSet, fp: &Footprint, end: &Point, via: &Point, p: &Point) -> Option<(f64, bool)> {
    if set.sweep_free(end, p, fp) {
        Some(((end - p).norm(), true))
    } else if set.sweep_free(via, p, fp) {
        Some(((end - via).norm() + (via - p).norm(), false))
    } else {
        None
    }
}

/// Refines one step (see the module docs). `Err` only when Clarabel
/// refuses the program's set-up.
pub fn refine_step(input: &StepInput<'_>, settings: &RefineSettings) -> Result<StepRefinement, RefineError> {
    let p = &input.problem;
    let r = refine_position(p, settings)?;
    let mut out = StepRefinement::kept_as_planned(input, Kept::NoImprovement);
    out.field_of_view = r.field_of_view;
    if let Some(k) = r.kept {
        out.kept = Some(k);
        return Ok(out);
    }
    let (c, q, fp) = (p.candidate, r.position, p.footprint);
    // the legs as planned and with the refined position
    let mut old = 0.0;
    let mut new = 0.0;
    let mut joins = true;
    match input.arrive {
        Some(a) => {
            old += (a.point - c).norm();
            match leg_length(a.obstacles, fp, &a.point, &c, &q) {
                Some((l, _)) => new += l,
                None => joins = false,
            }
        }
        // the plan starts at the position: the robot moves there first
        None if p.obstacles.sweep_free(&c, &q, fp) => new += (c - q).norm(),
        None => joins = false,
    }
    let mut straight = false;
    if let Some(l) = input.leave {
        old += (l.point - c).norm();
        match leg_length(l.obstacles, fp, &l.point, &c, &q) {
            Some((len, s)) => {
                new += len;
                straight = s;
            }
            None => joins = false,
        }
    }
    if !joins {
        out.kept = Some(Kept::Unreachable);
        return Ok(out);
    }
    out.after = PositionReport {
        position: xy(&q),
        cost: round6(input.cost - old + new),
        reliability: r.reliability.map(|[_, b]| round6(b)),
        clearance: round6(r.clearance[1]),
        distance: round6(r.distance[1]),
        facing_angle_deg: r.facing_angle_deg.map(|[_, b]| round6(b)),
    };
    out.kept = None;
    out.iterations = r.iterations;
    out.leave_straight = straight;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::super::tests::{person, room};
    use super::*;
    use actgraph_geometry::{Obstacle, ObstacleKind, PlacedShape};

    fn input<'a>(set: &'a ObstacleSet, fp: &'a Footprint, leave: Option<Leg<'a>>) -> StepInput<'a> {
        StepInput {
            problem: RefineProblem {
                candidate: Point::new(2.0, 2.5),
                target: Point::new(2.0, 2.0),
                facing: Some(0.0),
                appropriate_distance: 0.5,
                obstacles: set,
                footprint: fp,
                model: None,
            },
            arrive: Some(Leg { point: Point::new(2.0, 3.5), obstacles: set }),
            leave,
            cost: 5.0,
        }
    }

    #[test]
    fn the_cost_after_replaces_the_two_legs() {
        let set = room(vec![person()]);
        let fp = Footprint::circle(0.22).unwrap();
        let leave = Leg { point: Point::new(3.5, 3.5), obstacles: &set };
        let s = refine_step(&input(&set, &fp, Some(leave)), &RefineSettings::default()).unwrap();
        assert_eq!(s.kept, None, "{s:?}");
        assert_eq!(s.before.position, [2.0, 2.5]);
        assert_eq!(s.before.cost, 5.0);
        assert_eq!(s.before.reliability, None);
        let q = Point::new(s.after.position[0], s.after.position[1]);
        let c = Point::new(2.0, 2.5);
        let old = (Point::new(2.0, 3.5) - c).norm() + (Point::new(3.5, 3.5) - c).norm();
        let new = (Point::new(2.0, 3.5) - q).norm() + (Point::new(3.5, 3.5) - q).norm();
        assert!((s.after.cost - (5.0 - old + new)).abs() < 1e-5, "{s:?}");
        assert!(s.after.facing_angle_deg.unwrap() <= 60.0 + 1e-6);
    }

    #[test]
    fn a_position_the_next_layer_blocks_is_kept_as_unreachable() {
        let set = room(vec![person()]);
        let fp = Footprint::circle(0.22).unwrap();
        // where the refinement goes (towards the front of the person) the
        // layer after the action has a new object; the candidate stays free
        let free = refine_position(&input(&set, &fp, None).problem, &RefineSettings::default()).unwrap();
        assert_eq!(free.kept, None);
        let bin = Obstacle::new(
            "bin",
            ObstacleKind::Object,
            // 0.3 m beyond the refined position, away from the person
            PlacedShape::Circle {
                center: free.position + (free.position - Point::new(2.0, 2.0)).normalize() * 0.3,
                radius: 0.15,
            },
        );
        let next = room(vec![bin]);
        assert!(next.pose_free(&actgraph_geometry::Pose2::new(2.0, 2.5, 0.0), &fp));
        let leave = Leg { point: Point::new(2.0, 3.5), obstacles: &next };
        let s = refine_step(&input(&set, &fp, Some(leave)), &RefineSettings::default()).unwrap();
        assert_eq!(s.kept, Some(Kept::Unreachable), "{s:?}");
        assert_eq!(s.after, s.before);
    }
}
