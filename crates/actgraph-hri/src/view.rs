//! Who fits into the camera's view, and from where (issue 10, item 6).
//!
//! The dissertation's field (eq. 4.11) knows nothing of the camera: its
//! minimum can lie where two people are 88 deg apart, which a 58 deg camera
//! cannot hold at once, so the loop turned from one to the other for ever.
//! Here the people's bearings from a position are summed up by their
//! smallest enclosing arc ([`enclosing_arc`]): everyone is in view together
//! exactly when the arc is no wider than the field of view and the camera
//! faces its bisector. [`ViewMap`] holds the arc's width and the farthest
//! person's distance for every cell of the field's grid (once per run: the
//! people's positions do not change), so that the destination can be the
//! field's minimum among the cells from which everyone fits
//! (`docs/hri.md`, "Seeing everyone at once").

use crate::field::FieldGrid;
use actgraph_geometry::Point;
use actgraph_geometry::pose::normalize_angle;
use std::f64::consts::TAU;

/// The smallest arc of directions that holds a set of bearings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arc {
    /// Its width (rad, in `[0, 2 pi)`).
    pub width: f64,
    /// The direction of its middle (rad, in `(-pi, pi]`).
    pub bisector: f64,
}

/// The smallest arc holding every direction from `from` to `points` (`None`
/// without points): the complement of the largest gap between consecutive
/// bearings around the circle. A point at `from` itself counts as bearing 0.
pub fn enclosing_arc(from: &Point, points: &[Point]) -> Option<Arc> {
    let mut b: Vec<f64> = points.iter().map(|p| (p.y - from.y).atan2(p.x - from.x)).collect();
    arc_of_bearings(&mut b)
}

/// [`enclosing_arc`] of bearings (rad, any order; sorted in place).
pub fn arc_of_bearings(b: &mut [f64]) -> Option<Arc> {
    if b.is_empty() {
        return None;
    }
    b.sort_by(f64::total_cmp);
    let n = b.len();
    // the gap after bearing i (to the next one around the circle)
    let gap = |i: usize| if i + 1 < n { b[i + 1] - b[i] } else { b[0] + TAU - b[n - 1] };
    let g = (0..n).max_by(|&x, &y| gap(x).total_cmp(&gap(y))).expect("not empty");
    let width = (TAU - gap(g)).max(0.0);
    let start = b[(g + 1) % n];
    Some(Arc { width, bisector: normalize_angle(start + 0.5 * width) })
}

/// For every cell of a grid: the width of the people's enclosing arc seen
/// from the cell centre and the distance to the farthest person.
#[derive(Debug, Clone)]
pub struct ViewMap {
    grid: FieldGrid,
    width: Vec<f32>,
    farthest: Vec<f32>,
}

/// Grids with at least this many cells are computed on all cores.
const PARALLEL_MIN_CELLS: usize = crate::field::PARALLEL_MIN_CELLS;

impl ViewMap {
    /// The map of `people`'s positions over `grid` (rows on all cores for
    /// large grids; the result does not depend on it).
    pub fn compute(grid: &FieldGrid, people: &[Point]) -> Self {
        use rayon::prelude::*;
        let n = grid.len();
        let (mut width, mut farthest) = (vec![0f32; n], vec![0f32; n]);
        let row = |j: usize, w: &mut [f32], f: &mut [f32]| {
            let mut b = Vec::with_capacity(people.len());
            for (i, (w, f)) in w.iter_mut().zip(f.iter_mut()).enumerate() {
                let c = grid.center(i, j);
                b.clear();
                b.extend(people.iter().map(|p| (p.y - c.y).atan2(p.x - c.x)));
                *w = arc_of_bearings(&mut b).map_or(0.0, |a| a.width as f32);
                *f = people.iter().map(|p| (p - c).norm()).fold(0.0, f64::max) as f32;
            }
        };
        let gw = grid.width;
        if n >= PARALLEL_MIN_CELLS {
            width.par_chunks_mut(gw).zip(farthest.par_chunks_mut(gw)).enumerate().for_each(|(j, (w, f))| {
                row(j, w, f);
            });
        } else {
            for (j, (w, f)) in width.chunks_mut(gw).zip(farthest.chunks_mut(gw)).enumerate() {
                row(j, w, f);
            }
        }
        Self { grid: *grid, width, farthest }
    }

    /// The grid.
    pub fn grid(&self) -> &FieldGrid {
        &self.grid
    }

    /// The enclosing arc's width (rad) per cell, row-major.
    pub fn width(&self) -> &[f32] {
        &self.width
    }

    /// The farthest person's distance (m) per cell, row-major.
    pub fn farthest(&self) -> &[f32] {
        &self.farthest
    }

    /// Whether everyone fits from cell `k`: arc at most `max_width` wide and
    /// nobody beyond `max_range`.
    pub fn fits(&self, k: usize, max_width: f64, max_range: f64) -> bool {
        f64::from(self.width[k]) <= max_width && f64::from(self.farthest[k]) <= max_range
    }

    /// `clearance` (per cell, the obstacle potential's) where everyone fits
    /// ([`ViewMap::fits`]), minus infinity elsewhere: the mask of
    /// [`crate::Field::min_where`].
    pub fn clearance_in_view(&self, clearance: &[f32], max_width: f64, max_range: f64) -> Vec<f32> {
        clearance
            .iter()
            .enumerate()
            .map(|(k, &c)| if self.fits(k, max_width, max_range) { c } else { f32::NEG_INFINITY })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use actgraph_geometry::Aabb;
    use std::f64::consts::PI;

    fn p(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    #[test]
    fn arcs_of_simple_sets() {
        assert_eq!(enclosing_arc(&p(0.0, 0.0), &[]), None);
        let a = enclosing_arc(&p(0.0, 0.0), &[p(1.0, 1.0)]).unwrap();
        assert!(a.width.abs() < 1e-12 && (a.bisector - PI / 4.0).abs() < 1e-12, "{a:?}");
        // two people 90 deg apart, straight ahead and to the left
        let a = enclosing_arc(&p(0.0, 0.0), &[p(0.0, 2.0), p(3.0, 0.0)]).unwrap();
        assert!((a.width - PI / 2.0).abs() < 1e-12 && (a.bisector - PI / 4.0).abs() < 1e-12, "{a:?}");
        // across the +-pi seam: bearings 170 and -170 deg, 20 deg apart, facing pi
        let d = |deg: f64| p(deg.to_radians().cos(), deg.to_radians().sin());
        let a = enclosing_arc(&p(0.0, 0.0), &[d(170.0), d(-170.0)]).unwrap();
        assert!((a.width - 20f64.to_radians()).abs() < 1e-9, "{a:?}");
        assert!((a.bisector.abs() - PI).abs() < 1e-9, "{a:?}");
        // people all around: the arc is the circle less the largest gap
        let a = enclosing_arc(&p(0.0, 0.0), &[d(0.0), d(100.0), d(200.0), d(300.0)]).unwrap();
        assert!((a.width - 260f64.to_radians()).abs() < 1e-9, "{a:?}");
    }

    proptest::proptest! {
        /// The arc holds every bearing, and no narrower arc does (brute
        /// force over the arcs starting at each bearing).
        #[test]
        fn arc_is_the_smallest_that_holds_every_bearing(b in proptest::collection::vec(-PI..PI, 1..9)) {
            let a = arc_of_bearings(&mut b.clone()).unwrap();
            for &x in &b {
                proptest::prop_assert!(normalize_angle(x - a.bisector).abs() <= 0.5 * a.width + 1e-9);
            }
            let best = b
                .iter()
                .map(|&s| b.iter().map(|&x| (x - s).rem_euclid(TAU)).fold(0.0, f64::max))
                .fold(f64::INFINITY, f64::min);
            proptest::prop_assert!((best - a.width).abs() < 1e-9, "{best} vs {a:?}");
        }
    }

    #[test]
    fn view_map_matches_the_arc_at_every_cell_and_masks_the_clearance() {
        let grid = FieldGrid::over(&Aabb::new(p(0.0, 0.0), p(4.0, 3.0)), 0.25);
        let people = [p(1.0, 2.5), p(3.0, 2.5), p(2.0, 2.9)];
        let m = ViewMap::compute(&grid, &people);
        assert_eq!(m.grid(), &grid);
        for k in 0..grid.len() {
            let c = grid.center_of(k);
            let a = enclosing_arc(&c, &people).unwrap();
            assert!((f64::from(m.width()[k]) - a.width).abs() < 1e-6);
            let far = people.iter().map(|q| (q - c).norm()).fold(0.0, f64::max);
            assert!((f64::from(m.farthest()[k]) - far).abs() < 1e-6);
        }
        let clear = vec![1.0f32; grid.len()];
        let max = 60f64.to_radians();
        let masked = m.clearance_in_view(&clear, max, 2.5);
        for (k, &v) in masked.iter().enumerate() {
            assert_eq!(v == 1.0, m.fits(k, max, 2.5), "{k}");
        }
        // far from the people's row they fit, right below its middle they do not
        let cell = |x: f64, y: f64| {
            let (i, j) = grid.cell_of(&p(x, y));
            j * grid.width + i
        };
        assert!(m.fits(cell(2.0, 0.1), max, 10.0));
        assert!(!m.fits(cell(2.0, 2.0), max, 10.0));
        // ... unless the range is too short
        assert!(!m.fits(cell(2.0, 0.1), max, 2.0));
    }

    #[test]
    fn parallel_view_map_is_identical() {
        let grid = FieldGrid::over(&Aabb::new(p(0.0, 0.0), p(10.0, 10.0)), 0.05);
        assert!(grid.len() >= PARALLEL_MIN_CELLS);
        let people = [p(1.0, 2.5), p(7.0, 2.5), p(2.0, 8.9), p(5.0, 5.0)];
        let a = ViewMap::compute(&grid, &people);
        // the same rows one by one
        for k in (0..grid.len()).step_by(997) {
            let c = grid.center_of(k);
            let w = enclosing_arc(&c, &people).unwrap().width as f32;
            assert_eq!(a.width()[k].to_bits(), w.to_bits(), "{k}");
        }
    }
}
