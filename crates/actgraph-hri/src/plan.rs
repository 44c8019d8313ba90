//! A collision-free path planner on the field's grid (this crate must not
//! depend on the action-graph planners): 8-connected A* with the octile
//! heuristic over cells whose clearance admits the footprint, then a
//! line-of-sight shortcut of the cell path.

use crate::field::FieldGrid;
use actgraph_geometry::Point;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Reusable A* state for one grid.
#[derive(Debug, Clone)]
pub struct GridPlanner {
    grid: FieldGrid,
    free: Vec<bool>,
    g: Vec<f32>,
    parent: Vec<u32>,
    stamp: Vec<u32>,
    generation: u32,
    heap: BinaryHeap<Reverse<(u32, u32)>>,
}

const SQRT2: f32 = std::f32::consts::SQRT_2;

impl GridPlanner {
    /// A planner over the cells whose clearance is at least `radius`.
    pub fn new(grid: FieldGrid, clearance: &[f32], radius: f64) -> Self {
        let r = radius as f32;
        let n = grid.len();
        Self {
            grid,
            free: clearance.iter().map(|&c| c >= r).collect(),
            g: vec![0.0; n],
            parent: vec![0; n],
            stamp: vec![0; n],
            generation: 0,
            heap: BinaryHeap::new(),
        }
    }

    /// Whether a cell is free.
    pub fn is_free(&self, k: usize) -> bool {
        self.free[k]
    }

    /// Whether the segment `a`-`b` stays in free cells (sampled at a
    /// quarter cell).
    pub fn segment_free(&self, a: &Point, b: &Point) -> bool {
        let len = (b - a).norm();
        let n = (len / (0.25 * self.grid.resolution)).ceil() as usize + 1;
        (0..=n).all(|i| {
            let p = a + (b - a) * (i as f64 / n as f64);
            let (ix, iy) = self.grid.cell_of(&p);
            self.free[iy * self.grid.width + ix]
        })
    }

    /// The nearest free cell to `p` (breadth over rings), if any.
    pub fn nearest_free(&self, p: &Point) -> Option<usize> {
        let (ix, iy) = self.grid.cell_of(p);
        let (w, h) = (self.grid.width as i64, self.grid.height as i64);
        for r in 0..w.max(h) {
            let mut best: Option<(f64, usize)> = None;
            for dy in -r..=r {
                for dx in -r..=r {
                    if dx.abs() != r && dy.abs() != r {
                        continue;
                    }
                    let (x, y) = (ix as i64 + dx, iy as i64 + dy);
                    if x < 0 || y < 0 || x >= w || y >= h {
                        continue;
                    }
                    let k = (y * w + x) as usize;
                    if self.free[k] {
                        let d = (self.grid.center_of(k) - p).norm();
                        if best.is_none_or(|(b, _)| d < b) {
                            best = Some((d, k));
                        }
                    }
                }
            }
            if let Some((_, k)) = best {
                return Some(k);
            }
        }
        None
    }

    /// A* from `start` to `goal` (cell indices, both free). Returns the cell
    /// centres from start to goal, or `None` when the goal is unreachable.
    pub fn cell_path(&mut self, start: usize, goal: usize) -> Option<Vec<usize>> {
        if !self.free[start] || !self.free[goal] {
            return None;
        }
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.stamp.iter_mut().for_each(|s| *s = 0);
            self.generation = 1;
        }
        let gen_ = self.generation;
        let w = self.grid.width as i64;
        let h = self.grid.height as i64;
        let (gx, gy) = ((goal as i64 % w) as f32, (goal as i64 / w) as f32);
        let heur = |k: usize| {
            let (x, y) = ((k as i64 % w) as f32, (k as i64 / w) as f32);
            let (dx, dy) = ((x - gx).abs(), (y - gy).abs());
            dx.max(dy) + (SQRT2 - 1.0) * dx.min(dy)
        };
        self.heap.clear();
        self.g[start] = 0.0;
        self.stamp[start] = gen_;
        self.parent[start] = start as u32;
        self.heap.push(Reverse((heur(start).to_bits(), start as u32)));
        const STEPS: [(i64, i64, f32); 8] = [
            (1, 0, 1.0),
            (-1, 0, 1.0),
            (0, 1, 1.0),
            (0, -1, 1.0),
            (1, 1, SQRT2),
            (1, -1, SQRT2),
            (-1, 1, SQRT2),
            (-1, -1, SQRT2),
        ];
        while let Some(Reverse((fbits, k))) = self.heap.pop() {
            let k = k as usize;
            if k == goal {
                let mut path = vec![goal];
                let mut c = goal;
                while c != start {
                    c = self.parent[c] as usize;
                    path.push(c);
                }
                path.reverse();
                return Some(path);
            }
            let gk = self.g[k];
            if f32::from_bits(fbits) > gk + heur(k) + 1e-4 {
                continue; // stale entry
            }
            let (x, y) = (k as i64 % w, k as i64 / w);
            for &(dx, dy, c) in &STEPS {
                let (nx, ny) = (x + dx, y + dy);
                if nx < 0 || ny < 0 || nx >= w || ny >= h {
                    continue;
                }
                let n = (ny * w + nx) as usize;
                // No corner cutting: both side cells must be free on diagonals.
                if !self.free[n]
                    || (dx != 0
                        && dy != 0
                        && (!self.free[(y * w + nx) as usize] || !self.free[(ny * w + x) as usize]))
                {
                    continue;
                }
                let gn = gk + c;
                if self.stamp[n] != gen_ || gn < self.g[n] {
                    self.stamp[n] = gen_;
                    self.g[n] = gn;
                    self.parent[n] = k as u32;
                    self.heap.push(Reverse(((gn + heur(n)).to_bits(), n as u32)));
                }
            }
        }
        None
    }

    /// A shortcut polyline from `from` to `to` through the cell path:
    /// greedy line of sight over free cells.
    pub fn path(&mut self, from: &Point, to: &Point) -> Option<Vec<Point>> {
        let start = self.nearest_free(from)?;
        let goal = self.nearest_free(to)?;
        let cells = self.cell_path(start, goal)?;
        let mut pts: Vec<Point> = Vec::with_capacity(cells.len() + 2);
        pts.push(*from);
        pts.extend(cells.iter().map(|&k| self.grid.center_of(k)));
        let last =
            if self.segment_free(&self.grid.center_of(goal), to) { *to } else { self.grid.center_of(goal) };
        pts.push(last);
        let mut out = vec![pts[0]];
        let mut i = 0;
        while i + 1 < pts.len() {
            let mut j = pts.len() - 1;
            while j > i + 1 && !self.segment_free(&pts[i], &pts[j]) {
                j -= 1;
            }
            out.push(pts[j]);
            i = j;
        }
        Some(out)
    }
}

/// The point `dist` metres along a polyline (its end when shorter).
pub fn point_along(path: &[Point], dist: f64) -> Point {
    let mut left = dist;
    for w in path.windows(2) {
        let l = (w[1] - w[0]).norm();
        if l >= left && l > 0.0 {
            return w[0] + (w[1] - w[0]) * (left / l);
        }
        left -= l;
    }
    *path.last().expect("paths have points")
}

/// Length of a polyline.
pub fn path_length(path: &[Point]) -> f64 {
    path.windows(2).map(|w| (w[1] - w[0]).norm()).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use actgraph_geometry::Aabb;

    #[test]
    fn plans_around_a_wall_without_touching_it() {
        let grid = FieldGrid::over(&Aabb::new(Point::new(0.0, 0.0), Point::new(4.0, 4.0)), 0.05);
        // A wall x in [1.9, 2.1], y < 3.2; clearance = distance to it.
        let clr: Vec<f32> = (0..grid.len())
            .map(|k| {
                let p = grid.center_of(k);
                let dx = (p.x - 2.0).abs() - 0.1;
                let dy = p.y - 3.2;
                let d = if dy <= 0.0 { dx.max(0.0) } else { (dx.max(0.0).powi(2) + dy * dy).sqrt() };
                d as f32
            })
            .collect();
        let mut pl = GridPlanner::new(grid, &clr, 0.25);
        let (a, b) = (Point::new(1.0, 1.0), Point::new(3.0, 1.0));
        let path = pl.path(&a, &b).unwrap();
        assert_eq!(path[0], a);
        assert!((path.last().unwrap() - b).norm() < 1e-9);
        for w in path.windows(2) {
            assert!(pl.segment_free(&w[0], &w[1]));
        }
        let len = path_length(&path);
        assert!(len > 2.0 * (1.0f64 + 2.45f64.powi(2)).sqrt() - 0.1 && len < 6.0, "{len}");
        assert!(path.iter().any(|p| p.y > 3.4));
        // Same planner again (generation reuse) gives the same result.
        assert_eq!(pl.path(&a, &b).unwrap(), path);
        assert!((point_along(&path, 0.0) - a).norm() < 1e-12);
        assert!((point_along(&path, 100.0) - b).norm() < 1e-9);
    }

    #[test]
    fn unreachable_goal_gives_none() {
        let grid = FieldGrid::over(&Aabb::new(Point::new(0.0, 0.0), Point::new(2.0, 1.0)), 0.1);
        let clr: Vec<f32> = (0..grid.len())
            .map(|k| if (grid.center_of(k).x - 1.0).abs() < 0.2 { 0.0 } else { 1.0 })
            .collect();
        let mut pl = GridPlanner::new(grid, &clr, 0.1);
        let s = pl.nearest_free(&Point::new(0.2, 0.5)).unwrap();
        let g = pl.nearest_free(&Point::new(1.8, 0.5)).unwrap();
        assert!(pl.cell_path(s, g).is_none());
    }
}
