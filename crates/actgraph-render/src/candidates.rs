//! Model-based execution-position candidates in a plan figure's panel:
//! discs shaded from white (reliability 0) to dark purple (reliability 1),
//! the chosen one ringed thick.

use crate::canvas::{PathData, Svg, Transform};
use actgraph_geometry::Point;

/// One execution-position candidate of an action model, drawn in the panel
/// of its layer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    /// The layer (world state) whose panel shows it.
    pub layer: u32,
    /// Position in the map frame, metres.
    pub position: [f64; 2],
    /// The model's reliability there, in `[0, 1]` (clamped; non-finite is 0).
    pub reliability: f64,
    /// Whether the planner chose it.
    pub chosen: bool,
}

/// The shade of a reliability: white at 0 to dark purple at 1.
pub(crate) fn shade(reliability: f64) -> String {
    let r = if reliability.is_finite() { reliability.clamp(0.0, 1.0) } else { 0.0 };
    let mix = |a: f64, b: f64| (a + r * (b - a)).round() as u8;
    crate::marks::hex([mix(255.0, 84.0), mix(255.0, 39.0), mix(255.0, 143.0)])
}

/// One candidate disc at pixel `p`.
pub(crate) fn draw_candidate(svg: &mut Svg, p: (f64, f64), reliability: f64, chosen: bool) {
    let mut d = PathData::new();
    d.disc(p, 4.0);
    svg.path(&d, &format!("fill=\"{}\" stroke=\"#3f007d\" stroke-width=\"1\"", shade(reliability)));
    if chosen {
        let mut ring = PathData::new();
        ring.disc(p, 8.0);
        svg.path(&ring, "fill=\"none\" stroke=\"#000000\" stroke-width=\"2.5\"");
    }
}

/// The candidates of `layer` (chosen ones last, so they are on top).
pub(crate) fn draw_candidates(svg: &mut Svg, candidates: &[Candidate], layer: Option<u32>, t: &Transform) {
    let mut here: Vec<&Candidate> =
        candidates.iter().filter(|c| layer.is_none_or(|l| l == c.layer)).collect();
    if here.is_empty() {
        return;
    }
    here.sort_by_key(|c| c.chosen);
    svg.open_group(&format!("class=\"candidates\" data-count=\"{}\"", here.len()));
    for c in here {
        let p = t.apply(&Point::new(c.position[0], c.position[1]));
        if p.0.is_finite() && p.1.is_finite() {
            draw_candidate(svg, p, c.reliability, c.chosen);
        }
    }
    svg.close_group();
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shade_runs_white_to_purple() {
        assert_eq!(shade(0.0), "#ffffff");
        assert_eq!(shade(1.0), "#54278f");
        assert_eq!(shade(7.0), shade(1.0));
        assert_eq!(shade(f64::NAN), shade(0.0));
        assert_ne!(shade(0.4), shade(0.6));
    }
}
