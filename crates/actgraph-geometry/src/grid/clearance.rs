//! Exact clearance and sweep queries against the blocked cells of a grid,
//! accelerated by a Euclidean distance transform (Felzenszwalb &
//! Huttenlocher, linear time) of the blocked cell centres.
//!
//! The transform gives, per cell, the distance `D` between its centre and
//! the nearest blocked cell centre. For a point `p` in that cell the true
//! distance to the nearest blocked *square* lies in `[D - res*sqrt2, D + res/sqrt2]`,
//! so most queries are decided by the transform alone; only borderline ones
//! look at the individual cells around the point.
//!
//! The transform covers only the free cells' bounding box grown by one cell
//! (everything outside it is blocked, and the ring around the box is
//! blocked, so no free cell has its nearest blocked cell outside): a small
//! house in a large unknown map costs its own size. Large windows use both
//! cores (column strips, then rows); the numbers are the same on one. The
//! same pass finds the map's Voronoi sites, so sampling a map does not
//! scan the grid again.

use super::{CellState, OccupancyGrid};
use crate::{Aabb, Point};

/// Clearance queries against a grid's blocked cells (cells outside the grid
/// count as blocked).
#[derive(Debug, Clone)]
pub struct GridClearance {
    pub(super) grid: OccupancyGrid,
    /// The window of the padded grid (the grid with a ring of blocked cells
    /// around it) the transform covers: the free cells'
    /// bounding box grown by one cell. Every cell outside it is blocked.
    pub(super) window: Window,
    /// Distance (metres) from each window cell centre to the nearest blocked centre.
    pub(super) dist: Vec<f32>,
    /// The window cell `y << 16 | x` of that nearest blocked centre (the
    /// feature transform), per window cell; empty for a window too large.
    pub(super) feature: Vec<u32>,
    /// Boundary cells (blocked, with a free 4-neighbour; outside cells
    /// included) bucketed in squares of [`BUCKET`] cells: the only squares
    /// a free point can be nearest to.
    boundary: Vec<Vec<(i32, i32)>>,
    bw: usize,
    /// The Voronoi sites of the map: blocked cells inside the grid with a
    /// free 8-neighbour, row by row from the bottom (see
    /// [`OccupancyGrid::boundary_cell_centers`]).
    sites: Vec<(i32, i32)>,
}

/// A rectangle of padded cells `[x0, x0 + w) x [y0, y0 + h)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Window {
    pub(super) x0: usize,
    pub(super) y0: usize,
    pub(super) w: usize,
    pub(super) h: usize,
}

/// The widest and highest transform window (cells) that gets a feature
/// transform: its cell coordinates fit in 16 bits each, packed into one
/// `u32` per cell. A larger map (over 3 km on a side at 5 cm) has no ridge
/// ([`GridClearance::ridge`]) and its GVD comes from boundary samples.
pub const MAX_FEATURE_SIDE: usize = 1 << 16;

/// Side of a boundary bucket, in cells.
const BUCKET: i64 = 8;

/// Grids with at least this many window cells use both cores (rayon) for
/// the transform and the boundary cells; smaller ones are not worth a
/// thread. The result is the same either way.
pub(super) const PARALLEL_CELLS: usize = 1 << 16;

const SQRT2: f64 = std::f64::consts::SQRT_2;

/// The squared 1-D distance transform of the squared column distances `f`
/// (whole numbers) into `d`, and into `from` the index whose parabola gives
/// each minimum (the nearest column of the row): the lower envelope of
/// parabolas (Felzenszwalb & Huttenlocher), in whole numbers. The
/// parabolas' intersections are kept as fractions `zn / zd` and compared by
/// cross-multiplication in `P` (`i64` where the products fit, see
/// [`products_fit_i64`], else `i128`), so the envelope is exact and needs no
/// division (the division was most of a transform's time). `v` is scratch of
/// `n` entries, `zn` and `zd` of `n + 1`.
fn edt_1d<P: From<i64> + std::ops::Mul<Output = P> + PartialOrd>(
    f: &[i64],
    d: &mut [f64],
    from: &mut [u32],
    v: &mut [usize],
    zn: &mut [i64],
    zd: &mut [i64],
) {
    let n = f.len();
    if n == 0 {
        return;
    }
    // v[0..=k] are the parabolas of the envelope; for j >= 1, parabola v[j]
    // is lowest from zn[j] / zd[j] on (zd > 0)
    let mut k = 0usize;
    v[0] = 0;
    for q in 1..n {
        let fq = f[q] + (q * q) as i64;
        loop {
            let vk = v[k];
            let num = fq - (f[vk] + (vk * vk) as i64);
            let den = 2 * (q - vk) as i64;
            if k > 0 && P::from(num) * P::from(zd[k]) <= P::from(zn[k]) * P::from(den) {
                k -= 1;
                continue;
            }
            k += 1;
            v[k] = q;
            zn[k] = num;
            zd[k] = den;
            break;
        }
    }
    let last = k;
    k = 0;
    for (q, (dq, fq)) in d.iter_mut().zip(from.iter_mut()).enumerate().take(n) {
        while k < last && P::from(zn[k + 1]) < P::from(q as i64) * P::from(zd[k + 1]) {
            k += 1;
        }
        let vk = v[k];
        let diff = q as i64 - vk as i64;
        *dq = (diff * diff + f[vk]) as f64;
        *fq = vk as u32;
    }
}

/// Whether [`edt_1d`]'s products fit `i64` on rows of `w` cells whose
/// column distances are at most `h` cells: `(h² + w²) · 2w < 2^62`.
fn products_fit_i64(w: usize, h: usize) -> bool {
    let (w, h) = (w as u128, h as u128);
    (h * h + w * w) * 2 * w < 1u128 << 62
}

/// Runs `f` on every item, on both cores when `parallel`; the results are
/// the same either way (every item is independent).
fn for_each<T: Send>(items: Vec<T>, parallel: bool, f: impl Fn(T) + Sync + Send) {
    if parallel {
        use rayon::prelude::*;
        items.into_par_iter().for_each(f);
    } else {
        items.into_iter().for_each(f);
    }
}

/// The blocked cells of the padded grid's `window` with a ring of one
/// more cell around it (`true` = blocked), row-major, `(w + 2) x (h + 2)`.
fn blocked_mask(grid: &OccupancyGrid, win: Window) -> Vec<bool> {
    let (mw, mh) = (win.w + 2, win.h + 2);
    let mut mask = vec![true; mw * mh];
    let cells = grid.cells();
    for my in 0..mh {
        // padded row win.y0 - 1 + my is grid row iy
        let iy = (win.y0 + my) as i64 - 2;
        if iy < 0 || iy >= grid.height() as i64 {
            continue;
        }
        let row = &cells[iy as usize * grid.width()..(iy as usize + 1) * grid.width()];
        for mx in 0..mw {
            let ix = (win.x0 + mx) as i64 - 2;
            if ix >= 0 && ix < grid.width() as i64 {
                mask[my * mw + mx] = row[ix as usize] != CellState::Free;
            }
        }
    }
    mask
}

/// The free cells' bounding box grown by one cell, in padded cells (empty
/// when no cell is free).
fn free_window(grid: &OccupancyGrid) -> Window {
    let (w, h) = (grid.width(), grid.height());
    let cells = grid.cells();
    let (mut x0, mut x1, mut y0, mut y1) = (usize::MAX, 0, usize::MAX, 0);
    for iy in 0..h {
        let row = &cells[iy * w..(iy + 1) * w];
        let Some(first) = row.iter().position(|c| *c == CellState::Free) else {
            continue;
        };
        let last = row.iter().rposition(|c| *c == CellState::Free).unwrap_or(first);
        x0 = x0.min(first);
        x1 = x1.max(last);
        y0 = y0.min(iy);
        y1 = y1.max(iy);
    }
    if x0 == usize::MAX {
        return Window { x0: 0, y0: 0, w: 0, h: 0 };
    }
    // grid cell i is padded cell i + 1; grow by one
    Window { x0, y0, w: x1 - x0 + 3, h: y1 - y0 + 3 }
}

/// The exact Euclidean distance transform of the window's blocked cell
/// centres, in metres, and the feature transform: for every window cell
/// the window cell `(x, y)` of a nearest blocked centre (itself when
/// blocked; ties are broken the same way on every run), when the window
/// is at most [`MAX_FEATURE_SIDE`] cells on each side (else no features),
/// packed as `y << 16 | x`.
fn distance_transform(mask: &[bool], win: Window, res: f64, parallel: bool) -> (Vec<f32>, Vec<u32>) {
    let (w, h) = (win.w, win.h);
    let mw = w + 2;
    // columns: on a binary image the 1-D transform is the distance to the
    // nearest blocked cell of the column, found by one sweep up and one down
    // (row by row, so memory is read in order), in strips of columns; kept
    // in cells, squared by the row pass
    let mut col = vec![0u32; w * h];
    let strips = if parallel { 2 } else { 1 };
    let strip_w = w.div_ceil(strips).max(1);
    let mut pieces: Vec<(usize, Vec<&mut [u32]>)> = (0..strips).map(|s| (s * strip_w, Vec::new())).collect();
    for row in col.chunks_mut(w.max(1)) {
        let mut rest = row;
        for (k, piece) in pieces.iter_mut().enumerate() {
            let take = if k + 1 == strips { rest.len() } else { strip_w.min(rest.len()) };
            let (a, b) = rest.split_at_mut(take);
            piece.1.push(a);
            rest = b;
        }
    }
    for_each(pieces, parallel, |(x0, mut rows)| {
        let sw = rows.first().map_or(0, |r| r.len());
        let mut near = vec![u32::MAX; sw];
        for (y, row) in rows.iter_mut().enumerate() {
            let m = &mask[(y + 1) * mw + 1 + x0..(y + 1) * mw + 1 + x0 + sw];
            for ((d, n), b) in row.iter_mut().zip(near.iter_mut()).zip(m) {
                *n = if *b { 0 } else { n.saturating_add(1) };
                *d = *n;
            }
        }
        near.fill(u32::MAX);
        for row in rows.iter_mut().rev() {
            for (d, n) in row.iter_mut().zip(near.iter_mut()) {
                *n = if *d == 0 { 0 } else { n.saturating_add(1).min(*d) };
                *d = *n;
            }
        }
    });
    // rows: the lower envelope of parabolas, then metres, written over the
    // row's column distances (one buffer serves both); a cell's feature is
    // in the winning column, at its column distance below the cell when
    // that cell is blocked (the lower row first), else above
    let with_features = w <= MAX_FEATURE_SIDE && h <= MAX_FEATURE_SIDE;
    let mut feature = vec![0u32; if with_features { w * h } else { 0 }];
    type Row<'a> = (usize, &'a mut [u32], Option<&'a mut [u32]>);
    let mut features = feature.chunks_mut(w.max(1));
    let rows: Vec<Row> = col.chunks_mut(w.max(1)).enumerate().map(|(y, f)| (y, f, features.next())).collect();
    let chunk = rows.len().div_ceil(if parallel { 8 } else { 1 }).max(1);
    let mut groups: Vec<Vec<Row>> = Vec::new();
    let mut it = rows.into_iter().peekable();
    while it.peek().is_some() {
        groups.push(it.by_ref().take(chunk).collect());
    }
    // (every map short of about 10^6 cells a side)
    let narrow = products_fit_i64(w, h);
    for_each(groups, parallel, |group| {
        let (mut out, mut from, mut v) = (vec![0.0; w], vec![0u32; w], vec![0usize; w]);
        let (mut column, mut squared) = (vec![0u32; w], vec![0i64; w]);
        let (mut zn, mut zd) = (vec![0i64; w + 1], vec![0i64; w + 1]);
        for (y, row, ft) in group {
            // (every column of the window has a blocked cell: its outer ring)
            column.copy_from_slice(row);
            for (sq, c) in squared.iter_mut().zip(&column) {
                *sq = i64::from(*c) * i64::from(*c);
            }
            if narrow {
                edt_1d::<i64>(&squared, &mut out, &mut from, &mut v, &mut zn, &mut zd);
            } else {
                edt_1d::<i128>(&squared, &mut out, &mut from, &mut v, &mut zn, &mut zd);
            }
            for (o, d2) in row.iter_mut().zip(&out) {
                *o = ((d2.sqrt() * res) as f32).to_bits();
            }
            if let Some(ft) = ft {
                for (fe, &fx) in ft.iter_mut().zip(&from) {
                    let dc = column[fx as usize] as usize;
                    // window cell (x, y) is mask cell (x + 1, y + 1)
                    let below = y >= dc && mask[(y - dc + 1) * mw + fx as usize + 1];
                    let fy = if below { y - dc } else { y + dc };
                    *fe = ((fy as u32) << 16) | fx;
                }
            }
        }
    });
    // (in place: the same allocation)
    let dist: Vec<f32> = col.into_iter().map(f32::from_bits).collect();
    (dist, feature)
}

/// Grid cells `(x, y)`, row by row.
type Cells = Vec<(i32, i32)>;

/// The window's boundary cells (blocked, with a free 4-neighbour) and the
/// map's Voronoi sites (blocked and inside the grid, with a free
/// 8-neighbour), as grid cells, row by row from the bottom.
///
/// The padded mask is packed into rows of 64-cell words first, so a word's
/// neighbour tests are a few shifts and ands for 64 cells at once, and
/// only the cells that are boundary cells are visited one by one.
fn boundary_cells(mask: &[bool], win: Window, grid: &OccupancyGrid, parallel: bool) -> (Cells, Cells) {
    let (mw, mh) = (win.w + 2, win.h + 2);
    let words = mw.div_ceil(64);
    let pack_row = |r: usize| -> Vec<u64> {
        let row = &mask[r * mw..(r + 1) * mw];
        row.chunks(64)
            .map(|chunk| chunk.iter().enumerate().fold(0u64, |w, (j, &b)| w | (u64::from(b) << j)))
            .collect()
    };
    let bits: Vec<u64> = if parallel {
        use rayon::prelude::*;
        (0..mh).into_par_iter().flat_map_iter(pack_row).collect()
    } else {
        (0..mh).flat_map(pack_row).collect()
    };
    let (gw, gh) = (grid.width() as i64, grid.height() as i64);
    let row_cells = |y: usize| {
        let (mut four, mut eight) = (Vec::new(), Vec::new());
        let my = y + 1;
        let row = |r: usize| &bits[r * words..(r + 1) * words];
        let (down, cur, up) = (row(my - 1), row(my), row(my + 1));
        // bit x of `west(r, k)` is cell x - 1 of row r, of `east(r, k)` cell x + 1
        let west = |r: &[u64], k: usize| (r[k] << 1) | if k > 0 { r[k - 1] >> 63 } else { 0 };
        let east = |r: &[u64], k: usize| (r[k] >> 1) | if k + 1 < words { r[k + 1] << 63 } else { 0 };
        for k in 0..words {
            if cur[k] == 0 {
                continue;
            }
            let sides = west(cur, k) & east(cur, k) & up[k] & down[k];
            let corners = west(up, k) & east(up, k) & west(down, k) & east(down, k);
            // blocked, with some 4- (or 8-) neighbour free
            let free4 = cur[k] & !sides;
            let mut free8 = cur[k] & !(sides & corners);
            while free8 != 0 {
                let bit = free8.trailing_zeros() as usize;
                free8 &= free8 - 1;
                let mx = 64 * k + bit;
                // the padding columns are no cells of the window
                if mx < 1 || mx > win.w {
                    continue;
                }
                let (ix, iy) = ((win.x0 + mx) as i64 - 2, (win.y0 + my) as i64 - 2);
                if free4 >> bit & 1 == 1 {
                    four.push((ix as i32, iy as i32));
                }
                if ix >= 0 && iy >= 0 && ix < gw && iy < gh {
                    eight.push((ix as i32, iy as i32));
                }
            }
        }
        (four, eight)
    };
    let per_row: Vec<(Cells, Cells)> = if parallel {
        use rayon::prelude::*;
        (0..win.h).into_par_iter().map(row_cells).collect()
    } else {
        (0..win.h).map(row_cells).collect()
    };
    join_rows(per_row)
}

/// The rows' boundary cells and sites, joined in row order.
fn join_rows(per_row: Vec<(Cells, Cells)>) -> (Cells, Cells) {
    let mut four = Vec::new();
    let mut eight = Vec::new();
    for (f, e) in per_row {
        four.extend(f);
        eight.extend(e);
    }
    (four, eight)
}

impl GridClearance {
    /// Builds the distance transform of `grid` (linear in the cells of the
    /// free cells' bounding box; both cores on large maps, with the same
    /// result as on one).
    pub fn new(grid: OccupancyGrid) -> Self {
        let (w, h) = (grid.width(), grid.height());
        let (pw, ph) = (w + 2, h + 2);
        let window = free_window(&grid);
        let parallel = window.w * window.h >= PARALLEL_CELLS && rayon::current_num_threads() > 1;
        let mask = blocked_mask(&grid, window);
        let (dist, feature) = distance_transform(&mask, window, grid.resolution(), parallel);
        let (four, sites) = boundary_cells(&mask, window, &grid, parallel);
        let bw = (pw as i64 + BUCKET - 1) / BUCKET;
        let bh = (ph as i64 + BUCKET - 1) / BUCKET;
        let mut boundary = vec![Vec::new(); (bw * bh) as usize];
        for (ix, iy) in four {
            let (bx, by) = ((i64::from(ix) + 1) / BUCKET, (i64::from(iy) + 1) / BUCKET);
            boundary[(by * bw + bx) as usize].push((ix, iy));
        }
        Self { grid, window, dist, feature, boundary, bw: bw as usize, sites }
    }

    /// Map-frame centres of the map's Voronoi sites: the blocked cells with
    /// a free 8-neighbour, as [`OccupancyGrid::boundary_cell_centers`]
    /// gives them (same order), found once with the transform.
    pub fn boundary_cell_centers(&self) -> impl Iterator<Item = Point> + '_ {
        self.sites.iter().map(|&(ix, iy)| self.grid.cell_center(i64::from(ix), i64::from(iy)))
    }

    /// How many Voronoi sites the map has ([`Self::boundary_cell_centers`]).
    pub fn site_count(&self) -> usize {
        self.sites.len()
    }

    /// [`Self::boundary_cell_centers`] that lie in `area`, in the same
    /// order: the sites are sorted by row and column, so only the rows and
    /// columns that can hold a centre in `area` are read (a binary search
    /// per row), and the work is proportional to `area`, not to the map.
    pub fn boundary_cell_centers_within<'a>(&'a self, area: &'a Aabb) -> impl Iterator<Item = Point> + 'a {
        let (x0, x1, y0, y1) = self.grid.cell_range(area);
        let sites = &self.sites;
        // no rows when the range is empty (an area off the grid in x)
        let rows = y0..=if x0 > x1 { y0 - 1 } else { y1 };
        rows.flat_map(move |iy| {
            let lo = sites.partition_point(|&(x, y)| (i64::from(y), i64::from(x)) < (iy, x0));
            let hi = sites.partition_point(|&(x, y)| (i64::from(y), i64::from(x)) <= (iy, x1));
            sites[lo..hi].iter()
        })
        .map(|&(ix, iy)| self.grid.cell_center(i64::from(ix), i64::from(iy)))
        .filter(move |p| area.contains(p))
    }

    /// The boundary buckets whose cells may lie within `reach` of the
    /// grid-frame point `q`: `(bx0, bx1, by0, by1)`, inclusive.
    fn buckets_near(&self, q: &Point, reach: f64) -> (i64, i64, i64, i64) {
        let res = self.grid.resolution();
        let to_bucket = |v: f64| (((v / res).floor() as i64 + 1).div_euclid(BUCKET)).max(0);
        let bh = (self.boundary.len() / self.bw) as i64;
        (
            to_bucket(q.x - reach),
            to_bucket(q.x + reach).min(self.bw as i64 - 1),
            to_bucket(q.y - reach),
            to_bucket(q.y + reach).min(bh - 1),
        )
    }

    /// Whether every boundary square of bucket `(bx, by)` keeps a distance
    /// of at least `r` from the grid-frame segment `seg` (exact).
    ///
    /// Conservative filters come first, deciding only what is certain: a
    /// whole bucket whose centres all lie farther than `r` plus half a
    /// cell's diagonal from the segment is clear, then by squared distances
    /// (no square root) a square whose centre lies that far is clear and
    /// one whose centre lies nearer than `r` is touched. Their thresholds
    /// are widened by a relative `1e-9`, far above the rounding of the
    /// squares, so the filters never decide against the exact test.
    fn bucket_clear(&self, bx: i64, by: i64, seg: &Segment, r: f64) -> bool {
        let squares = &self.boundary[(by as usize) * self.bw + bx as usize];
        if squares.is_empty() {
            return true;
        }
        let res = self.grid.resolution();
        let near = r + res * std::f64::consts::FRAC_1_SQRT_2;
        let near2 = near * near * (1.0 + 1e-9);
        // the bucket's cells are (BUCKET bx - 1 ..= BUCKET bx + BUCKET - 2),
        // likewise in y: their centres lie within `half` of `centre`
        let mid = |b: i64| (BUCKET as f64 * b as f64 + 0.5 * (BUCKET - 2) as f64) * res;
        let centre = Point::new(mid(bx), mid(by));
        let half = 0.5 * (BUCKET - 1) as f64 * res * SQRT2;
        let far = near + half;
        if seg.distance2(&centre) > far * far * (1.0 + 1e-9) {
            return true;
        }
        // a square whose centre is nearer than `r` is certainly touched
        // (with `r <= 0` no square is: the exact test decides)
        let touched2 = if r > 0.0 { r * r * (1.0 - 1e-9) } else { -1.0 };
        squares.iter().all(|&(cx, cy)| {
            let c = Point::new((f64::from(cx) + 0.5) * res, (f64::from(cy) + 0.5) * res);
            let d2 = seg.distance2(&c);
            d2 > near2
                || (d2 >= touched2
                    && segment_square_distance(&seg.a, &seg.b, i64::from(cx), i64::from(cy), res) >= r)
        })
    }

    /// The grid the queries run against.
    pub fn grid(&self) -> &OccupancyGrid {
        &self.grid
    }

    /// Distance from the centre of cell `(ix, iy)` to the nearest blocked
    /// centre (0 for every cell outside the window: they are all blocked).
    fn center_distance(&self, ix: i64, iy: i64) -> f64 {
        let win = self.window;
        let (x, y) = (ix + 1 - win.x0 as i64, iy + 1 - win.y0 as i64);
        if x < 0 || y < 0 || x >= win.w as i64 || y >= win.h as i64 {
            return 0.0;
        }
        f64::from(self.dist[y as usize * win.w + x as usize])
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
    /// keeps a distance of at least `r` from every blocked square (exact;
    /// endpoints assumed outside blocked cells).
    ///
    /// The segment is walked with the distance transform: where the
    /// transform bounds the clearance well above `r` the walk jumps ahead by
    /// the margin (every point within it is clear); elsewhere each
    /// *borderline* sample has the boundary squares of its neighbourhood
    /// tested exactly against the whole segment, which decides the stretch
    /// of half a bucket around it, and the walk advances by that. So the
    /// exact work follows the segment's near-obstacle parts, not its
    /// bounding box, and a collision ends the walk where it is found.
    pub fn capsule_free(&self, a: &Point, b: &Point, r: f64) -> bool {
        let res = self.grid.resolution();
        let (ga, gb) = (self.grid.to_grid_frame(a), self.grid.to_grid_frame(b));
        let len = (gb - ga).norm();
        if !len.is_finite() {
            return false;
        }
        let h = len / ((len / (0.5 * res)).ceil()).max(1.0);
        // Near obstacles the walk advances by `near_step` and tests exactly
        // every boundary square within `r + near_step` of the sample (plus a
        // cell for the bucket rounding): a square within `r` of a point
        // within `near_step` of the sample is among them, so that whole
        // stretch is decided. Half a bucket keeps consecutive samples'
        // buckets overlapping; with `r <= 0` no square is within `r`, so
        // the walk samples every half cell as the blocked-cell test needs.
        let near_step = if r > 0.0 { (0.5 * BUCKET as f64 * res).max(h) } else { h };
        let reach = r + near_step + res;
        let seg = Segment::new(ga, gb);
        // per sample: a multiply-add, not a division (a cell found this way
        // may be the neighbour of the one `/ res` finds when the sample lies
        // on their shared side; the bound below holds for any cell's centre)
        let dir = if len > 0.0 { (gb - ga) / len } else { crate::Vector::zeros() };
        let inv_res = 1.0 / res;
        let mut checked: Option<(i64, i64, i64, i64)> = None;
        let mut s = 0.0;
        loop {
            let q = if s >= len { gb } else { ga + dir * s };
            let (ix, iy) = ((q.x * inv_res).floor() as i64, (q.y * inv_res).floor() as i64);
            // 0 exactly for a blocked cell (its own centre), >= one cell for a free one
            let centre = self.center_distance(ix, iy);
            if centre <= 0.0 {
                return false;
            }
            // the clearance of `q` is at least this: a blocked square lies
            // within half a diagonal of its centre, which is at least
            // `centre` from the cell's centre `c`, which is |q - c| from q
            let c = Point::new((ix as f64 + 0.5) * res, (iy as f64 + 0.5) * res);
            let lower = centre - (q - c).norm() - res * std::f64::consts::FRAC_1_SQRT_2;
            let step = if lower - r < h {
                // borderline: the squares near `q` exactly, each bucket once
                // while consecutive samples share it
                let range = self.buckets_near(&q, reach);
                if checked != Some(range) {
                    let (x0, x1, y0, y1) = range;
                    for by in y0..=y1 {
                        for bx in x0..=x1 {
                            let seen = checked.is_some_and(|(cx0, cx1, cy0, cy1)| {
                                (cx0..=cx1).contains(&bx) && (cy0..=cy1).contains(&by)
                            });
                            if !seen && !self.bucket_clear(bx, by, &seg, r) {
                                return false;
                            }
                        }
                    }
                    checked = Some(range);
                }
                near_step
            } else {
                // every point within `lower - r` of `q` is clear
                lower - r
            };
            if s >= len {
                return true;
            }
            s = (s + step).min(len);
        }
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

/// A segment prepared for many squared point distances.
struct Segment {
    a: Point,
    b: Point,
    /// `b - a`.
    d: crate::Vector,
    /// `1 / |d|²` (0 for a point).
    inv_len2: f64,
}

impl Segment {
    fn new(a: Point, b: Point) -> Self {
        let d = b - a;
        let len2 = d.norm_squared();
        Self { a, b, d, inv_len2: if len2 > 0.0 { 1.0 / len2 } else { 0.0 } }
    }

    /// The squared distance from `p` to the segment.
    #[inline]
    fn distance2(&self, p: &Point) -> f64 {
        let ap = p - self.a;
        let t = (ap.dot(&self.d) * self.inv_len2).clamp(0.0, 1.0);
        (ap - self.d * t).norm_squared()
    }
}

fn segment_square_distance(a: &Point, b: &Point, cx: i64, cy: i64, res: f64) -> f64 {
    let c = square_corners(cx, cy, res);
    let sq = Aabb::new(c[0], c[2]);
    if segment_meets_box(a, b, &sq) {
        return 0.0;
    }
    // a segment and a convex polygon apart are nearest at a vertex of one
    // of them: an end of the segment or a corner of the square
    c.iter()
        .map(|k| crate::distance::distance_point_segment(k, a, b))
        .fold(sq.distance_to_point(a).min(sq.distance_to_point(b)), f64::min)
}

/// Whether the closed segment `ab` and the closed box share a point
/// (clipping the segment's parameter to both slabs).
fn segment_meets_box(a: &Point, b: &Point, bx: &Aabb) -> bool {
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, dp, lo, hi) in [(a.x, b.x - a.x, bx.min.x, bx.max.x), (a.y, b.y - a.y, bx.min.y, bx.max.y)] {
        if dp == 0.0 {
            if p < lo || p > hi {
                return false;
            }
        } else {
            let (u0, u1) = ((lo - p) / dp, (hi - p) / dp);
            t0 = t0.max(u0.min(u1));
            t1 = t1.min(u0.max(u1));
            if t0 > t1 {
                return false;
            }
        }
    }
    true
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
    use crate::Pose2;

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

    /// A grid with walls, scattered blocked cells and an unknown region.
    fn scattered(w: usize, h: usize) -> OccupancyGrid {
        let mut cells = vec![CellState::Free; w * h];
        for iy in 0..h {
            for ix in 0..w {
                let k = (ix * 7919 + iy * 104_729) % 97;
                cells[iy * w + ix] = if ix > 3 * w / 4 && iy > h / 2 {
                    CellState::Unknown
                } else if k < 6 || ix == 5 {
                    CellState::Occupied
                } else {
                    CellState::Free
                };
            }
        }
        cells[(h / 2) * w + 5] = CellState::Free; // a door in the wall
        OccupancyGrid::new(w, h, 0.05, Pose2::identity(), cells).unwrap()
    }

    /// `capsule_free` reads a cell's blockedness from its centre distance:
    /// 0 exactly for the blocked cells, inside the grid and around it.
    #[test]
    fn the_centre_distance_is_zero_exactly_on_blocked_cells() {
        let g = scattered(61, 37);
        let c = GridClearance::new(g.clone());
        for iy in -3..g.height() as i64 + 3 {
            for ix in -3..g.width() as i64 + 3 {
                let d = c.center_distance(ix, iy);
                assert_eq!(d == 0.0, g.is_blocked(ix, iy), "cell ({ix}, {iy}) at {d}");
                assert!(d == 0.0 || d >= g.resolution() * (1.0 - 1e-6));
            }
        }
    }

    #[test]
    fn the_transform_is_the_exact_centre_distance() {
        let g = scattered(61, 37);
        let c = GridClearance::new(g.clone());
        let blocked: Vec<(i64, i64)> = (-1..=g.height() as i64)
            .flat_map(|iy| (-1..=g.width() as i64).map(move |ix| (ix, iy)))
            .filter(|&(ix, iy)| g.is_blocked(ix, iy))
            .collect();
        for iy in -1..=g.height() as i64 {
            for ix in -1..=g.width() as i64 {
                let brute = blocked
                    .iter()
                    .map(|&(bx, by)| (((bx - ix).pow(2) + (by - iy).pow(2)) as f64).sqrt() * 0.05)
                    .fold(f64::INFINITY, f64::min);
                let got = c.center_distance(ix, iy);
                assert!((got - brute).abs() < 1e-6, "cell ({ix}, {iy}): {got} vs {brute}");
            }
        }
    }

    /// The floating-point lower envelope (Felzenszwalb & Huttenlocher as
    /// published, the transform's row pass until 2026-12-21): the
    /// reference [`edt_1d`] is compared with.
    fn edt_1d_float(f: &[f64], d: &mut [f64], from: &mut [u32], v: &mut [usize], z: &mut [f64]) {
        let n = f.len();
        let mut k = 0usize;
        v[0] = 0;
        z[0] = f64::NEG_INFINITY;
        z[1] = f64::INFINITY;
        for q in 1..n {
            loop {
                let vk = v[k];
                let s =
                    ((f[q] + (q * q) as f64) - (f[vk] + (vk * vk) as f64)) / (2.0 * (q as f64 - vk as f64));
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
        for (q, (dq, fq)) in d.iter_mut().zip(from.iter_mut()).enumerate().take(n) {
            while z[k + 1] < q as f64 {
                k += 1;
            }
            let vk = v[k];
            let diff = q as f64 - vk as f64;
            *dq = diff * diff + f[vk];
            *fq = vk as u32;
        }
    }

    #[test]
    fn the_integer_envelope_is_the_float_one() {
        // squared column distances of a few patterns, and both envelopes
        let rows: [Vec<i64>; 4] = [
            vec![0, 1, 4, 9, 4, 1, 0],
            vec![0, 100, 100, 100, 0, 25, 25, 0, 1, 0],
            vec![9, 4, 1, 0, 1, 4, 9, 16, 25],
            (0..200).map(|q: i64| (q * 7919 % 23).pow(2)).collect(),
        ];
        for f in rows {
            let n = f.len();
            let ff: Vec<f64> = f.iter().map(|&x| x as f64).collect();
            let (mut d1, mut d2) = (vec![0.0; n], vec![0.0; n]);
            let (mut f1, mut f2) = (vec![0u32; n], vec![0u32; n]);
            let (mut v, mut z) = (vec![0usize; n], vec![0.0; n + 1]);
            let (mut zn, mut zd) = (vec![0i64; n + 1], vec![0i64; n + 1]);
            edt_1d_float(&ff, &mut d1, &mut f1, &mut v, &mut z);
            edt_1d::<i64>(&f, &mut d2, &mut f2, &mut v, &mut zn, &mut zd);
            assert_eq!(d1, d2, "{f:?}");
            let (mut d3, mut f3) = (vec![0.0; n], vec![0u32; n]);
            edt_1d::<i128>(&f, &mut d3, &mut f3, &mut v, &mut zn, &mut zd);
            assert_eq!((&d2, &f2), (&d3, &f3), "{f:?}");
            // the brute-force minimum, reached by the chosen column
            for q in 0..n {
                let best = (0..n).map(|p| (q as i64 - p as i64).pow(2) + f[p]).min().unwrap();
                assert_eq!(d2[q], best as f64);
                assert_eq!((q as i64 - i64::from(f2[q])).pow(2) + f[f2[q] as usize], best);
            }
        }
        assert!(products_fit_i64(65_536, 65_536) && !products_fit_i64(10_000_000, 1));
    }

    #[test]
    fn every_feature_is_a_nearest_blocked_cell() {
        let g = scattered(61, 37);
        let c = GridClearance::new(g.clone());
        let win = c.window;
        for y in 0..win.h {
            for x in 0..win.w {
                let (fx, fy) =
                    ((c.feature[y * win.w + x] & 0xffff) as usize, (c.feature[y * win.w + x] >> 16) as usize);
                // window cell (x, y) is grid cell (x0 + x - 1, y0 + y - 1)
                let (ix, iy) = ((win.x0 + x) as i64 - 1, (win.y0 + y) as i64 - 1);
                let (bx, by) = ((win.x0 + fx) as i64 - 1, (win.y0 + fy) as i64 - 1);
                assert!(g.is_blocked(bx, by), "cell ({ix}, {iy}): feature ({bx}, {by}) is free");
                let d = (((bx - ix).pow(2) + (by - iy).pow(2)) as f64).sqrt() * 0.05;
                assert!((d - c.center_distance(ix, iy)).abs() < 1e-6, "cell ({ix}, {iy})");
            }
        }
    }

    /// `boundary_cells` cell by cell, its neighbours read from the mask one
    /// at a time: the reference of the packed version.
    fn boundary_cells_by_cell(mask: &[bool], win: Window, grid: &OccupancyGrid) -> (Cells, Cells) {
        let mw = win.w + 2;
        let (gw, gh) = (grid.width() as i64, grid.height() as i64);
        let row_cells = |y: usize| {
            let (mut four, mut eight) = (Vec::new(), Vec::new());
            let at = |x: usize, y: usize| mask[y * mw + x];
            let my = y + 1;
            for mx in 1..=win.w {
                if !at(mx, my) {
                    continue;
                }
                let free4 = !at(mx - 1, my) || !at(mx + 1, my) || !at(mx, my - 1) || !at(mx, my + 1);
                let free8 = free4
                    || !at(mx - 1, my - 1)
                    || !at(mx + 1, my - 1)
                    || !at(mx - 1, my + 1)
                    || !at(mx + 1, my + 1);
                let (ix, iy) = ((win.x0 + mx) as i64 - 2, (win.y0 + my) as i64 - 2);
                if free4 {
                    four.push((ix as i32, iy as i32));
                }
                if free8 && ix >= 0 && iy >= 0 && ix < gw && iy < gh {
                    eight.push((ix as i32, iy as i32));
                }
            }
            (four, eight)
        };
        join_rows((0..win.h).map(row_cells).collect())
    }

    /// The packed boundary is the cell-by-cell one, on grids whose padded
    /// width falls below, on and above a multiple of 64.
    #[test]
    fn the_packed_boundary_is_the_cell_by_cell_boundary() {
        // (`scattered` has free cells in every column: padded width w + 4)
        for (w, h) in [(59, 37), (60, 9), (61, 20), (124, 12), (125, 17), (188, 30), (200, 41)] {
            let g = scattered(w, h);
            let win = free_window(&g);
            let mask = blocked_mask(&g, win);
            assert_eq!(win.w + 2, w + 4, "the padded width");
            let reference = boundary_cells_by_cell(&mask, win, &g);
            assert!(!reference.0.is_empty() && !reference.1.is_empty());
            assert_eq!(boundary_cells(&mask, win, &g, false), reference, "{w} x {h}");
            assert_eq!(boundary_cells(&mask, win, &g, true), reference, "{w} x {h}");
        }
    }

    #[test]
    fn both_cores_give_the_same_transform_and_boundary() {
        let g = scattered(83, 41);
        let win = free_window(&g);
        let mask = blocked_mask(&g, win);
        let one = distance_transform(&mask, win, 0.05, false);
        let two = distance_transform(&mask, win, 0.05, true);
        assert_eq!(one, two);
        assert_eq!(boundary_cells(&mask, win, &g, false), boundary_cells(&mask, win, &g, true));
    }

    #[test]
    fn sites_within_an_area_are_the_filtered_sites_in_order() {
        for yaw in [0.0, 0.4] {
            let mut g = scattered(83, 41);
            g = OccupancyGrid::new(
                g.width(),
                g.height(),
                0.05,
                Pose2::new(-0.3, 0.7, yaw),
                g.cells().to_vec(),
            )
            .unwrap();
            let c = GridClearance::new(g.clone());
            let all: Vec<Point> = c.boundary_cell_centers().collect();
            assert!(all.len() > 100);
            for (k, area) in [
                Aabb::new(Point::new(0.1, 0.8), Point::new(1.3, 1.9)),
                Aabb::new(Point::new(-5.0, -5.0), Point::new(9.0, 9.0)),
                Aabb::new(Point::new(1.0, 1.0), Point::new(1.01, 1.01)),
                Aabb::new(Point::new(20.0, 20.0), Point::new(21.0, 21.0)),
            ]
            .iter()
            .enumerate()
            {
                let expected: Vec<Point> = all.iter().copied().filter(|p| area.contains(p)).collect();
                let got: Vec<Point> = c.boundary_cell_centers_within(area).collect();
                assert_eq!(got, expected, "area {k}, yaw {yaw}");
                let edge: Vec<Point> = g.edge_sites().into_iter().filter(|p| area.contains(p)).collect();
                assert_eq!(g.edge_sites_within(area), edge, "edge sites, area {k}, yaw {yaw}");
            }
        }
    }

    #[test]
    fn a_grid_without_free_cells_is_blocked_everywhere() {
        let g = OccupancyGrid::new(4, 3, 0.1, Pose2::identity(), vec![CellState::Unknown; 12]).unwrap();
        let c = GridClearance::new(g);
        assert_eq!(c.clearance(&Point::new(0.2, 0.15), 1.0), 0.0);
        assert_eq!(c.boundary_cell_centers().count(), 0);
        assert!(!c.capsule_free(&Point::new(0.05, 0.05), &Point::new(0.35, 0.25), 0.01));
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
    fn segment_square_distance_is_the_edge_by_edge_distance() {
        use crate::distance::distance_segment_segment;
        // the reference: inside, or the nearest of the four edges
        let reference = |a: &Point, b: &Point, cx: i64, cy: i64, res: f64| {
            let c = square_corners(cx, cy, res);
            if Aabb::new(c[0], c[2]).contains(a) || Aabb::new(c[0], c[2]).contains(b) {
                return 0.0;
            }
            (0..4)
                .map(|i| distance_segment_segment(a, b, &c[i], &c[(i + 1) % 4]))
                .fold(f64::INFINITY, f64::min)
        };
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..20_000 {
            let a = Point::new(next() * 2.0 - 1.0, next() * 2.0 - 1.0);
            // some axis-parallel and some degenerate segments
            let b = match (next() * 4.0) as u32 {
                0 => Point::new(a.x, next() * 2.0 - 1.0),
                1 => Point::new(next() * 2.0 - 1.0, a.y),
                2 if next() < 0.2 => a,
                _ => Point::new(next() * 2.0 - 1.0, next() * 2.0 - 1.0),
            };
            let got = segment_square_distance(&a, &b, 0, -1, 0.3);
            let want = reference(&a, &b, 0, -1, 0.3);
            assert!((got - want).abs() <= 1e-12, "{a:?}-{b:?}: {got} vs {want}");
        }
    }

    #[test]
    fn capsule_through_pillar_is_blocked() {
        let g = room(40, 30, 0.1);
        let c = GridClearance::new(g);
        assert!(!c.capsule_free(&Point::new(0.5, 1.55), &Point::new(3.5, 1.55), 0.2));
        assert!(c.capsule_free(&Point::new(0.5, 0.5), &Point::new(3.5, 0.5), 0.2));
        assert!(!c.capsule_free(&Point::new(0.5, 0.5), &Point::new(3.5, 0.5), 0.45));
        // 3 cm below the pillar (y 1.5 to 1.6): clear up to r = 3 cm, and for
        // r <= 0 only a blocked cell on the segment blocks it
        let (a, b) = (Point::new(0.5, 1.47), Point::new(3.5, 1.47));
        for (r, free) in [(0.04, false), (0.02, true), (0.0, true), (-0.05, true)] {
            assert_eq!(c.capsule_free(&a, &b, r), free, "r {r}");
        }
        assert!(!c.capsule_free(&Point::new(0.5, 1.55), &Point::new(3.5, 1.55), -0.05));
        // the exact bucket test itself: the pillar's square is 1 cm from the
        // segment, so clear for r = 5 mm, touched for r = 2 cm, and clear for
        // any r <= 0 (its centre 6 cm away, nearer than |r|, is no reason to reject)
        let seg = Segment::new(Point::new(1.99, 0.5), Point::new(1.99, 2.5));
        let (bx, by) = ((20 + 1) / BUCKET, (15 + 1) / BUCKET);
        assert!(c.bucket_clear(bx, by, &seg, 0.005));
        assert!(!c.bucket_clear(bx, by, &seg, 0.02));
        assert!(c.bucket_clear(bx, by, &seg, -0.08) && c.bucket_clear(bx, by, &seg, -0.3));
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
