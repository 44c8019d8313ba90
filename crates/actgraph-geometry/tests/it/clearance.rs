//! `ObstacleSet::clearance` and `PlacedShape::distance_to_point` against brute force.

use crate::brute;
use crate::rooms::{arb_fraction, arb_room, arb_shape, at};
use actgraph_geometry::Point;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The clearance is the minimum of the shapes' distances and the wall
    /// distance, capped, at points inside and around the room.
    #[test]
    fn clearance_equals_brute_force_minimum(
        room in arb_room(None),
        queries in prop::collection::vec(arb_fraction(), 24),
        cap in prop_oneof![Just(1e3), 0.05..3.0f64],
    ) {
        let set = room.set();
        for f in queries {
            let p = at(&room, f);
            let expected = room.brute_clearance(&p).min(cap);
            let got = set.clearance(&p, cap);
            prop_assert!((got - expected).abs() <= 1e-12, "at {:?} cap {}: {} vs brute {}", p, cap, got, expected);
        }
    }

    /// The same with an occupancy grid (axis-aligned or turned) in the set.
    #[test]
    fn clearance_with_grid_equals_brute_force_minimum(
        room in arb_room(Some(true)),
        queries in prop::collection::vec(arb_fraction(), 16),
    ) {
        let set = room.set();
        for f in queries {
            let p = at(&room, f);
            let expected = room.brute_clearance(&p);
            let got = set.clearance(&p, 1e3);
            prop_assert!((got - expected).abs() <= 1e-9, "at {:?}: {} vs brute {}", p, got, expected);
        }
    }

    /// Far outside the room (and the broad phase's grid) too.
    #[test]
    fn clearance_far_outside_equals_brute_force(
        room in arb_room(None),
        queries in prop::collection::vec((-30.0..30.0f64, -30.0..30.0f64), 16),
    ) {
        let set = room.set();
        for (x, y) in queries {
            let p = Point::new(x, y);
            let expected = room.brute_clearance(&p).min(1e3);
            let got = set.clearance(&p, 1e3);
            prop_assert!((got - expected).abs() <= 1e-12, "at {:?}: {} vs brute {}", p, got, expected);
        }
    }

    /// `disc_collision` reports nothing exactly when the clearance reaches
    /// the radius, and names an obstacle the disc overlaps.
    #[test]
    fn disc_collision_agrees_with_clearance(
        room in arb_room(Some(false)),
        queries in prop::collection::vec(arb_fraction(), 16),
        r in 0.05..0.6f64,
    ) {
        let set = room.set();
        for f in queries {
            let p = at(&room, f);
            let c = room.brute_clearance(&p);
            if (c - r).abs() < 1e-9 {
                continue;
            }
            if c > 0.02 && c < 1e3 {
                for delta in [1e-7, 1e-5, 1e-3] {
                    prop_assert!(set.disc_collision(&p, c - delta).is_none(), "at {:?}: clearance {} but r - {} collides", p, c, delta);
                    prop_assert!(set.disc_collision(&p, c + delta).is_some(), "at {:?}: clearance {} but r + {} is free", p, c, delta);
                }
            }
            let hit = set.disc_collision(&p, r);
            prop_assert_eq!(hit.is_none(), c > r, "at {:?} r {}: clearance {} but {:?}", p, r, c, hit);
            if let Some(actgraph_geometry::obstacles::Collision::Obstacle(name)) = hit {
                let i: usize = name[1..].parse().unwrap();
                prop_assert!(room.shapes[i].distance_to_point(&p) < r, "{} does not overlap the disc", name);
            }
        }
    }

    /// A set without some obstacles answers as if they were not there.
    #[test]
    fn clearance_without_removed_obstacles(
        room in arb_room(None),
        removed in prop::collection::vec(any::<bool>(), 12),
        queries in prop::collection::vec(arb_fraction(), 16),
        segs in prop::collection::vec((arb_fraction(), arb_fraction()), 8),
    ) {
        let names: Vec<String> =
            (0..room.shapes.len()).filter(|&i| removed[i]).map(|i| format!("o{i}")).collect();
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        let set = room.set().without(&refs);
        let mut kept = room.clone();
        kept.shapes = room.shapes.iter().enumerate().filter(|(i, _)| !removed[*i]).map(|(_, s)| s.clone()).collect();
        prop_assert_eq!(set.obstacles().count(), kept.shapes.len());
        for f in queries {
            let p = at(&room, f);
            let expected = kept.brute_clearance(&p).min(1e3);
            prop_assert!((set.clearance(&p, 1e3) - expected).abs() <= 1e-12, "at {:?}", p);
        }
        for (fa, fb) in segs {
            let (a, b) = (at(&room, fa), at(&room, fb));
            let exact = kept.segment_clearance(&a, &b);
            if (exact - 0.2).abs() > 1e-9 {
                prop_assert_eq!(set.capsule_free(&a, &b, 0.2), exact > 0.2, "{:?}-{:?}", a, b);
            }
        }
    }

    /// `PlacedShape::distance_to_point` agrees with an independent winding
    /// number / segment distance away from the boundary.
    #[test]
    fn shape_distance_matches_independent_reference(
        shape in arb_shape(4.0),
        queries in prop::collection::vec((-1.0..5.0f64, -1.0..5.0f64), 32),
    ) {
        for (x, y) in queries {
            let p = Point::new(x, y);
            let ours = brute::shape_distance(&shape, &p);
            let got = shape.distance_to_point(&p);
            prop_assert!((got - ours).abs() <= 1e-12, "at {:?}: {} vs {} for {:?}", p, got, ours, shape);
        }
    }

    /// Placed polygons are counter-clockwise whatever the written order.
    #[test]
    fn placed_polygons_are_counter_clockwise(shape in arb_shape(4.0)) {
        if let actgraph_geometry::PlacedShape::Polygon { vertices } = &shape {
            prop_assert!(actgraph_geometry::distance::signed_area(vertices) > 0.0);
        }
    }
}
