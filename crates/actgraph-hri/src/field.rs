//! The multimodal potential field (eqs. 4.5-4.11) on a grid.
//!
//! Speed comes from the structure (see `docs/hri.md`): the obstacle
//! potential is computed once per map ([`ObstaclePotential`]) and reused by
//! every replan; the sensor models are sampled once into radial look-up
//! tables ([`FieldKernel`]) so a cell costs a square root, two table
//! look-ups and, for the image term, a branch-free `atan2` of a dot and a
//! cross product, all in `f32` over contiguous rows.

use crate::ReliabilityModel;
use actgraph_geometry::{Aabb, Point};

pub use crate::obstacle::{MapTerm, ObstaclePotential};

/// The grid of candidate robot positions: cell centres
/// `x_i = min.x + (i + 0.5) res`, rows = y (row-major from the bottom row).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldGrid {
    /// Lower-left corner of the grid area.
    pub min: [f64; 2],
    /// Cell side (m).
    pub resolution: f64,
    /// Number of columns.
    pub width: usize,
    /// Number of rows.
    pub height: usize,
}

impl FieldGrid {
    /// The grid over an area: `floor(size / res)` cells per axis (at least 1).
    pub fn over(area: &Aabb, resolution: f64) -> Self {
        let n = |len: f64| ((len / resolution + 1e-9).floor() as usize).max(1);
        Self { min: [area.min.x, area.min.y], resolution, width: n(area.width()), height: n(area.height()) }
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.width * self.height
    }

    /// Whether the grid has no cells (never, by construction).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The centre of cell `(ix, iy)`.
    pub fn center(&self, ix: usize, iy: usize) -> Point {
        Point::new(
            self.min[0] + (ix as f64 + 0.5) * self.resolution,
            self.min[1] + (iy as f64 + 0.5) * self.resolution,
        )
    }

    /// The centre of the cell with row-major index `k`.
    pub fn center_of(&self, k: usize) -> Point {
        self.center(k % self.width, k / self.width)
    }

    /// The cell holding `p`, clamped into the grid.
    pub fn cell_of(&self, p: &Point) -> (usize, usize) {
        let f = |v: f64, m: f64, n: usize| (((v - m) / self.resolution).floor().max(0.0) as usize).min(n - 1);
        (f(p.x, self.min[0], self.width), f(p.y, self.min[1], self.height))
    }

    /// Length of the grid's diagonal (m).
    pub fn diagonal(&self) -> f64 {
        self.resolution * ((self.width * self.width + self.height * self.height) as f64).sqrt()
    }
}

/// A model sampled into tables: `r(d, phi) ~ R(d) A(phi)` when the model is
/// separable (checked on a sample grid), else a bilinear 2-D table.
#[derive(Debug, Clone)]
pub struct ModelTable {
    inv_step: f32,
    radial: Vec<f32>,
    /// `A(phi)` on `[0, pi]`, or empty when the model ignores the angle.
    angular: Vec<f32>,
    inv_angle_step: f32,
    /// Non-separable fallback: rows over `d`, columns over `phi`.
    table2d: Option<(Vec<f32>, usize)>,
}

const ANGLE_BINS: usize = 360;
const RADIAL_STEP: f64 = 0.005;
const TABLE2D_STEP: f64 = 0.01;

impl ModelTable {
    /// Samples `model` for distances up to `d_max`.
    pub fn new(model: &dyn ReliabilityModel, d_max: f64) -> Self {
        let d_max = d_max.max(1.0) + 0.1;
        let angle_step = std::f64::consts::PI / ANGLE_BINS as f64;
        let n = (d_max / RADIAL_STEP).ceil() as usize + 2;
        if !model.uses_angle() {
            let radial = (0..n).map(|i| model.evaluate(i as f64 * RADIAL_STEP, 0.0) as f32).collect();
            return Self {
                inv_step: (1.0 / RADIAL_STEP) as f32,
                radial,
                angular: Vec::new(),
                inv_angle_step: 0.0,
                table2d: None,
            };
        }
        // Separability: r(d, phi) r(d*, 0) == r(d, 0) r(d*, phi) with d* the radial peak.
        let radial64: Vec<f64> = (0..n).map(|i| model.evaluate(i as f64 * RADIAL_STEP, 0.0)).collect();
        let (ipk, &peak) =
            radial64.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)).expect("tables have entries");
        let d_peak = ipk as f64 * RADIAL_STEP;
        let angular64: Vec<f64> = (0..=ANGLE_BINS + 1)
            .map(|k| {
                if peak > 0.0 {
                    model.evaluate(d_peak, (k as f64 * angle_step).min(std::f64::consts::PI)) / peak
                } else {
                    0.0
                }
            })
            .collect();
        let separable = peak > 0.0
            && (0..n).step_by(37).all(|i| {
                (0..=ANGLE_BINS).step_by(20).all(|k| {
                    let (d, phi) = (i as f64 * RADIAL_STEP, k as f64 * angle_step);
                    (model.evaluate(d, phi) - radial64[i] * angular64[k]).abs() <= 1e-6
                })
            });
        if separable {
            return Self {
                inv_step: (1.0 / RADIAL_STEP) as f32,
                radial: radial64.iter().map(|&v| v as f32).collect(),
                angular: angular64.iter().map(|&v| v as f32).collect(),
                inv_angle_step: (1.0 / angle_step) as f32,
                table2d: None,
            };
        }
        let nd = (d_max / TABLE2D_STEP).ceil() as usize + 2;
        let na = ANGLE_BINS / 4 + 2;
        let astep = std::f64::consts::PI / (na - 2) as f64;
        let mut t = Vec::with_capacity(nd * na);
        for i in 0..nd {
            for k in 0..na {
                t.push(model.evaluate(i as f64 * TABLE2D_STEP, (k as f64 * astep).min(std::f64::consts::PI))
                    as f32);
            }
        }
        Self {
            inv_step: (1.0 / TABLE2D_STEP) as f32,
            radial: Vec::new(),
            angular: Vec::new(),
            inv_angle_step: (1.0 / astep) as f32,
            table2d: Some((t, na)),
        }
    }

    /// Whether the table went separable (1-D look-ups).
    pub fn is_separable(&self) -> bool {
        self.table2d.is_none()
    }

    #[inline(always)]
    fn radial_at(&self, d: f32) -> f32 {
        lerp_table(&self.radial, d * self.inv_step)
    }

    #[inline(always)]
    fn angular_at(&self, phi: f32) -> f32 {
        lerp_table(&self.angular, phi * self.inv_angle_step)
    }

    /// The tabulated value at `d`, `phi` (rad in `[0, pi]`).
    #[inline(always)]
    pub fn at(&self, d: f32, phi: f32) -> f32 {
        match &self.table2d {
            None if self.angular.is_empty() => self.radial_at(d),
            None => self.radial_at(d) * self.angular_at(phi),
            Some((t, na)) => {
                let na = *na;
                let nd = t.len() / na;
                let (u, v) = (d * self.inv_step, phi * self.inv_angle_step);
                let i = (u as usize).min(nd - 2);
                let k = (v as usize).min(na - 2);
                let (fu, fv) = ((u - i as f32).min(1.0), (v - k as f32).min(1.0));
                let a = t[i * na + k] + fv * (t[i * na + k + 1] - t[i * na + k]);
                let b = t[(i + 1) * na + k] + fv * (t[(i + 1) * na + k + 1] - t[(i + 1) * na + k]);
                a + fu * (b - a)
            }
        }
    }
}

/// Linear interpolation in `table` at the fractional index `t` (clamped to
/// the last interval).
#[inline(always)]
fn lerp_table(table: &[f32], t: f32) -> f32 {
    let i = (t as usize).min(table.len() - 2);
    let f = (t - i as f32).min(1.0);
    table[i] + f * (table[i + 1] - table[i])
}

/// `atan2(y, x)` for `y >= 0` in `[0, pi]`, branch-free, error below 1e-5 rad.
#[inline(always)]
pub fn fast_atan2_pos(y: f32, x: f32) -> f32 {
    let ax = x.abs();
    let (mn, mx) = (y.min(ax), y.max(ax));
    let a = mn / mx.max(1e-30);
    let s = a * a;
    // Minimax polynomial for atan on [0, 1].
    let r = ((((0.0208351 * s - 0.085133) * s + 0.180141) * s - 0.3302995) * s + 0.999866) * a;
    let r = if y > ax { std::f32::consts::FRAC_PI_2 - r } else { r };
    if x < 0.0 { std::f32::consts::PI - r } else { r }
}

/// The sensor models as tables, for one grid size.
#[derive(Debug, Clone)]
pub struct FieldKernel {
    /// `r^I(d, phi)`.
    pub image: ModelTable,
    /// `r^v(d)`.
    pub voice: ModelTable,
    /// The fast path when the image model is separable and the voice model
    /// radial: one interleaved radial table `(R_I, dR_I, R_v, dR_v)` per
    /// step and the angle factor as an affine function or a table.
    fast: Option<FastKernel>,
    /// Beyond this distance from a person (metres) both of their terms stay
    /// below [`TERM_CUTOFF`] and are left out (infinite: never).
    reach: f32,
}

/// A person's terms are left out where `r^I max|A| + r^v` stays below this
/// for good (eq. 4.11's weights are at most 1): the same order as the
/// obstacle potential's cut-off (`exp(-15) = 3e-7`), far below the tables'
/// own interpolation error.
pub const TERM_CUTOFF: f32 = 3e-7;

#[derive(Debug, Clone)]
struct FastKernel {
    inv_step: f32,
    radial: Vec<[f32; 4]>,
    /// `A(phi) = a0 + a1 phi` when affine (exactly, within 1e-6).
    affine: Option<(f32, f32)>,
    inv_angle_step: f32,
    angular: Vec<[f32; 2]>,
}

impl FieldKernel {
    /// Tables covering every distance up to `d_max`.
    pub fn new(image: &dyn ReliabilityModel, voice: &dyn ReliabilityModel, d_max: f64) -> Self {
        let (image, voice) = (ModelTable::new(image, d_max), ModelTable::new(voice, d_max));
        let fast = (image.is_separable()
            && !image.angular.is_empty()
            && voice.angular.is_empty()
            && voice.is_separable())
        .then(|| {
            let n = image.radial.len().min(voice.radial.len());
            let radial = (0..n - 1)
                .map(|i| {
                    let (a, b) = (image.radial[i], voice.radial[i]);
                    [a, image.radial[i + 1] - a, b, voice.radial[i + 1] - b]
                })
                .collect();
            let ang = &image.angular;
            let step = 1.0 / f64::from(image.inv_angle_step);
            let a0 = f64::from(ang[0]);
            let a1 = (f64::from(ang[ANGLE_BINS]) - a0) / (ANGLE_BINS as f64 * step);
            let affine = ang[..=ANGLE_BINS]
                .iter()
                .enumerate()
                .all(|(k, &v)| (f64::from(v) - (a0 + a1 * k as f64 * step)).abs() < 1e-6)
                .then_some((a0 as f32, a1 as f32));
            FastKernel {
                inv_step: image.inv_step,
                radial,
                affine,
                inv_angle_step: image.inv_angle_step,
                angular: ang.windows(2).map(|w| [w[0], w[1] - w[0]]).collect(),
            }
        });
        let reach = fast.as_ref().map_or(f32::INFINITY, |k| {
            let amax = match k.affine {
                Some((a0, a1)) => a0.abs().max((a0 + a1 * std::f32::consts::PI).abs()),
                None => k.angular.iter().fold(0.0f32, |m, a| m.max(a[0].abs())),
            };
            match k.radial.iter().rposition(|e| e[0].abs() * amax + e[2].abs() >= TERM_CUTOFF) {
                // still above at the end of the table: no cut-off
                Some(i) if i + 1 >= k.radial.len() => f32::INFINITY,
                // the interval after the last entry above the cut-off still interpolates to it
                Some(i) => (i + 2) as f32 / k.inv_step,
                None => 0.0,
            }
        });
        Self { image, voice, fast, reach }
    }

    /// The same tables without the cut-off of far terms ([`TERM_CUTOFF`]).
    pub fn without_cutoff(mut self) -> Self {
        self.reach = f32::INFINITY;
        self
    }

    /// The distance beyond which a person's terms are left out.
    pub fn reach(&self) -> f32 {
        self.reach
    }

    /// Whether the fast path (interleaved radial tables) is used.
    pub fn is_fast(&self) -> bool {
        self.fast.is_some()
    }
}

/// Adds one person's terms to a row: the general path.
#[allow(clippy::too_many_arguments)]
fn person_row_general(
    k: &FieldKernel,
    row: &mut [f32],
    xs: &[f32],
    p: (f32, f32, f32, f32),
    y: f32,
    wimg: f32,
    wv: f32,
) {
    let (px, py, fx, fy) = p;
    let dy = y - py;
    for (v, &x) in row.iter_mut().zip(xs) {
        let dx = x - px;
        let d = (dx * dx + dy * dy).sqrt();
        let phi = fast_atan2_pos((dx * fy - dy * fx).abs(), dx * fx + dy * fy);
        *v -= wimg * k.image.at(d, phi) + wv * k.voice.at(d, 0.0);
    }
}

/// `floor(t)` as an integer and as a float for `0 <= t < 2^22`, without a
/// float-to-int conversion (Rust's saturating `as` does not vectorise on
/// x86-64's baseline SSE2): `t - 1/2` rounded to an integer by adding
/// `1.5 * 2^23`, read from the sum's mantissa bits. At an integer `t` it
/// may give `t - 1`; the fraction `t - floor` is then 1, still exact for
/// linear interpolation.
#[inline(always)]
fn floor_index(t: f32) -> (i32, f32) {
    const MAGIC: f32 = 12_582_912.0;
    let r = (t - 0.5) + MAGIC;
    ((r.to_bits() as i32).wrapping_sub(0x4B40_0000), r - MAGIC)
}

/// Scratch rows for [`person_row_fast`] with a tabulated angle factor: per
/// cell of a row, the radial table index and fraction and the angle table
/// fraction and index (the affine path needs none).
#[derive(Debug, Default)]
struct RowScratch {
    idx: Vec<i32>,
    frac: Vec<f32>,
    ang: Vec<f32>,
    aidx: Vec<i32>,
}

/// Adds one person's terms to a row: the fast path. With an affine angle
/// factor, one pass over blocks of 8 cells: distance, angle, table
/// positions and the weighted angle factor on vectors (no table look-ups,
/// no float-to-int conversion), then the 8 16-byte table reads, then the
/// arithmetic on vectors again. With a tabulated angle factor, two passes
/// over the row through the scratch: the same first part, then the two
/// look-ups per cell.
#[allow(clippy::too_many_arguments)]
fn person_row_fast(
    k: &FastKernel,
    row: &mut [f32],
    xs: &[f32],
    p: (f32, f32, f32, f32),
    y: f32,
    wimg: f32,
    wv: f32,
    s: &mut RowScratch,
) {
    let (px, py, fx, fy) = p;
    let dy = y - py;
    let dy2 = dy * dy;
    let lastf = (k.radial.len() - 1) as f32;
    let inv = k.inv_step;
    let n = row.len();
    let position = |x: f32| {
        let dx = x - px;
        let t = (dx * dx + dy2).sqrt() * inv;
        // beyond the table: index last, fraction 1 (its end value); the
        // index is taken below last + 1 so that floor_index cannot round down there
        let (i, fl) = floor_index(t.min(lastf + 0.75));
        let f = t.min(lastf + 1.0) - fl;
        let phi = fast_atan2_pos((dx * fy - dy * fx).abs(), dx * fx + dy * fy);
        (i, f, phi)
    };
    match k.affine {
        Some((a0, a1)) => {
            let (b0, b1) = (wimg * a0, wimg * a1);
            let last = k.radial.len() - 1;
            // one pass, LANES cells at a time: the positions on vectors, then
            // the LANES 16-byte reads, then the arithmetic on vectors again
            const LANES: usize = 8;
            let mut vq = row.chunks_exact_mut(LANES);
            let mut xq = xs.chunks_exact(LANES);
            for (v, x) in (&mut vq).zip(&mut xq) {
                let (mut i, mut f, mut a) = ([0i32; LANES], [0f32; LANES], [0f32; LANES]);
                for l in 0..LANES {
                    let (ii, ff, phi) = position(x[l]);
                    (i[l], f[l], a[l]) = (ii, ff, b0 + b1 * phi);
                }
                let e: [[f32; 4]; LANES] = std::array::from_fn(|l| k.radial[(i[l] as usize).min(last)]);
                for l in 0..LANES {
                    v[l] -= a[l] * (e[l][0] + f[l] * e[l][1]) + wv * (e[l][2] + f[l] * e[l][3]);
                }
            }
            for (v, &x) in vq.into_remainder().iter_mut().zip(xq.remainder()) {
                let (i, f, phi) = position(x);
                let e = k.radial[(i as usize).min(last)];
                *v -= (b0 + b1 * phi) * (e[0] + f * e[1]) + wv * (e[2] + f * e[3]);
            }
        }
        None => {
            s.idx.resize(n, 0);
            s.frac.resize(n, 0.0);
            s.ang.resize(n, 0.0);
            s.aidx.resize(n, 0);
            let alastf = (k.angular.len() - 1) as f32;
            let ia = k.inv_angle_step;
            for ((((i, f), g), j), &x) in
                s.idx.iter_mut().zip(s.frac.iter_mut()).zip(s.ang.iter_mut()).zip(s.aidx.iter_mut()).zip(xs)
            {
                let (ii, ff, phi) = position(x);
                let ta = phi * ia;
                let (jj, fl) = floor_index(ta.min(alastf + 0.75));
                (*i, *f, *g, *j) = (ii, ff, ta.min(alastf + 1.0) - fl, jj);
            }
            for ((((v, &i), &f), &g), &j) in row.iter_mut().zip(&s.idx).zip(&s.frac).zip(&s.ang).zip(&s.aidx)
            {
                let e = k.radial[i as usize];
                let ea = k.angular[j as usize];
                *v -= wimg * (e[0] + f * e[1]) * (ea[0] + g * ea[1]) + wv * (e[2] + f * e[3]);
            }
        }
    }
}

/// A person as the field sees them.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldPerson {
    /// Object id.
    pub id: String,
    /// Planar position.
    pub position: Point,
    /// Facing (yaw, rad).
    pub facing: f64,
    /// Held reliability `r_held,i` in `[0, 1]`.
    pub held: f64,
}

/// One evaluated field.
#[derive(Debug, Clone)]
pub struct Field {
    /// The grid.
    pub grid: FieldGrid,
    /// `P` per cell, row-major, rows = y.
    pub values: Vec<f32>,
    /// Row-major index of the first minimum.
    pub min_index: usize,
}

impl Field {
    /// The value of the first minimum.
    pub fn min_value(&self) -> f32 {
        self.values[self.min_index]
    }

    /// The centre of the minimum cell.
    pub fn min_position(&self) -> Point {
        self.grid.center_of(self.min_index)
    }

    /// The first minimum among cells whose clearance is at least `r`.
    pub fn min_where_clear(&self, obstacles: &ObstaclePotential, r: f64) -> Option<usize> {
        self.min_where(obstacles.clearance(), r)
    }

    /// The first minimum among cells whose entry of `clearance` (one per
    /// cell, row-major) is at least `r`: [`Field::min_where_clear`] with a
    /// clearance of one's own, e.g. minus infinity where the people do not
    /// fit into the camera's view ([`crate::view::ViewMap::clearance_in_view`]).
    pub fn min_where(&self, clearance: &[f32], r: f64) -> Option<usize> {
        assert_eq!(clearance.len(), self.values.len(), "one clearance per cell");
        first_min(&self.values, Some((clearance, r as f32))).map(|(k, _)| k)
    }
}

/// Lanes of the minimum searches: per-lane minima need no reassociation,
/// so the search vectorises.
const LANES: usize = 8;
/// Cells per block of the minimum search.
const BLOCK: usize = 512;

/// The smallest value in `values` (among the cells with clearance `>= r`
/// when `clear` is given), by lanes; infinity when there is none.
#[inline]
fn block_min(values: &[f32], clear: Option<(&[f32], f32)>) -> f32 {
    let mut acc = [f32::INFINITY; LANES];
    let vc = values.chunks_exact(LANES);
    let vr = vc.remainder();
    match clear {
        None => {
            for ch in vc {
                for (a, &v) in acc.iter_mut().zip(ch) {
                    *a = if v < *a { v } else { *a };
                }
            }
            for (a, &v) in acc.iter_mut().zip(vr) {
                *a = if v < *a { v } else { *a };
            }
        }
        Some((c, r)) => {
            let cc = c.chunks_exact(LANES);
            let cr = cc.remainder();
            for (ch, cl) in vc.zip(cc) {
                for ((a, &v), &c) in acc.iter_mut().zip(ch).zip(cl) {
                    *a = if c >= r && v < *a { v } else { *a };
                }
            }
            for ((a, &v), &c) in acc.iter_mut().zip(vr).zip(cr) {
                *a = if c >= r && v < *a { v } else { *a };
            }
        }
    }
    acc.iter().fold(f32::INFINITY, |a, &b| if b < a { b } else { a })
}

/// The first minimum of `values` (row-major index and value), among the
/// cells whose clearance is at least `r` when `clear` is given: the
/// minimum of each block of cells by lanes, then the first cell with the
/// smallest value in the first block that has it.
fn first_min(values: &[f32], clear: Option<(&[f32], f32)>) -> Option<(usize, f32)> {
    let mut best: Option<(usize, f32)> = None;
    for (b, ch) in values.chunks(BLOCK).enumerate() {
        let o = b * BLOCK;
        let m = block_min(ch, clear.map(|(c, r)| (&c[o..o + ch.len()], r)));
        if best.is_none_or(|(_, v)| m < v) {
            best = Some((b, m));
        }
    }
    let (b, m) = best?;
    let o = b * BLOCK;
    let ch = &values[o..(o + BLOCK).min(values.len())];
    let k = match clear {
        // (infinity: no finite value; the first cell that qualifies)
        None => ch.iter().position(|&v| v == m || m == f32::INFINITY),
        Some((c, r)) => ch.iter().zip(&c[o..]).position(|(&v, &c)| c >= r && (v == m || m == f32::INFINITY)),
    };
    match k {
        Some(k) => Some((o + k, ch[k])),
        // no clear cell in the first block of infinities: look further
        None => clear.and_then(|(c, r)| c.iter().position(|&c| c >= r).map(|k| (k, values[k]))),
    }
}

/// The weights of eq. 4.11 for one person: `P_i = -img * r^I - voice * r^v`.
fn weights(people: &[FieldPerson], w_s: f64) -> (f64, Vec<f32>) {
    let r_ave = if people.is_empty() {
        0.0
    } else {
        people.iter().map(|p| p.held).sum::<f64>() / people.len() as f64
    };
    let img: Vec<f32> = people.iter().map(|p| ((1.0 - r_ave * w_s) * (1.0 - p.held)) as f32).collect();
    (r_ave * w_s, img)
}

/// What every row of one evaluation shares.
struct Eval<'a> {
    kernel: &'a FieldKernel,
    xs: Vec<f32>,
    /// Position and facing vector of each person, and the image weight.
    people: Vec<((f32, f32, f32, f32), f32)>,
    wv: f32,
    y0: f64,
    res: f64,
}

impl<'a> Eval<'a> {
    fn new(grid: &FieldGrid, kernel: &'a FieldKernel, people: &[FieldPerson], w_s: f64) -> Self {
        let (wv, wi) = weights(people, w_s);
        let xs = (0..grid.width).map(|i| (grid.min[0] + (i as f64 + 0.5) * grid.resolution) as f32).collect();
        let people = people
            .iter()
            .zip(wi)
            .map(|(p, w)| {
                ((p.position.x as f32, p.position.y as f32, p.facing.cos() as f32, p.facing.sin() as f32), w)
            })
            .collect();
        Self { kernel, xs, people, wv: wv as f32, y0: grid.min[1], res: grid.resolution }
    }

    /// Adds the people's terms to row `j` (which holds `P^O`), each within
    /// its reach.
    fn row(&self, j: usize, row: &mut [f32], scratch: &mut RowScratch) {
        let y = (self.y0 + (j as f64 + 0.5) * self.res) as f32;
        let reach = self.kernel.reach;
        for &(p, wimg) in &self.people {
            let (lo, hi) = self.span(p.0, y - p.1, reach);
            if lo >= hi {
                continue;
            }
            let (row, xs) = (&mut row[lo..hi], &self.xs[lo..hi]);
            match &self.kernel.fast {
                Some(k) => person_row_fast(k, row, xs, p, y, wimg, self.wv, scratch),
                None => person_row_general(self.kernel, row, xs, p, y, wimg, self.wv),
            }
        }
    }

    /// The cells `lo..hi` of a row `dy` from a person at `px` that may be
    /// within `reach` of them (a cell more on either side).
    fn span(&self, px: f32, dy: f32, reach: f32) -> (usize, usize) {
        let n = self.xs.len();
        if !reach.is_finite() {
            return (0, n);
        }
        if dy.abs() >= reach {
            return (0, 0);
        }
        let half = f64::from((reach * reach - dy * dy).sqrt());
        let x0 = f64::from(self.xs[0]) - 0.5 * self.res;
        let cell = |x: f64| ((x - x0) / self.res).floor();
        let lo = (cell(f64::from(px) - half) - 1.0).clamp(0.0, n as f64) as usize;
        let hi = (cell(f64::from(px) + half) + 2.0).clamp(0.0, n as f64) as usize;
        (lo, hi)
    }
}

/// Evaluates eq. 4.11 over the grid into `out` (reused between calls):
/// `P = sum_i [(1 - r_ave w_s) P^I_i + r_ave w_s P^V_i] + P^O`, with
/// `P^I_i = -(1 - r_held,i) r^I(d_i, phi_i)` and `P^V_i = -r^v(d_i)`.
pub fn evaluate_into(
    obstacles: &ObstaclePotential,
    kernel: &FieldKernel,
    people: &[FieldPerson],
    w_s: f64,
    mut out: Vec<f32>,
) -> Field {
    let grid = *obstacles.grid();
    let e = Eval::new(&grid, kernel, people, w_s);
    out.clear();
    out.extend_from_slice(obstacles.potential());
    let mut scratch = RowScratch::default();
    for (j, row) in out.chunks_mut(grid.width).enumerate() {
        e.row(j, row, &mut scratch);
    }
    let min_index = first_min(&out, None).map_or(0, |(k, _)| k);
    Field { grid, values: out, min_index }
}

/// Grids with at least this many cells are evaluated on all cores by
/// [`evaluate_parallel`]; smaller ones are not worth the threads.
pub const PARALLEL_MIN_CELLS: usize = 32_768;

/// [`evaluate`] with the rows spread over the cores (rayon); the result is
/// identical (each row is computed the same way, the minimum is the first
/// in row-major order).
pub fn evaluate_parallel(
    obstacles: &ObstaclePotential,
    kernel: &FieldKernel,
    people: &[FieldPerson],
    w_s: f64,
) -> Field {
    use rayon::prelude::*;
    let grid = *obstacles.grid();
    if grid.len() < PARALLEL_MIN_CELLS {
        return evaluate(obstacles, kernel, people, w_s);
    }
    let e = Eval::new(&grid, kernel, people, w_s);
    let mut out = obstacles.potential().to_vec();
    let w = grid.width;
    // blocks of rows: the first minimum of each, then the first of those
    let rows_per_block = (PARALLEL_MIN_CELLS / 4).div_ceil(w).max(1);
    let block_min: Vec<Option<(usize, f32)>> = out
        .par_chunks_mut(w * rows_per_block)
        .enumerate()
        .map_init(RowScratch::default, |scratch, (b, block)| {
            for (r, row) in block.chunks_mut(w).enumerate() {
                e.row(b * rows_per_block + r, row, scratch);
            }
            first_min(block, None).map(|(k, v)| (b * rows_per_block * w + k, v))
        })
        .collect();
    let mut best: Option<(usize, f32)> = None;
    for m in block_min.into_iter().flatten() {
        if best.is_none_or(|(_, v)| m.1 < v) {
            best = Some(m);
        }
    }
    Field { grid, values: out, min_index: best.map_or(0, |(k, _)| k) }
}

/// [`evaluate_into`] with a fresh buffer.
pub fn evaluate(
    obstacles: &ObstaclePotential,
    kernel: &FieldKernel,
    people: &[FieldPerson],
    w_s: f64,
) -> Field {
    evaluate_into(obstacles, kernel, people, w_s, Vec::new())
}

/// Distance and angle `phi` (rad) from a person to a robot position.
pub fn distance_and_angle(person: &FieldPerson, at: &Point) -> (f64, f64) {
    let v = at - person.position;
    let d = v.norm();
    let (c, s) = (person.facing.cos(), person.facing.sin());
    let phi = (v.x * s - v.y * c).abs().atan2(v.x * c + v.y * s);
    (d, phi)
}

/// The exact (untabulated) eq. 4.11 at one position, for checks.
pub fn evaluate_exact(
    image: &dyn ReliabilityModel,
    voice: &dyn ReliabilityModel,
    people: &[FieldPerson],
    w_s: f64,
    obstacle_potential: f64,
    at: &Point,
) -> f64 {
    let (wv, wi) = weights(people, w_s);
    let mut p = obstacle_potential;
    for (person, &wimg) in people.iter().zip(&wi) {
        let (d, phi) = distance_and_angle(person, at);
        p -= f64::from(wimg) * image.evaluate(d, phi) + wv * voice.evaluate(d, phi);
    }
    p
}

#[cfg(test)]
mod parallel_tests {
    use super::*;
    use crate::model::testing::{PeerImage, PeerVoice};
    use crate::settings::ObstacleSettings;
    use actgraph_geometry::{Aabb, ObstacleSet};

    /// A square room of `side` metres with nothing in it.
    pub(super) fn open_room(side: f64) -> ObstacleSet {
        ObstacleSet::new(vec![], Some(Aabb::new(Point::new(0.0, 0.0), Point::new(side, side))), None, 1.0)
    }

    #[test]
    fn parallel_evaluation_is_identical() {
        let set = open_room(10.0);
        let grid = FieldGrid::over(&set.extent(), 0.05);
        assert!(grid.len() >= PARALLEL_MIN_CELLS);
        let po = ObstaclePotential::compute(&set, true, &grid, &ObstacleSettings::default());
        let kernel = FieldKernel::new(&PeerImage, &PeerVoice, grid.diagonal());
        let people: Vec<FieldPerson> = (0..4)
            .map(|i| FieldPerson {
                id: format!("p{i}"),
                position: Point::new(2.0 + 2.0 * i as f64, 3.0 + i as f64),
                facing: 0.7 * i as f64,
                held: 0.2 * i as f64,
            })
            .collect();
        let a = evaluate(&po, &kernel, &people, 0.5);
        let b = evaluate_parallel(&po, &kernel, &people, 0.5);
        assert_eq!(a.min_index, b.min_index);
        assert!(a.values.iter().zip(&b.values).all(|(x, y)| x.to_bits() == y.to_bits()));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::testing::{PeerImage, PeerVoice};
    use crate::settings::ObstacleSettings;
    use actgraph_geometry::{Obstacle, ObstacleKind, ObstacleSet, PlacedShape};

    fn person(id: &str, x: f64, y: f64, yaw: f64, held: f64) -> FieldPerson {
        FieldPerson { id: id.into(), position: Point::new(x, y), facing: yaw, held }
    }

    #[test]
    fn fast_atan2_matches_std() {
        let mut worst = 0.0f32;
        for k in 0..2000 {
            let a = k as f32 / 2000.0 * std::f32::consts::PI;
            for r in [0.01f32, 1.0, 30.0] {
                let (y, x) = (r * a.sin().abs(), r * a.cos());
                worst = worst.max((fast_atan2_pos(y, x) - y.atan2(x)).abs());
            }
        }
        assert!(worst < 2e-5, "{worst}");
        assert_eq!(fast_atan2_pos(0.0, 0.0), 0.0);
    }

    #[test]
    fn first_min_is_the_first_minimum_of_a_plain_scan() {
        let naive = |v: &[f32], c: Option<(&[f32], f32)>| {
            let mut best: Option<(usize, f32)> = None;
            for (k, &x) in v.iter().enumerate() {
                if c.is_none_or(|(c, r)| c[k] >= r) && best.is_none_or(|(_, b)| x < b) {
                    best = Some((k, x));
                }
            }
            best
        };
        let mut seed = 7u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 40) as f32 / (1u64 << 24) as f32
        };
        for n in [1usize, 7, 8, 511, 512, 513, 5000] {
            // few distinct values: many ties
            let v: Vec<f32> = (0..n).map(|_| (next() * 6.0).floor() - 3.0).collect();
            let c: Vec<f32> = (0..n).map(|_| next()).collect();
            assert_eq!(first_min(&v, None), naive(&v, None), "{n}");
            for r in [0.0, 0.5, 0.99, 2.0] {
                assert_eq!(first_min(&v, Some((&c, r))), naive(&v, Some((&c, r))), "{n} {r}");
            }
            let inf = vec![f32::INFINITY; n];
            assert_eq!(first_min(&inf, None), Some((0, f32::INFINITY)));
            assert_eq!(first_min(&inf, Some((&c, 0.5))), naive(&inf, Some((&c, 0.5))), "{n}");
        }
    }

    #[test]
    fn floor_index_is_floor_or_one_below_at_integers() {
        for k in 0..200_000u32 {
            let t = k as f32 * 0.037;
            let (i, f) = floor_index(t);
            assert_eq!(i as f32, f);
            assert!(t - f >= 0.0 && t - f <= 1.0, "{t} {i}");
            assert!(i as f32 == t.floor() || (t == t.floor() && i as f32 == t - 1.0), "{t} {i}");
        }
    }

    /// A separable model whose angle factor is not affine: the fast path
    /// with the angle table.
    #[derive(Debug)]
    struct CosAngle;
    impl ReliabilityModel for CosAngle {
        fn name(&self) -> &str {
            "cos"
        }
        fn evaluate(&self, d: f64, phi: f64) -> f64 {
            PeerImage.evaluate(d, 0.0) * (0.6 + 0.4 * phi.cos())
        }
        fn parameters(&self) -> Vec<crate::Parameter> {
            Vec::new()
        }
        fn with_parameters(&self, _: &[f64]) -> Result<Box<dyn ReliabilityModel>, crate::ModelError> {
            Ok(Box::new(CosAngle))
        }
    }

    #[test]
    fn separable_angle_tables_match_the_exact_formula() {
        let (set, grid) = room();
        let po = ObstaclePotential::compute(&set, true, &grid, &ObstacleSettings::default());
        let kernel = FieldKernel::new(&CosAngle, &PeerVoice, grid.diagonal());
        assert!(kernel.is_fast() && kernel.fast.as_ref().is_some_and(|k| k.affine.is_none()));
        let people = [person("a", 3.0, 3.0, 0.4, 0.3), person("b", 0.2, 4.9, -2.0, 0.6)];
        let f = evaluate(&po, &kernel, &people, 0.5);
        for k in (0..grid.len()).step_by(7) {
            let p = grid.center_of(k);
            let e = evaluate_exact(&CosAngle, &PeerVoice, &people, 0.5, f64::from(po.potential()[k]), &p);
            assert!((f64::from(f.values[k]) - e).abs() < 2e-4, "{p}: {} vs {e}", f.values[k]);
        }
    }

    #[test]
    fn grid_matches_the_peer_convention() {
        let g = FieldGrid::over(&Aabb::new(Point::new(0.0, 0.0), Point::new(10.0, 6.0)), 0.05);
        assert_eq!((g.width, g.height), (200, 120));
        assert!((g.center(0, 0) - Point::new(0.025, 0.025)).norm() < 1e-12);
        assert_eq!(g.cell_of(&Point::new(9.99, 0.01)), (199, 0));
        assert_eq!(g.cell_of(&Point::new(-3.0, 100.0)), (0, 119));
    }

    #[test]
    fn separable_model_tables_are_accurate() {
        let t = ModelTable::new(&PeerImage, 15.0);
        assert!(t.is_separable());
        for &d in &[0.0, 0.3, 1.1, 2.7, 9.9] {
            for &phi in &[0.0f64, 0.4, 1.5, 3.1] {
                let e = PeerImage.evaluate(d, phi);
                assert!((f64::from(t.at(d as f32, phi as f32)) - e).abs() < 1e-4, "{d} {phi}");
            }
        }
    }

    #[derive(Debug)]
    struct Coupled;
    impl ReliabilityModel for Coupled {
        fn name(&self) -> &str {
            "coupled"
        }
        fn evaluate(&self, d: f64, phi: f64) -> f64 {
            (-(d - 1.0 - phi).powi(2)).exp()
        }
        fn parameters(&self) -> Vec<crate::Parameter> {
            Vec::new()
        }
        fn with_parameters(&self, _: &[f64]) -> Result<Box<dyn ReliabilityModel>, crate::ModelError> {
            Ok(Box::new(Coupled))
        }
    }

    #[test]
    fn non_separable_models_use_a_2d_table() {
        let t = ModelTable::new(&Coupled, 6.0);
        assert!(!t.is_separable());
        for &(d, phi) in &[(0.5f64, 0.2f64), (2.0, 1.0), (3.3, 2.9)] {
            assert!((f64::from(t.at(d as f32, phi as f32)) - Coupled.evaluate(d, phi)).abs() < 2e-3);
        }
    }

    fn room() -> (ObstacleSet, FieldGrid) {
        let b = Aabb::new(Point::new(0.0, 0.0), Point::new(6.0, 5.0));
        let obs = vec![
            Obstacle::new(
                "person1",
                ObstacleKind::Object,
                PlacedShape::Circle { center: Point::new(3.0, 3.0), radius: 0.3 },
            ),
            Obstacle::new(
                "table",
                ObstacleKind::Polygon,
                PlacedShape::Polygon {
                    vertices: vec![
                        Point::new(1.0, 1.0),
                        Point::new(2.0, 1.0),
                        Point::new(2.0, 1.5),
                        Point::new(1.0, 1.5),
                    ],
                },
            ),
        ];
        (ObstacleSet::new(obs, Some(b), None, 1.0), FieldGrid::over(&b, 0.05))
    }

    #[test]
    fn obstacle_clearance_is_exact_at_cell_centres() {
        let (set, grid) = room();
        let po = ObstaclePotential::compute(&set, true, &grid, &ObstacleSettings::default());
        for k in (0..grid.len()).step_by(97) {
            let p = grid.center_of(k);
            let exact = set.clearance(&p, 1.5);
            assert!((f64::from(po.clearance()[k]) - exact).abs() < 1e-4, "{p} {exact}");
            let pot = if exact >= 1.5 { 0.0 } else { (-exact / 0.1).exp() };
            assert!((f64::from(po.potential()[k]) - pot).abs() < 1e-4);
        }
        let (ix, iy) = grid.cell_of(&Point::new(1.5, 1.25));
        assert_eq!(po.potential()[iy * grid.width + ix], 1.0);
    }

    #[test]
    fn far_terms_below_the_cutoff_are_left_out_and_change_nothing_that_matters() {
        let set = super::parallel_tests::open_room(40.0);
        let grid = FieldGrid::over(&set.extent(), 0.1);
        let po = ObstaclePotential::compute(&set, true, &grid, &ObstacleSettings::default());
        let kernel = FieldKernel::new(&PeerImage, &PeerVoice, grid.diagonal());
        // the peer's models fall below 3e-7 beyond about 20 m (the image term's tail)
        assert!((15.0..25.0).contains(&kernel.reach()), "reach {}", kernel.reach());
        let full = kernel.clone().without_cutoff();
        assert_eq!(full.reach(), f32::INFINITY);
        let people = [
            person("a", 1.0, 1.0, 0.3, 0.2),
            person("b", 39.0, 2.0, 2.0, 0.7),
            person("c", 20.0, 20.0, -1.0, 0.5),
            person("d", 5.0, 38.0, 3.0, 0.0),
        ];
        let cut = evaluate(&po, &kernel, &people, 0.5);
        let all = evaluate(&po, &full, &people, 0.5);
        let worst = cut.values.iter().zip(&all.values).map(|(a, b)| (a - b).abs()).fold(0.0f32, f32::max);
        assert!(worst <= people.len() as f32 * (TERM_CUTOFF + 1e-7), "largest change {worst}");
        assert!(worst > 0.0, "some far cells lost a term");
        assert_eq!(cut.min_index, all.min_index);
        // a person whose reach covers no cell of the row adds nothing to it
        let e = Eval::new(&grid, &kernel, &people, 0.5);
        assert_eq!(e.span(1.0, 30.0, kernel.reach()), (0, 0));
        let (lo, hi) = e.span(1.0, 0.0, kernel.reach());
        assert!(lo == 0 && hi < grid.width && hi as f32 * 0.1 > kernel.reach());
    }

    #[test]
    fn field_matches_the_exact_formula_and_finds_the_peak_distance() {
        let (set, grid) = room();
        let po = ObstaclePotential::compute(&set, true, &grid, &ObstacleSettings::default());
        let kernel = FieldKernel::new(&PeerImage, &PeerVoice, grid.diagonal());
        assert!(kernel.is_fast());
        let people = [person("person1", 3.0, 3.0, -std::f64::consts::FRAC_PI_2, 0.0)];
        let f = evaluate(&po, &kernel, &people, 0.1);
        // The general (2-D table) path agrees with the exact formula too.
        let general = FieldKernel::new(&Coupled, &PeerVoice, grid.diagonal());
        assert!(!general.is_fast());
        let g = evaluate(&po, &general, &people, 0.1);
        for k in (0..grid.len()).step_by(103) {
            let p = grid.center_of(k);
            let e = evaluate_exact(&Coupled, &PeerVoice, &people, 0.1, f64::from(po.potential()[k]), &p);
            assert!((f64::from(g.values[k]) - e).abs() < 3e-3, "{p}: {} vs {e}", g.values[k]);
        }
        for k in (0..grid.len()).step_by(101) {
            let p = grid.center_of(k);
            let e = evaluate_exact(&PeerImage, &PeerVoice, &people, 0.1, f64::from(po.potential()[k]), &p);
            assert!((f64::from(f.values[k]) - e).abs() < 2e-4, "{p}: {} vs {e}", f.values[k]);
        }
        // Nobody observed yet: image only, the peak 1.1 m in front of the person.
        let m = f.min_position();
        assert!((m.x - 3.0).abs() < 0.06 && (m.y - 1.9).abs() < 0.06, "{m}");
        assert!((f64::from(f.min_value()) + 0.46).abs() < 0.005, "{}", f.min_value());
    }

    #[test]
    fn voice_weight_pulls_taking_orders_closer() {
        let (set, grid) = room();
        let po = ObstaclePotential::compute(&set, true, &grid, &ObstacleSettings::default());
        let kernel = FieldKernel::new(&PeerImage, &PeerVoice, grid.diagonal());
        let people = [person("person1", 3.0, 3.0, -std::f64::consts::FRAC_PI_2, 0.45)];
        let d = |w_s: f64| {
            let f = evaluate(&po, &kernel, &people, w_s);
            (f.min_position() - people[0].position).norm()
        };
        assert!(d(0.9) + 0.1 < d(0.1), "{} {}", d(0.9), d(0.1));
    }

    #[test]
    fn clear_minimum_respects_the_footprint() {
        let (set, grid) = room();
        let po = ObstaclePotential::compute(&set, true, &grid, &ObstacleSettings::default());
        let kernel = FieldKernel::new(&PeerImage, &PeerVoice, grid.diagonal());
        let people = [person("person1", 3.0, 3.0, 0.0, 0.9)];
        let f = evaluate(&po, &kernel, &people, 0.9);
        let k = f.min_where_clear(&po, 0.3).unwrap();
        assert!(po.clearance()[k] >= 0.3);
        assert!(f.values[k] >= f.min_value());
    }
}
