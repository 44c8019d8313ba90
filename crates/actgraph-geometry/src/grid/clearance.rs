//! Exact clearance and sweep queries against the blocked cells of a grid,
//! accelerated by a Euclidean distance transform (Felzenszwalb &
//! Huttenlocher, linear time) of the blocked cell centres.
//!
//! The transform gives, per cell, the distance `D` between its centre and
//! the nearest blocked cell centre. For a point `p` in that cell the true
//! distance to the nearest blocked *square* lies in `[D - res*sqrt2, D + res/sqrt2]`,
//! so most queries are decided by the transform alone; only borderline ones
//! look at the individual cells around the point.

use super::OccupancyGrid;
use crate::{Aabb, Point};

/// Clearance queries against a grid's blocked cells (cells outside the grid
/// count as blocked).
#[derive(Debug, Clone)]
pub struct GridClearance {
    grid: OccupancyGrid,
    /// Padded width (grid width + 2); the padding ring is blocked.
    pw: usize,
    ph: usize,
    /// Distance (metres) from each padded cell centre to the nearest blocked centre.
    dist: Vec<f32>,
    /// Boundary cells (blocked, with a free 4-neighbour; outside cells
    /// included) bucketed in squares of [`BUCKET`] cells: the only squares
    /// a free point can be nearest to.
    boundary: Vec<Vec<(i32, i32)>>,
    bw: usize,
}

/// Side of a boundary bucket, in cells.
const BUCKET: i64 = 8;

const SQRT2: f64 = std::f64::consts::SQRT_2;

fn edt_1d(f: &[f64], d: &mut [f64], v: &mut [usize], z: &mut [f64]) {
    let n = f.len();
    let mut k = 0usize;
    v[0] = 0;
    z[0] = f64::NEG_INFINITY;
    z[1] = f64::INFINITY;
    for q in 1..n {
        loop {
            let vk = v[k];
            let s = ((f[q] + (q * q) as f64) - (f[vk] + (vk * vk) as f64)) / (2.0 * (q as f64 - vk as f64));
            if s <= z[k] {
                if k == 0 {
                    v[0] = q;
                    z[0] = f64::NEG_INFINITY;
                    z[1] = f64::INFINITY;
                    break;
                }
                k -= 1;
                continue;
            }
            k += 1;
            v[k] = q;
            z[k] = s;
            z[k + 1] = f64::INFINITY;
            break;
        }
    }
    k = 0;
    for (q, dq) in d.iter_mut().enumerate().take(n) {
        while z[k + 1] < q as f64 {
            k += 1;
        }
        let vk = v[k];
        let diff = q as f64 - vk as f64;
        *dq = diff * diff + f[vk];
    }
}

impl GridClearance {
    /// Builds the distance transform of `grid` (linear in the cell count).
    pub fn new(grid: OccupancyGrid) -> Self {
        let (w, h) = (grid.width(), grid.height());
        let (pw, ph) = (w + 2, h + 2);
        const INF: f64 = 1e20;
        let mut f = vec![INF; pw * ph];
        for py in 0..ph {
            for px in 0..pw {
                if grid.is_blocked(px as i64 - 1, py as i64 - 1) {
                    f[py * pw + px] = 0.0;
                }
            }
        }
        let n = pw.max(ph);
        let (mut col, mut out) = (vec![0.0; n], vec![0.0; n]);
        let (mut v, mut z) = (vec![0usize; n], vec![0.0; n + 1]);
        // columns: on a binary image the 1-D transform is the squared
        // distance to the nearest blocked cell of the column, found by one
        // sweep up and one down (row by row, so memory is read in order)
        let mut near = vec![INF; pw];
        for py in 0..ph {
            let row = &mut f[py * pw..(py + 1) * pw];
            for (d, n) in row.iter_mut().zip(near.iter_mut()) {
                *n = if *d == 0.0 { 0.0 } else { *n + 1.0 };
                *d = *n;
            }
        }
        near.fill(INF);
        for py in (0..ph).rev() {
            let row = &mut f[py * pw..(py + 1) * pw];
            for (d, n) in row.iter_mut().zip(near.iter_mut()) {
                *n = if *d == 0.0 { 0.0 } else { (*n + 1.0).min(*d) };
                *d = *n * *n;
            }
        }
        // rows
        for py in 0..ph {
            col[..pw].copy_from_slice(&f[py * pw..(py + 1) * pw]);
            edt_1d(&col[..pw], &mut out[..pw], &mut v, &mut z);
            f[py * pw..(py + 1) * pw].copy_from_slice(&out[..pw]);
        }
        let res = grid.resolution();
        let dist = f.iter().map(|d2| (d2.sqrt() * res) as f32).collect();
        let bw = (pw as i64 + BUCKET - 1) / BUCKET;
        let bh = (ph as i64 + BUCKET - 1) / BUCKET;
        let mut boundary = vec![Vec::new(); (bw * bh) as usize];
        for iy in -1..=h as i64 {
            for ix in -1..=w as i64 {
                if !grid.is_blocked(ix, iy) {
                    continue;
                }
                let touches_free = [(1, 0), (-1, 0), (0, 1), (0, -1)]
                    .iter()
                    .any(|(dx, dy)| !grid.is_blocked(ix + dx, iy + dy));
                if touches_free {
                    let (bx, by) = ((ix + 1) / BUCKET, (iy + 1) / BUCKET);
                    boundary[(by * bw + bx) as usize].push((ix as i32, iy as i32));
                }
            }
        }
        Self { grid, pw, ph, dist, boundary, bw: bw as usize }
    }

    /// Whether the grid-frame segment `ab` keeps a distance of at least `r`
    /// from every boundary square (exact; endpoints assumed outside blocked cells).
    fn segment_clear_of_boundary(&self, a: &Point, b: &Point, r: f64) -> bool {
        let res = self.grid.resolution();
        let reach = r + res;
        let to_bucket = |v: f64| (((v / res).floor() as i64 + 1).div_euclid(BUCKET)).max(0);
        let bh = self.boundary.len() / self.bw;
        let (bx0, bx1) =
            (to_bucket(a.x.min(b.x) - reach), to_bucket(a.x.max(b.x) + reach).min(self.bw as i64 - 1));
        let (by0, by1) =
            (to_bucket(a.y.min(b.y) - reach), to_bucket(a.y.max(b.y) + reach).min(bh as i64 - 1));
        let near = r + res * std::f64::consts::FRAC_1_SQRT_2;
        for by in by0..=by1 {
            for bx in bx0..=bx1 {
                for &(cx, cy) in &self.boundary[(by as usize) * self.bw + bx as usize] {
                    let c = Point::new((f64::from(cx) + 0.5) * res, (f64::from(cy) + 0.5) * res);
                    if crate::distance::distance_point_segment(&c, a, b) > near {
                        continue;
                    }
                    if segment_square_distance(a, b, i64::from(cx), i64::from(cy), res) < r {
                        return false;
                    }
                }
            }
        }
        true
    }

    /// The grid the queries run against.
    pub fn grid(&self) -> &OccupancyGrid {
        &self.grid
    }

    /// Distance from the centre of cell `(ix, iy)` to the nearest blocked centre.
    fn center_distance(&self, ix: i64, iy: i64) -> f64 {
        let px = (ix + 1).clamp(0, self.pw as i64 - 1) as usize;
        let py = (iy + 1).clamp(0, self.ph as i64 - 1) as usize;
        if ix + 1 != px as i64 || iy + 1 != py as i64 {
            return 0.0;
        }
        f64::from(self.dist[py * self.pw + px])
    }

    /// Distance from a grid-frame point to the square of cell `(ix, iy)`.
    fn distance_to_cell(&self, g: &Point, ix: i64, iy: i64) -> f64 {
        let res = self.grid.resolution();
        let b = Aabb::new(
            Point::new(ix as f64 * res, iy as f64 * res),
            Point::new((ix + 1) as f64 * res, (iy + 1) as f64 * res),
        );
        b.distance_to_point(g)
    }

    /// Exact distance from a grid-frame point to the nearest blocked square
    /// among the cells within `radius` of it, or `radius` if there is none.
    fn local_distance(&self, g: &Point, radius: f64) -> f64 {
        let res = self.grid.resolution();
        let x0 = ((g.x - radius) / res).floor() as i64;
        let x1 = ((g.x + radius) / res).floor() as i64;
        let y0 = ((g.y - radius) / res).floor() as i64;
        let y1 = ((g.y + radius) / res).floor() as i64;
        let mut best = radius;
        for iy in y0..=y1 {
            for ix in x0..=x1 {
                if self.grid.is_blocked(ix, iy) {
                    best = best.min(self.distance_to_cell(g, ix, iy));
                }
            }
        }
        best
    }

    /// A fast estimate of [`Self::clearance`] from the distance transform
    /// alone: the distance from `p`'s cell centre to the nearest blocked
    /// cell centre, less half a cell (0 in a blocked cell). It is within one
    /// cell of the exact value; for potential fields, not for collision tests.
    pub fn clearance_estimate(&self, p: &Point) -> f64 {
        let (ix, iy) = self.grid.world_to_cell(p);
        if self.grid.is_blocked(ix, iy) {
            return 0.0;
        }
        (self.center_distance(ix, iy) - 0.5 * self.grid.resolution()).max(0.0)
    }

    /// Exact distance from the map-frame point `p` to the nearest blocked
    /// cell square (0 inside one), capped at `cap`.
    pub fn clearance(&self, p: &Point, cap: f64) -> f64 {
        let res = self.grid.resolution();
        let (ix, iy) = self.grid.world_to_cell(p);
        if self.grid.is_blocked(ix, iy) {
            return 0.0;
        }
        let d = self.center_distance(ix, iy);
        if d - res * SQRT2 >= cap {
            return cap;
        }
        let g = self.grid.to_grid_frame(p);
        let radius = cap.min(d + res / SQRT2 + 1e-9);
        self.local_distance(&g, radius).min(cap)
    }

    /// Whether the capsule of radius `r` around the map-frame segment `ab`
    /// keeps a distance of at least `r` from every blocked square.
    pub fn capsule_free(&self, a: &Point, b: &Point, r: f64) -> bool {
        let res = self.grid.resolution();
        let (ga, gb) = (self.grid.to_grid_frame(a), self.grid.to_grid_frame(b));
        let len = (gb - ga).norm();
        let steps = ((len / (0.5 * res)).ceil() as usize).max(1);
        let h = len / steps as f64;
        let mut borderline = false;
        for i in 0..=steps {
            let t = i as f64 / steps as f64;
            let q = ga + (gb - ga) * t;
            let (ix, iy) = ((q.x / res).floor() as i64, (q.y / res).floor() as i64);
            if self.grid.is_blocked(ix, iy) {
                return false;
            }
            let lower = self.center_distance(ix, iy) - res * SQRT2 - 0.5 * h;
            if lower < r {
                borderline = true;
            }
        }
        // near obstacles: the exact distance to the boundary squares nearby
        !borderline || self.segment_clear_of_boundary(&ga, &gb, r)
    }

    /// Whether the convex map-frame polygon `hull` overlaps no blocked square.
    pub fn convex_free(&self, hull: &[Point]) -> bool {
        let res = self.grid.resolution();
        let g: Vec<Point> = hull.iter().map(|p| self.grid.to_grid_frame(p)).collect();
        let Some(b) = Aabb::from_points(g.iter()) else {
            return true;
        };
        let x0 = (b.min.x / res).floor() as i64;
        let x1 = (b.max.x / res).floor() as i64;
        let y0 = (b.min.y / res).floor() as i64;
        let y1 = (b.max.y / res).floor() as i64;
        for cy in y0..=y1 {
            for cx in x0..=x1 {
                if self.grid.is_blocked(cx, cy) && convex_overlaps_square(&g, cx, cy, res) {
                    return false;
                }
            }
        }
        true
    }
}

fn square_corners(cx: i64, cy: i64, res: f64) -> [Point; 4] {
    let (x0, y0) = (cx as f64 * res, cy as f64 * res);
    [Point::new(x0, y0), Point::new(x0 + res, y0), Point::new(x0 + res, y0 + res), Point::new(x0, y0 + res)]
}

fn segment_square_distance(a: &Point, b: &Point, cx: i64, cy: i64, res: f64) -> f64 {
    let c = square_corners(cx, cy, res);
    let sq = Aabb::new(c[0], c[2]);
    if sq.contains(a) || sq.contains(b) {
        return 0.0;
    }
    (0..4)
        .map(|i| crate::distance::distance_segment_segment(a, b, &c[i], &c[(i + 1) % 4]))
        .fold(f64::INFINITY, f64::min)
}

fn convex_overlaps_square(hull: &[Point], cx: i64, cy: i64, res: f64) -> bool {
    let c = square_corners(cx, cy, res);
    let sq = Aabb::new(c[0], c[2]);
    if hull.iter().any(|p| sq.contains(p)) || c.iter().any(|p| crate::distance::point_in_polygon(p, hull)) {
        return true;
    }
    let n = hull.len();
    (0..n).any(|i| {
        (0..4).any(|k| {
            crate::distance::segments_intersect(&hull[i], &hull[(i + 1) % n], &c[k], &c[(k + 1) % 4])
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{CellState, Pose2};

    fn room(w: usize, h: usize, res: f64) -> OccupancyGrid {
        let mut cells = vec![CellState::Free; w * h];
        for iy in 0..h {
            for ix in 0..w {
                if ix == 0 || iy == 0 || ix == w - 1 || iy == h - 1 {
                    cells[iy * w + ix] = CellState::Occupied;
                }
            }
        }
        // a pillar in the middle
        cells[(h / 2) * w + w / 2] = CellState::Occupied;
        OccupancyGrid::new(w, h, res, Pose2::identity(), cells).unwrap()
    }

    fn brute(c: &GridClearance, p: &Point) -> f64 {
        let g = c.grid().to_grid_frame(p);
        c.local_distance(&g, 100.0)
    }

    #[test]
    fn clearance_matches_brute_force() {
        let g = room(40, 30, 0.1);
        let c = GridClearance::new(g.clone());
        for k in 0..200 {
            let p = Point::new(0.13 + (k as f64 * 0.137) % 3.7, 0.11 + (k as f64 * 0.071) % 2.8);
            let exact = brute(&c, &p);
            let got = c.clearance(&p, 10.0);
            assert!((exact - got).abs() < 1e-9, "at {p:?}: {got} vs {exact}");
        }
    }

    #[test]
    fn estimate_is_within_a_cell() {
        let g = room(40, 30, 0.1);
        let c = GridClearance::new(g);
        for k in 0..200 {
            let p = Point::new(0.13 + (k as f64 * 0.137) % 3.7, 0.11 + (k as f64 * 0.071) % 2.8);
            assert!((c.clearance_estimate(&p) - c.clearance(&p, 10.0)).abs() <= 0.1 + 1e-9);
        }
    }

    #[test]
    fn capsule_through_pillar_is_blocked() {
        let g = room(40, 30, 0.1);
        let c = GridClearance::new(g);
        assert!(!c.capsule_free(&Point::new(0.5, 1.55), &Point::new(3.5, 1.55), 0.2));
        assert!(c.capsule_free(&Point::new(0.5, 0.5), &Point::new(3.5, 0.5), 0.2));
        assert!(!c.capsule_free(&Point::new(0.5, 0.5), &Point::new(3.5, 0.5), 0.45));
    }

    #[test]
    fn convex_query() {
        let g = room(40, 30, 0.1);
        let c = GridClearance::new(g);
        let hull = [Point::new(0.3, 0.3), Point::new(0.8, 0.3), Point::new(0.8, 0.6), Point::new(0.3, 0.6)];
        assert!(c.convex_free(&hull));
        let hull = [Point::new(1.8, 1.3), Point::new(2.2, 1.3), Point::new(2.2, 1.8), Point::new(1.8, 1.8)];
        assert!(!c.convex_free(&hull));
    }
}
