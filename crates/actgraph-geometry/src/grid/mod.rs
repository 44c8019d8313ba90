//! Occupancy grids (ROS map_server maps after decoding) and clearance /
//! sweep queries against their blocked cells.
//!
//! Cell `(ix, iy)` covers `[ix, ix+1) x [iy, iy+1)` times the resolution in
//! the grid frame, whose origin is the map's `origin` pose (the lower-left
//! corner of the lower-left pixel, turned by the origin's yaw). Row `iy = 0`
//! is the bottom row (the last row of the image file). Occupied and unknown
//! cells, and everything outside the grid, are blocked.

mod clearance;
mod ridge;

pub use clearance::{GridClearance, MAX_FEATURE_SIDE};
pub use ridge::Ridge;

use crate::{Aabb, GeometryError, Point, Pose2};

/// The state of one map cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CellState {
    /// Known free.
    Free,
    /// Known occupied.
    Occupied,
    /// Not known (treated as an obstacle).
    Unknown,
}

/// A decoded occupancy grid in the map frame.
#[derive(Debug, Clone, PartialEq)]
pub struct OccupancyGrid {
    width: usize,
    height: usize,
    resolution: f64,
    origin: Pose2,
    cells: Vec<CellState>,
}

impl OccupancyGrid {
    /// A grid of `width x height` cells (row-major from the bottom row).
    pub fn new(
        width: usize,
        height: usize,
        resolution: f64,
        origin: Pose2,
        cells: Vec<CellState>,
    ) -> Result<Self, GeometryError> {
        if !resolution.is_finite() {
            return Err(GeometryError::NonFinite { what: "resolution", value: resolution });
        }
        if resolution <= 0.0 {
            return Err(GeometryError::NonPositive { what: "resolution", value: resolution });
        }
        if !origin.is_finite() {
            return Err(GeometryError::NonFinite { what: "origin", value: f64::NAN });
        }
        if cells.len() != width * height || width == 0 || height == 0 {
            return Err(GeometryError::GridSize { width, height, cells: cells.len() });
        }
        Ok(Self { width, height, resolution, origin, cells })
    }

    /// Number of columns.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Number of rows.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Cell side in metres.
    pub fn resolution(&self) -> f64 {
        self.resolution
    }

    /// The pose of the grid's lower-left corner in the map frame.
    pub fn origin(&self) -> Pose2 {
        self.origin
    }

    /// The state of a cell inside the grid.
    pub fn cell(&self, ix: usize, iy: usize) -> CellState {
        self.cells[iy * self.width + ix]
    }

    /// All cells, row-major from the bottom row.
    pub(crate) fn cells(&self) -> &[CellState] {
        &self.cells
    }

    /// Whether the cell is occupied, unknown or outside the grid.
    pub fn is_blocked(&self, ix: i64, iy: i64) -> bool {
        if ix < 0 || iy < 0 || ix >= self.width as i64 || iy >= self.height as i64 {
            return true;
        }
        self.cells[iy as usize * self.width + ix as usize] != CellState::Free
    }

    /// Counts of free, occupied and unknown cells.
    pub fn counts(&self) -> (usize, usize, usize) {
        let mut c = (0, 0, 0);
        for s in &self.cells {
            match s {
                CellState::Free => c.0 += 1,
                CellState::Occupied => c.1 += 1,
                CellState::Unknown => c.2 += 1,
            }
        }
        c
    }

    /// A map-frame point in grid-frame coordinates (metres).
    pub fn to_grid_frame(&self, p: &Point) -> Point {
        self.origin.inverse_transform_point(p)
    }

    /// The cell holding a map-frame point (may lie outside the grid).
    pub fn world_to_cell(&self, p: &Point) -> (i64, i64) {
        let g = self.to_grid_frame(p);
        ((g.x / self.resolution).floor() as i64, (g.y / self.resolution).floor() as i64)
    }

    /// The map-frame centre of a cell.
    pub fn cell_center(&self, ix: i64, iy: i64) -> Point {
        let g = Point::new((ix as f64 + 0.5) * self.resolution, (iy as f64 + 0.5) * self.resolution);
        self.origin.transform_point(&g)
    }

    /// The map-frame bounding box of the whole grid.
    pub fn extent(&self) -> Aabb {
        let w = self.width as f64 * self.resolution;
        let h = self.height as f64 * self.resolution;
        let corners = [Point::new(0.0, 0.0), Point::new(w, 0.0), Point::new(w, h), Point::new(0.0, h)]
            .map(|c| self.origin.transform_point(&c));
        Aabb::from_points(corners.iter()).expect("four corners")
    }

    /// Map-frame centres of the boundary cells: blocked cells (inside the
    /// grid) with at least one free 8-neighbour. These are the Voronoi sites
    /// of a map.
    pub fn boundary_cell_centers(&self) -> Vec<Point> {
        let mut out = Vec::new();
        for iy in 0..self.height as i64 {
            for ix in 0..self.width as i64 {
                if !self.is_blocked(ix, iy) {
                    continue;
                }
                let touches_free = (-1..=1)
                    .any(|dy| (-1..=1).any(|dx| (dx != 0 || dy != 0) && !self.is_blocked(ix + dx, iy + dy)));
                if touches_free {
                    out.push(self.cell_center(ix, iy));
                }
            }
        }
        out
    }

    /// The cells `(x0, x1, y0, y1)` (inclusive, may reach outside the grid)
    /// whose squares can hold a map-frame point of `area`: the grid-frame
    /// box of its corners. Empty (`x0 > x1`) when `area` is not finite.
    pub(crate) fn cell_range(&self, area: &Aabb) -> (i64, i64, i64, i64) {
        let corners =
            [area.min, Point::new(area.max.x, area.min.y), area.max, Point::new(area.min.x, area.max.y)]
                .map(|c| self.to_grid_frame(&c));
        let Some(b) = Aabb::from_points(corners.iter()) else { return (0, -1, 0, -1) };
        if !(b.min.x.is_finite() && b.min.y.is_finite() && b.max.x.is_finite() && b.max.y.is_finite()) {
            return (0, -1, 0, -1);
        }
        // a cell reaches one past the grid on each side (the edge sites'
        // virtual cells); clamping keeps a huge area from looping long
        let (w, h) = (self.width as f64, self.height as f64);
        let cell = |v: f64, n: f64| (v / self.resolution).floor().clamp(-2.0, n + 1.0) as i64;
        (cell(b.min.x, w), cell(b.max.x, w), cell(b.min.y, h), cell(b.max.y, h))
    }

    /// [`Self::edge_sites`] that lie in `area`, in the same order; only the
    /// edge cells beside `area` are read.
    pub fn edge_sites_within(&self, area: &Aabb) -> Vec<Point> {
        let mut out = Vec::new();
        let (x0, x1, y0, y1) = self.cell_range(area);
        if x0 > x1 || y0 > y1 {
            return out;
        }
        let (w, h) = (self.width as i64, self.height as i64);
        let mut keep = |p: Point| {
            if area.contains(&p) {
                out.push(p);
            }
        };
        for ix in x0.max(0)..=x1.min(w - 1) {
            if y0 <= -1 && !self.is_blocked(ix, 0) {
                keep(self.cell_center(ix, -1));
            }
            if y1 >= h && !self.is_blocked(ix, h - 1) {
                keep(self.cell_center(ix, h));
            }
        }
        for iy in y0.max(0)..=y1.min(h - 1) {
            if x0 <= -1 && !self.is_blocked(0, iy) {
                keep(self.cell_center(-1, iy));
            }
            if x1 >= w && !self.is_blocked(w - 1, iy) {
                keep(self.cell_center(w, iy));
            }
        }
        out
    }

    /// Map-frame centres of the virtual cells just outside the grid next to
    /// a free edge cell: the map's outer edge as Voronoi sites.
    pub fn edge_sites(&self) -> Vec<Point> {
        let mut out = Vec::new();
        let (w, h) = (self.width as i64, self.height as i64);
        for ix in 0..w {
            if !self.is_blocked(ix, 0) {
                out.push(self.cell_center(ix, -1));
            }
            if !self.is_blocked(ix, h - 1) {
                out.push(self.cell_center(ix, h));
            }
        }
        for iy in 0..h {
            if !self.is_blocked(0, iy) {
                out.push(self.cell_center(-1, iy));
            }
            if !self.is_blocked(w - 1, iy) {
                out.push(self.cell_center(w, iy));
            }
        }
        out
    }
}
