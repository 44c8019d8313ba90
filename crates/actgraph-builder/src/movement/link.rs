//! Linking a free point (start, goal, action position) to a graph.

use super::nearest::NearestNodes;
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

/// [`link_candidates`] with the `k` nearest nodes taken from `near`, an
/// index of `points` ([`NearestNodes`]), instead of ordering every node:
/// the same result. When `near` cannot answer (too few nodes, a point
/// that is not finite) or none of the `k` nearest is visible (the wider
/// rings need the full order), it is [`link_candidates`] itself.
pub fn link_candidates_near(
    set: &ObstacleSet,
    footprint: &Footprint,
    points: &[Point],
    near: &NearestNodes,
    p: &Point,
    k: usize,
) -> Vec<(u32, f64)> {
    let Some(nearest) = near.k_nearest(points, p, k.max(1)) else {
        return link_candidates(set, footprint, points, p, k);
    };
    let mut out: Vec<(u32, f64)> = nearest
        .into_iter()
        .filter(|&(_, i)| set.sweep_free(p, &points[i as usize], footprint))
        .map(|(d2, i)| (i, d2.sqrt()))
        .collect();
    if out.is_empty() {
        return link_candidates(set, footprint, points, p, k);
    }
    out.sort_unstable_by_key(|e| e.0);
    out
}
