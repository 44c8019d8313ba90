//! The approaching-people loop in simulation (Figs. 4.9-4.11): perception
//! at 5 Hz (observations drawn from the image model with seedable noise,
//! the held reliability of eq. 4.2), the field and a path replanned at
//! 10 Hz, the robot following a sub-goal a fixed distance ahead on the
//! path, and the stop rule: the destination reached and every person's
//! held reliability close to what the image model promises there.
//!
//! Not in the dissertation (`docs/hri.md`, "Seeing everyone at once"): the
//! destination is the field's minimum among the cells from which every
//! person fits into the camera's view together (their bearings span at most
//! the field of view less `approach.view_margin`, nobody beyond
//! `camera.max_range`), the destination stays while the robot cannot see
//! everyone and otherwise moves only when the minimum is lower than the
//! current destination's value by `destination_move_cost` per metre
//! between the two, and the robot
//! faces the bisector of the people's bearings whenever they
//! fit.

use crate::HriSetup;
use crate::field::{FieldPerson, distance_and_angle, evaluate_into};
use crate::person::HeldReliability;
use crate::plan::{GridPlanner, point_along};
use crate::rng::Rng;
use crate::view::{ViewMap, enclosing_arc};
use actgraph_geometry::pose::normalize_angle;
use actgraph_geometry::{Footprint, Point};
use serde::Serialize;
use std::collections::BTreeMap;
use std::time::Instant;

/// Where the run ended.
#[derive(Debug, Clone, Serialize)]
pub struct FinalState {
    /// Robot position.
    pub position: [f64; 2],
    /// Robot yaw.
    pub yaw: f64,
    /// Held reliability per person at the end.
    pub held_reliability: BTreeMap<String, f64>,
    /// The field's destination at the end.
    pub destination: [f64; 2],
    /// The width (degrees) of the smallest arc holding every person's
    /// bearing from the final position (0 with one person).
    pub view_spread_deg: f64,
}

/// One person at the end of the run.
#[derive(Debug, Clone, Serialize)]
pub struct FinalPerson {
    /// Object id.
    pub id: String,
    /// Distance from the robot (m).
    pub distance: f64,
    /// Angle between the person's facing and the robot (degrees).
    pub angle_deg: f64,
    /// Expected image reliability `r^I` at the robot's position.
    pub image_reliability: f64,
    /// Expected voice reliability `r^v` there.
    pub voice_reliability: f64,
    /// Bearing of the person from the robot's heading (degrees, left positive).
    pub bearing_deg: f64,
    /// Whether the person is inside the camera's view (angle and range).
    pub in_view: bool,
}

/// How the camera's view shaped the destination.
#[derive(Debug, Clone, Serialize)]
pub struct ViewReport {
    /// The camera's horizontal field of view (degrees).
    pub fov_deg: f64,
    /// The widest spread of the people's bearings a destination may have
    /// (degrees): the field of view less `approach.view_margin`.
    pub max_spread_deg: f64,
    /// Whether some free cell has everyone within that spread and the
    /// camera's range; when none has, the destination is the plain free
    /// minimum of the field (and the people cannot all be seen at once).
    pub fits_somewhere: bool,
}

/// Held reliability over time (Fig. 4.17 c).
#[derive(Debug, Clone, Serialize, Default)]
pub struct ReliabilityLog {
    /// Times (s), one per perception step.
    pub t: Vec<f64>,
    /// Held reliability per person id, one per time.
    pub held: BTreeMap<String, Vec<f64>>,
}

/// Timing of a run (ms).
#[derive(Debug, Clone, Serialize)]
pub struct ApproachTiming {
    /// The whole simulation.
    pub total: f64,
    /// The obstacle potential (once).
    pub obstacles: f64,
    /// Mean field evaluation.
    pub field_mean: f64,
    /// Mean path plan.
    pub plan_mean: f64,
}

/// The `approach --json` report (contract fields first).
#[derive(Debug, Clone, Serialize)]
pub struct ApproachReport {
    /// Scene name.
    pub scene: String,
    /// Whether the stop rule held before the time limit.
    pub reached: bool,
    /// Whether every step of the trajectory is free for the footprint (exact check).
    pub collision_free: bool,
    /// Simulated time (s).
    pub duration_s: f64,
    /// `[t, x, y, yaw]` rows, one per control step.
    pub trajectory: Vec<[f64; 4]>,
    /// Where it ended.
    #[serde(rename = "final")]
    pub final_state: FinalState,
    /// Task weight and its source.
    pub w_s: f64,
    /// Where `w_s` came from.
    pub w_s_source: String,
    /// The noise seed.
    pub seed: u64,
    /// People at the end.
    pub people: Vec<FinalPerson>,
    /// Held reliability over time.
    pub reliability: ReliabilityLog,
    /// Field + path replans done.
    pub replans: usize,
    /// Path length travelled (m).
    pub path_length: f64,
    /// Why it stopped.
    pub stop_reason: String,
    /// Why the destination was not reached with converged reliabilities
    /// (only when `reached` is false).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// The camera's view and the destination.
    pub view: ViewReport,
    /// Wall-clock timing.
    pub timing_ms: ApproachTiming,
}

fn round(v: f64, digits: i32) -> f64 {
    let s = 10f64.powi(digits);
    (v * s).round() / s
}

/// Runs the loop on a scene's setup. `seed` overrides the knowledge's.
pub fn run_approach(
    name: &str,
    setup: &HriSetup,
    start: actgraph_geometry::Pose2,
    footprint: &Footprint,
    seed: Option<u64>,
) -> ApproachReport {
    let clock = Instant::now();
    let a = setup.knowledge.approach;
    let cam = setup.knowledge.camera;
    let seed = seed.unwrap_or(a.seed);
    let mut rng = Rng::new(seed);
    let t0 = Instant::now();
    let po = setup.obstacle_potential();
    let obstacles_ms = t0.elapsed().as_secs_f64() * 1e3;
    let kernel = setup.kernel();
    let radius = setup.footprint_radius + a.clearance_margin;
    let mut planner = GridPlanner::new(setup.grid, po.clearance(), radius);
    let decay = setup.knowledge.reliability.decay_rate;
    let mut held: Vec<HeldReliability> =
        setup.people.iter().map(|p| HeldReliability::new(p.held, 0.0, decay)).collect();
    let mut seen = vec![false; setup.people.len()];
    let per_step = |hz: f64| ((1.0 / (hz * a.dt)).round() as usize).max(1);
    let (perceive_every, plan_every) = (per_step(a.perception_hz), per_step(a.planning_hz));
    let steps = (a.max_duration / a.dt).ceil() as usize;
    // Where everyone fits into the view (the people do not move: once per run).
    let positions: Vec<Point> = setup.people.iter().map(|p| p.position).collect();
    let max_spread = cam.fov() - a.view_margin;
    let view = ViewMap::compute(&setup.grid, &positions);
    let in_view = view.clearance_in_view(po.clearance(), max_spread, cam.max_range);
    let fits_somewhere = in_view.iter().any(|&c| f64::from(c) >= radius);
    let (mut pos, mut yaw) = (start.position(), start.yaw);
    let mut trajectory = Vec::with_capacity(steps + 1);
    let mut log = ReliabilityLog::default();
    for p in &setup.people {
        log.held.insert(p.id.clone(), Vec::new());
    }
    let mut buf = Vec::new();
    let mut path: Option<Vec<Point>> = None;
    let mut dest = pos;
    let mut dest_cell: Option<usize> = None;
    let (mut replans, mut field_s, mut plan_s) = (0usize, 0.0, 0.0);
    let mut reached = false;
    let mut stop_reason = format!("time limit {} s", a.max_duration);
    let mut travelled = 0.0;
    let mut t = 0.0;
    for step in 0..=steps {
        t = step as f64 * a.dt;
        if step % perceive_every == 0 {
            for (i, p) in setup.people.iter().enumerate() {
                let v = p.position - pos;
                let d = v.norm();
                let bearing = normalize_angle(v.y.atan2(v.x) - yaw);
                if bearing.abs() <= cam.half_fov() && d <= cam.max_range {
                    let (_, phi) = distance_and_angle(p, &pos);
                    let r = (setup.image.evaluate(d, phi) + a.noise_std * rng.normal()).clamp(0.0, 1.0);
                    if r >= a.detection_threshold {
                        held[i].observe(t, r);
                        seen[i] = true;
                    }
                }
            }
            log.t.push(round(t, 3));
            for (p, h) in setup.people.iter().zip(&held) {
                log.held.get_mut(&p.id).expect("inserted").push(round(h.at(t), 4));
            }
        }
        if step % plan_every == 0 {
            let people: Vec<FieldPerson> = setup
                .people
                .iter()
                .zip(&held)
                .map(|(p, h)| FieldPerson { held: h.at(t), ..p.clone() })
                .collect();
            let tf = Instant::now();
            let field = evaluate_into(&po, &kernel, &people, setup.w_s, std::mem::take(&mut buf));
            field_s += tf.elapsed().as_secs_f64();
            let mask = if fits_somewhere { &in_view[..] } else { po.clearance() };
            // The destination stays (it had a path) while the robot cannot
            // see everyone from where it is: the held values of the people
            // out of view only decay, which is no news about where to
            // stand, and following them made the goal swing from one side
            // of a group to the other. With everyone in view it moves only
            // when the minimum is clearly lower than at the current
            // destination by `destination_move_cost` per metre between
            // the two, else two
            // almost equal minima (a symmetric table, the two ends of a
            // row of people) take turns.
            let sees_all = enclosing_arc(&pos, &positions).is_none_or(|arc| arc.width <= cam.fov());
            let k = field.min_where(mask, radius).map(|k| match dest_cell {
                Some(d) if path.is_some() && f64::from(mask[d]) >= radius => {
                    let moved = (setup.grid.center_of(k) - setup.grid.center_of(d)).norm();
                    let margin = a.destination_move_cost * moved;
                    if !sees_all || f64::from(field.values[d]) <= f64::from(field.values[k]) + margin {
                        d
                    } else {
                        k
                    }
                }
                _ => k,
            });
            if let Some(k) = k {
                dest = setup.grid.center_of(k);
                dest_cell = Some(k);
            }
            buf = field.values;
            let tp = Instant::now();
            path = planner.path(&pos, &dest);
            plan_s += tp.elapsed().as_secs_f64();
            replans += 1;
            let converged = setup.people.iter().zip(&held).zip(&seen).all(|((p, h), &s)| {
                let (d, phi) = distance_and_angle(p, &pos);
                s && h.at(t) >= a.stop_fraction * setup.image.evaluate(d, phi)
            });
            if (pos - dest).norm() <= a.goal_tolerance && converged {
                reached = true;
                stop_reason = "destination reached with converged reliability".into();
                trajectory.push([round(t, 3), pos.x, pos.y, yaw]);
                break;
            }
        }
        trajectory.push([round(t, 3), pos.x, pos.y, yaw]);
        if step == steps {
            break;
        }
        // Follow the sub-goal.
        if let Some(p) = &path {
            let sub = point_along(p, a.lookahead);
            let to = sub - pos;
            let len = to.norm().min(a.max_speed * a.dt);
            if len > 1e-9 {
                let mut next = pos + to * (len / to.norm());
                if !planner.segment_free(&pos, &next) {
                    next = point_along(p, len);
                }
                travelled += (next - pos).norm();
                pos = next;
            }
        }
        // Face the people (the head camera turns with the base here): the
        // bisector of their bearings when everyone fits in the field of view
        // from here, else the person whose held reliability lags most behind
        // the model.
        let target = enclosing_arc(&pos, &positions).map(|arc| {
            if arc.width <= cam.fov() {
                arc.bisector
            } else {
                let lag = |i: usize| {
                    let (d, phi) = distance_and_angle(&setup.people[i], &pos);
                    held[i].at(t) / setup.image.evaluate(d, phi).max(1e-6)
                };
                let i = (0..setup.people.len()).min_by(|&x, &y| lag(x).total_cmp(&lag(y))).expect("people");
                let q = setup.people[i].position - pos;
                q.y.atan2(q.x)
            }
        });
        if let Some(target) = target {
            let turn = normalize_angle(target - yaw).clamp(-a.max_turn_rate * a.dt, a.max_turn_rate * a.dt);
            yaw = normalize_angle(yaw + turn);
        }
    }
    let collision_free = trajectory_collision_free(setup, &trajectory, footprint);
    let people = setup
        .people
        .iter()
        .map(|p| {
            let (d, phi) = distance_and_angle(p, &pos);
            let v = p.position - pos;
            let bearing = normalize_angle(v.y.atan2(v.x) - yaw);
            FinalPerson {
                id: p.id.clone(),
                distance: round(d, 4),
                angle_deg: round(phi.to_degrees(), 2),
                image_reliability: round(setup.image.evaluate(d, phi), 4),
                voice_reliability: round(setup.voice.evaluate(d, phi), 4),
                bearing_deg: round(bearing.to_degrees(), 2),
                in_view: bearing.abs() <= cam.half_fov() && d <= cam.max_range,
            }
        })
        .collect();
    let final_state = FinalState {
        position: [round(pos.x, 4), round(pos.y, 4)],
        yaw: round(yaw, 4),
        held_reliability: setup
            .people
            .iter()
            .zip(&held)
            .map(|(p, h)| (p.id.clone(), round(h.at(t), 4)))
            .collect(),
        destination: [round(dest.x, 4), round(dest.y, 4)],
        view_spread_deg: round(enclosing_arc(&pos, &positions).map_or(0.0, |a| a.width.to_degrees()), 2),
    };
    let reason = (!reached).then(|| {
        not_reached_reason(&NotReached {
            setup,
            pos,
            dest,
            path_found: path.is_some(),
            t,
            held: &held,
            seen: &seen,
            fits_somewhere,
            max_spread,
        })
    });
    for row in &mut trajectory {
        for v in &mut row[1..] {
            *v = round(*v, 4);
        }
    }
    let n = replans.max(1) as f64;
    ApproachReport {
        scene: name.to_string(),
        reached,
        collision_free,
        duration_s: round(t, 3),
        trajectory,
        final_state,
        w_s: setup.w_s,
        w_s_source: setup.w_s_source.clone(),
        seed,
        people,
        reliability: log,
        replans,
        path_length: round(travelled, 4),
        stop_reason,
        reason,
        view: ViewReport {
            fov_deg: round(cam.fov().to_degrees(), 2),
            max_spread_deg: round(max_spread.to_degrees(), 2),
            fits_somewhere,
        },
        timing_ms: ApproachTiming {
            total: round(clock.elapsed().as_secs_f64() * 1e3, 3),
            obstacles: round(obstacles_ms, 3),
            field_mean: round(field_s * 1e3 / n, 4),
            plan_mean: round(plan_s * 1e3 / n, 4),
        },
    }
}

/// The state at the end of a run that did not reach.
struct NotReached<'a> {
    setup: &'a HriSetup,
    pos: Point,
    dest: Point,
    path_found: bool,
    t: f64,
    held: &'a [HeldReliability],
    seen: &'a [bool],
    fits_somewhere: bool,
    max_spread: f64,
}

/// Why a run that stopped at the time limit did not reach: every part of
/// the stop rule that fails, and whether the view constraint could hold.
fn not_reached_reason(s: &NotReached<'_>) -> String {
    let a = s.setup.knowledge.approach;
    let mut parts = Vec::new();
    if !s.fits_somewhere {
        parts.push(format!(
            "no free cell has all {} people within {:.1} deg and {} m of the camera, so they cannot be seen \
             at once",
            s.setup.people.len(),
            s.max_spread.to_degrees(),
            s.setup.knowledge.camera.max_range
        ));
    }
    let off = (s.pos - s.dest).norm();
    if !s.path_found {
        parts.push(format!("no free path to the destination ({:.2}, {:.2})", s.dest.x, s.dest.y));
    }
    if off > a.goal_tolerance {
        parts.push(format!(
            "the robot is {off:.2} m from the destination ({:.2}, {:.2}), more than the goal tolerance {} m",
            s.dest.x, s.dest.y, a.goal_tolerance
        ));
    }
    for ((p, h), &seen) in s.setup.people.iter().zip(s.held).zip(s.seen) {
        let (d, phi) = distance_and_angle(p, &s.pos);
        let want = a.stop_fraction * s.setup.image.evaluate(d, phi);
        if !seen {
            parts.push(format!("{} was never seen", p.id));
        } else if h.at(s.t) < want {
            parts.push(format!(
                "{}'s held reliability {:.3} is below {} x the expected {:.3}",
                p.id,
                h.at(s.t),
                a.stop_fraction,
                want / a.stop_fraction
            ));
        }
    }
    if parts.is_empty() {
        parts.push("the stop rule did not hold at any replan before the time limit".into());
    }
    format!("time limit {} s: {}", a.max_duration, parts.join("; "))
}

/// The exact check: the footprint at every trajectory point and swept
/// between consecutive points is free of every obstacle.
pub fn trajectory_collision_free(setup: &HriSetup, trajectory: &[[f64; 4]], footprint: &Footprint) -> bool {
    let p = |r: &[f64; 4]| Point::new(r[1], r[2]);
    trajectory.first().is_none_or(|r| setup.obstacles.footprint_collision(&p(r), footprint).is_none())
        && trajectory.windows(2).all(|w| {
            let (a, b) = (p(&w[0]), p(&w[1]));
            (a - b).norm() < 1e-12 || setup.obstacles.sweep_free(&a, &b, footprint)
        })
}
