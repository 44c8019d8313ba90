//! The ridge of a grid's distance transform: the discrete generalized
//! Voronoi diagram of the blocked cells, read off the feature transform.
//!
//! Two 4-adjacent free cells whose nearest blocked cells lie more than a
//! separation apart sit on either side of the Voronoi edge between those
//! two blocked cells; the edge crosses the segment between the two cell
//! centres at the point equidistant from both blocked centres (a
//! *crossing*). Neighbouring blocked cells of one wall are never that far
//! apart, so the separation cuts the edges that run straight into a wall,
//! as the boundary-sample GVD does with its far-apart sites.
//!
//! The crossings are joined like the contour lines of marching squares:
//! every square of four cell centres (a *block*) joins the crossings on its
//! four sides: two of them by an edge, three or four through a junction at
//! their mean. So the ridge comes out as one-crossing-wide chains without a
//! thinning step, in one pass over the window's cells.

use super::GridClearance;
use crate::Point;

/// The ridge of a grid's distance transform (see the module docs), in the
/// map frame.
#[derive(Debug, Clone, Default)]
pub struct Ridge {
    /// The crossings, row by row from the bottom, then the junctions in the
    /// same order.
    pub points: Vec<Point>,
    /// Per point, bounds `[lower, upper]` (metres) of its distance to the
    /// nearest blocked cell square: the upper bound is its distance to a
    /// blocked cell centre, the lower one follows from the transform at the
    /// cell centres around it.
    pub clearance: Vec<[f64; 2]>,
    /// Undirected edges between points, `a < b`.
    pub edges: Vec<[u32; 2]>,
    /// How many of the points are junctions (the rest are crossings).
    pub junctions: usize,
}

const NONE: u32 = u32::MAX;
const HALF_DIAGONAL: f64 = std::f64::consts::FRAC_1_SQRT_2;

/// A point in window cells (cell centres at integer coordinates).
type Cell = (f64, f64);

fn d2(a: Cell, b: Cell) -> f64 {
    (a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)
}

/// A lower bound (cells) of the distance from `p` to the nearest blocked
/// cell square, from cell centres `c` around it with their squared
/// transform `D²` and weights `w` (non-negative, summing to 1, with `p`
/// their weighted mean): for every blocked centre `b`,
/// `|p - b|² = Σ w |c - b|² - Σ w |c - p|² ≥ Σ w D² - Σ w |c - p|²`, and a
/// square's points lie within half a diagonal of its centre.
fn lower_bound(around: &[(Cell, f64, f64)], p: Cell) -> f64 {
    let sq: f64 = around.iter().map(|&(c, dd, w)| w * (dd - d2(c, p))).sum();
    (sq.max(0.0).sqrt() - HALF_DIAGONAL).max(0.0)
}

/// A crossing of one row: its cell `x`, its point in window cells and its
/// clearance bounds in cells.
type Crossing = (u32, Cell, [f64; 2]);

/// The crossings of window rows `rows` into `out`, row by row: a row's
/// crossings on the sides to the right neighbours, then those to the
/// neighbours above, each by `x`; `ends` gets, per row, the end of its
/// horizontal ones and of all its ones in `out`.
fn band_crossings(
    clear: &GridClearance,
    rows: std::ops::Range<usize>,
    sep2: f64,
    out: &mut Vec<Crossing>,
    ends: &mut Vec<[usize; 2]>,
) {
    let (w, h) = (clear.window.w, clear.window.h);
    let feature = |x: usize, y: usize| clear.feature_cell(clear.feature[y * w + x]);
    let free = |i: usize| clear.dist[i] > 0.0;
    // squared distances of features are whole cells: compared as integers,
    // without a branch on equal features (they are rarely far apart)
    let limit = if sep2.is_finite() { sep2.max(0.0).floor() as i64 } else { i64::MAX };
    let far = |a: u32, b: u32| {
        let dx = i64::from(a & 0xffff) - i64::from(b & 0xffff);
        let dy = i64::from(a >> 16) - i64::from(b >> 16);
        dx * dx + dy * dy > limit
    };
    for y in rows {
        let point = |x: usize, up: bool| -> Crossing {
            let (nx, ny) = if up { (x, y + 1) } else { (x + 1, y) };
            let (fc, fn_) = (feature(x, y), feature(nx, ny));
            let (c, n) = ((x as f64, y as f64), (nx as f64, ny as f64));
            // p = c + t (n - c), equidistant from both features
            let along = if up { fn_.1 - fc.1 } else { fn_.0 - fc.0 };
            let t =
                if along > 0.0 { ((d2(c, fn_) - d2(c, fc)) / (2.0 * along)).clamp(0.0, 1.0) } else { 0.5 };
            let p = if up { (c.0, c.1 + t) } else { (c.0 + t, c.1) };
            let upper = d2(p, fc).min(d2(p, fn_)).sqrt();
            let lower = lower_bound(&[(c, d2(c, fc), 1.0 - t), (n, d2(n, fn_), t)], p);
            (x as u32, p, [lower, upper])
        };
        let row = &clear.feature[y * w..(y + 1) * w];
        // (a blocked cell is its own feature and its neighbours' features
        // are near it, so the freedom test runs only for far-apart pairs)
        for (x, pair) in row.windows(2).enumerate() {
            if far(pair[0], pair[1]) && free(y * w + x) && free(y * w + x + 1) {
                out.push(point(x, false));
            }
        }
        let horizontal_end = out.len();
        if y + 1 < h {
            let next = &clear.feature[(y + 1) * w..(y + 2) * w];
            for (x, (a, b)) in row.iter().zip(next).enumerate() {
                if far(*a, *b) && free(y * w + x) && free((y + 1) * w + x) {
                    out.push(point(x, true));
                }
            }
        }
        ends.push([horizontal_end, out.len()]);
    }
}

/// Joins the crossings on the sides of a block (`ids`: those of its four
/// sides that are crossings) into `edges`, through a junction at their
/// mean when there are three or four; `cells` are the block's four cells
/// and their features, for the junction's bounds.
fn join(
    ids: &[u32],
    cells: &[(Cell, Cell); 4],
    at: &mut Vec<Cell>,
    bounds: &mut Vec<[f64; 2]>,
    edges: &mut Vec<[u32; 2]>,
) {
    match ids.len() {
        2 => edges.push([ids[0].min(ids[1]), ids[0].max(ids[1])]),
        3 | 4 => {
            let k = ids.len() as f64;
            let j = ids.iter().fold((0.0, 0.0), |m, &i| (m.0 + at[i as usize].0, m.1 + at[i as usize].1));
            let j = (j.0 / k, j.1 / k);
            let upper = cells.iter().map(|(_, f)| d2(j, *f)).fold(f64::INFINITY, f64::min).sqrt();
            // the block's bilinear weights of j (cells in the order
            // (x, y), (x + 1, y), (x, y + 1), (x + 1, y + 1))
            let (u, v) = (j.0 - cells[0].0.0, j.1 - cells[0].0.1);
            let weights = [(1.0 - u) * (1.0 - v), u * (1.0 - v), (1.0 - u) * v, u * v];
            let mut around = [((0.0, 0.0), 0.0, 0.0); 4];
            for (a, ((c, f), wt)) in around.iter_mut().zip(cells.iter().zip(weights)) {
                *a = (*c, d2(*c, *f), wt);
            }
            let lower = lower_bound(&around, j);
            at.push(j);
            bounds.push([lower, upper]);
            let v = (at.len() - 1) as u32;
            for &i in ids {
                edges.push([i, v]);
            }
        }
        _ => {}
    }
}

impl GridClearance {
    /// Window cell `(x, y)` of a packed feature.
    #[inline]
    fn feature_cell(&self, i: u32) -> Cell {
        (f64::from(i & 0xffff), f64::from(i >> 16))
    }

    /// The ridge of the distance transform for nearest blocked cells more
    /// than `separation` metres apart (see the module docs). Linear in the
    /// cells of the transform's window (the scan for crossings, on both
    /// cores for large maps), then in the crossings; the same points and
    /// edges on any number of threads. `None` for a map too large for a
    /// feature transform ([`super::MAX_FEATURE_SIDE`]).
    pub fn ridge(&self, separation: f64) -> Option<Ridge> {
        let res = self.grid.resolution();
        let win = self.window;
        let (w, h) = (win.w, win.h);
        if w < 2 || h < 2 {
            return Some(Ridge::default());
        }
        if self.feature.len() != w * h {
            return None;
        }
        let sep_cells = separation / res;
        let sep2 = if sep_cells.is_finite() { sep_cells * sep_cells } else { f64::INFINITY };
        let parallel = w * h >= super::clearance::PARALLEL_CELLS && rayon::current_num_threads() > 1;
        // the scan in bands of rows (a few per core), then row by row in order
        let bands = if parallel { 4 * rayon::current_num_threads() } else { 1 };
        let band_rows = h.div_ceil(bands);
        let scan = |b: usize| {
            let (mut out, mut ends) = (Vec::new(), Vec::new());
            band_crossings(self, b * band_rows..((b + 1) * band_rows).min(h), sep2, &mut out, &mut ends);
            (out, ends)
        };
        let scanned: Vec<(Vec<Crossing>, Vec<[usize; 2]>)> = if parallel {
            use rayon::prelude::*;
            (0..bands).into_par_iter().map(scan).collect()
        } else {
            (0..bands).map(scan).collect()
        };
        // ids in row order: per row its horizontal crossings, then its
        // vertical ones; `rows[y]` = [start, horizontal end, end]
        let mut all: Vec<Crossing> = Vec::new();
        let mut rows: Vec<[usize; 3]> = Vec::with_capacity(h);
        for (out, ends) in scanned {
            let base = all.len();
            let mut start = base;
            for [hz, end] in ends {
                rows.push([start, base + hz, base + end]);
                start = base + end;
            }
            all.extend(out);
        }
        let crossings = all.len();
        let mut at: Vec<Cell> = all.iter().map(|c| c.1).collect();
        let mut bounds: Vec<[f64; 2]> = all.iter().map(|c| c.2).collect();
        let feature = |x: usize, y: usize| self.feature_cell(self.feature[y * w + x]);
        let mut edges = Vec::new();
        for y in 0..h - 1 {
            let ([s0, h0, e0], [s1, h1, _]) = (rows[y], rows[y + 1]);
            let (below, vertical, above) = (s0..h0, h0..e0, s1..h1);
            // the blocks (lower-left cell x) with a crossing on a side, in
            // order: a merge of the three sorted lists (a vertical crossing
            // at x is on the blocks x - 1 and x)
            let (mut ib, mut ia, mut iv) = (below.start, above.start, vertical.start);
            let mut next = 0u32;
            loop {
                while ib < below.end && all[ib].0 < next {
                    ib += 1;
                }
                while ia < above.end && all[ia].0 < next {
                    ia += 1;
                }
                while iv < vertical.end && all[iv].0 < next {
                    iv += 1;
                }
                let from_vertical = (iv < vertical.end).then(|| {
                    let vx = all[iv].0;
                    if vx > next { vx - 1 } else { vx }
                });
                let candidates =
                    [(ib < below.end).then(|| all[ib].0), (ia < above.end).then(|| all[ia].0), from_vertical];
                let Some(x) = candidates.into_iter().flatten().min() else { break };
                next = x + 1;
                if x as usize + 1 >= w {
                    continue;
                }
                // the cursors stand at each list's first crossing at or
                // after x, so the block's sides are where they point
                let at_x =
                    |i: usize, end: usize, x: u32| if i < end && all[i].0 == x { i as u32 } else { NONE };
                let (left, right) = match at_x(iv, vertical.end, x) {
                    NONE => (NONE, at_x(iv, vertical.end, x + 1)),
                    l => (l, at_x(iv + 1, vertical.end, x + 1)),
                };
                let sides = [at_x(ib, below.end, x), right, at_x(ia, above.end, x), left];
                let mut ids = [NONE; 4];
                let mut k = 0;
                for s in sides.into_iter().filter(|&s| s != NONE) {
                    ids[k] = s;
                    k += 1;
                }
                if k < 2 {
                    continue;
                }
                let (x, yy) = (x as usize, y);
                let cells = [(x, yy), (x + 1, yy), (x, yy + 1), (x + 1, yy + 1)]
                    .map(|(cx, cy)| ((cx as f64, cy as f64), feature(cx, cy)));
                join(&ids[..k], &cells, &mut at, &mut bounds, &mut edges);
            }
        }
        // window cell (x, y) is grid cell (x0 + x - 1, y0 + y - 1)
        let (gx0, gy0) = (win.x0 as f64 - 1.0, win.y0 as f64 - 1.0);
        let origin = self.grid.origin();
        let points = at
            .iter()
            .map(|&(x, y)| origin.transform_point(&Point::new((gx0 + x + 0.5) * res, (gy0 + y + 0.5) * res)))
            .collect();
        let clearance = bounds.iter().map(|&[lo, hi]| [lo * res, hi * res]).collect();
        Some(Ridge { points, clearance, edges, junctions: at.len() - crossings })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Pose2;
    use crate::grid::{CellState, OccupancyGrid};

    /// A `w x h` grid with the given cells blocked.
    fn grid(
        w: usize,
        h: usize,
        res: f64,
        origin: Pose2,
        blocked: impl Fn(usize, usize) -> bool,
    ) -> GridClearance {
        let cells = (0..w * h)
            .map(|i| if blocked(i % w, i / w) { CellState::Occupied } else { CellState::Free })
            .collect();
        GridClearance::new(OccupancyGrid::new(w, h, res, origin, cells).unwrap())
    }

    #[test]
    fn a_corridor_has_its_centre_line_as_one_chain() {
        // 60 x 11 cells, walls on the bottom and top rows: free rows 1..=9,
        // centre line at y = 5.5 cells = 0.55 m
        let c = grid(60, 11, 0.1, Pose2::identity(), |_, y| y == 0 || y == 10);
        let r = c.ridge(0.3).unwrap();
        assert!(r.points.len() >= 50, "{} points", r.points.len());
        for p in r.points.iter().filter(|p| p.x > 1.0 && p.x < 5.0) {
            assert!((p.y - 0.55).abs() < 1e-9, "{p:?}");
        }
        // one chain along the middle (the ends fork towards the corners
        // of the walls the grid's edge makes): degree 2 there, edges
        // between points at most a cell diagonal apart, all connected
        let mut degree = vec![0; r.points.len()];
        let mut root: Vec<usize> = (0..r.points.len()).collect();
        fn find(root: &mut [usize], v: usize) -> usize {
            let mut v = v;
            while root[v] != v {
                root[v] = root[root[v]];
                v = root[v];
            }
            v
        }
        for &[a, b] in &r.edges {
            degree[a as usize] += 1;
            degree[b as usize] += 1;
            let d = (r.points[a as usize] - r.points[b as usize]).norm();
            assert!(d <= 0.1 * std::f64::consts::SQRT_2 + 1e-9, "edge {a}-{b} of {d} m");
            let (ra, rb) = (find(&mut root, a as usize), find(&mut root, b as usize));
            root[ra] = rb;
        }
        let middle: Vec<usize> =
            (0..r.points.len()).filter(|&i| r.points[i].x > 1.0 && r.points[i].x < 5.0).collect();
        assert_eq!(middle.len(), 40, "a crossing per column");
        assert!(middle.iter().all(|&i| degree[i] == 2), "{degree:?}");
        let first = find(&mut root, 0);
        assert!((0..r.points.len()).all(|i| find(&mut root, i) == first), "connected");
    }

    #[test]
    fn the_bounds_hold_the_exact_clearance() {
        // walls, pillars and a rotated origin
        let c = grid(70, 45, 0.05, Pose2::new(-1.0, 0.5, 0.3), |x, y| {
            x == 0 || y == 0 || x == 69 || y == 44 || (x * 7919 + y * 104_729) % 97 < 3 || (x == 30 && y < 30)
        });
        let r = c.ridge(0.2).unwrap();
        assert!(
            r.points.len() > 100 && r.junctions > 0,
            "{} points, {} junctions",
            r.points.len(),
            r.junctions
        );
        for (p, [lo, hi]) in r.points.iter().zip(&r.clearance) {
            let exact = c.clearance(p, 10.0);
            assert!(*lo <= exact + 1e-9 && exact <= *hi + 1e-9, "{p:?}: {lo} <= {exact} <= {hi}");
        }
        for &[a, b] in &r.edges {
            assert!(a < b && (b as usize) < r.points.len());
        }
    }

    #[test]
    fn the_ridge_is_the_same_on_one_thread_and_on_two() {
        // large enough (>= PARALLEL_CELLS window cells) for the parallel scan
        let c = grid(300, 260, 0.05, Pose2::identity(), |x, y| {
            x == 0 || y == 0 || x == 299 || y == 259 || (x * 7919 + y * 104_729) % 211 < 2
        });
        let on = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| c.ridge(0.2).unwrap())
        };
        let (one, two) = (on(1), on(2));
        let bits = |r: &Ridge| r.points.iter().map(|p| (p.x.to_bits(), p.y.to_bits())).collect::<Vec<_>>();
        assert!(one.points.len() > 1000);
        assert_eq!(bits(&one), bits(&two));
        assert_eq!(one.clearance, two.clearance);
        assert_eq!(one.edges, two.edges);
    }

    #[test]
    fn a_grid_without_room_has_no_ridge() {
        let c = grid(5, 4, 0.1, Pose2::identity(), |_, _| true);
        let r = c.ridge(0.2).unwrap();
        assert!(r.points.is_empty() && r.edges.is_empty());
    }
}
