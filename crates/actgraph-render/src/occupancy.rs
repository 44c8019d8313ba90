//! The occupancy map as grey cells: runs of blocked cells of a row, merged
//! upwards with identical runs of the rows above into rectangles, written
//! as `<path>`s; or, when that would be too big, one embedded PNG.

use crate::canvas::{PathData, Transform, num};
use crate::palette;
use actgraph_geometry::{CellState, OccupancyGrid, Point};
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// Above this many bytes of path data the map is embedded as a PNG.
pub(crate) const MAX_PATH_BYTES: usize = 3_000_000;

/// Rectangles per `<path>` element (keeps single attributes small).
const RECTS_PER_PATH: usize = 400;

/// A rectangle of blocked cells `[x0, x1) x [y0, y1)` (cell indices).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct CellRect {
    x0: usize,
    x1: usize,
    y0: usize,
    y1: usize,
}

/// Runs of equal blocked cells in one row: `(x0, x1, occupied?)`.
fn row_runs(grid: &OccupancyGrid, iy: usize) -> Vec<(usize, usize, bool)> {
    let mut runs = Vec::new();
    let mut ix = 0;
    while ix < grid.width() {
        let s = grid.cell(ix, iy);
        if s == CellState::Free {
            ix += 1;
            continue;
        }
        let start = ix;
        while ix < grid.width() && grid.cell(ix, iy) == s {
            ix += 1;
        }
        runs.push((start, ix, s == CellState::Occupied));
    }
    runs
}

/// Maximal vertical stacks of identical row runs, split into occupied and
/// unknown cells, in a deterministic order.
fn blocked_rects(grid: &OccupancyGrid) -> (Vec<CellRect>, Vec<CellRect>) {
    let mut open: BTreeMap<(usize, usize, bool), usize> = BTreeMap::new();
    let (mut occupied, mut unknown) = (Vec::new(), Vec::new());
    let mut emit = |x0: usize, x1: usize, occ: bool, y0: usize, y1: usize| {
        let r = CellRect { x0, x1, y0, y1 };
        if occ { occupied.push(r) } else { unknown.push(r) }
    };
    for iy in 0..grid.height() {
        let runs = row_runs(grid, iy);
        let keys: std::collections::BTreeSet<(usize, usize, bool)> = runs.iter().copied().collect();
        let closed: Vec<_> = open.keys().filter(|k| !keys.contains(k)).copied().collect();
        for k in closed {
            let y0 = open.remove(&k).expect("open key");
            emit(k.0, k.1, k.2, y0, iy);
        }
        for k in runs {
            open.entry(k).or_insert(iy);
        }
    }
    for (k, y0) in open {
        emit(k.0, k.1, k.2, y0, grid.height());
    }
    occupied.sort_unstable_by_key(|r| (r.y0, r.x0));
    unknown.sort_unstable_by_key(|r| (r.y0, r.x0));
    (occupied, unknown)
}

fn rect_corners(grid: &OccupancyGrid, t: &Transform, r: &CellRect) -> [(f64, f64); 4] {
    let res = grid.resolution();
    let o = grid.origin();
    let (x0, x1) = (r.x0 as f64 * res, r.x1 as f64 * res);
    let (y0, y1) = (r.y0 as f64 * res, r.y1 as f64 * res);
    [(x0, y0), (x1, y0), (x1, y1), (x0, y1)].map(|(x, y)| t.apply(&o.transform_point(&Point::new(x, y))))
}

fn paths_markup(grid: &OccupancyGrid, t: &Transform, rects: &[CellRect], fill: &str, out: &mut String) {
    for chunk in rects.chunks(RECTS_PER_PATH) {
        let mut d = PathData::new();
        for r in chunk {
            d.polygon(&rect_corners(grid, t, r));
        }
        // A hairline stroke of the same colour hides the anti-aliasing seams
        // between adjacent rectangles.
        let _ = writeln!(
            out,
            "<path d=\"{}\" fill=\"{fill}\" stroke=\"{fill}\" stroke-width=\"0.3\"/>",
            d.as_str()
        );
    }
}

/// Markup drawing the map's blocked cells in panel pixels (a `<g>`).
/// Uses paths when their data stays under `max_path_bytes`, else a PNG.
pub(crate) fn grid_markup(grid: &OccupancyGrid, t: &Transform, max_path_bytes: usize) -> String {
    let (occupied, unknown) = blocked_rects(grid);
    // About 4 corners x 2 numbers x 8 characters per rectangle.
    let estimate = (occupied.len() + unknown.len()) * 72;
    let mut out = String::from("<g class=\"occupancy\">\n");
    if estimate <= max_path_bytes {
        paths_markup(grid, t, &unknown, palette::UNKNOWN, &mut out);
        paths_markup(grid, t, &occupied, palette::OBSTACLE, &mut out);
    } else {
        out.push_str(&png_image(grid, t));
    }
    out.push_str("</g>\n");
    out
}

pub(crate) fn hex_rgb(hex: &str) -> [u8; 3] {
    let v = u32::from_str_radix(hex.trim_start_matches('#'), 16).unwrap_or(0);
    [(v >> 16) as u8, (v >> 8) as u8, v as u8]
}

/// An `<image>` holding the map as a PNG (one pixel per cell, free cells
/// transparent), placed and turned like the grid.
fn png_image(grid: &OccupancyGrid, t: &Transform) -> String {
    let (w, h) = (grid.width() as u32, grid.height() as u32);
    let occ = hex_rgb(palette::OBSTACLE);
    let unk = hex_rgb(palette::UNKNOWN);
    let mut rgba = vec![0u8; (w * h * 4) as usize];
    for iy in 0..grid.height() {
        for ix in 0..grid.width() {
            let px = match grid.cell(ix, iy) {
                CellState::Free => [0, 0, 0, 0],
                CellState::Occupied => [occ[0], occ[1], occ[2], 255],
                CellState::Unknown => [unk[0], unk[1], unk[2], 255],
            };
            // Row 0 of the grid is the bottom; row 0 of an image the top.
            let k = ((h as usize - 1 - iy) * w as usize + ix) * 4;
            rgba[k..k + 4].copy_from_slice(&px);
        }
    }
    let Some(bytes) = crate::png::rgba_png(w, h, rgba) else {
        return String::new();
    };
    let o = grid.origin();
    let (px, py) = t.apply(&o.position());
    let wp = t.len(grid.width() as f64 * grid.resolution());
    let hp = t.len(grid.height() as f64 * grid.resolution());
    format!(
        "<image x=\"0\" y=\"{}\" width=\"{}\" height=\"{}\" preserveAspectRatio=\"none\" \
         style=\"image-rendering:pixelated\" transform=\"translate({} {}) rotate({})\" \
         xlink:href=\"data:image/png;base64,{}\"/>\n",
        num(-hp),
        num(wp),
        num(hp),
        num(px),
        num(py),
        num(-o.yaw.to_degrees()),
        base64(&bytes)
    )
}

/// Standard base64 (RFC 4648) with padding.
pub(crate) fn base64(bytes: &[u8]) -> String {
    const ABC: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        out.push(ABC[(n >> 18) as usize & 63] as char);
        out.push(ABC[(n >> 12) as usize & 63] as char);
        out.push(if chunk.len() > 1 { ABC[(n >> 6) as usize & 63] as char } else { '=' });
        out.push(if chunk.len() > 2 { ABC[n as usize & 63] as char } else { '=' });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use actgraph_geometry::{Aabb, Pose2};

    fn grid() -> OccupancyGrid {
        use CellState::{Free as F, Occupied as O, Unknown as U};
        // Bottom row first.
        #[rustfmt::skip]
        let cells = vec![
            O, O, F, U,
            O, O, F, U,
            F, O, F, F,
        ];
        OccupancyGrid::new(4, 3, 0.5, Pose2::new(1.0, 2.0, 0.0), cells).unwrap()
    }

    #[test]
    fn runs_merge_into_rectangles() {
        let (occ, unk) = blocked_rects(&grid());
        assert_eq!(
            occ,
            vec![CellRect { x0: 0, x1: 2, y0: 0, y1: 2 }, CellRect { x0: 1, x1: 2, y0: 2, y1: 3 }]
        );
        assert_eq!(unk, vec![CellRect { x0: 3, x1: 4, y0: 0, y1: 2 }]);
    }

    #[test]
    fn bottom_row_is_drawn_at_the_bottom() {
        let g = grid();
        let view = g.extent();
        let t = Transform::new(&view, 10.0, 0.0, 0.0);
        let c = rect_corners(&g, &t, &CellRect { x0: 0, x1: 1, y0: 0, y1: 1 });
        // Cell (0, 0) spans pixels x 0..5 and y 10..15 of a 15 px tall map.
        assert_eq!(c[0], (0.0, 15.0));
        assert_eq!(c[2], (5.0, 10.0));
    }

    #[test]
    fn turned_maps_are_turned() {
        let cells = vec![CellState::Occupied; 2];
        let g =
            OccupancyGrid::new(2, 1, 1.0, Pose2::new(0.0, 0.0, std::f64::consts::FRAC_PI_2), cells).unwrap();
        let view = Aabb::new(Point::new(-1.0, 0.0), Point::new(0.0, 2.0));
        let t = Transform::new(&view, 10.0, 0.0, 0.0);
        // Turned a quarter: the grid's x axis points up the page.
        let c = rect_corners(&g, &t, &CellRect { x0: 0, x1: 2, y0: 0, y1: 1 });
        let near = |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9;
        assert!(near(c[0], (10.0, 20.0)), "{c:?}");
        assert!(near(c[1], (10.0, 0.0)), "{c:?}");
        assert!(near(c[2], (0.0, 0.0)), "{c:?}");
        let png = grid_markup(&g, &t, 0);
        assert!(png.contains("rotate(-90.00)"), "{png}");
    }

    #[test]
    fn large_maps_fall_back_to_png() {
        let g = grid();
        let t = Transform::new(&Aabb::new(Point::new(1.0, 2.0), Point::new(3.0, 3.5)), 10.0, 0.0, 0.0);
        let paths = grid_markup(&g, &t, MAX_PATH_BYTES);
        assert_eq!(paths.matches("<path").count(), 2);
        let png = grid_markup(&g, &t, 10);
        assert!(png.contains("data:image/png;base64,iVBORw0KGgo"), "{png}");
        assert!(!png.contains("<path"));
    }

    #[test]
    fn base64_matches_rfc4648() {
        assert_eq!(base64(b""), "");
        assert_eq!(base64(b"f"), "Zg==");
        assert_eq!(base64(b"fo"), "Zm8=");
        assert_eq!(base64(b"foo"), "Zm9v");
        assert_eq!(base64(b"foobar"), "Zm9vYmFy");
    }
}
