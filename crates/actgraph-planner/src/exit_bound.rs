//! The goal queries' lower bound through the layer exits: how far a node
//! is from the goals when every way into another layer has to pass one of
//! the arcs that leave its layer (in the action graph: an action edge from
//! an execution position).
//!
//! For a goal set `T` and a node `v` of layer `a`:
//!
//! ```text
//! h(v) = min( min over goals t in layer a:      w * |v - t|,
//!             min over arcs e = x -> y leaving a: w * |v - x| + D(e) )
//! D(e) = c(e) + h(y)
//! ```
//!
//! `D` is the shortest path from `e`'s tail to `T` in a relaxed graph whose
//! nodes are the arcs between layers and whose moves inside a layer cost
//! `w` times the straight-line distance; it is found by a small Dijkstra
//! backwards from the goals over those arcs (cycles between layers, as in
//! the WDAG, are fine). Every real path from `v` either stays in `a` and
//! ends at a goal there (cost >= `w |v - t|`) or leaves `a` by some arc `e`
//! (cost >= `w |v - x| + c(e) + d(y, T)`), so by induction over the relaxed
//! Dijkstra `h` never overestimates. It is also consistent: inside a layer
//! `h` is a minimum of `w`-Lipschitz functions, so `h(u) <= w |u - v| +
//! h(v) <= c(u, v) + h(v)`; along a leaving arc `e = u -> v`, `h(u) <= D(e)
//! = c(e) + h(v)`; in a goal's layer the first term is never beaten by
//! leaving, because every relaxed move costs at least `w` times its length.
//!
//! It dominates the bound by layers alone (`L` in the search module): it
//! pays the same action costs, and also the way to where they are taken.
//! On a layered action graph of 10 000 nodes this cuts the nodes a goal
//! query settles several times (`docs/performance.md`, "Search").
//!
//! Its cost is one relaxation per pair (arc entering a layer, arc leaving
//! it) and query, so a graph where that exceeds a budget (many states with
//! many actions each) keeps the bound by layers ([`ExitArcs::usable_within`]).

use actgraph_geometry::Point;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// An arc between two layers.
#[derive(Debug, Clone, Copy)]
struct ExitArc {
    tail: Point,
    head: Point,
    cost: f64,
    /// Dense layer of the tail.
    from: u32,
    /// Dense layer of the head.
    to: u32,
}

/// The arcs between layers of a search graph, grouped for the relaxed
/// Dijkstra; built once with the graph.
#[derive(Debug, Clone, Default)]
pub(crate) struct ExitArcs {
    arcs: Vec<ExitArc>,
    /// Per dense layer: the arcs entering it (indices into `arcs`).
    entering: Vec<Vec<u32>>,
    /// The pairs (arc entering a layer, arc leaving it) one query relaxes.
    pairs: usize,
}

impl ExitArcs {
    /// Groups the arcs `(tail, head, cost, tail layer, head layer)` of a
    /// graph with `layer_count` dense layers.
    pub(crate) fn new(
        layer_count: usize,
        arcs: impl IntoIterator<Item = (Point, Point, f64, u32, u32)>,
    ) -> Self {
        let arcs: Vec<ExitArc> = arcs
            .into_iter()
            .map(|(tail, head, cost, from, to)| ExitArc { tail, head, cost, from, to })
            .collect();
        let mut entering = vec![Vec::new(); layer_count];
        let mut leaving = vec![0usize; layer_count];
        for (i, a) in arcs.iter().enumerate() {
            entering[a.to as usize].push(i as u32);
            leaving[a.from as usize] += 1;
        }
        let pairs: usize = entering.iter().zip(&leaving).map(|(e, l)| e.len() * l).sum();
        Self { arcs, entering, pairs }
    }

    /// Whether the goal queries use this bound (else the bound by layers):
    /// when the pairs one query relaxes (`sum over layers of entering *
    /// leaving`) are at most `budget`.
    pub(crate) fn usable_within(&self, budget: usize) -> bool {
        self.pairs <= budget
    }
}

/// One query's exit bound: the goals by layer and, per layer, the tails of
/// its leaving arcs with their `D`, cheapest first. Kept in the search
/// scratch between queries.
#[derive(Debug, Clone, Default)]
pub(crate) struct ExitBound {
    /// Goals `(dense layer, position)`, sorted by layer.
    goals: Vec<(u32, Point)>,
    /// Per dense layer `a`, `goals[goal_start[a]..goal_start[a + 1]]`.
    goal_start: Vec<u32>,
    /// `D(e)` per arc of [`ExitArcs`].
    arc_bound: Vec<f64>,
    /// `(layer, D, tail)` of the arcs with a finite `D`, by layer, cheapest first.
    exits: Vec<(u32, f64, Point)>,
    /// Per dense layer `a`, `exits[exit_start[a]..exit_start[a + 1]]`.
    exit_start: Vec<u32>,
    heap: BinaryHeap<Reverse<(u64, u32)>>,
    w: f64,
}

impl ExitBound {
    /// `w * |a - b|`, and 0 when `w` is 0 (which stands for non-finite
    /// positions too).
    #[inline]
    fn dist(&self, a: &Point, b: &Point) -> f64 {
        if self.w > 0.0 { self.w * (a - b).norm() } else { 0.0 }
    }

    /// The bound towards `goals` (`(dense layer, position)`) on a graph
    /// whose arcs between layers are `arcs`, with the distance factor `w`.
    pub(crate) fn prepare(&mut self, arcs: &ExitArcs, w: f64, goals: impl IntoIterator<Item = (u32, Point)>) {
        let lc = arcs.entering.len();
        self.w = w;
        self.goals.clear();
        self.goals.extend(goals);
        self.goals.sort_by_key(|g| g.0);
        self.goal_start.clear();
        self.goal_start.resize(lc + 1, 0);
        for g in &self.goals {
            self.goal_start[g.0 as usize + 1] += 1;
        }
        for a in 0..lc {
            self.goal_start[a + 1] += self.goal_start[a];
        }
        // D of the arcs straight into a goal's layer, then the relaxed Dijkstra backwards
        self.arc_bound.clear();
        self.arc_bound.resize(arcs.arcs.len(), f64::INFINITY);
        self.heap.clear();
        for (i, e) in arcs.arcs.iter().enumerate() {
            let b = e.to as usize;
            let (lo, hi) = (self.goal_start[b] as usize, self.goal_start[b + 1] as usize);
            if lo < hi {
                let near =
                    self.goals[lo..hi].iter().map(|g| self.dist(&e.head, &g.1)).fold(f64::INFINITY, f64::min);
                let d = e.cost + near;
                if d < self.arc_bound[i] {
                    self.arc_bound[i] = d;
                    self.heap.push(Reverse((d.to_bits(), i as u32)));
                }
            }
        }
        while let Some(Reverse((bits, i))) = self.heap.pop() {
            let d = f64::from_bits(bits);
            if d > self.arc_bound[i as usize] {
                continue;
            }
            let e = arcs.arcs[i as usize];
            for &j in &arcs.entering[e.from as usize] {
                let into = &arcs.arcs[j as usize];
                let c = into.cost + self.dist(&into.head, &e.tail) + d;
                if c < self.arc_bound[j as usize] {
                    self.arc_bound[j as usize] = c;
                    self.heap.push(Reverse((c.to_bits(), j)));
                }
            }
        }
        // the leaving arcs of each layer, cheapest first
        self.exits.clear();
        self.exits.extend(
            arcs.arcs
                .iter()
                .zip(&self.arc_bound)
                .filter(|(_, d)| d.is_finite())
                .map(|(e, &d)| (e.from, d, e.tail)),
        );
        self.exits.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
        self.exit_start.clear();
        self.exit_start.resize(lc + 1, 0);
        for &(layer, _, _) in &self.exits {
            self.exit_start[layer as usize + 1] += 1;
        }
        for a in 0..lc {
            self.exit_start[a + 1] += self.exit_start[a];
        }
    }

    /// `h` of a node at `p` in dense layer `layer` (infinite when no goal
    /// can be reached from that layer).
    #[inline]
    pub(crate) fn at(&self, layer: usize, p: &Point) -> f64 {
        let mut best = f64::INFINITY;
        let (lo, hi) = (self.goal_start[layer] as usize, self.goal_start[layer + 1] as usize);
        for g in &self.goals[lo..hi] {
            best = best.min(self.dist(p, &g.1));
        }
        let (lo, hi) = (self.exit_start[layer] as usize, self.exit_start[layer + 1] as usize);
        for (_, d, x) in &self.exits[lo..hi] {
            if *d >= best {
                break;
            }
            best = best.min(d + self.dist(p, x));
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two layers: the goal in layer 1 at (10, 0); one action from (0, 5)
    /// in layer 0 into layer 1 at the same place, cost 2.
    fn two_layers() -> ExitArcs {
        let x = Point::new(0.0, 5.0);
        ExitArcs::new(2, [(x, x, 2.0, 0, 1)])
    }

    #[test]
    fn the_bound_walks_to_the_exit_then_to_the_goal() {
        let arcs = two_layers();
        let mut b = ExitBound::default();
        b.prepare(&arcs, 1.0, [(1, Point::new(10.0, 0.0))]);
        let via = 2.0 + (Point::new(10.0, 0.0) - Point::new(0.0, 5.0)).norm();
        // at the exit: the action and the way on
        assert!((b.at(0, &Point::new(0.0, 5.0)) - via).abs() < 1e-12);
        // from the origin: 5 m to the exit first (the bound by layers alone would say 2 + 10)
        assert!((b.at(0, &Point::origin()) - (5.0 + via)).abs() < 1e-12);
        // in the goal's layer: the straight line
        assert!((b.at(1, &Point::new(10.0, 3.0)) - 3.0).abs() < 1e-12);
    }

    #[test]
    fn layers_that_lead_nowhere_are_infinite_and_w_zero_drops_distances() {
        let arcs = two_layers();
        let mut b = ExitBound::default();
        b.prepare(&arcs, 1.0, [(0, Point::origin())]);
        assert_eq!(b.at(1, &Point::origin()), f64::INFINITY, "no arc leads back into layer 0");
        b.prepare(&arcs, 0.0, [(1, Point::new(10.0, 0.0))]);
        assert_eq!(b.at(0, &Point::new(f64::NAN, 0.0)), 2.0);
    }

    #[test]
    fn cycles_between_layers_settle() {
        // pick up in layer 0 -> 1, place back 1 -> 0; the goal is in layer 0
        let (x, y) = (Point::new(1.0, 0.0), Point::new(4.0, 0.0));
        let arcs = ExitArcs::new(2, [(x, x, 1.0, 0, 1), (y, y, 1.0, 1, 0)]);
        let mut b = ExitBound::default();
        b.prepare(&arcs, 1.0, [(0, Point::new(6.0, 0.0))]);
        // in layer 1 the only way is to place at y: 3 m from x, then 1, then 2 m
        assert!((b.at(1, &x) - 6.0).abs() < 1e-12);
        assert!((b.at(0, &x) - 5.0).abs() < 1e-12, "in layer 0 straight there");
        let both = ExitArcs::new(2, [(x, x, 1.0, 0, 1), (y, y, 1.0, 1, 0)]);
        assert!(!both.usable_within(0) && both.usable_within(2));
    }
}
