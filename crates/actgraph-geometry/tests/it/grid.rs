//! `GridClearance` against brute force over the blocked cells of random grids.

use crate::brute::GridRef;
use crate::rooms::arb_grid;
use actgraph_geometry::{GridClearance, Point};
use proptest::prelude::*;

/// Query points over the grid's extent and up to 0.5 m around it.
fn queries(g: &actgraph_geometry::OccupancyGrid, fractions: &[(f64, f64)]) -> Vec<Point> {
    let e = g.extent().inflated(0.5);
    fractions.iter().map(|&(u, v)| Point::new(e.min.x + u * e.width(), e.min.y + v * e.height())).collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Exact clearance to the blocked squares and the outside, axis-aligned grids.
    #[test]
    fn grid_clearance_equals_brute_force(
        grid in arb_grid(6.0, false),
        fr in prop::collection::vec((0.0..1.0f64, 0.0..1.0f64), 32),
        cap in prop_oneof![Just(1e3), 0.05..1.5f64],
    ) {
        let c = GridClearance::new(grid.clone());
        let reference = GridRef { grid: &grid };
        for p in queries(&grid, &fr) {
            let expected = reference.point_distance(&p).min(cap);
            let got = c.clearance(&p, cap);
            prop_assert!((got - expected).abs() <= 1e-9, "at {:?} cap {}: {} vs brute {}", p, cap, got, expected);
        }
    }

    /// The same with a turned origin.
    #[test]
    fn grid_clearance_with_origin_yaw_equals_brute_force(
        grid in arb_grid(6.0, true),
        fr in prop::collection::vec((0.0..1.0f64, 0.0..1.0f64), 32),
    ) {
        let c = GridClearance::new(grid.clone());
        let reference = GridRef { grid: &grid };
        for p in queries(&grid, &fr) {
            let expected = reference.point_distance(&p);
            let got = c.clearance(&p, 1e3);
            prop_assert!((got - expected).abs() <= 1e-9, "at {:?}: {} vs brute {}", p, got, expected);
        }
    }

    /// Near cell centres and corners (where the distance transform's bounds
    /// are tight) the clearance is still exact.
    #[test]
    fn grid_clearance_exact_near_cell_corners(
        grid in arb_grid(6.0, true),
        cells in prop::collection::vec((0.0..1.0f64, 0.0..1.0f64, 0usize..3), 32),
    ) {
        let c = GridClearance::new(grid.clone());
        let reference = GridRef { grid: &grid };
        let res = grid.resolution();
        for (u, v, kind) in cells {
            let (ix, iy) = ((u * grid.width() as f64) as i64, (v * grid.height() as f64) as i64);
            let centre = grid.cell_center(ix, iy);
            let o = grid.origin();
            let off = match kind {
                0 => actgraph_geometry::Vector::zeros(),
                1 => o.rotate_vector(&actgraph_geometry::Vector::new(0.5 * res - 1e-7, 0.5 * res - 1e-7)),
                _ => o.rotate_vector(&actgraph_geometry::Vector::new(-0.5 * res + 1e-7, 0.5 * res - 1e-7)),
            };
            let p = centre + off;
            let expected = reference.point_distance(&p);
            let got = c.clearance(&p, 1e3);
            prop_assert!((got - expected).abs() <= 1e-9, "at {:?}: {} vs brute {}", p, got, expected);
        }
    }

    /// `GridClearance::capsule_free` against the exact segment distance
    /// (free iff the segment keeps at least `r` from every blocked square).
    #[test]
    fn grid_capsule_free_matches_exact_distance(
        grid in arb_grid(6.0, true),
        segs in prop::collection::vec(((0.0..1.0f64, 0.0..1.0f64), (-0.3..0.3f64, -0.3..0.3f64)), 16),
        r in 0.02..0.4f64,
    ) {
        let c = GridClearance::new(grid.clone());
        let reference = GridRef { grid: &grid };
        for (f, d) in segs {
            let a = queries(&grid, &[f])[0];
            let b = a + actgraph_geometry::Vector::new(d.0 * 4.0, d.1 * 4.0);
            let exact = reference.segment_distance(&a, &b);
            if (exact - r).abs() > 1e-9 {
                prop_assert_eq!(c.capsule_free(&a, &b, r), exact >= r, "{:?}-{:?} r {}: exact {}", a, b, r, exact);
            }
            if exact > 0.02 {
                for delta in [1e-7, 1e-5, 1e-3] {
                    prop_assert!(c.capsule_free(&a, &b, exact - delta), "{:?}-{:?}: exact {} but r - {} blocked", a, b, exact, delta);
                    prop_assert!(!c.capsule_free(&a, &b, exact + delta), "{:?}-{:?}: exact {} but r + {} free", a, b, exact, delta);
                }
            }
        }
    }

    /// The same for long segments (end to end across the grid and around
    /// it), where the walk jumps through open space and tests the squares
    /// near each borderline stretch only.
    #[test]
    fn grid_capsule_free_long_segments_match_exact_distance(
        grid in arb_grid(6.0, true),
        segs in prop::collection::vec(((0.0..1.0f64, 0.0..1.0f64), (0.0..1.0f64, 0.0..1.0f64)), 16),
        r in 0.02..0.4f64,
    ) {
        let c = GridClearance::new(grid.clone());
        let reference = GridRef { grid: &grid };
        for (fa, fb) in segs {
            let ends = queries(&grid, &[fa, fb]);
            let (a, b) = (ends[0], ends[1]);
            let exact = reference.segment_distance(&a, &b);
            if (exact - r).abs() > 1e-9 {
                prop_assert_eq!(c.capsule_free(&a, &b, r), exact >= r, "{:?}-{:?} r {}: exact {}", a, b, r, exact);
            }
            if exact > 0.02 {
                for delta in [1e-7, 1e-3] {
                    prop_assert!(c.capsule_free(&a, &b, exact - delta), "{:?}-{:?}: exact {} but r - {} blocked", a, b, exact, delta);
                    prop_assert!(!c.capsule_free(&a, &b, exact + delta), "{:?}-{:?}: exact {} but r + {} free", a, b, exact, delta);
                }
            }
        }
    }

    /// `GridClearance::convex_free` against a brute-force overlap test.
    #[test]
    fn grid_convex_free_matches_brute_force(
        grid in arb_grid(6.0, true),
        boxes in prop::collection::vec(((0.0..1.0f64, 0.0..1.0f64), (0.02..0.8f64, 0.02..0.8f64), -3.2..3.2f64), 16),
    ) {
        let c = GridClearance::new(grid.clone());
        let reference = GridRef { grid: &grid };
        for (f, (sx, sy), yaw) in boxes {
            let centre = queries(&grid, &[f])[0];
            let pose = actgraph_geometry::Pose2::new(centre.x, centre.y, yaw);
            let quad = |grow: f64| -> Vec<Point> {
                let (hx, hy) = (0.5 * sx + grow, 0.5 * sy + grow);
                [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)].iter().map(|&(x, y)| pose.transform_point(&Point::new(x, y))).collect()
            };
            let free = c.convex_free(&quad(0.0));
            // decided away from touching: the box shrunk / grown by 1e-9
            if free {
                prop_assert!(!reference.convex_meets(&quad(-1e-9)), "box at {:?} free but overlaps", centre);
            } else {
                prop_assert!(reference.convex_meets(&quad(1e-9)), "box at {:?} blocked but meets nothing", centre);
            }
        }
    }
}

/// A grid that is unknown but for a random free patch: the transform covers
/// only the patch's box, and must still give every query's exact answer.
fn arb_patch_grid() -> impl Strategy<Value = actgraph_geometry::OccupancyGrid> {
    use actgraph_geometry::{CellState, OccupancyGrid, Pose2};
    (8usize..48, 8usize..48, 0usize..8, 0usize..8, 1usize..12, 1usize..12, 0.02..0.2f64).prop_flat_map(
        |(w, h, x0, y0, pw, ph, res)| {
            prop::collection::vec(0.0..1.0f64, w * h).prop_map(move |u| {
                let cells = (0..w * h)
                    .map(|i| {
                        let (ix, iy) = (i % w, i / w);
                        let inside = ix >= x0 && ix < x0 + pw && iy >= y0 && iy < y0 + ph;
                        match (inside, u[i] < 0.15) {
                            (true, false) => CellState::Free,
                            (true, true) => CellState::Occupied,
                            (false, _) => CellState::Unknown,
                        }
                    })
                    .collect();
                OccupancyGrid::new(w, h, res, Pose2::new(-0.3, 0.2, 0.0), cells).expect("valid grid")
            })
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The Voronoi sites found with the transform are the grid's own
    /// boundary cell centres, in the same order.
    #[test]
    fn grid_sites_equal_the_boundary_cell_centres(grid in arb_grid(6.0, true)) {
        let c = GridClearance::new(grid.clone());
        let ours: Vec<Point> = c.boundary_cell_centers().collect();
        prop_assert_eq!(ours, grid.boundary_cell_centers());
    }

    /// A free patch inside a large unknown grid: exact clearance everywhere
    /// (the transform is cut to the patch's box) and the same sites.
    #[test]
    fn grid_clearance_of_a_free_patch_equals_brute_force(
        grid in arb_patch_grid(),
        fr in prop::collection::vec((0.0..1.0f64, 0.0..1.0f64), 32),
    ) {
        let c = GridClearance::new(grid.clone());
        let reference = GridRef { grid: &grid };
        for p in queries(&grid, &fr) {
            let expected = reference.point_distance(&p);
            let got = c.clearance(&p, 1e3);
            prop_assert!((got - expected).abs() <= 1e-9, "at {:?}: {} vs brute {}", p, got, expected);
        }
        let ours: Vec<Point> = c.boundary_cell_centers().collect();
        prop_assert_eq!(ours, grid.boundary_cell_centers());
    }
}
