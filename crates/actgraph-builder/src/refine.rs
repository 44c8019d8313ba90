//! Action-position refinement (the design card's Clarabel step): a convex
//! program that moves an execution position to a better one near it —
//! towards the ideal spot at the appropriate distance in front of the
//! target, away from obstacles, and, when the action has a model, towards
//! higher expected reliability — under distance, clearance and
//! field-of-view constraints. `actgraph plan --refine` runs it on the best
//! strategy's action steps ([`refine_step`]); `cargo xtask refine` on every
//! ASTRON fixture.
//!
//! Variables `(x, y, s)`: the position and a clearance gain `s`. One
//! iteration of the sequential convex programme (SCP) solves, around the
//! current iterate `p_k`,
//! * without a model: minimise `|p - p*|^2 - w s`;
//! * with a model `r(p, heading)`: minimise
//!   `-lambda (r(p_k) + grad r(p_k) . (p - p_k)) + rho |p - p_k|^2 - w s`
//!   (the model's first-order, local convex approximation; the proximal
//!   term `rho` and the trust box keep it local),
//!
//! subject to
//! * clearance: for each obstacle near `p_k`, the half-plane tangent to it
//!   at its nearest point, pushed out by the footprint radius + margin + `s`
//!   (a convex inner approximation of the free space; the room walls are
//!   exact half-planes);
//! * distance: `|p - t| <= d^a + tol` (a second-order cone) and
//!   `u_k . (p - t) >= d^a - tol` (`u_k` the iterate's direction from the
//!   target; a supporting half-plane of `|p - t| >= d^a - tol`);
//! * field of view, for a target with a facing (a person): `p - t` within
//!   `field_of_view` of the facing direction (two half-planes); dropped
//!   when the program cannot satisfy it;
//! * a trust box of `step` around `p_k`, and a box of `max_shift` around the
//!   candidate.
//!
//! `p*` is the point at `d^a` in front of a person, or on the candidate's
//! own ray for targets without a facing. Each solution is checked with the
//! exact geometry ([`ObstacleSet::pose_free`], the exact distance band and
//! field of view) and with the true objective (the merit, the model itself
//! rather than its linearisation); it replaces the iterate only when it
//! passes and lowers the merit, otherwise the trust box is halved. At most
//! `scp_iterations` programs are solved.
//!
//! An infeasible program or a solution that never passes is an outcome:
//! the candidate is kept, with the reason ([`Kept`]). A Clarabel set-up
//! failure (settings, cone dimensions) is an error ([`RefineError`]).

mod plan;
mod program;

pub use plan::{Leg, PositionReport, StepInput, StepRefinement, refine_step};

use actgraph_geometry::{Footprint, ObstacleSet, Point, Pose2, Vector};
use program::{Program, Rows, Solve};

/// An action's expected reliability with the robot at a position and
/// heading: its action model `r(d, theta)` evaluated for its target. The
/// SCP linearises it ([`refine_position`]). Any `Fn(Point, f64) -> f64`
/// is one.
pub trait ReliabilityAt: Send + Sync {
    /// The reliability in `[0, 1]` with the robot at `position`, heading
    /// `heading` (radians, map frame).
    fn reliability_at(&self, position: Point, heading: f64) -> f64;
}

impl<F: Fn(Point, f64) -> f64 + Send + Sync> ReliabilityAt for F {
    fn reliability_at(&self, position: Point, heading: f64) -> f64 {
        self(position, heading)
    }
}

/// A refinement that could not run: Clarabel refused the program's set-up.
/// Not bad input (the program is ours), so the command line exits 1.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RefineError {
    /// Clarabel's settings or `DefaultSolver::new` failed.
    #[error("refinement: {0}")]
    Setup(String),
}

/// Why a step kept its position.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Kept {
    /// The candidate is at the target's centre (no direction to refine along).
    AtTarget,
    /// The program has no feasible point around the candidate.
    Infeasible,
    /// Clarabel stopped without a solution (iteration limit, numerics).
    Unsolved,
    /// Every solution collided with the exact geometry (non-convex obstacles).
    Collides,
    /// No solution left the exact distance band or field of view intact.
    OutOfBand,
    /// No solution was better than the candidate.
    NoImprovement,
    /// The refined position no longer joins the plan's movement.
    Unreachable,
    /// The step shares its position with a neighbouring action step.
    SharedPosition,
}

impl Kept {
    /// The JSON name (`infeasible`, `unreachable`, ...).
    pub fn as_str(self) -> &'static str {
        match self {
            Kept::AtTarget => "at-target",
            Kept::Infeasible => "infeasible",
            Kept::Unsolved => "unsolved",
            Kept::Collides => "collides",
            Kept::OutOfBand => "out-of-band",
            Kept::NoImprovement => "no-improvement",
            Kept::Unreachable => "unreachable",
            Kept::SharedPosition => "shared-position",
        }
    }
}

impl std::fmt::Display for Kept {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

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
    /// Half-size of the first trust box around the iterate, metres.
    pub step: f64,
    /// Half-size of the box around the candidate that all iterates stay in, metres.
    pub max_shift: f64,
    /// Obstacles closer than this to the iterate are linearised, metres.
    pub obstacle_radius: f64,
    /// With a model: the weight `lambda` of the reliability (square metres per unit).
    pub reliability_weight: f64,
    /// With a model: the proximal weight `rho` that keeps an iterate near the last.
    pub proximal_weight: f64,
    /// At most this many convex programs are solved per position.
    pub scp_iterations: usize,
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
            max_shift: 0.5,
            obstacle_radius: 1.0,
            reliability_weight: 1.0,
            proximal_weight: 0.5,
            scp_iterations: 5,
        }
    }
}

/// One execution position to refine.
#[derive(Clone, Copy)]
pub struct RefineProblem<'a> {
    /// The candidate (an execution position of the graph).
    pub candidate: Point,
    /// The target object's centre.
    pub target: Point,
    /// The target's facing (a person's yaw), if it has one.
    pub facing: Option<f64>,
    /// The appropriate distance `d^a`, from the target's centre.
    pub appropriate_distance: f64,
    /// Obstacles of the layer the action is executed in.
    pub obstacles: &'a ObstacleSet,
    /// The robot footprint.
    pub footprint: &'a Footprint,
    /// The action's reliability model for this target, if it has one.
    pub model: Option<&'a dyn ReliabilityAt>,
}

impl std::fmt::Debug for RefineProblem<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RefineProblem")
            .field("candidate", &self.candidate)
            .field("target", &self.target)
            .field("facing", &self.facing)
            .field("appropriate_distance", &self.appropriate_distance)
            .field("model", &self.model.is_some())
            .finish_non_exhaustive()
    }
}

/// What the refinement did.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Refined {
    /// The refined position (the candidate when it was kept).
    #[serde(serialize_with = "ser_point")]
    pub position: Point,
    /// Clearance (distance to the nearest obstacle) before and after.
    pub clearance: [f64; 2],
    /// Distance to the target before and after.
    pub distance: [f64; 2],
    /// Angle between the target's facing and the direction to the robot,
    /// degrees, before and after (targets with a facing only).
    pub facing_angle_deg: Option<[f64; 2]>,
    /// The model's reliability before and after (actions with a model only).
    pub reliability: Option<[f64; 2]>,
    /// Whether the field-of-view constraint was kept.
    pub field_of_view: bool,
    /// How many SCP iterates were accepted.
    pub iterations: usize,
    /// None when refined, or why the candidate was kept.
    pub kept: Option<Kept>,
}

fn ser_point<S: serde::Serializer>(p: &Point, s: S) -> Result<S::Ok, S::Error> {
    serde::Serialize::serialize(&[p.x, p.y], s)
}

fn facing_angle(target: &Point, facing: f64, p: &Point) -> f64 {
    let d = p - target;
    let a = d.y.atan2(d.x) - facing;
    a.sin().atan2(a.cos()).abs().to_degrees()
}

/// The heading of a robot at `p` that faces `target`.
fn heading_to(p: &Point, target: &Point) -> f64 {
    let d = target - p;
    d.y.atan2(d.x)
}

/// Unit normal of a clearance function at `p` (central differences),
/// pointing away from the obstacle.
fn normal(p: &Point, dist: &dyn Fn(&Point) -> f64) -> Option<Vector> {
    let h = 1e-5;
    let gx = dist(&Point::new(p.x + h, p.y)) - dist(&Point::new(p.x - h, p.y));
    let gy = dist(&Point::new(p.x, p.y + h)) - dist(&Point::new(p.x, p.y - h));
    let g = Vector::new(gx, gy);
    (g.norm() > 1e-12).then(|| g / g.norm())
}

/// The refinement of one problem: its fixed data and the true objective.
struct Scp<'p, 'a> {
    problem: &'p RefineProblem<'a>,
    settings: &'p RefineSettings,
    /// Footprint radius + margin.
    radius: f64,
    p_star: Point,
}

impl Scp<'_, '_> {
    const CAP: f64 = 10.0;

    fn reliability(&self, p: &Point) -> Option<f64> {
        self.problem.model.map(|m| m.reliability_at(*p, heading_to(p, &self.problem.target)))
    }

    /// The clearance gain the objective rewards at `p`.
    fn gain(&self, p: &Point) -> f64 {
        (self.problem.obstacles.clearance(p, Self::CAP) - self.radius)
            .clamp(0.0, self.settings.max_clearance_gain)
    }

    /// The true objective (the merit) at `p`.
    fn merit(&self, p: &Point) -> f64 {
        let attract = match self.reliability(p) {
            Some(r) => -self.settings.reliability_weight * r,
            None => (p - self.p_star).norm_squared(),
        };
        attract - self.settings.clearance_weight * self.gain(p)
    }

    /// Whether `p` meets the exact constraints (`Err`: which it breaks).
    fn check(&self, p: &Point, fov: bool) -> Result<(), Kept> {
        let (t, s) = (&self.problem.target, self.settings);
        let pose = Pose2::new(p.x, p.y, heading_to(p, t));
        if !self.problem.obstacles.pose_free(&pose, self.problem.footprint) {
            return Err(Kept::Collides);
        }
        let d = (p - t).norm();
        let da = self.problem.appropriate_distance;
        if d > da + s.distance_tolerance + 1e-6 || d < da - s.distance_tolerance - 1e-6 {
            return Err(Kept::OutOfBand);
        }
        if fov
            && let Some(f) = self.problem.facing
            && facing_angle(t, f, p) > s.field_of_view_deg.min(90.0) + 1e-6
        {
            return Err(Kept::OutOfBand);
        }
        Ok(())
    }

    /// The linear rows around the iterate `pk` with trust box `trust`.
    fn rows(&self, pk: &Point, trust: f64, fov: bool) -> Rows {
        let (p0, t, set, s) =
            (self.problem.candidate, self.problem.target, self.problem.obstacles, self.settings);
        let r = self.radius;
        let mut rows = Rows::default();
        let tangent = |rows: &mut Rows, d: f64, n: Vector| {
            let foot = pk - n * d;
            // n . (p - foot) >= r + s
            rows.push([-n.x, -n.y, 1.0], -(n.x * foot.x + n.y * foot.y) - r);
        };
        for o in set.obstacles() {
            let d = o.shape.distance_to_point(pk);
            if d > s.obstacle_radius || d <= 0.0 {
                continue;
            }
            if let Some(n) = normal(pk, &|q: &Point| o.shape.distance_to_point(q)) {
                tangent(&mut rows, d, n);
            }
        }
        if let Some(g) = set.grid() {
            let d = g.clearance(pk, s.obstacle_radius);
            if d < s.obstacle_radius
                && let Some(n) = normal(pk, &|q: &Point| g.clearance(q, s.obstacle_radius))
            {
                tangent(&mut rows, d, n);
            }
        }
        if let Some(b) = set.bounds() {
            rows.push([1.0, 0.0, 1.0], b.max.x - r);
            rows.push([-1.0, 0.0, 1.0], -(b.min.x + r));
            rows.push([0.0, 1.0, 1.0], b.max.y - r);
            rows.push([0.0, -1.0, 1.0], -(b.min.y + r));
        }
        // gain 0 <= s <= max
        rows.push([0.0, 0.0, -1.0], 0.0);
        rows.push([0.0, 0.0, 1.0], s.max_clearance_gain);
        // the trust box around the iterate and the box around the candidate
        for (c, h) in [(pk, trust), (&p0, s.max_shift)] {
            rows.push([1.0, 0.0, 0.0], c.x + h);
            rows.push([-1.0, 0.0, 0.0], -(c.x - h));
            rows.push([0.0, 1.0, 0.0], c.y + h);
            rows.push([0.0, -1.0, 0.0], -(c.y - h));
        }
        // |p - t| >= d^a - tol, supported by the iterate's direction
        let u = (pk - t) / (pk - t).norm();
        let inner = (self.problem.appropriate_distance - s.distance_tolerance).max(0.0);
        rows.push([-u.x, -u.y, 0.0], -(u.x * t.x + u.y * t.y) - inner);
        if fov && let Some(f) = self.problem.facing {
            let phi = s.field_of_view_deg.to_radians().min(std::f64::consts::FRAC_PI_2);
            let (b1, b2) = (f + phi, f - phi);
            // cross(b1, p - t) <= 0 and cross(b2, p - t) >= 0
            let (c1, s1, c2, s2) = (b1.cos(), b1.sin(), b2.cos(), b2.sin());
            rows.push([-s1, c1, 0.0], c1 * t.y - s1 * t.x);
            rows.push([s2, -c2, 0.0], -(c2 * t.y - s2 * t.x));
        }
        rows
    }

    /// The program around `pk`.
    fn program(&self, pk: &Point, trust: f64, fov: bool) -> Program {
        let rows = self.rows(pk, trust, fov);
        let outer = self.problem.appropriate_distance + self.settings.distance_tolerance;
        let w = self.settings.clearance_weight;
        match self.problem.model {
            None => {
                let q = [-2.0 * self.p_star.x, -2.0 * self.p_star.y, -w];
                Program::new(&rows, &self.problem.target, outer, 1.0, q)
            }
            Some(_) => {
                // -lambda grad r . p + rho |p - pk|^2 (constants dropped)
                let h = 1e-4;
                let at = |x: f64, y: f64| self.reliability(&Point::new(x, y)).unwrap_or(0.0);
                let gx = (at(pk.x + h, pk.y) - at(pk.x - h, pk.y)) / (2.0 * h);
                let gy = (at(pk.x, pk.y + h) - at(pk.x, pk.y - h)) / (2.0 * h);
                let (lambda, rho) = (self.settings.reliability_weight, self.settings.proximal_weight);
                let q = [-lambda * gx - 2.0 * rho * pk.x, -lambda * gy - 2.0 * rho * pk.y, -w];
                Program::new(&rows, &self.problem.target, outer, rho, q)
            }
        }
    }
}

/// Refines one execution position (see the module docs). `Err` only when
/// Clarabel refuses the program's set-up.
pub fn refine_position(
    problem: &RefineProblem<'_>,
    settings: &RefineSettings,
) -> Result<Refined, RefineError> {
    let (p0, t, set) = (problem.candidate, problem.target, problem.obstacles);
    let cap = Scp::CAP;
    let before_clear = set.clearance(&p0, cap);
    let r0 = problem.model.map(|m| m.reliability_at(p0, heading_to(&p0, &t)));
    let before = Refined {
        position: p0,
        clearance: [before_clear, before_clear],
        distance: [(p0 - t).norm(), (p0 - t).norm()],
        facing_angle_deg: problem.facing.map(|f| [facing_angle(&t, f, &p0); 2]),
        reliability: r0.map(|r| [r, r]),
        field_of_view: false,
        iterations: 0,
        kept: None,
    };
    let u0 = p0 - t;
    if u0.norm() < 1e-9 {
        return Ok(Refined { kept: Some(Kept::AtTarget), ..before });
    }
    let u0 = u0 / u0.norm();
    let da = problem.appropriate_distance;
    let p_star = match problem.facing {
        Some(f) => t + Vector::new(f.cos(), f.sin()) * da,
        None => t + u0 * da,
    };
    let scp = Scp { problem, settings, radius: problem.footprint.radius() + settings.margin, p_star };
    let mut fov = problem.facing.is_some();
    let (mut pk, mut trust) = (p0, settings.step);
    let mut pk_ok = scp.check(&pk, fov).is_ok();
    let mut mk = scp.merit(&pk);
    let mut accepted = 0;
    let mut reason = Kept::NoImprovement;
    for _ in 0..settings.scp_iterations {
        let mut solve = scp.program(&pk, trust, fov).solve()?;
        if fov && !matches!(solve, Solve::Solved(..)) {
            // the view cannot be had around here: drop it
            fov = false;
            pk_ok = scp.check(&pk, fov).is_ok();
            solve = scp.program(&pk, trust, fov).solve()?;
        }
        let q = match solve {
            Solve::Solved(q, _) => q,
            Solve::Infeasible => {
                reason = Kept::Infeasible;
                break;
            }
            Solve::Unsolved(_) => {
                reason = Kept::Unsolved;
                break;
            }
        };
        if (q - pk).norm() < 1e-4 {
            break;
        }
        match scp.check(&q, fov) {
            Ok(()) if !pk_ok || scp.merit(&q) < mk - 1e-9 => {
                pk = q;
                mk = scp.merit(&q);
                pk_ok = true;
                accepted += 1;
            }
            Ok(()) => {
                reason = Kept::NoImprovement;
                trust *= 0.5;
            }
            Err(k) => {
                reason = k;
                trust *= 0.5;
            }
        }
        if trust < 1e-3 {
            break;
        }
    }
    if accepted == 0 {
        return Ok(Refined { kept: Some(reason), field_of_view: fov && problem.facing.is_some(), ..before });
    }
    let r1 = scp.reliability(&pk);
    Ok(Refined {
        position: pk,
        clearance: [before_clear, set.clearance(&pk, cap)],
        distance: [before.distance[0], (pk - t).norm()],
        facing_angle_deg: problem.facing.map(|f| [facing_angle(&t, f, &p0), facing_angle(&t, f, &pk)]),
        reliability: r0.zip(r1).map(|(a, b)| [a, b]),
        field_of_view: fov && problem.facing.is_some(),
        iterations: accepted,
        kept: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use actgraph_geometry::{Aabb, Obstacle, ObstacleKind, PlacedShape};

    pub(super) fn room(extra: Vec<Obstacle>) -> ObstacleSet {
        ObstacleSet::new(extra, Some(Aabb::new(Point::new(0.0, 0.0), Point::new(4.0, 4.0))), None, 1.0)
    }

    pub(super) fn person() -> Obstacle {
        Obstacle::new(
            "p",
            ObstacleKind::Object,
            PlacedShape::Circle { center: Point::new(2.0, 2.0), radius: 0.2 },
        )
    }

    fn problem<'a>(
        set: &'a ObstacleSet,
        fp: &'a Footprint,
        candidate: Point,
        facing: Option<f64>,
        model: Option<&'a dyn ReliabilityAt>,
    ) -> RefineProblem<'a> {
        RefineProblem {
            candidate,
            target: Point::new(2.0, 2.0),
            facing,
            appropriate_distance: 0.5,
            obstacles: set,
            footprint: fp,
            model,
        }
    }

    #[test]
    fn a_cramped_position_gains_clearance_within_the_distance_band() {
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
        let set = room(vec![person(), shelf]);
        let fp = Footprint::circle(0.22).unwrap();
        // 0.5 m below the person, 0.45 m right of a shelf: 0.3 m clearance
        let r = refine_position(
            &problem(&set, &fp, Point::new(2.0, 1.5), None, None),
            &RefineSettings::default(),
        )
        .unwrap();
        assert_eq!(r.kept, None, "{r:?}");
        assert!(r.clearance[1] > r.clearance[0] + 0.05, "{r:?}");
        assert!((r.distance[1] - 0.5).abs() <= 0.15 + 1e-6, "{r:?}");
        assert_eq!(r.reliability, None, "no model, no reliability");
    }

    #[test]
    fn a_position_beside_a_person_turns_into_their_field_of_view() {
        let set = room(vec![person()]);
        let fp = Footprint::circle(0.22).unwrap();
        // the person faces +x; the candidate is at 90 degrees (beside them)
        let r = refine_position(
            &problem(&set, &fp, Point::new(2.0, 2.5), Some(0.0), None),
            &RefineSettings::default(),
        )
        .unwrap();
        assert_eq!(r.kept, None);
        assert!(r.field_of_view);
        let [a0, a1] = r.facing_angle_deg.unwrap();
        assert!((a0 - 90.0).abs() < 1e-6 && a1 <= 60.0 + 1e-6, "{r:?}");
        assert!(set.pose_free(&Pose2::new(r.position.x, r.position.y, 0.0), &fp));
    }

    #[test]
    fn behind_a_person_the_view_cannot_be_reached_and_is_dropped() {
        let set = room(vec![]);
        let fp = Footprint::circle(0.22).unwrap();
        let r = refine_position(
            &problem(&set, &fp, Point::new(1.5, 2.0), Some(0.0), None),
            &RefineSettings::default(),
        )
        .unwrap();
        assert_eq!(r.kept, None);
        assert!(!r.field_of_view);
    }

    /// A synthetic action model: a Gaussian in the distance (peak at
    /// 0.6 m) times a Gaussian in the angle off the person's facing (+x).
    fn gaussian(p: Point, _heading: f64) -> f64 {
        let d = (p - Point::new(2.0, 2.0)).norm();
        let theta = facing_angle(&Point::new(2.0, 2.0), 0.0, &p).to_radians();
        (-(d - 0.6).powi(2) / (2.0 * 0.2f64.powi(2))).exp() * (-theta.powi(2) / (2.0 * 0.6f64.powi(2))).exp()
    }

    #[test]
    fn the_scp_climbs_a_model_over_several_trust_boxes() {
        let set = room(vec![person()]);
        let fp = Footprint::circle(0.22).unwrap();
        // no facing: only the model pulls the robot round to the front
        let settings = RefineSettings { step: 0.15, max_shift: 0.5, ..RefineSettings::default() };
        let model: &dyn ReliabilityAt = &gaussian;
        let r =
            refine_position(&problem(&set, &fp, Point::new(2.0, 2.5), None, Some(model)), &settings).unwrap();
        assert_eq!(r.kept, None, "{r:?}");
        let [r0, r1] = r.reliability.unwrap();
        assert!((r0 - gaussian(Point::new(2.0, 2.5), 0.0)).abs() < 1e-12);
        assert!(r1 > r0 + 0.1, "{r:?}");
        // one trust box of 0.15 m cannot get there: the SCP took several steps
        assert!(r.iterations >= 2, "{r:?}");
        assert!((r.position - Point::new(2.0, 2.5)).norm() > 0.15 * 2f64.sqrt(), "{r:?}");
        assert!((r.distance[1] - 0.5).abs() <= 0.15 + 1e-6, "{r:?}");
        assert!(set.pose_free(&Pose2::new(r.position.x, r.position.y, 0.0), &fp));
    }

    #[test]
    fn at_the_peak_of_the_model_the_position_is_kept() {
        let set = room(vec![]);
        let fp = Footprint::circle(0.22).unwrap();
        // in front of the person at the band's outer edge nearest the peak (0.6 m)
        let settings = RefineSettings { clearance_weight: 0.0, ..RefineSettings::default() };
        let model: &dyn ReliabilityAt = &gaussian;
        let r = refine_position(&problem(&set, &fp, Point::new(2.6, 2.0), Some(0.0), Some(model)), &settings)
            .unwrap();
        assert_eq!(r.kept, Some(Kept::NoImprovement), "{r:?}");
        assert_eq!(r.position, Point::new(2.6, 2.0));
    }

    #[test]
    fn a_candidate_boxed_in_by_walls_is_infeasible_and_kept() {
        // a corridor too narrow for the footprint plus margin around the candidate
        let wall = |y0: f64, y1: f64| {
            Obstacle::new(
                "w",
                ObstacleKind::Polygon,
                PlacedShape::Polygon {
                    vertices: vec![
                        Point::new(0.5, y0),
                        Point::new(3.5, y0),
                        Point::new(3.5, y1),
                        Point::new(0.5, y1),
                    ],
                },
            )
        };
        let set = room(vec![wall(2.72, 3.0), wall(2.0, 2.28)]);
        let fp = Footprint::circle(0.22).unwrap();
        let p = RefineProblem {
            target: Point::new(2.0, 2.1),
            ..problem(&set, &fp, Point::new(2.0, 2.5), None, None)
        };
        let r = refine_position(&p, &RefineSettings::default()).unwrap();
        assert_eq!(r.kept, Some(Kept::Infeasible), "{r:?}");
        assert_eq!(r.position, Point::new(2.0, 2.5));
    }
}
