//! `ObstacleSet::capsule_free` and `ObstacleSet::sweep_free` against dense
//! sampling along the segment and an exact segment distance.

use crate::rooms::{Room, arb_fraction, arb_room, at};
use actgraph_geometry::{Footprint, Point, Pose2, Shape};
use proptest::prelude::*;

/// Samples along `ab`, endpoints included.
fn samples(a: &Point, b: &Point, n: usize) -> impl Iterator<Item = Point> {
    let (a, b) = (*a, *b);
    (0..=n).map(move |i| a + (b - a) * (i as f64 / n as f64))
}

/// A segment as the fractions of the room's side of its two ends.
type Segment = ((f64, f64), (f64, f64));

/// A segment of the room: either random, or short around a random point
/// (many short sweeps start near obstacles, like graph edges).
fn arb_segment() -> impl Strategy<Value = Segment> {
    prop_oneof![
        (arb_fraction(), arb_fraction()),
        (arb_fraction(), (-0.08..0.08f64, -0.08..0.08f64)).prop_map(|(a, d)| (a, (a.0 + d.0, a.1 + d.1))),
    ]
}

fn check_capsules(room: &Room, segs: &[Segment], r: f64) -> Result<(), TestCaseError> {
    let set = room.set();
    for &(fa, fb) in segs {
        let (a, b) = (at(room, fa), at(room, fb));
        let free = set.capsule_free(&a, &b, r);
        let mut worst = f64::INFINITY;
        for q in samples(&a, &b, 200) {
            let c = room.brute_clearance(&q);
            worst = worst.min(c);
            if free {
                prop_assert!(
                    c >= r - 1e-9,
                    "capsule {:?}-{:?} r {} free but {:?} has clearance {}",
                    a,
                    b,
                    r,
                    q,
                    c
                );
            }
        }
        if worst < r - 1e-6 {
            prop_assert!(!free, "a sample of {:?}-{:?} has clearance {} < r {}", a, b, worst, r);
        }
        // exact: the capsule is free iff the segment keeps more than r from everything
        let exact = room.segment_clearance(&a, &b);
        if (exact - r).abs() > 1e-9 {
            prop_assert_eq!(free, exact > r, "{:?}-{:?} r {}: exact segment clearance {}", a, b, r, exact);
        }
        // and right at the decision: radii just below and just above the clearance
        if exact > 0.02 && exact < 1e3 {
            for delta in [1e-7, 1e-5, 1e-3] {
                prop_assert!(
                    set.capsule_free(&a, &b, exact - delta),
                    "{:?}-{:?}: clearance {} but r - {} blocked",
                    a,
                    b,
                    exact,
                    delta
                );
                prop_assert!(
                    !set.capsule_free(&a, &b, exact + delta),
                    "{:?}-{:?}: clearance {} but r + {} free",
                    a,
                    b,
                    exact,
                    delta
                );
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// `capsule_free` agrees with dense sampling and the exact segment distance.
    #[test]
    fn capsule_free_agrees_with_sampling(
        room in arb_room(None),
        segs in prop::collection::vec(arb_segment(), 16),
        r in 0.05..0.5f64,
    ) {
        check_capsules(&room, &segs, r)?;
    }

    /// The same with an occupancy grid in the set.
    #[test]
    fn capsule_free_with_grid_agrees_with_sampling(
        room in arb_room(Some(true)),
        segs in prop::collection::vec(arb_segment(), 8),
        r in 0.05..0.5f64,
    ) {
        check_capsules(&room, &segs, r)?;
    }

    /// A free sweep of a box (or convex polygon) footprint means the footprint,
    /// placed at samples along the segment facing along it, meets nothing;
    /// and a footprint that overlaps something at a sample means the sweep
    /// is not free (for a convex footprint the swept hull is exactly the
    /// union of the placed footprints).
    #[test]
    fn sweep_free_box_implies_sampled_footprints_free(
        room in arb_room(None),
        grid_room in arb_room(Some(true)),
        use_grid in any::<bool>(),
        size in (0.15..0.8f64, 0.15..0.8f64),
        offset in (-0.1..0.1f64, -0.05..0.05f64),
        segs in prop::collection::vec(arb_segment(), 12),
    ) {
        let room = if use_grid { grid_room } else { room };
        let set = room.set();
        let (sx, sy) = size;
        // the box centred on the robot origin, and the same box moved off it (a polygon)
        let local = |shift: (f64, f64), shrink: f64| -> Vec<Point> {
            let (hx, hy) = (0.5 * sx - shrink, 0.5 * sy - shrink);
            [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)]
                .iter()
                .map(|&(x, y)| Point::new(x + shift.0, y + shift.1))
                .collect()
        };
        let cases = [
            ((0.0, 0.0), Footprint::new(Shape::Box([sx, sy])).unwrap()),
            (offset, Footprint::new(Shape::Polygon(local(offset, 0.0).iter().map(|p| [p.x, p.y]).collect())).unwrap()),
        ];
        for (shift, fp) in &cases {
            for &(fa, fb) in &segs {
                let (a, b) = (at(&room, fa), at(&room, fb));
                let d = b - a;
                let yaw = if d.norm() > 1e-12 { d.y.atan2(d.x) } else { 0.0 };
                let free = set.sweep_free(&a, &b, fp);
                let mut overlapping = false;
                for q in samples(&a, &b, 64) {
                    let pose = Pose2::new(q.x, q.y, yaw);
                    let place = |shrink: f64| -> Vec<Point> {
                        local(*shift, shrink).iter().map(|p| pose.transform_point(p)).collect()
                    };
                    if free {
                        prop_assert!(
                            !room.convex_meets(&place(1e-9)),
                            "{:?}: sweep {:?}-{:?} is free but the footprint at {:?} meets something",
                            fp.shape(), a, b, q
                        );
                    }
                    overlapping |= room.convex_meets(&place(1e-6));
                }
                if overlapping {
                    prop_assert!(!free, "{:?} overlaps something along {:?}-{:?} but the sweep is free", fp.shape(), a, b);
                }
            }
        }
    }
}

/// The area a box of half sizes `(hx, hy)`, centred on the robot, sweeps
/// from `a` to `b` facing along the move: a rectangle.
fn swept_rectangle(a: &Point, b: &Point, hx: f64, hy: f64) -> Vec<Point> {
    let d = b - a;
    let len = d.norm();
    let yaw = if len > 1e-12 { d.y.atan2(d.x) } else { 0.0 };
    let pose = Pose2::new(a.x, a.y, yaw);
    [(-hx, -hy), (len + hx, -hy), (len + hx, hy), (-hx, hy)]
        .iter()
        .map(|&(x, y)| pose.transform_point(&Point::new(x, y)))
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Right at the decision: the box footprint is scaled to where its swept
    /// rectangle first touches something (bisection on the brute force);
    /// slightly smaller must sweep free, slightly larger must not.
    #[test]
    fn sweep_free_box_decides_at_the_exact_boundary(
        room in arb_room(None),
        grid_room in arb_room(Some(true)),
        use_grid in any::<bool>(),
        aspect in 0.3..3.0f64,
        segs in prop::collection::vec(arb_segment(), 6),
    ) {
        let room = if use_grid { grid_room } else { room };
        let set = room.set();
        let (ux, uy) = (0.5 * aspect.sqrt(), 0.5 / aspect.sqrt());
        for &(fa, fb) in &segs {
            let (a, b) = (at(&room, fa), at(&room, fb));
            let meets = |k: f64| room.convex_meets(&swept_rectangle(&a, &b, k * ux, k * uy));
            let (mut lo, mut hi) = (1e-3, 2.0);
            if meets(lo) || !meets(hi) {
                continue;
            }
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if meets(mid) { hi = mid } else { lo = mid }
            }
            let fp = |k: f64| Footprint::new(Shape::Box([2.0 * k * ux, 2.0 * k * uy])).unwrap();
            let k = 0.5 * (lo + hi);
            prop_assert!(set.sweep_free(&a, &b, &fp(k * (1.0 - 1e-6))), "{:?}-{:?}: box {} (just below contact) blocked", a, b, k);
            prop_assert!(!set.sweep_free(&a, &b, &fp(k * (1.0 + 1e-6))), "{:?}-{:?}: box {} (just above contact) free", a, b, k);
        }
    }
}
