//! Action-position refinement (the design card's Clarabel step): a convex
//! program that moves a candidate execution position to a better one near
//! it — towards the ideal spot at the appropriate distance in front of the
//! target, away from obstacles — under distance, clearance and
//! field-of-view constraints.
//!
//! Variables `(x, y, s)`: the position and a clearance gain `s`.
//! Minimise `|p - p*|^2 - w s` subject to
//! * clearance: for each obstacle near the candidate, the half-plane
//!   tangent to it at its nearest point, pushed out by the footprint
//!   radius + margin + `s` (a convex inner approximation of the free space
//!   around the candidate; the room walls are exact half-planes);
//! * distance: `|p - t| <= d^a + tol` (a second-order cone) and
//!   `u0 . (p - t) >= d^a - tol` (`u0` the candidate's direction from the
//!   target; a supporting half-plane of `|p - t| >= d^a - tol`);
//! * field of view, for a target with a facing (a person): `p - t` within
//!   `field_of_view` of the facing direction (two half-planes); dropped
//!   when the candidate's neighbourhood cannot satisfy it;
//! * a trust box of `step` around the candidate, where the linearisation holds.
//!
//! `p*` is the point at `d^a` in front of the person, or on the candidate's
//! own ray for targets without a facing. The result is checked with the
//! exact geometry ([`ObstacleSet::pose_free`]); a refined position that
//! fails the check is not used.

use actgraph_geometry::{Footprint, ObstacleSet, Point, Pose2, Vector};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

/// Settings of the refinement.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RefineSettings {
    /// The distance to the target may differ from `d^a` by this much, metres.
    pub distance_tolerance: f64,
    /// Clearance kept beyond the footprint radius, metres.
    pub margin: f64,
    /// Half-angle of the field of view in front of a person, degrees.
    pub field_of_view_deg: f64,
    /// Weight of the clearance gain against the squared distance to `p*`.
    pub clearance_weight: f64,
    /// Largest clearance gain that is rewarded, metres.
    pub max_clearance_gain: f64,
    /// Half-size of the trust box around the candidate, metres.
    pub step: f64,
    /// Obstacles closer than this to the candidate are linearised, metres.
    pub obstacle_radius: f64,
}

impl Default for RefineSettings {
    fn default() -> Self {
        Self {
            distance_tolerance: 0.15,
            margin: 0.02,
            field_of_view_deg: 60.0,
            clearance_weight: 0.2,
            max_clearance_gain: 0.3,
            step: 0.3,
            obstacle_radius: 1.0,
        }
    }
}

/// One execution position to refine.
#[derive(Debug, Clone, Copy)]
pub struct RefineProblem<'a> {
    /// The candidate (an execution position of the graph).
    pub candidate: Point,
    /// The target object's centre.
    pub target: Point,
    /// The target's facing (a person's yaw), if it has one.
    pub facing: Option<f64>,
    /// The action's appropriate distance `d^a`.
    pub appropriate_distance: f64,
    /// Obstacles of the layer the action is executed in.
    pub obstacles: &'a ObstacleSet,
    /// The robot footprint.
    pub footprint: &'a Footprint,
}

/// What the refinement did.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Refined {
    /// The refined position (the candidate when nothing better was found).
    #[serde(serialize_with = "ser_point")]
    pub position: Point,
    /// Clearance (distance to the nearest obstacle) before and after.
    pub clearance: [f64; 2],
    /// Distance to the target before and after.
    pub distance: [f64; 2],
    /// Angle between the target's facing and the direction to the robot,
    /// degrees, before and after (targets with a facing only).
    pub facing_angle_deg: Option<[f64; 2]>,
    /// Whether the field-of-view constraint was kept.
    pub field_of_view: bool,
    /// `refined`, or why the candidate was kept.
    pub outcome: String,
}

fn ser_point<S: serde::Serializer>(p: &Point, s: S) -> Result<S::Ok, S::Error> {
    serde::Serialize::serialize(&[p.x, p.y], s)
}

fn facing_angle(target: &Point, facing: f64, p: &Point) -> f64 {
    let d = p - target;
    let a = d.y.atan2(d.x) - facing;
    a.sin().atan2(a.cos()).abs().to_degrees()
}

/// Rows `a . (x, y, s) <= b` of the program.
struct Rows {
    a: Vec<[f64; 3]>,
    b: Vec<f64>,
}

impl Rows {
    fn push(&mut self, a: [f64; 3], b: f64) {
        self.a.push(a);
        self.b.push(b);
    }
}

/// Unit normal of the clearance of one shape at `p` (central differences),
/// pointing away from it.
fn normal(p: &Point, dist: &dyn Fn(&Point) -> f64) -> Option<Vector> {
    let h = 1e-5;
    let gx = dist(&Point::new(p.x + h, p.y)) - dist(&Point::new(p.x - h, p.y));
    let gy = dist(&Point::new(p.x, p.y + h)) - dist(&Point::new(p.x, p.y - h));
    let g = Vector::new(gx, gy);
    (g.norm() > 1e-12).then(|| g / g.norm())
}

fn solve(rows: &Rows, target: &Point, radius: f64, p_star: &Point, w: f64) -> Option<(Point, SolverStatus)> {
    // objective 1/2 x'Px + q'x with P = diag(2, 2, 0)
    let p = CscMatrix::new(3, 3, vec![0, 1, 2, 2], vec![0, 1], vec![2.0, 2.0]);
    let q = [-2.0 * p_star.x, -2.0 * p_star.y, -w];
    // rows: the linear ones (nonnegative cone), then the distance cone
    let m = rows.a.len() + 3;
    let mut triplets = (Vec::new(), Vec::new(), Vec::new());
    let mut b = rows.b.clone();
    for (i, r) in rows.a.iter().enumerate() {
        for (j, v) in r.iter().enumerate() {
            if *v != 0.0 {
                triplets.0.push(i);
                triplets.1.push(j);
                triplets.2.push(*v);
            }
        }
    }
    let k = rows.a.len();
    b.push(radius);
    triplets.0.extend([k + 1, k + 2]);
    triplets.1.extend([0, 1]);
    triplets.2.extend([-1.0, -1.0]);
    b.extend([-target.x, -target.y]);
    let a = CscMatrix::new_from_triplets(m, 3, triplets.0, triplets.1, triplets.2);
    let cones = [SupportedConeT::NonnegativeConeT(k), SupportedConeT::SecondOrderConeT(3)];
    let settings = DefaultSettingsBuilder::default().verbose(false).build().ok()?;
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings).ok()?;
    solver.solve();
    let x = &solver.solution.x;
    Some((Point::new(x[0], x[1]), solver.solution.status))
}

/// Refines one execution position (see the module docs).
pub fn refine_position(problem: &RefineProblem<'_>, settings: &RefineSettings) -> Refined {
    let (p0, t, set, fp) = (problem.candidate, problem.target, problem.obstacles, problem.footprint);
    let cap = 10.0;
    let da = problem.appropriate_distance;
    let before_clear = set.clearance(&p0, cap);
    let before = Refined {
        position: p0,
        clearance: [before_clear, before_clear],
        distance: [(p0 - t).norm(), (p0 - t).norm()],
        facing_angle_deg: problem.facing.map(|f| [facing_angle(&t, f, &p0); 2]),
        field_of_view: false,
        outcome: String::new(),
    };
    let u0 = p0 - t;
    if u0.norm() < 1e-9 {
        return Refined { outcome: "kept: the candidate is at the target".into(), ..before };
    }
    let u0 = u0 / u0.norm();
    let r = fp.radius() + settings.margin;
    let mut rows = Rows { a: Vec::new(), b: Vec::new() };
    // clearance: one tangent half-plane per nearby obstacle
    for o in set.obstacles() {
        let d = o.shape.distance_to_point(&p0);
        if d > settings.obstacle_radius || d <= 0.0 {
            continue;
        }
        let Some(n) = normal(&p0, &|q: &Point| o.shape.distance_to_point(q)) else { continue };
        let foot = p0 - n * d;
        // n . (p - foot) >= r + s
        rows.push([-n.x, -n.y, 1.0], -(n.x * foot.x + n.y * foot.y) - r);
    }
    if let Some(b) = set.bounds() {
        rows.push([1.0, 0.0, 1.0], b.max.x - r);
        rows.push([-1.0, 0.0, 1.0], -(b.min.x + r));
        rows.push([0.0, 1.0, 1.0], b.max.y - r);
        rows.push([0.0, -1.0, 1.0], -(b.min.y + r));
    }
    if let Some(g) = set.grid() {
        let d = g.clearance(&p0, settings.obstacle_radius);
        if d < settings.obstacle_radius
            && let Some(n) = normal(&p0, &|q: &Point| g.clearance(q, settings.obstacle_radius))
        {
            let foot = p0 - n * d;
            rows.push([-n.x, -n.y, 1.0], -(n.x * foot.x + n.y * foot.y) - r);
        }
    }
    // gain 0 <= s <= max
    rows.push([0.0, 0.0, -1.0], 0.0);
    rows.push([0.0, 0.0, 1.0], settings.max_clearance_gain);
    // trust box
    rows.push([1.0, 0.0, 0.0], p0.x + settings.step);
    rows.push([-1.0, 0.0, 0.0], -(p0.x - settings.step));
    rows.push([0.0, 1.0, 0.0], p0.y + settings.step);
    rows.push([0.0, -1.0, 0.0], -(p0.y - settings.step));
    // |p - t| >= d^a - tol, supported by the candidate's direction
    rows.push([-u0.x, -u0.y, 0.0], -(u0.x * t.x + u0.y * t.y) - (da - settings.distance_tolerance).max(0.0));
    let outer = da + settings.distance_tolerance;
    let p_star = match problem.facing {
        Some(f) => t + Vector::new(f.cos(), f.sin()) * da,
        None => t + u0 * da,
    };
    let w = settings.clearance_weight;
    let attempt = |with_fov: bool| -> Option<Point> {
        let mut rows = Rows { a: rows.a.clone(), b: rows.b.clone() };
        if with_fov {
            let f = problem.facing?;
            let phi = settings.field_of_view_deg.to_radians().min(std::f64::consts::FRAC_PI_2);
            let (b1, b2) = (f + phi, f - phi);
            // cross(b1, p - t) <= 0 and cross(b2, p - t) >= 0
            let (c1, s1, c2, s2) = (b1.cos(), b1.sin(), b2.cos(), b2.sin());
            rows.push([-s1, c1, 0.0], c1 * t.y - s1 * t.x);
            rows.push([s2, -c2, 0.0], -(c2 * t.y - s2 * t.x));
        }
        let (p, status) = solve(&rows, &t, outer, &p_star, w)?;
        matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved).then_some(p)
    };
    let (refined, fov) = match attempt(true) {
        Some(p) => (Some(p), problem.facing.is_some()),
        None => (attempt(false), false),
    };
    let Some(p) = refined else {
        return Refined { outcome: "kept: the program is infeasible around the candidate".into(), ..before };
    };
    let d = t - p;
    let pose = Pose2::new(p.x, p.y, d.y.atan2(d.x));
    if !set.pose_free(&pose, fp) {
        return Refined {
            outcome: "kept: the refined position collides (non-convex obstacle)".into(),
            ..before
        };
    }
    Refined {
        position: p,
        clearance: [before_clear, set.clearance(&p, cap)],
        distance: [before.distance[0], (p - t).norm()],
        facing_angle_deg: problem.facing.map(|f| [facing_angle(&t, f, &p0), facing_angle(&t, f, &p)]),
        field_of_view: fov,
        outcome: "refined".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use actgraph_geometry::{Aabb, Obstacle, ObstacleKind, PlacedShape};

    fn room(extra: Vec<Obstacle>) -> ObstacleSet {
        ObstacleSet::new(extra, Some(Aabb::new(Point::new(0.0, 0.0), Point::new(4.0, 4.0))), None, 1.0)
    }

    #[test]
    fn a_cramped_position_gains_clearance_within_the_distance_band() {
        let person = Obstacle::new(
            "p",
            ObstacleKind::Object,
            PlacedShape::Circle { center: Point::new(2.0, 2.0), radius: 0.2 },
        );
        let shelf = Obstacle::new(
            "shelf",
            ObstacleKind::Object,
            PlacedShape::Polygon {
                vertices: vec![
                    Point::new(1.0, 1.0),
                    Point::new(1.55, 1.0),
                    Point::new(1.55, 1.8),
                    Point::new(1.0, 1.8),
                ],
            },
        );
        let set = room(vec![person, shelf]);
        let fp = Footprint::circle(0.22).unwrap();
        // 0.5 m below the person, 0.45 m right of a shelf: 0.3 m clearance
        let problem = RefineProblem {
            candidate: Point::new(2.0, 1.5),
            target: Point::new(2.0, 2.0),
            facing: None,
            appropriate_distance: 0.5,
            obstacles: &set,
            footprint: &fp,
        };
        let r = refine_position(&problem, &RefineSettings::default());
        assert_eq!(r.outcome, "refined");
        assert!(r.clearance[1] > r.clearance[0] + 0.05, "{r:?}");
        assert!((r.distance[1] - 0.5).abs() <= 0.15 + 1e-6, "{r:?}");
    }

    #[test]
    fn a_position_beside_a_person_turns_into_their_field_of_view() {
        let person = Obstacle::new(
            "p",
            ObstacleKind::Object,
            PlacedShape::Circle { center: Point::new(2.0, 2.0), radius: 0.2 },
        );
        let set = room(vec![person]);
        let fp = Footprint::circle(0.22).unwrap();
        // the person faces +x; the candidate is at 90 degrees (beside them)
        let problem = RefineProblem {
            candidate: Point::new(2.0, 2.5),
            target: Point::new(2.0, 2.0),
            facing: Some(0.0),
            appropriate_distance: 0.5,
            obstacles: &set,
            footprint: &fp,
        };
        let r = refine_position(&problem, &RefineSettings::default());
        assert_eq!(r.outcome, "refined");
        let [a0, a1] = r.facing_angle_deg.unwrap();
        assert!((a0 - 90.0).abs() < 1e-6 && a1 < a0 - 20.0, "{r:?}");
        assert!(set.pose_free(&Pose2::new(r.position.x, r.position.y, 0.0), &fp));
    }

    #[test]
    fn behind_a_person_the_view_cannot_be_reached_in_one_step_and_is_dropped() {
        let set = room(vec![]);
        let fp = Footprint::circle(0.22).unwrap();
        let problem = RefineProblem {
            candidate: Point::new(1.5, 2.0),
            target: Point::new(2.0, 2.0),
            facing: Some(0.0),
            appropriate_distance: 0.5,
            obstacles: &set,
            footprint: &fp,
        };
        let r = refine_position(&problem, &RefineSettings::default());
        assert_eq!(r.outcome, "refined");
        assert!(!r.field_of_view);
    }
}
