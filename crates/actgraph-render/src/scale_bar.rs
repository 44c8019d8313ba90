//! The scale bar: a black-and-white bar of a round length in metres.

use crate::canvas::Svg;
use crate::palette;

/// The scale bar's length in metres: 1 m unless that is under 40 px, then
/// the next of 2, 5, 10, 20, 50, 100 m that is long enough.
pub(crate) fn scale_length(ppm: f64) -> f64 {
    [1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0].into_iter().find(|m| m * ppm >= 40.0).unwrap_or(100.0)
}

/// Height of the scale bar block (px).
pub(crate) const SCALE_HEIGHT: f64 = 26.0;

/// A scale bar with its left end at `(x, y)` (y is the bar's line).
pub(crate) fn draw_scale_bar(svg: &mut Svg, ppm: f64, (x, y): (f64, f64)) {
    let m = scale_length(ppm);
    let w = m * ppm;
    let half = w / 2.0;
    svg.open_group("class=\"scale-bar\"");
    svg.rect((x, y - 3.0), (half, 6.0), "fill=\"#222222\" stroke=\"#222222\" stroke-width=\"1\"");
    svg.rect((x + half, y - 3.0), (w - half, 6.0), "fill=\"#ffffff\" stroke=\"#222222\" stroke-width=\"1\"");
    let label = if m == 1.0 { "1 m".to_string() } else { format!("{m} m") };
    svg.text((x + w + 6.0, y + 4.0), &label, &format!("font-size=\"11\" fill=\"{}\"", palette::TEXT));
    svg.close_group();
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scale_bar_is_one_metre_at_default_scale() {
        assert_eq!(scale_length(80.0), 1.0);
        assert_eq!(scale_length(40.0), 1.0);
        assert_eq!(scale_length(30.0), 2.0);
        assert_eq!(scale_length(5.0), 10.0);
    }
}
