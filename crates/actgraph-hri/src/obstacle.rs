//! The obstacle shape potential `P^O` (eq. 4.7's reading in `docs/hri.md`):
//! the clearance of every cell centre and `exp(-clearance / decay)`.
//!
//! Computed row by row, once per map and world state. Only the cells that an
//! obstacle can influence are visited: for each row, the span within the
//! cut-off of an obstacle (a circle's disc grown by the cut-off, a polygon's
//! box grown by it, the bands along the walls); every other cell keeps the
//! cut-off and a potential of exactly 0. Distances inside those spans are
//! exact (in `f32`): a circle's per cell, a polygon's edge by edge over the
//! span (vectorised) with its inside test from the row's edge crossings, a
//! map's through an exact distance transform of the blocked cell *squares*
//! ([`MapRows`]) when the field grid is aligned with the map's cells.

use crate::field::FieldGrid;
use crate::settings::ObstacleSettings;
use actgraph_geometry::{GridClearance, ObstacleSet, PlacedShape};

/// The obstacle shape potential `P^O` and the clearance of every cell
/// centre (distance to the nearest obstacle, wall or blocked map cell, 0
/// inside, capped at the cutoff). Computed once per map and world state.
#[derive(Debug, Clone)]
pub struct ObstaclePotential {
    grid: FieldGrid,
    clearance: Vec<f32>,
    potential: Vec<f32>,
    map: MapTerm,
}

/// How the blocked cells of a map entered the clearance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapTerm {
    /// No map.
    None,
    /// Exact: the field's cells are the map's cells (same resolution, no
    /// rotation, origin on a cell corner), distance transform of the
    /// blocked squares.
    Exact,
    /// The map's own distance-transform estimate (within one map cell of
    /// the exact distance): grids that are not aligned with the map.
    Estimate,
}

/// A polygon edge prepared for row-wise distance queries.
#[derive(Debug, Clone, Copy)]
struct Edge {
    ax: f32,
    ay: f32,
    ex: f32,
    ey: f32,
    inv_l2: f32,
    by: f32,
    slope: f32,
}

/// An obstacle prepared for the rows it can influence (`j0..j1`).
#[derive(Debug, Clone)]
struct Prepared {
    j0: usize,
    j1: usize,
    shape: PreparedShape,
}

#[derive(Debug, Clone)]
enum PreparedShape {
    Circle { cx: f32, cy: f32, r: f32 },
    Polygon { edges: Vec<Edge>, x0: f32, x1: f32, y0: f32, y1: f32 },
}

/// Scratch buffers of one row.
#[derive(Debug, Default)]
struct RowScratch {
    d2: Vec<f32>,
    crossings: Vec<f32>,
    /// The cells of the row an obstacle reached (index ranges).
    spans: Vec<(usize, usize)>,
    map: MapScratch,
}

/// Everything the rows share.
struct Rows<'a> {
    grid: &'a FieldGrid,
    xs: Vec<f32>,
    cutoff: f32,
    inv_decay: f32,
    /// Walls: `(x0, x1, y0, y1)` and the cells `..left` / `right..` of
    /// every row within the cutoff of the side walls.
    walls: Option<([f32; 4], usize, usize)>,
    prepared: Vec<Prepared>,
    map: Option<MapRows>,
    estimate: Option<&'a GridClearance>,
}

/// `exp(x)` for `x <= 0` in `f32`, branch-free and vectorisable (relative
/// error below 5e-7 on `[-80, 0]`; `x` is clamped at -87): `2^n e^r` with
/// `n` the nearest integer to `x log2(e)` (by the 1.5 * 2^23 rounding
/// trick), `r = x - n ln 2` in two parts (Cody-Waite) and a degree-7 Taylor
/// polynomial of `e^r` on `|r| <= 0.35`.
#[inline(always)]
pub(crate) fn exp_neg(x: f32) -> f32 {
    const MAGIC: f32 = 12_582_912.0; // 1.5 * 2^23
    const LN2_HI: f32 = 0.693_359_4;
    const LN2_LO: f32 = -2.121_944_4e-4;
    let x = x.max(-87.0);
    let t = x * std::f32::consts::LOG2_E + MAGIC;
    let n = t - MAGIC;
    let r = (x - n * LN2_HI) - n * LN2_LO;
    let p = 1.0
        + r * (1.0
            + r * (0.5
                + r * (1.0 / 6.0
                    + r * (1.0 / 24.0 + r * (1.0 / 120.0 + r * (1.0 / 720.0 + r * (1.0 / 5040.0)))))));
    let ni = (t.to_bits() as i32).wrapping_sub(0x4B40_0000);
    p * f32::from_bits((ni.wrapping_add(127) as u32) << 23)
}

/// The index range of the cells whose centres lie in `[xa, xb]` (one cell
/// of margin on each side; empty when the interval misses the grid).
#[inline]
fn span(x_first: f32, inv_res: f32, n: usize, xa: f32, xb: f32) -> (usize, usize) {
    let lo = ((xa - x_first) * inv_res).floor() - 1.0;
    let hi = ((xb - x_first) * inv_res).ceil() + 2.0;
    let clamp = |v: f32| if v <= 0.0 { 0 } else { (v as usize).min(n) };
    (clamp(lo), clamp(hi))
}

impl Rows<'_> {
    /// Clearance and potential of row `j`.
    fn row(&self, j: usize, clr: &mut [f32], pot: &mut [f32], s: &mut RowScratch) {
        let g = self.grid;
        let y = (g.min[1] + (j as f64 + 0.5) * g.resolution) as f32;
        let cutoff = self.cutoff;
        clr.fill(cutoff);
        s.spans.clear();
        if let Some(([x0, x1, y0, y1], left, right)) = self.walls {
            let wy = (y - y0).min(y1 - y);
            let (a, b) = if wy < cutoff { (clr.len(), clr.len()) } else { (left, right) };
            let wall = |c: &mut f32, x: f32| *c = c.min((x - x0).min(x1 - x).min(wy).max(0.0));
            for (c, &x) in clr[..a].iter_mut().zip(&self.xs[..a]) {
                wall(c, x);
            }
            for (c, &x) in clr[b..].iter_mut().zip(&self.xs[b..]) {
                wall(c, x);
            }
            s.spans.extend([(0, a), (b, clr.len())]);
        }
        let (x_first, inv_res, w) = (self.xs[0], (1.0 / g.resolution) as f32, clr.len());
        for p in &self.prepared {
            if j < p.j0 || j >= p.j1 {
                continue;
            }
            match &p.shape {
                &PreparedShape::Circle { cx, cy, r } => {
                    let dy = y - cy;
                    let reach = r + cutoff;
                    if dy.abs() >= reach {
                        continue;
                    }
                    let hw = (reach * reach - dy * dy).sqrt();
                    let (i0, i1) = span(x_first, inv_res, w, cx - hw, cx + hw);
                    let dy2 = dy * dy;
                    for (c, &x) in clr[i0..i1].iter_mut().zip(&self.xs[i0..i1]) {
                        let dx = x - cx;
                        *c = c.min(((dx * dx + dy2).sqrt() - r).max(0.0));
                    }
                    s.spans.push((i0, i1));
                }
                PreparedShape::Polygon { edges, x0, x1, y0, y1 } => {
                    let dyb = (y0 - y).max(y - y1).max(0.0);
                    if dyb >= cutoff {
                        continue;
                    }
                    let hw = (cutoff * cutoff - dyb * dyb).sqrt();
                    let (i0, i1) = span(x_first, inv_res, w, x0 - hw, x1 + hw);
                    if i0 >= i1 {
                        continue;
                    }
                    let xs = &self.xs[i0..i1];
                    s.d2.clear();
                    s.d2.resize(i1 - i0, f32::INFINITY);
                    s.crossings.clear();
                    for e in edges {
                        let qy = y - e.ay;
                        let qyey = qy * e.ey;
                        for (d, &x) in s.d2.iter_mut().zip(xs) {
                            let t = (((x - e.ax) * e.ex + qyey) * e.inv_l2).clamp(0.0, 1.0);
                            let (dx, dy) = (x - (e.ax + t * e.ex), qy - t * e.ey);
                            *d = d.min(dx * dx + dy * dy);
                        }
                        if (e.ay > y) != (e.by > y) {
                            s.crossings.push(e.ax + (y - e.ay) * e.slope);
                        }
                    }
                    let row = &mut clr[i0..i1];
                    for (c, &d) in row.iter_mut().zip(&s.d2) {
                        *c = c.min(d.sqrt());
                    }
                    // Even-odd: inside where an odd number of crossings lie
                    // at or left of x, i.e. on [s0, s1), [s2, s3), ...
                    s.crossings.sort_unstable_by(f32::total_cmp);
                    for pair in s.crossings.chunks_exact(2) {
                        let a = xs.partition_point(|&x| x < pair[0]);
                        let b = xs.partition_point(|&x| x < pair[1]);
                        row[a..b.max(a)].fill(0.0);
                    }
                    s.spans.push((i0, i1));
                }
            }
        }
        if let Some(m) = &self.map {
            m.row_into(j, clr, &mut s.map);
            s.spans.push((0, clr.len()));
        } else if let Some(gc) = self.estimate {
            for (i, c) in clr.iter_mut().enumerate() {
                if *c > 0.0 {
                    *c = c.min(gc.clearance_estimate(&g.center(i, j)) as f32);
                }
            }
            s.spans.push((0, clr.len()));
        }
        // P^O on the cells reached (merged spans), 0 elsewhere
        pot.fill(0.0);
        s.spans.retain(|&(a, b)| a < b);
        s.spans.sort_unstable();
        let k = -self.inv_decay;
        let mut next = 0;
        for &(a, b) in &s.spans {
            let a = a.max(next);
            if a >= b {
                continue;
            }
            for (p, &c) in pot[a..b].iter_mut().zip(&clr[a..b]) {
                let e = exp_neg(c * k);
                *p = if c < cutoff { e } else { 0.0 };
            }
            next = b;
        }
    }
}

impl ObstaclePotential {
    /// Computes clearance and `P^O` over `grid`. `walls` says whether the
    /// set's bounds are a real wall (virtual bounds add no wall term).
    pub fn compute(set: &ObstacleSet, walls: bool, grid: &FieldGrid, s: &ObstacleSettings) -> Self {
        Self::compute_with(set, walls, grid, s, false)
    }

    /// [`Self::compute`] with the rows spread over the cores (rayon) for
    /// grids of [`crate::field::PARALLEL_MIN_CELLS`] cells or more; the
    /// result is identical.
    pub fn compute_parallel(set: &ObstacleSet, walls: bool, grid: &FieldGrid, s: &ObstacleSettings) -> Self {
        Self::compute_with(set, walls, grid, s, grid.len() >= crate::field::PARALLEL_MIN_CELLS)
    }

    fn compute_with(
        set: &ObstacleSet,
        walls: bool,
        grid: &FieldGrid,
        s: &ObstacleSettings,
        par: bool,
    ) -> Self {
        let cutoff = s.cutoff as f32;
        let (w, h, res) = (grid.width, grid.height, grid.resolution);
        let xs: Vec<f32> = (0..w).map(|i| (grid.min[0] + (i as f64 + 0.5) * res) as f32).collect();
        let row_of = |v: f64| (v - grid.min[1]) / res - 0.5;
        let rows = |lo: f64, hi: f64| {
            let a = (row_of(lo).floor() - 1.0).max(0.0) as usize;
            let b = ((row_of(hi).ceil() + 2.0).max(0.0) as usize).min(h);
            (a.min(h), b)
        };
        let walls = match set.bounds() {
            Some(b) if walls => {
                let (x0, x1) = (b.min.x as f32, b.max.x as f32);
                let left = xs.partition_point(|&x| x - x0 < cutoff);
                let right = xs.partition_point(|&x| x1 - x >= cutoff).max(left);
                Some(([x0, x1, b.min.y as f32, b.max.y as f32], left, right))
            }
            _ => None,
        };
        let prepared = set
            .obstacles()
            .filter_map(|o| {
                let (j0, j1) = rows(o.aabb.min.y - s.cutoff, o.aabb.max.y + s.cutoff);
                if j0 >= j1 {
                    return None;
                }
                let shape = match &o.shape {
                    PlacedShape::Circle { center, radius } => {
                        PreparedShape::Circle { cx: center.x as f32, cy: center.y as f32, r: *radius as f32 }
                    }
                    PlacedShape::Polygon { vertices } => {
                        let n = vertices.len();
                        let edges = (0..n)
                            .map(|k| {
                                let (a, b) = (vertices[k], vertices[(k + 1) % n]);
                                let (ex, ey) = ((b.x - a.x) as f32, (b.y - a.y) as f32);
                                let l2 = ex * ex + ey * ey;
                                Edge {
                                    ax: a.x as f32,
                                    ay: a.y as f32,
                                    ex,
                                    ey,
                                    inv_l2: if l2 > 0.0 { 1.0 / l2 } else { 0.0 },
                                    by: b.y as f32,
                                    slope: if ey != 0.0 { ex / ey } else { 0.0 },
                                }
                            })
                            .collect();
                        PreparedShape::Polygon {
                            edges,
                            x0: o.aabb.min.x as f32,
                            x1: o.aabb.max.x as f32,
                            y0: o.aabb.min.y as f32,
                            y1: o.aabb.max.y as f32,
                        }
                    }
                };
                Some(Prepared { j0, j1, shape })
            })
            .collect();
        let (map, estimate, term) = match set.grid() {
            None => (None, None, MapTerm::None),
            Some(gc) => match MapRows::new(gc, grid, s.cutoff) {
                Some(m) => (Some(m), None, MapTerm::Exact),
                None => (None, Some(gc), MapTerm::Estimate),
            },
        };
        let r = Rows { grid, xs, cutoff, inv_decay: (1.0 / s.decay) as f32, walls, prepared, map, estimate };
        let mut clearance = vec![0.0f32; grid.len()];
        let mut potential = vec![0.0f32; grid.len()];
        if par {
            use rayon::prelude::*;
            clearance
                .par_chunks_mut(w)
                .zip(potential.par_chunks_mut(w))
                .enumerate()
                .for_each_init(RowScratch::default, |sc, (j, (c, p))| r.row(j, c, p, sc));
        } else {
            let mut sc = RowScratch::default();
            for (j, (c, p)) in clearance.chunks_mut(w).zip(potential.chunks_mut(w)).enumerate() {
                r.row(j, c, p, &mut sc);
            }
        }
        Self { grid: *grid, clearance, potential, map: term }
    }

    /// The grid.
    pub fn grid(&self) -> &FieldGrid {
        &self.grid
    }

    /// Clearance of each cell centre (m, capped at the cutoff).
    pub fn clearance(&self) -> &[f32] {
        &self.clearance
    }

    /// `P^O` of each cell (1 inside an obstacle).
    pub fn potential(&self) -> &[f32] {
        &self.potential
    }

    /// How a map's blocked cells entered (exact or the estimate).
    pub fn map_term(&self) -> MapTerm {
        self.map
    }
}

/// The exact distance from each field cell centre to the nearest blocked
/// map cell *square* (cells outside the map are blocked), for a field grid
/// whose cells are the map's cells.
///
/// In cell units, the distance from the centre of cell `(x, y)` to the
/// square of cell `(bx, by)` is `sqrt(G(x - bx) + G(y - by))` with
/// `G(0) = 0` and `G(k) = (|k| - 1/2)^2`, separable like the Euclidean
/// distance transform (Felzenszwalb & Huttenlocher): the column pass is the
/// distance to the nearest blocked cell of the column (`G` grows with `|k|`);
/// the row pass is the lower envelope of the parabolas `F + (x - q)^2` with
/// sources at the half-integer positions `q = m + 1/2` (a blocked column
/// `m` seen from the right, or `m + 1` seen from the left, `F` the smaller
/// column value), together with the cell's own column value. Sources at or
/// beyond the cut-off are left out, so open rows cost almost nothing.
#[derive(Debug, Clone)]
struct MapRows {
    /// Column pass `G` over the region, row-major, `rw` wide.
    col: Vec<f32>,
    rw: usize,
    /// The region's first padded column and row (padded = map index + 1).
    rx0: i64,
    ry0: i64,
    rh: usize,
    /// Field column 0 / row 0 in padded map indices.
    fx0: i64,
    fy0: i64,
    res: f32,
    /// Squared cut-off in cells.
    cap2: f64,
}

#[derive(Debug, Default)]
struct MapScratch {
    q: Vec<f64>,
    f: Vec<f64>,
    z: Vec<f64>,
}

impl MapRows {
    /// The exact transform when `grid` is aligned with the map, else `None`.
    fn new(gc: &GridClearance, grid: &FieldGrid, cutoff: f64) -> Option<Self> {
        let m = gc.grid();
        let res = m.resolution();
        let o = m.origin();
        let aligned_res = (grid.resolution - res).abs() <= 1e-9 * res;
        let fx = (grid.min[0] - o.x) / res;
        let fy = (grid.min[1] - o.y) / res;
        let whole = |v: f64| (v - v.round()).abs() <= 1e-6;
        if !(aligned_res && o.yaw == 0.0 && whole(fx) && whole(fy)) {
            return None;
        }
        let (fx0, fy0) = (fx.round() as i64 + 1, fy.round() as i64 + 1);
        let (pw, ph) = (m.width() as i64 + 2, m.height() as i64 + 2);
        let c = (cutoff / res).ceil() as i64 + 2;
        // The region: the field's cells and `c` around them, within the padded map.
        let rx0 = (fx0 - c).clamp(0, pw);
        let rx1 = (fx0 + grid.width as i64 + c).clamp(0, pw);
        let ry0 = (fy0 - c).clamp(0, ph);
        let ry1 = (fy0 + grid.height as i64 + c).clamp(0, ph);
        let (rw, rh) = ((rx1 - rx0).max(0) as usize, (ry1 - ry0).max(0) as usize);
        let far = (c + 1) as f32;
        let mut col = vec![far; rw * rh];
        let mut near = vec![far; rw];
        for yy in 0..rh {
            let iy = ry0 + yy as i64 - 1;
            let row = &mut col[yy * rw..(yy + 1) * rw];
            for (xx, (v, n)) in row.iter_mut().zip(near.iter_mut()).enumerate() {
                let blocked = m.is_blocked(rx0 + xx as i64 - 1, iy);
                *n = if blocked { 0.0 } else { (*n + 1.0).min(far) };
                *v = *n;
            }
        }
        near.fill(far);
        for yy in (0..rh).rev() {
            let row = &mut col[yy * rw..(yy + 1) * rw];
            for (v, n) in row.iter_mut().zip(near.iter_mut()) {
                *n = if *v == 0.0 { 0.0 } else { (*n + 1.0).min(*v) };
                *v = if *n == 0.0 { 0.0 } else { (*n - 0.5) * (*n - 0.5) };
            }
        }
        let capc = cutoff / res;
        Some(Self { col, rw, rx0, ry0, rh, fx0, fy0, res: res as f32, cap2: capc * capc })
    }

    /// `clr = min(clr, distance to the map's blocked squares)` over field row `j`.
    fn row_into(&self, j: usize, clr: &mut [f32], s: &mut MapScratch) {
        let py = self.fy0 + j as i64;
        let yy = py - self.ry0;
        if yy < 0 || yy >= self.rh as i64 {
            // outside the padded map: blocked
            clr.fill(0.0);
            return;
        }
        let f = &self.col[yy as usize * self.rw..(yy as usize + 1) * self.rw];
        let fv =
            |xx: i64| if xx < 0 || xx >= self.rw as i64 { f64::INFINITY } else { f64::from(f[xx as usize]) };
        // Sources: position q = k - 1/2 (region coordinates) for k = 0..=rw.
        s.q.clear();
        s.f.clear();
        s.z.clear();
        for k in 0..=self.rw as i64 {
            let fk = fv(k - 1).min(fv(k));
            if fk >= self.cap2 {
                continue;
            }
            let q = k as f64 - 0.5;
            loop {
                match (s.q.last(), s.f.last(), s.z.last()) {
                    (Some(&vq), Some(&vf), Some(&zl)) => {
                        let x = ((fk + q * q) - (vf + vq * vq)) / (2.0 * (q - vq));
                        if x <= zl {
                            s.q.pop();
                            s.f.pop();
                            s.z.pop();
                            continue;
                        }
                        s.q.push(q);
                        s.f.push(fk);
                        s.z.push(x);
                    }
                    _ => {
                        s.q.push(q);
                        s.f.push(fk);
                        s.z.push(f64::NEG_INFINITY);
                    }
                }
                break;
            }
        }
        let mut k = 0usize;
        let n = s.q.len();
        for (i, c) in clr.iter_mut().enumerate() {
            let xx = self.fx0 + i as i64 - self.rx0;
            if xx < 0 || xx >= self.rw as i64 {
                *c = 0.0;
                continue;
            }
            let x = xx as f64;
            let mut d2 = fv(xx);
            if n > 0 {
                while k + 1 < n && s.z[k + 1] < x {
                    k += 1;
                }
                let dq = x - s.q[k];
                d2 = d2.min(dq * dq + s.f[k]);
            }
            if d2 < self.cap2 {
                *c = c.min(d2.sqrt() as f32 * self.res);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use actgraph_geometry::{Aabb, CellState, Obstacle, ObstacleKind, OccupancyGrid, Point, Pose2};
    use std::sync::Arc;

    fn boxed(name: &str, cx: f64, cy: f64, hx: f64, hy: f64, yaw: f64) -> Obstacle {
        let (c, s) = (yaw.cos(), yaw.sin());
        let vertices = [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)]
            .iter()
            .map(|&(x, y)| Point::new(cx + c * x - s * y, cy + s * x + c * y))
            .collect();
        Obstacle::new(name, ObstacleKind::Object, PlacedShape::Polygon { vertices })
    }

    fn circle(name: &str, x: f64, y: f64, r: f64) -> Obstacle {
        Obstacle::new(name, ObstacleKind::Object, PlacedShape::Circle { center: Point::new(x, y), radius: r })
    }

    /// A room with rotated boxes, circles, a concave polygon and an
    /// obstacle reaching through the wall.
    fn room() -> ObstacleSet {
        let concave = Obstacle::new(
            "L",
            ObstacleKind::Polygon,
            PlacedShape::Polygon {
                vertices: [(5.0, 1.0), (6.5, 1.0), (6.5, 1.4), (5.4, 1.4), (5.4, 3.0), (5.0, 3.0)]
                    .iter()
                    .map(|&(x, y)| Point::new(x, y))
                    .collect(),
            },
        );
        ObstacleSet::new(
            vec![
                boxed("table", 2.0, 2.5, 0.6, 0.3, 0.7),
                boxed("shelf", 7.9, 4.0, 0.3, 1.0, 0.0),
                circle("person1", 4.0, 4.2, 0.3),
                circle("chair", 3.1, 1.2, 0.27),
                circle("edge", 0.1, 5.9, 0.4),
                concave,
            ],
            Some(Aabb::new(Point::new(0.0, 0.0), Point::new(8.0, 6.0))),
            None,
            1.0,
        )
    }

    fn exact_potential(c: f64, s: &ObstacleSettings) -> f64 {
        if c >= s.cutoff { 0.0 } else { (-c / s.decay).exp() }
    }

    #[test]
    fn exp_neg_is_accurate() {
        let mut worst = 0.0f64;
        for k in 0..=200_000 {
            let x = (-80.0 * k as f64 / 200_000.0) as f32;
            let e = f64::from(x).exp();
            worst = worst.max((f64::from(exp_neg(x)) - e).abs() / e);
        }
        assert!(worst < 5e-7, "{worst}");
        assert_eq!(exp_neg(0.0), 1.0);
    }

    #[test]
    fn polygons_circles_and_walls_are_exact_at_every_cell() {
        let set = room();
        let s = ObstacleSettings::default();
        // The grid reaches beyond the walls on two sides (outside is 0).
        let grid = FieldGrid::over(&Aabb::new(Point::new(-0.5, -0.25), Point::new(8.0, 6.3)), 0.05);
        let po = ObstaclePotential::compute(&set, true, &grid, &s);
        assert_eq!(po.map_term(), MapTerm::None);
        let mut worst = (0.0f64, 0.0f64);
        for k in 0..grid.len() {
            let p = grid.center_of(k);
            let exact = set.clearance(&p, s.cutoff);
            worst.0 = worst.0.max((f64::from(po.clearance()[k]) - exact).abs());
            worst.1 = worst.1.max((f64::from(po.potential()[k]) - exact_potential(exact, &s)).abs());
        }
        // f32 coordinates: about 5e-7 m, and 10x that on P^O (its slope is 1 / decay)
        assert!(worst.0 < 1e-6 && worst.1 < 1e-5, "{worst:?}");
        // Without walls only the obstacles count.
        let po = ObstaclePotential::compute(&set, false, &grid, &s);
        let (ix, iy) = grid.cell_of(&Point::new(6.0, 5.95));
        assert_eq!(po.clearance()[iy * grid.width + ix], 1.5);
    }

    #[test]
    fn parallel_rows_are_identical() {
        let set = room();
        let s = ObstacleSettings::default();
        let grid = FieldGrid::over(&set.extent(), 0.02);
        assert!(grid.len() >= crate::field::PARALLEL_MIN_CELLS);
        let a = ObstaclePotential::compute(&set, true, &grid, &s);
        let b = ObstaclePotential::compute_parallel(&set, true, &grid, &s);
        assert!(a.clearance().iter().zip(b.clearance()).all(|(x, y)| x.to_bits() == y.to_bits()));
        assert!(a.potential().iter().zip(b.potential()).all(|(x, y)| x.to_bits() == y.to_bits()));
    }

    /// A 120 x 90 map at 5 cm with walls, pillars, noise and unknown cells,
    /// free up to its border on one side.
    fn map() -> Arc<GridClearance> {
        let (w, h) = (120usize, 90usize);
        let mut cells = vec![CellState::Free; w * h];
        let mut seed = 12345u64;
        for iy in 0..h {
            for ix in 0..w {
                seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                let noise = (seed >> 33).is_multiple_of(97);
                let wall = iy == 3 || (ix == 60 && iy < 55) || (ix > 80 && ix < 86 && iy > 40 && iy < 47);
                let pillar = (ix as f64 - 30.0).hypot(iy as f64 - 60.0) < 4.0;
                cells[iy * w + ix] = if wall || pillar || noise {
                    CellState::Occupied
                } else if ix > 110 && iy > 80 {
                    CellState::Unknown
                } else {
                    CellState::Free
                };
            }
        }
        let g = OccupancyGrid::new(w, h, 0.05, Pose2::new(-1.0, -0.5, 0.0), cells).unwrap();
        Arc::new(GridClearance::new(g))
    }

    fn worst_map_error(set: &ObstacleSet, grid: &FieldGrid, s: &ObstacleSettings) -> (MapTerm, f64) {
        let po = ObstaclePotential::compute(set, false, grid, s);
        let mut worst = 0.0f64;
        for k in 0..grid.len() {
            let exact = set.clearance(&grid.center_of(k), s.cutoff);
            worst = worst.max((f64::from(po.clearance()[k]) - exact).abs());
        }
        (po.map_term(), worst)
    }

    #[test]
    fn aligned_maps_are_exact_at_every_cell() {
        let s = ObstacleSettings::default();
        let set = ObstacleSet::new(vec![circle("c", 2.0, 2.0, 0.2)], None, Some(map()), 1.0);
        // the map's own extent, and a window inside it, offset by whole cells
        for area in [set.extent(), Aabb::new(Point::new(-0.5, 0.0), Point::new(3.5, 3.0))] {
            let grid = FieldGrid::over(&area, 0.05);
            let (term, worst) = worst_map_error(&set, &grid, &s);
            assert_eq!(term, MapTerm::Exact);
            assert!(worst < 2e-6, "{worst}");
        }
    }

    #[test]
    fn unaligned_maps_use_the_estimate_within_one_map_cell() {
        let s = ObstacleSettings::default();
        let set = ObstacleSet::new(vec![], None, Some(map()), 1.0);
        for (area, res) in
            [(set.extent(), 0.04), (Aabb::new(Point::new(-0.49, 0.013), Point::new(3.5, 3.0)), 0.05)]
        {
            let grid = FieldGrid::over(&area, res);
            let (term, worst) = worst_map_error(&set, &grid, &s);
            assert_eq!(term, MapTerm::Estimate);
            // documented bound: within one map cell (0.92 of it in theory)
            assert!(worst <= 0.05, "{worst}");
        }
    }
}
