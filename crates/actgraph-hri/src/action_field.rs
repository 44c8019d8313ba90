//! The field of an action's target person or group with the action model
//! as the HRI term (Section 4.6, eqs. 4.7-4.11), and its candidate
//! execution positions: the local minima under a threshold, thinned by
//! non-maximum suppression (`docs/hri.md`, "Action models in the action graph").
//!
//! For target people `i = 1..n` (the target alone, or its group) and the
//! action model `r^a(d, theta)`, the field over candidate robot positions `x` is
//!
//! `P(x) = -(1/n) sum_i r^a(d_i(x), theta_i(x)) + sum_j P^O_j(x)`,
//!
//! eq. 4.11 with the action potential `P^H_i = -r^a` as the only person
//! term (the action model already says how reliable the action is there,
//! so the image and voice terms are not added again), divided by `n` so
//! that `-P` is the group's mean reliability where `P^O` vanishes.
//!
//! Candidates: the cells whose clearance admits the footprint and whose
//! reliability is at least the threshold (`max(min_reliability,
//! min_fraction * best)`), taken greedily from the lowest potential; a cell
//! within `nms_radius` of one already taken is suppressed. So the first
//! candidate is the field's feasible global minimum, and each next one is
//! the minimum of what the earlier ones leave, which is a local minimum of
//! the field outside their suppression discs. At most `max_candidates`.
//!
//! The caller (the builder) still checks each candidate with the exact
//! footprint test and for a link into its movement graph.

use crate::field::FieldGrid;
use crate::obstacle::ObstaclePotential;
use crate::settings::ObstacleSettings;
use actgraph_geometry::{Aabb, ObstacleSet, Point, Pose2};
use serde::{Deserialize, Serialize};

/// How an action's field is sampled and its candidates chosen.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ActionFieldSettings {
    /// Cell side of the field's grid, metres.
    pub resolution: f64,
    /// Smallest reliability a candidate may have.
    pub min_reliability: f64,
    /// A candidate's reliability is at least this fraction of the best cell's.
    pub min_fraction: f64,
    /// Non-maximum suppression radius, metres: candidates are at least this far apart.
    pub nms_radius: f64,
    /// Most candidates per target.
    pub max_candidates: usize,
    /// The obstacle potential `P^O`.
    pub obstacle: ObstacleSettings,
}

impl Default for ActionFieldSettings {
    fn default() -> Self {
        Self {
            resolution: 0.05,
            min_reliability: 0.05,
            min_fraction: 0.75,
            nms_radius: 0.4,
            max_candidates: 16,
            obstacle: ObstacleSettings::default(),
        }
    }
}

/// One candidate execution position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActionCandidate {
    /// Where the robot stands, facing the people's centroid.
    pub pose: Pose2,
    /// The field's value there.
    pub potential: f64,
    /// The people's mean expected reliability there.
    pub reliability: f64,
}

/// An evaluated action field.
#[derive(Debug, Clone)]
pub struct ActionField {
    /// The grid.
    pub grid: FieldGrid,
    /// `P` per cell, row-major.
    pub potential: Vec<f32>,
    /// The people's mean reliability per cell.
    pub reliability: Vec<f32>,
    /// The clearance of each cell centre (capped at the obstacle cut-off).
    pub clearance: Vec<f32>,
    /// The people's centroid (where the robot faces).
    pub centroid: Point,
}

/// The grid that covers every position within `reach` of a person,
/// clipped to `bounds` when given.
pub fn grid_around(people: &[Pose2], reach: f64, resolution: f64, bounds: Option<Aabb>) -> FieldGrid {
    let (mut lo, mut hi) =
        (Point::new(f64::INFINITY, f64::INFINITY), Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY));
    for p in people {
        lo = Point::new(lo.x.min(p.x - reach), lo.y.min(p.y - reach));
        hi = Point::new(hi.x.max(p.x + reach), hi.y.max(p.y + reach));
    }
    if let Some(b) = bounds {
        lo = Point::new(lo.x.max(b.min.x), lo.y.max(b.min.y));
        hi = Point::new(hi.x.min(b.max.x), hi.y.min(b.max.y));
    }
    if !(lo.x < hi.x && lo.y < hi.y) {
        hi = Point::new(lo.x.max(hi.x) + resolution, lo.y.max(hi.y) + resolution);
    }
    FieldGrid::over(&Aabb::new(lo, hi), resolution)
}

/// Evaluates the field of `people` with the action model `reliability`
/// (`(d, theta) -> r` in `[0, 1]`, `theta` signed, see
/// [`person_distance_and_angle`]) over `grid`, with the obstacle potential
/// of `set` (`walls`: the set's bounds are a real wall).
pub fn action_field(
    people: &[Pose2],
    reliability: &(dyn Fn(f64, f64) -> f64 + Sync),
    set: &ObstacleSet,
    walls: bool,
    grid: &FieldGrid,
    settings: &ActionFieldSettings,
) -> ActionField {
    action_field_within(people, reliability, [0.0, f64::INFINITY], set, walls, grid, settings)
}

/// Cells a field has before its rows are spread over the cores.
const PARALLEL_CELLS: usize = 4096;

/// [`action_field`] for a model that is 0 wherever the distance to the
/// person is outside `distance` (`[min, max]`, metres): `reliability` is
/// only called within it. Rows are evaluated on all cores for large grids;
/// the result does not depend on how many.
pub fn action_field_within(
    people: &[Pose2],
    reliability: &(dyn Fn(f64, f64) -> f64 + Sync),
    distance: [f64; 2],
    set: &ObstacleSet,
    walls: bool,
    grid: &FieldGrid,
    settings: &ActionFieldSettings,
) -> ActionField {
    use rayon::prelude::*;
    let obstacles = ObstaclePotential::compute(set, walls, grid, &settings.obstacle);
    let n = people.len().max(1) as f64;
    let mut potential = obstacles.potential().to_vec();
    let mut rel = vec![0.0f32; grid.len()];
    let [near, far] = distance;
    let cell = |k: usize| -> f32 {
        let x = grid.center_of(k);
        let mut sum = 0.0;
        for q in people {
            let d = (x - q.position()).norm();
            if d >= near && d <= far {
                let (d, t) = person_distance_and_angle(q, &x);
                sum += reliability(d, t);
            }
        }
        (sum / n) as f32
    };
    let row = |(j, (p_row, r_row)): (usize, (&mut [f32], &mut [f32]))| {
        for (i, (p, r)) in p_row.iter_mut().zip(r_row.iter_mut()).enumerate() {
            let mean = cell(j * grid.width + i);
            *r = mean;
            *p -= mean;
        }
    };
    let w = grid.width.max(1);
    if grid.len() >= PARALLEL_CELLS {
        potential.par_chunks_mut(w).zip(rel.par_chunks_mut(w)).enumerate().for_each(row);
    } else {
        potential.chunks_mut(w).zip(rel.chunks_mut(w)).enumerate().for_each(row);
    }
    let centroid = if people.is_empty() {
        grid.center_of(0)
    } else {
        let s = people.iter().fold(Point::origin(), |a, q| a + q.position().coords);
        Point::from(s.coords / n)
    };
    ActionField {
        grid: *grid,
        potential,
        reliability: rel,
        clearance: obstacles.clearance().to_vec(),
        centroid,
    }
}

/// The distance `d` and signed angle `theta` in `(-pi, pi]` from a person
/// (position and facing) to a robot position (positive at the person's left).
pub fn person_distance_and_angle(person: &Pose2, at: &Point) -> (f64, f64) {
    let v = at - person.position();
    let d = v.norm();
    if d < 1e-12 {
        return (0.0, 0.0);
    }
    let (c, s) = (person.yaw.cos(), person.yaw.sin());
    (d, (c * v.y - s * v.x).atan2(c * v.x + s * v.y))
}

impl ActionField {
    /// The candidate positions (see the module documentation) for a robot
    /// that needs `min_clearance` metres around its centre.
    pub fn candidates(&self, settings: &ActionFieldSettings, min_clearance: f64) -> Vec<ActionCandidate> {
        let clear = min_clearance as f32;
        let feasible: Vec<usize> =
            (0..self.potential.len()).filter(|&k| self.clearance[k] >= clear).collect();
        let best = feasible.iter().map(|&k| self.reliability[k]).fold(0.0f32, f32::max);
        let threshold = (settings.min_reliability as f32).max(settings.min_fraction as f32 * best);
        let mut cells: Vec<usize> = feasible
            .into_iter()
            .filter(|&k| self.reliability[k] >= threshold && self.reliability[k] > 0.0)
            .collect();
        cells.sort_by(|&a, &b| self.potential[a].total_cmp(&self.potential[b]).then(a.cmp(&b)));
        let mut out: Vec<ActionCandidate> = Vec::new();
        let r2 = settings.nms_radius * settings.nms_radius;
        for k in cells {
            if out.len() >= settings.max_candidates {
                break;
            }
            let x = self.grid.center_of(k);
            if out.iter().any(|c| (c.pose.position() - x).norm_squared() < r2) {
                continue;
            }
            let to = self.centroid - x;
            let yaw = if to.norm() > 1e-9 { to.y.atan2(to.x) } else { 0.0 };
            out.push(ActionCandidate {
                pose: Pose2::new(x.x, x.y, yaw),
                potential: f64::from(self.potential[k]),
                reliability: f64::from(self.reliability[k]),
            });
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use actgraph_geometry::{Obstacle, ObstacleKind, Shape};

    /// A reliability that peaks at 1 m in front of the person.
    fn front(d: f64, theta: f64) -> f64 {
        (0.5 * (-(d - 1.0).powi(2) / 0.2).exp() * (1.0 - 0.25 * theta.abs())).max(0.0)
    }

    fn room() -> ObstacleSet {
        ObstacleSet::new(Vec::new(), Some(Aabb::new(Point::new(0.0, 0.0), Point::new(6.0, 6.0))), None, 1.0)
    }

    #[test]
    fn the_first_candidate_is_in_front_and_the_others_are_suppressed_apart() {
        let person = Pose2::new(3.0, 3.0, 0.0);
        let s = ActionFieldSettings::default();
        let grid = grid_around(
            &[person],
            3.0,
            s.resolution,
            Some(Aabb::new(Point::new(0.0, 0.0), Point::new(6.0, 6.0))),
        );
        let f = action_field(&[person], &front, &room(), true, &grid, &s);
        let c = f.candidates(&s, 0.22);
        assert!(c.len() >= 2, "{c:?}");
        assert!((c[0].pose.x - 4.0).abs() <= 0.05 && (c[0].pose.y - 3.0).abs() <= 0.05, "{:?}", c[0]);
        assert!((c[0].reliability - 0.5).abs() < 0.01);
        // facing the person
        assert!((c[0].pose.yaw.abs() - std::f64::consts::PI).abs() < 0.1);
        for (i, a) in c.iter().enumerate() {
            assert!(a.reliability >= s.min_fraction * c[0].reliability - 1e-6);
            assert!(a.potential >= c[0].potential);
            for b in &c[..i] {
                assert!((a.pose.position() - b.pose.position()).norm() >= s.nms_radius - 1e-9);
            }
        }
    }

    #[test]
    fn cells_the_footprint_does_not_fit_give_no_candidate() {
        // a table right in front of the person: the best cells are blocked
        let person = Pose2::new(2.0, 3.0, 0.0);
        let table = Shape::Box([1.0, 1.0]).placed(&Pose2::new(3.0, 3.0, 0.0));
        let table = Obstacle::new("table", ObstacleKind::Object, table);
        let set = ObstacleSet::new(
            vec![table],
            Some(Aabb::new(Point::new(0.0, 0.0), Point::new(6.0, 6.0))),
            None,
            1.0,
        );
        let s = ActionFieldSettings::default();
        let grid = grid_around(&[person], 3.0, s.resolution, set.bounds());
        let f = action_field(&[person], &front, &set, true, &grid, &s);
        let c = f.candidates(&s, 0.22);
        assert!(!c.is_empty());
        for a in &c {
            assert!(set.clearance(&a.pose.position(), 1.0) >= 0.22 - 0.05, "{a:?}");
        }
        assert!(c[0].reliability < 0.5, "the unblocked peak is inside the table");
    }

    #[test]
    fn a_group_field_is_the_mean_of_its_members() {
        let people = [Pose2::new(2.0, 3.0, 0.0), Pose2::new(4.0, 3.0, std::f64::consts::PI)];
        let s = ActionFieldSettings::default();
        let grid = grid_around(&people, 3.0, s.resolution, None);
        let f = action_field(&people, &front, &room(), true, &grid, &s);
        let c = f.candidates(&s, 0.22);
        // between the two, facing both: each member at 1 m in front
        assert!((c[0].pose.x - 3.0).abs() <= 0.05, "{:?}", c[0]);
        assert!((c[0].reliability - 0.5).abs() < 0.02, "{:?}", c[0]);
    }

    #[test]
    fn a_distance_window_skips_only_cells_where_the_model_is_zero() {
        // two people, 3600 cells (serial) and 14400 cells (rows on the cores)
        let people = [Pose2::new(2.0, 3.0, 0.0), Pose2::new(4.0, 3.0, 3.0)];
        let windowed = |d: f64, t: f64| if (0.5..=2.0).contains(&d) { front(d, t) } else { 0.0 };
        for resolution in [0.1, 0.05] {
            let s = ActionFieldSettings { resolution, ..Default::default() };
            let grid = grid_around(&people, 3.0, s.resolution, room().bounds());
            let all = action_field(&people, &windowed, &room(), true, &grid, &s);
            let within = action_field_within(&people, &windowed, [0.5, 2.0], &room(), true, &grid, &s);
            assert_eq!(all.potential, within.potential, "resolution {resolution}");
            assert_eq!(all.reliability, within.reliability);
            let skipped = action_field_within(&people, &front, [0.5, 2.0], &room(), true, &grid, &s);
            assert_eq!(skipped.reliability, all.reliability, "the model is not asked outside the window");
        }
    }
}
