//! A uniform-grid broad phase over obstacle bounding boxes.

use crate::{Aabb, Point};

/// Buckets items by the grid cells their bounding boxes overlap.
#[derive(Debug, Clone)]
pub struct UniformGrid {
    origin: Point,
    cell: f64,
    nx: usize,
    ny: usize,
    buckets: Vec<Vec<u32>>,
}

impl UniformGrid {
    /// A grid over `extent` with square cells of side `cell`, holding the
    /// items whose boxes are given (item i = `boxes[i]`).
    pub fn new(extent: &Aabb, cell: f64, boxes: &[Aabb]) -> Self {
        let cell = cell.max(1e-3);
        let nx = ((extent.width() / cell).ceil() as usize).clamp(1, 4096);
        let ny = ((extent.height() / cell).ceil() as usize).clamp(1, 4096);
        let mut g = Self { origin: extent.min, cell, nx, ny, buckets: vec![Vec::new(); nx * ny] };
        for (i, b) in boxes.iter().enumerate() {
            let (x0, y0, x1, y1) = g.range(b);
            for iy in y0..=y1 {
                for ix in x0..=x1 {
                    g.buckets[iy * nx + ix].push(i as u32);
                }
            }
        }
        g
    }

    fn range(&self, b: &Aabb) -> (usize, usize, usize, usize) {
        let f = |v: f64, o: f64, n: usize| -> usize {
            (((v - o) / self.cell).floor().max(0.0) as usize).min(n - 1)
        };
        (
            f(b.min.x, self.origin.x, self.nx),
            f(b.min.y, self.origin.y, self.ny),
            f(b.max.x, self.origin.x, self.nx),
            f(b.max.y, self.origin.y, self.ny),
        )
    }

    /// Calls `f` for every item in the cells overlapping `region` until it
    /// returns false; an item spanning several cells is seen once per cell.
    /// Returns false when `f` stopped the walk.
    pub fn visit(&self, region: &Aabb, mut f: impl FnMut(u32) -> bool) -> bool {
        let (x0, y0, x1, y1) = self.range(region);
        for iy in y0..=y1 {
            for ix in x0..=x1 {
                for &i in &self.buckets[iy * self.nx + ix] {
                    if !f(i) {
                        return false;
                    }
                }
            }
        }
        true
    }

    /// The items whose cells overlap `region`, sorted, without repeats.
    /// Items may be returned whose boxes do not overlap `region`; callers test them.
    pub fn query(&self, region: &Aabb, out: &mut Vec<u32>) {
        out.clear();
        let (x0, y0, x1, y1) = self.range(region);
        for iy in y0..=y1 {
            for ix in x0..=x1 {
                out.extend_from_slice(&self.buckets[iy * self.nx + ix]);
            }
        }
        out.sort_unstable();
        out.dedup();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_overlapping_boxes() {
        let ext = Aabb::new(Point::new(0.0, 0.0), Point::new(10.0, 10.0));
        let boxes = [
            Aabb::new(Point::new(1.0, 1.0), Point::new(2.0, 2.0)),
            Aabb::new(Point::new(8.0, 8.0), Point::new(9.0, 9.0)),
        ];
        let g = UniformGrid::new(&ext, 1.0, &boxes);
        let mut out = Vec::new();
        g.query(&Aabb::new(Point::new(0.0, 0.0), Point::new(3.0, 3.0)), &mut out);
        assert_eq!(out, vec![0]);
        g.query(&Aabb::new(Point::new(-5.0, -5.0), Point::new(50.0, 50.0)), &mut out);
        assert_eq!(out, vec![0, 1]);
    }
}
