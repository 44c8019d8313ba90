//! Pulling a shortened run taut against the obstacles: any-angle string
//! pulling on points, not only on graph nodes.
//!
//! Graph-node shortening ([`crate::shorten`]) can only bend where a node is.
//! The exact shortest path of a disc bends on the obstacles grown by its
//! radius, touching them at exactly r, and often touches two corners where
//! the node path has one bend between them. Each pass visits the bends
//! whose neighbourhood changed; at a bend `p` between `a` and `b`:
//!
//! 1. **Slide**: move `p` along `p -> b` as far as `a` still sees it, then
//!    along `p -> a` as far as `b` sees it (bisection on the sweep test; a
//!    bend that reaches its neighbour is dropped). A bend round one corner
//!    ends where both segments touch it.
//! 2. **Split**: cut the corner, replacing `p` by `u` on `p -> a` and `v`
//!    on `p -> b` at the largest equal distance for which `u -> v` sweeps
//!    free, when that saves at least [`MIN_GAIN`] of the run's length.
//!    Where the shortest path touches two corners the two new bends slide
//!    onto them in the next passes; round a grown disc or rounded corner
//!    repeated cuts give a polygon circumscribing the arc.
//!
//! Every new segment passes the sweep test for the footprint grown by
//! [`MARGIN`] (a sub-segment of a swept-free segment is swept free), every
//! new bend the footprint test, and every step shortens the run, so the
//! result is as safe as the input, stays so when the report rounds it to
//! micrometres, and is never longer. The work per pass is linear in the bends, each bend costs a few
//! sweep tests when it is already tight and a bisection when it moves, and
//! the passes are bounded, so the cost grows with the path, not the map.

use actgraph_geometry::{Footprint, ObstacleSet, Point, Shape, Vector};

/// A cut (split) must save at least this fraction of the run's length.
/// It bounds the bends of an arc: round a grown disc the cuts stop at
/// pieces of roughly `(16 MIN_GAIN L / r)^(1/3)` radians, which lengthen the
/// arc by about a twelfth of that squared (0.1-0.5 % of the arc).
pub const MIN_GAIN: f64 = 1e-4;

/// Bisection resolution as a fraction of the run's length.
pub const RESOLUTION: f64 = 1e-5;

/// Passes over the bends at most.
pub const MAX_PASSES: usize = 24;

/// How much the footprint is grown for the new segments and bends
/// (metres): more than the micrometre rounding of a reported step moves it
/// (`strategy::round6`, at most 0.71 µm), so the steps as reported still
/// sweep free. Graph edges and nodes keep `CORNER_EPSILON` (1 µm) the same way.
pub const MARGIN: f64 = 1e-6;

/// `footprint` grown by `by`: a disc by its radius, another shape by
/// moving the edges of its convex hull outwards (the swept test uses the
/// hull), which contains every point within `by` of the hull.
fn grown(footprint: &Footprint, by: f64) -> Footprint {
    let shape = match footprint.shape() {
        Shape::Circle(r) => Shape::Circle(r + by),
        _ => {
            let hull = footprint.local_hull();
            let n = hull.len();
            let outward = |a: &Point, b: &Point| {
                let e = (*b - *a).normalize();
                Vector::new(e.y, -e.x)
            };
            Shape::Polygon(
                (0..n)
                    .map(|i| {
                        let (p, v, q) = (&hull[(i + n - 1) % n], &hull[i], &hull[(i + 1) % n]);
                        let (n1, n2) = (outward(p, v), outward(v, q));
                        // the corner of the two moved edges (hull corners turn < 180°)
                        let o = v + (n1 + n2) * (by / (1.0 + n1.dot(&n2)));
                        [o.x, o.y]
                    })
                    .collect(),
            )
        }
    };
    Footprint::new(shape).unwrap_or_else(|_| footprint.clone())
}

/// What the pulling may touch.
struct Free<'a> {
    obstacles: &'a ObstacleSet,
    /// The footprint grown by [`MARGIN`].
    footprint: Footprint,
}

impl Free<'_> {
    /// The footprint sweeps `a -> b` without touching anything.
    fn segment(&self, a: &Point, b: &Point) -> bool {
        self.obstacles.sweep_free(a, b, &self.footprint)
    }

    /// The footprint may stand (and turn) at `p`: for a disc the sweep of
    /// a segment ending there says it already; other footprints turn in
    /// their circumscribed disc at a bend, as at a graph node.
    fn bend(&self, p: &Point) -> bool {
        self.footprint.is_circle() || self.obstacles.footprint_collision(p, &self.footprint).is_none()
    }
}

/// The largest `x` in `[lo, hi]`, to `res`, for which `ok(x)` holds, found
/// by bisection after trying `hi` and `lo`; `None` when `ok(lo)` fails.
fn largest(lo: f64, hi: f64, res: f64, mut ok: impl FnMut(f64) -> bool) -> Option<f64> {
    if ok(hi) {
        return Some(hi);
    }
    if lo >= hi || !ok(lo) {
        return None;
    }
    let (mut lo, mut hi) = (lo, hi);
    while hi - lo > res {
        let mid = 0.5 * (lo + hi);
        if ok(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(lo)
}

/// What visiting one bend did.
enum Visit {
    /// Nothing (moves below the resolution are not made).
    Kept,
    /// The bend is not needed: its neighbours see each other.
    Dropped,
    /// The bend moved.
    Moved(Point),
    /// The bend became two.
    Split(Point, Point),
}

/// Slides `p` towards `to` as far as `from` sees it (and the footprint may
/// stand there). `None`: it reaches `to`.
fn slide(from: &Point, p: &Point, to: &Point, res: f64, free: &Free<'_>) -> Option<Point> {
    let along = *to - *p;
    let len = along.norm();
    if len <= res {
        return Some(*p);
    }
    let at = |s: f64| *p + along * (s / len);
    match largest(res, len, res, |s| {
        let q = at(s);
        free.bend(&q) && free.segment(from, &q)
    }) {
        Some(s) if s >= len => None,
        Some(s) => Some(at(s)),
        None => Some(*p),
    }
}

fn visit(a: &Point, p: &Point, b: &Point, res: f64, min_gain: f64, split: bool, free: &Free<'_>) -> Visit {
    let Some(q) = slide(a, p, b, res, free) else { return Visit::Dropped };
    let Some(q) = slide(b, &q, a, res, free) else { return Visit::Dropped };
    let moved = (q - *p).norm() > res;
    let (da, db) = ((*a - q).norm(), (*b - q).norm());
    if split && da > res && db > res {
        let (ua, ub) = ((*a - q) / da, (*b - q) / db);
        // cutting at depth d saves d (2 - |ua - ub|)
        let per_depth = 2.0 - (ua - ub).norm();
        let reach = da.min(db);
        if per_depth * reach >= min_gain {
            let d0 = min_gain / per_depth;
            let cut = |d: f64| (q + ua * d, q + ub * d);
            let depth = largest(d0, reach, res, |d| {
                let (u, v) = cut(d);
                free.bend(&u) && free.bend(&v) && free.segment(&u, &v)
            });
            if let Some(d) = depth {
                let (u, v) = cut(d);
                return match (d >= da - res, d >= db - res) {
                    // u is a itself or v is b itself: one bend remains
                    (true, _) => Visit::Moved(v),
                    (_, true) => Visit::Moved(u),
                    _ => Visit::Split(u, v),
                };
            }
        }
    }
    if moved { Visit::Moved(q) } else { Visit::Kept }
}

/// Pulls `path` taut (first and last point kept): slides, drops and splits
/// its bends while that shortens it, every new segment swept free for
/// `footprint` grown by [`MARGIN`] in `obstacles`. The input's segments
/// must be swept free.
pub fn pull_taut(path: &mut Vec<Point>, obstacles: &ObstacleSet, footprint: &Footprint) {
    if path.len() < 3 {
        return;
    }
    let total: f64 = path.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    if !(total > 0.0 && total.is_finite()) {
        return;
    }
    let free = Free { obstacles, footprint: grown(footprint, MARGIN) };
    let (res, min_gain) = (RESOLUTION * total, MIN_GAIN * total);
    // splits stop at this many points (a guard: arcs end at far fewer)
    let cap = 4 * path.len() + 64;
    let mut dirty = vec![true; path.len()];
    for _ in 0..MAX_PASSES {
        if !dirty.iter().any(|d| *d) {
            break;
        }
        let n = path.len();
        let mut out = Vec::with_capacity(n + 8);
        let mut out_dirty = Vec::with_capacity(n + 8);
        out.push(path[0]);
        out_dirty.push(false);
        // the bend just before changed: visit this one in the same pass
        let mut left_changed = false;
        for i in 1..n - 1 {
            let p = path[i];
            if !(dirty[i] || left_changed) {
                out.push(p);
                out_dirty.push(false);
                continue;
            }
            let a = *out.last().expect("the first point");
            let split = out.len() + (n - i) < cap;
            left_changed = true;
            match visit(&a, &p, &path[i + 1], res, min_gain, split, &free) {
                Visit::Kept => {
                    out.push(p);
                    out_dirty.push(false);
                    left_changed = false;
                }
                Visit::Dropped => {
                    *out_dirty.last_mut().expect("the first point") = true;
                }
                Visit::Moved(q) => {
                    *out_dirty.last_mut().expect("the first point") = true;
                    out.push(q);
                    out_dirty.push(false);
                }
                Visit::Split(u, v) => {
                    *out_dirty.last_mut().expect("the first point") = true;
                    out.extend([u, v]);
                    out_dirty.extend([true, true]);
                }
            }
        }
        out.push(path[n - 1]);
        out_dirty.push(false);
        // the first and last points never move
        out_dirty[0] = false;
        *path = out;
        dirty = out_dirty;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use actgraph_geometry::{Aabb, Obstacle, ObstacleKind, PlacedShape};

    fn length(path: &[Point]) -> f64 {
        path.windows(2).map(|w| (w[1] - w[0]).norm()).sum()
    }

    fn set(obstacles: Vec<Obstacle>) -> ObstacleSet {
        ObstacleSet::new(obstacles, Some(Aabb::new(Point::new(0.0, 0.0), Point::new(10.0, 10.0))), None, 1.0)
    }

    fn rect(name: &str, x0: f64, y0: f64, x1: f64, y1: f64) -> Obstacle {
        let vertices = vec![Point::new(x0, y0), Point::new(x1, y0), Point::new(x1, y1), Point::new(x0, y1)];
        Obstacle::new(name, ObstacleKind::Object, PlacedShape::Polygon { vertices })
    }

    fn assert_swept(path: &[Point], set: &ObstacleSet, fp: &Footprint) {
        for w in path.windows(2) {
            assert!(set.sweep_free(&w[0], &w[1], fp), "{:?} -> {:?} collides", w[0], w[1]);
        }
    }

    /// The shortest path touches several corners, the input bends once
    /// above them (as test_world's counter0_left -> kitchen did in
    /// pyrobosim): the result runs over every corner.
    #[test]
    fn one_bend_over_several_corners_becomes_several() {
        // two walls from the floor; for a point robot the shortest path from
        // (1, 1) to (9, 1) runs over (3, 5), (4, 5) and (7, 4)
        let s = set(vec![rect("a", 3.0, 0.0, 4.0, 5.0), rect("b", 6.0, 0.0, 7.0, 4.0)]);
        let fp = Footprint::circle(1e-3).unwrap();
        let mut path = vec![Point::new(1.0, 1.0), Point::new(4.5, 9.0), Point::new(9.0, 1.0)];
        assert_swept(&path, &s, &fp);
        let before = length(&path);
        pull_taut(&mut path, &s, &fp);
        assert_swept(&path, &s, &fp);
        let corners = [
            Point::new(1.0, 1.0),
            Point::new(3.0, 5.0),
            Point::new(4.0, 5.0),
            Point::new(7.0, 4.0),
            Point::new(9.0, 1.0),
        ];
        let exact = length(&corners);
        let got = length(&path);
        assert!(got < before - 1.0, "{got} from {before}");
        assert!(got >= exact - 1e-9 && got <= exact * (1.0 + 1e-3), "{got} vs exact {exact}: {path:?}");
        assert_eq!((path[0], *path.last().unwrap()), (Point::new(1.0, 1.0), Point::new(9.0, 1.0)));
    }

    /// Round a disc the result follows the grown disc: tangents plus arc.
    #[test]
    fn wraps_a_disc_close_to_tangents_and_arc() {
        let (rc, r) = (1.0, 0.25);
        let disc = Obstacle::new(
            "disc",
            ObstacleKind::Object,
            PlacedShape::Circle { center: Point::new(5.0, 5.0), radius: rc },
        );
        let s = set(vec![disc]);
        let fp = Footprint::circle(r).unwrap();
        // from (2, 5) to (8, 5) over the top, via one bend high above
        let mut path = vec![Point::new(2.0, 5.0), Point::new(5.0, 7.5), Point::new(8.0, 5.0)];
        assert_swept(&path, &s, &fp);
        pull_taut(&mut path, &s, &fp);
        assert_swept(&path, &s, &fp);
        // closed form: two tangents and the arc between the tangent points
        let (grown, d) = (rc + r, 3.0);
        let tangent = (d * d - grown * grown).sqrt();
        let arc = grown * (std::f64::consts::PI - 2.0 * (grown / d).acos());
        let exact = 2.0 * tangent + arc;
        let got = length(&path);
        assert!(got >= exact - 1e-9 && got <= exact * (1.0 + 1e-3), "{got} vs exact {exact}");
        assert!(path.len() <= 40, "{} points", path.len());
    }

    /// A grown box contains every point within the margin of the box.
    #[test]
    fn grown_box_keeps_the_margin() {
        let fp = Footprint::new(Shape::Box([0.6, 0.4])).unwrap();
        let g = grown(&fp, 0.01);
        let hull = g.local_hull();
        assert_eq!(hull.len(), 4);
        for p in hull {
            assert!((p.x.abs() - 0.31).abs() < 1e-12 && (p.y.abs() - 0.21).abs() < 1e-12, "{p:?}");
        }
        assert!((grown(&Footprint::circle(0.2).unwrap(), 0.01).radius() - 0.21).abs() < 1e-15);
    }

    /// A straight line of sight drops every bend; a run of two points and
    /// a blocked bend stay as they are.
    #[test]
    fn drops_bends_without_need_and_keeps_tight_ones() {
        let s = set(vec![]);
        let fp = Footprint::circle(0.2).unwrap();
        let mut path =
            vec![Point::new(1.0, 1.0), Point::new(3.0, 4.0), Point::new(5.0, 2.0), Point::new(8.0, 8.0)];
        pull_taut(&mut path, &s, &fp);
        assert_eq!(path, vec![Point::new(1.0, 1.0), Point::new(8.0, 8.0)]);
        let mut two = vec![Point::new(1.0, 1.0), Point::new(2.0, 1.0)];
        pull_taut(&mut two, &s, &fp);
        assert_eq!(two.len(), 2);
        // round the corner (5, 5) of a box on the circumscribed square:
        // no slide and no cut worth MIN_GAIN of the run
        let b = set(vec![rect("box", 3.0, 5.0, 5.0, 7.0)]);
        let r = 1e-3;
        let fp = Footprint::circle(r).unwrap();
        let rp = r * (1.0 + 1e-6);
        let mut tight =
            vec![Point::new(2.0, 5.0 - rp), Point::new(5.0 + rp, 5.0 - rp), Point::new(5.0 + rp, 8.0)];
        assert_swept(&tight, &b, &fp);
        let before = length(&tight);
        pull_taut(&mut tight, &b, &fp);
        assert_swept(&tight, &b, &fp);
        assert_eq!(tight.len(), 3);
        assert!(length(&tight) <= before && length(&tight) > before - 1e-4, "{tight:?}");
    }
}
