//! What the HRI figures show, as plain data: which cells are obstacles, the
//! measured samples by angle band and a reliability model's curves. The
//! drawing (SVG, and PNG from the same SVG) is in `actgraph-render`, which
//! this crate does not depend on; the command line passes this data there.

use crate::ReliabilityModel;
use crate::field::ObstaclePotential;
use crate::fit::Sample;

/// Whether each cell of the obstacle potential's grid is inside an
/// obstacle (clearance ≤ 0), row after row from the bottom.
pub fn blocked_cells(obstacles: &ObstaclePotential) -> Vec<bool> {
    obstacles.clearance().iter().map(|c| *c <= 0.0).collect()
}

/// The angles (degrees) at which a model that uses the angle is drawn.
pub const CURVE_ANGLES_DEG: [f64; 4] = [0.0, 45.0, 90.0, 135.0];

/// The angle bands (degrees) samples are grouped by: `[lo, hi)`.
const BANDS_DEG: [(f64, f64); 4] = [(0.0, 30.0), (30.0, 60.0), (60.0, 90.0), (90.0, 180.0)];

/// A named list of `[x, y]` points.
pub type NamedPoints = (String, Vec<[f64; 2]>);

/// The samples as `[d, r]` points grouped by angle band (one group,
/// "measured", for a model without angle).
pub fn sample_groups(data: &[Sample], uses_angle: bool) -> Vec<NamedPoints> {
    if !uses_angle {
        return vec![("measured".to_string(), data.iter().map(|s| [s.d, s.r]).collect())];
    }
    BANDS_DEG
        .iter()
        .enumerate()
        .map(|(i, (lo, hi))| {
            let last = i == BANDS_DEG.len() - 1;
            let points = data
                .iter()
                .filter(|s| {
                    // rounded so that a CSV's 30 degrees (via radians) is 30
                    let deg = (s.phi.to_degrees().abs() * 1e9).round() / 1e9;
                    deg >= *lo && (deg < *hi || last)
                })
                .map(|s| [s.d, s.r])
                .collect();
            let label = if last {
                format!("measured, angle \u{2265} {lo:.0}\u{b0}")
            } else {
                format!("measured, angle {lo:.0}\u{2013}{hi:.0}\u{b0}")
            };
            (label, points)
        })
        .collect()
}

/// The model's reliability over distance `0..=d_max` (`n + 1` points), at
/// each of [`CURVE_ANGLES_DEG`] when it uses the angle, else once.
pub fn model_curves(model: &dyn ReliabilityModel, d_max: f64, n: usize) -> Vec<NamedPoints> {
    let angles: &[f64] = if model.uses_angle() { &CURVE_ANGLES_DEG } else { &[0.0] };
    let n = n.max(1);
    angles
        .iter()
        .map(|deg| {
            let phi = deg.to_radians();
            let points = (0..=n)
                .map(|i| {
                    let d = i as f64 / n as f64 * d_max;
                    [d, model.evaluate(d, phi)]
                })
                .collect();
            let label =
                if model.uses_angle() { format!("model at {deg:.0}\u{b0}") } else { "model".to_string() };
            (label, points)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_fall_into_their_bands() {
        let s = |deg: f64| Sample { d: 1.0, phi: deg.to_radians(), r: 0.5 };
        let data = [s(0.0), s(29.0), s(30.0), s(75.0), s(-100.0), s(180.0)];
        let groups = sample_groups(&data, true);
        let counts: Vec<usize> = groups.iter().map(|g| g.1.len()).collect();
        assert_eq!(counts, [2, 1, 1, 2]);
        assert_eq!(groups[0].0, "measured, angle 0\u{2013}30\u{b0}");
        assert_eq!(groups[3].0, "measured, angle \u{2265} 90\u{b0}");
        let one = sample_groups(&data, false);
        assert_eq!(one.len(), 1);
        assert_eq!(one[0].1.len(), data.len());
    }
}
