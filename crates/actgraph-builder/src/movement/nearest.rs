//! The nearest nodes of a point, from a bucket grid over a graph's nodes:
//! what linking a query's start and goal to a prepared graph needs, without
//! a pass over every node per query.

use actgraph_geometry::{Aabb, Point};

/// Nodes bucketed in a uniform grid of square cells over their bounding
/// box (about two nodes per cell), for exact `k`-nearest queries in the
/// order [`crate::movement::link_candidates`] uses: by squared distance,
/// then by index.
#[derive(Debug, Clone)]
pub struct NearestNodes {
    /// Corner of cell (0, 0).
    origin: Point,
    /// Side of a cell, metres.
    cell: f64,
    cols: usize,
    rows: usize,
    /// `nodes[start[c]..start[c + 1]]` are cell `c`'s nodes (row-major cells).
    start: Vec<u32>,
    nodes: Vec<u32>,
    /// How many points were bucketed.
    count: usize,
}

/// Cells at most this many per node (a grid over far-apart nodes stays small).
const CELLS_PER_NODE: usize = 4;

impl NearestNodes {
    /// Buckets `points`. Points that are not finite are left out, and an
    /// index with none finite answers nothing ([`NearestNodes::k_nearest`]
    /// then returns None).
    pub fn new(points: &[Point]) -> Self {
        let finite = |p: &Point| p.x.is_finite() && p.y.is_finite();
        let bounds = Aabb::from_points(points.iter().filter(|p| finite(p)));
        let count = points.len();
        let Some(b) = bounds else {
            return Self {
                origin: Point::origin(),
                cell: 1.0,
                cols: 0,
                rows: 0,
                start: vec![0],
                nodes: Vec::new(),
                count,
            };
        };
        let (w, h) = ((b.max.x - b.min.x).max(0.0), (b.max.y - b.min.y).max(0.0));
        let n = points.len().max(1) as f64;
        // about two nodes per cell, and never more cells than CELLS_PER_NODE per node
        let mut cell = (2.0 * w * h / n).sqrt();
        let max_cells = (CELLS_PER_NODE * points.len()).max(1) as f64;
        let fits = |c: f64| c > 0.0 && ((w / c).floor() + 1.0) * ((h / c).floor() + 1.0) <= max_cells;
        if !fits(cell) {
            cell = (w.max(h) / max_cells.sqrt()).max(f64::MIN_POSITIVE);
            while !fits(cell) {
                cell *= 2.0;
            }
        }
        if !(cell.is_finite() && cell > 0.0) {
            cell = 1.0;
        }
        let cols = (w / cell).floor() as usize + 1;
        let rows = (h / cell).floor() as usize + 1;
        let mut index = Self {
            origin: b.min,
            cell,
            cols,
            rows,
            start: vec![0; cols * rows + 1],
            nodes: Vec::new(),
            count,
        };
        let cells: Vec<Option<usize>> = points.iter().map(|p| finite(p).then(|| index.cell_of(p))).collect();
        for c in cells.iter().flatten() {
            index.start[c + 1] += 1;
        }
        for i in 0..cols * rows {
            index.start[i + 1] += index.start[i];
        }
        let mut fill: Vec<u32> = index.start[..cols * rows].to_vec();
        index.nodes = vec![0; index.start[cols * rows] as usize];
        // nodes enter their cells in index order
        for (i, c) in cells.iter().enumerate() {
            if let Some(c) = c {
                index.nodes[fill[*c] as usize] = i as u32;
                fill[*c] += 1;
            }
        }
        index
    }

    /// How many points the index was built from.
    pub fn len(&self) -> usize {
        self.count
    }

    /// Whether it was built from no points.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// The cell of a finite point inside the bounding box (clamped).
    fn cell_of(&self, p: &Point) -> usize {
        let (cx, cy) = self.cell_coords(p);
        let cx = cx.clamp(0, self.cols as i64 - 1) as usize;
        let cy = cy.clamp(0, self.rows as i64 - 1) as usize;
        cy * self.cols + cx
    }

    /// Cell coordinates of `p`, unclamped.
    fn cell_coords(&self, p: &Point) -> (i64, i64) {
        let f = |v: f64, o: f64| {
            let c = ((v - o) / self.cell).floor();
            // far outside: any coordinate beyond the grid behaves the same
            c.clamp(-1e15, 1e15) as i64
        };
        (f(p.x, self.origin.x), f(p.y, self.origin.y))
    }

    /// The `k` nodes of `points` (the points the index was built from)
    /// nearest to `p`, as `(squared distance, index)` sorted by squared
    /// distance then index: exactly the first `k` of all nodes in that
    /// order. None when that cannot be answered from the index alone (fewer
    /// than `k + 1` nodes, a point that is not finite, or `p` not finite):
    /// the caller then orders all nodes.
    pub fn k_nearest(&self, points: &[Point], p: &Point, k: usize) -> Option<Vec<(f64, u32)>> {
        if points.len() != self.count || self.count <= k || k == 0 || self.nodes.len() != self.count {
            return None;
        }
        if !(p.x.is_finite() && p.y.is_finite()) {
            return None;
        }
        let (px, py) = self.cell_coords(p);
        let (cols, rows) = (self.cols as i64, self.rows as i64);
        // the first ring that can meet the grid
        let gap = |v: i64, n: i64| {
            if v < 0 {
                -v
            } else if v >= n {
                v - n + 1
            } else {
                0
            }
        };
        let mut ring = gap(px, cols).max(gap(py, rows));
        let reach_all = (px.max(cols - 1 - px)).max(py.max(rows - 1 - py)).max(0);
        let by_distance = |a: &(f64, u32), b: &(f64, u32)| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1));
        let mut found: Vec<(f64, u32)> = Vec::new();
        loop {
            self.visit_ring(px, py, ring, |i| {
                let d2 = (points[i as usize] - p).norm_squared();
                found.push((d2, i));
            });
            if ring >= reach_all {
                break;
            }
            if found.len() >= k {
                // every node not yet seen is in a cell `ring + 1` or more
                // cells away (Chebyshev), so farther than `ring` cells
                found.select_nth_unstable_by(k - 1, by_distance);
                let kth = found[k - 1].0;
                let bound = ring as f64 * self.cell;
                if kth < bound * bound * (1.0 - 1e-12) {
                    break;
                }
            }
            ring += 1;
        }
        if found.len() < k {
            return None;
        }
        found.select_nth_unstable_by(k - 1, by_distance);
        found.truncate(k);
        found.sort_unstable_by(by_distance);
        Some(found)
    }

    /// Calls `f` with every node of the cells exactly `ring` cells
    /// (Chebyshev) from cell `(px, py)` that lie in the grid.
    fn visit_ring(&self, px: i64, py: i64, ring: i64, mut f: impl FnMut(u32)) {
        let (cols, rows) = (self.cols as i64, self.rows as i64);
        let mut row = |cy: i64, x0: i64, x1: i64| {
            if cy < 0 || cy >= rows {
                return;
            }
            let (x0, x1) = (x0.max(0), x1.min(cols - 1));
            if x0 > x1 {
                return;
            }
            let base = (cy * cols) as usize;
            let (a, b) = (self.start[base + x0 as usize], self.start[base + x1 as usize + 1]);
            for &i in &self.nodes[a as usize..b as usize] {
                f(i);
            }
        };
        if ring == 0 {
            row(py, px, px);
            return;
        }
        row(py - ring, px - ring, px + ring);
        row(py + ring, px - ring, px + ring);
        for cy in (py - ring + 1).max(0)..=(py + ring - 1).min(rows - 1) {
            row(cy, px - ring, px - ring);
            row(cy, px + ring, px + ring);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The order `link_candidates` uses, over every node.
    fn all_nearest(points: &[Point], p: &Point, k: usize) -> Vec<(f64, u32)> {
        let mut order: Vec<(f64, u32)> =
            points.iter().enumerate().map(|(i, q)| ((q - p).norm_squared(), i as u32)).collect();
        order.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        order.truncate(k);
        order
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        /// The index gives exactly the first `k` nodes of the full order,
        /// ties by index included (points on a lattice tie often), for
        /// queries inside, at the edge of and far outside the nodes.
        #[test]
        fn k_nearest_is_the_first_k_of_the_full_order(
            raw in prop::collection::vec((0i32..40, 0i32..40), 2..120),
            lattice in prop::bool::ANY,
            queries in prop::collection::vec((-60.0f64..100.0, -60.0f64..100.0), 1..6),
            k in 1usize..12,
        ) {
            let points: Vec<Point> = raw
                .iter()
                .enumerate()
                .map(|(i, &(x, y))| {
                    if lattice { Point::new(f64::from(x) * 0.5, f64::from(y) * 0.5) }
                    else { Point::new(f64::from(x) * 0.37 + (i as f64 * 0.013) % 0.3, f64::from(y) * 0.41) }
                })
                .collect();
            let index = NearestNodes::new(&points);
            for &(x, y) in &queries {
                let p = Point::new(x * 0.4, y * 0.4);
                match index.k_nearest(&points, &p, k) {
                    Some(got) => prop_assert_eq!(got, all_nearest(&points, &p, k)),
                    None => prop_assert!(points.len() <= k),
                }
            }
        }
    }

    #[test]
    fn degenerate_sets_are_answered_or_declined() {
        // all nodes on one point, on one line, and far apart
        let same = vec![Point::new(1.0, 1.0); 5];
        let line: Vec<Point> = (0..50).map(|i| Point::new(f64::from(i), 0.0)).collect();
        let far = vec![Point::new(0.0, 0.0), Point::new(1e9, 1e9), Point::new(-1e9, 3.0)];
        for pts in [&same, &line, &far] {
            let index = NearestNodes::new(pts);
            for q in [Point::new(0.5, 0.5), Point::new(1e12, -1e12), Point::new(25.2, 3.0)] {
                let got = index.k_nearest(pts, &q, 2).expect("more nodes than k");
                assert_eq!(got, all_nearest(pts, &q, 2));
            }
            assert!(index.k_nearest(pts, &Point::new(f64::NAN, 0.0), 2).is_none());
        }
        let with_nan =
            vec![Point::new(0.0, 0.0), Point::new(f64::NAN, 1.0), Point::new(2.0, 0.0), Point::new(3.0, 0.0)];
        assert!(NearestNodes::new(&with_nan).k_nearest(&with_nan, &Point::new(0.0, 0.0), 2).is_none());
        assert!(NearestNodes::new(&[]).k_nearest(&[], &Point::new(0.0, 0.0), 1).is_none());
    }
}
