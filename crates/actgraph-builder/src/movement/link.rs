//! Linking a free point (start, goal, action position) to a graph.

use actgraph_geometry::{Footprint, ObstacleSet, Point};

/// The nodes of `points` that `p` is linked to: every node visible from
/// `p` (swept footprint free) among the `k` nearest; if none is, the next
/// `8k`, `64k`, ... nearest are tried until all were. Returns `(index, length)`
/// sorted by index.
pub fn link_candidates(
    set: &ObstacleSet,
    footprint: &Footprint,
    points: &[Point],
    p: &Point,
    k: usize,
) -> Vec<(u32, f64)> {
    let mut order: Vec<(f64, u32)> =
        points.iter().enumerate().map(|(i, q)| ((q - p).norm_squared(), i as u32)).collect();
    let by_distance = |a: &(f64, u32), b: &(f64, u32)| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1));
    // the k nearest first (a linear selection); the rest is sorted only if none of them is visible
    let k = k.max(1);
    if order.len() > k {
        order.select_nth_unstable_by(k, by_distance);
        order[..k].sort_unstable_by(by_distance);
    } else {
        order.sort_unstable_by(by_distance);
    }
    let mut rest_sorted = order.len() <= k;
    let mut out = Vec::new();
    let (mut lo, mut hi) = (0usize, k);
    while lo < order.len() {
        let end = hi.min(order.len());
        for &(d2, i) in &order[lo..end] {
            if set.sweep_free(p, &points[i as usize], footprint) {
                out.push((i, d2.sqrt()));
            }
        }
        if !out.is_empty() {
            break;
        }
        if !rest_sorted {
            order[k..].sort_unstable_by(by_distance);
            rest_sorted = true;
        }
        lo = end;
        hi = end * 8;
    }
    out.sort_unstable_by_key(|e| e.0);
    out
}
